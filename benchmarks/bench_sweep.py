"""Timing of a 64-case rigid-ring sweep on 1 and on 2 workers (prints, never asserts).

Run: ``python benchmarks/bench_sweep.py [--step-deg 2] [--dask local:2]``. Target
(issue 12): parallel efficiency ``T1 / (2 T2)`` >= 80 % on 2 workers, the same on a
2-worker Dask LocalCluster. The 64 cases: 4 crown heights x 4 free gaps (pre-tension) x
the paper's points 1000rpm-40C-part, 1500rpm-120C-full, 2000rpm-40C-part and
2000rpm-120C-full. Each run writes a fresh sweep folder (nothing is skipped); the tables
of the runs are checked identical (all columns but the run times).
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")   # as the CLI

SPEC = {"models": ["rigid"],
        "points": ["1000rpm-40C-part", "1500rpm-120C-full", "2000rpm-40C-part",
                   "2000rpm-120C-full"],
        "axes": {"profile.crown_height_m": [5e-6, 8e-6, 11e-6, 14e-6],
                 "ring.free_gap_m": [8.5e-3, 9.5e-3, 10.5e-3, 11.5e-3]}}


def _run(spec, root: Path, name: str, **kw) -> tuple[float, dict]:
    from validation.sweep import run_sweep
    from validation.sweep_table import read_table

    t = time.perf_counter()
    doc = run_sweep(spec, root / name, report=False, **kw)
    elapsed = time.perf_counter() - t
    cols = read_table(root / name / "results.npz")
    table = {k: v for k, v in cols.items() if k != "run_time_s"}
    n = kw.get("workers") or 2
    busy = float(cols["run_time_s"].sum())    # time spent inside the cases, all workers
    print(f"  {name:10s} {doc['cases']} cases ({doc['failed']} failed) in {elapsed:7.1f} s; "
          f"inside the cases {busy:7.1f} s = {busy / (n * elapsed):.0%} of {n} x wall")
    return elapsed, table


def _same(a: dict, b: dict) -> bool:
    import numpy as np

    return a.keys() == b.keys() and all(np.array_equal(a[k], b[k], equal_nan=True)
                                        if a[k].dtype.kind == "f" else
                                        np.array_equal(a[k], b[k]) for k in a)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--step-deg", type=float, default=2.0, help="crank-angle step (deg)")
    ap.add_argument("--dask", default=None, help="also on this Dask cluster (local:2)")
    args = ap.parse_args()

    from validation.sweep_spec import parse_sweep_spec

    spec = parse_sweep_spec({**SPEC, "step_deg": args.step_deg})
    print(f"64-case rigid sweep at {args.step_deg:g} deg, {os.cpu_count()} cores "
          f"(load average {os.getloadavg()[0]:.1f} at start)")
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        t1, tab1 = _run(spec, root, "1 worker", workers=1)
        t2, tab2 = _run(spec, root, "2 workers", workers=2)
        print(f"  parallel efficiency (pool, 2 workers) T1 / (2 T2) = {t1 / (2 * t2):.0%}; "
              f"tables identical: {_same(tab1, tab2)}")
        if args.dask:
            n = int(args.dask[6:]) if args.dask.startswith("local:") else 2
            td, tabd = _run(spec, root, "dask", dask=args.dask)
            print(f"  parallel efficiency (dask {args.dask}) T1 / ({n} Td) = "
                  f"{t1 / (n * td):.0%}; table identical to the pool's: {_same(tab1, tabd)}")


if __name__ == "__main__":
    main()

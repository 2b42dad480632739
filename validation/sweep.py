"""``ringdyn sweep``: many cycles of one case, on a local pool or a Dask cluster, resumable.

The sweep folder ``DIR`` holds::

    sweep.json            the resolved spec (what a resumed run must match)
    cases/<id>/           one finished case each (validation.sweep_run): case.json + npz/csv
    bases/<key>.npz       modal bases, computed once per distinct ring and shared
    results.csv           one row per finished case (validation.sweep_table)
    results.npz           the same table as columns
    index.html            maps and sensitivities (validation.sweep_report)

Running the same spec into the same folder again skips the finished cases (failed ones
too, unless ``retry_failed``), so an interrupted sweep resumes where it stopped; a
different spec is refused, naming the difference. docs/sweeps.md.
"""

from __future__ import annotations

import contextlib
import json
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

from analytic.errors import InputError

SWEEP_FILE = "sweep.json"
Progress = Callable[[str], None] | None
Executor = Callable[..., Iterator[tuple[int, Any]]]


def _short(v: Any, n: int = 70) -> str:
    text = json.dumps(v, default=str)
    return text if len(text) <= n else text[:n] + "..."


def _difference(old: dict[str, Any], new: dict[str, Any]) -> str:
    """The first setting in which two sweeps differ, in words."""
    for k in dict.fromkeys([*new, *old]):
        if old.get(k) != new.get(k):
            if k == "case_keys":
                a, b = old.get(k) or [], new.get(k) or []
                i = next((i for i, (x, y) in enumerate(zip(a, b, strict=False)) if x != y),
                         min(len(a), len(b)))
                return f"its case {i} differs ({len(a)} cases there, {len(b)} in this spec)"
            return f"its {k} = {_short(old.get(k))}, this spec's {k} = {_short(new.get(k))}"
    return "its settings differ"


def check_sweep_dir(out_dir: Any, spec: Any) -> Path:
    """A folder for this sweep: new, empty, or a sweep of this same spec (resume); refuses
    a folder with other files or another spec's sweep (naming the difference). Creates
    nothing."""
    from validation.outputs import check_files_dir

    if out_dir is None:
        raise InputError("out_dir", "<missing>", "a folder for the sweep")
    path = Path(out_dir)
    check_files_dir(path)
    if path.is_dir() and any(path.iterdir()):
        marker = path / SWEEP_FILE
        try:
            old = json.loads(marker.read_text(encoding="utf-8"))["settings"]
        except (OSError, ValueError, KeyError, TypeError):
            raise InputError("out_dir", str(path), "a new or empty folder, or a sweep "
                             "folder of this spec (to resume)",
                             f"{path} holds other files and no readable {SWEEP_FILE}"
                             ) from None
        if old != spec.settings:
            raise InputError("out_dir", str(path), "a new or empty folder, or a sweep "
                             "folder of this same spec (to resume)",
                             f"{path} holds another sweep: {_difference(old, spec.settings)}")
    return path


def _remove_stale(cases: Path) -> None:
    """Temporary case folders of workers killed mid-write (a Ctrl-C, a lost worker): never
    results, so a resumed sweep removes them."""
    import shutil

    if cases.is_dir():
        for p in cases.glob(".*-*"):
            if p.is_dir() and (".new-" in p.name or ".old-" in p.name):
                shutil.rmtree(p, ignore_errors=True)


def _sweep_doc(spec: Any) -> dict[str, Any]:
    return {"format": "ringdyn.Sweep/1", "spec_hash": spec.hash, "source": spec.source,
            "settings": spec.settings,
            "cases": [{"id": c.id, "key": c.key, "values": c.values, "point": c.point.name,
                       "model": c.model, "basis": c.basis} for c in spec.cases]}


def executor(workers: int | None = None,
             dask: str | None = None) -> contextlib.AbstractContextManager[Executor]:
    """Context yielding ``run(fn, tasks, cost=None)`` -> ``(i, fn(*tasks[i]))`` as each
    finishes: on the local process pool, or on the Dask cluster at ``dask`` (``"local:N"``:
    a LocalCluster, started once for the sweep)."""
    if dask is not None:
        from validation.sweep_dask import dask_executor

        return dask_executor(dask)
    import os

    from analytic._infra.pool import default_workers, iter_tasks

    n = workers if workers is not None else default_workers(cap=os.cpu_count() or 1)

    def run(fn: Callable[..., Any], tasks: Sequence[tuple[Any, ...]],
            cost: Sequence[float] | None = None) -> Iterator[tuple[int, Any]]:
        return iter_tasks(fn, tasks, workers=n, cost=cost)

    return contextlib.nullcontext(run)


class _Progress:
    """``sweep 12/64 cases (1 failed), 35 s, ETA 2.1 min`` on stderr: in place on a
    terminal, else a line at most every HEARTBEAT_S and one at the end."""

    def __init__(self, total: int, stream: Any = None) -> None:
        from validation import console

        self.console, self.out = console, stream if stream is not None else sys.stderr
        self.tty = console.is_terminal(self.out)
        self.total, self.done, self.failed = total, 0, 0
        self.t0 = self.last = time.perf_counter()

    def __call__(self, failed: bool) -> None:
        self.done += 1
        self.failed += int(failed)
        now = time.perf_counter()
        end = self.done == self.total
        if not self.tty and not end and now - self.last < self.console.HEARTBEAT_S:
            return
        self.last = now
        el = now - self.t0
        eta = el / self.done * (self.total - self.done)
        text = (f"  sweep {self.done}/{self.total} cases ({self.failed} failed), "
                f"{el:.0f} s" + ("" if end else f", ETA {_duration(eta)}"))
        if self.tty:
            self.console.update(text + "   ", self.out)
            if end:
                self.console.end_line(self.out)
        else:
            self.console.line(text, self.out)


def _duration(s: float) -> str:
    return f"{s:.0f} s" if s < 120 else f"{s / 60:.1f} min" if s < 7200 else f"{s / 3600:.1f} h"


def _finished(out: Path, spec: Any, retry_failed: bool) -> dict[int, dict[str, Any]]:
    """Records of the cases already finished in ``out`` (whole and of this spec)."""
    from validation.sweep_run import read_case

    done = {}
    for c in spec.cases:
        rec = read_case(out / "cases" / c.id, c.key)
        if rec is not None and (rec["status"] == "ok" or not retry_failed):
            done[c.index] = rec
    return done


def _warm_bases(run: Executor, pending: list[Any], cache: Path, say: Progress) -> None:
    """Each distinct modal basis of the pending cases, computed once (in parallel)."""
    from validation.sweep_run import basis_key, warm_basis

    tasks = {}
    for c in pending:
        if c.basis is not None:
            plane = "in-plane" if c.model == "in-plane" else "both"
            tasks.setdefault(basis_key(c.case.ring, c.basis, plane, c.n_modes),
                             (cache, c.case.ring, c.basis, c.model, c.n_modes))
    if tasks:
        if say:
            say(f"sweep: {len(tasks)} distinct modal basis/bases ...")
        for _ in run(warm_basis, list(tasks.values())):
            pass


def _run_pending(pending: list[Any], out: Path, session: Any,
                 records: dict[int, dict[str, Any]], tick: Any, say: Progress) -> None:
    """The pending cases on the executor ``session`` (bases first); each record is
    added to ``records`` as its case finishes."""
    from validation.sweep_run import run_sweep_case

    with session as run:
        _warm_bases(run, pending, out / "bases", say)
        tasks = [(c, out / "cases", out / "bases") for c in pending]
        for i, rec in run(run_sweep_case, tasks, cost=[_cost(c) for c in pending]):
            records[pending[i].index] = rec
            if tick:
                tick(rec["status"] != "ok")


def run_sweep(spec: Any, out_dir: str | Path, *, workers: int | None = None,
              dask: str | None = None, retry_failed: bool = False,
              progress: Progress = None, report: bool = True) -> dict[str, Any]:
    """Run every case of ``spec`` (a :class:`~validation.sweep_spec.SweepSpec` or a path
    to its TOML) into ``out_dir``; finished cases are skipped (resume).

    Parameters
    ----------
    workers : int, optional
        Local worker processes (default: the cores; 1 runs here, one case after another).
    dask : str, optional
        ``"tcp://HOST:PORT"`` of a Dask scheduler, or ``"local:N"`` for a LocalCluster of
        N workers (the ``dask`` extra); the workers must see ``out_dir``.
    retry_failed : bool
        Run again the cases recorded as failed.
    progress : callable, optional
        Takes a line of text; when given, a progress line with ETA shows on stderr.
    report : bool
        Write ``index.html`` (maps and sensitivities) after the table.

    Returns
    -------
    dict
        The sweep document: counts, run time, the table and page paths.

    Notes
    -----
    On Ctrl-C the finished cases stay and the table is written for them before the
    interrupt propagates; run the same call again to resume.
    """
    from analytic._infra.files import atomic_write_bytes
    from validation.jsonio import dumps
    from validation.sweep_spec import SweepSpec, load_sweep_spec

    if not isinstance(spec, SweepSpec):
        spec = load_sweep_spec(spec)
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int)
                                or workers < 1):
        raise InputError("workers", workers, "an integer >= 1")
    if dask is not None:
        from validation.sweep_dask import check_address

        if workers is not None:
            raise InputError("workers", workers, "no `workers` with `dask` (the cluster's "
                             "workers run the cases)")
        check_address(dask)
    out = check_sweep_dir(out_dir, spec)
    t0 = time.perf_counter()
    _remove_stale(out / "cases")
    atomic_write_bytes(out / SWEEP_FILE, (dumps(_sweep_doc(spec)) + "\n").encode())
    records = _finished(out, spec, retry_failed)
    pending = [c for c in spec.cases if c.index not in records]
    skipped = len(records)
    if progress:
        progress(f"sweep: {len(spec.cases)} cases, {skipped} already finished, "
                 f"{len(pending)} to run" + (f" on {dask}" if dask else ""))
    tick = _Progress(len(pending)) if progress else None
    completed = False
    try:
        if pending:
            _run_pending(pending, out, executor(workers, dask), records, tick, progress)
        completed = True
    finally:   # also on Ctrl-C: the table of what finished (the page only when complete)
        files = _write_outputs(out, spec, records, report and completed)
    failed = sum(r["status"] != "ok" for r in records.values())
    return {"out_dir": str(out), "spec_hash": spec.hash, "cases": len(spec.cases),
            "ran": len(records) - skipped, "skipped": skipped, "failed": failed,
            "elapsed_s": time.perf_counter() - t0, "files": files}


def _cost(case: Any) -> float:
    """Relative run time, to start the long cases first (elastic >> rigid; fine steps)."""
    return (1.0 if case.model == "rigid" else 20.0) / case.step_deg


def _write_outputs(out: Path, spec: Any, records: dict[int, dict[str, Any]],
                   report: bool) -> dict[str, str]:
    """The table (always, for what finished) and the report page (a complete sweep)."""
    from validation import sweep_table

    cols = sweep_table.columns(spec.axes)
    table = sweep_table.rows(records, spec.cases, spec.axes)
    files = sweep_table.write_table(out, table, cols, {"spec_hash": spec.hash,
                                                      "axes": list(spec.axes)})
    if report:
        from validation.sweep_report import write_report

        files["index"] = str(write_report(out, spec, table))
    return files


def format_sweep(doc: dict[str, Any]) -> str:
    """Plain-text summary of a sweep document."""
    lines = [f"sweep of {doc['cases']} cases into {doc['out_dir']}: {doc['ran']} run, "
             f"{doc['skipped']} already finished, {doc['failed']} failed "
             f"({doc['elapsed_s']:.1f} s)"]
    lines += [f"  {k} file: {v}" for k, v in doc["files"].items()]
    return "\n".join(lines)

"""Timing of the rigid-ring 720 deg cycle (prints, never asserts).

Run: ``python benchmarks/bench_cycle.py [--profile] [--all-points] [--quick]``. Target
(issue 4): 720 deg at 0.25 deg steps with 200 nodes across the face in <= 5 s; issue 12:
<= 0.5 s. The first lines time the same cycle with the numpy solvers and with the compiled
kernels (``RINGDYN_KERNELS``) in one run, with the difference of their results. The first call in a
process also builds the gas-pressure trace and the Greenwood-Tripp tables (cached); the
best of three later calls is the steady figure. ``--profile`` prints the top of a cProfile.
A per-step SOR-baseline figure (one eq. 37 line solve per load-balance iteration) is
estimated from the measured per-solve times, for the speed-up.
"""

from __future__ import annotations

import argparse
import cProfile
import os
import pstats
import time

import numpy as np

from analytic.ring import Ring
from tribology.cycle import run_cycle
from tribology.params import (
    OPERATING_POINTS,
    Engine,
    GasModel,
    Liner,
    Lubricant,
    OperatingPoint,
    Roughness,
)
from tribology.profile import FaceProfile
from tribology.reynolds import LubricantFluid, solve_reynolds, solve_reynolds_sor

INPUTS = (Ring(), Engine(), GasModel(), Lubricant(), Roughness(), Liner())


def timed(op, backend="auto", **kw):
    os.environ["RINGDYN_KERNELS"] = backend
    t = time.perf_counter()
    r = run_cycle(*INPUTS, op, **kw)
    return time.perf_counter() - t, r


def compare_backends(op, step_deg, n_x, repeat):
    """Best-of times of the numpy and the compiled cycle, and how far their results differ."""
    res = {}
    for backend in ("numpy", "compiled"):
        timed(op, backend, step_deg=step_deg, n_x=n_x)          # compile / warm caches
        runs = [timed(op, backend, step_deg=step_deg, n_x=n_x) for _ in range(repeat)]
        res[backend] = (min(t for t, _ in runs), runs[0][1].summary())
    (tn, sn), (tc, sc) = res["numpy"], res["compiled"]
    rel = {k: abs(sc[k] - sn[k]) / abs(sn[k]) for k in ("power_loss_mean_w", "h_min_min_m")}
    print(f"rigid cycle {op.name}, {step_deg:g} deg, {n_x} nodes: numpy {tn:.3f} s, "
          f"compiled {tc:.3f} s ({tn / tc:.1f}x); mean power {sc['power_loss_mean_w']:.6f} W "
          f"(rel. diff {rel['power_loss_mean_w']:.1e}), min film "
          f"{sc['h_min_min_m'] * 1e6:.6f} um (rel. diff {rel['h_min_min_m']:.1e})")


def sor_estimate(result, n_x=200):
    """Cycle time if every load-balance iteration cost one warm eq. (37) compiled SOR solve."""
    b = INPUTS[0].axial_width_m
    x = np.linspace(-0.5 * b, 0.5 * b, n_x)
    h = 1.3e-6 + FaceProfile().evaluate(x, b)
    kw = dict(dx_m=x[1] - x[0], sliding_speed_m_s=6.0, p_lower_pa=0.0, p_upper_pa=7e5,
              fluid=LubricantFluid.from_lubricant(INPUTS[3], 120.0, 101325.0))
    p0 = solve_reynolds(h, 0.0, **kw).pressure_pa
    solve_reynolds_sor(h * 1.002, 0.0, p_init=p0, backend="compiled", **kw)   # compile
    t = time.perf_counter()
    for _ in range(5):
        solve_reynolds_sor(h * 1.002, 0.0, p_init=p0, backend="compiled", **kw)
    t_sor = (time.perf_counter() - t) / 5
    n_solves = int(np.sum(result.iterations + 1))
    return t_sor, t_sor * n_solves


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--profile", action="store_true")
    ap.add_argument("--all-points", action="store_true")
    ap.add_argument("--quick", action="store_true", help="only the backend comparison")
    args = ap.parse_args()
    op = OperatingPoint(1500.0, 120.0, "full")
    for step, nx in ((0.5, 200), (0.25, 200)):
        compare_backends(op, step, nx, 1 if args.quick else 3)
    if args.quick:
        return
    os.environ["RINGDYN_KERNELS"] = "auto"
    t_first, r = timed(op, step_deg=0.25, n_x=200)
    times = [timed(op, step_deg=0.25, n_x=200)[0] for _ in range(3)]
    s = r.summary()
    print(f"rigid ring, {op.name}, 0.25 deg, 200 nodes: first call {t_first:.2f} s, "
          f"best of 3 {min(times):.2f} s ({r.n_steps} recorded steps, "
          f"{s['cycles_run']} cycle(s) + lead-in, {s['iterations_mean']:.2f} Newton "
          f"iterations/step)")
    print(f"  h_min {s['h_min_min_m'] * 1e6:.3f} um at {s['h_min_min_crank_angle_deg']:g} deg"
          f" .. {s['h_min_max_m'] * 1e6:.3f} um at {s['h_min_max_crank_angle_deg']:g} deg")
    print(f"  power loss mean {s['power_loss_mean_w']:.2f} W (viscous "
          f"{s['viscous_power_mean_w']:.2f}, boundary {s['boundary_power_mean_w']:.2f}), "
          f"peak {s['power_loss_peak_w']:.1f} W at {s['power_loss_peak_crank_angle_deg']:g} deg")
    print(f"  max load residual {s['load_residual_max']:.1e}, periodicity error "
          f"{s['periodicity_error']:.1e}")
    t_sor, t_cyc_sor = sor_estimate(r)
    print(f"  SOR baseline: {t_sor * 1e3:.1f} ms per warm line solve -> ~{t_cyc_sor:.0f} s "
          f"per cycle at the same number of load iterations; "
          f"speed-up ~{t_cyc_sor / min(times):.0f} x")
    for step, nx in ((0.5, 200), (0.25, 400), (1.0, 100)):
        t, rr = timed(op, step_deg=step, n_x=nx)
        print(f"  step {step:g} deg, {nx} nodes: {t:.2f} s, mean power "
              f"{rr.summary()['power_loss_mean_w']:.3f} W")
    if args.all_points:
        for name, p in OPERATING_POINTS.items():
            t, rr = timed(p, step_deg=0.25, n_x=200)
            ss = rr.summary()
            print(f"  {name:18s} {t:5.2f} s  h_min {ss['h_min_min_m'] * 1e6:.3f}-"
                  f"{ss['h_min_max_m'] * 1e6:.3f} um  P mean {ss['power_loss_mean_w']:.1f} W "
                  f"peak {ss['power_loss_peak_w']:.0f} W")
    if args.profile:
        prof = cProfile.Profile()
        prof.enable()
        run_cycle(*INPUTS, op, step_deg=0.25, n_x=200)
        prof.disable()
        pstats.Stats(prof).sort_stats("tottime").print_stats(15)


if __name__ == "__main__":
    main()

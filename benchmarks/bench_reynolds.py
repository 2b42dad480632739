"""Timings of the Reynolds solver against the paper's SOR, both compiled (prints only).

Run: ``python benchmarks/bench_reynolds.py [--quick]``. In one run, for a 200-node line,
a 1000-node line and a 200 x 64 film (cavitating, 120 degC oil, U = 10 m/s): the numpy
semi-smooth Newton, the same Newton compiled (numba, :mod:`tribology._kernels`) and the
paper's projected SOR with the eq. (37) stop compiled with numba
(``solve_reynolds_sor(backend="compiled")``), cold (ramp start) and warm (previous field),
with the ratios against the compiled SOR. Targets (issue 12): 200 nodes <= 0.1 ms and
>= 5x the compiled SOR; 1000 nodes >= 30x; 200 x 64 <= 3 ms and >= 10x. Compilation
happens (or numba's cache loads) before the timings.
"""

from __future__ import annotations

import math
import sys
import time

import numpy as np

from tribology.params import P_ATM_PA, Lubricant
from tribology.profile import FaceProfile
from tribology.reynolds import (
    LubricantFluid,
    solve_reynolds,
    solve_reynolds_sor,
)

B = 1.15e-3
BORE_R = 0.0445


def best_of(fn, repeat: int = 5) -> tuple[float, object]:
    """Best wall time of ``repeat`` calls (s) and the last result."""
    best, out = math.inf, None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def problem(n_x: int = 200, n_y: int = 64, amplitude_m: float = 0.5e-6):
    """Ring film at mid-stroke speed with an in-plane-mode-like radial deformation."""
    x = np.linspace(-0.5 * B, 0.5 * B, n_x)
    s = FaceProfile().evaluate(x, B)
    phi = 2 * np.pi * np.arange(n_y) / n_y
    w = amplitude_m * np.cos(2 * phi)[:, None]       # outward w thins the film
    h = 1.0e-6 + amplitude_m + s[None, :] - w
    fluid = LubricantFluid.from_lubricant(Lubricant(), 120.0, P_ATM_PA)
    kw = dict(dx_m=x[1] - x[0], sliding_speed_m_s=10.0, p_lower_pa=0.0, p_upper_pa=3e5,
              fluid=fluid, dy_m=2 * np.pi * BORE_R / n_y if n_y > 1 else None)
    return h if n_y > 1 else h[0], kw


def _cases(quick: bool):
    sizes = [("200-node line", 200, 1), ("1000-node line", 1000, 1), ("200 x 64 film", 200, 64)]
    return sizes[:1] if quick else sizes


def _row(name, n_x, n_y, repeat):
    """Times (s) and solutions of the three solvers on one problem, cold and warm."""
    h, kw = problem(n_x, n_y)
    ref = solve_reynolds(h, -1e-4, backend="numpy", **kw)
    out = {}
    for label, fn in (
            ("numpy Newton", lambda p0: solve_reynolds(h, -1e-4, p_init=p0, backend="numpy",
                                                       **kw)),
            ("compiled Newton", lambda p0: solve_reynolds(h, -1e-4, p_init=p0,
                                                          backend="compiled", **kw)),
            ("compiled SOR", lambda p0: solve_reynolds_sor(h, -1e-4, p_init=p0,
                                                           backend="compiled", **kw))):
        fn(None)                                         # compile / load the cache
        reps = max(1, repeat // (20 if label == "numpy Newton" and n_y > 1 else 1))
        t_cold, s_cold = best_of(lambda fn=fn: fn(None), reps)
        warm = ref.pressure_pa * 0.99                    # a neighbouring step's field
        t_warm, s_warm = best_of(lambda fn=fn, warm=warm: fn(warm), reps)
        out[label] = (t_cold, s_cold, t_warm, s_warm)
    return ref, out


def main(argv: list[str] | None = None) -> None:
    quick = "--quick" in (sys.argv[1:] if argv is None else argv)
    print("Reynolds solves (Swift-Stieber complementarity), 120 degC oil, U = 10 m/s; "
          "best of repeated calls")
    print(f"{'problem':16s} {'solver':16s} {'cold':>10s} {'warm':>10s} {'iter':>6s} "
          f"{'residual':>9s} {'|dp|/p_max':>10s} {'SOR/this cold':>13s} {'warm':>6s}")
    for name, n_x, n_y in _cases(quick):
        ref, out = _row(name, n_x, n_y, 3 if quick else 30)
        sor_cold, sor_warm = out["compiled SOR"][0], out["compiled SOR"][2]
        for label, (tc, sc, tw, _sw) in out.items():
            dist = np.max(np.abs(sc.pressure_pa - ref.pressure_pa)) / ref.pressure_pa.max()
            print(f"{name:16s} {label:16s} {tc * 1e3:7.3f} ms {tw * 1e3:7.3f} ms "
                  f"{sc.iterations:6d} {sc.residual:9.1e} {dist:10.1e} "
                  f"{sor_cold / tc:12.1f}x {sor_warm / tw:5.1f}x")
    print("SOR stops by eq. (37) at 1e-5 (the paper's rule); its residual column is the true "
          "complementarity residual at that stop, Newton's is its tolerance 1e-10.")


if __name__ == "__main__":
    main()

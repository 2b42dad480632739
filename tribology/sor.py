"""BASELINE: the paper's Reynolds solver, projected Gauss-Seidel with SOR (eqs. 36-37).

Kept for benchmarks and tests (``benchmarks/bench_reynolds.py``, ``tests/test_reynolds.py``)
as the reference the semi-smooth Newton solver of :mod:`tribology.reynolds` is measured
against; same discretisation, same :class:`~tribology.reynolds.ReynoldsSolution`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from analytic._infra.quadrature import trapz_rows
from analytic.errors import ConvergenceError, InputError
from tribology._reynolds_setup import (
    cavitation_pressure,
    check_dy,
    sliding_speed,
    start_field,
    validate_grid,
)
from tribology.fluids import Fluid
from tribology.reynolds import ReynoldsSolution, complementarity_residual


def solve_reynolds_sor(h_m: np.ndarray, dhdt_m_s: np.ndarray | float, *, dx_m: float,
                       sliding_speed_m_s: float | np.ndarray, p_lower_pa: float, p_upper_pa: float,
                       fluid: Fluid, cavitation_pressure_pa: float | None = None,
                       dy_m: float | None = None, periodic_y: bool = True,
                       omega: float | None = None, tol: float = 1e-5,
                       max_sweeps: int = 200000, p_init: np.ndarray | None = None,
                       backend: str = "numpy") -> ReynoldsSolution:
    """BASELINE (paper's method, benchmarks only): projected Gauss-Seidel with SOR.

    Eqs. (36)-(37): each sweep updates every node by Gauss-Seidel, over-relaxes with
    ``omega`` (eq. 36), sets pressures below ``p_cav`` to ``p_cav`` (Swift-Stieber as the
    paper implements it) and stops when
    ``sum |p_new - p_old| / sum |p_new| <= tol`` (eq. 37, ``tol = 1e-5``). Red-black
    ordering (vectorised); rheology updated once per sweep. Same discretisation as
    :func:`~tribology.reynolds.solve_reynolds`. Note (docs/design.md s.5): the stopping
    rule is no accuracy guarantee; ``residual`` reports the true complementarity residual
    at exit.

    Parameters are those of :func:`~tribology.reynolds.solve_reynolds`; ``omega`` defaults
    to the optimal value of the 1-D model problem, ``2 / (1 + sin(pi / (n_x - 1)))``.
    ``backend="compiled"``: the same sweeps compiled with numba
    (:mod:`tribology._kernels`), the fair baseline of the compiled Newton solver in
    ``benchmarks/bench_reynolds.py``; it gives the numpy sweeps' iterates to rounding
    (red-black updates of one colour read only the other colour; with a periodic odd
    ``n_y`` the wrap joins two rows of one colour and the two orders differ).
    """
    h, hd, _ = validate_grid(h_m, dhdt_m_s, dx_m)
    ny, nx = h.shape
    check_dy(ny, dy_m)
    p_lo, p_up = float(p_lower_pa), float(p_upper_pa)
    # the baseline as published: p_cav is not checked against the edge pressures
    p_cav = cavitation_pressure(p_lo, p_up, cavitation_pressure_pa)
    if omega is None:
        omega = 2.0 / (1.0 + math.sin(math.pi / (nx - 1)))
    if not 0.0 < omega < 2.0:
        raise InputError("omega", omega, "> 0 and < 2 (eq. 36)")
    u = sliding_speed(sliding_speed_m_s, ny)
    p = start_field(p_init, (ny, nx), p_lo, p_up)
    np.maximum(p, p_cav, out=p)
    dy2 = dy_m * dy_m if ny > 1 else None
    if backend == "compiled":
        return _compiled_sor(p, h, hd, dx_m, dy_m, u, fluid, periodic_y, p_cav, omega, tol,
                             max_sweeps)
    if backend != "numpy":
        raise InputError("backend", backend, "one of: numpy, compiled")
    ii, jj = np.meshgrid(np.arange(1, nx - 1), np.arange(ny))
    colours = [((ii + jj) % 2) == 0, ((ii + jj) % 2) == 1]
    sweeps = 0
    crit = math.inf
    while sweeps < max_sweeps:
        coef = _Coefficients.at(p, h, hd, fluid, u, dx_m, dy2, periodic_y)
        sum_change = 0.0     # (not sum(): Python >= 3.12 sums floats compensated)
        for colour in colours:
            sum_change += _relax(p, coef, colour, omega, p_cav)
        sweeps += 1
        crit = sum_change / max(float(np.sum(np.abs(p[:, 1:-1]))), 1e-300)
        if crit <= tol:
            break
    resid = complementarity_residual(p, h, hd, dx_m=dx_m, sliding_speed_m_s=u, fluid=fluid,
                                     cavitation_pressure_pa=p_cav, dy_m=dy_m,
                                     periodic_y=periodic_y)
    cav = np.zeros((ny, nx), dtype=bool)
    cav[:, 1:-1] = p[:, 1:-1] <= p_cav
    return ReynoldsSolution(pressure_pa=p, cavitated=cav, load_per_length_n_m=trapz_rows(p, dx_m),
                            dload_dh_m=None, iterations=sweeps, residual=resid,
                            converged=crit <= tol, method="sor-baseline",
                            cavitation_pressure_pa=p_cav,
                            info={"dx_m": dx_m, "dy_m": dy_m, "eq37_criterion": crit,
                                  "omega": omega})


def _compiled_sor(p, h, hd, dx_m, dy_m, u, fluid, periodic_y, p_cav, omega, tol,
                  max_sweeps) -> ReynoldsSolution:
    """The SOR sweeps by the numba kernel (same rule and stop as the numpy sweeps)."""
    from tribology import _kernels

    _kernels.backend("compiled")
    fl = _kernels.fluid_params(fluid)
    if fl is None:
        raise InputError("fluid", type(fluid).__name__,
                         "ConstantFluid or LubricantFluid for the compiled SOR")
    ny = h.shape[0]
    uu = np.full(ny, u) if np.ndim(u) == 0 else _kernels.writable(u)
    dy2 = float(dy_m) ** 2 if ny > 1 else 0.0
    status, sweeps, crit, resid = _kernels.kernel("sor")(
        p, _kernels.writable(h), _kernels.writable(np.broadcast_to(hd, h.shape)),
        float(dx_m), dy2, uu, fl, bool(periodic_y), float(p_cav), float(omega), float(tol),
        int(max_sweeps))
    if status != 0:
        raise ConvergenceError("pressure below the Roelands limit of eq. (34)",
                               {"sweeps": int(sweeps)})
    cav = np.zeros(p.shape, dtype=bool)
    cav[:, 1:-1] = p[:, 1:-1] <= p_cav
    return ReynoldsSolution(pressure_pa=p, cavitated=cav,
                            load_per_length_n_m=trapz_rows(p, dx_m), dload_dh_m=None,
                            iterations=int(sweeps), residual=float(resid),
                            converged=crit <= tol, method="sor-baseline",
                            cavitation_pressure_pa=p_cav,
                            info={"dx_m": dx_m, "dy_m": dy_m, "eq37_criterion": float(crit),
                                  "omega": omega, "backend": "compiled"})


@dataclass(frozen=True)
class _Coefficients:
    """Five-point stencil of eq. (31) at one sweep's rheology (faces w/e in x, s/n in y)."""

    dx2: float
    dy2: float | None
    kw: np.ndarray
    ke: np.ndarray
    ks: np.ndarray | None
    kn: np.ndarray | None
    src: np.ndarray         # Couette and squeeze terms
    diag: np.ndarray

    @classmethod
    def at(cls, p, h, hd, fluid, u, dx_m, dy2, periodic_y) -> _Coefficients:
        """Coefficients with ``rho, eta`` evaluated at the pressure ``p`` (once per sweep)."""
        dx2 = dx_m * dx_m
        rho, _, eta, _ = fluid.properties(p)
        k = rho * h**3 / eta
        kf = 0.5 * (k[:, 1:] + k[:, :-1])
        kw, ke = kf[:, :-1], kf[:, 1:]
        ux = 3.0 * u / dx_m if np.ndim(u) == 0 else 3.0 * u[:, None] / dx_m
        src = ux * (rho[:, 2:] * h[:, 2:] - rho[:, :-2] * h[:, :-2]) \
            + 12.0 * rho[:, 1:-1] * hd[:, 1:-1]
        diag = (kw + ke) / dx2
        ks = kn = None
        if dy2 is not None:
            ki = k[:, 1:-1]
            ks = 0.5 * (ki + np.roll(ki, 1, axis=0))
            kn = 0.5 * (ki + np.roll(ki, -1, axis=0))
            if not periodic_y:
                ks[0] = 0.0
                kn[-1] = 0.0
            diag = diag + (ks + kn) / dy2
        return cls(dx2, dy2, kw, ke, ks, kn, src, diag)


def _relax(p: np.ndarray, coef: _Coefficients, colour: np.ndarray, omega: float,
           p_cav: float) -> float:
    """Over-relaxed, projected Gauss-Seidel update of one colour in place (eq. 36).

    Returns ``sum |p_new - p_old|`` over the updated nodes (eq. 37's numerator).
    """
    pi = p[:, 1:-1]
    nb = (coef.kw * p[:, :-2] + coef.ke * p[:, 2:]) / coef.dx2
    if coef.dy2 is not None:
        nb = nb + (coef.ks * np.roll(pi, 1, axis=0) + coef.kn * np.roll(pi, -1, axis=0)) \
            / coef.dy2
    p_gs = (nb - coef.src) / coef.diag
    new = np.maximum((1.0 - omega) * pi + omega * p_gs, p_cav)
    change = float(np.sum(np.abs(new - pi)[colour]))
    pi[colour] = new[colour]
    return change

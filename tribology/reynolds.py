"""Reynolds equation of the ring-liner film with Swift-Stieber cavitation (eqs. 31, 38).

Equation (31) in the ring frame (the ring face at rest, the liner sliding at ``U``)::

    d/dx(rho h^3/eta dp/dx) + d/dy(rho h^3/eta dp/dy) = 12 (u_av d(rho h)/dx + rho dh/dt)

* ``x``: axial across the face-width, from the lower (crankcase) edge to the upper
  (combustion-side) edge, i.e. + toward the combustion chamber; ``y = R phi``
  circumferential.
* ``U``: **liner velocity relative to the ring**, + in +x; for the stationary liner
  ``U = -V_piston``. One moving surface: ``u_av = U / 2``.
* ``dh/dt``: squeeze velocity of the film (per node; ``dh_m/dt`` for the rigid ring
  plus ``-dw/dt`` of an elastic ring). The compressibility part ``h d rho/dt`` of the
  squeeze term is neglected (``rho`` changes < 1 % over the cycle's pressures).
* Boundary conditions: ``p = p_lower`` at the lower edge (crankcase pressure),
  ``p = p_upper`` at the upper edge (cylinder pressure); which one is the inlet follows
  from the sign of ``U``. In ``y`` the film is periodic (closed fitted ring) or, with
  ``periodic_y=False``, ``dp/dy = 0`` at the two ends.
* Cavitation (Swift-Stieber) as a **complementarity problem**: ``p >= p_cav``,
  ``L(p) >= 0`` and ``(p - p_cav) L(p) = 0`` with
  ``L(p) = -div(rho h^3/eta grad p) + 6 U d(rho h)/dx + 12 rho dh/dt``; at the rupture
  boundary ``p = p_cav`` and ``grad p = 0`` follow. This is *not* clipping a full-film
  solution (Gumbel, available as ``cavitation="gumbel"`` only to show the difference,
  docs/design.md s.5).

Discretisation: conservative second-order finite differences on a uniform node grid
(face coefficients ``k_{i+1/2} = (k_i + k_{i+1})/2``, ``k = rho h^3/eta``; central
differences of ``rho h``). Solver: semi-smooth Newton / primal-dual active set on
``min(p - p_cav, L(p)/c) = 0`` with the exact Jacobian (pressure-dependent ``rho, eta``
included), warm-started from a previous pressure field (and so from its cavitation set).
Each Newton step is one tridiagonal solve per circumferential line (LAPACK ``gtsv``,
O(n)); all lines are solved in one call. The weak circumferential coupling (cells
thousands of times longer in ``y`` than in ``x``) is handled by line-relaxation of the
Newton system, with a sparse direct solve (SuperLU) as the fallback, so the true 2-D
problem is solved. With no variation in ``y`` the 2-D problem is a set of identical lines:
pass a 1-D film to solve one line.

The paper's own method, Gauss-Seidel with over-relaxation and the eq. (37) stopping rule,
is :func:`tribology.sor.solve_reynolds_sor` (baseline for benchmarks only).

Layout: this module is the line/film solver; the fluids are in :mod:`tribology.fluids`,
the finite-difference system and Newton kernel in :mod:`tribology._reynolds_fd`, the load
balance in :mod:`tribology.balance` and the SOR baseline in :mod:`tribology.sor`. All their
public names stay importable from here as well.
"""

from __future__ import annotations

import importlib
import math
from dataclasses import dataclass, field
from functools import partial
from typing import Any

import numpy as np

from analytic._infra.quadrature import trapz_rows
from analytic.errors import ConvergenceError, InputError
from tribology import _kernels
from tribology._reynolds_fd import Newton, active_set, damped, linear_rtol, pressure_scale_pa
from tribology._reynolds_fd import System as _System  # re-exported (tests import it)
from tribology._reynolds_setup import (
    CoarseGrid,
    cavitation_pressure,
    check_dy,
    sliding_speed,
    start_field,
    validate_grid,
)
from tribology.fluids import ConstantFluid, Fluid, LubricantFluid  # noqa: F401  re-exported

CAVITATION_MODELS = ("swift-stieber", "none", "gumbel")
LINEAR_SOLVERS = ("auto", "lines", "direct")


@dataclass
class ReynoldsSolution:
    """Pressure field and convergence record of one Reynolds solve.

    Attributes
    ----------
    pressure_pa : ndarray, shape (n_y, n_x)
        Nodal pressure in the solver datum (Pa), edges included.
    cavitated : ndarray of bool, shape (n_y, n_x)
        Nodes held at the cavitation pressure (edges False).
    load_per_length_n_m : ndarray, shape (n_y,)
        ``W_h = integral p dx`` per unit circumferential length at each station (N/m),
        eq. (38), trapezoidal rule.
    dload_dh_m : ndarray, shape (n_y,) or None
        ``d W_h / d h_m`` per station (N/m^2) for a uniform film shift (with the squeeze
        derivative ``dhdot_dh`` given to the solver); None unless requested.
    iterations : int
        Newton (or SOR sweep) iterations.
    residual : float
        Final complementarity residual ``max |min(p - p_cav, L(p)/c)|`` relative to the
        pressure scale (for SOR: the same measure, evaluated after stopping).
    converged : bool
    method : str
    info : dict
        Extra diagnostics (linear-solver iterations, eq. 37 value for SOR, ...).
    """

    pressure_pa: np.ndarray
    cavitated: np.ndarray
    load_per_length_n_m: np.ndarray
    dload_dh_m: np.ndarray | None
    iterations: int
    residual: float
    converged: bool
    method: str
    cavitation_pressure_pa: float
    info: dict = field(default_factory=dict)

    @property
    def load_total_n(self) -> float:
        """Sum over stations of ``W_h dy`` when ``dy`` was given, else the line load (N)."""
        dy = self.info.get("dy_m")
        return float(np.sum(self.load_per_length_n_m) * (dy if dy else 1.0))



def solve_reynolds(h_m: np.ndarray, dhdt_m_s: np.ndarray | float, *, dx_m: float,
                   sliding_speed_m_s: float | np.ndarray, p_lower_pa: float, p_upper_pa: float,
                   fluid: Fluid, cavitation_pressure_pa: float | None = None,
                   cavitation: str = "swift-stieber", dy_m: float | None = None,
                   periodic_y: bool = True, p_init: np.ndarray | None = None,
                   dhdot_dh_s_inv: float | np.ndarray | None = None, tol: float = 1e-10,
                   max_iter: int = 60, linear_solver: str = "auto",
                   backend: str | None = None) -> ReynoldsSolution:
    """Solve eq. (31) with Swift-Stieber cavitation by semi-smooth Newton.

    Parameters
    ----------
    h_m : ndarray, shape (n_x,) or (n_y, n_x)
        Film thickness at the nodes (m), > 0; ``x`` from the lower (crankcase) edge to the
        upper edge, uniform spacing ``dx_m``; rows are circumferential stations.
    dhdt_m_s : float or ndarray
        Squeeze velocity ``dh/dt`` at the nodes (m/s), broadcast to ``h_m``.
    dx_m : float
        Axial node spacing (m).
    sliding_speed_m_s : float or ndarray, shape (n_y,)
        ``U``, liner velocity relative to the ring, + toward the combustion chamber (m/s):
        one for the film or one per circumferential line (station), entering that line's
        Couette term ``6 U_j d(rho h)/dx``. A scalar and an array of equal values give
        bit-identical results.
    p_lower_pa, p_upper_pa : float
        Edge pressures in the solver datum (Pa): crankcase side, combustion side.
    fluid : Fluid
        Rheology (:class:`ConstantFluid`, :class:`LubricantFluid`).
    cavitation_pressure_pa : float, optional
        ``p_cav`` in the solver datum; default the lower of the two edge pressures. Must
        not exceed either edge pressure.
    cavitation : str
        ``"swift-stieber"`` (complementarity), ``"none"`` (full film) or ``"gumbel"``
        (full film clipped afterwards: NOT Swift-Stieber, for comparison only).
    dy_m : float, optional
        Circumferential spacing (m), needed when ``n_y > 1``.
    periodic_y : bool
        Periodic in ``y`` (closed ring, stations ``j dy``) or closed ends: the stations
        are then cell centres and no lubricant crosses the end faces half a spacing
        beyond the first and last station (``dp/dy = 0`` there).
    p_init : ndarray, optional
        Warm start (e.g. the previous step's field); its cavitated nodes seed the
        active set.
    dhdot_dh_s_inv : float or ndarray, optional
        ``d(dh/dt)/dh_m`` (1/s), e.g. ``1/dt`` for implicit Euler; if given, the solution
        carries ``dload_dh_m`` (one extra linear solve).
    tol : float
        Relative complementarity residual to stop at.
    max_iter : int
        Newton iteration limit (ConvergenceError beyond).
    linear_solver : str
        2-D only: ``"lines"`` (line relaxation), ``"direct"`` (SuperLU) or ``"auto"``.
    backend : str, optional
        ``"compiled"`` (numba kernels, :mod:`tribology._kernels`), ``"numpy"`` or
        ``"auto"`` (compiled where possible); default ``$RINGDYN_KERNELS`` or numpy. Same
        discretisation and complementarity solution to ``tol`` (docs/kernels.md).

    Returns
    -------
    ReynoldsSolution
    """
    h, hd, _ = validate_grid(h_m, dhdt_m_s, dx_m)
    _check_choice("cavitation", cavitation, CAVITATION_MODELS)
    _check_choice("linear_solver", linear_solver, LINEAR_SOLVERS)
    check_dy(h.shape[0], dy_m)
    p_lo, p_up = float(p_lower_pa), float(p_upper_pa)
    p_cav = cavitation_pressure(p_lo, p_up, cavitation_pressure_pa)
    # the arguments of the nested (coarse) and restarted (cold) solves
    kw = dict(dx_m=dx_m, sliding_speed_m_s=sliding_speed(sliding_speed_m_s, h.shape[0]),
              p_lower_pa=p_lo,
              p_upper_pa=p_up, fluid=fluid, cavitation_pressure_pa=p_cav,
              cavitation=cavitation, dy_m=dy_m, periodic_y=periodic_y, max_iter=max_iter,
              linear_solver=linear_solver)
    dh = None if dhdot_dh_s_inv is None else np.broadcast_to(
        np.asarray(dhdot_dh_s_inv, float), h.shape)[:, 1:-1]
    kw["backend"] = _kernels.backend(backend)
    fast = _compiled(h, hd, p_init, dh, tol, kw)
    if fast is not None:
        return fast
    sysm = _System(h, hd, dx_m, dy_m, kw["sliding_speed_m_s"], fluid, periodic_y)
    p = _starting_pressure(h, hd, p_init, tol, kw)
    it, resid, last, lin_iters = _newton_iterations(
        sysm, p, p_lo, p_up, p_cav, cavitation == "swift-stieber", dh, tol=tol,
        max_iter=max_iter, linear_solver=linear_solver)
    if not resid <= tol:
        if p_init is not None and cavitation == "swift-stieber":
            # a warm start far from the new cavitation set (one node per active-set
            # step): restart cold with the nested iteration
            return solve_reynolds(h, hd, p_init=None, dhdot_dh_s_inv=dhdot_dh_s_inv,
                                  tol=tol, **kw)
        raise ConvergenceError("Reynolds semi-smooth Newton did not converge",
                               {"iteration": it, "residual": resid})
    return _solution(p, last, it, resid, lin_iters, dh, kw)


def _compiled(h: np.ndarray, hd: np.ndarray, p_init: np.ndarray | None,
              dh: np.ndarray | None, tol: float, kw: dict) -> ReynoldsSolution | None:
    """The solve by the compiled kernels, or None where the numpy path must do it.

    None: backend ``"numpy"``, SuperLU requested, a fluid without compiled rheology, or
    a kernel that reports it cannot finish (singular pivot, slow line relaxation, failed
    line search or non-convergence: the numpy path then decides, raising its errors).
    """
    fl = None if kw["backend"] == "numpy" else _kernels.fluid_params(kw["fluid"])
    if fl is None or kw["linear_solver"] == "direct" or not _kernels.available():
        return None
    ny, nx = h.shape
    p_lo, p_up, p_cav = kw["p_lower_pa"], kw["p_upper_pa"], kw["cavitation_pressure_pa"]
    project = kw["cavitation"] == "swift-stieber"
    u = kw["sliding_speed_m_s"]
    args = dict(dx_m=kw["dx_m"], dy_m=kw["dy_m"], periodic_y=kw["periodic_y"],
                u=np.full(ny, u) if np.ndim(u) == 0 else _kernels.writable(u),
                fl=fl, p_lower_pa=p_lo, p_upper_pa=p_up, p_cav=p_cav, project=project,
                dh=dh, tol=tol, max_iter=kw["max_iter"])
    hd = np.broadcast_to(hd, h.shape)
    cold = p_init is None
    p = np.empty((ny, nx)) if cold else start_field(p_init, (ny, nx), p_lo, p_up)
    if project and not cold:
        np.maximum(p, p_cav, out=p)
    res = _kernels.solve_lines(h, hd, p, cold=cold, **args)
    if res[0] == 1 and not cold and project:
        # the warm start far from the new cavitation set: restart cold (nested)
        p = np.empty((ny, nx))
        res = _kernels.solve_lines(h, hd, p, cold=True, **args)
    status, it, resid, active, lin_iters, dload, _levels = res
    if status != 0:
        return None
    cav = _cavitated_nodes(p, active, kw["cavitation"], p_cav)
    return ReynoldsSolution(pressure_pa=p, cavitated=cav,
                            load_per_length_n_m=trapz_rows(p, kw["dx_m"]), dload_dh_m=dload,
                            iterations=it, residual=resid, converged=True,
                            method="semi-smooth-newton", cavitation_pressure_pa=p_cav,
                            info={"dx_m": kw["dx_m"], "dy_m": kw["dy_m"],
                                  "linear_iterations": lin_iters,
                                  "cavitation": kw["cavitation"], "backend": "compiled"})


def _check_choice(name: str, value: str, choices: tuple[str, ...]) -> None:
    if value not in choices:
        raise InputError(name, value, "one of: " + ", ".join(choices))


def _starting_pressure(h: np.ndarray, hd: np.ndarray, p_init: np.ndarray | None,
                       tol: float, kw: dict) -> np.ndarray:
    """First iterate (Pa): the warm start, the nested-iteration cold start or the ramp.

    The nested iteration (Swift-Stieber cold starts on fine grids, see
    :class:`~tribology._reynolds_setup.CoarseGrid`) solves on a grid half as fine first.
    """
    ny, nx = h.shape
    p_start = p_init
    swift_stieber = kw["cavitation"] == "swift-stieber"
    if p_init is None and swift_stieber and CoarseGrid.pays_off(nx):
        grid = CoarseGrid.of(nx)
        coarse = solve_reynolds(grid.restrict(h), grid.restrict(hd),
                                **{**kw, "dx_m": grid.dx_m(kw["dx_m"])}, tol=max(tol, 1e-8))
        p_start = grid.prolong(coarse.pressure_pa)
    p = start_field(p_start, (ny, nx), kw["p_lower_pa"], kw["p_upper_pa"])
    if swift_stieber:
        np.maximum(p, kw["cavitation_pressure_pa"], out=p)
    return p


@dataclass(frozen=True)
class _Iterate:
    """Residual, Jacobian and active set of eq. (31) at one Newton iterate."""

    f: np.ndarray           # L(p) on the interior nodes
    jac: dict               # System.eval's Jacobian diagonals
    active: np.ndarray      # interior nodes held at p_cav
    merit: float            # max |min(p - p_cav, L/c)| (Pa), unscaled


def _evaluate(sysm: _System, p: np.ndarray, p_cav: float, project: bool,
              dh: np.ndarray | None) -> _Iterate:
    f, c, jac = sysm.eval(p, want_jac=True, dhdot_dh=dh)
    if project:
        _gap, act, m = active_set(f, c, p[:, 1:-1], p_cav)
    else:
        act = np.zeros(f.shape, dtype=bool)
        m = float(np.abs(f / c).max())
    return _Iterate(f, jac, act, m)


def _try_step(sysm, p, p_cav, project, dh, base, step, lam):
    """The iterate at ``p = base + lam step`` on the interior nodes (``p`` updated)."""
    p[:, 1:-1] = base + lam * step
    return _evaluate(sysm, p, p_cav, project, dh)


def _newton_iterations(sysm: _System, p: np.ndarray, p_lo: float, p_up: float,
                       p_cav: float, project: bool, dh: np.ndarray | None, *, tol: float,
                       max_iter: int, linear_solver: str
                       ) -> tuple[int, float, _Iterate, int]:
    """Semi-smooth Newton on ``min(p - p_cav, L(p)/c) = 0``, updating ``p`` in place.

    Returns ``(iterations, relative residual, last iterate, linear iterations)``; stops
    at ``tol`` or ``max_iter`` (the caller decides what non-convergence means).
    """
    p_int = p[:, 1:-1]          # view
    it = lin_iters = 0
    cur = _evaluate(sysm, p, p_cav, project, dh)
    while True:
        resid = cur.merit / pressure_scale_pa(p_lo, p_up, p_cav, p_int)
        if resid <= tol or it >= max_iter:
            return it, resid, cur, lin_iters
        newton = Newton(cur.jac, cur.active, linear_solver)
        rhs = np.where(cur.active, p_cav - p_int, -cur.f)
        step = newton.solve(rhs, rtol=linear_rtol(resid))
        lin_iters += newton.lin_iters
        attempt = partial(_try_step, sysm, p, p_cav, project, dh, p_int.copy(), step)
        trial, _lam = damped(attempt, partial(_finite_merit_within, 10.0 * cur.merit))
        if trial is None:
            raise ConvergenceError("Reynolds Newton line search failed",
                                   {"iteration": it, "residual": resid})
        cur = trial
        it += 1


def _finite_merit_within(limit: float, trial: _Iterate) -> bool:
    return math.isfinite(trial.merit) and trial.merit <= limit


def _solution(p: np.ndarray, last: _Iterate, it: int, resid: float, lin_iters: int,
              dh: np.ndarray | None, kw: dict) -> ReynoldsSolution:
    """The converged solve as a :class:`ReynoldsSolution` (load sensitivity if ``dh``)."""
    dx_m, cavitation, p_cav = kw["dx_m"], kw["cavitation"], kw["cavitation_pressure_pa"]
    dload = None
    if dh is not None:
        dload, n_lin = _load_sensitivity(last, kw["linear_solver"], dx_m)
        lin_iters += n_lin
    cav = _cavitated_nodes(p, last.active, cavitation, p_cav)
    load = trapz_rows(p, dx_m)
    return ReynoldsSolution(pressure_pa=p, cavitated=cav, load_per_length_n_m=load,
                            dload_dh_m=dload, iterations=it, residual=resid, converged=True,
                            method="semi-smooth-newton", cavitation_pressure_pa=p_cav,
                            info={"dx_m": dx_m, "dy_m": kw["dy_m"],
                                  "linear_iterations": lin_iters, "cavitation": cavitation,
                                  "backend": "numpy"})


def _load_sensitivity(last: _Iterate, linear_solver: str,
                      dx_m: float) -> tuple[np.ndarray, int]:
    """``d W_h / d h_m`` per station (N/m^2) at the converged iterate, and linear iterations."""
    newton = Newton(last.jac, last.active, linear_solver)
    sens = newton.solve(np.where(last.active, 0.0, -last.jac["fh"]))
    return dx_m * np.sum(sens, axis=1), newton.lin_iters   # dp/dh_m is 0 at the edges


def _cavitated_nodes(p: np.ndarray, active: np.ndarray, cavitation: str,
                     p_cav: float) -> np.ndarray:
    """Cavitated-node mask (edges False); Gumbel clips ``p`` to ``p_cav`` in place."""
    cav = np.zeros(p.shape, dtype=bool)
    if cavitation == "swift-stieber":
        cav[:, 1:-1] = active
    if cavitation == "gumbel":
        cav[:, 1:-1] = p[:, 1:-1] < p_cav
        np.maximum(p, p_cav, out=p)
    return cav


def cavitation_interval(x_m: np.ndarray, pressure_pa: np.ndarray, cavitated: np.ndarray,
                        cavitation_pressure_pa: float) -> tuple[float, float] | None:
    """Sub-grid free boundaries ``(x_start, x_end)`` of the first cavitated run of a line.

    Near a Swift-Stieber free boundary ``p - p_cav ~ K (x - x_b)^2``, so ``sqrt(p - p_cav)``
    of the two nearest full-film nodes is extrapolated linearly to zero. An end that
    reaches the edge of the face is returned as the edge node. None without cavitation.
    """
    x = np.asarray(x_m, float)
    p = np.asarray(pressure_pa, float).ravel() - float(cavitation_pressure_pa)
    cav = np.asarray(cavitated, bool).ravel()
    idx = np.nonzero(cav)[0]
    if idx.size == 0:
        return None
    i0 = int(idx[0])
    i1 = i0
    while i1 + 1 < cav.size and cav[i1 + 1]:
        i1 += 1

    def extrap(a, b):           # a adjacent to the cavity, b one further
        ra, rb = math.sqrt(max(p[a], 0.0)), math.sqrt(max(p[b], 0.0))
        if rb <= ra:
            return x[a]
        return x[a] - ra * (x[b] - x[a]) / (rb - ra)

    xs = extrap(i0 - 1, i0 - 2) if i0 >= 2 else x[max(i0 - 1, 0)]
    xe = extrap(i1 + 1, i1 + 2) if i1 + 2 < x.size else x[min(i1 + 1, x.size - 1)]
    return float(xs), float(xe)



def complementarity_residual(p_pa: np.ndarray, h_m: np.ndarray, dhdt_m_s, *, dx_m: float,
                             sliding_speed_m_s: float | np.ndarray, fluid: Fluid,
                             cavitation_pressure_pa: float, dy_m: float | None = None,
                             periodic_y: bool = True) -> float:
    """Relative complementarity residual of a given pressure field (any solver)."""
    h, hd, _ = validate_grid(h_m, dhdt_m_s, dx_m)
    p = np.atleast_2d(np.asarray(p_pa, dtype=float))
    u = sliding_speed(sliding_speed_m_s, h.shape[0])
    sysm = _System(h, hd, dx_m, dy_m, u, fluid, periodic_y)
    f, c, _ = sysm.eval(p, want_jac=False)
    pc = float(cavitation_pressure_pa)
    gap = p[:, 1:-1] - pc
    scale = max(abs(p[0, 0] - pc), abs(p[0, -1] - pc), float(np.max(gap)), 1e-30)
    return float(np.max(np.abs(np.minimum(gap, f / c)))) / scale



# --------------------------------------------------------------------------- re-exports
#: Names that moved to the load-balance and SOR modules, importable from here as before.
#: Resolved on first use (PEP 562): those modules import this one, so importing them
#: here at load time would be circular.
_MOVED = {"AsperityModel": "tribology.balance", "BalanceSolution": "tribology.balance",
          "solve_balance": "tribology.balance", "solve_reynolds_sor": "tribology.sor"}


def __getattr__(name: str) -> Any:
    if name in _MOVED:
        return getattr(importlib.import_module(_MOVED[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*globals(), *_MOVED])

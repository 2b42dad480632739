"""Radial load balance of the ring film: ``W_h + W_a = W_target`` (eqs. 38-39).

:func:`solve_balance` finds the film offset ``h_m`` (and the pressure field) that carries
a radial load per unit circumferential length, optionally with an implicit-Euler squeeze
term and an asperity contact model. First a coupled semi-smooth Newton in
``(p, log h_min)``; if that does not converge, a safeguarded Newton-bisection in
``log h_min`` around full Reynolds solves (:func:`tribology.reynolds.solve_reynolds`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial

import numpy as np

from analytic._infra.quadrature import mean_trapz_rows, trapz_rows
from analytic.errors import ConvergenceError, InputError
from tribology import _kernels
from tribology._reynolds_fd import (
    Newton,
    System,
    active_set,
    damped,
    linear_rtol,
    pressure_scale_pa,
)
from tribology._reynolds_setup import (
    CoarseGrid,
    cavitation_pressure,
    sliding_speed,
    start_field,
)
from tribology.fluids import Fluid
from tribology.reynolds import ReynoldsSolution, solve_reynolds

#: Asperity model: local film h (m) -> (p_a in Pa, dp_a/dh in Pa/m), e.g. Greenwood-Tripp.
AsperityModel = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]


@dataclass
class BalanceSolution:
    """Film in radial equilibrium: ``W_h + W_a = W_target`` (per unit length).

    Attributes
    ----------
    reynolds : ReynoldsSolution
        Pressure field at the converged film.
    h_m_m : float
        Film offset ``h_m`` (m); the film is ``h = h_m + profile``.
    hydrodynamic_load_n_m, asperity_load_n_m, target_load_n_m : float
        Station-averaged loads per unit circumferential length (N/m).
    residual : float
        ``|W_h + W_a - W_target| / load_scale`` at exit.
    iterations : int
        Newton iterations (monolithic) or outer root-finding iterations (bracketed).
    method : str
        ``"newton"`` (coupled semi-smooth Newton in ``(p, log h)``) or ``"bracketed"``
        (safeguarded Newton-bisection in ``log h`` around full Reynolds solves).
    """

    reynolds: ReynoldsSolution
    h_m_m: float
    hydrodynamic_load_n_m: float
    asperity_load_n_m: float
    target_load_n_m: float
    residual: float
    iterations: int
    method: str
    asperity_pressure_pa: np.ndarray | None = None


def _asperity_loads(asperity, lumped, hm, h, m_min_rows, dx, width):
    """Station-averaged W_a and dW_a/dh_m (N/m, N/m^2) and the local p_a (or None)."""
    if asperity is None:
        return 0.0, 0.0, None
    if lumped:
        pa, dpa = asperity(hm + m_min_rows)       # per-station minimum film
        return float(np.mean(pa)) * width, float(np.mean(dpa)) * width, None
    pa, dpa = asperity(h)
    return mean_trapz_rows(pa, dx), mean_trapz_rows(dpa, dx), pa


def solve_balance(profile_m: np.ndarray, *, target_load_n_m: float, h_m_guess_m: float,
                  dx_m: float, sliding_speed_m_s: float | np.ndarray, p_lower_pa: float,
                  p_upper_pa: float, fluid: Fluid, h_m_prev_m: float | None = None,
                  dt_s: float | None = None, extra_dhdt_m_s: np.ndarray | float = 0.0,
                  asperity: AsperityModel | None = None, asperity_lumped: bool = False,
                  cavitation_pressure_pa: float | None = None, dy_m: float | None = None,
                  periodic_y: bool = True, p_init: np.ndarray | None = None,
                  load_tol: float = 1e-9, tol: float = 1e-10, max_iter: int = 30,
                  linear_solver: str = "auto", load_scale_n_m: float | None = None,
                  backend: str | None = None) -> BalanceSolution:
    """Find ``h_m`` (and ``p``) so that ``W_h + W_a = W_target`` (radial equilibrium).

    The film is ``h = h_m + profile`` (``profile = s(x) - w(y)``, w outward). With
    ``dt_s`` the squeeze term is implicit Euler: ``dh/dt = (h_m - h_m_prev)/dt +
    extra_dhdt`` (``extra_dhdt = -dw/dt`` of an elastic ring). First a coupled
    semi-smooth Newton in ``(p, log h_min)`` (one bordered tridiagonal solve per
    iteration, two right-hand sides); if it does not converge in ``max_iter``, a
    safeguarded Newton-bisection in ``log h_min`` (bracket expanded by factors of 2) around
    full Reynolds solves, which cannot fail while ``W`` is monotone in ``h_m``.

    Parameters
    ----------
    profile_m : ndarray, shape (n_x,) or (n_y, n_x)
        ``s(x) - w`` at the nodes (m).
    sliding_speed_m_s : float or ndarray, shape (n_y,)
        ``U`` (m/s), one for the film or one per station (line), as in
        :func:`~tribology.reynolds.solve_reynolds`.
    target_load_n_m : float
        Radial load per unit circumferential length to carry (N/m), station average.
    h_m_guess_m : float
        Starting ``h_m`` (m), e.g. the previous step's.
    asperity : callable, optional
        ``h -> (p_a, dp_a/dh)``; None for a purely hydrodynamic film.
    asperity_lumped : bool
        Apply the asperity model once at each station's minimum film over the whole
        face-width (eq. 39 as printed) instead of locally across the face (default,
        docs/design.md s.5 (i)).
    load_tol : float
        Relative load residual to reach (``<= 1e-6`` required by the cycle).
    load_scale_n_m : float, optional
        Scale of the relative load residual; default ``|target_load_n_m|``.
    backend : str, optional
        ``"compiled"``, ``"numpy"`` or ``"auto"`` (default ``$RINGDYN_KERNELS`` or numpy):
        the residual, Jacobian and line solves of the coupled Newton by the numba kernels
        (:mod:`tribology._kernels`), same iteration and solution to ``tol``.

    Other parameters are those of :func:`~tribology.reynolds.solve_reynolds`.

    Returns
    -------
    BalanceSolution
    """
    n_y = np.atleast_2d(np.asarray(profile_m)).shape[0]
    film = _Film.build(profile_m, dx_m=dx_m, h_m_prev_m=h_m_prev_m, dt_s=dt_s,
                       extra_dhdt_m_s=extra_dhdt_m_s, asperity=asperity,
                       asperity_lumped=asperity_lumped, target_load_n_m=target_load_n_m,
                       load_scale_n_m=load_scale_n_m, reynolds_kw=dict(
                           dx_m=dx_m,
                           sliding_speed_m_s=sliding_speed(sliding_speed_m_s, n_y),
                           p_lower_pa=p_lower_pa, p_upper_pa=p_upper_pa, fluid=fluid,
                           cavitation_pressure_pa=cavitation_pressure_pa, dy_m=dy_m,
                           periodic_y=periodic_y, linear_solver=linear_solver,
                           backend=_kernels.backend(backend)))
    hm = float(h_m_guess_m)
    if not hm + film.m_min > 0:
        hm = 1e-6 - film.m_min
    if p_init is None:
        hm, p_init = _cold_start(film, hm, load_tol=load_tol, tol=tol, max_iter=max_iter)
    p_lo, p_up = float(p_lower_pa), float(p_upper_pa)
    p = start_field(p_init, film.profile_m.shape, p_lo, p_up)
    p_cav = cavitation_pressure(p_lo, p_up, cavitation_pressure_pa)
    np.maximum(p, p_cav, out=p)
    done, hm, it = _CoupledNewton(film, p, p_cav).run(hm, tol=tol, load_tol=load_tol,
                                                      max_iter=max_iter)
    if done is not None:
        return done
    return _balance_bracketed(film, hm, load_tol=load_tol, tol=tol, it0=it)


@dataclass(frozen=True)
class _Film:
    """Fixed data of one load balance: face profile, squeeze law, asperities, load."""

    profile_m: np.ndarray           # s(x) - w, shape (n_y, n_x)
    dx_m: float
    m_min_rows: np.ndarray          # minimum of the profile at each station (m)
    m_min: float                    # its minimum over the film (m)
    h_m_prev_m: float | None
    dt_s: float | None
    inv_dt_s_inv: float             # 1/dt, 0 for a steady balance
    extra_dhdt_m_s: np.ndarray      # broadcast to the profile
    asperity: AsperityModel | None
    asperity_lumped: bool
    target_load_n_m: float
    load_scale_n_m: float
    reynolds_kw: dict               # keywords of every Reynolds solve of the balance

    @classmethod
    def build(cls, profile_m, *, dx_m, h_m_prev_m, dt_s, extra_dhdt_m_s, asperity,
              asperity_lumped, target_load_n_m, load_scale_n_m, reynolds_kw) -> _Film:
        """Checked and broadcast inputs of :func:`solve_balance`."""
        prof = np.atleast_2d(np.asarray(profile_m, dtype=float))
        m_min_rows = prof.min(axis=1)
        inv_dt = 0.0 if dt_s is None else 1.0 / float(dt_s)
        if dt_s is not None and h_m_prev_m is None:
            raise InputError("h_m_prev_m", h_m_prev_m, "a film (m) when dt_s is given")
        extra = np.broadcast_to(np.asarray(extra_dhdt_m_s, float), prof.shape)
        target = float(target_load_n_m)
        scale = float(load_scale_n_m) if load_scale_n_m else max(abs(target), 1e-300)
        return cls(prof, dx_m, m_min_rows, float(m_min_rows.min()), h_m_prev_m, dt_s,
                   inv_dt, extra, asperity, asperity_lumped, target, scale, reynolds_kw)

    def squeeze_m_s(self, hm: float) -> np.ndarray:
        """``dh/dt`` (m/s) at film offset ``hm``: implicit Euler plus the extra term."""
        if self.dt_s is None:
            return self.extra_dhdt_m_s
        return (hm - self.h_m_prev_m) * self.inv_dt_s_inv + self.extra_dhdt_m_s

    def asperity_loads(self, hm: float, h: np.ndarray | None = None):
        """``(W_a, dW_a/dh_m, p_a)`` at film offset ``hm`` (see :func:`_asperity_loads`)."""
        width = self.dx_m * (self.profile_m.shape[1] - 1)
        return _asperity_loads(self.asperity, self.asperity_lumped, hm,
                               self.profile_m + hm if h is None else h, self.m_min_rows,
                               self.dx_m, width)


def _cold_start(film: _Film, hm: float, *, load_tol: float, tol: float,
                max_iter: int) -> tuple[float, np.ndarray]:
    """Film offset (m) and pressure (Pa) to start the coupled Newton from, without p_init.

    Nested iteration as in :func:`~tribology.reynolds.solve_reynolds` (the free boundary
    moves one node per active-set step, so converge on a grid half as fine first), or one
    Reynolds solve at ``hm`` on coarse grids.
    """
    kw = film.reynolds_kw
    nx = film.profile_m.shape[1]
    if not CoarseGrid.pays_off(nx):
        return hm, solve_reynolds(film.profile_m + hm, film.squeeze_m_s(hm), tol=tol,
                                  **kw).pressure_pa
    grid = CoarseGrid.of(nx)
    coarse = solve_balance(
        grid.restrict(film.profile_m), **{**kw, "dx_m": grid.dx_m(film.dx_m)},
        target_load_n_m=film.target_load_n_m, h_m_guess_m=hm, h_m_prev_m=film.h_m_prev_m,
        dt_s=film.dt_s, extra_dhdt_m_s=grid.restrict(film.extra_dhdt_m_s),
        asperity=film.asperity, asperity_lumped=film.asperity_lumped,
        load_tol=max(load_tol, 1e-6), tol=max(tol, 1e-9), max_iter=max_iter,
        load_scale_n_m=film.load_scale_n_m)
    return coarse.h_m_m, grid.prolong(coarse.reynolds.pressure_pa)


@dataclass(frozen=True)
class _BalanceTrial:
    """The coupled system at one iterate ``(p, h_m)`` of :class:`_CoupledNewton`."""

    h_m_m: float
    f: np.ndarray                   # L(p) on the interior nodes
    jac: dict                       # System.eval's Jacobian, with the h_m column "fh"
    gap: np.ndarray                 # p - p_cav on the interior nodes (Pa)
    active: np.ndarray              # interior nodes held at p_cav
    pressure_residual: float        # relative complementarity residual
    hydrodynamic_load_n_m: float    # W_h, station average
    asperity_load_n_m: float        # W_a, station average
    dasperity_load_dh_n_m2: float   # dW_a/dh_m
    asperity_pressure_pa: np.ndarray | None
    load_error_n_m: float           # W_h + W_a - W_target
    load_residual: float            # |W_h + W_a - W_target| / load scale

    @property
    def merit(self) -> float:
        return max(self.pressure_residual, self.load_residual)


class _CoupledNewton:
    """Semi-smooth Newton in ``(p, log h_min)`` on a pressure field updated in place.

    One bordered tridiagonal solve per iteration with two right-hand sides: the pressure
    step at fixed ``h_m`` and the pressure response to ``h_m``.
    """

    def __init__(self, film: _Film, p: np.ndarray, p_cav: float) -> None:
        kw = film.reynolds_kw
        self.film, self.p, self.p_cav = film, p, p_cav
        self.p_int = p[:, 1:-1]
        self.p_edges = (float(kw["p_lower_pa"]), float(kw["p_upper_pa"]))
        ny, nx = p.shape
        self.dhd = np.full((ny, nx - 2), film.inv_dt_s_inv)
        self.rhs = np.empty((ny, nx - 2, 2))
        self.fast = _Compiled.of(film, p.shape)

    def _residual(self, h: np.ndarray, hm: float):
        """``(L(p), Jacobian, gap, active set, relative residual)`` at film ``h``."""
        film, kw, p, p_int = self.film, self.film.reynolds_kw, self.p, self.p_int
        if self.fast is not None:
            return self.fast.evaluate(p, h, film.squeeze_m_s(hm), self.dhd, self.p_cav,
                                      self.p_edges)
        sysm = System(h, film.squeeze_m_s(hm), film.dx_m, kw["dy_m"],
                      kw["sliding_speed_m_s"], kw["fluid"], kw["periodic_y"])
        f, c, jac = sysm.eval(p, want_jac=True, dhdot_dh=self.dhd)
        gap, active, m = active_set(f, c, p_int, self.p_cav)
        return f, jac, gap, active, m / pressure_scale_pa(*self.p_edges, self.p_cav, p_int)

    def evaluate(self, hm: float) -> _BalanceTrial:
        film, p = self.film, self.p
        h = film.profile_m + hm
        f, jac, gap, active, resid_p = self._residual(h, hm)
        wh = mean_trapz_rows(p, film.dx_m)
        wa, dwa, pa = film.asperity_loads(hm, h)
        g = wh + wa - film.target_load_n_m
        return _BalanceTrial(hm, f, jac, gap, active, resid_p, wh, wa, dwa, pa, g,
                             abs(g) / film.load_scale_n_m)

    def run(self, hm: float, *, tol: float, load_tol: float,
            max_iter: int) -> tuple[BalanceSolution | None, float, int]:
        """``(solution or None, h_m reached, iterations)``; None: fall back to bracketing."""
        cur = self.evaluate(hm)
        for it in range(max_iter + 1):
            if cur.pressure_residual <= tol and cur.load_residual <= load_tol:
                return self._solution(cur, it), cur.h_m_m, it
            if it == max_iter:
                break
            trial, hm = self._step(cur)
            if trial is None:
                break
            cur = trial
        return None, hm, it

    def _step(self, cur: _BalanceTrial) -> tuple[_BalanceTrial | None, float]:
        """Damped Newton step from ``cur``: the new iterate (None: failed) and its ``h_m``."""
        film, rhs, ny = self.film, self.rhs, self.p.shape[0]
        rhs[..., 0] = np.where(cur.active, -cur.gap, -cur.f)
        rhs[..., 1] = np.where(cur.active, 0.0, cur.jac["fh"])
        y = None if self.fast is None else self.fast.solve(cur.jac, cur.active, rhs,
                                                          linear_rtol(cur.merit))
        if y is None:
            newton = Newton(cur.jac, cur.active, film.reynolds_kw["linear_solver"])
            y = newton.solve(rhs, rtol=linear_rtol(cur.merit))
        wy1 = film.dx_m * float(y[..., 0].sum()) / ny
        wy2 = film.dx_m * float(y[..., 1].sum()) / ny
        denom = cur.dasperity_load_dh_n_m2 - wy2      # d(W_h + W_a)/dh_m < 0
        if not (denom < 0 and math.isfinite(denom)):
            return None, cur.h_m_m
        hmin = cur.h_m_m + film.m_min
        du = max(-1.0, min(1.0, (-cur.load_error_n_m - wy1) / denom / hmin))  # in log h_min
        trial, lam = damped(partial(self._attempt, self.p_int.copy(), cur.h_m_m, hmin, du, y),
                            partial(_merit_within, 10.0 * cur.merit))
        return trial, self._offset(hmin, du, lam)

    def _offset(self, hmin: float, du: float, lam: float) -> float:
        """``h_m`` (m) after the step ``lam du`` in ``log h_min``."""
        return hmin * math.exp(lam * du) - self.film.m_min

    def _attempt(self, base_p, base_hm, hmin, du, y, lam) -> _BalanceTrial:
        hm = self._offset(hmin, du, lam)
        self.p_int[...] = base_p + lam * y[..., 0] - y[..., 1] * (hm - base_hm)
        return self.evaluate(hm)

    def _solution(self, cur: _BalanceTrial, it: int) -> BalanceSolution:
        film, p = self.film, self.p
        cav = np.zeros(p.shape, dtype=bool)
        cav[:, 1:-1] = cur.active
        rs = ReynoldsSolution(pressure_pa=p, cavitated=cav,
                              load_per_length_n_m=trapz_rows(p, film.dx_m), dload_dh_m=None,
                              iterations=it, residual=cur.pressure_residual, converged=True,
                              method="semi-smooth-newton", cavitation_pressure_pa=self.p_cav,
                              info={"dx_m": film.dx_m, "dy_m": film.reynolds_kw["dy_m"],
                                    "cavitation": "swift-stieber"})
        return BalanceSolution(rs, cur.h_m_m, cur.hydrodynamic_load_n_m,
                               cur.asperity_load_n_m, film.target_load_n_m,
                               cur.load_residual, it, "newton", cur.asperity_pressure_pa)


class _Compiled:
    """The coupled Newton's residual, Jacobian and line solves by the numba kernels."""

    def __init__(self, film: _Film, fl: np.ndarray, shape: tuple[int, int]) -> None:
        kw = film.reynolds_kw
        ny, nx = shape
        u = kw["sliding_speed_m_s"]
        self.ux = 3.0 * (np.full(ny, u) if np.ndim(u) == 0 else np.asarray(u, float)) \
            / film.dx_m
        self.dx2 = film.dx_m * film.dx_m
        self.dy2 = float(kw["dy_m"]) ** 2 if (ny > 1 and kw["dy_m"]) else 0.0
        self.periodic, self.fl = bool(kw["periodic_y"]), fl
        self.nodal = np.empty((7, ny, nx))
        self.k = {name: _kernels.kernel(name) for name in
                  ("evaluate", "active_merit", "pressure_scale", "factor", "linear_solve")}

    @classmethod
    def of(cls, film: _Film, shape: tuple[int, int]) -> _Compiled | None:
        """The compiled evaluator of ``film``, None where the numpy path must be used."""
        kw = film.reynolds_kw
        if kw["backend"] == "numpy" or kw["linear_solver"] == "direct":
            return None
        fl = _kernels.fluid_params(kw["fluid"])
        if fl is None or not _kernels.available():
            return None
        return cls(film, fl, shape)

    def evaluate(self, p, h, hd, dhd, p_cav, edges):
        """As the numpy branch of :meth:`_CoupledNewton._residual` (same formulas)."""
        ny, nx = p.shape
        inner = np.zeros((8, ny, nx - 2))
        hd = _kernels.writable(np.broadcast_to(hd, h.shape))
        if not self.k["evaluate"](p, _kernels.writable(h), hd, self.dx2, self.dy2,
                                  self.ux, self.periodic, self.fl, self.nodal, inner, True,
                                  True, dhd):
            raise ConvergenceError("pressure below the Roelands limit of eq. (34)",
                                   {"min_pressure_pa": float(np.min(p))})
        active = np.empty((ny, nx - 2), dtype=bool)
        merit = self.k["active_merit"](p, inner, p_cav, True, active)
        resid = merit / self.k["pressure_scale"](p, edges[0], edges[1], p_cav)
        jac = {"lo": inner[2], "d": inner[3], "up": inner[4], "fh": inner[7],
               "inner": inner}
        if self.dy2 > 0.0:
            jac.update(s=inner[5], n=inner[6])
        return inner[0], jac, p[:, 1:-1] - p_cav, active, resid

    def solve(self, jac, active, rhs, rtol):
        """Both right-hand sides of the bordered step, or None (LAPACK / SuperLU then)."""
        inner = jac["inner"]
        ny, n = active.shape
        cp, inv_w = np.empty((ny, n)), np.empty((ny, n))
        if not self.k["factor"](inner, active, cp, inv_w):
            return None
        y = np.empty_like(rhs)
        for col in range(rhs.shape[2]):
            out = np.empty((ny, n))
            if self.k["linear_solve"](inner, active, cp, inv_w,
                                      _kernels.writable(rhs[..., col]), out,
                                      self.dy2 > 0.0, rtol) < 0:
                return None
            y[..., col] = out
        return y


def _merit_within(limit: float, trial: _BalanceTrial) -> bool:
    return trial.merit <= limit


# --------------------------------------------------------------------------- bracketed
@dataclass(frozen=True)
class _LoadTrial:
    """One full Reynolds solve of the bracketed balance at ``u = log(h_m + min profile)``."""

    load_error_n_m: float           # g = W_h + W_a - W_target
    dload_du_n_m: float             # dg/du
    reynolds: ReynoldsSolution
    hydrodynamic_load_n_m: float
    asperity_load_n_m: float
    asperity_pressure_pa: np.ndarray | None


class _Bracketing:
    """Reynolds solves of the bracketed balance, each warm-started from the previous."""

    def __init__(self, film: _Film, *, tol: float, load_tol: float, it0: int) -> None:
        self.film, self.tol, self.load_tol, self.it0 = film, tol, load_tol, it0
        self.p = None           # first solve cold (nested): p0 failed the coupled Newton
        self.n = 0

    def solve(self, u: float) -> _LoadTrial:
        film = self.film
        hm = math.exp(u) - film.m_min
        sol = solve_reynolds(film.profile_m + hm, film.squeeze_m_s(hm), p_init=self.p,
                             tol=min(self.tol, 0.01 * self.load_tol),
                             dhdot_dh_s_inv=film.inv_dt_s_inv, **film.reynolds_kw)
        self.p = sol.pressure_pa
        self.n += 1
        wa, dwa, pa = film.asperity_loads(hm)
        wh = float(np.mean(sol.load_per_length_n_m))
        dwh = float(np.mean(sol.dload_dh_m))
        g = wh + wa - film.target_load_n_m
        return _LoadTrial(g, (dwh + dwa) * math.exp(u), sol, wh, wa, pa)

    def relative(self, g: float) -> float:
        return abs(g) / self.film.load_scale_n_m

    def solution(self, trial: _LoadTrial, u: float, g: float) -> BalanceSolution:
        """The balance at ``u`` with load error ``g``, carrying ``trial``'s fields."""
        return BalanceSolution(trial.reynolds, math.exp(u) - self.film.m_min,
                               trial.hydrodynamic_load_n_m, trial.asperity_load_n_m,
                               self.film.target_load_n_m, self.relative(g),
                               self.it0 + self.n, "bracketed", trial.asperity_pressure_pa)


def _balance_bracketed(film: _Film, hm0: float, *, load_tol: float, tol: float,
                       it0: int) -> BalanceSolution:
    """Safeguarded Newton-bisection on ``u = log(h_m + min profile)``."""
    solves = _Bracketing(film, tol=tol, load_tol=load_tol, it0=it0)
    ua, ub, done = _bracket(solves, math.log(hm0 + film.m_min))
    if done is not None:
        return done
    return _refine(solves, ua, ub)


def _bracket(solves: _Bracketing, u: float) -> tuple[float, float, BalanceSolution | None]:
    """Expand ``[ua, ub]`` by factors of 2 until ``g(ua) > 0 > g(ub)`` (W falls with h).

    Returns the bracket, or a solution when an end already balances the load.
    """
    g = solves.solve(u).load_error_n_m
    best = solves.relative(g)       # of the start, for the error messages
    ua = ub = u
    ga = gb = g
    step = math.log(2.0)
    u_lo, u_hi = math.log(1e-10), math.log(1e-2)   # films between 0.1 nm and 10 mm
    for _ in range(80):
        if ga > 0 and gb < 0:
            return ua, ub, None
        if not u_lo < (ua if g <= 0 else ub) < u_hi:
            raise ConvergenceError("no film thickness balances the load (bracketing left "
                                   "0.1 nm - 10 mm)", {"iteration": solves.n,
                                                      "residual": best})
        if g > 0:
            ub = ua + step
            last = solves.solve(ub)
            gb = last.load_error_n_m
            if gb > 0:
                ua, ga = ub, gb
        else:
            ua = ub - step
            last = solves.solve(ua)
            ga = last.load_error_n_m
            if ga < 0:
                ub, gb = ua, ga
        step *= 2.0
        if solves.relative(ga) <= solves.load_tol:
            return ua, ub, solves.solution(last, ua, ga)
    raise ConvergenceError("no film thickness balances the load (bracketing failed)",
                           {"iteration": solves.n, "residual": best})


def _refine(solves: _Bracketing, ua: float, ub: float) -> BalanceSolution:
    """Newton steps in ``u`` kept inside the bracket, else bisection."""
    u = 0.5 * (ua + ub)
    for _ in range(200):
        trial = solves.solve(u)
        g, dg = trial.load_error_n_m, trial.dload_du_n_m
        if solves.relative(g) <= solves.load_tol:
            return solves.solution(trial, u, g)
        if g > 0:
            ua = u
        else:
            ub = u
        un = u - g / dg if dg < 0 else 0.5 * (ua + ub)
        u = un if ua < un < ub else 0.5 * (ua + ub)
        if ub - ua < 1e-15:
            break
    raise ConvergenceError("load balance did not converge",
                           {"iteration": solves.n, "residual": solves.relative(g)})

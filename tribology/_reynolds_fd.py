"""Finite-difference Reynolds system and the semi-smooth Newton kernel (private).

Shared by :func:`tribology.reynolds.solve_reynolds`, :func:`tribology.balance.solve_balance`
and :func:`tribology.reynolds.complementarity_residual`; not a public API. The residual
``F = L(p)`` of eq. (31) and its exact Jacobian on the interior nodes (:class:`System`),
the linear algebra of one active-set Newton step (:class:`Newton`, over :class:`Tridiag`),
and the small pieces both Newton loops share: the Swift-Stieber active set and merit,
the pressure scale of the relative residual, the inner linear tolerance and the step
damping.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TypeVar

import numpy as np
import scipy.sparse as sp
from scipy.linalg import lapack
from scipy.sparse.linalg import splu

from analytic.errors import ConvergenceError

T = TypeVar("T")


class System:
    """Residual ``F = L(p)`` and its Jacobian on interior nodes (n_y, n_x - 2).

    ``u``: the sliding speed, a float or one per line (shape ``(n_y,)``).
    """

    __slots__ = ("dx2", "dy2", "fluid", "h", "h3", "hd", "ny", "periodic", "ux", "x3")

    def __init__(self, h, hd, dx, dy, u, fluid, periodic):
        self.h, self.hd, self.fluid = h, hd, fluid
        self.h3 = h * h * h
        self.dx2 = dx * dx
        # 6 U / (2 dx); a per-line U (n_y,) becomes a column that scales each line
        self.ux = 3.0 * u / dx if np.ndim(u) == 0 else 3.0 * np.asarray(u)[:, None] / dx
        self.ny = h.shape[0]
        self.dy2 = (dy * dy) if (self.ny > 1 and dy) else None
        self.periodic = periodic

    def eval(self, p, want_jac=True, dhdot_dh=None):
        rho, drho, eta, deta = self.fluid.properties(p)
        inv_eta = 1.0 / eta
        g = rho * inv_eta
        h, h3 = self.h, self.h3
        k = g * h3
        kf = 0.5 * (k[:, 1:] + k[:, :-1])          # faces i+1/2, (ny, nx-1)
        dp = p[:, 1:] - p[:, :-1]
        flux = kf * dp
        m = rho * h
        rho_i = rho[:, 1:-1]
        f = (-(flux[:, 1:] - flux[:, :-1]) / self.dx2 + self.ux * (m[:, 2:] - m[:, :-2])
             + 12.0 * rho_i * self.hd[:, 1:-1])
        if self.dy2 is not None:
            _ky, dpy, kfy_s, kfy_n = self._y_parts(k, p)
            f -= (kfy_n * dpy[1] - kfy_s * dpy[0]) / self.dy2
        c = (kf[:, 1:] + kf[:, :-1]) / self.dx2       # positive scaling of the rows
        if not want_jac:
            return f, c, None
        dg = (drho - g * deta) * inv_eta
        kp = dg * h3
        dpl, dpr = dp[:, :-1], dp[:, 1:]              # p_i - p_{i-1}, p_{i+1} - p_i
        kp_i = kp[:, 1:-1]
        a_lo = -(kf[:, :-1] - 0.5 * kp[:, :-2] * dpl) / self.dx2
        a_up = -(kf[:, 1:] + 0.5 * kp[:, 2:] * dpr) / self.dx2
        a_d = (kf[:, 1:] + kf[:, :-1] - 0.5 * kp_i * (dpr - dpl)) / self.dx2
        mp = drho * h
        a_lo = a_lo - self.ux * mp[:, :-2]
        a_up = a_up + self.ux * mp[:, 2:]
        a_d = a_d + 12.0 * drho[:, 1:-1] * self.hd[:, 1:-1]
        jac = {"lo": a_lo, "d": a_d, "up": a_up}
        if self.dy2 is not None:
            kpi = kp[:, 1:-1]
            dps, dpn = dpy
            if not self.periodic:
                dps, dpn = dps.copy(), dpn.copy()
                dps[0] = 0.0
                dpn[-1] = 0.0
            jac["s"] = -(kfy_s - 0.5 * self._shift(kpi, 1) * dps) / self.dy2
            jac["n"] = -(kfy_n + 0.5 * self._shift(kpi, -1) * dpn) / self.dy2
            jac["d"] = a_d + (kfy_n + kfy_s - 0.5 * kpi * (dpn - dps)) / self.dy2
            c = c + (kfy_n + kfy_s) / self.dy2
        if dhdot_dh is not None:
            kh = 3.0 * g * h * h
            khf = 0.5 * (kh[:, 1:] + kh[:, :-1])
            fh = (-(khf[:, 1:] * dpr - khf[:, :-1] * dpl) / self.dx2
                  + self.ux * (rho[:, 2:] - rho[:, :-2]) + 12.0 * rho_i * dhdot_dh)
            if self.dy2 is not None:
                khs, khn = self._faces_y(kh[:, 1:-1])
                fh -= (khn * dpy[1] - khs * dpy[0]) / self.dy2
            jac["fh"] = fh
        return f, c, jac

    @staticmethod
    def _shift(a, s):
        """``a[j - s]`` along y (periodic; end faces are zeroed by ``_faces_y``)."""
        return roll_y(a, s)

    def _faces_y(self, a):
        """``(a_j + a_{j-1})/2, (a_j + a_{j+1})/2``; zero-flux end faces if not periodic."""
        s = 0.5 * (a + roll_y(a, 1))
        n = 0.5 * (a + roll_y(a, -1))
        if not self.periodic:
            s[0] = 0.0
            n[-1] = 0.0
        return s, n

    def _y_parts(self, k, p):
        ki, pi = k[:, 1:-1], p[:, 1:-1]
        kfy_s, kfy_n = self._faces_y(ki)
        dps = pi - roll_y(pi, 1)
        dpn = roll_y(pi, -1) - pi
        return ki, (dps, dpn), kfy_s, kfy_n


class Tridiag:
    """LU factors (LAPACK gttrf) of all lines at once; solves many right-hand sides."""

    __slots__ = ("f", "shape")

    def __init__(self, lo, d, up):
        ny, n = d.shape
        self.shape = (ny, n)
        if ny == 1:
            dl, du, dd = lo[0, 1:], up[0, :-1], d[0]
        else:
            lo = lo.copy()
            up = up.copy()
            lo[:, 0] = 0.0      # no coupling between the last node of a line and the next
            up[:, -1] = 0.0
            dl, du, dd = lo.ravel()[1:], up.ravel()[:-1], d.ravel()
        dl, dd, du, du2, ipiv, info = lapack.dgttrf(dl, dd, du)
        if info != 0:
            raise ConvergenceError("singular tridiagonal Reynolds system",
                                   {"lapack_info": int(info)})
        self.f = (dl, dd, du, du2, ipiv)

    def solve(self, rhs):
        """``rhs`` of shape (ny, n) or (ny, n, k)."""
        ny, n = self.shape
        x, _info = lapack.dgttrs(*self.f, rhs.reshape(ny * n, -1))
        return x.reshape(rhs.shape)


def roll_y(a, s):
    """``a[j - s]`` along axis 0, periodic (cheaper than np.roll for s = +-1)."""
    if s == 1:
        return np.concatenate((a[-1:], a[:-1]))
    return np.concatenate((a[1:], a[:1]))


class Newton:
    """Linear algebra of one semi-smooth Newton step (active rows = identity rows).

    1-D (or uncoupled lines): one tridiagonal factorisation. 2-D: block (line)
    relaxation ``T x_{k+1} = b - Y x_k`` with the x-tridiagonal part ``T`` factorised
    once; the y-coupling ``Y`` is weak on ring films (cells ~10^3 times longer in y than
    in x, contraction ~ (dx/dy)^2 k_y/k_x), and when it is not (contraction > 0.3 per
    sweep) the full sparse system is factorised by SuperLU instead.
    """

    def __init__(self, jac, active, linear_solver):
        free = ~active
        self.lo = np.where(free, jac["lo"], 0.0)
        self.up = np.where(free, jac["up"], 0.0)
        self.d = np.where(free, jac["d"], 1.0)
        self.s = np.where(free, jac["s"], 0.0) if "s" in jac else None
        self.n = np.where(free, jac["n"], 0.0) if "n" in jac else None
        self.linear_solver = linear_solver
        self.lin_iters = 0
        self._t = None
        self._lu = None
        if self.s is None or linear_solver != "direct":
            self._t = Tridiag(self.lo, self.d, self.up)

    def _ymul(self, x):
        # end-face coefficients are zero when not periodic, so the wrap is harmless
        if x.ndim == 3:
            return self.s[..., None] * roll_y(x, 1) + self.n[..., None] * roll_y(x, -1)
        return self.s * roll_y(x, 1) + self.n * roll_y(x, -1)

    def solve(self, rhs, rtol=1e-13):
        """Solve ``J x = rhs`` to relative accuracy ``rtol`` (rhs (ny, n) or (ny, n, k))."""
        if self.s is None:
            return self._t.solve(rhs)
        if self._lu is None and self.linear_solver != "direct":
            x = self._t.solve(rhs)
            scale = np.max(np.abs(x)) + 1e-300
            prev = math.inf
            for it in range(1, 80):
                x_new = self._t.solve(rhs - self._ymul(x))
                change = np.max(np.abs(x_new - x)) / scale
                x = x_new
                self.lin_iters += 1
                if change < rtol:
                    return x
                if it >= 2 and change > 0.3 * prev and self.linear_solver == "auto":
                    break  # strong y-coupling: block relaxation too slow, go direct
                prev = change
            if self.linear_solver == "lines":
                raise ConvergenceError("line relaxation of the 2-D Reynolds system stalled",
                                       {"iterations": it, "change": float(change)})
        return self._direct(rhs)

    def _direct(self, rhs):
        ny, n = self.d.shape
        size = ny * n
        if self._lu is None:
            idx = np.arange(size).reshape(ny, n)
            rows = [idx.ravel(), idx[:, 1:].ravel(), idx[:, :-1].ravel(),
                    idx.ravel(), idx.ravel()]
            cols = [idx.ravel(), idx[:, :-1].ravel(), idx[:, 1:].ravel(),
                    roll_y(idx, 1).ravel(), roll_y(idx, -1).ravel()]
            vals = [self.d.ravel(), self.lo[:, 1:].ravel(), self.up[:, :-1].ravel(),
                    self.s.ravel(), self.n.ravel()]
            a = sp.csc_matrix((np.concatenate(vals),
                               (np.concatenate(rows), np.concatenate(cols))),
                              shape=(size, size))
            self._lu = splu(a)
        self.lin_iters += 1
        return self._lu.solve(rhs.reshape(size, -1)).reshape(rhs.shape)


# --------------------------------------------------------------------------- Newton pieces
def active_set(f: np.ndarray, c: np.ndarray, p_int: np.ndarray,
               p_cav: float) -> tuple[np.ndarray, np.ndarray, float]:
    """Swift-Stieber active set of ``min(p - p_cav, L(p)/c) = 0`` on the interior nodes.

    Returns ``(gap, active, merit)``: ``gap = p - p_cav`` (Pa), the nodes held at
    ``p_cav`` (``gap <= L/c``) and ``max |min(gap, L/c)|`` (Pa, not yet scaled).
    """
    gap = p_int - p_cav
    fc = f / c
    active = gap <= fc
    return gap, active, float(np.abs(np.where(active, gap, fc)).max())


def pressure_scale_pa(p_lower_pa: float, p_upper_pa: float, p_cav: float,
                      p_int: np.ndarray) -> float:
    """Scale of the relative complementarity residual: the largest ``|p - p_cav|`` (Pa)."""
    edge_scale = max(abs(p_lower_pa - p_cav), abs(p_upper_pa - p_cav))
    return max(edge_scale, float(p_int.max()) - p_cav, 1e-30)


def linear_rtol(residual: float) -> float:
    """Inner (line relaxation) tolerance for a Newton step at relative ``residual``."""
    return max(1e-13, min(1e-4, 0.1 * residual))


def damped(attempt: Callable[[float], T], accept: Callable[[T], bool],
           halvings: int = 30) -> tuple[T | None, float]:
    """First accepted trial of a Newton step shortened by ``lam = 1, 1/2, 1/4, ...``.

    Damping only against divergence (e.g. overshoot into the exponential viscosity): the
    active-set iteration itself need not decrease the merit monotonically. A trial that
    raises ConvergenceError is rejected. Returns ``(trial, lam)``, ``trial`` None when
    all ``halvings`` were rejected (``lam`` is then the last one tried).
    """
    lam = 1.0
    for i in range(halvings):
        try:
            trial = attempt(lam)
            if accept(trial):
                return trial, lam
        except ConvergenceError:
            pass
        if i + 1 < halvings:
            lam *= 0.5
    return None, lam

"""Film stations on the ring arc, modal projection of station loads, modal blocks.

The liner film is solved at ``N`` circumferential stations ``phi_j`` (midpoints of ``N``
equal arcs of ``[0, alpha]``). Station loads drive the modes through eq. (17),
``Q_n = integral (f_w W_n + f_u U_n) R dphi``, integrated exactly against the spline of
each mode shape (:class:`StationQuadrature`). A :class:`ModalBlock` holds the modes of one
plane that the dynamics uses, sampled at the stations, with their projection matrices.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from analytic.errors import InputError
from analytic.modal_basis import ModalBasis


def station_grid(alpha_rad: float, n_stations: int) -> np.ndarray:
    """Midpoints of ``n`` equal arcs of ``[0, alpha]`` (rad): the film stations.

    With equal weights ``R alpha / n`` they are the midpoint rule, the same weights the
    load balance's station mean uses, so balance and modal projection are consistent.
    """
    if not (isinstance(n_stations, int) and n_stations >= 1):
        raise InputError("n_stations", n_stations, "an integer >= 1")
    if not (math.isfinite(alpha_rad) and alpha_rad > 0):
        raise InputError("alpha_rad", alpha_rad, "> 0")
    return (np.arange(n_stations) + 0.5) * (alpha_rad / n_stations)


def modal_forces(shapes: np.ndarray, line_load: np.ndarray, weight_m: float) -> np.ndarray:
    """``Q_n = sum_j shape_n(phi_j) f(phi_j) w`` (eq. 17 by the midpoint rule), N/sqrt(kg).

    Parameters
    ----------
    shapes : ndarray, shape (n_modes, n_stations)
        One displacement component of the modes at the stations (m/sqrt(kg)).
    line_load : ndarray, shape (n_stations,) or (..., n_stations)
        The matching load component per unit length (N/m).
    weight_m : float
        Station length ``R alpha / n`` (m).
    """
    return (np.asarray(line_load, float) * weight_m) @ np.asarray(shapes, float).T


class StationQuadrature:
    """Exact integrals of station loads against mode shapes (eq. 17 on the ring arc).

    A station load is the piecewise-linear interpolant of its station values (constant
    beyond the outermost stations); a mode shape is the cubic spline through its samples
    on the basis grid (what :meth:`ModalBasis.resample` interpolates). Their product is a
    piecewise polynomial of degree 4 between the union of both grids' points, integrated
    exactly by 3-point Gauss-Legendre on every piece. So the modal forces do not depend on
    the grid a basis is sampled on (beyond the spline's own interpolation error), and a
    uniform load is integrated as exactly as the mode shapes allow (a station-midpoint
    sum would leave an ``O(dphi^2)`` error, which the large gas and groove loads would turn
    into micrometres of spurious warping).

    Parameters
    ----------
    phi_basis_rad : ndarray
        The basis grid ``[0, alpha]``.
    phi_stations_rad : ndarray
        Station angles (increasing, inside ``[0, alpha]``).
    radius_m : float
        Centroid radius ``R`` (the measure is ``R dphi``).
    """

    def __init__(self, phi_basis_rad: np.ndarray, phi_stations_rad: np.ndarray,
                 radius_m: float) -> None:
        self.phi_b = np.asarray(phi_basis_rad, dtype=float)
        self.phi_s = np.asarray(phi_stations_rad, dtype=float)
        knots = np.unique(np.concatenate((self.phi_b, self.phi_s)))
        xg, wg = np.polynomial.legendre.leggauss(3)
        lo, hi = knots[:-1], knots[1:]
        half = 0.5 * (hi - lo)
        self.phi_g = ((lo + hi)[:, None] * 0.5 + half[:, None] * xg[None, :]).ravel()
        self.w_g = (half[:, None] * wg[None, :]).ravel() * radius_m
        ns = self.phi_s.size
        hat = np.zeros((self.phi_g.size, ns))
        if ns == 1:
            hat[:, 0] = 1.0
        else:
            j = np.clip(np.searchsorted(self.phi_s, self.phi_g) - 1, 0, ns - 2)
            t = np.clip((self.phi_g - self.phi_s[j]) / (self.phi_s[j + 1] - self.phi_s[j]),
                        0.0, 1.0)
            rows = np.arange(self.phi_g.size)
            hat[rows, j] = 1.0 - t
            hat[rows, j + 1] += t
        self.hat = hat

    def values(self, shapes: np.ndarray) -> np.ndarray:
        """Spline of ``shapes`` (n, n_basis) at the Gauss points, (n, n_gauss)."""
        from scipy.interpolate import CubicSpline

        a = np.atleast_2d(np.asarray(shapes, dtype=float))
        if a.shape[0] == 0:
            return np.zeros((0, self.phi_g.size))
        return CubicSpline(self.phi_b, a, axis=1)(self.phi_g)

    def projection(self, shapes: np.ndarray) -> np.ndarray:
        """``P`` (n, n_stations): modal forces ``Q = P f`` of station line loads ``f``."""
        return (self.values(shapes) * self.w_g) @ self.hat

    @property
    def length_m(self) -> float:
        return float(np.sum(self.w_g))


def static_deflection(basis: ModalBasis, *, fw: np.ndarray | None = None,
                      fu: np.ndarray | None = None, fv: np.ndarray | None = None,
                      torque: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """Static elastic response ``sum_n Q_n / omega_n^2 (shape_n)`` over the elastic modes.

    Loads are given on the basis grid (piecewise linear between its points) and
    integrated exactly against the spline of each shape (:class:`StationQuadrature`). The
    rigid-body part of the load accelerates the free ring and is not a deflection
    (inertia relief); it is excluded. Returns the fields ``u_m, beta_rad, w_m, v_m``.
    """
    el = basis.elastic()
    quad = StationQuadrature(el.phi_rad, el.phi_rad, el.radius_m)
    q = 0.0
    for load, shape in ((fu, el.u_m), (fw, el.w_m), (fv, el.v_m), (torque, el.beta_rad)):
        if load is not None:
            f = np.broadcast_to(np.asarray(load, float), el.phi_rad.shape)
            q = q + quad.projection(shape) @ f
    amp = np.asarray(q) / el.omega_rad_s**2
    return {k: amp @ getattr(el, k) for k in ("u_m", "beta_rad", "w_m", "v_m")}


# ------------------------------------------------------------------------ modal blocks
@dataclass(frozen=True)
class ModalBlock:
    """Modes of one plane used by the dynamics, sampled at the stations.

    Shapes are mass-normalised (m/sqrt(kg), rad/sqrt(kg)); ``pw``/``pu`` turn station line
    loads (N/m) into modal forces (N/sqrt(kg), eq. 17 by :class:`StationQuadrature`).
    """

    index: np.ndarray          # indices into the basis (-1: a constructed rigid mode)
    omega: np.ndarray          # rad/s
    zeta: np.ndarray           # modal damping ratios
    w: np.ndarray              # (n, N) radial at the stations
    u: np.ndarray              # (n, N) axial at the stations
    beta: np.ndarray           # (n, N) twist at the stations
    pw: np.ndarray             # (n, N) station radial line load -> modal force
    pu: np.ndarray             # (n, N) station axial line load -> modal force
    g_u: np.ndarray | None = None   # (n, n) integral U_m U_n R dphi (basis quadrature)
    i_u: np.ndarray | None = None   # (n,) modal force of a unit uniform axial load
    labels: tuple[str, ...] = ()
    pb: np.ndarray | None = None    # (n, N) station torque line load (N m/m) -> modal force

    @property
    def n(self) -> int:
        return int(self.index.size)

    def k0(self) -> np.ndarray:
        """Modal stiffness ``diag(omega^2)`` (1/s^2)."""
        return np.diag(self.omega**2)

    def c0(self) -> np.ndarray:
        """Modal damping ``diag(2 zeta omega)`` (1/s)."""
        return np.diag(2.0 * self.zeta * self.omega)


def select_modes(basis: ModalBasis, plane: str, n_elastic: int | None, with_rigid: bool
                 ) -> np.ndarray:
    """Basis indices of one plane's modes: the rigid ones (if asked), then the lowest
    ``n_elastic`` elastic ones by frequency (None: all)."""
    idx = [i for i in range(basis.n_modes) if basis.planes[i] == plane]
    el = sorted((i for i in idx if not basis.rigid[i]), key=lambda i: basis.frequencies_hz[i])
    if n_elastic is not None:
        if n_elastic > len(el):
            raise InputError(f"n_modes_{plane.replace('-', '_')}", n_elastic,
                             f"<= {len(el)} (elastic {plane} modes in the basis)")
        el = el[:n_elastic]
    rig = [i for i in idx if basis.rigid[i]] if with_rigid else []
    return np.array(rig + el, dtype=int)


def plane_block(basis: ModalBasis, sampled: ModalBasis, idx: np.ndarray,
                quad: StationQuadrature, zeta: float) -> ModalBlock:
    """Block of the basis modes ``idx`` as they are (``sampled``: the basis at the stations).

    Rigid modes get ``omega = 0`` and no damping, elastic ones the damping ratio ``zeta``.
    """
    om = sampled.omega_rad_s[idx]
    rig = sampled.rigid[idx]
    om = np.where(rig, 0.0, om)
    zeta_n = np.where(rig, 0.0, zeta)
    pw = quad.projection(basis.w_m[idx])
    pu = quad.projection(basis.u_m[idx])
    labels = tuple(f"{basis.planes[i]} {'rigid' if basis.rigid[i] else 'elastic'} "
                   f"{basis.frequencies_hz[i]:.6g} Hz" for i in idx)
    return ModalBlock(idx, om, zeta_n, sampled.w_m[idx], sampled.u_m[idx],
                      sampled.beta_rad[idx], pw, pu, labels=labels)


def _rigid_set_with_translation(ug_r: np.ndarray, bg_r: np.ndarray, ut_g: np.ndarray,
                                w_g: np.ndarray, m: float, jr: float) -> np.ndarray:
    """Coefficients over ``[rigid modes..., translation]`` of a rigid set whose first
    member is the uniform translation, the others Gram-Schmidt-orthogonalised against it
    in the mass metric (``m u u + J_r beta beta``, Gauss points ``w_g``)."""
    n_rig = ug_r.shape[0]

    def dot(u1, b1, u2, b2):
        return float(np.sum(w_g * (m * u1 * u2 + jr * b1 * b2)))

    a = np.array([dot(ug_r[i], bg_r[i], ut_g, 0.0) for i in range(n_rig)])
    if 1.0 - float(np.sum(a * a)) > 1e-4:
        raise InputError("basis", "rigid out-of-plane modes",
                         "rigid modes that span the uniform axial translation "
                         f"(missing fraction {1.0 - float(np.sum(a * a)):.3g})")
    coef = [np.concatenate((np.zeros(n_rig), [1.0]))]
    for j in range(n_rig):
        c = np.zeros(n_rig + 1)
        c[j], c[-1] = 1.0, -a[j]
        for q in coef:
            uq, bq = q[:-1] @ ug_r + q[-1] * ut_g, q[:-1] @ bg_r
            uc, bc = c[:-1] @ ug_r + c[-1] * ut_g, c[:-1] @ bg_r
            c = c - dot(uc, bc, uq, bq) * q
        uc, bc = c[:-1] @ ug_r + c[-1] * ut_g, c[:-1] @ bg_r
        nrm = math.sqrt(max(dot(uc, bc, uc, bc), 0.0))
        if nrm > 1e-6 and len(coef) < n_rig:
            coef.append(c / nrm)
    return np.array(coef)


def axial_block(basis: ModalBasis, sampled: ModalBasis, idx: np.ndarray,
                quad: StationQuadrature, zeta: float) -> ModalBlock:
    """Out-of-plane block whose first mode is exactly the uniform axial translation.

    The basis's rigid out-of-plane modes may be any orthonormal triple; they are
    replaced by the exact translation ``u = 1/sqrt(m L)``, ``beta = 0`` and two rigid
    modes mass-orthogonalised against it (Gram-Schmidt, basis quadrature). A uniform
    axial load (gas, inertia, uniform groove reaction) then drives the translation
    only, exactly, as mass-orthogonality to the translation requires of every other
    mode; quadrature noise cannot warp or tilt an axisymmetrically loaded ring.
    """
    b = basis
    if idx.size == 0 or not np.any(b.rigid[idx]):
        raise InputError("basis", "no rigid out-of-plane modes",
                         "a basis with the out-of-plane rigid-body modes for the full model "
                         "(the axial translation is the ring's position in its groove)")
    rig = idx[b.rigid[idx]]
    ela = idx[~b.rigid[idx]]
    m = b.mass_per_length_kg_m
    n_st = sampled.phi_rad.size
    length = quad.length_m
    wg = quad.w_g
    ug_r, bg_r = quad.values(b.u_m[rig]), quad.values(b.beta_rad[rig])
    ut = 1.0 / math.sqrt(m * length)
    ut_g = np.full(quad.phi_g.size, ut)
    coef = _rigid_set_with_translation(ug_r, bg_r, ut_g, wg, m, b.rotary_inertia_kg_m)
    # Gauss-point and station fields of [new rigid set, elastic modes]
    u_g = np.vstack([coef[:, :-1] @ ug_r + np.outer(coef[:, -1], ut_g),
                     quad.values(b.u_m[ela])])
    u_s = np.vstack([coef[:, :-1] @ sampled.u_m[rig] + np.outer(coef[:, -1], np.full(n_st, ut)),
                     sampled.u_m[ela]])
    b_s = np.vstack([coef[:, :-1] @ sampled.beta_rad[rig], sampled.beta_rad[ela]])
    b_g = np.vstack([coef[:, :-1] @ bg_r, quad.values(b.beta_rad[ela])])
    u_g[0], u_s[0], b_s[0], b_g[0] = ut, ut, 0.0, 0.0
    om = np.concatenate((np.zeros(coef.shape[0]), sampled.omega_rad_s[ela]))
    zeta_n = np.concatenate((np.zeros(coef.shape[0]), np.full(ela.size, zeta)))
    n = u_g.shape[0]
    g_u = (u_g * wg) @ u_g.T
    g_u[0, :] = g_u[:, 0] = 0.0
    g_u[0, 0] = 1.0 / m
    i_u = np.zeros(n)
    i_u[0] = math.sqrt(length / m)
    pu = (u_g * wg) @ quad.hat
    pb = (b_g * wg) @ quad.hat       # work-conjugate of a torque line load: the twist
    labels = ["out-of-plane rigid: axial translation"]
    labels += ["out-of-plane rigid: tilt (orthogonalised)"] * (coef.shape[0] - 1)
    labels += [f"out-of-plane elastic {b.frequencies_hz[i]:.6g} Hz" for i in ela]
    index = np.concatenate((np.full(coef.shape[0], -1), ela)).astype(int)
    return ModalBlock(index, om, zeta_n, np.zeros((n, n_st)), u_s, b_s,
                      np.zeros((n, n_st)), pu, g_u, i_u, tuple(labels), pb)

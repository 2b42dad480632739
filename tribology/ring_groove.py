"""The ring in its piston groove: out-of-plane modes against the two land films.

The rigid axial translation of the out-of-plane block
(:func:`tribology.stations.axial_block`) is the ring's position in its groove relative to
the piston: lower gap ``h_lo = h_lo,0 + u``, upper gap ``c - h_lo``. Axial line load
(eq. 46, + toward the combustion chamber)::

    F_A = -(p_cyl - p_cc) d + f_t - m a_piston + R_lo - R_up

with ``d`` the ring's radial thickness, ``f_t`` other axial loads (the liner friction),
``R_lo``, ``R_up`` the land reactions (:mod:`tribology.groove`, eqs. 47-49). The modes are
stepped implicitly (:func:`tribology.modal_dynamics.coupled_step`) with the land films
linearised at the iterate. :class:`GrooveModes` is shared by the full elastic cycle
(:mod:`tribology.elastic`) and by :func:`ring_in_groove` (the groove alone).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from analytic._infra.checks import check_instance
from analytic.errors import ConvergenceError, InputError
from analytic.modal_basis import ModalBasis
from tribology.groove import Groove, land_reaction
from tribology.modal_dynamics import coupled_step
from tribology.section_loads import (
    land_centre_m,
    land_edge_gaps,
    land_edge_map,
    land_moments_n,
)
from tribology.stations import (
    ModalBlock,
    StationQuadrature,
    axial_block,
    select_modes,
    station_grid,
)

#: A fixed point that stalls within this factor of its tolerance is at the rounding floor
#: of the stiff matrix exponential and is accepted (``modal_stalled`` counts them).
STALL_ACCEPT = 100.0

#: Linearisation ``(K, C) = (-dQ/dxi, -dQ/dxi')`` of modal forces (1/s^2, 1/s).
Linearisation = tuple[np.ndarray, np.ndarray]


class StepRejected(RuntimeError):
    """A (sub)step the implicit integrator cannot resolve; the caller halves the step.

    ``where`` names the crank angle or time and the failing quantity.
    """

    def __init__(self, message: str, where: dict[str, Any]) -> None:
        self.message = message
        self.where = where
        super().__init__(message)


@dataclass(frozen=True)
class GrooveLoads:
    """Axial loads on the ring at the stations (eq. 46) and their modal forces.

    Line loads per unit length of the ring (N/m, + toward the combustion chamber);
    modal forces in N/sqrt(kg).
    """

    axial_n_m: np.ndarray            # F_A at the stations
    modal: np.ndarray                # modal force of F_A
    modal_external: np.ndarray       # ... of gas, inertia and the other loads
    modal_film: np.ndarray           # ... of the land films
    lin: Linearisation               # land films' -dQ/dxi, -dQ/dxi'
    lower_gap_m: np.ndarray
    upper_gap_m: np.ndarray
    axial_velocity_m_s: np.ndarray   # ring relative to the piston, at the stations
    lower_reaction_n_m: np.ndarray   # R_lo (away from the lower land)
    upper_reaction_n_m: np.ndarray   # R_up (away from the upper land)
    gas_n_m: float                   # -(p_cyl - p_cc) d
    inertia_n_m: float               # -m a_piston
    twist: TwistLoads | None = None  # two-way twist only


@dataclass(frozen=True)
class LinerTorque:
    """The liner film's torque line load at the stations (N m/m), linear in the twist.

    The face moment about the iterate it was evaluated at is
    ``m_face = face_n - k (beta - beta_ref) - c (beta' - beta'_ref)``
    (:mod:`tribology.liner_torque`); the friction moment is held with the friction.
    """

    friction_n: np.ndarray           # -(d/2) f_t, eq. (S12)
    face_n: np.ndarray               # -integral p x dx, eq. (S11)
    beta_ref_rad: np.ndarray
    rate_ref_rad_s: np.ndarray
    stiffness_n: np.ndarray          # k = -dm_face/dbeta (N m/m/rad)
    damping_n_s: np.ndarray          # c = -dm_face/dbeta' (N m s/m/rad)

    def face(self, beta_rad: np.ndarray, rate_rad_s: np.ndarray) -> np.ndarray:
        """The linearised face moment at the twist ``beta_rad`` and rate (N m/m)."""
        return (self.face_n - self.stiffness_n * (beta_rad - self.beta_ref_rad)
                - self.damping_n_s * (rate_rad_s - self.rate_ref_rad_s))


@dataclass(frozen=True)
class TwistLoads:
    """Torque line loads at the stations (N m/m, right-handed about the tangent) and
    the land gaps at the edges of the twisted flanks (m)."""

    torque_n: np.ndarray             # total
    friction_n: np.ndarray           # liner friction, eq. (S12)
    face_n: np.ndarray               # liner film pressure on the face, eq. (S11)
    lands_n: np.ndarray              # both land reactions, eq. (S13)
    lower_inner_gap_m: np.ndarray
    lower_outer_gap_m: np.ndarray
    upper_inner_gap_m: np.ndarray
    upper_outer_gap_m: np.ndarray
    station_stiffness: np.ndarray    # (N, 2, 2): d(f_A, m)/d(u, beta) of the films
    station_damping: np.ndarray      # (N, 2, 2): d(f_A, m)/d(u', beta')


class GrooveModes:
    """Out-of-plane modes of the ring in its groove: loads, linearisation, implicit step.

    Shared by the cycle (:func:`tribology.elastic.run_elastic_cycle`) and
    :func:`ring_in_groove`.
    """

    def __init__(self, block: ModalBlock, groove: Groove, *, roughness: Any,
                 viscosity_pa_s: float, composite_modulus_pa: float,
                 crankcase_pressure_pa: float, radial_thickness_m: float,
                 mass_per_length_kg_m: float, film_tol: float, max_iterations: int,
                 twist: bool = False) -> None:
        self.blk, self.groove, self.roughness = block, groove, roughness
        self.twist = twist              # two-way twist: twisted lands, torque line loads
        self.eta, self.e_groove, self.p_cc = viscosity_pa_s, composite_modulus_pa, \
            crankcase_pressure_pa
        self.d, self.m = radial_thickness_m, mass_per_length_kg_m
        self.h_lo0 = groove.start_lower_gap_m
        self.film_tol, self.max_iterations = film_tol, max_iterations
        self.d_face = radial_thickness_m    # face velocity u' - (d/2) beta'
        self.sigma = roughness.sigma_m if roughness is not None else 0.1e-6

    def lower_gap(self, x: np.ndarray) -> np.ndarray:
        """Lower land gap ``h_lo,0 + u`` at the stations (m) for modal coordinates ``x``."""
        return self.h_lo0 + x @ self.blk.u

    def land_gap(self, x: np.ndarray) -> np.ndarray:
        """Lower gap where the flooded switch reads it (m): the centroid line's flank point
        for parallel flanks, the land's mid-width for twisted ones (the mean gap of the
        twisted land film, :mod:`tribology.land_film`)."""
        if not self.twist:
            return self.lower_gap(x)
        rc = land_centre_m(self.d, self.groove.land_width_m)
        return self.lower_gap(x) - rc * (x @ self.blk.beta)

    def project(self, f: np.ndarray) -> np.ndarray:
        """Modal forces of an axial station load: uniform part exactly, the rest by P."""
        blk = self.blk
        mean = float(np.mean(f))
        fl = np.zeros_like(f) if np.all(f == f[0]) else f - mean
        return blk.pu @ fl + mean * blk.i_u

    def matrix(self, k: np.ndarray) -> np.ndarray:
        """``-dQ/dxi`` for a station stiffness ``k_j`` (N/m^2) acting on ``u_j``."""
        blk = self.blk
        mean = float(np.mean(k))
        kl = np.zeros_like(k) if np.all(k == k[0]) else k - mean
        return -(mean * blk.g_u + (blk.pu * kl) @ blk.u.T)

    def matrix2(self, k: np.ndarray) -> np.ndarray:
        """``-dQ/dxi`` for station Jacobians ``k[j] = d(f_A, m)/d(u, beta)`` (n, 2, 2)."""
        blk = self.blk
        cross = ((blk.pu * k[:, 0, 1]) @ blk.beta.T + (blk.pb * k[:, 1, 0]) @ blk.u.T
                 + (blk.pb * k[:, 1, 1]) @ blk.beta.T)
        return self.matrix(k[:, 0, 0]) - cross

    def forces(self, p_cyl: float, a_p: float, x: np.ndarray, v: np.ndarray,
               f_ext: np.ndarray, torque: LinerTorque | None = None) -> GrooveLoads:
        """Axial line load at the stations (eq. 46) and its groove linearisation.

        ``p_cyl``: cylinder pressure (Pa); ``a_p``: piston acceleration (m/s^2);
        ``f_ext``: other axial loads per unit length (the liner friction), N/m;
        ``torque``: the liner's torque line load (two-way twist; None: no liner torque).
        """
        if self.twist:
            return self._twist_forces(p_cyl, a_p, x, v, f_ext, torque)
        g = self.groove
        h_lo = self.lower_gap(x)
        ud = v @ self.blk.u
        h_up = g.axial_clearance_m - h_lo
        kw = dict(viscosity_pa_s=self.eta, roughness=self.roughness,
                  composite_modulus_pa=self.e_groove)
        lo = land_reaction(g, h_lo, ud, ambient_pressure_pa=self.p_cc, **kw)
        up = land_reaction(g, h_up, -ud, ambient_pressure_pa=p_cyl, **kw)
        f_gas = -(p_cyl - self.p_cc) * self.d
        f_in = -self.m * a_p
        f_out = f_gas + f_ext + f_in
        f_film = lo.total_n_m - up.total_n_m
        k_a = lo.d_gap_n_m2 + up.d_gap_n_m2
        c_a = lo.d_rate_n_s_m2 + up.d_rate_n_s_m2
        q_ext = self.project(np.broadcast_to(f_out, h_lo.shape))
        q_film = self.project(f_film)
        return GrooveLoads(
            axial_n_m=f_out + f_film, modal=q_ext + q_film, modal_external=q_ext,
            modal_film=q_film, lin=(self.matrix(k_a), self.matrix(c_a)),
            lower_gap_m=h_lo, upper_gap_m=h_up, axial_velocity_m_s=ud,
            lower_reaction_n_m=lo.total_n_m, upper_reaction_n_m=up.total_n_m,
            gas_n_m=f_gas, inertia_n_m=f_in)

    def _twist_forces(self, p_cyl: float, a_p: float, x: np.ndarray, v: np.ndarray,
                      f_ext: np.ndarray, torque: LinerTorque | None) -> GrooveLoads:
        """:meth:`forces` of the two-way twist: twisted land films, torque line loads.

        Station loads ``(f_A, m)`` (eqs. 46, S10-S13) and their exact Jacobians in the
        station's ``(u, beta)``: with the land-edge gaps ``g = G (u, beta)`` and the land's
        ``(R, M) -> (f_A, m)`` map ``T`` (:mod:`tribology.section_loads`), both lands give
        ``T (S_lo + S_up) G`` (the upper land's signs cancel in pairs).
        """
        from tribology.land_film import twisted_land_reaction

        g, blk = self.groove, self.blk
        big_l = g.land_width_m
        u, ud = x @ blk.u, v @ blk.u
        b, bd = x @ blk.beta, v @ blk.beta
        h_c = self.h_lo0 + u
        lo_in, lo_out, up_in, up_out = land_edge_gaps(h_c, b, self.d, big_l,
                                                      g.axial_clearance_m)
        r_in, r_out, _, _ = land_edge_gaps(ud, bd, self.d, big_l, 0.0)
        kw = dict(viscosity_pa_s=self.eta, roughness=self.roughness,
                  composite_modulus_pa=self.e_groove)
        lo = twisted_land_reaction(g, lo_in, lo_out, r_in, r_out,
                                   ambient_pressure_pa=self.p_cc, **kw)
        up = twisted_land_reaction(g, up_in, up_out, -r_in, -r_out,
                                   ambient_pressure_pa=p_cyl, **kw)
        rc = land_centre_m(self.d, big_l)
        t_map = np.array([[1.0, 0.0], [-rc, -1.0]])
        g_map = land_edge_map(self.d, big_l)
        k_st = t_map @ (lo.stiffness + up.stiffness) @ g_map
        c_st = t_map @ (lo.damping + up.damping) @ g_map
        n = h_c.size
        m_fric, m_face = np.zeros(n), np.zeros(n)
        if torque is not None:
            m_fric, m_face = torque.friction_n, torque.face(b, bd)
            k_st[:, 1, 1] -= torque.stiffness_n
            c_st[:, 1, 1] -= torque.damping_n_s
        m_lands = land_moments_n(lo.total_n_m, lo.moment_n, up.total_n_m, up.moment_n, rc)
        f_gas = -(p_cyl - self.p_cc) * self.d
        f_in = -self.m * a_p
        f_out = f_gas + f_ext + f_in
        f_film = lo.total_n_m - up.total_n_m
        q_ext = self.project(np.broadcast_to(f_out, h_c.shape)) + blk.pb @ m_fric
        q_film = self.project(f_film) + blk.pb @ (m_lands + m_face)
        tw = TwistLoads(m_fric + m_face + m_lands, m_fric, m_face, m_lands, lo_in, lo_out,
                        up_in, up_out, k_st, c_st)
        return GrooveLoads(
            axial_n_m=f_out + f_film, modal=q_ext + q_film, modal_external=q_ext,
            modal_film=q_film, lin=(self.matrix2(k_st), self.matrix2(c_st)),
            lower_gap_m=h_c, upper_gap_m=g.axial_clearance_m - h_c, axial_velocity_m_s=ud,
            lower_reaction_n_m=lo.total_n_m, upper_reaction_n_m=up.total_n_m,
            gas_n_m=f_gas, inertia_n_m=f_in, twist=tw)

    def _gap_changes(self, ax: GrooveLoads, dxi: np.ndarray
                     ) -> tuple[tuple[tuple[np.ndarray, np.ndarray], ...], np.ndarray]:
        """The land gaps of ``ax`` with their changes under ``dxi``, and the axial change.

        Two-way twist: the four flank-edge gaps (a twist closes one corner); else the
        lower and upper gap of the parallel flanks.
        """
        du_j = dxi @ self.blk.u
        if ax.twist is None:
            return ((ax.lower_gap_m, du_j), (ax.upper_gap_m, -du_j)), du_j
        tw = ax.twist
        d_in, d_out, _, _ = land_edge_gaps(du_j, dxi @ self.blk.beta, self.d,
                                           self.groove.land_width_m, 0.0)
        return ((tw.lower_inner_gap_m, d_in), (tw.lower_outer_gap_m, d_out),
                (tw.upper_inner_gap_m, -d_in), (tw.upper_outer_gap_m, -d_out)), \
            np.maximum(np.abs(d_in), np.abs(d_out))

    def solve(self, q0: np.ndarray, x0: np.ndarray, v0: np.ndarray, dt: float,
              x: np.ndarray, v: np.ndarray, p_cyl: float, a_p: float, f_ext: np.ndarray,
              where: dict[str, Any], velocity_tol_m_s: float = math.inf,
              torque: LinerTorque | None = None
              ) -> tuple[GrooveLoads, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Implicit step of the out-of-plane modes against the groove films.

        ``q0``: modal force of the **external** loads (gas, inertia, ``f_ext``) at the start
        of the step; they are interpolated linearly over the step (exact for the free
        flight). The land films are linearised at the iterate (``Q_film ~ Q* - K (x - x*)
        - C (v - v*)``); the linear part is integrated exactly with the modes and the
        nonlinear remainder is held at its end value (zero at convergence). Holding, not
        interpolating, matters: the squeeze film is a dissipative force, and a start value
        ``C v_0`` interpolated over a step in which the ring stops would act as a
        spurious impulse (a landing ring rebounding). Each iteration relinearises (a
        Newton-like fixed point, cheap next to a liner solve) and is damped so that no open
        gap closes by more than half per iteration (the film stiffens like ``1/h^3``).
        Converged when the gaps change by less than ``film_tol`` of the smallest gap and
        the axial face velocity by less than ``velocity_tol_m_s``. Returns
        ``(forces, x, v, x_next, v_next)``: the forces at the accepted iterate ``(x, v)``
        and the step's result from it.
        """
        blk = self.blk
        k0, c0 = blk.k0(), blk.c0()
        du = math.inf
        history: list[float] = []
        for it in range(4 * self.max_iterations):
            ax = self.forces(p_cyl, a_p, x, v, f_ext, torque)
            kg, cg = ax.lin
            if not (np.all(np.isfinite(ax.modal)) and np.all(np.isfinite(kg))
                    and np.all(np.isfinite(cg))):
                break
            held = ax.modal_film + kg @ x + cg @ v
            xn, vn = coupled_step(x0, v0, q0 + held, ax.modal_external + held, dt, k0 + kg,
                                  c0 + cg)
            # a landing inside this step cannot be resolved by iterating: reject early
            self.check_landing(x0, xn, where)
            dxi = xn - x
            gaps, du_j = self._gap_changes(ax, dxi)
            scale = max(min(float(np.min(np.abs(h))) for h, _ in gaps), self.sigma)
            du = float(np.max(np.abs(du_j)))
            dv_j = (vn - v) @ blk.u - 0.5 * self.d_face * ((vn - v) @ blk.beta)
            dud = float(np.max(np.abs(dv_j)))
            err = max(du / (self.film_tol * scale), dud * dt / (self.film_tol * scale),
                      dud / velocity_tol_m_s)
            if err <= 1.0:
                return ax, x, v, xn, vn
            # no progress over 6 iterations: either the iterates cycle around a switch of
            # the film law (give up, the caller halves the step) or they sit at the
            # rounding floor of the stiff exponential (~1e-16 |dt A| relative; accept
            # within 100 x the tolerance)
            history.append(err)
            if it >= 8 and err > 0.5 * min(history[-7:-1]):
                if err <= STALL_ACCEPT:
                    return ax, x, v, xn, vn
                break
            lam = _closing_limit(gaps)
            x, v = x + lam * dxi, v + lam * (vn - v)
        raise StepRejected("fixed point on the groove films did not converge",
                           {**where, "change_m": float(du)})

    @staticmethod
    def check_stiffening(lin0: Linearisation | None, lin1: Linearisation, dt: float,
                         where: dict[str, Any]) -> None:
        """Reject a step over which the groove films stiffen by more than the step resolves.

        The exponential step interpolates the remainder of the linearisation (taken at
        the end of the step) linearly; when a land film switches on within the step the
        remainder at its start is ``~ C_1 v_0`` and that interpolation drives the ring
        spuriously. The step is accepted when the growth of the film damping ``C`` and
        stiffness ``K`` (infinity norms) is non-stiff on the step (``dC dt <= 1``,
        ``dK dt^2 <= 1``) or small relative to their size (<= 20 %); a film that switches
        off (a ring leaving its land) is always accepted (no remainder builds up).
        """
        if lin0 is None:
            return
        for a0, a1, p in ((lin0[1], lin1[1], 1), (lin0[0], lin1[0], 2)):
            n0 = float(np.max(np.sum(np.abs(a0), axis=1)))
            n1 = float(np.max(np.sum(np.abs(a1), axis=1)))
            if (n1 - n0) * dt**p > 1.0 and n1 > 1.2 * n0:
                raise StepRejected("groove film switching on within the step",
                                   {**where, "growth": (n1 - n0) * dt**p})

    def check_landing(self, x0: np.ndarray, x1: np.ndarray, where: dict[str, Any]) -> None:
        """Reject a step that carries the ring from the dry gap deep into a flooded film.

        The squeeze film switches on over the band ``h_f +- band``; a landing at ~0.1 m/s
        is stopped within the top few per cent of the band. A step that starts above the
        band and ends more than a quarter band inside it has not resolved that (the
        linearised end-of-step damping acts over the whole step), so it is halved until
        the ring enters the band gradually.
        """
        g = self.groove
        top = g.flooded_gap_m + g.flooded_band_m
        allow = 0.25 * g.flooded_band_m if g.flooded_band_m > 0 else 25e-9
        lo0, lo1 = self.land_gap(x0), self.land_gap(x1)
        c = g.axial_clearance_m
        for h0, h1 in ((lo0, lo1), (c - lo0, c - lo1)):
            bad = (h0 > top) & (h1 < top - allow)
            if np.any(bad):
                raise StepRejected("landing on a groove land not resolved",
                                   {**where, "gap_end_m": float(np.min(h1[bad]))})


def _closing_limit(gaps: tuple[tuple[np.ndarray, np.ndarray], ...]) -> float:
    """Largest fraction (<= 1) of an update that closes no open gap by more than half."""
    lam = 1.0
    for gap, dgap in gaps:
        closing = (gap > 0.0) & (dgap < -0.5 * gap)
        if np.any(closing):
            lam = min(lam, float(np.min(-0.5 * gap[closing] / dgap[closing])))
    return lam


# --------------------------------------------------------------------- groove alone
def ring_in_groove(basis: ModalBasis, groove: Groove, *, time_s: np.ndarray,
                   axial_load_n_m: float | Callable[[float], Any],
                   viscosity_pa_s: float, n_stations: int = 16,
                   n_modes_out_of_plane: int | None = None, roughness: Any = None,
                   ring_youngs_modulus_pa: float = 203e9, ring_poisson_ratio: float = 0.3,
                   ambient_pressure_pa: float = 101325.0, modal_damping_ratio: float = 0.0,
                   film_tol: float = 1e-9, max_iterations: int = 30,
                   max_substep_level: int = 16) -> dict[str, np.ndarray]:
    """Out-of-plane ring motion in a groove under a prescribed axial line load.

    The same modal step, groove films and landing control as the full model of
    :func:`tribology.elastic.run_elastic_cycle`, without the liner film and gas: the load
    per unit length ``axial_load_n_m`` (N/m, + toward the combustion chamber; a number, or
    a function of time returning a number or one value per station) acts on the ring,
    which starts at rest at ``groove.start_lower_gap_m``. For verification (free flight
    ``F t^2/(2m)``, then the squeeze-film landing) and for studies of the groove alone.

    Parameters
    ----------
    basis : ModalBasis
        Needs the out-of-plane rigid modes.
    groove : Groove
    time_s : array_like
        Output times (s), increasing, starting at 0.
    axial_load_n_m : float or callable
        External axial line load.
    viscosity_pa_s : float
        Oil viscosity in the groove (Pa s).
    n_stations, n_modes_out_of_plane : int
        Stations and elastic out-of-plane modes (None: all).
    roughness : Roughness, optional
        Asperity (hard-stop) model of the lands; None: squeeze only.
    ring_youngs_modulus_pa, ring_poisson_ratio : float
        Ring material for the composite modulus of the asperity model.
    ambient_pressure_pa : float
        Gas pressure at both lands' edges (Pa).

    Returns
    -------
    dict
        ``time_s``, ``lower_gap_m`` (n_t, n_stations), ``velocity_m_s`` (station-mean axial
        velocity), ``modal_coordinates``, ``modal_velocities`` (n_t, n_modes),
        ``substeps`` (n_t,), ``stations_phi_rad``.
    """
    check_instance("basis", basis, ModalBasis, "an analytic.modal_basis.ModalBasis")
    t = np.asarray(time_s, dtype=float).ravel()
    if t.size < 1 or t[0] != 0.0 or np.any(np.diff(t) <= 0.0):
        raise InputError("time_s", "grid", "increasing times starting at 0 s")
    phi = station_grid(basis.alpha_rad, n_stations)
    quad = StationQuadrature(basis.phi_rad, phi, basis.radius_m)
    idx = select_modes(basis, "out-of-plane", n_modes_out_of_plane, with_rigid=True)
    blk = axial_block(basis, basis.resample(phi), idx, quad, modal_damping_ratio)
    e_g = groove.composite_modulus_pa(ring_youngs_modulus_pa, ring_poisson_ratio)
    modes = GrooveModes(blk, groove, roughness=roughness, viscosity_pa_s=viscosity_pa_s,
                        composite_modulus_pa=e_g, crankcase_pressure_pa=ambient_pressure_pa,
                        radial_thickness_m=0.0,
                        mass_per_length_kg_m=basis.mass_per_length_kg_m,
                        film_tol=film_tol, max_iterations=max_iterations)

    def load(tt: float) -> np.ndarray:
        f = axial_load_n_m(tt) if callable(axial_load_n_m) else axial_load_n_m
        return np.broadcast_to(np.asarray(f, dtype=float), (n_stations,)).copy()

    stepper = _GrooveStepper(modes, load, ambient_pressure_pa, max_substep_level)
    xs, vs = np.zeros((t.size, blk.n)), np.zeros((t.size, blk.n))
    subs = np.ones(t.size, dtype=np.int64)
    f0 = modes.forces(ambient_pressure_pa, 0.0, xs[0], vs[0], load(0.0))
    q, lin = f0.modal_external, f0.lin
    for i in range(1, t.size):
        xs[i], vs[i], q, lin, subs[i] = stepper.step(t[i - 1], xs[i - 1], vs[i - 1], q, lin,
                                                     t[i], 0)
    return {"time_s": t, "lower_gap_m": modes.h_lo0 + xs @ blk.u,
            "velocity_m_s": np.mean(vs @ blk.u, axis=1), "modal_coordinates": xs,
            "modal_velocities": vs, "substeps": subs, "stations_phi_rad": phi,
            "mode_labels": np.array(blk.labels)}


@dataclass(frozen=True)
class _GrooveStepper:
    """Time steps of :func:`ring_in_groove`, halved where the groove films need it."""

    modes: GrooveModes
    load: Callable[[float], np.ndarray]
    ambient_pressure_pa: float
    max_substep_level: int

    def step(self, t0: float, x0: np.ndarray, v0: np.ndarray, q0: np.ndarray,
             lin0: Linearisation, t1: float, level: int
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray, Linearisation, int]:
        """``(x, v, q_ext, lin, substeps)`` at ``t1`` from the state at ``t0``."""
        modes = self.modes
        try:
            res, x, v, _, _ = modes.solve(q0, x0, v0, t1 - t0, x0, v0,
                                          self.ambient_pressure_pa, 0.0, self.load(t1),
                                          {"time_s": t1})
            if level < self.max_substep_level:
                modes.check_landing(x0, x, {"time_s": t1})
                modes.check_stiffening(lin0, res.lin, t1 - t0, {"time_s": t1})
            return x, v, res.modal_external, res.lin, 1
        except StepRejected as err:
            if level >= self.max_substep_level:
                raise ConvergenceError(f"ring_in_groove step failed: {err.message}",
                                       err.where) from err
            tm = 0.5 * (t0 + t1)
            xa, va, qa, la, na = self.step(t0, x0, v0, q0, lin0, tm, level + 1)
            xb, vb, qb, lb, nb = self.step(tm, xa, va, qa, la, t1, level + 1)
            return xb, vb, qb, lb, na + nb

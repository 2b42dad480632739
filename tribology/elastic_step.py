"""Implicit modal step of the elastic ring against the liner and groove films.

The films are very stiff dampers on the modes (``c dt / m ~ 10^3 - 10^6``), so an explicit
"force from the last iterate" update is unstable. Each crank-angle step is an exponential
integrator: the film (in-plane) and groove-film (out-of-plane) stiffness and damping,
linearised at the current iterate, join the modal ``omega^2`` and damping, and the step is
the exact response of that coupled linear system to a force linear over the step
(:func:`tribology.modal_dynamics.coupled_step`); only the small nonlinear remainder is
interpolated. The film linearisation per station, ``k_j = d(W_h + W_a)/dh`` and
``c_j = dW_h/d(dh/dt)``, comes from the Reynolds solver's load sensitivity; the
quasi-static ``h_m`` is eliminated by the mean load balance (a rank-one correction), so
only the non-uniform part of ``w`` sees the film stiffness. Fixed-point iterations
repeat (with the same linearisation) until the film and groove gaps change by less than
``film_tol`` of their smallest value. A step that does not converge is halved, up to
``max_substep_level`` times (landings on a groove land, combustion), so the crank grid
stays the user's.

Outer loop: liner film (Reynolds + load balance) <-> modes; inner loop (full model):
groove films <-> out-of-plane modes with the liner friction of the outer iterate.
:class:`ElasticStepper` is the :class:`tribology.runin.CycleModel` of the elastic cycle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from analytic.errors import ConvergenceError, InputError
from analytic.modal_basis import ModalBasis
from tribology.bore import bore_distortion, station_bore_angles
from tribology.elastic_record import record_row
from tribology.groove import Groove
from tribology.liner_film import (
    CrankInputs,
    FilmState,
    LinerFilm,
    StationMotion,
    pressure_pattern,
)
from tribology.liner_torque import liner_torque
from tribology.modal_dynamics import StepOperator, coupled_step, step_operator
from tribology.ring_groove import (
    STALL_ACCEPT,
    GrooveLoads,
    GrooveModes,
    LinerTorque,
    StepRejected,
)
from tribology.runin import CrankPoint, Recorder, edge_pressures
from tribology.stations import (
    ModalBlock,
    StationQuadrature,
    axial_block,
    plane_block,
    select_modes,
    station_grid,
)

Linearisation = tuple[np.ndarray, np.ndarray]


@dataclass(frozen=True)
class ModalState:
    """Converged state at the end of a (sub)step (``_ip``: in-plane, ``_oop``: out-of-plane).

    ``x``, ``v``, ``q``: modal coordinates, velocities and the modal force held over the
    next step; ``lin``: the film linearisation ``(K, C)`` the next step starts from.
    """

    time_deg: float                  # crank angle since 0 deg of the first cycle
    h_m_m: float | None
    pressure_pa: np.ndarray | None
    x_ip: np.ndarray
    v_ip: np.ndarray
    q_ip: np.ndarray
    x_oop: np.ndarray
    v_oop: np.ndarray
    q_oop: np.ndarray
    lin_ip: Linearisation | None = None
    lin_oop: Linearisation | None = None
    film: FilmState | None = None
    groove: GrooveLoads | None = None
    iterations: int = 0              # fixed-point iterations of the last substep
    substeps: int = 1                # substeps of the crank step that ended here


class ElasticStepper:
    """Constants, film evaluation and the implicit modal step of one elastic cycle."""

    def __init__(self, ring: Any, engine: Any, gas: Any, lubricant: Any, roughness: Any,
                 liner: Any, operating_point: Any, basis: ModalBasis, full: bool,
                 groove: Groove, profile: Any, n_x: int, options: Any, elastic: Any) -> None:
        from tribology import gas as gasmod
        from tribology import kinematics

        self.engine, self.gas, self.operating_point = engine, gas, operating_point
        self.full, self.options, self.elastic = full, options, elastic
        self._kin, self._gasmod = kinematics, gasmod
        self.n_stalled = 0
        self.rpm = operating_point.speed_rpm
        self.circumference = 2.0 * math.pi * engine.bore_radius_m
        self.p_cc = gas.crankcase_pressure_pa
        n = elastic.n_stations
        self.n_stations = n
        self.phi_rad = station_grid(basis.alpha_rad, n)
        self.station_length_m = basis.radius_m * basis.alpha_rad / n
        self.arc_m = basis.radius_m * basis.alpha_rad
        # static film offset of the distorted bore at the stations (None: round bore, so
        # the round-bore arithmetic is untouched)
        self.theta_bore_rad = station_bore_angles(self.phi_rad, basis.alpha_rad,
                                                  elastic.gap_position_deg)
        delta = bore_distortion(self.theta_bore_rad, elastic.bore_distortion_m,
                                elastic.bore_distortion_phase_deg)
        self.bore_offset_m = delta if np.any(delta != 0.0) else None
        self.film = LinerFilm(
            ring, lubricant, roughness, liner, operating_point, profile,
            crankcase_pressure_pa=self.p_cc, n_x=n_x, options=options,
            phi_rad=self.phi_rad,
            # circumferential spacing of the film lines on the liner; the split ring's
            # film does not continue across the gap (dp/dy = 0 at the ends)
            dy_m=engine.bore_radius_m * basis.alpha_rad / n if n > 1 else None,
            pattern=pressure_pattern(self.phi_rad, basis.alpha_rad, elastic.pressure_pattern),
            bore_offset_m=self.bore_offset_m, twist=full and elastic.twist_profile,
            axial_sliding=full and elastic.axial_sliding, with_friction=full,
            per_station_sliding_speed=elastic.per_station_sliding_speed,
            boundary_velocity_m_s=elastic.boundary_friction_velocity_m_s)
        self.two_way = full and elastic.twist_coupling == "two-way"
        if self.two_way:
            _check_two_way(basis, ring, groove)
        self.ip_block, self.oop_block = self._blocks(basis)
        self.n_modes_total = self.ip_block.n + self.oop_block.n
        self.h_lo0 = groove.start_lower_gap_m
        self.groove_viscosity_pa_s, self.groove_modes = self._groove(
            ring, lubricant, roughness, groove, basis)

    def _blocks(self, basis: ModalBasis) -> tuple[ModalBlock, ModalBlock]:
        """In-plane elastic block; out-of-plane block (full model: rigid modes too)."""
        el = self.elastic
        sampled = basis.resample(self.phi_rad)
        quad = StationQuadrature(basis.phi_rad, self.phi_rad, basis.radius_m)
        ip_idx = select_modes(basis, "in-plane", el.n_modes_in_plane, with_rigid=False)
        ip_block = plane_block(basis, sampled, ip_idx, quad, el.modal_damping_ratio)
        if not self.full:
            return ip_block, plane_block(basis, sampled, np.zeros(0, dtype=int), quad,
                                         el.modal_damping_ratio)
        oop_idx = select_modes(basis, "out-of-plane", el.n_modes_out_of_plane, with_rigid=True)
        return ip_block, axial_block(basis, sampled, oop_idx, quad, el.modal_damping_ratio)

    def _groove(self, ring: Any, lubricant: Any, roughness: Any, groove: Groove,
                basis: ModalBasis) -> tuple[float, GrooveModes | None]:
        """Groove oil viscosity (Pa s, atmospheric) and the ring in its groove (full)."""
        from tribology import rheology
        from tribology.params import P_ATM_PA

        eta = float(rheology.viscosity_pa_s(lubricant, self.operating_point.oil_temperature_c,
                                            P_ATM_PA))
        if not self.full:
            return eta, None
        return eta, GrooveModes(
            self.oop_block, groove, roughness=roughness, viscosity_pa_s=eta,
            composite_modulus_pa=groove.composite_modulus_pa(ring.youngs_modulus_pa,
                                                             ring.poisson_ratio),
            crankcase_pressure_pa=self.p_cc, radial_thickness_m=ring.radial_thickness_m,
            mass_per_length_kg_m=basis.mass_per_length_kg_m, film_tol=self.elastic.film_tol,
            max_iterations=self.elastic.max_iterations, twist=self.two_way)

    def liner_torque(self, film: FilmState, previous: LinerTorque | None = None
                     ) -> LinerTorque | None:
        """The liner's torque line load (two-way twist), else None; ``previous``: the
        linearisation of this (sub)step to reuse."""
        return liner_torque(self.film, film, previous) if self.two_way else None

    # --------------------------------------------------------------------- inputs
    def inputs(self, th: float) -> CrankInputs:
        """Cylinder pressure, edge pressures, piston motion and radial loads at ``th`` deg."""
        k, g = self._kin, self._gasmod
        p_cyl = float(g.cylinder_pressure(self.gas, self.engine, th,
                                          self.operating_point.throttle))
        edges = edge_pressures(p_cyl, self.p_cc, self.options)
        return CrankInputs(
            theta_deg=th, cylinder_pressure_pa=p_cyl, edges=edges,
            piston_sliding_speed_m_s=-float(k.piston_velocity_m_s(self.engine, th, self.rpm)),
            piston_acceleration_m_s2=float(k.piston_acceleration_m_s2(self.engine, th,
                                                                      self.rpm)),
            radial_load_n_m=self.film.radial_load_n_m(edges.gas_load_pa))

    def piston_velocity_m_s(self, th: float) -> float:
        """Piston velocity at ``th`` deg (m/s, + toward the combustion chamber)."""
        return float(self._kin.piston_velocity_m_s(self.engine, th, self.rpm))

    def lower_gap(self, x_oop: np.ndarray) -> np.ndarray:
        """Lower groove gap at the stations (m); the start gap without a groove model."""
        return (self.groove_modes.lower_gap(x_oop) if self.groove_modes
                else np.full(self.n_stations, self.h_lo0))

    def motion(self, x_ip: np.ndarray, v_ip: np.ndarray, x_oop: np.ndarray,
               v_oop: np.ndarray) -> StationMotion:
        """Station displacements and velocities of modal coordinates and velocities."""
        ip, oop = self.ip_block, self.oop_block
        n = self.n_stations
        return StationMotion(
            w_m=x_ip @ ip.w if ip.n else np.zeros(n),
            w_rate_m_s=v_ip @ ip.w if ip.n else np.zeros(n),
            beta_rad=x_oop @ oop.beta if oop.n else np.zeros(n),
            beta_rate_rad_s=v_oop @ oop.beta if oop.n else np.zeros(n),
            axial_velocity_m_s=v_oop @ oop.u if oop.n else np.zeros(n))

    def linearise_ip(self, film: FilmState) -> Linearisation:
        """Modal film stiffness and damping of the in-plane block (h_m eliminated).

        Per station ``k_j = d(W_h + W_a)/dh`` at fixed ``dh/dt`` and ``c_j = dW_h/d(dh/dt)``
        from the Reynolds load sensitivity; ``h_m`` follows the mean balance (implicit
        Euler squeeze ``dh_m/dt = (h_m - h_m0)/dt``), which removes the film stiffness from
        the uniform part of ``w`` (rank-one correction).
        """
        k, c = self.film.sensitivity(film)
        dt = film.dt_s
        g = k + (c / dt if dt else 0.0)
        wsh, pw = self.ip_block.w, self.ip_block.pw
        # exact Jacobian of xi -> w_j -> F_R,j -> Q = P F_R
        dq_dx = (pw * k) @ wsh.T
        dq_dv = (pw * c) @ wsh.T
        big_g = float(np.sum(g))
        if big_g != 0.0:
            a_g = pw @ g
            dq_dx -= np.outer(a_g, wsh @ k) / big_g
            dq_dv -= np.outer(a_g, wsh @ c) / big_g
        return -dq_dx, -dq_dv

    def ip_operator(self, lin: Linearisation, dt: float) -> StepOperator:
        """Step operator of the in-plane modes with the film linearisation ``lin``."""
        kf, cf = lin
        return step_operator(dt, self.ip_block.k0() + kf, self.ip_block.c0() + cf)

    # --------------------------------------------------------------------- stepping
    def start(self, point: CrankPoint, previous: ModalState | None = None) -> ModalState:
        """Quasi-steady film at rest (no squeeze, no deflection), as the rigid cycle.

        The elastic start is always from rest: ``previous`` is not used.
        """
        th = point.time_deg
        inp = self.inputs(th)
        z_ip, z_oop = np.zeros(self.ip_block.n), np.zeros(self.oop_block.n)
        try:
            film = self.film.evaluate(inp, None, self.motion(z_ip, z_ip, z_oop, z_oop), None,
                                      None)
        except ConvergenceError as err:
            raise ConvergenceError(f"elastic cycle failed at the start: {err.message}",
                                   {"crank_angle_deg": th, **err.where}) from err
        q_ip = self.ip_block.pw @ film.radial_residual_n_m if self.ip_block.n else z_ip.copy()
        q_oop, lin_oop, loads = z_oop.copy(), None, None
        if self.oop_block.n:
            loads = self.groove_modes.forces(inp.cylinder_pressure_pa,
                                             inp.piston_acceleration_m_s2, z_oop, z_oop,
                                             film.friction.total_n_m,
                                             self.liner_torque(film))
            q_oop, lin_oop = loads.modal_external, loads.lin
        return ModalState(th, film.h_m_m, film.balance.reynolds.pressure_pa, z_ip,
                          z_ip.copy(), q_ip, z_oop, z_oop.copy(), q_oop, None, lin_oop, film,
                          loads)

    def advance(self, st: ModalState, point: CrankPoint) -> ModalState:
        """Advance the converged state to ``point`` (substeps where needed)."""
        new, substeps = self._advance(st, point.time_deg, 0)
        return replace(new, substeps=substeps)

    def _advance(self, st: ModalState, th1: float, level: int) -> tuple[ModalState, int]:
        try:
            return self._step(st, th1, level), 1
        except (ConvergenceError, StepRejected) as err:
            if level >= self.elastic.max_substep_level:
                where = dict(getattr(err, "where", {}) or {})
                where.update({"crank_angle_deg": th1, "substep_level": level})
                raise ConvergenceError(
                    f"elastic cycle step failed at the finest substep: {err.message}",
                    where) from err
            mid = 0.5 * (st.time_deg + th1)
            s1, n1 = self._advance(st, mid, level + 1)
            s2, n2 = self._advance(s1, th1, level + 1)
            return s2, n1 + n2

    def _step(self, st: ModalState, th1: float, level: int = 0) -> ModalState:
        """One (sub)step to ``th1``: fixed point of the films and the modal steps."""
        inp = self.inputs(th1)
        dt = (th1 - st.time_deg) / (6.0 * self.rpm)
        dt_film = dt if self.options.squeeze else None
        tol = self.elastic.film_tol
        in_plane = _InPlaneIterate(self, st, dt) if self.ip_block.n else None
        out_of_plane = _OutOfPlaneIterate(self, st, dt) if self.oop_block.n else None
        where = {"crank_angle_deg": th1}
        p_init = st.pressure_pa
        it = 0
        change = math.inf
        hist: list[float] = []
        accepted = False
        while it < self.elastic.max_iterations:
            it += 1
            x_ip, v_ip = (in_plane.x, in_plane.v) if in_plane else (st.x_ip, st.v_ip)
            x_oop, v_oop = ((out_of_plane.x, out_of_plane.v) if out_of_plane
                            else (st.x_oop, st.v_oop))
            film = self.film.evaluate(inp, st.h_m_m, self.motion(x_ip, v_ip, x_oop, v_oop),
                                      dt_film, p_init)
            p_init = film.balance.reynolds.pressure_pa
            film_scale = max(film.h_min_m, self.film.roughness.sigma_m)
            change = 0.0
            if in_plane:
                change = max(change, in_plane.update(film, it, tol, film_scale))
            if out_of_plane:
                change = out_of_plane.update(film, inp, change, tol, film_scale, where)
            if change <= tol:
                accepted = True
                break
            hist.append(change)
            if it >= 8 and change > 0.5 * min(hist[-7:-1]):
                # stalled: at the rounding floor (accept) or cycling (halve the step)
                if change <= STALL_ACCEPT * tol:
                    self.n_stalled += 1
                    accepted = True
                break
        if not accepted:
            raise StepRejected("fixed point on the liner film did not converge",
                               {"crank_angle_deg": th1, "iteration": it, "change": change})
        if out_of_plane and level < self.elastic.max_substep_level:
            self.groove_modes.check_landing(st.x_oop, out_of_plane.x_acc, where)
            self.groove_modes.check_stiffening(st.lin_oop, out_of_plane.loads.lin, dt, where)
        return self._converged(st, th1, film, in_plane, out_of_plane, it)

    @staticmethod
    def _converged(st: ModalState, th1: float, film: FilmState,
                   in_plane: _InPlaneIterate | None,
                   out_of_plane: _OutOfPlaneIterate | None, iterations: int) -> ModalState:
        """The state at ``th1`` from the accepted iterates (unchanged blocks carry over)."""
        new = replace(st, time_deg=th1, h_m_m=film.h_m_m,
                      pressure_pa=film.balance.reynolds.pressure_pa,
                      lin_ip=in_plane.lin if in_plane else None, lin_oop=None, film=film,
                      groove=None, iterations=iterations, substeps=1)
        if in_plane:
            new = replace(new, x_ip=in_plane.x_acc, v_ip=in_plane.v_acc, q_ip=in_plane.q_acc)
        if out_of_plane:
            loads = out_of_plane.loads
            new = replace(new, x_oop=out_of_plane.x_acc, v_oop=out_of_plane.v_acc,
                          q_oop=loads.modal_external, lin_oop=loads.lin, groove=loads)
        return new

    # --------------------------------------------------------------------- CycleModel
    def record(self, st: ModalState, point: CrankPoint) -> dict[str, Any]:
        """The result row of ``st`` at the in-cycle crank angle of ``point``."""
        return record_row(self, st, point.theta_deg)

    def periodicity_error(self, end: ModalState, recorder: Recorder) -> float:
        """``|h_m(720) - h_m(0)| / h_m(0)``; full model: also the mean groove position's
        change relative to the axial clearance."""
        hm0 = recorder.value("h_m_m", 0)
        gap0 = recorder.value("ring_axial_position_m", 0)
        per_err = abs(end.h_m_m - hm0) / hm0
        if self.full:
            gap_end = float(np.mean(self.lower_gap(end.x_oop)))
            clearance = self.groove_modes.groove.axial_clearance_m
            per_err = max(per_err, abs(gap_end - gap0) / clearance)
        return per_err


def _check_two_way(basis: ModalBasis, ring: Any, groove: Groove) -> None:
    """Inputs the two-way twist needs: twist inertia in the basis, a land on the flank.

    A basis without twist inertia cannot carry a torque's direct twist (it converges to
    the twist minus ``K_bb^-1 Phi``, docs/twist_kernels.md s.2).
    """
    if not basis.rotary_inertia_kg_m > 0.0:
        raise InputError("basis", basis.provenance.get("method", "basis"),
                         "a basis with twist inertia for twist_coupling = 'two-way' "
                         "(--twist-inertia; twist_inertia=True), since a basis without it "
                         "misses the direct twist of a torque (docs/twist_kernels.md s.2)")
    if groove.land_width_m > ring.radial_thickness_m:
        raise InputError("groove.land_width_m", groove.land_width_m,
                         f"<= ring.radial_thickness_m = {ring.radial_thickness_m:.6g} m "
                         "for the two-way twist (the land covers the flank from the "
                         "ring's back outward)")


class _InPlaneIterate:
    """In-plane modes during one step's fixed point.

    Exact step of (modes + film linearised at the last linearisation); the linearisation
    is reused while the fixed point converges fast, and refreshed at the current iterate
    otherwise. The in-plane loads are all film forces (the applied load's pattern is
    constant in time): the film force is held at its end value with the linear part
    exact, as for the groove films (see :meth:`GrooveModes.solve`).
    """

    def __init__(self, stepper: ElasticStepper, st: ModalState, dt: float) -> None:
        self.stepper, self.st, self.dt = stepper, st, dt
        self.lin, self.fresh = st.lin_ip, False
        self.x, self.v = st.x_ip, st.v_ip
        self.change = math.inf
        self.operator: StepOperator | None = None
        if self.lin is not None:
            self.operator = stepper.ip_operator(self.lin, dt)
            f0 = st.q_ip + self.lin[0] @ st.x_ip + self.lin[1] @ st.v_ip
            self.x, self.v = self.operator.apply(st.x_ip, st.v_ip, f0, f0)     # predictor

    def update(self, film: FilmState, it: int, tol: float, film_scale: float) -> float:
        """Step from the iterate's film forces; returns the relative change of ``w``."""
        if self.lin is None or (it >= 2 and not self.fresh and self.change > tol):
            self.lin, self.fresh = self.stepper.linearise_ip(film), True
            self.operator = self.stepper.ip_operator(self.lin, self.dt)
        ip, st = self.stepper.ip_block, self.st
        kf, cf = self.lin
        q1 = ip.pw @ film.radial_residual_n_m
        held = q1 + kf @ self.x + cf @ self.v
        xn, vn = self.operator.apply(st.x_ip, st.v_ip, held, held)
        dw = np.max(np.abs((xn - self.x) @ ip.w))
        dwd = np.max(np.abs((vn - self.v) @ ip.w)) * self.dt
        self.change = max(dw, dwd) / film_scale
        self.q_acc, self.x_acc, self.v_acc = q1, self.x, self.v
        self.x, self.v = xn, vn
        return self.change


class _OutOfPlaneIterate:
    """Out-of-plane modes during one step's fixed point (inner loop: groove films <->
    modes with the liner friction of the outer iterate held)."""

    def __init__(self, stepper: ElasticStepper, st: ModalState, dt: float) -> None:
        self.stepper, self.st, self.dt = stepper, st, dt
        oop = stepper.oop_block
        kg, cg = st.lin_oop
        f0 = st.q_oop + st.groove.modal_film + kg @ st.x_oop + cg @ st.v_oop
        self.x, self.v = coupled_step(st.x_oop, st.v_oop, f0, f0, dt, oop.k0() + kg,
                                      oop.c0() + cg)
        self.torque: LinerTorque | None = None      # two-way twist: reused in the step

    def update(self, film: FilmState, inp: CrankInputs, change: float, tol: float,
               film_scale: float, where: dict[str, Any]) -> float:
        """Groove step with the film's friction; returns ``change`` raised by the
        relative change of the twist and of the face's axial velocity."""
        stepper, st = self.stepper, self.st
        oop = stepper.oop_block
        beta0 = film.motion.beta_rad
        uf0 = film.face_axial_velocity_m_s
        u_ref = max(abs(film.sliding_speed_m_s), 0.1)
        self.torque = stepper.liner_torque(film, self.torque)
        self.loads, self.x_acc, self.v_acc, self.x, self.v = stepper.groove_modes.solve(
            st.q_oop, st.x_oop, st.v_oop, self.dt, self.x, self.v, inp.cylinder_pressure_pa,
            inp.piston_acceleration_m_s2, film.friction.total_n_m, where,
            velocity_tol_m_s=tol * u_ref, torque=self.torque)
        dbeta = np.max(np.abs(self.x @ oop.beta - beta0)) * 0.5 * stepper.film.b
        duf = np.max(np.abs(self.v @ oop.u - 0.5 * stepper.film.d * (self.v @ oop.beta)
                            - uf0))
        # the film responds to the relative change of the sliding speed
        return max(change, dbeta / film_scale, duf / u_ref)

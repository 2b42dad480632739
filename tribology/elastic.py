"""Elastic ring tribodynamics over the engine cycle: in-plane and full 3-D models.

The ring is described by any :class:`analytic.modal_basis.ModalBasis` (closed-form or
finite-element; this module never knows which). Its deflection is a sum of mass-normalised
modes (paper eqs. 10-11 and the in-plane analogue)::

    w(phi, t) = sum_n W_n(phi) xi_n(t)      (radial, + outward: docs/design.md s.2)
    u(phi, t) = sum_n U_n(phi) xi_n(t),  beta(phi, t) = sum_n B_n(phi) xi_n(t)

and every modal coordinate obeys eq. (16), ``xi'' + 2 zeta omega xi' + omega^2 xi = Q``,
with ``Q_n = integral (f_w W_n + f_u U_n) R dphi`` (eq. 17; ``zeta = 0`` by default, as
the paper).

Models (``model=``)
-------------------
``"in-plane"``
    The ring's bulk radial position is the film offset ``h_m`` of the rigid model (the
    in-plane rigid-body modes are not integrated: the load balance sets ``h_m``), and the
    **elastic** in-plane modes add ``w(phi, t)``. At ``N`` circumferential stations
    ``phi_j`` (midpoints of ``N`` equal arcs of ``[0, alpha]``) the film is (eq. 32, with
    ``w`` outward so that it thins the film)::

        h(x, phi_j) = h_m + s(x) - w(phi_j),    dh/dt = dh_m/dt - dw/dt(phi_j)

    In a distorted bore (``ElasticOptions.bore_distortion_m``) the liner is at
    ``R_bore + delta(theta)`` (``delta`` + outward), a static offset of each station's film::

        h(x, phi_j) = h_m + s(x) - w(phi_j) + delta(theta_j),
        delta(theta) = sum_{n>=2} A_n cos(n (theta - theta_n)),
        theta_j = phi_j + theta_gap - (pi + alpha/2)

    (``theta`` the bore angle from the thrust side, ``theta_gap`` the gap centre's,
    :func:`station_bore_angles`); the non-uniform film loads the elastic modes, which
    conform the ring partly to the bore.

    Each station is one line of the Reynolds equation (eq. 31) without side leakage
    (the paper's assumption; :func:`tribology.reynolds.solve_balance` with uncoupled
    lines), solved together with the mean load balance
    ``mean_j (W_h + W_a)_j = mean_j F_j`` for ``h_m``, ``F_j = (p_e,j + p_gas) b``. The
    residual radial line load ``F_R,j = F_j - W_h,j - W_a,j`` (outward +) drives the
    elastic modes.
``"full"``
    In addition, **all** out-of-plane modes, rigid ones included: the rigid axial
    translation is the ring's position in its groove relative to the piston (lower gap
    ``h_lo = h_lo,0 + u``, upper gap ``c - h_lo``), the two rigid tilts and the elastic
    modes its warping and twist. The modal equations are written in the piston frame, so
    the piston acceleration enters as the d'Alembert load ``-m a_piston``. Axial line load
    (eq. 46, + toward the combustion chamber)::

        F_A = -(p_cyl - p_cc) d + f_t - m a_piston + R_lo - R_up

    with ``d`` the ring's radial thickness (the net gas force on its faces, paper: "F_g is
    the net gas force"), ``f_t`` the liner friction on the ring (eqs. 41-45,
    :mod:`tribology.friction`), ``R_lo``, ``R_up`` the land reactions
    (:mod:`tribology.groove`, eqs. 47-49, flooded below 10 um). The twist rotates the face
    profile (text after eq. 32): with ``beta`` right-handed about the tangent the upper
    part of the face moves outward, so ``s(x, phi) = s(x) cos beta - x sin beta``; the
    ring's axial velocity ``du/dt - (d/2) dbeta/dt`` of the face changes the sliding speed,
    ``U = -(V_piston + du_face/dt)``.

Time integration (the paper's Fig. 4 loop, made implicit): an exponential integrator with
the films linearised at the iterate, fixed-point iterations and step halving
(:mod:`tribology.elastic_step`). The modules: :mod:`tribology.stations` (stations, modal
projection), :mod:`tribology.bore`, :mod:`tribology.liner_film`,
:mod:`tribology.ring_groove`, :mod:`tribology.runin` (run-in to the periodic state, shared
with the rigid cycle), :mod:`tribology.results`.

Conventions shared with the rigid cycle (:mod:`tribology.cycle`; same
:class:`~tribology.cycle.CycleOptions`): pressure datum = crankcase, sliding speed =
liner relative to the ring, friction + toward the combustion chamber, totals =
per-unit-length station means x bore circumference (liner side) or integrals over the
ring arc (groove). Line loads along the ring are taken per unit length of the centroid line
and of the liner alike (thin ring, ``R_bore / R = 0.9996``).

Each station's film and friction use its own sliding speed ``U_j``
(``ElasticOptions.per_station_sliding_speed``; its spread about the station mean is
recorded, ``sliding_speed_spread_m_s``). Limitations (documented, with the quantity that
shows them in the result): the land films are parallel (eq. 47; twist does not wedge
them, so eq. 48's sliding term vanishes); the in-plane rigid translations are not
integrated, so a load pattern with a first harmonic (net lateral force) is not balanced
(the same holds for the first harmonic that a distorted bore's film load has over the
split ring's arc).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from analytic._infra.checks import check_instance
from analytic.errors import InputError
from analytic.modal_basis import ModalBasis
from analytic.params import param, validate
from tribology.bore import (  # re-exported
    MAX_BORE_DISTORTION_M,
    bore_distortion,
    check_bore_distortion,
    station_bore_angles,
)
from tribology.cycle import (  # re-exported
    ARRAYS,
    LOAD_RESIDUAL_LIMIT,
    CycleOptions,
    CycleResult,
    cycle_steps,
)
from tribology.elastic_step import ElasticStepper
from tribology.groove import Groove
from tribology.profile import FaceProfile
from tribology.results import (  # re-exported
    ELASTIC_ARRAYS,
    FIELD_ARRAYS,
    ElasticCycleResult,
    as_setting,
    input_settings,
)
from tribology.results import ELASTIC_FORMAT as FORMAT
from tribology.ring_groove import STALL_ACCEPT, ring_in_groove  # re-exported
from tribology.runin import CrankGrid, Recorder, run_to_periodic, start_provenance
from tribology.stations import (  # re-exported
    StationQuadrature,
    modal_forces,
    static_deflection,
    station_grid,
)

__all__ = [
    "ARRAYS", "ELASTIC_ARRAYS", "FIELD_ARRAYS", "FORMAT", "LOAD_RESIDUAL_LIMIT",
    "MAX_BORE_DISTORTION_M", "MODELS", "STALL_ACCEPT", "CycleOptions", "CycleResult",
    "ElasticCycleResult", "ElasticOptions", "StationQuadrature", "bore_distortion",
    "cycle_steps", "modal_forces", "ring_in_groove", "run_elastic_cycle",
    "static_deflection", "station_bore_angles", "station_grid",
]

MODELS = ("in-plane", "full")
TWIST_COUPLINGS = ("one-way", "two-way")


@dataclass(frozen=True)
class ElasticOptions:
    """Options of the elastic models (discretisation, modes, iteration)."""

    n_stations: int = param(48, unit="-", ge=2, le=2048,
                            doc="circumferential stations of the liner film (midpoints of "
                                "equal arcs of [0, alpha])",
                            source="ringdyn: resolves 10 in-plane modes (~11 half-waves)")
    n_modes_in_plane: int | None = param(
        None, unit="-", ge=0, doc="lowest elastic in-plane modes used (None: all in the basis)")
    n_modes_out_of_plane: int | None = param(
        None, unit="-", ge=0,
        doc="lowest elastic out-of-plane modes used, rigid ones always (None: all)")
    modal_damping_ratio: float = param(0.0, unit="-", ge=0.0, lt=1.0,
                                       doc="modal damping ratio zeta of every elastic mode",
                                       source="paper eq. (16): undamped")
    twist_profile: bool = param(True, doc="twist rotates the face profile "
                                          "(s cos beta - x sin beta, text after eq. 32)")
    axial_sliding: bool = param(True, doc="the ring's axial velocity in the groove adds to "
                                          "the sliding speed (full model)")
    per_station_sliding_speed: bool = param(
        True, doc="each station's film and friction use its own sliding speed U_j (the "
                  "axial and twist velocities vary round the ring); False: the station "
                  "mean of U for every station (one U per Reynolds solve, as before)",
        source="ringdyn option (docs/elastic_model.md s.7); False reproduces the "
               "station-mean results bit for bit")
    boundary_friction_velocity_m_s: float = param(
        1e-3, unit="m/s", ge=0.0, le=1.0,
        doc="velocity scale U_r of the regularised Coulomb boundary friction "
            "tanh(U/U_r) at a sliding reversal (0: sign(U)); the elastic ring's own axial "
            "velocity sets U there and the sharp sign makes the fixed point cycle",
        source="ringdyn (docs/elastic_model.md s.7): 1 mm/s, 1e-4 of the mean piston "
               "speed; changes results only while |U| < ~20 U_r")
    pressure_pattern: tuple[float, ...] = param(
        (), unit="-",
        doc="relative cosine harmonics a_k (k = 1, 2, ...) of the ring elastic pressure "
            "about the ring back: p_e(phi) = p_e (1 + sum a_k cos(k (phi - alpha/2))); "
            "() = uniform-pressure ring",
        source="paper: uniform elastic pressure; patterns (oval, pear) are ring designs")
    bore_distortion_m: tuple[float, ...] = param(
        (), unit="m",
        doc="bore out-of-roundness: amplitudes A_n of the Fourier orders n = 2, 3, 4, ... "
            "of the bore radius, R_bore + sum A_n cos(n (theta - theta_n)), + outward "
            "(thickens the film); order 0 (the radius) and 1 (a rigid shift) are excluded; "
            "() = round bore",
        source="ringdyn option (docs/design.md s.6, RINGPAK; paper introduction, refs. 10-13)")
    bore_distortion_phase_deg: tuple[float, ...] = param(
        (), unit="deg",
        doc="theta_n: bore angle (from the thrust side) of a maximum of each order of "
            "bore_distortion_m; same length, or () = all 0")
    gap_position_deg: float = param(
        0.0, unit="deg", ge=-360.0, le=360.0,
        doc="bore angle of the ring gap's centre from the thrust side (theta increases with "
            "phi); the ring back phi = alpha/2 sits at theta = gap_position - 180",
        source="docs/design.md s.2: the gap's position in the bore is a case value")
    film_tol: float = param(1e-6, unit="-", gt=0.0, le=1e-2,
                            doc="fixed-point tolerance: change of film / gap per iteration "
                                "relative to the smallest film / gap")
    max_iterations: int = param(30, unit="-", ge=1, le=1000,
                                doc="fixed-point iterations per (sub)step before halving")
    max_substep_level: int = param(12, unit="-", ge=0, le=30,
                                   doc="a step may be halved this many times")
    twist_coupling: str = param(
        "one-way", choices=TWIST_COUPLINGS,
        doc="full model: 'one-way' = the paper's Phi_F = 0 (twist turns the face, no "
            "torque acts); 'two-way' = the liner friction, face-pressure and land moments "
            "act on the twist through twisted land films (needs a basis with twist "
            "inertia)",
        source="paper: Phi_F = 0; two-way: docs/elastic_model.md s.8")

    def __post_init__(self) -> None:
        validate(self)
        pat = tuple(float(a) for a in self.pressure_pattern)
        if not all(math.isfinite(a) for a in pat) or sum(abs(a) for a in pat) >= 1.0:
            raise InputError("ElasticOptions.pressure_pattern", self.pressure_pattern,
                             "finite harmonics with sum |a_k| < 1 (pressure stays > 0)")
        object.__setattr__(self, "pressure_pattern", pat)
        amp, ph = check_bore_distortion(self.bore_distortion_m,
                                        self.bore_distortion_phase_deg)
        object.__setattr__(self, "bore_distortion_m", amp)
        object.__setattr__(self, "bore_distortion_phase_deg", ph)


def run_elastic_cycle(ring: Any, engine: Any, gas: Any, lubricant: Any, roughness: Any,
                      liner: Any, operating_point: Any, *, basis: ModalBasis,
                      model: str = "in-plane", groove: Groove | None = None,
                      profile: FaceProfile | None = None, step_deg: float = 0.25,
                      n_x: int = 200, options: CycleOptions | None = None,
                      elastic: ElasticOptions | None = None,
                      progress: Callable[..., None] | None = None,
                      provenance: dict[str, Any] | None = None) -> ElasticCycleResult:
    """Elastic ring tribodynamics over the 720 deg cycle, driven by a modal basis.

    Parameters
    ----------
    ring : analytic.ring.Ring
        Face-width ``b``, radial thickness ``d``, elastic pressure, material.
    engine, gas, lubricant, roughness, liner, operating_point
        :mod:`tribology.params` dataclasses (as :func:`tribology.cycle.run_cycle`).
    basis : ModalBasis
        Modes of the ring (any producer). ``"in-plane"`` uses its elastic in-plane modes
        (zero is allowed: then the model is the rigid ring on ``n_stations`` lines);
        ``"full"`` also needs its out-of-plane modes with the rigid ones.
    model : {"in-plane", "full"}
        Elastic model (module docstring).
    groove : Groove, optional
        Piston groove of the full model (default :class:`Groove`).
    profile : FaceProfile, optional
        Face profile ``s(x)`` (default 10 um parabola).
    step_deg : float
        Crank-angle step (deg), a divisor of 720; steps are halved where needed.
    n_x : int
        Nodes across the face-width.
    options : CycleOptions, optional
        Conventions and tolerances shared with the rigid cycle.
    elastic : ElasticOptions, optional
        Stations, modes, damping, iteration.
    progress : callable, optional
        ``progress(crank_angle_deg, total_deg=720.0, **info)`` about every 1 %.
    provenance : dict, optional
        Extra provenance stored with the result (e.g. the case hash).

    Returns
    -------
    ElasticCycleResult

    Raises
    ------
    InputError
        Bad model, basis or option.
    ConvergenceError
        A step failed even at the finest substep; ``partial`` holds the result so far.
    """
    t_start = time.perf_counter()
    _check_model(model)
    check_instance("basis", basis, ModalBasis, "an analytic.modal_basis.ModalBasis")
    profile = FaceProfile() if profile is None else profile
    options = CycleOptions() if options is None else options
    elastic = ElasticOptions() if elastic is None else elastic
    groove = Groove() if groove is None else groove
    n_steps = cycle_steps(step_deg, n_x)
    basis.check_ring(ring)          # a basis of another ring would give wrong loads silently
    stepper = ElasticStepper(ring, engine, gas, lubricant, roughness, liner, operating_point,
                             basis, model == "full", groove, profile, n_x, options, elastic)
    settings = {
        **input_settings(model, ring, engine, gas, lubricant, roughness, liner,
                         operating_point, profile, options),
        **_elastic_settings(stepper, basis, elastic, groove, step_deg, n_x)}
    prov = start_provenance(provenance, basis=basis.provenance)
    rec = Recorder(_row_shapes(n_steps, stepper.n_stations, stepper.n_modes_total),
                   ("iterations", "substeps", "modal_iterations"))
    run = run_to_periodic(
        stepper, CrankGrid.from_options(step_deg, n_steps, options.lead_in_deg), rec,
        periodic_tol=options.periodic_tol, max_cycles=options.max_cycles, progress=progress,
        partial=lambda: ElasticCycleResult(rec.arrays(), settings, dict(prov),
                                           complete=False))
    prov.update({"periodicity_error": run.periodicity_error, "cycles_run": run.cycles_run,
                 "periodic": run.periodic, "elapsed_s": time.perf_counter() - t_start,
                 "film_evaluations": stepper.film.evaluations,
                 "sensitivity_solves": stepper.film.sensitivity_solves,
                 "stalled_accepted": stepper.n_stalled})
    return ElasticCycleResult(rec.arrays(), settings, prov, complete=True)


def _check_model(model: str) -> None:
    if model not in MODELS:
        import difflib

        close = difflib.get_close_matches(str(model), MODELS, n=1)
        raise InputError("model", model, "one of: " + ", ".join(MODELS),
                         f"did you mean {close[0]!r}?" if close else "")


def _row_shapes(n_steps: int, n_stations: int, n_modes: int) -> dict[str, tuple[int, ...]]:
    """Shapes of the recorded series: scalars per step, fields per station or mode."""
    shapes: dict[str, tuple[int, ...]] = {k: (n_steps,) for k in (*ARRAYS, *ELASTIC_ARRAYS)}
    for k in FIELD_ARRAYS:
        shapes[k] = (n_steps, n_modes if k.startswith("modal_") else n_stations)
    return shapes


def _elastic_settings(stepper: ElasticStepper, basis: ModalBasis, elastic: ElasticOptions,
                      groove: Groove, step_deg: float, n_x: int) -> dict[str, Any]:
    """Settings entries of an elastic run after the inputs (grid, modes, stations)."""
    modes = [{"basis_index": int(i), "label": lab,
              "frequency_hz": float(om / (2 * math.pi))}
             for blk in (stepper.ip_block, stepper.oop_block)
             for i, lab, om in zip(blk.index, blk.labels, blk.omega, strict=True)]
    film = stepper.film
    return {
        "elastic": as_setting(elastic), "groove": as_setting(groove) if stepper.full else None,
        "step_deg": step_deg, "n_x": n_x, "n_stations": stepper.n_stations,
        "stations_phi_rad": stepper.phi_rad, "modes": modes,
        "stations_bore_angle_rad": stepper.theta_bore_rad,
        "bore_distortion_at_stations_m": (np.zeros(stepper.n_stations)
                                          if stepper.bore_offset_m is None
                                          else stepper.bore_offset_m),
        "basis_method": basis.provenance.get("method"),
        "ring_elastic_pressure_pa": film.p_e, "composite_modulus_pa": film.e_comp,
        "circumference_m": stepper.circumference,
        "groove_viscosity_pa_s": stepper.groove_viscosity_pa_s,
        "conventions": {
            "x": "axial across the face, + toward the combustion chamber",
            "w": "radial, + outward (thins the film: h = h_m + s - w + delta)",
            "delta": "bore distortion at the station, + outward (thickens the film)",
            "theta": "bore angle from the thrust side, increasing with phi; gap "
                     "centre at gap_position_deg",
            "u": "axial, + toward the combustion chamber, relative to the piston",
            "beta": "twist, right-handed about the tangent (s cos b - x sin b)",
            "sliding_speed": "liner relative to the ring, station mean",
            "friction_force": "axial force on the ring, + toward the combustion chamber",
            "totals": "liner: station mean x bore circumference; groove/axial: "
                      "integral over the ring arc"},
    }

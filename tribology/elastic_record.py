"""One result row of the elastic cycle (:data:`tribology.results.ARRAYS`, ``ELASTIC_ARRAYS``,
``FIELD_ARRAYS``) from a converged modal state.

Totals: liner loads and friction are station means x bore circumference; groove and axial
forces are integrals over the ring arc (docs/design.md s.5).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from tribology.elastic_step import ElasticStepper, ModalState


def record_row(stepper: ElasticStepper, st: ModalState, theta_deg: float) -> dict[str, Any]:
    """The row of ``st`` at the in-cycle crank angle ``theta_deg``."""
    out = _liner_row(stepper, st, theta_deg)
    out.update(_groove_row(stepper, st, theta_deg) if stepper.full
               else _no_groove_row(stepper, theta_deg))
    return out


def _liner_row(stepper: ElasticStepper, st: ModalState, th: float) -> dict[str, Any]:
    """Liner film, friction and ring-deflection entries of a row."""
    film = st.film
    inp = stepper.inputs(th)
    fr = film.friction or stepper.film.friction(film)
    bal = film.balance
    circ = stepper.circumference
    f_mean = float(np.mean(fr.total_n_m))
    u_j = film.station_sliding_speed_m_s
    w, beta = film.motion.w_m, film.motion.beta_rad
    return {
        "crank_angle_deg": th, "h_min_m": film.h_min_m, "h_m_m": film.h_m_m,
        "squeeze_velocity_m_s": film.squeeze_velocity_m_s,
        "sliding_speed_m_s": film.sliding_speed_m_s,
        "cylinder_pressure_pa": inp.cylinder_pressure_pa,
        "radial_load_n": float(np.mean(inp.radial_load_n_m)) * circ,
        "hydrodynamic_load_n": float(np.mean(film.hydrodynamic_n_m)) * circ,
        "asperity_load_n": float(np.mean(film.asperity_n_m)) * circ,
        "viscous_friction_n": float(np.mean(fr.viscous_n_m)) * circ,
        "boundary_friction_n": float(np.mean(fr.boundary_n_m)) * circ,
        "friction_force_n": f_mean * circ,
        "power_loss_w": abs(float(np.mean(fr.total_n_m * u_j))) * circ,
        "contact_area_fraction": float(np.mean(fr.contact_area_fraction)),
        "cavitated_fraction": float(np.mean(bal.reynolds.cavitated[:, 1:-1])),
        "iterations": bal.iterations, "load_residual": bal.residual,
        "reynolds_residual": bal.reynolds.residual,
        "w_min_m": float(w.min()), "w_max_m": float(w.max()),
        "station_h_min_spread_m": float(np.ptp(film.station_h_min_m)),
        "sliding_speed_spread_m_s": float(np.max(np.abs(u_j - film.sliding_speed_m_s))),
        "substeps": st.substeps, "modal_iterations": st.iterations,
        "w_m": w, "station_h_min_m": film.station_h_min_m,
        "radial_residual_n_m": film.radial_residual_n_m, "beta_rad": beta,
        "modal_coordinates": np.concatenate((st.x_ip, st.x_oop)),
        "modal_velocities": np.concatenate((st.v_ip, st.v_oop)),
        "twist_min_rad": float(beta.min()), "twist_max_rad": float(beta.max()),
    }


def _groove_row(stepper: ElasticStepper, st: ModalState, th: float) -> dict[str, Any]:
    """Ring-in-groove entries of a row (full model)."""
    ax = st.groove
    arc = stepper.station_length_m
    ud = float(np.mean(ax.axial_velocity_m_s))
    return {
        "ring_axial_position_m": float(np.mean(ax.lower_gap_m)),
        "groove_gap_lower_min_m": float(np.min(ax.lower_gap_m)),
        "groove_gap_upper_min_m": float(np.min(ax.upper_gap_m)),
        "ring_relative_axial_velocity_m_s": ud,
        "ring_axial_velocity_m_s": stepper.piston_velocity_m_s(th) + ud,
        "groove_reaction_lower_n": float(np.sum(ax.lower_reaction_n_m) * arc),
        "groove_reaction_upper_n": float(np.sum(ax.upper_reaction_n_m) * arc),
        "gas_axial_force_n": ax.gas_n_m * stepper.arc_m,
        "inertia_axial_force_n": ax.inertia_n_m * stepper.arc_m,
        "axial_force_n": float(np.sum(ax.axial_n_m) * arc),
        "u_m": ax.lower_gap_m - stepper.h_lo0, "groove_gap_lower_m": ax.lower_gap_m,
        "axial_force_n_m": ax.axial_n_m, **_twist_row(stepper, ax),
    }


#: A flank edge closer to its land than this many roughness sigmas is in corner contact
#: (Greenwood-Tripp load is below 1e-6 of its value at contact beyond ~4 sigma).
CORNER_CONTACT_SIGMAS = 3.0


def _twist_row(stepper: ElasticStepper, ax: Any) -> dict[str, Any]:
    """Torque line loads and flank-edge gaps (two-way twist; no torque acts otherwise)."""
    n = stepper.n_stations
    tw = ax.twist
    if tw is None:
        zero = np.zeros(n)
        gap = np.minimum(ax.lower_gap_m, ax.upper_gap_m)
        return {"torque_nm_m": zero, "torque_friction_nm_m": zero, "torque_face_nm_m": zero,
                "torque_lands_nm_m": zero, "torque_abs_max_nm_m": 0.0,
                "flank_gap_min_m": float(np.min(gap)), "corner_contact_fraction": 0.0}
    edges = np.stack([tw.lower_inner_gap_m, tw.lower_outer_gap_m, tw.upper_inner_gap_m,
                      tw.upper_outer_gap_m])
    limit = CORNER_CONTACT_SIGMAS * stepper.groove_modes.sigma
    # a corner touches when one edge of a land is in contact and the other is not
    corner = ((edges[0] < limit) ^ (edges[1] < limit)) | ((edges[2] < limit)
                                                         ^ (edges[3] < limit))
    return {"torque_nm_m": tw.torque_n, "torque_friction_nm_m": tw.friction_n,
            "torque_face_nm_m": tw.face_n, "torque_lands_nm_m": tw.lands_n,
            "torque_abs_max_nm_m": float(np.max(np.abs(tw.torque_n))),
            "flank_gap_min_m": float(np.min(edges)),
            "corner_contact_fraction": float(np.mean(corner))}


def _no_groove_row(stepper: ElasticStepper, th: float) -> dict[str, Any]:
    """In-plane model: the ring moves with the piston; no groove quantities."""
    return {"ring_axial_velocity_m_s": stepper.piston_velocity_m_s(th),
            "ring_axial_position_m": math.nan, "groove_gap_lower_min_m": math.nan,
            "groove_gap_upper_min_m": math.nan,
            "groove_gap_lower_m": np.full(stepper.n_stations, math.nan),
            "torque_abs_max_nm_m": 0.0, "flank_gap_min_m": math.nan,
            "corner_contact_fraction": 0.0}


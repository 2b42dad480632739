"""Torque line load of the liner film on the twisting ring, and its linearisation.

The running face carries the film pressure (hydrodynamic + asperity) and the liner
friction; their moments about the centroid (:mod:`tribology.section_loads`, eqs. S11-S12)
are the liner's torque line load on the out-of-plane modes. The face moment is stiff in
the twist (a film of ~1 um across a 1.15 mm face resists a tilt of the face with
~1e3 N m/m/rad against the ring's own ``E I_x / R^2 ~ 45 N m/m/rad``) and strongly damped
(the squeeze film of a tilting face), so the implicit modal step needs its linearisation
``k = -dm/dbeta``, ``c = -dm/d(dbeta/dt)``: a fixed point holding ``m`` would diverge.
Both come from two extra Reynolds solves at the film's ``h_m`` (warm-started), one with the
twist and one with the twist rate perturbed at every station; the stations are only weakly
coupled (through ``h_m`` and the circumferential flow), so the station-diagonal derivative
is the linearisation.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from tribology.reynolds import solve_reynolds
from tribology.ring_groove import LinerTorque
from tribology.section_loads import face_pressure_moment_n, friction_moment_n

#: Twist and twist-rate steps of the finite-difference linearisation (rad, -): the twist
#: step tilts the face edge by ~6 nm (0.6 % of a 1 um film); the rate step moves the
#: face edge at 1e-5 m/s (the Reynolds equation is linear in dh/dt off the cavity).
TWIST_STEP_RAD = 1e-5
EDGE_RATE_STEP_M_S = 1e-5


def face_moment_n(film_model: Any, film: Any) -> np.ndarray:
    """Face pressure moment at the stations (N m/m): hydrodynamic + asperity pressure."""
    p = film.balance.reynolds.pressure_pa + film.asperity_pressure_pa
    m = face_pressure_moment_n(p, film_model.x)
    return np.broadcast_to(m, (film_model.n_stations,)).copy()


def _perturbed_moment(film_model: Any, film: Any, motion: Any) -> np.ndarray:
    """Face moment of ``motion`` at the film's ``h_m`` (one warm-started solve per line)."""
    rows = slice(0, 1) if film.uniform else slice(None)
    prof, extra = film_model._profile(motion)
    h = prof[rows] + film.h_m_m
    hdot = film.squeeze_velocity_m_s + extra[rows]
    u_face = motion.axial_velocity_m_s - 0.5 * film_model.d * motion.beta_rate_rad_s
    # the lines' sliding speeds (one or per station) change with the face's axial velocity
    shift = (float(np.mean(film.face_axial_velocity_m_s - u_face))
             if film_model.axial_sliding else 0.0)
    u_lines = film.line_sliding_speed_m_s + shift
    sol = solve_reynolds(h, hdot, p_init=film.balance.reynolds.pressure_pa,
                         tol=film_model.options.reynolds_tol,
                         **film_model.reynolds_kw(u_lines, film.edges, film.uniform))
    pa = (film.asperity_pressure_pa if film_model.lumped
          else film_model.asperity(np.maximum(h, -10.0 * film_model.roughness.sigma_m))[0])
    m = face_pressure_moment_n(sol.pressure_pa + pa, film_model.x)
    return np.broadcast_to(m, (film_model.n_stations,))


def liner_torque(film_model: Any, film: Any, previous: LinerTorque | None = None
                 ) -> LinerTorque:
    """The liner's torque line load at ``film`` and the face moment's linearisation.

    ``previous``: a linearisation of the same (sub)step to reuse (its ``k``, ``c``; the
    moment and the reference twist are always those of ``film``). The fixed point then
    converges linearly instead of quadratically, at no extra Reynolds solve.

    Parameters
    ----------
    film_model : tribology.liner_film.LinerFilm
    film : tribology.liner_film.FilmState
        Must carry the station friction (full model).

    Returns
    -------
    LinerTorque
        ``friction_n`` (eq. S12, held over the step with the friction), ``face_n``
        (eq. S11) at the film's twist and twist rate, and ``k = -dm/dbeta`` (N m/m/rad),
        ``c = -dm/d(dbeta/dt)`` (N m s/m/rad) per station.
    """
    motion = film.motion
    m0 = face_moment_n(film_model, film)
    friction = friction_moment_n(film.friction.total_n_m, film_model.d)
    beta_ref = np.array(motion.beta_rad, dtype=float)
    rate_ref = np.array(motion.beta_rate_rad_s, dtype=float)
    if previous is not None:
        return LinerTorque(friction, m0, beta_ref, rate_ref, previous.stiffness_n,
                           previous.damping_n_s)
    db = TWIST_STEP_RAD
    m_b = _perturbed_moment(film_model, film, replace(motion,
                                                      beta_rad=motion.beta_rad + db))
    dr = EDGE_RATE_STEP_M_S / (0.5 * film_model.b)
    m_r = _perturbed_moment(film_model, film, replace(
        motion, beta_rate_rad_s=motion.beta_rate_rad_s + dr))
    film_model.sensitivity_solves += 2
    # the unperturbed reference re-solved the same way cancels the solver's tolerance
    m_ref = _perturbed_moment(film_model, film, motion)
    film_model.sensitivity_solves += 1
    return LinerTorque(friction, m0, beta_ref, rate_ref, stiffness_n=-(m_b - m_ref) / db,
                       damping_n_s=-(m_r - m_ref) / dr)

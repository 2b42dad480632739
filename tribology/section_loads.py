"""Moments of the ring's section loads about its centroid: the torque line load (issue 10).

Section coordinates (docs/elastic_model.md s.1): ``rho`` radial from the centroid, + outward
(toward the liner), ``z`` axial, + toward the combustion chamber; the twist ``beta`` is
right-handed about the tangent ``e_phi``. Since ``e_phi x e_r = -e_z`` and
``e_phi x e_z = e_r``, a twist moves the section point ``(rho, z)`` by
``beta (z e_r - rho e_z)``, so a force ``(f_r, f_z)`` applied there does the work
``beta (z f_r - rho f_z)`` and its work-conjugate moment is

    m = z f_r - rho f_z                                                    (S10)

per unit length of the centroid line (N m/m; thin ring: the section's faces are taken at
the centroid radius). The section is the rectangle ``|rho| <= d/2``, ``|z| <= b/2``:

* running face ``rho = d/2``: film pressure ``p(x)`` (hydrodynamic + asperity, pushing the
  ring inward, ``f_r = -p dx`` at ``z = x``) and liner friction ``f_t`` (axial, at
  ``rho = d/2``)::

      m_face = -integral p(x) x dx,      m_friction = -(d/2) f_t             (S11, S12)

* side faces on the groove lands: a land of wetted width ``L`` covers the flank from the
  ring's back ``rho_in = -d/2`` outward (the ring overhangs the piston by ``d - L`` toward
  the liner). With the land pressure ``p(y)``, ``y = rho - rho_in``, resultant ``R`` (+ away
  from the land) and moment ``M = integral (y - L/2) p dy`` about the land's mid-width
  ``rho_c = rho_in + L/2``::

      m_lower = -(rho_c R_lo + M_lo),    m_upper = rho_c R_up + M_up           (S13)

* gas pressures uniform over a flank or the back (the paper's gas model: cylinder pressure
  on the upper flank and the back, crankcase on the lower flank) have no moment about the
  centroid of the rectangle (``integral rho drho = integral z dz = 0``).

A uniform pressure over the whole boundary has no resultant and no moment (checked in the
tests). The gaps a twist opens across a land: the flank point at ``rho`` moves axially by
``u - beta rho``, so the lower gap is ``h_lo(rho) = h_lo,0 + u - beta rho`` and the upper
gap ``c - h_lo(rho)`` (:func:`land_edge_gaps`).
"""

from __future__ import annotations

import numpy as np

from analytic._infra.quadrature import trapz_rows


def friction_moment_n(friction_n_m: np.ndarray, radial_thickness_m: float) -> np.ndarray:
    """Moment of the liner friction about the centroid, eq. (S12) (N m/m).

    ``friction_n_m``: axial friction force on the ring per unit length (N/m, + toward the
    combustion chamber), acting on the running face ``rho = d/2``.
    """
    return -0.5 * float(radial_thickness_m) * np.asarray(friction_n_m, dtype=float)


def face_pressure_moment_n(pressure_pa: np.ndarray, x_m: np.ndarray) -> np.ndarray:
    """Moment of the running-face pressure about the centroid, eq. (S11) (N m/m).

    ``pressure_pa``: gauge pressure on the face, shape ``(n_lines, n_x)`` or ``(n_x,)``, on
    the uniform grid ``x_m`` (axial, centred on the face mid-width, + up).
    """
    x = np.asarray(x_m, dtype=float)
    p = np.atleast_2d(np.asarray(pressure_pa, dtype=float))
    return -trapz_rows(p * x[None, :], float(x[1] - x[0]))


def land_centre_m(radial_thickness_m: float, land_width_m: float) -> float:
    """``rho_c = -d/2 + L/2``: the land's mid-width from the centroid (m), eq. (S13)."""
    return -0.5 * float(radial_thickness_m) + 0.5 * float(land_width_m)


def land_edges_m(radial_thickness_m: float, land_width_m: float) -> tuple[float, float]:
    """``(rho_in, rho_out)``: the radial positions of a land's inner and outer edge from
    the centroid (m); the land covers the flank from the ring's back outward."""
    rho_in = -0.5 * float(radial_thickness_m)
    return rho_in, rho_in + float(land_width_m)


def land_edge_map(radial_thickness_m: float, land_width_m: float) -> np.ndarray:
    """``G = d(lower inner gap, lower outer gap)/d(u, beta)`` (2 x 2); the upper land's
    is ``-G``."""
    rho_in, rho_out = land_edges_m(radial_thickness_m, land_width_m)
    return np.array([[1.0, -rho_in], [1.0, -rho_out]])


def land_edge_gaps(lower_gap_m: np.ndarray, beta_rad: np.ndarray, radial_thickness_m: float,
                   land_width_m: float, axial_clearance_m: float
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Gaps at the inner and outer edges of the lower and upper land (m).

    ``lower_gap_m``: the lower gap of the centroid line's flank point, ``h_lo,0 + u``.
    Returns ``(lower_inner, lower_outer, upper_inner, upper_outer)``; rates follow by
    passing ``du/dt`` and ``dbeta/dt`` with ``axial_clearance_m = 0`` and the upper
    rates' sign (the upper gap closes as the lower opens).
    """
    rho_in, rho_out = land_edges_m(radial_thickness_m, land_width_m)
    h = np.asarray(lower_gap_m, dtype=float)
    b = np.asarray(beta_rad, dtype=float)
    lo_in, lo_out = h - b * rho_in, h - b * rho_out
    c = float(axial_clearance_m)
    return lo_in, lo_out, c - lo_in, c - lo_out


def land_moments_n(lower_n_m: np.ndarray, lower_moment_n: np.ndarray, upper_n_m: np.ndarray,
                   upper_moment_n: np.ndarray, land_centre_rho_m: float) -> np.ndarray:
    """Moment of both land reactions about the centroid, eq. (S13) (N m/m)."""
    rc = float(land_centre_rho_m)
    return (-(rc * np.asarray(lower_n_m) + np.asarray(lower_moment_n))
            + rc * np.asarray(upper_n_m) + np.asarray(upper_moment_n))

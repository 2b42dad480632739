"""Ring-liner friction: viscous shear plus boundary friction (paper eqs. 41-45).

Conventions (docs/design.md s.5 (ii), cavitated-zone shear s.5 (iv)):

* Frame: the ring face at rest at ``z = 0``, the liner sliding at ``U`` (liner velocity
  relative to the ring, + toward the combustion chamber) at ``z = h``. The Couette +
  Poiseuille velocity gives the shear stress (eq. 45 without side flow)

      liner:  tau_l = + (h/2) dp/dx + eta U / h
      ring :  tau_r = - (h/2) dp/dx + eta U / h

* **Friction force** ``F_f`` is reported as the axial force of the conjunction on the
  ring, + toward the combustion chamber (it has the sign of ``U``, i.e. it opposes the
  piston's motion). By default it is built from the **liner** shear: the force the film
  exerts on the moving liner is ``-integral tau_l``, and the power the liner drive puts
  into the conjunction is ``|F_f U|``. The ring-face shear (``surface="ring"``) is an
  option; the two differ by ``integral h dp/dx = [h p]_edges - integral p ds/dx``, the
  pressure on the edges and on the inclined face (x-momentum balance of the film,
  checked in the tests).
* Viscous friction (eq. 44) acts on the area not in asperity contact, locally:
  ``f_v = integral tau (1 - A_a/A) dx``; boundary friction (eq. 42) locally
  ``f_b = sign(U) integral (tau_0 A_a/A + varsigma p_a) dx``, ``tau_0`` the Eyring stress.
* Cavitated zone (Swift-Stieber gives no film content there): by default the lubricant
  crosses it as striations carried by the liner, with film fraction
  ``theta = q_in / (U rho h / 2)`` from the mass flow ``q_in`` entering the cavity
  (``= U rho h_rupture / 2`` at a Swift-Stieber rupture, so ``theta = h_rupture / h``); only
  Couette shear acts, on the fraction ``theta``: ``tau = theta eta U / h``
  (``cavity="film-fraction"``). Options: ``"full"`` (the whole gap sheared, an upper
  bound) and ``"none"`` (no shear in the cavity, a lower bound).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from analytic._infra.quadrature import trapz_rows
from analytic.errors import InputError

SURFACES = ("liner", "ring")
CAVITY_SHEAR = ("film-fraction", "full", "none")


@dataclass(frozen=True)
class FrictionResult:
    """Friction per unit circumferential length, averaged over stations (N/m).

    Attributes
    ----------
    viscous_n_m : float
        ``f_v`` on the chosen surface, eq. (44) (+ toward the combustion chamber, on the ring).
    boundary_n_m : float
        ``f_b``, eq. (42).
    total_n_m : float
        ``f_t = f_v + f_b``, eq. (41).
    liner_viscous_n_m, ring_viscous_n_m : float
        Viscous force from the liner and from the ring-face shear (both computed, for the
        balance check); ``viscous_n_m`` is one of them per ``surface``.
    contact_area_fraction : float
        Asperity contact area fraction averaged over the face, ``A_e / A`` (-).
    surface, cavity : str
        Conventions used.
    """

    viscous_n_m: float
    boundary_n_m: float
    total_n_m: float
    liner_viscous_n_m: float
    ring_viscous_n_m: float
    contact_area_fraction: float
    surface: str
    cavity: str

    def power_w_per_m(self, sliding_speed_m_s: float) -> float:
        """Friction power per unit circumferential length ``|f_t U|`` (W/m)."""
        return abs(self.total_n_m * sliding_speed_m_s)


def film_fraction(pressure_pa: np.ndarray, film_m: np.ndarray, cavitated: np.ndarray, *,
                  dx_m: float, sliding_speed_m_s: float | np.ndarray,
                  density_kg_m3: np.ndarray, viscosity_pa_s: np.ndarray) -> np.ndarray:
    """Lubricant film fraction ``theta`` (1 in full film, ``<= 1`` in a cavity).

    ``theta = q_in / (U rho h / 2)`` with ``q_in`` the mass flow per unit length through
    the cell face entering each cavitated run of nodes from upstream (the discrete flux
    ``-k (p_{i+1} - p_i) / (12 dx) + U (rho h)_{i+1/2} / 2``, ``k = rho h^3 / eta``).

    Parameters
    ----------
    pressure_pa, film_m, cavitated, density_kg_m3, viscosity_pa_s : ndarray (n_y, n_x)
        Nodal fields of a Reynolds solution.
    dx_m : float
        Node spacing (m).
    sliding_speed_m_s : float or ndarray, shape (n_y,)
        ``U`` (m/s), one for all lines or one per line.
    """
    p = np.atleast_2d(pressure_pa)
    h = np.atleast_2d(film_m)
    cav = np.atleast_2d(cavitated)
    theta = np.ones(p.shape)
    u = line_speeds(sliding_speed_m_s, p.shape[0])
    if not np.any(u != 0.0) or not cav.any():
        return theta
    rho = np.atleast_2d(density_kg_m3)
    k = rho * h**3 / np.atleast_2d(viscosity_pa_s)
    kf = 0.5 * (k[:, 1:] + k[:, :-1])
    q = -kf * np.diff(p, axis=1) / (12.0 * dx_m) + 0.25 * u * (rho[:, 1:] * h[:, 1:]
                                                              + rho[:, :-1] * h[:, :-1])
    # lines with U < 0 march against x: mirror them, so "upstream" is the lower index
    back = np.broadcast_to(u < 0, (p.shape[0], 1))
    cav = np.where(back, cav[:, ::-1], cav)
    q = np.where(back, -q[:, ::-1], q)
    rho_h = rho * h
    rho_h = np.where(back, rho_h[:, ::-1], rho_h)
    ny, nx = cav.shape
    start = cav.copy()
    start[:, 1:] &= ~cav[:, :-1]
    # flux through the face just upstream of each run start (face i-1 for node i)
    q_node = np.zeros((ny, nx))
    q_node[:, 1:] = q
    idx = np.where(start, np.arange(nx)[None, :], 0)
    np.maximum.accumulate(idx, axis=1, out=idx)
    q_in = np.take_along_axis(q_node, idx, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):   # U = 0 lines: theta = 1 below
        th = np.clip(q_in / (0.5 * np.abs(u) * rho_h), 0.0, 1.0)
    theta_m = np.where(cav & (u != 0.0), th, 1.0)
    return np.where(back, theta_m[:, ::-1], theta_m)


def line_speeds(sliding_speed_m_s: float | np.ndarray, n_lines: int) -> float | np.ndarray:
    """``U`` (m/s) as a float or, one per line, as a column ``(n_lines, 1)``."""
    if np.ndim(sliding_speed_m_s) == 0:
        return float(sliding_speed_m_s)
    u = np.asarray(sliding_speed_m_s, float)
    if u.shape != (n_lines,):
        raise InputError("sliding_speed_m_s", f"array of shape {u.shape}",
                         f"a float or an array of shape ({n_lines},), one per line")
    return u[:, None]


def line_friction(pressure_pa: np.ndarray, film_m: np.ndarray, cavitated: np.ndarray, *,
                  dx_m: float, sliding_speed_m_s: float | np.ndarray, density_kg_m3: np.ndarray,
                  viscosity_pa_s: np.ndarray, asperity_pressure_pa: np.ndarray | None = None,
                  contact_area_fraction: np.ndarray | None = None,
                  eyring_stress_pa: float = 0.0, boundary_shear_coefficient: float = 0.0,
                  surface: str = "liner", cavity: str = "film-fraction",
                  boundary_velocity_m_s: float = 0.0) -> dict[str, np.ndarray]:
    """Viscous + boundary friction per unit length of every line (station), eqs. 41-45.

    ``boundary_velocity_m_s`` ``U_r >= 0`` regularises the Coulomb law of the boundary
    friction at a sliding reversal: ``tanh(U / U_r)`` instead of ``sign(U)`` (0: the sharp
    sign). It differs from the sign by less than ``2 exp(-2 |U| / U_r)``, so away from
    ``|U| ~ 20 U_r`` results are unchanged to rounding; at ``U -> 0``, where the elastic
    ring's own axial velocity sets ``U``, it lets the fixed point converge instead of
    cycling between the two signs.

    Parameters are those of :func:`friction`; ``sliding_speed_m_s`` may also be an
    ``(n_y,)`` array, one speed per line (e.g. per station of an elastic ring: each
    line's Couette shear, film fraction and sign of the boundary friction use its own
    ``U``). Returns arrays of shape ``(n_y,)`` (N/m):
    ``viscous`` (on ``surface``), ``liner_viscous``, ``ring_viscous``, ``boundary``,
    ``total``, and the face-averaged ``contact_area_fraction`` (-). The elastic models
    need the friction of each station; :func:`friction` averages these.
    """
    if surface not in SURFACES:
        raise InputError("surface", surface, "one of: " + ", ".join(SURFACES))
    if cavity not in CAVITY_SHEAR:
        raise InputError("cavity", cavity, "one of: " + ", ".join(CAVITY_SHEAR))
    p = np.atleast_2d(np.asarray(pressure_pa, float))
    h = np.atleast_2d(np.asarray(film_m, float))
    cav = np.atleast_2d(np.asarray(cavitated, bool))
    eta = np.atleast_2d(np.asarray(viscosity_pa_s, float))
    u = line_speeds(sliding_speed_m_s, p.shape[0])
    dpdx = np.empty(p.shape)       # second-order central / one-sided differences
    dpdx[:, 1:-1] = (p[:, 2:] - p[:, :-2]) / (2.0 * dx_m)
    dpdx[:, 0] = (-3.0 * p[:, 0] + 4.0 * p[:, 1] - p[:, 2]) / (2.0 * dx_m)
    dpdx[:, -1] = (3.0 * p[:, -1] - 4.0 * p[:, -2] + p[:, -3]) / (2.0 * dx_m)
    dpdx[cav] = 0.0
    pois = 0.5 * h * dpdx
    couette = eta * u / h
    if cavity == "film-fraction":
        couette = couette * film_fraction(p, h, cav, dx_m=dx_m,
                                          sliding_speed_m_s=sliding_speed_m_s,
                                          density_kg_m3=density_kg_m3, viscosity_pa_s=eta)
    elif cavity == "none":
        couette = np.where(cav, 0.0, couette)
    ac = (np.zeros(p.shape) if contact_area_fraction is None
          else np.atleast_2d(np.asarray(contact_area_fraction, float)))
    wet = 1.0 - ac
    liner = trapz_rows((couette + pois) * wet, dx_m)
    ring = trapz_rows((couette - pois) * wet, dx_m)
    fv = liner if surface == "liner" else ring
    fb = np.zeros(p.shape[0])
    if np.any(u != 0.0) and (asperity_pressure_pa is not None
                             or contact_area_fraction is not None):
        pa = (np.zeros(p.shape) if asperity_pressure_pa is None
              else np.atleast_2d(np.asarray(asperity_pressure_pa, float)))
        # sign(U) of each line, 0 where U = 0 (no boundary friction without sliding)
        if boundary_velocity_m_s > 0.0:
            sign = np.tanh((u if np.ndim(u) == 0 else u[:, 0]) / boundary_velocity_m_s)
        else:
            sign = math.copysign(1.0, u) if np.ndim(u) == 0 else np.sign(u[:, 0])
        fb = sign * trapz_rows(eyring_stress_pa * ac + boundary_shear_coefficient * pa, dx_m)
    width = dx_m * (p.shape[1] - 1)
    return {"viscous": fv, "liner_viscous": liner, "ring_viscous": ring, "boundary": fb,
            "total": fv + fb, "contact_area_fraction": trapz_rows(ac, dx_m) / width}


def friction(pressure_pa: np.ndarray, film_m: np.ndarray, cavitated: np.ndarray, *,
             dx_m: float, sliding_speed_m_s: float, density_kg_m3: np.ndarray,
             viscosity_pa_s: np.ndarray, asperity_pressure_pa: np.ndarray | None = None,
             contact_area_fraction: np.ndarray | None = None, eyring_stress_pa: float = 0.0,
             boundary_shear_coefficient: float = 0.0, surface: str = "liner",
             cavity: str = "film-fraction") -> FrictionResult:
    """Viscous + boundary friction of the film per unit circumferential length (eqs. 41-45).

    Parameters
    ----------
    pressure_pa, film_m, cavitated : ndarray, shape (n_x,) or (n_y, n_x)
        Reynolds solution: nodal pressure (Pa), film (m), cavitated nodes.
    dx_m : float
        Node spacing across the face (m).
    sliding_speed_m_s : float
        ``U``, liner relative to ring, + toward the combustion chamber (m/s).
    density_kg_m3, viscosity_pa_s : ndarray
        Nodal rheology at the solution pressure.
    asperity_pressure_pa : ndarray, optional
        Local Greenwood-Tripp pressure ``p_a(h(x))`` (Pa); None = no asperity contact.
    contact_area_fraction : ndarray, optional
        Local asperity contact-area fraction ``A_a/A`` (-), eq. (43).
    eyring_stress_pa : float
        ``tau_0`` (Pa), eq. (42).
    boundary_shear_coefficient : float
        ``varsigma`` (-), eq. (42).
    surface : str
        ``"liner"`` (default, docs/design.md s.5 (ii)) or ``"ring"`` shear for ``f_v``.
    cavity : str
        Shear in the cavitated zone: ``"film-fraction"`` (default), ``"full"``, ``"none"``.

    Returns
    -------
    FrictionResult
        Station averages of :func:`line_friction`.
    """
    lines = line_friction(pressure_pa, film_m, cavitated, dx_m=dx_m,
                          sliding_speed_m_s=sliding_speed_m_s, density_kg_m3=density_kg_m3,
                          viscosity_pa_s=viscosity_pa_s,
                          asperity_pressure_pa=asperity_pressure_pa,
                          contact_area_fraction=contact_area_fraction,
                          eyring_stress_pa=eyring_stress_pa,
                          boundary_shear_coefficient=boundary_shear_coefficient,
                          surface=surface, cavity=cavity)
    m = {k: float(np.mean(v)) for k, v in lines.items()}
    return FrictionResult(viscous_n_m=m["viscous"], boundary_n_m=m["boundary"],
                          total_n_m=m["viscous"] + m["boundary"],
                          liner_viscous_n_m=m["liner_viscous"],
                          ring_viscous_n_m=m["ring_viscous"],
                          contact_area_fraction=m["contact_area_fraction"],
                          surface=surface, cavity=cavity)


def pressure_face_force(pressure_pa: np.ndarray, film_m: np.ndarray, profile_slope: np.ndarray,
                        *, dx_m: float) -> float:
    """``[h p]_edges - integral p ds/dx dx`` per unit length (N/m), station average.

    Pressure force on the film's two edge sections and on the inclined ring face; equals
    ``liner_viscous - ring_viscous`` (x-momentum balance of the film), computed here
    independently of the shear (uses the profile slope, not the pressure gradient).
    """
    p = np.atleast_2d(np.asarray(pressure_pa, float))
    h = np.atleast_2d(np.asarray(film_m, float))
    sl = np.atleast_2d(np.asarray(profile_slope, float))
    edges = h[:, -1] * p[:, -1] - h[:, 0] * p[:, 0]
    return float(np.mean(edges - trapz_rows(p * sl, dx_m)))

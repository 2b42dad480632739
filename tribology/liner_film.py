"""The liner film at the ring's circumferential stations (elastic models).

At ``N`` stations ``phi_j`` the film is (eq. 32, ``w`` outward so that it thins the film;
``delta`` the bore distortion, :mod:`tribology.bore`)::

    h(x, phi_j) = h_m + s(x, phi_j) - w(phi_j) + delta(theta_j),
    dh/dt = dh_m/dt - dw/dt(phi_j) - (ds/dbeta) dbeta/dt

with the twisted face profile ``s(x, phi) = s(x) cos beta - x sin beta`` (text after
eq. 32; full model). Each station is one line of the Reynolds equation (eq. 31) without
side leakage (the paper's assumption; uncoupled lines of
:func:`tribology.reynolds.solve_balance`), solved together with the mean load balance
``mean_j (W_h + W_a)_j = mean_j F_j`` for ``h_m``, ``F_j = (p_e,j + p_gas) b``. The
residual radial line load ``F_R,j = F_j - W_h,j - W_a,j`` (outward +) drives the elastic
modes. :class:`LinerFilm` evaluates it for one modal iterate (:class:`FilmState`), the
station friction (eqs. 41-45) and the film's load sensitivity (its linearisation).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from analytic._infra.quadrature import trapz_rows
from analytic.errors import ConvergenceError
from tribology import contact
from tribology.friction import line_friction
from tribology.reynolds import BalanceSolution, LubricantFluid, solve_balance, solve_reynolds
from tribology.runin import LOAD_RESIDUAL_LIMIT, EdgePressures, h_m_guess


def pressure_pattern(phi_rad: np.ndarray, alpha_rad: float,
                     harmonics: tuple[float, ...]) -> np.ndarray:
    """Relative ring elastic pressure ``1 + sum_k a_k cos(k (phi - alpha/2))`` (-)."""
    pat = np.ones(np.shape(phi_rad))
    for k, a in enumerate(harmonics, start=1):
        pat += a * np.cos(k * (phi_rad - 0.5 * alpha_rad))
    return pat


@dataclass(frozen=True)
class CrankInputs:
    """Inputs of an elastic step at one crank angle (SI; pressures gauge, crankcase datum)."""

    theta_deg: float
    cylinder_pressure_pa: float          # absolute
    edges: EdgePressures
    piston_sliding_speed_m_s: float      # -V_piston (liner relative to a resting ring)
    piston_acceleration_m_s2: float
    radial_load_n_m: np.ndarray          # F_j = (p_e,j + p_gas) b at the stations


@dataclass(frozen=True)
class StationMotion:
    """Ring motion at the stations (modal coordinates mapped by the stepper)."""

    w_m: np.ndarray                  # radial, + outward
    w_rate_m_s: np.ndarray
    beta_rad: np.ndarray             # twist, right-handed about the tangent
    beta_rate_rad_s: np.ndarray
    axial_velocity_m_s: np.ndarray   # u' relative to the piston


@dataclass(frozen=True)
class StationFriction:
    """Liner friction on the ring per unit length at each station (N/m, + up)."""

    viscous_n_m: np.ndarray
    boundary_n_m: np.ndarray
    total_n_m: np.ndarray
    contact_area_fraction: np.ndarray


@dataclass(frozen=True)
class FilmState:
    """The liner film of one modal iterate (per-station arrays have shape ``(N,)``).

    Solved lines: one if the stations are identical (``uniform``), else all ``N``.
    """

    balance: BalanceSolution
    h_m_m: float                          # film offset h_m
    film_m: np.ndarray                    # h on the solved lines (n_lines, n_x)
    film_rate_m_s: np.ndarray             # dh/dt on the solved lines
    squeeze_velocity_m_s: float           # dh_m/dt
    uniform: bool
    dt_s: float | None                    # squeeze step (None: quasi-steady)
    edges: EdgePressures
    motion: StationMotion
    face_axial_velocity_m_s: np.ndarray   # u' - (d/2) beta'
    station_sliding_speed_m_s: np.ndarray
    sliding_speed_m_s: float              # station mean
    line_sliding_speed_m_s: float | np.ndarray   # U of the solved lines (mean or U_j)
    hydrodynamic_n_m: np.ndarray          # W_h,j
    asperity_n_m: np.ndarray              # W_a,j
    asperity_pressure_pa: np.ndarray      # on the solved lines
    contact_area_fraction: np.ndarray     # on the solved lines
    station_h_min_m: np.ndarray
    h_min_m: float
    radial_residual_n_m: np.ndarray       # F_R,j (mean removed)
    friction: StationFriction | None = None


class LinerFilm:
    """Constants and evaluation of the liner film at the stations.

    Parameters
    ----------
    ring, lubricant, roughness, liner, operating_point, profile
        As :func:`tribology.elastic.run_elastic_cycle`.
    crankcase_pressure_pa : float
        The pressure datum (Pa).
    n_x : int
        Nodes across the face-width.
    options : tribology.cycle.CycleOptions
    phi_rad : ndarray
        Station angles.
    dy_m : float or None
        Circumferential spacing of the film lines on the liner (None: one station).
    pattern : ndarray
        Relative ring elastic pressure at the stations (:func:`pressure_pattern`).
    bore_offset_m : ndarray or None
        Bore distortion at the stations (None: round bore).
    twist, axial_sliding, with_friction : bool
        Twist rotates the profile; the ring's axial velocity adds to the sliding speed;
        every evaluation computes the station friction (the full model needs it).
    per_station_sliding_speed : bool
        Each station's film and friction with its own ``U_j``; False: the station mean.
    boundary_velocity_m_s : float
        ``U_r`` of the regularised Coulomb boundary friction (0: ``sign(U)``).
    """

    def __init__(self, ring: Any, lubricant: Any, roughness: Any, liner: Any,
                 operating_point: Any, profile: Any, *, crankcase_pressure_pa: float,
                 n_x: int, options: Any, phi_rad: np.ndarray, dy_m: float | None,
                 pattern: np.ndarray, bore_offset_m: np.ndarray | None, twist: bool,
                 axial_sliding: bool, with_friction: bool,
                 per_station_sliding_speed: bool = False,
                 boundary_velocity_m_s: float = 0.0) -> None:
        b = ring.axial_width_m
        self.b, self.n_x, self.options, self.roughness = b, n_x, options, roughness
        self.x = np.linspace(-0.5 * b, 0.5 * b, n_x)
        self.dx = float(self.x[1] - self.x[0])
        self.s = profile.evaluate(self.x, b)
        self.fluid = LubricantFluid.from_lubricant(lubricant,
                                                   operating_point.oil_temperature_c,
                                                   crankcase_pressure_pa)
        self.e_comp = liner.composite_modulus_pa(ring.youngs_modulus_pa, ring.poisson_ratio)
        self.tau0 = lubricant.eyring_stress_pa
        self.varsigma = roughness.boundary_shear_coefficient
        self.p_e = ring.elastic_pressure_pa
        self.d = ring.radial_thickness_m
        self.lumped = options.asperity == "lumped"
        self.n_stations = int(np.size(phi_rad))
        self.dy, self.pattern, self.delta = dy_m, pattern, bore_offset_m
        self.twist, self.axial_sliding = twist, axial_sliding
        self.with_friction = with_friction
        self.per_station = per_station_sliding_speed
        self.boundary_velocity = boundary_velocity_m_s     # regularised Coulomb (U_r)
        self.evaluations = 0
        self.sensitivity_solves = 0

    def radial_load_n_m(self, gas_load_pa: float) -> np.ndarray:
        """``F_j = (p_e,j + p_gas) b`` at the stations (N/m)."""
        return (self.p_e * self.pattern + gas_load_pa) * self.b

    def asperity(self, h: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Local Greenwood-Tripp ``(p_a, dp_a/dh)`` of film ``h`` (eq. 39)."""
        return contact.asperity_pressure_and_derivative(self.roughness, self.e_comp, h)

    # ------------------------------------------------------------------ evaluation
    def _profile(self, motion: StationMotion) -> tuple[np.ndarray, np.ndarray]:
        """``s - w (+ delta)`` at the stations and the motion's ``dh/dt`` besides ``h_m``."""
        n = self.n_stations
        w, wd = motion.w_m, motion.w_rate_m_s
        s, x = self.s[None, :], self.x[None, :]
        if self.twist:
            beta, betad = motion.beta_rad, motion.beta_rate_rad_s
            cb, sb = np.cos(beta)[:, None], np.sin(beta)[:, None]
            prof = s * cb - x * sb - w[:, None]
            extra = -wd[:, None] - (s * sb + x * cb) * betad[:, None]
        else:
            prof = s - w[:, None]
            extra = np.broadcast_to(-wd[:, None], (n, self.n_x))
        if self.delta is not None:
            # distorted bore: h = h_m + s - w + delta(theta_j) (static, so no dh/dt term)
            prof = prof + self.delta[:, None]
        return prof, extra

    def _is_uniform(self, prof: np.ndarray, extra: np.ndarray, dt: float | None,
                    h_m_prev_m: float | None) -> bool:
        """Identical stations (axisymmetric loading): one line carries them all."""
        if self.n_stations == 1:
            return True
        # the threshold (1e-12 of the film) is far below what the load balance resolves
        h_ref = float(np.min(prof[0])) + h_m_guess(h_m_prev_m)
        # a film difference below load_tol * h / 3 changes no station load beyond the
        # balance tolerance (W ~ h^-3)
        thr = self.options.load_tol * max(h_ref, self.roughness.sigma_m) / 3.0
        return (float(np.max(np.abs(prof - prof[:1]))) <= thr
                and float(np.max(np.abs(extra - extra[:1]))) * (dt or 0.0) <= thr
                and bool(np.all(self.pattern == self.pattern[0])))

    def _line_speeds(self, u_j: np.ndarray, u_bar: float,
                     uniform: bool) -> tuple[bool, float | np.ndarray]:
        """Whether the stations stay one line, and the ``U`` of the solved lines (m/s).

        With per-station speeds the stations are one line only if their ``U_j`` agree to
        ``load_tol`` of the speed scale (the load is ~ linear in ``U``); one line, or
        the option off, takes the station mean, exactly as a single-speed solve.
        """
        if not self.per_station or self.n_stations == 1:
            return uniform, u_bar
        scale = max(abs(u_bar), 1e-3)
        if uniform and float(np.max(np.abs(u_j - u_bar))) <= self.options.load_tol * scale:
            return True, u_bar
        return False, np.array(u_j, dtype=float)

    def reynolds_kw(self, sliding_speed_m_s: float | np.ndarray, edges: EdgePressures,
                    uniform: bool) -> dict[str, Any]:
        """Arguments of the Reynolds solves of the station lines besides the film."""
        return dict(dx_m=self.dx, sliding_speed_m_s=sliding_speed_m_s, p_lower_pa=0.0,
                    p_upper_pa=edges.upper_pa, fluid=self.fluid,
                    cavitation_pressure_pa=edges.cavitation_pa,
                    dy_m=None if uniform else self.dy, periodic_y=False)

    def evaluate(self, inputs: CrankInputs, h_m_prev_m: float | None,
                 motion: StationMotion, dt: float | None,
                 p_init: np.ndarray | None) -> FilmState:
        """Liner film at an iterate: balance, per-station loads (and friction if full).

        ``h_m_prev_m``: ``h_m`` at the start of the step (None: cold start); ``dt``: the
        implicit-Euler squeeze step (None: quasi-steady); ``p_init``: pressure guess.
        """
        self.evaluations += 1
        n = self.n_stations
        prof, extra = self._profile(motion)
        u_face = motion.axial_velocity_m_s - 0.5 * self.d * motion.beta_rate_rad_s
        u_j = np.broadcast_to(inputs.piston_sliding_speed_m_s
                              - (u_face if self.axial_sliding else 0.0), (n,))
        u_bar = float(np.mean(u_j))
        target = float(np.mean(inputs.radial_load_n_m))
        transient = dt is not None
        uniform, u_lines = self._line_speeds(
            u_j, u_bar, self._is_uniform(prof, extra, dt, h_m_prev_m))
        rows = slice(0, 1) if uniform else slice(None)
        if p_init is not None:
            p_init = p_init[rows] if p_init.shape[0] == n else p_init
        bal = solve_balance(
            prof[rows], target_load_n_m=target, h_m_guess_m=h_m_guess(h_m_prev_m),
            h_m_prev_m=h_m_prev_m if transient else None, dt_s=dt,
            extra_dhdt_m_s=extra[rows], asperity=self.asperity, asperity_lumped=self.lumped,
            p_init=p_init, load_tol=self.options.load_tol, tol=self.options.reynolds_tol,
            load_scale_n_m=max(abs(target), self.p_e * self.b),
            **self.reynolds_kw(u_lines, inputs.edges, uniform))
        hm = bal.h_m_m
        h_r = prof[rows] + hm
        if not (bal.residual <= LOAD_RESIDUAL_LIMIT and h_r.min() > 0.0):
            raise ConvergenceError("load balance residual or film positivity violated",
                                   {"crank_angle_deg": inputs.theta_deg,
                                    "residual": bal.residual, "h_min_m": float(h_r.min())})
        hdot_m = (hm - h_m_prev_m) / dt if transient else 0.0
        wh = np.broadcast_to(bal.reynolds.load_per_length_n_m, (n,))
        hmin_r = h_r.min(axis=1)
        wa, pa, ac = self._asperity_loads(bal, h_r, hmin_r)
        film = FilmState(
            balance=bal, h_m_m=hm, film_m=h_r, film_rate_m_s=hdot_m + extra[rows],
            squeeze_velocity_m_s=hdot_m, uniform=uniform, dt_s=dt, edges=inputs.edges,
            motion=motion, face_axial_velocity_m_s=u_face, station_sliding_speed_m_s=u_j,
            sliding_speed_m_s=u_bar, line_sliding_speed_m_s=u_lines, hydrodynamic_n_m=wh,
            asperity_n_m=wa, asperity_pressure_pa=pa, contact_area_fraction=ac,
            station_h_min_m=np.broadcast_to(hmin_r, (n,)), h_min_m=float(h_r.min()),
            radial_residual_n_m=_residual(inputs.radial_load_n_m - wh - wa, uniform))
        if self.with_friction:
            film = replace(film, friction=self.friction(film))
        return film

    def _asperity_loads(self, bal: BalanceSolution, h_r: np.ndarray, hmin_r: np.ndarray
                        ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Station asperity loads ``W_a,j`` (N/m), pressure and contact area fraction."""
        if self.lumped:
            pa_j, _ = contact.asperity_pressure_and_derivative(self.roughness, self.e_comp,
                                                               hmin_r)
            wa_r = pa_j * self.b
            pa = np.broadcast_to(pa_j[:, None], h_r.shape)
            ac = np.broadcast_to(contact.asperity_area_fraction(self.roughness,
                                                                hmin_r)[:, None], h_r.shape)
        else:
            pa = bal.asperity_pressure_pa
            wa_r = trapz_rows(pa, self.dx)
            ac = contact.asperity_area_fraction(self.roughness, h_r)
        return np.broadcast_to(wa_r, (self.n_stations,)), pa, ac

    def friction(self, film: FilmState) -> StationFriction:
        """Viscous + boundary liner friction at the stations (eqs. 41-45)."""
        bal = film.balance
        p = bal.reynolds.pressure_pa
        rho, _, eta, _ = self.fluid.properties(p)
        fr = line_friction(p, film.film_m, bal.reynolds.cavitated, dx_m=self.dx,
                           sliding_speed_m_s=film.line_sliding_speed_m_s, density_kg_m3=rho,
                           viscosity_pa_s=eta, asperity_pressure_pa=film.asperity_pressure_pa,
                           contact_area_fraction=film.contact_area_fraction,
                           eyring_stress_pa=self.tau0,
                           boundary_shear_coefficient=self.varsigma,
                           surface=self.options.friction_surface,
                           cavity=self.options.cavity_shear,
                           boundary_velocity_m_s=self.boundary_velocity)
        n = self.n_stations
        return StationFriction(*(np.broadcast_to(fr[k], (n,)) for k in
                                 ("viscous", "boundary", "total", "contact_area_fraction")))

    def sensitivity(self, film: FilmState) -> tuple[np.ndarray, np.ndarray]:
        """Station film stiffness and damping ``(k_j, c_j)`` at ``film`` (N/m^2, N s/m^2).

        ``k_j = d(W_h + W_a)/dh`` at fixed ``dh/dt`` and ``c_j = dW_h/d(dh/dt)``, from the
        Reynolds load sensitivity (two solves warm-started from the film's pressure).
        """
        self.sensitivity_solves += 2
        p = film.balance.reynolds.pressure_pa
        h, hdot = film.film_m, film.film_rate_m_s
        kw = self.reynolds_kw(film.line_sliding_speed_m_s, film.edges, film.uniform)
        tol = self.options.reynolds_tol
        s0 = solve_reynolds(h, hdot, p_init=p, dhdot_dh_s_inv=0.0, tol=tol, **kw)
        s1 = solve_reynolds(h, hdot, p_init=p, dhdot_dh_s_inv=1.0, tol=tol, **kw)
        k = s0.dload_dh_m.copy()
        c = s1.dload_dh_m - s0.dload_dh_m
        if self.lumped:
            _, dpa = contact.asperity_pressure_and_derivative(self.roughness, self.e_comp,
                                                              h.min(axis=1))
            k += dpa * self.b
        else:
            _, dpa = self.asperity(h)
            k += trapz_rows(dpa, self.dx)
        n = self.n_stations
        return np.broadcast_to(k, (n,)), np.broadcast_to(c, (n,))


def _residual(f: np.ndarray, uniform: bool) -> np.ndarray:
    # the balance sets the station mean to zero within load_tol; the remainder is
    # solver noise that h_m absorbs, so it is removed (exactly zero if uniform)
    return np.zeros(f.shape) if uniform else f - float(np.mean(f))


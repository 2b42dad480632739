"""Per-station (per-line) sliding speed in the Reynolds, balance and friction paths."""

from __future__ import annotations

import math

import numpy as np
import pytest

from analytic.errors import InputError
from tribology import contact
from tribology.friction import line_friction
from tribology.params import P_ATM_PA, Lubricant, Roughness
from tribology.profile import FaceProfile
from tribology.reynolds import (
    ConstantFluid,
    LubricantFluid,
    complementarity_residual,
    solve_balance,
    solve_reynolds,
    solve_reynolds_sor,
)

B = 1.15e-3
ETA = 5e-3
FLUID = ConstantFluid(ETA)
NY = 6
DY = 2 * math.pi * 0.0445 / 48


def _film(n=81, ny=NY, h_m=1.0e-6):
    x = np.linspace(-0.5 * B, 0.5 * B, n)
    w = 0.3e-6 * np.cos(2 * np.pi * np.arange(ny) / ny)[:, None]   # stations differ
    return x, h_m + FaceProfile().evaluate(x, B)[None, :] - w


def _kw(x, **kw):
    fluid = LubricantFluid.from_lubricant(Lubricant(), 120.0, P_ATM_PA)
    return dict(dx_m=x[1] - x[0], p_lower_pa=0.0, p_upper_pa=2e6, fluid=fluid, **kw)


def test_equal_speeds_array_is_bit_identical_to_the_scalar():
    x, h = _film()
    kw = _kw(x, dy_m=DY, periodic_y=False)
    u = np.full(NY, -7.5)
    a = solve_reynolds(h, -2e-4, sliding_speed_m_s=-7.5, dhdot_dh_s_inv=1e3, **kw)
    b = solve_reynolds(h, -2e-4, sliding_speed_m_s=u, dhdot_dh_s_inv=1e3, **kw)
    assert np.array_equal(a.pressure_pa, b.pressure_pa)
    assert np.array_equal(a.dload_dh_m, b.dload_dh_m) and a.iterations == b.iterations
    bal = dict(target_load_n_m=3000.0, h_m_guess_m=1e-6, h_m_prev_m=1.1e-6, dt_s=1e-4,
               asperity=lambda hh: contact.asperity_pressure_and_derivative(
                   Roughness(), 1.1e11, hh), **kw)
    c = solve_balance(h - 1e-6, sliding_speed_m_s=-7.5, **bal)
    d = solve_balance(h - 1e-6, sliding_speed_m_s=u, **bal)
    assert c.h_m_m == d.h_m_m
    assert np.array_equal(c.reynolds.pressure_pa, d.reynolds.pressure_pa)
    s1 = solve_reynolds_sor(h, 0.0, sliding_speed_m_s=-7.5, tol=1e-4, **kw)
    s2 = solve_reynolds_sor(h, 0.0, sliding_speed_m_s=u, tol=1e-4, **kw)
    assert np.array_equal(s1.pressure_pa, s2.pressure_pa)
    r1 = complementarity_residual(a.pressure_pa, h, -2e-4, sliding_speed_m_s=-7.5,
                                  cavitation_pressure_pa=0.0, dx_m=kw["dx_m"],
                                  fluid=kw["fluid"], dy_m=DY, periodic_y=False)
    r2 = complementarity_residual(a.pressure_pa, h, -2e-4, sliding_speed_m_s=u,
                                  cavitation_pressure_pa=0.0, dx_m=kw["dx_m"],
                                  fluid=kw["fluid"], dy_m=DY, periodic_y=False)
    assert r1 == r2


def test_uncoupled_lines_each_equal_their_own_one_line_solve():
    """Circumferential spacing so long that the lines do not talk (coupling ~ 1/dy^2 =
    1e-60 of the axial one): each line with its own U equals its 1-D solve, both signs,
    a stationary line and the balance with asperities included."""
    x, h = _film(n=121)
    u = np.array([9.0, 4.0, 0.0, -3.0, -8.0, 1.5])
    kw = _kw(x, periodic_y=False)
    two = solve_reynolds(h, -1e-4, sliding_speed_m_s=u, dy_m=1e30, dhdot_dh_s_inv=2e3, **kw)
    assert np.ptp(two.load_per_length_n_m) > 0.3 * np.max(two.load_per_length_n_m)
    for j in range(NY):
        one = solve_reynolds(h[j], -1e-4, sliding_speed_m_s=u[j], dhdot_dh_s_inv=2e3, **kw)
        scale = one.pressure_pa.max()
        np.testing.assert_allclose(two.pressure_pa[j], one.pressure_pa[0], rtol=0,
                                   atol=1e-9 * scale)
        assert np.array_equal(two.cavitated[j], one.cavitated[0])
        assert two.dload_dh_m[j] == pytest.approx(one.dload_dh_m[0], rel=1e-8)


def test_balance_of_uncoupled_lines_matches_line_loads_summed_at_its_film():
    x, h = _film(n=81)
    u = np.array([9.0, 4.0, 0.5, -3.0, -8.0, 1.5])
    kw = _kw(x, periodic_y=False)
    bal = solve_balance(h - 1e-6, sliding_speed_m_s=u, target_load_n_m=3000.0,
                        h_m_guess_m=1e-6, dy_m=1e30, **kw)
    assert bal.residual <= 1e-9
    loads = [solve_reynolds(h[j] - 1e-6 + bal.h_m_m, 0.0, sliding_speed_m_s=u[j],
                            **kw).load_per_length_n_m[0] for j in range(NY)]
    assert np.mean(loads) == pytest.approx(3000.0, rel=1e-8)


@pytest.mark.parametrize("periodic", [True, False])
def test_smooth_speed_along_y_converges_at_order_two(periodic):
    """Manufactured solution with U(y) = 5 (1 + 0.6 cos(k y)) m/s and the y-coupling on:
    the residual of eq. (31) with the per-line Couette term 6 U(y) dh/dx goes into the
    squeeze source and the solver recovers p at second order."""
    ly = 2e-3
    errs, hs = [], []
    for n in (33, 65, 129):
        nx, ny = n, n - 1
        x = np.linspace(0.0, B, nx)
        y = (np.arange(ny) + (0.0 if periodic else 0.5)) * ly / ny
        xx, yy = np.meshgrid(x, y)
        ky = 2 * np.pi / ly if periodic else np.pi / ly
        fy = np.cos(ky * yy)
        h = 1e-6 * (2.0 + np.cos(np.pi * xx / B) * (1.0 + 0.3 * fy))
        p = 1e5 * np.sin(np.pi * xx / B) * (1.5 + fy)
        u_y = 5.0 * (1.0 + 0.6 * np.cos(ky * y))
        hx = -1e-6 * np.pi / B * np.sin(np.pi * xx / B) * (1.0 + 0.3 * fy)
        hy = -1e-6 * np.cos(np.pi * xx / B) * 0.3 * ky * np.sin(ky * yy)
        px = 1e5 * np.pi / B * np.cos(np.pi * xx / B) * (1.5 + fy)
        pxx = -1e5 * (np.pi / B) ** 2 * np.sin(np.pi * xx / B) * (1.5 + fy)
        py = -1e5 * np.sin(np.pi * xx / B) * ky * np.sin(ky * yy)
        pyy = -1e5 * np.sin(np.pi * xx / B) * ky**2 * fy
        div = 3 * h**2 * (hx * px + hy * py) + h**3 * (pxx + pyy)
        hdot = (div / ETA - 6 * u_y[:, None] * hx) / 12.0
        sol = solve_reynolds(h, hdot, dx_m=x[1] - x[0], sliding_speed_m_s=u_y,
                             p_lower_pa=0.0, p_upper_pa=0.0, fluid=FLUID, cavitation="none",
                             dy_m=y[1] - y[0], periodic_y=periodic, linear_solver="direct")
        errs.append(np.max(np.abs(sol.pressure_pa - p)) / p.max())
        hs.append(x[1] - x[0])
    slope = np.polyfit(np.log(hs), np.log(errs), 1)[0]
    assert 1.8 < slope < 2.3
    assert errs[-1] < 1e-2
    # the mean speed instead of U(y) leaves an O(1) error: the test sees the speeds
    mean_u = solve_reynolds(h, hdot, dx_m=x[1] - x[0], sliding_speed_m_s=float(np.mean(u_y)),
                            p_lower_pa=0.0, p_upper_pa=0.0, fluid=FLUID, cavitation="none",
                            dy_m=y[1] - y[0], periodic_y=periodic, linear_solver="direct")
    assert np.max(np.abs(mean_u.pressure_pa - p)) / p.max() > 30 * errs[-1]


def test_line_friction_with_per_line_speed_equals_each_line_alone():
    x, h = _film(n=81)
    u = np.array([9.0, 4.0, 0.0, -3.0, -8.0, 1.5])
    kw = _kw(x, periodic_y=False)
    sol = solve_reynolds(h, 0.0, sliding_speed_m_s=u, dy_m=DY, **kw)
    assert sol.cavitated.any()
    rho, _, eta, _ = kw["fluid"].properties(sol.pressure_pa)
    rough = Roughness()
    pa = contact.asperity_pressure_pa(rough, 1.1e11, h)
    ac = contact.asperity_area_fraction(rough, h)
    fk = dict(dx_m=kw["dx_m"], eyring_stress_pa=2e6, boundary_shear_coefficient=0.3)
    for cavity in ("film-fraction", "none", "full"):
        lines = line_friction(sol.pressure_pa, h, sol.cavitated, sliding_speed_m_s=u,
                              density_kg_m3=rho, viscosity_pa_s=eta, asperity_pressure_pa=pa,
                              contact_area_fraction=ac, cavity=cavity, **fk)
        for j in range(NY):
            one = line_friction(sol.pressure_pa[j], h[j], sol.cavitated[j],
                                sliding_speed_m_s=float(u[j]), density_kg_m3=rho[j],
                                viscosity_pa_s=eta[j], asperity_pressure_pa=pa[j],
                                contact_area_fraction=ac[j], cavity=cavity, **fk)
            for key in ("viscous", "ring_viscous", "boundary", "total"):
                assert lines[key][j] == pytest.approx(one[key][0], rel=1e-14, abs=1e-300)
    assert lines["boundary"][2] == 0.0            # no boundary friction without sliding
    assert np.sign(lines["boundary"][4]) == -1.0 and np.sign(lines["boundary"][0]) == 1.0


def test_bad_speed_arrays_are_refused():
    x, h = _film()
    kw = _kw(x, dy_m=DY)
    with pytest.raises(InputError, match="sliding_speed_m_s"):
        solve_reynolds(h, 0.0, sliding_speed_m_s=np.ones(NY + 1), **kw)
    with pytest.raises(InputError, match="sliding_speed_m_s"):
        solve_reynolds(h, 0.0, sliding_speed_m_s=np.full(NY, np.nan), **kw)
    with pytest.raises(InputError, match="sliding_speed_m_s"):
        solve_balance(h, sliding_speed_m_s=np.ones((NY, 2)), target_load_n_m=100.0,
                      h_m_guess_m=1e-6, **kw)
    rho = np.ones(h.shape)
    with pytest.raises(InputError, match="sliding_speed_m_s"):
        line_friction(np.zeros(h.shape), h, np.zeros(h.shape, bool), dx_m=kw["dx_m"],
                      sliding_speed_m_s=np.ones(2), density_kg_m3=rho, viscosity_pa_s=rho)

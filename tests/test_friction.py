"""Friction (tribology.friction): closed forms, the film's momentum balance, conventions."""

from __future__ import annotations

import numpy as np
import pytest

from analytic.errors import InputError
from tribology.friction import film_fraction, friction, pressure_face_force
from tribology.params import P_ATM_PA, Lubricant
from tribology.profile import FaceProfile
from tribology.reference import ring_face_film
from tribology.reynolds import ConstantFluid, LubricantFluid, solve_reynolds

B = 1.15e-3
ETA = 5e-3
FLUID = ConstantFluid(ETA)
PROFILE = FaceProfile()


def _case(n, u=10.0, p_up=0.0, hdot=0.0, fluid=FLUID, h_m=1e-6):
    x = np.linspace(-0.5 * B, 0.5 * B, n)
    h = h_m + PROFILE.evaluate(x, B)
    sol = solve_reynolds(h, hdot, dx_m=x[1] - x[0], sliding_speed_m_s=u, p_lower_pa=0.0,
                         p_upper_pa=p_up, fluid=fluid)
    rho, _, eta, _ = fluid.properties(sol.pressure_pa)
    return x, h, sol, rho, eta


def _friction(x, h, sol, rho, eta, u, **kw):
    return friction(sol.pressure_pa, h, sol.cavitated, dx_m=x[1] - x[0], sliding_speed_m_s=u,
                    density_kg_m3=rho, viscosity_pa_s=eta, **kw)


CASES = [dict(u=10.0), dict(u=-10.0), dict(u=10.0, p_up=5e6), dict(u=-8.0, p_up=5e6),
         dict(u=10.0, hdot=-1e-3)]


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("cavity", ["film-fraction", "full"])
def test_shear_forces_match_closed_form(case, cavity):
    x, h, sol, rho, eta = _case(200, **case)
    ref = ring_face_film(h_min_m=1e-6, crown_m=10e-6, width_m=B,
                         sliding_speed_m_s=case["u"], viscosity_pa_s=ETA,
                         squeeze_velocity_m_s=case.get("hdot", 0.0),
                         p_upper_pa=case.get("p_up", 0.0))
    fr = _friction(x, h, sol, rho, eta, case["u"], cavity=cavity)
    assert fr.liner_viscous_n_m == pytest.approx(ref.shear_force_per_length("liner", cavity),
                                                 rel=5e-3)
    assert fr.ring_viscous_n_m == pytest.approx(ref.shear_force_per_length("ring", cavity),
                                                rel=5e-3)
    assert fr.viscous_n_m == fr.liner_viscous_n_m           # default: liner shear
    assert np.sign(fr.total_n_m) == np.sign(case["u"])      # drags the ring with the liner


@pytest.mark.parametrize("case", CASES[:4])
def test_liner_minus_ring_shear_is_the_pressure_force_on_edges_and_inclined_face(case):
    """x-momentum of the film: the two shear forces differ by [h p] - int p ds/dx
    (computed from the profile slope, not from the pressure gradient), to O(dx^2).
    (The error changes sign as free boundaries cross nodes: fit over five grids.)"""
    errs = []
    ns = np.array([51, 101, 201, 401, 801])
    for n in ns:
        x, h, sol, rho, eta = _case(int(n), **case)
        fr = _friction(x, h, sol, rho, eta, case["u"])
        pf = pressure_face_force(sol.pressure_pa, h, PROFILE.slope(x, B), dx_m=x[1] - x[0])
        errs.append(abs((fr.liner_viscous_n_m - fr.ring_viscous_n_m) - pf) / abs(pf))
    assert errs[2] < 2e-3
    slope = np.polyfit(np.log(1.0 / (ns - 1)), np.log(errs), 1)[0]
    assert slope > 1.6
    ref = ring_face_film(h_min_m=1e-6, crown_m=10e-6, width_m=B, sliding_speed_m_s=case["u"],
                         viscosity_pa_s=ETA, p_upper_pa=case.get("p_up", 0.0))
    assert pf == pytest.approx(ref.edge_and_face_pressure_force(), rel=5e-3)


def test_ring_face_shear_gives_lower_power_on_the_converging_film():
    x, h, sol, rho, eta = _case(200, u=10.0)
    liner = _friction(x, h, sol, rho, eta, 10.0)
    ring = _friction(x, h, sol, rho, eta, 10.0, surface="ring")
    assert ring.viscous_n_m == ring.ring_viscous_n_m
    assert ring.power_w_per_m(10.0) < liner.power_w_per_m(10.0)
    assert liner.power_w_per_m(10.0) == pytest.approx(abs(liner.total_n_m) * 10.0)


def test_film_fraction_in_the_cavity_is_rupture_film_over_local_film():
    x, h, sol, rho, eta = _case(400, u=10.0)
    ref = ring_face_film(h_min_m=1e-6, crown_m=10e-6, width_m=B, sliding_speed_m_s=10.0,
                         viscosity_pa_s=ETA)
    th = film_fraction(sol.pressure_pa, h, sol.cavitated, dx_m=x[1] - x[0],
                       sliding_speed_m_s=10.0, density_kg_m3=rho, viscosity_pa_s=eta)[0]
    cav = sol.cavitated[0]
    assert cav.sum() > 50
    np.testing.assert_allclose(th[cav], ref.rupture_film_m / h[cav], rtol=1e-2)
    assert np.all(th[~cav] == 1.0)
    # reversed sliding mirrors it
    x2, h2, sol2, rho2, eta2 = _case(400, u=-10.0)
    th2 = film_fraction(sol2.pressure_pa, h2, sol2.cavitated, dx_m=x2[1] - x2[0],
                        sliding_speed_m_s=-10.0, density_kg_m3=rho2, viscosity_pa_s=eta2)[0]
    np.testing.assert_allclose(th2, th[::-1], rtol=1e-9)


def test_cavity_shear_options_are_ordered():
    x, h, sol, rho, eta = _case(200, u=10.0)
    f = {m: _friction(x, h, sol, rho, eta, 10.0, cavity=m).viscous_n_m
         for m in ("none", "film-fraction", "full")}
    assert 0 < f["none"] < f["film-fraction"] < f["full"]


def test_boundary_friction_eq42_and_wetted_area_eq44():
    x, h, sol, rho, eta = _case(200, u=-3.0)
    pa = np.full(h.shape, 2e6)
    ac = np.full(h.shape, 0.01)
    tau0, xi = 2e6, 0.3
    fr = _friction(x, h, sol, rho, eta, -3.0, asperity_pressure_pa=pa,
                   contact_area_fraction=ac, eyring_stress_pa=tau0,
                   boundary_shear_coefficient=xi)
    assert fr.boundary_n_m == pytest.approx(-(tau0 * 0.01 + xi * 2e6) * B, rel=1e-12)
    dry = _friction(x, h, sol, rho, eta, -3.0)
    assert fr.viscous_n_m == pytest.approx(0.99 * dry.viscous_n_m, rel=1e-12)
    assert fr.contact_area_fraction == pytest.approx(0.01, rel=1e-12)
    assert fr.total_n_m == pytest.approx(fr.viscous_n_m + fr.boundary_n_m)
    still = _friction(x, h, sol, rho, eta, 0.0, asperity_pressure_pa=pa,
                      contact_area_fraction=ac, eyring_stress_pa=tau0,
                      boundary_shear_coefficient=xi)
    assert still.boundary_n_m == 0.0


def test_pressure_dependent_viscosity_enters_the_couette_shear():
    fluid = LubricantFluid.from_lubricant(Lubricant(), 40.0, P_ATM_PA)
    x, h, sol, rho, eta = _case(200, u=5.0, fluid=fluid, h_m=2e-6)
    fr = _friction(x, h, sol, rho, eta, 5.0)
    eta0 = np.full(eta.shape, float(fluid.eta_atm_pa_s))
    fr0 = _friction(x, h, sol, rho, eta0, 5.0)
    assert fr.viscous_n_m > fr0.viscous_n_m


def test_bad_options():
    x, h, sol, rho, eta = _case(50)
    with pytest.raises(InputError, match="surface"):
        _friction(x, h, sol, rho, eta, 1.0, surface="piston")
    with pytest.raises(InputError, match="cavity"):
        _friction(x, h, sol, rho, eta, 1.0, cavity="half")


def test_regularised_coulomb_boundary_friction():
    """tanh(U/U_r) instead of sign(U): the sharp law to rounding for |U| >= 20 U_r, odd,
    zero and of slope F/U_r at U = 0 (where the elastic ring's own velocity sets U)."""
    from tribology.friction import line_friction

    x, h, _, rho, eta = _case(200, u=-3.0)
    pa = np.full(h.shape, 2e6)
    ac = np.full(h.shape, 0.01)
    kw = dict(dx_m=x[1] - x[0], density_kg_m3=rho, viscosity_pa_s=eta,
              asperity_pressure_pa=pa, contact_area_fraction=ac, eyring_stress_pa=2e6,
              boundary_shear_coefficient=0.3)
    p0, cav = np.zeros(h.shape), np.zeros(h.shape, bool)
    full = (2e6 * 0.01 + 0.3 * 2e6) * B

    def fb(u, ur):
        return line_friction(p0, h, cav, sliding_speed_m_s=u, boundary_velocity_m_s=ur,
                             **kw)["boundary"][0]

    ur = 1e-3
    for u in (0.02, 0.5, -3.0):
        assert fb(u, ur) == pytest.approx(fb(u, 0.0), rel=1e-16, abs=0.0)
    assert fb(0.0, ur) == 0.0
    assert fb(1e-3, ur) == pytest.approx(np.tanh(1.0) * full, rel=1e-12)
    assert fb(-1e-3, ur) == -fb(1e-3, ur)
    slope = (fb(1e-9, ur) - fb(-1e-9, ur)) / 2e-9
    assert slope == pytest.approx(full / ur, rel=1e-6)
    # per-line speeds take the same law line by line
    many = line_friction(np.zeros((3, h.size)), np.tile(h, (3, 1)),
                         np.zeros((3, h.size), bool),
                         sliding_speed_m_s=np.array([-1e-3, 0.0, 2e-3]),
                         boundary_velocity_m_s=ur,
                         **{**kw, "density_kg_m3": np.tile(rho, (3, 1)),
                            "viscosity_pa_s": np.tile(eta, (3, 1)),
                            "asperity_pressure_pa": np.tile(pa, (3, 1)),
                            "contact_area_fraction": np.tile(ac, (3, 1))})["boundary"]
    np.testing.assert_allclose(many, full * np.tanh(np.array([-1.0, 0.0, 2.0])), rtol=1e-12)

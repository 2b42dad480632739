"""Two-way twist (issue 10): section moments, the torque's modal path, the twisted groove.

References: virtual work of a rigid section rotation (eq. S10), a uniform pressure on the
whole section (no moment), the closed-form static twist of the free split ring under a
uniform torque (analytic.static_torque), and the parallel groove model at zero twist.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from analytic import Ring, solve_modes
from analytic.static_torque import uniform_torque_response
from tribology.groove import Groove
from tribology.params import Roughness
from tribology.ring_groove import GrooveModes
from tribology.section_loads import (
    face_pressure_moment_n,
    friction_moment_n,
    land_centre_m,
    land_edge_gaps,
    land_moments_n,
)
from tribology.stations import StationQuadrature, axial_block, select_modes, station_grid

RING = Ring()
D, B = RING.radial_thickness_m, RING.axial_width_m


def _rotate(rho, z, beta):
    """Exact rotation of the section point (rho, z) by beta about e_phi: (rho', z')."""
    # beta e_phi x (rho e_r + z e_z) = beta (z e_r - rho e_z): rotation in the (r, z) plane
    c, s = math.cos(beta), math.sin(beta)
    return c * rho + s * z, -s * rho + c * z


def test_moment_is_work_conjugate_of_twist():
    rng = np.random.default_rng(3)
    for _ in range(20):
        rho, z = rng.uniform(-D / 2, D / 2), rng.uniform(-B / 2, B / 2)
        fr, fz = rng.normal(size=2)
        eps = 1e-7
        r1, z1 = _rotate(rho, z, eps)
        work = fr * (r1 - rho) + fz * (z1 - z)
        # the O(eps) remainder of the finite rotation is eps |r| |f| / 2
        assert work / eps == pytest.approx(z * fr - rho * fz,
                                           abs=1e-6 * math.hypot(rho, z) * math.hypot(fr, fz))
    # the face friction (axial force at rho = d/2) and the face pressure (radial, inward)
    assert friction_moment_n(np.array([2.0]), D)[0] == pytest.approx(-D)
    x = np.linspace(-B / 2, B / 2, 201)
    # a pressure rising linearly toward the top pushes the upper face in: negative twist
    m = face_pressure_moment_n(1e6 * (x + B / 2) / B, x)[0]
    # trapezoid rule on n = 200 intervals: the x^2 part is off by 2/n^2 = 5e-5 relative
    assert m == pytest.approx(-1e6 * B**2 / 12.0 * (1 + 2 / 200**2), rel=1e-12)


def test_uniform_pressure_on_the_section_has_no_moment():
    p, land = 3.2e5, 3.0e-3
    x = np.linspace(-B / 2, B / 2, 101)
    face = face_pressure_moment_n(np.full(101, p), x)[0]
    rc = land_centre_m(D, land)
    lands = land_moments_n(np.array([p * land]), np.zeros(1), np.array([p * land]),
                           np.zeros(1), rc)[0]
    # the flank strips beyond the lands (the overhang toward the liner), lower and upper
    rho_a, rho_b = -D / 2 + land, D / 2
    strips = -p * (rho_b**2 - rho_a**2) / 2 + p * (rho_b**2 - rho_a**2) / 2
    lower_alone = -(rc * p * land) - p * (rho_b**2 - rho_a**2) / 2
    assert abs(face) < 1e-15 and abs(lands + strips) < 1e-15
    assert abs(lower_alone) < 1e-15 * p * D * D      # a flank: land + strip balance


def test_land_edge_gaps_follow_the_rotated_flank():
    h0, beta, land, c = 20e-6, 2e-3, 3.0e-3, 60e-6
    lo_in, lo_out, up_in, up_out = land_edge_gaps(np.array([h0]), np.array([beta]), D,
                                                  land, c)
    for rho, lo, up in ((-D / 2, lo_in, up_in), (-D / 2 + land, lo_out, up_out)):
        _, z_low = _rotate(rho, -B / 2, beta)
        # first order in beta: the exact rotation differs by O(beta^2 B)
        assert lo[0] == pytest.approx(h0 + (z_low + B / 2), abs=beta**2 * B)
        assert up[0] == pytest.approx(c - lo[0], rel=1e-15)
    assert lo_out[0] < lo_in[0]          # a positive twist lowers the outer part


@pytest.fixture(scope="module")
def twist_block():
    basis = solve_modes(RING, "out-of-plane", 40, twist_inertia=True)
    phi = station_grid(basis.alpha_rad, 48)
    quad = StationQuadrature(basis.phi_rad, phi, basis.radius_m)
    idx = select_modes(basis, "out-of-plane", None, with_rigid=True)
    return basis, axial_block(basis, basis.resample(phi), idx, quad, 0.0), phi


def test_station_torque_drives_the_closed_form_twist(twist_block):
    """Uniform station torque -> modal forces (ModalBlock.pb) -> static elastic response
    equals the relieved closed form (docs/twist_kernels.md s.2) at the stations."""
    _, blk, phi = twist_block
    q = blk.pb @ np.ones(phi.size)                 # 1 N m/m at every station
    el = blk.omega > 0
    beta = (q[el] / blk.omega[el] ** 2) @ blk.beta[el]
    ref = uniform_torque_response(RING, 1.0, phi, twist_inertia=True)
    err = np.max(np.abs(beta - ref.beta_rad)) / np.max(np.abs(ref.beta_rad))
    assert err < 2e-4                                # 40 modes: 3e-5 on the basis grid
    # no work on the translation (beta = 0) and the rigid part is what the relief removes
    assert q[0] == 0.0


def _groove_modes(blk, twist):
    g = Groove()
    return GrooveModes(blk, g, roughness=Roughness(), viscosity_pa_s=5e-3,
                       composite_modulus_pa=g.composite_modulus_pa(2.03e11, 0.3),
                       crankcase_pressure_pa=1e5, radial_thickness_m=D,
                       mass_per_length_kg_m=RING.mass_per_length_kg_m, film_tol=1e-6,
                       max_iterations=30, twist=twist)


@pytest.mark.parametrize("gap", [25e-6, 9.8e-6, 2e-6, 0.4e-6])
def test_twisted_groove_at_zero_twist_is_the_parallel_groove(twist_block, gap):
    """Only the translation moving (beta = 0): the twisted lands give the parallel
    groove's axial loads and uu-linearisation; the land moments are the offset of the
    land from the centroid."""
    _, blk, phi = twist_block
    x = np.zeros(blk.n)
    v = np.zeros(blk.n)
    x[0] = (gap - Groove().start_lower_gap_m) / blk.u[0, 0]
    v[0] = -0.01 / blk.u[0, 0]
    f_t = np.full(phi.size, 3.0)
    par = _groove_modes(blk, False).forces(2e6, 100.0, x, v, f_t)
    tw = _groove_modes(blk, True).forces(2e6, 100.0, x, v, f_t)
    np.testing.assert_allclose(tw.axial_n_m, par.axial_n_m, rtol=1e-11, atol=1e-9)
    np.testing.assert_allclose(tw.modal_film[0], par.modal_film[0], rtol=1e-11)
    for a, b in zip(tw.lin, par.lin, strict=True):
        assert a[0, 0] == pytest.approx(b[0, 0], rel=1e-10)
    rc = land_centre_m(D, Groove().land_width_m)
    np.testing.assert_allclose(tw.twist.lands_n, -rc * (tw.lower_reaction_n_m
                                                         - tw.upper_reaction_n_m),
                               rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(tw.twist.friction_n, 0.0)   # no liner torque given


def test_twisted_groove_station_jacobians_match_finite_differences(twist_block):
    """d(f_A, m)/d(u, beta) and d/d(u', beta') at the stations: exact (central FD)."""
    _, blk, phi = twist_block
    gm = _groove_modes(blk, True)
    rng = np.random.default_rng(7)
    # five gap regimes at once: contact, thin and thick flooded films, the band, dry
    x = np.zeros(blk.n)
    x[0] = (3e-6 - Groove().start_lower_gap_m) / blk.u[0, 0]
    x[1:6] = rng.normal(size=5) * 2e-7 / np.max(np.abs(blk.u[1:6]), axis=1)
    v = np.zeros(blk.n)
    v[0] = -0.02 / blk.u[0, 0]
    v[1:6] = rng.normal(size=5) * 1e-3 / np.max(np.abs(blk.u[1:6]), axis=1)
    f_t = np.zeros(phi.size)
    base = gm.forces(1e6, 0.0, x, v, f_t)

    def station_loads(xx, vv):
        ld = gm.forces(1e6, 0.0, xx, vv, f_t)
        return np.stack([ld.axial_n_m, ld.twist.torque_n])      # (2, N)

    # a station perturbation of (u, beta) through modal coordinates: least squares
    shapes = np.stack([blk.u, blk.beta])                          # (2, n, N)
    for comp in (0, 1):
        target = np.zeros((2, phi.size))
        target[comp] = 1.0
        a = np.linalg.lstsq(np.vstack([blk.u.T, blk.beta.T]), target.ravel(),
                            rcond=None)[0]
        moved = np.einsum("k,ckn->cn", a, shapes)
        for jac, which in ((base.twist.station_stiffness, "x"),
                           (base.twist.station_damping, "v")):
            h = 1e-9 if which == "x" else 1e-5
            if comp == 1:
                h = h / 1e-3
            xp, vp = (x + h * a, v) if which == "x" else (x, v + h * a)
            xm, vm = (x - h * a, v) if which == "x" else (x, v - h * a)
            fd = (station_loads(xp, vp) - station_loads(xm, vm)) / (2 * h)
            pred = np.einsum("nij,jn->in", jac, moved)
            scale = np.max(np.abs(fd), axis=1, keepdims=True) + 1e-30
            np.testing.assert_allclose(pred / scale, fd / scale, atol=1e-6)


def test_matrix2_projects_the_station_jacobians(twist_block):
    _, blk, phi = twist_block
    gm = _groove_modes(blk, True)
    k = np.random.default_rng(1).normal(size=(phi.size, 2, 2))
    got = gm.matrix2(k)
    want = gm.matrix(k[:, 0, 0]) - (blk.pu * k[:, 0, 1]) @ blk.beta.T \
        - (blk.pb * k[:, 1, 0]) @ blk.u.T - (blk.pb * k[:, 1, 1]) @ blk.beta.T
    np.testing.assert_allclose(got, want, rtol=1e-14, atol=1e-14 * np.max(np.abs(want)))


# ----------------------------------------------------------------------- the cycle step
def _stepper(twist_coupling, method="analytic"):
    from fem.basis import compute_basis
    from fem.solid import solve_fe_solid
    from tribology.cycle import CycleOptions
    from tribology.elastic import ElasticOptions
    from tribology.elastic_step import ElasticStepper
    from tribology.params import OPERATING_POINTS, Engine, GasModel, Liner, Lubricant
    from tribology.profile import FaceProfile

    basis = (solve_fe_solid(RING, n_per_plane=20, twist_inertia=True)
             if method == "fe-solid"
             else compute_basis(RING, method, n_modes=20, twist_inertia=True))
    el = ElasticOptions(n_stations=24, n_modes_in_plane=6, n_modes_out_of_plane=20,
                        twist_coupling=twist_coupling)
    return ElasticStepper(RING, Engine(), GasModel(), Lubricant(), Roughness(), Liner(),
                          OPERATING_POINTS["1000rpm-40C-part"], basis, True, Groove(),
                          FaceProfile(), 200, CycleOptions(), el)


def _run(stepper, th0, n, step):
    from tribology.runin import CrankPoint

    st = stepper.start(CrankPoint(0, th0, th0))
    for k in range(1, n + 1):
        st = stepper.advance(st, CrankPoint(k, th0 + k * step, th0 + k * step))
    return st


@pytest.fixture(scope="module")
def settled():
    """The two-way ring released at 60 deg, after 12 steps of 2 deg (analytic basis)."""
    stepper = _stepper("two-way")
    return stepper, _run(stepper, 60.0, 12, 2.0)


def test_two_way_ring_settles_into_torque_equilibrium(settled):
    """Released at rest at mid-clearance at 60 deg (expansion, 1000 rpm / 40 degC / part
    throttle), the twisting ring settles on its lower land's film: after 24 deg every
    elastic mode is in static equilibrium with the torques and forces at its state,
    the rigid modes are unloaded, and the torques are the ones the paper's Phi_F = 0
    leaves out (friction, face pressure and lands each ~0.06 N m/m)."""
    stepper, st = settled
    blk = stepper.oop_block
    el = blk.omega > 0
    q = st.groove.modal
    resid = np.linalg.norm(blk.omega[el] ** 2 * st.x_oop[el] - q[el])
    assert resid < 1e-3 * np.linalg.norm(q[el])            # measured 3e-5
    tw = st.groove.twist
    parts = np.abs([np.mean(tw.friction_n), np.mean(tw.face_n), np.mean(tw.lands_n)])
    assert np.all(parts > 0.02) and np.all(parts < 0.2)      # N m/m
    # the rigid modes carry almost no net load: the lands balance gas, inertia and
    # friction (translation: 2.5e-6 of the load; the slowly moving tilt: 3e-3)
    ext, film = st.groove.modal_external[~el], st.groove.modal_film[~el]
    assert np.all(np.abs(q[~el]) <= 1e-2 * (np.abs(ext) + np.abs(film)) + 1e-9)
    beta = st.x_oop @ blk.beta
    assert 1e-3 < np.max(np.abs(beta)) < 3e-3                # rad; measured 1.85e-3
    assert stepper.n_stalled == 0


def test_one_way_ring_does_not_twist_in_a_round_bore():
    stepper = _stepper("one-way")
    st = _run(stepper, 60.0, 3, 2.0)
    assert np.max(np.abs(st.x_oop @ stepper.oop_block.beta)) == 0.0
    assert st.groove.twist is None


def _twist_state(stepper, st):
    tw = st.groove.twist
    return np.array([np.max(np.abs(st.x_oop @ stepper.oop_block.beta)),
                     np.mean(tw.friction_n), np.mean(tw.face_n), np.mean(tw.lands_n)])


def test_two_way_twist_is_basis_independent_fe_beam(settled):
    """The same window on the fe-beam basis: max twist and the three torques agree with
    the analytic basis (measured 4e-7; the two bases' frequencies differ by ~1e-6)."""
    ref = _twist_state(*settled)
    stepper = _stepper("two-way", "fe-beam")
    got = _twist_state(stepper, _run(stepper, 60.0, 12, 2.0))
    np.testing.assert_allclose(got, ref, rtol=1e-5)


@pytest.mark.slow
def test_two_way_twist_is_basis_independent_fe_solid(settled):
    """The same window on the 3-D solid's basis (measured: max twist 4.1e-4, torques
    <= 1e-3 relative to the analytic basis; the solid's twist carries the 3-D section's
    warping, the beam's does not)."""
    ref = _twist_state(*settled)
    stepper = _stepper("two-way", "fe-solid")
    got = _twist_state(stepper, _run(stepper, 60.0, 12, 2.0))
    np.testing.assert_allclose(got, ref, rtol=2e-3)

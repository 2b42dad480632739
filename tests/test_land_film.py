"""Twisted groove-land film (tribology.land_film), docs/twist_kernels.md s.4.

Independent references: 80-digit decimal closed forms of the gap moments, the project's
finite-difference Reynolds solver with a per-node dh/dt (order 2 and its Richardson limit),
the parallel land_reaction of tribology.groove, the pure-approach tilted pad, adaptive
quadrature of the Greenwood-Tripp pressure, and central finite differences.
"""

from __future__ import annotations

import itertools
import math
from decimal import Decimal, getcontext

import numpy as np
import pytest
from scipy.integrate import quad, trapezoid

from analytic.errors import InputError
from tribology.contact import (
    asperity_pressure_coefficient_pa,
    f52_closed_form,
    f72_closed_form,
    f92_closed_form,
    gt_f72_f92,
)
from tribology.groove import Groove, land_reaction
from tribology.land_film import (
    ASPERITY_CLOSED_FORM_MIN_SPAN,
    asperity_land,
    twisted_land_reaction,
    twisted_squeeze,
)
from tribology.params import Roughness
from tribology.reynolds import ConstantFluid, solve_reynolds
from tribology.tilted_pad import MOMENT_SERIES_THRESHOLD, gap_moments, tilted_pad_squeeze

ETA, L, P_AMB = 0.01, 3.0e-3, 1.0e5
ROUGH = Roughness()
E_PRIME = Groove().composite_modulus_pa(200e9, 0.3)
KW = dict(viscosity_pa_s=ETA, ambient_pressure_pa=P_AMB, roughness=ROUGH,
          composite_modulus_pa=E_PRIME)


def _decimal_moment(e: float, power: int, n: int) -> float:
    getcontext().prec = 80
    d = Decimal(e)
    lo, hi = 1 - d, 1 + d
    acc = Decimal(0)
    for j in range(n + 1):
        q = j - power + 1
        part = (hi / lo).ln() if q == 0 else (hi**q - lo**q) / q
        acc += math.comb(n, j) * (-1) ** (n - j) * part
    return float(acc / d ** (n + 1))


def test_gap_moments_match_high_precision_across_the_switch():
    e = np.geomspace(1e-7, 0.9999, 40)
    e = np.concatenate([e, -e, MOMENT_SERIES_THRESHOLD * (1.0 + np.array([-1e-15, 1e-15]))])
    for power, orders, tol in ((3, 5, 2e-14), (4, 6, 3e-14)):
        k = gap_moments(e, power, orders)
        ref = np.array([[_decimal_moment(float(x), power, n) for x in e]
                        for n in range(orders)])
        assert np.max(np.abs(k / ref - 1.0)) < tol
    k0 = gap_moments(0.0, 3, 5)
    assert np.array_equal(k0.ravel(), [2.0, 0.0, 2.0 / 3.0, 0.0, 0.4])


def _decimal_covariances(e: float) -> tuple[list[float], list[float]]:
    """``S_ab`` (T13) and ``dS_ab/de`` from 90-digit decimal central moments."""
    getcontext().prec = 90
    d = Decimal(e)
    lo, hi = 1 - d, 1 + d

    def moment(power, n):
        acc = Decimal(0)
        for j in range(n + 1):
            q = j - power + 1
            part = (hi / lo).ln() if q == 0 else (hi**q - lo**q) / q
            acc += math.comb(n, j) * (-1) ** (n - j) * part
        return acc / d ** (n + 1)

    k = [moment(3, n) for n in range(5)]
    dk = [-3 * moment(4, n + 1) for n in range(5)]
    s, ds = [], []
    for a, b in ((1, 1), (1, 2), (2, 2)):
        s.append(float(k[a + b] - k[a] * k[b] / k[0]))
        ds.append(float(dk[a + b] - (dk[a] * k[b] + k[a] * dk[b]) / k[0]
                        + k[a] * k[b] * dk[0] / k[0] ** 2))
    return s, ds


def test_covariances_match_high_precision_up_to_the_thin_edge():
    from tribology.land_film import THIN_EDGE_THRESHOLD, _covariances

    e = np.concatenate([np.geomspace(1e-5, 0.5, 6), 1.0 - np.geomspace(0.4, 1e-6, 14)])
    e = np.concatenate([e, -e, THIN_EDGE_THRESHOLD * (1.0 + np.array([-1e-15, 1e-15]))])
    s, ds = _covariances(e)
    ref = [_decimal_covariances(float(x)) for x in e]
    assert np.max(np.abs(s / np.array([r[0] for r in ref]).T - 1.0)) < 5e-14
    assert np.max(np.abs(ds / np.array([r[1] for r in ref]).T - 1.0)) < 6e-14


def _gt_reference(n: float, lam: float) -> float:
    """``F_n`` by adaptive quadrature of its defining integral, split at the peak."""
    def f(t):
        return t**n * math.exp(-0.5 * (lam + t) ** 2) / math.sqrt(2.0 * math.pi)

    c = max(0.0, -lam)
    pts = sorted({0.0, *[x for x in (c - 6, c - 2, c, c + 2, c + 6) if x > 0], c + 40})
    return sum(quad(f, a, b, epsabs=0.0, epsrel=1e-13, limit=200)[0]
               for a, b in itertools.pairwise(pts))


def test_f72_f92_closed_forms_and_their_derivative_identities():
    lam = np.concatenate([np.linspace(-8.0, 12.0, 81), [0.25, 0.2500001, 2.0, 2.0000001]])
    for n, fn in ((3.5, f72_closed_form), (4.5, f92_closed_form)):
        ref = np.array([_gt_reference(n, x) for x in lam])
        assert np.max(np.abs(fn(lam) / ref - 1.0)) < 2e-10
    # the ln-F tables the asperity integral uses, off their grid
    off = np.linspace(-3.99, 11.99, 4001) + 0.0012345
    f7, f9 = gt_f72_f92(off)
    assert np.max(np.abs(f7 / f72_closed_form(off) - 1.0)) < 1e-11
    assert np.max(np.abs(f9 / f92_closed_form(off) - 1.0)) < 1e-11
    # d F_n / d lam = -n F_(n-1), by a central difference of the closed forms
    x, d = np.linspace(-3.0, 6.0, 19), 1e-5
    for n, fn, lower in ((3.5, f72_closed_form, f52_closed_form),
                         (4.5, f92_closed_form, f72_closed_form)):
        fd = (fn(x + d) - fn(x - d)) / (2 * d)
        # (step-limited: truncation ~d^2, rounding ~1e-16/d)
        assert np.max(np.abs(fd / (-n * lower(x)) - 1.0)) < 1e-7


GAPS = np.array([-7e-6, -0.3e-6, 0.3e-6, 1e-6, 5e-6, 9.7e-6, 10.0e-6, 10.3e-6, 12e-6])


@pytest.mark.parametrize("rate", [-2e-3, -1e-5, 0.0, 3e-3, 3e-2])
@pytest.mark.parametrize("rough", [ROUGH, Roughness(f52_method="polynomial")])
@pytest.mark.parametrize("p_cav", [None, P_AMB - 3e4])
def test_parallel_limit_is_land_reaction(rate, rough, p_cav):
    g = Groove(cavitation_pressure_pa=p_cav)
    kw = {**KW, "roughness": rough}
    v = np.full(GAPS.shape, rate)
    ref = land_reaction(g, GAPS, v, **kw)
    got = twisted_land_reaction(g, GAPS, GAPS, v, v, **kw)
    for a, b in ((got.total_n_m, ref.total_n_m), (got.squeeze_n_m, ref.squeeze_n_m),
                 (got.asperity_n_m, ref.asperity_n_m), (got.flooded, ref.flooded),
                 (got.stiffness[:, 0].sum(axis=1), ref.d_gap_n_m2),
                 (got.damping[:, 0].sum(axis=1), ref.d_rate_n_s_m2)):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=0.0)
    assert np.all(got.moment_n == 0.0)
    assert np.all(got.squeeze_moment_n == 0.0) and np.all(got.asperity_moment_n == 0.0)
    # symmetry: the moment's sensitivities to the two edges cancel exactly
    np.testing.assert_allclose(got.stiffness[:, 1, 0], -got.stiffness[:, 1, 1],
                               rtol=1e-12, atol=1e-300)


def test_pure_approach_is_the_tilted_pad():
    h1, h2 = np.array([2e-6, 9e-6, 1e-6, 4e-6]), np.array([9e-6, 2e-6, 25e-6, 4.4e-6])
    vel = 2e-3
    s = twisted_squeeze(h1, h2, -vel, -vel, viscosity_pa_s=ETA, width_m=L)
    t = tilted_pad_squeeze(h1, h2, vel, viscosity_pa_s=ETA, width_m=L)
    np.testing.assert_allclose(s.load_n_m, t.load_n_m, rtol=1e-13)
    np.testing.assert_allclose(s.moment_n, t.moment_n - 0.5 * L * t.load_n_m, rtol=1e-12)
    # the centre of pressure moves toward the smaller gap
    assert np.all(np.sign(s.moment_n) == -np.sign(h2 - h1))


def _fd_reynolds(h1, h2, v1, v2, n, cavitation):
    y = np.linspace(0.0, L, n)
    sol = solve_reynolds(h1 + (h2 - h1) * y / L, v1 + (v2 - v1) * y / L, dx_m=y[1],
                         sliding_speed_m_s=0.0, p_lower_pa=P_AMB, p_upper_pa=P_AMB,
                         fluid=ConstantFluid(ETA), cavitation=cavitation)
    p = sol.pressure_pa[0] - P_AMB
    return trapezoid(p, y), trapezoid((y - 0.5 * L) * p, y)


@pytest.mark.parametrize("case", [(2e-6, 7e-6, -1e-3, -3e-3), (3e-6, 8e-6, 1e-3, -2e-3)])
def test_full_film_against_the_reynolds_solver_order_2(case):
    s = twisted_squeeze(*case, viscosity_pa_s=ETA, width_m=L, cavitation_dp_pa=math.inf)
    exact = np.array([s.load_n_m[0], s.moment_n[0]])
    fd = np.array([_fd_reynolds(*case, n, "none") for n in (101, 201, 401)])
    err = np.abs(fd / exact - 1.0)
    order = np.log2(err[:-1] / err[1:])
    assert np.all(np.abs(order - 2.0) < 0.02), order
    richardson = (4.0 * fd[2] - fd[1]) / 3.0
    assert np.all(np.abs(richardson / exact - 1.0) < 2e-7)


def _fd_jacobian(fun, x, rel=1e-6):
    """Central differences of ``fun(x) -> (2,)`` w.r.t. each of the 4 entries of ``x``."""
    x = np.asarray(x, float)
    cols = []
    for i in range(4):
        d = rel * max(abs(x[i]), 1e-9)
        xp, xm = x.copy(), x.copy()
        xp[i] += d
        xm[i] -= d
        cols.append((fun(xp) - fun(xm)) / (2 * d))
    return np.array(cols).T      # (2 outputs, 4 inputs)


# the sixth has its inner edge below the squeeze floor (e = 0.9994 there)
FULL_CASES = [(2e-6, 7e-6, -1e-3, -3e-3), (0.6e-6, 9.6e-6, -2e-3, -1e-4),
              (4e-6, 4.0000001e-6, -1e-3, -1e-3), (9.9e-6, 9.8e-6, -3e-3, -1e-3),
              (0.2e-6, 0.9e-6, -1e-4, -5e-4), (-0.1e-6, 1.5e-6, -1e-3, -2e-3),
              # cavitated (one edge opening), in the flooded band and in asperity contact
              (9.5e-6, 10.3e-6, -1e-3, 2e-3), (0.4e-6, 2.5e-6, -1e-3, 3e-3)]


@pytest.mark.parametrize("case", FULL_CASES)
def test_jacobians_against_central_differences(case):
    g = Groove()

    def fun(x):
        r = twisted_land_reaction(g, x[0], x[1], x[2], x[3], **KW)
        return np.array([r.total_n_m[0], r.moment_n[0]])

    r = twisted_land_reaction(g, *case, **KW)
    jac = np.concatenate([r.stiffness[0], r.damping[0]], axis=1)
    fd = _fd_jacobian(fun, case)
    scale = np.abs(jac).max(axis=1, keepdims=True)
    assert np.max(np.abs(jac - fd) / scale) < 1e-6


def test_pure_rotation_of_a_parallel_land():
    h, vt = 5e-6, 1e-3          # inner edge closing, outer opening at the same speed
    full = twisted_squeeze(h, h, -vt, vt, viscosity_pa_s=ETA, width_m=L,
                           cavitation_dp_pa=math.inf)
    assert full.load_n_m[0] == 0.0
    assert full.moment_n[0] == pytest.approx(-ETA * L**4 * vt / (30 * h**3), rel=1e-14)
    cav = twisted_squeeze(h, h, -vt, vt, viscosity_pa_s=ETA, width_m=L)
    # no tension: the opening half cavitates, the closing half pushes the ring away
    assert cav.branch[0] == 1 and cav.load_n_m[0] > 0.0 and cav.moment_n[0] < 0.0
    assert L / 2 < cav.inner_boundary_m[0] < L and cav.outer_boundary_m[0] == L


def test_full_film_damping_is_reciprocal_and_dissipative():
    rng = np.random.default_rng(3)
    h1, h2 = rng.uniform(0.3e-6, 10e-6, 50), rng.uniform(0.3e-6, 10e-6, 50)
    s = twisted_squeeze(h1, h2, -1e-3, -2e-3, viscosity_pa_s=ETA, width_m=L)
    # (approach v_m, rotation rate omega = (v2 - v1)/L) are work-conjugate to (W, M):
    # (v1, v2) = (v_m - omega L/2, v_m + omega L/2)
    conv = np.array([[1.0, 1.0], [-0.5 * L, 0.5 * L]])       # rows: d(v1, v2)/d(v_m, omega)
    dw_dom = s.d_rate[:, 0, :] @ conv[1]
    dm_dvm = s.d_rate[:, 1, :] @ conv[0]
    np.testing.assert_allclose(dw_dom, dm_dvm, rtol=1e-12)
    c = np.stack([s.d_rate[:, 0, :] @ conv[0], dw_dom, dm_dvm,
                  s.d_rate[:, 1, :] @ conv[1]], axis=1).reshape(-1, 2, 2)
    assert np.all(np.linalg.eigvalsh(-c) > 0.0)              # power int p dh/dt < 0


def _asperity_reference(rough, h1, h2):
    k = asperity_pressure_coefficient_pa(rough, E_PRIME)

    def p(y):
        return k * float(f52_closed_form((h1 + (h2 - h1) * y / L) / rough.sigma_m)[0])

    w = quad(p, 0.0, L, epsabs=0.0, epsrel=1e-12, limit=200)[0]
    m = quad(lambda y: (y - 0.5 * L) * p(y), 0.0, L, epsabs=0.0, epsrel=1e-12, limit=200)[0]
    return w, m


@pytest.mark.parametrize("h1, h2", [(0.1e-6, 6e-6), (2e-6, -0.4e-6), (0.5e-6, 0.6e-6),
                                    (-1e-6, 1e-6), (1e-6, 1.2e-6), (-3e-6, 3e-6)])
def test_asperity_integral_against_quadrature(h1, h2):
    w, m, _ = asperity_land(ROUGH, E_PRIME, np.array([h1]), np.array([h2]), L)
    w_ref, m_ref = _asperity_reference(ROUGH, h1, h2)
    assert w[0] == pytest.approx(w_ref, rel=1e-9)
    assert m[0] == pytest.approx(m_ref, rel=1e-9, abs=1e-9 * abs(w_ref) * L)


def test_asperity_polynomial_integral_is_exact():
    rough = Roughness(f52_method="polynomial")
    from tribology.contact import f52_polynomial

    k = asperity_pressure_coefficient_pa(rough, E_PRIME)
    for h1, h2 in ((0.1e-6, 3e-6), (2.5e-6, 0.2e-6), (0.3e-6, 0.5e-6)):
        def p(y, h1=h1, h2=h2):
            return k * float(f52_polynomial((h1 + (h2 - h1) * y / L) / rough.sigma_m))

        w_ref = quad(p, 0.0, L, epsabs=0.0, epsrel=1e-12, limit=200)[0]
        m_ref = quad(lambda y, p=p: (y - 0.5 * L) * p(y), 0.0, L, epsabs=0.0,
                     epsrel=1e-12, limit=200)[0]
        w, m, _ = asperity_land(rough, E_PRIME, np.array([h1]), np.array([h2]), L)
        assert w[0] == pytest.approx(w_ref, rel=1e-11)
        assert m[0] == pytest.approx(m_ref, rel=1e-10)


def test_asperity_continuous_across_the_closed_form_switch():
    s = ASPERITY_CLOSED_FORM_MIN_SPAN * ROUGH.sigma_m
    h1 = np.full(2, 0.4e-6)
    h2 = h1 + s * (1.0 + np.array([-1e-12, 1e-12]))
    w, m, jac = asperity_land(ROUGH, E_PRIME, h1, h2, L)
    assert abs(w[1] / w[0] - 1.0) < 1e-10 and abs(m[1] / m[0] - 1.0) < 1e-10
    assert np.max(np.abs(jac[1] / jac[0] - 1.0)) < 1e-8


def test_bad_input_names_the_field():
    with pytest.raises(InputError, match="gap_inner_m"):
        twisted_squeeze(-1e-6, 1e-6, 0.0, 0.0, viscosity_pa_s=ETA, width_m=L)
    with pytest.raises(InputError, match="viscosity_pa_s"):
        twisted_squeeze(1e-6, 1e-6, 0.0, 0.0, viscosity_pa_s=0.0, width_m=L)
    with pytest.raises(InputError, match="rate_outer_m_s"):
        twisted_squeeze(1e-6, 1e-6, 0.0, math.nan, viscosity_pa_s=ETA, width_m=L)
    with pytest.raises(InputError, match="cavitation_dp_pa"):
        twisted_squeeze(1e-6, 1e-6, 0.0, 0.0, viscosity_pa_s=ETA, width_m=L,
                        cavitation_dp_pa=-1.0)
    with pytest.raises(InputError, match="composite_modulus_pa"):
        twisted_land_reaction(Groove(), 1e-6, 1e-6, 0.0, 0.0, viscosity_pa_s=ETA,
                              ambient_pressure_pa=P_AMB, roughness=ROUGH)


# --- cavitated branches (T19-T21) --------------------------------------------------------
def _fd_cavitated(h1, h2, v1, v2, n, dp):
    y = np.linspace(0.0, L, n)
    sol = solve_reynolds(h1 + (h2 - h1) * y / L, v1 + (v2 - v1) * y / L, dx_m=y[1],
                         sliding_speed_m_s=0.0, p_lower_pa=P_AMB, p_upper_pa=P_AMB,
                         fluid=ConstantFluid(ETA), cavitation_pressure_pa=P_AMB - dp)
    p = sol.pressure_pa[0] - P_AMB
    return np.array([trapezoid(p, y), trapezoid((y - 0.5 * L) * p, y)])


def _reference_cavitated(h1, h2, v1, v2, dp):
    """Free boundaries by brentq on adaptive quadratures of (T19); W, M by quadrature."""
    from scipy.optimize import brentq

    def h(y):
        return h1 + (h2 - h1) * y / L

    def vv(y):
        return v1 * y + 0.5 * (v2 - v1) * y * y / L        # V(y) = int_0^y v

    def q(f, a, b):
        # full_output: quad's round-off note (the integrands vanish at the free
        # boundary) is not printed; the assertions below check the accuracy
        return quad(f, a, b, epsabs=0.0, epsrel=1e-13, limit=200, full_output=1)[0]

    def p_in(a):       # p(a) of the inner zone with p(0) = 0, p'(a) = 0
        return 12 * ETA * q(lambda t: (vv(t) - vv(a)) / h(t) ** 3, 0.0, a)

    def p_out(b):      # p(b) of the outer zone with p(L) = 0, p'(b) = 0
        return -12 * ETA * q(lambda t: (vv(t) - vv(b)) / h(t) ** 3, b, L)

    y0 = min(max(v1 * L / (v1 - v2), 0.0), L) if v1 != v2 else 0.0
    lo, hi = (0.0 if v1 > 0 else y0), (L if v2 > 0 else y0)
    a = 0.0 if (dp == 0 and v1 > 0) else brentq(lambda x: p_in(x) + dp, lo, hi, xtol=1e-16)
    b = L if (dp == 0 and v2 > 0) else brentq(lambda x: p_out(x) + dp, lo, hi, xtol=1e-16)
    mid = 0.5 * L
    w = -a * dp - 12 * ETA * q(lambda y: y * (vv(y) - vv(a)) / h(y) ** 3, 0.0, a)
    w += b * dp - 12 * ETA * q(lambda y: y * (vv(y) - vv(b)) / h(y) ** 3, b, L)
    w += -dp * (b - a)
    m = -0.5 * (a - mid) ** 2 * dp
    m -= 6 * ETA * q(lambda y: (y - mid) ** 2 * (vv(y) - vv(a)) / h(y) ** 3, 0.0, a)
    m += 0.5 * (b - mid) ** 2 * dp
    m -= 6 * ETA * q(lambda y: (y - mid) ** 2 * (vv(y) - vv(b)) / h(y) ** 3, b, L)
    m -= 0.5 * dp * ((b - mid) ** 2 - (a - mid) ** 2)
    return a, b, w, m


CAVITATED = [((2e-6, 7e-6, -1e-3, 3e-3), 0.0), ((3e-6, 8e-6, 1e-3, 2e-3), 3e4),
             ((3e-6, 8e-6, -1e-3, 4e-3), 3e4), ((6e-6, 1e-6, 2e-3, -1e-3), 1e4)]


@pytest.mark.parametrize("case, dp", CAVITATED)
def test_cavitated_against_quadrature_of_the_free_boundary_problem(case, dp):
    s = twisted_squeeze(*case, viscosity_pa_s=ETA, width_m=L, cavitation_dp_pa=dp)
    a, b, w, m = _reference_cavitated(*case, dp)
    assert s.branch[0] == 1
    assert s.inner_boundary_m[0] == pytest.approx(a, rel=1e-10, abs=1e-13 * L)
    assert s.outer_boundary_m[0] == pytest.approx(b, rel=1e-10, abs=1e-13 * L)
    assert s.boundary_error_m[0] < 1e-14 * L
    assert s.load_n_m[0] == pytest.approx(w, rel=1e-10)
    assert s.moment_n[0] == pytest.approx(m, rel=1e-9, abs=1e-10 * abs(w) * L)


@pytest.mark.parametrize("case, dp", CAVITATED[:3])
def test_cavitated_against_the_reynolds_solver_order_2(case, dp):
    s = twisted_squeeze(*case, viscosity_pa_s=ETA, width_m=L, cavitation_dp_pa=dp)
    exact = np.array([s.load_n_m[0], s.moment_n[0]])
    ns = np.array([201, 401, 801, 1601])
    err = np.abs(np.array([_fd_cavitated(*case, n, dp) for n in ns]) / exact - 1.0)
    # the free boundary sits anywhere in its cell: the error is O(dx^2) with a
    # coefficient that wanders, so fit the order and bound the spread of err n^2
    for col in err.T:
        order = -np.polyfit(np.log(ns), np.log(col), 1)[0]
        assert abs(order - 2.0) < 0.25, order
        c = col * ns**2
        assert c.max() / c.min() < 3.0


def test_branches_agree_with_the_reynolds_solver_on_random_lands():
    rng = np.random.default_rng(7)
    branches = []
    for _ in range(16):
        h1, h2 = rng.uniform(0.5e-6, 10e-6, 2)
        v1, v2 = rng.uniform(-3e-3, 3e-3, 2)
        dp = float(rng.choice([0.0, 1e4, 5e4, 3e5]))
        s = twisted_squeeze(h1, h2, v1, v2, viscosity_pa_s=ETA, width_m=L,
                            cavitation_dp_pa=dp)
        fd = _fd_cavitated(h1, h2, v1, v2, 801, dp)
        scale = ETA * max(abs(v1), abs(v2)) * L**3 / min(h1, h2) ** 3
        err = np.abs([fd[0] - s.load_n_m[0], (fd[1] - s.moment_n[0]) / L]) / scale
        assert err.max() < 5e-6
        branches.append(int(s.branch[0]))
    assert 0 < sum(branches) < len(branches)      # both branches were exercised


@pytest.mark.parametrize("case, dp", [*CAVITATED, ((5e-6, 5e-6, 2e-3, 2e-3), 2e4),
                                      ((3e-6, 8e-6, 1e-3, -2e-3), 1e4)])
def test_cavitated_jacobians_against_central_differences(case, dp):
    def fun(x):
        s = twisted_squeeze(*x, viscosity_pa_s=ETA, width_m=L, cavitation_dp_pa=dp)
        return np.array([s.load_n_m[0], s.moment_n[0]])

    s = twisted_squeeze(*case, viscosity_pa_s=ETA, width_m=L, cavitation_dp_pa=dp)
    assert s.branch[0] == 1
    jac = np.concatenate([s.d_gap[0], s.d_rate[0]], axis=1)
    fd = _fd_jacobian(fun, case)
    scale = np.abs(jac).max(axis=1, keepdims=True)
    assert np.max(np.abs(jac - fd) / scale) < 1e-6


def test_free_boundary_derivative_identity():
    """``dp_a/da = -12 eta v(a) I_0(a)`` (T19) against the zone's chain rule (T20)."""
    from tribology._land_cavity import _edge_pressure, _zone

    rng = np.random.default_rng(5)
    n = 40
    h1, h2 = rng.uniform(0.3e-6, 10e-6, n), rng.uniform(0.3e-6, 10e-6, n)
    v1, v2 = rng.uniform(-3e-3, 3e-3, n), rng.uniform(-3e-3, 3e-3, n)
    a = rng.uniform(0.0, L, n)
    p, dpda = _edge_pressure(a, h1, h2, v1, v2, ETA, L)
    vals, grad = _zone(a, h1, h2, v1, v2, ETA, L)
    np.testing.assert_allclose(p, vals[0], rtol=1e-13)
    np.testing.assert_allclose(dpda, grad[0, 0], rtol=1e-12)


@pytest.mark.parametrize("dp", [0.0, 3e4])
def test_cavitated_damping_is_reciprocal_and_dissipative(dp):
    """Swift-Stieber is a minimum principle (min int h^3 p'^2/2 + 12 eta v p, p >= -dp), so
    p = grad_v of its value / (12 eta) and dp(y)/dv(y') is symmetric: the damping in
    (v_m, omega) stays symmetric on the cavitated branch, a check of T21."""
    rng = np.random.default_rng(3)
    n = 200
    h1, h2 = rng.uniform(0.3e-6, 10e-6, n), rng.uniform(0.3e-6, 10e-6, n)
    v1, v2 = rng.uniform(-3e-3, 3e-3, n), rng.uniform(-3e-3, 3e-3, n)
    s = twisted_squeeze(h1, h2, v1, v2, viscosity_pa_s=ETA, width_m=L, cavitation_dp_pa=dp)
    conv = np.array([[1.0, 1.0], [-0.5 * L, 0.5 * L]])       # rows: d(v1, v2)/d(v_m, omega)
    c = np.einsum("nij,kj->nik", s.d_rate, conv)
    live = (s.branch == 1) & (np.abs(c).max(axis=(1, 2)) > 0.0)
    assert live.sum() > 50
    scale = np.sqrt(np.abs(c[:, 0, 0] * c[:, 1, 1]))[live]
    assert np.max(np.abs(c[live, 0, 1] - c[live, 1, 0]) / scale) < 1e-12
    ev = np.linalg.eigvalsh(-0.5 * (c + c.transpose(0, 2, 1)))[live]
    assert np.all(ev.min(axis=1) >= -1e-12 * np.abs(ev).max(axis=1))


def _switch_point(fun, lo, hi):
    """Bisect the parameter where ``fun(x).branch`` changes, to 1e-14 relative."""
    b_lo = fun(lo).branch[0]
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if fun(mid).branch[0] == b_lo:
            lo = mid
        else:
            hi = mid
        if hi - lo <= 1e-14 * abs(hi):
            break
    return fun(lo), fun(hi)


@pytest.mark.parametrize("dp, rates", [(0.0, (-1e-3, 0.0, 4e-3)), (3e4, (-1e-3, 0.0, 4e-3)),
                                       (3e4, (1e-3, -4e-3, -2e-3))])
def test_continuous_across_the_full_film_cavity_switch(dp, rates):
    v1, lo, hi = rates

    def fun(v2):
        return twisted_squeeze(2e-6, 7e-6, v1, v2, viscosity_pa_s=ETA, width_m=L,
                               cavitation_dp_pa=dp)

    left, right = _switch_point(fun, lo, hi)
    assert {int(left.branch[0]), int(right.branch[0])} == {0, 1}
    scale = abs(left.load_n_m[0]) + 1e-30
    assert abs(left.load_n_m[0] - right.load_n_m[0]) < 1e-8 * scale
    assert abs(left.moment_n[0] - right.moment_n[0]) < 1e-8 * scale * L


def test_continuous_as_an_edge_starts_to_open():
    for dp in (0.0, 3e4):
        s = twisted_squeeze(2e-6, 7e-6, np.array([-1e-15, 1e-15]), -2e-3,
                            viscosity_pa_s=ETA, width_m=L, cavitation_dp_pa=dp)
        assert abs(s.load_n_m[1] / s.load_n_m[0] - 1.0) < 1e-9
        assert abs(s.moment_n[1] / s.moment_n[0] - 1.0) < 1e-9


@pytest.mark.filterwarnings("error")
@pytest.mark.parametrize("p_cav", [None, P_AMB - 5e4])
def test_wild_iterates_stay_finite(p_cav):
    """Gaps through the land and rates over 9 decades (a Newton iterate's worst): finite."""
    rng = np.random.default_rng(11)
    n = 2000
    h1, h2 = rng.uniform(-10e-6, 50e-6, n), rng.uniform(-10e-6, 50e-6, n)
    v1 = rng.choice([-1.0, 1.0], n) * 10.0 ** rng.uniform(-9, 0, n)
    v2 = rng.choice([-1.0, 1.0], n) * 10.0 ** rng.uniform(-9, 0, n)
    v1[:50], v2[25:75] = 0.0, 0.0
    h2[100:200], v2[150:200] = h1[100:200], v1[150:200]
    r = twisted_land_reaction(Groove(cavitation_pressure_pa=p_cav), h1, h2, v1, v2, **KW)
    for field in r:
        assert np.all(np.isfinite(field))

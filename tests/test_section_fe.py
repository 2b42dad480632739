"""2-D FE of the cross-section: torsion constant and shear centre against closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from analytic.errors import InputError
from analytic.ring import rectangle_torsion_constant
from analytic.section import Section, section_outline
from fem.section_fe import solve_section
from fem.section_mesh import mesh_polygon, triangulate_polygon

D, B = 3.5e-3, 1.15e-3          # the V12 ring (paper Table 4)


def _rect(a, t):
    return np.array([(0.0, 0.0), (a, 0.0), (a, t), (0.0, t)])


def test_mesh_covers_the_polygon_exactly():
    out = section_outline(Section("inner-step", step_radial_m=1e-3, step_axial_m=0.4e-3,
                                  corner="top"), D, B)
    p, t = triangulate_polygon(out)
    a, b, c = (p[t[:, k]] for k in range(3))
    areas = 0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1])
                   - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))
    assert np.all(areas > 0)        # counter-clockwise, none flat
    assert areas.sum() == pytest.approx(D * B - 1e-3 * 0.4e-3, rel=1e-13)
    mesh = mesh_polygon(out, B / 8)
    levels = math.log(mesh.t.shape[1] / len(t), 4)   # uniform refinements: 4 per triangle
    assert levels == round(levels) >= 1
    edges = mesh.p[:, mesh.facets[0]] - mesh.p[:, mesh.facets[1]]
    assert np.linalg.norm(edges, axis=0).max() <= B / 8


def test_rectangle_torsion_brackets_the_series_and_converges_at_order_4():
    """Warping (upper) and Prandtl (lower) bounds of the Timoshenko-Goodier series (s.109);
    P2 elements: the energy error, hence the error of J, falls as h^4 on this smooth
    problem (the rectangle's convex corners do not limit it)."""
    exact = rectangle_torsion_constant(D, B)
    errs = []
    for h in (B / 2, B / 4, B / 8):
        res = solve_section(_rect(D, B), h_m=h)
        assert res.torsion_lower_bound_m4 < exact < res.torsion_constant_m4
        errs.append(res.torsion_constant_m4 / exact - 1.0)
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(orders > 3.4) and np.all(orders < 4.6), orders
    assert errs[-1] < 1e-5                        # the default mesh (B / 8)


def test_thin_strip_limit():
    """a/t = 40: J -> a t^3/3 (1 - 0.630 t/a) (Timoshenko & Goodier ch. 10: the
    narrow rectangle and the s.109 series). The FE brackets the series, and its ratio
    to the strip limit a t^3/3 is the series' end correction 1 - 0.63 t/a (1.6 %)."""
    a, t = 40.0e-3, 1.0e-3
    res = solve_section(_rect(a, t), h_m=t / 4)
    series = rectangle_torsion_constant(a, t)
    assert res.torsion_lower_bound_m4 < series < res.torsion_constant_m4
    assert res.torsion_bracket_rel < 1e-4
    ratio = res.torsion_constant_m4 / (a * t**3 / 3)
    assert ratio == pytest.approx(1.0 - 0.630247 * t / a, rel=2e-4)


def test_ellipse_error_is_the_geometric_error_of_the_inscribed_polygon():
    """J = pi a^3 b^3 / (a^2 + b^2) (Timoshenko & Goodier ch. 10, elliptic section).
    The N-gon inscribed in the ellipse lacks the relative area
    delta = 1 - sin(2 pi/N)/(2 pi/N) ~ (2 pi/N)^2/6, and J (dimension area^2) about
    2 delta: the error is geometric, of order 2 in N (order 2 in h with straight-sided
    elements), while the FE bracket of the polygon's own J is far smaller."""
    a, b = 2.0e-3, 1.0e-3
    exact = math.pi * a**3 * b**3 / (a**2 + b**2)
    errs = []
    for n in (16, 32):
        th = 2 * math.pi * np.arange(n) / n
        res = solve_section(np.c_[a * np.cos(th), b * np.sin(th)], h_m=b / 12)
        err = res.torsion_constant_m4 / exact - 1.0
        delta = 1.0 - math.sin(2 * math.pi / n) / (2 * math.pi / n)
        assert err == pytest.approx(-2.0 * delta, rel=0.03)
        assert res.torsion_bracket_rel < 0.01 * abs(err)
        # on the centre up to the discretisation error (the meshes are not symmetric)
        assert abs(res.shear_centre_r_m) < 1e-5 * a and abs(res.shear_centre_z_m) < 1e-5 * b
        errs.append(err)
    assert math.log2(errs[0] / errs[1]) == pytest.approx(2.0, abs=0.05)


@pytest.mark.parametrize("section", [
    Section(),
    Section("keystone", taper_deg=4.0),
])
def test_shear_centre_of_a_symmetric_section_is_on_its_axis(section):
    """Symmetric about z = b/2 (the meshes are not): the shear centre is on that axis;
    for the rectangle (doubly symmetric) it is the centroid."""
    res = solve_section(section_outline(section, D, B))
    assert res.shear_centre_z_m == pytest.approx(B / 2, abs=1e-6 * B)
    if section.is_rectangle:
        assert res.shear_centre_r_m == pytest.approx(D / 2, abs=1e-9 * D)
    else:  # keystone: on the wide (running-face) side of mid-thickness, toward the centroid
        assert D / 2 < res.shear_centre_r_m < D


def _channel(h, bf, t):
    """Channel with web height h and flange width bf (centre-line dimensions), wall t;
    the web's centre line at r = 0, flanges toward +r."""
    return np.array([(-t / 2, -h / 2 - t / 2), (bf, -h / 2 - t / 2), (bf, -h / 2 + t / 2),
                     (t / 2, -h / 2 + t / 2), (t / 2, h / 2 - t / 2), (bf, h / 2 - t / 2),
                     (bf, h / 2 + t / 2), (-t / 2, h / 2 + t / 2)])


def test_channel_shear_centre_tends_to_the_thin_walled_formula():
    """Thin-walled channel, equal walls: shear centre e = 3 bf^2 / (6 bf + h) from the
    web's centre line, on the side away from the flanges (Timoshenko & Gere, Mechanics
    of Materials, s.6.9; Roark Table 10.4). Thin-walled theory is the limit t -> 0: the
    difference falls with t (observed: as t^2) and is 1 % at t/h = 0.05."""
    h, bf = 20e-3, 10e-3
    e = 3 * bf**2 / (6 * bf + h)
    errs = []
    for t in (1.0e-3, 0.5e-3):
        res = solve_section(_channel(h, bf, t), h_m=t / 2)
        assert res.shear_centre_z_m == pytest.approx(0.0, abs=1e-6 * h)
        errs.append(abs(-res.shear_centre_r_m - e) / e)
    assert errs[0] < 0.012 and errs[1] < 0.003
    assert math.log2(errs[0] / errs[1]) == pytest.approx(2.0, abs=0.2)


def test_re_entrant_corner_converges_more_slowly_but_stays_bracketed():
    """The inner step's 270 deg corner makes the warping function singular (rho^(2/3)):
    J converges at order 4/3 asymptotically instead of 4 (observed 1.50 on h = b/2 ..
    b/8, 1.38 on b/4 .. b/16: from above, pre-asymptotic), and the warping/Prandtl
    bracket still holds the limit, monotone from both sides."""
    out = section_outline(Section("inner-step", step_radial_m=1e-3, step_axial_m=0.4e-3,
                                  corner="top"), D, B)
    res = [solve_section(out, h_m=h, grade_levels=0) for h in (B / 2, B / 4, B / 8)]
    j = np.array([r.torsion_constant_m4 for r in res])
    lo = np.array([r.torsion_lower_bound_m4 for r in res])
    assert np.all(np.diff(j) < 0) and np.all(np.diff(lo) > 0)   # monotone from both sides
    order = math.log2((j[0] - j[1]) / (j[1] - j[2]))
    assert 4.0 / 3.0 - 0.1 < order < 1.6


def _roark_trapezoid(m, n, length):
    """Roark's Formulas for Stress and Strain (7th ed.) Table 10.1, isosceles trapezoid
    with parallel sides m >= n a distance ``length`` apart (an approximate fit)."""
    s = (m - n) / length
    v_l = 0.10504 - 0.10 * s + 0.0848 * s**2 - 0.06746 * s**3 + 0.0515 * s**4
    v_s = 0.10504 + 0.10 * s + 0.0848 * s**2 + 0.06746 * s**3 + 0.0515 * s**4
    return length / 12 * (m + n) * (m**2 + n**2) - v_l * m**4 - v_s * n**4


def test_keystone_torsion_against_roarks_trapezoid():
    """Roark's fit reproduces the rectangle's series to 3.3e-5 (s = 0) and drifts with
    the taper; measured against the bracketed FE: 0.07 % at 2 deg, 0.28 % at 4 deg,
    0.96 % at 7.5 deg. Tolerance 0.5 % at 4 deg: the fit's accuracy, not the FE's
    (whose bracket is 2e-6)."""
    assert _roark_trapezoid(B, B, D) == pytest.approx(rectangle_torsion_constant(D, B),
                                                       rel=5e-5)
    sec = Section("keystone", taper_deg=4.0)
    res = solve_section(section_outline(sec, D, B))
    assert res.torsion_bracket_rel < 1e-5
    b_in = B - 2 * D * math.tan(math.radians(4.0))
    assert _roark_trapezoid(B, b_in, D) == pytest.approx(res.torsion_constant_m4, rel=5e-3)


def test_graded_mesh_at_the_re_entrant_corner_and_mirror_symmetry():
    """Local refinement at the step's corner (the default) tightens the bracket 80-fold
    at h = b/4 for 2.4 x the elements (measured; 150-fold for +35 % at the default b/8,
    docs/sections.md), inside the uniform mesh's bracket; a bottom step is the mirror
    image of a top one (same J, shear centre mirrored about b/2)."""
    kw = {"step_radial_m": 1e-3, "step_axial_m": 0.4e-3}
    top = section_outline(Section("inner-step", corner="top", **kw), D, B)
    uniform = solve_section(top, h_m=B / 4, grade_levels=0)
    graded = solve_section(top, h_m=B / 4)
    assert graded.provenance["re_entrant_corners"] == 1
    assert graded.torsion_bracket_rel < uniform.torsion_bracket_rel / 50
    assert uniform.torsion_lower_bound_m4 < graded.torsion_lower_bound_m4 \
        < graded.torsion_constant_m4 < uniform.torsion_constant_m4
    assert graded.provenance["n_elements"] < 3 * uniform.provenance["n_elements"]
    bottom = solve_section(section_outline(Section("inner-step", corner="bottom", **kw),
                                           D, B), h_m=B / 4)
    assert bottom.torsion_constant_m4 == pytest.approx(graded.torsion_constant_m4, rel=1e-12)
    assert bottom.shear_centre_r_m == pytest.approx(graded.shear_centre_r_m, rel=1e-9)
    assert bottom.shear_centre_z_m == pytest.approx(B - graded.shear_centre_z_m, rel=1e-9)


def test_many_vertex_outlines_take_the_lattice_mesh():
    """A measured outline has many short edges: the rectangle as a 274-vertex polygon is
    meshed by the interior lattice (no slivers) and still brackets the series; a 20 um
    barrel face sampled at 200 points lowers J by the removed material only."""
    sides = [np.c_[np.linspace(0, D, 80)[:-1], np.zeros(79)],
             np.c_[np.full(59, D), np.linspace(0, B, 60)[:-1]],
             np.c_[np.linspace(D, 0, 80)[:-1], np.full(79, B)],
             np.c_[np.zeros(59), np.linspace(B, 0, 60)[:-1]]]
    many = np.vstack(sides)
    res = solve_section(many)
    series = rectangle_torsion_constant(D, B)
    assert res.torsion_lower_bound_m4 < series < res.torsion_constant_m4
    assert res.torsion_bracket_rel < 2e-5 and res.provenance["n_elements"] < 3000
    z = np.linspace(0.0, B, 200)
    face = np.c_[D - 20e-6 * (2 * z / B - 1) ** 2, z]
    barrel = solve_section(np.vstack([[0.0, 0.0], face, [0.0, B]]))
    assert barrel.torsion_constant_m4 < res.torsion_lower_bound_m4
    assert barrel.torsion_constant_m4 == pytest.approx(series, rel=3e-3)
    assert barrel.shear_centre_z_m == pytest.approx(B / 2, abs=1e-6 * B)


def test_outline_argument_is_checked_and_oriented():
    ccw = solve_section(_rect(D, B), h_m=B / 4)
    cw = solve_section(_rect(D, B)[::-1], h_m=B / 4)
    assert cw.torsion_constant_m4 == pytest.approx(ccw.torsion_constant_m4, rel=1e-12)
    assert cw.properties.area_m2 == pytest.approx(D * B, rel=1e-14)
    for bad in ([[0, 0], [1, 1]], [[0, 0], [1, np.nan], [0, 1]], "square",
                [[0, 0], [1, 1], [1, 0], [0, 1]]):
        with pytest.raises(InputError) as exc:
            solve_section(bad)
        assert exc.value.field == "outline"


def test_shear_centre_change_estimates_its_error():
    """The change of the shear centre between meshes h and 2 h (``coarse_check``) is at
    least the error of the h-mesh value against a 4x finer mesh (bevelled ring, whose
    shear centre is off both axes)."""
    out = section_outline(Section("inner-bevel", bevel_m=0.5e-3, corner="top"), D, B)
    res = solve_section(out, h_m=B / 4)
    ref = solve_section(out, h_m=B / 16, coarse_check=False)
    err = math.hypot(res.shear_centre_r_m - ref.shear_centre_r_m,
                     res.shear_centre_z_m - ref.shear_centre_z_m)
    assert 0.0 < err <= res.provenance["shear_centre_change_m"] < 1e-3 * B
    assert "shear_centre_change_m" not in ref.provenance


@settings(max_examples=25, deadline=None)
@given(radii=st.lists(st.floats(0.3, 1.0), min_size=5, max_size=60),
       phase=st.floats(0.0, 2 * math.pi))
def test_any_star_polygon_is_meshed_exactly(radii, phase):
    """Random star-shaped outlines (concave, up to 60 vertices: both mesher paths): no
    flat triangle, and the triangles' areas add up to the polygon's exactly (so none
    overlaps or leaves a gap: they are all inside the outline by construction)."""
    n = len(radii)
    th = phase + 2 * math.pi * np.arange(n) / n
    out = np.c_[np.asarray(radii) * np.cos(th), np.asarray(radii) * np.sin(th)] * 1e-3
    mesh = mesh_polygon(out, 0.2e-3)
    p = mesh.p.T
    a, b, c = (p[mesh.t[k]] for k in range(3))
    areas = 0.5 * np.abs((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1])
                         - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))
    assert np.all(areas > 1e-9 * areas.max())
    exact = 0.5 * np.sum(out[:, 0] * np.roll(out[:, 1], -1) - np.roll(out[:, 0], -1) * out[:, 1])
    assert areas.sum() == pytest.approx(exact, rel=1e-12)
    assert len(mesh.boundary_facets()) >= n          # every outline edge on the boundary

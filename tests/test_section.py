"""Ring sections: outlines, exact area properties (Green's theorem), input errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from analytic.errors import InputError
from analytic.ring import Ring
from analytic.section import (
    Section,
    polygon_properties,
    section_outline,
    section_properties,
)

D, B = 3.5e-3, 1.15e-3          # the V12 ring (paper Table 4)


def _composite(parts):
    """Area properties of rectangles/triangles added (+) and removed (-) by the parallel
    axis theorem: an independent route to the same numbers as Green's theorem."""
    area = sum(s * a for s, a, *_ in parts)
    rc = sum(s * a * r for s, a, r, *_ in parts) / area
    zc = sum(s * a * z for s, a, r, z, *_ in parts) / area
    irr = sum(s * (i_rr + a * (r - rc) ** 2) for s, a, r, z, i_rr, _, _ in parts)
    izz = sum(s * (i_zz + a * (z - zc) ** 2) for s, a, r, z, _, i_zz, _ in parts)
    irz = sum(s * (i_rz + a * (r - rc) * (z - zc)) for s, a, r, z, _, _, i_rz in parts)
    return area, rc, zc, irr, izz, irz


def _rect(sign, r0, z0, w, h):
    return (sign, w * h, r0 + w / 2, z0 + h / 2, h * w**3 / 12, w * h**3 / 12, 0.0)


def _check(props, expected, rel=1e-12):
    area, rc, zc, irr, izz, irz = expected
    scale = max(abs(irr), abs(izz))
    assert props.area_m2 == pytest.approx(area, rel=rel)
    assert props.centroid_r_m == pytest.approx(rc, rel=rel)
    assert props.centroid_z_m == pytest.approx(zc, rel=rel)
    assert props.i_rr_m4 == pytest.approx(irr, rel=rel)
    assert props.i_zz_m4 == pytest.approx(izz, rel=rel)
    assert props.i_rz_m4 == pytest.approx(irz, abs=rel * scale)


def test_rectangle_reproduces_the_ring_exactly():
    ring = Ring()
    p = section_properties(Section(), ring.radial_thickness_m, ring.axial_width_m)
    # the rectangle path is the Ring's closed forms, bit for bit
    assert p.area_m2 == ring.area_m2
    assert p.i_rr_m4 == ring.i_in_plane_m4
    assert p.i_zz_m4 == ring.i_out_of_plane_m4
    assert p.polar_moment_m4 == ring.polar_moment_m4
    assert p.i_rz_m4 == 0.0 and p.principal_angle_deg == 0.0
    assert (p.centroid_r_m, p.centroid_z_m) == (D / 2, B / 2)
    # and Green's theorem on its outline agrees to rounding
    g = polygon_properties(section_outline(Section(), D, B))
    _check(g, (D * B, D / 2, B / 2, B * D**3 / 12, D * B**3 / 12, 0.0), rel=1e-14)


def test_keystone_against_the_trapezoid_formulas():
    taper = 4.0
    p = section_properties(Section("keystone", taper_deg=taper), D, B)
    b_in = B - 2 * D * math.tan(math.radians(taper))
    # trapezoid, parallel sides b_in (r = 0) and B (r = D): Roark Table A.1 case 4
    assert p.area_m2 == pytest.approx(D * (B + b_in) / 2, rel=1e-13)
    assert p.centroid_r_m == pytest.approx(D * (b_in + 2 * B) / (3 * (b_in + B)), rel=1e-13)
    assert p.centroid_z_m == pytest.approx(B / 2, rel=1e-13)
    # centroidal I about the axis parallel to the flanks (Roark Table A.1 case 4)
    assert p.i_rr_m4 == pytest.approx(D**3 * (B**2 + 4 * B * b_in + b_in**2)
                                      / (36 * (B + b_in)), rel=1e-12)
    # int over r of the chord's own w^3/12, w(r) linear from b_in to B
    assert p.i_zz_m4 == pytest.approx(D * (B**4 - b_in**4) / (48 * (B - b_in)), rel=1e-12)
    assert abs(p.i_rz_m4) < 1e-12 * p.i_rr_m4 and abs(p.principal_angle_deg) < 1e-9


@pytest.mark.parametrize("corner", ["top", "bottom"])
def test_inner_bevel_by_composite_areas(corner):
    c = 0.5e-3
    p = section_properties(Section("inner-bevel", bevel_m=c, corner=corner), D, B)
    # right triangle, legs c along +r and -+z from the corner: centroid c/3 from each leg,
    # I = c^4/36 about its own centroid, product -+c^4/72 (Roark Table A.1 case 5)
    zt = B - c / 3 if corner == "top" else c / 3
    sgn = 1.0 if corner == "top" else -1.0
    tri = (-1, c * c / 2, c / 3, zt, c**4 / 36, c**4 / 36, sgn * c**4 / 72)
    _check(p, _composite([_rect(1, 0, 0, D, B), tri]))
    # material removed at the top inner corner: the principal axis turns toward +z
    assert np.sign(p.principal_angle_deg) == sgn


@pytest.mark.parametrize("corner", ["top", "bottom"])
def test_inner_step_by_composite_areas(corner):
    sr, sa = 1.0e-3, 0.4e-3
    p = section_properties(Section("inner-step", step_radial_m=sr, step_axial_m=sa,
                                   corner=corner), D, B)
    z0 = B - sa if corner == "top" else 0.0
    _check(p, _composite([_rect(1, 0, 0, D, B), _rect(-1, 0, z0, sr, sa)]))


def test_rotated_rectangle_principal_axes():
    """A rectangle turned by 25 deg: principal values b d^3/12, d b^3/12 at 25 deg."""
    th = math.radians(25.0)
    rot = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
    pts = np.array([(0, 0), (D, 0), (D, B), (0, B)]) @ rot.T + [1e-3, 2e-3]
    p = polygon_properties(pts)
    assert p.i_1_m4 == pytest.approx(B * D**3 / 12, rel=1e-12)
    assert p.i_2_m4 == pytest.approx(D * B**3 / 12, rel=1e-12)
    assert p.principal_angle_deg == pytest.approx(25.0, rel=1e-10)


def test_polygon_clockwise_and_closed_forms_are_the_same_section():
    bevel = section_outline(Section("inner-bevel", bevel_m=0.3e-3, corner="top"), D, B)
    ref = polygon_properties(bevel)
    for pts in (bevel.tolist(), bevel[::-1].tolist(), [*bevel.tolist(), bevel[0].tolist()]):
        sec = Section("polygon", points_m=pts)
        got = section_properties(sec, D, B)
        assert got.area_m2 == pytest.approx(ref.area_m2, rel=1e-14)
        assert got.i_rz_m4 == pytest.approx(ref.i_rz_m4, rel=1e-12)
    assert Section("polygon", points_m=bevel.tolist()).points_m[0] == (0.0, 0.0)


@pytest.mark.parametrize(("kw", "field", "needle"), [
    ({"shape": "keystone", "taper_deg": 10.0}, "Section.taper_deg", "closes the inner side"),
    ({"shape": "keystone"}, "Section.taper_deg", "> 0 for shape = 'keystone'"),
    ({"shape": "keystone", "taper_deg": 95.0}, "Section.taper_deg", "< 90"),
    ({"shape": "inner-bevel", "bevel_m": 1.2e-3, "corner": "top"}, "Section.bevel_m",
     "larger than the section"),
    ({"shape": "inner-bevel", "bevel_m": 0.3e-3}, "Section.corner", "one of: top, bottom"),
    ({"shape": "inner-bevel", "bevel_m": 0.3e-3, "corner": "tpo"}, "Section.corner",
     "did you mean 'top'"),
    ({"shape": "inner-step", "step_radial_m": 3.5e-3, "step_axial_m": 1e-4,
      "corner": "top"}, "Section.step_radial_m", "larger than the section"),
    ({"shape": "inner-step", "step_radial_m": 1e-3, "step_axial_m": 2e-3,
      "corner": "bottom"}, "Section.step_axial_m", "larger than the section"),
    ({"shape": "inner-bevel", "bevel_m": -1e-4, "corner": "top"}, "Section.bevel_m", ">= 0"),
    ({"shape": "rectangle", "taper_deg": 3.0}, "Section.taper_deg", "applies to shape"),
    ({"shape": "keystone", "taper_deg": 3.0, "bevel_m": 1e-4}, "Section.bevel_m",
     "applies to shape 'inner-bevel'"),
    ({"shape": "polygon"}, "Section.points_m", "at least 3"),
    ({"shape": "polygon", "points_m": [(0, 0), (D, B)]}, "Section.points_m", "at least 3"),
    ({"shape": "polygon", "points_m": [(0, 0), (D, 0), (D, 0), (0, B)]}, "Section.points_m",
     "open"),
    ({"shape": "polygon", "points_m": [(0, 0), (D, B), (D, 0), (0, B)]}, "Section.points_m",
     "self-intersecting"),
    ({"shape": "polygon", "points_m": [(0, 0), (D, 0), (D, B), (0, B), (D / 2, 0)]},
     "Section.points_m", "self-intersecting"),
    # two lobes touching at one point (a vertex repeated, not consecutively)
    ({"shape": "polygon", "points_m": [(0, 0), (D, 0), (D / 2, B / 2), (D, B), (0, B),
                                       (D / 2, B / 2)]}, "Section.points_m",
     "self-intersecting"),
    # a flat outline (zero area) doubles back on itself
    ({"shape": "polygon", "points_m": [(0, 0), (D / 2, B / 2), (D, B)]}, "Section.points_m",
     "self-intersecting"),
    ({"shape": "polygon", "points_m": [(0, 0), (D, 0), (D, 2 * B), (0, 2 * B)]},
     "Section.points_m", "contradict"),
    ({"shape": "polygon", "points_m": [(0, 0), (1, "x"), (0, 1)]}, "Section.points_m",
     "pairs"),
    ({"shape": "polygon", "points_m": [(0, 0), (1, math.nan), (0, 1)]}, "Section.points_m",
     "finite"),
    ({"shape": "oval"}, "Section.shape", "one of: rectangle"),
])
def test_invalid_sections_name_the_field(kw, field, needle):
    with pytest.raises(InputError) as exc:
        section_outline(Section(**kw), D, B)
    assert exc.value.field == field
    assert needle in str(exc.value)

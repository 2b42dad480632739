"""Ring cross-sections: outline polygon and exact area properties (docs/sections.md).

A :class:`Section` names the shape of the ring's cross-section (``[ring.section]`` of a
case file); its outer dimensions are the ring's ``radial_thickness_m`` d and
``axial_width_m`` b (the running-face width), so the outline needs both:
:func:`section_outline` returns it as a counter-clockwise polygon in the section frame
``(r, z)``: ``r`` from the inner side (0) outward to the running face (d), ``z`` from the
lower, crankcase-side flank (0) toward the chamber (b) (docs/design.md s.2.2). "top" is
the chamber side (+z).

Area, centroid and second moments follow exactly from the outline by Green's theorem
(:func:`polygon_properties`, docs/sections.md eqs. (1)-(6)); the torsion constant and the
shear centre need the 2-D FE model of :mod:`fem.section_fe`.
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from analytic.errors import InputError
from analytic.params import param, validate

SHAPES = ("rectangle", "keystone", "inner-bevel", "inner-step", "polygon")
CORNERS = ("top", "bottom")
#: Shape-specific fields -> the shape that uses them (a value elsewhere is contradictory).
_OWNER = {"taper_deg": ("keystone",), "bevel_m": ("inner-bevel",),
          "step_radial_m": ("inner-step",), "step_axial_m": ("inner-step",),
          "corner": ("inner-bevel", "inner-step"), "points_m": ("polygon",)}
#: Relative tolerance of the polygon's extents against the ring's d and b.
EXTENT_RTOL = 1e-6

__all__ = ["CORNERS", "SHAPES", "Section", "SectionProperties", "check_simple_polygon",
           "polygon_properties", "section_outline", "section_properties"]


@dataclass(frozen=True)
class Section:
    """Shape of the ring's cross-section (``[ring.section]``; SI units, angles in deg).

    Only the fields of the chosen ``shape`` may be set; the others keep their defaults
    (a value there would do nothing, so it is refused).
    """

    shape: str = param("rectangle", choices=SHAPES,
                       doc="cross-section shape; outer dimensions are ring.radial_thickness_m"
                           " and ring.axial_width_m",
                       source="docs/sections.md s.1 (rectangle: paper Table 4)")
    taper_deg: float = param(0.0, unit="deg", ge=0.0, lt=90.0,
                             doc="keystone: inclination of each flank, the section "
                                 "narrowing from the running face toward the inner side")
    bevel_m: float = param(0.0, unit="m", ge=0.0,
                           doc="inner-bevel: leg length of the 45 deg chamfer on the "
                               "inner corner")
    step_radial_m: float = param(0.0, unit="m", ge=0.0,
                                 doc="inner-step: radial depth of the step from the inner side")
    step_axial_m: float = param(0.0, unit="m", ge=0.0,
                                doc="inner-step: axial height of the step")
    corner: str | None = param(None, doc="inner-bevel, inner-step: which inner corner, "
                                         "top (chamber side) or bottom")
    points_m: tuple[tuple[float, float], ...] | None = param(
        None, unit="m", doc="polygon: outline vertices as (radial, axial) pairs")

    def __post_init__(self) -> None:
        validate(self)
        if self.points_m is not None:
            object.__setattr__(self, "points_m", _as_points(self.points_m))
        self._check_fields()

    def _check_fields(self) -> None:
        """Fields of other shapes keep their defaults; the shape's own are given."""
        if self.corner is not None and self.corner not in CORNERS:
            close = difflib.get_close_matches(str(self.corner), CORNERS, n=1)
            raise InputError("Section.corner", self.corner, "one of: top, bottom",
                             f"did you mean {close[0]!r}?" if close else "")
        for name, owners in _OWNER.items():
            value = getattr(self, name)
            unset = value is None or value == 0.0
            if self.shape not in owners and not unset:
                raise InputError(f"Section.{name}", value,
                                 f"unset for shape = {self.shape!r}",
                                 f"{name} applies to shape " + " or ".join(
                                     repr(o) for o in owners))
            if self.shape in owners and unset:
                raise InputError(f"Section.{name}", value,
                                 _REQUIRED.get(name, "> 0") + f" for shape = {self.shape!r}",
                                 "required key")

    @property
    def is_rectangle(self) -> bool:
        """True for the plain rectangle (today's ring)."""
        return self.shape == "rectangle"


_REQUIRED = {"corner": "one of: top, bottom", "points_m": "at least 3 (radial, axial) pairs"}


def _as_points(points: Any) -> tuple[tuple[float, float], ...]:
    """``points`` as a tuple of (r, z) float pairs, or an InputError on points_m."""
    try:
        arr = np.asarray(points, dtype=float)
    except (TypeError, ValueError):
        raise InputError("Section.points_m", points, "(radial, axial) pairs in m") from None
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise InputError("Section.points_m", points, "a list of (radial, axial) pairs in m")
    if not np.all(np.isfinite(arr)):
        raise InputError("Section.points_m", points, "finite coordinates (m)")
    return tuple((float(r), float(z)) for r, z in arr)


# --- outline ------------------------------------------------------------------------
def section_outline(section: Section, radial_thickness_m: float,
                    axial_width_m: float) -> np.ndarray:
    """Outline of ``section`` for the ring's d and b: counter-clockwise ``(n, 2)`` (r, z), m.

    Raises
    ------
    InputError
        On the field that makes the outline invalid: a taper that closes the inner side,
        a bevel or step not smaller than the section, a polygon that is open,
        self-intersecting, of zero area or whose extents are not d x b.
    """
    d, b = float(radial_thickness_m), float(axial_width_m)
    shape = section.shape
    if shape == "rectangle":
        pts = [(0.0, 0.0), (d, 0.0), (d, b), (0.0, b)]
    elif shape == "keystone":
        z0 = d * math.tan(math.radians(section.taper_deg))
        if 2.0 * z0 >= b:
            limit = math.degrees(math.atan(b / (2.0 * d)))
            raise InputError("Section.taper_deg", section.taper_deg,
                             f"< {limit:.6g} deg (atan(b / (2 d)) for d = {d:g} m, "
                             f"b = {b:g} m)", "this taper closes the inner side")
        pts = [(0.0, z0), (d, 0.0), (d, b), (0.0, b - z0)]
    elif shape == "inner-bevel":
        c = section.bevel_m
        _smaller("Section.bevel_m", c, min(d, b), "the bevel's legs")
        pts = ([(0.0, 0.0), (d, 0.0), (d, b), (c, b), (0.0, b - c)]
               if section.corner == "top" else
               [(0.0, c), (c, 0.0), (d, 0.0), (d, b), (0.0, b)])
    elif shape == "inner-step":
        sr, sa = section.step_radial_m, section.step_axial_m
        _smaller("Section.step_radial_m", sr, d, "the step's radial depth")
        _smaller("Section.step_axial_m", sa, b, "the step's axial height")
        pts = ([(0.0, 0.0), (d, 0.0), (d, b), (sr, b), (sr, b - sa), (0.0, b - sa)]
               if section.corner == "top" else
               [(0.0, sa), (sr, sa), (sr, 0.0), (d, 0.0), (d, b), (0.0, b)])
    else:
        return _polygon_outline(section.points_m or (), d, b)
    return np.array(pts, dtype=float)


def _smaller(field: str, value: float, limit: float, what: str) -> None:
    if value >= limit:
        raise InputError(field, value, f"< {limit:g} m ({what} inside the section "
                         "of ring.radial_thickness_m x ring.axial_width_m)",
                         "larger than the section")


def _polygon_outline(points: Any, d: float, b: float) -> np.ndarray:
    """A user polygon, checked (closed, simple, non-zero area, extents d x b), CCW."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    if len(pts) > 1 and np.array_equal(pts[0], pts[-1]):
        pts = pts[:-1]      # an explicitly repeated first vertex closes the outline
    check_simple_polygon(pts, "Section.points_m")
    area = _signed_area(pts)
    scale = max(d, b)
    if not abs(area) > 1e-12 * scale * scale:
        raise InputError("Section.points_m", f"outline of area {area:.3g} m^2",
                         "an outline of positive area")
    if area < 0.0:
        pts = pts[::-1].copy()      # clockwise as given: same section, CCW order
    for k, (name, size) in enumerate((("ring.radial_thickness_m", d),
                                      ("ring.axial_width_m", b))):
        extent = float(pts[:, k].max() - pts[:, k].min())
        if abs(extent - size) > EXTENT_RTOL * size:
            axis = ("radial", "axial")[k]
            raise InputError("Section.points_m", f"{axis} extent {extent:.6g} m",
                             f"the {axis} extent {name} = {size:g} m",
                             "the outline and the ring's outer dimensions contradict "
                             "each other")
    return pts


def _signed_area(pts: np.ndarray) -> float:
    x, y = pts[:, 0], pts[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def check_simple_polygon(pts: np.ndarray, field: str) -> None:
    """InputError on ``field`` unless ``pts`` (n, 2) is a closed simple polygon.

    Closed: at least 3 vertices and no zero-length edge (the last vertex joins the
    first). Simple: no two edges meet except adjacent edges at their shared vertex (so
    no crossing, touching or doubling back).
    """
    n = len(pts)
    if n < 3:
        raise InputError(field, f"{n} vertices", "a closed outline of at least 3 vertices")
    edges = np.roll(pts, -1, axis=0) - pts
    lengths = np.hypot(edges[:, 0], edges[:, 1])
    scale = float(np.ptp(pts, axis=0).max()) or 1.0
    if np.any(lengths <= 1e-12 * scale):
        k = int(np.argmin(lengths))
        raise InputError(field, f"vertex {k + 1} repeated",
                         "a closed outline without repeated vertices",
                         "the outline is open there (zero-length edge)")
    hit = _edges_meeting(pts, 1e-12 * scale * scale)
    if hit is not None:
        raise InputError(field, f"edges {hit[0] + 1} and {hit[1] + 1} meet",
                         "a simple outline (edges meet only at shared vertices)",
                         "self-intersecting outline")


def _edges_meeting(pts: np.ndarray, tol: float) -> tuple[int, int] | None:
    """First pair of edges (i < j) sharing a point other than an adjacent pair's common
    vertex, or None. All pairs at once: (n, n) arrays, edge i in rows, edge j in columns;
    ``tol`` is the tolerance of the orientation determinants (m^2)."""
    n = len(pts)
    p1, p2 = pts, np.roll(pts, -1, axis=0)

    def side(b: np.ndarray) -> np.ndarray:
        """Orientation of the points ``b`` of edge i relative to edge j."""
        return (p2[None, :, 0] - p1[None, :, 0]) * (b[:, None, 1] - p1[None, :, 1]) \
            - (p2[None, :, 1] - p1[None, :, 1]) * (b[:, None, 0] - p1[None, :, 0])

    def on(b: np.ndarray, d: np.ndarray) -> np.ndarray:
        """Is the point ``b`` of edge i on the segment of edge j?"""
        lo, hi = np.minimum(p1, p2), np.maximum(p1, p2)
        return (np.abs(d) <= tol) & (lo[None, :, 0] <= b[:, None, 0]) \
            & (b[:, None, 0] <= hi[None, :, 0]) & (lo[None, :, 1] <= b[:, None, 1]) \
            & (b[:, None, 1] <= hi[None, :, 1])

    d1, d2 = side(p1), side(p2)
    d3, d4 = d1.T, d2.T                       # edge j's ends relative to edge i
    proper = (((d1 > tol) & (d2 < -tol)) | ((d1 < -tol) & (d2 > tol))) \
        & (((d3 > tol) & (d4 < -tol)) | ((d3 < -tol) & (d4 > tol)))
    touch = on(p1, d1) | on(p2, d2)
    k = np.arange(n)
    bad = proper | touch | touch.T
    bad[k, k] = False
    bad[k, (k + 1) % n] = False               # adjacent: they share a vertex ...
    bad[(k + 1) % n, k] = False
    e, nxt = p2 - p1, np.roll(p2 - p1, -1, axis=0)
    fold = (np.abs(e[:, 0] * nxt[:, 1] - e[:, 1] * nxt[:, 0]) <= tol) \
        & (np.einsum("ij,ij->i", e, nxt) < 0.0)
    bad[k, (k + 1) % n] |= fold               # ... and meet beyond it only folding back
    bad = np.triu(bad | bad.T, 1)
    if not bad.any():
        return None
    first = int(np.argmax(bad.ravel()))
    return first // n, first % n


# --- exact properties ---------------------------------------------------------------
@dataclass(frozen=True)
class SectionProperties:
    """Exact area properties of a polygonal section (SI), in the section frame (r, z).

    ``i_rr_m4 = int (r - r_c)^2 dA`` (bending with radial, in-plane deflection; the
    ring's ``i_in_plane_m4``), ``i_zz_m4 = int (z - z_c)^2 dA`` (axial, out-of-plane
    deflection; ``i_out_of_plane_m4``), ``i_rz_m4 = int (r - r_c)(z - z_c) dA``.
    ``principal_angle_deg`` is the angle from +r toward +z of the principal axis 1 along
    which the section is widest (``i_1_m4 = int n^2 dA`` across it is the larger principal
    value, eq. (6)).
    """

    area_m2: float
    centroid_r_m: float
    centroid_z_m: float
    i_rr_m4: float
    i_zz_m4: float
    i_rz_m4: float
    i_1_m4: float
    i_2_m4: float
    principal_angle_deg: float

    @property
    def polar_moment_m4(self) -> float:
        """Polar second moment about the centroid, ``i_rr + i_zz`` (m^4)."""
        return self.i_rr_m4 + self.i_zz_m4

    def to_dict(self) -> dict[str, float]:
        """Flat dict of the properties (SI units in the keys)."""
        return {"area_m2": self.area_m2, "centroid_r_m": self.centroid_r_m,
                "centroid_z_m": self.centroid_z_m, "i_rr_m4": self.i_rr_m4,
                "i_zz_m4": self.i_zz_m4, "i_rz_m4": self.i_rz_m4, "i_1_m4": self.i_1_m4,
                "i_2_m4": self.i_2_m4, "principal_angle_deg": self.principal_angle_deg,
                "polar_moment_m4": self.polar_moment_m4}


def polygon_properties(outline: np.ndarray) -> SectionProperties:
    """Exact area, centroid and centroidal second moments of a simple polygon.

    Green's theorem turns each area integral into a sum over the edges (docs/sections.md
    eqs. (1)-(4)); the vertices are first shifted to their mean so that the parallel-axis
    step (eq. (5)) subtracts numbers of similar size.

    Parameters
    ----------
    outline : (n, 2) array
        Vertices (r, z) in m, counter-clockwise (a clockwise outline gives a negative area).
    """
    pts = np.asarray(outline, dtype=float)
    ref = pts.mean(axis=0)
    x, y = (pts - ref).T
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    c = x * yn - xn * y                                     # 2 x (signed triangle area)
    area = 0.5 * float(c.sum())                             # (1)
    sx = float(np.sum((x + xn) * c)) / 6.0                  # int x dA, (2)
    sy = float(np.sum((y + yn) * c)) / 6.0
    ixx = float(np.sum((x * x + x * xn + xn * xn) * c)) / 12.0     # int x^2 dA, (3)
    iyy = float(np.sum((y * y + y * yn + yn * yn) * c)) / 12.0
    ixy = float(np.sum((2 * x * y + x * yn + xn * y + 2 * xn * yn) * c)) / 24.0  # (4)
    xc, yc = sx / area, sy / area
    i_rr = ixx - area * xc * xc                             # (5), about the centroid
    i_zz = iyy - area * yc * yc
    i_rz = ixy - area * xc * yc
    i_1, i_2, angle = principal_moments(i_rr, i_zz, i_rz)
    return SectionProperties(area, xc + float(ref[0]), yc + float(ref[1]), i_rr, i_zz, i_rz,
                             i_1, i_2, angle)


def principal_moments(i_rr: float, i_zz: float, i_rz: float) -> tuple[float, float, float]:
    """Principal values ``(i_1 >= i_2)`` and the angle of axis 1 from +r (deg), eq. (6).

    The tensor ``[[i_rr, i_rz], [i_rz, i_zz]]`` (second moments of the coordinates) has
    eigenvalues ``m +- sqrt(h^2 + i_rz^2)`` with ``m = (i_rr + i_zz)/2``,
    ``h = (i_rr - i_zz)/2``; axis 1 is at ``theta = atan2(2 i_rz, i_rr - i_zz) / 2``,
    in (-90, 90] deg. A doubly symmetric section has ``theta = 0`` when ``i_rr > i_zz``.
    """
    m, h = 0.5 * (i_rr + i_zz), 0.5 * (i_rr - i_zz)
    root = math.hypot(h, i_rz)
    angle = 0.5 * math.degrees(math.atan2(2.0 * i_rz, i_rr - i_zz))
    return m + root, m - root, angle


def section_properties(section: Section, radial_thickness_m: float,
                       axial_width_m: float) -> SectionProperties:
    """Exact properties of ``section`` for the ring's d and b (:func:`polygon_properties`).

    The rectangle takes the closed forms ``A = b d``, ``i_rr = b d^3/12``,
    ``i_zz = d b^3/12`` written exactly as :class:`~analytic.ring.Ring` writes them, so
    today's ring is reproduced bit for bit (Green's theorem agrees to rounding, tested).
    """
    outline = section_outline(section, radial_thickness_m, axial_width_m)
    if not section.is_rectangle:
        return polygon_properties(outline)
    d, b = radial_thickness_m, axial_width_m
    i_rr, i_zz = b * d**3 / 12.0, d * b**3 / 12.0
    return SectionProperties(d * b, 0.5 * d, 0.5 * b, i_rr, i_zz, 0.0, i_rr, i_zz, 0.0) \
        if i_rr >= i_zz else SectionProperties(d * b, 0.5 * d, 0.5 * b, i_rr, i_zz, 0.0,
                                               i_zz, i_rr, 90.0)

"""2-D scikit-fem model of a ring cross-section: torsion constant and shear centre.

Saint-Venant torsion of a prismatic bar with the section ``Omega`` (docs/sections.md s.3):

* **warping function** ``psi`` about the centroid (Neumann problem, eq. (7))::

      lap psi = 0 in Omega,   d psi/dn = z n_r - r n_z on dOmega   (r, z centroidal)

  whose weak form needs no boundary integral, ``int grad psi . grad v dA =
  int (z dv/dr - r dv/dz) dA`` (the field ``(z, -r)`` is divergence-free), and
  ``J = I_p - int |grad psi|^2 dA`` (eq. (8)): an **upper bound** on the exact ``J``;
* **Prandtl stress function** ``phi`` (Dirichlet problem, eq. (9)), ``-lap phi = 2``,
  ``phi = 0`` on the (simply connected) boundary, ``J = 2 int phi dA``: a **lower bound**.

The two bracket the exact value, so their gap is a guaranteed error bound of the mesh.
The **shear centre** is Trefftz's: the point P about which the warping function is
orthogonal to ``r`` and ``z`` (eq. (10)), a 2 x 2 system in the sectorial products
``int psi r dA``, ``int psi z dA``.

Mesh: the outline's edges are split to about the section's smaller extent, the polygon is
ear-clipped (best-shaped ear first) and made Delaunay by edge flips, then refined
uniformly (each triangle into four similar ones) to the requested size, and locally
around re-entrant corners (where the warping function is singular); quadratic
triangles (P2). The polygon is meshed exactly, so the area properties are exact; a curved
outline (an ellipse in the tests) enters as its inscribed polygon, a geometric error
O(h^2) stated where it is used.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from analytic._infra.checks import check_count
from analytic.errors import InputError
from analytic.section import SectionProperties, check_simple_polygon, polygon_properties

__all__ = ["SectionFEResult", "mesh_polygon", "reflex_vertices", "solve_section",
           "triangulate_polygon"]

#: Default element size as a fraction of the section's smaller extent (docs/sections.md
#: s.4: the bracket of J is below 1e-5 relative at this size for the V12 rectangle).
DEFAULT_H_FRACTION = 1.0 / 8.0
#: Local refinements around re-entrant corners, where the warping function is singular
#: (rho^(2/3) at 270 deg): 6 levels take the inner step's bracket from 4.9e-4 to 3.2e-6
#: for 35 % more elements (docs/sections.md s.4).
GRADE_LEVELS = 6


# --- mesh ---------------------------------------------------------------------------
def _split_edges(outline: np.ndarray, h0: float) -> np.ndarray:
    """Boundary vertices with every edge split into segments no longer than ``h0``."""
    out = []
    nxt = np.roll(outline, -1, axis=0)
    for a, b in zip(outline, nxt, strict=True):
        n = max(1, math.ceil(float(np.hypot(*(b - a))) / h0 - 1e-9))
        out.extend(a + (b - a) * (k / n) for k in range(n))
    return np.array(out)


def _quality(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> Any:
    """Shape quality 4 sqrt(3) area / sum of squared sides (1 equilateral, 0 flat,
    negative clockwise) of triangles abc; rows of (m, 2) arrays or single points."""
    a, b, c = np.atleast_2d(a), np.atleast_2d(b), np.atleast_2d(c)
    area = 0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1])
                  - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))
    s = (np.sum((b - a) ** 2, axis=1) + np.sum((c - b) ** 2, axis=1)
         + np.sum((a - c) ** 2, axis=1))
    q = 4.0 * math.sqrt(3.0) * area / s
    return q if q.size > 1 else float(q[0])


def _ear_clip(pts: np.ndarray) -> list[tuple[int, int, int]]:
    """Triangles of a CCW simple polygon by ear clipping, best-shaped ear first.

    An ear is a convex vertex whose triangle holds no other remaining vertex, not even
    on its sides (a vertex on the new diagonal would leave a degenerate polygon).
    """
    idx = list(range(len(pts)))
    scale = float(np.ptp(pts, axis=0).max())
    tol = 1e-12 * scale * scale
    tris = []
    while len(idx) > 3:
        cur = pts[idx]
        prev, nxt = np.roll(cur, 1, axis=0), np.roll(cur, -1, axis=0)
        quality = np.atleast_1d(_quality(prev, cur, nxt))
        best = None
        for k in np.argsort(-quality):
            if quality[k] <= 1e-9:
                break                    # only reflex or flat vertices are left
            others = np.delete(cur, [(k - 1) % len(idx), k, (k + 1) % len(idx)], axis=0)
            if not _any_inside(others, prev[k], cur[k], nxt[k], tol):
                best = int(k)
                break
        if best is None:
            raise InputError("outline", f"{len(pts)} vertices",
                             "a simple polygon (ear clipping found no ear)")
        n = len(idx)
        tris.append((idx[(best - 1) % n], idx[best], idx[(best + 1) % n]))
        del idx[best]
    tris.append((idx[0], idx[1], idx[2]))
    return tris


def _any_inside(p: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray,
                tol: float) -> bool:
    """Is any point of ``p`` (m, 2) inside or on the CCW triangle abc?"""
    def cr(o: np.ndarray, u: np.ndarray) -> np.ndarray:
        return (u[0] - o[0]) * (p[:, 1] - o[1]) - (u[1] - o[1]) * (p[:, 0] - o[0])

    return bool(np.any((cr(a, b) >= -tol) & (cr(b, c) >= -tol) & (cr(c, a) >= -tol)))


def _flip_to_delaunay(pts: np.ndarray, tris: list[tuple[int, int, int]]) -> np.ndarray:
    """Lawson edge flips of interior edges until every one is locally Delaunay (sweeps
    that flip every non-Delaunay edge whose two triangles were not touched yet)."""
    t = [list(x) for x in tris]
    for _ in range(len(t) + 10):
        edges: dict[tuple[int, int], list[int]] = {}
        for e, tri in enumerate(t):
            for k in range(3):
                edges.setdefault(tuple(sorted((tri[k], tri[(k + 1) % 3]))), []).append(e)
        touched: set[int] = set()
        for (i, j), owners in edges.items():
            if len(owners) != 2 or touched.intersection(owners):
                continue
            e1, e2 = owners
            a = next(v for v in t[e1] if v not in (i, j))
            b = next(v for v in t[e2] if v not in (i, j))
            if _in_circle(pts, t[e1], b) and _crosses(pts, a, b, i, j):
                t[e1], t[e2] = _ccw(pts, [a, b, i]), _ccw(pts, [b, a, j])
                touched.update(owners)
        if not touched:
            break
    return np.array(t)


def _crosses(pts: np.ndarray, a: int, b: int, i: int, j: int) -> bool:
    """Does the diagonal a-b separate i from j (the quad a-i-b-j convex, flip valid)?"""
    def cr(p: int) -> float:
        u, v = pts[b] - pts[a], pts[p] - pts[a]
        return float(u[0] * v[1] - u[1] * v[0])

    return cr(i) * cr(j) < 0.0


def _ccw(pts: np.ndarray, tri: list[int]) -> list[int]:
    return tri if _quality(*pts[tri]) > 0 else tri[::-1]


def _in_circle(pts: np.ndarray, tri: list[int], p: int) -> bool:
    """Is point ``p`` strictly inside the circumcircle of the CCW triangle ``tri``?"""
    a, b, c = (pts[v] - pts[p] for v in tri)
    det = np.linalg.det(np.array([[a[0], a[1], a @ a], [b[0], b[1], b @ b],
                                  [c[0], c[1], c @ c]]))
    scale = float(np.max(np.abs([a, b, c]))) ** 4
    return bool(det > 1e-10 * scale)


def triangulate_polygon(outline: np.ndarray, h0_m: float | None = None
                        ) -> tuple[np.ndarray, np.ndarray]:
    """Coarse conforming triangulation of a simple CCW polygon (vertices on its outline).

    Returns ``(points (n, 2), triangles (m, 3))``, triangles counter-clockwise; edges are
    split to at most ``h0_m`` (default: the shortest edge, but at least 1/32 and at
    most 1 times the smaller extent of the outline).
    """
    pts = np.asarray(outline, dtype=float)
    check_simple_polygon(pts, "outline")
    if h0_m is None:
        # about the thinnest feature: the shortest edge, within [extent / 32, extent]
        extent = float(np.ptp(pts, axis=0).min())
        shortest = float(np.min(np.hypot(*(np.roll(pts, -1, axis=0) - pts).T)))
        h0_m = min(extent, max(shortest, extent / 32.0))
    pts = _split_edges(pts, h0_m)
    return pts, _flip_to_delaunay(pts, _ear_clip(pts))


def reflex_vertices(outline: np.ndarray) -> np.ndarray:
    """Vertices of a CCW polygon whose interior angle exceeds 180 deg (re-entrant)."""
    pts = np.asarray(outline, dtype=float)
    u, v = pts - np.roll(pts, 1, axis=0), np.roll(pts, -1, axis=0) - pts
    return pts[u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0] < 0.0]


def _inside(q: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Even-odd ray test: which points ``q`` (m, 2) are inside the polygon (n, 2)?"""
    a, b = poly, np.roll(poly, -1, axis=0)
    x, y = q[:, :1], q[:, 1:]
    crosses = (a[:, 1] > y) != (b[:, 1] > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xs = a[:, 0] + (y - a[:, 1]) * (b[:, 0] - a[:, 0]) / (b[:, 1] - a[:, 1])
    return np.count_nonzero(crosses & (x < xs), axis=1) % 2 == 1


def _areas(p: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Signed areas of the triangles ``t`` (m, 3) of the points ``p``."""
    a, b, c = p[t[:, 0]], p[t[:, 1]], p[t[:, 2]]
    return 0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1])
                  - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))


def _edge_distance(q: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Distance of each point ``q`` (m, 2) to the polygon's outline."""
    a, e = poly, np.roll(poly, -1, axis=0) - poly
    rel = q[:, None, :] - a[None, :, :]
    s = np.clip(np.einsum("mnk,nk->mn", rel, e) / np.einsum("nk,nk->n", e, e), 0.0, 1.0)
    return np.min(np.linalg.norm(rel - s[..., None] * e[None], axis=2), axis=1)


def lattice_triangulation(outline: np.ndarray, spacing_m: float
                          ) -> tuple[np.ndarray, np.ndarray] | None:
    """Delaunay triangulation of the outline's vertices (edges split to ``spacing_m``)
    and a triangular lattice inside, kept at least half a spacing off the outline.

    Returns ``(points, triangles)`` (CCW) when it conforms to the polygon (every outline
    segment an edge, the area exact), else None: the fallback is the ear-clipped mesh.
    """
    from scipy.spatial import Delaunay

    pts = np.asarray(outline, dtype=float)
    bnd = _split_edges(pts, spacing_m)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    dy = spacing_m * math.sqrt(3.0) / 2.0
    rows = []
    for k in range(1, math.ceil((hi[1] - lo[1]) / dy)):
        x = np.arange(lo[0] + (k % 2) * spacing_m / 2, hi[0], spacing_m)
        rows.append(np.c_[x, np.full_like(x, lo[1] + k * dy)])
    grid = np.vstack(rows) if rows else np.empty((0, 2))
    if len(grid):
        grid = grid[_inside(grid, pts)]
        grid = grid[_edge_distance(grid, pts) > 0.5 * spacing_m]
    allp = np.vstack([bnd, grid])
    tri = Delaunay(allp).simplices
    area = _areas(allp, tri)
    tri[area < 0] = tri[area < 0][:, ::-1]
    scale = float(np.ptp(pts, axis=0).max())
    keep = (np.abs(area) > 1e-12 * scale**2) & _inside(allp[tri].mean(axis=1), pts)
    tri, area = tri[keep], float(np.abs(area[keep]).sum())
    edges = {tuple(sorted(e)) for t in tri for e in ((t[0], t[1]), (t[1], t[2]),
                                                       (t[2], t[0]))}
    n = len(bnd)
    conforms = all(tuple(sorted((i, (i + 1) % n))) in edges for i in range(n))
    if not conforms or abs(area / abs(polygon_properties(pts).area_m2) - 1.0) > 1e-10:
        return None
    return allp, tri


#: Coarse ear-clipped meshes whose worst triangle is below this shape quality are
#: replaced by the lattice mesh (:func:`lattice_triangulation`).
QUALITY_MIN = 0.3
#: Outlines with more vertices go to the lattice mesh first (ear clipping is O(n^2)).
EAR_CLIP_MAX_VERTICES = 48


def mesh_polygon(outline: np.ndarray, h_m: float, grade_levels: int = 0) -> Any:
    """``skfem.MeshTri`` of the polygon, refined uniformly until edges are <= ``h_m``,
    then ``grade_levels`` times locally around each re-entrant corner (the elements
    within ``h 2^-k`` of it at level k: the element size falls as the distance).

    The coarse mesh is the ear-clipped, Delaunay-flipped polygon; when that has slivers
    (quality < ``QUALITY_MIN``: many short outline edges, a small bevel) or the outline
    has more than ``EAR_CLIP_MAX_VERTICES`` vertices, a lattice mesh of spacing ``0.6 h``
    instead (the ear-clipped one if the lattice does not conform).
    """
    from skfem import MeshTri

    if not (isinstance(h_m, (int, float)) and math.isfinite(h_m) and h_m > 0):
        raise InputError("h_m", h_m, "a positive element size (m)")
    outline = np.asarray(outline, dtype=float)
    check_simple_polygon(outline, "outline")
    coarse = None
    if len(outline) > EAR_CLIP_MAX_VERTICES:
        coarse = lattice_triangulation(outline, 0.6 * h_m)
    if coarse is None:
        p, t = triangulate_polygon(outline)
        if np.min(_quality(p[t[:, 0]], p[t[:, 1]], p[t[:, 2]])) < QUALITY_MIN:
            coarse = lattice_triangulation(outline, 0.6 * h_m)
        coarse = coarse or (p, t)
    mesh = MeshTri(coarse[0].T.copy(), coarse[1].T.copy())
    while _max_edge(mesh) > h_m:
        mesh = mesh.refined()
    corners = reflex_vertices(outline)
    for level in range(grade_levels if len(corners) else 0):
        centres = mesh.p[:, mesh.t].mean(axis=1)
        dist = np.min(np.hypot(centres[0][:, None] - corners[:, 0],
                               centres[1][:, None] - corners[:, 1]), axis=1)
        mesh = mesh.refined(np.nonzero(dist < h_m * 0.5**level)[0])
    return mesh


def _max_edge(mesh: Any) -> float:
    f = mesh.facets
    return float(np.max(np.linalg.norm(mesh.p[:, f[0]] - mesh.p[:, f[1]], axis=0)))


# --- solves -------------------------------------------------------------------------
@dataclass(frozen=True)
class SectionFEResult:
    """Torsion constant and shear centre of a section by 2-D FE (SI, section frame r, z).

    ``torsion_constant_m4`` is the warping-function value (an upper bound),
    ``torsion_lower_bound_m4`` the Prandtl value (a lower bound); ``torsion_bracket_rel``
    their relative gap, a guaranteed bound of the discretisation error of either.
    """

    torsion_constant_m4: float
    torsion_lower_bound_m4: float
    shear_centre_r_m: float
    shear_centre_z_m: float
    properties: SectionProperties
    settings: dict[str, Any] = field(default_factory=dict)
    provenance: dict[str, Any] = field(default_factory=dict)

    @property
    def torsion_bracket_rel(self) -> float:
        """``(J_warping - J_Prandtl) / J_warping`` (-)."""
        return (self.torsion_constant_m4 - self.torsion_lower_bound_m4) \
            / self.torsion_constant_m4

    def to_dict(self) -> dict[str, Any]:
        """Flat dict (SI units in the keys), with settings and provenance."""
        return {"torsion_constant_m4": self.torsion_constant_m4,
                "torsion_lower_bound_m4": self.torsion_lower_bound_m4,
                "torsion_bracket_rel": self.torsion_bracket_rel,
                "shear_centre_r_m": self.shear_centre_r_m,
                "shear_centre_z_m": self.shear_centre_z_m,
                "settings": dict(self.settings), "provenance": dict(self.provenance)}


def _forms(basis: Any, rc: float, zc: float) -> tuple[Any, ...]:
    """Stiffness, warping load, and the vectors int v, int r v, int z v (centroidal)."""
    from skfem import BilinearForm, LinearForm
    from skfem.helpers import dot, grad

    @BilinearForm
    def lap(u: Any, v: Any, w: Any) -> Any:
        return dot(grad(u), grad(v))

    @LinearForm
    def warp(v: Any, w: Any) -> Any:                  # (z dv/dr - r dv/dz), eq. (7)
        return (w.x[1] - zc) * v.grad[0] - (w.x[0] - rc) * v.grad[1]

    @LinearForm
    def unit(v: Any, w: Any) -> Any:
        return v

    @LinearForm
    def r_v(v: Any, w: Any) -> Any:
        return (w.x[0] - rc) * v

    @LinearForm
    def z_v(v: Any, w: Any) -> Any:
        return (w.x[1] - zc) * v

    return (lap.assemble(basis), warp.assemble(basis), unit.assemble(basis),
            r_v.assemble(basis), z_v.assemble(basis))


def _warping(k: Any, f: np.ndarray, one: np.ndarray) -> np.ndarray:
    """Warping function with zero mean: the Neumann problem with dof 0 pinned (the load
    is compatible, ``sum f = int (z 0 - r 0) dA = 0``), then the mean removed."""
    from skfem import condense, solve

    psi = solve(*condense(k, f, D=np.array([0])))
    return psi - (one @ psi) / one.sum()


def _shear_centre(props: SectionProperties, i_wr: float, i_wz: float
                  ) -> tuple[float, float]:
    """Offsets (r_p, z_p) of Trefftz's shear centre from the centroid, eq. (10):
    ``int psi_P r dA = int psi_P z dA = 0`` with ``psi_P = psi - z_p r + r_p z``."""
    a = np.array([[props.i_rz_m4, -props.i_rr_m4], [props.i_zz_m4, -props.i_rz_m4]])
    r_p, z_p = np.linalg.solve(a, [-i_wr, -i_wz])
    return float(r_p), float(z_p)


def solve_section(outline: np.ndarray, *, h_m: float | None = None,
                  grade_levels: int = GRADE_LEVELS) -> SectionFEResult:
    """Torsion constant (warping and Prandtl bounds) and shear centre of a polygon.

    Parameters
    ----------
    outline : (n, 2) array
        Counter-clockwise simple polygon (r, z) in m (:func:`analytic.section.section_outline`).
    h_m : float, optional
        Largest element edge (m); default ``DEFAULT_H_FRACTION`` x the smaller extent.
    grade_levels : int
        Local refinements around re-entrant corners (:func:`mesh_polygon`); 0: uniform.
    """
    from skfem import Basis, ElementTriP2, condense, solve

    t0 = time.perf_counter()
    pts = np.asarray(outline, dtype=float)
    props = polygon_properties(pts)
    if h_m is None:
        h_m = DEFAULT_H_FRACTION * float(np.ptp(pts, axis=0).min())
    grade_levels = check_count("grade_levels", grade_levels, 0, 12)
    mesh = mesh_polygon(pts, h_m, grade_levels)
    basis = Basis(mesh, ElementTriP2())
    k, f, one, rv, zv = _forms(basis, props.centroid_r_m, props.centroid_z_m)
    psi = _warping(k, f, one)
    j_warp = props.polar_moment_m4 - float(psi @ (k @ psi))          # eq. (8)
    phi = solve(*condense(k, 2.0 * one, D=basis.get_dofs()))          # eq. (9)
    j_prandtl = 2.0 * float(one @ phi)
    r_p, z_p = _shear_centre(props, float(rv @ psi), float(zv @ psi))
    area_fe = float(one.sum())
    return SectionFEResult(
        torsion_constant_m4=j_warp, torsion_lower_bound_m4=j_prandtl,
        shear_centre_r_m=props.centroid_r_m + r_p, shear_centre_z_m=props.centroid_z_m + z_p,
        properties=props,
        settings={"h_m": float(h_m), "grade_levels": grade_levels,
                  "element": "P2 (quadratic triangle)"},
        provenance={"method": "fe-section (scikit-fem)", "n_elements": int(mesh.t.shape[1]),
                    "n_dofs": int(basis.N), "h_max_m": _max_edge(mesh),
                    "re_entrant_corners": len(reflex_vertices(pts)),
                    "area_fe_rel_error": area_fe / props.area_m2 - 1.0,
                    "elapsed_s": time.perf_counter() - t0})

"""Triangle meshes of a polygonal cross-section for :mod:`fem.section_fe`.

The coarse mesh is the polygon ear-clipped (best-shaped ear first, its edges split to
about the thinnest feature) and made Delaunay by Lawson flips; when that has slivers or
the outline has many vertices (a measured profile), the Delaunay triangulation of the
outline's points and an interior triangular lattice instead (used only when it
conforms). :func:`mesh_polygon` refines it uniformly (each triangle into four similar
ones) to the requested size, and locally around re-entrant corners. The polygon is
meshed exactly: the mesh's area is the outline's (docs/sections.md s.3).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from analytic.errors import InputError
from analytic.section import check_simple_polygon, polygon_properties

__all__ = ["lattice_triangulation", "max_edge", "mesh_polygon", "reflex_vertices",
           "triangulate_polygon"]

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
    while max_edge(mesh) > h_m:
        mesh = mesh.refined()
    corners = reflex_vertices(outline)
    for level in range(grade_levels if len(corners) else 0):
        centres = mesh.p[:, mesh.t].mean(axis=1)
        dist = np.min(np.hypot(centres[0][:, None] - corners[:, 0],
                               centres[1][:, None] - corners[:, 1]), axis=1)
        mesh = mesh.refined(np.nonzero(dist < h_m * 0.5**level)[0])
    return mesh


def max_edge(mesh: Any) -> float:
    """Longest edge of a ``skfem`` mesh (m)."""
    f = mesh.facets
    return float(np.max(np.linalg.norm(mesh.p[:, f[0]] - mesh.p[:, f[1]], axis=0)))

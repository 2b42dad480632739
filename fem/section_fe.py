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

Mesh: :mod:`fem.section_mesh` (exact polygon, refined uniformly to the requested size
and locally around re-entrant corners, where the warping function is singular);
quadratic triangles (P2). The polygon is meshed exactly, so the area properties are exact; a curved
outline (an ellipse in the tests) enters as its inscribed polygon, a geometric error
O(h^2) stated where it is used.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from analytic._infra.checks import check_count
from analytic.errors import InputError
from analytic.section import SectionProperties, check_simple_polygon, polygon_properties
from fem.section_mesh import max_edge, mesh_polygon, reflex_vertices

__all__ = ["SectionFEResult", "solve_section"]

#: Default element size as a fraction of the section's smaller extent (docs/sections.md
#: s.4: the bracket of J is below 1e-5 relative at this size for the V12 rectangle).
DEFAULT_H_FRACTION = 1.0 / 8.0
#: Local refinements around re-entrant corners, where the warping function is singular
#: (rho^(2/3) at 270 deg): 6 levels take the inner step's bracket from 4.9e-4 to 3.2e-6
#: for 35 % more elements (docs/sections.md s.4).
GRADE_LEVELS = 6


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


def _as_outline(outline: Any) -> np.ndarray:
    """``outline`` as a checked, counter-clockwise (n, 2) float array."""
    try:
        pts = np.asarray(outline, dtype=float)
    except (TypeError, ValueError):
        raise InputError("outline", outline, "an (n, 2) array of (r, z) vertices in m") \
            from None
    if pts.ndim != 2 or pts.shape[1] != 2 or not np.all(np.isfinite(pts)):
        raise InputError("outline", f"array of shape {pts.shape}",
                         "an (n, 2) array of finite (r, z) vertices in m")
    check_simple_polygon(pts, "outline")
    return pts if polygon_properties(pts).area_m2 > 0 else pts[::-1].copy()


def _solve_on(mesh: Any, props: SectionProperties) -> dict[str, float]:
    """Warping and Prandtl solves on one mesh: J bounds, shear-centre offsets, FE area."""
    from skfem import Basis, ElementTriP2, condense, solve

    basis = Basis(mesh, ElementTriP2())
    k, f, one, rv, zv = _forms(basis, props.centroid_r_m, props.centroid_z_m)
    psi = _warping(k, f, one)
    phi = solve(*condense(k, 2.0 * one, D=basis.get_dofs()))          # eq. (9)
    r_p, z_p = _shear_centre(props, float(rv @ psi), float(zv @ psi))
    return {"j_warp": props.polar_moment_m4 - float(psi @ (k @ psi)),  # eq. (8)
            "j_prandtl": 2.0 * float(one @ phi), "r_p": r_p, "z_p": z_p,
            "area": float(one.sum()), "n_dofs": int(basis.N)}


def solve_section(outline: np.ndarray, *, h_m: float | None = None,
                  grade_levels: int = GRADE_LEVELS,
                  coarse_check: bool = True) -> SectionFEResult:
    """Torsion constant (warping and Prandtl bounds) and shear centre of a polygon.

    Parameters
    ----------
    outline : (n, 2) array
        Simple polygon (r, z) in m, e.g. :func:`analytic.section.section_outline`
        (a clockwise one is reversed).
    h_m : float, optional
        Largest element edge (m); default ``DEFAULT_H_FRACTION`` x the smaller extent.
    grade_levels : int
        Local refinements around re-entrant corners (:func:`mesh_polygon`); 0: uniform.
    coarse_check : bool
        Also solve on a mesh of ``2 h`` (a quarter of the cost): the shear centre's
        change between the two, ``provenance["shear_centre_change_m"]``, estimates its
        discretisation error (the torsion constant has its bracket).
    """
    t0 = time.perf_counter()
    pts = _as_outline(outline)
    props = polygon_properties(pts)
    if h_m is None:
        h_m = DEFAULT_H_FRACTION * float(np.ptp(pts, axis=0).min())
    grade_levels = check_count("grade_levels", grade_levels, 0, 12)
    mesh = mesh_polygon(pts, h_m, grade_levels)
    fine = _solve_on(mesh, props)
    prov: dict[str, Any] = {
        "method": "fe-section (scikit-fem)", "n_elements": int(mesh.t.shape[1]),
        "n_dofs": fine["n_dofs"], "h_max_m": max_edge(mesh),
        "re_entrant_corners": len(reflex_vertices(pts)),
        "area_fe_rel_error": fine["area"] / props.area_m2 - 1.0}
    if coarse_check:
        coarse = _solve_on(mesh_polygon(pts, 2.0 * h_m, grade_levels), props)
        prov["shear_centre_change_m"] = float(np.hypot(fine["r_p"] - coarse["r_p"],
                                                       fine["z_p"] - coarse["z_p"]))
        prov["torsion_change_rel"] = fine["j_warp"] / coarse["j_warp"] - 1.0
    prov["elapsed_s"] = time.perf_counter() - t0
    return SectionFEResult(
        torsion_constant_m4=fine["j_warp"], torsion_lower_bound_m4=fine["j_prandtl"],
        shear_centre_r_m=props.centroid_r_m + fine["r_p"],
        shear_centre_z_m=props.centroid_z_m + fine["z_p"], properties=props,
        settings={"h_m": float(h_m), "grade_levels": grade_levels,
                  "coarse_check": bool(coarse_check), "element": "P2 (quadratic triangle)"},
        provenance=prov)

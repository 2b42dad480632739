"""Finite-element models of the split ring: 1-D curved beam and 3-D solid (scikit-fem).

The flat public namespace: the solvers, one basis function for every method
(:func:`compute_basis`), the export of mode shapes and the solid's convergence study.
The export functions import meshio, so they are loaded on first use.

Modules: :mod:`fem.beam` (curved-beam FE), :mod:`fem.solid` (3-D model and drivers) with
:mod:`fem.solid_mesh`, :mod:`fem.solid_element`, :mod:`fem.solid_sections`;
:mod:`fem.eigen` (free-free eigensolver shared by both), :mod:`fem.basis`,
:mod:`fem.convergence`, :mod:`fem.export`; :mod:`fem.section_fe` (2-D FE of the
cross-section: torsion constant, shear centre) with its mesher :mod:`fem.section_mesh`.
"""

from __future__ import annotations

from analytic._infra.lazy import lazy_names
from fem.basis import METHODS, compute_basis
from fem.beam import BeamPlaneModes, fe_beam_plane_modes, solve_fe_beam
from fem.convergence import richardson, solid_convergence_study
from fem.solid import SolidModel, extract_centroid_line, solve_fe_solid, solve_solid_model

__all__ = [
    "METHODS",
    "BeamPlaneModes",
    "SectionFEResult",
    "SolidModel",
    "compute_basis",
    "export_modes",
    "extract_centroid_line",
    "fe_beam_plane_modes",
    "mode_field_names",
    "richardson",
    "solid_convergence_study",
    "solve_fe_beam",
    "solve_fe_solid",
    "solve_section",
    "solve_solid_model",
    "to_meshio",
]

#: Names loaded on first access (module that defines them).
_LAZY = {"export_modes": "fem.export", "mode_field_names": "fem.export",
         "to_meshio": "fem.export", "SectionFEResult": "fem.section_fe",
         "solve_section": "fem.section_fe"}

__getattr__, __dir__ = lazy_names(__name__, _LAZY, globals())

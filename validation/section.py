"""``ringdyn section``: properties of the ring's cross-section (docs/sections.md).

Area, centroid and second moments are exact (:mod:`analytic.section`); the Saint-Venant
torsion constant and the shear centre come from the 2-D FE model of the section
(:mod:`fem.section_fe`), with the warping/Prandtl bracket as its error bound. ``--out``
writes ``section.json`` and ``section.png`` (outline, centroid, principal axes, shear
centre), staged and renamed into place together.

The modal and tribology models know only the rectangular section
(:func:`require_rectangular_section`): a case with another section is refused by them
with a clear error instead of being run silently as the rectangle.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from analytic.errors import InputError
from analytic.ring import rectangle_torsion_constant
from analytic.section import section_outline, section_properties

__all__ = ["draw_section", "format_section", "require_rectangular_section",
           "section_command"]

Progress = Callable[[str], None] | None


def require_rectangular_section(case: Any, command: str) -> None:
    """InputError unless the case's section is the rectangle: ``command`` (a modal,
    tribology or report command) models only the rectangular section."""
    shape = case.section.shape
    if shape != "rectangle":
        raise InputError("ring.section.shape", shape,
                         f"rectangle for `ringdyn {command}` (its beam, solid and film "
                         "models know only the rectangular section)",
                         "`ringdyn section` computes this section's properties; "
                         "docs/sections.md s.6")


def section_command(case: Any, *, out_dir: Path | None = None,
                    progress: Progress = None) -> dict[str, Any]:
    """Run ``ringdyn section`` and return its JSON document (docs/sections.md s.5).

    ``out_dir`` is checked before anything is computed; ``section.json`` and
    ``section.png`` appear there together.
    """
    from fem.section_fe import solve_section
    from validation.outputs import check_files_dir

    check_files_dir(out_dir)
    t0 = time.perf_counter()
    ring, section = case.ring, case.section
    d, b = ring.radial_thickness_m, ring.axial_width_m
    if progress:
        progress(f"section properties of the {section.shape} section (2-D FE)...")
    outline = section_outline(section, d, b)
    props = section_properties(section, d, b)
    fe = solve_section(outline)
    doc: dict[str, Any] = {
        "case": case.name, "case_hash": case.hash,
        "section": {k: v for k, v in dataclasses.asdict(section).items() if v is not None},
        "radial_thickness_m": d, "axial_width_m": b,
        "frame": "r from the inner side toward the running face, z from the lower "
                 "(crankcase-side) flank toward the chamber",
        **props.to_dict(),
        "torsion_constant_m4": fe.torsion_constant_m4,
        "torsion_lower_bound_m4": fe.torsion_lower_bound_m4,
        "torsion_bracket_rel": fe.torsion_bracket_rel,
        "shear_centre_r_m": fe.shear_centre_r_m, "shear_centre_z_m": fe.shear_centre_z_m,
        "outline_m": outline.tolist(),
        "fe": {**fe.settings, **{k: v for k, v in fe.provenance.items()
                                 if k != "elapsed_s"}},
    }
    if section.is_rectangle:
        series = rectangle_torsion_constant(d, b)
        doc["torsion_series_m4"] = series          # what the modal models use (Ring)
        doc["torsion_fe_vs_series_rel"] = fe.torsion_constant_m4 / series - 1.0
    doc["elapsed_s"] = time.perf_counter() - t0
    if out_dir is not None:
        _write_section(doc, outline, Path(out_dir))
    return doc


def _write_section(doc: dict[str, Any], outline: np.ndarray, out: Path) -> None:
    from analytic._infra.files import staged_files
    from validation.jsonio import write_json

    with staged_files(out) as stage:
        png = stage.path("section.png")
        draw_section(doc, outline, png)
        doc["files"] = [str(out / "section.json"), str(out / "section.png")]
        write_json(stage.path("section.json"), doc)


def draw_section(doc: dict[str, Any], outline: np.ndarray, path: Path) -> Path:
    """PNG of the outline (mm) with centroid, principal axes and shear centre."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    from validation.plots import save_figure

    mm = 1e3
    pts = np.vstack([outline, outline[:1]]) * mm
    fig, ax = plt.subplots(figsize=(7.0, 3.4))
    ax.fill(pts[:, 0], pts[:, 1], color="0.85", edgecolor="0.2", lw=1.2, label="section")
    c = np.array([doc["centroid_r_m"], doc["centroid_z_m"]]) * mm
    s = np.array([doc["shear_centre_r_m"], doc["shear_centre_z_m"]]) * mm
    half = 0.6 * float(np.ptp(pts, axis=0).max())
    th = math.radians(doc["principal_angle_deg"])
    for k, (angle, style) in enumerate(((th, "-"), (th + math.pi / 2, "--"))):
        e = np.array([math.cos(angle), math.sin(angle)])
        seg = np.array([c - half * e, c + half * e]) if k == 0 else \
            np.array([c - 0.5 * half * e, c + 0.5 * half * e])
        ax.plot(seg[:, 0], seg[:, 1], style, color="tab:blue", lw=1,
                label=f"principal axis {k + 1}")
    ax.plot(*c, "o", color="tab:blue", ms=6, label="centroid")
    ax.plot(*s, "x", color="tab:red", ms=9, mew=2, label="shear centre")
    ax.set_aspect("equal")
    ax.set_xlabel("r (mm), inner side -> running face")
    ax.set_ylabel("z (mm), toward chamber")
    ax.set_title(f"{doc['section']['shape']}: A = {doc['area_m2'] * 1e6:.4g} mm^2, "
                 f"J = {doc['torsion_constant_m4'] * 1e12:.4g} mm^4, "
                 f"principal angle {doc['principal_angle_deg']:.3g} deg", fontsize=9)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    return save_figure(fig, path)


def format_section(doc: dict[str, Any]) -> str:
    """Plain-text table of a ``section`` document (SI units)."""
    rows = [("area_m2", "m^2"), ("centroid_r_m", "m"), ("centroid_z_m", "m"),
            ("i_rr_m4", "m^4"), ("i_zz_m4", "m^4"), ("i_rz_m4", "m^4"), ("i_1_m4", "m^4"),
            ("i_2_m4", "m^4"), ("principal_angle_deg", "deg"),
            ("torsion_constant_m4", "m^4"), ("torsion_bracket_rel", "-"),
            ("shear_centre_r_m", "m"), ("shear_centre_z_m", "m")]
    given = {k: v for k, v in doc["section"].items() if v and k != "points_m"}
    shape = ", ".join(f"{k}={v}" for k, v in given.items())
    lines = [f"section of case {doc['case']} ({shape}; {doc['elapsed_s']:.2f} s)",
             f"frame: {doc['frame']}"]
    lines += [f"  {k:22s} {doc[k]: .6e} {u}" for k, u in rows]
    fe = doc["fe"]
    lines.append(f"  2-D FE: {fe['n_elements']} P2 triangles, {fe['n_dofs']} dofs; J is "
                 f"between the Prandtl {doc['torsion_lower_bound_m4']:.6e} and warping "
                 "value (bracket above); the shear centre moved "
                 f"{fe['shear_centre_change_m']:.1e} m from a mesh of twice the size")
    if "files" in doc:
        lines.append("wrote " + ", ".join(doc["files"]))
    return "\n".join(lines)

"""``ringdyn modes``: natural frequencies of the split ring by any method."""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from analytic.errors import InputError
from fem.basis import check_basis_request, compute_basis

__all__ = ["beam_convergence", "check_basis_request", "check_modes_request", "compute_basis",
           "format_modes", "modes_command"]

Progress = Callable[[str], None] | None


def check_modes_request(case: Any, *, method: str, plane: str = "both", n_modes: int = 10,
                        twist_inertia: bool = False, rotary_inertia: bool = False,
                        convergence: bool = False) -> None:
    """Every input of ``ringdyn modes`` and their combinations, before any computation:
    an option that would do nothing for the method or plane is refused, not ignored."""
    check_basis_request(case.ring, method, plane=plane, n_modes=n_modes,
                        twist_inertia=twist_inertia, rotary_inertia=rotary_inertia)
    if twist_inertia and plane == "in-plane":
        raise InputError("twist_inertia", True, "False with `plane` in-plane (the twist "
                         "inertia acts on the out-of-plane modes)")
    if rotary_inertia and plane == "out-of-plane":
        raise InputError("rotary_inertia", True, "False with `plane` out-of-plane (the "
                         "rotary inertia acts on the in-plane modes)")
    if convergence and method == "analytic":
        raise InputError("method", method, "fe-beam or fe-solid with `convergence` (the "
                         "closed form has no mesh)")


def modes_command(case: Any, *, method: str, plane: str = "both", n_modes: int = 10,
                  twist_inertia: bool = False, rotary_inertia: bool = False,
                  convergence: bool = False,
                  out_dir: Path | None = None, progress: Progress = None) -> dict[str, Any]:
    """Run ``ringdyn modes`` and return its JSON document (docs/design.md s.3).

    Every input (and ``out_dir``) is checked before anything is computed or printed; the
    files (``modes_METHOD.npz``, ``.json``, and ``.vtu`` for fe-solid) appear together.
    """
    from validation.outputs import check_files_dir
    from validation.section import require_rectangular_section

    require_rectangular_section(case, "modes")
    check_modes_request(case, method=method, plane=plane, n_modes=n_modes,
                        twist_inertia=twist_inertia, rotary_inertia=rotary_inertia,
                        convergence=convergence)
    check_files_dir(out_dir)
    t0 = time.perf_counter()
    if progress:
        progress(f"computing {method} modes ({plane}, {n_modes} per plane)...")
    basis = compute_basis(case.ring, method, plane=plane, n_modes=n_modes,
                          twist_inertia=twist_inertia, rotary_inertia=rotary_inertia)
    elapsed = time.perf_counter() - t0
    doc: dict[str, Any] = {
        "method": method,
        "case": case.name,
        "case_hash": case.hash,
        "plane": plane,
        "twist_inertia": twist_inertia,
        "rotary_inertia": rotary_inertia,
        "modes": basis.summary(),
        "elapsed_s": elapsed,
    }
    prov = basis.provenance
    for key in ("n_elements", "n_dofs", "mesh", "element"):
        if key in prov:
            doc[key] = prov[key]
    if convergence:
        doc["convergence"] = _convergence(case.ring, method, plane, n_modes, twist_inertia,
                                          progress)
    if out_dir is not None:
        _write_modes(case, basis, doc, Path(out_dir))
    return doc


def _write_modes(case: Any, basis: Any, doc: dict[str, Any], out: Path) -> None:
    """The run's files, staged and renamed into ``out`` together."""
    from analytic._infra.files import staged_files
    from validation.jsonio import write_json

    method = doc["method"]
    with staged_files(out) as stage:
        basis.save(stage.path(f"modes_{method}.npz"))
        write_json(stage.path(f"modes_{method}.json"), doc)
        if method == "fe-solid":
            from fem.export import export_modes

            export_modes(case.ring, basis, stage.path("modes_fe-solid.vtu"))


def _convergence(ring: Any, method: str, plane: str, n_modes: int, twist_inertia: bool,
                 progress: Progress) -> dict[str, Any]:
    if method == "fe-solid":
        from fem.convergence import solid_convergence_study

        return solid_convergence_study(ring, n_modes=n_modes, progress=progress).to_dict()
    if method == "fe-beam":
        return beam_convergence(ring, plane=plane, n_modes=n_modes,
                                twist_inertia=twist_inertia)
    raise InputError("method", method, "fe-beam or fe-solid with `convergence`")


def beam_convergence(ring: Any, *, plane: str = "both", n_modes: int = 10,
                     factors: tuple[float, ...] = (0.5, 0.75, 1.0),
                     twist_inertia: bool = False) -> dict[str, Any]:
    """fe-beam mesh study: frequencies on ``factors`` x the default mesh, Richardson
    estimate and observed order per mode (theory: 4 out-of-plane, 6 in-plane), with the
    section's twist inertia if ``twist_inertia`` (as the basis it studies)."""
    import warnings

    from fem.beam import default_n_elements, solve_fe_beam
    from fem.convergence import richardson

    base = default_n_elements(n_modes)
    levels = [max(4, round(f * base)) for f in factors]
    out: dict[str, Any] = {"method": "fe-beam", "n_elements": levels, "planes": {}}
    planes = ("out-of-plane", "in-plane") if plane == "both" else (plane,)
    for p in planes:
        freqs = []
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the coarse levels are coarse on purpose
            for n in levels:
                b = solve_fe_beam(ring, plane=p, n_modes=n_modes, n_elements=n,
                                  twist_inertia=twist_inertia)
                freqs.append([m["frequency_hz"] for m in b.summary()])
        est = richardson([1.0 / n for n in levels], np.array(freqs))
        out["planes"][p] = {
            "frequencies_hz": freqs, "extrapolated_hz": est.extrapolated.tolist(),
            "observed_order": [None if not np.isfinite(o) else float(o) for o in est.order],
            "relative_error": est.relative_error(len(levels) - 1).tolist()}
    return out


def format_modes(doc: dict[str, Any]) -> str:
    """Plain-text table of a ``modes`` document."""
    lines = [f"{doc['method']} modes of case {doc['case']} ({doc['elapsed_s']:.3f} s)",
             f"{'plane':>13s} {'mode':>4s} {'frequency (Hz)':>15s}"]
    lines += [f"{m['plane']:>13s} {m['index']:>4d} {m['frequency_hz']:15.3f}"
              for m in doc["modes"]]
    return "\n".join(lines)

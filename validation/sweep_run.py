"""One case of a sweep, run in a worker: its result folder and the shared basis cache.

A finished case is the folder ``cases/<id>/`` holding ``case.json`` (status, row values,
the simulate document, the SHA-256 of every file) and the cycle's ``.npz`` and ``.csv``
as ``ringdyn simulate --out`` writes them. The folder is built beside and renamed into
place (:func:`analytic._infra.files.replaced_dir`), so a killed worker leaves no half
result. :func:`read_case` trusts a folder only if its format tag, case key and file
hashes match; anything else is recomputed.

Modal bases live in ``bases/<key>.npz`` (``key`` hashes the ring and the basis
settings), written atomically: concurrent workers that compute the same basis write the
same bytes and the last rename wins. A cache entry whose tag, key or ring does not match
is recomputed, never used. Files are read without pickle.
"""

from __future__ import annotations

import dataclasses
import hashlib
import io
import json
import time
import traceback
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

from analytic.errors import InputError

CASE_FORMAT = "ringdyn.SweepCase/1"
BASIS_FORMAT = "ringdyn.SweepBasis/1"
CASE_FILE = "case.json"


# --------------------------------------------------------------------- basis cache
def basis_key(ring: Any, method: str, plane: str, n_modes: int) -> str:
    """SHA-256 (16 hex digits) of the ring and the basis settings."""
    from analytic._version import __version__

    blob = json.dumps({"ring": dataclasses.asdict(ring), "method": method, "plane": plane,
                       "n_modes": n_modes, "version": __version__}, sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


def _plane(model: str) -> str:
    return "in-plane" if model == "in-plane" else "both"


def _read_basis(path: Path, key: str, ring: Any) -> Any:
    """The cached basis at ``path`` if it is whole and of this ring, else None."""
    from analytic._infra.jsonio import read_npz
    from analytic.modal_basis import ModalBasis

    try:
        meta, arrays = read_npz(path, BASIS_FORMAT, what="sweep basis cache")
        if meta.get("key") != key:
            return None
        basis = ModalBasis.load(io.BytesIO(arrays["basis"].tobytes()))
        basis.check_ring(ring)
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile, InputError):
        return None       # missing, truncated, corrupt or foreign: recompute
    return basis


def cached_basis(cache_dir: Path, ring: Any, method: str, model: str, n_modes: int) -> Any:
    """The modal basis of ``ring`` for ``model``: from the cache, else computed and cached."""
    from analytic._infra.files import atomic_write_bytes
    from analytic._infra.jsonio import npz_bytes
    from fem.basis import compute_basis

    plane = _plane(model)
    key = basis_key(ring, method, plane, n_modes)
    path = Path(cache_dir) / f"{key}.npz"
    basis = _read_basis(path, key, ring)
    if basis is None:
        basis = compute_basis(ring, method, plane=plane, n_modes=n_modes)
        blob = np.frombuffer(basis.to_npz_bytes(), dtype=np.uint8)
        atomic_write_bytes(path, npz_bytes({"format": BASIS_FORMAT, "key": key,
                                            "method": method, "plane": plane,
                                            "n_modes": n_modes}, {"basis": blob}))
    return basis


def warm_basis(cache_dir: Path, ring: Any, method: str, model: str,
               n_modes: int) -> str | None:
    """Pool task: make sure the cache holds this basis; returns its key (None if it
    failed: each case needing it then tries again and records the failure)."""
    try:
        cached_basis(cache_dir, ring, method, model, n_modes)
    except Exception:   # recorded by the cases that need this basis
        return None
    return basis_key(ring, method, _plane(model), n_modes)


# --------------------------------------------------------------------- case results
def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def read_case(folder: Path, key: str) -> dict[str, Any] | None:
    """The record of a finished case in ``folder`` if it is whole and of this case
    (format, key, every file's hash), else None."""
    try:
        doc = json.loads((folder / CASE_FILE).read_text(encoding="utf-8"))
        if doc.get("format") != CASE_FORMAT or doc.get("key") != key:
            return None
        for name, digest in doc.get("sha256", {}).items():
            if _sha256(folder / name) != digest:
                return None
    except (OSError, ValueError, AttributeError):
        return None
    return doc


def _outputs(result: Any) -> dict[str, Any]:
    """The table's outputs of a finished cycle (NaN where the model has none)."""
    s = result.summary()
    a = result.arrays
    lift = float(np.max(a["ring_axial_position_m"])) if "ring_axial_position_m" in a \
        else float("nan")
    return {"power_loss_mean_w": s["power_loss_mean_w"],
            "power_loss_peak_w": s["power_loss_peak_w"],
            "h_min_min_m": s["h_min_min_m"], "ring_lift_max_m": lift,
            "twist_abs_max_rad": s.get("twist_abs_max_rad", float("nan"))}


def _where(err: BaseException) -> dict[str, Any]:
    """Where a failure happened: the solver's own ``where`` and the innermost frame."""
    out = dict(getattr(err, "where", {}) or {})
    tb = traceback.extract_tb(err.__traceback__)
    if tb:
        out["frame"] = f"{Path(tb[-1].filename).name}:{tb[-1].lineno} {tb[-1].name}"
    return out


def _simulate(case: Any, cache_dir: Path) -> tuple[dict[str, Any], Any]:
    """The cycle of one sweep case, as ``ringdyn simulate`` runs it: (document, result)."""
    from validation.simulate import needs_twist_inertia, run_model

    c = case
    # a twist-inertia basis is computed per case by run_model (the cache holds the bases
    # without twist inertia)
    basis = None if c.basis is None or needs_twist_inertia(c.case, c.model) else cached_basis(
        cache_dir, c.case.ring, c.basis, c.model, c.n_modes)
    t0 = time.perf_counter()
    result = run_model(c.case, c.point, model=c.model, basis=c.basis or "analytic",
                       step_deg=c.step_deg, n_modes=c.n_modes, modal_basis=basis)
    elapsed = time.perf_counter() - t0
    doc = {"model": c.model, "basis": c.basis, "case": c.case.name,
           "case_hash": c.case.hash, "operating_point": c.point.name,
           "speed_rpm": c.point.speed_rpm, "oil_temperature_c": c.point.oil_temperature_c,
           "throttle": c.point.throttle, "step_deg": c.step_deg,
           "summary": result.summary(), "elapsed_s": elapsed}
    return doc, result


def run_sweep_case(case: Any, cases_dir: Path, cache_dir: Path) -> dict[str, Any]:
    """Pool task: run one case and write its folder ``cases_dir/<id>``; returns its
    record. A failure (any ``Exception``) is recorded with its type, message and where,
    not raised: the sweep goes on."""
    from analytic._infra.files import replaced_dir
    from validation.jsonio import dumps

    rec: dict[str, Any] = {"format": CASE_FORMAT, "id": case.id, "key": case.key,
                           "index": case.index, "values": case.values,
                           "point": case.point.name, "model": case.model,
                           "basis": case.basis}
    t0 = time.perf_counter()
    result = None
    try:
        doc, result = _simulate(case, cache_dir)
        rec.update(status="ok", outputs=_outputs(result), simulate=doc)
    except Exception as err:   # any failure of this case is its record; the sweep goes on
        rec.update(status="failed", error={"type": type(err).__name__,
                                           "message": " ".join(str(err).split()),
                                           "where": _where(err)})
    rec["run_time_s"] = time.perf_counter() - t0
    stem = f"cycle_{case.model}_{case.point.name}" + (f"_{case.basis}" if case.basis else "")
    with replaced_dir(Path(cases_dir) / case.id) as tmp:
        digests = {}
        if result is not None:
            for name in (f"{stem}.npz", f"{stem}.csv"):
                path = result.save(tmp / name) if name.endswith(".npz") \
                    else result.to_csv(tmp / name)
                digests[name] = _sha256(path)
            rec["files"] = sorted(digests)
        rec["sha256"] = digests
        (tmp / CASE_FILE).write_text(dumps(rec) + "\n", encoding="utf-8")
    return rec


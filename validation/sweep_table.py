"""The sweep's table: one row per case, as ``results.csv`` and as columns in ``results.npz``.

The columnar file is an ``.npz`` (numpy's own format, one array per column plus a JSON
``meta`` entry with the units; read with ``np.load(path)``, no pickle): it needs nothing
beyond numpy, which every ringdyn install has, unlike Parquet or HDF5. Numbers are
float64 (NaN where a model has no such output or a case failed), text columns unicode.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

TABLE_FORMAT = "ringdyn.SweepTable/1"
#: Output columns of a row (from the cycle), with units.
OUTPUTS: dict[str, str] = {
    "power_loss_mean_w": "W", "power_loss_peak_w": "W", "h_min_min_m": "m",
    "ring_lift_max_m": "m", "twist_abs_max_rad": "rad",
}
_POINT = {"point": "", "speed_rpm": "rpm", "oil_temperature_c": "degC", "throttle": ""}
_RUN = {"model": "", "basis": "", "status": ""}


def columns(axes: Sequence[str]) -> dict[str, str]:
    """Column name -> unit, in table order."""
    return {"id": "", **{a: "" for a in axes}, **_POINT, **_RUN, **OUTPUTS,
            "run_time_s": "s", "error": ""}


def rows(records: dict[int, dict[str, Any]], cases: Sequence[Any],
         axes: Sequence[str]) -> list[dict[str, Any]]:
    """One row per finished case (``records`` by case index; missing ones are left out)."""
    out = []
    for case in cases:
        rec = records.get(case.index)
        if rec is None:
            continue
        outputs = rec.get("outputs", {})
        err = rec.get("error")
        row = {"id": case.id, **{a: _field(case, a) for a in axes},
               "point": case.point.name, "speed_rpm": case.point.speed_rpm,
               "oil_temperature_c": case.point.oil_temperature_c,
               "throttle": case.point.throttle, "model": case.model,
               "basis": case.basis or "", "status": rec["status"],
               **{k: outputs.get(k, math.nan) for k in OUTPUTS},
               "run_time_s": rec.get("run_time_s", math.nan),
               "error": f"{err['type']}: {err['message']}" if err else ""}
        out.append({k: (math.nan if v is None else v) for k, v in row.items()})
    return out


def _field(case: Any, axis: str) -> Any:
    """The case's value of an axis field (also where its variant does not set it: then it
    is the base case's value, which is what that cycle ran with)."""
    if axis in case.values:
        return case.values[axis]
    sec, key = axis.split(".", 1)
    return getattr(getattr(case.case, sec), key)


def _cell(v: Any) -> str:
    if isinstance(v, float):
        return "" if not math.isfinite(v) else repr(v)
    return str(v)


def csv_text(table: Sequence[dict[str, Any]], cols: dict[str, str]) -> str:
    """CSV with a ``name [unit]`` header (unit left out where there is none)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow([f"{k} [{u}]" if u else k for k, u in cols.items()])
    for r in table:
        w.writerow([_cell(r.get(k, "")) for k in cols])
    return buf.getvalue()


def _column(values: list[Any]) -> np.ndarray:
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
        return np.asarray(values, dtype=float)
    return np.asarray([_cell(v) for v in values], dtype=str)


def write_table(out_dir: Path, table: Sequence[dict[str, Any]], cols: dict[str, str],
                meta: dict[str, Any]) -> dict[str, str]:
    """Write ``results.csv`` and ``results.npz`` atomically; returns their paths."""
    from analytic._infra.files import atomic_write_bytes
    from analytic._infra.jsonio import npz_bytes

    out_dir = Path(out_dir)
    csv_path = atomic_write_bytes(out_dir / "results.csv",
                                  csv_text(table, cols).encode("utf-8"))
    arrays = {k: _column([r.get(k, "") for r in table]) if table else np.zeros(0)
              for k in cols}
    npz_path = atomic_write_bytes(out_dir / "results.npz", npz_bytes(
        {**meta, "format": TABLE_FORMAT, "columns": list(cols), "units": cols}, arrays))
    return {"csv": str(csv_path), "npz": str(npz_path)}


def read_table(path: str | Path) -> dict[str, np.ndarray]:
    """The columns of a ``results.npz`` (checks the format tag; never unpickles)."""
    from analytic._infra.jsonio import read_npz

    _, arrays = read_npz(path, TABLE_FORMAT, what="ringdyn sweep table")
    return arrays

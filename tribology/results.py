"""Results of the engine cycles: per-crank-angle series, units, settings, persistence.

:class:`CycleResult` (rigid ring, :func:`tribology.cycle.run_cycle`) and
:class:`ElasticCycleResult` (:func:`tribology.elastic.run_elastic_cycle`) hold one value
per crank angle of every series in the unit tables below (SI), the settings of the run
and its provenance; each is saved as one self-describing ``.npz`` (arrays + JSON
metadata, :mod:`analytic._infra.jsonio`) and as CSV.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from analytic._infra.files import atomic_write_bytes
from analytic._infra.jsonio import npz_bytes, read_npz

FORMAT = "ringdyn.CycleResult/1"
ELASTIC_FORMAT = "ringdyn.ElasticCycleResult/1"

#: Per-crank-angle arrays of a :class:`CycleResult`, with units (CSV header order).
ARRAYS: dict[str, str] = {
    "crank_angle_deg": "deg",
    "h_min_m": "m",
    "h_m_m": "m",
    "squeeze_velocity_m_s": "m/s",
    "sliding_speed_m_s": "m/s",
    "cylinder_pressure_pa": "Pa",
    "radial_load_n": "N",
    "hydrodynamic_load_n": "N",
    "asperity_load_n": "N",
    "viscous_friction_n": "N",
    "boundary_friction_n": "N",
    "friction_force_n": "N",
    "power_loss_w": "W",
    "contact_area_fraction": "-",
    "cavitated_fraction": "-",
    "iterations": "-",
    "load_residual": "-",
    "reynolds_residual": "-",
}

#: Extra per-step scalars of an :class:`ElasticCycleResult` (CSV columns after ARRAYS).
ELASTIC_ARRAYS: dict[str, str] = {
    "w_min_m": "m",
    "w_max_m": "m",
    "station_h_min_spread_m": "m",
    "sliding_speed_spread_m_s": "m/s",
    "ring_axial_position_m": "m",
    "groove_gap_lower_min_m": "m",
    "groove_gap_upper_min_m": "m",
    "ring_relative_axial_velocity_m_s": "m/s",
    "ring_axial_velocity_m_s": "m/s",
    "groove_reaction_lower_n": "N",
    "groove_reaction_upper_n": "N",
    "gas_axial_force_n": "N",
    "inertia_axial_force_n": "N",
    "axial_force_n": "N",
    "twist_min_rad": "rad",
    "twist_max_rad": "rad",
    "torque_abs_max_nm_m": "N m/m",
    "flank_gap_min_m": "m",
    "corner_contact_fraction": "-",
    "substeps": "-",
    "modal_iterations": "-",
}

#: Per-step, per-station (or per-mode) fields (2-D arrays, saved in the .npz only).
FIELD_ARRAYS: dict[str, str] = {
    "w_m": "m",
    "u_m": "m",
    "beta_rad": "rad",
    "station_h_min_m": "m",
    "groove_gap_lower_m": "m",
    "radial_residual_n_m": "N/m",
    "axial_force_n_m": "N/m",
    "torque_nm_m": "N m/m",
    "torque_friction_nm_m": "N m/m",
    "torque_face_nm_m": "N m/m",
    "torque_lands_nm_m": "N m/m",
    "modal_coordinates": "sqrt(kg) m",
    "modal_velocities": "sqrt(kg) m/s",
}


@dataclass
class CycleResult:
    """Per-crank-angle results of one engine cycle, with settings and provenance.

    Attributes
    ----------
    arrays : dict of str -> ndarray
        The per-step series of :data:`ARRAYS` (SI units), one value per crank angle.
    settings : dict
        Every input (dataclasses as dicts), grid and options.
    provenance : dict
        Software versions, timing, periodicity record.
    complete : bool
        False for the partial result attached to a ConvergenceError.
    """

    arrays: dict[str, np.ndarray]
    settings: dict[str, Any] = field(default_factory=dict)
    provenance: dict[str, Any] = field(default_factory=dict)
    complete: bool = True

    #: Format tag of the ``.npz`` file; units of the saved arrays and of the CSV columns
    #: (subclasses with more series override these three, not the I/O methods).
    format_id: ClassVar[str] = FORMAT
    npz_units: ClassVar[dict[str, str]] = ARRAYS
    csv_units: ClassVar[dict[str, str]] = ARRAYS

    def __getattr__(self, name: str) -> np.ndarray:
        arrays = self.__dict__.get("arrays", {})
        if name in arrays:
            return arrays[name]
        raise AttributeError(name)

    @property
    def n_steps(self) -> int:
        return int(self.arrays["crank_angle_deg"].size)

    def summary(self) -> dict[str, Any]:
        """Cycle-averaged and peak values (SI units, JSON-serialisable)."""
        a = self.arrays
        n = self.n_steps
        if n == 0:
            return {"steps": 0, "complete": self.complete}
        th = a["crank_angle_deg"]
        pw = a["power_loss_w"]
        hmin = a["h_min_m"]
        i_pk, i_lo, i_hi = int(np.argmax(pw)), int(np.argmin(hmin)), int(np.argmax(hmin))
        speed = self.settings.get("operating_point", {}).get("speed_rpm")
        out: dict[str, Any] = {
            "steps": n,
            "complete": self.complete,
            "power_loss_mean_w": float(np.mean(pw)),
            "power_loss_peak_w": float(pw[i_pk]),
            "power_loss_peak_crank_angle_deg": float(th[i_pk]),
            "h_min_min_m": float(hmin[i_lo]),
            "h_min_min_crank_angle_deg": float(th[i_lo]),
            "h_min_max_m": float(hmin[i_hi]),
            "h_min_max_crank_angle_deg": float(th[i_hi]),
            "friction_force_max_n": float(np.max(a["friction_force_n"])),
            "friction_force_min_n": float(np.min(a["friction_force_n"])),
            "asperity_load_max_n": float(np.max(a["asperity_load_n"])),
            "asperity_contact_steps_fraction": float(np.mean(a["asperity_load_n"]
                                                             > 1e-6 * a["radial_load_n"])),
            "viscous_power_mean_w": float(np.mean(np.abs(a["viscous_friction_n"]
                                                         * a["sliding_speed_m_s"]))),
            "boundary_power_mean_w": float(np.mean(np.abs(a["boundary_friction_n"]
                                                          * a["sliding_speed_m_s"]))),
            "load_residual_max": float(np.max(a["load_residual"])),
            "reynolds_residual_max": float(np.max(a["reynolds_residual"])),
            "iterations_mean": float(np.mean(a["iterations"])),
        }
        if speed and self.complete:
            out["friction_energy_per_cycle_j"] = float(np.mean(pw) * 120.0 / speed)
        for k in ("periodicity_error", "cycles_run", "elapsed_s"):
            if k in self.provenance:
                out[k] = self.provenance[k]
        return out

    # --- persistence --------------------------------------------------------------
    def to_npz_bytes(self) -> bytes:
        """The ``.npz`` archive as bytes (arrays + one JSON ``meta`` entry)."""
        meta = {"format": self.format_id, "settings": self.settings,
                "provenance": self.provenance, "summary": self.summary(),
                "complete": self.complete,
                "units": {k: self.npz_units.get(k, "") for k in self.arrays}}
        return npz_bytes(meta, self.arrays)

    def save(self, path: str | os.PathLike) -> Path:
        """Write one self-describing ``.npz`` atomically; returns the path."""
        return atomic_write_bytes(path, self.to_npz_bytes())

    @classmethod
    def load(cls, path: str | os.PathLike) -> CycleResult:
        """Read a file written by :meth:`save` (never unpickles; checks the format tag)."""
        meta, arrays = read_npz(path, cls.format_id, what=f"ringdyn {cls.__name__}")
        return cls(arrays=arrays, settings=meta["settings"], provenance=meta["provenance"],
                   complete=bool(meta.get("complete", True)))

    def to_csv(self, path: str | os.PathLike) -> Path:
        """Per-crank-angle scalars as CSV (header ``name [unit]``), written atomically."""
        names = [k for k in self.csv_units if k in self.arrays]
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow([f"{k} [{self.csv_units[k]}]" for k in names])
        cols = [self.arrays[k] for k in names]
        for i in range(self.n_steps):
            w.writerow([repr(float(c[i])) if c.dtype.kind == "f" else int(c[i])
                        for c in cols])
        return atomic_write_bytes(path, buf.getvalue().encode())


class ElasticCycleResult(CycleResult):
    """Per-crank-angle results of an elastic cycle (same contract as :class:`CycleResult`).

    ``arrays`` holds the rigid cycle's series (:data:`ARRAYS`), the elastic scalars
    (:data:`ELASTIC_ARRAYS`) and the per-station / per-mode fields (:data:`FIELD_ARRAYS`,
    shape ``(n_steps, n_stations)`` or ``(n_steps, n_modes)``);
    ``settings["stations_phi_rad"]`` and ``settings["modes"]`` describe their columns.
    """

    format_id: ClassVar[str] = ELASTIC_FORMAT
    npz_units: ClassVar[dict[str, str]] = {**ARRAYS, **ELASTIC_ARRAYS, **FIELD_ARRAYS}
    csv_units: ClassVar[dict[str, str]] = {**ARRAYS, **ELASTIC_ARRAYS}

    def summary(self) -> dict[str, Any]:
        """Cycle-averaged and peak values (the rigid keys plus the elastic ones)."""
        out = super().summary()
        a = self.arrays
        if self.n_steps == 0:
            return out
        out["model"] = self.settings.get("model")
        out["w_range_max_m"] = float(np.max(a["w_max_m"] - a["w_min_m"]))
        out["w_abs_max_m"] = float(max(np.max(np.abs(a["w_min_m"])),
                                       np.max(np.abs(a["w_max_m"]))))
        out["station_h_min_spread_max_m"] = float(np.max(a["station_h_min_spread_m"]))
        out["sliding_speed_spread_max_m_s"] = float(np.max(a["sliding_speed_spread_m_s"]))
        if self.settings.get("model") == "full":
            out.update(self._groove_summary())
        out["substeps_total"] = int(np.sum(a["substeps"]))
        out["modal_iterations_mean"] = float(np.mean(a["modal_iterations"]))
        return out

    def _groove_summary(self) -> dict[str, Any]:
        """Summary of the ring in its groove (full model)."""
        a = self.arrays
        pos = a["ring_axial_position_m"]
        c = self.settings.get("groove", {}).get("axial_clearance_m", 1.0)
        twist = np.maximum(np.abs(a["twist_min_rad"]), np.abs(a["twist_max_rad"]))
        i_tw = int(np.argmax(twist))
        return {
            "groove_gap_lower_min_m": float(np.min(a["groove_gap_lower_min_m"])),
            "groove_gap_upper_min_m": float(np.min(a["groove_gap_upper_min_m"])),
            "ring_relative_axial_velocity_max_m_s": float(
                np.max(np.abs(a["ring_relative_axial_velocity_m_s"]))),
            "twist_abs_max_rad": float(twist[i_tw]),
            "twist_abs_max_crank_angle_deg": float(a["crank_angle_deg"][i_tw]),
            "torque_abs_max_nm_m": float(np.max(a["torque_abs_max_nm_m"])),
            "flank_gap_min_m": float(np.min(a["flank_gap_min_m"])),
            "corner_contact_steps_fraction": float(np.mean(a["corner_contact_fraction"]
                                                           > 0.0)),
            "fraction_on_lower_land": float(np.mean(pos < 0.25 * c)),
            "fraction_on_upper_land": float(np.mean(pos > 0.75 * c)),
        }


# ------------------------------------------------------------------------ settings
def as_setting(obj: Any) -> Any:
    """A dataclass as a dict (its settings entry); anything else as it is."""
    return dataclasses.asdict(obj) if dataclasses.is_dataclass(obj) else obj


def input_settings(model: str, ring: Any, engine: Any, gas: Any, lubricant: Any,
                   roughness: Any, liner: Any, operating_point: Any, profile: Any,
                   options: Any) -> dict[str, Any]:
    """The first settings entries of every cycle result: the model and its inputs."""
    return {"model": model, "ring": as_setting(ring), "engine": as_setting(engine),
            "gas": as_setting(gas), "lubricant": as_setting(lubricant),
            "roughness": as_setting(roughness), "liner": as_setting(liner),
            "operating_point": as_setting(operating_point), "profile": as_setting(profile),
            "options": as_setting(options)}

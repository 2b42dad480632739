"""Case files: TOML descriptions of a ring, its liner, lubricant, roughness and engine.

A case file has one table per parameter dataclass plus named operating points::

    name = "my-engine"
    [ring]          # analytic.ring.Ring
    radius_m = 44.52e-3
    [ring.section]  # analytic.section.Section (omitted: the rectangle)
    shape = "inner-bevel"
    ...
    [engine]        # tribology.params.Engine
    ...
    [operating_points.1500rpm-120C-full]
    speed_rpm = 1500
    ...

Every key is a field of the dataclass of its table, so the schema is the code: unknown
keys (typos are the common case) get a "did you mean" suggestion, wrong types and
out-of-range values an :class:`~analytic.errors.InputError` that names the field, the
value and the valid range. Values omitted from a table take the dataclass default (the
built-in V12 case of the paper). Units are SI with the unit in the name, as in the code.
"""

from __future__ import annotations

import dataclasses
import difflib
import hashlib
import json
import math
import tomllib
import types
import typing
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from analytic.errors import InputError
from analytic.params import describe_range
from analytic.ring import Ring
from analytic.section import Section, section_outline

BUILTIN_CASE = "v12"


def _sections() -> dict[str, type]:
    """Table name -> parameter dataclass (imported here so analytic stays standalone)."""
    from tribology import params as tp
    from tribology.cycle import CycleOptions
    from tribology.elastic import ElasticOptions
    from tribology.groove import Groove
    from tribology.profile import FaceProfile

    return {
        "ring": Ring,
        "engine": tp.Engine,
        "gas": tp.GasModel,
        "lubricant": tp.Lubricant,
        "roughness": tp.Roughness,
        "liner": tp.Liner,
        "profile": FaceProfile,
        "cycle": CycleOptions,
        "groove": Groove,
        "elastic": ElasticOptions,
    }


def _operating_point_class() -> type:
    from tribology.params import OperatingPoint

    return OperatingPoint


@dataclass(frozen=True)
class Case:
    """A resolved case: one instance of every parameter dataclass plus operating points."""

    name: str
    ring: Ring
    engine: Any
    gas: Any
    lubricant: Any
    roughness: Any
    liner: Any
    profile: Any
    cycle: Any
    groove: Any
    elastic: Any
    operating_points: dict[str, Any] = field(default_factory=dict)
    source: str = "<built-in>"
    #: The ring's cross-section, ``[ring.section]`` (analytic.section.Section).
    section: Section = field(default_factory=Section)

    def to_dict(self) -> dict[str, Any]:
        """Plain-dict form (the same shape as the case file; ``[ring.section]`` nested)."""
        out: dict[str, Any] = {"name": self.name}
        for sec in _sections():
            out[sec] = dataclasses.asdict(getattr(self, sec))
        out["ring"]["section"] = dataclasses.asdict(self.section)
        out["operating_points"] = {k: dataclasses.asdict(v)
                                   for k, v in self.operating_points.items()}
        return out

    @property
    def hash(self) -> str:
        """SHA-256 (first 16 hex digits) of the resolved values: provenance of results.

        The default rectangle section is left out, so cases written before sections
        existed keep their hash.
        """
        doc = self.to_dict()
        if self.section == Section():
            del doc["ring"]["section"]
        blob = json.dumps(doc, sort_keys=True, default=str).encode()
        return hashlib.sha256(blob).hexdigest()[:16]

    def provenance(self) -> dict[str, str]:
        """Case name, source file and hash, for result provenance."""
        return {"case": self.name, "case_source": self.source, "case_hash": self.hash}

    def operating_point(self, name: str) -> Any:
        """Named operating point, or an InputError with a suggestion."""
        if name not in self.operating_points:
            if not self.operating_points:
                raise InputError("operating_point", name, "a point defined in the case",
                                 "this case defines no [operating_points]")
            raise InputError("operating_point", name,
                             "one of: " + ", ".join(self.operating_points),
                             _suggest(name, self.operating_points))
        return self.operating_points[name]


def _suggest(key: str, options: typing.Iterable[str]) -> str:
    close = difflib.get_close_matches(key, list(options), n=1, cutoff=0.6)
    return f"did you mean {close[0]!r}?" if close else ""


def _field_types(cls: type) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def _type_ok(value: Any, hint: Any) -> tuple[bool, Any]:
    """Check/convert a TOML value against a dataclass type hint."""
    origin = typing.get_origin(hint)
    if origin in (typing.Union, types.UnionType):
        args = typing.get_args(hint)
        if value is None and type(None) in args:
            return True, None
        for a in args:
            if a is type(None):
                continue
            ok, v = _type_ok(value, a)
            if ok:
                return True, v
        return False, value
    if hint is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return False, value
        return True, float(value)
    if hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            if isinstance(value, float) and value.is_integer():
                return True, int(value)
            return False, value
        return True, value
    if hint is bool:
        return isinstance(value, bool), value
    if hint is str:
        return isinstance(value, str), value
    if origin in (tuple, list):
        if not isinstance(value, (list, tuple)):
            return False, value
        args = [a for a in typing.get_args(hint) if a is not Ellipsis]
        conv = []
        for item in value:
            ok, v = _type_ok(item, args[0]) if args else (True, item)
            if not ok:
                return False, value
            conv.append(v)
        return True, tuple(conv) if origin is tuple else conv
    return True, value


def _type_name(hint: Any) -> str:
    origin = typing.get_origin(hint)
    if origin in (typing.Union, types.UnionType):
        return " or ".join(_type_name(a) for a in typing.get_args(hint))
    if hint is type(None):
        return "none"
    if origin in (tuple, list):
        return "an array"
    return {float: "a number", int: "an integer", bool: "true/false",
            str: "a string"}.get(hint, getattr(hint, "__name__", str(hint)))


def build_section(section: str, cls: type, table: Any) -> Any:
    """Build one parameter dataclass from a TOML table, with clear errors."""
    if not isinstance(table, dict):
        raise InputError(section, table, "a table of key = value pairs")
    hints = _field_types(cls)
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
    kwargs = {}
    for key, value in table.items():
        if key not in fields:
            raise InputError(f"{section}.{key}", value,
                             f"a known key of [{section}] (" + ", ".join(fields) + ")",
                             _suggest(key, fields) or "unknown key")
        ok, conv = _type_ok(value, hints[key])
        if not ok:
            meta = dict(fields[key].metadata)
            rng = describe_range(meta) if meta else ""
            expected = _type_name(hints[key])
            if rng and rng != "a finite number":
                expected += f" {rng}"
            raise InputError(f"{section}.{key}", value, expected)
        if isinstance(conv, float) and not math.isfinite(conv):
            raise InputError(f"{section}.{key}", value, "a finite number")
        kwargs[key] = conv
    missing = [n for n, f in fields.items() if n not in kwargs
               and f.default is dataclasses.MISSING
               and f.default_factory is dataclasses.MISSING]
    if missing:
        meta = dict(fields[missing[0]].metadata)
        raise InputError(f"{section}.{missing[0]}", "<missing>",
                         f"a value ({meta.get('unit', '-')}, {describe_range(meta)})",
                         "required key")
    try:
        return cls(**kwargs)
    except InputError as err:
        name = err.field.split(".", 1)[-1]
        raise InputError(f"{section}.{name}", err.value, err.expected, err.hint) from None
    except (TypeError, ValueError) as err:
        raise InputError(section, "table", "valid values", str(err)) from None


def parse_case(data: dict[str, Any], source: str = "<dict>") -> Case:
    """Resolve a parsed case dict (as from TOML) into a :class:`Case`."""
    if not isinstance(data, dict):
        raise InputError("case", data, "a TOML document with tables")
    sections = _sections()
    known = ["name", *sections, "operating_points"]
    for key in data:
        if key not in known:
            raise InputError(key, data[key], "a known table (" + ", ".join(known) + ")",
                             _suggest(key, known) or "unknown key")
    name = data.get("name", Path(source).stem if source.startswith("/") else "case")
    if not isinstance(name, str) or not name:
        raise InputError("name", name, "a non-empty string")
    ring_table = data.get("ring", {})
    section_table = {}
    if isinstance(ring_table, dict) and "section" in ring_table:
        ring_table = dict(ring_table)
        section_table = ring_table.pop("section")
    tables = {**data, "ring": ring_table}
    built = {sec: build_section(sec, cls, tables.get(sec, {}))
             for sec, cls in sections.items()}
    section = build_ring_section(section_table, built["ring"])
    op_cls = _operating_point_class()
    if "operating_points" in data:
        ops_in = data["operating_points"]
        if not isinstance(ops_in, dict):
            raise InputError("operating_points", ops_in, "a table of named operating points")
        ops = {}
        for k, v in ops_in.items():
            # A named point is a complete statement of conditions: no silent defaults.
            for key in (f.name for f in dataclasses.fields(op_cls)):
                if isinstance(v, dict) and key not in v:
                    raise InputError(f"operating_points.{k}.{key}", "<missing>",
                                     "a value (every named operating point gives "
                                     "speed_rpm, oil_temperature_c and throttle)",
                                     "required key")
            ops[k] = build_section(f"operating_points.{k}", op_cls, v)
    else:  # like every other omitted table: the built-in case's (the paper's five points)
        from tribology.params import OPERATING_POINTS

        ops = dict(OPERATING_POINTS)
    gas = built["gas"]
    if gas.trace_file and source.startswith("/") and not Path(gas.trace_file).is_absolute():
        # A trace path in a case file is relative to the case file, not the shell.
        built["gas"] = dataclasses.replace(
            gas, trace_file=str(Path(source).parent / gas.trace_file))
    case = Case(name=name, operating_points=ops, source=source, section=section, **built)
    _check_relations(case)
    return case


def build_ring_section(table: Any, ring: Ring) -> Section:
    """The ``[ring.section]`` table as a :class:`Section`, its outline checked against
    the ring's ``radial_thickness_m`` and ``axial_width_m`` (errors name
    ``ring.section.KEY``)."""
    if not isinstance(table, dict):
        raise InputError("ring.section", table, "a table [ring.section] of key = value "
                         "pairs (shape = ..., see docs/sections.md)")
    section = build_section("ring.section", Section, table)
    try:
        section_outline(section, ring.radial_thickness_m, ring.axial_width_m)
    except InputError as err:
        name = err.field.split(".", 1)[-1]
        raise InputError(f"ring.section.{name}", err.value, err.expected, err.hint) from None
    return section


def _check_relations(case: Case) -> None:
    """Cross-table relations (validation.consistency) and a table trace read now, so a
    bad case is refused before anything is computed."""
    from validation.consistency import check_case

    if case.gas.kind == "table":
        from tribology.gas import load_pressure_trace

        try:
            load_pressure_trace(case.gas.trace_file)
        except InputError as err:
            raise InputError("gas.trace_file", err.value, err.expected, err.hint) from None
    check_case(case)


def load_case(path: str | Path | None = None) -> Case:
    """Load a case file (TOML); ``None`` loads the built-in V12 case of the paper."""
    if path is None:
        return builtin_case()
    data, p = read_toml(path, "case_path", "case file")
    return parse_case(data, source=str(p.resolve()))


def read_toml(path: str | Path, field: str, what: str) -> tuple[dict[str, Any], Path]:
    """The TOML document at ``path`` and the path; InputError on ``field`` otherwise."""
    p = Path(path)
    if not p.is_file():
        raise InputError(field, str(path), f"an existing TOML {what}")
    try:
        return tomllib.loads(p.read_text(encoding="utf-8")), p
    except tomllib.TOMLDecodeError as err:
        raise InputError(field, str(path), "valid TOML", str(err)) from None
    except UnicodeDecodeError:
        raise InputError(field, str(path), "a UTF-8 text file") from None


def builtin_case_text() -> str:
    """Text of the built-in case file (commented, every value with its source)."""
    return resources.files("validation.cases").joinpath(f"{BUILTIN_CASE}.toml").read_text(
        encoding="utf-8")


def builtin_case() -> Case:
    """The built-in V12 case of the paper (Tables 2-4 and docs/design.md s.4)."""
    return parse_case(tomllib.loads(builtin_case_text()), source="<built-in v12>")


def write_template(path: str | Path, *, overwrite: bool = False) -> Path:
    """Write the commented built-in case as a template to edit (``ringdyn case init``).

    ``path`` must be a file path (not a folder) in a folder that can be written (or
    created); it must not exist yet unless ``overwrite``. Checked before writing: an
    :class:`InputError` naming ``template_path`` otherwise.
    """
    from analytic._infra.files import atomic_write_bytes
    from validation.outputs import check_files_dir

    p = Path(path)
    if p.is_dir():
        raise InputError("template_path", str(p), "a file path (this is a folder)")
    if p.exists() and not overwrite:
        raise InputError("template_path", str(p),
                         "a path that does not exist yet (or `overwrite`)")
    try:
        check_files_dir(p.parent)
    except InputError as err:
        raise InputError("template_path", str(p), "a file path in a writable folder",
                         err.hint) from None
    try:
        return atomic_write_bytes(p, builtin_case_text().encode("utf-8"))
    except OSError as err:   # e.g. the folder became read-only since the check
        raise InputError("template_path", str(p), "a writable file path",
                         err.strerror or str(err)) from None


#: ``Ring.derived()`` keys computed for the rectangular section: not shown for another one.
_RECTANGLE_KEYS = ("area_m2", "mass_per_length_kg_m", "i_out_of_plane_m4", "i_in_plane_m4",
                   "torsion_constant_m4", "torsional_stiffness_nm2", "stiffness_parameter_k",
                   "rotary_inertia_kg_m")


def describe_case(case: Case) -> dict[str, Any]:
    """Resolved case plus derived quantities (``ringdyn case show``)."""
    from analytic.section import section_properties

    doc = case.to_dict()
    section = doc["ring"].pop("section")
    out: dict[str, Any] = {}
    for key, value in doc.items():    # [ring.section] as a table of its own, after [ring]
        out[key] = value
        if key == "ring":
            out["ring.section"] = {k: v for k, v in section.items() if v is not None}
    ring = case.ring.derived()
    if not case.section.is_rectangle:   # the Ring's section values are the rectangle's
        ring = {k: v for k, v in ring.items() if k not in _RECTANGLE_KEYS}
    out["derived"] = {"ring": ring, "section": section_properties(
        case.section, case.ring.radial_thickness_m, case.ring.axial_width_m).to_dict()}
    for sec in ("engine", "lubricant", "roughness"):
        out["derived"][sec] = getattr(case, sec).derived()
    out["derived"]["liner"] = case.liner.derived(case.ring)
    out["case_hash"] = case.hash
    out["source"] = case.source
    return out

"""Sweep specifications: a TOML file that names many cycles of one case.

::

    case = "my_ring.toml"            # optional; default the built-in V12 case
    models = ["rigid", "full"]       # default ["rigid"]
    bases = ["analytic"]             # modal bases of the elastic models (default analytic)
    points = ["1000rpm-40C-part"]    # named points of the case (default: all of them)
    # or explicit lists (full factorial of the three):
    # speed_rpm = [1000, 2000]; oil_temperature_c = [40, 120]; throttle = ["part"]
    step_deg = 0.5
    n_modes = 10
    [axes]                           # dotted case fields -> values (full factorial)
    "profile.crown_height_m" = [5e-6, 10e-6, 15e-6]
    "ring.youngs_modulus_pa" = [1.6e11, 2.03e11]

Instead of ``[axes]``: ``[[cases]]`` tables (each one variant, dotted field = value) or
``[lhs]`` (``samples``, ``seed``, ``[lhs.ranges]`` dotted field = [low, high]): a Latin
hypercube over the ranges. Every variant is a full case built by
:func:`validation.case.parse_case`, so a bad value is refused (naming the axis and the
value) before anything runs. The cases of a sweep are the product
variants x points x models x bases (the rigid model has no basis). docs/sweeps.md.
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from analytic.errors import InputError

FORMAT = "ringdyn.SweepSpec/1"
_KEYS = ("case", "models", "bases", "points", "speed_rpm", "oil_temperature_c", "throttle",
         "step_deg", "n_modes", "axes", "cases", "lhs")
_EXPLICIT = ("speed_rpm", "oil_temperature_c", "throttle")


@dataclass(frozen=True)
class SweepCase:
    """One cycle of a sweep: a variant of the case at one point, model and basis."""

    index: int
    values: dict[str, Any]     # dotted case field -> value of this variant
    case: Any                  # validation.case.Case
    point: Any                 # tribology.params.OperatingPoint
    model: str
    basis: str | None          # None for the rigid model
    step_deg: float
    n_modes: int

    @property
    def key(self) -> str:
        """SHA-256 (16 hex digits) of everything the result depends on."""
        blob = json.dumps({"case_hash": self.case.hash, "point": dataclasses.asdict(self.point),
                           "model": self.model, "basis": self.basis,
                           "step_deg": self.step_deg, "n_modes": self.n_modes},
                          sort_keys=True).encode()
        return hashlib.sha256(blob).hexdigest()[:16]

    @property
    def id(self) -> str:
        """Folder name of the case's result: its index and key (sorts in spec order)."""
        return f"{self.index:04d}-{self.key[:8]}"


@dataclass(frozen=True)
class SweepSpec:
    """A resolved sweep: the base case, the variants and the cases (in order)."""

    base: Any
    axes: tuple[str, ...]
    cases: tuple[SweepCase, ...]
    settings: dict[str, Any] = field(default_factory=dict)
    source: str = "<dict>"

    @property
    def hash(self) -> str:
        """SHA-256 (16 hex digits) of :attr:`settings` (what a resumed sweep must match)."""
        blob = json.dumps(self.settings, sort_keys=True, default=str).encode()
        return hashlib.sha256(blob).hexdigest()[:16]


def _list(field_: str, value: Any, kind: type | tuple[type, ...], what: str) -> list[Any]:
    """A non-empty TOML array of ``kind`` (a single value is taken as one element)."""
    items = value if isinstance(value, list) else [value]
    if not items:
        raise InputError(field_, value, f"a non-empty array of {what}")
    for v in items:
        if isinstance(v, bool) or not isinstance(v, kind):
            raise InputError(field_, v, what)
    if len(set(map(repr, items))) != len(items):
        raise InputError(field_, value, f"distinct {what} (a value is repeated)")
    return items


def _split_field(field_: str, dotted: str) -> tuple[str, str]:
    """``"ring.youngs_modulus_pa"`` -> (section, key), checked against the case schema."""
    from validation.case import _sections, _suggest

    sections = _sections()
    sec, _, key = dotted.partition(".")
    if sec not in sections or not key:
        raise InputError(f"{field_}.{dotted}" if dotted else field_, dotted,
                         "a dotted case field SECTION.KEY with SECTION one of: "
                         + ", ".join(sections), _suggest(sec, sections))
    names = [f.name for f in dataclasses.fields(sections[sec]) if f.init]
    if key not in names:
        raise InputError(f"{field_}.{dotted}", dotted, f"a field of [{sec}] ("
                         + ", ".join(names) + ")",
                         _suggest(key, names) or "unknown field")
    return sec, key


def _variant(base_dict: dict[str, Any], values: dict[str, Any], source: str,
             field_: str) -> Any:
    """The case with ``values`` set, built and checked by parse_case; errors name the axis
    and its value."""
    from validation.case import parse_case

    data = json.loads(json.dumps(base_dict, default=str))
    for dotted, v in values.items():
        sec, key = _split_field(field_, dotted)
        data[sec][key] = v
    try:
        return parse_case(data, source=source)
    except InputError as err:
        inner = err.field
        what = ", ".join(f"{k} = {v!r}" for k, v in values.items())
        name = next((k for k in values if inner == k or inner.startswith(k + ".")), None)
        if name is not None and len(values) > 1:
            raise InputError(f"{field_}.{name}", values[name], err.expected,
                             "; ".join(x for x in (err.hint, f"in the variant {what}") if x)
                             ) from None
        if name is not None:
            raise InputError(f"{field_}.{name}", values[name], err.expected, err.hint) from None
        raise InputError(f"{field_} ({what})", inner, err.expected,
                         f"{err} (a relation between fields)") from None


def _design(doc: dict[str, Any]) -> tuple[str, list[dict[str, Any]], dict[str, Any]]:
    """The variants' values: (field name for errors, list of {dotted: value}, settings)."""
    kinds = [k for k in ("axes", "cases", "lhs") if k in doc]
    if len(kinds) > 1:
        raise InputError(kinds[1], "<given>", f"one design only (this spec also gives "
                         f"`{kinds[0]}`): [axes], [[cases]] or [lhs]")
    if not kinds:
        return "axes", [{}], {}
    kind = kinds[0]
    if kind == "axes":
        axes = doc["axes"]
        if not isinstance(axes, dict) or not axes:
            raise InputError("axes", axes, "a table of dotted case fields -> arrays of values")
        lists = {k: _list(f"axes.{k}", v, (int, float, str, bool, list), "values")
                 for k, v in axes.items()}
        rows = [dict(zip(lists, combo, strict=True))
                for combo in itertools.product(*lists.values())]
        return "axes", rows, {"axes": lists}
    if kind == "cases":
        rows = doc["cases"]
        if not isinstance(rows, list) or not rows or not all(isinstance(r, dict) for r in rows):
            raise InputError("cases", rows, "an array of tables ([[cases]]), each of dotted "
                             "case fields = values")
        return "cases", [dict(r) for r in rows], {"cases": rows}
    return "lhs", *_latin_hypercube(doc["lhs"])


def _latin_hypercube(lhs: Any) -> tuple[list[dict[str, Any]], dict[str, Any]]:
    """``samples`` points of a Latin hypercube over ``ranges`` (uniform in each stratum),
    reproducible from ``seed`` (numpy's default generator)."""
    import numpy as np

    if not isinstance(lhs, dict):
        raise InputError("lhs", lhs, "a table with samples, seed and [lhs.ranges]")
    for k in lhs:
        if k not in ("samples", "seed", "ranges"):
            raise InputError(f"lhs.{k}", lhs[k], "one of: samples, seed, ranges")
    n = lhs.get("samples")
    if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= 100000:
        raise InputError("lhs.samples", n, "an integer in [1, 100000]")
    seed = lhs.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InputError("lhs.seed", seed, "an integer >= 0")
    ranges = lhs.get("ranges")
    if not isinstance(ranges, dict) or not ranges:
        raise InputError("lhs.ranges", ranges, "a table of dotted case fields -> [low, high]")
    bounds = {}
    for k, v in ranges.items():
        ok = (isinstance(v, list) and len(v) == 2
              and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v))
        if not ok or not v[0] < v[1]:
            raise InputError(f"lhs.ranges.{k}", v, "[low, high] numbers with low < high")
        bounds[k] = (float(v[0]), float(v[1]))
    rng = np.random.default_rng(seed)
    cols = {}
    for k, (lo, hi) in bounds.items():
        u = (rng.permutation(n) + rng.random(n)) / n     # one sample per stratum
        cols[k] = [float(x) for x in lo + (hi - lo) * u]
    rows = [{k: cols[k][i] for k in bounds} for i in range(n)]
    return rows, {"lhs": {"samples": n, "seed": seed, "ranges": {k: list(b) for k, b in
                                                                bounds.items()}}}


def _points(doc: dict[str, Any], case: Any) -> list[Any]:
    from validation.simulate import resolve_operating_point

    explicit = [k for k in _EXPLICIT if k in doc]
    if "points" in doc and explicit:
        raise InputError(explicit[0], doc[explicit[0]], "no explicit list together with "
                         "`points` (give named points or speed/temperature/throttle lists)")
    if explicit:
        missing = [k for k in _EXPLICIT if k not in doc]
        if missing:
            raise InputError(missing[0], "<missing>", "an array (speed_rpm, "
                             "oil_temperature_c and throttle are given together)")
        lists = [_list("speed_rpm", doc["speed_rpm"], (int, float), "speeds (rpm)"),
                 _list("oil_temperature_c", doc["oil_temperature_c"], (int, float),
                       "temperatures (degC)"),
                 _list("throttle", doc["throttle"], str, "throttle names")]
        out = []
        for s, t, th in itertools.product(*lists):
            try:
                out.append(resolve_operating_point(case, None, s, t, th))
            except InputError as err:
                raise InputError(err.field, err.value, err.expected, err.hint) from None
        return out
    names = _list("points", doc["points"], str, "operating point names") \
        if "points" in doc else list(case.operating_points)
    out = []
    for name in names:
        try:
            out.append(case.operating_point(name))
        except InputError as err:
            raise InputError("points", name, err.expected, err.hint) from None
    return out


def _runs(doc: dict[str, Any]) -> tuple[list[tuple[str, str | None]], float, int]:
    """(model, basis) pairs, the step and the modes per plane."""
    from tribology.cycle import cycle_steps
    from validation.case import _suggest
    from validation.simulate import BASIS_METHODS, MODELS

    models = _list("models", doc.get("models", ["rigid"]), str, "model names")
    for m in models:
        if m not in MODELS:
            raise InputError("models", m, "one of: " + ", ".join(MODELS), _suggest(m, MODELS))
    if "bases" in doc and set(models) == {"rigid"}:
        raise InputError("bases", doc["bases"], "no bases with only the rigid model (it has "
                         "no modal basis; the elastic models in-plane and full use one)")
    bases = _list("bases", doc.get("bases", ["analytic"]), str, "basis methods")
    for b in bases:
        if b not in BASIS_METHODS:
            raise InputError("bases", b, "one of: " + ", ".join(BASIS_METHODS),
                             _suggest(b, BASIS_METHODS))
    step = doc.get("step_deg", 0.25)
    if isinstance(step, bool) or not isinstance(step, (int, float)):
        raise InputError("step_deg", step, "a number (deg)")
    cycle_steps(float(step), 200)
    n_modes = doc.get("n_modes", 10)
    if isinstance(n_modes, bool) or not isinstance(n_modes, int) or n_modes < 1:
        raise InputError("n_modes", n_modes, "an integer >= 1")
    runs = [(m, None) if m == "rigid" else (m, b) for m in models for b in
            (["-"] if m == "rigid" else bases)]
    return [(m, None if b == "-" else b) for m, b in runs], float(step), n_modes


def parse_sweep_spec(doc: dict[str, Any], source: str = "<dict>") -> SweepSpec:
    """Resolve a parsed spec (as from TOML) into a :class:`SweepSpec`; every case is built
    and checked here, before anything runs."""
    from validation.case import _suggest, load_case

    if not isinstance(doc, dict):
        raise InputError("spec", doc, "a TOML document")
    for k in doc:
        if k not in _KEYS:
            raise InputError(k, doc[k], "a sweep spec key (" + ", ".join(_KEYS) + ")",
                             _suggest(k, _KEYS) or "unknown key")
    case_path = doc.get("case")
    if case_path is not None and not isinstance(case_path, str):
        raise InputError("case", case_path, "a path to a TOML case file")
    if case_path is not None and source.startswith("/") and not Path(case_path).is_absolute():
        case_path = str(Path(source).parent / case_path)   # relative to the spec file
    base = load_case(case_path)
    runs, step, n_modes = _runs(doc)
    points = _points(doc, base)
    field_, rows, design = _design(doc)
    base_dict = base.to_dict()
    variants = [_variant(base_dict, r, base.source, field_) if r else base for r in rows]
    _check_bases(variants, runs, n_modes)
    cases = []
    for (values, case), op, (model, basis) in itertools.product(
            zip(rows, variants, strict=True), points, runs):
        cases.append(SweepCase(len(cases), values, case, op, model, basis, step, n_modes))
    axes = tuple(dict.fromkeys(k for r in rows for k in r))
    settings = {"format": FORMAT, "case_hash": base.hash, "case": base.name,
                "models": [m for m, _ in dict.fromkeys((m, 0) for m, _ in runs)],
                "bases": sorted({b for _, b in runs if b}), "step_deg": step,
                "n_modes": n_modes, "points": [dataclasses.asdict(p) for p in points],
                **json.loads(json.dumps(design, default=str)),
                "case_keys": [c.key for c in cases]}
    return SweepSpec(base=base, axes=axes, cases=tuple(cases), settings=settings,
                     source=source)


def _check_bases(variants: list[Any], runs: list[tuple[str, str | None]],
                 n_modes: int) -> None:
    """Every basis request (method, mode count) of the elastic runs, per distinct ring."""
    from fem.basis import check_basis_request

    seen = set()
    for case in variants:
        for model, basis in runs:
            if basis is None:
                continue
            plane = "in-plane" if model == "in-plane" else "both"
            key = (repr(case.ring), basis, plane)
            if key in seen:
                continue
            seen.add(key)
            try:
                check_basis_request(case.ring, basis, plane=plane, n_modes=n_modes)
            except InputError as err:
                raise InputError("n_modes" if err.field == "n_modes" else "bases",
                                 err.value, err.expected, err.hint) from None


def load_sweep_spec(path: str | Path) -> SweepSpec:
    """Read and resolve a sweep spec file (TOML)."""
    from validation.case import read_toml

    doc, p = read_toml(path, "spec_path", "sweep spec file")
    return parse_sweep_spec(doc, source=str(p.resolve()))

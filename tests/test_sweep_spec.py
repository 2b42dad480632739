"""Sweep specs: the cases they name, and every bad input refused before anything runs."""

from __future__ import annotations

import numpy as np
import pytest

from analytic.errors import InputError
from validation.cli import main
from validation.sweep_spec import load_sweep_spec, parse_sweep_spec

POINT = ["1000rpm-40C-part"]


def test_axes_are_a_full_factorial_of_validated_cases():
    spec = parse_sweep_spec({"models": ["rigid", "full"], "bases": ["analytic", "fe-beam"],
                       "points": ["1000rpm-40C-part", "2000rpm-40C-part"], "step_deg": 2,
                       "axes": {"profile.crown_height_m": [5e-6, 1e-5, 1.5e-5],
                                "ring.youngs_modulus_pa": [1.6e11, 2.03e11]}})
    # 6 variants x 2 points x (rigid + full on 2 bases)
    assert len(spec.cases) == 6 * 2 * 3
    assert spec.axes == ("profile.crown_height_m", "ring.youngs_modulus_pa")
    combos = {(c.values["profile.crown_height_m"], c.values["ring.youngs_modulus_pa"])
              for c in spec.cases}
    assert len(combos) == 6
    for c in spec.cases:   # each variant is the case with its values set, nothing else
        assert c.case.profile.crown_height_m == c.values["profile.crown_height_m"]
        assert c.case.ring.youngs_modulus_pa == c.values["ring.youngs_modulus_pa"]
        assert c.case.liner == spec.base.liner
        assert (c.basis is None) == (c.model == "rigid")
    assert len({c.id for c in spec.cases}) == len(spec.cases)   # ids are unique
    assert len({c.key for c in spec.cases}) == len(spec.cases)


def test_default_is_the_built_in_case_at_all_its_points():
    spec = parse_sweep_spec({})
    assert [c.point.name for c in spec.cases] == list(spec.base.operating_points)
    assert {c.case.hash for c in spec.cases} == {spec.base.hash}
    assert {c.model for c in spec.cases} == {"rigid"}


def test_explicit_point_lists_and_cases():
    spec = parse_sweep_spec({"speed_rpm": [1200, 1800], "oil_temperature_c": [60],
                       "throttle": ["part", "full"],
                       "cases": [{"ring.free_gap_m": 9e-3},
                                 {"ring.free_gap_m": 12e-3, "profile.crown_height_m": 8e-6}]})
    assert len(spec.cases) == 2 * 4
    assert {c.point.name for c in spec.cases} == {"1200rpm-60C-part", "1200rpm-60C-full",
                                                  "1800rpm-60C-part", "1800rpm-60C-full"}
    assert spec.axes == ("ring.free_gap_m", "profile.crown_height_m")
    second = [c for c in spec.cases if c.values.get("profile.crown_height_m")]
    assert {c.case.ring.free_gap_m for c in second} == {12e-3}


def test_latin_hypercube_has_one_sample_per_stratum_and_is_reproducible():
    doc = {"points": POINT, "lhs": {"samples": 8, "seed": 3, "ranges": {
        "profile.crown_height_m": [4e-6, 12e-6], "ring.free_gap_m": [8e-3, 13e-3]}}}
    a, b = parse_sweep_spec(doc), parse_sweep_spec(doc)
    assert [c.values for c in a.cases] == [c.values for c in b.cases]
    other = parse_sweep_spec({**doc, "lhs": {**doc["lhs"], "seed": 4}})
    assert [c.values for c in other.cases] != [c.values for c in a.cases]
    for name, (lo, hi) in doc["lhs"]["ranges"].items():
        x = np.array([c.values[name] for c in a.cases])
        strata = np.floor((x - lo) / (hi - lo) * 8).astype(int)
        assert sorted(strata) == list(range(8)), name


@pytest.mark.parametrize("doc, field, needle", [
    ({"axes": {"ring.youngs_modulus_pa": [2e11, -1.0]}}, "axes.ring.youngs_modulus_pa",
     "> 0"),
    ({"axes": {"ring.youngs_modulus": [2e11]}}, "axes.ring.youngs_modulus",
     "did you mean 'youngs_modulus_pa'"),
    ({"axes": {"rin.radius_m": [0.04]}}, "axes.rin.radius_m", "did you mean 'ring'"),
    ({"axes": {"profile.crown_height_m": [1e-5, 1e-5]}}, "axes.profile.crown_height_m",
     "repeated"),
    ({"axes": {"ring.radius_m": [0.04]}, "lhs": {"samples": 2}}, "lhs", "one design"),
    ({"cases": [{"ring.poisson_ratio": 0.7}]}, "cases.ring.poisson_ratio", "0.7"),
    ({"lhs": {"samples": 0, "ranges": {"ring.radius_m": [0.04, 0.05]}}}, "lhs.samples",
     "[1, 100000]"),
    ({"lhs": {"samples": 4, "ranges": {"ring.radius_m": [0.05, 0.04]}}},
     "lhs.ranges.ring.radius_m", "low < high"),
    ({"point": POINT}, "point", "did you mean 'points'"),
    ({"points": ["1000rpm-40C-prt"]}, "points", "did you mean '1000rpm-40C-part'"),
    ({"points": POINT, "speed_rpm": [1000]}, "speed_rpm", "no explicit list"),
    ({"speed_rpm": [1000], "throttle": ["full"]}, "oil_temperature_c", "given together"),
    ({"models": ["rigd"]}, "models", "one of: rigid"),
    ({"models": ["full"], "bases": ["fe-sold"]}, "bases", "one of: analytic"),
    ({"bases": ["fe-beam"]}, "bases", "no bases with only the rigid model"),
    ({"step_deg": 7}, "step_deg", "<= 5"),
    ({"step_deg": 0.7}, "step_deg", "divisor of 720"),
    ({"models": ["full"], "n_modes": 500}, "n_modes", "integer in [1,"),
])
def test_bad_specs_name_the_field_and_value(doc, field, needle):
    with pytest.raises(InputError) as exc:
        parse_sweep_spec(doc)
    assert exc.value.field == field and needle in str(exc.value)


def test_cli_refuses_a_bad_axis_value_in_one_line_before_running(tmp_path, capsys):
    spec = tmp_path / "spec.toml"
    spec.write_text('[axes]\n"ring.density_kg_m3" = [7800.0, -5.0]\n')
    out = tmp_path / "sweep"
    assert main(["sweep", str(spec), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "axes.ring.density_kg_m3 = -5.0" in err
    assert not out.exists()                      # nothing was created


def test_case_path_is_relative_to_the_spec(tmp_path):
    (tmp_path / "ring.toml").write_text('name = "mine"\n[ring]\nfree_gap_m = 0.011\n')
    (tmp_path / "spec.toml").write_text('case = "ring.toml"\npoints = ["1000rpm-40C-part"]\n')
    spec = load_sweep_spec(tmp_path / "spec.toml")
    assert spec.base.name == "mine" and spec.cases[0].case.ring.free_gap_m == 0.011


def test_example_spec_is_the_material_tension_profile_question():
    from importlib import resources

    path = resources.files("validation.cases").joinpath("sweep_example.toml")
    spec = load_sweep_spec(str(path))
    assert spec.axes == ("profile.crown_height_m", "ring.free_gap_m",
                         "ring.youngs_modulus_pa")
    assert len(spec.cases) == 3 * 3 * 2 * 2
    gaps = {c.case.ring.free_gap_m for c in spec.cases}
    # the pre-tension axis really changes the ring's elastic pressure (p_e ~ g)
    pe = {c.case.ring.free_gap_m: c.case.ring.elastic_pressure_pa for c in spec.cases
          if c.case.ring.youngs_modulus_pa == 2.03e11}
    assert len(gaps) == 3 and pe[12.5e-3] / pe[8.5e-3] == pytest.approx(12.5 / 8.5)


def test_progress_line_with_eta_in_place_only_on_a_terminal():
    import io

    from validation.sweep import _Progress

    class Tty(io.StringIO):
        def isatty(self):
            return True

    log, tty = io.StringIO(), Tty()
    for stream in (log, tty):
        tick = _Progress(3, stream)
        for failed in (False, True, False):
            tick(failed)
    assert log.getvalue().count("\n") == 1 and "\r" not in log.getvalue()
    assert "sweep 3/3 cases (1 failed)" in log.getvalue()
    assert tty.getvalue().count("\r") == 3 and "ETA" in tty.getvalue()
    assert tty.getvalue().endswith("\n")

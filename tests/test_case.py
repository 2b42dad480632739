"""Case files: the built-in case, clear errors for bad input, property-based robustness."""

from __future__ import annotations

import dataclasses
import math
import tomllib

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from analytic.errors import InputError
from analytic.ring import Ring
from validation.case import (
    builtin_case,
    describe_case,
    load_case,
    parse_case,
    write_template,
)


def test_builtin_case_matches_the_paper_table_4():
    ring = builtin_case().ring
    # Baker et al. (2017) Table 4, and the text for the bore; exact data, exact check.
    assert ring.youngs_modulus_pa == 203e9
    assert ring.density_kg_m3 == 7800.0
    assert ring.radial_thickness_m == 3.5e-3
    assert ring.axial_width_m == 1.15e-3
    assert ring.radius_m == 44.52e-3
    assert ring.free_gap_m == 10.5e-3
    assert builtin_case().engine.crank_radius_m == pytest.approx(0.040)  # stroke 80 mm
    assert builtin_case().engine.bore_radius_m == pytest.approx(44.5e-3)


def test_builtin_file_equals_dataclass_defaults():
    """The shipped case file and the dataclass defaults are one case, not two."""
    case = builtin_case()
    assert case.ring == Ring()
    for sec in ("engine", "gas", "lubricant", "roughness", "liner", "profile", "cycle",
                "groove", "elastic"):
        obj = getattr(case, sec)
        assert obj == type(obj)(), sec


def test_builtin_has_the_papers_five_operating_points():
    ops = builtin_case().operating_points
    got = {(op.speed_rpm, op.oil_temperature_c, op.throttle) for op in ops.values()}
    assert got == {(1000, 40, "part"), (1500, 120, "full"), (1500, 40, "full"),
                   (2000, 40, "part"), (2000, 120, "full")}


def test_derived_quantities_of_the_rectangle():
    ring = builtin_case().ring
    d, b = 3.5e-3, 1.15e-3
    assert ring.i_out_of_plane_m4 == pytest.approx(d * b**3 / 12, rel=1e-15)
    assert ring.i_in_plane_m4 == pytest.approx(b * d**3 / 12, rel=1e-15)
    # Saint-Venant J of a 3.5 x 1.15 rectangle: beta(a/t = 3.043) ~ 0.2626 (Roark Table 10.7
    # interpolated between a/t = 3 (0.263) and 4 (0.281)); the series is exact.
    beta = ring.torsion_constant_m4 / (d * b**3)
    assert 0.262 < beta < 0.265
    assert ring.alpha_rad == pytest.approx(2 * math.pi - 10.5 / 44.52, rel=1e-15)
    doc = describe_case(builtin_case())
    assert doc["derived"]["ring"]["stiffness_parameter_k"] == pytest.approx(
        ring.torsional_stiffness_nm2 / (203e9 * d * b**3 / 12))


def test_torsion_series_limits():
    from analytic.ring import rectangle_torsion_constant

    # square: J = 0.140577 a^4 (Timoshenko & Goodier); very thin strip: J -> a t^3 / 3
    assert rectangle_torsion_constant(1.0, 1.0) == pytest.approx(0.1405770, rel=1e-6)
    assert rectangle_torsion_constant(1000.0, 1.0) == pytest.approx(
        1000 / 3 * (1 - 0.630247 / 1000), rel=1e-6)


def test_template_round_trips(tmp_path):
    path = write_template(tmp_path / "c.toml")
    assert load_case(path).to_dict() == builtin_case().to_dict()
    with pytest.raises(InputError, match="does not exist yet"):
        write_template(path)


@pytest.mark.parametrize(("toml", "field", "needle"), [
    ("[ring]\nradus_m = 0.05\n", "ring.radus_m", "did you mean 'radius_m'"),
    ("[rnig]\n", "rnig", "did you mean 'ring'"),
    ("[ring]\nradius_m = -0.05\n", "ring.radius_m", "> 0"),
    ("[ring]\naxial_width_m = 0\n", "ring.axial_width_m", "> 0"),
    ("[ring]\nradius_m = 'big'\n", "ring.radius_m", "a number"),
    ("[ring]\nfree_gap_m = 0.5\n", "ring.free_gap_m", "circumference"),
    ("[ring]\npoisson_ratio = 0.5\n", "ring.poisson_ratio", "< 0.5"),
    ("[ring]\npoisson_ratio = -1.2\n", "ring.poisson_ratio", "> -1"),
    ("[ring]\nradius_m = nan\n", "ring.radius_m", "finite"),
])
def test_bad_values_name_the_field(toml, field, needle):
    with pytest.raises(InputError) as exc:
        parse_case(tomllib.loads(toml))
    assert exc.value.field == field
    assert needle in str(exc.value)


def test_missing_file_and_bad_toml(tmp_path):
    with pytest.raises(InputError, match="existing TOML"):
        load_case(tmp_path / "nope.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[ring\nradius_m = 1\n")
    with pytest.raises(InputError, match="valid TOML"):
        load_case(bad)


def _ring_keys():
    return [f.name for f in dataclasses.fields(Ring)]


_values = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(),
                    st.text(max_size=5), st.booleans(), st.lists(st.integers(), max_size=2),
                    st.dictionaries(st.text(max_size=3), st.integers(), max_size=2))


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(section=st.sampled_from(["ring", "engine", "gas", "lubricant", "roughness", "liner",
                                "operating_points", "rnig", "name"]),
       key=st.one_of(st.sampled_from([*_ring_keys(), "speed_rpm", "kind", "throttle"]),
                     st.text(max_size=8)),
       value=_values)
def test_no_input_crashes_the_loader(section, key, value):
    """Whatever the file says, the loader returns a Case or raises InputError."""
    data = {section: {key: value}} if section != "name" else {"name": value}
    if section == "operating_points":
        data = {"operating_points": {"p": {key: value}}}
    try:
        parse_case(data)
    except InputError as err:
        assert err.field  # names the field
        assert str(err)


def test_omitted_operating_points_are_the_papers_five():
    from tribology.params import OPERATING_POINTS

    case = parse_case({"ring": {"radius_m": 0.0446}})
    assert case.operating_points == OPERATING_POINTS
    empty = parse_case({"operating_points": {}})
    with pytest.raises(InputError, match="defines no"):
        empty.operating_point("1000rpm-40C-part")


def test_named_operating_point_needs_all_three_values():
    with pytest.raises(InputError) as exc:
        parse_case({"operating_points": {"x": {"speed_rpm": 1000}}})
    assert exc.value.field == "operating_points.x.oil_temperature_c"



def test_run_case_is_the_notebook_entry_point(tmp_path):
    import validation
    from tribology.cycle import CycleResult
    from validation import run_case

    assert set(validation.__all__) == {"Case", "__version__", "builtin_case", "load_case",
                                       "run_case", "SweepSpec", "load_sweep_spec",
                                       "run_sweep"}
    assert validation.load_case is load_case and validation.builtin_case is builtin_case
    path = write_template(tmp_path / "c.toml")
    by_default = run_case(step_deg=5.0)
    assert isinstance(by_default, CycleResult) and by_default.summary()["complete"]
    for case in (path, str(path), builtin_case()):
        same = run_case(case, "1500rpm-120C-full", step_deg=5.0)
        assert same.summary()["power_loss_mean_w"] == by_default.summary()["power_loss_mean_w"]
    with pytest.raises(InputError) as exc:
        run_case(point="1500rpm-120C-ful")
    assert exc.value.field == "operating_point" and "did you mean" in str(exc.value)
    with pytest.raises(InputError) as exc:
        run_case({"ring": {}})
    assert exc.value.field == "case"
    with pytest.raises(InputError) as exc:
        run_case(model="full", basis="nastran", step_deg=5.0)
    assert exc.value.field == "basis"


def test_import_validation_is_light():
    import subprocess
    import sys

    # numpy not even by the package (the CLI sets BLAS threads before numpy loads); no GL
    # or plotting stack for the notebook entry points either.
    code = ("import sys, validation; light = 'numpy' not in sys.modules; "
            "from validation import __version__, run_case, Case, load_case, builtin_case; "
            "bad = [m for m in ('pyvista', 'vtk', 'vtkmodules', 'matplotlib', 'PIL') "
            "if m in sys.modules]; print(light, bad); sys.exit(0 if light and not bad else 1)")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60, check=False)
    assert proc.returncode == 0, proc.stdout + proc.stderr

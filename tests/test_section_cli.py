"""``[ring.section]`` in case files and the ``ringdyn section`` command."""

from __future__ import annotations

import json
import tomllib

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from analytic.errors import InputError
from analytic.ring import Ring
from validation.case import builtin_case, describe_case, parse_case
from validation.cli import main

BEVEL = '[ring.section]\nshape = "inner-bevel"\nbevel_m = 0.5e-3\ncorner = "top"\n'


def _case_file(tmp_path, text, name="c.toml"):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def _run(capsys, *argv):
    rc = main(list(argv))
    cap = capsys.readouterr()
    return rc, cap.out, cap.err


def test_section_json_of_the_builtin_rectangle(capsys):
    rc, out, _ = _run(capsys, "section", "--json")
    assert rc == 0
    doc = json.loads(out)               # one document, nothing else on stdout
    ring = Ring()
    assert doc["area_m2"] == ring.area_m2
    assert doc["i_rr_m4"] == ring.i_in_plane_m4 and doc["i_zz_m4"] == ring.i_out_of_plane_m4
    assert doc["i_rz_m4"] == 0.0 and doc["principal_angle_deg"] == 0.0
    assert doc["torsion_series_m4"] == ring.torsion_constant_m4
    # FE warping value is an upper bound, its bracket covers the gap to the series
    assert 0.0 < doc["torsion_fe_vs_series_rel"] <= doc["torsion_bracket_rel"] < 1e-5
    assert doc["shear_centre_r_m"] == pytest.approx(doc["centroid_r_m"], abs=1e-9 * 3.5e-3)
    assert doc["shear_centre_z_m"] == pytest.approx(doc["centroid_z_m"], abs=1e-6 * 1.15e-3)
    assert doc["case_hash"] == builtin_case().hash


def test_section_out_writes_json_and_drawing(tmp_path, capsys):
    case = _case_file(tmp_path, BEVEL)
    rc, out, err = _run(capsys, "section", "--case", case, "--out", str(tmp_path / "o"))
    assert rc == 0 and "section.png" in out and "inner-bevel" in out
    assert "section properties" in err          # progress on stderr
    doc = json.loads((tmp_path / "o" / "section.json").read_text())
    assert doc["section"] == {"shape": "inner-bevel", "taper_deg": 0.0, "bevel_m": 5e-4,
                              "step_radial_m": 0.0, "step_axial_m": 0.0, "corner": "top"}
    assert doc["area_m2"] == pytest.approx(3.5e-3 * 1.15e-3 - 0.5 * 0.5e-3**2, rel=1e-14)
    assert doc["principal_angle_deg"] > 0.0       # removed at the top inner corner
    png = (tmp_path / "o" / "section.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000
    rc, _, err = _run(capsys, "section", "--case", case, "--quiet", "--json")
    assert rc == 0 and err == ""


@pytest.mark.parametrize(("text", "needle"), [
    ('[ring.section]\nshape = "keystone"\ntaper_deg = 12\n',
     "ring.section.taper_deg = 12.0 is not valid: expected < 9.32954 deg"),
    ('[ring.section]\nshape = "inner-bevel"\nbevel_m = 2e-3\ncorner = "top"\n',
     "ring.section.bevel_m = 0.002 is not valid"),
    ('[ring.section]\nshape = "keystone"\ntaper_deg = 4\nbevel_m = 1e-4\n',
     "ring.section.bevel_m = 0.0001 is not valid: expected unset for shape = 'keystone'"),
    ('[ring.section]\nshpe = "keystone"\n', "did you mean 'shape'"),
    ('[ring.section]\nshape = "kestone"\n', "did you mean 'keystone'"),
    ('[ring]\nsection = 3\n', "ring.section = 3 is not valid: expected a table"),
    ('[ring.section]\nshape = "polygon"\npoints_m = [[0, 0], [1, 1], [1, 0], [0, 1]]\n',
     "self-intersecting"),
    ('[ring.section]\nshape = "polygon"\npoints_m = [[0, 0], [3.5e-3, 0], [3.5e-3, 2e-3], '
     '[0, 2e-3]]\n', "the axial extent ring.axial_width_m = 0.00115 m"),
])
def test_bad_sections_are_one_line_exit_2(tmp_path, capsys, text, needle):
    rc, out, err = _run(capsys, "section", "--case", _case_file(tmp_path, text))
    assert rc == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("ringdyn: error: ") and needle in err


@pytest.mark.parametrize("argv", [["modes"], ["simulate", "--step-deg", "5"],
                                  ["validate-modes", "--quick"]])
def test_models_refuse_a_non_rectangular_section(tmp_path, capsys, argv):
    """The beam, solid and film models know only the rectangle: refused before any
    computation, not run silently as the rectangle."""
    out_dir = tmp_path / "o"
    extra = ["--out", str(out_dir)] if argv[0] == "validate-modes" else []
    rc, out, err = _run(capsys, *argv, *extra, "--case", _case_file(tmp_path, BEVEL))
    assert rc == 2 and out == "" and not out_dir.exists()
    assert err.count("\n") == 1
    assert "ring.section.shape = 'inner-bevel' is not valid: expected rectangle" in err
    assert "ringdyn section" in err


def test_case_show_prints_the_section_table(tmp_path, capsys):
    rc, out, _ = _run(capsys, "case", "show", "--case", _case_file(tmp_path, BEVEL))
    assert rc == 0 and "[ring.section]" in out and "'inner-bevel'" in out
    assert "section.principal_angle_deg" in out
    doc = describe_case(parse_case(tomllib.loads(BEVEL)))
    assert doc["ring.section"]["bevel_m"] == 5e-4 and "section" not in doc["ring"]
    assert doc["derived"]["section"]["area_m2"] == pytest.approx(4.025e-6 - 0.125e-6,
                                                                  rel=1e-14)
    # the Ring's rectangle values are not shown as if they were this section's
    assert "area_m2" not in doc["derived"]["ring"] and "alpha_rad" in doc["derived"]["ring"]
    assert describe_case(builtin_case())["derived"]["ring"]["area_m2"] == Ring().area_m2


def test_default_section_keeps_the_case_hash():
    """An explicit rectangle is the built-in case: same values, same hash as before
    sections existed; any other section changes the hash."""
    explicit = parse_case(tomllib.loads('name = "v12"\n[ring.section]\nshape = "rectangle"\n'),
                          source="<built-in v12>")
    assert explicit.to_dict() == builtin_case().to_dict()
    assert explicit.hash == builtin_case().hash
    assert parse_case(tomllib.loads(BEVEL)).hash != builtin_case().hash


def test_bad_out_is_exit_2_before_computing(tmp_path, capsys):
    (tmp_path / "f").write_text("x")
    rc, out, err = _run(capsys, "section", "--out", str(tmp_path / "f"))
    assert rc == 2 and out == "" and err.count("\n") == 1 and "--out" in err


_VALUES = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(),
                    st.text(max_size=6), st.booleans(),
                    st.lists(st.lists(st.floats(-1e-2, 1e-2), max_size=3), max_size=5))


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(table=st.dictionaries(st.sampled_from(["shape", "taper_deg", "bevel_m", "corner",
                                              "step_radial_m", "step_axial_m", "points_m",
                                              "sape"]), _VALUES, max_size=4),
       shape=st.sampled_from(["rectangle", "keystone", "inner-bevel", "inner-step",
                              "polygon"]))
def test_no_section_table_crashes_the_loader(table, shape):
    """Whatever [ring.section] says, the loader returns a Case or raises InputError
    naming a ring.section field."""
    table = {"shape": shape, **table}
    try:
        parse_case({"ring": {"section": table}})
    except InputError as err:
        assert err.field.startswith("ring.section"), err


def test_section_errors_from_python_name_the_field():
    with pytest.raises(InputError) as exc:
        parse_case({"ring": {"section": {"shape": "inner-step", "step_radial_m": 1e-3,
                                         "step_axial_m": 1e-4, "corner": "left"}}})
    assert exc.value.field == "ring.section.corner"


def test_python_entry_points_refuse_a_non_rectangular_section():
    """run_case (and so the sweep) and modes_command refuse what the CLI refuses."""
    import dataclasses

    from analytic.section import Section
    from validation import run_case
    from validation.modes import modes_command

    case = dataclasses.replace(builtin_case(), section=Section(shape="keystone",
                                                               taper_deg=4.0))
    with pytest.raises(InputError, match=r"ring\.section\.shape"):
        run_case(case, step_deg=5.0)
    with pytest.raises(InputError, match=r"ring\.section\.shape"):
        modes_command(case, method="analytic")

"""Running sweeps: a row is ``ringdyn simulate`` of its case, the table does not depend on
the workers or on an interruption, a failing case is recorded and the others run, and
nothing on disk is trusted that does not match (docs/sweeps.md).

Rigid cycles at 5 deg keep this file fast. The failing case is a real one (a Reynolds
tolerance no solver reaches: it fails at its first step); the Ctrl-C is a stand-in
injected into :func:`validation.sweep_run._simulate` of this process (one worker).
"""

from __future__ import annotations

import json
import math
import re
import shutil

import numpy as np
import pytest

from analytic.errors import InputError
from validation import sweep_run
from validation.cli import main
from validation.sweep import check_sweep_dir, run_sweep
from validation.sweep_spec import parse_sweep_spec
from validation.sweep_table import read_table

CROWNS = [5e-6, 12e-6]
SPEC = ('points = ["1000rpm-40C-part"]\nstep_deg = 5\n'
        + "".join(f'[[cases]]\n"profile.crown_height_m" = {c}\n' for c in CROWNS)
        + '[[cases]]\n"cycle.reynolds_tol" = 1e-300\n')    # fails: no step converges
OUTPUTS = ("power_loss_mean_w", "power_loss_peak_w", "h_min_min_m", "ring_lift_max_m",
           "twist_abs_max_rad")


@pytest.fixture(scope="module")
def failing():
    """``state["stop_at"]`` = an index makes that case raise KeyboardInterrupt (a Ctrl-C
    in the middle of a sweep)."""
    real = sweep_run._simulate
    state = {"stop_at": None}

    def fake(case, cache_dir):
        if case.index == state["stop_at"]:
            raise KeyboardInterrupt
        return real(case, cache_dir)

    mp = pytest.MonkeyPatch()
    mp.setattr(sweep_run, "_simulate", fake)
    yield state
    mp.undo()


@pytest.fixture(scope="module")
def spec_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("spec") / "spec.toml"
    path.write_text(SPEC)
    return path


@pytest.fixture(scope="module")
def pool2(failing, spec_file, tmp_path_factory):
    """The sweep on 2 pool workers, uninterrupted."""
    out = tmp_path_factory.mktemp("pool2") / "sweep"
    doc = run_sweep(spec_file, out, workers=2)
    return out, doc


def _table(out):
    cols = read_table(out / "results.npz")
    return {k: v for k, v in cols.items() if k != "run_time_s"}   # the one timing column


def _same(a, b):
    assert a.keys() == b.keys()
    for k in a:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)


def test_failing_case_is_recorded_and_the_others_finish(pool2):
    out, doc = pool2
    assert (doc["cases"], doc["ran"], doc["failed"]) == (3, 3, 1)
    t = read_table(out / "results.npz")
    assert list(t["status"]) == ["ok", "ok", "failed"]
    assert "did not converge" in t["error"][2] and t["error"][0] == ""
    assert np.all(np.isfinite(t["power_loss_mean_w"][:2]))
    assert np.isnan(t["power_loss_mean_w"][2])
    rec = json.loads((out / "cases" / t["id"][2] / "case.json").read_text())
    assert rec["error"]["type"] == "ConvergenceError"
    assert rec["error"]["where"]["crank_angle_deg"] == -90.0     # the lead-in's first step
    assert "frame" in rec["error"]["where"] and "files" not in rec
    csv = (out / "results.csv").read_text().splitlines()
    assert len(csv) == 4
    assert csv[0].startswith("id,profile.crown_height_m,cycle.reynolds_tol,point,")
    assert (out / "index.html").is_file()


def test_a_row_is_ringdyn_simulate_of_its_case(pool2, tmp_path, capsys):
    out, _ = pool2
    case = tmp_path / "case.toml"     # the built-in case with the first crown
    case.write_text(f'name = "v12"\n[profile]\ncrown_height_m = {CROWNS[0]}\n')
    sim_dir = tmp_path / "sim"
    assert main(["simulate", "--case", str(case), "--point", "1000rpm-40C-part",
                 "--step-deg", "5", "--json", "--quiet", "--out", str(sim_dir)]) == 0
    sim = json.loads(capsys.readouterr().out)
    t = read_table(out / "results.npz")
    rec = json.loads((out / "cases" / t["id"][0] / "case.json").read_text())
    assert rec["simulate"]["case_hash"] == sim["case_hash"]     # the very same case
    for key in ("power_loss_mean_w", "power_loss_peak_w", "h_min_min_m"):
        assert t[key][0] == pytest.approx(sim["summary"][key], rel=1e-9, abs=0.0), key
    summary = rec["simulate"]["summary"]
    assert summary.keys() == sim["summary"].keys()
    for key, v in sim["summary"].items():     # every output of the cycle, not just three
        if key != "elapsed_s":
            assert summary[key] == pytest.approx(v, rel=1e-9, abs=0.0), key
    # the case folder holds what `ringdyn simulate --out` writes, under the same names
    assert sorted(p.name for p in sim_dir.iterdir() if not p.name.startswith(".")) == \
        sorted(rec["files"])
    assert math.isnan(t["ring_lift_max_m"][0]) and math.isnan(t["twist_abs_max_rad"][0])


def test_one_worker_resumed_after_ctrl_c_gives_the_table_of_two_uninterrupted(
        failing, pool2, spec_file, tmp_path, capsys):
    """One worker, Ctrl-C during the second case, resumed: the table of the uninterrupted
    two-worker run (so neither the workers nor the interruption change a number)."""
    out = tmp_path / "resumed"
    failing["stop_at"] = 1
    try:
        rc = main(["sweep", str(spec_file), "--out", str(out), "--workers", "1"])
    finally:
        failing["stop_at"] = None
    err = capsys.readouterr().err
    assert rc == 130 and "run the same command again to resume" in err
    assert list(read_table(out / "results.npz")["status"]) == ["ok"]   # what finished
    assert not (out / "index.html").exists()                           # page: when complete
    stale = out / "cases" / ".0001-deadbeef.new-x1y2"    # a worker killed mid-write
    stale.mkdir()
    (stale / "case.json").write_text("{")
    assert main(["sweep", str(spec_file), "--out", str(out), "--workers", "1", "--json",
                 "--quiet"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert (doc["skipped"], doc["ran"], doc["failed"]) == (1, 2, 1)
    _same(_table(out), _table(pool2[0]))
    assert not stale.exists()
    again = run_sweep(spec_file, out, workers=2)         # nothing left to do
    assert (again["skipped"], again["ran"]) == (3, 0)


def test_another_spec_is_refused_naming_the_difference(pool2):
    out, _ = pool2
    import tomllib

    other = parse_sweep_spec({**tomllib.loads(SPEC), "step_deg": 4})
    with pytest.raises(InputError) as exc:
        check_sweep_dir(out, other)
    assert exc.value.field == "out_dir" and "step_deg = 5.0" in str(exc.value) \
        and "step_deg = 4.0" in str(exc.value)


def test_workers_and_dask_together_are_refused(spec_file, tmp_path, capsys):
    out = tmp_path / "x"
    assert main(["sweep", str(spec_file), "--out", str(out), "--workers", "2",
                 "--dask", "local:2"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--workers = 2" in err and "--dask" in err
    assert not out.exists()


def test_a_folder_of_other_files_is_refused(tmp_path, spec_file):
    (tmp_path / "notes.txt").write_text("mine")
    with pytest.raises(InputError, match=r"no readable sweep\.json"):
        run_sweep(spec_file, tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]


def test_damaged_or_foreign_case_results_are_not_trusted(pool2, tmp_path):
    src, _ = pool2
    t = read_table(src / "results.npz")
    folder = tmp_path / "case"
    shutil.copytree(src / "cases" / t["id"][0], folder)
    rec = json.loads((folder / "case.json").read_text())
    assert sweep_run.read_case(folder, rec["key"]) is not None
    assert sweep_run.read_case(folder, "0" * 16) is None            # another case's
    npz = folder / rec["files"][1]
    data = npz.read_bytes()
    npz.write_bytes(data[: len(data) // 2])                          # a killed writer
    assert sweep_run.read_case(folder, rec["key"]) is None
    npz.write_bytes(data)
    (folder / "case.json").write_text(json.dumps({**rec, "format": "other/1"}))
    assert sweep_run.read_case(folder, rec["key"]) is None
    (folder / "case.json").write_text('{"format": ')                  # truncated JSON
    assert sweep_run.read_case(folder, rec["key"]) is None


def test_basis_cache_is_shared_and_never_trusts_a_bad_entry(tmp_path, monkeypatch):
    import dataclasses

    from fem import basis as fem_basis
    from validation.case import builtin_case

    ring = builtin_case().ring
    calls = []
    real = fem_basis.compute_basis
    monkeypatch.setattr(fem_basis, "compute_basis",
                        lambda *a, **k: calls.append(1) or real(*a, **k))
    first = sweep_run.cached_basis(tmp_path, ring, "analytic", "full", 4)
    again = sweep_run.cached_basis(tmp_path, ring, "analytic", "full", 4)
    assert len(calls) == 1                                          # computed once
    np.testing.assert_array_equal(first.w_m, again.w_m)
    np.testing.assert_array_equal(first.frequencies_hz, again.frequencies_hz)
    (entry,) = tmp_path.glob("*.npz")
    entry.write_bytes(entry.read_bytes()[:200])                     # truncated
    sweep_run.cached_basis(tmp_path, ring, "analytic", "full", 4)
    assert len(calls) == 2
    other = dataclasses.replace(ring, youngs_modulus_pa=1.6e11)    # a foreign entry
    key = sweep_run.basis_key(other, "analytic", "both", 4)
    shutil.copy(entry, tmp_path / f"{key}.npz")
    got = sweep_run.cached_basis(tmp_path, other, "analytic", "full", 4)
    assert len(calls) == 3 and got.provenance["ring"]["youngs_modulus_pa"] == 1.6e11


def test_dask_local_cluster_gives_the_table_of_the_pool(pool2, spec_file, tmp_path):
    pytest.importorskip("dask.distributed", reason="the dask extra is not installed "
                        "(pip install -e \".[dask]\")")
    out = tmp_path / "dask"
    doc = run_sweep(spec_file, out, dask="local:2")
    assert (doc["ran"], doc["failed"]) == (3, 1)
    _same(_table(out), _table(pool2[0]))


def test_sweep_page_links_the_table_and_every_case(pool2):
    out, _ = pool2
    page = (out / "index.html").read_text()
    t = read_table(out / "results.npz")
    assert 'href="results.csv"' in page and 'href="results.npz"' in page
    for case_id in t["id"]:
        assert f'href="cases/{case_id}/case.json"' in page
    shown = [float(v) for v in re.findall(r'data-key="power_loss_mean_w" data-value="'
                                          r'([^"]+)"', page)]
    assert shown[:2] == list(t["power_loss_mean_w"][:2]) and math.isnan(shown[2])  # failed


def test_maps_and_sensitivities_are_computed_from_the_table(tmp_path):
    """A made-up table with P ~ crown^2 E^0.5 and h ~ 1/crown: the page's elasticities are
    those exponents, and the maps are drawn."""
    from validation.sweep_report import write_report
    from validation.sweep_table import rows

    spec = parse_sweep_spec({"points": ["1000rpm-40C-part"], "axes": {
        "profile.crown_height_m": [5e-6, 1e-5, 2e-5], "ring.youngs_modulus_pa": [1.6e11,
                                                                                 2.03e11]}})
    records = {}
    for c in spec.cases:
        x, e = c.values["profile.crown_height_m"], c.values["ring.youngs_modulus_pa"]
        records[c.index] = {"status": "ok", "run_time_s": 0.0, "outputs": {
            "power_loss_mean_w": 10.0 * (x / 1e-5) ** 2 * (e / 2e11) ** 0.5,
            "power_loss_peak_w": 1.0, "h_min_min_m": 1e-6 * 1e-5 / x}}
    page = write_report(tmp_path, spec, rows(records, spec.cases, spec.axes)).read_text()
    got = [float(v) for v in re.findall(r'data-key="elasticity" data-value="([^"]+)"', page)]
    assert got == pytest.approx([2.0, -1.0, 0.5, 0.0], abs=1e-12)
    assert "Maps over profile.crown_height_m and ring.youngs_modulus_pa" in page
    assert (tmp_path / "figures" / "map_0.png").stat().st_size > 5000


@pytest.mark.slow   # two in-plane cycles, ~20 s
def test_elastic_cases_share_one_cached_basis_and_equal_simulate(tmp_path, capsys):
    spec = tmp_path / "spec.toml"
    spec.write_text('models = ["in-plane"]\npoints = ["1000rpm-40C-part"]\nstep_deg = 5\n'
                    '[axes]\n"profile.crown_height_m" = [5e-6, 1e-5]\n')
    out = tmp_path / "sweep"
    assert main(["sweep", str(spec), "--out", str(out), "--workers", "2", "--quiet"]) == 0
    assert len(list((out / "bases").glob("*.npz"))) == 1      # one ring: one basis
    case = tmp_path / "case.toml"
    case.write_text('name = "v12"\n[profile]\ncrown_height_m = 5e-6\n')
    capsys.readouterr()
    assert main(["simulate", "--case", str(case), "--model", "in-plane", "--point",
                 "1000rpm-40C-part", "--step-deg", "5", "--json", "--quiet"]) == 0
    sim = json.loads(capsys.readouterr().out)["summary"]
    t = read_table(out / "results.npz")
    assert list(t["basis"]) == ["analytic", "analytic"]
    for key in ("power_loss_mean_w", "power_loss_peak_w", "h_min_min_m"):
        assert t[key][0] == pytest.approx(sim[key], rel=1e-9, abs=0.0), key

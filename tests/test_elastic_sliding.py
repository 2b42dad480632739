"""Full model with per-station sliding speed on and off (ElasticOptions flag)."""

from __future__ import annotations

import numpy as np
import pytest

from analytic.modal import solve_modes
from analytic.ring import Ring
from tribology.elastic import ElasticOptions, run_elastic_cycle
from tribology.params import OPERATING_POINTS, Engine, GasModel, Liner, Lubricant, Roughness

RING = Ring()
ARGS = (RING, Engine(), GasModel(), Lubricant(), Roughness(), Liner(),
        OPERATING_POINTS["1000rpm-40C-part"])
COARSE = dict(model="full", step_deg=5.0, n_x=21)

#: Regression values (not physics): mean power and minimum film of this coarse full-model
#: cycle computed by a3722f6, before per-station speeds existed, with the numpy solvers.
#: Per-station speeds must give them to the last bit when the speeds agree.
BEFORE = {"power_loss_mean_w": 15.314558706238763, "h_min_m": 9.143553476668292e-07}


def _run(basis, **el):
    return run_elastic_cycle(*ARGS, basis=basis, elastic=ElasticOptions(n_stations=12, **el),
                             **COARSE)


def test_round_bore_per_station_speeds_give_the_results_before_them(monkeypatch):
    """Round bore: the stations' speeds agree to rounding (spread ~1e-15 m/s), so the
    stations stay one line at the mean and the default (per-station speeds on) gives the
    numbers of a3722f6 to the last bit (numpy solvers; the oval ring below, marked slow,
    checks the option off where the speeds do differ)."""
    monkeypatch.setenv("RINGDYN_KERNELS", "numpy")
    basis = solve_modes(RING, "both", 10)
    # a3722f6 had the sharp Coulomb sign(U) of the boundary friction (U_r = 0)
    res = _run(basis, boundary_friction_velocity_m_s=0.0)
    assert float(np.max(res.arrays["sliding_speed_spread_m_s"])) < 1e-12
    assert res.summary()["power_loss_mean_w"] == BEFORE["power_loss_mean_w"]
    assert float(np.min(res.arrays["h_min_m"])) == BEFORE["h_min_m"]
    # the default regularised law (U_r = 1 mm/s) acts only at the reversals: 4.4e-6
    regular = _run(basis).summary()["power_loss_mean_w"]
    assert 0.0 < abs(regular / BEFORE["power_loss_mean_w"] - 1.0) < 1e-5


#: Regression values of a3722f6 (numpy solvers) for the oval ring below: mean power and
#: minimum film with the station-mean U, which the option off must reproduce exactly.
OVAL_BEFORE = {"power_loss_mean_w": 15.31830503482204, "h_min_m": 9.114128717667783e-07}


@pytest.mark.slow
def test_oval_ring_per_station_speeds_change_the_film_a_little(monkeypatch):
    """An oval pressure pattern (a_2 = 0.05) excites the axial / twist modes unevenly, so
    U_j spreads by mm/s round the ring: the option off gives the results of a3722f6
    bit for bit; on, each station uses its own U_j and the cycle moves by a relative
    1e-7 .. 1e-4 (the spread against U ~ 10 m/s), never more."""
    monkeypatch.setenv("RINGDYN_KERNELS", "numpy")
    basis = solve_modes(RING, "both", 10)
    kw = dict(model="full", step_deg=2.0, n_x=21)
    runs = {flag: run_elastic_cycle(*ARGS, basis=basis, **kw, elastic=ElasticOptions(
        n_stations=8, pressure_pattern=(0.0, 0.05), per_station_sliding_speed=flag,
        boundary_friction_velocity_m_s=0.0))
        for flag in (False, True)}
    off, on = runs[False], runs[True]
    assert off.summary()["power_loss_mean_w"] == OVAL_BEFORE["power_loss_mean_w"]
    assert float(np.min(off.arrays["h_min_m"])) == OVAL_BEFORE["h_min_m"]
    assert float(np.max(on.arrays["sliding_speed_spread_m_s"])) > 1e-3
    for key in ("power_loss_mean_w",):
        rel = abs(on.summary()[key] / off.summary()[key] - 1.0)
        assert 1e-7 < rel < 1e-4

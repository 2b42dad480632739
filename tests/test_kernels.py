"""Compiled (numba) Reynolds kernels against the numpy path: same discrete solution."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from analytic.errors import InputError
from tribology.params import P_ATM_PA, Lubricant
from tribology.profile import FaceProfile
from tribology.reference import ring_face_film
from tribology.reynolds import (
    ConstantFluid,
    LubricantFluid,
    solve_balance,
    solve_reynolds,
    solve_reynolds_sor,
)

pytest.importorskip("numba")

B = 1.15e-3
ETA = 5e-3
HOT = LubricantFluid.from_lubricant(Lubricant(), 120.0, P_ATM_PA)


def _line(n, h_m=1e-6):
    x = np.linspace(-0.5 * B, 0.5 * B, n)
    return x, h_m + FaceProfile().evaluate(x, B)


def _both(h, hdot, **kw):
    a = solve_reynolds(h, hdot, backend="compiled", **kw)
    b = solve_reynolds(h, hdot, backend="numpy", **kw)
    assert a.info["backend"] == "compiled" and b.info["backend"] == "numpy"
    return a, b


def _close(a, b, rel):
    scale = np.max(np.abs(b.pressure_pa))
    assert np.max(np.abs(a.pressure_pa - b.pressure_pa)) <= rel * scale
    assert np.array_equal(a.cavitated, b.cavitated)
    np.testing.assert_allclose(a.load_per_length_n_m, b.load_per_length_n_m, rtol=rel)


CASES = [dict(u=10.0), dict(u=-10.0), dict(u=10.0, p_lo=1e5, p_up=5e6),
         dict(u=-6.0, p_up=3e6), dict(u=10.0, hdot=-1e-3), dict(u=3.0, h_m=0.3e-6)]


@pytest.mark.parametrize("case", CASES)
def test_closed_form_cases_same_solution_as_numpy(case):
    """The parabolic ring face of tests/test_reynolds.py: both paths solve the same
    discrete complementarity problem to its tolerance 1e-10, and both are within the
    closed form's discretisation error."""
    x, h = _line(200, case.get("h_m", 1e-6))
    kw = dict(dx_m=x[1] - x[0], sliding_speed_m_s=case["u"], p_lower_pa=case.get("p_lo", 0.0),
              p_upper_pa=case.get("p_up", 0.0), fluid=ConstantFluid(ETA),
              cavitation_pressure_pa=0.0)
    a, b = _both(h, case.get("hdot", 0.0), **kw)
    _close(a, b, 1e-9)
    assert a.residual <= 1e-10
    ref = ring_face_film(h_min_m=case.get("h_m", 1e-6), crown_m=10e-6, width_m=B,
                         sliding_speed_m_s=case["u"], viscosity_pa_s=ETA,
                         squeeze_velocity_m_s=case.get("hdot", 0.0),
                         p_lower_pa=case.get("p_lo", 0.0), p_upper_pa=case.get("p_up", 0.0))
    p_ref = ref.pressure(x)
    assert np.max(np.abs(a.pressure_pa[0] - p_ref)) <= 5e-3 * np.max(np.abs(p_ref))
    assert a.load_per_length_n_m[0] == pytest.approx(ref.load_per_length_n_m, rel=5e-3)


@pytest.mark.parametrize("cavitation", ["swift-stieber", "none", "gumbel"])
def test_rheology_lines_and_cavitation_models_match_numpy(cavitation):
    x, h = _line(150)
    w = 0.4e-6 * np.cos(2 * np.pi * np.arange(8) / 8)[:, None]
    kw = dict(dx_m=x[1] - x[0], sliding_speed_m_s=np.linspace(-6.0, 9.0, 8),
              p_lower_pa=0.0, p_upper_pa=2e6, fluid=HOT, cavitation=cavitation,
              dy_m=2 * math.pi * 0.0445 / 8, periodic_y=False, dhdot_dh_s_inv=5e3)
    a, b = _both(h[None, :] - w, -2e-4, **kw)
    _close(a, b, 1e-9)
    np.testing.assert_allclose(a.dload_dh_m, b.dload_dh_m, rtol=1e-8)


@pytest.mark.parametrize("periodic", [True, False])
def test_coupled_2d_and_warm_start_match_numpy(periodic):
    x, h = _line(200)
    ny = 16
    w = 0.5e-6 * np.cos(2 * np.pi * np.arange(ny) / ny)[:, None]
    kw = dict(dx_m=x[1] - x[0], sliding_speed_m_s=8.0, p_lower_pa=0.0, p_upper_pa=3e5,
              fluid=HOT, dy_m=2 * math.pi * 0.0445 / ny, periodic_y=periodic)
    a, b = _both(h[None, :] - w, -1e-4, **kw)
    _close(a, b, 1e-9)
    assert a.info["linear_iterations"] > 0           # the y-coupling was relaxed
    c, d = _both(1.02 * h[None, :] - w, -1e-4, p_init=b.pressure_pa, **kw)
    _close(c, d, 1e-9)
    assert c.iterations == d.iterations


def test_numpy_path_is_used_where_the_kernels_do_not_apply():
    class Doubled:                                  # a user fluid: no compiled rheology
        def properties(self, p):
            z = np.zeros(np.shape(p))
            return np.full(np.shape(p), 850.0), z, np.full(np.shape(p), 2 * ETA), z

    x, h = _line(60)
    kw = dict(dx_m=x[1] - x[0], sliding_speed_m_s=5.0, p_lower_pa=0.0, p_upper_pa=0.0)
    s = solve_reynolds(h, 0.0, fluid=Doubled(), backend="compiled", **kw)
    assert s.info["backend"] == "numpy"
    ref = solve_reynolds(h, 0.0, fluid=ConstantFluid(2 * ETA), backend="compiled", **kw)
    _close(s, ref, 1e-9)
    two = solve_reynolds(np.tile(h, (4, 1)), 0.0, fluid=HOT, dy_m=1e-3,
                         linear_solver="direct", backend="auto", **kw)
    assert two.info["backend"] == "numpy"


def test_compiled_sor_takes_the_numpy_sweeps():
    """Same eq. (36) update, eq. (37) stop and red-black order: the same sweep count and
    iterates to rounding (1-D and a closed-ends 2-D film)."""
    x, h = _line(80)
    for hh, extra in ((h, {}), (h[None, :] + 0.2e-6 * np.arange(6)[:, None],
                                dict(dy_m=4e-3, periodic_y=False))):
        kw = dict(dx_m=x[1] - x[0], sliding_speed_m_s=10.0, p_lower_pa=0.0, p_upper_pa=3e5,
                  fluid=HOT, **extra)
        a = solve_reynolds_sor(hh, -1e-4, backend="compiled", **kw)
        b = solve_reynolds_sor(hh, -1e-4, **kw)
        assert a.iterations == b.iterations and a.converged and b.converged
        assert np.max(np.abs(a.pressure_pa - b.pressure_pa)) <= 1e-10 * b.pressure_pa.max()
        assert abs(a.residual - b.residual) <= 1e-9    # p to 1e-10: L(p)/c to ~1e-10


def test_balance_compiled_equals_numpy():
    x, h = _line(120)
    kw = dict(target_load_n_m=3000.0, h_m_guess_m=1e-6, dx_m=x[1] - x[0],
              sliding_speed_m_s=7.0, p_lower_pa=0.0, p_upper_pa=1e6, fluid=HOT,
              h_m_prev_m=1.05e-6, dt_s=1e-4)
    a = solve_balance(h - 1e-6, backend="compiled", **kw)
    b = solve_balance(h - 1e-6, backend="numpy", **kw)
    assert a.h_m_m == pytest.approx(b.h_m_m, rel=1e-9)
    assert np.max(np.abs(a.reynolds.pressure_pa - b.reynolds.pressure_pa)) \
        <= 1e-9 * b.reynolds.pressure_pa.max()


def test_bad_backend_is_refused(monkeypatch):
    x, h = _line(40)
    kw = dict(dx_m=x[1] - x[0], sliding_speed_m_s=5.0, p_lower_pa=0.0, p_upper_pa=0.0,
              fluid=HOT)
    with pytest.raises(InputError, match="backend"):
        solve_reynolds(h, 0.0, backend="fortran", **kw)
    with pytest.raises(InputError, match="backend"):
        solve_reynolds_sor(h, 0.0, backend="fortran", **kw)
    monkeypatch.setenv("RINGDYN_KERNELS", "gpu")
    with pytest.raises(InputError, match="RINGDYN_KERNELS"):
        solve_reynolds(h, 0.0, **kw)


def test_whole_rigid_cycle_compiled_equals_numpy(monkeypatch):
    """A whole rigid cycle (balance, sensitivities, cold and warm starts) with the kernels
    and without: mean power and minimum film to 1e-9 (the balance's load tolerance)."""
    from analytic.ring import Ring
    from tribology.cycle import run_cycle
    from tribology.params import OPERATING_POINTS, Engine, GasModel, Liner, Roughness

    args = (Ring(), Engine(), GasModel(), Lubricant(), Roughness(), Liner(),
            OPERATING_POINTS["1500rpm-120C-full"])
    out = {}
    for backend in ("compiled", "numpy"):
        monkeypatch.setenv("RINGDYN_KERNELS", backend)
        out[backend] = run_cycle(*args, step_deg=4.0, n_x=61)
    a, b = out["compiled"], out["numpy"]
    for key in ("power_loss_mean_w", "h_min_min_m"):
        assert a.summary()[key] == pytest.approx(b.summary()[key], rel=1e-9)
    np.testing.assert_allclose(a.arrays["h_min_m"], b.arrays["h_min_m"], rtol=1e-8)


def test_cli_import_path_does_not_import_numba():
    code = ("import sys, validation.cli, tribology.reynolds, tribology.cycle; "
            "print('numba' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"

"""The convex first pass: its reparametrisation is exact on the quasi-static model."""

from __future__ import annotations

import numpy as np
import pytest

from workbench.damper import reference_design, simulate
from workbench.excitation import sampled
from workbench.identification import (
    BenchTest,
    apply_parameters,
    calibration_parameters,
    convex_first_pass,
    synthetic_bench_tests,
)
from workbench.identification.convex import SOLVER, noise_level

REF = reference_design()
G_REF = float(REF.params["Ce"][0] * REF.params["Cw"][0])
TRUTH = {"f_c": 80.0, "Cd1": 0.68, "valve_gain": 1.3 * G_REF}


def _quasi_static_tests(truth, velocity_amplitudes=(0.05, 0.1, 0.2)):
    """Noise-free bench records of the quasi-static model (the first pass's own model)."""
    design = apply_parameters(REF, list(truth), np.array([list(truth.values())]))
    shapes = synthetic_bench_tests(truth, velocity_amplitudes=velocity_amplitudes, noise_fraction=0.0,
                                   cycles=1, max_step=2e-3)
    out = []
    for t in shapes:
        v = t.velocity
        F = simulate(design, sampled(t.t, t.x, v), "quasi_static").force[0]
        out.append(BenchTest(t.test_id, t.t, t.x, None, F, t.lines))
    return out


@pytest.fixture(scope="module")
def qs_tests():
    return _quasi_static_tests(TRUTH)


def test_first_pass_is_exact_on_quasi_static_data(qs_tests):
    """On noise-free quasi-static data the plain reparametrisation (no storage correction) is
    exact up to the known corrections (density, leakage at P from the force, iterated on f_c):
    measured ~1e-5 relative; tolerance 1e-3."""
    params = calibration_parameters(REF, ["f_c", "Cd1", "valve_gain"])
    res = convex_first_pass(REF, qs_tests, [t.velocity for t in qs_tests], params, storage_correction=False)
    assert all(res.estimated.values())
    for name, true in TRUTH.items():
        assert res.values[name] == pytest.approx(true, rel=1e-3), name
    assert set(res.stages["solver"]) == {SOLVER} == {"CLARABEL"}
    assert set(res.stages["status"]) == {"optimal"}
    assert list(res.stages["stage"].unique()) == ["1 extension", "2 compression"]


def test_first_pass_respects_bounds(qs_tests):
    """Cd1 bounded above by 0.6 (below the true 0.68): the estimate sits on the bound."""
    params = calibration_parameters(REF, {"f_c": {}, "Cd1": {"initial": 0.55, "upper": 0.6}})
    res = convex_first_pass(REF, qs_tests, [t.velocity for t in qs_tests], params, storage_correction=False)
    assert res.values["Cd1"] == pytest.approx(0.6, rel=1e-6)
    assert res.values["f_c"] >= 0.0


def test_first_pass_cd2_carries_the_product_when_alone(qs_tests):
    """Only Cd2 requested: K = Cd2*G is fitted and given to Cd2 at the reference G."""
    design = apply_parameters(REF, ["f_c", "Cd1"], np.array([[80.0, 0.68]]))
    truth = {"f_c": 80.0, "Cd1": 0.68, "Cd2": 0.61 * 1.3}
    tests = _quasi_static_tests(truth, velocity_amplitudes=(0.05, 0.1))
    res = convex_first_pass(design, tests, [t.velocity for t in tests], calibration_parameters(design, ["Cd2"]),
                            storage_correction=False)
    assert res.values["Cd2"] == pytest.approx(0.61 * 1.3, rel=1e-3)


def test_first_pass_close_on_dynamic_data_with_the_storage_correction():
    """Noise-free data of the dynamic model: the storage correction (V kappa dP/dt from a
    smoothed derivative of the force) brings the quasi-static first pass within a few per cent
    (measured: f_c -5 %, Cd1 +0.1 %, G -4 %; tolerances 15 %, 1 %, 15 %); without it f_c is off
    by a factor ~6, which is why the dynamic refinement exists."""
    tests = synthetic_bench_tests(TRUTH, noise_fraction=0.0, max_step=1e-4)
    params = calibration_parameters(REF, ["f_c", "Cd1", "valve_gain"])
    vel = [t.velocity for t in tests]
    res = convex_first_pass(REF, tests, vel, params)
    assert res.values["f_c"] == pytest.approx(TRUTH["f_c"], rel=0.15)
    assert res.values["Cd1"] == pytest.approx(TRUTH["Cd1"], rel=0.01)
    assert res.values["valve_gain"] == pytest.approx(TRUTH["valve_gain"], rel=0.15)
    plain = convex_first_pass(REF, tests, vel, params, storage_correction=False)
    assert abs(plain.values["f_c"] / TRUTH["f_c"] - 1) > 0.5


def test_noise_level_of_white_noise_on_a_smooth_signal():
    """The second-difference MAD estimator: within 5 % for 4000 samples (its sampling error is ~2 %)."""
    rng = np.random.default_rng(3)
    t = np.linspace(0, 3, 4000)
    f = 300 * np.sin(2 * np.pi * 0.3 * t) + rng.normal(0, 40.0, t.size)
    assert noise_level(f) == pytest.approx(40.0, rel=0.05)

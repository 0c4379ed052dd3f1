"""Calibration on synthetic bench data: recovery within the intervals, and ill-posed requests."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from workbench.damper import reference_design
from workbench.errors import InputError
from workbench.identification import (
    VALVE_GAIN,
    BenchTest,
    bench_test,
    calibrate,
    calibration_parameters,
    read_bench_csv,
    synthetic_bench_tests,
)

REF = reference_design()
G_REF = float(REF.params["Ce"][0] * REF.params["Cw"][0])
# What the calibration is not told: it starts from the reference (f_c 50 N, Cd1 0.72, G_ref).
TRUTH = {"f_c": 80.0, "Cd1": 0.68, VALVE_GAIN: 1.3 * G_REF}
# 2e-4 s between the 2 ms samples: the discretisation bias of the fit is < 0.03 standard errors
# against data made on a 2e-5 s grid (checked at 5e-5, 1e-4 and 2e-4 s), and it halves the time.
STEP = 2e-4


SHIPPED = Path(__file__).resolve().parents[2] / "studies" / "data" / "j6h36_bench_synthetic.csv"


@pytest.fixture(scope="module")
def bench():
    """Three sinusoids (0.05, 0.1, 0.2 m/s), 2 cycles at 500 Hz, noise 1 % of each peak, seeded
    (a different seed from the shipped file's)."""
    return synthetic_bench_tests(TRUTH, seed=7)


@pytest.fixture(scope="module")
def fit():
    """The shipped synthetic file (made with TRUTH, seed 20240603), read as a bench file."""
    return calibrate(REF, read_bench_csv(SHIPPED), ["f_c", "Cd1", VALVE_GAIN], max_step=STEP)


def test_recovers_the_true_parameters_within_their_intervals(fit):
    """95 % intervals on the shipped data contain the truth (they are calibrated: over 20 other
    seeds the standardised errors had standard deviations 0.8-1.2 and means within 0.25)."""
    est = fit.estimates.set_index("parameter")
    assert list(est["status"]) == ["identified"] * 3
    for name, true in TRUTH.items():
        row = est.loc[name]
        assert row["ci_low"] <= true <= row["ci_high"], (name, true, row["ci_low"], row["ci_high"])
    # and the intervals are informative: Cd1 to < 0.2 %, f_c and G to < 5 % (95 %; measured 0.07 %,
    # 1.2 %, 1.4 %). The short strokes at 0.1-0.2 m/s carry the compression plateau well above their
    # noise: with the earlier file (0.05/0.1/0.2 m/s full strokes, up to 99 kN, noise sd up to 1 kN)
    # G came to +-20 % and f_c to +-5.5 %.
    assert est.loc["Cd1", "relative_ci"] < 2e-3
    assert est.loc["f_c", "relative_ci"] < 0.05
    assert est.loc[VALVE_GAIN, "relative_ci"] < 0.05
    # the residuals are the noise: per-test RMS within 10 % of the 1 % noise level
    for _, row in fit.tests.iterrows():
        assert row["rms_fitted_N"] == pytest.approx(0.01 * row["peak_force_N"], rel=0.1)
    assert fit.optimizer["residual_variance"] == pytest.approx(1.0, abs=0.05)


def test_recovery_on_another_seed_at_99_percent(bench):
    """An independent noise draw (seed 7): the truth inside the 99 % intervals (at 95 % one of
    three parameters misses by chance ~14 % of the time; this seed's f_c lies 2.0 standard errors
    off)."""
    res = calibrate(REF, bench, ["f_c", "Cd1", VALVE_GAIN], max_step=STEP, confidence=0.99)
    est = res.estimates.set_index("parameter")
    for name, true in TRUTH.items():
        assert est.loc[name, "ci_low"] <= true <= est.loc[name, "ci_high"], name


def test_refinement_improves_on_the_first_pass_and_start(fit):
    t = fit.tests
    assert (t["rms_fitted_N"] < t["rms_initial_N"]).all()
    assert (t["rms_fitted_N"] < t["rms_first_pass_dynamic_N"]).all()
    assert (t["rms_fitted_N"] < t["rms_first_pass_quasi_static_N"]).all()
    stages = fit.convex.stages
    assert set(stages["solver"]) == {"CLARABEL"} and set(stages["status"]) <= {"optimal", "optimal_inaccurate"}
    assert fit.optimizer["function_evaluations"] >= 1 and fit.optimizer["status"] > 0  # least_squares converged
    assert np.isfinite(fit.fitted["force_fitted_N"]).all()
    assert fit.design.params["f_c"][0] == pytest.approx(fit.values["f_c"])
    assert fit.design.params["Ce"][0] * fit.design.params["Cw"][0] == pytest.approx(fit.values[VALVE_GAIN])


def test_refinement_starts_from_the_better_of_first_pass_and_start(fit):
    """On the shipped data the first-pass values, simulated with the refinement's (dynamic)
    model, fit better than the starting values (weighted cost and per-test RMS), so the
    refinement starts there; in the quasi-static model they fit worse than the starting values
    in the dynamic one (the quasi-static force jumps where the last hole closes)."""
    c = fit.start_choice
    assert c["cost_first_pass"] < c["cost_initial"] and c["start"] == "first pass"
    t = fit.tests
    assert (t["rms_first_pass_dynamic_N"] < t["rms_initial_N"]).all()
    assert (t["rms_first_pass_quasi_static_N"] > t["rms_initial_N"]).all()


def test_a_worse_first_pass_is_not_used(bench):
    """Started at the true values, nothing beats the start: the (biased) first pass costs more in
    the dynamic model, so the refinement starts from the starting values and says so."""
    specs = {name: {"initial": value} for name, value in TRUTH.items()}
    res = calibrate(REF, bench[:1], specs, max_step=STEP, max_nfev=2)
    c = res.start_choice
    assert c["cost_first_pass"] > c["cost_initial"]
    assert c["start"] == "starting values"
    assert any("fit worse than the starting values" in m for m in res.messages)


def test_extension_only_data_flag_the_valve_gain_unidentifiable(bench):
    """Only the extension strokes recorded (each a separate segment): the shim-stack valve never
    acts, its Jacobian column is zero, and the valve gain is held, not fitted; f_c and Cd1 are
    still recovered (99 % intervals, as above)."""
    ext = []
    for t in bench:
        m = t.velocity > 0
        ext.append(BenchTest(t.test_id, t.t[m], t.x[m], None, t.force[m], t.lines[m]))
    res = calibrate(REF, ext, ["f_c", "Cd1", VALVE_GAIN], max_step=STEP, confidence=0.99)
    est = res.estimates.set_index("parameter")
    assert est.loc[VALVE_GAIN, "status"] == "unidentifiable"
    assert "does not depend on it" in est.loc[VALVE_GAIN, "reason"]
    assert est.loc[VALVE_GAIN, "estimate"] == G_REF  # held at its starting value
    assert np.isnan(est.loc[VALVE_GAIN, "ci_low"])
    assert any("valve_gain: unidentifiable" in m for m in res.messages)
    for name in ("f_c", "Cd1"):
        assert est.loc[name, "status"] == "identified"
        assert est.loc[name, "ci_low"] <= TRUTH[name] <= est.loc[name, "ci_high"]


def test_cd2_and_valve_gain_together_are_flagged_collinear(bench):
    """Only Cd2*G enters the model: the columns are parallel (smallest normalised singular value
    ~1e-9, threshold 1e-6); Cd2 (listed first) is held at 0.61 and G carries the product."""
    res = calibrate(REF, bench, ["f_c", "Cd1", "Cd2", VALVE_GAIN], max_step=STEP)
    est = res.estimates.set_index("parameter")
    assert est.loc["Cd2", "status"] == "unidentifiable"
    assert "collinear with valve_gain" in est.loc["Cd2", "reason"]
    assert est.loc["Cd2", "estimate"] == pytest.approx(0.61)
    assert est.loc[VALVE_GAIN, "status"] == "identified"
    assert est.loc[VALVE_GAIN, "ci_low"] <= TRUTH[VALVE_GAIN] <= est.loc[VALVE_GAIN, "ci_high"]
    start = res.identifiability[res.identifiability["where"] == "start"]
    assert start["singular_value_relative"].min() < 1e-7


def test_parameters_with_wide_intervals_are_held_not_fitted(bench):
    """From the slowest test alone, the rod-guide clearance delta2 (it acts only through the
    leakage) has a 95 % interval of ~+/-37 %, the valve gain ~+/-27 %. With a 20 % threshold
    both are reported unidentifiable, the worst first, each held at its starting value and the
    rest refitted without it; f_c and Cd1 stay identified."""
    res = calibrate(REF, bench[:1], ["f_c", "Cd1", VALVE_GAIN, "delta2"], max_step=STEP,
                    max_relative_ci=0.2)
    est = res.estimates.set_index("parameter")
    assert list(est["status"]) == ["identified", "identified", "unidentifiable", "unidentifiable"]
    assert "exceeds max_relative_ci = 20%" in est.loc["delta2", "reason"]
    assert est.loc["delta2", "estimate"] == pytest.approx(float(REF.params["delta2"][0]))
    assert est.loc[VALVE_GAIN, "estimate"] == pytest.approx(G_REF)
    flagged = [m.split(":")[0] for m in res.messages if "practically" in m]
    assert flagged == ["delta2", VALVE_GAIN]


def test_bad_requests_are_refused():
    with pytest.raises(InputError, match="did you mean .*'Cd1'"):
        calibration_parameters(REF, ["Cd3"])
    with pytest.raises(InputError, match="valve_gain.*not both"):
        calibration_parameters(REF, [VALVE_GAIN, "Ce"])
    with pytest.raises(InputError, match="within .0, 1."):
        calibration_parameters(REF, {"Cd1": {"upper": 1.5}})
    with pytest.raises(InputError, match="within its bounds"):
        calibration_parameters(REF, {"f_c": {"initial": -5.0}})
    with pytest.raises(InputError, match="weighting"):
        calibrate(REF, [], ["f_c"], weighting="robust")


def test_displacement_velocity_records_and_the_bootstrap(bench):
    """A record of (x, v, F) without time: the time is rebuilt (to < 1e-4 s here) and the dynamic
    refinement still recovers the truth (99 % intervals). A residual bootstrap (6 refits, seeded)
    gives standard deviations of the order of the Jacobian's (within a factor 3: 6 refits
    estimate a standard deviation to ~+/-30 %)."""
    xv = [bench_test(None, t.x, t.force, v=t.velocity, test_id=t.test_id) for t in bench[:1]]
    assert all(t.time_source == "rebuilt from x and v" for t in xv)
    assert max(np.max(np.abs(a.t - b.t)) for a, b in zip(xv, bench[:1])) < 1e-4
    res = calibrate(REF, xv, ["f_c", "Cd1", VALVE_GAIN], max_step=STEP, confidence=0.99,
                    bootstrap=6, seed=3)
    est = res.estimates.set_index("parameter")
    for name, true in TRUTH.items():
        assert est.loc[name, "ci_low"] <= true <= est.loc[name, "ci_high"], name
        ratio = est.loc[name, "bootstrap_std"] / est.loc[name, "std_error"]
        assert 1 / 3 < ratio < 3, (name, ratio)
        assert est.loc[name, "bootstrap_ci_low"] < est.loc[name, "bootstrap_ci_high"]

"""Model-form checks of a calibration: residual diagnostics, HAC and block-bootstrap intervals,
leave-one-test-out, several model forms ranked, signed intervals (on data of a known form)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from workbench import studies
from workbench.damper import reference_design
from workbench.identification import (
    assess_model_forms,
    calibrate,
    hac_covariance,
    interval_marks,
    residual_diagnostics,
    synthetic_bench_tests,
    write_bench_csv,
)
from workbench.studies.calibrate import Config

REF = reference_design()
TRUTH = {"f_c": 65.0, "Cd1": 0.70}
STEP = 2e-4  # simulation step of the fits (the data are made on 2e-5 s)
FORMS = ["dynamic", "dynamic_single_pressure"]
# Short strokes (+-12 mm, one cycle) at 0.1 and 0.2 m/s, noise 0.2 % of each peak: the two forms'
# difference (the check valves' pressure drop in compression, ~5-15 N) stands 2x above the noise.
PROGRAMME = {"velocity_amplitudes": (0.1, 0.2), "amplitude": 12e-3, "cycles": 1, "noise_fraction": 0.002}


def _data(solver, seed=1):
    return synthetic_bench_tests(TRUTH, solver=solver, seed=seed, **PROGRAMME)


@pytest.fixture(scope="module")
def single_pressure_data():
    return _data("dynamic_single_pressure")


@pytest.fixture(scope="module")
def both_on_single_pressure(single_pressure_data):
    return assess_model_forms(REF, single_pressure_data, list(TRUTH), FORMS, max_step=STEP)


# --- the checks on arrays (no simulation) ------------------------------------------------------
def _frame(e, x, v):
    return pd.DataFrame({"test_id": "t", "x_m": x, "v_m_s": v, "residual_N": e})


def test_white_residuals_pass_and_a_loop_error_is_found_where_it_is():
    """Independent noise: not structured (p-values not small). The same noise plus a smooth error
    of 0.5 x the noise in compression only: structured, in section d-e-a, its size recovered."""
    rng = np.random.default_rng(0)
    t = np.linspace(0, 4, 4000)
    x, v = -0.012 * np.cos(2 * np.pi * t), 0.012 * 2 * np.pi * np.sin(2 * np.pi * t)
    noise = rng.normal(0, 10.0, t.size)
    d = residual_diagnostics(_frame(noise, x, v), {"t": 10.0}, 0.0, 0.01).iloc[0]
    assert not d["structured"] and d["rms_over_noise"] == pytest.approx(1.0, abs=0.05)
    assert abs(d["lag1_autocorrelation"]) < 3 / np.sqrt(t.size) and d["durbin_watson"] == pytest.approx(2, abs=0.1)
    bump = np.where(v < 0, 5.0 * np.sin(np.pi * (x + 0.012) / 0.024) ** 2, 0.0)
    d = residual_diagnostics(_frame(noise + bump, x, v), {"t": 10.0}, 0.0, 0.01).iloc[0]
    assert d["structured"] and d["section"] == "d-e-a" and d["section_share"] > 0.9
    true_rms = np.sqrt(np.mean(bump**2))
    assert d["structured_rms_N"] == pytest.approx(true_rms, rel=0.25)


def test_hac_equals_the_jacobian_covariance_on_white_residuals_and_grows_with_correlation():
    """Regression on a line: white residuals give the OLS covariance (within sampling, 15 %);
    AR(1) residuals with phi = 0.8 give ~sqrt((1+phi)/(1-phi)) = 3x the standard error of the mean
    (the Newey-West lag truncates the tail: at least 2x)."""
    rng = np.random.default_rng(1)
    n = 3000
    J = np.column_stack([np.ones(n), np.linspace(-1, 1, n)])
    groups = np.zeros(n, dtype=int)
    r = rng.normal(0, 1, n)
    ols = np.linalg.inv(J.T @ J) * (r @ r) / (n - 2)
    np.testing.assert_allclose(np.sqrt(np.diag(hac_covariance(J, r, groups))), np.sqrt(np.diag(ols)), rtol=0.15)
    ar = np.empty(n)
    ar[0] = r[0]
    for k in range(1, n):
        ar[k] = 0.8 * ar[k - 1] + np.sqrt(1 - 0.64) * r[k]
    ols = np.linalg.inv(J.T @ J) * (ar @ ar) / (n - 2)
    ratio = np.sqrt(hac_covariance(J, ar, groups)[0, 0] / ols[0, 0])
    assert 2.0 < ratio < 3.3


# --- data of one form, fitted with another ------------------------------------------------------
def test_mismatched_form_is_flagged_and_the_comparison_recovers(both_on_single_pressure):
    """Single-pressure data fitted with the two-chamber model: the residuals are structured in
    compression (d-e-a), its intervals are widened (HAC) yet exclude the true f_c: a bias the form
    puts into every test alike is in no residual-based interval. Fitting both forms, the generating
    one ranks first by held-out error and AIC, fits within the noise, the other is not supported,
    and the signed intervals cover the truth of both shared parameters."""
    a = both_on_single_pressure
    wrong = next(f for f in a.forms if f.solver == "dynamic")
    assert not wrong.fits_within_noise
    assert set(wrong.diagnostics["section"][wrong.diagnostics["structured"]]) == {"d-e-a"}
    est = wrong.result.estimates.set_index("parameter")
    assert (est["hac_std_error"] > 1.5 * est["std_error"]).all()
    assert not est.loc["f_c", "hac_ci_low"] <= TRUTH["f_c"] <= est.loc["f_c", "hac_ci_high"]
    assert (wrong.loo["prediction_over_noise"] > 3).all()  # and it predicts held-out tests badly

    assert list(a.ranking["solver"]) == ["dynamic_single_pressure", "dynamic"]
    assert a.ranking.iloc[1]["delta_aic"] > 100 and not a.ranking.iloc[1]["supported"]
    assert a.best.fits_within_noise
    signed = a.signed.set_index("parameter")
    assert set(signed["basis"]) == {"Jacobian"}
    for name, true in TRUTH.items():
        assert signed.loc[name, "ci_low"] <= true <= signed.loc[name, "ci_high"], name


def test_the_comparison_ranks_the_generating_form_first_on_two_chamber_data():
    a = assess_model_forms(REF, _data("dynamic"), list(TRUTH), FORMS[::-1], max_step=STEP)
    assert list(a.ranking["solver"]) == ["dynamic", "dynamic_single_pressure"]
    assert a.ranking.iloc[1]["delta_aic"] > 100 and a.ranking.iloc[1]["heldout_score"] > 5
    assert a.best.fits_within_noise and not a.forms[1].fits_within_noise
    signed = a.signed.set_index("parameter")
    for name, true in TRUTH.items():
        assert signed.loc[name, "ci_low"] <= true <= signed.loc[name, "ci_high"], name


# --- defaults that tell the truth: an interval that misses the true value is marked -----------------
DEFAULT_FORMS = Config.model_fields["solver"].default_factory()


def _with_viscous_friction(tests, c=300.0):
    """The two-chamber model's force plus a viscous seal friction c v [N s/m] that no fitted form has."""
    return [type(t)(t.test_id, t.t, t.x, None, t.force + c * t.velocity, t.lines, t.time_source, t.source)
            for t in tests]


@pytest.mark.parametrize("error", ["single-pressure data", "viscous seal friction"])
def test_with_the_default_settings_every_interval_that_misses_the_truth_is_marked(error, both_on_single_pressure):
    """Data from another model form, fitted as a new user's study does (the default model forms): every
    parameter whose signed interval misses the true value is marked in its row, with a reason and a next
    step. The viscous friction no form has puts the true f_c and Cd1 outside their intervals: both marked."""
    assert DEFAULT_FORMS == FORMS
    a = (both_on_single_pressure if error == "single-pressure data" else
         assess_model_forms(REF, _with_viscous_friction(_data("dynamic")), list(TRUTH), DEFAULT_FORMS, max_step=STEP))
    signed, marks = a.signed.set_index("parameter"), interval_marks(a).set_index("parameter")
    missed = [n for n, v in TRUTH.items() if not signed.loc[n, "ci_low"] <= v <= signed.loc[n, "ci_high"]]
    assert all(marks.loc[n, "marked"] and marks.loc[n, "reason"] and marks.loc[n, "next_step"] for n in missed), \
        (missed, marks)
    if error == "viscous seal friction":
        assert missed == list(TRUTH) and not a.best.fits_within_noise
        assert set(marks["mark"]) == {"model-form error: interval not supported"}
        assert "section d-e-a" in marks.loc["f_c", "reason"]
    else:  # the generating form is among the defaults: it fits, nothing is missed, nothing is marked
        assert not missed and not marks["marked"].any()


def _study(tmp_path, tests, solver, name):
    write_bench_csv(tests, tmp_path / f"{name}.csv", ["SYNTHETIC test data"])
    text = "\n".join([
        "kind: calibrate", f"name: {name}", "design: {base: J6H36-02-00}", f"data: {{path: {name}.csv}}",
        "parameters: {f_c: {}, Cd1: {}}", f"solver: {solver}", f"max_step_s: {STEP}",
        f"known_truth: {{f_c: {TRUTH['f_c']}, Cd1: {TRUTH['Cd1']}}}"])
    (tmp_path / f"{name}.yaml").write_text(text + "\n")
    return studies.run_study(tmp_path / f"{name}.yaml", tmp_path / name)


def test_report_of_a_mismatched_one_form_fit_says_so(tmp_path, single_pressure_data):
    """The report opens with the model-form verdict, names the section, says by how much the
    Jacobian intervals are optimistic, and says explicitly that its intervals cannot cover the
    form's bias (the true f_c is outside; the report says that too)."""
    out = _study(tmp_path, single_pressure_data, "dynamic", "one_form")
    text = (out / "report.md").read_text()
    verdict = text.split("**Verdict.**", 1)[1].split("\n", 1)[0]
    assert verdict.strip().startswith("Model-form error: the dynamic model's residuals are structured in section d-e-a")
    k = pd.read_csv(out / "intervals.csv")["optimism"].max()
    assert f"optimistic by ~{k:.2g}×" in verdict
    assert "cannot cover a bias the form puts into every test alike" in text
    rec = pd.read_csv(out / "recovery_against_known_truth.csv").set_index("parameter")
    assert not rec.loc["f_c", "true_inside_interval"]
    assert "The known true value of f_c lies outside its 95 % interval." in text
    # and the row of every estimate says so, in the table and the summary box, with the next step
    est = pd.read_csv(out / "estimates.csv").set_index("parameter")
    assert (est["caution"] == "model-form error: interval not supported").all()
    assert est["caution_next_step"].str.contains("solver: \\[dynamic, dynamic_single_pressure\\]").all()
    box = text.split("</div>", 1)[0]
    assert "| f_c (95 % interval) — model-form error: interval not supported |" in box
    assert "- **f_c** = " in text and "— **model-form error: interval not supported**" in text
    for name in ("residual_diagnostics.csv", "leave_one_out.csv", "residual_loop_means.png"):
        assert (out / name).exists(), name


@pytest.mark.slow
def test_the_issues_case_cannot_tell_the_forms_apart_and_the_signed_interval_spans_them():
    """1 % noise on full strokes at 0.06/0.12/0.18 m/s (peaks 14-83 kN): the form difference is
    ~3-5 % of the noise, so neither the residual checks nor the ranking can tell the forms apart
    (AIC a few units apart); f_c moves ~9 N between the forms, more than its half-width, and the
    signed interval spans both forms' intervals and holds the true 65 N whichever form ranks first."""
    tests = synthetic_bench_tests(TRUTH, solver="dynamic_single_pressure", velocity_amplitudes=(0.06, 0.12, 0.18),
                                  seed=1, noise_fraction=0.01)
    a = assess_model_forms(REF, tests, list(TRUTH), FORMS, max_step=STEP)
    assert a.ranking["supported"].all() and a.ranking["delta_aic"].max() < 10
    spread = a.spread.set_index("parameter")
    assert spread.loc["f_c", "moves_between_forms"]
    signed = a.signed.set_index("parameter")
    for name, true in TRUTH.items():
        assert signed.loc[name, "ci_low"] <= true <= signed.loc[name, "ci_high"], name
    assert "dynamic" in "".join(signed["widened_by"])
    marks = interval_marks(a).set_index("parameter")  # and its row says so
    assert marks.loc["f_c", "marked"] and "between the model forms" in marks.loc["f_c", "reason"]


# --- data of the fitted form: coverage ------------------------------------------------------------
@pytest.mark.slow
def test_own_form_data_fit_within_the_noise_and_keep_their_coverage():
    """20 noise seeds of one short test (+-12 mm at 0.1 m/s, one cycle, 1 % noise), fitted with its
    own form: the verdict is "fits within the noise" on (nearly) every seed (false-alarm rate <= 1 %
    by construction: at most 1 of 20), and the signed 95 % intervals hold the truth in 40 intervals
    (2 parameters x 20 seeds) but for at most 6 misses (binomial(40, 0.05): P(>= 7) = 0.3 %);
    the standardised errors have a standard deviation within 0.6-1.5."""
    misses, alarms, z = 0, 0, []
    for seed in range(20):
        tests = synthetic_bench_tests(TRUTH, velocity_amplitudes=(0.1,), amplitude=12e-3, cycles=1, seed=100 + seed)
        a = assess_model_forms(REF, tests, list(TRUTH), ["dynamic"], max_step=STEP)
        alarms += not a.best.fits_within_noise
        s = a.signed.set_index("parameter")
        for name, true in TRUTH.items():
            misses += not (s.loc[name, "ci_low"] <= true <= s.loc[name, "ci_high"])
            z.append((s.loc[name, "estimate"] - true) / s.loc[name, "std_error"])
    assert alarms <= 1
    assert misses <= 6, misses
    assert 0.6 < np.std(z, ddof=1) < 1.5, np.std(z, ddof=1)


def test_block_bootstrap_refits_are_seeded_and_as_wide_as_the_jacobian_on_white_noise():
    tests = synthetic_bench_tests(TRUTH, velocity_amplitudes=(0.1,), amplitude=12e-3, cycles=1, seed=5)
    res = calibrate(REF, tests, list(TRUTH), max_step=STEP, bootstrap=8, seed=2, bootstrap_block_s=0.02)
    again = calibrate(REF, tests, list(TRUTH), max_step=STEP, bootstrap=8, seed=2, bootstrap_block_s=0.02)
    assert res.optimizer["bootstrap_block_samples"] == [10]
    est = res.estimates.set_index("parameter")
    np.testing.assert_array_equal(est["bootstrap_std"], again.estimates.set_index("parameter")["bootstrap_std"])
    ratio = est["bootstrap_std"] / est["std_error"]
    assert ((ratio > 1 / 3) & (ratio < 3)).all(), ratio


SHIPPED = Path(__file__).resolve().parents[2] / "studies" / "j6h36_calibrate.yaml"


def test_shipped_study_lists_two_model_forms():
    _, cfg = studies.load_study(SHIPPED)
    assert cfg.solvers == FORMS

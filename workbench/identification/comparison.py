"""Calibration that stays honest when the model is not the truth: model-form checks.

:func:`assess_model_forms` calibrates the same parameters with each of several model forms
(``solvers``, e.g. ``["dynamic", "dynamic_single_pressure"]``) and, for each form:

1. **residual diagnostics** per test (:func:`workbench.identification.model_form.residual_diagnostics`):
   does the model fit within the noise, or are the residuals structured, and where in the loop;
2. **intervals** beside the Jacobian one: Newey-West (HAC) and, if asked, a block bootstrap
   (of the best-ranked form only: the others' would not be used);
3. **leave one test out**: refit on the other tests (from the full fit's estimates, the same
   parameters free) and predict the held-out test; its RMS prediction error against the
   record's noise is what an engineer needs before trusting the calibrated design at a
   velocity it was not fitted at. A refit whose estimate moves from the full fit's by more
   than ``z sqrt(se_loo^2 - se_full^2)`` (the spread a refit on fewer data has by chance, the
   Hausman comparison of nested estimates; ``z`` at ``flag_alpha`` over all comparisons) flags
   the parameter.

The forms are ranked by the held-out error (mean over the held-out tests of
``(RMS_pred / noise)^2``; by AIC when there is only one test) with AIC and BIC beside
(``-2 ln L = sum_k n_k ln(SSR_k / n_k)`` per test with its own noise variance, ``+ 2 p`` or
``+ p ln N``). A form whose AIC is ``>= AIC_REJECT`` above the best and whose held-out error is
worse is *rejected* by the data; the others are *supported*.

**The signed interval** of each parameter (the one the report and the calibrated design
carry): the best form's Jacobian interval when its residuals fit within the noise (then the
Jacobian interval is exact to first order and the others only add sampling noise); else the
widest of its HAC and block-bootstrap intervals. Then, because a model-form bias is the same in
every test and invisible to any interval computed from residuals, the interval is widened to
the union with the intervals of every *supported* form whose estimate lies outside it
(the spread between forms is part of the uncertainty), and to cover every leave-one-out
estimate that is flagged.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from scipy import stats

from workbench.damper import DamperDesigns
from workbench.errors import InputError
from workbench.identification.bench import BenchTest
from workbench.identification.calibration import CalibrationResult, _Problem, calibrate
from workbench.identification.convex import noise_level
from workbench.identification.model_form import residual_diagnostics
from workbench.identification.parameters import CalibrationParameter, calibration_parameters
from workbench.reports.display import number

__all__ = ["AIC_REJECT", "HELDOUT_MARK", "FormFit", "ModelFormAssessment", "assess_model_forms", "interval_marks"]

#: AIC difference above which a form with the worse held-out error counts as rejected.
AIC_REJECT = 10.0


@dataclass
class FormFit:
    """One model form's calibration and its checks.

    Attributes
    ----------
    solver : str
    result : CalibrationResult
    diagnostics : pandas.DataFrame
        Per test (:func:`workbench.identification.model_form.residual_diagnostics`).
    loo : pandas.DataFrame
        Per held-out test: rms_prediction_N, noise_N, prediction_over_noise, rms_fit_N (the
        full fit on that test), and per identified parameter ``<name>`` (the refit's value),
        ``<name>_moved`` (flagged). Empty with one test.
    criteria : dict
        aic, bic, heldout_score, log_likelihood_term, parameters (free), samples.
    """

    solver: str
    result: CalibrationResult
    diagnostics: pd.DataFrame
    loo: pd.DataFrame
    criteria: dict

    @property
    def fits_within_noise(self) -> bool:
        return not bool(self.diagnostics["structured"].any())


@dataclass
class ModelFormAssessment:
    """The model forms fitted, ranked, and the intervals signed.

    Attributes
    ----------
    forms : list of FormFit
        In rank order (the best first).
    ranking : pandas.DataFrame
        solver, rank, heldout_score, aic, delta_aic, bic, delta_bic, fits_within_noise, supported.
    spread : pandas.DataFrame
        Per parameter identified in the best form: its estimate in each form (columns named by
        solver), spread_all_forms and spread (largest minus smallest over every form and over the
        supported ones), half_width (of the
        best form's signed base interval), moves_between_forms, moved_loo (tests whose refit
        moved it), flagged.
    signed : pandas.DataFrame
        Per parameter of the best form: estimate, std_error, ci_low, ci_high, relative_ci,
        jacobian_low/high, hac_low/high, bootstrap_low/high (NaN if not run), basis (which
        interval is signed), widened_by (what widened it), optimism (signed over Jacobian
        half-width), status.
    notes : list of str
        What could not be done and why (e.g. no leave-one-out with one test).
    """

    forms: list
    ranking: pd.DataFrame
    spread: pd.DataFrame
    signed: pd.DataFrame
    notes: list = field(default_factory=list)

    @property
    def best(self) -> FormFit:
        return self.forms[0]


def _hole_bounds(design: DamperDesigns) -> tuple[float, float]:
    holes = design.inlet_positions[0]
    holes = holes[np.isfinite(holes)]
    return (float(holes.min()), float(holes.max())) if holes.size else (np.inf, np.inf)


def _predict(design, test: BenchTest, solver, max_step, skip_initial_s) -> tuple[np.ndarray, np.ndarray]:
    """Simulated and measured force [N] of ``design`` at one test's fitted samples."""
    problem = _Problem(design, [test], [], max_step, solver, skip_initial_s)
    F, ok = problem.forces([], np.zeros((1, 0)))
    return (F[0] if ok[0] else np.full(problem.n, np.nan)), problem.measured


def _criteria(res: CalibrationResult) -> dict:
    f = res.fitted
    n_total = len(f)
    term = 0.0
    for _, g in f.groupby("test_id", sort=False):
        term += len(g) * np.log(np.mean(g["residual_N"].to_numpy() ** 2))
    p = len(res.identified)
    return {"log_likelihood_term": term, "parameters": p, "samples": n_total,
            "aic": term + 2 * p, "bic": term + p * np.log(n_total)}


def _leave_one_out(res: CalibrationResult, tests, params, noise, options, flag_z) -> pd.DataFrame:
    """Refit without each test (from the full fit's estimates), predict it, flag moved estimates."""
    est = res.estimates.set_index("parameter")
    specs = {p.name: {"initial": res.values[p.name], "lower": p.lower, "upper": p.upper}
             for p in params if p.name in res.identified}
    rows = []
    for k, held in enumerate(tests):
        others = [t for i, t in enumerate(tests) if i != k]
        refit = calibrate(res.design, others, specs, **{**options, "bootstrap": 0, "first_pass": False})
        pred, meas = _predict(refit.design, held, options["solver"], options["max_step"], options["skip_initial_s"])
        row = {"test_id": held.test_id, "rms_prediction_N": float(np.sqrt(np.mean((pred - meas) ** 2))),
               "noise_N": noise[held.test_id],
               "rms_fit_N": float(res.tests.set_index("test_id").loc[held.test_id, "rms_fitted_N"])}
        row["prediction_over_noise"] = row["rms_prediction_N"] / row["noise_N"]
        r_est = refit.estimates.set_index("parameter")
        for name in specs:
            value, se_loo = float(r_est.loc[name, "estimate"]), float(r_est.loc[name, "std_error"])
            se = float(est.loc[name, "std_error"])
            spread = np.sqrt(max(se_loo**2 - se**2, 0.0)) if np.isfinite(se_loo) else np.inf
            row[name] = value
            row[f"{name}_moved"] = bool(abs(value - res.values[name]) > flag_z * max(spread, 1e-12 * abs(value)))
        rows.append(row)
    return pd.DataFrame(rows)


def _fit_form(design, tests, params, solver, options, noise, flag_alpha) -> FormFit:
    res = calibrate(design, tests, params, **{**options, "solver": solver})
    first, last = _hole_bounds(design)
    diag = residual_diagnostics(res.fitted, noise, first, last, alpha=flag_alpha)
    loo = pd.DataFrame()
    criteria = _criteria(res)
    if len(tests) > 1 and res.identified:
        m = len(tests) * len(res.identified)
        z = float(stats.norm.isf(flag_alpha / (2 * m)))
        loo = _leave_one_out(res, tests, params, noise, {**options, "solver": solver}, z)
        criteria["heldout_score"] = float(np.mean(loo["prediction_over_noise"] ** 2))
    else:
        criteria["heldout_score"] = np.nan
    return FormFit(solver, res, diag, loo, criteria)


def _rank(fits: list[FormFit]) -> tuple[list[FormFit], pd.DataFrame]:
    key = "heldout_score" if all(np.isfinite(f.criteria["heldout_score"]) for f in fits) else "aic"
    fits = sorted(fits, key=lambda f: (f.criteria[key], f.criteria["aic"]))
    aic0 = min(f.criteria["aic"] for f in fits)
    bic0 = min(f.criteria["bic"] for f in fits)
    rows = []
    for i, f in enumerate(fits):
        d_aic = f.criteria["aic"] - aic0
        worse_heldout = not (f.criteria["heldout_score"] <= fits[0].criteria["heldout_score"])  # NaN: worse
        rejected = i > 0 and d_aic >= AIC_REJECT and worse_heldout
        rows.append({"solver": f.solver, "rank": i + 1, "heldout_score": f.criteria["heldout_score"],
                     "aic": f.criteria["aic"], "delta_aic": d_aic, "bic": f.criteria["bic"],
                     "delta_bic": f.criteria["bic"] - bic0, "fits_within_noise": f.fits_within_noise,
                     "supported": not rejected, "ranked_by": key})
    return fits, pd.DataFrame(rows)


def _base_interval(best: FormFit, name: str) -> tuple[float, float, str]:
    e = best.result.estimates.set_index("parameter").loc[name]
    if best.fits_within_noise:
        return float(e["ci_low"]), float(e["ci_high"]), "Jacobian"
    options = [(float(e["hac_ci_low"]), float(e["hac_ci_high"]), "HAC (Newey-West)")]
    if "bootstrap_ci_low" in e.index and np.isfinite(e["bootstrap_ci_low"]):
        options.append((float(e["bootstrap_ci_low"]), float(e["bootstrap_ci_high"]), "block bootstrap"))
    return max(options, key=lambda o: o[1] - o[0])


def _sign(fits: list[FormFit], ranking: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame]:
    best = fits[0]
    supported = [f for f, ok in zip(fits, ranking["supported"]) if ok]
    est = best.result.estimates.set_index("parameter")
    spread_rows, signed_rows = [], []
    for name in est.index:
        e = est.loc[name]
        if e["status"] != "identified":
            signed_rows.append({"parameter": name, "unit": e["unit"], "estimate": e["estimate"], "std_error": np.nan,
                                "ci_low": np.nan, "ci_high": np.nan, "relative_ci": np.nan, "basis": "",
                                "widened_by": "", "optimism": np.nan, "status": e["status"]})
            continue
        low, high, basis = _base_interval(best, name)
        half = 0.5 * (high - low)
        values = {f.solver: float(f.result.values[name]) for f in fits}
        others = [f for f in supported[1:] if name in f.result.identified]
        moved_forms = [f for f in others if abs(values[f.solver] - e["estimate"]) > half]
        widened = []
        for f in moved_forms:
            o_low, o_high, _ = _base_interval(f, name)
            low, high = min(low, o_low, values[f.solver]), max(high, o_high, values[f.solver])
            widened.append(f"the {f.solver} form")
        loo = best.loo
        moved_loo = list(loo.loc[loo[f"{name}_moved"], "test_id"]) if len(loo) else []
        outside = [(t, float(v)) for t, v in zip(moved_loo, loo.loc[loo[f"{name}_moved"], name] if moved_loo else [])
                   if not low <= v <= high]
        if outside:
            low, high = min(low, *(v for _, v in outside)), max(high, *(v for _, v in outside))
            widened.append("the leave-one-out refit(s) without " + ", ".join(t for t, _ in outside))
        sup_vals = [values[f.solver] for f in supported if name in f.result.identified]
        all_vals = list(values.values())
        spread_rows.append({"parameter": name, "unit": e["unit"], **values,
                            "spread_all_forms": max(all_vals) - min(all_vals),
                            "spread": max(sup_vals) - min(sup_vals), "half_width": half,
                            "moves_between_forms": bool(moved_forms), "moved_loo": ", ".join(moved_loo),
                            "flagged": bool(moved_forms or moved_loo)})
        tq = (e["ci_high"] - e["estimate"]) / e["std_error"] if e["std_error"] > 0 else np.nan
        signed_half = max(high - e["estimate"], e["estimate"] - low)
        signed_rows.append({
            "parameter": name, "unit": e["unit"], "estimate": e["estimate"],
            "std_error": signed_half / tq if np.isfinite(tq) and tq > 0 else np.nan,
            "ci_low": low, "ci_high": high, "relative_ci": signed_half / abs(e["estimate"]),
            "jacobian_low": e["ci_low"], "jacobian_high": e["ci_high"], "hac_low": e["hac_ci_low"],
            "hac_high": e["hac_ci_high"], "bootstrap_low": e.get("bootstrap_ci_low", np.nan),
            "bootstrap_high": e.get("bootstrap_ci_high", np.nan), "basis": basis,
            "widened_by": "; ".join(widened), "optimism": signed_half / (e["ci_high"] - e["estimate"]),
            "status": "identified"})
    return pd.DataFrame(spread_rows), pd.DataFrame(signed_rows)


def _bootstrap_best(best: FormFit, tests, params, options) -> None:
    """Bootstrap refits of the best form only (the others' would not be used): a calibration
    started at its estimates (it stays there) with the bootstrap, merged into its estimates."""
    res = best.result
    if not res.identified:
        return
    specs = {p.name: {"initial": res.values[p.name], "lower": p.lower, "upper": p.upper}
             for p in params if p.name in res.identified}
    boot = calibrate(res.design, tests, specs, **{**options, "solver": best.solver, "first_pass": False})
    cols = ["bootstrap_ci_low", "bootstrap_ci_high", "bootstrap_std"]
    b = boot.estimates.set_index("parameter")[cols]
    res.estimates = res.estimates.drop(columns=[c for c in cols if c in res.estimates]).join(b, on="parameter")
    res.optimizer.update(bootstrap=boot.optimizer["bootstrap"],
                         bootstrap_block_samples=boot.optimizer["bootstrap_block_samples"])


def assess_model_forms(design: DamperDesigns, tests: list[BenchTest], parameters, solvers, *,
                       flag_alpha: float = 0.01, **options) -> ModelFormAssessment:
    """Calibrate with each model form, check each, rank them and sign the intervals.

    Parameters
    ----------
    design, tests, parameters
        As :func:`workbench.identification.calibrate`.
    solvers : sequence of str
        The model forms to fit (:func:`workbench.damper.simulate`'s solvers), at least one.
    flag_alpha : float
        Family-wise false-alarm rate of the residual checks and of the leave-one-out flags.
    **options
        Passed to :func:`workbench.identification.calibrate` (max_step, weighting, confidence,
        bootstrap, bootstrap_block_s, ...).

    Returns
    -------
    ModelFormAssessment
    """
    solvers = list(dict.fromkeys(solvers))
    if not solvers:
        raise InputError("name at least one model form (solver) to fit")
    if not (0.0 < flag_alpha < 1.0):
        raise InputError(f"`0 < flag_alpha < 1` must hold, got {flag_alpha=}")
    options = {"max_step": 1e-4, "skip_initial_s": 0.0, "confidence": 0.95, **options}
    if parameters and isinstance(next(iter(parameters)), CalibrationParameter):
        params = list(parameters)
    else:
        params = calibration_parameters(design, parameters)
    noise = {t.test_id: noise_level(t.force) for t in tests}
    fits = [_fit_form(design, tests, params, s, {**options, "bootstrap": 0}, noise, flag_alpha) for s in solvers]
    fits, ranking = _rank(fits)
    if options.get("bootstrap"):
        _bootstrap_best(fits[0], tests, params, options)
    spread, signed = _sign(fits, ranking)
    notes = [] if len(tests) > 1 else ["one bench test: no leave-one-out check (there is no other test to refit "
                                       "on); the forms are ranked by AIC"]
    return ModelFormAssessment(fits, ranking, spread, signed, notes)


#: A held-out test predicted worse than this many times its noise marks the estimates (the design is
#: not to be trusted at that velocity, and neither are intervals computed from the fitted tests alone).
HELDOUT_MARK = 2.0
_SECTION_WORDS = {"a-b": "extension with every inlet hole open", "b-c": "extension while the holes are covered",
                  "c-d": "extension past the last hole (cushion)", "d-e-a": "compression (valve plateau)"}


def interval_marks(assessment: ModelFormAssessment) -> pd.DataFrame:
    """Which estimates' intervals the residual checks cannot support, why, and what to do next.

    An identified parameter is marked when

    - the best form's residuals are structured (:attr:`FormFit.fits_within_noise` false): its interval
      (HAC or block bootstrap) allows for correlated residuals, not for a bias the form puts into every
      test alike, so it can exclude the true value however wide it is;
    - the estimate moves between the supported forms, or in a leave-one-out refit, by more than its
      half-width (the ``flagged`` rows of :attr:`ModelFormAssessment.spread`): it is a property of the
      model form as much as of the damper;
    - a held-out test is predicted worse than :data:`HELDOUT_MARK` times its noise.

    Parameters
    ----------
    assessment : ModelFormAssessment

    Returns
    -------
    pandas.DataFrame
        parameter, marked (bool), mark (a few words; "" if not marked), reason, next_step; one row per
        parameter of the best form (unidentifiable ones are never marked: they are held, not estimated).
    """
    best = assessment.best
    diag = best.diagnostics
    bad = diag[diag["structured"]]
    several = len(assessment.forms) > 1
    spread = assessment.spread.set_index("parameter") if len(assessment.spread) else pd.DataFrame()
    loo = best.loo
    worst = loo.loc[loo["prediction_over_noise"].idxmax()] if len(loo) else None
    rows = []
    for _, e in best.result.estimates.iterrows():
        name, reasons, steps = e["parameter"], [], []
        if e["status"] == "identified":
            if len(bad):
                sec = bad["section"].mode().iloc[0]
                reasons.append(f"the {best.solver} model's residuals are structured in section {sec} "
                               f"({_SECTION_WORDS.get(sec, sec)}) on test(s) {', '.join(bad['test_id'])}, up to "
                               f"{number(bad['structured_over_noise'].max(), 2)} x the noise: the interval allows for "
                               "correlated residuals but not for the bias the model form puts into every test alike, "
                               "so it may exclude the true value")
                steps.append(f"no form fitted matches section {sec}: review that part of the model (or fit only the "
                             "tests that do not reach it) before using this value"
                             if several else "fit the other model forms too (`solver: [dynamic, "
                             "dynamic_single_pressure]`) and see how far the estimate moves")
            if name in spread.index and spread.loc[name, "flagged"]:
                r = spread.loc[name]
                what = []
                scale = abs(float(e["estimate"])) or 1.0
                if r["moves_between_forms"]:
                    what.append(f"moves by {number(100 * r['spread'] / scale, 2)} % of its value between the model "
                                "forms")
                if r["moved_loo"]:
                    what.append(f"moves in the refit without {r['moved_loo']}")
                half = number(100 * r["half_width"] / scale, 2)
                reasons.append(" and ".join(what) + f", more than its half-width ({half} %): it depends on the model "
                               "form or on the tests fitted (the interval spans those estimates)")
                steps.append("add bench tests that tell the forms apart (other velocity amplitudes, the stroke "
                             "sections where the forms differ)")
            if worst is not None and worst["prediction_over_noise"] > HELDOUT_MARK:
                reasons.append(f"the held-out test {worst['test_id']} is predicted to "
                               f"{number(worst['prediction_over_noise'], 2)} x its noise (fitted without it)")
                steps.append(f"do not use the calibrated design beyond the fitted tests' velocities (the worst "
                             f"held-out test is {worst['test_id']})")
        marked = bool(reasons)
        rows.append({"parameter": name, "marked": marked,
                     "mark": ("model-form error: interval not supported" if len(bad) and marked else
                              "depends on the model form" if marked else ""),
                     "reason": "; ".join(reasons), "next_step": "; ".join(dict.fromkeys(steps))})
    return pd.DataFrame(rows, columns=["parameter", "marked", "mark", "reason", "next_step"])

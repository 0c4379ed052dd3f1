"""The ``calibrate`` report's model-form part: does the model fit, which interval is signed, how
well it predicts a test it was not fitted on, and which model form the data support.

Every number is formatted from the :class:`~workbench.identification.ModelFormAssessment`.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from workbench.identification import AIC_REJECT, SECTIONS
from workbench.reports import ReportWriter
from workbench.reports.display import number, quantity
from workbench.reports.figures import format_value
from workbench.reports.page import KeyNumber
from workbench.reports.plotting import pyplot
from workbench.studies.calibrate.result import Result

_SECTION_WORDS = {"a-b": "extension with every inlet hole open", "b-c": "extension while the holes are covered",
                  "c-d": "extension past the last hole (cushion)", "d-e-a": "compression (valve plateau)"}
_DIAG_SHOWN = {"test_id": "test", "rms_N": "residual RMS [N]", "noise_N": "noise [N]",
               "rms_over_noise": "RMS / noise", "lag1_autocorrelation": "lag-1 autocorr.",
               "durbin_watson": "Durbin-Watson", "p_runs": "runs p", "p_loop_bins": "loop-bin p",
               "structured_over_noise": "systematic / noise", "section": "section", "structured": "structured"}


def optimism(result: Result) -> float:
    """Largest ratio of a signed interval's half-width to the Jacobian one's (1 = not widened)."""
    s = result.assessment.signed
    return float(s["optimism"].max()) if s["optimism"].notna().any() else 1.0


def _where(diag: pd.DataFrame) -> str:
    bad = diag[diag["structured"]]
    return bad["section"].mode().iloc[0] if len(bad) else ""


def verdict(result: Result) -> str:
    """The model-form verdict, one or two sentences."""
    a = result.assessment
    best, diag = a.best, a.best.diagnostics
    lo, hi = diag["rms_over_noise"].min(), diag["rms_over_noise"].max()
    ratio = f"{number(lo, 2)}" + ("" if np.isclose(lo, hi, rtol=0.05) else f"–{number(hi, 2)}")
    if best.fits_within_noise:
        text = (f"The {best.solver} model fits within the noise: the residual RMS is {ratio} × the noise the records "
                "show, with no structure along the loop.")
    else:
        sec = _where(diag)
        bad = diag[diag["structured"]]
        text = (f"Model-form error: the {best.solver} model's residuals are structured in section {sec}, "
                f"{_SECTION_WORDS[sec]}, on test(s) {', '.join(bad['test_id'])} (systematic part up to "
                f"{number(bad['structured_over_noise'].max(), 2)} × the noise); the Jacobian intervals are optimistic "
                f"by ~{number(optimism(result), 2)}×.")
    if len(a.forms) > 1:
        text += " " + _comparison_sentence(result)
    return text


def _comparison_sentence(result: Result) -> str:
    r = result.assessment.ranking
    best, second = r.iloc[0], r.iloc[1]
    by = "held-out error" if best["ranked_by"] == "heldout_score" else "AIC"
    if not second["supported"]:
        return (f"Of the {len(r)} model forms fitted the data support {best['solver']} (ranked first by {by}; "
                f"{second['solver']} is {number(second['delta_aic'], 3)} higher in AIC).")
    return (f"The data cannot tell {best['solver']} from {second['solver']} (AIC {number(second['delta_aic'], 2)} "
            f"apart, below {number(AIC_REJECT)}); {best['solver']} ranks first by {by}, and the spread of the estimates "
            "between the forms is part of their intervals.")


def key_numbers(result: Result) -> list[KeyNumber]:
    a = result.assessment
    diag = a.best.diagnostics
    out = [KeyNumber("residual RMS over the records' noise, worst test", f"{number(diag['rms_over_noise'].max(), 3)}",
                     "≈ 1 if the model fits within the noise", not a.best.fits_within_noise,
                     "residual_diagnostics_best.csv")]
    loo = a.best.loo
    if len(loo):
        worst = loo.loc[loo["prediction_over_noise"].idxmax()]
        out.append(KeyNumber(f"prediction error on a held-out test, worst ({worst['test_id']})",
                             f"{quantity(worst['rms_prediction_N'], 'N')} ({number(worst['prediction_over_noise'], 3)}"
                             " × its noise)", "≈ 1 × the noise", bool(worst["prediction_over_noise"] > 1.5),
                             "leave_one_out.csv"))
    k = optimism(result)
    if k > 1.0 + 1e-9:
        out.append(KeyNumber("signed interval over the Jacobian one, widest", f"{number(k, 3)}×",
                             "1× if the model fits and the forms agree", True, "intervals.csv"))
    return out


def outside(result: Result) -> list[str]:
    """Every model-form warning, one sentence each."""
    a = result.assessment
    lines = [] if a.best.fits_within_noise else [verdict(result).split(" (systematic")[0] + "."]
    for _, r in a.spread[a.spread["flagged"]].iterrows():
        lines.append(_flag_sentence(result, r))
    if len(a.forms) == 1 and not a.best.fits_within_noise:
        lines.append(_one_form_caveat(result))
    return lines + list(a.notes)


def _flag_sentence(result: Result, r) -> str:
    unit = "" if str(r["unit"]) in ("1", "") else f" {r['unit']}"
    parts = []
    if r["moves_between_forms"]:
        parts.append(f"moves by {number(r['spread'], 4)}{unit} between the model forms, more than its interval "
                     f"half-width {number(r['half_width'], 2)}{unit}")
    if r["moved_loo"]:
        parts.append(f"moves in the refit without {r['moved_loo']} by more than a refit on fewer data does by chance")
    return f"{r['parameter']} is not identified independently of the model form: it " + " and ".join(parts) + \
        "; its signed interval spans those estimates."


def next_step(result: Result) -> str | None:
    """The next step when the model form does not fit (None when it does)."""
    a = result.assessment
    if a.best.fits_within_noise:
        return None
    sec = _where(a.best.diagnostics)
    if len(a.forms) == 1:
        return ("Before using the calibrated design, fit the other model forms on these data (`solver: [dynamic, "
                f"dynamic_single_pressure]`): the {a.best.solver} model misses the measured force in section {sec}, "
                "and how far the estimates move between forms is part of their uncertainty.")
    return (f"No model form fitted fits within the noise (the best, {a.best.solver}, misses section {sec}): use the "
            "calibrated design only near the fitted velocities (see the leave-one-out prediction errors), and review "
            f"the model of section {sec} ({_SECTION_WORDS[sec]}) before trusting it elsewhere.")


def _one_form_caveat(result: Result) -> str:
    return ("Only one model form was fitted, and it does not fit within the noise: the signed intervals allow for "
            "correlated residuals but cannot cover a bias the form puts into every test alike; they may not hold "
            "the true values. Fit the other forms too (`solver: [dynamic, dynamic_single_pressure]`) to see how far "
            "the estimates move.")


def tables(result: Result, out: ReportWriter) -> dict[str, str]:
    a = result.assessment
    diag = pd.concat([f.diagnostics.assign(solver=f.solver) for f in a.forms], ignore_index=True)
    out.table("residual_diagnostics", diag, markdown=False)
    best = a.best.diagnostics
    shown = best[list(_DIAG_SHOWN)].copy()
    shown.loc[~shown["structured"], "section"] = "—"  # where the noise's excess falls means nothing
    md = {"diagnostics": out.table("residual_diagnostics_best", best, shown=shown.rename(columns=_DIAG_SHOWN),
                                   float_format=".3g"),
          "signed": out.table("intervals", a.signed, shown=_interval_shown(a.signed), float_format=".5g"),
          "ranking": out.table("model_forms", a.ranking, float_format=".4g"),
          "spread": out.table("parameter_spread", a.spread, float_format=".5g") if len(a.spread) else "",
          "loo": ""}
    loo = pd.concat([f.loo.assign(solver=f.solver) for f in a.forms if len(f.loo)], ignore_index=True) \
        if any(len(f.loo) for f in a.forms) else pd.DataFrame()
    if len(loo):
        loo = loo[["solver"] + [c for c in loo.columns if c != "solver"]]
    if len(loo):
        md["loo"] = out.table("leave_one_out", loo, float_format=".4g")
    return md


def _interval_shown(s: pd.DataFrame) -> pd.DataFrame:
    s = s[s["status"] == "identified"]
    rows = []
    for _, r in s.iterrows():
        rows.append({"parameter": r["parameter"], "estimate": format_value(r["estimate"]),
                     "Jacobian": f"[{number(r['jacobian_low'], 5)}, {number(r['jacobian_high'], 5)}]",
                     "HAC (Newey-West)": f"[{number(r['hac_low'], 5)}, {number(r['hac_high'], 5)}]",
                     "block bootstrap": (f"[{number(r['bootstrap_low'], 5)}, {number(r['bootstrap_high'], 5)}]"
                                         if np.isfinite(r["bootstrap_low"]) else "not run"),
                     "signed": f"[{number(r['ci_low'], 5)}, {number(r['ci_high'], 5)}]", "basis": r["basis"],
                     "widened by": r["widened_by"] or "—", "signed / Jacobian": r["optimism"]})
    return pd.DataFrame(rows)


def figure(result: Result, out: ReportWriter) -> str:
    """Mean residual per 1/20 of the stroke, by Fig. 8 section, per test (the best form)."""
    plt = pyplot()
    f = result.fitted
    ids = list(dict.fromkeys(f["test_id"]))
    diag = result.assessment.best.diagnostics.set_index("test_id")
    fig, axes = plt.subplots(1, len(ids), figsize=(min(4.2 * len(ids), 12), 3.6), squeeze=False)
    for ax, tid in zip(axes[0], ids):
        g = f[f["test_id"] == tid]
        x, e = g["x_m"].to_numpy(), g["residual_N"].to_numpy()
        edges = np.linspace(x.min(), x.max(), 21)
        k = np.clip(np.digitize(x, edges) - 1, 0, 19)
        centre = 0.5 * (edges[1:] + edges[:-1]) * 1e3
        for sign, label, style in ((1, "extension", "o-"), (-1, "compression", "s--")):
            m = np.sign(g["v_m_s"].to_numpy()) == sign
            count = np.bincount(k[m], minlength=20)
            mean = np.bincount(k[m], weights=e[m], minlength=20) / np.maximum(count, 1)
            keep = count > 0
            ax.plot(centre[keep], mean[keep], style, ms=3, label=label)
        noise = diag.loc[tid, "noise_N"]
        ax.axhspan(-2 * noise / np.sqrt(max(len(g) / 40, 1)), 2 * noise / np.sqrt(max(len(g) / 40, 1)),
                   color="0.85", label="±2 noise / √(samples per bin)")
        ax.axhline(0, color="k", lw=0.5)
        ax.set(xlabel="damper displacement x [mm]", ylabel="mean residual per bin [N]",
               title=f"test {tid} ({'structured' if diag.loc[tid, 'structured'] else 'noise'})")
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    out.figure("residual_loop_means", fig)
    return "residual_loop_means.png"


def lines(result: Result, md: dict[str, str]) -> list[str]:
    """The report's "Does the model fit?" section."""
    a = result.assessment
    best = a.best
    out = ["## Does the model fit? Model-form checks", "", f"**{verdict(result)}**", "",
           f"Per test, for the {best.solver} model (every form's rows in `residual_diagnostics.csv`): the residual "
           "RMS against the noise each record shows (robust, from its second differences, independent of the model; "
           "they hold a little of the signal's curvature, so RMS / noise a little below 1 is usual); "
           "the lag-1 autocorrelation and Durbin-Watson statistic (about 0 and 2 for independent residuals); the runs "
           "test on the residual signs; and the loop-bin test, the mean residual in each 1/20 of the stroke per "
           f"Fig. 8 section ({', '.join(f'{s} {_SECTION_WORDS[s]}' for s in SECTIONS)}), chi-squared against the "
           "noise. A test is *structured* when any of the three p-values is below 1 % over the number of checks "
           "(Bonferroni: on independent residuals the false-alarm rate of the whole table is at most 1 %). "
           "`systematic / noise` is the RMS of the loop-bin means above what the noise puts there; `section` is "
           "where most of it lies (shown for structured tests).", "", md["diagnostics"], ""]
    out += ["### Intervals: which one is signed", "",
            ("The residuals fit within the noise, so the **Jacobian** interval is signed (it is exact to first order "
             "for independent residuals; the HAC and bootstrap intervals only add their own sampling noise)."
             if best.fits_within_noise else
             "The residuals are structured, so the **wider of the HAC (Newey-West) and block-bootstrap** intervals is "
             "signed: they allow for residuals correlated in time, which the Jacobian interval does not."),
            "An interval is then widened to the other supported model forms' intervals when the estimate moves "
            "between forms by more than its half-width, and to a leave-one-out refit's estimate when that refit moves "
            "it by more than a refit on fewer data does by chance (the spread between forms and refits is part of the "
            "uncertainty: a bias that a model form puts into every test alike is in no interval computed from "
            f"residuals). Newey-West lags floor(4 (n/100)^(2/9)) per test; bootstrap: {_bootstrap_words(result)}.",
            "", md["signed"], ""]
    if len(a.forms) == 1:
        out += [_one_form_caveat(result) if not best.fits_within_noise else
                "Only one model form was fitted: the intervals cover the noise and its correlation, not a bias of the "
                "form itself. List several forms (`solver: [dynamic, dynamic_single_pressure]`) to see how far the "
                "estimates move between them.", ""]
    out += _loo_lines(result, md) + _form_lines(result, md)
    return out


def _bootstrap_words(result: Result) -> str:
    cfg, opt = result.config, result.optimizer
    if not opt.get("bootstrap"):
        return "not run (set `bootstrap: N` and `bootstrap_block_s`)"
    block = f"blocks of {number(cfg.bootstrap_block_s)} s" if cfg.bootstrap_block_s > 0 else "single samples"
    return f"{opt['bootstrap']} refits resampling each test's residuals in {block} (seed {cfg.seed})"


def _loo_lines(result: Result, md) -> list[str]:
    a = result.assessment
    loo = a.best.loo
    if not len(loo):
        return ["### Predictive check", "", *a.notes, ""]
    worst = loo.loc[loo["prediction_over_noise"].idxmax()]
    return ["### Predictive check: leave one test out", "",
            "Each test held out in turn: the parameters refitted on the other tests (from the full fit's estimates) "
            "and the held-out test predicted. A prediction error near its noise means the calibrated design can be "
            f"trusted at a velocity it was not fitted at; the worst here, {worst['test_id']}, is predicted to "
            f"{quantity(worst['rms_prediction_N'], 'N')}, {number(worst['prediction_over_noise'], 3)} × its noise "
            f"(fitted with it: {quantity(worst['rms_fit_N'], 'N')}). Every form's refits, with the refitted values and "
            "whether each moved by more than chance (`*_moved`):", "", md["loo"], ""]


def _form_lines(result: Result, md) -> list[str]:
    a = result.assessment
    if len(a.forms) == 1:
        return []
    out = ["### Model-form comparison", "",
           f"{_comparison_sentence(result)} Ranked by the held-out error (`heldout_score`, the mean over the held-out "
           "tests of (prediction RMS / noise)^2; AIC with one test); AIC and BIC from the full fits (Gaussian "
           f"residuals, each test its own variance). A form {number(AIC_REJECT)} or more above the best in AIC, with a worse "
           "held-out error, is not supported by the data and leaves the intervals alone.", "", md["ranking"], "",
           "The estimates in each form, and how far they move between all forms (`spread_all_forms`) and between "
           "the supported ones (`spread`, which widens an interval when it exceeds `half_width`):", "", md["spread"], ""]
    return out

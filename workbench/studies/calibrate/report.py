"""The ``calibrate`` report: tables, figures, the calibrated parameter file and the Markdown text.

Every number in the prose is formatted from the :class:`~workbench.studies.calibrate.result.Result`.
"""

from __future__ import annotations

import re

import numpy as np
import pandas as pd

from workbench.damper.simulate import DEFAULT_FRICTION_VELOCITY
from workbench.identification import (
    COMPRESSION_VELOCITY_FRACTION,
    EXTENSION_VELOCITY_FRACTION,
    STORAGE_FRACTION_MAX,
    VALVE_GAIN,
    parameter_file,
    parameter_file_text,
)
from workbench.reports import ReportWriter
from workbench.reports.display import number, percent, quantity
from workbench.reports.figures import LoopCurve, format_value, fx_loop_figure
from workbench.reports.page import Figure, KeyNumber, Page, Section, Summary, run_warnings, write_page
from workbench.reports.plotting import pyplot
from workbench.reports.sections import design_title, inherited_values_section, relative_path
from workbench.studies.base import StudyContext
from workbench.studies.calibrate import checks, data_report
from workbench.studies.calibrate.result import Result

#: where the calibrated design is written, relative to the report folder
CALIBRATED_FILE = "designs/calibrated.yaml"
_BINS = 25  # compression-stroke means of the measured force: one per 1/25 of the stroke


def _unit(u: str) -> str:
    return "" if u in ("1", "") else f" {u}"


def _tables(result: Result, out: ReportWriter, provenance: dict[str, str]) -> dict[str, str]:
    md = {"estimates": out.table("estimates", result.estimates, float_format=".5g"),
          "tests": out.table("tests", result.tests),
          "stages": out.table("first_pass_stages", result.stages) if len(result.stages) else "",
          "correlation": out.table("correlation", result.correlation, index=True) if len(result.correlation) else "",
          "identifiability": out.table("identifiability", result.identifiability, float_format=".3e"),
          "recovery": ""}
    out.table("fitted_series", result.fitted, markdown=False)
    params = result.calibrated_parameters.copy()
    params["provenance"] = [provenance.get(n, p) for n, p in zip(params["name"], params["provenance"])]
    out.table("parameters_calibrated_design", params)
    if result.recovery is not None:
        md["recovery"] = out.table("recovery_against_known_truth", result.recovery, float_format=".5g")
    md.update({f"checks_{k}": v for k, v in checks.tables(result, out).items()})
    return md


# --- figures ----------------------------------------------------------------------------------
def _figure_name(test_id: str) -> str:
    return "fx_loop_" + re.sub(r"[^A-Za-z0-9_.-]+", "_", str(test_id))


def _compression_means(g: pd.DataFrame) -> LoopCurve | None:
    """Measured compression force averaged over 1/25 of the stroke: the valve plateau under the noise."""
    m = (g["v_m_s"] < 0).to_numpy()
    if m.sum() < _BINS:
        return None
    x = g["x_m"].to_numpy()[m]
    f = g["force_measured_N"].to_numpy()[m]
    edges = np.linspace(x.min(), x.max(), _BINS + 1)
    k = np.clip(np.digitize(x, edges) - 1, 0, _BINS - 1)
    count = np.bincount(k, minlength=_BINS)
    mean = np.bincount(k, weights=f, minlength=_BINS) / np.maximum(count, 1)
    keep = count > 0
    centres = 0.5 * (edges[1:] + edges[:-1])
    return LoopCurve(f"measured, mean per 1/{_BINS} of the stroke", centres[keep], mean[keep],
                     np.full(keep.sum(), -1.0), style={"marker": "s", "ms": 4, "ls": "none", "color": "k"})


def _loop_figures(result: Result, out: ReportWriter) -> list[tuple[str, str]]:
    """One F-x loop with its compression detail per test; returns (test id, file stem)."""
    names = []
    for tid, g in result.fitted.groupby("test_id", sort=False):
        x, v = g["x_m"].to_numpy(), g["v_m_s"].to_numpy()
        curves = [LoopCurve("measured", x, g["force_measured_N"].to_numpy(), v, markers=True),
                  LoopCurve("starting values", x, g["force_initial_N"].to_numpy(), v,
                            style={"ls": "--", "lw": 0.8, "color": "tab:orange"}),
                  LoopCurve(f"fitted ({result.solver})", x, g["force_fitted_N"].to_numpy(), v,
                            style={"lw": 1.2, "color": "tab:blue"})]
        means = _compression_means(g)
        if means is not None:
            curves.insert(1, means)
        fig = fx_loop_figure(curves, title=f"test {tid}: F-x loop, measured and fitted")
        name = _figure_name(tid)
        out.figure(name, fig)
        names.append((tid, name))
    return names


def _residual_figures(result: Result, out: ReportWriter) -> None:
    plt = pyplot()
    f = result.fitted
    ids = list(dict.fromkeys(f["test_id"]))
    fig, axes = plt.subplots(len(ids), 2, figsize=(12, 3.2 * len(ids)), squeeze=False)
    for (ax_t, ax_x), tid in zip(axes, ids):
        g = f[f["test_id"] == tid]
        ax_t.plot(g["t_s"], g["residual_N"], lw=0.5)
        ax_t.set(xlabel="time t [s]", ylabel="fitted - measured force [N]", title=f"test {tid}: residual in time")
        ax_x.plot(g["x_m"] * 1e3, g["residual_N"], ".", ms=2)
        ax_x.set(xlabel="damper displacement x [mm]", ylabel="fitted - measured force [N]",
                 title=f"test {tid}: residual against x")
        for ax in (ax_t, ax_x):
            ax.axhline(0, color="k", lw=0.5)
            ax.grid(alpha=0.3)
    fig.tight_layout()
    out.figure("residuals", fig)

    fig, ax = plt.subplots(figsize=(7, 4))
    sigma = result.tests.set_index("test_id")["residual_scale_sigma_N"]
    z = f["residual_N"] / f["test_id"].map(sigma)
    ax.hist(z, bins=60, density=True, alpha=0.7, label="residual / sigma_test")
    xs = np.linspace(-4, 4, 200)
    ax.plot(xs, np.exp(-xs**2 / 2) / np.sqrt(2 * np.pi), "k", label="standard normal")
    ax.set(xlabel="residual / sigma_test [-]", ylabel="probability density [-]",
           title="distribution of the weighted residuals")
    ax.legend()
    out.figure("residual_histogram", fig)


# --- the calibrated parameter file --------------------------------------------------------------
def _provenance(result: Result, study: str, data: str) -> dict[str, str]:
    """Provenance of every calibrated (or held) value in the calibrated parameter file."""
    conf = result.config.confidence
    design, start = result.calibrated_design, result.start_design
    out = {}
    for _, r in result.estimates.iterrows():
        name = "Ce" if r["parameter"] == VALVE_GAIN else r["parameter"]
        if r["status"] == "identified":
            half = max(r["ci_high"] - r["estimate"], r["estimate"] - r["ci_low"])
            text = (f"calibrated by study {study} on {data} ({result.solver} model), {number(r['estimate'], 5)} ± "
                    f"{number(half, 2)}{_unit(r['unit'])} ({percent(conf)} interval [{number(r['ci_low'], 5)}, {number(r['ci_high'], 5)}], "
                    f"{r['interval_basis']})")
            if r["parameter"] == VALVE_GAIN:
                text = (f"{text.replace(' on ', ' (valve gain G = Ce*Cw) on ', 1)}; Ce = G / Cw with Cw = "
                        f"{number(float(design.params['Cw'][0]), 4)} m^4 kept")
        else:
            base = start.info[name].provenance if name in start.info else ""
            text = (f"{base}; held at this value by study {study} (unidentifiable from {data}: "
                    f"{r['reason']})").lstrip("; ")
        out[name] = text
    return out


def _write_design_file(result: Result, ctx: StudyContext, out: ReportWriter, provenance: dict[str, str]) -> str:
    study, data = ctx.name, data_report.data_words(result)
    content = parameter_file(result.calibrated_design, name=f"{result.design_name} calibrated by {study}",
                             source=(f"study {study} ({relative_path(ctx.study_path)}) on {data}, {result.solver} "
                                     "model; every value not "
                                     f"calibrated from design {result.config.design.base}"),
                             provenance=provenance)
    header = [f"{result.design_name} calibrated by study {study} on the bench data {data}.",
              "Values in SI units; load with `design: {base: <this file>}` in a study, or",
              "workbench.damper.load_design(<this file>)."]
    out.text(CALIBRATED_FILE, parameter_file_text(content, header))
    return CALIBRATED_FILE


# --- prose --------------------------------------------------------------------------------------
def _estimate_lines(result: Result) -> list[str]:
    conf = result.config.confidence
    lines = []
    for _, r in result.estimates.iterrows():
        name = r["parameter"]
        if r["status"] == "identified":
            lines.append(f"- **{name}** = {number(r['estimate'], 5)}{_unit(r['unit'])}, {percent(conf)} interval "
                         f"[{number(r['ci_low'], 5)}, {number(r['ci_high'], 5)}] (+/- {number(100 * r['relative_ci'], 2)} %)"
                         + (f" — **{r['caution']}**: {r['caution_reason']}. Next step: {r['caution_next_step']}."
                            if r.get("caution") else ""))
        else:
            lines.append(f"- **{name}: unidentifiable** from these data — {r['reason']}; held at "
                         f"{number(r['estimate'], 5)}{_unit(r['unit'])} (its starting value), not fitted")
    e = result.estimates.set_index("parameter")
    if "Cd2" in e.index and VALVE_GAIN in e.index:
        lines += ["", "Cd2 and the valve gain G enter the model only as their product (eq. 18 times eq. 17): "
                  f"the data determine Cd2*G = {number(e.loc['Cd2', 'estimate'] * e.loc[VALVE_GAIN, 'estimate'], 5)} m^4; "
                  "the unidentifiable one is held at its starting value and the other carries the product."]
    return lines


def _recovery_lines(result: Result, md: str) -> list[str]:
    if result.recovery is None:
        return []
    lines = ["## Recovery of the known (synthetic) parameters",
             "The calibration was not given these values; they come from the study file's `known_truth`",
             "(the values the synthetic data were made with).", "", md]
    rec = result.recovery
    missed = rec[rec["true_inside_interval"].eq(False)]
    if len(missed):
        lines += [f"**The true value lies outside the {percent(result.config.confidence)} interval for "
                  f"{', '.join(missed['parameter'])}** ({', '.join(f'{number(e, 2)}' for e in missed['error_in_std_errors'])} "
                  "standard errors off).", ""]
    elif rec["true_inside_interval"].eq(True).all():
        lines += [f"Every true value lies inside its {percent(result.config.confidence)} interval.", ""]
    saved = rec[rec["true_inside_interval"].eq(True) & rec["true_inside_jacobian_interval"].eq(False)]
    if len(saved):
        lines += [f"The Jacobian interval alone would have missed the true value of {', '.join(saved['parameter'])}; "
                  "the signed interval holds it.", ""]
    return lines


def _start_lines(result: Result) -> list[str]:
    """The first pass against the starting values: which fits better, in which model, and why."""
    if not result.config.first_pass:
        return ["## Start of the refinement", "No convex first pass (`first_pass: false`): the refinement starts "
                "from the starting values.", ""]
    t = result.tests.set_index("test_id")
    solver = result.solver
    own = f"rms_first_pass_{solver}_N"
    c = result.start_choice
    lines = ["## Start of the refinement: first pass or starting values", ""]
    worse = t[t["rms_first_pass_quasi_static_N"] > t["rms_initial_N"]]
    if len(worse):
        err = result.first_pass_error.set_index("test_id")
        items = ", ".join(f"{tid}: {number(r['rms_first_pass_quasi_static_N'], 4)} N against {number(r['rms_initial_N'], 4)} N"
                          for tid, r in worse.iterrows())
        lines += [f"**The convex first pass fits worse than the starting values** on {len(worse)} of {len(t)} "
                  f"test(s) when each is simulated the way it was made — the first-pass values in the quasi-static "
                  f"model, the starting values in the {solver} model (RMS {items}).", ""]
        why = []
        for tid in worse.index:
            e = err.loc[tid]
            near = (e["x_low_m"] - 1e-3 <= result.last_hole_m <= e["x_high_m"] + 1e-3)
            where = (f"at x = {number(1e3 * e['x_low_m'], 3)}..{number(1e3 * e['x_high_m'], 3)} mm"
                     + (f", just past the last inlet hole (x = {number(1e3 * result.last_hole_m, 3)} mm)" if near else ""))
            why.append(f"{tid}: {number(100 * e['share'], 3)} % of the squared error in {number(100 * e['sample_fraction'], 2)} % "
                       f"of the samples, {where}")
        lines += ["Why: the quasi-static model has no oil compressibility, so its force follows the orifice "
                  "area at once, while the measured force (like the dynamic model's) builds up over the time the "
                  "oil needs to compress. The error sits in a few samples where the area changes fast (" +
                  "; ".join(why) + "). The first pass needs only the steady parts of the record, which is why its "
                  "parameter values can be good while its own model fits badly.", ""]
    if np.isfinite(c.get("cost_first_pass", np.nan)):
        items = ", ".join(f"{tid}: {number(r[own], 4)} N (starting values {number(r['rms_initial_N'], 4)} N)" for tid, r in t.iterrows())
        better = c["cost_first_pass"] <= c["cost_initial"]
        lines += [f"Simulated with the refinement's {solver} model, the first-pass values give RMS {items}; "
                  f"weighted sum of squares {number(c['cost_first_pass'], 4)} against {number(c['cost_initial'], 4)} for the "
                  f"starting values. The refinement starts from the better of the two: **{c['start']}**"
                  + ("." if better else " (the first pass is worse in this model too, and is not used)."), ""]
    return lines


def _fit_lines(result: Result, md: dict, figures) -> list[str]:
    t = result.tests.set_index("test_id")
    lines = ["## Fit", ""]
    lines += ["In the compression panels the axis starts at zero: measured samples whose noise puts them below it are",
              f"off the axis, but each mean per 1/{_BINS} of the stroke includes them.", "", md["tests"]]
    worse = t[t["rms_fitted_N"] > t["rms_initial_N"]]
    if len(worse):
        lines += [f"**The fit is worse than the starting values on {', '.join(worse.index)}** (RMS "
                  + ", ".join(f"{number(r['rms_fitted_N'], 4)} N against {number(r['rms_initial_N'], 4)} N" for _, r in worse.iterrows())
                  + "): the tests are weighted against each other, and these lose to the others.", ""]
    lines += ["`residual_scale_sigma_N` is the sigma_test each test's residuals are divided by in the fit "
              f"({result.config.weighting} weighting); residuals (fitted minus measured) under *Figures*.", ""]
    if md["correlation"]:
        lines += ["Correlation of the estimates:", "", md["correlation"]]
    lines += ["Singular values of the column-normalised, weighted Jacobian (relative to the largest):", "",
              md["identifiability"]]
    return lines


def _method_lines(result: Result, md_stages: str) -> list[str]:
    cfg, opt = result.config, result.optimizer
    n_ext = int((result.stages["stage"] == "1 extension").sum()) if len(result.stages) else 0
    return [
        "## Method",
        f"1. **Convex first pass** (quasi-static model; solver **{opt['first_pass_solver']}**,",
        "   `prob.solve(solver=cp.CLARABEL)`), each stage a constrained linear least-squares problem:",
        f"   - *extension* (v >= {percent(EXTENSION_VELOCITY_FRACTION)} of the peak velocity): F = A_ann P + f_c with",
        "     A_ann v = Cd1 A_eff(x) sqrt(2P/rho) + Q_leak + Q_store gives",
        "     **F = f_c + theta1 * phi, theta1 = 1/Cd1^2, phi = A_ann rho/2 ((A_ann v - Q_leak - Q_store)/A_eff(x))^2**,",
        "     linear in (f_c, theta1); rho, the leakage and the storage flow V kappa dP/dt are known corrections at",
        f"     the pressure from the measured force, iterated on f_c ({n_ext} convex solve(s) here); samples whose storage flow",
        f"     exceeds {percent(STORAGE_FRACTION_MAX)} of A v are left out. Bounds 1 <= theta1 (Cd1 <= 1), f_c >= 0.",
        f"   - *compression* (|v| >= {percent(COMPRESSION_VELOCITY_FRACTION)} of the peak): with P^ = (|F| - f_c)/A_rod,",
        "     **A_rod|v| - Q_leak = Cd1 [A0 sqrt(2P^/rho)] + (Cd2 G) [2 pi r_s P^ sqrt(2P^/rho)/(E sum h^3)]**, linear in",
        "     (Cd1, Cd2*G) given P^ (Cd1 from the extension stage), on |v|-bins of averaged force with",
        "     effective-variance weights; K = Cd2*G > 0.",
        "   Stage results:", "", md_stages,
        f"2. **Refinement on the full dynamic model** (compressible oil, implicit BDF2, step <= {number(cfg.max_step_s)} s",
        f"   between the samples, x interpolated by a cubic spline): {opt['refinement']}; residual = simulated",
        "   minus measured force at every measured sample, weighted per test by 1/sigma_test",
        f"   ({cfg.weighting}); the perturbed parameter sets of each Jacobian are simulated as one batch of",
        f"   designs. {opt['function_evaluations']} residual and {opt['jacobian_evaluations']} Jacobian evaluations,",
        f"   {opt['simulated_designs']} simulated design-segments, {number(opt['seconds'])} s; last status: {opt['message']}",
        "",
    ]


def _summary(result: Result, ctx: StudyContext, design_file: str) -> Summary:
    cfg = result.config
    est, t = result.estimates, result.tests
    ok = est[est["status"] == "identified"]
    held = est[est["status"] != "identified"]
    limit = cfg.identifiability.max_relative_ci
    numbers = [KeyNumber(f"{r['parameter']} ({percent(cfg.confidence)} interval)"
                         + (f" — {r['caution']}" if r.get("caution") else ""),
                         f"{format_value(r['estimate'])}{_unit(r['unit'])} (± {percent(r['relative_ci'], 2)})",
                         f"± {percent(limit, 2)} to count as identified", bool(r.get("caution")), "estimates.csv")
               for _, r in ok.head(4).iterrows()]
    worse = t[t["rms_fitted_N"] > t["rms_initial_N"]]
    numbers.append(KeyNumber("RMS force error of the fit, worst test",
                             quantity(float(t["rms_fitted_N"].max()), "N"),
                             f"≤ the starting values' {quantity(float(t['rms_initial_N'].max()), 'N')}",
                             bool(len(worse)), "tests.csv"))
    numbers += checks.key_numbers(result)
    outside = [f"{r['parameter']}: {r['caution']} — {r['caution_reason']}. Next step: {r['caution_next_step']}."
               for _, r in ok.iterrows() if r.get("caution")]
    outside += checks.outside(result) + list(result.messages) + data_report.warning_sentences(result)
    outside += [f"The fit is worse than the starting values on test {tid} (RMS {quantity(r['rms_fitted_N'], 'N')} "
                f"against {quantity(r['rms_initial_N'], 'N')})." for tid, r in worse.set_index("test_id").iterrows()]
    if result.recovery is not None:
        missed = result.recovery[result.recovery["true_inside_interval"].eq(False)]
        outside += [f"The known true value of {p} lies outside its {percent(cfg.confidence)} interval." for p in
                    missed["parameter"]]
    verdict = (f"{checks.verdict(result)} {len(ok)} of {len(est)} parameters identified from {result.n_tests} bench test(s) "
               f"({result.n_samples} samples); the fit's RMS force error is "
               f"{quantity(float(t['rms_fitted_N'].max()), 'N')} at worst"
               + (f"; {', '.join(held['parameter'])} could not be identified and "
                  f"{'keeps its starting value' if len(held) == 1 else 'keep their starting values'}."
                  if len(held) else "."))
    step = (f"Run the characteristic study on the calibrated design (`{design_file}` in this report's folder: "
            "`design: {base: <path of that file>}`) and compare its loop with the bench loops here."
            if len(ok) else "Add bench tests that excite the parameters (other velocity amplitudes) and calibrate "
                            "again: nothing was identified.")
    marked = [f"{r['parameter']}: {r['caution_next_step']}" for _, r in ok.iterrows() if r.get("caution")]
    if marked and not checks.next_step(result):
        step = "Before using the marked estimates, " + "; ".join(marked) + "."
    return Summary(verdict=verdict, numbers=numbers, next_step=checks.next_step(result) or step, outside=outside)


def write(result: Result, ctx: StudyContext) -> None:
    """Write the tables, figures, the calibrated parameter file and the report of a calibration."""
    out = ReportWriter(ctx.out_dir)
    cfg, opt = result.config, result.optimizer
    provenance = _provenance(result, ctx.name, data_report.data_words(result))
    md = _tables(result, out, provenance)
    md_files = out.table("data_files", data_report.files_table(result))
    raw_figure = data_report.raw_loops_figure(result, out)
    figures = _loop_figures(result, out)
    _residual_figures(result, out)
    loop_means = checks.figure(result, out)
    design_file = _write_design_file(result, ctx, out, provenance)
    title = design_title(result.design_name, result.design_changes)
    boot = (f"Bootstrap: {opt['bootstrap']} residual-bootstrap refits (seed {cfg.seed}); percentile intervals "
            "in the `bootstrap_*` columns." if opt["bootstrap"] else
            "No bootstrap (set `bootstrap: N` for residual-bootstrap refits).")
    findings = [
        "### Estimates", *_estimate_lines(result), "", md["estimates"],
        f"`ci_low`, `ci_high` are the signed {percent(cfg.confidence)} intervals (`interval_basis`; why under *Does the "
        "model fit?* below). The Jacobian ones (`jacobian_ci_*`): cov = s^2 (J^T J)^-1 (weighted residuals, s^2 =",
        f"{format_value(opt['residual_variance'])}, {opt['degrees_of_freedom']} degrees of freedom), two-sided "
        f"Student-t. {boot} A parameter whose interval half-width exceeds {percent(cfg.identifiability.max_relative_ci)} "
        "of its estimate, or whose Jacobian column is zero or collinear with others (smallest singular value of the",
        f"column-normalised Jacobian below {format_value(cfg.identifiability.collinearity_tol)} of the largest), is "
        "reported unidentifiable and held at its starting value rather than fitted to noise.", "",
        *checks.lines(result, {k[7:]: v for k, v in md.items() if k.startswith("checks_")}),
        *_recovery_lines(result, md["recovery"]),
        *_fit_lines(result, md, figures),
    ]
    findings = "\n".join(line.replace("## ", "### ", 1) if line.startswith("## ") else line for line in findings)
    appendix = [
        Section("Start of the refinement", "\n".join(_start_lines(result)[1:])),
        Section("Method", "\n".join(_method_lines(result, md["stages"])[1:])),
        Section("The bench data: what was read, what was dropped", "\n".join(data_report.lines(result, md_files,
                                                                                               raw_figure))),
        Section("The calibrated design", (
            f"`{design_file}`: the calibrated design as a parameter file in the layout of the built-in sets, each "
            "calibrated value with its interval in its provenance, every other value with the base's provenance; "
            "a study uses it with `design: {base: <path of the file>}`. Its parameter table: "
            "`parameters_calibrated_design.csv`.")),
        Section("Values the design file did not set (inherited or schema defaults)", "\n".join(
            inherited_values_section(((k, i.provenance) for k, i in result.start_design.info.items()),
                                     result.design_name)[2:])),
        Section("Assumptions", "\n".join([
            "- The model is the paper's (eqs. 1-18) as read in `docs/damper-model.md`; every parameter",
            "  not calibrated keeps the design's value (`parameters_calibrated_design.csv`, with provenance).",
            "- Each test (and each contiguous segment of it) is simulated from P = 0 at its first sample.",
            "- The Jacobian intervals assume independent residuals; model error makes residuals correlated in",
            "  time, which the HAC and block-bootstrap intervals allow for; a bias a model form puts into every",
            "  test alike is only seen by fitting other forms (the model-form comparison).",
            f"- Friction sign regularised as tanh(v / {number(1e3 * DEFAULT_FRICTION_VELOCITY)} mm/s) (dynamic solver)."])),
    ]
    intro = (f"Study file: `{relative_path(ctx.study_path)}`. Bench data: `{cfg.data.path or result.data.label}` "
             f"({result.n_tests} test(s), {result.n_samples} samples; time {', '.join(result.time_sources)}); what "
             "was read from each file, its metadata and what was dropped are in the appendix.")
    figs = [Figure(f"{name}.png", f"test {tid}: F-x loop, measured and fitted; in the compression panel the axis "
                   "starts at zero (noisy samples below it are off the axis, the means include them)")
            for tid, name in figures]
    figs += [Figure(loop_means, "mean residual per 1/20 of the stroke, extension and compression: structure along "
                    "the loop beyond the noise band is model-form error"),
             Figure("residuals.png", "residuals (fitted minus measured) in time and against x"),
             Figure(raw_figure, "the raw loops: force against displacement as each file holds them, before the "
                    "conversion to SI and the workbench's signs"),
             Figure("residual_histogram.png", "distribution of the weighted residuals")]
    write_page(out, Page(title=f"{title}: calibration against bench tests", intro=intro,
                         summary=_summary(result, ctx, design_file), findings=findings, figures=figs,
                         appendix=appendix, warnings=run_warnings(ctx)))
    est = result.estimates[result.estimates["status"] == "identified"]
    ctx.headline = "calibrated: " + "; ".join(
        f"{r['parameter']} = {format_value(r['estimate'])} [{format_value(r['ci_low'])}, {format_value(r['ci_high'])}]"
        + ("" if str(r["unit"]) == "1" else f" {r['unit']}") for _, r in est.iterrows())

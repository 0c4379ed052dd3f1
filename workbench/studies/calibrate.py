"""Study kind ``calibrate``: identify damper parameters from bench tests (force vs x and v).

Reads a bench CSV (:func:`workbench.identification.read_bench_csv`), runs
:func:`workbench.identification.calibrate` (convex first pass with cvxpy/Clarabel, then the
dynamic model with ``scipy.optimize.least_squares``), and writes the estimates with their
intervals, what was found unidentifiable and why, the measured and fitted F-x loops, residual
plots and a report. A ``known_truth`` section (for synthetic data) is only compared with the
estimates in the report; the calibration never sees it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

import numpy as np
import pandas as pd
from pydantic import Field

from workbench.damper import parameter_table
from workbench.errors import InputError, StudyFileError
from workbench.identification import calibrate, calibration_parameters, read_bench_csv
from workbench.identification.convex import (
    COMPRESSION_VELOCITY_FRACTION,
    EXTENSION_VELOCITY_FRACTION,
    STORAGE_FRACTION_MAX,
)
from workbench.reports import ReportWriter
from workbench.reports.plotting import pyplot
from workbench.studies.base import StudyConfig, StudyContext, StudyModel
from workbench.studies.common import DesignSpec


class ParameterSpec(StudyModel):
    """Starting value and bounds of one parameter (SI); each defaults from the design."""

    initial: float | None = None
    lower: float | None = None
    upper: float | None = None


class DataSpec(StudyModel):
    path: str
    sample_rate_Hz: float | None = Field(default=None, gt=0)
    skip_initial_s: float = Field(default=0.0, ge=0)


class IdentifiabilitySpec(StudyModel):
    max_relative_ci: float = Field(default=0.5, gt=0)
    collinearity_tol: float = Field(default=1e-6, gt=0, lt=1)


class Config(StudyConfig):
    kind: str = "calibrate"
    design: DesignSpec = Field(default_factory=DesignSpec)
    data: DataSpec
    parameters: dict[str, ParameterSpec | None] = Field(min_length=1)
    solver: Literal["dynamic", "quasi_static"] = "dynamic"
    max_step_s: float = Field(default=1e-4, gt=0, le=1e-2)
    weighting: Literal["per_test", "uniform"] = "per_test"
    confidence: float = Field(default=0.95, gt=0, lt=1)
    identifiability: IdentifiabilitySpec = Field(default_factory=IdentifiabilitySpec)
    bootstrap: int = Field(default=0, ge=0, le=500)
    max_evaluations: int = Field(default=50, ge=2, le=1000)
    first_pass: bool = True
    known_truth: dict[str, float] | None = None


def _data_path(config: Config, study_path: Path) -> Path:
    p = Path(config.data.path)
    return p if p.is_absolute() else Path(study_path).parent / p


def _specs(config: Config) -> dict:
    return {k: ({} if v is None else v.model_dump()) for k, v in config.parameters.items()}


def _load(config: Config, path: Path):
    path = Path(path)
    design = config.design.build(path)
    data_path = _data_path(config, path)
    if not data_path.is_file():
        raise StudyFileError(path, "data.path", config.data.path, f"bench data file {str(data_path)!r} not found")
    tests = read_bench_csv(data_path, sample_rate_Hz=config.data.sample_rate_Hz)
    half = float(design.params["s_a"][0]) / 2
    for t in tests:
        k = int(np.argmax(np.abs(t.x)))
        if abs(t.x[k]) > half + 1e-12:
            raise StudyFileError(data_path, f"line {t.lines[k]}, column 'x_m'", float(t.x[k]),
                                 f"test {t.test_id!r} reaches |x| = {abs(t.x[k]):.6g} m, beyond the "
                                 f"design's half stroke s_a/2 = {half:.6g} m")
    specs = _specs(config)
    for name, spec in specs.items():  # one by one, so that an error names its key
        try:
            calibration_parameters(design, {name: spec})
        except InputError as exc:
            raise StudyFileError(path, f"parameters.{name}", spec, str(exc)) from None
    try:
        params = calibration_parameters(design, specs)
    except InputError as exc:
        raise StudyFileError(path, "parameters", list(specs), str(exc)) from None
    if config.known_truth:
        for k in config.known_truth:
            if k not in config.parameters:
                raise StudyFileError(path, f"known_truth.{k}", config.known_truth[k],
                                     f"not one of the calibrated parameters ({', '.join(config.parameters)})")
    return design, tests, params, data_path


def check(config: Config, path) -> None:
    _load(config, Path(path))


def _header_comments(path: Path) -> list[str]:
    out = []
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            if not line.lstrip().startswith("#"):
                break
            out.append(line.strip().lstrip("#").strip())
    return out


def run(config: Config, context: StudyContext) -> None:
    plt = pyplot()
    out = ReportWriter(context.out_dir)
    design, tests, params, data_path = _load(config, context.study_path)
    res = calibrate(design, tests, params, max_step=config.max_step_s, solver=config.solver,
                    weighting=config.weighting, confidence=config.confidence,
                    max_relative_ci=config.identifiability.max_relative_ci,
                    collinearity_tol=config.identifiability.collinearity_tol,
                    skip_initial_s=config.data.skip_initial_s, bootstrap=config.bootstrap,
                    seed=config.seed, max_nfev=config.max_evaluations, first_pass=config.first_pass)
    est = res.estimates.copy()
    md_est = out.table("estimates", est, float_format=".5g")
    md_tests = out.table("tests", res.tests)
    md_stages = out.table("first_pass_stages", res.convex.stages) if len(res.convex.stages) else ""
    md_corr = out.table("correlation", res.correlation, index=True) if len(res.correlation) else ""
    md_ident = out.table("identifiability", res.identifiability, float_format=".3e")
    out.table("fitted_series", res.fitted, markdown=False)
    out.table("parameters_calibrated_design", parameter_table(res.design))

    truth_md = ""
    if config.known_truth:
        rows = []
        e = est.set_index("parameter")
        for k, v in config.known_truth.items():
            r = e.loc[k]
            inside = bool(r["ci_low"] <= v <= r["ci_high"]) if r["status"] == "identified" else None
            rows.append({"parameter": k, "true": v, "estimate": r["estimate"], "ci_low": r["ci_low"],
                         "ci_high": r["ci_high"], "error_percent": 100 * (r["estimate"] / v - 1),
                         "error_in_std_errors": (r["estimate"] - v) / r["std_error"] if r["status"] == "identified" else np.nan,
                         "true_inside_interval": inside, "status": r["status"]})
        truth_md = out.table("recovery_against_known_truth", pd.DataFrame(rows), float_format=".5g")

    # --- figures -------------------------------------------------------------------------
    f = res.fitted
    ids = list(dict.fromkeys(f["test_id"]))
    n = len(ids)
    fig, axes = plt.subplots(n, 1, figsize=(9, 3.6 * n), squeeze=False)
    for ax, tid in zip(axes[:, 0], ids):
        g = f[f["test_id"] == tid]
        ax.plot(g["x_m"] * 1e3, g["force_measured_N"] / 1e3, ".", ms=2, color="0.6", label="measured")
        ax.plot(g["x_m"] * 1e3, g["force_initial_N"] / 1e3, "--", lw=0.8, color="tab:orange", label="starting values")
        ax.plot(g["x_m"] * 1e3, g["force_fitted_N"] / 1e3, lw=1.2, color="tab:blue", label="fitted (dynamic)")
        ax.set(xlabel="x [mm]", ylabel="F [kN]", title=f"test {tid}: F-x loop, measured and fitted")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    out.figure("fx_loops_fitted", fig)

    fig, axes = plt.subplots(n, 1, figsize=(9, 3.6 * n), squeeze=False)
    for ax, tid in zip(axes[:, 0], ids):
        g = f[f["test_id"] == tid]
        m = (g["v_m_s"] < 0).to_numpy()
        x_mm = g["x_m"].to_numpy() * 1e3
        ax.plot(x_mm[m], -g["force_measured_N"].to_numpy()[m], ".", ms=2, color="0.6", label="measured")
        edges = np.linspace(x_mm[m].min(), x_mm[m].max(), 26) if m.any() else np.array([0.0, 1.0])
        k = np.clip(np.digitize(x_mm[m], edges) - 1, 0, 24)
        fm = -g["force_measured_N"].to_numpy()[m]
        centres = 0.5 * (edges[1:] + edges[:-1])
        means = np.array([fm[k == j].mean() if np.any(k == j) else np.nan for j in range(25)])
        ax.plot(centres, means, "ks", ms=4, label="measured, mean per 1/25 of the stroke")
        for col, style, lab in (("force_initial_N", dict(ls="--", lw=0.8, color="tab:orange"), "starting values"),
                                ("force_fitted_N", dict(lw=1.2, color="tab:blue"), "fitted")):
            y = np.where(m, -g[col].to_numpy(), np.nan)  # NaN breaks the line between strokes
            ax.plot(x_mm, y, label=lab, **style)
        ax.set(xlabel="x [mm]", ylabel="|F| [N]", title=f"test {tid}: compression stroke (valve plateau)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    out.figure("compression_fitted", fig)

    fig, axes = plt.subplots(n, 2, figsize=(12, 3.2 * n), squeeze=False)
    for (ax_t, ax_x), tid in zip(axes, ids):
        g = f[f["test_id"] == tid]
        ax_t.plot(g["t_s"], g["residual_N"], lw=0.5)
        ax_t.set(xlabel="t [s]", ylabel="fitted - measured [N]", title=f"test {tid}: residual in time")
        ax_x.plot(g["x_m"] * 1e3, g["residual_N"], ".", ms=2)
        ax_x.set(xlabel="x [mm]", ylabel="fitted - measured [N]", title=f"test {tid}: residual against x")
        for ax in (ax_t, ax_x):
            ax.axhline(0, color="k", lw=0.5)
            ax.grid(alpha=0.3)
    fig.tight_layout()
    out.figure("residuals", fig)

    fig, ax = plt.subplots(figsize=(7, 4))
    w = res.tests.set_index("test_id")["weight_1_N"]
    z = f["residual_N"] * f["test_id"].map(w)
    ax.hist(z, bins=60, density=True, alpha=0.7, label="weighted residuals")
    xs = np.linspace(-4, 4, 200)
    ax.plot(xs, np.exp(-xs**2 / 2) / np.sqrt(2 * np.pi), "k", label="standard normal")
    ax.set(xlabel="residual / sigma_test", ylabel="density", title="distribution of the weighted residuals")
    ax.legend()
    out.figure("residual_histogram", fig)

    # --- report --------------------------------------------------------------------------
    comments = _header_comments(data_path)
    quoted = "\n".join(f"> {c}" for c in comments) if comments else "> (no comment header)"
    e = est.set_index("parameter")
    ident_lines = []
    unit = lambda u: "" if u in ("1", "") else f" {u}"  # noqa: E731
    for name, r in e.iterrows():
        if r["status"] == "identified":
            ident_lines.append(f"- **{name}** = {r['estimate']:.5g}{unit(r['unit'])}, {config.confidence:.0%} interval "
                               f"[{r['ci_low']:.5g}, {r['ci_high']:.5g}] (+/- {100 * r['relative_ci']:.2g} %)")
        else:
            ident_lines.append(f"- **{name}: unidentifiable** from these data — {r['reason']}; held at "
                               f"{r['estimate']:.5g}{unit(r['unit'])} (its starting value), not fitted")
    msg_lines = "\n".join(f"- {m}" for m in res.messages) if res.messages else "- none"
    opt = res.optimizer
    boot_note = (f"Bootstrap: {opt['bootstrap']} residual-bootstrap refits (seed {config.seed}); percentile intervals "
                 "in the `bootstrap_*` columns." if opt["bootstrap"] else
                 "No bootstrap (set `bootstrap: N` for residual-bootstrap refits).")
    carriers = ""
    if "Cd2" in e.index and "valve_gain" in e.index:
        carriers = ("\nCd2 and the valve gain G enter the model only as their product (eq. 18 times eq. 17): "
                    f"the data determine Cd2*G = {e.loc['Cd2', 'estimate'] * e.loc['valve_gain', 'estimate']:.5g} m^4; "
                    "the unidentifiable one is held at its starting value and the other carries the product.\n")
    text = f"""# {design.name}: calibration against bench tests

Study file: `{context.study_path}`. Bench data: `{config.data.path}` ({len(tests)} test(s),
{sum(t.samples for t in tests)} samples; time {', '.join(sorted({t.time_source for t in tests}))}).
The file's header:

{quoted}

## Estimates
{chr(10).join(ident_lines)}
{carriers}
{md_est}
Intervals: from the Jacobian at the optimum, cov = s^2 (J^T J)^-1 (weighted residuals, s^2 =
{opt['residual_variance']:.4g}, {opt['degrees_of_freedom']} degrees of freedom), two-sided Student-t.
{boot_note} A parameter whose interval half-width exceeds {config.identifiability.max_relative_ci:.0%} of its
estimate, or whose Jacobian column is zero or collinear with others (smallest singular value of the
column-normalised Jacobian below {config.identifiability.collinearity_tol:g} of the largest), is reported
unidentifiable and held at its starting value rather than fitted to noise.

What was flagged:

{msg_lines}
"""
    if truth_md:
        text += f"""
## Recovery of the known (synthetic) parameters
The calibration was not given these values; they come from the study file's `known_truth`
(the values the synthetic data were made with).

{truth_md}"""
    text += f"""
## Fit
![F-x loops](fx_loops_fitted.png)
![compression](compression_fitted.png)

{md_tests}
Residuals (fitted minus measured):

![residuals](residuals.png)
![histogram](residual_histogram.png)

{('Correlation of the estimates:' + chr(10) + chr(10) + md_corr) if md_corr else ''}
Singular values of the column-normalised, weighted Jacobian (relative to the largest):

{md_ident}
## Method
1. **Convex first pass** (quasi-static model; solver **{opt['first_pass_solver']}**,
   `prob.solve(solver=cp.CLARABEL)`), each stage a constrained linear least-squares problem:
   - *extension* (v >= {EXTENSION_VELOCITY_FRACTION:.0%} of the peak velocity): F = A_ann P + f_c with
     A_ann v = Cd1 A_eff(x) sqrt(2P/rho) + Q_leak + Q_store gives
     **F = f_c + theta1 * phi, theta1 = 1/Cd1^2, phi = A_ann rho/2 ((A_ann v - Q_leak - Q_store)/A_eff(x))^2**,
     linear in (f_c, theta1); rho, the leakage and the storage flow V kappa dP/dt are known corrections at
     the pressure from the measured force, iterated on f_c (2-4 convex solves); samples whose storage flow
     exceeds {STORAGE_FRACTION_MAX:.0%} of A v are left out. Bounds 1 <= theta1 (Cd1 <= 1), f_c >= 0.
   - *compression* (|v| >= {COMPRESSION_VELOCITY_FRACTION:.0%} of the peak): with P^ = (|F| - f_c)/A_rod,
     **A_rod|v| - Q_leak = Cd1 [A0 sqrt(2P^/rho)] + (Cd2 G) [2 pi r_s P^ sqrt(2P^/rho)/(E sum h^3)]**, linear in
     (Cd1, Cd2*G) given P^ (Cd1 from the extension stage), on |v|-bins of averaged force with
     effective-variance weights; K = Cd2*G > 0.
   Stage results:

{md_stages}
2. **Refinement on the full dynamic model** (compressible oil, implicit BDF2, step <= {config.max_step_s:g} s
   between the samples, x interpolated by a cubic spline): {opt['refinement']}; residual = simulated
   minus measured force at every measured sample, weighted per test by 1/sigma_test
   ({config.weighting}); the perturbed parameter sets of each Jacobian are simulated as one batch of
   designs. {opt['function_evaluations']} residual and {opt['jacobian_evaluations']} Jacobian evaluations,
   {opt['simulated_designs']} simulated design-segments, {opt['seconds']:.1f} s; last status: {opt['message']}

## Assumptions
- The model is the paper's (eqs. 1-18) as read in `shared/design/damper-model.md`; every parameter
  not calibrated keeps the design's value (`parameters_calibrated_design.csv`, with provenance).
- Each test (and each contiguous segment of it) is simulated from P = 0 at its first sample.
- The intervals assume independent residuals; on real bench data model error makes residuals
  correlated in time and the Jacobian intervals optimistic.
- Friction sign regularised as tanh(v / 1 mm/s) (dynamic solver).
"""
    out.report(text, title=f"{design.name} calibration")

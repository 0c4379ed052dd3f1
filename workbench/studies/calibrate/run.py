"""Orchestration of a ``calibrate`` study: read, calibrate, collect (no prose, no figures)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from workbench.damper import parameter_table
from workbench.identification import (
    assess_model_forms,
    changes_from_base,
    error_concentration,
    interval_marks,
    recovery_table,
)
from workbench.studies.base import StudyContext
from workbench.studies.calibrate.result import Result
from workbench.studies.calibrate.schema import Config, load


def _first_pass_error(fitted: pd.DataFrame) -> pd.DataFrame:
    """Per test, where half of the first pass's (quasi-static) squared error sits."""
    rows = []
    for tid, g in fitted.groupby("test_id", sort=False):
        c = error_concentration(g["x_m"].to_numpy(), (g["force_first_pass_N"] - g["force_measured_N"]).to_numpy())
        rows.append({"test_id": tid, "share": c.share, "sample_fraction": c.sample_fraction,
                     "x_low_m": c.x_low, "x_high_m": c.x_high})
    return pd.DataFrame(rows)


def execute(config: Config, ctx: StudyContext) -> Result:
    """Calibrate the study's design against its bench data (method in
    :mod:`workbench.identification.calibration`)."""
    design, data, params = load(config, ctx.study_path)
    tests = data.tests
    base = config.design.model_copy(update={"overrides": {}, "Ce": None, "Cw": None}).build(ctx.study_path)
    assessment = assess_model_forms(
        design, tests, params, config.solvers, max_step=config.max_step_s, weighting=config.weighting,
        confidence=config.confidence, max_relative_ci=config.identifiability.max_relative_ci,
        collinearity_tol=config.identifiability.collinearity_tol, skip_initial_s=config.data.skip_initial_s,
        bootstrap=config.bootstrap, bootstrap_block_s=config.bootstrap_block_s, seed=config.seed,
        max_nfev=config.max_evaluations, first_pass=config.first_pass)
    res = assessment.best.result
    estimates = _signed_estimates(res.estimates, assessment.signed, interval_marks(assessment))
    holes = design.inlet_positions[0]
    holes = holes[np.isfinite(holes)]
    return Result(
        config=config, design_name=design.name, start_design=design, design_changes=changes_from_base(design, base),
        data=data, data_file=data.first_file, data_header=data.files[0].metadata if len(data.files) == 1 else (),
        n_tests=len(tests),
        n_samples=sum(t.samples for t in tests), time_sources=tuple(sorted({t.time_source for t in tests})),
        estimates=estimates, tests=res.tests, stages=res.convex.stages, correlation=res.correlation,
        identifiability=res.identifiability, fitted=res.fitted,
        recovery=_recovery(estimates, config.known_truth) if config.known_truth else None,
        calibrated_design=res.design, calibrated_parameters=parameter_table(res.design),
        messages=tuple(res.messages), optimizer=dict(res.optimizer), start_choice=dict(res.start_choice),
        first_pass_error=_first_pass_error(res.fitted) if config.first_pass else pd.DataFrame(),
        last_hole_m=float(holes.max()) if holes.size else float("nan"),
        solver=assessment.best.solver, assessment=assessment,
    )


def _signed_estimates(estimates: pd.DataFrame, signed: pd.DataFrame, marks: pd.DataFrame) -> pd.DataFrame:
    """The best form's estimates with the signed interval in ``std_error``, ``ci_low``, ``ci_high``
    and ``relative_ci`` (the Jacobian one kept as ``jacobian_*``), its basis, and the mark of an interval
    the residual checks cannot support (``caution``, ``caution_reason``, ``caution_next_step``:
    :func:`workbench.identification.interval_marks`)."""
    out = estimates.copy()
    for c in ("std_error", "ci_low", "ci_high", "relative_ci"):
        out[f"jacobian_{c}"] = out[c]
    s = signed.set_index("parameter")
    for c in ("std_error", "ci_low", "ci_high", "relative_ci"):
        out[c] = out["parameter"].map(s[c])
    out["interval_basis"] = out["parameter"].map(s["basis"]).fillna("")
    out["interval_widened_by"] = out["parameter"].map(s["widened_by"]).fillna("")
    m = marks.set_index("parameter")
    out["caution"] = out["parameter"].map(m["mark"]).fillna("")
    out["caution_reason"] = out["parameter"].map(m["reason"]).fillna("")
    out["caution_next_step"] = out["parameter"].map(m["next_step"]).fillna("")
    return out


def _recovery(estimates: pd.DataFrame, truth: dict) -> pd.DataFrame:
    """Recovery against the signed intervals, and whether the Jacobian interval alone held the truth."""
    rec = recovery_table(estimates, truth)
    jac = estimates.rename(columns={"ci_low": "_l", "ci_high": "_h", "jacobian_ci_low": "ci_low",
                                    "jacobian_ci_high": "ci_high", "std_error": "_s", "jacobian_std_error": "std_error"})
    rec["true_inside_jacobian_interval"] = recovery_table(jac, truth)["true_inside_interval"]
    return rec

"""Study kind ``pantograph_compare``: the paper's Figs. 10-12 for our pantograph, linear vs nonlinear.

Runs the representative pantograph (:mod:`workbench.pantograph`) with the conventional linear damper
(C = 172 kN s/m, extension only) and with the J6H36-02-00 nonlinear damper: raising (head height
and contact force), operation against a catenary (contact force and its figures) and lowering
(head velocity and acceleration); tables of the figures, a sensitivity of the verdicts to the
parameters the literature does not pin down, and a report stating, for each of the paper's three
claims, whether the model reproduces it and by how much. The pantograph's parameters are chosen
from physics and published data beforehand (its parameter file); nothing here tunes them.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Literal

import numpy as np
import pandas as pd
from pydantic import Field

from workbench.damper import linear_damper
from workbench.errors import InputError, StudyFileError
from workbench.pantograph import (
    Frame,
    aerodynamic_uplift,
    energy_balance,
    load_parameters,
    simulate,
    simulate_operation,
)
from workbench.pantograph.parameter_set import PantographParameters
from workbench.reports import ReportWriter
from workbench.reports.plotting import pyplot
from workbench.studies.base import StudyConfig, StudyContext, StudyModel
from workbench.studies.common import DesignSpec


class DampersSpec(StudyModel):
    """The two dampers compared."""

    linear_C_N_s_per_m: float = Field(default=172e3, gt=0)
    linear_bidirectional: bool = False
    nonlinear: DesignSpec = Field(default_factory=DesignSpec)


class PantographSpec(StudyModel):
    """The pantograph parameter file (default: the representative DSA-type set) and overrides by
    name, in the file's units (deg for angles)."""

    parameters: str | None = None
    overrides: dict[str, float] = Field(default_factory=dict)

    def build(self, study_path: Path, key: str = "pantograph") -> PantographParameters:
        path = None
        if self.parameters is not None:
            path = Path(self.parameters)
            path = path if path.is_absolute() else study_path.parent / path
            if not path.exists():
                raise StudyFileError(study_path, f"{key}.parameters", self.parameters, "pantograph parameter file not found")
        try:
            base = load_parameters(path)
            return base.replace(**{k: _to_si(base, k, v) for k, v in self.overrides.items()})
        except InputError as exc:
            name = next((k for k in self.overrides if repr(k) in str(exc)), None)
            where = f"{key}.overrides" + (f".{name}" if name else "")
            raise StudyFileError(study_path, where, self.overrides.get(name) if name else self.overrides, str(exc)) from None


def _to_si(params: PantographParameters, name: str, value: float) -> float:
    info = params.info.get(name)
    return math.radians(value) if info is not None and info.unit == "deg" else value


class RaisingSpec(StudyModel):
    t_end_s: float = Field(default=14.0, gt=0)
    dt_s: float = Field(default=1e-3, gt=0, le=5e-3)
    settle_band: float | None = Field(default=None, gt=0, lt=1, description="relative; default from the parameter file")
    impact_window_s: float | None = Field(default=None, gt=0)


class LoweringSpec(StudyModel):
    t_end_s: float = Field(default=6.0, gt=0)
    dt_s: float = Field(default=1e-3, gt=0, le=5e-3)
    clearance_m: float | None = Field(default=None, gt=0, description="default from the parameter file")
    clear_time_requirement_s: float | None = Field(default=None, gt=0)


class CatenarySpec(StudyModel):
    """``model: stiffness`` (contact-point stiffness along the span) or ``model: finite_element``
    (workbench.catenary's FE passage)."""

    model: Literal["stiffness", "finite_element"] = "stiffness"
    damping_N_s_per_m: float = Field(default=0.0, ge=0, description="stiffness model: contact-point dashpot")
    parameter_set: str = "en50318"
    element_size_m: float = Field(default=0.25, gt=0)

    def options(self):
        if self.model == "stiffness":
            return "stiffness", {"catenary_damping": self.damping_N_s_per_m}
        return {"model": "finite_element", "parameter_set": self.parameter_set,
                "element_size_m": self.element_size_m}, {}


class OperationSpec(StudyModel):
    speed_km_h: float = Field(default=300.0, gt=0)
    speeds_km_h: list[float] = Field(default_factory=lambda: [250.0, 300.0, 350.0])
    dt_s: float = Field(default=1e-3, gt=0, le=2e-3)
    n_spans: int = Field(default=12, ge=2)
    skip_spans: int = Field(default=4, ge=0)
    band: float = Field(default=0.3, gt=0, lt=1, description="normal band: nominal mean force x (1 -/+ band)")
    lowpass_Hz: float = Field(default=20.0, gt=0)
    catenary: CatenarySpec = Field(default_factory=CatenarySpec)
    cross_check: CatenarySpec | None = None


class SensitivitySpec(StudyModel):
    """Lowering and raising figures against the values the literature leaves open, one at a time
    (the others at the parameter file's values)."""

    enabled: bool = True
    vent_time_constants_s: list[float] = Field(default_factory=lambda: [0.5, 2.0, 4.0])
    working_heights_m: list[float] = Field(default_factory=lambda: [0.9, 1.5, 1.8])
    fill_time_constants_s: list[float] = Field(default_factory=lambda: [1.0, 4.0])
    contact_dampings_N_s_per_m: list[float] = Field(default_factory=lambda: [0.0])


class Config(StudyConfig):
    kind: Literal["pantograph_compare"] = "pantograph_compare"
    dampers: DampersSpec = Field(default_factory=DampersSpec)
    pantograph: PantographSpec = Field(default_factory=PantographSpec)
    raising: RaisingSpec = Field(default_factory=RaisingSpec)
    lowering: LoweringSpec = Field(default_factory=LoweringSpec)
    operation: OperationSpec = Field(default_factory=OperationSpec)
    sensitivity: SensitivitySpec = Field(default_factory=SensitivitySpec)
    claim_thresholds: dict[str, float] = Field(
        default_factory=lambda: {"softer_impact_ratio": 0.9, "raising_time_ratio": 1.1, "half_low": 0.4,
                                 "half_high": 0.6},
        description="what counts as reproducing a claim (see the report)")


def check(config: Config, path) -> None:
    config.pantograph.build(Path(path))
    config.dampers.nonlinear.build(Path(path), "dampers.nonlinear")
    op = config.operation
    if op.skip_spans >= op.n_spans:
        raise StudyFileError(path, "operation.skip_spans", op.skip_spans, f"must be below operation.n_spans = {op.n_spans}")
    for key in ("catenary", "cross_check"):
        spec = getattr(op, key)
        if spec is not None and spec.model == "finite_element":
            from workbench.pantograph.operation import _fe_api

            try:
                _fe_api()
            except InputError as exc:
                raise StudyFileError(path, f"operation.{key}.model", "finite_element", str(exc)) from None
    for k, v in enumerate(op.speeds_km_h):
        if v <= 0:
            raise StudyFileError(path, f"operation.speeds_km_h[{k}]", v, "must be > 0 km/h")
    unknown = set(config.claim_thresholds) - {"softer_impact_ratio", "raising_time_ratio", "half_low", "half_high"}
    if unknown:
        raise StudyFileError(path, "claim_thresholds", sorted(unknown), "unknown threshold names")


COLORS = {"linear": "tab:blue", "nonlinear": "tab:red"}


def run(config: Config, context: StudyContext) -> None:
    path = context.study_path
    params = config.pantograph.build(path)
    dampers = {
        "linear": linear_damper(config.dampers.linear_C_N_s_per_m, bidirectional=config.dampers.linear_bidirectional),
        "nonlinear": config.dampers.nonlinear.build(path, "dampers.nonlinear"),
    }
    labels = {"linear": (f"linear ({config.dampers.linear_C_N_s_per_m / 1e3:g} kN s/m, "
                         f"{'both ways' if config.dampers.linear_bidirectional else 'extension only'})"),
              "nonlinear": f"nonlinear ({config.dampers.nonlinear.base})"}
    writer = ReportWriter(context.out_dir)
    plt = pyplot()
    rc, lc, oc = config.raising, config.lowering, config.operation
    band = rc.settle_band if rc.settle_band is not None else params.settle_band
    clearance = lc.clearance_m if lc.clearance_m is not None else params.clearance_distance
    requirement = lc.clear_time_requirement_s if lc.clear_time_requirement_s is not None else params.clear_time_requirement

    raising = {k: simulate(d, "raising", params, dt=rc.dt_s, t_end=rc.t_end_s, record=True, settle_band=rc.settle_band,
                           impact_window=rc.impact_window_s) for k, d in dampers.items()}
    lowering = {k: simulate(d, "lowering", params, dt=lc.dt_s, t_end=lc.t_end_s, record=True, clearance=lc.clearance_m)
                for k, d in dampers.items()}
    cat_model, cat_kw = oc.catenary.options()
    operation = {k: simulate_operation(d, params, speed_kmh=oc.speed_km_h, catenary=cat_model, dt=oc.dt_s,
                                       n_spans=oc.n_spans, skip_spans=oc.skip_spans, band=oc.band,
                                       cutoff_Hz=oc.lowpass_Hz, **cat_kw) for k, d in dampers.items()}

    # --- tables --------------------------------------------------------------------------------
    raise_tab = _rows(raising, ["time_to_contact_s", "impact_force_N", "settle_time_s", "final_contact_force_N",
                                "damper_x_min_m", "damper_x_max_m", "stroke_ok", "converged"])
    lower_tab = _rows(lowering, ["lowering_time_s", "clear_time_s", "touchdown_velocity_m_s", "peak_deceleration_m_s2",
                                 "touchdown_deceleration_m_s2", "peak_speed_m_s", "damper_x_min_m", "damper_x_max_m",
                                 "stroke_ok", "converged"])
    lower_tab["meets_clear_requirement"] = lower_tab["clear_time_s"] <= requirement
    op_tab = pd.concat([operation[k].figures.assign(damper=k) for k in dampers], ignore_index=True)
    op_tab = op_tab[["damper"] + [c for c in op_tab.columns if c != "damper"]]
    energy_tab = pd.DataFrame([{"case": k, **{e: float(v[0]) for e, v in energy_balance(r).items()}}
                               for k, r in lowering.items()])
    speeds_tab = _speed_table(dampers, params, oc, cat_model, cat_kw, operation)
    cross = None
    if oc.cross_check is not None:
        cm, ckw = oc.cross_check.options()
        cross = {k: simulate_operation(d, params, speed_kmh=oc.speed_km_h, catenary=cm, dt=oc.dt_s, n_spans=oc.n_spans,
                                       skip_spans=oc.skip_spans, band=oc.band, cutoff_Hz=oc.lowpass_Hz, record=False, **ckw)
                 for k, d in dampers.items()}
        cross_tab = pd.concat([cross[k].figures.assign(damper=k) for k in dampers], ignore_index=True)
        cross_tab = cross_tab[["damper"] + [c for c in cross_tab.columns if c != "damper"]]
    sens = _sensitivity(dampers, params, config) if config.sensitivity.enabled else None

    md_raise = writer.table("raising", raise_tab)
    md_lower = writer.table("lowering", lower_tab)
    md_op = writer.table("operation", op_tab)
    md_speeds = writer.table("operation_speeds", speeds_tab)
    md_energy = writer.table("lowering_energy", energy_tab, float_format=".6g")
    md_cross = writer.table("operation_cross_check", cross_tab) if cross is not None else ""
    if cross is not None and len(oc.speeds_km_h) > 1:
        # the "damper on the FE catenary": the same comparison against speed
        cross_speeds = _speed_table(dampers, params, oc, cm, ckw, cross)
        md_cross += ("\nAcross speeds on the same catenary (`operation_cross_check_speeds.csv`):\n\n"
                     + writer.table("operation_cross_check_speeds", cross_speeds)
                     + "\n![contact quality against speed](operation_vs_speed.png)\n")
        writer.figure("operation_vs_speed", _fig_speeds(plt, labels, speeds_tab, cross_speeds, oc))
    md_params = writer.table("pantograph_parameters", params.table())
    md_sens = {k: writer.table(f"sensitivity_{k}", v) for k, v in (sens or {}).items()}

    # --- figures -------------------------------------------------------------------------------
    writer.figure("fig10_raising", _fig_raising(plt, labels, raising, params, band))
    writer.figure("fig11_operation", _fig_operation(plt, labels, operation, params))
    writer.figure("fig12_lowering", _fig_lowering(plt, labels, lowering))
    writer.figure("lowering_stroke", _fig_lowering_stroke(plt, labels, lowering, dampers["nonlinear"], params, clearance))
    writer.figure("frame_geometry", _fig_geometry(plt, params, dampers["nonlinear"]))

    claims = _claims(raise_tab, lower_tab, op_tab, config.claim_thresholds)
    md_claims = writer.table("claims", claims)
    text = _report(config, params, claims, md_claims, md_raise, md_lower, md_op, md_speeds, md_energy, md_cross,
                   md_params, md_sens, raising, lowering, operation, cross, requirement, clearance, band, oc)
    writer.report(text, title="Pantograph: linear vs nonlinear damper")


# --- helpers ------------------------------------------------------------------------------------
def _rows(results: dict, columns: list[str]) -> pd.DataFrame:
    return pd.DataFrame([{"damper": k, **r.metrics.iloc[0][columns].to_dict()} for k, r in results.items()])


def _fig_speeds(plt, labels, stiffness_tab, fe_tab, oc):
    """Contact-force standard deviation and share in the normal band against speed, both catenaries."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for tab, style, cat in ((stiffness_tab, "--", oc.catenary.model.replace("_", "-")),
                            (fe_tab, "-", oc.cross_check.model.replace("_", "-"))):
        for k, g in tab.groupby("damper", sort=False):
            axes[0].plot(g["speed_km_h"], g["std_N"], style, marker="o", label=f"{labels.get(k, k)}, {cat}")
            axes[1].plot(g["speed_km_h"], g["in_band_percent"], style, marker="o", label=f"{labels.get(k, k)}, {cat}")
    axes[0].set(xlabel="speed [km/h]", ylabel="contact-force std [N]", title="standard deviation (20 Hz)")
    axes[1].set(xlabel="speed [km/h]", ylabel="time in the normal band [%]", title="share in the normal band")
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[1].legend(fontsize=8)
    return fig


def _speed_table(dampers, params, oc: OperationSpec, cat_model, cat_kw, headline) -> pd.DataFrame:
    rows = []
    for v in oc.speeds_km_h:
        for k, d in dampers.items():
            r = headline[k] if v == oc.speed_km_h else simulate_operation(
                d, params, speed_kmh=v, catenary=cat_model, dt=oc.dt_s, n_spans=oc.n_spans, skip_spans=oc.skip_spans,
                band=oc.band, cutoff_Hz=oc.lowpass_Hz, record=False, **cat_kw)
            f = r.figures.iloc[0]
            rows.append({"speed_km_h": v, "damper": k, "nominal_N": r.nominal_force_N, "mean_N": f.mean_N,
                         "std_N": f.std_N, "actual_max_N": f.actual_max_N, "actual_min_N": f.actual_min_N,
                         "loss_of_contact_percent": f.loss_of_contact_percent, "in_band_percent": f.in_band_percent,
                         "converged": bool(f.converged)})
    return pd.DataFrame(rows)


def _sensitivity(dampers, params, config: Config) -> dict[str, pd.DataFrame]:
    """One value at a time from the parameter set: lowering against the vent time constant and the
    working height, raising against the fill time constant and the contact-point damping."""
    s, lc, rc = config.sensitivity, config.lowering, config.raising
    lowering_cases = ([("vent_time_constant", v) for v in s.vent_time_constants_s]
                      + [("working_height", v) for v in s.working_heights_m])
    rows = []
    for name, value in lowering_cases:
        p = params.replace(**{name: value})
        t_end = max(lc.t_end_s, 4 * p.vent_time_constant + 4)
        m = {k: simulate(d, "lowering", p, dt=lc.dt_s, t_end=t_end, clearance=lc.clearance_m).metrics.iloc[0]
             for k, d in dampers.items()}
        rows.append({"varied": name, "value": value,
                     "lowering_time_linear_s": m["linear"].lowering_time_s,
                     "lowering_time_nonlinear_s": m["nonlinear"].lowering_time_s,
                     "ratio_nonlinear_to_linear": m["nonlinear"].lowering_time_s / m["linear"].lowering_time_s,
                     "clear_time_linear_s": m["linear"].clear_time_s, "clear_time_nonlinear_s": m["nonlinear"].clear_time_s,
                     "touchdown_linear_m_s": m["linear"].touchdown_velocity_m_s,
                     "touchdown_nonlinear_m_s": m["nonlinear"].touchdown_velocity_m_s})
    out = {"lowering": pd.DataFrame(rows)}
    raising_cases = ([("fill_time_constant", v) for v in s.fill_time_constants_s]
                     + [("contact_wire_impedance", v) for v in s.contact_dampings_N_s_per_m])
    rows = []
    for name, value in raising_cases:
        p = params.replace(**{name: value})
        t_end = max(rc.t_end_s, 6 * p.fill_time_constant + 4)
        m = {k: simulate(d, "raising", p, dt=rc.dt_s, t_end=t_end, settle_band=rc.settle_band,
                         impact_window=rc.impact_window_s).metrics.iloc[0] for k, d in dampers.items()}
        rows.append({"varied": name, "value": value,
                     "impact_linear_N": m["linear"].impact_force_N, "impact_nonlinear_N": m["nonlinear"].impact_force_N,
                     "impact_ratio": m["nonlinear"].impact_force_N / m["linear"].impact_force_N,
                     "contact_time_linear_s": m["linear"].time_to_contact_s,
                     "contact_time_nonlinear_s": m["nonlinear"].time_to_contact_s,
                     "settle_linear_s": m["linear"].settle_time_s, "settle_nonlinear_s": m["nonlinear"].settle_time_s})
    out["raising"] = pd.DataFrame(rows)
    return out


def _claims(raise_tab, lower_tab, op_tab, th) -> pd.DataFrame:
    r = raise_tab.set_index("damper")
    lo = lower_tab.set_index("damper")
    op = op_tab.set_index("damper")
    impact_ratio = r.loc["nonlinear", "impact_force_N"] / r.loc["linear", "impact_force_N"]
    contact_ratio = r.loc["nonlinear", "time_to_contact_s"] / r.loc["linear", "time_to_contact_s"]
    settle_ratio = r.loc["nonlinear", "settle_time_s"] / r.loc["linear", "settle_time_s"]
    softer = impact_ratio <= th["softer_impact_ratio"]
    # NaN (a design that did not settle within the run) fails the comparison
    not_longer = bool(np.all(np.asarray([contact_ratio, settle_ratio]) <= th["raising_time_ratio"]))
    std_ratio = op.loc["nonlinear", "std_N"] / op.loc["linear", "std_N"]
    band_gain = op.loc["nonlinear", "in_band_percent"] - op.loc["linear", "in_band_percent"]
    peak_ratio = op.loc["nonlinear", "actual_max_N"] / op.loc["linear", "actual_max_N"]
    better = (std_ratio < 1.0) and (band_gain > 0.0) and (peak_ratio < 1.0)
    low_ratio = lo.loc["nonlinear", "lowering_time_s"] / lo.loc["linear", "lowering_time_s"]
    halved = th["half_low"] <= low_ratio <= th["half_high"]

    def verdict(ok, partly=False):
        return "reproduced" if ok else ("partly" if partly else "not reproduced")

    return pd.DataFrame([
        {"claim": "1. raising: softer first contact, raising time not longer",
         "verdict": verdict(softer and not_longer, softer or not_longer),
         "measure": f"impact force ratio {impact_ratio:.3f}; time-to-contact ratio {contact_ratio:.3f}; settle-time ratio {settle_ratio:.3f}",
         "criterion": f"impact ratio <= {th['softer_impact_ratio']:g} and time ratios <= {th['raising_time_ratio']:g}"},
        {"claim": "2. operation: better contact quality",
         "verdict": verdict(better, (std_ratio < 1.0) or (band_gain > 0.0) or (peak_ratio < 1.0)),
         "measure": f"std ratio {std_ratio:.3f}; in-band share {band_gain:+.1f} points; actual-max ratio {peak_ratio:.3f}",
         "criterion": "lower std, larger share in the normal band and a lower actual maximum"},
        {"claim": "3. lowering: lowering time cut nearly in half",
         "verdict": verdict(halved, low_ratio < 1.0),
         "measure": f"lowering-time ratio {low_ratio:.3f}",
         "criterion": f"{th['half_low']:g} <= ratio <= {th['half_high']:g} ('partly' if shorter but not by that much)"},
    ])


def _fig_raising(plt, labels, results, params, band):
    fig, (a, b) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    for k, r in results.items():
        a.plot(r.t, r.history["z"][0], color=COLORS[k], label=labels[k])
        b.plot(r.t, r.history["contact_force"][0], color=COLORS[k], label=labels[k])
    a.axhline(params.working_height, color="0.5", ls=":", lw=1, label="unloaded contact wire")
    F = params.static_contact_force
    b.axhspan(F * (1 - band), F * (1 + band), color="0.85", zorder=0, label=f"static force +-{band:.0%}")
    a.set_ylabel("head height above housed [m]")
    b.set_ylabel("contact force [N]")
    b.set_xlabel("time from the raise command [s]")
    a.set_title("(a) collector-head height while raising")
    b.set_title("(b) contact force while raising")
    a.legend(loc="lower right", fontsize=8)
    b.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    return fig


def _fig_operation(plt, labels, results, params):
    fig, ax = plt.subplots(figsize=(9, 4.2))
    any_r = next(iter(results.values()))
    lo, hi = any_r.figures.band_low_N[0], any_r.figures.band_high_N[0]
    ax.axhspan(lo, hi, color="0.88", zorder=0, label=f"normal band {lo:.0f}-{hi:.0f} N")
    for k, r in results.items():
        w = r.window
        ax.plot(r.position_m[w], r.contact_force_filtered[0, w], color=COLORS[k], lw=1, label=labels[k])
    ax.axhline(any_r.nominal_force_N, color="0.4", ls=":", lw=1, label=f"nominal mean {any_r.nominal_force_N:.0f} N")
    span = params.span_length
    s0, s1 = any_r.position_m[any_r.window][[0, -1]]
    for s in np.arange(math.ceil(s0 / span) * span, s1 + 1e-9, span):
        ax.axvline(s, color="0.7", lw=0.6)
    ax.set_xlabel("position along the line [m] (supports: grey lines)")
    ax.set_ylabel("contact force, 20 Hz low-pass [N]")
    ax.set_title(f"Contact force in operation at {any_r.speed_kmh:g} km/h ({any_r.model} catenary)")
    ax.legend(fontsize=8, loc="upper right", ncol=2)
    fig.tight_layout()
    return fig


def _fig_lowering(plt, labels, results):
    fig, (a, b) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    for k, r in results.items():
        a.plot(r.t, r.history["vz"][0], color=COLORS[k], label=labels[k])
        b.plot(r.t, r.history["az"][0], color=COLORS[k], label=labels[k], lw=0.9)
        t_h = r.metrics.lowering_time_s[0]
        if np.isfinite(t_h):
            a.axvline(t_h, color=COLORS[k], ls=":", lw=1)
            b.axvline(t_h, color=COLORS[k], ls=":", lw=1)
    a.set_ylabel("head velocity [m/s] (up +)")
    b.set_ylabel("head acceleration [m/s^2] (up +)")
    b.set_xlabel("time from the lower command [s] (dotted: touchdown)")
    a.set_title("(a) velocity of the head-suspension joint while lowering")
    b.set_title("(b) acceleration while lowering (the spike is the buffer at touchdown)")
    hi = max(np.nanmax(r.history["az"][0][r.t < np.nan_to_num(r.metrics.lowering_time_s[0], nan=r.t[-1])]) for r in results.values())
    lo = min(np.nanmin(r.history["az"][0]) for r in results.values())
    b.set_ylim(min(lo, -1.0) * 1.1, max(3.0 * hi, 5.0))
    a.legend(fontsize=8)
    fig.tight_layout()
    return fig


def _fig_lowering_stroke(plt, labels, results, design, params, clearance):
    fig, (a, b) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for k, r in results.items():
        a.plot(r.t, r.history["z"][0], color=COLORS[k], label=labels[k])
        b.plot(r.t, 1e3 * r.history["damper_x"][0], color=COLORS[k], label=labels[k])
    a.axhline(params.working_height - clearance, color="0.5", ls=":", lw=1, label=f"clear of the wire ({clearance * 1e3:.0f} mm)")
    holes = 1e3 * design.inlet_positions[0]
    holes = holes[np.isfinite(holes)]
    b.axhspan(holes.min(), holes.max(), color="0.9", zorder=0, label="inlet holes being covered")
    half = 1e3 * float(design.params["s_a"][0]) / 2
    b.axhline(half, color="k", lw=0.8, ls="--", label="end of stroke")
    a.set_ylabel("head height [m]")
    b.set_ylabel("damper x [mm] (+ = extended)")
    b.set_xlabel("time from the lower command [s]")
    a.legend(fontsize=8)
    b.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    return fig


def _fig_geometry(plt, params, design):
    frame = Frame(params)
    th = np.linspace(frame.theta_housed, frame.theta_top, 400)
    st = frame.state(th)
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    a.plot(st.z, 1e3 * st.x, color="k")
    holes = 1e3 * design.inlet_positions[0]
    for h in holes[np.isfinite(holes)]:
        a.axhline(h, color="tab:red", lw=0.6, alpha=0.6)
    a.axvline(params.working_height, color="0.5", ls=":", label="working height")
    a.set_xlabel("head height above housed [m]")
    a.set_ylabel("damper x [mm] (red: inlet holes covered above)")
    a.legend(fontsize=8)
    b.plot(st.z, -1.0 / st.lever_ratio, color="k")
    b.set_xlabel("head height above housed [m]")
    b.set_ylabel("|dz_head / dx_damper| [-]")
    b.set_title("lever ratio from the frame geometry")
    fig.tight_layout()
    return fig


def _change(new: float, old: float) -> str:
    """'12.3 % lower' / '4.0 % higher' of ``new`` against ``old``."""
    if not (np.isfinite(new) and np.isfinite(old)) or old == 0:
        return "not comparable"
    d = 100.0 * (new / old - 1.0)
    return f"{abs(d):.1f} % {'lower' if d < 0 else 'higher'}"


def _mechanisms(raising, lowering, operation, params) -> dict:
    """Numbers behind the verdicts, read from the runs (not asserted beforehand)."""
    frame = Frame(params)
    out = {}
    r = raising["nonlinear"]
    t_c = r.metrics.time_to_contact_s[0]
    before = r.t < t_c if np.isfinite(t_c) else np.ones_like(r.t, dtype=bool)
    out["raise_damper_N"] = float(np.max(np.abs(r.history["damper_force"][0][before])))
    th_c = frame.theta_at_height(params.working_height)
    st_c = frame.state(th_c)
    out["raise_lever"] = float(-st_c.lever_ratio)
    out["raise_damper_head_N"] = out["raise_damper_N"] * out["raise_lever"]
    out["contact_speed"] = {k: float(np.interp(v.metrics.time_to_contact_s[0], v.t, v.history["vz"][0]))
                            for k, v in raising.items()}
    out["weight_head_N"] = float(st_c.head_weight)
    lo = lowering["linear"]
    released = lo.history["contact_force"][0] <= 0.0
    out["release_time"] = float(lo.t[np.argmax(released)]) if released.any() else float("nan")
    op = operation["nonlinear"]
    if op.damper_force is not None:
        w = op.window
        out["op_damper_N"] = float(np.max(np.abs(op.damper_force[0, w])))
        out["op_x_mm"] = (1e3 * float(op.damper_x[0, w].min()), 1e3 * float(op.damper_x[0, w].max()))
    return out


def _report(config, params, claims, md_claims, md_raise, md_lower, md_op, md_speeds, md_energy, md_cross, md_params,
            md_sens, raising, lowering, operation, cross, requirement, clearance, band, oc) -> str:
    wp = operation["nonlinear"].working_point
    lo = {k: r.metrics.iloc[0] for k, r in lowering.items()}
    ra = {k: r.metrics.iloc[0] for k, r in raising.items()}
    opf = {k: r.figures.iloc[0] for k, r in operation.items()}
    frame = Frame(params)
    st_w = frame.state(wp.theta)
    levers = -1.0 / frame.lever_ratio(np.linspace(frame.theta_housed, frame.theta_top, 200))
    mech = _mechanisms(raising, lowering, operation, params)
    verdict = dict(zip(claims["claim"].str[:1], claims["verdict"]))
    cat_note = ("stiffness model k(s) = k0 [1 + a cos(2 pi s/L) + b cos(2 pi (s - s_d)/L_d)], "
                f"k0 = {params.catenary_stiffness:.0f} N/m, a = {params.catenary_span_variation:g}, "
                f"b = {params.catenary_dropper_variation:g}, L = {params.span_length:g} m, L_d = {params.dropper_spacing:g} m"
                + (f", contact dashpot {oc.catenary.damping_N_s_per_m:g} N s/m" if oc.catenary.damping_N_s_per_m else "")
                if oc.catenary.model == "stiffness" else
                f"finite-element catenary '{oc.catenary.parameter_set}' (workbench.catenary)")
    meets = [k for k in ("linear", "nonlinear") if lo[k].clear_time_s <= requirement]
    meets_txt = {2: "met by both", 1: f"met by the {meets[0]} damper only" if meets else "", 0: "met by neither"}[len(meets)]
    sens_txt = ""
    if md_sens:
        sens_txt = f"""
## How robust the verdicts are
The vent time constant and the working height are the two values the published data leave open
and the lowering depends on most; the fill time constant and the wire's damping at the contact
point set the raising impact. One value varied at a time (`varied`, `value`), every other at the
parameter file's value (vent {params.vent_time_constant:g} s, working height {params.working_height:g} m,
fill {params.fill_time_constant:g} s, contact damping {params.contact_wire_impedance:g} N s/m).

Lowering (`sensitivity_lowering.csv`):

{md_sens.get('lowering', '')}
Raising (`sensitivity_raising.csv`; blank: the force had not settled by the end of the run):

{md_sens.get('raising', '')}"""
    cross_txt = ""
    if cross is not None:
        cf = {k: r.figures.iloc[0] for k, r in cross.items()}
        cross_sentence = (f"On it the nonlinear damper's standard deviation is {_change(cf['nonlinear'].std_N, cf['linear'].std_N)} "
                          f"than the linear one's, its in-band share {cf['nonlinear'].in_band_percent - cf['linear'].in_band_percent:+.1f} "
                          f"points and its actual maximum {_change(cf['nonlinear'].actual_max_N, cf['linear'].actual_max_N)}.")
        how = ("the damper enters as the lower-frame element with its full force law: stroke from the working "
               "point and chamber pressure with the oil's compressibility, advanced once per time step"
               if oc.cross_check.model == "finite_element" else "")
        cross_txt = f"""
### Cross-check on the {oc.cross_check.model.replace('_', '-')} catenary
Same pantograph and dampers at {oc.speed_km_h:g} km/h on the `{oc.cross_check.parameter_set}` catenary of
`workbench.catenary`; {how}. Statistics over its central spans (`operation_cross_check.csv`):

{md_cross}
{cross_sentence}
"""
    op_damper = ""
    if "op_damper_N" in mech:
        op_damper = (f" In this run its stroke stays within {mech['op_x_mm'][0]:.1f}..{mech['op_x_mm'][1]:.1f} mm and its force "
                     f"within ±{mech['op_damper_N']:.0f} N, i.e. ±{mech['op_damper_N'] * wp.lever:.1f} N on the lower frame.")
    return f"""# The pantograph around the damper: linear vs nonlinear (the paper's section 4)

{config.description}

The paper compares, in its Figs. 10–12, a conventional linear damper (C = 172 kN s/m, extension
only) with its nonlinear J6H36-02-00 damper in a pantograph it does not publish. This study puts
both dampers into **our** representative high-speed single-arm pantograph, whose every parameter
was chosen from physics and published data before the comparison was run (table at the end;
`workbench/pantograph/parameters/dsa_representative.yaml`), and reports what follows.

## Verdicts on the paper's three claims

{md_claims}
- **1. Raising ({verdict['1']}).** First contact {ra['linear'].time_to_contact_s:.2f} s (linear) and
  {ra['nonlinear'].time_to_contact_s:.2f} s (nonlinear) after the raise command; peak contact force
  {ra['linear'].impact_force_N:.0f} N and {ra['nonlinear'].impact_force_N:.0f} N: the nonlinear damper's is
  {_change(ra['nonlinear'].impact_force_N, ra['linear'].impact_force_N)}. The force settles within ±{band:.0%} of
  {params.static_contact_force:g} N at {ra['linear'].settle_time_s:.2f} s and {ra['nonlinear'].settle_time_s:.2f} s.
  Why: on the way up the nonlinear damper is in compression, where its force reached at most
  {mech['raise_damper_N']:.0f} N at the damper, {mech['raise_damper_head_N']:.1f} N at the head through the
  lever 1/{1 / mech['raise_lever']:.0f}; the frame's weight referred to the head is {mech['weight_head_N']:.0f} N and the
  bellows surplus that accelerates it grows to tens of newtons, so the head meets the wire at
  {mech['contact_speed']['linear']:.2f} m/s (linear) and {mech['contact_speed']['nonlinear']:.2f} m/s (nonlinear).
  After the impact the head rebounds (damper extension): the linear damper brakes that, the
  nonlinear one, all holes open at the working height, hardly does (`fig10_raising.png`).
- **2. Operation ({verdict['2']}).** At {oc.speed_km_h:g} km/h: contact-force standard deviation
  {opf['linear'].std_N:.1f} N (linear) and {opf['nonlinear'].std_N:.1f} N (nonlinear,
  {_change(opf['nonlinear'].std_N, opf['linear'].std_N)}); share of time in the normal band
  {opf['linear'].in_band_percent:.1f} % and {opf['nonlinear'].in_band_percent:.1f} %; actual maximum
  {opf['linear'].actual_max_N:.0f} N and {opf['nonlinear'].actual_max_N:.0f} N. Why: at the working height the
  damper sits at x = {wp.damper_x * 1e3:.1f} mm, below its first inlet hole, where its force is mostly seal
  friction; the linear damper gives the lower frame C r^2 = {172e3 * wp.lever**2:.0f} N s/m (the published DSA380
  lower-frame damping is 70 N s/m).{op_damper}
- **3. Lowering ({verdict['3']}).** Housed after {lo['linear'].lowering_time_s:.2f} s (linear) and
  {lo['nonlinear'].lowering_time_s:.2f} s (nonlinear): ratio {lo['nonlinear'].lowering_time_s / lo['linear'].lowering_time_s:.3f}.
  Clear of the wire ({clearance * 1e3:.0f} mm below it) after {lo['linear'].clear_time_s:.2f} s and
  {lo['nonlinear'].clear_time_s:.2f} s (requirement {requirement:g} s: {meets_txt}). Touchdown at
  {lo['linear'].touchdown_velocity_m_s:.2f} and {lo['nonlinear'].touchdown_velocity_m_s:.2f} m/s. Both start the same
  way: the bellows vents until the weight wins (the head leaves the wire {mech['release_time']:.2f} s after the
  command). Then the nonlinear damper lets the head fall fast while its holes are open, brakes it as
  they are covered and ends on its constant orifice alone, whose force grows as the square of the
  speed (`lowering_stroke.png`); the time it saves is what the fast first part gains.

## Figures
- `fig10_raising.png` — the paper's Fig. 10: (a) head height, (b) contact force while raising.
- `fig11_operation.png` — the paper's Fig. 11: contact force in operation with the normal band.
- `fig12_lowering.png` — the paper's Fig. 12: (a) velocity, (b) acceleration of the head-suspension
  joint while lowering.
- `lowering_stroke.png` — head height and damper stroke while lowering, with the inlet-hole zone.
- `frame_geometry.png` — damper stroke and lever ratio against head height.

![raising](fig10_raising.png)

![operation](fig11_operation.png)

![lowering](fig12_lowering.png)

![stroke](lowering_stroke.png)

![geometry](frame_geometry.png)

## Raising (`raising.csv`)
Time from the raise command; impact force = peak contact force within {params.impact_window:g} s of
first contact; settle time = until the force stays within ±{band:.0%} of the static
{params.static_contact_force:g} N (for at least 1 s before the end of the run).

{md_raise}
## Lowering (`lowering.csv`)
Time from the lower command; lowering time = first contact with the housed-position buffer; clear
time = head {clearance * 1e3:.0f} mm below the (relaxing) contact wire; peak deceleration = largest
upward head acceleration before touchdown (the damper's braking); touchdown deceleration = on the
buffer.

{md_lower}
Energy balance of the lowering runs [J] (`lowering_energy.csv`): potential energy lost + bellows
work = kinetic energy + damper dissipation + buffer (stored and dissipated) + work on the contact
(`-contact_on_frame`: the contact springs' change and the wire's dissipation); `residual` is what
is left over (round-off and the step iteration's tolerance).

{md_energy}
## Operation (`operation.csv`, `operation_speeds.csv`)
{cat_note}; {oc.n_spans} spans, the first {oc.skip_spans} left out (start-up transient); contact
force low-pass filtered at {oc.lowpass_Hz:g} Hz (zero-phase Butterworth, the FE catenary's filter);
loss of contact from the raw force. Normal band: nominal mean force (static {params.static_contact_force:g} N +
aerodynamic {float(aerodynamic_uplift(oc.speed_km_h, params)):.1f} N) × (1 ∓ {oc.band:g}) — the paper's
"normal contact zone" comes from a reference not in hand; the half-width matches the TSI limit
σ ≤ 0.3 Fm. The mean force can differ between dampers: an extension-only damper rectifies the
frame's oscillation into a net upward force.

{md_op}
Across speeds:

{md_speeds}{cross_txt}
{sens_txt}
## The model, and what it rests on
- Frame: one degree of freedom (lower-arm angle), Lagrange's equation with the generalised inertia
  of the lower arm, upper arm, elbow and head (`workbench/pantograph/frame.py`); the upper arm is
  guided so that the head moves vertically (the coupling rod's four-bar idealised). At the
  working height the inertia referred to the head is {st_w.head_inertia:.1f} kg (the DSA380
  three-mass model sums to 18.9 kg) and gravity referred to the head is {st_w.head_weight:.0f} N.
- Damper: between the base frame and a crank on the lower-arm shaft; its stroke
  ({1e3 * params.damper_stroke:.0f} mm) spans the {params.max_extension_height:g} m head travel with 1 mm to spare at
  each end; lever ratio |dx/dz| between 1/{levers.max():.0f} and 1/{levers.min():.0f} over the travel
  (1/{1 / -frame.state(frame.theta_housed).lever_ratio:.0f} housed), 1/{1 / wp.lever:.1f} at the working height.
  The nonlinear damper with its oil compressibility (implicit pressure step every time step).
- Bellows through an ideal constant-force cam: static force {params.static_contact_force:g} N at every height at
  the set pressure; pressure first order, fill {params.fill_time_constant:g} s, vent {params.vent_time_constant:g} s.
  A real bellows also loses pressure as it expands while raising (supply-limited), which slows the
  head before contact; the first-order model leaves that out, so raising impacts here are hard.
- Housed buffer: one-sided spring–damper at the head ({params.buffer_stiffness:g} N/m,
  {params.buffer_damping:g} N s/m). Contact when raising: the head suspension ({params.head_stiffness:g} N/m)
  against the wire (stiffness {params.catenary_stiffness:g} N/m in parallel with its point impedance
  {params.contact_wire_impedance:g} N s/m; massless).
- Operation: the DSA380 three-mass data (shared/reference/en50318-2002.md), the damper through the
  lever ratio at the working height with its full force law, static uplift on the lower frame and
  aerodynamic uplift on the head.
- Integration: fixed step, every design at once; a symmetric discrete-gradient scheme for the frame
  (energy balance to round-off, table above), midpoint rule for the three-mass chain.

Parameters (`pantograph_parameters.csv`):

{md_params}
## Left open
- The paper's own pantograph is not in hand; a different frame, lever ratio or bellows law gives
  other numbers (see the sensitivity tables).
- The bellows is first order (no pressure–volume coupling, no raising throttle on the flow); the
  cam is ideal; frame joints have no friction.
- Sources marked "assumed" in the parameter table are engineering choices, not data.
"""

"""Study kind ``en50318_validation``: the FE catenary against the EN 50318 reference case.

Runs the reference two-mass pantograph on the reference catenary at the reference speeds (250
and 300 km/h), compares every EN 50318 statistic with its acceptance range, and writes the
contact-force histories, the uplift at the supports and a report. Values outside their range are
reported as such; one-at-a-time runs of the [?]-marked assumptions (diagnostics, never adopted)
show what would explain them. The 2015 benchmark catenary is run at 275 and 320 km/h and its
figures reported (its result bands are not in hand).

Only orchestration lives here: the physics is in :mod:`workbench.catenary`.
"""

from __future__ import annotations

import time
from typing import Literal

import numpy as np
import pandas as pd
from pydantic import Field

from workbench.catenary import (
    Catenary,
    LumpedPantograph,
    compare_with_ranges,
    contact_statistics,
    load_parameter_set,
    parameter_set_names,
    reference_pantograph,
    simulate_passage,
)
from workbench.catenary.postprocess import STATISTICS
from workbench.errors import StudyFileError, unknown_name_message
from workbench.reports import ReportWriter
from workbench.reports.plotting import pyplot
from workbench.studies.base import StudyConfig, StudyContext, StudyModel

#: Diagnostic variants of the EN 50318 model (one [?] assumption changed each); never adopted.
SENSITIVITY_CASES = {
    "uplift_mid_range": "constant uplift 115 N, the middle of the mean-force range (what the ranges imply)",
    "no_presag": "no contact-wire pre-sag (the pre-sag shape is [?])",
    "linear_droppers": "droppers that also push (no slack)",
    "benchmark_masses": "dropper and clamp masses of the 2015 benchmark (0.117 kg/m, 0.165/0.195 kg)",
    "steady_arms_hold": "steady arms hold the contact wire at the design height (static design)",
}


class CatenaryRun(StudyModel):
    """One catenary of the study and the speeds it is run at."""

    parameter_set: str = Field(description="name of a shipped catenary parameter set")
    speeds_kmh: list[float] | None = Field(default=None, min_length=1, description="default: the set's speeds")
    n_spans: int | None = Field(default=None, ge=3, description="override the number of spans")


class Config(StudyConfig):
    kind: Literal["en50318_validation"] = "en50318_validation"
    catenaries: list[CatenaryRun] = Field(
        default_factory=lambda: [CatenaryRun(parameter_set="en50318"), CatenaryRun(parameter_set="benchmark2015")],
        min_length=1,
    )
    element_size_m: float = Field(default=0.25, gt=0, le=5.0)
    time_step_s: float = Field(default=1e-3, gt=0, le=0.01)
    contact_stiffness_N_per_m: float = Field(default=50e3, gt=0)
    central_spans: int | None = Field(default=None, ge=1, description="default: the set's analysis.central_spans")
    sensitivity: list[str] = Field(default_factory=lambda: list(SENSITIVITY_CASES))
    workers: int = Field(default=2, ge=1, le=64, description="processes running independent passages")
    convergence_check: bool = Field(
        default=False, description="rerun the reference case at its highest speed with half the element size and half the time step"
    )


def check(config: Config, path) -> None:
    names = parameter_set_names()
    for i, run in enumerate(config.catenaries):
        if run.parameter_set not in names:
            raise StudyFileError(path, f"catenaries[{i}].parameter_set", run.parameter_set,
                                 unknown_name_message("catenary parameter set", run.parameter_set, names))
        for j, v in enumerate(run.speeds_kmh or []):
            if not v > 0:
                raise StudyFileError(path, f"catenaries[{i}].speeds_kmh[{j}]", v, "must be > 0 km/h")
    for i, case in enumerate(config.sensitivity):
        if case not in SENSITIVITY_CASES:
            raise StudyFileError(path, f"sensitivity[{i}]", case, unknown_name_message("sensitivity case", case, SENSITIVITY_CASES))


# ---------------------------------------------------------------------------------------------


def _passage(pset_name: str, overrides: dict, element_size_m: float, speed: float, time_step_s: float,
             contact_stiffness: float, central: int, extra_uplifts=()):
    """One passage (a task): the reference pantograph, plus constant-uplift variants batched with it."""
    t0 = time.perf_counter()
    pset = load_parameter_set(pset_name)
    cat = Catenary.from_parameters(pset, element_size_m=element_size_m, **overrides)
    variants = [reference_pantograph(pset, speed, name="adopted")]
    for F0 in extra_uplifts:
        variants.append(reference_pantograph(pset, speed, uplift_force_N=F0, name=f"uplift {F0:g} N"))
    batch = LumpedPantograph.stack(variants)
    res = simulate_passage(cat, batch, speed, time_step_s=time_step_s, contact_stiffness_N_per_m=contact_stiffness,
                           central_spans=central, filter_cutoff_Hz=float(pset.analysis["filter_cutoff_Hz"]),
                           filter_order=int(pset.analysis["filter_order"]))
    stats = contact_statistics(res)
    stats.insert(2, "uplift_force_N", batch.total_uplift_N)
    info = {"catenary": pset_name, "speed_kmh": speed, "variants": res.n_variants, "steps": res.time_s.size,
            "simulated_s": res.simulated_time_s, "wall_s": time.perf_counter() - t0, "free_dofs": cat.n_dof,
            "element_size_m": element_size_m, "time_step_s": time_step_s}
    return res, stats, info


def _execute(tasks: dict, workers: int) -> dict:
    """Run independent passages, on a small process pool when ``workers > 1``."""
    if workers <= 1 or len(tasks) <= 1:
        return {key: _passage(*args) for key, args in tasks.items()}
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    # longest first, for an even load: cost ~ DOFs x steps ~ 1 / (element size x time step x speed)
    order = sorted(tasks, key=lambda k: tasks[k][2] * tasks[k][4] * tasks[k][3])
    with ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("fork")) as pool:
        futures = {key: pool.submit(_passage, *tasks[key]) for key in order}
        return {key: futures[key].result() for key in tasks}


def _force_figure(plt, results: dict, title: str, ranges=None):
    speeds = list(results)
    fig, axes = plt.subplots(len(speeds), 1, figsize=(11, 3.2 * len(speeds)), squeeze=False)
    for ax, speed in zip(axes[:, 0], speeds):
        r = results[speed]
        x0, x1 = r.analysis_window_m
        ax.plot(r.position_m, r.contact_force_N[:, 0], color="0.75", lw=0.5, label="raw")
        ax.plot(r.position_m, r.contact_force_filtered_N[:, 0], color="tab:blue", lw=1.0, label="filtered 20 Hz")
        ax.axvspan(x0, x1, color="tab:green", alpha=0.08, label="assessed (central spans)")
        for s in r.support_positions_m:
            ax.axvline(s, color="k", lw=0.3, alpha=0.4)
        if ranges is not None and (speed, "low") in ranges.columns:
            for q, style in (("actual_max_N", "--"), ("actual_min_N", ":")):
                lo, hi = ranges.loc[q, (speed, "low")], ranges.loc[q, (speed, "high")]
                ax.fill_between([x0, x1], lo, hi, color="tab:red", alpha=0.12, lw=0)
            ax.plot([], [], color="tab:red", alpha=0.3, lw=6, label="EN 50318 ranges of actual max/min")
        ax.set(xlabel="contact-point position [m]", ylabel="contact force [N]", title=f"{title}, {speed:g} km/h")
        # the last span ends on the anchor (a hard point): scale to the line away from the end spans
        span = np.diff(r.support_positions_m).mean()
        inner = (r.position_m >= r.support_positions_m[0] + span) & (r.position_m <= r.support_positions_m[-1] - span)
        top = 1.25 * float(r.contact_force_N[inner, 0].max())
        ax.set_ylim(min(0.0, float(r.contact_force_N[inner, 0].min())) - 5, top)
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=8, ncol=4)
    fig.tight_layout()
    return fig


def _uplift_figure(plt, results: dict, title: str, ranges=None):
    speeds = list(results)
    fig, axes = plt.subplots(len(speeds), 2, figsize=(12, 3.2 * len(speeds)), squeeze=False,
                             gridspec_kw={"width_ratios": [2, 1]})
    for (ax, axb), speed in zip(axes, speeds):
        r = results[speed]
        x0, x1 = r.analysis_window_m
        inside = np.flatnonzero((r.support_positions_m >= x0 - 1e-9) & (r.support_positions_m <= x1 + 1e-9))
        for j in inside:
            ax.plot(r.time_s, 1e3 * r.support_uplift_m[:, j, 0], lw=0.9, label=f"support at {r.support_positions_m[j]:g} m")
        ax.set(xlabel="time [s]", ylabel="uplift at the support [mm]", title=f"{title}, {speed:g} km/h")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        peak = 1e3 * r.support_uplift_m[:, :, 0].max(axis=0)
        axb.bar(r.support_positions_m, peak, width=0.4 * np.diff(r.support_positions_m).mean(),
                color=["tab:blue" if j in inside else "0.7" for j in range(peak.size)])
        if ranges is not None and (speed, "low") in ranges.columns:
            lo, hi = ranges.loc["max_support_uplift_mm", (speed, "low")], ranges.loc["max_support_uplift_mm", (speed, "high")]
            axb.axhspan(lo, hi, color="tab:red", alpha=0.15, label="EN 50318 range")
            axb.legend(fontsize=8)
        axb.set(xlabel="support position [m]", ylabel="max uplift [mm]", title="largest uplift per support")
        axb.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def _geometry_figure(plt, cat: Catenary, title: str):
    s = cat.static
    span = cat.parameters.span_length_m
    mid = cat.parameters.n_spans // 2
    sel = (cat.x_nodes_m >= (mid - 1) * span - 1e-9) & (cat.x_nodes_m <= (mid + 1) * span + 1e-9)
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(10, 5.5), sharex=True)
    x = cat.x_nodes_m[sel]
    ax1.plot(x, s.messenger_height_m[sel], label="messenger wire")
    ax1.plot(x, s.contact_wire_height_m[sel], label="contact wire")
    dsel = (cat.dropper_positions_m >= x.min()) & (cat.dropper_positions_m <= x.max())
    for xd, n in zip(cat.dropper_positions_m[dsel], cat.dropper_nodes[dsel]):
        ax1.plot([xd, xd], [s.contact_wire_height_m[n], s.messenger_height_m[n]], color="0.5", lw=0.6)
    ax1.set(ylabel="height [m]", title=f"{title}: designed static state (two central spans)")
    ax1.legend(fontsize=8)
    ax1.grid(alpha=0.3)
    ax2.plot(x, 1e3 * cat.static_elasticity(x), color="tab:purple")
    ax2.set(xlabel="position [m]", ylabel="static elasticity [mm/N]")
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def _markdown(df: pd.DataFrame, floatfmt: str = ".4g") -> str:
    from workbench.reports.writer import markdown_table

    return markdown_table(df, float_format=floatfmt)


def _explain(q: str, row: pd.Series, stats: pd.Series, diag: pd.Series | None, F0: float) -> str:
    """Why a statistic of the adopted model may sit outside its range."""
    if row["pass"]:
        return ""
    notes = []
    if q == "mean_N":
        notes.append(f"the mean is the net uplift (F0 = {F0:.1f} N from the EN 50367 curve, less the frame spring): "
                     "set by the uplift choice, not by the catenary")
    elif q in ("statistical_max_N", "statistical_min_N", "actual_max_N", "actual_min_N"):
        shift = stats["mean_N"] - 115.0
        notes.append(f"moves with the mean, which is {shift:+.1f} N off the middle of its range")
    elif q == "max_support_uplift_mm":
        notes.append(f"scales with the mean contact force ({stats['mean_N']:.0f} N)")
    elif q == "std_N":
        notes.append("sigma depends on the catenary's pre-sag shape and dropper slack, both [?]; see the sensitivity table")
    elif q == "loss_of_contact_percent":
        notes.append("contact lost: the statistical minimum is near or below zero")
    if diag is not None and q in diag.index:
        v = float(diag[q])
        ok = row["low"] <= v <= row["high"]
        notes.append(f"with a 115 N uplift: {v:.4g} ({'inside' if ok else 'still outside'})")
    return "; ".join(notes)


def _plan(config: Config) -> dict:
    """Every passage of the study, keyed ``(catenary, case, speed)``."""
    tasks = {}
    for run_cfg in config.catenaries:
        pset = load_parameter_set(run_cfg.parameter_set)
        base = {"n_spans": run_cfg.n_spans} if run_cfg.n_spans else {}
        central = config.central_spans or int(pset.analysis["central_spans"])
        speeds = [float(v) for v in (run_cfg.speeds_kmh or pset.speeds_kmh)]
        reference = pset.acceptance is not None
        diag = (115.0,) if (reference and "uplift_mid_range" in config.sensitivity) else ()
        common = (config.time_step_s, config.contact_stiffness_N_per_m, central)
        for speed in speeds:
            tasks[(pset.name, "adopted", speed)] = (pset.name, base, config.element_size_m, speed, *common, diag)
        if not reference:
            continue
        if config.convergence_check:
            speed = max(speeds)
            h, dt = config.element_size_m, config.time_step_s
            tasks[(pset.name, "half element size", speed)] = (pset.name, base, h / 2, speed, dt, *common[1:], ())
            tasks[(pset.name, "half time step", speed)] = (pset.name, base, h, speed, dt / 2, *common[1:], ())
        for case in config.sensitivity:
            if case == "uplift_mid_range":
                continue  # batched with the adopted runs
            over = dict(base)
            if case == "no_presag":
                over["presag_at_droppers_m"] = (0.0,) * len(pset.catenary.dropper_positions_m)
            elif case == "linear_droppers":
                over["dropper_slack"] = False
            elif case == "steady_arms_hold":
                over["steady_arms_hold_design_height"] = True
            elif case == "benchmark_masses":
                bm = load_parameter_set("benchmark2015").catenary
                over.update(dropper_mass_per_length_kg_per_m=bm.dropper_mass_per_length_kg_per_m,
                            dropper_clamp_mass_contact_kg=bm.dropper_clamp_mass_contact_kg,
                            dropper_clamp_mass_messenger_kg=bm.dropper_clamp_mass_messenger_kg)
            for speed in speeds:
                tasks[(pset.name, case, speed)] = (pset.name, over, config.element_size_m, speed, *common, ())
    return tasks


_QUANTITIES = ("mean_N", "std_N", "actual_max_N", "actual_min_N", "max_support_uplift_mm")


def run(config: Config, context: StudyContext) -> None:
    t_start = time.perf_counter()
    plt = pyplot()
    out = ReportWriter(context.out_dir)
    tasks = _plan(config)
    done = _execute(tasks, config.workers)
    md = ["# EN 50318 validation of the finite-element catenary\n", f"{config.description}\n" if config.description else ""]
    sections, validation_tables, all_stats = [], [], []
    runs = pd.DataFrame([dict(info, case=key[1]) for key, (_, _, info) in done.items()])
    runs = runs[["catenary", "case"] + [c for c in runs.columns if c not in ("catenary", "case")]]

    for run_cfg in config.catenaries:
        pset = load_parameter_set(run_cfg.parameter_set)
        name = pset.name
        overrides = {"n_spans": run_cfg.n_spans} if run_cfg.n_spans else {}
        cat = Catenary.from_parameters(pset, element_size_m=config.element_size_m, **overrides)
        central = config.central_spans or int(pset.analysis["central_spans"])
        speeds = [float(v) for v in (run_cfg.speeds_kmh or pset.speeds_kmh)]
        ranges = pset.acceptance
        is_reference = ranges is not None

        out.figure(f"{name}_static_state", _geometry_figure(plt, cat, pset.title))
        summary = pd.DataFrame([{"quantity": k, "value": v} for k, v in cat.summary().items()])
        out.table(f"{name}_model_summary", summary)
        out.table(f"{name}_parameters", pset.provenance.assign(value=pset.provenance["value"].astype(str)))

        results = {speed: done[(name, "adopted", speed)][0] for speed in speeds}
        stats = pd.concat([done[(name, "adopted", speed)][1] for speed in speeds], ignore_index=True)
        stats.insert(0, "catenary", name)
        all_stats.append(stats)
        out.figure(f"{name}_contact_force", _force_figure(plt, results, pset.title, ranges))
        out.figure(f"{name}_support_uplift", _uplift_figure(plt, results, pset.title, ranges))

        window = results[speeds[0]].analysis_window_m
        sec = [f"## {pset.title}\n",
               f"{cat.parameters.n_spans} spans of {cat.parameters.span_length_m:g} m, assessed over the {central} central "
               f"spans ({window[0]:g}–{window[1]:g} m); {cat.n_dof} free DOFs.\n",
               f"![static state]({name}_static_state.png)\n"]
        if is_reference:
            rows = []
            for speed in speeds:
                if (speed, "low") not in ranges.columns:
                    continue
                s_ad = stats[(stats.speed_kmh == speed) & (stats.variant == "adopted")].iloc[0]
                diag = stats[(stats.speed_kmh == speed) & (stats.variant != "adopted")]
                diag = diag.iloc[0] if len(diag) else None
                cmp_ = compare_with_ranges(s_ad, ranges, speed)
                cmp_.insert(0, "speed_kmh", speed)
                cmp_["explanation"] = [_explain(q, r, s_ad, diag, float(s_ad["uplift_force_N"]))
                                       for q, r in zip(cmp_["quantity"], cmp_.to_dict("records"))]
                if diag is not None:
                    cmp_.insert(cmp_.columns.get_loc("pass") + 1, "value_uplift_115N", [float(diag[q]) for q in cmp_["quantity"]])
                rows.append(cmp_)
            if rows:
                table = pd.concat(rows, ignore_index=True)
                validation_tables.append(table)
                md_table = out.table(f"{name}_validation", table)
                sec += ["### Statistics against the EN 50318 acceptance ranges\n",
                        f"**{int(table['pass'].sum())} of {len(table)} values inside their range.** The adopted model uses "
                        "the EN 50367 mean-force curve as its uplift (the reference uplift is not confirmed); "
                        "`value_uplift_115N` is a diagnostic run, batched with it, with a constant 115 N uplift (the "
                        "middle of the mean-force range): it shows which failures follow from the uplift alone. It is "
                        "not adopted.\n",
                        md_table]
        else:
            sec += ["### Figures (no acceptance bands in hand for this case)\n",
                    out.table(f"{name}_statistics", stats.drop(columns=["catenary"]))]
        sec += [f"![contact force]({name}_contact_force.png)\n", f"![support uplift]({name}_support_uplift.png)\n"]

        if is_reference and config.convergence_check:
            speed = max(speeds)
            base = stats[(stats.speed_kmh == speed) & (stats.variant == "adopted")].iloc[0]
            conv = [{"run": "stated", "element_size_m": config.element_size_m, "time_step_s": config.time_step_s,
                     **{q: base[q] for q in _QUANTITIES}}]
            for label in ("half element size", "half time step"):
                _, st, info = done[(name, label, speed)]
                conv.append({"run": label, "element_size_m": info["element_size_m"], "time_step_s": info["time_step_s"],
                             **{q: st.iloc[0][q] for q in _QUANTITIES}})
            conv = pd.DataFrame(conv)
            conv["std_change_percent"] = 100 * (conv["std_N"] / conv.loc[0, "std_N"] - 1)
            sec += [f"### Convergence at {speed:g} km/h\n",
                    "Halving the element size or the time step; the criterion is a change of the standard deviation "
                    "below 2 %.\n",
                    out.table(f"{name}_convergence", conv)]

        if is_reference:
            sens_rows = [stats.assign(case=np.where(stats.variant == "adopted", "adopted model",
                                                    SENSITIVITY_CASES["uplift_mid_range"]))]
            for case in config.sensitivity:
                if case != "uplift_mid_range":
                    sens_rows += [done[(name, case, speed)][1].assign(case=SENSITIVITY_CASES[case]) for speed in speeds]
            sens = pd.concat(sens_rows, ignore_index=True)
            sens = sens[["case", "speed_kmh", "uplift_force_N"] + list(STATISTICS)]
            sens = sens.sort_values(["speed_kmh"], kind="stable").reset_index(drop=True)
            # how many statistics each case puts inside the ranges, and which
            tally = []
            for case, g in sens.groupby("case", sort=False):
                row = {"case": case}
                for speed in speeds:
                    r = g[g.speed_kmh == speed]
                    if len(r) and (speed, "low") in ranges.columns:
                        c = compare_with_ranges(r.iloc[0], ranges, speed)
                        row[f"inside at {speed:g} km/h"] = f"{int(c['pass'].sum())}/{len(c)}"
                        row[f"outside at {speed:g} km/h"] = ", ".join(c.loc[~c["pass"], "quantity"]) or "-"
                tally.append(row)
            sec += ["### What the assumptions do (diagnostic runs, one [?] assumption changed at a time)\n",
                    "None of these is adopted: each changes one assumption marked [?] in the parameter file, to show "
                    "how far the figures move with it.\n",
                    out.table(f"{name}_sensitivity", sens),
                    "\nThe same runs against the acceptance ranges:\n",
                    out.table(f"{name}_sensitivity_ranges", pd.DataFrame(tally))]
        sections.append("\n".join(sec))

    out.table("runs", runs)
    out.table("statistics", pd.concat(all_stats, ignore_index=True))

    md.append("## Summary\n")
    for t in validation_tables:
        for speed, g in t.groupby("speed_kmh"):
            fails = ", ".join(g.loc[~g["pass"], "quantity"]) or "none"
            md.append(f"- EN 50318 at {speed:g} km/h: {int(g['pass'].sum())}/{len(g)} inside their range; outside: {fails}.")
    md.append("- 2015 benchmark: figures reported without bands (the benchmark's result bands are not in hand).\n")
    md.append(_MODEL_TEXT.format(kc=config.contact_stiffness_N_per_m / 1e3, dt=config.time_step_s * 1e3, h=config.element_size_m))
    md.append("## Assumptions ([?] in the parameter files)\n")
    for run_cfg in config.catenaries:
        ps = load_parameter_set(run_cfg.parameter_set)
        md.append(f"**{ps.title}**\n")
        for r in ps.provenance[ps.provenance["mark"] == "[?]"].itertuples():
            md.append(f"- `{r.key}` = {r.value} {r.unit}: {r.note}")
        md.append("")
    md.append("In the EN 50318 model the encumbrance has no effect on the dynamics: the droppers are massless and "
              "their stiffness is given, so it only sets the dropper lengths.\n")
    md += sections
    md.append("## Runs\n")
    md.append(_markdown(runs))
    md.append(f"\nWhole study: {time.perf_counter() - t_start:.1f} s wall ({config.workers} worker processes).\n")
    md.append(_SOURCES)
    out.report("\n".join(m for m in md if m is not None), title="EN 50318 validation")


_MODEL_TEXT = (
    "## Model and numerics\n\n"
    "Contact and messenger wires: tensioned Euler–Bernoulli beams (2-node Hermite elements, bending + geometric "
    "stiffness, consistent mass), on one mesh; droppers: axial springs that go slack in compression; messenger "
    "supports and steady arms: vertical springs; wires pinned at the first and last supports. Static state "
    "designed: the contact wire held at its designed height and pre-sag at every dropper gives the dropper "
    "tensions, the messenger held at every support under them gives its shape, and the dropper lengths follow. "
    "Dynamic displacements from that state; Rayleigh damping on the catenary. Pantograph: lumped-mass chain, "
    "uplift as a constant force on the frame. Contact: one-sided penalty, k_c = {kc:g} kN/m. Time integration: "
    "Newmark average acceleration, dt = {dt:g} ms, effective matrix factorised once per catenary (banded "
    "Cholesky); element size {h:g} m. Halving either the element size or the time step changes the contact-force "
    "standard deviation at 300 km/h by well under 2 % (tests/catenary/test_catenary_convergence.py, and the "
    "convergence table below when `convergence_check` is on). Post-processing: Butterworth low-pass, 20 Hz, "
    "order 4 applied forward and backward (zero phase, scipy.signal.sosfiltfilt); statistics over the central "
    "spans; loss of contact from the unfiltered force; uplift = largest dynamic uplift of the contact wire at "
    "the supports of the assessed spans.\n"
)

_SOURCES = (
    "## Sources\n\n"
    "- EN 50318:2002 reference case and ranges: secondary sources, see workbench/catenary/parameters/en50318.yaml "
    "and /work/shared/reference/en50318-2002.md (marks [2], [1], [?]).\n"
    "- Bruni S. et al., The results of the pantograph–catenary interaction benchmark, Vehicle System Dynamics "
    "53(3), 2015 (parameters as held in a public UI's defaults).\n"
    "- EN 50367: mean contact-force curve for AC lines, 0.00097 v² + 70 N.\n"
)


__all__ = ["Config", "check", "run", "SENSITIVITY_CASES"]

"""The report of an ``optimize`` study: tables (CSV and Markdown), figures, design files and the
Markdown/HTML report, all from a :class:`~workbench.studies.optimize.result.Result`."""

from __future__ import annotations

import numpy as np
import pandas as pd
import yaml

from workbench.optimization.proposals import change_list
from workbench.reports import ReportWriter
from workbench.reports.display import display_quantity, number, percent_range, quantity, signed
from workbench.reports.figures import EnvelopeBand, LoopCurve, format_value, fx_loop_figure, legend_below
from workbench.reports.page import Figure, Page, Section, run_warnings, take_figures, write_page
from workbench.reports.plotting import pyplot
from workbench.reports.sections import design_title, relative_path
from workbench.reports.writer import markdown_table
from workbench.studies.base import StudyContext
from workbench.studies.optimize.criteria import REL_FLOOR, YIELD_CRITERION, assessments
from workbench.studies.optimize.result import Result
from workbench.studies.optimize.selection import YIELD_REQUIREMENT
from workbench.studies.optimize.summary import SAME_REL, flag_sentences, summary

SOBOL_NEGLIGIBLE = 0.05  # total-index sums below this apportion nothing
SOBOL_FEW = 0.05         # fewer than this share of the Saltelli samples outside the envelope: no apportioning
PARETO_SHOWN = 40      # rows of the Pareto set shown in the report (pareto.csv holds them all)


def _label(c: dict) -> str:
    return ", ".join(f"{k}={number(v)}" for k, v in c.items()) or "nominal"


def _percent(share: float) -> str:
    """A share as a percentage, with a decimal where a whole number would read 0 or 100 %."""
    p = 100.0 * float(share)
    return f"{number(p, 3)} %" if (99.0 <= p < 100.0 or 0.0 < p < 1.0) else f"{number(p, 3)} %"


def _quantity(value: float, unit: str, criterion: str = "") -> str:
    if criterion == YIELD_CRITERION:
        return _percent(value)
    return quantity(float(value), unit, of=criterion)


def _display_row_scale(r, labels) -> tuple[float, str]:
    """(factor, unit) a sign-off row is shown in: the display policy's unit of its quantity (MPa, mm,
    kN for a peak extension force, N for every other force: :func:`display_quantity`), % for the yield."""
    if r["criterion"] == YIELD_CRITERION:
        return 100.0, "%"
    q = display_quantity(r["unit"], r["criterion"])
    return (1.0, r["unit"]) if q is None else (q.factor, q.unit)


def _signoff_shown(table: pd.DataFrame, labels) -> pd.DataFrame:
    """The sign-off table as the reader sees it: each row in its display unit (the CSV keeps SI)."""
    shown = table.copy()
    numeric = [c for c in ["limit_min", "limit_max", "baseline", *labels, "threshold", "resolution_change"]
               if c in table.columns]
    shown[numeric] = shown[numeric].astype(object)
    for k, r in table.iterrows():
        factor, unit = _display_row_scale(r, labels)
        shown.at[k, "unit"] = unit
        for c in numeric:
            shown.at[k, c] = format_value(float(r[c]) * factor, 4)
    return shown


def _resolution(spc: dict) -> str:
    """``2000 samples per cycle`` (per excitation where they differ)."""
    vals = sorted(set(spc.values()))
    if len(vals) == 1:
        return f"{vals[0]} samples per cycle"
    return ", ".join(f"{v} samples per cycle at {k}" for k, v in spc.items())


def _pressure_text(result: Result) -> str:
    """Which chamber-pressure limit the study applies, against the design's rating."""
    pr = result.pressure_rating
    if not pr:
        return ""
    rated = pr["rated_Pa"]
    rated_text = (f"the design's rated pressure of {format_value(rated / 1e6)} MPa"
                  + (f" ({pr['provenance']})" if pr.get("provenance") else "")) if np.isfinite(rated) else ""
    if pr["source"] == "rated":
        return f"Chamber pressure is judged against {rated_text}, as in every study."
    if pr["source"] == "study":
        return (f"**Chamber-pressure limit: this study sets {format_value(pr['limit_Pa'] / 1e6)} MPa, not "
                f"{rated_text or 'a rating (the design has none)'}**: a design between the two passes here and is "
                "over the rating in every other study.")
    if pr["source"] == "unrated":
        return "The design has no rated pressure: chamber pressure is not limited."
    return f"**This study does not limit chamber pressure**; {rated_text} is the rating the other studies use."


def _sampler_label(result: Result) -> str:
    from workbench.optimization.search import sampler_kind

    s = result.config.search
    kind = sampler_kind(s.sampler, len(result.objective_names))
    return {"tpe": "TPE (multivariate, constant liar)", "nsga2": f"NSGA-II (population {s.population_size})",
            "gp": "GP", "random": "random"}[kind]


def _axis_label(result: Result, j: int) -> str:
    unit = result.objective_units[j]
    return f"{result.objective_names[j]} [{unit}]" if unit else result.objective_names[j]


def _title(result: Result) -> str:
    name = design_title(result.baseline_name, result.design_overrides)
    lists = [k for k, v in result.config.design.overrides.items() if isinstance(v, list)]
    if lists:
        name += (" and " if result.design_overrides else " with ") + ", ".join(f"{k} changed" for k in lists)
    return name


# --- sections -------------------------------------------------------------------------------------
def _search_section(result: Result, out: ReportWriter) -> list[str]:
    cfg, st = result.config, result.stats
    cons = ", ".join(f"`{c}`" for c in result.constraint_names)
    out.table("search_stats", pd.DataFrame([st]))
    return ["## Search", "",
            f"- optuna study `{result.study_name}` in `{result.storage}` (open it with `optuna-dashboard "
            f"{result.storage}`); {result.n_finished} finished trials ({result.n_complete} complete, "
            f"{result.n_finished - result.n_complete} failed), {result.n_feasible} feasible.",
            f"- sampler: {_sampler_label(result)}, seed {cfg.seed}; batches of {cfg.search.batch_size} trials, each one "
            f"vectorised simulation of {cfg.search.batch_size} × {len(result.conditions)} designs (robust set) per "
            "excitation.",
            f"- search solver: {cfg.search.solver}, {cfg.search.samples_per_cycle} samples per cycle, "
            f"{cfg.search.cycles} cycle(s); proposals re-evaluated with the dynamic solver at the excitations as given.",
            f"- time this run: {number(st['wall_s'])} s for {st['trials']} trials: sampler {number(st['sampler_s'])} s "
            f"({number(100 * st['sampler_share'], 3)} %), evaluation {number(st['evaluation_s'])} s "
            f"({number(100 * st['evaluation_share'], 3)} %), storage {number(st['storage_s'])} s.",
            f"- constraints (optuna 5 `Trial.set_constraint`, feasible when <= 0, relative excess over the limit; "
            f"a value up to {number(result.constraint_tolerance)} counts as met, e.g. a ligament exactly at its minimum "
            f"that round-off puts a femtometre short): {cons}"] + [
            f"- `{col}` bounded by the baseline's own value ({side} {format_value(v)}, worst over the robust set at "
            "the search resolution)" for col, (side, v) in result.baseline_bounds.items()] + ([
            f"- working point: the damper's x at the pantograph's working height is "
            f"{format_value(result.working_point_x_m * 1e3)} mm (`workbench.pantograph.working_point`)"]
            if result.working_point_x_m is not None else []) + _local_lines(result) + [""]


def _local_lines(result: Result) -> list[str]:
    """The local stage's rounds (``search.local``) and what ended the run."""
    rec = result.local_stage
    if not rec:
        return [f"- the run ended at: {result.stop_reason or 'the trial budget (search.trials)'}."]
    lines = [f"- local stage (pattern search at the proposals' resolution on {rec['copies']} common copies, score "
             f"the mean of the lowest {number(100 * rec['tail'], 3)} % of their smallest requirement margins plus their mean "
             f"shortfall over the requirements; at most "
             f"{rec['max_rounds']} rounds of {rec['max_evaluations']} drawings): {rec['scored']} drawings scored; "
             f"the run ended at: {result.stop_reason}."]
    for r in rec["rounds"]:
        if not r["decision"]:
            sign = "its best misses a requirement as drawn"
        elif not np.isfinite(r["yield_low"]):
            sign = "too few of its copies inside to be sent to the sign-off"
        else:
            sign = (f"sign-off {r['decision']} (yield {number(100 * r['yield'], 3)} %, {percent_range(r['yield_low'], r['yield_high'])}, "
                    f"{r['samples']} copies)")
        lines.append(f"  - round {r['round']}: {r['starts']} families, {r['scored']} drawings ({r['ended']}), "
                     f"{r['moves']} moves; best score {signed(r['best_score'])}, {number(100 * r['best_passing'], 3)} % of its "
                     f"copies inside; {sign}" + ("; its best, still gaining, goes on into the next round"
                                                   if r.get("carried_on") and r["round"] < len(rec["rounds"]) else "")
                     + ".")
    return lines


def _seed_section(result: Result, out: ReportWriter, plt) -> list[str]:
    sc = result.seed_curves
    if result.seed is None or sc is None:
        return []
    cfg = result.config.search.convex_seed
    md = ["## Convex seed", "",
          "From the extension envelope the quasi-static inversion gives the inlet open area the target needs "
          "(centre line) and the band it allows; a sparse set of holes on a grid of candidate positions is fitted to "
          f"it by a convex QP (cvxpy, `cp.{sc.solver}`, status {sc.status}), d0 chosen by a scan over the drill "
          "sizes, then rounded to drill sizes with the ligament enforced, and enqueued as the first trial "
          "(`study.enqueue_trial`)." + (" The oil-compressibility storage term of eq. (8) is kept in the inversion."
                                       if cfg.storage_term else ""), "",
          out.table("convex_seed", result.seed), ""]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(sc.x_m * 1e3, sc.needed_m2 * 1e6, label="needed (envelope centre line)")
    ax.fill_between(sc.x_m * 1e3, sc.allowed_min_m2 * 1e6, np.minimum(sc.allowed_max_m2, 10 * sc.needed_m2.max()) * 1e6,
                    alpha=0.2, label="allowed by the envelope")
    ax.plot(sc.fit_x_m * 1e3, sc.fitted_m2 * 1e6, "--", label="convex fit (continuous areas)")
    ax.plot(sc.fit_x_m * 1e3, sc.rounded_m2 * 1e6, "k", lw=1.2, label="seed after rounding to drills")
    ax.set_ylim(0, max(1.2 * sc.needed_m2[np.isfinite(sc.needed_m2)].max() * 1e6, 1e-3))
    ax.set(xlabel="damper displacement x [mm]", ylabel="inlet open area [mm²]",
           title=f"convex seed, d0 = {number(sc.d0_m * 1e3)} mm")
    ax.grid(alpha=0.3)
    legend_below(ax)
    out.figure("convex_seed_schedule", fig)
    return md


def _history_figure(result: Result, out: ReportWriter, plt) -> None:
    h = result.history
    name = result.objective_names[0]
    nums, vals, feas = h["trial"].to_numpy(), h[name].to_numpy(float), h["feasible"].to_numpy(bool)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.scatter(nums[~feas], vals[~feas], s=6, c="tab:gray", alpha=0.5, label="infeasible")
    ax.scatter(nums[feas], vals[feas], s=6, c="tab:blue", alpha=0.6, label="feasible")
    sign = 1 if result.directions[0] == "minimize" else -1
    best = np.minimum.accumulate(np.where(feas, sign * vals, np.inf)) * sign
    ax.plot(nums, best, "k-", lw=1.5, label="best feasible so far")
    if result.seed_trial is not None and result.seed_trial_values:
        ax.plot([result.seed_trial], [result.seed_trial_values[0]], "r*", ms=14, label="convex seed")
    ax.axhline(result.baseline_objectives[0], color="tab:orange", ls="--", label=f"baseline {result.baseline_name}")
    _nonnegative_axis(ax, "y", np.append(vals, result.baseline_objectives[0]), result)
    ax.set(xlabel="trial", ylabel=_axis_label(result, 0), title="optimisation history")
    ax.grid(alpha=0.3)
    legend_below(ax, ncol=3)
    out.figure("history", fig)


def _nonnegative_axis(ax, which: str, values: np.ndarray, result: Result) -> None:
    """A non-negative quantity spanning decades (an envelope violation of 0 to a few kN): linear
    up to the violation tolerance, logarithmic above, starting at zero; else a linear axis."""
    v = values[np.isfinite(values)]
    if len(v) and v.min() >= 0 and v.max() > 100 * max(result.config.proposals.violation_tolerance_N, 1e-12):
        thresh = max(1.0, result.config.proposals.violation_tolerance_N)
        getattr(ax, f"set_{which}scale")("symlog", linthresh=thresh, linscale=0.5)
        getattr(ax, f"set_{which}lim")(-0.5 * thresh, 1.5 * v.max())  # points at 0 clear of the axis line


def _pareto_figure(result: Result, out: ReportWriter, plt) -> None:
    h = result.history
    n0, n1 = result.objective_names[:2]
    v0, v1 = h[n0].to_numpy(float), h[n1].to_numpy(float)
    feas, par = h["feasible"].to_numpy(bool), h["pareto"].to_numpy(bool)
    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    ax.scatter(v0[~feas], v1[~feas], s=5, c="tab:gray", alpha=0.4, label="infeasible")
    ax.scatter(v0[feas], v1[feas], s=6, c="tab:blue", alpha=0.5, label="feasible")
    ax.scatter(v0[par], v1[par], s=25, c="tab:red", label="Pareto set")
    ax.plot(result.baseline_objectives[0], result.baseline_objectives[1], "ks", ms=9, label="baseline (full dynamic)")
    # proposals often sit on one point: labels in a column right of the axes, a leader line to each point
    for k, lab in enumerate(result.proposal_labels):
        x, y = result.proposal_objectives[k, :2]
        ax.annotate(lab, (x, y), xytext=(1.03, 0.95 - 0.08 * k), textcoords="axes fraction", fontsize=9,
                    fontweight="bold", va="center", annotation_clip=False,
                    arrowprops={"arrowstyle": "-", "color": "0.3", "lw": 0.8})
    _nonnegative_axis(ax, "x", np.append(v0, result.baseline_objectives[0]), result)
    ax.set(xlabel=_axis_label(result, 0), ylabel=_axis_label(result, 1), title="objective space")
    ax.grid(alpha=0.3)
    legend_below(ax, ncol=4)
    fig.tight_layout()
    out.figure("pareto", fig)


def _pareto_section(result: Result, out: ReportWriter) -> list[str]:
    p = result.pareto
    out.table("pareto", p, markdown=False)
    if not len(p):
        return ["## Pareto set", "", "No feasible trial.", ""]
    shown = p.head(PARETO_SHOWN)
    cut = (f" The {len(shown)} best by {result.objective_names[0]} are shown; `pareto.csv` holds all {len(p)}."
           if len(shown) < len(p) else "")
    return ["## Pareto set", "", f"{len(p)} feasible non-dominated trials (search resolution).{cut}", "",
            markdown_table(shown), ""]


def _proposals_section(result: Result, out: ReportWriter) -> list[str]:
    which = ("**No trial meets every constraint.** The proposals are the trials nearest to it (smallest total "
             "constraint excess), rounded to manufacturable values (drill and shim grids) and re-evaluated with the "
             "dynamic solver at full sampling over the robust set: the sign-off below says which requirement each "
             "misses and by how much." if result.proposals_nearest else
             "The best-ranked feasible trials, rounded to manufacturable values (drill and shim grids), re-evaluated "
             "with the dynamic solver at the proposals' resolution over the robust set, then simplified: each group of "
             "drawing values that differs from the baseline (the shim stack, d0, each outlet, the inlet layout as a "
             "whole, its diameters, then hole by hole) is put back to the baseline's value, one group at a time, and "
             "the revert is kept whenever every envelope, constraint and the sign-off yield "
             + (f"({result.check_samples} copies) " if result.check_samples else "") + "still hold. What is left is "
             "minimal: put back alone, each remaining change breaks the requirement named beside it. The change "
             "count is not part of the search (an integer the simplification drives to its minimum at full "
             "resolution; as an objective it would spread the search over count levels at the coarse resolution); "
             "it breaks ties in the ranking after the objectives.")
    md = ["## Proposals", "", f"{which} Baseline {result.baseline_name} for comparison.", "",
          out.table("proposals", result.proposals), ""]
    md += _change_lists(result)
    md += _families_text(result, out)
    md += ["### Across the robust set", "", out.table("robust_set", result.robust_set), ""]
    return md


def _requirement_text(req: str, result: Result) -> str:
    """A requirement label of the simplification in words."""
    if req == YIELD_REQUIREMENT:
        return f"the sign-off yield of {_percent(result.config.tolerances.signoff_yield)}"
    if req.startswith("envelope "):
        return f"the {req.split(' ', 1)[1]} envelope"
    c = result.config.constraints
    words = {"ligament": "the ligament between inlet holes", "stroke": "the hole edges inside the stroke",
             "chamber_pressure": "the chamber-pressure limit", "shim_stress": "the shim-stress allowable",
             "working_point": f"the working-point clearance of {format_value((c.working_point_clearance_m or 0) * 1e3)} mm"}
    if req in words:
        return words[req]
    if req.endswith("<=max") or req.endswith(">=min"):
        return f"the limit on {req[:-5].replace('_', ' ').replace('@', ' at ')} ({'max' if req.endswith('max') else 'min'})"
    return req


def _requirements_text(reqs, result: Result) -> str:
    """Requirements in words, an envelope's robust conditions gathered (``every robust condition``)."""
    n = len(result.conditions)
    envelopes: dict[str, list[str]] = {}
    others = []
    for r in reqs:
        if r.startswith("envelope ") and " (" in r:
            name, cond = r[len("envelope "):].split(" (", 1)
            envelopes.setdefault(name, []).append(cond.rstrip(")"))
        else:
            others.append(_requirement_text(r, result))
    words = [f"the {name} envelope " + ("under every robust condition" if len(conds) == n and n > 1
                                        else "at " + "; ".join(conds)) for name, conds in envelopes.items()]
    return ", ".join(words + others)


def _change_lists(result: Result) -> list[str]:
    """Each proposal's kept changes with what each buys, and what was put back to the baseline."""
    md = []
    scalars = list(result.config.variables)
    for lab, d, simp in zip(result.proposal_labels, result.proposal_designs, result.simplified or
                            [None] * len(result.proposal_labels)):
        if simp is None:
            changes = change_list(result.baseline, d, scalars=scalars)
            md += [f"**{lab}** against the baseline ({len(changes)} changes; not simplified: it does not meet every "
                   "requirement as drawn):", ""] + [f"- {c}" for c in changes] + [""]
            continue
        md += [f"**{lab}** against the baseline: **{simp.change_count} change"
               f"{'' if simp.change_count == 1 else 's'}**, each needed (put back alone, it breaks what follows it)"
               + (f"; as drawn it misses {_requirements_text(simp.missed, result)}, which no revert is held to"
                  if simp.missed else "") + ":", ""]
        for g, reqs in simp.kept:
            if g.part_of:
                continue
            md.append(f"- {g.text}: needed for {_requirements_text(reqs, result)}")
            parts = [(p, r) for p, r in simp.kept if p.part_of == g.key]
            md += [f"  - of it, {p.text}: needed for {_requirements_text(r, result)}" for p, r in parts]
        if simp.reverted:
            md += ["", f"Put back to the baseline (the search's drawing changed them; without them {lab} still meets "
                   "every envelope, constraint and the sign-off yield):", ""]
            md += [f"- {g.text}" for g in simp.reverted]
        md.append("")
    return md


def _families_text(result: Result, out: ReportWriter) -> list[str]:
    """How distinct the proposals are, and how many families the candidates fall into."""
    from workbench.optimization.simplify import FAMILY_DISTANCE

    fam = result.families
    if fam is None or not len(fam):
        return []
    out.table("families", fam, markdown=False)
    n, k, asked = result.n_families, len(result.proposal_labels), result.config.proposals.count
    simplified = fam[fam["status"] == "simplified"]
    near = fam[fam["status"] == "near a simplified one"]
    misses = fam[fam["status"] == "misses"]
    md = [f"Families: two drawings are of one family when the RMS over the stroke of ln(A₁/A₂), A the extension "
          "open area (d0 plus every inlet hole still open at x), combined with ln(K₁/K₂), K the shim stack's "
          f"Σh³, is below {format_value(FAMILY_DISTANCE)} (about {format_value(200 * FAMILY_DISTANCE)} % in "
          f"orifice force). Of the {len(fam)} distinct candidates, {len(misses)} miss an envelope, a constraint or "
          f"the sign-off yield at the proposals' resolution; {len(simplified)} "
          f"{'was' if len(simplified) == 1 else 'were'} simplified"
          + (f" and {len(near)} were not, their drawings being within the family distance of one that was"
             if len(near) else "")
          + " (`families.csv`). Each proposal leads its family (the best ranked in it)."]
    if n < asked and result.proposal_labels:
        others = simplified[simplified["proposal"] < 0]
        close = (f" The other simplified candidates are within "
                 f"{format_value(float(others['distance_to_family_lead'].max()), 3)} of their family's proposal."
                 if len(others) else "")
        md[-1] += (f" **Only {n} famil{'y' if n == 1 else 'ies'} found** among the candidates that meet every "
                   f"requirement, not the {asked} asked for: {k} proposal{'' if k == 1 else 's'}.{close}")
        col = f"{result.objective_names[0]} (full)"
        if len(misses) and col in misses and result.objective_names[0].startswith("envelope_violation"):
            v = misses[col].astype(float)
            md[-1] += (f" How close the others came: those that miss have a worst envelope violation of "
                       f"{format_value(v.min())}-{format_value(v.max())} N at the proposals' resolution (tolerance "
                       f"{format_value(result.config.proposals.violation_tolerance_N)} N)")
            other = misses[misses["distance_to_P1"] >= FAMILY_DISTANCE]
            if len(other):
                r = other.iloc[0]
                by = f" by {format_value(float(r[col]))} N" if float(r[col]) > 0 else ""
                md[-1] += (f"; the best of another family, trial {int(r['trial'])} (family distance "
                           f"{format_value(float(r['distance_to_P1']), 3)} from {result.proposal_labels[0]}), misses"
                           f"{by}: {_requirements_text(str(r['missed']).split('; '), result)}")
            short = simplified[~simplified["meets_requirements"].astype(bool)]
            md[-1] += ("; " + "; ".join(f"trial {int(r['trial'])} misses {r['missed']} as drawn"
                                        for _, r in short.iterrows()) if len(short) else "") + "."
    md.append("")
    return md


def _signoff_section(result: Result, out: ReportWriter) -> list[str]:
    """The sign-off table and a sentence for every criterion outside a limit or worse than the
    baseline."""
    crit = result.criteria
    if crit.empty:
        return []
    labels = result.proposal_labels
    a = assessments(crit, labels, SAME_REL)
    table = crit.drop(columns=["abs_tol"]).copy()
    for lab in labels:
        verdicts = a[a["design"] == lab].set_index("criterion")["verdict"]
        table[f"{lab} vs baseline"] = table["criterion"].map(verdicts)
    md = ["## Sign-off: every criterion against the baseline", "",
          f"Everything here is at the proposals' resolution ({_resolution(result.signoff_samples_per_cycle)}; dynamic "
          f"solver, excitations as given; the search ran at {result.search_samples_per_cycle}), with the pantograph "
          "model; `better` is the direction that is better. A difference from the baseline within the row's "
          "`threshold` reads `same`; the threshold (`threshold_basis`) is the largest of: the change of the row when "
          f"the excitations are sampled at {_resolution(result.resolution_check_samples_per_cycle)} (`resolution`, "
          f"measured: what the model resolves), {format_value(100 * REL_FLOOR)} % of the larger value (`relative "
          f"floor`), the envelope tolerance of {format_value(result.config.proposals.violation_tolerance_N)} N, and "
          "for the yield the largest half-width of the designs' intervals. Peak deceleration before touchdown is "
          "counted better when lower (gentler on the frame).", "", _pressure_text(result), "",
          out.table("signoff", table, shown=_signoff_shown(table, labels)), ""]
    lines = [f"- {line}" for line in flag_sentences(result, a)]  # the summary box's sentences, in full
    if not lines:
        lines = ["- Every proposal is at least as good as the baseline on every criterion, and inside every limit."]
    return md + lines + [""]


def _loops_section(result: Result, out: ReportWriter) -> list[str]:
    md = []
    styles = {"P1": {"lw": 2}}
    for exname, loops in result.loops.items():
        curves = [LoopCurve(lp.label, lp.x_m, lp.force_N, lp.v_m_s, styles.get(lp.label, {"lw": 1})) for lp in loops]
        bands = [EnvelopeBand(e.name, e.envelope.x, e.envelope.lower, e.envelope.upper, e.envelope.branch)
                 for e in result.envelopes if e.excitation == exname]
        holes = [p for d in result.proposal_designs[:1] for p in d.inlet_positions[0]]
        fig = fx_loop_figure(curves, title=f"F-x loops at {exname} ({result.excitation_labels[exname]})",
                             envelopes=bands, holes_m=holes)
        out.figure(f"fx_loops_{exname}", fig)
        out.table(f"fx_loops_{exname}", pd.concat([pd.DataFrame({"design": lp.label, "x_m": lp.x_m, "v_m_s": lp.v_m_s,
                                                                 "force_N": lp.force_N}) for lp in loops]),
                  markdown=False)
        md += [f"![F-x loops at {exname}](fx_loops_{exname}.png)", "",
               f"Inlet-hole positions of {result.proposal_labels[0]} dotted." if result.proposal_labels else "", ""]
    return md


def _lowering_section(result: Result, out: ReportWriter, plt) -> list[str]:
    low = result.lowering
    if low is None:
        return []
    cfg = result.config
    md = ["## Lowering (pantograph model)", "",
          f"The pantograph model's options and installation: "
          f"{cfg.pantograph.described(getattr(cfg, 'installation', None)).replace('(defaults) on the', 'defaults, the')}.",
          "",
          out.table("lowering", low), ""]
    fig, ax = plt.subplots(figsize=(7, 4))
    n = len(result.proposal_labels)
    ax.bar(low["design"], low["lowering_time_s"], color=["tab:orange"] + ["tab:blue"] * n + ["tab:gray"])
    ax.set(ylabel="lowering time [s]", title="lowering time: command to housed position")
    ax.grid(alpha=0.3, axis="y")
    out.figure("lowering_time", fig)
    md += ["![lowering time](lowering_time.png)", ""]
    if result.raising is not None:
        md += ["## Raising (pantograph model)", "", out.table("raising", result.raising), ""]
    return md


def _importance_section(result: Result, out: ReportWriter, plt) -> list[str]:
    imp = result.importances
    if imp is None:
        return []
    md = ["## Parameter importances", "", out.table("importances", imp.head(25)), ""]
    fig, ax = plt.subplots(figsize=(7, max(3, 0.25 * min(25, len(imp)))))
    top = imp.head(25).iloc[::-1]
    ax.barh(top["parameter"], top["importance"])
    ax.set(xlabel=f"importance for {result.objective_names[0]}", title=f"parameter importances ({result.importance_how})")
    out.figure("importances", fig)
    return md


def _tolerance_text(spec, name: str, halve: bool = False) -> str:
    """A tolerance as written in the study file (``+-0.02 mm``, ``normal, +-0.05 mm at 3 sigma``),
    optionally at half its width."""
    p = spec.parameters[name]
    f = 0.5 if halve else 1.0
    unit = p.unit or "m"
    if p.tolerance is not None:
        band = f"±{format_value(f * p.tolerance)} {unit}"
        kind = p.resolved_distribution()
        return band if kind == "uniform" else f"{band} ({kind}, {format_value(p.sigmas or 3.0)} sigma)"
    if p.bounds is not None:
        return f"{format_value(f * p.bounds[0])} .. {format_value(f * p.bounds[1])} {unit}"
    if p.std is not None:
        return f"std {format_value(f * p.std)} {unit}"
    return ", ".join(format_value(f * v) for v in (p.values or ())) + f" {unit}"


def _resolution_text(result: Result, spec) -> list[str]:
    """The yield at the sign-off's resolution against the search's, and what a hole-position
    tolerance means at each."""
    md = []
    yr = result.yield_resolutions
    if yr is not None and len(yr):
        md += [f"The same copies at the search's resolution ({result.search_samples_per_cycle} samples per cycle): "
               + "; ".join(f"{r['design']} {_percent(r['yield_search'])} against {_percent(r['yield_full'])} "
                           f"({signed(100 * r['difference'])} points)" for _, r in yr.iterrows())
               + ". The yield signed is the one at the proposals' resolution.", ""]
    if "inlet_position" in spec.parameters and result.config.design.shielding == "step":
        md += [f"With the step coverage model (`shielding: step`) a hole opens or closes only at a sample: the damper "
               f"moves up to {format_value(result.signoff_x_step_m * 1e3, 3)} mm between samples at the proposals' "
               f"resolution ({format_value(result.search_x_step_m * 1e3, 3)} mm at the search's), against hole-position "
               f"deviations of {_tolerance_text(spec, 'inlet_position')}: a deviation moves the sample at which its hole "
               "closes in proportion to its size, so over the copies its effect on the yield is resolved on average, "
               "not copy by copy.", ""]
    return md


def _yield_section(result: Result, out: ReportWriter) -> list[str]:
    spec = result.config.tolerances
    if spec is None or result.yields is None:
        return []
    y = result.yields
    stated = y[y["halved"] == ""]
    md = ["## Manufacturing-tolerance yield", "",
          "Share of manufactured dampers that meet every envelope (violation at most "
          f"{format_value(result.config.proposals.violation_tolerance_N)} N) under every robust condition and every "
          "functional constraint (chamber pressure, shim stress, output limits), each drawing made "
          f"{spec.proposal_samples} times with deviations from a scrambled Sobol' sequence (the same copies for every "
          f"design), at the proposals' resolution ({_resolution(result.signoff_samples_per_cycle)}); Wilson interval "
          f"at {number(100 * spec.conf_level, 3)} %. Every hole and shim deviates independently. Tolerances:", ""]
    md += [f"- `{k}`: {_tolerance_text(spec, k)}" + (f" ({p.provenance})" if p.provenance else "")
           for k, p in spec.parameters.items()]
    md += ["", out.table("yield", y), ""]
    md += _resolution_text(result, spec)
    if result.yield_resolutions is not None:
        out.table("yield_resolutions", result.yield_resolutions, markdown=False)
    for _, r in stated.iterrows():
        md.append(f"- {r['design']}: yield {_percent(r['yield'])} ({percent_range(r['yield_low'], r['yield_high'])}, "
                  f"{r['passed']} of {r['samples']}).")
    ts = result.tolerance_sobol
    if ts is not None and len(ts):
        md += ["", "Sobol' indices of each proposal's envelope violation (root-sum-square over the envelopes, worst "
               f"condition) over the tolerances, {int(ts['base_samples'].iloc[0])} Saltelli base samples, every hole and "
               "shim its own input, summed per kind (`S1_sum`, `ST_sum`; `ST_max`: the most influential single "
               "hole or shim; a drawing with fewer holes or shims than the longest stack has inputs without "
               "effect):", "", out.table("tolerance_sobol", ts, shown=ts.drop(columns=["note"], errors="ignore")), ""]
        for lab, g in ts.groupby("design", sort=False):
            r = g.iloc[0]
            if r["samples_outside"] == 0:
                md += [f"- {lab}: the loop stays inside the envelope (violation at most "
                       f"{format_value(result.config.proposals.violation_tolerance_N)} N) on all {r['samples']} "
                       "Saltelli samples, so no tolerance has an effect to apportion"
                       + (f" ({r['note']})" if r["note"] else "") + "; the yield above is the measure."]
            elif r["samples_outside"] < SOBOL_FEW * r["samples"] or float(g["ST_sum"].abs().max()) < SOBOL_NEGLIGIBLE:
                md += [f"- {lab}: only {r['samples_outside']} of {r['samples']} Saltelli samples leave the envelope: too "
                       "few for the indices to apportion the violation among the tolerances (they are noise here, "
                       "not read as an effect); the yield and the tolerance allocation are the measure."]
            elif r["note"]:
                md += [f"- {lab}: {r['note']}."]
        md += [""]
    target = spec.signoff_yield
    short = [(r["design"], r["yield"]) for _, r in stated.iterrows()
             if r["design"] in result.proposal_labels and r["yield"] < target]
    if short:
        md += ["", f"**Below the sign-off yield of {number(100 * target, 3)} %** at the stated tolerances: "
               + ", ".join(f"{lab} ({_percent(v)})" for lab, v in short)
               + (". No proposal can be signed off as drawn and toleranced: a tolerance has to be tightened "
                  "(the allocation below says which and by how much) or the yield target relaxed."
                  if len(short) == len(result.proposal_labels) else ".")]
    reached = [r for _, r in stated.iterrows() if r["design"] in result.proposal_labels and r["yield"] >= target]
    if reached:
        sure = [r["design"] for r in reached if r["yield_low"] >= target]
        md += ["", f"At the stated tolerances {', '.join(r['design'] for r in reached)} reach the sign-off yield of "
               f"{number(100 * target, 3)} %" + (f"; for {', '.join(sure)} the whole {number(100 * spec.conf_level, 3)} % interval lies "
                                          "above it." if sure else ", but no interval lies wholly above it.")]
    halved = y[y["halved"] != ""]
    if len(halved):
        md += ["", "Tolerance allocation: each proposal's yield with one tolerance halved, the best one first:", ""]
        for lab in result.proposal_labels:
            base = stated.set_index("design").loc[lab, "yield"]
            h = halved[halved["design"] == lab].sort_values("yield", ascending=False)
            if not len(h):
                continue
            best = h.iloc[0]
            md.append(f"- {lab}: tighten `{best['halved']}` from {_tolerance_text(spec, best['halved'])} to "
                      f"{_tolerance_text(spec, best['halved'], halve=True)}: yield {_percent(base)} → "
                      f"{_percent(best['yield'])} (others: " + ", ".join(
                          f"`{r['halved']}` {_percent(r['yield'])}" for _, r in h.iloc[1:].iterrows()) + ").")
    return md + [""]


def _design_files_section(result: Result, out: ReportWriter) -> list[str]:
    if not result.design_files:
        return []
    md = ["## Design files", "",
          "Each proposal as a parameter file in the format of the built-in sets; `design: {base: "
          "designs/P1.yaml}` in any study (path relative to that study file) runs it. Values the search changed "
          "carry the proposal as provenance, the others keep the baseline's.", ""]
    for lab, data in result.design_files.items():
        out.text(f"designs/{lab}.yaml", f"# {data['source']}\n" + yaml.safe_dump(data, sort_keys=False, width=200, default_flow_style=None))
        md.append(f"- [`designs/{lab}.yaml`](designs/{lab}.yaml)")
    return md + [""]


def _sources_section(result: Result) -> list[str]:
    c = result.config.constraints
    return ["## Sources and assumptions", "",
            f"- study file: `{relative_path(result.study_path)}`;",
            "- damper model: the design note's reading of the paper (eqs. 1-18), the parameters of "
            f"{result.baseline_name} (its parameter file: provenance of every value);",
            ("- shim stress and lift stop: the contact solution of the shim stack as built (workbench.shim.contact: "
             "annular Kirchhoff plates in frictionless contact) at the valve pressure Ce times the largest "
             "compression-chamber pressure of the loop;" if "valve_stack" in result.baseline.params else
             "- shim stress: Kirchhoff clamped-free annulus (workbench.shim) under the paper's pressure field, at the "
             "largest compression-chamber pressure of the loop;"),
            f"- ligament: holes drilled in {c.ligament_rows} angular rows taken in turn; the wall between the edges of "
            "neighbouring holes of a row must be at least the stated minimum;",
            "- robust set: " + "; ".join(_label(x) for x in result.conditions) + ".", ""]


def write(result: Result, ctx: StudyContext) -> None:
    """Write every table, figure, design file and the report into ``ctx.out_dir``."""
    plt = pyplot()
    out = ReportWriter(ctx.out_dir)
    cfg = result.config
    name = cfg.name or result.study_path.stem
    out.table("trials", result.trials, markdown=False)
    search = _search_section(result, out) + _seed_section(result, out, plt)
    _history_figure(result, out, plt)
    figs = [Figure("history.png", "optimisation history: every trial's first objective, the best feasible so far")]
    if len(result.objective_names) >= 2:
        _pareto_figure(result, out, plt)
        figs.append(Figure("pareto.png", "objective space: trials, the Pareto set, the baseline and the proposals"))
    if result.seed is not None:
        figs.append(Figure("convex_seed_schedule.png", "convex seed: the inlet open area the envelope needs and the fit"))
    pareto = _pareto_section(result, out)
    findings = (_signoff_section(result, out) + _proposals_section(result, out) + _yield_section(result, out)
                + _loops_section(result, out) + _lowering_section(result, out, plt) + _design_files_section(result, out))
    more = pareto + search + _importance_section(result, out, plt) + _sources_section(result)
    findings_md, shown = take_figures("\n".join(findings))
    more_md, more_shown = take_figures("\n".join(more))
    write_page(out, Page(title=f"Redesign search: {name} ({_title(result)})", intro=cfg.description or "",
                         summary=summary(result), findings=findings_md, figures=figs + shown + more_shown,
                         appendix=[Section("The Pareto set, the search and the sources", more_md)],
                         warnings=run_warnings(ctx)))
    ctx.headline = _headline(result)


def _headline(result: Result) -> str:
    """"P1 (trial 1913): envelope_violation[worst] 0 N (baseline 3902 N), ..." for the best proposal."""
    if not result.proposal_labels:
        return f"no proposal: {result.n_feasible} feasible of {result.n_complete} trials"
    def shown(v, u):
        return _percent(v) if u == "1" else f"{format_value(float(v), 4)} {u}"

    values = list(result.proposal_objectives[0])
    base = list(result.baseline_objectives)
    if "yield" in result.objective_names and result.yields is not None:
        # the yield as the report states it (proposal_samples copies), not the search's estimate
        stated = result.yields[result.yields["halved"] == ""].set_index("design")["yield"]
        j = result.objective_names.index("yield")
        values[j] = stated.get(result.proposal_labels[0], values[j])
        base[j] = stated.get("baseline", base[j])
    parts = [f"{n} {shown(v, u)} (baseline {shown(b, u)})"
             for n, u, v, b in zip(result.objective_names, result.objective_units, values, base)]
    head = f"{result.proposal_labels[0]} (trial {result.proposal_trials[0]}): " + ", ".join(parts)
    if result.proposals_nearest:
        return f"no feasible trial of {result.n_complete}; nearest {head} (the sign-off says what it misses)"
    return head

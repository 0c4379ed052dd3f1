"""Report of ``en50318_validation``: tables (CSV), figures and words, all from the :class:`~.result.Result`."""

from __future__ import annotations

import numpy as np
import pandas as pd

from workbench.reports import ReportWriter
from workbench.reports.display import number, quantity, signed
from workbench.reports.figures import legend_below, legend_right
from workbench.reports.page import KeyNumber, Page, Section, Summary, run_warnings, take_figures, write_page
from workbench.reports.plotting import pyplot
from workbench.reports.writer import markdown_table
from workbench.studies.base import StudyContext
from workbench.studies.en50318_validation.result import CatenaryOutcome, Result
from workbench.studies.en50318_validation.schema import CASES

__all__ = ["write"]


def _describe(case: str) -> str:
    return "the adopted inputs" if case == "adopted" else CASES[case].description


# ------------------------------------------------------------------------------------ figures


def _force_figure(o: CatenaryOutcome):
    plt = pyplot()
    speeds = list(o.passages)
    fig, axes = plt.subplots(len(speeds), 1, figsize=(11, 3.2 * len(speeds)), squeeze=False)
    ranges = o.acceptance
    for ax, speed in zip(axes[:, 0], speeds):
        r = o.passages[speed]
        x0, x1 = r.analysis_window_m
        ax.plot(r.position_m, r.contact_force_N[:, 0], color="0.75", lw=0.5, label="raw")
        ax.plot(r.position_m, r.contact_force_filtered_N[:, 0], color="tab:blue", lw=1.0,
                label=f"filtered {number(o.filter_cutoff_Hz)} Hz")
        ax.axvspan(x0, x1, color="tab:green", alpha=0.08, label="assessed (central spans)")
        for s in r.support_positions_m:
            ax.axvline(s, color="k", lw=0.3, alpha=0.4)
        if ranges is not None and (speed, "low") in ranges.columns:
            # the two ranges drawn apart: the maximum's in red with dashed edges, the minimum's in orange, dotted
            for q, color, style, label in (("actual_max_N", "tab:red", "--", "EN 50318 range of the actual max"),
                                           ("actual_min_N", "tab:orange", ":", "EN 50318 range of the actual min")):
                lo, hi = ranges.loc[q, (speed, "low")], ranges.loc[q, (speed, "high")]
                ax.fill_between([x0, x1], lo, hi, color=color, alpha=0.15, lw=0, label=label)
                ax.hlines([lo, hi], x0, x1, colors=color, linestyles=style, lw=1.0)
        ax.set(xlabel="contact-point position [m]", ylabel="contact force [N]", title=f"{o.title}, {number(speed)} km/h")
        # the last span ends on the anchor (a hard point): scale to the line away from the end spans
        span = np.diff(r.support_positions_m).mean()
        inner = (r.position_m >= r.support_positions_m[0] + span) & (r.position_m <= r.support_positions_m[-1] - span)
        top = 1.25 * float(r.contact_force_N[inner, 0].max())
        ax.set_ylim(min(0.0, float(r.contact_force_N[inner, 0].min())) - 5, top)
        ax.grid(alpha=0.3)
        legend_right(ax)
    fig.tight_layout()
    return fig


def _uplift_figure(o: CatenaryOutcome):
    plt = pyplot()
    speeds = list(o.passages)
    ranges = o.acceptance
    fig, axes = plt.subplots(len(speeds), 2, figsize=(12, 3.2 * len(speeds)), squeeze=False,
                             gridspec_kw={"width_ratios": [2, 1]})
    for (ax, axb), speed in zip(axes, speeds):
        r = o.passages[speed]
        x0, x1 = r.analysis_window_m
        inside = np.flatnonzero((r.support_positions_m >= x0 - 1e-9) & (r.support_positions_m <= x1 + 1e-9))
        for j in inside:
            ax.plot(r.time_s, 1e3 * r.support_uplift_m[:, j, 0], lw=0.9, label=f"support at {number(r.support_positions_m[j])} m")
        ax.set(xlabel="time [s]", ylabel="uplift at the support [mm]", title=f"{o.title}, {number(speed)} km/h")
        ax.grid(alpha=0.3)
        legend_right(ax)
        peak = 1e3 * r.support_uplift_m[:, :, 0].max(axis=0)
        axb.bar(r.support_positions_m, peak, width=0.4 * np.diff(r.support_positions_m).mean(),
                color=["tab:blue" if j in inside else "0.7" for j in range(peak.size)])
        if ranges is not None and (speed, "low") in ranges.columns:
            lo, hi = ranges.loc["max_support_uplift_mm", (speed, "low")], ranges.loc["max_support_uplift_mm", (speed, "high")]
            axb.axhspan(lo, hi, color="tab:red", alpha=0.15, label="EN 50318 range")
            legend_right(axb)
        axb.set(xlabel="support position [m]", ylabel="max uplift [mm]", title="largest uplift per support")
        axb.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def _geometry_figure(o: CatenaryOutcome):
    plt = pyplot()
    g = o.geometry
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(10, 5.5), sharex=True)
    ax1.plot(g.x_m, g.messenger_height_m, label="messenger wire")
    ax1.plot(g.x_m, g.contact_wire_height_m, label="contact wire")
    for xd, zc, zm in zip(g.dropper_positions_m, g.dropper_contact_height_m, g.dropper_messenger_height_m):
        ax1.plot([xd, xd], [zc, zm], color="0.5", lw=0.6)
    ax1.set(ylabel="height [m]", title=f"{o.title}: designed static state (two central spans)")
    legend_right(ax1)
    ax1.grid(alpha=0.3)
    ax2.plot(g.x_m, 1e3 * g.elasticity_m_per_N, color="tab:purple")
    ax2.set(xlabel="position [m]", ylabel="static elasticity [mm/N]")
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def _sensitivity_figure(o: CatenaryOutcome):
    """Change of the mean and sigma from the adopted model, per case and speed."""
    plt = pyplot()
    ch = o.sensitivity_change[o.sensitivity_change.case != "adopted"]
    cases = list(dict.fromkeys(ch.case))
    speeds = list(o.speeds_kmh)
    fig, axes = plt.subplots(1, 2, figsize=(12, 0.35 * len(cases) + 1.8), sharey=True)
    y = np.arange(len(cases))
    h = 0.8 / len(speeds)
    for ax, q, label in zip(axes, ("mean_N", "std_N"), ("change of the mean Fm [N]", "change of sigma [N]")):
        for i, speed in enumerate(speeds):
            vals = ch[ch.speed_kmh == speed].set_index("case").reindex(cases)[q]
            ax.barh(y + (i - (len(speeds) - 1) / 2) * h, vals, height=h, label=f"{number(speed)} km/h")
        ax.axvline(0, color="k", lw=0.6)
        ax.set(xlabel=label)
        ax.grid(alpha=0.3, axis="x")
    axes[0].set_yticks(y, cases, fontsize=8)
    axes[0].invert_yaxis()
    legend_below(axes[1])
    fig.suptitle(f"{o.title}: what each alternative input moves, against the adopted model", fontsize=10)
    fig.tight_layout()
    return fig


# ------------------------------------------------------------------------------------ words


def _mark(o: CatenaryOutcome, key: str) -> str:
    row = o.parameters[o.parameters["key"] == key]
    return str(row["mark"].iloc[0]) if len(row) else ""


def _adopted_inputs(o: CatenaryOutcome) -> str:
    """The adopted uplift, pre-sag and steady-arm design, in words that follow the parameter file."""
    forces = " / ".join(f"{number(o.uplift_force_N[v])} N at {number(v)} km/h" for v in o.speeds_kmh)
    if isinstance(o.uplift_law, str):
        uplift = f"the uplift follows the `{o.uplift_law}` law ({forces})"
    else:
        uplift = f"a constant uplift of {number(float(o.uplift_law))} N on the frame at every speed"
    uplift += f" {_mark(o, 'pantograph.uplift')}"
    presag = (f"a contact-wire pre-sag of {number(1e3 * o.presag_mid_span_m)} mm at mid-span" if o.presag_mid_span_m > 0
              else "no contact-wire pre-sag")
    key = "catenary.presag_mid_span_m" if len(o.parameters[o.parameters.key == "catenary.presag_mid_span_m"]) \
        else "catenary.presag_at_droppers_m"
    presag += f" {_mark(o, key)}"
    arms = ("steady arms that hold the contact wire at its design height in the static design"
            if o.steady_arms_hold_design_height else
            f"steady arms that carry no static force (the wire hangs {number(1e3 * o.support_dip_m)} mm below its "
            "design height at the supports)")
    arms += f" {_mark(o, 'catenary.steady_arms_hold_design_height')}"
    return f"The adopted model has {uplift}, {presag} and {arms}."


def _explain(o: CatenaryOutcome, row: dict) -> str:
    """Why a statistic of the adopted model is outside its range: which alternatives bring it inside."""
    if row["pass"]:
        return ""
    side = "above" if row["deviation"] > 0 else "below"
    text = f"{number(abs(row['deviation']), 4)} {row['unit']} {side} the range"
    if o.sensitivity is None:
        return text
    q, v = row["quantity"], row["speed_kmh"]
    sel = (o.sensitivity.speed_kmh == v) & (o.sensitivity.case != "adopted") & o.sensitivity_pass[q].to_numpy()
    fixes = [f"{c} ({number(val, 4)})" for c, val in zip(o.sensitivity.case[sel], o.sensitivity[q][sel])]
    return text + ("; inside with: " + ", ".join(fixes) if fixes else "; outside in every sensitivity case")


def _tally(o: CatenaryOutcome) -> pd.DataFrame:
    """How many statistics each case puts inside the ranges, and which are outside."""
    rows = []
    for case, g in o.sensitivity.groupby("case", sort=False):
        row = {"case": case, "change": _describe(case)}
        for v in o.speeds_kmh:
            r = g[g.speed_kmh == v]
            if len(r):
                passed = o.sensitivity_pass.loc[r.index[0]]
                row[f"inside at {number(v)} km/h"] = f"{int(r['inside'].iloc[0])}/{int(r['checked'].iloc[0])}"
                row[f"outside at {number(v)} km/h"] = ", ".join(q for q in o.acceptance.index if not passed[q]) or "-"
        rows.append(row)
    return pd.DataFrame(rows)


def _verdict_words(o: CatenaryOutcome) -> list[str]:
    """Every case that loses a verdict the adopted model holds, said in words."""
    lines = []
    s, ok = o.sensitivity, o.sensitivity_pass
    adopted = {v: i for i, c, v in zip(s.index, s.case, s.speed_kmh) if c == "adopted"}
    for case, g in s[s.case != "adopted"].groupby("case", sort=False):
        parts = []
        for i in g.index:
            v = g.loc[i, "speed_kmh"]
            lost = [q for q in o.acceptance.index if ok.loc[adopted[v], q] and not ok.loc[i, q]]
            if lost:
                verb = "leaves its range" if len(lost) == 1 else "leave their ranges"
                parts.append(f"at {number(v)} km/h {', '.join(lost)} {verb} "
                             f"({int(g.loc[i, 'inside'])}/{int(g.loc[i, 'checked'])} inside)")
        if parts:
            lines.append(f"- `{case}`, {_describe(case)}: " + "; ".join(parts) + ".")
    return lines


def _reference_section(out: ReportWriter, o: CatenaryOutcome) -> list[str]:
    sec = []
    if o.validation is not None:
        table = o.validation.copy()
        table["explanation"] = [_explain(o, r) for r in table.to_dict("records")]
        md = out.table(f"{o.name}_validation", table)
        sec += ["### Statistics against the EN 50318 acceptance ranges\n",
                f"**{int(table['pass'].sum())} of {len(table)} values inside their range.** {_adopted_inputs(o)} "
                "Each [?] input is an inference, not a value read in the standard; its alternatives are run below.\n",
                md]
    if o.convergence is not None:
        c = o.convergence
        speed = max(o.speeds_kmh)
        sec += [f"### Convergence at {number(speed)} km/h\n",
                "Halving the element size or the time step changes sigma by "
                f"{signed(c.loc[1, 'std_change_percent'], 3)} % and {signed(c.loc[2, 'std_change_percent'], 3)} %; the "
                "criterion is a change below 2 %.\n",
                out.table(f"{o.name}_convergence", c)]
    sens = o.sensitivity.copy()
    sens.insert(1, "change", [_describe(c) for c in sens.case])
    sec += ["### What each alternative input moves (one input changed at a time)\n",
            "Each row changes one input of the adopted model (a [?] choice, a numerical setting or the "
            "post-processing) and is otherwise the adopted run; none is adopted. Values:\n",
            out.table(f"{o.name}_sensitivity", sens),
            "\nChange from the adopted model at the same speed (N, mm, %):\n",
            out.table(f"{o.name}_sensitivity_change", o.sensitivity_change),
            "\nThe same runs against the acceptance ranges:\n",
            out.table(f"{o.name}_sensitivity_ranges", _tally(o)),
            f"\n![sensitivity]({o.name}_sensitivity.png)\n"]
    words = _verdict_words(o)
    sec += (["Alternatives that put a statistic outside its range where the adopted model has it inside:\n", *words, ""]
            if words else ["No alternative puts a statistic outside its range where the adopted model has it inside.\n"])
    if o.sensitivity_not_run:
        sec.append("Named in the study file but equal to the adopted inputs, so not run: "
                   + ", ".join(f"`{c}` ({_describe(c)})" for c in o.sensitivity_not_run) + ".\n")
    return sec


def _catenary_section(out: ReportWriter, o: CatenaryOutcome) -> str:
    out.plot(f"{o.name}_static_state", _geometry_figure, o)
    out.table(f"{o.name}_model_summary", o.model_summary)
    out.table(f"{o.name}_parameters", o.parameters)
    out.plot(f"{o.name}_contact_force", _force_figure, o)
    out.plot(f"{o.name}_support_uplift", _uplift_figure, o)
    w = o.analysis_window_m
    sec = [f"## {o.title}\n",
           f"{o.n_spans} spans of {number(o.span_length_m)} m, assessed over the {o.central_spans} central spans "
           f"({number(w[0])}–{number(w[1])} m); {o.n_dof} free DOFs.\n",
           f"![static state]({o.name}_static_state.png)\n"]
    if o.is_reference:
        out.plot(f"{o.name}_sensitivity", _sensitivity_figure, o)
        sec += _reference_section(out, o)
    else:
        sec += ["### Figures (no acceptance bands in hand for this case)\n",
                out.table(f"{o.name}_statistics", o.statistics.drop(columns=["catenary"]))]
    sec += [f"![contact force]({o.name}_contact_force.png)\n", f"![support uplift]({o.name}_support_uplift.png)\n"]
    return "\n".join(sec)


def _summary(result: Result) -> list[str]:
    md = ["## Summary\n"]
    for o in result.catenaries:
        if o.validation is None:
            fig = "; ".join(f"Fm {number(r.mean_N)} N, sigma {number(r.std_N)} N at {number(r.speed_kmh)} km/h"
                            for r in o.statistics[o.statistics.variant == "adopted"].itertuples())
            md.append(f"- {o.title}: {fig}; figures reported without bands (its result bands are not in hand).")
            continue
        st = o.statistics[o.statistics.variant == "adopted"].set_index("speed_kmh")
        for speed, g in o.validation.groupby("speed_kmh"):
            fails = g[~g["pass"]]
            words = ("; outside: " + ", ".join(f"{q} ({number(v, 4)} against {number(lo)}–{number(hi)})"
                                               for q, v, lo, hi in zip(fails.quantity, fails.value, fails.low, fails.high))
                     if len(fails) else ", none outside")
            md.append(f"- EN 50318 at {number(speed)} km/h: {int(g['pass'].sum())}/{len(g)} inside their range "
                      f"(Fm {number(st.loc[speed, 'mean_N'])} N, sigma {number(st.loc[speed, 'std_N'])} N){words}.")
        md.append(f"- {_adopted_inputs(o)}")
    return md + [""]


def _model_text(result: Result, o: CatenaryOutcome | None) -> str:
    if o is not None and o.convergence is not None:
        c = o.convergence
        conv = (f"halving the element size changes the contact-force standard deviation at {number(max(o.speeds_kmh))} km/h by "
                f"{signed(c.loc[1, 'std_change_percent'], 3)} %, halving the time step by {signed(c.loc[2, 'std_change_percent'], 3)} % "
                "(convergence table below; also tests/catenary/test_catenary_convergence.py)")
    else:
        conv = "convergence in element size and time step: tests/catenary/test_catenary_convergence.py"
    filt = (f"Butterworth low-pass, {number(o.filter_cutoff_Hz)} Hz, order {o.filter_order} applied forward and backward "
            "(zero phase, scipy.signal.sosfiltfilt)") if o is not None else "Butterworth low-pass, zero phase"
    return (
        "## Model and numerics\n\n"
        "Contact and messenger wires: tensioned Euler–Bernoulli beams (2-node Hermite elements, bending + geometric "
        "stiffness, consistent mass), on one mesh; droppers: axial springs that go slack in compression; messenger "
        "supports and steady arms: vertical springs; wires pinned at the first and last supports. Static state "
        "designed: the contact wire held at its designed height and pre-sag at every dropper (and at the supports when "
        "the steady arms hold it) gives the dropper tensions, the messenger held at every support under them gives its "
        "shape, and the dropper lengths follow. Dynamic displacements from that state; Rayleigh damping on the catenary. "
        "Pantograph: lumped-mass chain, uplift as a constant force on the frame. Contact: one-sided penalty, "
        f"k_c = {number(result.contact_stiffness_N_per_m / 1e3)} kN/m. Time integration: Newmark average acceleration, "
        f"dt = {number(result.time_step_s * 1e3)} ms, effective matrix factorised once per catenary (banded Cholesky); "
        f"element size {number(result.element_size_m)} m; {conv}. Post-processing: {filt}; statistics over the central "
        "spans; loss of contact from the unfiltered force; uplift = largest dynamic uplift of the contact wire at the "
        "supports of the assessed spans.\n"
    )


_SOURCES = (
    "## Sources\n\n"
    "- EN 50318:2002 reference case and ranges: secondary sources, every value with its mark and every [?] with its "
    "reasoning in workbench/catenary/parameters/en50318.yaml (marks [2], [1], [?] as in docs/en50318-reference.md).\n"
    "- Bruni S. et al., The results of the pantograph–catenary interaction benchmark, Vehicle System Dynamics "
    "53(3), 2015 (parameters as held in a public UI's defaults): workbench/catenary/parameters/benchmark2015.yaml.\n"
    "- EN 50367: mean contact-force curve for AC lines (workbench/catenary/pantograph.py, `en50367_ac_mean_force`).\n"
)


def _box(result: Result) -> Summary:
    """The summary box: the reference case against its ranges, speed by speed."""
    numbers, outside, counts = [], [], []
    ref = next((o for o in result.catenaries if o.validation is not None), None)
    if ref is None:
        o = result.catenaries[0]
        st = o.statistics[o.statistics.variant == "adopted"]
        numbers = [KeyNumber(f"contact-force σ at {number(r.speed_kmh)} km/h ({o.title})", quantity(r.std_N, "N"),
                             table="statistics.csv")
                   for r in st.itertuples()][:6]
        return Summary(verdict="No acceptance ranges are in hand for these catenaries: their figures are reported "
                       "without a verdict.", numbers=numbers, next_step="Add the EN 50318 reference case "
                       "(`catenaries: [en50318, ...]`) to validate the model.")
    v = ref.validation
    for speed, g in v.groupby("speed_kmh"):
        counts.append((speed, int(g["pass"].sum()), len(g)))
        numbers.append(KeyNumber(f"statistics inside their range at {number(speed)} km/h", f"{int(g['pass'].sum())} of {len(g)}",
                                 "all", not bool(g["pass"].all()), f"{ref.name}_validation.csv"))
        for q in ("std_N", "max_support_uplift_mm"):
            row = g[g.quantity == q]
            if len(row):
                r = row.iloc[0]
                what = {"std_N": "contact-force σ", "max_support_uplift_mm": "largest support uplift"}[q]
                numbers.append(KeyNumber(f"{what} at {number(speed)} km/h",
                                         f"{number(r['value'], 3)} {r['unit']}",
                                         f"{number(r['low'])}–{number(r['high'])} {r['unit']}", not bool(r["pass"]),
                                         f"{ref.name}_validation.csv"))
    for r in v[~v["pass"]].to_dict("records"):
        outside.append(f"{r['quantity']} at {number(r['speed_kmh'])} km/h: {number(r['value'], 4)} {r['unit']}, "
                       f"{_explain(ref, r)}.")
    if ref.convergence is not None:
        c = ref.convergence
        worst = float(np.nanmax(np.abs(c["std_change_percent"].iloc[1:])))
        if worst >= 2.0:
            outside.append(f"Convergence: halving the element size or the time step changes σ by up to "
                           f"{number(worst, 3)} % (criterion: below 2 %).")
    every = all(k == n for _, k, n in counts)
    verdict = (f"The finite-element catenary {'reproduces' if every else 'does not fully reproduce'} the EN 50318 "
               "reference case: " + ", ".join(f"{k} of {n} statistics inside their ranges at {number(s)} km/h"
                                              for s, k, n in counts) + ".")
    step = ("Use the `en50318` catenary for the pantograph studies (`studies/pantograph_compare.yaml` decides its "
            "operation claim on it)." if every else
            "Before trusting the catenary for pantograph studies, check the [?] inputs the sensitivity table names "
            "for the statistics outside their ranges (*Outside a limit or flagged*).")
    return Summary(verdict=verdict, numbers=numbers[:6], next_step=step, outside=outside)


def write(result: Result, context: StudyContext) -> None:
    """Write the tables, figures and the report of a finished study into ``context.out_dir``."""
    out = ReportWriter(context.out_dir)
    sections = [_catenary_section(out, o) for o in result.catenaries]
    out.table("runs", result.runs)
    out.table("statistics", result.statistics)
    reference = next((o for o in result.catenaries if o.is_reference), None)
    assumptions = []
    for o in result.catenaries:
        assumptions.append(f"**{o.title}**\n")
        assumptions += [f"- `{r.key}` = {r.value} {r.unit}: {r.note}"
                        for r in o.parameters[o.parameters["mark"] == "[?]"].itertuples()]
        if not o.encumbrance_affects_dynamics:
            assumptions.append("- The encumbrance has no effect on the dynamics here: the droppers are massless and "
                               "their stiffness is given, so it only sets the dropper lengths.")
        assumptions.append("")
    findings, figures = take_figures("\n".join([*_summary(result)[1:], *sections]))
    appendix = [Section("Model and numerics", _model_text(result, reference).split("\n", 2)[2]),
                Section("Assumptions ([?] in the parameter files)", "\n".join(assumptions)),
                Section("Runs", markdown_table(result.runs) + f"\nAll passages: {number(result.wall_time_s)} s wall "
                        f"({result.workers} worker processes).\n"),
                Section("Sources", _SOURCES.split("\n", 2)[2])]
    write_page(out, Page(title="EN 50318 validation of the finite-element catenary", intro=result.description or "",
                         summary=_box(result), findings=findings, figures=figures, appendix=appendix,
                         warnings=run_warnings(context)))
    context.headline = _headline(result)


def _headline(result: Result) -> str:
    """"EN 50318: 8/8 inside at 250 km/h, 8/8 at 300 km/h" from the validation table."""
    parts = []
    for o in result.catenaries:
        if o.validation is None:
            continue
        for speed, g in o.validation.groupby("speed_kmh"):
            parts.append(f"{int(g['pass'].sum())}/{len(g)} inside at {number(speed)} km/h")
    return "EN 50318: " + ", ".join(parts) if parts else ""

"""The report of a sensitivity study: CSV/Markdown tables, figures and report.md/.html, written
from a :class:`~.result.Result` alone (every number in the prose is formatted from it).

Display units: mm, kN, MPa (:func:`workbench.sensitivity.methods.display_unit`); the CSV tables
name the unit of each column or carry it in a unit column.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pandas as pd

from workbench import evaluation as ev
from workbench.reports.display import number
from workbench.reports.figures import format_value
from workbench.reports.page import Page, Section, run_warnings, take_figures, write_page
from workbench.reports.sections import (
    assumptions_section,
    design_title,
    failures_section,
    inherited_values_section,
    relative_path,
)
from workbench.reports.writer import ReportWriter
from workbench.sensitivity.methods import MORRIS_UNBOUNDED_RANGE, display_unit, parameter_display
from workbench.studies.schema import BUILTIN_DESIGNS
from workbench.studies.sensitivity.figures import (
    CONVERGENCE_TOP,
    INDICES_TOP,
    band_figure,
    convergence_figure,
    histogram_figure,
    indices_figure,
    morris_figure,
    percent,
)
from workbench.studies.sensitivity.result import Result
from workbench.studies.sensitivity.schema import parameter_unit
from workbench.studies.sensitivity.summary import envelope_table, summary

#: what each solver models, for the method paragraph
SOLVER_WORDS = {
    "dynamic": " (compressible oil in two chambers joined by check valves, implicit BDF2: shows the paper's dynamic "
               "hysteresis and reverses without a force jump)",
    "dynamic_single_pressure": " (compressible oil, one pressure as eqs. (1)-(2) are printed: the dynamic "
                               "hysteresis, with a force jump where pressure is stored at a reversal)",
    "quasi_static": " (incompressible oil: no dynamic hysteresis)",
}


# =============================================================================================
# Tables
# =============================================================================================
def parameter_table(result: Result) -> pd.DataFrame:
    """The varied parameters in display units: nominal, distribution, reachable range, provenance."""
    plan = result.plan
    rows = []
    for name, spec, dist in zip(plan.names, plan.specs, plan.distributions):
        du, f = parameter_display(parameter_unit(plan.base, name), name)
        lo, hi = dist.support
        info = plan.base.info.get(name)
        rows.append({"parameter": name, "unit": du, "nominal": float(plan.base.value(name)[0]) * f,
                     "distribution": dist.describe(1.0 / f, du), "low": lo * f, "high": hi * f,
                     "range_provenance": spec.provenance or "study file",
                     "nominal_provenance": info.provenance if info is not None else "",
                     "description": info.description if info is not None else ""})
    return pd.DataFrame(rows)


def output_table(result: Result) -> pd.DataFrame:
    """The output columns: what each is, at which excitation, its SI unit (the one of its
    definition and of samples.csv) and the display unit of the report's tables and figures."""
    plan = result.plan
    rows = []
    for o in plan.outputs:
        exc = ""
        if o.excitation is not None:
            exc = f"{o.excitation} ({number(plan.excitations[o.excitation].velocity_amplitude, 3)} m/s)"
        rows.append({"output": o.column, "metric": o.metric, "excitation": exc, "envelope": o.envelope or "",
                     "si_unit": o.unit, "display_unit": display_unit(o.unit, o.column)[0], "definition": o.kind.description})
    return pd.DataFrame(rows)


def excitation_table(result: Result) -> pd.DataFrame:
    plan = result.plan
    rows = []
    for name, spec in result.config.excitations.items():
        e = plan.excitations[name]
        rows.append({"excitation": name, "amplitude_mm": spec.amplitude_m * 1e3, "frequency_Hz": e.frequency,
                     "velocity_amplitude_m_s": e.velocity_amplitude, "cycles": spec.cycles,
                     "samples_per_cycle": spec.samples_per_cycle,
                     "nominal": "yes" if name == plan.nominal_excitation else ""})
    return pd.DataFrame(rows)


def ranking_table(indices: pd.DataFrame, key: str = "ST") -> pd.DataFrame:
    """One column per output: its parameters by rank, ``parameter (index ± half-width)``."""
    cols = {}
    for out, sub in indices.groupby("output", sort=False):
        sub = sub.sort_values("rank", kind="stable")
        conf = f"{key}_conf" if f"{key}_conf" in sub else None
        cols[out] = [f"{p} ({number(v)}" + (f" ± {number(c)})" if conf else ")")
                     for p, v, c in zip(sub["parameter"], sub[key], sub[conf] if conf else sub[key])]
    if not cols:
        return pd.DataFrame()
    depth = max(len(v) for v in cols.values())
    frame = pd.DataFrame({"rank": range(1, depth + 1)})
    for k, v in cols.items():
        frame[k] = v + [""] * (depth - len(v))
    return frame


def band_table(result: Result) -> pd.DataFrame:
    """The F-x band in display units: x [mm], quantiles and the nominal design [kN]."""
    band = result.band
    table = pd.DataFrame({"branch": band["branch"], "x_mm": band["x_m"] * 1e3})
    for c in [c for c in band.columns if c.startswith("q")]:
        table[f"{c}_kN"] = band[c] * 1e-3
    table["nominal_kN"] = band["nominal"] * 1e-3
    return table


# =============================================================================================
# Sections
# =============================================================================================
def title(result: Result, ctx) -> str:
    """"Sensitivity study: <name> — <design>", the design with every value the study changed."""
    base, name = result.plan.base, result.config.design.base
    if name not in BUILTIN_DESIGNS:
        name = relative_path(ctx.resolve(name))
    changes = {}
    for k, (new, old) in result.design_changes.items():
        unit, f = parameter_display(parameter_unit(base, k), k)
        changes[k] = (new * f, old * f, unit if unit != "1" else "")
    return f"Sensitivity study: {ctx.name} — {design_title(name, changes)}"


def _cache_sentence(result: Result) -> str:
    n, reused = result.cache_chunks_looked_up, result.cache_chunks_reused
    if n == 0:
        return ""
    pant = any(o.excitation is None for o in result.plan.outputs)
    tail = " The pantograph outputs are not cached: they were computed in this run." if pant else ""
    chunks = f"{n} chunk{'s' if n > 1 else ''} of loop evaluations"
    if reused == 0:
        none = "None of the" if n > 1 else "The one"
        return f" {none} {chunks} came from the evaluation cache: computed in this run.{tail}" if n > 1 else \
            f" {none} {chunks} was not in the evaluation cache: computed in this run.{tail}"
    return (f" {reused} of the {chunks} {'were' if reused > 1 else 'was'} reused from the evaluation cache (an "
            f"earlier run of the same designs and conditions), {n - reused} computed in this run.{tail}")


def method_paragraph(result: Result) -> str:
    res, m, plan = result.analysis, result.config.method, result.plan
    tail = (f"Seeds: sampling {res.seed}, analysis {res.analysis_seed}. Evaluation took {number(result.evaluation_s)} s."
            + _cache_sentence(result) + result.stack_tables + "\n")
    if m.name == "morris":
        return (f"**Method**: Morris elementary-effects screening (SALib {result.salib_version}: `sample.morris`, "
                f"`analyze.morris`), {res.trajectories} trajectories on a {res.levels}-level grid, "
                f"{len(plan.names)} parameters: {result.designs} designs. " + tail)
    n_exc = len({o.excitation for o in plan.outputs if o.excitation})
    pant = " and the pantograph model" if any(o.excitation is None for o in plan.outputs) else ""
    orders = "first, second and total" if res.second_order else "first and total"
    return (f"**Method**: Sobol' variance-based sensitivity (SALib {result.salib_version}: `sample.sobol`, "
            f"`analyze.sobol`), N = {res.N} base samples, {len(plan.names)} parameters, {orders} order indices: "
            f"{result.designs} designs, each simulated at {n_exc} excitation(s){pant}. Bootstrap intervals: "
            f"{m.bootstrap} resamples at {percent(m.conf_level)} %; the study asks for half-widths of at most "
            f"{number(m.wide_interval)} (`method.wide_interval`). " + tail)


def sobol_section(result: Result, writer: ReportWriter) -> list[str]:
    res, m = result.analysis, result.config.method
    idx = res.indices.copy()
    writer.table("sobol_indices", idx)
    md = ["## Sobol' indices\n",
          "`S1` is the share of an output's variance caused by a parameter alone, `ST` the share it takes part in "
          "(alone or through interactions); `ST - S1` measures interactions and `ST` ~ 0 means the parameter can be "
          "fixed at any value within its range without changing the output. Intervals are bootstrap estimates of "
          f"the estimator noise ({percent(m.conf_level)} %). Full table: `sobol_indices.csv`. Ranking by `ST` "
          "(`parameter (ST ± half-width)`):\n",
          writer.table("ranking", ranking_table(idx, "ST"))]
    if res.second is not None:
        writer.table("sobol_second_order", res.second)
        top = res.second.reindex(res.second["S2"].abs().sort_values(ascending=False).index).head(10)
        md.append(f"Second-order indices `S2` (the {len(top)} largest; all in `sobol_second_order.csv`):\n")
        md.append(writer.table("sobol_second_order_top", top))
    converging = res.convergence is not None and len(res.convergence)
    if converging:
        writer.plot("convergence", convergence_figure, res.convergence)
    writer.plot("indices", indices_figure, idx, m.conf_level)
    shown = min(INDICES_TOP, len(result.plan.names))
    which = (f"its {shown} parameters of largest ST (all {len(result.plan.names)} in the ranking table)"
             if shown < len(result.plan.names) else "its parameters by ST")
    md.append(f"![Sobol' indices, a panel per output with {which}](indices.png)\n")
    if converging:
        writer.table("sobol_convergence", res.convergence)
        md.append("## Convergence of the indices\n")
        md.append("The indices recomputed on the first 2^k base samples (Sobol' sequences are nested, so these "
                  "prefixes are balanced designs in their own right: no extra evaluations). The estimates should "
                  "settle and their intervals shrink roughly as 1/sqrt(N); an index that still moves or an interval "
                  "that is still wide asks for a larger N. Table: `sobol_convergence.csv`.\n")
        md.append(f"![convergence of the indices, a panel per output with its {CONVERGENCE_TOP} parameters of "
                  "largest final ST: ST solid with its interval shaded, S1 dashed](convergence.png)\n")
    return md


def morris_section(result: Result, writer: ReportWriter) -> list[str]:
    indices = result.analysis.indices
    writer.table("morris_indices", indices)
    rank_md = writer.table("ranking", ranking_table(indices, "mu_star_over_std"))
    writer.plot("morris", morris_figure, indices)
    lo, hi = MORRIS_UNBOUNDED_RANGE
    return ["## Morris screening\n",
            "`mu*` is the mean absolute elementary effect (the change of the output for a step across the parameter's "
            "range, in the output's unit; shown divided by the output's standard deviation), `sigma` the spread of "
            "the effects: a large `sigma` against `mu*` signals non-linearity or interactions. Parameters with a "
            "small `mu*` can be left out of a Sobol' study. The grid spans each bounded distribution's whole range "
            f"(classic Morris); a normal one between its {percent(lo)} and {percent(hi)} % quantiles. Ranking by "
            "`mu*/std` (full table: `morris_indices.csv`):\n",
            rank_md, "![Morris mu* and sigma](morris.png)\n",
            "## Uncertainty propagation\n",
            "Not computed: Morris trajectories sample a grid, not the input distributions. Run the study with "
            "`method: {name: sobol}` for quantiles, the F-x band and limit probabilities.\n"]


def _limit_words(result: Result) -> list[str]:
    """Each limit in words: how often the samples break it, and whether the nominal design does."""
    lines = []
    conf = percent(result.config.method.conf_level)
    for lim, row in zip(result.plan.limits, result.limit_probabilities.itertuples(index=False)):
        unit, f = display_unit(result.plan.units[lim.output], lim.output)
        if lim.low is not None and lim.high is not None:
            bounds = f"outside its range {format_value(lim.low * f)}-{format_value(lim.high * f)} {unit}"
        elif lim.low is not None:
            bounds = f"below its minimum {format_value(lim.low * f)} {unit}"
        else:
            bounds = f"above its maximum {format_value(lim.high * f)} {unit}"
        nominal = result.nominal.get(lim.output, math.nan)
        outside = (lim.low is not None and nominal < lim.low) or (lim.high is not None and nominal > lim.high)
        nominal_words = ("the nominal design itself is outside this limit" if outside else
                         "the nominal design is within it" if math.isfinite(nominal) else
                         "the nominal design has no value")
        lines.append(f"- `{lim.output}` is {bounds} in {row.broken} of {row.valid} samples "
                     f"({format_value(100 * row.probability, 3)} %, {conf} % interval "
                     f"{format_value(100 * row.ci_low, 3)}-{format_value(100 * row.ci_high, 3)} %); {nominal_words} "
                     f"({format_value(nominal * f)} {unit}).")
    return lines


def envelope_words(result: Result) -> list[str]:
    """Each target envelope in words: how many samples leave it, and whether the nominal design does."""
    lines = []
    for o in result.plan.outputs:
        if o.column not in result.envelope_exceedances:
            continue
        k, n = result.envelope_exceedances[o.column]
        unit, f = display_unit(o.unit, o.column)
        nominal = result.nominal.get(o.column, math.nan)
        where = ("the nominal design stays inside it" if nominal == 0 else
                 f"the nominal design itself leaves it (RMS force outside {format_value(nominal * f)} {unit})"
                 if math.isfinite(nominal) else "the nominal design has no value")
        share = format_value(100 * k / n, 3) if n else ""
        lines.append(f"- Target envelope `{o.envelope}` at `{o.excitation}`: {k} of {n} samples leave it ({share} %; "
                     f"column `{o.column}`); {where}.")
    return ["\n".join(lines) + "\n"] if lines else []


def uncertainty_section(result: Result, writer: ReportWriter) -> list[str]:
    uq, m = result.config.uncertainty, result.config.method
    values = result.independent_outputs()
    band_q = uq.band.quantiles if uq.band is not None else (0.05, 0.95)
    writer.plot("histograms", histogram_figure, result, values, band_q)
    md = ["## Uncertainty propagation\n",
          f"From the {result.independent_rows} independent rows (the `A` and `B` matrices) of the same Sobol' design: "
          "each is a draw from the joint input distribution (a scrambled quasi-random one, so the statistics converge "
          "faster than for plain Monte Carlo). Missing values are excluded and counted. Values in the unit of the "
          "`unit` column (display units); `cov` is the coefficient of variation std/|mean| [-], `q<p>` the "
          "p % quantile.\n",
          writer.table("uncertainty", result.uncertainty),
          f"![output histograms](histograms.png)\n\nHistograms: dashed lines at the {percent(band_q[0])} and "
          f"{percent(band_q[1])} % quantiles, black the nominal design, red the limits.\n"]
    md += envelope_words(result)
    envelopes = envelope_table(result)
    if len(envelopes):
        md.append(f"Probability of leaving each target envelope, with its {percent(m.conf_level)} % Wilson interval "
                  "(as in the summary box):\n")
        md.append(writer.table("envelope_exceedance", envelopes))
    if result.limit_probabilities is not None:
        md.append("### Probability of breaking a limit\n")
        md.append(f"Share of the samples outside the limits (`broken` of `valid`), with a {percent(m.conf_level)} % "
                  "Wilson interval (`ci_low`-`ci_high`; binomial, conservative for quasi-random samples); `min` and "
                  "`max` in the `unit` column's unit.\n")
        md.append(writer.table("limits", result.limit_probabilities))
        md.append("\n".join(_limit_words(result)) + "\n")
    if result.band is not None:
        md += band_section(result, writer)
    return md


def band_section(result: Result, writer: ReportWriter) -> list[str]:
    plan, spec = result.plan, result.config.uncertainty.band
    exc = plan.excitations[plan.nominal_excitation]
    writer.table("fx_band", band_table(result))
    drawn = [n for n in plan.envelopes if plan.envelope_excitation[n] == plan.nominal_excitation]
    fig_title = (f"F-x loops at {plan.nominal_excitation} ({number(exc.velocity_amplitude, 3)} m/s): "
                 f"{result.band_designs} samples")
    writer.plot("fx_band", band_figure, result, fig_title)
    envelope_words = (f" The target envelope{'s' if len(drawn) > 1 else ''} "
                      f"{', '.join(f'`{n}`' for n in drawn)} checked at this excitation "
                      f"{'are' if len(drawn) > 1 else 'is'} shaded green (bounds as lines)." if drawn else "")
    return ["### Band of F-x loops\n",
            f"The loops of {result.band_designs} sampled designs at the nominal excitation `{plan.nominal_excitation}`, "
            f"each averaged in {spec.bins} displacement bins per branch; per bin the {percent(spec.quantiles[0])}, 50 and "
            f"{percent(spec.quantiles[1])} % quantiles across the designs ({result.band_failed} failed designs excluded). "
            "Only these bin averages are kept, never the time histories, so memory stays bounded. Table: "
            f"`fx_band.csv` (x in mm, forces in kN). Right: the compression stroke as |F| in N.{envelope_words}\n",
            "![F-x band](fx_band.png)\n"]


def failures_words(result: Result) -> list[str]:
    """The outputs with missing values, grouped by count: how many designs, what it cost the analysis."""
    unit_name = "base samples" if result.method == "sobol" else "trajectories"
    total = "base_samples" if result.method == "sobol" else "trajectories"
    dropped = result.analysis.dropped.set_index("output")
    groups: dict[tuple, list[str]] = {}
    for row in result.missing.itertuples(index=False):
        if row.valid < row.designs:
            d = dropped.loc[row.output]
            key = (row.designs, row.designs - row.valid, row.not_converged, row.undefined, int(d["dropped"]),
                   int(d[total]))
            groups.setdefault(key, []).append(f"`{row.output}`")
    lines = []
    for (designs, gone, not_conv, undefined, drop, blocks), outs in groups.items():
        lines.append(f"- {', '.join(outs)}: {gone} of {designs} designs without a value "
                     f"({format_value(100 * gone / designs, 2)} %: {not_conv} not converged, {undefined} undefined); "
                     f"{drop} of {blocks} {unit_name} ({format_value(100 * drop / blocks, 2)} %) dropped from "
                     f"{'its analysis' if len(outs) == 1 else 'the analysis of each'}.")
    return lines


def failures_md(result: Result, writer: ReportWriter) -> list[str]:
    md = failures_section(result.not_converged, result.designs)
    md.append("A design whose solve did not converge gives no value (NaN), and some metrics are undefined for some "
              "loops. SALib's estimators need complete samples, so for each output the base samples (Sobol': the "
              "whole block A, AB_j, [BA_j], B of one base sample; Morris: the whole trajectory) holding a missing "
              "value are dropped from that output's analysis; the estimators stay consistent with a smaller N. "
              "Nothing is imputed. The uncertainty statistics exclude missing values and count them.\n")
    md.append(writer.table("failures", result.missing))
    words = failures_words(result)
    if words:
        md.append("\n".join(words) + "\n")
    return md


def _design_description(result: Result) -> str:
    design = result.config.design
    if design.base in BUILTIN_DESIGNS:
        text = (f"the built-in {design.base} parameter set (the paper's Table 2 and the design note's assumed "
                "values; every nominal value with its provenance in `design_parameters.csv`)")
    else:
        text = (f"the parameter file `{relative_path(design.base)}` (nominal values and provenance in "
                "`design_parameters.csv`)")
    if design.overrides:
        text += f", with {', '.join(f'{k} = {v}' for k, v in design.overrides.items())} set by the study"
    if design.Ce is not None or design.Cw is not None:
        text += f"; Ce = {design.Ce!r}, Cw = {design.Cw!r} as the study file sets them"
    return text


def displayed_parameters(table: pd.DataFrame) -> pd.DataFrame:
    """The design's parameter table (SI) with values in display units (mm, kN, MPa)."""
    shown = table.copy()
    pairs = [display_unit(u) for u in shown["unit"]]
    shown["value"] = [format_value(v * f) if np.isfinite(v) else str(v) for v, (_, f) in zip(shown["value"], pairs)]
    shown["unit"] = [u for u, _ in pairs]
    return shown


def assumption_lines(result: Result, exc_md: str) -> list[str]:
    config, plan = result.config, result.plan
    shield = plan.base.shielding
    cycles = {s.cycles for s in config.excitations.values()}
    lines = [
        f"Model: {_design_description(result)}; flow network `{plan.base.flow_network}`, shielding law `{shield}`"
        + (" (partial coverage: a hole's open area shrinks continuously as the guide seat covers it; the paper's step "
           "law would make the outputs jump at the sample spacing and quantise the effect of hole-position "
           "tolerances)" if shield == "partial" else " (the paper's step law: outputs that depend on hole positions "
           "change in steps of the sample spacing)") + ".",
        f"Solver: `{config.solver}`" + SOLVER_WORDS[config.solver] + ".",
        "Excitations: sinusoids starting at full compression, at rest with P = 0; outputs from "
        + ("the single cycle" if cycles == {1} else "the last cycle") + ":\n\n" + exc_md,
        "Parameters are sampled independently (no correlation between them); ranges and their provenance are in the "
        "parameter table above.",
    ]
    if "d1" in plan.names:
        lines.append("`d1` sets every inlet hole of a design to one diameter (one drill for all of them).")
    shims = [n for n in plan.names if n in plan.base.shim_symbols]
    if shims:
        lines.append(f"The shims {', '.join(f'`{n}`' for n in shims)} vary independently of each other.")
    if any(o.metric in ("cushion_onset", "cushion_peak_position", "first_hole_position", "last_hole_position",
                        "open_holes_force") for o in plan.outputs):
        lines.append("Displacement-located metrics (`cushion_onset`, `open_holes_force`, ...) are resolved to the "
                     "sample spacing of their excitation (2 pi a / samples_per_cycle at mid-stroke).")
    for src in sorted({o.kind.source for o in plan.outputs if o.excitation is None}):
        from workbench.pantograph.raise_lower import STEP_RETRIES  # the pantograph package only when it ran

        fn = "lowering_metrics" if src == ev.LOWERING else "raising_metrics"
        lines.append(f"{src.capitalize()} outputs from `workbench.pantograph.{fn}` with options "
                     f"{config.pantograph.described(config.installation)}; a run its fixed-point check flags is "
                     f"repeated with the time step halved (up to {STEP_RETRIES} times), and a design still flagged "
                     "counts as missing.")
    return lines


def warnings_md(result: Result) -> list[str]:
    notes = result.analysis.warnings
    if notes:
        return ["\n## Warnings\n", "\n".join(f"- {w}" for w in notes) + "\n"]
    return ["\n## Warnings\n", "None: every output had complete samples, intervals below "
            f"{number(result.config.method.wide_interval)} and no index negative beyond its interval by more than a "
            f"tenth of that.\n"]


# =============================================================================================
# The report
# =============================================================================================
def write(result: Result, ctx) -> None:
    """Tables (CSV + Markdown), figures and report.md/.html of a sensitivity study into ``ctx.out_dir``."""
    started = time.perf_counter()
    writer = ReportWriter(ctx.out_dir)
    config = result.config
    par_md = writer.table("parameters", parameter_table(result))
    out_md = writer.table("outputs", output_table(result))
    exc_md = writer.table("excitations", excitation_table(result))
    if config.write_samples:
        writer.table("samples", pd.concat([result.analysis.samples, result.analysis.outputs], axis=1))
    heading = title(result, ctx)
    intro = [config.description.strip() + "\n"] if config.description else []
    intro.append(method_paragraph(result))
    overrides = (f", with {', '.join(f'{k} = {v}' for k, v in config.design.overrides.items())} fixed"
                 if config.design.overrides else "")
    setup = ["## Parameters\n",
             "Every parameter is sampled independently of the others from the distribution below (display units); "
             "the unit-hypercube samples of SALib are mapped through each inverse CDF, so the indices are those of the "
             "distributed inputs. `low`/`high` are the extreme values the sampling can reach. Everything not listed "
             f"keeps the nominal value of the base design (`{config.design.base}`{overrides}).\n",
             par_md, "## Outputs\n",
             "Outputs in SI inside the code (`si_unit`, the unit of the definitions and of `samples.csv`), shown in "
             "the report's tables and figures in `display_unit`; the whole catalogue of outputs a study can ask for is "
             "in `output_catalogue.md`.\n", out_md]
    findings, more = [], []
    if result.method == "sobol":
        if result.uncertainty is not None:  # the limits first: what the engineer decides on (and its
            findings += uncertainty_section(result, writer)  # figures, the largest, first to the workers)
        indices = sobol_section(result, writer)
        cut = next((k for k, line in enumerate(indices) if line.startswith("## Convergence")), len(indices))
        findings += indices[:cut]
        more += indices[cut:]
    else:
        findings += morris_section(result, writer)
    more += failures_md(result, writer)
    writer.table("design_parameters", result.design_parameters)
    more += assumptions_section(displayed_parameters(result.design_parameters), assumption_lines(result, exc_md))
    dp = result.design_parameters
    more += inherited_values_section(zip(dp["name"], dp["provenance"]), f"`{config.design.base}`")
    more += ["## Output catalogue\n",
             "Every output a sensitivity study can ask for (`outputs:` in the study file; loop outputs take an "
             "excitation as `name@excitation`):\n",
             writer.table("output_catalogue", ev.catalogue_table())]
    more += warnings_md(result)
    total = result.elapsed_s + time.perf_counter() - started
    more.append(f"\nRun time {number(total)} s (evaluation {number(result.evaluation_s)} s), {result.designs} designs.\n")
    body, figures = take_figures("\n".join(findings))
    rest, more_figures = take_figures("\n".join(setup + more))
    write_page(writer, Page(title=heading, intro="\n".join(intro), summary=summary(result), findings=body,
                            figures=figures + more_figures, warnings=run_warnings(ctx),
                            appendix=[Section("Set-up, convergence, failures and assumptions", rest)]))
    ctx.headline = _headline(result)


def _headline(result: Result) -> str:
    """The dominant parameter of each of the first outputs: "peak_extension_force@v010: Cd1 (ST 0.78)"."""
    idx = result.analysis.indices
    key = "ST" if "ST" in idx.columns else "mu_star" if "mu_star" in idx.columns else None
    if key is None or idx.empty:
        return ""
    top = idx.sort_values(key, ascending=False).groupby("output", sort=False).head(1)
    order = {c: k for k, c in enumerate(result.analysis.outputs.columns)}
    top = top.sort_values("output", key=lambda c: c.map(order))
    top = top.loc[~top["output"].str.split("@").str[0].duplicated()]  # one per metric, not per excitation
    parts = [f"{r['output']}: {r['parameter']} ({key} {number(r[key])})" for _, r in top.head(3).iterrows()]
    return "largest effect — " + "; ".join(parts)

"""The summary box of a sensitivity report: the verdict, the numbers it rests on, what is outside
a limit and the next step, from the :class:`~.result.Result` alone."""

from __future__ import annotations

import math

import pandas as pd

from workbench.reports.display import number
from workbench.reports.page import KeyNumber, Summary
from workbench.sensitivity.methods import display_unit, wilson_interval
from workbench.studies.sensitivity.result import Result

MAX_NUMBERS = 6


def _limit_numbers(result: Result) -> tuple[list[KeyNumber], list[str]]:
    numbers, outside = [], []
    if result.limit_probabilities is None:
        return numbers, outside
    conf = f"{number(100 * result.config.method.conf_level)}"
    for lim, row in zip(result.plan.limits, result.limit_probabilities.itertuples(index=False)):
        unit, f = display_unit(result.plan.units[lim.output], lim.output)
        parts = ([f"≥ {number(lim.low * f)}"] if lim.low is not None else []) + \
                ([f"≤ {number(lim.high * f)}"] if lim.high is not None else [])
        limit = " and ".join(parts) + f" {unit}"
        nominal = result.nominal.get(lim.output, math.nan)
        nominal_out = (lim.low is not None and nominal < lim.low) or (lim.high is not None and nominal > lim.high)
        numbers.append(KeyNumber(f"samples outside the limit `{lim.output}` {limit}",
                                 f"{number(100 * row.probability, 3)} % ({conf} % interval {number(100 * row.ci_low, 3)}–"
                                 f"{number(100 * row.ci_high, 3)} %)", "0 %", row.broken > 0, "limits.csv"))
        if nominal_out:
            outside.append(f"The nominal design itself breaks the limit on `{lim.output}` ({limit}): "
                           f"{number(nominal * f)} {unit}, so {number(100 * row.probability, 3)} % of the samples do.")
        elif row.broken > 0:
            outside.append(f"`{lim.output}` breaks its limit ({limit}) in {row.broken} of {row.valid} samples "
                           f"({number(100 * row.probability, 3)} %).")
    return numbers, outside


def envelope_table(result: Result) -> pd.DataFrame:
    """Per target envelope: the samples that leave it, of those evaluated, the probability and its
    Wilson interval at the study's confidence (written as ``envelope_exceedance.csv``; the summary box
    takes its numbers from it)."""
    rows = []
    conf = result.config.method.conf_level
    for o in result.plan.outputs:
        if o.column not in result.envelope_exceedances:
            continue
        k, n = result.envelope_exceedances[o.column]
        lo, hi = wilson_interval(int(k), int(n), conf) if n else (math.nan, math.nan)
        rows.append({"output": o.column, "envelope": o.envelope, "excitation": o.excitation, "outside": int(k),
                     "valid": int(n), "probability": k / n if n else math.nan, "ci_low": lo, "ci_high": hi,
                     "nominal_violation_N": float(result.nominal.get(o.column, math.nan))})
    return pd.DataFrame(rows, columns=["output", "envelope", "excitation", "outside", "valid", "probability",
                                       "ci_low", "ci_high", "nominal_violation_N"])


def _envelope_numbers(result: Result) -> tuple[list[KeyNumber], list[str]]:
    """The probability of leaving each target envelope, as the box shows it, and a flag where any does."""
    numbers, outside = [], []
    conf = f"{number(100 * result.config.method.conf_level)}"
    for r in envelope_table(result).itertuples(index=False):
        numbers.append(KeyNumber(f"samples outside the target envelope `{r.envelope}` at `{r.excitation}`",
                                 f"{number(100 * r.probability, 3)} % ({conf} % interval {number(100 * r.ci_low, 3)}–"
                                 f"{number(100 * r.ci_high, 3)} %)", "0 %", r.outside > 0, "envelope_exceedance.csv"))
        if r.outside > 0:
            outside.append(f"{r.outside} of {r.valid} samples leave the target envelope `{r.envelope}` at "
                           f"`{r.excitation}` ({number(100 * r.probability, 3)} %; column `{r.output}`).")
    return numbers, outside


def _top_effects(result: Result) -> list[tuple[str, str, float, float]]:
    """(output, parameter, index, half-width) of the largest effect on each output."""
    idx = result.analysis.indices
    key = "ST" if "ST" in idx.columns else "mu_star_over_std" if "mu_star_over_std" in idx.columns else "mu_star"
    if idx.empty or key not in idx.columns:
        return []
    conf = f"{key}_conf" if f"{key}_conf" in idx.columns else None
    out, metrics = [], set()
    for o, sub in idx.groupby("output", sort=False):
        if o.split("@")[0] in metrics:
            continue  # one per metric, not per excitation
        metrics.add(o.split("@")[0])
        r = sub.sort_values(key, ascending=False).iloc[0]
        out.append((o, r["parameter"], float(r[key]), float(r[conf]) if conf else math.nan))
    return out


def summary(result: Result) -> Summary:
    numbers, outside = _limit_numbers(result)
    env_numbers, env_outside = _envelope_numbers(result)  # every probability of breaking a limit is in the box
    numbers, outside = numbers + env_numbers, outside + env_outside
    sobol = result.method == "sobol"
    key = "ST" if sobol else "μ*/σ"
    tops = _top_effects(result)
    for o, p, v, c in tops[:max(0, MAX_NUMBERS - len(numbers))]:
        numbers.append(KeyNumber(f"largest effect on `{o}`", f"{p}: {key} {number(v, 2)}"
                                 + (f" ± {number(c, 2)}" if math.isfinite(c) else ""),
                                 f"half-width ≤ {number(result.config.method.wide_interval)}" if sobol else "",
                                 sobol and math.isfinite(c) and c > result.config.method.wide_interval,
                                 "sobol_indices.csv" if sobol else "morris_indices.csv"))
    outside += list(result.analysis.warnings)
    failed = sum(int(v) for v in result.not_converged.values())
    if failed:
        outside.append(f"{failed} of {result.designs} design evaluations did not converge; they are left out and "
                       "counted under *Numerical failures*.")
    drivers = sorted({p for _, p, _, _ in tops})
    verdict = (f"Over {result.designs} sampled designs, " + (", ".join(f"`{p}`" for p in drivers) or "no parameter")
               + (" dominates" if len(drivers) == 1 else " dominate") + " the outputs' variation")
    probs = result.limit_probabilities
    if probs is not None and len(probs):
        worst = probs.loc[probs["probability"].idxmax()]
        verdict += (f"; the limit most often broken is on `{worst['output']}`, in "
                    f"{number(100 * worst['probability'], 3)} % of the samples." if worst["broken"] > 0 else
                    "; no sample breaks a limit.")
    else:
        verdict += "."
    wide = [w for w in result.analysis.warnings if "interval" in w or "wide" in w]
    if sobol and wide:
        step = (f"Increase the base samples N from {result.analysis.N} to {2 * result.analysis.N} (`method.N`) and "
                "run again: some intervals are wider than the study asks for.")
    elif any(n.outside for n in numbers):  # a broken limit or a left envelope
        step = (f"Narrow the range of {', '.join(f'`{p}`' for p in drivers[:2])} (the largest effects) or "
                "redesign for the broken limit (a study of `kind: optimize`), and run this study again.")
    elif not sobol:
        step = "Run a Sobol' study (`method: {name: sobol}`) on the parameters with a large μ*, leaving out the rest."
    elif probs is not None and len(probs):
        step = ("Keep the tolerances: every limit holds. To cut cost, widen the tolerance of a parameter whose ST "
                "is near 0 and check it with this study.")
    else:
        step = (f"Set the acceptance limits of these outputs (`limits:`) to judge the ranges; meanwhile work on "
                f"{', '.join(f'`{p}`' for p in drivers[:2]) or 'the largest effects'} first, and a parameter whose ST "
                "is near 0 can be fixed at its nominal value.")
    return Summary(verdict=verdict, numbers=numbers, next_step=step, outside=outside)


__all__ = ["envelope_table", "summary"]

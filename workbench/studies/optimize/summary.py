"""The summary box of a redesign report: the verdict on the first proposal, the numbers it rests
on beside their limits, every criterion outside a limit or worse than the baseline, and the next
step, from the :class:`~.result.Result` alone."""

from __future__ import annotations

import numpy as np

from workbench.reports.display import number, percent, quantity
from workbench.reports.page import KeyNumber, Summary
from workbench.studies.optimize.criteria import YIELD_CRITERION, assessments
from workbench.studies.optimize.result import Result

SAME_REL = 1.0e-3  # as the sign-off table: a relative difference below this counts as unchanged
MAX_NUMBERS = 6


def shown(value: float, unit: str, criterion: str = "") -> str:
    """A criterion's value as the reader sees it (display unit; the yield in percent)."""
    if criterion == YIELD_CRITERION or (unit == "1" and criterion == "yield"):
        return percent(value)
    if not np.isfinite(float(value)):
        return "—"
    return quantity(float(value), unit) if unit in ("N", "Pa", "m", "s", "J") else f"{number(float(value))} {unit}"


def _limit(r) -> str:
    lo, hi = float(r["limit_min"]), float(r["limit_max"])
    parts = ([f"≥ {shown(lo, r['unit'], r['criterion'])}"] if np.isfinite(lo) else []) + \
            ([f"≤ {shown(hi, r['unit'], r['criterion'])}"] if np.isfinite(hi) else [])
    return " and ".join(parts)


def _margin(r, label: str) -> float:
    """How far ``label``'s value is inside the row's limits, relative to the limit (inf: no limit)."""
    v, lo, hi = float(r[label]), float(r["limit_min"]), float(r["limit_max"])
    room = [(v - lo) / abs(lo) if np.isfinite(lo) and lo else np.inf,
            (hi - v) / abs(hi) if np.isfinite(hi) and hi else np.inf]
    return float(np.nanmin(room)) if np.isfinite(v) else np.inf


def flag_sentences(result: Result, a) -> list[str]:
    """Every criterion outside a limit (any design) or worse than the baseline (a proposal)."""
    lines = []
    for _, r in a[a["outside_limit"]].iterrows():
        who = "The baseline" if r["design"] == "baseline" else r["design"]
        word = "above the maximum" if r["bound"] == "max" else "below the minimum"
        lines.append(f"{who} is outside the study's limit on {r['criterion']}: {shown(r['value'], r['unit'], r['criterion'])}, "
                     f"{word} of {shown(r['limit'], r['unit'], r['criterion'])}.")
    for _, r in a[a["verdict"] == "worse"].iterrows():
        rel = (r["value"] - r["baseline"]) / abs(r["baseline"]) if r["baseline"] else np.nan
        change = f" ({100 * rel:+.0f} %)" if np.isfinite(rel) else ""
        lines.append(f"{r['design']} is worse than the baseline on {r['criterion']}: "
                     f"{shown(r['value'], r['unit'], r['criterion'])} against "
                     f"{shown(r['baseline'], r['unit'], r['criterion'])}{change}.")
    return lines


def summary(result: Result) -> Summary:
    labels = result.proposal_labels
    if not labels:
        return Summary(verdict=f"No proposal: {result.n_feasible} of {result.n_complete} trials are feasible and none "
                               "could be re-evaluated.", numbers=[],
                       next_step="Run more trials (`search.trials`) or relax the constraint the trials miss most "
                                 "(`trials.csv`, constraint columns), and run the study again.")
    p1 = labels[0]
    crit = result.criteria
    a = assessments(crit, labels, SAME_REL) if len(crit) else None
    numbers, outside = [], []
    if a is not None:
        mine = a[a["design"] == p1].set_index("criterion")
        rows = crit.set_index("criterion")
        # the criteria that decide first: outside a limit, the sign-off yield, worse than the baseline, then
        # those with a limit, nearest to it first (the binding ones), then the rest
        order = sorted(mine.index, key=lambda c: (not mine.loc[c, "outside_limit"], c != YIELD_CRITERION,
                                                  mine.loc[c, "verdict"] != "worse",
                                                  not _limit(rows.loc[c].to_dict() | {"criterion": c}),
                                                  _margin(rows.loc[c], p1)))
        for c in order[:MAX_NUMBERS]:
            r = rows.loc[c]
            numbers.append(KeyNumber(f"{c} ({p1}; baseline)",
                                     f"{shown(r[p1], r['unit'], c)}; {shown(r['baseline'], r['unit'], c)}",
                                     _limit(r.to_dict() | {"criterion": c}), bool(mine.loc[c, "outside_limit"])))
        # the first proposal's own flags first: the summary box lists the first few
        outside = sorted(flag_sentences(result, a), key=lambda t: not t.startswith(f"{p1} "))
        n_out, n_worse = int(mine["outside_limit"].sum()), int((mine["verdict"] == "worse").sum())
        n_better = int((mine["verdict"] == "better").sum())
        verdict = (f"{p1} (trial {result.proposal_trials[0]}) "
                   + ("meets every limit of the sign-off" if not n_out else f"misses {n_out} limit(s) of the sign-off")
                   + f" and is better than the baseline {result.baseline_name} on {n_better} of {len(mine)} criteria, "
                   f"worse on {n_worse}.")
    else:
        verdict = f"{p1} (trial {result.proposal_trials[0]}) is proposed; the study asked for no sign-off criteria."
        n_out = 0
    if result.proposals_nearest:
        verdict = (f"No trial of {result.n_complete} meets every constraint; the nearest is proposed. " + verdict)
    step = (f"Run the characteristic study on `designs/{p1}.yaml` (`design: {{base: designs/{p1}.yaml}}`, path "
            "relative to the study file) and the sensitivity study on it before a drawing is released."
            if not n_out and not result.proposals_nearest else
            f"Do not release {p1}: widen the search (`search.trials`) or relax the limit it misses, and run the study "
            "again.")
    return Summary(verdict=verdict, numbers=numbers, next_step=step, outside=outside)


__all__ = ["flag_sentences", "shown", "summary"]

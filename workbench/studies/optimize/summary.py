"""The summary box of a redesign report: the verdict on the first proposal, the numbers it rests
on beside their limits, every criterion outside a limit or worse than the baseline, and the next
step, from the :class:`~.result.Result` alone."""

from __future__ import annotations

import numpy as np

from workbench.optimization.tolerances import SIGNED
from workbench.reports.display import number, percent, percent_range, quantity, signed
from workbench.reports.page import KeyNumber, Summary
from workbench.studies.optimize.criteria import YIELD_CRITERION, assessments
from workbench.studies.optimize.result import Result

#: relative slack of the limit checks, in the sign-off table and the box alike (a value this close to its
#: bound is at it): the outputs' step and sample convergence (below 0.1 %, the studies' convergence
#: checks), what the model resolves of a value; the "same" band of a row is measured
#: (:func:`~workbench.studies.optimize.criteria.assessments`)
SAME_REL = 1.0e-3
MAX_NUMBERS = 6


def shown(value: float, unit: str, criterion: str = "") -> str:
    """A criterion's value as the reader sees it (display unit; the yield in percent)."""
    if criterion == YIELD_CRITERION or (unit == "1" and criterion == "yield"):
        return percent(value)
    if not np.isfinite(float(value)):
        return "—"
    return quantity(float(value), unit, of=criterion) if unit in ("N", "Pa", "m", "s", "J") else \
        f"{number(float(value))} {unit}"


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
        change = f" ({signed(100 * rel, 3)} %)" if np.isfinite(rel) else ""
        lines.append(f"{r['design']} is worse than the baseline on {r['criterion']}: "
                     f"{shown(r['value'], r['unit'], r['criterion'])} against "
                     f"{shown(r['baseline'], r['unit'], r['criterion'])}{change}.")
    return lines


def yield_decision(result: Result, label: str) -> dict | None:
    """The stated yield row of ``label`` (yield, yield_low, yield_high, samples, decision), or None."""
    y = result.yields
    if y is None or not len(y):
        return None
    rows = y[(y["design"] == label) & (y["halved"] == "")]
    return None if not len(rows) else rows.iloc[0].to_dict()


def signed_off(result: Result, label: str | None = None) -> bool:
    """Whether ``label`` (default P1) signs off: it meets every limit of the sign-off and, with
    tolerances, its sequential yield decision is "signed" (interval at or above the target)."""
    labels = result.proposal_labels
    if not labels or result.proposals_nearest:
        return False
    label = label or labels[0]
    crit = result.criteria
    if len(crit):
        a = assessments(crit, labels, SAME_REL)
        if a[(a["design"] == label)]["outside_limit"].any():
            return False
    row = yield_decision(result, label)
    return row is None or row.get("decision", SIGNED) in (SIGNED, "")


def with_design_file(result: Result) -> list[str]:
    """The proposals the report writes a design file of (``designs/<label>.yaml``), in order."""
    files = getattr(result, "design_files", None) or {}
    return [lab for lab in result.proposal_labels if lab in files]


def _others_number(result: Result, a, labels: list[str]) -> KeyNumber:
    """One row of the box for the proposals with a design file besides P1: whether each signs off,
    how many limits it misses (named under *Outside a limit or flagged*) and its yield; one row, so
    that the box stays on the first screen."""
    trials = dict(zip(result.proposal_labels, result.proposal_trials))
    parts = []
    for label in labels:
        mine = a[a["design"] == label] if a is not None else None
        missed = 0 if mine is None else int(mine["outside_limit"].sum())
        row = yield_decision(result, label)
        text = f"{label} (trial {trials.get(label)}): " + ("signed off" if signed_off(result, label) else
                                                          f"not signed off, {missed} limit(s) missed")
        if row is not None:
            text += f", yield {percent(row['yield'])} ({percent_range(row['yield_low'], row['yield_high'])})"
        parts.append(text)
    files = ", ".join(f"`designs/{lab}.yaml`" for lab in labels)
    return KeyNumber(f"the other proposals with a design file ({files})", "; ".join(parts),
                     "every limit of the sign-off", not all(signed_off(result, lab) for lab in labels), "signoff.csv")


def _yield_text(row: dict) -> str:
    return (f"yield {percent(row['yield'])} ({percent_range(row['yield_low'], row['yield_high'])}, "
            f"{int(row['samples'])} copies: {row.get('decision') or 'no decision'})")


def _room(r, label: str) -> float:
    """Signed room of ``label``'s value inside the row's limits, in the row's unit (negative: outside)."""
    v, lo, hi = float(r[label]), float(r["limit_min"]), float(r["limit_max"])
    room = [v - lo if np.isfinite(lo) else np.inf, hi - v if np.isfinite(hi) else np.inf]
    return float(min(room)) if np.isfinite(v) else -np.inf


def closest_approach(result: Result) -> tuple[str, str]:
    """How close P1 came when it does not sign off (its worst room to each limit it misses, or its
    tightest ones, and its yield with the interval), and what would get there (a looser limit, a
    larger budget, the parameter ranges it sits at the end of). Two sentences: (approach, remedy)."""
    p1 = result.proposal_labels[0]
    crit = result.criteria
    parts, looser = [], []
    if len(crit):
        rows = [r for _, r in crit.iterrows() if r["criterion"] != YIELD_CRITERION
                and (np.isfinite(r["limit_min"]) or np.isfinite(r["limit_max"]))]
        rows.sort(key=lambda r: _margin(r, p1))
        missed = [r for r in rows if _room(r, p1) < 0]
        for r in (missed or rows[:2])[:4]:
            room = _room(r, p1)
            parts.append(f"{r['criterion']} {shown(r[p1], r['unit'], r['criterion'])} "
                         + (f"({shown(-room, r['unit'], r['criterion'])} outside {_limit(r.to_dict())})" if room < 0
                            else f"({shown(room, r['unit'], r['criterion'])} inside {_limit(r.to_dict())})"))
            if room < 0:
                looser.append(f"{r['criterion']} {'at most' if r[p1] > r['limit_max'] else 'at least'} "
                              f"{shown(r[p1], r['unit'], r['criterion'])}")
    row = yield_decision(result, p1)
    if row is not None:
        parts.append(_yield_text(row))
        if row.get("decision") not in (SIGNED, "") and np.isfinite(row["yield_low"]):
            looser.append(f"a sign-off yield of {percent(np.floor(1000 * row['yield_low']) / 1000)} "
                          "(or tighter tolerances: the allocation in the yield section)")
    approach = f"Closest approach ({p1}): " + "; ".join(parts) + "." if parts else f"Closest approach: {p1}."
    remedy = []
    if looser:
        remedy.append("a looser criterion: " + ", ".join(looser))
    remedy.append(f"a larger budget (the run ended at: {result.stop_reason or 'the trial budget'}; "
                  "`search.trials`, `search.local.max_rounds`)")
    if result.binding_parameters:
        remedy.append("a wider range of " + ", ".join(f"`{n}` (at its {side} end)" for n, side, _ in
                                                      result.binding_parameters[:4]))
    return approach, "What would get there: " + "; ".join(remedy) + "."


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
        decision = yield_decision(result, p1)
        for c in order[:MAX_NUMBERS]:
            r = rows.loc[c]
            text, off = f"{shown(r[p1], r['unit'], c)}; {shown(r['baseline'], r['unit'], c)}", bool(mine.loc[c, "outside_limit"])
            if c == YIELD_CRITERION and decision is not None and decision.get("decision"):
                # the sequential decision, not the point estimate, signs: its interval against the target
                text = (f"{shown(r[p1], r['unit'], c)} ({percent_range(decision['yield_low'], decision['yield_high'])}, "
                        f"{int(decision['samples'])} copies: "
                        f"{decision['decision']}); {shown(r['baseline'], r['unit'], c)}")
                off = decision["decision"] != SIGNED
            numbers.append(KeyNumber(f"{c} ({p1}; baseline)", text, _limit(r.to_dict() | {"criterion": c}), off,
                                     "signoff.csv"))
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
    filed = with_design_file(result)
    others = [lab for lab in filed if lab != p1]
    if others:  # every proposal with a design file is in the box, not P1 alone
        numbers = numbers[:MAX_NUMBERS - 2] + [_others_number(result, a, others)]
        signed = [lab for lab in others if signed_off(result, lab)]
        if signed:  # a finding of its own: said in the verdict too
            verdict += (f" {_and(signed)} {'signs' if len(signed) == 1 else 'sign'} off"
                        + (" too." if signed_off(result) else "."))
    released = [lab for lab in filed or [p1] if signed_off(result, lab)]
    files = _and([f"`designs/{lab}.yaml`" for lab in released])
    if signed_off(result):
        step = (f"Run the characteristic study on {files} (`design: {{base: designs/{p1}.yaml}}`, path "
                "relative to the study file) and the sensitivity study on "
                f"{'it' if len(released) == 1 else 'each'} before a drawing is released.")
    else:
        approach, remedy = closest_approach(result)
        verdict += " " + approach
        step = f"Do not release {p1}. {remedy}"
        if released:
            step += (f" {_and(released)} {'signs' if len(released) == 1 else 'sign'} off: run the characteristic and "
                     f"the sensitivity study on {files} (`design: {{base: designs/{released[0]}.yaml}}`).")
    return Summary(verdict=verdict, numbers=numbers, next_step=step, outside=outside)


def _and(items) -> str:
    items = list(items)
    return ", ".join(items[:-1]) + " and " + items[-1] if len(items) > 1 else "".join(items)


__all__ = ["SAME_REL", "closest_approach", "flag_sentences", "shown", "signed_off", "summary", "with_design_file", "yield_decision"]

"""The sign-off table of a redesign: every criterion the study knows, baseline and proposals
side by side, each with the direction that is better and the study's own limit on it.

Numbers only (SI units, as in the evaluator's details): the report turns the rows into words.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

#: pantograph lowering columns on the sign-off table: (column, criterion, unit, better)
LOWERING_CRITERIA = (
    ("lowering_time_s", "lowering: time to the stops", "s", "lower"),
    ("clear_time_s", "lowering: time to clear 200 mm", "s", "lower"),
    ("touchdown_velocity_m_s", "lowering: touchdown speed", "m/s", "lower"),
    ("peak_deceleration_m_s2", "lowering: peak deceleration before touchdown", "m/s^2", "lower"),  # gentler braking
    ("touchdown_deceleration_m_s2", "lowering: deceleration on the stops", "m/s^2", "lower"),
)
#: pantograph raising columns on the sign-off table
RAISING_CRITERIA = (
    ("time_to_contact_s", "raising: time to contact", "s", "lower"),
    ("contact_speed_m_s", "raising: head speed at contact", "m/s", "lower"),  # pneumatic drive
    ("impact_force_N", "raising: impact force on the wire", "N", "lower"),    # the strike on the contact wire
)
YIELD_CRITERION = "manufacturing-tolerance yield"
#: relative floor of every criterion's threshold: a difference from the baseline below this share
#: of the larger value reads "same" even where the resolution check moves it less (the pantograph
#: outputs, which the damper's samples per cycle do not change, and the exact drawing geometry)
REL_FLOOR = 5.0e-3
BASIS_RESOLUTION = "resolution"   # the change from the sign-off's samples per cycle to twice as many
BASIS_FLOOR = "relative floor"
BASIS_TOLERANCE = "envelope tolerance"
BASIS_INTERVAL = "yield interval"  # the largest Wilson half-width of the designs' yields


def _row(criterion, unit, better, values, *, limit_min=np.nan, limit_max=np.nan, abs_tol=0.0) -> dict:
    return {"criterion": criterion, "unit": unit, "better": better, "limit_min": limit_min,
            "limit_max": limit_max, "abs_tol": abs_tol, **values}


def _limit_text(lim) -> str:
    """``compression plateau at v010 (worst condition)`` for a limit on ``compression_plateau@v010``."""
    where = f" at {lim.excitation}" if lim.excitation else ""
    return f"{lim.output.replace('_', ' ')}{where} (worst condition)"


def _worst(details: pd.DataFrame, i: int, key: str, m: int, how) -> float:
    cols = [key] if m == 1 else [f"{key}|c{j}" for j in range(m)]
    vals = np.array([details[c].iloc[i] for c in cols if c in details], float)
    vals = vals[np.isfinite(vals)]
    return float(how(vals)) if len(vals) else np.nan


def criteria_table(problem, outcomes, lowering: pd.DataFrame | None, condition_label, *,
                   raising: pd.DataFrame | None = None, yields: pd.DataFrame | None = None) -> pd.DataFrame:
    """One row per criterion, a column per design.

    Parameters
    ----------
    problem : the study's :class:`~workbench.studies.optimize.problem.Problem`
    outcomes : ``[(label, BatchOutcome, row), ...]``, the baseline first (full re-evaluations)
    lowering, raising : the pantograph tables (``design`` column: the same labels), or None
    condition_label : ``condition -> str``

    Columns: ``criterion``, ``unit``, ``better`` ("lower"/"higher"), ``limit_min``, ``limit_max``
    (NaN: none), ``abs_tol`` (differences up to it are no change, e.g. the envelope-violation
    tolerance [N]), then one column per design label.
    """
    cfg = problem.config
    ev = problem.evaluator
    m = len(ev.conditions)
    labels = [lab for lab, _, _ in outcomes]
    rows = []

    def per_design(fn):
        return {lab: fn(outc, i) for lab, outc, i in outcomes}

    from workbench import evaluation

    catalogue = evaluation.output_catalogue()
    for j, (name, o) in enumerate(zip(ev.objective_names, problem.objectives)):
        if o.output == "yield" and yields is not None:
            continue  # the yield row below, from the proposals' copies, not the search's estimate
        better = "lower" if problem.directions()[j] == "minimize" else "higher"
        rows.append(_row(f"objective {name}", catalogue[o.output].unit if o.output in catalogue else "1", better, per_design(lambda o, i, j=j: float(o.objectives[i, j]))))
    tol = cfg.proposals.violation_tolerance_N
    for e in problem.envelopes:
        for c, cond in enumerate(ev.conditions):
            col = f"violation:{e.name}" + (f"|c{c}" if m > 1 else "")
            if col in outcomes[0][1].details:
                rows.append(_row(f"envelope {e.name} violation ({condition_label(cond)})", "N", "lower",
                                 per_design(lambda o, i, col=col: float(o.details[col].iloc[i])),
                                 limit_max=tol, abs_tol=tol))
    c = problem.constraints
    for ex in ev.used_excitations():
        rows.append(_row(f"peak extension force at {ex} (worst condition)", "N", "lower",
                         per_design(lambda o, i, ex=ex: _worst(o.details, i, f"peak_extension_force@{ex}", m, np.max))))
        rows.append(_row(f"peak chamber pressure at {ex} (worst condition)", "Pa", "lower",
                         per_design(lambda o, i, ex=ex: _worst(o.details, i, f"max_pressure@{ex}", m, np.max)),
                         limit_max=np.nan if c.max_chamber_pressure is None else c.max_chamber_pressure))
    details = [("shim_stress_Pa", "shim bending stress", "Pa", "lower", None, c.shim_stress_allowable),
               ("stop_pressure_Pa", "chamber pressure at which the shims reach the lift stop", "Pa", "higher",
                c.stop_pressure_min, None),
               ("ligament_m", "ligament between inlet holes", "m", "higher", c.ligament_min, None),
               ("stroke_clearance_m", "inlet-hole edge clearance to the stroke ends", "m", "higher",
                c.stroke_clearance, None),
               ("working_point_clearance_m", "working-point clearance of the nearest inlet-hole edge", "m", "higher",
                c.working_point_clearance, None)]
    for key, text, unit, better, lo, hi in details:
        if key in outcomes[0][1].details:
            rows.append(_row(text, unit, better, per_design(lambda o, i, key=key: float(o.details[key].iloc[i])),
                             limit_min=np.nan if lo is None else lo, limit_max=np.nan if hi is None else hi))
    for lim in c.limits:
        if lim.max is not None:
            key = f"{lim.column}[max]"
            rows.append(_row(_limit_text(lim), catalogue[lim.output].unit, "lower",
                             per_design(lambda o, i, key=key: float(o.details[key].iloc[i])), limit_max=lim.max))
        if lim.min is not None:
            key = f"{lim.column}[min]"
            rows.append(_row(_limit_text(lim), catalogue[lim.output].unit, "higher",
                             per_design(lambda o, i, key=key: float(o.details[key].iloc[i])), limit_min=lim.min))
    for table, which in ((lowering, LOWERING_CRITERIA), (raising, RAISING_CRITERIA)):
        if table is None:
            continue
        by = table.set_index("design")
        for col, text, unit, better in which:
            if col in by.columns:
                rows.append(_row(text, unit, better,
                                 {lab: float(by.loc[lab, col]) if lab in by.index else np.nan for lab in labels}))
    if yields is not None:
        y = yields[yields["halved"] == ""].set_index("design")["yield"]
        spec = cfg.tolerances
        rows.append(_row(YIELD_CRITERION, "1", "higher",
                         {lab: float(y.get(lab, np.nan)) for lab in labels},
                         # the sign-off asks for signoff_yield (and the search's min_yield, if higher)
                         limit_min=max(spec.signoff_yield, spec.min_yield or 0.0)))
    return pd.DataFrame(rows)


def significance(criteria: pd.DataFrame, refined: pd.DataFrame, yields: pd.DataFrame | None,
                 labels: list[str]) -> pd.DataFrame:
    """The sign-off table with each row's ``threshold`` (absolute, in the row's unit): a difference
    from the baseline within it reads "same". It is the largest of the change of the row's values
    when the excitations are sampled twice as finely (``refined``: the same table at twice the
    samples per cycle; the largest change over the designs), :data:`REL_FLOOR` of the larger value,
    the row's ``abs_tol`` (the envelope tolerance), and for the yield the largest half-width of
    the designs' Wilson intervals. ``threshold_basis`` names the one that sets it;
    ``resolution_change`` is the measured change (NaN where the row has no damper resolution)."""
    out = criteria.copy()
    designs = ["baseline", *labels]
    ref = refined.set_index("criterion") if refined is not None and len(refined) else None
    stated = None if yields is None else yields[yields["halved"] == ""]
    thresholds, bases, changes = [], [], []
    for _, r in out.iterrows():
        vals = np.array([r[d] for d in designs], float)
        fin = vals[np.isfinite(vals)]
        parts = {BASIS_FLOOR: REL_FLOOR * (float(np.max(np.abs(fin))) if len(fin) else 0.0),
                 BASIS_TOLERANCE: float(r["abs_tol"])}
        change = np.nan
        if ref is not None and r["criterion"] in ref.index:
            new = np.array([ref.loc[r["criterion"], d] for d in designs], float)
            diff = np.abs(new - vals)
            diff = diff[np.isfinite(diff)]
            if len(diff):
                change = float(diff.max())
                parts[BASIS_RESOLUTION] = change
        if r["criterion"] == YIELD_CRITERION and stated is not None and len(stated):
            parts[BASIS_INTERVAL] = float(((stated["yield_high"] - stated["yield_low"]) / 2).max())
        basis = max(parts, key=parts.get)
        thresholds.append(parts[basis])
        bases.append(basis)
        changes.append(change)
    out["threshold"] = thresholds
    out["threshold_basis"] = bases
    out["resolution_change"] = changes
    return out


def assessments(criteria: pd.DataFrame, labels: list[str], rel_tol: float) -> pd.DataFrame:
    """Per criterion and design: ``worse`` than the baseline (beyond the row's ``threshold``, see
    :func:`significance`; without one beyond ``rel_tol`` relative and the row's ``abs_tol``),
    ``better``, or ``same``; and whether the value is outside its limit (beyond ``rel_tol`` of it).

    Returns a long table: ``criterion``, ``design``, ``value``, ``baseline``, ``verdict``
    ("better"/"worse"/"same"/""), ``outside_limit`` (bool), ``limit`` (the bound broken, NaN if none).
    """
    rows = []
    for _, r in criteria.iterrows():
        base = r["baseline"]
        for lab in ["baseline", *labels]:
            v = r[lab]
            verdict = ""
            if lab != "baseline" and r["better"] and np.isfinite(v) and np.isfinite(base):
                diff = (v - base) if r["better"] == "lower" else (base - v)
                band = (float(r["threshold"]) if "threshold" in r and np.isfinite(r["threshold"])
                        else max(rel_tol * max(abs(v), abs(base)), float(r["abs_tol"])))
                verdict = "worse" if diff > band else ("better" if diff < -band else "same")
            lo, hi = r["limit_min"], r["limit_max"]
            scale = max(abs(lo) if np.isfinite(lo) else 0.0, abs(hi) if np.isfinite(hi) else 0.0, 1e-300)
            over = np.isfinite(hi) and np.isfinite(v) and v > hi + rel_tol * scale
            under = np.isfinite(lo) and np.isfinite(v) and v < lo - rel_tol * scale
            rows.append({"criterion": r["criterion"], "unit": r["unit"], "design": lab, "value": v, "baseline": base,
                         "verdict": verdict, "outside_limit": bool(over or under),
                         "limit": hi if over else (lo if under else np.nan), "bound": "max" if over else
                         ("min" if under else "")})
    return pd.DataFrame(rows)

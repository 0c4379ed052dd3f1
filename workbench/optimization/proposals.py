"""From trials to proposals: Pareto set, ranking, and change lists against the baseline design.

Nothing here plots or writes files; the study runner (:mod:`workbench.studies.optimize`) does.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from workbench.damper.design import DamperDesigns


def feasible(trial) -> bool:
    """All constraint values of an optuna trial ``<= 0`` (optuna's convention)."""
    return all(v <= 0.0 for v in trial.constraints.values())


def pareto_mask(values: np.ndarray, directions: Sequence[str]) -> np.ndarray:
    """Non-dominated rows of ``values`` (n, k) under ``directions`` (NaN rows are dominated)."""
    v = np.asarray(values, dtype=float).copy()
    for j, d in enumerate(directions):
        if d == "maximize":
            v[:, j] = -v[:, j]
    ok = np.isfinite(v).all(axis=1)
    n = len(v)
    mask = ok.copy()
    for i in range(n):
        if not mask[i]:
            continue
        dom = ok & np.all(v <= v[i], axis=1) & np.any(v < v[i], axis=1)
        if dom.any():
            mask[i] = False
    return mask


def rank_trials(trials, directions: Sequence[str], *, tolerance: float = 1e-6, margin_attr: str = "envelope_margin"):
    """Feasible complete trials ranked best first.

    Lexicographic on the objectives in their order, the first objective compared with a
    tolerance (values within ``tolerance`` of the best count as equal: e.g. every design with an
    envelope violation below 1 N ties at "inside"), then the larger envelope margin (user
    attribute) first. Pareto-optimal trials come before dominated ones of the same rank key.
    """
    from optuna.trial import TrialState

    done = [t for t in trials if t.state == TrialState.COMPLETE and t.values is not None and feasible(t)]
    if not done:
        return []
    vals = np.array([t.values for t in done], dtype=float)
    signs = np.array([1.0 if d == "minimize" else -1.0 for d in directions])
    sv = vals * signs
    best0 = np.nanmin(sv[:, 0])
    first = np.where(sv[:, 0] <= best0 + tolerance, best0, sv[:, 0])
    par = pareto_mask(vals, directions)
    margin = np.array([t.user_attrs.get(margin_attr) or -np.inf for t in done], dtype=float)
    keys = [(first[i], *sv[i, 1:], 0 if par[i] else 1, -margin[i], done[i].number) for i in range(len(done))]
    order = sorted(range(len(done)), key=lambda i: keys[i])
    return [done[i] for i in order]


def _fmt_mm(v: float, digits: int = 2) -> str:
    return f"{v * 1e3:.{digits}f}"


def _finite(row: np.ndarray) -> np.ndarray:
    return row[np.isfinite(row)]


def design_summary(design: DamperDesigns, i: int = 0) -> dict:
    """Display-unit summary of design ``i``: d0, holes (positions, diameters), outlets, shims."""
    order = np.argsort(np.where(np.isfinite(design.inlet_positions[i]), design.inlet_positions[i], np.inf))
    pos = design.inlet_positions[i][order]
    dia = design.inlet_diameters[i][order]
    ok = np.isfinite(pos)
    pos, dia = pos[ok], dia[ok]
    shims = _finite(design.shim_thicknesses[i])
    outs = _finite(design.outlet_diameters[i])
    return {
        "d0_mm": float(design.params["d0"][i]) * 1e3,
        "inlet_holes": int(len(pos)),
        "inlet_positions_mm": " ".join(_fmt_mm(p, 1) for p in pos),
        "inlet_diameters_mm": " ".join(_fmt_mm(d) for d in dia),
        "outlet_diameters_mm": " ".join(_fmt_mm(d) for d in outs),
        "shims": int(len(shims)),
        "shim_thicknesses_mm": " ".join(_fmt_mm(t) for t in shims),
    }


def _stack_text(t: np.ndarray) -> str:
    u = np.unique(np.round(t * 1e6))
    if len(u) == 1:
        return f"{len(t)} × {_fmt_mm(t[0])}"
    return " + ".join(_fmt_mm(x) for x in t)


def _holes_text(pos, dia) -> str:
    if len(set(np.round(dia * 1e6))) == 1:
        return f"{len(pos)} × Ø{_fmt_mm(dia[0])} at {', '.join(_fmt_mm(p, 1) for p in pos)} mm"
    return f"{len(pos)} holes " + ", ".join(f"Ø{_fmt_mm(d)}@{_fmt_mm(p, 1)}" for p, d in zip(pos, dia)) + " mm"


def change_list(baseline: DamperDesigns, proposal: DamperDesigns, *, i: int = 0, scalars: Sequence[str] = ()) -> list[str]:
    """What changes from the baseline (design 0) to the proposal (design ``i``), in words:
    ``["d0 0.60 → 0.65 mm", "first inlet hole 2.1 mm later", "shims 5 × 0.50 → 4 × 0.45 mm", ...]``."""
    out = []
    b, p = baseline, proposal
    d0b, d0p = float(b.params["d0"][0]), float(p.params["d0"][i])
    if abs(d0b - d0p) > 1e-9:
        out.append(f"d0 {_fmt_mm(d0b)} → {_fmt_mm(d0p)} mm")
    bs = design_summary(b, 0)
    ps = design_summary(p, i)

    def holes(d, k):
        pos = d.inlet_positions[k]
        dia = d.inlet_diameters[k]
        o = np.argsort(np.where(np.isfinite(pos), pos, np.inf))
        pos, dia = pos[o], dia[o]
        ok = np.isfinite(pos)
        return pos[ok], dia[ok]

    bp, bd = holes(b, 0)
    pp, pd_ = holes(p, i)
    if len(bp) and len(pp):
        shift = pp[0] - bp[0]
        if abs(shift) > 1e-7:
            out.append(f"first inlet hole {abs(shift) * 1e3:.1f} mm {'later' if shift > 0 else 'earlier'} "
                       f"({_fmt_mm(bp[0], 1)} → {_fmt_mm(pp[0], 1)} mm)")
        shift = pp[-1] - bp[-1]
        if abs(shift) > 1e-7:
            out.append(f"last inlet hole {abs(shift) * 1e3:.1f} mm {'later' if shift > 0 else 'earlier'} "
                       f"({_fmt_mm(bp[-1], 1)} → {_fmt_mm(pp[-1], 1)} mm)")
    if len(bp) != len(pp) or not (np.allclose(bp, pp, atol=1e-7) and np.allclose(bd, pd_, atol=1e-8)):
        out.append(f"inlet holes {_holes_text(bp, bd)} → {_holes_text(pp, pd_)}")
    if bs["outlet_diameters_mm"] != ps["outlet_diameters_mm"]:
        out.append(f"outlet holes Ø {bs['outlet_diameters_mm']} → {ps['outlet_diameters_mm']} mm")
    bt, pt = _finite(b.shim_thicknesses[0]), _finite(p.shim_thicknesses[i])
    if len(bt) != len(pt) or not np.allclose(bt, pt, atol=1e-9):
        out.append(f"shims {_stack_text(bt)} → {_stack_text(pt)} mm")
    for name in scalars:
        if name in ("d0",) or name not in b.params:
            continue
        vb, vp = float(b.params[name][0]), float(p.params[name][i])
        if abs(vb - vp) > 1e-12 * max(1.0, abs(vb)):
            unit = b.info[name].unit if name in b.info else ""
            if unit == "m":
                out.append(f"{name} {_fmt_mm(vb)} → {_fmt_mm(vp)} mm")
            else:
                out.append(f"{name} {vb:.4g} → {vp:.4g} {unit}".rstrip())
    return out or ["no change"]


def trials_frame(trials, objective_names: Sequence[str]) -> pd.DataFrame:
    """One row per finished trial: number, state, origin, objectives, constraints, parameters."""
    rows = []
    for t in trials:
        row = {"trial": t.number, "state": t.state.name, "origin": t.user_attrs.get("origin", "sampler"),
               "feasible": feasible(t)}
        vals = t.values if t.values is not None else [np.nan] * len(objective_names)
        row.update({n: v for n, v in zip(objective_names, vals)})
        row.update({f"constraint:{k}": v for k, v in t.constraints.items()})
        row.update(t.params)
        rows.append(row)
    return pd.DataFrame(rows)

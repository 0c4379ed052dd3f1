"""From trials to proposals: Pareto set, ranking, and change lists against the baseline design.

Nothing here plots or writes files; the study kind ``optimize`` does.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from workbench.damper import make_batch
from workbench.damper.design import DamperDesigns
from workbench.damper.stack_batch import VALVE_STACK, stack_names, stack_of, stack_section, with_stack
from workbench.optimization.objectives import CONSTRAINT_TOLERANCE
from workbench.shim.variation import stack_parameter_unit


def feasible(trial, tolerance: float = CONSTRAINT_TOLERANCE) -> bool:
    """All constraint values of an optuna trial ``<= tolerance`` (optuna's convention, feasible
    when ``<= 0``, with the evaluator's tolerance for values at a bound)."""
    return all(v <= tolerance for v in trial.constraints.values())


def _pad(a: np.ndarray, k: int) -> np.ndarray:
    if a.shape[1] >= k:
        return a[:, :k]
    return np.hstack([a, np.full((a.shape[0], k - a.shape[1]), np.nan)])


def stack_designs(designs: Sequence[DamperDesigns]) -> DamperDesigns:
    """One batch of the given designs (each a batch of one, on the first one's options and
    provenance): every scalar parameter, the inlet holes, outlets and shims (NaN-padded to the
    largest count), so that baseline and proposals are simulated in one vectorised call."""
    first = designs[0]
    arrays = {f: np.vstack([_pad(getattr(d, f), max(getattr(x, f).shape[1] for x in designs)) for d in designs])
              for f in ("inlet_positions", "inlet_diameters", "outlet_diameters", "shim_thicknesses")}
    scalars = {k: np.concatenate([d.params[k] for d in designs]) for k, v in first.params.items() if np.ndim(v) == 1}
    if VALVE_STACK not in first.params:
        return make_batch(first, arrays | scalars, n=len(designs))
    # stacks as built: the shims, r0 and r_s follow each design's stack (and its cached lift table)
    arrays.pop("shim_thicknesses")
    batch = make_batch(first, arrays | {k: v for k, v in scalars.items() if k not in ("r0", "r_s")}, n=len(designs))
    return with_stack(batch, np.vstack([d.params[VALVE_STACK] for d in designs]))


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


def drawing_key(design: DamperDesigns, i: int = 0) -> tuple:
    """What a workshop would make of design ``i``: every parameter, the holes (position, diameter)
    in order of position, the outlets and the shim stack, rounded to 1e-10 m. Two search points that
    differ only in variables the design does not use (the gap after the last hole, the thickness of a
    shim beyond the count) have the same key."""
    def r(a):
        return tuple(np.round(np.asarray(a, dtype=float), 10).tolist())

    pos, dia = design.inlet_positions[i], design.inlet_diameters[i]
    ok = np.isfinite(pos)
    order = np.argsort(pos[ok])
    params = tuple((k, r(np.ravel(v[i]))) for k, v in sorted(design.params.items()))
    return (params, r(pos[ok][order]), r(dia[ok][order]), r(_finite(design.outlet_diameters[i])),
            r(_finite(design.shim_thicknesses[i])))


def nearest_trials(trials, directions: Sequence[str]):
    """Complete trials ranked by how far they are from feasible: the total excess of their
    constraints (sum of the positive values, optuna's measure for infeasible trials), then the
    objectives. What a study proposes when no trial meets every constraint."""
    from optuna.trial import TrialState

    done = [t for t in trials if t.state == TrialState.COMPLETE and t.values is not None]
    signs = [1.0 if d == "minimize" else -1.0 for d in directions]

    def key(t):
        excess = sum(max(0.0, v) for v in t.constraints.values())
        return (excess, *[s * v for s, v in zip(signs, t.values)], t.number)

    return sorted(done, key=key)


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


def change_list(baseline: DamperDesigns, proposal: DamperDesigns, *, i: int = 0,
                scalars: Sequence[str] = ()) -> list[str]:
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
        if name in ("d0",) or (name not in b.params and name not in stack_names(b)):
            continue
        vb, vp = float(b.value(name)[0]), float(p.value(name)[i])  # a scalar, or a shim of a stack as built
        if abs(vb - vp) > 1e-12 * max(1.0, abs(vb)):
            unit = b.info[name].unit if name in b.info else stack_parameter_unit(name) if name in stack_names(b) else ""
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


def _entry(value, unit: str, provenance: str, description: str = "") -> dict:
    out = {"value": value, "unit": unit, "provenance": provenance}
    if description:
        out["description"] = description
    return out


def parameter_file(design: DamperDesigns, baseline: DamperDesigns, *, name: str, origin: str,
                   notes: dict[str, str] | None = None, i: int = 0) -> dict:
    """Design ``i`` as a parameter file in the format of the built-in sets
    (``workbench/damper/parameters/j6h36_02_00.yaml``; :func:`workbench.damper.load_design` reads
    it back), every value with its provenance: the baseline's own where the value is the
    baseline's, else ``origin`` (e.g. "proposal P1 of study j6h36_redesign, trial 1293") with the
    grid note of that quantity (``notes``: {"d0" | "inlet_positions" | "inlet_diameters" |
    "shim_thicknesses" | parameter: "rounded to the 0.05 mm drill grid"}).

    The inlet holes are written as explicit positions (a changed layout is no longer the
    paper's pattern), with one diameter per hole."""
    notes = dict(notes or {})

    def prov(key: str, same: bool, base_prov: str) -> str:
        if same:
            return base_prov
        note = notes.get(key, "")
        return f"{origin}; {note}" if note else origin

    params = {}
    for k in design.params:
        if np.ndim(design.params[k]) != 1:  # the stack as built and its lift table: the shim_stack section
            continue
        v, b = float(design.params[k][i]), float(baseline.params[k][0])
        inf = baseline.info.get(k)
        same = (v == b) or (np.isnan(v) and np.isnan(b))
        params[k] = _entry(v, inf.unit if inf else "", prov(k, same, inf.provenance if inf else ""),
                           inf.description if inf else "")
    pos = design.inlet_positions[i]
    dia = design.inlet_diameters[i]
    ok = np.isfinite(pos)
    order = np.argsort(pos[ok], kind="stable")
    pos, dia = pos[ok][order], dia[ok][order]
    bpos = np.sort(baseline.inlet_positions[0][np.isfinite(baseline.inlet_positions[0])])
    bdia = baseline.inlet_diameters[0][np.isfinite(baseline.inlet_diameters[0])]
    d1 = baseline.info.get("d1")
    pos_prov = baseline.info["s1"].provenance if "s1" in baseline.info else (d1.provenance if d1 else "")
    same_pos = len(pos) == len(bpos) and np.allclose(pos, bpos, rtol=0, atol=1e-12)
    same_dia = len(dia) == len(bdia) and np.allclose(dia, bdia, rtol=0, atol=1e-12)
    inlet = {"positions": _entry([float(p) for p in pos], "m", prov("inlet_positions", same_pos, pos_prov),
                                 "displacement at which each inlet hole is covered"),
             "diameter": {"symbol": "d1", **_entry([float(d) for d in dia], "m",
                                                   prov("inlet_diameters", same_dia, d1.provenance if d1 else ""),
                                                   "inlet orifice diameter of each hole")}}
    outlets = []
    for sym, idx in design.outlet_groups.items():
        v = float(design.outlet_diameters[i, idx[0]])
        b = float(baseline.outlet_diameters[0, idx[0]])
        inf = baseline.info.get(sym)
        outlets.append({"symbol": sym, "count": len(idx),
                        **_entry(v, "m", prov(sym, v == b, inf.provenance if inf else ""))})
    t = design.shim_thicknesses[i]
    t = [float(x) for x in t[np.isfinite(t)]]
    bt = baseline.shim_thicknesses[0]
    bt = [float(x) for x in bt[np.isfinite(bt)]]
    hprov = baseline.info[baseline.shim_symbols[0]].provenance if baseline.shim_symbols else ""
    shims = {"symbols": [f"h{k + 1}" for k in range(len(t))],
             **_entry(t, "m", prov("shim_thicknesses", t == bt, hprov))}
    new_stack, old_stack = stack_of(design, i), stack_of(baseline)
    same_stack = new_stack is None or (old_stack is not None and new_stack.key() == old_stack.key())
    as_built = stack_section(design, i, prov("shim_stack", same_stack, hprov))
    return {"name": name, "source": origin, "parameters": params, "inlet_orifices": inlet,
            "outlet_orifices": outlets, "shim_stack": as_built or {"thicknesses": shims}}

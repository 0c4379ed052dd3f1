"""From the ranked trials to the proposals of an ``optimize`` study: candidates rounded to the
grids, checked at the proposals' full resolution, simplified back towards the baseline
(:func:`workbench.optimization.simplify.simplify`: minimal), grouped into families (distinct)
and ranked. Numbers and labels only; the report says them in words.

Whether the change count belongs in the search: it does not, neither as an objective nor as a
tie-break there. A count is an integer that the simplification after the search already drives
to its 1-minimal value at full resolution; as an objective it would spread the population over
count levels at the coarse resolution (where a change that buys little is not resolved) and
dilute the search for the envelope and the yield. It is the last key of the ranking of the
simplified candidates instead (after feasibility and the objectives).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from workbench.optimization import stack_designs
from workbench.optimization.proposals import drawing_key, nearest_trials, rank_trials
from workbench.optimization.simplify import Simplified, family_distance, pick_families, simplify

YIELD_REQUIREMENT = "sign-off yield"
FAILED_REQUIREMENT = "simulation failed"


def condition_label(c: dict) -> str:
    """``"T=45, eps0=0.0005"`` for a robust condition (``"nominal"`` for no override)."""
    return ", ".join(f"{k}={v:g}" for k, v in c.items()) or "nominal"


def requirement_check(problem, samples: int | None):
    """``check(designs) -> [[failed requirement, ...] per design]`` at the proposals' resolution
    (dynamic solver, the excitations as given): every envelope under every robust condition
    (``envelope <name> (<condition>)``), every constraint (its constraint name), and, for a
    drawing that meets those, the sign-off yield from ``samples`` copies at the same resolution
    (:data:`YIELD_REQUIREMENT`; ``samples=None``: no yield requirement)."""
    ev = problem.evaluator
    cfg = problem.config
    tol = cfg.proposals.violation_tolerance_N
    m = len(ev.conditions)

    def check(designs) -> list[list[str]]:
        n = len(designs)
        out = ev.evaluate_designs(problem.expand(designs), n, excitations=problem.excitations, solver="dynamic",
                                  with_yield=False)
        fails: list[list[str]] = [[] if out.ok[i] else [FAILED_REQUIREMENT] for i in range(n)]
        for e in problem.envelopes:
            for j, cond in enumerate(ev.conditions):
                col = f"violation:{e.name}" + (f"|c{j}" if m > 1 else "")
                if col in out.details:
                    v = out.details[col].to_numpy()
                    for i in np.flatnonzero(~(v <= tol)):
                        fails[i].append(f"envelope {e.name} ({condition_label(cond)})")
        for k, name in enumerate(out.constraint_names):
            for i in np.flatnonzero(out.constraints[:, k] > 0.0):
                fails[i].append(name)
        if samples and cfg.tolerances is not None:
            idx = [i for i in range(n) if not fails[i]]
            if idx:
                # copies judged on the damper's criteria (the drawing itself is held to the pantograph
                # limits above); the stated sign-off yield counts those limits on every copy too
                y, _ = ev.yield_of(problem.expand(designs[np.array(idx)]), len(idx), samples=samples,
                                   excitations=problem.excitations, solver="dynamic", system_limits=False)
                for i, yi in zip(idx, y):
                    if yi < cfg.tolerances.signoff_yield:
                        fails[i].append(YIELD_REQUIREMENT)
        return [list(dict.fromkeys(f)) for f in fails]

    return check


@dataclasses.dataclass
class Selection:
    """What :func:`choose` found.

    - ``designs``, ``trials``: the proposals (batches of one) and the trial each came from;
    - ``simplified``: per proposal its :class:`Simplified` record (None: not simplified, it did not
      meet every requirement as drawn);
    - ``families``: the candidates after simplification, one row each: trial, rank, status
      ("simplified", "near a simplified one": not simplified, its drawing within the family distance
      of one that was, "misses": it misses an envelope, a constraint or the sign-off yield at full
      resolution),
      meets_requirements, missed (what the simplified candidate misses as drawn, e.g. the sign-off
      yield), changes, family (index of its family's lead), proposal (index, -1: none), distances;
    - ``n_families``: the families found among the candidates that meet every requirement.
    """

    designs: list
    trials: list
    simplified: list
    families: list[dict]
    n_families: int
    check_samples: int | None


def _candidates(problem, complete):
    cfg = problem.config
    ranked = rank_trials(complete, problem.directions(), tolerance=cfg.proposals.violation_tolerance_N)
    if not ranked:
        ranked = nearest_trials(complete, problem.directions())
    # the local stage's drawings first (best robust score first): it refined them at full resolution
    local = sorted((t for t in complete if t.user_attrs.get("origin") == "local" and t.values is not None),
                   key=lambda t: -(t.user_attrs.get("local_score") if t.user_attrs.get("local_score") is not None
                                   else -np.inf))
    ranked = local + [t for t in ranked if t.user_attrs.get("origin") != "local"]
    chosen, seen = [], set()
    for t in ranked:
        pt = problem.space.round(t.params)
        key = drawing_key(problem.space.design(pt))  # the same drawing from different unused variables
        if key in seen:
            continue
        seen.add(key)
        chosen.append((t, problem.space.design(pt)))
        if len(chosen) >= cfg.proposals.candidates:
            break
    return chosen


def _rank_key(problem, fine, i, meets, changes, signoff=None):
    names = problem.evaluator.objective_names
    tol = problem.config.proposals.violation_tolerance_N
    signs = np.array([1 if d == "minimize" else -1 for d in problem.directions()])
    objectives = fine.objectives[i].copy()
    if signoff is not None:  # a yield objective ranks by the sign-off's yield, not the search's estimate
        objectives[[j for j, o in enumerate(problem.objectives) if o.output == "yield"]] = signoff[i]
    v = np.nan_to_num(objectives * signs, nan=np.inf)
    first = 0.0 if (names[0].startswith("envelope_violation") and v[0] <= tol) else v[0]
    margin = -float(fine.details["envelope_margin"].iloc[i]) if "envelope_margin" in fine.details else 0.0
    return (not meets, not fine.feasible[i], first, *v[1:], changes, margin)


def _simplify_by_family(problem, chosen, ok, check, tau) -> dict:
    """Simplify the candidates ``ok`` (indices into ``chosen``, best first) until ``count``
    families are found: a round simplifies the next best candidates whose drawing as the search
    found it is not within ``tau`` of a drawing already simplified (those would most likely
    simplify into the same family), as many as families are missing. {index: Simplified}."""
    count = problem.config.proposals.count
    orig = family_distance(stack_designs([d for _, d in chosen])) if chosen else np.zeros((0, 0))
    simple: dict[int, Simplified] = {}
    while True:
        done = sorted(simple)
        found = pick_families(family_distance(stack_designs([simple[k].design for k in done])), tau)[0] if done else []
        need = count - len(found)
        todo = [k for k in ok if k not in simple and all(orig[k, j] >= tau for j in done)]
        if need <= 0 or not todo:
            return simple
        batch = todo[:need]
        simple.update(zip(batch, simplify([chosen[k][1] for k in batch], problem.baseline, check,
                                          scalars=_scalars(problem))))


def choose(problem, complete) -> Selection | None:
    """Candidates (the ranked feasible trials, else the nearest to feasible), rounded and distinct;
    those that meet every envelope and constraint at full resolution simplified
    (:func:`_simplify_by_family`); all re-evaluated at full resolution (the search's yield estimate
    on the search's own settings), ranked, and one proposal per family. None without a candidate."""
    from workbench.optimization.simplify import FAMILY_DISTANCE

    cfg = problem.config
    chosen = _candidates(problem, complete)
    if not chosen:
        return None
    spec = cfg.tolerances
    samples = None if spec is None else spec.proposal_samples
    first = requirement_check(problem, None)(stack_designs([d for _, d in chosen]))
    nominal_ok = [k for k, f in enumerate(first) if not f]
    check = requirement_check(problem, samples)
    ok = _meeting_yield(chosen, nominal_ok, check, first)
    simple = _simplify_by_family(problem, chosen, ok, check, FAMILY_DISTANCE)
    designs, trials, records, status, missed, seen = [], [], [], [], [], {}
    for k, (t, d) in enumerate(chosen):
        s = simple.get(k)
        dd = s.design if s is not None else d
        key = drawing_key(dd)
        if key in seen:  # two candidates simplified to one drawing: the better-ranked trial keeps it
            continue
        seen[key] = len(designs)
        designs.append(dd)
        trials.append(t)
        records.append(s)
        status.append("simplified" if s is not None else ("near a simplified one" if k in ok else "misses"))
        missed.append(tuple(first[k]))
    fine = full_outcome(problem, stack_designs(designs), len(designs))
    meets = [r is not None and not r.missed for r in records]
    signoff = _signoff_yields(problem, designs, meets, samples)
    changes = [r.change_count if r is not None else _count(problem, d) for r, d in zip(records, designs)]
    order = sorted(range(len(designs)), key=lambda i: _rank_key(problem, fine, i, meets[i], changes[i], signoff))
    dist = family_distance(stack_designs([designs[i] for i in order]))
    good = [r for r, i in enumerate(order) if meets[i]]
    if good:
        lead, family = pick_families(dist[np.ix_(good, good)], FAMILY_DISTANCE)
        leaders = [good[r] for r in lead]
    else:  # nothing meets every requirement: the nearest ones, one per family
        good = [r for r, i in enumerate(order) if records[i] is not None] or list(range(len(order)))
        lead, family = pick_families(dist[np.ix_(good, good)], FAMILY_DISTANCE)
        leaders = [good[r] for r in lead]
    fam_of = {good[r]: int(f) for r, f in enumerate(family)}
    picked_rows = leaders[:cfg.proposals.count]
    rows = []
    for r, i in enumerate(order):
        f = fam_of.get(r, int(np.argmin(dist[r, leaders])) if leaders else None)
        rows.append({"trial": trials[i].number, "rank": r + 1, "status": status[i], "meets_requirements": meets[i],
                     "missed": "; ".join(records[i].missed if records[i] is not None else missed[i]),
                     "changes": changes[i], "family": -1 if f is None else f,
                     "proposal": picked_rows.index(r) if r in picked_rows else -1,
                     "distance_to_family_lead": float(dist[r, leaders[f]]) if f is not None else float("nan"),
                     "distance_to_P1": float(dist[r, leaders[0]]) if leaders else float("nan"),
                     **{(f"{n} (search estimate)" if o.output == "yield" else f"{n} (full)"): float(fine.objectives[i, j])
                        for j, (n, o) in enumerate(zip(problem.evaluator.objective_names, problem.objectives))},
                     **({} if signoff is None else {"sign-off yield": float(signoff[i])})})
    picked = [order[r] for r in picked_rows]
    return Selection([designs[i] for i in picked], [trials[i] for i in picked], [records[i] for i in picked],
                     rows, len(leaders) if any(meets) else 0, samples)


def _signoff_yields(problem, designs, meets, samples) -> np.ndarray | None:
    """The sign-off yield (``samples`` copies at the proposals' resolution, damper criteria as the
    simplification judged them) of the designs that meet every requirement, NaN for the others;
    None without tolerances. Two simplified drawings the search's 32 copies both put at 100 % can
    differ here by several percent, more than their lowering times differ."""
    if not samples or problem.config.tolerances is None or not any(meets):
        return None
    idx = np.flatnonzero(meets)
    y, _ = problem.evaluator.yield_of(problem.expand(stack_designs([designs[i] for i in idx])), len(idx),
                                      samples=samples, excitations=problem.excitations, solver="dynamic",
                                      system_limits=False)
    out = np.full(len(designs), np.nan)
    out[idx] = y
    return out


def _meeting_yield(chosen, ok, check, first) -> list[int]:
    """The candidates ``ok`` (they meet every envelope and constraint) that also meet the sign-off
    yield (one batch). Only these are simplified: a revert is kept when the drawing *still* meets
    the sign-off yield, which a candidate below it does not. A candidate short of it has the yield
    added to its misses in ``first``."""
    if not ok:
        return []
    found = []
    for j, f in zip(ok, check(stack_designs([chosen[i][1] for i in ok]))):
        if f:
            first[j] = list(f)
        else:
            found.append(j)
    return found


def _count(problem, design) -> int:
    """Changes of an unsimplified drawing, counted as :attr:`Simplified.change_count` does."""
    return sum(1 for g in _groups(problem, design) if not g.part_of)


def full_outcome(problem, batch, n: int, refine: int = 1):
    """Objectives, constraints and details of ``n`` designs at the proposals' resolution (dynamic
    solver, the excitations as given; ``refine`` times their samples per cycle); an objective ``yield`` is the
    search's estimate of the drawing (the search's copies and resolution): the sign-off yield is
    computed separately."""
    ex = problem.excitations if refine == 1 else problem.excitations_refined(refine)
    fine = problem.evaluator.evaluate_designs(problem.expand(batch), n, excitations=ex, solver="dynamic",
                                              with_yield=False, pantograph_objectives=True)
    if any(o.output == "yield" for o in problem.objectives):
        search_view = problem.evaluator.evaluate_designs(problem.expand(batch), n)
        for j, o in enumerate(problem.objectives):
            if o.output == "yield":
                fine.objectives[:, j] = search_view.objectives[:, j]
    return fine


def _scalars(problem) -> list[str]:
    from workbench.optimization.space import PATTERN_NAMES, SPECIAL_NAMES

    return [n for n in problem.space.variables if n not in SPECIAL_NAMES and n not in PATTERN_NAMES]


def _groups(problem, design):
    from workbench.optimization.simplify import changed_groups

    return changed_groups(design, problem.baseline, scalars=_scalars(problem))


__all__ = ["Selection", "Simplified", "choose", "full_outcome", "requirement_check", "condition_label"]

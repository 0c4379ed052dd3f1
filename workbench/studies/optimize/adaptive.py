"""The adaptive end of a redesign search: after the sampler's trials, a local stage at the
proposals' resolution around the best distinct families (:mod:`workbench.optimization.refine`),
a sequential sign-off of its best drawing, and restarts from the next families while nothing signs
off, up to the stated cap (``search.local``). Orchestration only; the record it returns says what
each round did and which of "signed off" or the cap ended the run."""

from __future__ import annotations

import math
import sys

import numpy as np

from workbench.optimization import stack_designs
from workbench.optimization.refine import RobustScore, pattern_search
from workbench.optimization.simplify import FAMILY_DISTANCE, family_distance
from workbench.optimization.tolerances import NOT_SIGNED, SIGNED, sequential_yield

LOCAL = "local"  # the origin of the trials the local stage adds to the study
RECORD_ATTR = "local_stage"  # the study's user attribute holding the local stage's record
SCORE_ATTR = "local_score"  # a local trial's robust score (refine.RobustScore)
SCAN = 300  # ranked trials scanned for distinct families
#: a round's best goes to the sign-off only when at least this share of the target of its common
#: copies met every requirement (below, a sign-off on 512 or more copies would say "not signed")
SIGNOFF_GATE = 0.9
#: a round whose best does not sign off polishes its best drawing with at least this share of the
#: sign-off target of its common copies inside, on ``search.local.polish_copies`` copies at the
#: proposals' resolution (32 copies at the search's resolution resolve a yield only to 1/32 = 3 %,
#: and miss what the resolution changes near a bound)
POLISH_GATE = 0.85
#: why a run ended
STOP_SIGNED, STOP_CAP, STOP_FAMILIES, STOP_BUDGET = ("signed off", "cap on restarts (search.local.max_rounds)",
                                                     "no further distinct family", "trial budget (search.trials)")


def signoff_target(problem) -> float:
    """The yield a proposal is signed against: ``signoff_yield`` (or the search's ``min_yield``, if higher)."""
    spec = problem.config.tolerances
    return max(spec.signoff_yield, spec.min_yield or 0.0)


def sequential_signoff(problem, batch, *, system_limits: bool = True) -> dict:
    """The sign-off yield of every design of ``batch`` at the proposals' resolution, estimated
    sequentially (:func:`~workbench.optimization.tolerances.sequential_yield`: ``proposal_samples``
    copies, doubled while the interval contains the target, up to ``max_proposal_samples``)."""
    spec = problem.config.tolerances
    ev = problem.evaluator

    def passed_of(idx, M):
        _, passed = ev.yield_of(problem.expand(batch[np.asarray(idx)]), len(idx), samples=M,
                                excitations=problem.excitations, solver="dynamic", system_limits=system_limits)
        return passed

    return sequential_yield(passed_of, len(batch), start=spec.proposal_samples, cap=spec.max_proposal_samples,
                            target=signoff_target(problem), conf_level=spec.conf_level)


def trial_margin(trial) -> float:
    """A trial's smallest requirement margin at the search's resolution (its envelope margins
    under every condition, minus its constraint values; -inf without them)."""
    vals = [v for k, v in trial.user_attrs.items() if k.startswith("margin:") and v is not None]
    vals += [-v for v in trial.constraints.values()]
    vals = [float(v) for v in vals if v is not None and math.isfinite(float(v))]
    return min(vals) if vals else -math.inf


def _ranked(complete) -> list:
    """Trials best first: those meeting every requirement by their search yield, then by margin;
    then the others by margin (nearest to meeting them first)."""
    def key(t):
        s = trial_margin(t)
        y = t.user_attrs.get("yield")
        return (s >= 0.0, (y if y is not None else 0.0) if s >= 0.0 else 0.0, s)

    return sorted(complete, key=key, reverse=True)


def pick_starts(problem, complete, used: list, count: int) -> list[dict]:
    """Up to ``count`` starts: the best ranked trials whose drawings are of families not yet
    used (family distance at least :data:`FAMILY_DISTANCE` from every used and chosen drawing)."""
    space = problem.space
    chosen, designs = [], list(used)
    for t in _ranked(complete)[:SCAN]:
        pt = space.round(t.params)
        d = space.design(pt)
        if designs:
            dist = family_distance(stack_designs([d, *designs]))[0, 1:]
            if (dist < FAMILY_DISTANCE).any():
                continue
        chosen.append(pt)
        designs.append(d)
        if len(chosen) >= count:
            break
    return chosen


def _say(text: str) -> None:
    print(f"optimize: {text}", file=sys.stderr, flush=True)


def _finalist(problem, tracks) -> tuple[int, dict | None]:
    """The best track that meets every requirement as drawn at full resolution, and its sequential
    sign-off (None if no track meets them)."""
    from workbench.studies.optimize.selection import requirement_check

    order = sorted(range(len(tracks)), key=lambda k: -tracks[k].score)
    designs = stack_designs([problem.space.design(tracks[k].point) for k in order])
    fails = requirement_check(problem, None)(designs)
    for r, k in enumerate(order):
        if not fails[r]:
            if tracks[k].passing < SIGNOFF_GATE * signoff_target(problem):
                # too few of its common copies inside to be signed: not worth the sign-off's copies
                return k, {"decision": NOT_SIGNED, "yield": tracks[k].passing, "yield_low": math.nan,
                           "yield_high": math.nan, "samples": problem.config.search.local.copies}
            return k, {key: v[0] for key, v in sequential_signoff(problem, designs[np.array([r])]).items()}
    return order[0], None


def local_scores(problem) -> tuple[RobustScore, RobustScore | None]:
    """The local stage's score on ``search.local.copies`` common copies and the polish's on
    ``polish_copies`` (None when 0) simulated at the proposals' resolution, as the sign-off does:
    the same Sobol' seed, so that the round's copies are the first of the polish's."""
    spec, tol, ev = problem.config.search.local, problem.config.tolerances, problem.evaluator
    score = RobustScore(ev, problem.excitations, copies=spec.copies, tail=spec.tail, seed=tol.seed + 1,
                        kind=spec.score, centring=spec.centring)
    fine = RobustScore(ev, problem.excitations, copies=spec.polish_copies, tail=spec.tail, seed=tol.seed + 1,
                       kind=spec.score, centring=spec.centring, copies_full=True) if spec.polish_copies else None
    return score, fine


def polish(problem, tracks: list, fine, max_evaluations: int) -> tuple[int, list]:
    """Polish the best of the ``tracks`` near the sign-off (:data:`POLISH_GATE`) in place: a
    pattern search at a step of one grid point scored on ``fine`` (the proposals' resolution), until
    it stalls or ``max_evaluations`` drawings were scored; the track takes the polished point,
    score and share of passing copies (then on ``fine``'s copies). Returns the drawings scored and
    the tracks that moved."""
    if fine is None or max_evaluations <= 0:
        return 0, []
    near = [t for t in tracks if t.passing >= POLISH_GATE * signoff_target(problem)]
    if not near:
        return 0, []
    near = [max(near, key=lambda t: t.score)]
    before = fine.evaluations
    out, _, _ = pattern_search([t.point for t in near], problem.space, fine, first_step=1,
                               max_evaluations=max_evaluations)
    for t, p in zip(near, out):
        t.point, t.score, t.passing, t.drawing = p.point, p.score, p.passing, p.drawing
        t.moves += p.moves
    return fine.evaluations - before, [t for t, p in zip(near, out) if p.moves]


def run_local(problem, search, batch_size: int, *, scores=None, finalist=None) -> dict | None:
    """The local stage with its restarts (``search.local``); None when it is off. A finished
    stage's record is kept in the study, so that a rerun of a finished search repeats nothing.

    ``scores``: the round's and the polish's scores ``(score, fine)`` (callables ``points ->
    Score`` with an ``evaluations`` count; ``fine`` None: no polish), default the
    :class:`~workbench.optimization.refine.RobustScore` of ``search.local``; ``finalist(problem,
    tracks) -> (index, sign-off record or None)``, default the sequential sign-off of the best track
    that meets every requirement as drawn."""
    from optuna.trial import TrialState

    spec = problem.config.search.local
    tol = problem.config.tolerances
    if not spec.enabled or tol is None:
        return None
    known = search.persistent.user_attrs.get(RECORD_ATTR)
    settings = {"copies": spec.copies, "tail": spec.tail, "max_rounds": spec.max_rounds,
                "max_evaluations": spec.max_evaluations, "incumbents": spec.incumbents, "score": spec.score,
                "centring": spec.centring, "polish_copies": spec.polish_copies,
                "polish_evaluations": spec.polish_evaluations}
    if known and all(known.get(k) == v for k, v in settings.items()):
        return known  # the same stage already ran on this study (a changed `search.local` runs it again)
    score, fine = scores if scores is not None else local_scores(problem)
    finalist = finalist or _finalist
    used, rounds, stop, carry = [], [], STOP_CAP, []
    for r in range(spec.max_rounds):
        if r and spec.extend_trials:
            search.run(spec.extend_trials, batch_size)
            search.sync()
        complete = [t for t in search.persistent.get_trials(deepcopy=False) if t.state == TrialState.COMPLETE]
        # a family still climbing when the round's evaluations ran out goes on; the others, stalled
        # (a local optimum of the grid), give way to the next distinct families
        starts = carry + pick_starts(problem, complete, used, spec.incumbents - len(carry))
        if not starts:
            stop = STOP_FAMILIES
            break
        before = score.evaluations
        tracks, spent, ended = pattern_search(starts, problem.space, score, first_step=spec.first_step,
                                              max_evaluations=spec.max_evaluations)
        used += [problem.space.design(p) for p in starts] + [problem.space.design(t.point) for t in tracks]
        search.add_points([t.point for t in tracks], LOCAL, [{SCORE_ATTR: t.score, "local_round": r + 1}
                                                              for t in tracks])
        k, signoff = finalist(problem, tracks)
        polished = 0
        if signoff is None or signoff["decision"] != SIGNED:
            # not signed: the best drawing near the sign-off goes on at the proposals' resolution
            polished, moved = polish(problem, tracks, fine, spec.polish_evaluations)
            if moved:
                search.add_points([t.point for t in moved], LOCAL, [{SCORE_ATTR: t.score, "local_round": r + 1}
                                                                     for t in moved])
            if moved:
                k, signoff = finalist(problem, tracks)
        best = tracks[k]
        lead = max(tracks, key=lambda t: t.score)
        carry = [dict(lead.point)] if not lead.stalled and spec.incumbents > 1 else []
        missed = score([best.point])  # which requirements its copies miss (one drawing: cheap)
        misses = [] if missed.missed is None else sorted(
            ((float(v), name) for v, name in zip(missed.missed[0], missed.names) if v > 0), reverse=True)
        rec = {"round": r + 1, "starts": len(starts), "carried_on": len(carry), "scored": score.evaluations - before,
               "ended": ended, "polished": polished,
               "best_score": best.score, "best_passing": best.passing, "best_margin": best.drawing,
               "moves": sum(t.moves for t in tracks), "decision": "" if signoff is None else signoff["decision"],
               "yield": math.nan if signoff is None else float(signoff["yield"]),
               "yield_low": math.nan if signoff is None else float(signoff["yield_low"]),
               "yield_high": math.nan if signoff is None else float(signoff["yield_high"]),
               "samples": 0 if signoff is None else int(signoff["samples"]),
               "missed": [[name, v] for v, name in misses[:3]]}
        rounds.append(rec)
        _say(f"local round {r + 1}: {len(starts)} families, {rec['scored']} drawings scored ({ended}); best score "
             f"{best.score:+.4f}, {100 * best.passing:.0f} % of its copies inside; sign-off: "
             + (rec["decision"] or "misses a requirement as drawn")
             + "".join(f"; {100 * v:.0f} % of its copies miss {name}" for name, v in rec["missed"]))
        if signoff is not None and signoff["decision"] == SIGNED:
            stop = STOP_SIGNED
            break
    record = {"rounds": rounds, "stop": stop, "scored": score.evaluations + (fine.evaluations if fine else 0),
              **settings}
    search.persistent.set_user_attr(RECORD_ATTR, record)
    return record


__all__ = ["LOCAL", "POLISH_GATE", "STOP_BUDGET", "STOP_CAP", "STOP_FAMILIES", "STOP_SIGNED", "local_scores", "pick_starts", "polish", "run_local",
           "sequential_signoff", "signoff_target", "trial_margin"]

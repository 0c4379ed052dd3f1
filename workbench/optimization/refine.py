"""The local stage of a redesign search: a pattern search over the drawing grid, guided by how far
a drawing (and its manufactured copies) is from meeting every requirement.

Requirement margin
------------------
:func:`requirement_margins` turns a :class:`~workbench.optimization.objectives.BatchOutcome` into
signed margins, one column per requirement: the envelope margin of every envelope under every
robust condition (:func:`workbench.damper.metrics.envelope_margin`: the smallest distance of the
loop to the nearer bound as a fraction of the band width, negative outside) and minus every
constraint value (the constraints are relative excesses over their limits, feasible ``<= 0``). A
drawing meets every requirement exactly when its smallest margin is ``>= 0``; below zero the value
says how far it is, continuously, which the sampler's pass/fail yield does not.

Robust score
------------
A drawing's score is the mean of the lowest ``tail`` share of its copies' smallest margins (a
lower-tail mean, CVaR: Rockafellar and Uryasev 2000, "Optimization of conditional value-at-risk",
J. Risk 2(3)) plus the copies' mean shortfall summed over the requirements (``mean_s sum_r
min(margin_sr, 0)``: an exact-penalty term, zero once every copy meets every requirement, which
credits a move for every requirement it brings nearer, where the smallest margin alone has a kink
that a one-parameter move cannot pass), over ``copies`` manufactured copies (scrambled Sobol', the
same deviations for every drawing: common random numbers, so that two neighbours are compared on
the same workshop outcomes). A score ``>= 0`` means that every copy meets every requirement and
at least ``1 - tail`` of them with room. The copies are simulated at the search's resolution and each of their
margins is shifted by the drawing's own difference between the full and the search resolution
(a control variate: multi-fidelity without simulating every copy at full resolution). The
geometric rules (ligaments, stroke, working point) and the pantograph limits are the drawing's
(its copies are not held to them, as in the yield).

Pattern search
--------------
A pattern search in the sense of Hooke and Jeeves (1961, "Direct search solution of numerical and
statistical problems", J. ACM 8(2) 212-229): from each incumbent, every drawing value in use is
moved one step up and down on its grid (the counts by one) and, after an accepted move, the same
move is tried once more (the pattern move); all candidates of all incumbents are one vectorised
evaluation. The one-parameter moves that gained are then applied together (one more batch: a
descent step over every coordinate that gained, as the sum of the exploratory moves in Hooke and
Jeeves' pattern). An incumbent moves to its best candidate when that raises its score by more than
:data:`MIN_GAIN`; otherwise its step halves, and at a step of one grid point without a gain it has
stalled (a local optimum of the grid): :func:`pattern_search` stops it there.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping, Sequence

import numpy as np

from workbench.optimization.objectives import BatchOutcome, Evaluator
from workbench.optimization.space import DesignSpace

#: constraints of the drawing, not of its copies (as in :meth:`Evaluator.yield_of`)
DRAWING_RULES = ("ligament", "stroke", "working_point", "yield>=min")
MIN_GAIN = 1.0e-4      # a score gain below this (1e-4 of a band width) is no progress
FAILED_MARGIN = -10.0  # the margin of a requirement whose simulation failed (ten band widths out)


def requirement_margins(outcome: BatchOutcome, evaluator: Evaluator, *, drawing: bool = True
                        ) -> tuple[np.ndarray, list[str]]:
    """Signed margins ``(n, requirements)`` and their names: envelope margins per envelope and
    condition, then minus each constraint (``drawing=False``: the functional constraints only, as
    a manufactured copy is judged)."""
    m = len(evaluator.conditions)
    cols, names = [], []
    for e in evaluator.envelopes:
        for j, cond in enumerate(evaluator.conditions):
            col = f"margin:{e}" + (f"|c{j}" if m > 1 else "")
            if col in outcome.details:
                cols.append(outcome.details[col].to_numpy(dtype=float))
                names.append(f"envelope {e} ({', '.join(f'{k}={v:g}' for k, v in cond.items()) or 'nominal'})")
    skip = set() if drawing else set(DRAWING_RULES) | evaluator.pantograph_limit_names()
    for k, name in enumerate(outcome.constraint_names):
        if name in skip or name == "yield>=min":
            continue
        cols.append(-outcome.constraints[:, k])
        names.append(name)
    out = np.stack(cols, axis=1) if cols else np.zeros((len(outcome.ok), 0))
    out = np.where(np.isfinite(out) & outcome.ok[:, None], out, FAILED_MARGIN)
    return out, names


def copy_margins(evaluator: Evaluator, designs, n: int, copies: int, seed: int, *, excitations=None,
                 solver: str | None = None) -> np.ndarray:
    """Margins ``(n, copies, requirements)`` of ``copies`` manufactured copies of ``n`` drawings
    (given as ``n * m`` designs, point-major over the conditions), the functional requirements
    only; one evaluation of all ``n * copies * m`` copies."""
    ys = evaluator.yield_settings
    m = len(evaluator.conditions)
    made = ys.tolerances.manufacture(designs, copies, seed)                 # ((i*m + j)*M + s)
    i, j, s = np.meshgrid(np.arange(n), np.arange(m), np.arange(copies), indexing="ij")
    order = ((i * m + j) * copies + s).transpose(0, 2, 1).ravel()         # -> ((i*M + s)*m + j)
    out = evaluator.evaluate_designs(made[order], n * copies, excitations=excitations, solver=solver,
                                     with_yield=False, pantograph_limits=False)
    margins, _ = requirement_margins(out, evaluator, drawing=False)
    return margins.reshape(n, copies, -1)


def tail_mean(values: np.ndarray, tail: float) -> np.ndarray:
    """Mean of the lowest ``ceil(tail * M)`` of ``values`` (n, M) per row (a lower-tail mean)."""
    k = max(1, int(math.ceil(tail * values.shape[1])))
    return np.sort(values, axis=1)[:, :k].mean(axis=1)


@dataclasses.dataclass(frozen=True)
class Score:
    """Scores of a batch of drawings: ``score`` (n,) the robust score, ``drawing`` (n,) the
    drawing's own smallest margin at full resolution, ``passing`` (n,) the share of copies with
    every margin ``>= 0``."""

    score: np.ndarray
    drawing: np.ndarray
    passing: np.ndarray
    #: (n, requirements) share of the copies that miss each functional requirement, and their names
    missed: np.ndarray | None = None
    names: tuple[str, ...] = ()


@dataclasses.dataclass
class RobustScore:
    """``score(points) -> Score`` for drawings of ``space`` (see the module docstring).

    ``full``: {excitation name: Excitation} of the full resolution (with ``full_solver``); the
    copies run on the evaluator's own (search) excitations and solver."""

    evaluator: Evaluator
    full: Mapping[str, object]
    copies: int = 32
    tail: float = 0.05
    seed: int = 1
    full_solver: str = "dynamic"
    evaluations: int = 0

    def __call__(self, points: Sequence[Mapping[str, float]]) -> Score:
        ev = self.evaluator
        n = len(points)
        self.evaluations += n
        designs = ev.space.batch(points, ev.conditions)
        holes = _hole_arrays(ev.space, points)
        fine = ev.evaluate_designs(designs, n, positions=holes, excitations=self.full, solver=self.full_solver,
                                   with_yield=False)
        coarse = ev.evaluate_designs(designs, n, positions=holes, with_yield=False, pantograph_objectives=False,
                                     pantograph_limits=False)
        d_full, names = requirement_margins(fine, ev)
        d_coarse, names_c = requirement_margins(coarse, ev, drawing=False)
        functional = [names.index(x) for x in names_c]
        rules = [k for k in range(len(names)) if k not in functional]
        bias = d_full[:, functional] - d_coarse
        c = copy_margins(ev, designs, n, self.copies, self.seed) + bias[:, None, :]
        worst = c.min(axis=2)
        # the tail of the copies' smallest margins plus their mean shortfall summed over the
        # requirements (zero once every copy meets every requirement), plus the drawing's own
        # shortfall on the geometric rules: continuous, and additive over what is missed
        score = tail_mean(worst, self.tail) + np.minimum(c, 0.0).sum(axis=2).mean(axis=1)
        if rules:
            score = score + np.minimum(d_full[:, rules], 0.0).sum(axis=1)
        return Score(score, d_full.min(axis=1), (worst >= 0.0).mean(axis=1), (c < 0.0).mean(axis=1), tuple(names_c))


def _hole_arrays(space: DesignSpace, points):
    k = space.max_inlets
    P = np.full((len(points), k), np.nan)
    D = np.full((len(points), k), np.nan)
    for i, p in enumerate(points):
        pos, dia = space.holes(p)
        P[i, :len(pos)], D[i, :len(dia)] = pos, dia
    return P, D


def used_parameters(space: DesignSpace, point: Mapping[str, float]) -> list[str]:
    """The optuna parameters of ``space`` that shape the drawing of ``point`` (the gaps, diameters
    and thicknesses beyond its counts do not)."""
    inlets = int(point.get("inlet_count", space.max_inlets))
    shims = int(point.get("shim_count", space.max_shims))
    out = []
    for name in space.parameters():
        base, _, idx = name.rpartition("_")
        if base in ("inlet_gap", "inlet_diameter", "shim_thickness") and idx.isdigit():
            limit = shims if base == "shim_thickness" else inlets
            if int(idx) >= limit:
                continue
        out.append(name)
    return out


def binding_parameters(space: DesignSpace, point: Mapping[str, float]) -> list[tuple[str, str, float]]:
    """The used parameters of ``point`` that sit at an end of their range: ``(name, "low" |
    "high", value [SI])``, the ranges a search that ends there may be held back by."""
    params = space.parameters()
    out = []
    for name in used_parameters(space, point):
        values = params[name]
        if values.is_fixed or name not in point:
            continue
        v = float(point[name])
        tol = 1e-9 * max(abs(values.highest), abs(values.lowest), 1e-12)
        if v <= values.lowest + tol:
            out.append((name, "low", v))
        elif v >= values.highest - tol:
            out.append((name, "high", v))
    return out


def neighbours(space: DesignSpace, point: Mapping[str, float], step: int) -> list[dict[str, float]]:
    """Every point ``step`` grid points up or down from ``point`` in one used parameter (a count
    by one), on its grid and inside its range; no duplicates, never the point itself."""
    params = space.parameters()
    out, seen = [], set()
    for name in used_parameters(space, point):
        values = params[name]
        grid = values.grid()
        for sign in (-1, 1):
            q = dict(point)
            if values.integer:
                q[name] = float(min(max(point[name] + sign, values.lowest), values.highest))
            elif grid is not None:
                k = int(np.argmin(np.abs(grid - point[name])))
                q[name] = float(grid[min(max(k + sign * step, 0), len(grid) - 1)])
            else:
                span = values.highest - values.lowest
                q[name] = values.round(point[name] + sign * step * span / 100.0)
            key = tuple(sorted(q.items()))
            if q[name] != point[name] and key not in seen:
                seen.add(key)
                out.append(q)
    return out


@dataclasses.dataclass
class Track:
    """One incumbent of the pattern search: its point, score, step, its last move (for the
    pattern move) and whether it has stalled."""

    point: dict[str, float]
    score: float
    drawing: float
    passing: float
    step: int
    stalled: bool = False
    moves: int = 0
    last: dict[str, float] | None = None  # the change of its last accepted move {parameter: delta}


def _changed(point: Mapping[str, float], q: Mapping[str, float]) -> dict[str, float]:
    return {k: float(q[k]) - float(point[k]) for k in q if k in point and q[k] != point[k]}


def pattern_point(space: DesignSpace, point: Mapping[str, float], last: Mapping[str, float] | None):
    """The Hooke-Jeeves pattern move: ``point`` moved once more by its last accepted change,
    rounded onto the grid and into the ranges; None when that changes nothing."""
    if not last:
        return None
    q = space.round({k: float(v) + float(last.get(k, 0.0)) for k, v in point.items()})
    return q if _changed(point, q) else None


def combined_point(space: DesignSpace, point: Mapping[str, float], moves) -> dict[str, float] | None:
    """Every improving one-parameter move of ``moves`` (``(neighbour, gain)`` pairs, the best per
    parameter) applied at once: a descent step over all the coordinates that gained, rounded
    onto the grid; None with fewer than two such parameters."""
    best: dict[str, tuple[float, float]] = {}
    for q, gain in moves:
        for name in _changed(point, q):
            if name not in best or gain > best[name][1]:
                best[name] = (float(q[name]), gain)
    if len(best) < 2:
        return None
    q = space.round({**point, **{k: v for k, (v, _) in best.items()}})
    return q if _changed(point, q) else None


def pattern_search(starts: Sequence[Mapping[str, float]], space: DesignSpace, score: Callable[..., Score], *,
                   first_step: int = 4, max_evaluations: int = 2000, target: float | None = None,
                   progress: Callable[[int, list[Track]], None] | None = None) -> tuple[list[Track], int, str]:
    """Pattern search from every start at once (see the module docstring). Ends when every track
    has stalled, when ``max_evaluations`` scored points are spent, or (``target``) when a track's
    score reaches it; returns the tracks, the evaluations spent and why it ended
    ("stalled", "evaluation cap", "target")."""
    pts = [space.round(p) for p in starts]
    s = score(pts)
    tracks = [Track(dict(p), float(s.score[k]), float(s.drawing[k]), float(s.passing[k]), first_step)
              for k, p in enumerate(pts)]
    spent, it = len(pts), 0
    while True:
        if target is not None and any(t.score >= target for t in tracks):
            return tracks, spent, "target"
        live = [t for t in tracks if not t.stalled]
        if not live:
            return tracks, spent, "stalled"
        cand = []  # (track, point): its coordinate neighbours and its pattern move, all tracks in one batch
        for t in live:
            cand += [(t, q) for q in neighbours(space, t.point, t.step)]
            p = pattern_point(space, t.point, t.last)
            if p is not None:
                cand.append((t, p))
        if spent + len(cand) > max_evaluations:
            return tracks, spent, "evaluation cap"
        s = score([q for _, q in cand])
        spent += len(cand)
        it += 1
        scored = [(t, q, float(s.score[k]), float(s.passing[k]), float(s.drawing[k]))
                  for k, (t, q) in enumerate(cand)]
        second = []  # the combined descent step of each track, one more batch
        for t in live:
            gains = [(q, sc - t.score) for tt, q, sc, _, _ in scored if tt is t and sc > t.score + MIN_GAIN]
            c = combined_point(space, t.point, gains)
            if c is not None:
                second.append((t, c))
        if second and spent + len(second) <= max_evaluations:
            s2 = score([q for _, q in second])
            spent += len(second)
            scored += [(t, q, float(s2.score[k]), float(s2.passing[k]), float(s2.drawing[k]))
                       for k, (t, q) in enumerate(second)]
        for t in live:
            mine = [r for r in scored if r[0] is t]
            best = max(mine, key=lambda r: (r[2], r[3], r[4])) if mine else None
            if best is not None and best[2] > t.score + MIN_GAIN:
                t.last = _changed(t.point, best[1])
                t.point, t.score, t.passing, t.drawing = dict(best[1]), best[2], best[3], best[4]
                t.moves += 1
                continue
            t.last = None
            if t.step > 1:
                t.step //= 2
            else:
                t.stalled = True
        if progress is not None:
            progress(it, tracks)


__all__ = ["DRAWING_RULES", "RobustScore", "Score", "Track", "binding_parameters", "combined_point", "copy_margins",
           "neighbours", "pattern_point", "pattern_search", "requirement_margins", "tail_mean", "used_parameters"]

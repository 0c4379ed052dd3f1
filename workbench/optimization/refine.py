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
A drawing is scored on ``copies`` manufactured copies (scrambled Sobol', the same deviations for
every drawing: common random numbers, so that two neighbours are compared on the same workshop
outcomes), each copy by its smallest margin ``w_s``. The default score (``kind="yield"``) is the
copies' *smoothed yield*, ``mean_s Phi(w_s / h)``: the kernel estimate of the probability that a
copy meets every requirement (a Gaussian-kernel estimate of the distribution function of ``w`` at
zero: Nadaraya 1964, "Some new estimates for distribution functions", Theory Probab. Appl. 9(3)
497-500), with the bandwidth ``h`` of Silverman's rule of thumb (Silverman 1986, "Density
estimation for statistics and data analysis", eq. 3.31) on the drawing's copies. It is what the
sign-off counts (the share of passing copies) made continuous: a move that brings one failing copy
inside gains, however deep the other copies sit, which the lower-tail mean below does not see (it
prefers half the copies a little outside to two far outside and thirty with room; measured on seed 4 of
the shipped study, whose best families stalled at 52.9 % with the tail mean: 84 % of 128 copies
with the smoothed yield). Far from any passing copy the smoothed yield is flat at zero, so the
robust score below is added with the small weight :data:`TAIL_WEIGHT` as a guide there and as a
tie-break.

``kind="tail"``: the mean of the lowest ``tail`` share of the copies' smallest margins (a
lower-tail mean, CVaR: Rockafellar and Uryasev 2000, "Optimization of conditional value-at-risk",
J. Risk 2(3)) plus the copies' mean shortfall summed over the requirements (``mean_s sum_r
min(margin_sr, 0)``: an exact-penalty term, zero once every copy meets every requirement, which
credits a move for every requirement it brings nearer, where the smallest margin alone has a kink
that a one-parameter move cannot pass). A score ``>= 0`` means that every copy meets every
requirement and at least ``1 - tail`` of them with room. The copies are simulated at the search's
resolution and each of their margins is shifted by the drawing's own difference between the full
and the search resolution (a control variate: multi-fidelity without simulating every copy at
full resolution; with ``copies_full`` the copies are simulated at the full resolution instead, as
the sign-off does: measured on the stiff target's best drawing, 95.1 % of 512 copies pass at the
search's resolution with that shift and 90.2 % at the full one, so the shift alone misjudges the
copies near a bound). The geometric rules (ligaments, stroke, working point) and the pantograph limits
are the drawing's (its copies are not held to them, as in the yield); their shortfall is added to
either score.

Tolerance centring
------------------
Each scored drawing also proposes a *centring* move (the centre-of-gravity step of statistical
design centring: Soin and Spence 1980, "Statistical exploration approach to design centring", IEE
Proc. G 127(6) 260-269): the mean deviation of its copies weighted by their smoothed pass
``Phi(w_s / h)`` minus their plain mean deviation is the shift that moves the drawing towards the
middle of the copies that pass, i.e. centres the copies' spread in the region that meets every
requirement. It is translated into the drawing's values (``d0``, each hole's diameter, the first
hole's position and the gaps, each shim's thickness) and rounded onto the grid, once and twice;
the pattern search scores these with the coordinate neighbours.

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
MIN_GAIN = 1.0e-4      # a score gain below this (1e-4 of a band width or of the yield) is no progress
FAILED_MARGIN = -10.0  # the margin of a requirement whose simulation failed (ten band widths out)
#: weight of the robust (tail) score added to the smoothed yield: a guide where no copy passes, small
#: enough that one more passing copy of 32 (+0.031 in the yield) outweighs a change of the robust
#: score by 0.5 band widths
TAIL_WEIGHT = 0.05
MIN_BANDWIDTH = 2.0e-3  # [1] the smoothing width never below 0.2 % of a band width (copies all alike)
SCORE_KINDS = ("yield", "tail")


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


def bandwidth(values: np.ndarray) -> np.ndarray:
    """Silverman's rule-of-thumb bandwidth per row of ``values`` (n, M):
    ``0.9 min(sd, IQR / 1.34) M^(-1/5)`` (Silverman 1986, eq. 3.31; the sd alone where the IQR is
    zero), never below :data:`MIN_BANDWIDTH`."""
    M = values.shape[1]
    sd = values.std(axis=1, ddof=1) if M > 1 else np.zeros(len(values))
    q75, q25 = np.percentile(values, [75, 25], axis=1)
    iqr = (q75 - q25) / 1.34
    spread = np.where(iqr > 0, np.minimum(sd, iqr), sd)
    return np.maximum(0.9 * spread * M ** -0.2, MIN_BANDWIDTH)


def smoothed_pass(values: np.ndarray) -> np.ndarray:
    """``Phi(w_s / h)`` per copy of ``values`` (n, M) (the copies' smallest margins): the smoothed
    pass of each copy, ``h`` by :func:`bandwidth` per drawing."""
    from scipy.special import ndtr

    return ndtr(values / bandwidth(values)[:, None])


def smoothed_yield(values: np.ndarray) -> np.ndarray:
    """The smoothed yield (n,) of drawings whose copies have the smallest margins ``values`` (n, M):
    the mean of :func:`smoothed_pass` (the module docstring)."""
    return smoothed_pass(values).mean(axis=1)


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
    #: per drawing, the points its copies propose (tolerance centring), or None
    hints: list[list[dict[str, float]]] | None = None


@dataclasses.dataclass
class RobustScore:
    """``score(points) -> Score`` for drawings of ``space`` (see the module docstring).

    ``full``: {excitation name: Excitation} of the full resolution (with ``full_solver``); the
    copies run on the evaluator's own (search) excitations and solver, shifted by the drawing's
    difference between the two resolutions, or (``copies_full``) at the full resolution themselves.
    ``kind``: "yield" (the smoothed yield, default) or "tail" (the lower-tail mean); ``centring``:
    propose the tolerance centring moves (:attr:`Score.hints`)."""

    evaluator: Evaluator
    full: Mapping[str, object]
    copies: int = 32
    tail: float = 0.05
    seed: int = 1
    full_solver: str = "dynamic"
    kind: str = "yield"
    centring: bool = True
    copies_full: bool = False
    evaluations: int = 0

    def __post_init__(self):
        if self.kind not in SCORE_KINDS:
            raise ValueError(f"score kind must be one of {SCORE_KINDS}, got {self.kind!r}")

    def __call__(self, points: Sequence[Mapping[str, float]]) -> Score:
        ev = self.evaluator
        n = len(points)
        self.evaluations += n
        designs = ev.space.batch(points, ev.conditions)
        holes = _hole_arrays(ev.space, points)
        fine = ev.evaluate_designs(designs, n, positions=holes, excitations=self.full, solver=self.full_solver,
                                   with_yield=False)
        d_full, names = requirement_margins(fine, ev)
        names_c = requirement_margins(fine, ev, drawing=False)[1]
        functional = [names.index(x) for x in names_c]
        rules = [k for k in range(len(names)) if k not in functional]
        if self.copies_full:
            c = copy_margins(ev, designs, n, self.copies, self.seed, excitations=self.full, solver=self.full_solver)
        else:
            coarse = ev.evaluate_designs(designs, n, positions=holes, with_yield=False, pantograph_objectives=False,
                                         pantograph_limits=False)
            bias = d_full[:, functional] - requirement_margins(coarse, ev, drawing=False)[0]
            c = copy_margins(ev, designs, n, self.copies, self.seed) + bias[:, None, :]
        worst = c.min(axis=2)
        # the tail of the copies' smallest margins plus their mean shortfall summed over the
        # requirements (zero once every copy meets every requirement), plus the drawing's own
        # shortfall on the geometric rules: continuous, and additive over what is missed
        robust = tail_mean(worst, self.tail) + np.minimum(c, 0.0).sum(axis=2).mean(axis=1)
        drawn = np.minimum(d_full[:, rules], 0.0).sum(axis=1) if rules else np.zeros(n)
        if self.kind == "yield":
            score = smoothed_yield(worst) + TAIL_WEIGHT * robust + drawn
        else:
            score = robust + drawn
        hints = centring_points(ev.space, ev.yield_settings.tolerances, designs, points, worst, self.seed) \
            if self.centring else None
        return Score(score, d_full.min(axis=1), (worst >= 0.0).mean(axis=1), (c < 0.0).mean(axis=1), tuple(names_c),
                     hints)


def copy_deviations(tolerances, designs, copies: int, seed: int) -> tuple[np.ndarray, list[str]]:
    """The deviations ``(copies, dimensions)`` [SI] of the manufactured copies of
    :meth:`ToleranceSet.manufacture` (the same Sobol' points and inverse CDFs, before the sizes
    are kept positive and the positions inside the stroke), and the dimensions' names."""
    names = tolerances.names(designs)
    u = tolerances.unit_samples(copies, max(1, len(names)), seed)
    dists = tolerances.distributions_per_dimension(designs)
    return np.column_stack([d.ppf(u[:, k]) for k, d in enumerate(dists)]), names


def centring_shift(deviations: np.ndarray, worst: np.ndarray) -> np.ndarray:
    """The centre-of-gravity step (n, dimensions) of drawings whose copies have the deviations
    ``deviations`` (M, dimensions) and smallest margins ``worst`` (n, M): the mean deviation
    weighted by the copies' smoothed pass minus the plain mean (Soin and Spence 1980); zero for a
    drawing with no copy near passing."""
    w = smoothed_pass(worst)
    total = w.sum(axis=1, keepdims=True)
    centre = (w @ deviations) / np.where(total > 0, total, 1.0)
    return np.where(total > 1e-9, centre - deviations.mean(axis=0), 0.0)


def _shift_point(space: DesignSpace, point: Mapping[str, float], shift: Mapping[str, float]) -> dict[str, float]:
    """``point`` with every drawing value moved by the deviation shift ``shift`` {tolerance
    dimension name: [SI]} it corresponds to (hole ``k`` of the sorted holes is slot ``k``), rounded
    onto the grid."""
    q = dict(point)
    params = space.parameters()

    def move(name, delta):
        if name in q and name in params and not params[name].is_fixed and delta:
            q[name] = float(q[name]) + delta

    move("d0", shift.get("d0", 0.0))
    count = int(point.get("inlet_count", space.max_inlets))
    for base, var in (("inlet_diameter", "inlet_diameter"), ("shim_thickness", "shim_thickness")):
        limit = count if base == "inlet_diameter" else int(point.get("shim_count", space.max_shims))
        deltas = [shift.get(f"{base}_{k}", 0.0) for k in range(limit)]
        if f"{var}_0" in q:
            for k, d in enumerate(deltas):
                move(f"{var}_{k}", d)
        elif deltas:
            move(var, float(np.mean(deltas)))
    if "inlet_first" in q:  # free layout: x_0 = first, x_k = x_(k-1) + gap_k
        pos = [shift.get(f"inlet_position_{k}", 0.0) for k in range(count)]
        move("inlet_first", pos[0] if pos else 0.0)
        for k in range(1, count):
            move(f"inlet_gap_{k}", pos[k] - pos[k - 1])
    return space.round(q)


def centring_points(space: DesignSpace, tolerances, designs, points, worst: np.ndarray, seed: int
                    ) -> list[list[dict[str, float]]]:
    """Per drawing, its tolerance-centring moves (the module docstring): the centre-of-gravity
    step of :func:`centring_shift` applied once and twice, rounded onto the grid; the moves that
    change nothing are left out."""
    m = len(designs) // max(1, len(points))
    dev, names = copy_deviations(tolerances, designs[np.arange(0, len(designs), m)], worst.shape[1], seed)
    step = centring_shift(dev, worst)
    out = []
    for i, p in enumerate(points):
        mine = []
        for scale in (1.0, 2.0):
            q = _shift_point(space, p, {nm: scale * float(v) for nm, v in zip(names, step[i])})
            if _changed(p, q) and q not in mine:
                mine.append(q)
        out.append(mine)
    return out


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
    hints: list[dict[str, float]] = dataclasses.field(default_factory=list)  # the score's proposed moves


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


def _hints(s: Score, k: int) -> list[dict[str, float]]:
    return list(s.hints[k]) if s.hints is not None else []


def pattern_search(starts: Sequence[Mapping[str, float]], space: DesignSpace, score: Callable[..., Score], *,
                   first_step: int = 4, max_evaluations: int = 2000, target: float | None = None,
                   progress: Callable[[int, list[Track]], None] | None = None) -> tuple[list[Track], int, str]:
    """Pattern search from every start at once (see the module docstring). Ends when every track
    has stalled, when ``max_evaluations`` scored points are spent, or (``target``) when a track's
    score reaches it; returns the tracks, the evaluations spent and why it ended
    ("stalled", "evaluation cap", "target")."""
    pts = [space.round(p) for p in starts]
    s = score(pts)
    tracks = [Track(dict(p), float(s.score[k]), float(s.drawing[k]), float(s.passing[k]), first_step,
                    hints=_hints(s, k)) for k, p in enumerate(pts)]
    spent, it = len(pts), 0
    while True:
        if target is not None and any(t.score >= target for t in tracks):
            return tracks, spent, "target"
        live = [t for t in tracks if not t.stalled]
        if not live:
            return tracks, spent, "stalled"
        cand = []  # (track, point): its coordinate neighbours, pattern and centring moves, all tracks in one batch
        for t in live:
            mine = neighbours(space, t.point, t.step)
            p = pattern_point(space, t.point, t.last)
            for q in ([p] if p is not None else []) + t.hints:
                if q not in mine and q != t.point:
                    mine.append(q)
            cand += [(t, q) for q in mine]
        if spent + len(cand) > max_evaluations:
            return tracks, spent, "evaluation cap"
        s = score([q for _, q in cand])
        spent += len(cand)
        it += 1
        scored = [(t, q, float(s.score[k]), float(s.passing[k]), float(s.drawing[k]), _hints(s, k))
                  for k, (t, q) in enumerate(cand)]
        second = []  # the combined descent step of each track, one more batch
        for t in live:
            gains = [(q, sc - t.score) for tt, q, sc, *_ in scored if tt is t and sc > t.score + MIN_GAIN]
            c = combined_point(space, t.point, gains)
            if c is not None:
                second.append((t, c))
        if second and spent + len(second) <= max_evaluations:
            s2 = score([q for _, q in second])
            spent += len(second)
            scored += [(t, q, float(s2.score[k]), float(s2.passing[k]), float(s2.drawing[k]), _hints(s2, k))
                       for k, (t, q) in enumerate(second)]
        for t in live:
            mine = [r for r in scored if r[0] is t]
            best = max(mine, key=lambda r: (r[2], r[3], r[4])) if mine else None
            if best is not None and best[2] > t.score + MIN_GAIN:
                t.last = _changed(t.point, best[1])
                t.point, t.score, t.passing, t.drawing, t.hints = dict(best[1]), best[2], best[3], best[4], best[5]
                t.moves += 1
                continue
            t.last = None
            if t.step > 1:
                t.step //= 2
            else:
                t.stalled = True
        if progress is not None:
            progress(it, tracks)


__all__ = ["DRAWING_RULES", "SCORE_KINDS", "TAIL_WEIGHT", "RobustScore", "Score", "Track", "bandwidth",
           "binding_parameters", "centring_points", "centring_shift", "combined_point", "copy_deviations",
           "copy_margins", "neighbours", "pattern_point", "pattern_search", "requirement_margins",
           "smoothed_pass", "smoothed_yield", "tail_mean", "used_parameters"]

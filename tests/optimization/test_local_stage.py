"""The local stage (:func:`workbench.studies.optimize.adaptive.run_local`) on a synthetic problem
whose optimum is known: a workshop makes ``d0`` with a normal deviation, and a copy passes when
its ``d0`` lies within a window around 0.62 mm. The stage's smoothed yield on common copies climbs
from far outside (no copy passing) to the window's centre, the only drawing that signs off; with a
window narrower than the tolerance no drawing signs off and the rounds end at the cap, the closest
approach still the centre. The smoothed yield, the centring step and the tail mean are checked on
their own."""

from types import SimpleNamespace

import numpy as np
import optuna
import pytest
from scipy.stats import norm, qmc

from workbench.damper import reference_design
from workbench.optimization import DesignSpace, Values, Variable
from workbench.optimization.refine import Score, Track, centring_shift, smoothed_yield, tail_mean
from workbench.optimization.tolerances import NOT_SIGNED, SIGNED
from workbench.studies.optimize.adaptive import RECORD_ATTR, STOP_CAP, STOP_SIGNED, polish, run_local
from workbench.studies.optimize.schema import LocalSpec

CENTRE = 0.62e-3     # [m] the middle of the d0 window every copy must meet
SIGMA = 0.02e-3 / 3  # [m] the workshop's d0 deviation (normal, +-0.02 mm at 3 sigma)


def space():
    return DesignSpace(reference_design(), [
        Variable("d0", Values(low=0.4e-3, high=1.0e-3, step=0.01e-3)),
        Variable("inlet_count", Values(low=3, high=4, integer=True)),
        Variable("inlet_first", Values(low=-2e-3, high=14e-3, step=1e-4)),
        Variable("inlet_gap", Values(low=0.5e-3, high=5e-3, step=1e-4), each=True),
        Variable("inlet_diameter", Values(low=0.5e-3, high=1.6e-3, step=0.05e-3), each=True),
    ])


class WindowScore:
    """The smoothed yield of ``copies`` common copies of each drawing (Sobol' normal deviations of
    d0), a copy's margin ``(window - |d0 - CENTRE|) / window``, plus 0.05 times the copies' mean
    shortfall (a guide where none passes); proposes no centring moves."""

    def __init__(self, window: float, copies: int):
        self.window, self.copies, self.evaluations = window, copies, 0
        self.dev = SIGMA * norm.ppf(qmc.Sobol(1, scramble=True, seed=5).random(copies)[:, 0])

    def __call__(self, points):
        self.evaluations += len(points)
        d0 = np.array([p["d0"] for p in points])[:, None] + self.dev[None, :]
        margin = (self.window - np.abs(d0 - CENTRE)) / self.window
        score = smoothed_yield(margin) + 0.05 * np.minimum(margin, 0.0).mean(axis=1)
        return Score(score, np.array([(self.window - abs(p["d0"] - CENTRE)) / self.window for p in points]),
                     (margin >= 0).mean(axis=1))


def exact_yield(d0: float, window: float) -> float:
    return float(norm.cdf((window - (d0 - CENTRE)) / SIGMA) - norm.cdf((-window - (d0 - CENTRE)) / SIGMA))


def finalist_for(window: float):
    """The sign-off on the exact yield (no sampling): signed at >= 95 %."""
    def finalist(problem, tracks):
        k = int(np.argmax([t.score for t in tracks]))
        y = exact_yield(tracks[k].point["d0"], window)
        return k, {"decision": SIGNED if y >= 0.95 else NOT_SIGNED, "yield": y, "yield_low": y,
                   "yield_high": y, "samples": 4096}
    return finalist


class Search:
    """The parts of a BatchSearch the local stage uses: an in-memory study of given trials."""

    def __init__(self, sp, points):
        self.space = sp
        self.persistent = optuna.create_study()
        self.added = []
        for i, p in enumerate(points):
            self.persistent.add_trial(optuna.trial.create_trial(
                params=p, distributions=sp.distributions(), value=float(i),
                user_attrs={"margin:ext": -0.1 * (i + 1)}))

    def add_points(self, points, origin, attrs=None):
        self.added += list(points)

    def run(self, *args, **kwargs):
        raise AssertionError("no sampler trials are asked for (extend_trials is 0)")

    def sync(self):
        return 0


def starts(sp):
    """Trials of distinct families (their first holes 4 mm apart), d0 far below the window."""
    out = []
    for first in (0.0, 4.0e-3, 8.0e-3, 12.0e-3):
        p = {name: vals.lowest for name, vals in sp.parameters().items()}
        p.update({"d0": 0.50e-3, "inlet_count": 3.0, "inlet_first": first})
        out.append(sp.round(p))
    return out


def problem(sp, **local):
    spec = LocalSpec(enabled=True, incumbents=1, copies=32, first_step=4, max_evaluations=400, **local)
    tol = SimpleNamespace(signoff_yield=0.95, min_yield=None, seed=1)
    return SimpleNamespace(config=SimpleNamespace(search=SimpleNamespace(local=spec), tolerances=tol), space=sp)


def test_the_local_stage_climbs_to_the_window_centre_and_signs_it_off():
    sp = space()
    window = 3 * SIGMA  # exact yield 99.7 % at the centre, 93 % one reamer step (1.5 sigma) off it
    search = Search(sp, starts(sp))
    pb = problem(sp, polish_copies=128, polish_evaluations=60)
    rec = run_local(pb, search, 10, scores=(WindowScore(window, 32), WindowScore(window, 128)),
                    finalist=finalist_for(window))
    assert rec["stop"] == STOP_SIGNED and len(rec["rounds"]) == 1
    assert rec["rounds"][0]["decision"] == SIGNED and rec["rounds"][0]["yield"] > 0.99
    assert rec["rounds"][0]["polished"] == 0  # signed off: no polish
    assert search.added[0]["d0"] == pytest.approx(CENTRE, abs=1e-12)
    assert search.persistent.user_attrs[RECORD_ATTR]["stop"] == STOP_SIGNED
    # a rerun of the finished stage repeats nothing
    again = run_local(pb, search, 10, scores=(WindowScore(window, 32), None), finalist=finalist_for(window))
    assert again == search.persistent.user_attrs[RECORD_ATTR] and len(search.added) == 1


def test_an_unreachable_window_ends_at_the_cap_with_the_centre_as_closest_approach():
    sp = space()
    window = SIGMA  # at most 68 % of the copies inside, wherever d0 is drawn
    search = Search(sp, starts(sp))
    rec = run_local(problem(sp, max_rounds=2, polish_copies=0), search, 10,
                    scores=(WindowScore(window, 32), None), finalist=finalist_for(window))
    assert rec["stop"] == STOP_CAP and [r["round"] for r in rec["rounds"]] == [1, 2]
    assert all(r["decision"] == NOT_SIGNED and r["yield"] < 0.69 for r in rec["rounds"])
    # each round restarted from another family, and each climbed to the centre
    assert len({p["inlet_first"] for p in search.added}) == 2
    assert all(p["d0"] == pytest.approx(CENTRE, abs=1e-12) for p in search.added)


def test_the_smoothed_yield_counts_passing_copies_where_the_tail_mean_sees_the_worst():
    # a: 30 of 32 copies pass, two fail far out; b: 16 pass, none far out
    a = np.r_[np.linspace(0.1, 0.3, 30), -1.0, -1.0][None, :]
    b = np.r_[np.linspace(0.1, 0.3, 16), np.linspace(-0.06, -0.04, 16)][None, :]
    assert smoothed_yield(a)[0] > 0.9 > smoothed_yield(b)[0] > 0.4
    assert tail_mean(a, 0.05)[0] < tail_mean(b, 0.05)[0]  # the tail mean prefers b
    assert smoothed_yield(np.full((1, 8), 0.5))[0] == pytest.approx(1.0)


def test_the_centring_step_points_towards_the_passing_copies():
    dev = np.linspace(-1.0, 1.0, 64)[:, None]
    worst = np.where(dev[:, 0] < 0.3, 0.1, -0.1)[None, :]  # the copies above +0.3 fail
    shift = centring_shift(dev, worst)
    assert shift[0, 0] < 0.0
    assert centring_shift(dev, np.full((1, 64), -5.0))[0, 0] == 0.0  # none near passing: no step


def test_the_polish_moves_the_best_drawing_near_the_sign_off_to_the_centre():
    sp = space()
    window = 3 * SIGMA
    p = sp.round({**starts(sp)[0], "d0": CENTRE + 0.01e-3})  # one reamer step off: exact yield 93 %
    far = sp.round({**starts(sp)[1], "d0": 0.5e-3})          # no copy inside: not polished
    fine = WindowScore(window, 128)
    s = fine([p, far])
    tracks = [Track(dict(q), float(s.score[k]), float(s.drawing[k]), float(s.passing[k]), 1, stalled=True)
              for k, q in enumerate([p, far])]
    scored, moved = polish(problem(sp), tracks, fine, 100)
    assert 0 < scored <= 100 and moved == [tracks[0]]
    assert tracks[0].point["d0"] == pytest.approx(CENTRE, abs=1e-12) and tracks[0].passing > 0.98
    assert tracks[1].point["d0"] == 0.5e-3

"""The local stage's pattern search (:mod:`workbench.optimization.refine`) on a score that is cheap
to compute: it climbs to the grid optimum of a concave score, moving many parameters per step,
stops when it stalls (saying so) or at its evaluation cap, and the binding parameters are those at
an end of their range."""

import re

import numpy as np
import pytest

from workbench.damper import reference_design
from workbench.optimization import DesignSpace, Values, Variable
from workbench.optimization.refine import (
    Score,
    binding_parameters,
    combined_point,
    neighbours,
    pattern_search,
    used_parameters,
)


def space():
    return DesignSpace(reference_design(), [
        Variable("d0", Values(low=0.4e-3, high=1.0e-3, step=0.01e-3)),
        Variable("inlet_count", Values(low=3, high=5, integer=True)),
        Variable("inlet_first", Values(low=-2e-3, high=14e-3, step=1e-4)),
        Variable("inlet_gap", Values(low=0.5e-3, high=5e-3, step=1e-4), each=True),
        Variable("inlet_diameter", Values(low=0.5e-3, high=1.6e-3, step=0.05e-3), each=True),
    ])


BEST = {"d0": 0.62e-3, "inlet_first": 3.0e-3, "inlet_gap": 2.0e-3, "inlet_diameter": 1.0e-3, "inlet_count": 4.0}


def concave(points):
    """A score with its maximum at BEST (every gap and diameter of the holes in use), -(distance in grid steps)^2."""
    steps = {"d0": 0.01e-3, "inlet_first": 1e-4, "inlet_gap": 1e-4, "inlet_diameter": 0.05e-3, "inlet_count": 1.0}
    out = []
    for p in points:
        d = 0.0
        for k, v in p.items():
            each = re.fullmatch(r"(inlet_gap|inlet_diameter)_(\d+)", k)
            base = each.group(1) if each else k
            if each and int(each.group(2)) >= int(p["inlet_count"]):
                continue
            d += ((v - BEST[base]) / steps[base]) ** 2
        out.append(-d)
    s = np.array(out)
    return Score(s, s, (s >= 0).astype(float))


def start():
    sp = space()
    p = sp.round({name: vals.lowest for name, vals in sp.parameters().items()})
    # the holes not yet in use already at their best values: adding one is then a gain on the grid
    p.update({"d0": 0.55e-3, "inlet_count": 3.0, "inlet_first": 2.6e-3, "inlet_gap_3": 2.0e-3,
              "inlet_diameter_3": 1.0e-3})
    return sp, sp.round(p)


def test_the_pattern_search_reaches_the_grid_optimum_and_stalls_there():
    sp, p = start()
    tracks, spent, ended = pattern_search([p], sp, concave, first_step=4, max_evaluations=5000)
    assert ended == "stalled"
    t = tracks[0]
    assert t.score == pytest.approx(0.0, abs=1e-9)
    assert t.point["inlet_count"] == 4 and t.point["d0"] == pytest.approx(0.62e-3, abs=1e-12)
    # the combined step moves many parameters at once: far fewer evaluations than one parameter a step
    assert spent < 1200


def test_the_evaluation_cap_ends_a_search_and_says_so():
    sp, p = start()
    tracks, spent, ended = pattern_search([p, p], sp, concave, max_evaluations=40)
    assert ended == "evaluation cap" and spent <= 40
    assert tracks[0].score < 0.0


def test_neighbours_move_one_used_parameter_and_the_combined_step_joins_the_gains():
    sp, p = start()
    used = used_parameters(sp, p)
    assert "inlet_gap_3" not in used and "inlet_gap_2" in used  # three holes: the gaps to holes 1 and 2
    nb = neighbours(sp, p, 2)
    assert all(sum(q[k] != p[k] for k in p) == 1 for q in nb)
    gains = [(q, 1.0) for q in nb if q["d0"] > p["d0"] or q["inlet_first"] > p["inlet_first"]]
    c = combined_point(sp, p, gains)
    assert c["d0"] > p["d0"] and c["inlet_first"] > p["inlet_first"]


def test_binding_parameters_are_those_at_an_end_of_their_range():
    sp, p = start()
    bound = {n: side for n, side, _ in binding_parameters(sp, p)}
    assert bound["inlet_count"] == "low" and bound["inlet_gap_1"] == "low"
    assert "d0" not in bound and "inlet_gap_4" not in bound  # inside its range; not in use

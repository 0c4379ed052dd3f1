"""Signed-off proposals of the shipped redesign (``tests/optimization/data/j6h36_redesign/P*.yaml``:
design files that ``workbench run studies/j6h36_redesign.yaml`` wrote and that met the sign-off; P1
and P2 are trials 1000 and 1001 of its run, the drawings of its local stage's first round after
1,000 sampler trials, signed at 99.0 and 98.6 % on 512 copies; copy a run's designs here again
when the study or the model changes) against the shipped study's
requirements at the proposals' full resolution, the touchdown limit included: each meets every
envelope, constraint and the sign-off yield, putting any changed group back to the baseline breaks
one, and the proposals are pairwise of different families. (A run that does not sign off says how
close it came instead: tests/optimization/test_closest_approach.py.)"""

from pathlib import Path

import numpy as np
import pytest

from workbench.damper import load_design
from workbench.optimization import stack_designs
from workbench.optimization.simplify import FAMILY_DISTANCE, changed_groups, designs_of, family_distance, revert
from workbench.studies import load_study
from workbench.studies.optimize import Problem
from workbench.studies.optimize.selection import requirement_check

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = ROOT / "studies" / "j6h36_redesign.yaml"
PROPOSALS = sorted((Path(__file__).parent / "data" / "j6h36_redesign").glob("P*.yaml"))


@pytest.fixture(scope="module")
def problem():
    _, config = load_study(SHIPPED)
    return Problem(config, SHIPPED)


def test_the_shipped_proposals_are_on_file():
    assert PROPOSALS, "copy reports/j6h36_redesign/designs/P*.yaml into tests/optimization/data/j6h36_redesign/"


@pytest.mark.parametrize("path", PROPOSALS, ids=[p.stem for p in PROPOSALS])
def test_a_shipped_proposal_is_minimal_at_full_resolution(problem, path):
    design = load_design(path)
    check = requirement_check(problem, problem.config.tolerances.proposal_samples)
    assert check(design) == [[]]  # every envelope, constraint and the sign-off yield, as drawn
    scalars = [n for n in problem.space.variables if n in problem.baseline.params]
    groups = changed_groups(design, problem.baseline, scalars=scalars)
    assert groups, "a proposal that changes nothing"
    fails = check(designs_of([revert(design, problem.baseline, g) for g in groups], problem.baseline))
    broken = {g.key: f for g, f in zip(groups, fails)}
    assert all(broken.values()), f"a change that buys nothing: {[k for k, f in broken.items() if not f]}"


def test_the_shipped_proposals_are_of_different_families():
    designs = [load_design(p) for p in PROPOSALS]
    dist = family_distance(stack_designs(designs))
    off = dist[~np.eye(len(designs), dtype=bool)]
    assert (off >= FAMILY_DISTANCE).all()

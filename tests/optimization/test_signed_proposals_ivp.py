"""Every proposal the shipped redesign signs off (``tests/optimization/data/j6h36_redesign/P*.yaml``,
the design files of a run whose summary signed them) meets each of its target envelopes at its
drawing values under every robust condition of the study, integrated by ``scipy.integrate.solve_ivp``
(:func:`workbench.damper.reference_ivp.simulate_ivp`: the single-pressure ODE of eqs. 3-4, 8, 10-18,
one design at a time, independent of the vectorised kernels that the search and the sign-off use).
One case per proposal and condition (one integration each: the envelopes share the excitation)."""

import types
from pathlib import Path

import pytest
import yaml

from workbench.damper import load_design
from workbench.damper.metrics import envelope_margin, envelope_violation
from workbench.damper.reference_ivp import simulate_ivp
from workbench.studies import load_study
from workbench.studies.optimize import Problem

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = ROOT / "studies" / "j6h36_redesign.yaml"
PROPOSALS = sorted((Path(__file__).parent / "data" / "j6h36_redesign").glob("P*.yaml"))
CONDITIONS = range(len(yaml.safe_load(SHIPPED.read_text())["robust"]["conditions"]))
# rtol 1e-4, atol 100 Pa: the margins agree with rtol 1e-6, atol 10 Pa to 1e-4 of the band width
# (measured on P1 at 20 degC: 0.07562 against 0.07568), at half the integration time
RTOL, ATOL_PA = 1.0e-4, 100.0


@pytest.fixture(scope="module")
def problem():
    _, config = load_study(SHIPPED)
    return Problem(config, SHIPPED)


def test_the_signed_proposals_are_on_file():
    assert PROPOSALS


@pytest.mark.parametrize("condition", CONDITIONS)
@pytest.mark.parametrize("path", PROPOSALS, ids=[p.stem for p in PROPOSALS])
def test_a_signed_proposal_meets_its_envelopes_on_an_independent_integrator(problem, path, condition):
    tolerance = problem.config.proposals.violation_tolerance_N  # the sign-off's: RMS force outside [N]
    design = problem.expand(load_design(path))[condition]        # the drawing under this robust condition
    loops = {}
    for target in problem.envelopes:
        ex = problem.excitations[target.excitation]
        if target.excitation not in loops:
            _, force, sol = simulate_ivp(design, ex, rtol=RTOL, atol=ATOL_PA)
            assert sol.success, sol.message
            loops[target.excitation] = types.SimpleNamespace(excitation=ex, force=force[None, :])
        res = loops[target.excitation]
        violation = float(envelope_violation(res, target.envelope)[0])
        margin = float(envelope_margin(res, target.envelope)[0])
        assert violation <= tolerance, (f"{path.stem} under {problem.evaluator.conditions[condition]}: "
                                        f"{violation:.1f} N outside {target.name} (margin {margin:+.4f})")

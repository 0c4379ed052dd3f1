"""The summary box of a redesign that does not sign off states its closest approach (worst room to
each limit P1 misses, its yield with the interval and the sequential decision) and what would get
there; a signed one gives the release steps. Built from a small sign-off table, without a search."""

import types

import numpy as np
import pandas as pd

from workbench.optimization.tolerances import NOT_SIGNED, SIGNED, UNDECIDED
from workbench.studies.optimize.criteria import YIELD_CRITERION
from workbench.studies.optimize.summary import signed_off, summary


def _result(violation_p1: float, yield_row: dict, binding=()):
    crit = pd.DataFrame([
        {"criterion": "envelope extension_v010 violation (T=20)", "unit": "N", "better": "lower",
         "limit_min": np.nan, "limit_max": 1.0, "abs_tol": 1.0, "baseline": 3977.0, "P1": violation_p1},
        {"criterion": "compression plateau at v010 (worst condition)", "unit": "N", "better": "higher",
         "limit_min": 150.0, "limit_max": np.nan, "abs_tol": 0.0, "baseline": 297.5, "P1": 177.0},
        {"criterion": YIELD_CRITERION, "unit": "1", "better": "higher", "limit_min": 0.95, "limit_max": np.nan,
         "abs_tol": 0.0, "baseline": 0.0, "P1": yield_row["yield"]},
    ])
    yields = pd.DataFrame([{"design": "baseline", "halved": "", "samples": 512, "passed": 0, "yield": 0.0,
                            "yield_low": 0.0, "yield_high": 0.007, "decision": NOT_SIGNED},
                           {"design": "P1", "halved": "", **yield_row}])
    return types.SimpleNamespace(proposal_labels=["P1"], proposal_trials=[812], criteria=crit, yields=yields,
                                 proposals_nearest=False, baseline_name="J6H36-02-00", n_complete=1000,
                                 n_feasible=3, stop_reason="cap on restarts (search.local.max_rounds)",
                                 binding_parameters=list(binding))


def test_a_run_outside_its_envelope_states_how_close_it_came_and_what_would_get_there():
    row = {"samples": 512, "passed": 301, "yield": 301 / 512, "yield_low": 0.545, "yield_high": 0.63,
           "decision": NOT_SIGNED}
    res = _result(38.7, row, binding=[("d0", "high", 1.0e-3)])
    assert not signed_off(res)
    box = summary(res)
    assert "Closest approach (P1): envelope extension_v010 violation (T=20) 38.7 N (37.7 N outside ≤ 1 N)" \
        in box.verdict
    assert "yield 58.8 % (54.5-63.0 %, 512 copies: not signed)" in box.verdict
    assert box.next_step.startswith("Do not release P1. What would get there: a looser criterion: ")
    assert "envelope extension_v010 violation (T=20) at most 38.7 N" in box.next_step
    assert "a sign-off yield of 54.5 %" in box.next_step
    assert "cap on restarts (search.local.max_rounds)" in box.next_step
    assert "a wider range of `d0` (at its high end)" in box.next_step
    shown = {k.what: k for k in box.numbers}
    yield_number = shown[f"{YIELD_CRITERION} (P1; baseline)"]
    assert yield_number.outside and "512 copies: not signed" in yield_number.value


def test_inside_every_limit_but_undecided_at_the_cap_is_not_signed():
    row = {"samples": 4096, "passed": 3900, "yield": 3900 / 4096, "yield_low": 0.945, "yield_high": 0.958,
           "decision": UNDECIDED}
    res = _result(0.0, row)
    assert not signed_off(res)  # 95.2 % is above the target, its interval is not
    box = summary(res)
    assert "Closest approach (P1): " in box.verdict and "undecided at the cap" in box.verdict
    assert "a sign-off yield of 94.5 %" in box.next_step


def test_a_signed_proposal_gets_the_release_steps():
    row = {"samples": 512, "passed": 512, "yield": 1.0, "yield_low": 0.9926, "yield_high": 1.0, "decision": SIGNED}
    res = _result(0.0, row)
    assert signed_off(res)
    box = summary(res)
    assert "Closest approach" not in box.verdict
    assert box.next_step.startswith("Run the characteristic study on `designs/P1.yaml`")

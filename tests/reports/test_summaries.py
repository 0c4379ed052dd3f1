"""Summary boxes that hold every finding: a redesign's box names every proposal with a design file
(not P1 alone), a Sobol' box every probability of breaking a limit the report computes. Built from
small results, without a search or a Sobol' run."""

from __future__ import annotations

import types

import numpy as np
import pandas as pd

from workbench.optimization.tolerances import NOT_SIGNED, SIGNED
from workbench.studies.optimize.criteria import YIELD_CRITERION
from workbench.studies.optimize.summary import signed_off, summary


def _redesign(p2_plateau: float, p2_decision: str = SIGNED, files=("P1", "P2")):
    crit = pd.DataFrame([
        {"criterion": "envelope extension_v010 violation (T=20)", "unit": "N", "better": "lower",
         "limit_min": np.nan, "limit_max": 1.0, "abs_tol": 1.0, "baseline": 3977.0, "P1": 0.0, "P2": 0.0},
        {"criterion": "compression plateau at v010 (worst condition)", "unit": "N", "better": "higher",
         "limit_min": 150.0, "limit_max": np.nan, "abs_tol": 0.0, "baseline": 297.5, "P1": 177.0, "P2": p2_plateau},
        {"criterion": YIELD_CRITERION, "unit": "1", "better": "higher", "limit_min": 0.95, "limit_max": np.nan,
         "abs_tol": 0.0, "baseline": 0.0, "P1": 1.0, "P2": 0.99},
    ])
    row = {"halved": "", "samples": 512, "passed": 512, "yield": 1.0, "yield_low": 0.9926, "yield_high": 1.0}
    yields = pd.DataFrame([{"design": "baseline", **row, "passed": 0, "yield": 0.0, "yield_low": 0.0,
                            "yield_high": 0.007, "decision": NOT_SIGNED},
                           {"design": "P1", **row, "decision": SIGNED},
                           {"design": "P2", **row, "yield": 0.99, "yield_low": 0.975, "decision": p2_decision}])
    return types.SimpleNamespace(proposal_labels=["P1", "P2"], proposal_trials=[812, 1290], criteria=crit,
                                 yields=yields, proposals_nearest=False, baseline_name="J6H36-02-00",
                                 n_complete=1000, n_feasible=3, stop_reason="the trial budget",
                                 binding_parameters=[], design_files={f: {} for f in files})


def test_the_redesign_box_names_every_proposal_with_a_design_file():
    res = _redesign(181.0)
    assert signed_off(res) and signed_off(res, "P2")
    box = summary(res)
    assert "P2 signs off too." in box.verdict
    p2 = [k for k in box.numbers if "`designs/P2.yaml`" in k.what]
    assert len(p2) == 1 and p2[0].value.startswith("P2 (trial 1290): signed off, yield 99 %") and not p2[0].outside
    assert "`designs/P1.yaml` and `designs/P2.yaml`" in box.next_step


def test_a_proposal_that_misses_a_limit_is_named_as_such():
    res = _redesign(120.0, NOT_SIGNED)
    box = summary(res)
    assert "P2 signs" not in box.verdict  # only a proposal that signs off is a verdict of its own
    p2 = next(k for k in box.numbers if "`designs/P2.yaml`" in k.what)
    assert p2.outside and p2.value.startswith("P2 (trial 1290): not signed off, 1 limit(s) missed")
    assert "P2" not in box.next_step.split("`designs/P1.yaml`")[1]  # only what signs off is released
    assert any(t.startswith("P2 is outside the study's limit on compression plateau") for t in box.outside)


def test_without_a_design_file_a_proposal_is_not_in_the_box():
    box = summary(_redesign(181.0, files=("P1",)))
    assert not [k for k in box.numbers if "P2" in k.what + k.value] and "P2" not in box.verdict


def _sobol(outside: int):
    out = types.SimpleNamespace(column="envelope_violation@v010", envelope="target", excitation="v010",
                                unit="N", metric="envelope_violation")
    peak = types.SimpleNamespace(column="peak_extension_force@v010", envelope=None, excitation="v010", unit="N",
                                 metric="peak_extension_force")
    lim = types.SimpleNamespace(output="peak_extension_force@v010", low=None, high=38e3)
    probs = pd.DataFrame([{"output": lim.output, "broken": 3, "valid": 128, "probability": 3 / 128,
                           "ci_low": 0.008, "ci_high": 0.0666}])
    idx = pd.DataFrame([{"output": "peak_extension_force@v010", "parameter": "Cd1", "ST": 0.9, "ST_conf": 0.05}])
    method = types.SimpleNamespace(conf_level=0.95, wide_interval=0.3)
    return types.SimpleNamespace(
        plan=types.SimpleNamespace(limits=[lim], outputs=[peak, out], units={lim.output: "N", out.column: "N"}),
        limit_probabilities=probs, config=types.SimpleNamespace(method=method), method="sobol",
        nominal={lim.output: 31.6e3, out.column: 0.0}, envelope_exceedances={out.column: (outside, 128)},
        analysis=types.SimpleNamespace(indices=idx, warnings=[], N=64), not_converged={}, designs=1216)


def test_the_sobol_box_holds_the_probability_of_leaving_the_envelope():
    from workbench.studies.sensitivity.summary import envelope_table
    from workbench.studies.sensitivity.summary import summary as sobol_summary

    res = _sobol(20)
    box = sobol_summary(res)
    env = [k for k in box.numbers if "target envelope `target`" in k.what]
    assert len(env) == 1 and env[0].outside
    table = envelope_table(res)  # the report's envelope_exceedance table: the box's numbers come from it
    assert table["outside"].tolist() == [20] and table["probability"].iloc[0] == 20 / 128
    assert env[0].value.startswith("15.6 % (95 % interval ")
    lo, hi = table["ci_low"].iloc[0], table["ci_high"].iloc[0]
    assert f"{100 * lo:.3g}–{100 * hi:.3g} %" in env[0].value
    assert any("20 of 128 samples leave the target envelope `target`" in t for t in box.outside)
    # the limits' probabilities stay: every probability of breaking a limit is in the box
    assert any("`peak_extension_force@v010`" in k.what for k in box.numbers)
    inside = sobol_summary(_sobol(0))
    assert not next(k for k in inside.numbers if "target envelope" in k.what).outside

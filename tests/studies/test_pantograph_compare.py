"""The pantograph_compare kind's claim logic on tables whose answer is known."""

import pandas as pd
import pytest

from workbench.studies.pantograph_compare.claims import lowering_claim, operation_claim, raising_claim
from workbench.studies.pantograph_compare.schema import CLAIM_THRESHOLDS as TH


def _speeds(rows):
    return pd.DataFrame([{"speed_km_h": v, "damper": k, "std_N": s, "in_band_percent": b, "actual_max_N": m}
                         for v, k, s, b, m in rows])


def test_operation_claim_needs_a_clear_improvement_at_every_speed():
    better = [(250, "linear", 30.0, 80.0, 200.0), (250, "nonlinear", 25.0, 85.0, 180.0),
              (300, "linear", 40.0, 75.0, 250.0), (300, "nonlinear", 35.0, 80.0, 220.0)]
    c = operation_claim(_speeds(better), TH)
    assert c["verdict"] == "reproduced" and c["criteria_met"] == c["criteria_total"] == 6
    assert c["std_ratio@300"] == pytest.approx(35.0 / 40.0)
    # near parity (1 % lower std, +0.5 points, 1 % lower peak) is not "better contact quality"
    parity = [(300, "linear", 40.0, 75.0, 250.0), (300, "nonlinear", 39.6, 75.5, 247.5)]
    assert operation_claim(_speeds(parity), TH)["verdict"] == "not reproduced"
    # better at one speed only: partly (all three criteria there)
    mixed = better[:2] + [(300, "linear", 40.0, 75.0, 250.0), (300, "nonlinear", 45.0, 70.0, 260.0)]
    c = operation_claim(_speeds(mixed), TH)
    assert c["verdict"] == "partly" and c["criteria_met"] == 3


def test_raising_and_lowering_claims():
    lin = pd.Series({"impact_force_N": 100.0, "time_to_contact_s": 6.0, "settle_time_s": 9.0, "lowering_time_s": 3.0})
    soft = lin.copy()
    soft[["impact_force_N", "time_to_contact_s"]] = [80.0, 6.3]
    assert raising_claim(lin, soft, TH)["verdict"] == "reproduced"
    hard = soft.copy()
    hard["impact_force_N"] = 95.0
    assert raising_claim(lin, hard, TH)["verdict"] == "partly"  # not softer, but not longer either
    unsettled = soft.copy()
    unsettled["settle_time_s"] = float("nan")  # never settled: the time criterion fails
    assert raising_claim(lin, unsettled, TH)["verdict"] == "partly"
    half = lin.copy()
    half["lowering_time_s"] = 1.5
    assert lowering_claim(lin, half, TH)["verdict"] == "reproduced"
    half["lowering_time_s"] = 2.7
    assert lowering_claim(lin, half, TH)["verdict"] == "partly"
    half["lowering_time_s"] = 3.1
    assert lowering_claim(lin, half, TH)["verdict"] == "not reproduced"


def test_one_criterion_by_a_margin_is_not_better_contact_quality():
    rows = [(250, "linear", 30.0, 80.0, 200.0), (250, "nonlinear", 33.0, 74.0, 210.0),
            (300, "linear", 40.0, 72.0, 250.0), (300, "nonlinear", 42.0, 73.5, 260.0)]
    c = operation_claim(_speeds(rows), TH)
    assert c["criteria_met"] == 1 and c["verdict"] == "not reproduced"


@pytest.mark.slow
def test_operation_passages_on_worker_processes_equal_the_same_runs_in_process():
    """The FE operation runs on spawned workers (built there from the study file) give the same
    figures as in the parent, and a warning a worker gave is given again in the parent."""
    import importlib
    import warnings
    from pathlib import Path

    import numpy as np
    import yaml

    from workbench.studies.pantograph_compare.schema import Config

    run = importlib.import_module("workbench.studies.pantograph_compare.run")
    path = Path(__file__).parents[2] / "studies" / "pantograph_compare.yaml"
    raw = yaml.safe_load(path.read_text())
    raw["operation"].update(n_spans=3, skip_spans=1)
    config = Config.model_validate(raw)
    keys = [("linear", 300.0), ("nonlinear", 450.0)]  # 450 km/h: past the line's design speed, it warns
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        parallel = run._parallel_passages(config, path, "catenary", keys, 2)
    assert any("wave speed" in str(w.message) for w in caught)
    params, dampers = config.pantograph.build(path, config.installation), run._dampers(config, path)
    for k, v in keys:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the 450 km/h warning, checked above
            alone = run._operation_run(dampers[k], params, config.operation, config.operation.catenary, v)
        np.testing.assert_array_equal(parallel[(k, v)].contact_force, alone.contact_force)

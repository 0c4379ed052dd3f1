"""The en50318_validation study end to end on a short line (fast), and its study-file checks."""

from __future__ import annotations

import pandas as pd
import pytest

from workbench.errors import StudyFileError
from workbench.studies import load_study, run_study

SHORT = """\
kind: en50318_validation
name: short
catenaries:
  - parameter_set: en50318
    speeds_kmh: [250]
    n_spans: 4
  - parameter_set: benchmark2015
    speeds_kmh: [275]
    n_spans: 4
element_size_m: 0.5
time_step_s: 0.001
sensitivity: [uplift_mid_range]
"""


def test_study_writes_the_validation_table_figures_and_report(tmp_path):
    study = tmp_path / "short.yaml"
    study.write_text(SHORT)
    out = run_study(study, tmp_path / "out")
    table = pd.read_csv(out / "en50318_validation.csv")
    assert list(table["quantity"]) == [
        "mean_N", "std_N", "statistical_max_N", "statistical_min_N", "actual_max_N", "actual_min_N",
        "max_support_uplift_mm", "loss_of_contact_percent",
    ]
    assert {"value", "low", "high", "pass", "explanation", "value_uplift_115N"} <= set(table.columns)
    assert table.loc[~table["pass"], "explanation"].str.len().min() > 0  # every failure is explained
    for name in ("en50318_contact_force.png", "en50318_support_uplift.png", "benchmark2015_contact_force.png",
                 "benchmark2015_statistics.csv", "report.md", "report.html", "runs.csv"):
        assert (out / name).exists(), name
    report = (out / "report.md").read_text()
    assert "result bands are not in hand" in report and "[?]" in report


def test_study_file_errors_name_the_key(tmp_path):
    study = tmp_path / "bad.yaml"
    study.write_text(SHORT.replace("parameter_set: benchmark2015", "parameter_set: benchmark2105"))
    with pytest.raises(StudyFileError, match=r"catenaries\[1\].parameter_set.*did you mean 'benchmark2015'"):
        load_study(study)
    study.write_text(SHORT.replace("time_step_s", "time_step"))
    with pytest.raises(StudyFileError, match="unknown key 'time_step'; did you mean 'time_step_s'"):
        load_study(study)
    study.write_text(SHORT.replace("[uplift_mid_range]", "[no_presagg]"))
    with pytest.raises(StudyFileError, match="did you mean 'no_presag'"):
        load_study(study)


def test_shipped_study_file_validates():
    from pathlib import Path

    _, config = load_study(Path(__file__).parents[2] / "studies" / "en50318_validation.yaml")
    assert config.element_size_m == 0.25 and config.time_step_s == 1e-3
    assert [c.parameter_set for c in config.catenaries] == ["en50318", "benchmark2015"]

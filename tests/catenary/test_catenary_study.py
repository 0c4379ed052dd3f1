"""The en50318_validation study end to end on a short line (fast), and its study-file checks."""

from __future__ import annotations

from pathlib import Path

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
sensitivity: [uplift_en50367, no_presag, presag_55mm, ideal_filter]
"""


@pytest.fixture(scope="module")
def short_study(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("short")
    study = tmp / "short.yaml"
    study.write_text(SHORT)
    return run_study(study, tmp / "out")


def test_study_writes_the_validation_table_figures_and_report(short_study):
    out = short_study
    table = pd.read_csv(out / "en50318_validation.csv")
    assert list(table["quantity"]) == [
        "mean_N", "std_N", "statistical_max_N", "statistical_min_N", "actual_max_N", "actual_min_N",
        "max_support_uplift_mm", "loss_of_contact_percent",
    ]
    assert {"value", "low", "high", "pass", "deviation", "explanation"} <= set(table.columns)
    inside = (table["value"] >= table["low"]) & (table["value"] <= table["high"])
    assert (table["pass"] == inside).all()
    assert table.loc[~table["pass"], "explanation"].str.len().min() > 0  # every failure is explained
    for name in ("en50318_contact_force.png", "en50318_support_uplift.png", "en50318_sensitivity.png",
                 "benchmark2015_contact_force.png", "benchmark2015_statistics.csv", "report.md", "report.html",
                 "runs.csv"):
        assert (out / name).exists(), name
    report = (out / "report.md").read_text()
    assert "result bands are not in hand" in report and "[?]" in report
    assert "/work/" not in report and "/tmp/" not in report  # sources named by repository path


def test_sensitivity_rows_differ_from_the_adopted_run_by_what_they_change(short_study):
    """The batched EN 50367 uplift moves the mean by about its extra force; the pre-sag moves sigma;
    the ideal filter leaves the mean and the uplift alone; a case equal to the adopted inputs is not run."""
    from workbench.catenary import en50367_ac_mean_force

    sens = pd.read_csv(short_study / "en50318_sensitivity.csv").set_index("case")
    change = pd.read_csv(short_study / "en50318_sensitivity_change.csv").set_index("case")
    assert list(sens.index) == ["adopted", "uplift_en50367", "presag_55mm", "ideal_filter"]  # no_presag: adopted
    extra = float(en50367_ac_mean_force(250.0)) - sens.loc["adopted", "uplift_force_N"]
    assert change.loc["uplift_en50367", "mean_N"] == pytest.approx(extra, rel=0.1)  # frame spring takes a little
    assert abs(change.loc["presag_55mm", "std_N"]) > 1.0
    assert change.loc["ideal_filter", "mean_N"] == pytest.approx(0.0, abs=0.1)
    assert change.loc["ideal_filter", "max_support_uplift_mm"] == 0.0  # the uplift is not filtered
    for q in ("mean_N", "std_N", "max_support_uplift_mm"):
        assert change.loc["presag_55mm", q] == pytest.approx(sens.loc["presag_55mm", q] - sens.loc["adopted", q])
    report = (short_study / "report.md").read_text()
    assert "equal to the adopted inputs, so not run: `no_presag`" in report


def test_report_words_follow_the_parameter_file(tmp_path, monkeypatch):
    """The adopted uplift is said as the parameter file has it: a constant force, or the EN 50367 law."""
    from workbench.studies.en50318_validation.report import _adopted_inputs
    from workbench.studies.en50318_validation.result import CatenaryOutcome

    fields = {f: None for f in CatenaryOutcome.__dataclass_fields__}
    prov = pd.DataFrame({"key": ["pantograph.uplift"], "mark": ["[?]"], "value": ["x"], "unit": ["N"], "note": [""]})
    base = dict(fields, speeds_kmh=(250.0, 300.0), presag_mid_span_m=0.055, steady_arms_hold_design_height=False,
                support_dip_m=0.008, parameters=prov)
    law = CatenaryOutcome(**dict(base, uplift_law="en50367_ac_upper", uplift_force_N={250.0: 130.625, 300.0: 157.3}))
    const = CatenaryOutcome(**dict(base, uplift_law=120.0, uplift_force_N={250.0: 120.0, 300.0: 120.0},
                                   presag_mid_span_m=0.0, steady_arms_hold_design_height=True, support_dip_m=0.0))
    assert "`en50367_ac_upper` law (130.6 N at 250 km/h / 157.3 N at 300 km/h)" in _adopted_inputs(law)
    assert "55 mm at mid-span" in _adopted_inputs(law) and "8 mm below" in _adopted_inputs(law)
    words = _adopted_inputs(const)
    assert "constant uplift of 120 N" in words and "no contact-wire pre-sag" in words and "design height" in words
    assert "EN 50367" not in words and "en50367" not in words


def test_study_file_errors_name_the_key(tmp_path):
    study = tmp_path / "bad.yaml"
    study.write_text(SHORT.replace("parameter_set: benchmark2015", "parameter_set: benchmark2105"))
    with pytest.raises(StudyFileError, match=r"catenaries\[1\].parameter_set.*did you mean 'benchmark2015'"):
        load_study(study)
    study.write_text(SHORT.replace("time_step_s", "time_step"))
    with pytest.raises(StudyFileError, match="unknown key 'time_step'; did you mean 'time_step_s'"):
        load_study(study)
    study.write_text(SHORT.replace("ideal_filter", "presag_55m"))
    with pytest.raises(StudyFileError, match="did you mean 'presag_55mm'"):
        load_study(study)


def test_shipped_and_older_study_files_validate(tmp_path):
    _, config = load_study(Path(__file__).parents[2] / "studies" / "en50318_validation.yaml")
    assert config.element_size_m == 0.25 and config.time_step_s == 1e-3
    assert [c.parameter_set for c in config.catenaries] == ["en50318", "benchmark2015"]
    # the case names of earlier versions are still accepted
    older = tmp_path / "older.yaml"
    older_cases = "[uplift_mid_range, no_presag, linear_droppers, benchmark_masses, steady_arms_hold]"
    older.write_text(SHORT.replace("[uplift_en50367, no_presag, presag_55mm, ideal_filter]", older_cases))
    load_study(older)


def test_more_central_spans_than_spans_is_refused(tmp_path):
    study = tmp_path / "bad.yaml"
    study.write_text(SHORT.replace("ideal_filter", "four_central_spans").replace("n_spans: 4", "n_spans: 3"))
    with pytest.raises(StudyFileError, match=r"catenaries\[0\].n_spans.*4 central spans"):
        load_study(study)

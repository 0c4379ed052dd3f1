"""The first study end to end: the report and its tables exist and say what the model gives."""

from pathlib import Path

import pandas as pd

from workbench.studies import run_study

ROOT = Path(__file__).resolve().parents[2]


def test_characteristic_study_writes_its_report(tmp_path):
    text = (ROOT / "studies" / "j6h36_characteristic.yaml").read_text()
    text = text.replace("samples_per_cycle: 2000", "samples_per_cycle: 800")
    text = text.replace("[0.02, 0.05, 0.1, 0.15, 0.2, 0.3]", "[0.05, 0.1]")
    study = tmp_path / "char.yaml"
    study.write_text(text)
    out = run_study(study, tmp_path / "report")
    for name in ("report.md", "report.html", "fx_loop_nominal.png", "fv_characteristic.png", "sections_dynamic.csv",
                 "loop_figures.csv", "fv_characteristic.csv", "parameters.csv", "readings_of_eq12.csv"):
        assert (out / name).exists(), name
    sections = pd.read_csv(out / "sections_dynamic.csv").set_index("section")
    # a-b low, the cushion in c-d (dynamic lag), the compression plateau low (the CSV in SI: N)
    assert sections.loc["a-b", "force_max_N"] < 1e3
    assert sections.loc["c-d", "force_max_N"] > 10 * sections.loc["a-b", "force_max_N"]
    assert sections.loc["d-e-a", "force_max_N"] < 1e3
    fv = pd.read_csv(out / "fv_characteristic.csv")
    assert fv["peak_extension_force_N"].is_monotonic_increasing
    text = (out / "report.md").read_text()
    assert "dynamic hysteresis" in text
    # the report opens with its summary box, and says the rated-pressure overshoot once in the prose
    assert text.index('<div class="summary"') < text.index("## Findings")
    over = fv["rated_pressure_ratio"] > 1.0
    if over.any():
        findings = text[text.index("## Findings"):text.index("## Outside a limit or flagged")]
        assert "Above the rated pressure" not in findings
        assert text.count("Above the rated pressure") == 2  # the summary box and the flags section


def test_same_study_gives_byte_identical_tables(tmp_path):
    text = (ROOT / "studies" / "j6h36_characteristic.yaml").read_text()
    text = text.replace("samples_per_cycle: 2000", "samples_per_cycle: 300").replace(
        "[0.02, 0.05, 0.1, 0.15, 0.2, 0.3]", "[0.1]").replace("compare_readings: true", "compare_readings: false")
    study = tmp_path / "c.yaml"
    study.write_text(text)
    a = run_study(study, tmp_path / "a")
    b = run_study(study, tmp_path / "b")
    csvs = sorted(p.name for p in a.glob("*.csv"))
    assert csvs and csvs == sorted(p.name for p in b.glob("*.csv"))
    for name in csvs:
        assert (a / name).read_bytes() == (b / name).read_bytes(), name


def test_pressures_above_the_rating_are_said_and_flagged(tmp_path):
    """The bench case reaches ~38 MPa against the assumed 25 MPa rating: the sweep table flags it and
    the report says it with the computed figure; raising the rating removes the words."""
    base = (ROOT / "studies" / "j6h36_characteristic.yaml").read_text()
    base = base.replace("samples_per_cycle: 2000", "samples_per_cycle: 600").replace(
        "[0.02, 0.05, 0.1, 0.15, 0.2, 0.3]", "[0.02, 0.1]").replace("compare_readings: true", "compare_readings: false")
    study = tmp_path / "c.yaml"
    study.write_text(base)
    out = run_study(study, tmp_path / "a")
    fv = pd.read_csv(out / "fv_characteristic.csv")
    ratio = fv["rated_pressure_ratio"].to_numpy()
    assert list(fv["above_rated_pressure"]) == list(ratio > 1.0) == [False, True]
    text = (out / "report.md").read_text()
    assert "Above the rated pressure of 25 MPa" in text and "at 0.1 m/s" in text
    assert f"up to {ratio.max():.2f} × rated" in text
    assert "rated_pressure: 1.0e9" not in base
    study.write_text(base.replace("    T: 45.0 ", "    rated_pressure: 1.0e9\n    T: 45.0 ", 1))
    out = run_study(study, tmp_path / "b")
    assert "chamber pressure stays below the rated 1000 MPa at every excitation" in (out / "report.md").read_text()

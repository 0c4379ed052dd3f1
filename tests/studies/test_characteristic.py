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
    # a-b low, the cushion in c-d (dynamic lag), the compression plateau low
    assert sections.loc["a-b", "force_max_kN"] < 1.0
    assert sections.loc["c-d", "force_max_kN"] > 10 * sections.loc["a-b", "force_max_kN"]
    assert sections.loc["d-e-a", "force_max_kN"] < 1.0
    fv = pd.read_csv(out / "fv_characteristic.csv")
    assert fv["peak_extension_force_kN"].is_monotonic_increasing
    assert "dynamic hysteresis" in (out / "report.md").read_text()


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
    assert "Above the rated pressure of 25 MPa" in text and "at 0.10 m/s" in text
    assert f"up to {ratio.max():.2f} × rated" in text
    assert "rated_pressure: 1.0e9" not in base
    study.write_text(base.replace("    T: 45.0 ", "    rated_pressure: 1.0e9\n    T: 45.0 ", 1))
    out = run_study(study, tmp_path / "b")
    assert "Every excitation stays below the rated pressure of 1000 MPa" in (out / "report.md").read_text()

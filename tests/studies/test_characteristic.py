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

"""The two study kinds end to end, their validation, and the shipped synthetic data file."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from workbench import studies
from workbench.errors import StudyFileError
from workbench.identification import read_bench_csv

ROOT = Path(__file__).resolve().parents[2]
CE_STUDY = ROOT / "studies" / "j6h36_ce.yaml"
CAL_STUDY = ROOT / "studies" / "j6h36_calibrate.yaml"
DATA = ROOT / "studies" / "data"


def _copy_study(tmp_path, src: Path, replace=(), name="study.yaml"):
    """A copy of a shipped study beside its data (paths in it are relative to the file)."""
    text = src.read_text()
    for old, new in replace:
        assert old in text, old
        text = text.replace(old, new)
    data = tmp_path / "data"
    data.mkdir(exist_ok=True)
    for f in DATA.glob("*.csv"):
        (data / f.name).write_text(f.read_text())
    p = tmp_path / name
    p.write_text(text)
    return p


def test_shipped_studies_validate():
    _, ce = studies.load_study(CE_STUDY)
    assert ce.kind == "ce_identification" and ce.ce_table == "data/table1_ce.csv"
    _, cal = studies.load_study(CAL_STUDY)
    assert cal.kind == "calibrate" and list(cal.parameters) == ["f_c", "Cd1", "Cd2", "valve_gain"]


def test_table_copy_is_the_papers_table_1():
    shared = Path("/work/shared/reference/table1-ce.csv")
    ours = DATA / "table1_ce.csv"
    assert "Table 1 of the paper" in ours.read_text()
    if shared.is_file():
        assert ours.read_text() == shared.read_text()


def test_ce_study_report_numbers(tmp_path):
    """Cw 1.2410e-9 m^4 (uniform P over r0..r_s), plate Ce 0.7543 / 0.5419 (whole face), table
    Ce 0.3153, Table 1's uniform lift 17.4 times below Kirchhoff; the plateau falls with the
    larger plate-theory gain (rel. 1e-3 on published plate values, which are exact solutions)."""
    study = _copy_study(tmp_path, CE_STUDY, [("samples_per_cycle: 2000", "samples_per_cycle: 800")])
    out = studies.run_study(study, tmp_path / "report")
    for name in ("report.md", "report.html", "lift_profiles.png", "damper_effect.png", "cw.csv", "cw.md",
                 "ce.csv", "max_bending_stress.csv", "shear_correction.csv", "damper_effect.csv"):
        assert (out / name).exists(), name
    cw = pd.read_csv(out / "cw.csv")
    assert cw["Cw_m4"].iloc[0] == pytest.approx(1.2410e-9, rel=1e-3)
    ce = pd.read_csv(out / "ce.csv")
    plate = ce[ce["source"] == "Kirchhoff plate theory"].set_index(["decay shape (flat_at)", "uniform reference"])["Ce"]
    assert plate[("peak", "whole_face")] == pytest.approx(0.7543, rel=1e-3)
    assert plate[("zero", "whole_face")] == pytest.approx(0.5419, rel=1e-3)
    table = ce[ce["source"].str.startswith("table:")]["Ce"]
    assert table.iloc[0] == pytest.approx(0.3153, abs=5e-5)
    lifts = pd.read_csv(out / "absolute_lifts.csv")
    assert lifts["plate_over_table"].iloc[0] == pytest.approx(17.4, abs=0.1)
    shear = pd.read_csv(out / "shear_correction.csv")
    free = shear[shear["stack"] == "free"]["shear_over_bending_lift_percent"]
    assert ((free > 1.0) & (free < 2.0)).all()
    dmp = pd.read_csv(out / "damper_effect.csv").set_index("case")
    assert dmp["converged"].all()
    paper, plate_case = dmp["compression_plateau_N"].iloc[0], dmp["compression_plateau_N"].iloc[1]
    assert plate_case < paper  # a larger valve gain (0.7543 vs 0.3153) relieves at a lower force
    text = (out / "report.md").read_text()
    assert "17.4 times more" in text and "the paper's Table 1" in text and "r0..r_s" in text


def test_calibrate_study_report(tmp_path):
    # the shipped study, with the simulation step doubled (bias < 0.03 standard errors) for time
    study = _copy_study(tmp_path, CAL_STUDY, [("max_step_s: 1.0e-4", "max_step_s: 2.0e-4")])
    out = studies.run_study(study, tmp_path / "report")
    for name in ("report.md", "report.html", "estimates.csv", "estimates.md", "fx_loops_fitted.png",
                 "residuals.png", "compression_fitted.png", "fitted_series.csv", "recovery_against_known_truth.csv"):
        assert (out / name).exists(), name
    est = pd.read_csv(out / "estimates.csv").set_index("parameter")
    assert est.loc["Cd2", "status"] == "unidentifiable"
    rec = pd.read_csv(out / "recovery_against_known_truth.csv")
    assert rec["true_inside_interval"].all()
    text = (out / "report.md").read_text()
    assert "SYNTHETIC" in text and "CLARABEL" in text and "least_squares" in text
    assert "Cd2: unidentifiable" in text


def test_calibrate_study_errors_name_the_key(tmp_path):
    bad = _copy_study(tmp_path, CAL_STUDY, [("  Cd2: {}", "  Cd3: {}")], "bad1.yaml")
    with pytest.raises(StudyFileError) as err:
        studies.load_study(bad)
    assert err.value.key_path == "parameters.Cd3" and "did you mean" in str(err.value)
    bad = _copy_study(tmp_path, CAL_STUDY, [("  f_c: 80.0", "  eps0: 80.0")], "bad2.yaml")
    with pytest.raises(StudyFileError, match=r"known_truth\.eps0.*not one of the calibrated"):
        studies.load_study(bad)
    bad = _copy_study(tmp_path, CAL_STUDY, [("data/j6h36_bench_synthetic.csv", "data/none.csv")], "bad3.yaml")
    with pytest.raises(StudyFileError, match=r"data\.path.*not found"):
        studies.load_study(bad)


def test_malformed_bench_csv_through_the_study(tmp_path):
    """A broken data file stops the study at validation, naming the CSV file, line and column."""
    study = _copy_study(tmp_path, CAL_STUDY)
    csv = tmp_path / "data" / "j6h36_bench_synthetic.csv"
    lines = csv.read_text().splitlines()
    k = next(i for i, line in enumerate(lines) if line.startswith("v0.100"))
    fields = lines[k + 3].split(",")
    fields[2] = "oops"
    lines[k + 3] = ",".join(fields)
    csv.write_text("\n".join(lines) + "\n")
    with pytest.raises(StudyFileError) as err:
        studies.load_study(study)
    assert err.value.path == str(csv)
    assert err.value.key_path == f"line {k + 4}, column 'x_m'" and err.value.value == "oops"
    assert not (tmp_path / "reports").exists()


def test_shipped_bench_file_is_what_its_generator_makes(tmp_path, monkeypatch):
    """The header documents the data as synthetic with its true values; rerunning the
    generator gives the same numbers (to the 10 significant digits written)."""
    header = [line for line in (DATA / "j6h36_bench_synthetic.csv").read_text().splitlines() if line.startswith("#")]
    assert "SYNTHETIC" in header[0]
    assert any("f_c = 80 N, Cd1 = 0.68" in line and "1.3 x reference" in line for line in header)
    assert any("1%" in line and "seed" in line for line in header)
    spec = importlib.util.spec_from_file_location("make_synthetic_bench", DATA / "make_synthetic_bench.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    monkeypatch.setattr(mod, "OUT", tmp_path / "regenerated.csv")
    mod.main()
    shipped = read_bench_csv(DATA / "j6h36_bench_synthetic.csv")
    again = read_bench_csv(tmp_path / "regenerated.csv")
    assert [t.test_id for t in shipped] == ["v0.050", "v0.100", "v0.200"]
    for a, b in zip(shipped, again):
        np.testing.assert_allclose(a.force, b.force, rtol=1e-9, atol=1e-6)
        np.testing.assert_allclose(a.x, b.x, rtol=1e-9)

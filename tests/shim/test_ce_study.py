"""The ``ce_identification`` study end to end, its statements computed from the data, and its
broken Ce tables."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pandas as pd
import pytest

from workbench import studies
from workbench.cli import main
from workbench.reports.display import number
from workbench.studies.ce_identification import execute
from workbench.studies.ce_identification.report import SHEAR_ADEQUATE_PERCENT, shear_lines

ROOT = Path(__file__).resolve().parents[2]
CE_STUDY = ROOT / "studies" / "j6h36_ce.yaml"
DATA = ROOT / "studies" / "data"
TABLE = "table1_ce.csv"


def _copy_study(tmp_path, replace=(), name="study.yaml"):
    text = CE_STUDY.read_text()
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


def test_shipped_study_validates():
    _, ce = studies.load_study(CE_STUDY)
    assert ce.kind == "ce_identification" and ce.ce_table == "data/table1_ce.csv"


def test_table_copy_is_the_papers_table_1():
    """The shipped study reads the same Table 1 as the tests (tests/data: the paper's values)."""
    ours = DATA / TABLE
    assert "Table 1 of the paper" in ours.read_text()
    assert ours.read_text() == (ROOT / "tests" / "data" / TABLE).read_text()


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("ce")
    study = _copy_study(tmp, [("samples_per_cycle: 2000", "samples_per_cycle: 800")])
    return study, studies.run_study(study, tmp / "report")


def test_ce_study_report_numbers(run):
    """Cw 1.2410e-9 m^4 (uniform P over r0..r_s), plate Ce 0.7543 / 0.5419 (whole face), table
    Ce 0.3153, Table 1's uniform lift 17.4 times below Kirchhoff; the plateau falls with the
    larger plate-theory gain (rel. 1e-3 on published plate values, which are exact solutions)."""
    _, out = run
    for name in ("report.md", "report.html", "lift_profiles.png", "damper_effect.png", "cw.csv", "cw.md",
                 "ce.csv", "max_bending_stress.csv", "shear_correction.csv", "damper_effect.csv", "damper_effect.md"):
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
    ratio = lifts["plate_over_table"].iloc[0]
    assert ratio == pytest.approx(17.4, abs=0.1)
    dmp = pd.read_csv(out / "damper_effect.csv").set_index("case")
    assert dmp["converged"].all()
    paper, plate_case = dmp["compression_plateau_N"].iloc[0], dmp["compression_plateau_N"].iloc[1]
    assert plate_case < paper  # a larger valve gain (0.7543 vs 0.3153) relieves at a lower force
    text = (out / "report.md").read_text()
    assert f"**{number(ratio, 3)} times more**" in text and "the paper's Table 1" in text
    assert f"compression plateau **{number(paper)} N**" in text  # the display policy's 4 digits


def test_no_machine_paths_in_the_report(run):
    study, out = run
    for name in ("report.md", "cw.csv", "damper_effect_sources.csv"):
        assert str(study.parent) not in (out / name).read_text(), name


def test_damper_table_keeps_what_a_reader_needs(run):
    """The report's damper-effect table: forces in N, pressure in MPa, lift in um (as the prose),
    units in the names, no more than nine columns; the CSV keeps every column."""
    _, out = run
    header = (out / "damper_effect.md").read_text().splitlines()[0].strip("| ").split(" | ")
    assert len(header) <= 9
    assert "compression plateau [N]" in header and "peak chamber pressure [MPa]" in header
    assert not any("kN" in h for h in header)
    assert "peak_extension_force_kN" in pd.read_csv(out / "damper_effect.csv").columns


def test_lift_in_the_damper_table_is_eq_17(run):
    """Valve lift at the peak chamber pressure = Ce Cw P / (E sum h^3), eq. (17)."""
    _, out = run
    dmp = pd.read_csv(out / "damper_effect.csv")
    e_sum_h3 = 200e9 * 5 * (0.5e-3) ** 3
    lift = dmp["valve_gain_CeCw_m4"] * dmp["max_compression_pressure_MPa"] * 1e6 / e_sum_h3 * 1e6
    pd.testing.assert_series_equal(lift, dmp["valve_lift_at_max_pressure_um"], check_names=False, rtol=1e-9)


def test_thin_plate_statement_follows_the_stack(run, tmp_path):
    """The free stack's shear correction (1.4-1.7 %) is below the threshold, the locked stack's
    (34-43 %) above it: the statement says which from the numbers, for either study stack."""
    study, _ = run
    _, config = studies.load_study(study)
    result = execute(config, type("Ctx", (), {"study_path": study})())
    text = " ".join(shear_lines(result, ""))
    shear = result.shear.set_index("stack")["shear_over_bending_lift_percent"]
    assert shear["free"].max() < SHEAR_ADEQUATE_PERCENT < shear["locked"].min()
    assert "For the free stack of this study" in text and "thin-plate theory is adequate" in text
    assert f"{shear['locked'].min():.2f}..{shear['locked'].max():.2f} %" in text
    assert "the 5 shims as one 2.5 mm plate" in text and "**thin-plate theory is not adequate**" in text
    locked = dataclasses.replace(result, config=config.model_copy(update={"stack": "locked"}))
    text = " ".join(shear_lines(locked, ""))
    assert text.index("For the locked stack of this study") < text.index("A free stack")


BROKEN_TABLES = {
    "negative pressure": (lambda t: t.replace("\n1.0,0.000179", "\n-1.0,0.000179"), "line 6, column 'pressure_MPa'",
                          "(got -1.0)"),
    "non-numeric cell": (lambda t: t.replace("0.000269", "n/a"), "line 7, column 'fea_mm'", "(got 'n/a')"),
    "missing column": (lambda t: t.replace("uniform_mm", "uniform"), "line 4 (header)", "'uniform_mm'"),
    "ragged row": (lambda t: t.replace("2.0,0.000359,0.001138,0.3155", "2.0,0.000359"), "line 8", "expected 4 fields"),
    "pressure twice": (lambda t: t.replace("\n1.5,", "\n1.0,"), "line 7, column 'pressure_MPa'", "given twice"),
}


@pytest.mark.parametrize("case", sorted(BROKEN_TABLES))
def test_broken_ce_table_stops_the_study_with_file_line_and_value(tmp_path, capsys, case):
    edit, where, what = BROKEN_TABLES[case]
    study = _copy_study(tmp_path)
    table = tmp_path / "data" / TABLE
    table.write_text(edit(table.read_text()))
    assert main(["run", str(study), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert f"{table}: {where}" in err and what in err
    assert not (tmp_path / "out").exists()


def test_missing_ce_table_names_the_study_key(tmp_path, capsys):
    study = _copy_study(tmp_path, [("ce_table: data/table1_ce.csv", "ce_table: data/none.csv")])
    assert main(["validate", str(study)]) == 2
    err = capsys.readouterr().err
    assert f"{study}: ce_table" in err and "not found" in err

"""The ``calibrate`` study end to end, its validation, its broken data files, the calibrated
parameter file it writes, and the shipped synthetic data file."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from workbench import studies
from workbench.cli import main
from workbench.damper import load_design, reference_design
from workbench.errors import StudyFileError
from workbench.identification import read_bench_csv

ROOT = Path(__file__).resolve().parents[2]
CAL_STUDY = ROOT / "studies" / "j6h36_calibrate.yaml"
DATA = ROOT / "studies" / "data"
BENCH = "j6h36_bench_synthetic.csv"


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


def test_shipped_study_validates():
    _, cal = studies.load_study(CAL_STUDY)
    assert cal.kind == "calibrate" and list(cal.parameters) == ["f_c", "Cd1", "Cd2", "valve_gain"]


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    """The shipped study, with the simulation step doubled (bias < 0.03 standard errors) for time."""
    tmp = tmp_path_factory.mktemp("calibrate")
    study = _copy_study(tmp, CAL_STUDY, [("max_step_s: 1.0e-4", "max_step_s: 2.0e-4"),
                                         ("bootstrap: 20 ", "bootstrap: 3 ")])  # the path, not the numbers
    return studies.run_study(study, tmp / "report")


def test_calibrate_study_report(report):
    out = report
    for name in ("report.md", "report.html", "estimates.csv", "estimates.md", "fx_loop_v0.050.png",
                 "residuals.png", "fitted_series.csv", "recovery_against_known_truth.csv", "designs/calibrated.yaml"):
        assert (out / name).exists(), name
    est = pd.read_csv(out / "estimates.csv").set_index("parameter")
    assert est.loc["Cd2", "status"] == "unidentifiable"
    rec = pd.read_csv(out / "recovery_against_known_truth.csv")
    assert rec["true_inside_interval"].all()
    text = (out / "report.md").read_text()
    assert "Cd2: unidentifiable" in text and "Every true value lies inside its 95 % interval" in text
    # the model-form checks: own-form data fit within the noise, the two-chamber form ranks first,
    # the signed interval is the Jacobian one, the block bootstrap (3 refits here) beside it
    verdict = text.split("**Verdict.**", 1)[1].split("\n", 1)[0]
    assert verdict.strip().startswith("The dynamic model fits within the noise")
    assert "the data support dynamic" in verdict
    assert pd.read_csv(out / "model_forms.csv")["solver"].tolist() == ["dynamic", "dynamic_single_pressure"]
    intervals = pd.read_csv(out / "intervals.csv").set_index("parameter")
    assert set(intervals["basis"].dropna()) == {"Jacobian"}
    assert np.isfinite(intervals.loc[["f_c", "Cd1", "valve_gain"], ["bootstrap_low", "bootstrap_high"]]).all().all()
    loo = pd.read_csv(out / "leave_one_out.csv")
    assert len(loo) == 6 and (loo[loo["solver"] == "dynamic"]["prediction_over_noise"] < 1.2).all()
    assert "### Predictive check: leave one test out" in text and "### Model-form comparison" in text
    # the estimate in the prose is the table's, formatted
    assert f"**f_c** = {est.loc['f_c', 'estimate']:.5g} N" in text


def test_report_quotes_the_data_header_line_by_line(report):
    """Each comment line of the data file is one line of the report (the header keeps its breaks)."""
    header = [line.lstrip("#").strip() for line in (DATA / BENCH).read_text().splitlines() if line.startswith("#")]
    text = (report / "report.md").read_text()
    block = re.search(r"```text\n(.*?)\n```", text, re.S).group(1).splitlines()
    assert block == header
    html = (report / "report.html").read_text()
    assert all(line.split(":")[0] in html for line in header)


def test_report_says_the_first_pass_fits_worse_and_where_the_refinement_starts(report):
    """The quasi-static first pass fits worse than the starting values (its own model); the report
    says so with the numbers of the tests table, explains where the error sits, and names the
    start the refinement took (the better of the two in the dynamic model)."""
    t = pd.read_csv(report / "tests.csv").set_index("test_id")
    text = (report / "report.md").read_text()
    worse = t[t["rms_first_pass_quasi_static_N"] > t["rms_initial_N"]]
    assert len(worse) >= 1
    assert "**The convex first pass fits worse than the starting values**" in text
    tid, row = next(iter(worse.iterrows()))
    assert f"{tid}: {row['rms_first_pass_quasi_static_N']:.4g} N against {row['rms_initial_N']:.4g} N" in text
    assert "just past the last inlet hole" in text
    assert (t["rms_first_pass_dynamic_N"] < t["rms_initial_N"]).all()  # in the refinement's model
    assert "starts from the better of the two: **first pass**" in text
    assert "residual_scale_sigma_N" in t.columns and "weight_1_N" not in t.columns


def test_calibrated_design_file_loads_with_the_estimates(report):
    """designs/calibrated.yaml reads back with load_design: the calibrated values, their provenance
    with the interval, every other value and provenance from the base."""
    design = load_design(report / "designs" / "calibrated.yaml")
    est = pd.read_csv(report / "estimates.csv").set_index("parameter")
    assert design.params["f_c"][0] == pytest.approx(est.loc["f_c", "estimate"], rel=1e-9)  # the CSV keeps 10 digits
    assert design.params["Cd1"][0] == pytest.approx(est.loc["Cd1", "estimate"], rel=1e-9)  # the CSV keeps 10 digits
    g = design.params["Ce"][0] * design.params["Cw"][0]
    assert g == pytest.approx(est.loc["valve_gain", "estimate"], rel=1e-9)  # the CSV keeps 10 digits
    prov = design.info["f_c"].provenance
    assert prov.startswith("calibrated by study j6h36_calibrate on ") and BENCH in prov and "±" in prov
    assert f"[{est.loc['f_c', 'ci_low']:.5g}, {est.loc['f_c', 'ci_high']:.5g}]" in prov
    assert "held at this value" in design.info["Cd2"].provenance
    table = pd.read_csv(report / "parameters_calibrated_design.csv").set_index("name")["provenance"]
    assert table["f_c"] == prov and table["Cd2"] == design.info["Cd2"].provenance  # not "user"
    ref = reference_design()
    assert design.params["d0"][0] == ref.params["d0"][0]
    assert design.info["d0"].provenance == ref.info["d0"].provenance
    np.testing.assert_array_equal(design.inlet_positions, ref.inlet_positions)
    np.testing.assert_array_equal(design.shim_thicknesses, ref.shim_thicknesses)


def test_a_study_can_start_from_the_calibrated_design(report, tmp_path):
    study = tmp_path / "again.yaml"
    study.write_text(CAL_STUDY.read_text().replace("base: J6H36-02-00",
                                                   f"base: {report / 'designs' / 'calibrated.yaml'}")
                     .replace("data/j6h36_bench_synthetic.csv", str(DATA / BENCH)))
    _, config = studies.load_study(study)
    design = config.design.build(study)
    assert design.params["Cd1"][0] == pytest.approx(pd.read_csv(report / "estimates.csv")
                                                    .set_index("parameter").loc["Cd1", "estimate"])


def test_title_names_the_changes_from_the_base(tmp_path):
    """A design with an override is titled with it (and its base value); the run is cut short (the small
    example rig files, one form, two evaluations)."""
    example = ROOT / "studies" / "examples" / "rig_files"
    for name in ("run01.csv", "run02.csv"):
        (tmp_path / name).write_text((example / name).read_text(encoding="utf-8"), encoding="utf-8")
    text = (example / "calibrate_rig_files.yaml").read_text()
    for old, new in (("  base: J6H36-02-00", "  base: J6H36-02-00\n  overrides: {d0: 7.0e-4}"),
                     ("max_step_s: 2.0e-4", "max_step_s: 1.0e-3\nsolver: dynamic\nmax_evaluations: 2\n"
                                            "first_pass: false")):
        assert old in text, old
        text = text.replace(old, new)
    (tmp_path / "study.yaml").write_text(text)
    out = studies.run_study(tmp_path / "study.yaml", tmp_path / "report")
    first = (out / "report.md").read_text().splitlines()[0]
    assert first.startswith("# J6H36-02-00 with d0 = 0.0007 m (base 0.0006 m)")
    assert "No convex first pass" in (out / "report.md").read_text()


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


def _break_csv(tmp_path, edit):
    study = _copy_study(tmp_path, CAL_STUDY)
    csv = tmp_path / "data" / BENCH
    lines = csv.read_text().splitlines()
    edit(lines)
    csv.write_text("\n".join(lines) + "\n")
    return study, csv


def _row(lines, test_id, k):
    return next(i for i, line in enumerate(lines) if line.startswith(test_id)) + k


@pytest.mark.parametrize("case", ["non-numeric cell", "missing column", "beyond the stroke", "time backwards"])
def test_broken_bench_csv_stops_the_study_with_file_line_and_value(tmp_path, capsys, case):
    """Each broken data file: exit code 2, one message naming the CSV, its line, the column and the
    value, no traceback, nothing written."""
    def edit(lines):
        if case == "missing column":
            k = next(i for i, line in enumerate(lines) if line.startswith("test_id"))
            lines[k] = lines[k].replace("x_m", "x_mm")
            return
        k = _row(lines, "v0.100", 3)
        f = lines[k].split(",")
        if case == "non-numeric cell":
            f[2] = "oops"
        elif case == "beyond the stroke":
            f[2] = "0.03"
        else:
            f[1] = "0"
        lines[k] = ",".join(f)

    study, csv = _break_csv(tmp_path, edit)
    lines = csv.read_text().splitlines()
    assert main(["run", str(study), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err and str(csv) in err
    if case == "missing column":
        header = next(i for i, line in enumerate(lines) if line.startswith("test_id")) + 1
        assert f"line {header} (header)" in err and "'x_m'" in err and "did you mean 'x_mm'" in err
    else:
        line = _row(lines, "v0.100", 3) + 1
        column = "t_s" if case == "time backwards" else "x_m"
        value = {"non-numeric cell": "'oops'", "beyond the stroke": "0.03", "time backwards": "0.0"}[case]
        assert f"line {line}, column '{column}'" in err and f"(got {value})" in err
    assert not (tmp_path / "out").exists()


def test_malformed_bench_csv_through_the_study(tmp_path):
    """A broken data file stops the study at validation, naming the CSV file, line and column."""
    def edit(lines):
        k = _row(lines, "v0.100", 3)
        f = lines[k].split(",")
        f[2] = "oops"
        lines[k] = ",".join(f)

    study, csv = _break_csv(tmp_path, edit)
    lines = csv.read_text().splitlines()
    with pytest.raises(StudyFileError) as err:
        studies.load_study(study)
    assert err.value.path == str(csv)
    assert err.value.key_path == f"line {_row(lines, 'v0.100', 3) + 1}, column 'x_m'" and err.value.value == "oops"


def test_shipped_bench_file_is_what_its_generator_makes(tmp_path, monkeypatch):
    """The header documents the data as synthetic with its true values; rerunning the
    generator gives the same numbers (to the 10 significant digits written)."""
    header = [line for line in (DATA / BENCH).read_text().splitlines() if line.startswith("#")]
    assert "SYNTHETIC" in header[0]
    assert any("f_c = 80 N, Cd1 = 0.68" in line and "1.3 x reference" in line for line in header)
    assert any("sd = 1%" in line for line in header) and any("seed 20240603" in line for line in header)
    assert any("inside the rating" in line for line in header)
    spec = importlib.util.spec_from_file_location("make_synthetic_bench", DATA / "make_synthetic_bench.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    monkeypatch.setattr(mod, "OUT", tmp_path / "regenerated.csv")
    mod.main()
    shipped = read_bench_csv(DATA / BENCH)
    again = read_bench_csv(tmp_path / "regenerated.csv")
    assert [t.test_id for t in shipped] == ["v0.050", "v0.100", "v0.200"]
    # bench tests inside the damper's rating: no recorded force (noise included) beyond the rated
    # pressure on the annulus, 20.5 kN at 25 MPa (the old file reached 99 kN)
    p = reference_design().params
    rated_force = float(p["rated_pressure"][0] * np.pi / 4 * (p["D"][0] ** 2 - p["d"][0] ** 2))
    assert all(t.peak_force < rated_force for t in shipped), [(t.test_id, t.peak_force) for t in shipped]
    for a, b in zip(shipped, again):
        np.testing.assert_allclose(a.force, b.force, rtol=1e-9, atol=1e-6)
        np.testing.assert_allclose(a.x, b.x, rtol=1e-9)

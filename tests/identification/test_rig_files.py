"""Bench data as test rigs write them: the shipped example rig files read to the tests of their SI file
(and calibrate to the same estimates), detection of the format, units and signs, broken rig files through
the command line, one file checked on its own, and the data against the design."""

from __future__ import annotations

import codecs
import importlib.util
import re
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from workbench import studies
from workbench.cli import main
from workbench.damper import reference_design
from workbench.errors import FileProblem, StudyFileError
from workbench.identification import calibrate
from workbench.identification.plausibility import plausibility_problems, rated_force
from workbench.identification.rig_files import (
    Column,
    FileEntry,
    RigSpec,
    header_unit,
    problems_of_rig_file,
    read_rig_data,
)
from workbench.studies.calibrate import data_report
from workbench.studies.calibrate.data import load_data

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "studies" / "examples" / "rig_files"
RIG_STUDY = EXAMPLE / "calibrate_rig_files.yaml"
SI_STUDY = EXAMPLE / "calibrate_si.yaml"
REF = reference_design()
HEADER_LINE = 11  # the example files' header (9 metadata lines and a blank line above it)


def _data(study: Path):
    _, cfg = studies.load_study(study)
    return cfg, load_data(cfg, study, cfg.design.build(study))


@pytest.fixture(scope="module")
def both():
    return _data(RIG_STUDY), _data(SI_STUDY)


# --- the shipped example --------------------------------------------------------------------------
def test_rig_files_read_to_the_tests_of_the_si_file(both):
    """mm -> m, kN -> N and the compression-positive force negated: the rig files hold the SI file's
    numbers to a unit in the last place; the format, the header line and the conditions were detected."""
    (_, rig), (_, si) = both
    assert [t.test_id for t in rig.tests] == [t.test_id for t in si.tests] == ["run01", "run02"]
    for a, b in zip(rig.tests, si.tests):
        np.testing.assert_array_equal(a.t, b.t)
        np.testing.assert_allclose(a.x, b.x, rtol=1e-15, atol=0)
        np.testing.assert_allclose(a.force, b.force, rtol=1e-15, atol=1e-15 * np.abs(b.force).max())
    record = rig.files[0]
    assert (record.delimiter, record.decimal, record.encoding, record.header_line) == (";", ",", "utf-8", HEADER_LINE)
    assert record.metadata[1] == "Specimen: J6H36-02-00 s/n 0031" and len(record.metadata) == 9
    cond = record.conditions["run01"]
    assert cond["temperature"] == (45.0, "file metadata") and cond["amplitude"][0] == pytest.approx(12e-3)
    assert cond["frequency"][0] == pytest.approx(0.1 / (2 * np.pi * 12e-3), rel=1e-12)
    units = {c["role"]: (c["unit"], c["scale"], c["sign"]) for c in record.columns}
    assert units["displacement"][:2] == ("mm", pytest.approx(1e-3)) and units["force"][1] == pytest.approx(1e3)
    assert units["force"][2].startswith("negated") and rig.warnings == [] and si.warnings == []


def test_rig_files_give_the_estimates_of_the_si_file(both):
    """The same calibration (the study's settings, dynamic form) on the rig files and on the SI file:
    the same estimates and intervals to relative 1e-9."""
    (cfg, rig), (_, si) = both
    options = {"max_step": cfg.max_step_s, "max_nfev": cfg.max_evaluations}
    a = calibrate(REF, rig.tests, list(cfg.parameters), **options).estimates.set_index("parameter")
    b = calibrate(REF, si.tests, list(cfg.parameters), **options).estimates.set_index("parameter")
    for col in ("estimate", "ci_low", "ci_high"):
        np.testing.assert_allclose(a[col].to_numpy(float), b[col].to_numpy(float), rtol=1e-9, atol=0)


# --- detection ---------------------------------------------------------------------------------------
def test_header_units_in_brackets_or_parentheses():
    assert header_unit("Disp [mm]") == ("Disp", "mm")
    assert header_unit("Force (kN)") == ("Force", "kN")
    assert header_unit(" Oil temp [°C] ") == ("Oil temp", "°C")
    assert header_unit("t_s") == ("t_s", None)


def _write(path: Path, text: str, encoding="utf-8") -> Path:
    path.write_bytes(text.encode(encoding))
    return path


def _sine_rows(n=200, rate=500.0, amp_mm=10.0, f=1.0, sep=",", dec=".", scale=1.0):
    t = np.arange(n) / rate
    x = -amp_mm * np.cos(2 * np.pi * f * t)
    v = np.gradient(x, t)
    F = scale * (np.sign(v) * 0.5 + 0.002 * v)  # kN: resists the motion
    cell = (lambda z: repr(float(z)).replace(".", dec))
    return [sep.join(cell(c) for c in row) for row in zip(t, x, F)], (t, x, F)


def test_tab_separated_cp1252_file_with_comment_metadata_and_stated_units(tmp_path):
    """Tab delimiter, point decimals, Windows-1252 text (a '°' byte), '#' metadata with a temperature
    in degF, a unit stated per column where the header has none."""
    rows, (t, x, F) = _sine_rows(sep="\t")
    text = "# rig: B-7\n# Oil temperature = 113 degF\nt\tstroke\tload (kN)\n" + "\n".join(rows) + "\n"
    path = _write(tmp_path / "b7.txt", text.replace("B-7", "B-7 °"), "cp1252")
    spec = RigSpec((FileEntry(path.name),), {"time": Column("t", "ms"), "displacement": Column("stroke", "mm"),
                                               "force": Column("load")})
    data = read_rig_data(spec, tmp_path)
    assert not data.errors, data.problems
    rec, test = data.files[0], data.tests[0]
    assert (rec.delimiter, rec.decimal, rec.encoding) == ("\t", ".", "cp1252")
    np.testing.assert_allclose(test.t, t * 1e-3)
    np.testing.assert_allclose(test.x, x * 1e-3)
    np.testing.assert_allclose(test.force, F * 1e3)
    assert rec.conditions["b7"]["temperature"][0] == pytest.approx(45.0)
    assert rec.metadata[0] == "rig: B-7 °"


def test_conflicting_and_missing_units_are_named(tmp_path):
    rows, _ = _sine_rows(sep=";", dec=",")
    path = _write(tmp_path / "a.csv", "Time [s];Disp;Force [kN]\n" + "\n".join(rows) + "\n")
    spec = RigSpec((FileEntry("a.csv"),), {"time": Column("Time", "ms"), "displacement": Column("Disp"),
                                            "force": Column("Force")})
    msgs = [str(p) for p in read_rig_data(spec, tmp_path).errors]
    assert any("line 1, column 'Time [s]'" in m and "says 's'" in m and "'ms'" in m for m in msgs), msgs
    assert any("line 1, column 'Disp'" in m and "no unit" in m for m in msgs), msgs
    assert str(path) in msgs[0]


def test_test_id_column_gaps_and_nan_rows(tmp_path):
    """Several tests in one file by a test_id column; a NaN row dropped (a warning naming its line);
    a pause in time (a gap) a warning that splits the test."""
    rows, _ = _sine_rows(n=120)
    lines = [f"A,{r}" for r in rows[:60]] + [f"B,{r}" for r in rows[60:]]
    lines[10] = "A,0.02,nan,0.1"
    t_gap = [f"B,{float(r.split(',')[0]) + 0.5!r},{r.split(',', 1)[1]}" for r in rows[90:]]
    lines = lines[:90] + t_gap
    path = _write(tmp_path / "ab.csv", "id,Time [s],Disp [mm],Force [kN]\n" + "\n".join(lines) + "\n")
    data = read_rig_data(RigSpec((FileEntry(path.name),), {"test_id": Column("id"), "time": Column("Time [s]"),
                                                           "displacement": Column("Disp [mm]"),
                                                           "force": Column("Force [kN]")}), tmp_path)
    assert not data.errors, data.errors
    assert [t.test_id for t in data.tests] == ["A", "B"] and data.tests[0].samples == 59
    warn = [str(p) for p in data.warnings]
    assert any("line 12" in w and "dropped" in w for w in warn), warn
    assert any("a gap of" in w and "line 92" in w for w in warn), warn
    assert data.files[0].dropped[0][0] == 12


def test_xlsx_through_the_optional_extra(tmp_path):
    openpyxl = pytest.importorskip("openpyxl")
    _, (t, x, F) = _sine_rows()
    book = openpyxl.Workbook()
    sheet = book.active
    sheet.append(["Specimen", "J6H36 s/n 7"])
    sheet.append([])
    sheet.append(["Time [s]", "Disp [mm]", "Force [kN]"])
    for row in zip(t, x, F):
        sheet.append([float(c) for c in row])
    book.save(tmp_path / "r.xlsx")
    data = read_rig_data(RigSpec((FileEntry("r.xlsx"),), {"time": Column("Time [s]"), "displacement":
                                                          Column("Disp [mm]"), "force": Column("Force [kN]")}),
                         tmp_path)
    assert not data.errors, data.errors
    np.testing.assert_allclose(data.tests[0].x, x * 1e-3)
    assert data.files[0].metadata == ("Specimen: J6H36 s/n 7",)


# --- broken rig files through the command line ---------------------------------------------------------
def _set(lines, line, col, value):
    cells = lines[line - 1].split(";")
    cells[col] = value
    lines[line - 1] = ";".join(cells)


def _broken_cases(good: list[str]) -> dict:
    """name -> (edit of the lines, the line the message names, a phrase of the message)."""
    last = len(good)

    def every_15th(lines):
        lines[HEADER_LINE:] = lines[HEADER_LINE::15]

    def negate_force(lines):
        for k in range(HEADER_LINE, len(lines)):
            c = lines[k].split(";")
            c[2] = c[2][1:] if c[2].startswith("-") else "-" + c[2]
            lines[k] = ";".join(c)

    header = lambda text: (lambda lines: lines.__setitem__(HEADER_LINE - 1, text))
    return {
        "non-numeric cell": (lambda ls: _set(ls, 17, 2, "12,3x"), 17, "not a number with decimal mark ','"),
        "decimal point in a comma file": (lambda ls: _set(ls, 18, 1, "-11.46"), 18, "not a number"),
        "time runs backwards": (lambda ls: _set(ls, 20, 0, "0,001"), 20, "time runs backwards"),
        "time repeats": (lambda ls: _set(ls, 20, 0, ls[18].split(";")[0]), 20, "time repeats"),
        "time jumps": (lambda ls: _set(ls, last, 0, "99,0"), last, "time jumps"),
        "beyond the stroke": (lambda ls: _set(ls, 30, 1, "30,0"), 30, "beyond the design's half stroke"),
        "absurd force": (lambda ls: _set(ls, 31, 2, "-500,0"), 31, "not a plausible force"),
        "missing field": (lambda ls: ls.__setitem__(24, ls[24].rsplit(";", 1)[0]), 25, "expected 3 fields"),
        "no unit in the header": (header("Time [s];Disp;Force [kN]"), HEADER_LINE, "no unit"),
        "unknown unit": (header("Time [s];Disp [mmm];Force [kN]"), HEADER_LINE, "unknown unit 'mmm'"),
        "unit of another quantity": (header("Time [s];Disp [mm];Force [mm]"), HEADER_LINE, "not a unit of force"),
        "missing column": (header("Time [s];Position [mm];Force [kN]"), HEADER_LINE, "missing 'Disp'"),
        "force of the other sign": (negate_force, None, "sign convention"),  # the first sample of a stroke
        "sampled too slowly": (every_15th, HEADER_LINE + 2, "samples per cycle"),
        "too few rows": (lambda ls: ls.__delitem__(slice(HEADER_LINE + 5, None)), HEADER_LINE + 1, "usable rows"),
    }


def test_broken_rig_files_stop_the_study_naming_file_and_line(tmp_path, capsys):
    """Every broken file: exit code 2, the file and the line (and what is wrong) in the message, no traceback,
    no report folder."""
    good = (EXAMPLE / "run02.csv").read_text(encoding="utf-8").splitlines()
    study_text = RIG_STUDY.read_text().replace('"Time [s]"', "Time").replace('"Disp [mm]"', "Disp") \
        .replace('"Force [kN]"', "Force")  # mapped by name: the units come from the headers
    cases = _broken_cases(good)
    assert len(cases) >= 10
    for name, (edit, line, phrase) in cases.items():
        folder = tmp_path / name.replace(" ", "_")
        folder.mkdir()
        lines = list(good)
        edit(lines)
        data = folder / "run02.csv"
        data.write_text("\n".join(lines) + "\n", encoding="utf-8")
        (folder / "study.yaml").write_text(study_text)
        assert main(["run", str(folder / "study.yaml"), "--out", str(folder / "out")]) == 2, name
        err = capsys.readouterr().err
        where = re.escape(f"{data}: line ") + (str(line) if line else r"\d+") + r"\b"
        assert "Traceback" not in err and re.search(where, err) and phrase in err, (name, err)
        assert not (folder / "out").exists(), name
    # `workbench validate` lists every error of the data, one a line, each naming the file and its line
    folder = tmp_path / "two errors"
    folder.mkdir()
    lines = list(good)
    _set(lines, 17, 2, "12,3x")
    _set(lines, 30, 1, "x")
    (folder / "run02.csv").write_text("\n".join(lines) + "\n", encoding="utf-8")
    (folder / "study.yaml").write_text(study_text)
    assert main(["validate", str(folder / "study.yaml")]) == 2
    err = capsys.readouterr().err
    assert f"{folder / 'run02.csv'}:17:" in err and f"{folder / 'run02.csv'}:30:" in err and "Traceback" not in err, err


# --- one file on its own ------------------------------------------------------------------------------
def test_problems_of_a_rig_file_on_its_own(tmp_path):
    """Columns found by their names; the example and the SI file are clean (against the design too);
    a broken file's problems name the file and the row, errors and warnings."""
    assert problems_of_rig_file(EXAMPLE / "run01.csv", design=REF, force="compression positive") == []
    flipped = problems_of_rig_file(EXAMPLE / "run01.csv", design=REF)  # the rig's sign not stated
    assert [p.severity for p in flipped] == ["error"] and "sign convention" in flipped[0].message
    assert problems_of_rig_file(EXAMPLE / "si" / "bench_si.csv", design=REF) == []
    good = (EXAMPLE / "run01.csv").read_text(encoding="utf-8").splitlines()
    _set(good, 15, 2, "nan")
    _set(good, 40, 1, "oops")
    _set(good, 60, 1, "40,0")
    bad = tmp_path / "bad.csv"
    bad.write_text("\n".join(good) + "\n", encoding="utf-8")
    found = problems_of_rig_file(bad)
    assert all(isinstance(p, FileProblem) and p.path == str(bad) for p in found)
    assert [(p.line, p.severity) for p in found] == [(40, "error"), (15, "warning")], [str(p) for p in found]
    assert "column 'Disp [mm]'" in found[0].key and "(got 'oops')" in str(found[0])
    good[39] = good[38].replace(good[38].split(";")[0], good[39].split(";")[0])  # line 40 repaired
    bad.write_text("\n".join(good) + "\n", encoding="utf-8")
    stroke = [p for p in problems_of_rig_file(bad, design=REF) if p.severity == "error"]
    assert len(stroke) == 1 and stroke[0].line == 60 and "half stroke" in stroke[0].message
    none = _write(tmp_path / "none.csv", "a;b;c\n1;2;3\n")
    assert "state the columns" in problems_of_rig_file(none)[0].message
    assert problems_of_rig_file(none, columns={"time": "a", "displacement": {"header": "b", "unit": "mm"},
                                               "force": Column("c", "N")})[0].line is not None


# --- against the design -------------------------------------------------------------------------------
def test_plausibility_against_the_design(both):
    """The example is plausible; scaled force beyond the rating is a warning, past ten times it an error;
    a stated temperature far from the design's oil temperature a warning."""
    (_, rig), _ = both
    test = rig.tests[1]
    assert plausibility_problems(rig.tests, REF) == []
    rated = rated_force(REF)
    assert rated == pytest.approx(25e6 * np.pi / 4 * (0.036**2 - 0.0158**2))
    for factor, severity in ((1.2, "warning"), (12.0, "error")):
        big = type(test)(test.test_id, test.t, test.x, None, test.force * factor * rated / test.peak_force,
                         test.lines, test.time_source, test.source)
        found = plausibility_problems([big], REF)
        assert [p.severity for p in found] == [severity] and "rated force" in found[0].message
        assert found[0].where == f"line {test.lines[np.argmax(np.abs(test.force))]}, column 'F_N'"
    cold = plausibility_problems([test], REF, conditions={test.test_id: {"temperature": (20.0, "file metadata")}})
    assert [p.severity for p in cold] == ["warning"] and "oil temperature" in cold[0].message


def test_bom_is_detected(tmp_path):
    rows, _ = _sine_rows(sep=";", dec=",")
    path = tmp_path / "bom.csv"
    path.write_bytes(codecs.BOM_UTF8 + ("Time [s];Disp [mm];Force [kN]\n" + "\n".join(rows) + "\n").encode())
    assert problems_of_rig_file(path) == []


# --- the report's data section ---------------------------------------------------------------------------
def test_the_example_study_reports_what_it_read(tmp_path):
    """The shipped rig-file study end to end: the report's data section says per file what was read (rows,
    rate, units converted, sign, conditions, metadata), shows the raw loops; the estimates hold the truth
    and are not marked (the data are of the fitted form). One model form here, for time: the data section
    does not depend on the forms fitted."""
    for name in ("run01.csv", "run02.csv"):
        (tmp_path / name).write_text((EXAMPLE / name).read_text(encoding="utf-8"), encoding="utf-8")
    (tmp_path / "study.yaml").write_text(RIG_STUDY.read_text().replace("max_step_s: 2.0e-4",
                                                                       "max_step_s: 2.0e-4\nsolver: dynamic"))
    out = studies.run_study(tmp_path / "study.yaml", tmp_path / "report")
    text = (out / "report.md").read_text()
    section = text.split("## The bench data: what was read, what was dropped", 1)[1].split("\n## ", 1)[0]
    assert "Read 2 test(s) from 2 file(s) (run*.csv)" in section
    assert "| rows used | 377 | 189 |" in section and "| sample rate | 500 Hz | 500 Hz |" in section
    assert "Disp [mm]: mm → m (× 0.001)" in section and "negated (the file's compression is positive)" in section
    assert "temperature 45 degC (file metadata), amplitude 12 mm (file metadata)" in section
    assert "```text\nTest rig: HDP-200 servo-hydraulic damper bench\nSpecimen: J6H36-02-00 s/n 0031" in section
    assert "No row was dropped" in section and "The data raised no warning." in section
    assert (out / "raw_loops.png").exists() and len(pd.read_csv(out / "data_files.csv")) == 2
    est = pd.read_csv(out / "estimates.csv").set_index("parameter")
    assert est["caution"].isna().all() or (est["caution"].fillna("") == "").all()
    assert pd.read_csv(out / "recovery_against_known_truth.csv")["true_inside_interval"].all()


def test_the_data_section_says_what_was_dropped_and_warned(tmp_path):
    """A NaN row and a pause: the section lists the dropped line with its reason and the warnings with file
    and line (on the data alone, no fit)."""
    lines = (EXAMPLE / "run02.csv").read_text(encoding="utf-8").splitlines()
    _set(lines, 30, 2, "NaN")
    for k in range(100, len(lines)):  # a pause of 0.5 s after line 100
        c = lines[k].split(";")
        c[0] = repr(float(c[0].replace(",", ".")) + 0.5).replace(".", ",")
        lines[k] = ";".join(c)
    (tmp_path / "run02.csv").write_text("\n".join(lines) + "\n", encoding="utf-8")
    study = tmp_path / "study.yaml"
    study.write_text(RIG_STUDY.read_text())
    _, data = _data(study)
    section = "\n".join(data_report.lines(SimpleNamespace(data=data), "", "raw_loops.png"))
    assert f"- `{data.files[0].path.name}`: 1 row(s) dropped — line 30: no value (NaN) in column 'Force [kN]'" in \
        section.replace(str(tmp_path) + "/", "")
    assert "**Warnings**" in section and "line 101" in section and "a gap of 0.502 s" in section
    table = data_report.files_table(SimpleNamespace(data=data))
    assert table.loc[0, "rows dropped"] == 1 and table.loc[0, "rows used"] == 188


# --- the data section of the study file -------------------------------------------------------------------
def _study_with(tmp_path, data_yaml: str, files=("run01.csv",), edit=None) -> Path:
    for name in files:
        lines = (EXAMPLE / name).read_text(encoding="utf-8").splitlines()
        if edit:
            edit(lines)
        (tmp_path / name).write_text("\n".join(lines) + "\n", encoding="utf-8")
    text = RIG_STUDY.read_text()
    start, end = text.index("data:\n"), text.index("parameters:")
    (tmp_path / "study.yaml").write_text(text[:start] + data_yaml + text[end:])
    return tmp_path / "study.yaml"


COLUMNS = "  columns: {time: 'Time [s]', displacement: 'Disp [mm]', force: 'Force [kN]'}\n"


def test_conditions_per_file_and_the_extension_sign(tmp_path, both):
    """A file's test id and temperature stated in the study (the study's value used, the metadata's
    disagreement and the distance from the design's oil temperature warned); a file whose displacement
    is negative in extension read with `extension: negative` to the same test."""
    def negate_x(lines):
        for k in range(HEADER_LINE, len(lines)):
            c = lines[k].split(";")
            c[1] = c[1][1:] if c[1].startswith("-") else "-" + c[1]
            lines[k] = ";".join(c)

    study = _study_with(tmp_path, "data:\n  files: [{path: run01.csv, test_id: slow, temperature: 20 degC}]\n"
                        + COLUMNS + "  sign: {extension: negative, force: compression positive}\n", edit=negate_x)
    _, data = _data(study)
    (_, rig), _ = both
    assert [t.test_id for t in data.tests] == ["slow"]
    np.testing.assert_array_equal(data.tests[0].x, rig.tests[0].x)
    np.testing.assert_array_equal(data.tests[0].force, rig.tests[0].force)
    assert data.files[0].conditions["slow"]["temperature"] == (20.0, "study file")
    warned = " ".join(p.message for p in data.warnings)
    assert "metadata says 45 degC, the study 20" in warned and "the design's oil temperature T is 45" in warned


@pytest.mark.parametrize("data_yaml, phrase", [
    ("data:\n  path: si/bench_si.csv\n  files: run01.csv\n" + COLUMNS, "not both"),
    ("data:\n  files: run01.csv\n  columns: {time: 'Time [s]'}\n", "`columns` must map displacement and force"),
    ("data:\n  files: run01.csv\n  columns: {time: t, displacement: x, force: f, strain: s}\n", "strain"),
    ("data:\n  files: run01.csv\n" + COLUMNS + "  conditions: {temperature: 45 bar}\n", "not a unit of temperature"),
    ("data:\n  files: missing_*.csv\n" + COLUMNS, "no file matches"),
])
def test_a_wrong_data_section_is_refused_naming_its_key(tmp_path, capsys, data_yaml, phrase):
    study = _study_with(tmp_path, data_yaml)
    assert main(["validate", str(study)]) == 2
    err = capsys.readouterr().err
    assert phrase in err and "Traceback" not in err, err


def test_stated_header_row_delimiter_and_decimal(tmp_path):
    """Each detected property can be stated: the same tests; a stated header line that is not one is named."""
    cols = {"time": Column("Time [s]"), "displacement": Column("Disp [mm]"), "force": Column("Force [kN]")}
    detected = read_rig_data(RigSpec((FileEntry("run02.csv"),), cols), EXAMPLE)
    stated = read_rig_data(RigSpec((FileEntry("run02.csv"),), cols, delimiter=";", decimal=",", header_row=HEADER_LINE,
                                   encoding="utf-8"), EXAMPLE)
    assert not detected.problems and not stated.problems
    np.testing.assert_array_equal(detected.tests[0].force, stated.tests[0].force)
    wrong = read_rig_data(RigSpec((FileEntry("run02.csv"),), cols, header_row=10), EXAMPLE)
    assert [p.where for p in wrong.errors] == ["data.header_row"] and "blank" in wrong.errors[0].message
    meta = read_rig_data(RigSpec((FileEntry("run02.csv"),), cols, header_row=2), EXAMPLE)
    assert {p.where for p in meta.errors} == {"line 2 (header)"} and len(meta.errors) == 3


def test_shipped_rig_files_are_what_their_generator_makes(tmp_path, monkeypatch):
    spec = importlib.util.spec_from_file_location("make_rig_files", EXAMPLE / "make_rig_files.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    monkeypatch.setattr(mod, "HERE", tmp_path)
    mod.main()
    for name in ("run01.csv", "run02.csv", "si/bench_si.csv"):
        assert (tmp_path / name).read_text() == (EXAMPLE / name).read_text(), name
    assert "SYNTHETIC" in (EXAMPLE / "run01.csv").read_text().splitlines()[2]


def test_columns_found_by_their_names_when_not_mapped(tmp_path, both):
    """Without `columns` the headers are recognised by their names (units from their brackets)."""
    study = _study_with(tmp_path, "data:\n  files: run*.csv\n  sign: {force: compression positive}\n",
                        files=("run01.csv", "run02.csv"))
    _, data = _data(study)
    (_, rig), _ = both
    for a, b in zip(data.tests, rig.tests):
        np.testing.assert_array_equal(a.force, b.force)
    none = _write(tmp_path / "run03.csv", "a;b;c\n" + "\n".join(f"{k};{k};{k}" for k in range(20)) + "\n")
    with pytest.raises(StudyFileError, match=r"run03\.csv: data\.columns: no line names the displacement"):
        _data(study)
    none.unlink()

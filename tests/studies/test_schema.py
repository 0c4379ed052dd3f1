"""The shared study-file sections: plausibility, files a study reads, names, executors, labels."""

import contextlib
import io
import socket

import pytest

from workbench.cli import main
from workbench.errors import StudyFileError
from workbench.reports.writer import ReportWriter, markdown_table
from workbench.studies import load_study
from workbench.studies.schema import DesignSpec, EnvelopeSpec


def _write(tmp_path, text, name="study.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def _cli(args):
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(args)
    return code, err.getvalue()


@pytest.mark.parametrize("override, key, hint", [
    ("d0: 0.7", "design.overrides.d0", "did you mean 0.7 mm = 0.0007 m"),
    ("h3: 0.5", "design.overrides.h3", "did you mean 0.5 mm = 0.0005 m"),
    ("D: 36", "design.overrides.D", "did you mean 36 mm = 0.036 m"),
    ("r_s: 0.03", "design.overrides.r_s", "bore radius"),
])
def test_values_that_cannot_be_built_are_refused_with_a_hint(tmp_path, override, key, hint):
    p = _write(tmp_path, f"kind: characteristic\ndesign: {{overrides: {{{override}}}}}\n")
    with pytest.raises(StudyFileError) as err:
        load_study(p)
    assert err.value.key_path == key and hint in str(err.value)


def test_a_plausible_change_is_accepted_and_named_in_the_label(tmp_path):
    spec = DesignSpec(overrides={"d0": 0.7e-3})
    assert spec.build(tmp_path / "s.yaml").params["d0"][0] == pytest.approx(0.7e-3)
    assert spec.label(tmp_path / "s.yaml") == "J6H36-02-00 with d0 = 0.7 mm (base 0.6 mm)"
    assert DesignSpec().label(tmp_path / "s.yaml") == "J6H36-02-00"


@pytest.mark.parametrize("content", ["foo: 1\n", "parameters: [1, 2]\n", "a: [unclosed\n"])
def test_a_design_file_that_is_not_a_parameter_set_is_a_clear_error(tmp_path, content):
    (tmp_path / "mine.yaml").write_text(content)
    p = _write(tmp_path, "kind: characteristic\ndesign: {base: mine.yaml}\n")
    code, text = _cli(["validate", str(p)])
    assert code == 2 and "design.base" in text and "mine.yaml" in text and "Traceback" not in text


def test_envelope_csv_with_a_non_numeric_cell_names_row_and_column(tmp_path):
    (tmp_path / "env.csv").write_text("x_m,lower_N,upper_N\n0.0,0,100\n0.01,abc,200\n")
    spec = EnvelopeSpec(csv="env.csv")
    with pytest.raises(StudyFileError) as err:
        spec.build(tmp_path / "s.yaml", "envelopes[0]")
    assert "data row 2" in str(err.value) and "lower_N" in str(err.value) and "'abc'" in str(err.value)


def test_envelope_points_are_in_their_stated_units(tmp_path):
    env = EnvelopeSpec(points=[[0, None, 10], [5, 1, 20]], x_unit="mm", force_unit="kN").build(tmp_path / "s.yaml")
    assert env.x[1] == pytest.approx(5e-3) and env.upper[1] == pytest.approx(20e3) and env.lower[0] < -1e9


@pytest.mark.parametrize("name", ["../outside", "a/b", "..", "/abs"])
def test_a_study_name_cannot_point_outside_the_report_folder(tmp_path, name):
    p = _write(tmp_path, f"kind: characteristic\nname: '{name}'\n")
    code, text = _cli(["validate", str(p)])
    assert code == 2 and "plain identifier" in text


def test_a_misspelt_required_key_gets_did_you_mean(tmp_path):
    p = _write(tmp_path, "kind: characteristic\nexcitation: {amplitud_m: 0.01, frequency_Hz: 1}\n")
    code, text = _cli(["validate", str(p)])
    assert code == 2 and "excitation.amplitud_m" in text and "did you mean 'amplitude_m'" in text


def test_an_unreachable_dask_scheduler_is_refused_before_anything_runs(tmp_path, monkeypatch):
    import workbench.studies.characteristic as characteristic

    ran = []
    monkeypatch.setattr(characteristic, "run", lambda *a, **k: ran.append(a))
    with socket.socket() as s:  # a port with nothing listening
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    p = _write(tmp_path, "kind: characteristic\nsweep: {velocity_amplitudes_m_s: [0.1]}\ncompare_readings: false\n")
    code, text = _cli(["run", str(p), "--out", str(tmp_path / "r"), "--executor", f"dask://127.0.0.1:{port}"])
    assert code == 2 and ran == []  # refused before the study ran: no cache, no lock, no report
    assert "no Dask scheduler answers" in text and text.count("\n") == 1 and not (tmp_path / "r").exists()
    assert not (tmp_path / ".cache").exists()


def test_markdown_cells_escape_pipes_and_html_tables_scroll(tmp_path):
    import pandas as pd

    md = markdown_table(pd.DataFrame({"definition": ["median while |v| >= v_max/2"], "value": [1.0]}))
    assert md.splitlines()[2].count("|") - md.splitlines()[2].count("\\|") == 3
    w = ReportWriter(tmp_path)
    w.report("# t\n\n" + md, title="t")
    html = (tmp_path / "report.html").read_text()
    assert '<div class="table-scroll"><table>' in html and "overflow-x:auto" in html and "|v|" in html

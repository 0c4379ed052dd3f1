"""Numbers in study files are numbers: no booleans, no infinities, nothing outside a physical range."""

from __future__ import annotations

import pytest
import yaml

from workbench.cli import main

STUDY = {"kind": "characteristic", "name": "strict", "design": {"base": "J6H36-02-00"},
         "excitation": {"amplitude_m": 0.02, "frequency_Hz": 0.64}}


@pytest.mark.parametrize("key, value, words", [
    ("frequency_Hz", True, "boolean"),
    ("frequency_Hz", float("inf"), "frequency_Hz"),
    ("frequency_Hz", 1.0e300, "1000"),
    ("amplitude_m", 24.6, "amplitude_m"),
])
def test_a_value_that_is_not_a_physical_number_is_refused_naming_the_key(tmp_path, capsys, key, value, words):
    study = {**STUDY, "excitation": {**STUDY["excitation"], key: value}}
    path = tmp_path / "strict.yaml"
    path.write_text(yaml.safe_dump(study), encoding="utf-8")
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"excitation.{key}" in err and words in err and "Traceback" not in err


@pytest.mark.parametrize("filename", ["..yaml", ".hidden.yaml", "-x.yaml"])
def test_a_study_file_whose_name_cannot_name_its_report_folder_needs_a_name(tmp_path, capsys, filename):
    study = {k: v for k, v in STUDY.items() if k != "name"}
    path = tmp_path / filename
    path.write_text(yaml.safe_dump(study), encoding="utf-8")
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "name" in err and "Traceback" not in err
    assert not (tmp_path / "out").exists()


def test_an_empty_out_folder_is_refused_before_anything_runs(tmp_path, capsys, monkeypatch):
    path = tmp_path / "strict.yaml"
    path.write_text(yaml.safe_dump(STUDY), encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    assert main(["run", str(path), "--out", "", "--force"]) == 2
    assert "--out" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["strict.yaml"]


def test_the_workbenchs_own_warnings_are_findings_even_under_python_w_error(tmp_path):
    import subprocess
    import sys
    from pathlib import Path

    own = Path(__file__).resolve().parents[2] / "studies" / "examples" / "own_damper"
    data = yaml.safe_load((own / "sobol.yaml").read_text(encoding="utf-8"))
    data["design"]["base"] = str(own / "pd28_damper.yaml")
    data["method"].update(N=16, bootstrap=20, wide_interval=0.01)  # intervals certainly "still wide"
    path = tmp_path / "wide.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    run = subprocess.run([sys.executable, "-W", "error", "-m", "workbench.cli", "run", str(path), "--out",
                          str(tmp_path / "out")], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr[-2000:]
    assert "Traceback" not in run.stderr and "still wide" in run.stderr
    assert "still wide" in (tmp_path / "out" / "report.md").read_text(encoding="utf-8")

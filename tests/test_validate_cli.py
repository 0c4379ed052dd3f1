"""``workbench validate FILE`` takes every kind of input file and tells which kind it read."""

from __future__ import annotations

from pathlib import Path

import pytest

from workbench.cli import main

ROOT = Path(__file__).resolve().parents[1]
OWN = ROOT / "studies" / "examples" / "own_damper"


@pytest.mark.parametrize("path, kind", [
    (OWN / "characteristic.yaml", "study"),
    (OWN / "pd28_damper.yaml", "design"),
    (OWN / "px22_pantograph.yaml", "installation"),
    (OWN / "pd28_bench_synthetic.csv", "bench data"),
    (ROOT / "studies" / "examples" / "rig_files" / "run01.csv", "bench data"),
])
def test_every_kind_of_input_file_is_recognised_and_valid(path, kind, capsys):
    assert main(["validate", str(path)]) == 0
    assert f"valid {kind} file" in capsys.readouterr().out


def test_a_broken_bench_file_names_the_file_and_the_row(tmp_path, capsys):
    lines = (OWN / "pd28_bench_synthetic.csv").read_text(encoding="utf-8").splitlines()
    k = next(i for i, line in enumerate(lines) if line.startswith("test_id")) + 5
    lines[k] = lines[k].rsplit(",", 1)[0] + ",abc"
    bad = tmp_path / "bench.csv"
    bad.write_text("\n".join(lines) + "\n", encoding="utf-8")
    assert main(["validate", str(bad)]) == 2
    err = capsys.readouterr().err
    assert str(bad) in err and "Traceback" not in err and str(k + 1) in err


def test_a_file_of_no_known_kind_is_refused_saying_what_is_accepted(tmp_path, capsys):
    path = tmp_path / "notes.yaml"
    path.write_text("colour: blue\n", encoding="utf-8")
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert "kind:" in err and "damper_design" in err and "Traceback" not in err

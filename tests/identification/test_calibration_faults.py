"""Faults of a calibration's input: data the model cannot reproduce, a broken cell in a bench file,
a bench file too long to fit in silence."""

from __future__ import annotations

import contextlib
import dataclasses
import io
import warnings
from pathlib import Path

import numpy as np
import pytest

from workbench.damper import reference_design
from workbench.identification import CannotReproduceError, calibrate, synthetic_bench_tests
from workbench.identification import reproduce as reproduce_module
from workbench.identification.rig_files import problems_of_rig_file

ROOT = Path(__file__).resolve().parents[2]
BENCH = ROOT / "studies" / "data" / "j6h36_bench_synthetic.csv"
SHORT = {"velocity_amplitudes": (0.1,), "amplitude": 12e-3, "cycles": 1, "noise_fraction": 0.002}


@pytest.fixture(scope="module")
def short_tests():
    return synthetic_bench_tests({"f_c": 65.0, "Cd1": 0.70}, **SHORT)


def test_data_the_model_cannot_reproduce_get_that_said_with_the_residual_and_what_was_tried(short_tests):
    """Compression forces 30 times what any valve of this stack gives: the fit drives the valve gain to
    its lower bound; before, a central-difference step below it made a design with a negative Ce and
    the user read "parameter 'Ce' must be > 0, got -3.12e-05 (design 8 of 9)"."""
    bad = []
    for t in short_tests:
        F = t.force.copy()
        F[F < 0] *= 30.0
        bad.append(dataclasses.replace(t, force=F))
    with pytest.raises(CannotReproduceError) as info:
        calibrate(reference_design(), bad, ["f_c", "Cd1", "Cd2", "valve_gain"], max_step=2e-4)
    text = str(info.value)
    assert text.startswith("the model cannot reproduce these data")
    assert "residual RMS of test 'v0.100'" in text and "times its noise" in text
    assert "convex first pass" in text and "least-squares refinement of f_c, Cd1, Cd2, valve_gain" in text
    assert "must be > 0" not in text and "design 8 of 9" not in text


def test_a_reproducible_record_calibrates_as_before(short_tests):
    res = calibrate(reference_design(), short_tests, ["f_c", "Cd1"], max_step=2e-4)
    est = res.estimates.set_index("parameter")["estimate"]
    assert abs(est["f_c"] - 65.0) < 3.0 and abs(est["Cd1"] - 0.70) < 0.01


def _with_cell(tmp_path: Path, line: int, column: int, value: str) -> Path:
    lines = BENCH.read_text().splitlines()
    cells = lines[line - 1].split(",")
    cells[column] = value
    lines[line - 1] = ",".join(cells)
    out = tmp_path / "bench.csv"
    out.write_text("\n".join(lines) + "\n")
    return out


@pytest.mark.parametrize("column,name", [(3, "F_N"), (2, "x_m")])
def test_a_1e300_cell_is_named_by_file_line_and_column_without_an_overflow(tmp_path, column, name):
    from workbench.cli import main

    path = _with_cell(tmp_path, 63, column, "1e300")
    err = io.StringIO()
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no numpy overflow warning on the way
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            code = main(["validate", str(path)])
    assert code == 2
    line = err.getvalue().strip()
    assert line.count("\n") == 0 and f"{path}:63" in line and repr(name) in line and "1e+300" in line
    assert "broken cell or a unit slip" in line


def test_with_the_design_the_cell_is_also_beyond_the_rated_force(tmp_path):
    path = _with_cell(tmp_path, 63, 3, "1e300")
    found = [p for p in problems_of_rig_file(path, design=reference_design()) if p.severity == "error"]
    assert found and all(p.line == 63 and p.key == "column 'F_N'" for p in found)
    assert any("rated force" in p.message for p in found)


def test_the_shipped_bench_files_have_no_spike():
    for path in (BENCH, ROOT / "studies" / "examples" / "own_damper" / "pd28_bench_synthetic.csv"):
        assert [p for p in problems_of_rig_file(path) if p.severity == "error"] == [], path


def test_a_calibration_of_a_large_bench_file_shows_its_progress(short_tests, monkeypatch, capsys):
    @dataclasses.dataclass
    class Rows:
        t: np.ndarray

    bar = reproduce_module.progress_bar([Rows(np.zeros(1_000_000))], "start")
    assert not bar.disable  # 10^6 rows: a bar, not a silent minute
    bar.close()
    quiet = reproduce_module.progress_bar(short_tests, "start")
    assert quiet.disable
    quiet.close()
    monkeypatch.setattr(reproduce_module, "PROGRESS_SAMPLES", 0)  # this short record as if it were long
    capsys.readouterr()
    calibrate(reference_design(), short_tests, ["f_c", "Cd1"], max_step=2e-4)
    err = capsys.readouterr().err
    assert "calibration (377 bench samples)" in err and "simulated samples" in err
    for stage in ("convex first pass", "refinement (least squares)"):
        assert stage in err

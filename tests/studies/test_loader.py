"""Study files: validation on load, clear errors, exit code 2, nothing written."""

import subprocess
import sys
from pathlib import Path

import pytest

from workbench import studies
from workbench.cli import main
from workbench.errors import StudyFileError

ROOT = Path(__file__).resolve().parents[2]
GOOD = (ROOT / "studies" / "j6h36_characteristic.yaml").read_text()


def write(tmp_path, text, name="study.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_the_shipped_study_validates():
    module, config = studies.load_study(ROOT / "studies" / "j6h36_characteristic.yaml")
    assert config.excitation.frequency_Hz == 0.64


def test_unknown_key_suggests_the_closest(tmp_path):
    p = write(tmp_path, GOOD.replace("samples_per_cycle:", "samples_per_cycel:"))
    with pytest.raises(StudyFileError) as err:
        studies.load_study(p)
    msg = str(err.value)
    assert str(p) in msg and "excitation.samples_per_cycel" in msg and "did you mean 'samples_per_cycle'" in msg


def test_wrong_type_names_key_path_and_value(tmp_path):
    p = write(tmp_path, GOOD.replace("frequency_Hz: 0.64", "frequency_Hz: fast"))
    with pytest.raises(StudyFileError, match=r"excitation\.frequency_Hz.*'fast'"):
        studies.load_study(p)


def test_non_physical_override_names_the_parameter(tmp_path):
    p = write(tmp_path, GOOD.replace("T: 45.0", "d0: -0.0006"))
    with pytest.raises(StudyFileError, match=r"design\.overrides\.d0.*must be > 0"):
        studies.load_study(p)


def test_unknown_parameter_name_suggests(tmp_path):
    p = write(tmp_path, GOOD.replace("T: 45.0", "Cd_1: 0.7"))
    with pytest.raises(StudyFileError, match=r"did you mean 'Cd1'"):
        studies.load_study(p)


def test_unknown_kind_and_missing_file(tmp_path):
    with pytest.raises(StudyFileError, match=r"kind.*did you mean 'characteristic'"):
        studies.load_study(write(tmp_path, GOOD.replace("kind: characteristic", "kind: characteristik")))
    with pytest.raises(StudyFileError, match="not found"):
        studies.load_study(tmp_path / "nope.yaml")
    with pytest.raises(StudyFileError, match="not valid YAML"):
        studies.load_study(write(tmp_path, "kind: [unclosed"))


def test_excitation_beyond_the_stroke_is_refused(tmp_path):
    p = write(tmp_path, GOOD.replace("amplitude_m: 0.024619", "amplitude_m: 0.030"))
    with pytest.raises(StudyFileError, match=r"excitation\.amplitude_m.*beyond the damper's half stroke"):
        studies.load_study(p)


def test_cli_exit_code_2_one_message_nothing_written(tmp_path, capsys):
    p = write(tmp_path, GOOD.replace("cycles: 2", "cycles: two"))
    out = tmp_path / "out"
    assert main(["run", str(p), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err and "excitation.cycles" in err
    assert not out.exists()
    assert not list(tmp_path.glob(".out.staging-*"))


def test_cli_in_a_subprocess_has_no_traceback(tmp_path):
    p = write(tmp_path, "kind: characteristic\nexcitaton: {}\n")
    proc = subprocess.run([sys.executable, "-m", "workbench.cli", "run", str(p), "--out", str(tmp_path / "o")],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr and "did you mean 'excitation'" in proc.stderr
    assert not (tmp_path / "o").exists()


TABLE1 = ROOT / "tests" / "data" / "table1_ce.csv"  # the paper's Table 1


@pytest.mark.parametrize("spec", ["plate", "table", 0.31])
def test_valve_coefficients_from_number_plate_or_table(tmp_path, spec):
    if spec == "table":
        (tmp_path / "t1.csv").write_text(TABLE1.read_text())
        spec = "t1.csv"
    valve = f"  Ce: {spec}\n  Cw: plate\n  flow_network: physical"
    p = write(tmp_path, GOOD.replace("  flow_network: physical", valve))
    _, config = studies.load_study(p)
    design = config.design.build(p)
    expected = {"plate": (0.70, 0.80), "t1.csv": (0.3152, 0.3154), 0.31: (0.31, 0.31)}[spec]
    assert expected[0] <= design.Ce[0] <= expected[1]
    assert design.Cw[0] == pytest.approx(1.241e-9, rel=1e-3)  # Kirchhoff, uniform P over r0..r_s
    assert "plate" in design.info["Cw"].provenance.lower() or "kirchhoff" in design.info["Cw"].provenance.lower()


def test_bad_valve_coefficient_spec(tmp_path):
    p = write(tmp_path, GOOD.replace("  flow_network: physical", "  Cw: table.csv\n  flow_network: physical"))
    with pytest.raises(StudyFileError, match=r"design\.Cw"):
        studies.load_study(p)


def test_key_paths_keep_capitalised_parameter_names(tmp_path):
    p = write(tmp_path, GOOD.replace("T: 45.0", "T: [1, 2]"))
    with pytest.raises(StudyFileError) as err:
        studies.load_study(p)
    assert "design.overrides.T" in str(err.value)
    p = write(tmp_path, GOOD.replace("base: J6H36-02-00", "base: ''"))
    with pytest.raises(StudyFileError, match=r"design\.base"):
        studies.load_study(p)

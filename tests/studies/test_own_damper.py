"""The worked example of an engineer's own damper (studies/examples/own_damper/): every study on it runs,
its reports speak of it (never of the J6H36 or its JS-30 bench), and the same damper written in SI
gives the same numbers as the file in mm / MPa / mPa s."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from workbench.api import run_study
from workbench.damper import load_design

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "studies" / "examples" / "own_damper"
FOREIGN = ("J6H36", "JS-30", "j6h36")


def _si_design_file(folder: Path) -> Path:
    from tests.damper.test_design_files import si_version

    path = folder / "pd28_si.yaml"
    path.write_text(yaml.safe_dump(si_version(load_design(EXAMPLE / "pd28_damper.yaml")), sort_keys=False),
                    encoding="utf-8")
    return path


def _numeric_tables(report: Path) -> dict[str, pd.DataFrame]:
    out = {}
    for csv in sorted(report.glob("*.csv")):
        df = pd.read_csv(csv)
        num = df.select_dtypes("number")
        if num.size:
            out[csv.name] = num
    return out


@pytest.fixture(scope="module")
def example(tmp_path_factory):
    folder = tmp_path_factory.mktemp("own_damper")
    for f in EXAMPLE.iterdir():
        if f.is_file():
            shutil.copy(f, folder / f.name)
    _si_design_file(folder)
    return folder


@pytest.mark.parametrize("study", ["characteristic.yaml", "sobol.yaml"])
def test_the_example_in_mm_and_in_si_gives_the_same_report_numbers_and_names_only_itself(example, study):
    mm = example / f"mm_{Path(study).stem}"
    si = example / f"si_{Path(study).stem}"
    for base, out in (("pd28_damper.yaml", mm), ("pd28_si.yaml", si)):
        data = yaml.safe_load((example / study).read_text(encoding="utf-8"))
        data["design"]["base"] = base
        path = example / f"{out.name}.yaml"
        path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
        run_study(path, out)
    a, b = _numeric_tables(mm), _numeric_tables(si)
    assert a.keys() == b.keys() and a
    for name in a:
        np.testing.assert_allclose(b[name].to_numpy(float), a[name].to_numpy(float), rtol=1e-9, atol=1e-12,
                                   err_msg=name)
    for page in ("report.md", "report.html"):
        text = (mm / page).read_text(encoding="utf-8")
        assert "PD-28" in text or "pd28_damper.yaml" in text
        for word in FOREIGN:
            assert word not in text, (page, word)
        assert "Values the design file did not set" in text
        assert "valve_max_lift" in text  # a schema default the file left out, listed


def test_an_override_with_a_unit_is_the_same_override_in_si(example):
    from workbench.studies import load_study

    results = []
    for value in ("0.6 mm", 6.0e-4, {"value": 600, "unit": "um"}):
        data = yaml.safe_load((example / "characteristic.yaml").read_text(encoding="utf-8"))
        data["design"]["overrides"] = {"d0": value, "T": "313.15 K"}
        path = example / "override.yaml"
        path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
        _, config = load_study(path)
        design = config.design.build(path)
        results.append((float(design.params["d0"][0]), float(design.params["T"][0])))
    for d0, T in results:
        assert d0 == pytest.approx(6.0e-4, rel=1e-12)
        assert T == pytest.approx(40.0, abs=1e-9)  # 313.15 K is 40 degC


def test_an_override_in_a_unit_of_the_wrong_dimension_is_an_error_naming_the_key(example, capsys):
    from workbench.cli import main

    data = yaml.safe_load((example / "characteristic.yaml").read_text(encoding="utf-8"))
    data["design"]["overrides"] = {"d0": "0.6 MPa"}
    path = example / "bad_override.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert "design.overrides.d0" in err and "Traceback" not in err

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
        num = df.select_dtypes("number").dropna(axis=1, how="all")  # e.g. as_written: empty for an SI file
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


def _design_section(data: dict) -> dict:
    return data["dampers"]["nonlinear"] if data["kind"] == "pantograph_compare" else data["design"]


@pytest.mark.parametrize("study", ["characteristic.yaml", "sobol.yaml", "pantograph.yaml"])
def test_the_example_in_mm_and_in_si_gives_the_same_report_numbers_and_names_only_itself(example, study):
    mm = example / f"mm_{Path(study).stem}"
    si = example / f"si_{Path(study).stem}"
    for base, out in (("pd28_damper.yaml", mm), ("pd28_si.yaml", si)):
        data = yaml.safe_load((example / study).read_text(encoding="utf-8"))
        _design_section(data)["base"] = base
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
        assert "did not set" in text
        assert "valve_max_lift" in text  # a schema default the file left out, listed
        assert "Model fingerprint" in text


def test_the_crossover_variant_lists_what_it_inherits_and_names_only_itself(example):
    run_study(example / "crossover_characteristic.yaml", example / "crossover")
    text = (example / "crossover" / "report.md").read_text(encoding="utf-8")
    assert "PD-28 crossover valve" in text and "shim stack as built" in text
    for word in FOREIGN:
        assert word not in text
    from workbench.damper.design_show import not_set_by_file

    unset = not_set_by_file(load_design(example / "pd28_crossover.yaml"))
    assert len(unset) > 40  # every scalar, the holes and the outlets come from the PD-28
    overridden = yaml.safe_load((example / "crossover_characteristic.yaml").read_text())["design"]["overrides"]
    for name, provenance in unset:  # each one listed by name, with where it came from (unless the study set it)
        if name not in overridden:
            assert f"- `{name}`: {provenance}" in text, name


def test_the_calibration_of_the_example_recovers_its_truth_and_names_only_itself(example):
    result = run_study(example / "calibrate.yaml", example / "calibrated")
    for page in ("report.md", "report.html"):
        text = (example / "calibrated" / page).read_text(encoding="utf-8")
        assert "PD-28" in text
        for word in FOREIGN:
            assert word not in text, (page, word)
        assert "valve_max_lift" in text
    est = pd.read_csv(example / "calibrated" / "estimates.csv").set_index("parameter")
    truth = yaml.safe_load((example / "calibrate.yaml").read_text(encoding="utf-8"))["known_truth"]
    for name, value in truth.items():
        assert abs(est.loc[name, "estimate"] - value) <= 0.05 * value, (name, est.loc[name, "estimate"])
    assert result is not None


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


def test_the_valve_study_of_the_example_needs_no_table_and_names_only_itself(example):
    run_study(example / "ce.yaml", example / "ce")
    text = (example / "ce" / "report.md").read_text(encoding="utf-8")
    assert "PD-28" in text and "ce_table: null" in text
    for word in (*FOREIGN, "0.3153", "Table 1"):
        assert word not in text, word
    cw = pd.read_csv(example / "ce" / "cw.csv")
    assert not cw["source"].str.contains("table").any()


def test_the_redesign_of_the_example_writes_design_files_of_the_example_and_names_only_itself(example):
    out = example / "redesigned"
    data = yaml.safe_load((example / "redesign.yaml").read_text(encoding="utf-8"))
    data["search"]["storage"] = str(example / "redesign.journal")  # not runs/ under the working directory
    study = example / "redesign_here.yaml"
    study.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    run_study(study, out)
    for page in ("report.md", "report.html"):
        text = (out / page).read_text(encoding="utf-8")
        assert "PD-28" in text
        for word in FOREIGN:
            assert word not in text, (page, word)
    proposals = sorted((out / "designs").glob("P*.yaml"))
    assert proposals
    for path in proposals:
        design = load_design(path)  # a proposal is a design file any study loads
        assert design.params["D"][0] == pytest.approx(0.028) and design.params["s_a"][0] == pytest.approx(0.040)

"""workbench.run_study / study_config: the command line's pipeline from Python, with the report's
tables and figures handed back, and the study file's validation messages for configs built in Python."""

from __future__ import annotations

from pathlib import Path

import matplotlib.figure
import numpy as np
import pandas as pd
import pytest
import yaml

import workbench
from workbench.cli import main
from workbench.errors import StudyFileError

SMALL = {"kind": "characteristic", "name": "api_small",
         "design": {"base": "J6H36-02-00", "overrides": {"d0": 0.7e-3}},
         "excitation": {"amplitude_m": 24.619e-3, "frequency_Hz": 0.64, "samples_per_cycle": 500},
         "sweep": {"velocity_amplitudes_m_s": [0.05, 0.1]}, "compare_readings": False}


@pytest.fixture(scope="module")
def ran(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("api")
    return workbench.run_study(workbench.study_config(SMALL), out=tmp / "from_python"), tmp


def test_result_holds_the_reports_tables_figures_and_the_kinds_result(ran):
    res, tmp = ran
    assert res.kind == "characteristic" and res.report_dir == tmp / "from_python"
    assert res.report_html.is_file()
    # every table is the DataFrame its CSV was written from (full precision)
    assert {"loop_figures", "fv_characteristic", "sections_dynamic"} <= set(res.tables)
    for name, df in res.tables.items():
        back = pd.read_csv(res.report_dir / f"{name}.csv")
        assert list(back.columns) == [str(c) for c in df.columns], name
        for col in df.columns:
            if pd.api.types.is_float_dtype(df[col]):
                np.testing.assert_allclose(back[col].to_numpy(float), df[col].to_numpy(float), rtol=1e-9,
                                           err_msg=f"{name}.{col}")
    # one matplotlib Figure per PNG
    pngs = {p.stem for p in res.report_dir.glob("*.png")}
    assert set(res.figures) == pngs and all(isinstance(f, matplotlib.figure.Figure) for f in res.figures.values())
    # the kind's frozen Result, its attributes read through the StudyResult
    assert res.result.design.params["d0"][0] == pytest.approx(0.7e-3)
    peak = res.tables["loop_figures"].set_index("metric").loc["peak_extension_force", "dynamic"]
    assert res.dynamic.force[0, res.excitation.last_cycle()].max() == pytest.approx(peak, rel=1e-9)
    from workbench.reports.display import quantity

    assert quantity(peak, "N", of="peak_extension_force") in res.headline  # "18.95 kN": the display policy
    with pytest.raises(AttributeError, match="no attribute 'nonsense'"):
        res.nonsense  # noqa: B018


def test_jupyter_view_shows_the_summary_box_and_the_main_table(ran):
    res, _ = ran
    page = res._repr_html_()
    assert page.count('<div class="summary">') == 1 and "Verdict." in page and "Next step." in page
    assert "<b>loop_figures</b>" in page and "peak_extension_force" in page
    assert str(res.report_html) in page


def test_a_study_file_gives_the_same_report_as_the_command_line(ran, tmp_path, capsys):
    res, _ = ran
    study = tmp_path / "api_small.yaml"
    study.write_text(yaml.safe_dump(SMALL))
    from_file = workbench.run_study(study, out=tmp_path / "from_file")
    assert main(["run", str(study), "--out", str(tmp_path / "from_cli")]) == 0
    assert from_file.headline in capsys.readouterr().out
    for name in ("loop_figures.csv", "fv_characteristic.csv", "sections_dynamic.csv"):
        cli_bytes = (tmp_path / "from_cli" / name).read_bytes()
        assert (from_file.report_dir / name).read_bytes() == cli_bytes
        assert (res.report_dir / name).read_bytes() == cli_bytes  # built in Python: the same numbers


@pytest.mark.parametrize("edit", [
    lambda d: d["design"].update(overides={"d0": 0.7e-3}),                  # unknown key, with a suggestion
    lambda d: d["design"]["overrides"].update(d0=0.7),                      # mm typed as m: plausibility
    lambda d: d["sweep"].update(velocity_amplitudes_m_s=[0.1, -0.2]),       # a cross-field check
    lambda d: d["excitation"].update(velocity_amplitude_m_s=0.1),           # two rates
])
def test_configs_built_in_python_get_the_study_files_messages(tmp_path, edit):
    data = yaml.safe_load(yaml.safe_dump(SMALL))
    edit(data)
    study = tmp_path / "bad.yaml"
    study.write_text(yaml.safe_dump(data))
    with pytest.raises(StudyFileError) as from_file:
        workbench.run_study(study, out=tmp_path / "out_file")
    with pytest.raises(StudyFileError) as from_python:
        workbench.study_config(data)
    a, b = from_file.value, from_python.value
    assert (a.key_path, a.message, a.value) == (b.key_path, b.message, b.value)
    assert b.path == "api_small (built in Python)"
    assert not (tmp_path / "out_file").exists()


def test_an_edited_config_is_validated_again_and_nothing_is_written(tmp_path):
    cfg = workbench.study_config(SMALL)
    bad = cfg.model_copy(update={"design": cfg.design.model_copy(update={"overrides": {"d0": 0.7}})})
    with pytest.raises(StudyFileError, match=r"design\.overrides\.d0: .*did you mean 0\.7 mm"):
        workbench.run_study(bad, out=tmp_path / "never")
    assert not (tmp_path / "never").exists()
    with pytest.raises(TypeError, match="study file's path"):
        workbench.run_study(42)


def test_relative_paths_in_a_python_config_are_read_from_the_current_folder(tmp_path, monkeypatch):
    from workbench.damper import reference_design
    from workbench.identification.design_file import parameter_file, parameter_file_text

    d = reference_design()
    (tmp_path / "mine.yaml").write_text(parameter_file_text(parameter_file(d, name="mine", source="test")))
    monkeypatch.chdir(tmp_path)
    cfg = workbench.study_config(kind="characteristic", design={"base": "mine.yaml"})
    assert Path(cfg.design.base) == Path("mine.yaml")
    with pytest.raises(StudyFileError, match="neither a built-in design"):
        workbench.study_config(kind="characteristic", design={"base": "absent.yaml"})

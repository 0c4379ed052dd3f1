"""The pantograph_compare study: its file validates, bad keys are named, a short run writes the report."""

import math
from pathlib import Path

import pandas as pd
import pytest
import yaml

from workbench.errors import StudyFileError
from workbench.pantograph.parameter_set import DEFAULT_FILE
from workbench.reports.display import number
from workbench.reports.sections import relative_path
from workbench.studies import load_study, run_study

STUDY = Path(__file__).resolve().parents[2] / "studies" / "pantograph_compare.yaml"


def _write(tmp_path, changes: dict) -> Path:
    data = yaml.safe_load(STUDY.read_text())
    for key, value in changes.items():
        node = data
        *parents, last = key.split(".")
        for p in parents:
            node = node.setdefault(p, {})
        node[last] = value
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_shipped_study_file_validates():
    _, config = load_study(STUDY)
    # claim 2 is decided on the FE catenary; the lumped stiffness one is the quick cross-check
    assert config.operation.catenary.model == "finite_element"
    assert config.operation.cross_check.model == "stiffness"
    assert config.dampers.linear_C_N_s_per_m == 172e3
    assert config.lowering.exhausts[0] == "lowering_throttle"


@pytest.mark.parametrize("key, value, where", [
    ("pantograph.overrides", {"working_hight": 1.0}, "pantograph.overrides"),
    ("pantograph.overrides", {"working_height": 9.0}, "pantograph.overrides.working_height"),
    ("pantograph.overrides", {"damper_crank_angle": "30 mm"}, "pantograph.overrides.damper_crank_angle"),
    ("pantograph.overrides", {"damper_crank_angle": "30 blorps"}, "pantograph.overrides.damper_crank_angle"),
    ("installation", "no_such_installation.yaml", "installation"),
    ("operation.catenary.model", "beam", "operation.catenary.model"),
    ("operation.skip_spans", 20, "operation.skip_spans"),
    ("raising.t_end", 3.0, "raising.t_end"),
    ("lowering.exhausts", ["add"], "lowering.exhausts"),
    ("sensitivity.vent_time_constants_s", [1.0], "sensitivity.vent_time_constants_s"),
    ("sensitivity.crank_radius_scales", [0.0], "sensitivity.crank_radius_scales[0]"),
    ("claim_thresholds", {"softer_impact": 0.9}, "claim_thresholds"),
])
def test_bad_study_files_name_the_key(tmp_path, key, value, where):
    with pytest.raises(StudyFileError) as err:
        load_study(_write(tmp_path, {key: value}))
    assert where in str(err.value)


def test_the_installation_is_a_file_relative_to_the_study(tmp_path):
    shipped = yaml.safe_load(DEFAULT_FILE.read_text())
    shipped["name"] = "Test-pantograph"
    shipped["parameters"]["head_mass"]["value"] = 8.0
    (tmp_path / "inst").mkdir()
    (tmp_path / "inst" / "mine.yaml").write_text(yaml.safe_dump(shipped))
    path = _write(tmp_path, {"installation": "inst/mine.yaml", "pantograph.parameters": None,
                             "pantograph.overrides": {"damper_crank_angle": "76 deg"}})
    _, config = load_study(path)
    params = config.pantograph.build(path, config.installation)
    assert params.name == "Test-pantograph" and params.head_mass == 8.0
    assert params.damper_crank_angle == pytest.approx(math.radians(76.0), rel=1e-15)
    # a bare number in an override is in the file unit: degrees for an angle
    path = _write(tmp_path, {"pantograph.overrides": {"damper_crank_angle": 76}})
    _, config = load_study(path)
    assert config.pantograph.build(path, config.installation).damper_crank_angle == params.damper_crank_angle
    # the installation's own errors are named in the study's error, with their file and key
    shipped["parameters"]["head_mass"]["value"] = "8 blorps"
    (tmp_path / "inst" / "mine.yaml").write_text(yaml.safe_dump(shipped))
    with pytest.raises(StudyFileError, match=r"mine\.yaml:\d+: parameters\.head_mass: unknown unit") as err:
        load_study(_write(tmp_path, {"installation": "inst/mine.yaml"}))
    assert err.value.key_path == "installation"


@pytest.mark.slow
def test_short_run_writes_figures_tables_and_verdicts(tmp_path):
    # the quick lumped catenary keeps this test short (the FE runs are the study's own)
    path = _write(tmp_path, {
        "raising.t_end_s": 10.0, "lowering.t_end_s": 4.5,
        "operation.n_spans": 3, "operation.skip_spans": 1, "operation.speeds_km_h": [300.0],
        "operation.catenary": {"model": "stiffness"}, "operation.cross_check": None, "sensitivity.enabled": False,
    })
    out = run_study(path, tmp_path / "report")
    for name in ("fig10_raising.png", "fig11_operation.png", "fig12_lowering.png", "report.md", "report.html",
                 "raising.csv", "lowering.csv", "operation.csv", "claims.csv", "pantograph_parameters.csv",
                 "working_point.csv", "energy_balance.csv"):
        assert (out / name).exists(), name
    claims = pd.read_csv(out / "claims.csv")
    assert len(claims) == 3
    assert set(claims["verdict"]) <= {"reproduced", "partly", "not reproduced"}
    # claim 3's ratio is the lowering table's (normal lowering through the throttle), and the
    # report states the same number
    low = pd.read_csv(out / "lowering.csv").query("exhaust == 'lowering_throttle'").set_index("damper")
    ratio = low.loc["nonlinear", "lowering_time_s"] / low.loc["linear", "lowering_time_s"]
    measure = claims.loc[claims["claim"].str.startswith("3."), "measure"].iloc[0]
    assert number(ratio, 3) in measure  # ratios to 3 significant digits
    expected = "reproduced" if 0.4 <= ratio <= 0.6 else ("partly" if ratio < 1 else "not reproduced")
    assert claims.loc[claims["claim"].str.startswith("3."), "verdict"].iloc[0] == expected
    text = (out / "report.md").read_text()
    assert f"ratio {number(ratio, 3)}" in text
    # the report names the installation it ran
    assert "**DSA-representative**" in text and "parameters/dsa_representative.yaml" in text
    # the linear damper's lower-frame damping in the prose is C r^2 of the study's damper
    wp = pd.read_csv(out / "working_point.csv").iloc[0]
    assert f"C r^2 = {number(172e3 / wp.lever_dz_per_dx**2)} N s/m" in text


def test_the_report_names_a_users_installation(tmp_path):
    from types import SimpleNamespace

    from workbench.pantograph.installation import load_installation
    from workbench.studies.pantograph_compare.report import _installation_words

    shipped = _installation_words(SimpleNamespace(params=load_installation()))
    assert "**DSA-representative**" in shipped and "dsa_representative.yaml" in shipped
    data = yaml.safe_load(DEFAULT_FILE.read_text())
    data.update(name="Metro-SA2", source="drawings 12-345 and 12-346 of the metro pantograph")
    path = tmp_path / "metro.yaml"
    path.write_text(yaml.safe_dump(data))
    words = _installation_words(SimpleNamespace(params=load_installation(path)))
    assert "**Metro-SA2**" in words and f"`{relative_path(path)}`" in words and "drawings 12-345" in words
    assert "representative" not in words and "dsa_representative" not in words


def test_the_installation_and_the_damper_must_fit(tmp_path):
    # the frame laid out for a 50 mm stroke would drive a shorter damper past its ends: an error
    with pytest.raises(StudyFileError, match="past its ends") as err:
        load_study(_write(tmp_path, {"pantograph.overrides": {"damper_stroke": "60 mm", "damper_crank_radius": 0.07}}))
    assert err.value.key_path == "installation"
    # a longer design stroke than the mounting's: it fits, with a warning
    with pytest.warns(UserWarning, match="longer than the mounting"):
        load_study(_write(tmp_path, {"pantograph.overrides": {"damper_stroke": "40 mm", "damper_crank_radius": 0.05}}))

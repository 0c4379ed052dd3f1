"""Every study kind that runs the pantograph takes `installation:` and pantograph overrides in file units."""

import math
from pathlib import Path
from types import SimpleNamespace

import pytest
import yaml

from workbench import studies
from workbench.errors import StudyFileError
from workbench.pantograph.parameter_set import DEFAULT_FILE
from workbench.studies.base import validate

ROOT = Path(__file__).resolve().parents[2]

SOBOL = """\
kind: sensitivity
name: pantograph_sobol
design: {base: J6H36-02-00}
excitations:
  v010: {amplitude_m: 24.619e-3, velocity_amplitude_m_s: 0.10, samples_per_cycle: 100}
parameters:
  d0: {distribution: normal, tolerance: 0.02, unit: mm}
outputs: [lowering_time]
method: {name: sobol, N: 8, bootstrap: 10}
pantograph: {t_end: 4.0}
"""


def _installation(folder: Path, name: str, head_mass: float) -> str:
    data = yaml.safe_load(DEFAULT_FILE.read_text())
    data["name"] = name
    data["parameters"]["head_mass"]["value"] = head_mass
    folder.mkdir(exist_ok=True)
    (folder / "inst.yaml").write_text(yaml.safe_dump(data))
    return f"{folder.name}/inst.yaml"


def _sobol(tmp_path, **top) -> Path:
    data = yaml.safe_load(SOBOL)
    for key, value in top.items():
        node = data
        *parents, last = key.split(".")
        for p in parents:
            node = node.setdefault(p, {})
        node[last] = value
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_a_sensitivity_study_runs_its_installation_with_overrides_in_degrees(tmp_path):
    rel = _installation(tmp_path / "pantos", "Sobol-pantograph", 8.5)
    path = _sobol(tmp_path, installation=rel, **{"pantograph.params": {"damper_crank_angle": "76 deg"}})
    _, config = studies.load_study(path)
    params = config.pantograph.keyword_arguments(path, config.installation)["params"]
    assert params.name == "Sobol-pantograph" and params.head_mass == 8.5
    assert params.damper_crank_angle == pytest.approx(math.radians(76.0), rel=1e-15)
    # the same angle as a bare number (degrees, the file unit) and in radians
    for written in (76, f"{math.radians(76.0)!r} rad", {"value": 76, "unit": "deg"}):
        spec = config.pantograph.model_copy(update={"params": {"damper_crank_angle": written}})
        assert spec.keyword_arguments(path, config.installation)["params"] == params
    # the report's method lines name the installation and the overrides as written
    words = config.pantograph.described(config.installation)
    assert rel in words and "'76 deg'" in words
    assert "shipped representative" in studies.load_study(_sobol(tmp_path))[1].pantograph.described(None)


@pytest.mark.parametrize(("changes", "key"), [
    ({"installation": "missing.yaml"}, "installation"),
    ({"pantograph.params": {"damper_crank_angle": "30 mm"}}, "pantograph.params.damper_crank_angle"),
    ({"pantograph.params": {"damper_crank_angle": "400 deg"}}, "pantograph.params.damper_crank_angle"),
    ({"pantograph.params": {"head_mas": 9.0}}, "pantograph.params.head_mas"),
])
def test_a_sensitivity_study_names_a_bad_installation_or_override(tmp_path, changes, key):
    with pytest.raises(StudyFileError) as err:
        studies.load_study(_sobol(tmp_path, **changes))
    assert err.value.key_path == key


def test_a_redesign_study_takes_its_installation_and_override_units(tmp_path):
    from workbench.studies.optimize.problem import Problem
    from workbench.studies.optimize.schema import Config

    data = yaml.safe_load((ROOT / "studies" / "j6h36_redesign.yaml").read_text())
    data["installation"] = _installation(tmp_path / "pantos", "Redesign-pantograph", 9.5)
    data.setdefault("pantograph", {})["params"] = {"damper_crank_angle": 76}
    path = tmp_path / "redesign.yaml"
    config = validate(Config, data, path)
    options = Problem.pantograph_options.fget(SimpleNamespace(config=config, path=path))
    params = options["params"]
    assert params.name == "Redesign-pantograph" and params.head_mass == 9.5
    assert params.damper_crank_angle == pytest.approx(math.radians(76.0), rel=1e-15)


def test_a_pantograph_value_is_not_a_sobol_parameter_and_the_error_says_where_it_goes(tmp_path):
    path = _sobol(tmp_path, **{"parameters.damper_crank_angle": {"bounds": [70, 80], "unit": "deg"}})
    with pytest.raises(StudyFileError, match="pantograph.params") as err:
        studies.load_study(path)
    assert err.value.key_path == "parameters.damper_crank_angle"

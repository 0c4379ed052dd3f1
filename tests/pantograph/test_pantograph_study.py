"""The pantograph_compare study: its file validates, bad keys are named, a short run writes the report."""

from pathlib import Path

import pandas as pd
import pytest
import yaml

from workbench.errors import StudyFileError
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
    assert config.operation.catenary.model == "stiffness"
    assert config.dampers.linear_C_N_s_per_m == 172e3


@pytest.mark.parametrize("key, value, where", [
    ("pantograph.overrides", {"working_hight": 1.0}, "pantograph.overrides"),
    ("pantograph.overrides", {"working_height": 9.0}, "pantograph.overrides.working_height"),
    ("operation.catenary.model", "beam", "operation.catenary.model"),
    ("operation.skip_spans", 20, "operation.skip_spans"),
    ("raising.t_end", 3.0, "raising.t_end"),
])
def test_bad_study_files_name_the_key(tmp_path, key, value, where):
    with pytest.raises(StudyFileError) as err:
        load_study(_write(tmp_path, {key: value}))
    assert where in str(err.value)


def test_short_run_writes_figures_tables_and_verdicts(tmp_path):
    path = _write(tmp_path, {
        "raising.t_end_s": 7.0, "lowering.t_end_s": 2.0,
        "operation.n_spans": 3, "operation.skip_spans": 1, "operation.speeds_km_h": [300.0],
        "operation.cross_check": None, "sensitivity.enabled": False,
    })
    out = run_study(path, tmp_path / "report")
    for name in ("fig10_raising.png", "fig11_operation.png", "fig12_lowering.png", "report.md", "report.html",
                 "raising.csv", "lowering.csv", "operation.csv", "claims.csv", "pantograph_parameters.csv"):
        assert (out / name).exists(), name
    claims = pd.read_csv(out / "claims.csv")
    assert len(claims) == 3
    assert set(claims["verdict"]) <= {"reproduced", "partly", "not reproduced"}
    text = (out / "report.md").read_text()
    assert "lowering-time ratio" in text and "nearly in half" in text

"""The ``ce_identification`` study with a compression stack as built (``shim_stack``): its lift
curve is reported, and the damper is simulated once more on the stack's lift table."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from workbench import studies
from workbench.cli import main

sys.path.insert(0, str(Path(__file__).parent))
from test_ce_study import _copy_study  # noqa: E402

CROSSOVER = """shim_stack:
  clamp_radius: 2.6 mm
  shims:
    - {diameter: 16 mm, thickness: 0.2 mm}
    - {diameter: 10 mm, thickness: 0.1 mm}
    - {diameter: 16 mm, thickness: 0.3 mm}
    - {diameter: 14 mm, thickness: 0.3 mm}
stack_curve_MPa: [0.05, 0.1, 0.15, 1.0, 1.5, 2.0]
"""


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("ce_stack")
    study = _copy_study(tmp, [("samples_per_cycle: 2000", "samples_per_cycle: 400"),
                              ("  - {label: \"Table 1 Ce and Table 1 Cw (FEA absolute lift)\", Ce: data/table1_ce.csv, "
                               "Cw: data/table1_ce.csv}\n", "")])
    study.write_text(study.read_text() + CROSSOVER)
    return study, studies.run_study(study, tmp / "report")


def test_stack_curve_shows_the_crossover_knee(run):
    _, out = run
    curve = pd.read_csv(out / "stack_curve.csv")
    k = curve["stiffness_MPa_per_mm"].to_numpy()
    assert k[1] == pytest.approx(k[0], rel=1e-6) and k[-1] > 1.8 * k[0]  # soft, then stiff once the gap closes
    assert np.all(np.diff(curve["lift_um"]) > 0.0)
    assert {"shim1_stress_MPa", "shim4_stress_MPa"} <= set(curve.columns)
    assert (out / "stack_curve.png").exists()
    text = (out / "report.md").read_text()
    assert "## The compression stack: lift against pressure" in text and "a knee" in text


def test_damper_case_on_the_stack_table(run):
    _, out = run
    dmp = pd.read_csv(out / "damper_effect.csv").set_index("case")
    assert "as-built stack (lift table)" in dmp.index and dmp["converged"].all()
    stack, paper = dmp.loc["as-built stack (lift table)"], dmp.iloc[0]
    # the as-built stack is softer than the five 0.5 mm shims: a larger lift at a lower plateau
    assert stack["valve_lift_at_max_pressure_um"] > 0.0
    assert stack["compression_plateau_N"] != pytest.approx(paper["compression_plateau_N"], rel=1e-3)


def test_impossible_stack_names_the_study_key(tmp_path, capsys):
    study = _copy_study(tmp_path)
    study.write_text(study.read_text() + CROSSOVER.replace("{diameter: 14 mm", "{diameter: 18 mm"))
    assert main(["validate", str(study)]) == 2
    err = capsys.readouterr().err
    assert "shim_stack" in err and "larger than the face shim" in err and "Traceback" not in err

"""The PD-28 example's studies on its crossover stack as built (studies/examples/own_damper/): a Sobol
study and a redesign that vary the crossover shim's diameter, run scaled down; the redesign's
proposals are design files whose stacks come from the shim catalogue."""

from __future__ import annotations

import shutil
from pathlib import Path

import pandas as pd
import yaml

from workbench.api import run_study
from workbench.damper import load_design
from workbench.damper.stack_batch import stack_of

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "studies" / "examples" / "own_damper"


def _copy(tmp_path: Path) -> Path:
    for f in EXAMPLE.iterdir():
        if f.is_file() and f.suffix == ".yaml":
            shutil.copy(f, tmp_path / f.name)
    return tmp_path


def test_the_crossover_sobol_study_ranks_the_crossover_diameter(tmp_path):
    folder = _copy(tmp_path)
    data = yaml.safe_load((folder / "crossover_sobol.yaml").read_text(encoding="utf-8"))
    data["method"].update(N=8, bootstrap=10)  # 32 samples, each its own stack: 17 grid solves, interpolated
    data["excitations"]["v030"]["samples_per_cycle"] = 150
    data["parameters"].pop("shim[0].thickness")
    data["uncertainty"] = {"band": None}
    path = folder / "small_sobol.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    run_study(path, folder / "sobol")
    text = (folder / "sobol" / "report.md").read_text(encoding="utf-8")
    assert "crossover.diameter" in text
    assert "lift tables from 17 contact solves on a 17 grid" in text  # interpolated: cheaper than 32 solves
    indices = pd.read_csv(next((folder / "sobol").glob("*indices*.csv")))
    assert {"crossover.diameter", "T"} <= set(indices.astype(str).to_numpy().ravel())


def test_the_crossover_redesign_proposes_stacks_from_the_catalogue(tmp_path):
    folder = _copy(tmp_path)
    data = yaml.safe_load((folder / "crossover_redesign.yaml").read_text(encoding="utf-8"))
    data["shim_catalogue"].update(diameters=[5, 8], thicknesses=[0.4])
    data["search"].update(trials=6, batch_size=6, population_size=6, samples_per_cycle=150,
                          storage=str(folder / "redesign.journal"))
    data["proposals"].update(count=1, candidates=2)
    path = folder / "small_redesign.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    run_study(path, folder / "redesign")
    text = (folder / "redesign" / "report.md").read_text(encoding="utf-8")
    assert "shim bending stress" in text
    proposals = sorted((folder / "redesign" / "designs").glob("P*.yaml"))
    assert proposals
    for p in proposals:
        stack = stack_of(load_design(p))
        assert stack is not None and round(2e3 * stack.outer_radii[1], 9) in (5.0, 8.0)
        assert round(1e3 * stack.thicknesses[2], 9) == 0.4

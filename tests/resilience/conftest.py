"""Small copies of the shipped studies for the fault and concurrency tests."""

from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]


def small_redesign(tmp_path: Path, *, trials: int = 30, batch: int = 10, name: str = "redesign_small",
                   storage: str | None = None, sampler: str = "auto") -> Path:
    """The shipped redesign at a few trials: one objective (envelope violation), nominal condition
    only, coarse sampling, no tolerances, no pantograph, no convex seed (seconds per run)."""
    data = yaml.safe_load((ROOT / "studies" / "j6h36_redesign.yaml").read_text())
    data["name"] = name
    for env in data["envelopes"]:
        env["csv"] = str(ROOT / "studies" / "data" / Path(env["csv"]).name)
    data["excitations"]["v010"]["samples_per_cycle"] = 400
    data["robust"] = {"conditions": [data["robust"]["conditions"][0]]}
    data["objectives"] = [{"output": "envelope_violation", "robust": "worst"}]
    data.pop("tolerances", None)
    data["pantograph"] = {"compare": False}
    data["search"].update({"trials": trials, "batch_size": batch, "samples_per_cycle": 100, "sampler": sampler,
                           "storage": storage or str(tmp_path / "runs" / f"{name}.journal")})
    data["search"]["convex_seed"] = {"enabled": False}
    data["proposals"].update({"count": 1, "candidates": 2, "importance": {"enabled": False}})
    tmp_path.mkdir(parents=True, exist_ok=True)
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def small_sobol(tmp_path: Path, *, chunk_size: int = 64, N: int = 16, name: str = "sobol_small") -> Path:
    """The shipped Sobol study at four parameters, one excitation, three outputs."""
    data = yaml.safe_load((ROOT / "studies" / "j6h36_sobol.yaml").read_text())
    data["name"] = name
    data["chunk_size"] = chunk_size
    data["method"]["N"] = N
    data["method"].pop("convergence", None)
    keep = ["d0", "d1", "T", "Cd1"]
    data["parameters"] = {k: v for k, v in data["parameters"].items() if k in keep}
    for ex in data["excitations"].values():
        ex["samples_per_cycle"] = 400
    data["excitations"] = {"v010": data["excitations"]["v010"]}
    data["outputs"] = ["peak_extension_force@v010", "compression_plateau@v010", "energy_per_cycle@v010"]
    data.pop("envelopes", None)
    data.pop("limits", None)
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


@pytest.fixture
def make_redesign():
    return small_redesign


@pytest.fixture
def make_sobol():
    return small_sobol

"""Small copies of the shipped studies for the fault and concurrency tests."""

from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]


def small_redesign(tmp_path: Path, *, trials: int = 30, batch: int = 10, name: str = "redesign_small",
                   storage: str | None = None, sampler: str = "auto",
                  population: int | None = None) -> Path:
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
    if population is not None:
        data["search"]["population_size"] = population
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


def faulted(fault: str, **extra) -> dict:
    """The environment of a run that signals itself at a known point (``WORKBENCH_FAULT``, see
    :func:`workbench.processes.fault_point`), with figure workers off unless ``extra`` says."""
    import os

    return {**os.environ, "PYTHONUNBUFFERED": "1", "WORKBENCH_FIGURE_WORKERS": "0", "WORKBENCH_FAULT": fault,
            **{k: str(v) for k, v in extra.items()}}


def wait_stopped(proc, timeout: float = 300.0) -> None:
    """Wait until ``proc`` froze itself (``WORKBENCH_FAULT=stop-...``: state T in /proc); fail if it
    ended or ``timeout`` passed first (only a hung run takes that long)."""
    import time

    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        assert proc.poll() is None, f"the run ended (exit {proc.returncode}) before its fault point"
        try:
            with open(f"/proc/{proc.pid}/stat") as fh:
                if fh.read().rsplit(")", 1)[1].split()[0] == "T":
                    return
        except OSError:
            pass
        time.sleep(0.02)
    raise AssertionError("the run did not reach its fault point")


@pytest.fixture(name="faulted")
def _faulted_fixture():
    return faulted


@pytest.fixture(name="wait_stopped")
def _wait_stopped_fixture():
    return wait_stopped

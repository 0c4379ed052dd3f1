"""Interrupted studies resume without recomputation; executors give identical tables."""

import signal
import subprocess
import sys
from pathlib import Path

import pytest

from workbench.studies import run_study


def csv_bytes(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.glob("*.csv"))}


@pytest.mark.slow
def test_a_killed_study_resumes_without_recomputing(tmp_path, make_sobol, faulted):
    study = make_sobol(tmp_path, chunk_size=16, N=128)
    reports = tmp_path / "reports"
    out = reports / "sobol_small"
    cache = reports / ".cache" / "sobol_small"
    cmd = [sys.executable, "-m", "workbench.cli", "run", str(study), "--out", str(out)]
    # kill -9 by the run itself once its third chunk is cached (workbench.processes.fault_point)
    proc = subprocess.run(cmd, env=faulted("kill-after-chunk:3"), capture_output=True, timeout=900)
    assert proc.returncode == -signal.SIGKILL, proc.stderr[-2000:]
    assert not out.exists()  # nothing half-written: the report only appears when the study is done
    done_before = {p.name: p.stat().st_mtime_ns for p in cache.glob("*.npz")}
    assert len(done_before) == 3
    total_chunks = 128 * (4 + 2) // 16
    assert len(done_before) < total_chunks
    # resume in this process
    run_study(study, out)
    after = {p.name: p.stat().st_mtime_ns for p in cache.glob("*.npz")}
    assert len(after) == total_chunks
    assert all(after[k] == v for k, v in done_before.items())  # finished chunks were not recomputed
    # and the tables equal those of an uninterrupted run without any cache
    fresh = run_study(study, tmp_path / "elsewhere" / "sobol_small")
    assert csv_bytes(out) == csv_bytes(fresh)


@pytest.mark.slow
def test_dask_local_cluster_gives_byte_identical_tables(tmp_path, make_sobol):
    distributed = pytest.importorskip("distributed")
    study = make_sobol(tmp_path, chunk_size=64, N=32)
    local = run_study(study, tmp_path / "local" / "s")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        address = cluster.scheduler_address.replace("tcp://", "dask://")
        remote = run_study(study, tmp_path / "dask" / "s", {"executor": address})
    assert csv_bytes(local) == csv_bytes(remote)


def test_processes_executor_gives_byte_identical_tables(tmp_path, make_sobol):
    study = make_sobol(tmp_path, chunk_size=64, N=16)
    a = run_study(study, tmp_path / "a" / "s")
    b = run_study(study, tmp_path / "b" / "s", {"executor": "processes:2"})
    assert csv_bytes(a) == csv_bytes(b)


def test_bad_executor_option_is_a_clean_error(tmp_path, make_sobol, capsys):
    from workbench.cli import main

    study = make_sobol(tmp_path, N=8)
    assert main(["run", str(study), "--out", str(tmp_path / "o"), "--executor", "cluster!"]) == 2
    assert "--executor" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()

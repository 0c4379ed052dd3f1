"""A redesign search stopped and resumed, or run by several processes at once: no repeated trial,
exactly the budget, the same tables as one uninterrupted run."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import optuna
import pytest

from workbench.studies import load_study, optimize, run_study

# tables that depend on where the time went, not on the results
TIMING_TABLES = {"search_stats.csv"}


def _tables(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.glob("*.csv")) if p.name not in TIMING_TABLES}


def _finished(study: Path):
    module, config = load_study(study)
    problem = optimize.Problem(config, study)
    s = optuna.load_study(study_name=problem.study_name(), storage=optimize_storage(problem))
    return [t for t in s.trials if t.state.is_finished()]


def optimize_storage(problem):
    from workbench.optimization.search import open_storage

    return open_storage(problem.storage_location())


def _repeats(trials) -> int:
    seen, repeats = set(), 0
    for t in trials:
        key = tuple(sorted(t.params.items()))
        repeats += key in seen
        seen.add(key)
    return repeats


@pytest.fixture(autouse=True)
def _no_figure_workers(monkeypatch):
    monkeypatch.setenv("WORKBENCH_FIGURE_WORKERS", "0")


def test_a_search_stopped_after_a_batch_resumes_where_it_stopped(tmp_path, make_redesign):
    """Stopped after its first batch (the journal then holds that batch whole), resumed with the
    same command: the same trials and tables as an uninterrupted run; before, the resumed sampler
    started again from the study seed and repeated the first batch's parameters."""
    whole = run_study(make_redesign(tmp_path / "a", trials=30, batch=10), tmp_path / "a" / "out")
    stopped = make_redesign(tmp_path / "b", trials=10, batch=10)
    run_study(stopped, tmp_path / "b" / "first")  # a study that ends after one batch...
    resumed_file = make_redesign(tmp_path / "b", trials=30, batch=10)  # ...then the full budget: same study
    resumed = run_study(resumed_file, tmp_path / "b" / "out")
    trials = _finished(resumed_file)
    assert len(trials) == 30 and _repeats(trials) == 0
    a, b = _tables(whole), _tables(resumed)
    assert a.keys() == b.keys()
    assert [k for k in a if a[k] != b[k]] == []


@pytest.mark.slow
@pytest.mark.parametrize("fault,sampler", [("kill-after-trial:10", "nsga2"), ("sigint-after-trial:20", "nsga2"),
                                           ("kill-after-trial:10", "tpe")])
def test_killed_or_interrupted_then_the_same_command(tmp_path, make_redesign, faulted, fault, sampler):
    """kill -9 (or Ctrl-C) once a batch is stored, then the same command: every trial -- the first
    ones after the resume included -- and every table equal an uninterrupted run's (each batch
    reseeds the sampler from the study seed and its position; NSGA-II's population is the storage's)."""
    study = make_redesign(tmp_path, trials=40, batch=10, sampler=sampler, population=10)
    cmd = [sys.executable, "-m", "workbench.cli", "run", str(study), "--out", str(tmp_path / "out")]
    first = subprocess.run(cmd, env=faulted(fault), capture_output=True, text=True, timeout=900)
    assert first.returncode == (-signal.SIGKILL if fault.startswith("kill") else 130), first.stderr[-2000:]
    assert len(_finished(study)) == int(fault.rsplit(":", 1)[1])  # whole batches only, stopped where meant
    env = dict(os.environ, WORKBENCH_FIGURE_WORKERS="0")
    subprocess.run(cmd, check=True, env=env, capture_output=True)
    trials = _finished(study)
    whole_file = make_redesign(tmp_path / "w", trials=40, batch=10, sampler=sampler, population=10)
    whole = run_study(whole_file, tmp_path / "w" / "out")
    assert len(trials) == 40
    assert [t.params for t in _finished(whole_file)] == [t.params for t in trials]  # trial k is trial k
    if sampler == "tpe":
        assert _repeats(trials) == 0  # (NSGA-II's crossover may give a child equal to a parent, resumed or not)
    a, b = _tables(whole), _tables(tmp_path / "out")
    assert [k for k in a if a[k] != b[k]] == []


def test_a_second_run_of_a_running_study_is_refused(tmp_path, make_redesign, capsys):
    from workbench.cli import main
    from workbench.studies import _run_lock

    study = make_redesign(tmp_path, trials=10, batch=10)
    out = tmp_path / "reports" / "redesign_small"
    out.parent.mkdir(parents=True)
    with _run_lock(out, study):  # the first run, still going
        assert main(["run", str(study), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "another run of this study" in err[0] and "workbench worker" in err[0]
    assert _finished_or_none(study) == 0 and not out.exists()


def _finished_or_none(study):
    journal = study.parent / "runs" / "redesign_small.journal"
    return 0 if not journal.exists() else len(_finished(study))


@pytest.mark.slow
def test_two_runs_at_once_on_one_storage_make_exactly_the_budget(tmp_path, make_redesign):
    """Two runs into different report folders share the storage: the budget holds across them."""
    study = make_redesign(tmp_path, trials=40, batch=10)
    env = dict(os.environ, WORKBENCH_FIGURE_WORKERS="0")
    procs = [subprocess.Popen([sys.executable, "-m", "workbench.cli", "run", str(study), "--out",
                               str(tmp_path / f"out{k}")], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True, env=env) for k in range(2)]
    for p in procs:
        _, err = p.communicate(timeout=600)
        assert p.returncode == 0, err[-2000:]
    trials = _finished(study)
    assert len(trials) == 40 and _repeats(trials) == 0
    a, b = _tables(tmp_path / "out0"), _tables(tmp_path / "out1")
    assert a["trials.csv"] == b["trials.csv"]  # each report waited for the other's trials


@pytest.mark.slow
def test_sqlite_run_and_two_workers_make_exactly_the_budget(tmp_path, make_redesign):
    db = tmp_path / "runs" / "s.db"
    db.parent.mkdir()
    study = make_redesign(tmp_path, trials=60, batch=10, storage=f"sqlite:///{db}")
    env = dict(os.environ, WORKBENCH_FIGURE_WORKERS="0")
    base = [sys.executable, "-m", "workbench.cli"]
    procs = [subprocess.Popen(base + ["run", str(study), "--out", str(tmp_path / "out")], env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)]
    time.sleep(0.5)  # all three start together: one creates the study, the others load it
    procs += [subprocess.Popen(base + ["worker", str(study)], env=env, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True) for _ in range(2)]
    for p in procs:
        _, err = p.communicate(timeout=600)
        assert p.returncode == 0, err[-2000:]
    trials = _finished(study)
    assert len(trials) == 60 and _repeats(trials) == 0


def test_a_storage_folder_that_cannot_be_written_is_one_line(tmp_path, make_redesign, capsys, monkeypatch):
    from workbench.cli import main

    study = make_redesign(tmp_path, trials=10, batch=10)
    runs = tmp_path / "runs"
    runs.mkdir()
    real = os.access
    monkeypatch.setattr(os, "access", lambda p, mode, _r=real: False if str(p) == str(runs) else _r(p, mode))
    assert main(["run", str(study), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(runs) in err[0] and "not writable" in err[0]
    assert not (tmp_path / "out").exists() and list(runs.iterdir()) == []

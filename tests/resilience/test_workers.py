"""Two `workbench worker` processes on one optuna journal: every trial counted once."""

import subprocess
import sys
from pathlib import Path

import optuna
import pytest

from workbench.studies import load_study

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.slow
def test_two_worker_processes_share_one_journal(tmp_path):
    text = (ROOT / "studies" / "j6h36_redesign.yaml").read_text()
    text = text.replace("samples_per_cycle: 2000", "samples_per_cycle: 400")
    text = text.replace("csv: data/", f"csv: {ROOT / 'studies' / 'data'}/")
    journal = tmp_path / "shared.journal"
    text = text.replace("storage: null", f"storage: {journal}")
    study = tmp_path / "redesign.yaml"
    study.write_text(text)
    cmd = [sys.executable, "-m", "workbench.cli", "worker", str(study), "--trials", "30"]
    procs = [subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for _ in range(2)]
    outs = [p.communicate(timeout=600) for p in procs]
    for p, (_, err) in zip(procs, outs):
        assert p.returncode == 0, err[-2000:]
    from workbench.studies import optimize

    _, config = load_study(study)
    storage = optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(str(journal)))
    trials = optuna.load_study(study_name=optimize.Problem(config, study).study_name(), storage=storage).trials
    finished = [t for t in trials if t.state.is_finished()]
    assert len(finished) == 60
    uids = [t.user_attrs.get("uid") for t in finished]
    assert None not in uids and len(set(uids)) == 60  # no trial written twice, none lost
    assert len({t.number for t in trials}) == len(trials)

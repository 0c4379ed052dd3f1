"""The optuna journal under torn writes and full disks: the intact trials stay reachable."""

import errno
import os
import warnings

import optuna
import pytest

from workbench.optimization.search import open_storage
from workbench.optimization.storage import split_intact


def _journal_with_trials(path, n=5):
    storage = open_storage(path)
    study = optuna.create_study(storage=storage, study_name="s")
    for i in range(n):
        study.add_trial(optuna.trial.create_trial(params={"x": float(i)}, distributions={
            "x": optuna.distributions.FloatDistribution(0, 10)}, value=float(i)))
    return path


def _trials(path):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        study = optuna.load_study(study_name="s", storage=open_storage(path))
        return [t.params["x"] for t in study.trials], [str(w.message) for w in caught]


def test_a_torn_last_record_is_set_aside_and_the_study_resumes(tmp_path):
    path = _journal_with_trials(tmp_path / "s.journal")
    data = path.read_bytes()
    cut = data[:-40]  # the last record cut in half (as a full disk leaves it)
    path.write_bytes(cut)
    xs, messages = _trials(path)
    assert xs == [0.0, 1.0, 2.0, 3.0]
    assert len(messages) == 1 and str(path) + ".torn" in messages[0] and "intact" in messages[0]
    assert (tmp_path / "s.journal.torn").read_bytes() == cut[cut.rfind(b"\n") + 1:]
    # the next run appends after the intact records, and every later run reads them all
    study = optuna.load_study(study_name="s", storage=open_storage(path))
    study.add_trial(optuna.trial.create_trial(params={"x": 9.0}, distributions={
        "x": optuna.distributions.FloatDistribution(0, 10)}, value=9.0))
    xs, messages = _trials(path)
    assert xs == [0.0, 1.0, 2.0, 3.0, 9.0] and messages == []


def test_a_record_appended_after_a_torn_one_is_recovered(tmp_path):
    """What optuna's own backend leaves behind: a batch appended onto the broken line."""
    path = _journal_with_trials(tmp_path / "s.journal")
    lines = path.read_bytes().splitlines(keepends=True)
    merged = b"".join(lines[:-3]) + lines[-3][:30] + lines[-2] + lines[-1]  # torn x=2, then x=3 after it
    path.write_bytes(merged)
    with pytest.raises(ValueError):  # optuna alone cannot read it
        optuna.load_study(study_name="s", storage=optuna.storages.JournalStorage(
            optuna.storages.journal.JournalFileBackend(str(path))))
    xs, messages = _trials(path)
    assert xs == [0.0, 1.0, 3.0, 4.0]
    assert len(messages) == 1 and "recovered" in messages[0]


def test_split_intact_keeps_every_decodable_line():
    keep, aside, salvaged = split_intact(b'{"op_code":1}\n{"op_co{"op_code":2}\n{"op_code":3')
    assert keep == b'{"op_code":1}\n{"op_code":2}\n'
    assert aside == b'{"op_co\n{"op_code":3' and salvaged == 1


def test_a_write_that_fails_leaves_the_journal_readable(tmp_path, monkeypatch):
    path = _journal_with_trials(tmp_path / "s.journal")
    size = path.stat().st_size
    study = optuna.load_study(study_name="s", storage=open_storage(path))
    real_fsync = os.fsync

    def full_disk(fd):  # the bytes went out, then the disk is full
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "fsync", full_disk)
    with pytest.raises(OSError):
        study.add_trial(optuna.trial.create_trial(params={"x": 7.0}, distributions={
            "x": optuna.distributions.FloatDistribution(0, 10)}, value=7.0))
    monkeypatch.setattr(os, "fsync", real_fsync)
    assert path.stat().st_size == size
    xs, messages = _trials(path)
    assert xs == [0.0, 1.0, 2.0, 3.0, 4.0] and messages == []


def test_journal_files_get_the_users_umask(tmp_path):
    old = os.umask(0o022)
    try:
        path = _journal_with_trials(tmp_path / "s.journal")
    finally:
        os.umask(old)
    assert path.stat().st_mode & 0o777 == 0o644

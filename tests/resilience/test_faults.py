"""The fault-injection hook (``WORKBENCH_FAULT``, :func:`workbench.processes.fault_point`) fires at
the point and count it names, once, and nowhere else; a malformed value names what is allowed."""

import signal

import pytest

from workbench import processes


@pytest.fixture
def sent(monkeypatch):
    got = []
    monkeypatch.setattr(processes, "_fault_counts", {})
    monkeypatch.setattr(processes.os, "kill", lambda pid, sig: got.append((pid, sig)))
    return got


def test_after_the_third_chunk_and_only_then(monkeypatch, sent):
    monkeypatch.setenv("WORKBENCH_FAULT", "kill-after-chunk:3")
    for k in range(1, 6):
        processes.fault_point("after-trial", 1)  # another point: ignored
        processes.fault_point("after-chunk", 1)
        assert len(sent) == (k >= 3)
    assert sent == [(processes.os.getpid(), signal.SIGKILL)]


def test_trials_count_in_batches(monkeypatch, sent):
    monkeypatch.setenv("WORKBENCH_FAULT", "stop-after-trial:15")
    processes.fault_point("after-trial", 10)
    assert sent == []
    processes.fault_point("after-trial", 10)  # the batch holding trial 15
    processes.fault_point("after-trial", 10)
    assert [s for _, s in sent] == [signal.SIGSTOP]


def test_a_phase_fires_once(monkeypatch, sent):
    monkeypatch.setenv("WORKBENCH_FAULT", "sigterm-in-phase:figures")
    processes.fault_point("in-phase", "tables")
    processes.fault_point("in-phase", "figures")
    processes.fault_point("in-phase", "figures")
    assert [s for _, s in sent] == [signal.SIGTERM]


def test_unset_does_nothing(monkeypatch, sent):
    monkeypatch.delenv("WORKBENCH_FAULT", raising=False)
    processes.fault_point("after-chunk", 100)
    assert sent == []


@pytest.mark.parametrize("spec", ["kill", "boom-after-chunk:1", "kill-after-lunch:1", "kill-after-chunk:0",
                                  "kill-after-chunk:x", "kill-in-phase:"])
def test_a_malformed_value_names_what_is_allowed(monkeypatch, sent, spec):
    monkeypatch.setenv("WORKBENCH_FAULT", spec)
    with pytest.raises(ValueError, match="WORKBENCH_FAULT"):
        processes.fault_point("after-chunk", 1)
    assert sent == []

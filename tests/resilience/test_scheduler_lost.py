"""A Dask scheduler lost during a run: one line, exit 1, the cache kept, a rerun resumes."""

import os
import signal
import socket
import subprocess
import sys
import time

import numpy as np
import pytest

from workbench.execution import DaskExecutor, EvaluationCache, SchedulerLostError, digest, run_chunks


class _Gone(Exception):
    pass


_Gone.__name__ = "FutureCancelledError"  # what distributed raises when the scheduler goes away


class _FakeClient:
    status = "closed"

    class scheduler:
        address = "tcp://10.0.0.1:8786"

    def map(self, fn, payloads, pure=False):
        raise _Gone("lost")


def test_a_lost_scheduler_is_one_error_naming_the_cache(tmp_path):
    ex = DaskExecutor.__new__(DaskExecutor)
    ex.client, ex._own, ex.name = _FakeClient(), False, "dask:fake"
    cache = EvaluationCache(tmp_path / "c")
    payloads = [{"x": np.arange(3)}]
    with pytest.raises(SchedulerLostError) as info:
        run_chunks(lambda p: {"y": p["x"]}, payloads, [digest(payloads[0]["x"])], executor=ex, cache=cache)
    assert info.value.exit_code == 1
    assert "10.0.0.1:8786" in str(info.value) and "cache" in str(info.value) and "resumes" in str(info.value)


def test_the_cli_exits_1_for_a_lost_scheduler(tmp_path, monkeypatch, capsys, make_sobol):
    from workbench import studies
    from workbench.cli import main

    def lost(*a, **k):
        raise SchedulerLostError("the Dask scheduler tcp://h:1 was lost during the run (CommClosedError); ...")

    monkeypatch.setattr(studies, "execute_study", lost)
    assert main(["run", str(make_sobol(tmp_path, N=8))]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("workbench: error: the Dask scheduler")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.slow
def test_killing_the_scheduler_mid_run_then_a_local_rerun(tmp_path, make_sobol, faulted, wait_stopped):
    pytest.importorskip("distributed")
    study = make_sobol(tmp_path, chunk_size=16, N=64)
    port = _free_port()
    bindir = os.path.dirname(sys.executable)
    sched = subprocess.Popen([os.path.join(bindir, "dask"), "scheduler", "--host", "127.0.0.1", "--port", str(port),
                              "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    worker = proc = None
    try:
        time.sleep(3.0)
        worker = subprocess.Popen([os.path.join(bindir, "dask"), "worker", f"tcp://127.0.0.1:{port}", "--nworkers",
                                   "1", "--nthreads", "1", "--no-dashboard"],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        out = tmp_path / "reports" / "s"
        cache = tmp_path / "reports" / ".cache" / "s"
        env = dict(os.environ, WORKBENCH_FIGURE_WORKERS="0")
        # the run freezes itself once its second chunk is cached; the scheduler dies; the run goes on
        proc = subprocess.Popen([sys.executable, "-m", "workbench.cli", "run", str(study), "--out", str(out),
                                 "--executor", f"dask://127.0.0.1:{port}"], env=faulted("stop-after-chunk:2"),
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        wait_stopped(proc)
        sched.send_signal(signal.SIGKILL)
        sched.wait()
        proc.send_signal(signal.SIGCONT)
        _, err = proc.communicate(timeout=120)  # one line and exit, not a hang
        assert proc.returncode == 1, err[-2000:]
        lines = [x for x in err.splitlines() if x.startswith("workbench:")]
        assert len(lines) == 1 and "cache" in lines[0] and "Traceback" not in err, err
        kept = len(list(cache.glob("*.npz")))
        assert kept >= 2 and not out.exists()
        rerun = subprocess.run([sys.executable, "-m", "workbench.cli", "run", str(study), "--out", str(out)],
                               env=env, capture_output=True, text=True, timeout=300)
        assert rerun.returncode == 0, rerun.stderr[-2000:]
    finally:
        for p in (proc, worker, sched):
            if p is not None and p.poll() is None:
                p.kill()
                p.wait()

"""Child processes end with the run, by any signal; Ctrl-C ends a run within seconds with 130."""

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

FIGURES = textwrap.dedent("""
    import multiprocessing, os, sys, time
    from pathlib import Path
    os.environ["WORKBENCH_FIGURE_WORKERS"] = "2"
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from workbench.reports.writer import ReportWriter
    w = ReportWriter(Path(sys.argv[1]))
    for i in range(4):
        fig = plt.figure()
        plt.plot([0, 1], [0, i])
        w.figure(f"f{i}", fig)
    w.finish()
    print(" ".join(str(p.pid) for p in multiprocessing.active_children()), flush=True)
    time.sleep(120)
""")


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().split()[2] != "Z"
    except OSError:
        return False


def _children(pid: int) -> list[int]:
    out = []
    for task in Path(f"/proc/{pid}/task").glob("*"):
        try:
            out += [int(c) for c in (task / "children").read_text().split()]
        except OSError:
            pass
    return out


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM])
def test_figure_workers_end_with_their_parent(tmp_path, sig):
    proc = subprocess.Popen([sys.executable, "-c", FIGURES, str(tmp_path)], stdout=subprocess.PIPE, text=True)
    workers = [int(p) for p in proc.stdout.readline().split()]
    assert workers and all(_alive(p) for p in workers)
    proc.send_signal(sig)
    proc.wait(timeout=10)
    deadline = time.time() + 5
    while time.time() < deadline and any(_alive(p) for p in workers):
        time.sleep(0.05)
    assert not any(_alive(p) for p in workers)


@pytest.mark.slow
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
@pytest.mark.parametrize("sig,group", [(signal.SIGINT, True), (signal.SIGINT, False), (signal.SIGTERM, False)])
def test_ctrl_c_during_the_figures_ends_the_run_with_130(tmp_path, sig, group, make_sobol, faulted, wait_stopped):
    """The run freezes itself once its figure workers are up (``WORKBENCH_FAULT=stop-in-phase:figures``);
    the signal is then sent -- to the whole process group as Ctrl-C does, or to the run alone as
    ``kill`` does -- and the run continued: it lands at that point every time."""
    study = make_sobol(tmp_path, chunk_size=64, N=16)
    proc = subprocess.Popen([sys.executable, "-m", "workbench.cli", "run", str(study), "--out", str(tmp_path / "o")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=faulted("stop-in-phase:figures", WORKBENCH_FIGURE_WORKERS=2),
                            start_new_session=True)  # its own process group, as a terminal's job
    try:
        wait_stopped(proc)
        kids = _children(proc.pid)
        assert kids  # the figure workers are up
        if group:
            os.killpg(proc.pid, sig)  # what Ctrl-C does: the whole foreground group
            os.killpg(proc.pid, signal.SIGCONT)
        else:
            proc.send_signal(sig)  # what `kill` does: the run alone
            proc.send_signal(signal.SIGCONT)
        _, err = proc.communicate(timeout=30)  # ends at once, not after the figures
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == (130 if sig == signal.SIGINT else 128 + sig), err[-2000:]
    assert ("interrupted" if sig == signal.SIGINT else "SIGTERM") in err and "Traceback" not in err
    deadline = time.time() + 5
    while time.time() < deadline and any(_alive(k) for k in kids):
        time.sleep(0.05)
    assert not any(_alive(k) for k in kids)
    assert not (tmp_path / "o").exists()


@pytest.mark.slow
def test_an_interrupt_the_run_sends_itself_at_the_figures_ends_it_with_130(tmp_path, make_sobol, faulted):
    study = make_sobol(tmp_path, chunk_size=64, N=16)
    proc = subprocess.run([sys.executable, "-m", "workbench.cli", "run", str(study), "--out", str(tmp_path / "o")],
                          capture_output=True, text=True, timeout=900,
                          env=faulted("sigint-in-phase:figures", WORKBENCH_FIGURE_WORKERS=2))
    assert proc.returncode == 130, proc.stderr[-2000:]
    assert "interrupted" in proc.stderr and "Traceback" not in proc.stderr
    assert not (tmp_path / "o").exists()

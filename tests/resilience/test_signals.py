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
@pytest.mark.parametrize("attempt,sig", [(0, signal.SIGINT), (1, signal.SIGINT), (2, signal.SIGINT),
                                         (0, signal.SIGTERM)])
def test_ctrl_c_during_the_figures_ends_the_run_with_130(tmp_path, attempt, sig, make_sobol):
    study = make_sobol(tmp_path, chunk_size=64, N=16)
    env = dict(os.environ, WORKBENCH_FIGURE_WORKERS="2")
    proc = subprocess.Popen([sys.executable, "-m", "workbench.cli", "run", str(study), "--out", str(tmp_path / "o")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
                            start_new_session=True)  # its own process group, as a terminal's job
    deadline = time.time() + 120
    kids: list[int] = []
    while time.time() < deadline and proc.poll() is None:
        kids = _children(proc.pid)
        if kids:  # the figure workers are up
            break
        time.sleep(0.02)
    if proc.poll() is not None:
        pytest.skip("the study finished before its figure stage could be interrupted")
    time.sleep(0.1 * attempt)
    t0 = time.time()
    if sig == signal.SIGINT:
        os.killpg(proc.pid, signal.SIGINT)  # what Ctrl-C does: the whole foreground group
    else:
        proc.send_signal(sig)  # what `kill` does: the run alone
    _, err = proc.communicate(timeout=15)
    took = time.time() - t0
    if proc.returncode == 0:
        pytest.skip("the study finished before the interrupt arrived")
    assert proc.returncode == (130 if sig == signal.SIGINT else 128 + sig), err[-2000:]
    assert took < 5.0
    assert ("interrupted" if sig == signal.SIGINT else "SIGTERM") in err and "Traceback" not in err
    time.sleep(0.5)
    assert not any(_alive(k) for k in kids)
    assert not (tmp_path / "o").exists()

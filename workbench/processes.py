"""Child processes that end with the run, whatever ends it.

A pool's workers (figure rendering, ``processes:N`` chunks) call :func:`die_with_parent` first:
on Linux the kernel sends them ``SIGKILL`` when the process that started them ends, by any
signal, ``kill -9`` included (``prctl(PR_SET_PDEATHSIG)``); elsewhere they watch their parent's
pid. They ignore Ctrl-C (which the terminal sends to the whole process group): the parent handles
it, ends them (:func:`end_children`) and exits with 130.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import signal
import sys
import threading
import time
import warnings

PR_SET_PDEATHSIG = 1  # linux/prctl.h


def _watch_parent(parent: int) -> None:
    while os.getppid() == parent:
        time.sleep(1.0)
    os._exit(1)


def die_with_parent() -> None:
    """Pool initializer: end this process when its parent ends; leave Ctrl-C to the parent."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    for s in (signal.SIGTERM, signal.SIGHUP):  # not the handlers a forked worker inherits
        signal.signal(s, signal.SIG_DFL)
    parent = os.getppid()
    done = False
    if sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):
            libc = ctypes.CDLL(None, use_errno=True)
            done = libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0) == 0
    if not done:
        threading.Thread(target=_watch_parent, args=(parent,), daemon=True).start()
    if os.getppid() != parent:  # the parent ended before prctl took effect
        os._exit(1)


DEFERRED = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)


@contextlib.contextmanager
def deferred_signals():
    """Hold Ctrl-C (and SIGTERM, SIGHUP) while a pool forks its workers, and deliver it after.

    Otherwise a Ctrl-C that lands during ``fork`` raises inside one of Python's at-fork hooks
    (``logging``'s lock release), where the exception is ignored: the run carries on as if
    nothing happened, or a worker starts with an interrupted state (measured: 3 of 4 tries with
    the interrupt at the figure workers' start)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    pending: list[int] = []
    old = {s: signal.signal(s, lambda signum, frame: pending.append(signum)) for s in DEFERRED}
    try:
        yield
    finally:
        for s, handler in old.items():
            signal.signal(s, handler)
        for s in dict.fromkeys(pending):
            signal.raise_signal(s)


def end_children() -> None:
    """Kill this process's ``multiprocessing`` children now (an interrupted run does not wait for
    a figure or a chunk to finish)."""
    import multiprocessing

    for child in multiprocessing.active_children():
        with contextlib.suppress(OSError, AttributeError, ValueError):
            child.kill()
    for child in multiprocessing.active_children():
        with contextlib.suppress(OSError, AttributeError, ValueError):
            child.join(timeout=2.0)


def call_recording_warnings(fn, *args):
    """``fn(*args)`` in a worker process, and the warnings it gave as (message, category) pairs: a
    warning in a worker never reaches the parent's report by itself."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = fn(*args)
    return result, [(str(w.message), w.category) for w in caught]


def reissue_warnings(caught) -> None:
    """Give again, in this process, the warnings :func:`call_recording_warnings` recorded."""
    for message, category in caught:
        warnings.warn(message, category, stacklevel=2)


# ---------------------------------------------------------------------------------------------
# Fault injection (for the resilience tests): the one place that reads ``WORKBENCH_FAULT``.
#
#   WORKBENCH_FAULT=<action>-after-chunk:<n>    after the n-th chunk this process computed and cached
#   WORKBENCH_FAULT=<action>-after-trial:<n>    after the batch holding this process's n-th trial is stored
#   WORKBENCH_FAULT=<action>-in-phase:<phase>   when the run reaches <phase> ("figures": the figure
#                                               workers are up and rendering)
#
# <action> is ``kill`` (SIGKILL, as ``kill -9``), ``sigint`` (Ctrl-C), ``sigterm`` or ``stop``
# (SIGSTOP: the run freezes there until SIGCONT, so that a test can break something else, e.g. a
# Dask scheduler, at a known point). The signal goes to this process only. Unset: nothing happens.
FAULT_ENV = "WORKBENCH_FAULT"
FAULT_ACTIONS = {"kill": signal.SIGKILL, "sigint": signal.SIGINT, "sigterm": signal.SIGTERM,
                 "stop": signal.SIGSTOP}
FAULT_POINTS = ("after-chunk", "after-trial", "in-phase")
_fault_counts: dict[str, int] = {}


def parse_fault(spec: str) -> tuple[signal.Signals, str, str]:
    """(signal, point, argument) of a ``WORKBENCH_FAULT`` value; ValueError naming what is allowed."""
    head, sep, arg = spec.partition(":")
    action, _, point = head.partition("-")
    if not sep or action not in FAULT_ACTIONS or point not in FAULT_POINTS or not arg:
        raise ValueError(f"{FAULT_ENV}={spec!r}: expected <action>-<point>:<n or phase> with action one of "
                         f"{sorted(FAULT_ACTIONS)} and point one of {list(FAULT_POINTS)}")
    if point != "in-phase" and not (arg.isdigit() and int(arg) >= 1):
        raise ValueError(f"{FAULT_ENV}={spec!r}: the count after ':' must be a whole number >= 1")
    return FAULT_ACTIONS[action], point, arg


def fault_point(point: str, arg: str | int = 1) -> None:
    """Mark that the run passed ``point`` ("after-chunk" and "after-trial" with how many chunks or
    trials just finished, "in-phase" with the phase's name); if ``WORKBENCH_FAULT`` names this point
    (see above), send its signal to this process now. Costs one environment lookup otherwise."""
    spec = os.environ.get(FAULT_ENV)
    if not spec:
        return
    sig, want_point, want = parse_fault(spec)
    if point != want_point:
        return
    if point == "in-phase":
        hit = str(arg) == want and not _fault_counts.get(f"phase:{want}")  # once per process
        if hit:
            _fault_counts[f"phase:{want}"] = 1
    else:
        before = _fault_counts.get(point, 0)
        _fault_counts[point] = before + int(arg)
        hit = before < int(want) <= _fault_counts[point]
    if hit:
        sys.stderr.flush()
        os.kill(os.getpid(), sig)
        if sig == signal.SIGINT:
            time.sleep(0.5)  # let the handler run in the main thread before the caller goes on

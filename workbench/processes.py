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

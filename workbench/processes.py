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

PR_SET_PDEATHSIG = 1  # linux/prctl.h


def _watch_parent(parent: int) -> None:
    while os.getppid() == parent:
        time.sleep(1.0)
    os._exit(1)


def die_with_parent() -> None:
    """Pool initializer: end this process when its parent ends; leave Ctrl-C to the parent."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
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

"""One line on stderr when numba compiles a workbench kernel, instead of a silent wait.

The kernels are compiled with ``cache=True``: the first run after installing (or after a change
to a kernel's source) compiles them, about a minute of CPU for a characteristic study on this
project's 2-core machine, and every later run loads them from numba's cache (``__pycache__`` beside
the sources, ``~/.cache/numba`` when the package folder is read-only, or ``NUMBA_CACHE_DIR``).
numba's event API reports a compilation only when the cache has no entry, so the notice appears on
a cold cache only, once per process. It is not a warning: nothing is wrong, and a report should not
carry it.
"""

from __future__ import annotations

import sys

from numba.core import event

NOTICE = ("workbench: compiling the numerical kernels (first run after installing or updating; "
          "they are cached for later runs) ...")


class _FirstCompilation(event.Listener):
    def __init__(self) -> None:
        self.announced = False

    def on_start(self, ev) -> None:
        if self.announced:
            return
        dispatcher = (ev.data or {}).get("dispatcher")
        module = getattr(getattr(dispatcher, "py_func", None), "__module__", "") or ""
        if module.startswith("workbench."):
            self.announced = True
            print(NOTICE, file=sys.stderr, flush=True)

    def on_end(self, ev) -> None:
        pass


_LISTENER = _FirstCompilation()
_REGISTERED = []


def announce_compilation() -> None:
    """Register the listener (once per process)."""
    if not _REGISTERED:
        event.register("numba:compile", _LISTENER)
        _REGISTERED.append(_LISTENER)

"""How many threads the compiled pantograph engines use (numba's thread pool, set per run)."""

from __future__ import annotations

import contextlib

import numba


@contextlib.contextmanager
def limited_numba_threads(n: int | None):
    """Run the block with at most ``n`` numba threads (None: as configured), restored after."""
    if n is None:
        yield
        return
    before = numba.get_num_threads()
    numba.set_num_threads(max(1, min(int(n), numba.config.NUMBA_NUM_THREADS)))
    try:
        yield
    finally:
        numba.set_num_threads(before)

"""Atomic report writing: a reader never sees a half-written table or figure.

Each file is written to a temporary file in the same directory and renamed into place
(``os.replace`` is atomic on POSIX within one file system).
"""

from __future__ import annotations

import atexit
import contextlib
import contextvars
import dataclasses
import functools
import io
import math
import multiprocessing
import os
import pickle
import sys
from collections.abc import Callable
from concurrent.futures import Future, ProcessPoolExecutor
from pathlib import Path

import pandas as pd

from workbench.files import atomic_write_bytes, atomic_write_text

#: PNG settings of every report figure; zlib level 1: measured 9 % less drawing time than the default
#: level 6 over a Sobol report's figures, for 10 % larger files
DPI = 110
SAVEFIG = {"format": "png", "dpi": DPI, "metadata": {"Software": None}, "pil_kwargs": {"compress_level": 1}}
#: set on a figure whose builder fitted its own layout (tight_layout, subplots_adjust)
LAID_OUT = "workbench_laid_out"
_POOL: ProcessPoolExecutor | None = None


def figure_workers() -> int:
    """Processes that render report figures beside the study (``WORKBENCH_FIGURE_WORKERS``; 0:
    render in the study's own process). Default: one per core where fork is available, since
    matplotlib's rendering is pure Python and a study's figures are independent (measured: about a
    quarter of a Sobol study's time)."""
    env = os.environ.get("WORKBENCH_FIGURE_WORKERS")
    if env is not None:
        try:
            return max(0, int(env))
        except ValueError:
            return 0
    if sys.platform != "linux" or (os.cpu_count() or 1) < 2:
        return 0
    return os.cpu_count() or 1


def laid_out(fig):
    """Mark ``fig`` as laid out by its builder: it is saved as it is, not cropped to its tight
    bounding box (which costs a second layout pass of every text: measured a quarter of a figure's
    drawing time). Only for a figure whose artists all sit inside it. Returns ``fig``."""
    setattr(fig, LAID_OUT, True)
    return fig


#: pixels a figure needs to fill the HTML page's text column (60em at 16 px = 960 px; 10 % more for the
#: margin a tight bounding box crops away)
PAGE_PX = 1060


def figure_dpi(width_in: float) -> int:
    """The resolution a figure ``width_in`` inches wide is written at: :data:`SAVEFIG`'s, or more
    for a narrow figure, so that every figure is at least :data:`PAGE_PX` pixels wide and the page
    shows it at the text width without scaling it up (a blurred figure)."""
    return max(DPI, math.ceil(PAGE_PX / max(float(width_in), 1e-3)))


def _png(fig) -> bytes:
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, **{**SAVEFIG, "dpi": figure_dpi(fig.get_figwidth())},
                bbox_inches=None if getattr(fig, LAID_OUT, False) else "tight")
    plt.close(fig)
    return buf.getvalue()


def _render(blob: bytes) -> bytes:
    """A pickled figure rendered to PNG (in a worker process)."""
    return _png(pickle.loads(blob))


def _build_and_render(blob: bytes) -> bytes:
    """A figure built by a pickled ``(builder, args, kwargs)`` and rendered to PNG (in a worker process)."""
    builder, args, kwargs = pickle.loads(blob)
    return _png(builder(*args, **kwargs))


def _pool() -> ProcessPoolExecutor:
    global _POOL
    if _POOL is None:
        # fork: the workers start with matplotlib already imported and render only (no numba)
        from workbench.processes import die_with_parent

        _POOL = ProcessPoolExecutor(max_workers=figure_workers(), mp_context=multiprocessing.get_context("fork"),
                                    initializer=die_with_parent)
        atexit.register(_POOL.shutdown, wait=False, cancel_futures=True)
    return _POOL


def markdown_table(df: pd.DataFrame, float_format: str = ".4g", index: bool = False, differences=()) -> str:
    """A GitHub-flavoured Markdown table in the reports' display form (``workbench.reports.display``:
    display units, fixed notation, at most 8 columns side by side, round-off as 0 only in the columns
    of differences); ``float_format`` is ignored."""
    from workbench.reports.display import page_table

    return page_table(df, index=index, differences=differences)


@dataclasses.dataclass
class Collection:
    """What the report writers of one run wrote, kept as objects (for the Python API,
    :mod:`workbench.api`): ``tables`` {name: DataFrame, as in its CSV (SI units)}, ``figures``
    {name: matplotlib Figure, as in its PNG}, ``pages`` {name: :class:`~workbench.reports.page.Page`}."""

    tables: dict = dataclasses.field(default_factory=dict)
    figures: dict = dataclasses.field(default_factory=dict)
    pages: dict = dataclasses.field(default_factory=dict)


_COLLECTION: contextvars.ContextVar[Collection | None] = contextvars.ContextVar("report_collection", default=None)


@contextlib.contextmanager
def collecting():
    """Within the block, every :class:`ReportWriter` also keeps what it writes in the yielded
    :class:`Collection` (the command line never asks for it: figures stay in memory)."""
    found = Collection()
    token = _COLLECTION.set(found)
    try:
        yield found
    finally:
        _COLLECTION.reset(token)


class ReportWriter:
    """Writes one study's report files into ``out_dir``; remembers what it wrote.

    Tables go out as CSV (full precision, deterministic: same data give the same bytes) and
    Markdown; figures as PNG; reports as Markdown and HTML.
    """

    def __init__(self, out_dir: Path):
        self.out_dir = Path(out_dir)
        self.written: list[Path] = []
        # (path, the worker's future, how to render it here if the worker died)
        self._pending: list[tuple[Path, Future, Callable[[], bytes]]] = []
        self.collection: Collection | None = _COLLECTION.get()

    def _path(self, name: str) -> Path:
        return self.out_dir / name

    def table(self, name: str, df: pd.DataFrame, *, index: bool = False, float_format: str = ".4g",
              markdown: bool = True, shown: pd.DataFrame | None = None, differences=()) -> str:
        """Write ``name.csv`` (and ``name.md`` unless ``markdown=False``, for long series); return
        the Markdown text for embedding. ``shown``: what the reader sees instead of ``df`` (the same
        rows in display units, e.g. MPa and mm); the CSV keeps ``df`` in SI units. ``differences``:
        columns of differences of model results (round-off in them prints as 0), besides those whose
        names say so (:func:`workbench.reports.display.is_difference`)."""
        if self.collection is not None:
            self.collection.tables[name] = df.copy()
        buf = io.StringIO()
        df.to_csv(buf, index=index, float_format="%.10g", lineterminator="\n")
        self.written.append(atomic_write_text(self._path(f"{name}.csv"), buf.getvalue()))
        if not markdown:
            return ""
        md = markdown_table(df if shown is None else shown, float_format=float_format, index=index,
                            differences=differences)
        self.written.append(atomic_write_text(self._path(f"{name}.md"), md))
        return md

    def figure(self, name: str, fig) -> Path:
        """Write ``name.png``. With figure workers (:func:`figure_workers`) the figure is pickled and
        rendered in another process while the study goes on; :meth:`finish` (called by
        :meth:`report`) waits for every figure, so the report is complete when it appears."""
        path = self._path(f"{name}.png")
        if self.collection is not None:
            self.collection.figures[name] = fig
        if figure_workers() > 0:
            try:
                blob = pickle.dumps(fig)
            except Exception:  # an artist that does not pickle: render here
                blob = None
            if blob is not None:
                import matplotlib.pyplot as plt

                plt.close(fig)
                return self._elsewhere(path, _render, blob)
        self.written.append(atomic_write_bytes(path, _png(fig)))
        return path

    def plot(self, name: str, builder: Callable, *args, **kwargs) -> Path:
        """Write ``name.png`` of the figure ``builder(*args, **kwargs)`` returns. With figure
        workers the figure is built there too, not only rendered: building a matplotlib figure
        (axes, ticks, patches) costs about half as much as drawing it, so a report of many figures spreads
        over the cores instead of waiting on this process (``builder`` a module-level function,
        its arguments picklable). :meth:`figure` otherwise, or when collecting (the caller keeps
        the figure object)."""
        if self.collection is not None or figure_workers() == 0:
            return self.figure(name, builder(*args, **kwargs))
        try:
            blob = pickle.dumps((builder, args, kwargs))
        except Exception:  # arguments that do not pickle: built here, drawn there
            return self.figure(name, builder(*args, **kwargs))
        return self._elsewhere(self._path(f"{name}.png"), _build_and_render, blob)

    def _elsewhere(self, path: Path, render: Callable[[bytes], bytes], blob: bytes) -> Path:
        """``render(blob)`` on a figure worker; :meth:`finish` writes it to ``path`` (or renders it
        here if the worker died)."""
        from workbench.processes import deferred_signals, fault_point

        with deferred_signals():  # the first submit forks the workers
            future = _pool().submit(render, blob)
        self._pending.append((path, future, functools.partial(render, blob)))
        fault_point("in-phase", "figures")  # WORKBENCH_FAULT=sigint-in-phase:figures (tests)
        return path

    def finish(self) -> None:
        """Wait for the figures rendered in other processes and write them (a figure whose worker
        died is rendered here from its pickle)."""
        from concurrent.futures.process import BrokenProcessPool

        global _POOL
        pending, self._pending = self._pending, []
        for path, future, render_here in pending:
            try:
                png = future.result()
            except BrokenProcessPool:
                _POOL = None  # a new pool for the next study
                png = render_here()
            self.written.append(atomic_write_bytes(path, png))

    def text(self, name: str, text: str) -> Path:
        path = atomic_write_text(self._path(name), text)
        self.written.append(path)
        return path

    def report(self, markdown_text: str, name: str = "report", title: str = "Report") -> Path:
        """Write ``name.md`` and a standalone ``name.html`` rendered from it (after every figure)."""
        from workbench.reports.page import render_html

        self.finish()

        path = self.text(f"{name}.md", markdown_text)
        html = render_html(markdown_text, title)  # the one HTML template of every report
        self.text(f"{name}.html", html)
        return path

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
import shutil
import sys
import tempfile
from collections.abc import Callable
from concurrent.futures import Future, ProcessPoolExecutor
from pathlib import Path

import pandas as pd

#: PNG settings of every report figure; zlib level 1: measured 9 % less drawing time than the default
#: level 6 over a Sobol report's figures, for 10 % larger files
SAVEFIG = {"format": "png", "dpi": 110, "metadata": {"Software": None}, "pil_kwargs": {"compress_level": 1}}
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
    return max(int(SAVEFIG["dpi"]), math.ceil(PAGE_PX / max(float(width_in), 1e-3)))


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


def umask() -> int:
    """The process's umask (read without changing it for long)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def atomic_write_bytes(path: Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` through a temporary file renamed into place, with the mode an
    ordinary new file gets (``0666 & ~umask``: 0644 by default; ``mkstemp`` alone gives 0600)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        os.fchmod(fd, 0o666 & ~umask())
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def atomic_write_text(path: Path, text: str) -> Path:
    return atomic_write_bytes(path, text.encode("utf-8"))


def check_writable_folder(folder: Path, what: str) -> None:
    """Raise :class:`~workbench.errors.InputError` now, in one line, if ``folder`` cannot be
    created or written (before a study runs, not after)."""
    from workbench.errors import InputError

    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"{what} {folder}: cannot create it ({exc.strerror}); "
                         "choose a writable place or fix its permissions") from None
    if not os.access(folder, os.W_OK | os.X_OK):
        raise InputError(f"{what} {folder}: not writable; fix its permissions or choose another place")


MIN_FREE_BYTES = 16 * 2**20  # less free space than this where a study writes: stop before running it


def check_free_space(folder: Path, what: str) -> None:
    from workbench.errors import InputError

    try:
        st = os.statvfs(folder)
    except OSError:
        return
    free = st.f_bavail * st.f_frsize
    if free < MIN_FREE_BYTES:
        raise InputError(f"{what} {folder}: the disk is full ({free / 2**20:.1f} MB free); free some space "
                         "or choose another place")


KIND_FILE = ".workbench-study"  # in a report folder: the kind of study that wrote it


def staging_folder(final: Path) -> Path:
    """A new empty folder beside ``final`` (same file system: the final move is a rename), with
    the mode an ordinary new folder gets (``mkdtemp`` alone gives 0700)."""
    final = Path(final)
    staging = Path(tempfile.mkdtemp(prefix=f".{final.name}.staging-", dir=final.parent))
    os.chmod(staging, 0o777 & ~umask())
    return staging


def folder_kind(folder: Path) -> str | None:
    """The study kind recorded in a report folder (None: no record)."""
    try:
        return (Path(folder) / KIND_FILE).read_text(encoding="utf-8").strip() or None
    except OSError:
        return None


RENAME_EXCHANGE = 2  # linux/fs.h: renameat2 swaps the two paths in one step
AT_FDCWD = -100


def _exchange(a: Path, b: Path) -> bool:
    """Swap two existing paths atomically (Linux ``renameat2``); False where not supported."""
    if not sys.platform.startswith("linux"):
        return False
    import ctypes

    try:
        libc = ctypes.CDLL(None, use_errno=True)
        fn = libc.renameat2
    except (OSError, AttributeError):
        return False
    fn.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    return fn(AT_FDCWD, os.fsencode(a), AT_FDCWD, os.fsencode(b), RENAME_EXCHANGE) == 0


def replace_folder(staging: Path, final: Path, kind: str) -> Path:
    """Put the finished report ``staging`` in place of ``final`` as a whole, so that no file of
    the old report survives. Where the system can (Linux), the two folders are swapped in one
    step; elsewhere the old folder is renamed aside and the new one renamed in. The old one is
    then removed. A crash at any moment leaves the old report or the new one at ``final``, never
    a mix (between the two renames, the old one waits aside and :func:`remove_leftovers` puts it
    back)."""
    staging, final = Path(staging), Path(final)
    atomic_write_text(staging / KIND_FILE, kind + "\n")
    if not (final.exists() or final.is_symlink()):
        os.replace(staging, final)
        return final
    if _exchange(staging, final):
        shutil.rmtree(staging, ignore_errors=True)  # now the old report
        return final
    aside = Path(tempfile.mkdtemp(prefix=f".{final.name}.old-", dir=final.parent))
    os.replace(final, aside / final.name)
    os.replace(staging, final)
    shutil.rmtree(aside, ignore_errors=True)
    return final


def remove_leftovers(final: Path) -> None:
    """Tidy after runs of ``final`` that were killed: an old report left aside between the two
    renames of :func:`replace_folder` goes back in place if ``final`` is missing; staging and
    set-aside folders are removed (call it holding the study's run lock: none is in use)."""
    final = Path(final)
    for p in sorted(final.parent.glob(f".{final.name}.old-*")):
        old = p / final.name
        if old.is_dir() and not final.exists():
            os.replace(old, final)
        shutil.rmtree(p, ignore_errors=True)
    for p in final.parent.glob(f".{final.name}.staging-*"):
        if p.is_dir():
            shutil.rmtree(p, ignore_errors=True)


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
        from workbench.processes import deferred_signals

        with deferred_signals():  # the first submit forks the workers
            future = _pool().submit(render, blob)
        self._pending.append((path, future, functools.partial(render, blob)))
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

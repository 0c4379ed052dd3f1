"""Compiling the numerical kernels: a notice and a progress bar on a cold cache, and compiling up front.

The kernels are compiled with ``cache=True``: the first run after installing (or after a change
to a kernel's source) compiles the kernels it uses, and every later run loads them from numba's
cache (``__pycache__`` beside the sources, ``~/.cache/numba`` when the package folder is
read-only, or ``NUMBA_CACHE_DIR``). numba's event API reports a compilation only when the cache
has no entry, so the notice appears on a cold cache only, once per process: one line naming the
kernel being compiled and the estimated time, then a progress bar (tqdm, on stderr) over the
kernels still to compile. It is not a warning: nothing is wrong, and a report should not carry it.

The estimate comes from ``workbench/compile_times.csv``, written by ``benchmarks/bench_compile.py``:
per kernel (``module.function``) the signature a study calls it with, its compile CPU seconds
measured there (its callees included) and the study kinds that use it. :func:`compile_kernels` (the command
``workbench compile``) compiles those signatures up front, in parallel, one process per kernel
module.
"""

from __future__ import annotations

import csv
import importlib
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path

from numba.core import event

NOTICE = ("workbench: compiling the numerical kernels (first run after installing or updating; "
          "they are cached for later runs) ...")
TIMES = Path(__file__).resolve().parents[1] / "compile_times.csv"


@dataclass(frozen=True)
class Kernel:
    """A kernel as ``workbench/compile_times.csv`` records it."""

    name: str  # module.qualname
    signature: str  # numba's repr of the argument types, e.g. "(Array(float64, 1, 'C', False, aligned=True), bool)"
    seconds: float  # compile seconds measured by benchmarks/bench_compile.py (its callees included)
    kinds: tuple[str, ...]  # the study kinds that compile it

    @property
    def module(self) -> str:
        return self.name.rsplit(".", 1)[0]

    def dispatcher(self):
        return getattr(importlib.import_module(self.module), self.name.rsplit(".", 1)[1])

    def argument_types(self) -> tuple:
        from numba.core import types

        names = {k: getattr(types, k) for k in dir(types) if not k.startswith("_")}
        names["bool"] = types.boolean
        return tuple(eval(self.signature, {"__builtins__": {}}, names))  # numba's own reprs, from our file

    def cached(self) -> bool:
        """Whether numba's cache holds this kernel for its current source (any signature)."""
        try:
            return bool(self.dispatcher()._cache._cache_file._load_index())
        except Exception:  # not cacheable, or numba's internals moved: count it as to compile
            return False


def known_kernels(kinds=None, path: Path = TIMES) -> list[Kernel]:
    """The kernels of ``workbench/compile_times.csv`` (those a study of one of ``kinds`` uses, if given)."""
    if not path.exists():
        return []
    with path.open(newline="", encoding="utf-8") as fh:
        rows = [Kernel(r["kernel"], r["signature"], float(r["seconds"] or 0.0),
                       tuple(k for k in r["kinds"].split(";") if k)) for r in csv.DictReader(fh)]
    return [k for k in rows if kinds is None or set(k.kinds) & set(kinds)]


def _kernel_name(ev) -> str:
    disp = (ev.data or {}).get("dispatcher")
    fn = getattr(disp, "py_func", None)
    module = getattr(fn, "__module__", "") or ""
    return f"{module}.{getattr(fn, '__qualname__', '?')}" if module.startswith("workbench.") else ""


def _short(name: str) -> str:
    return name.removeprefix("workbench.")


class _Progress(event.Listener):
    """The notice on the first compilation of a workbench kernel in this process, then a bar that
    advances as each kernel called from Python (numba's outermost compilation) is finished."""

    def __init__(self) -> None:
        self.announced = False
        self.depth = 0
        self.expected: list[Kernel] | None = None  # what this process is about to compile, if known
        self.bar = None

    def expect(self, kinds) -> None:
        """The study kinds this process runs: the bar's total is their kernels not in the cache."""
        self.expected = [k for k in known_kernels(kinds) if not k.cached()]

    def _open(self, name: str) -> None:
        from tqdm import tqdm

        self.close()
        todo = self.expected
        if todo is None:  # not told: the known kernels of the kernel modules already imported
            todo = [k for k in known_kernels() if k.module in sys.modules and not k.cached()]
        if not any(k.name == name for k in todo):
            todo = [*todo, Kernel(name, "", 0.0, ())]
        estimate = sum(k.seconds for k in todo)
        about = f"; about {estimate:.0f} s" if estimate > 0 else ""
        print(f"{NOTICE} {len(todo)} kernel{'s' if len(todo) != 1 else ''}{about}, first {_short(name)}",
              file=sys.stderr, flush=True)
        self.bar = tqdm(total=len(todo), desc="workbench: compiling", unit="kernel", file=sys.stderr,
                        leave=False, dynamic_ncols=True, mininterval=0.5)

    def on_start(self, ev) -> None:
        self.depth += 1
        name = _kernel_name(ev) if self.depth == 1 else ""
        if not name:
            return
        if not self.announced:
            self.announced = True
            self._open(name)
        if self.bar is not None:
            self.bar.set_postfix_str(_short(name), refresh=True)

    def on_end(self, ev) -> None:
        self.depth -= 1
        if self.depth == 0 and self.bar is not None and _kernel_name(ev):
            if self.bar.n + 1 >= self.bar.total:
                self.bar.total = self.bar.n + 1
            self.bar.update(1)
            if self.bar.n >= self.bar.total:
                self.close()

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None


_LISTENER = _Progress()
_REGISTERED = []


def announce_compilation() -> None:
    """Register the listener (once per process)."""
    if not _REGISTERED:
        import atexit

        event.register("numba:compile", _LISTENER)
        _REGISTERED.append(_LISTENER)
        atexit.register(_LISTENER.close)


def expect_kinds(kinds) -> None:
    """Tell the progress bar which study kinds this process runs (their kernels are its total)."""
    _LISTENER.expect(kinds)


def prepare(kinds) -> None:
    """Before a study of ``kinds`` runs: where its kernels not yet in the cache span two kernel modules
    or more and the machine has two cores or more, compile them in parallel processes first
    (:func:`compile_kernels`, the same notice and bar), else let the run compile them as it calls
    them (:func:`expect_kinds`: the bar counts them). ``WORKBENCH_COMPILE_AHEAD=0`` turns the first off."""
    missing = [k for k in known_kernels(kinds) if not k.cached()]
    modules = {k.module for k in missing}
    if len(modules) >= 2 and (os.cpu_count() or 1) >= 2 and os.environ.get("WORKBENCH_COMPILE_AHEAD", "1") != "0":
        compile_kernels(kinds, only=missing)  # what fails here the run compiles as it calls it
        _LISTENER.announced = True  # one notice per process
    _LISTENER.expect(kinds)


def finished() -> None:
    """A run is over: close the bar if it is still open (a study that used fewer kernels than expected)."""
    _LISTENER.close()


def _compile_module(kernels: list[tuple[str, str]]) -> list[tuple[str, float, str]]:
    """In a worker process: compile (or load from the cache) each (kernel, signature); returns
    (kernel, CPU seconds, "" or the error)."""
    _LISTENER.announced = True  # the parent's notice and bar say it: none of this process's own
    out = []
    for name, signature in kernels:
        k = Kernel(name, signature, 0.0, ())
        t0 = time.thread_time()  # CPU seconds: compiling is one thread's work
        try:
            k.dispatcher().compile(k.argument_types())
            out.append((name, time.thread_time() - t0, ""))
        except Exception as exc:  # reported by the caller, the others still compiled
            out.append((name, time.thread_time() - t0, f"{type(exc).__name__}: {exc}"))
    return out


def compile_kernels(kinds=None, workers: int | None = None, file=None, path: Path = TIMES,
                    only: list[Kernel] | None = None) -> list[tuple[str, float, str]]:
    """Compile the kernels of ``workbench/compile_times.csv`` (those of the study ``kinds``, or all) into
    numba's cache, one process per kernel module, ``workers`` at a time (default: every core); the
    largest modules first. Returns (kernel, seconds, error or "") per kernel; a progress bar on ``file``
    (default stderr). ``only``: these kernels instead of the table's."""
    from tqdm import tqdm

    todo = known_kernels(kinds, path) if only is None else only
    groups: dict[str, list[Kernel]] = {}
    for k in todo:
        groups.setdefault(k.module, []).append(k)
    if not todo:
        print(f"workbench: no kernels recorded for {', '.join(kinds) if kinds else 'any study'} in {path.name}; "
              "a run compiles what it calls", file=file or sys.stderr)
        return []
    order = sorted(groups.values(), key=lambda g: -sum(k.seconds for k in g))
    estimate = sum(k.seconds for k in todo)
    workers = max(1, min(workers or os.cpu_count() or 1, len(order) or 1))
    file = file or sys.stderr
    print(f"{NOTICE} {len(todo)} kernels in {len(order)} modules on {workers} processes "
          f"(about {estimate / workers:.0f} s; those in the cache are loaded)", file=file, flush=True)
    results = []
    import multiprocessing

    with ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn")) as pool, \
            tqdm(total=len(todo), desc="workbench: compiling", unit="kernel", file=file) as bar:
        futures = {pool.submit(_compile_module, [(k.name, k.signature) for k in g]): g for g in order}
        for fut in as_completed(futures):
            done = fut.result()
            results.extend(done)
            bar.set_postfix_str(_short(futures[fut][0].module))
            bar.update(len(done))
    return results

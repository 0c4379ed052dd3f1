"""Where evaluations run, and the cache that lets an interrupted study resume.

A study splits its designs into chunks (a fixed chunk size, so the chunks of a study are the same
on every run) and hands them to an executor:

- ``local`` (default): chunks one after another in this process; each chunk already uses every
  core through the compiled kernels (numba threads);
- ``processes[:N]``: chunks over N local processes;
- ``dask://host:port`` (or ``tcp://host:port``): chunks over a Dask distributed cluster.

Each finished chunk is stored in an :class:`EvaluationCache` keyed by a hash of its designs, the
conditions and the model version, written atomically; a study killed at any point and started
again recomputes only the chunks that had not finished. Results never depend on the executor.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from workbench import __version__
from workbench.errors import InputError, WorkbenchError, require_extra
from workbench.files import atomic_write_bytes


class SchedulerLostError(WorkbenchError):
    """The Dask cluster went away during a run (the CLI exits with 1: the input was fine)."""

    exit_code = 1


MODEL_VERSION = f"workbench-{__version__}-damper-1"


def digest(*parts) -> str:
    """A stable hash of numpy arrays, numbers, strings and JSON-able structures, seeded with the model
    fingerprint (:mod:`workbench.fingerprint`): a cache entry of another model never matches."""
    from workbench.fingerprint import model_fingerprint

    h = hashlib.sha256((MODEL_VERSION + model_fingerprint()).encode())
    for part in parts:
        if isinstance(part, np.ndarray):
            a = np.ascontiguousarray(part)
            h.update(str((a.dtype.str, a.shape)).encode())
            h.update(a.tobytes())
        elif isinstance(part, dict):
            for k in sorted(part):
                h.update(str(k).encode())
                h.update(digest(part[k]).encode())
        elif isinstance(part, (list, tuple)):
            for p in part:
                h.update(digest(p).encode())
        else:
            h.update(json.dumps(part, sort_keys=True, default=str).encode())
    return h.hexdigest()


def designs_digest(designs) -> str:
    """Hash of a batch of damper designs: every parameter, hole, shim and option."""
    from workbench.damper.design import ARRAY_FIELDS

    arrays = {k: v for k, v in designs.params.items()}
    arrays.update({f: getattr(designs, f) for f in ARRAY_FIELDS})
    return digest(arrays, designs.flow_network, designs.shielding)


KEY_FIELD = "__cache_key__"
CHECKSUM_FIELD = "__checksum__"


def _checksum(result: dict[str, np.ndarray]) -> str:
    return digest({k: np.asarray(v) for k, v in result.items()})


class EvaluationCache:
    """Finished chunk results as ``<key>.npz`` files in ``directory`` (atomic rename on write).

    Each entry holds its key (a hash of the chunk's designs, conditions and the model version)
    and a checksum of its arrays; an entry that does not load, whose checksum fails, or that
    holds another key counts as missing: it is recomputed, with a one-line warning naming it.

    ``lookups`` and ``hits`` count the chunks looked up and found (reused) since it was made."""

    def __init__(self, directory: str | Path | None):
        self.directory = None if directory is None else Path(directory)
        self.lookups = 0
        self.hits = 0
        self._old_said = False
        if self.directory is not None:
            self.directory.mkdir(parents=True, exist_ok=True)

    def _path(self, key: str) -> Path:
        return self.directory / f"{key}.npz"

    def get(self, key: str) -> dict[str, np.ndarray] | None:
        if self.directory is None:
            return None
        self.lookups += 1
        path = self._path(key)
        if not path.exists():
            return None
        try:
            with open(path, "rb") as fh, np.load(fh, allow_pickle=False) as data:
                found = {k: data[k] for k in data.files}
        except Exception as exc:  # noqa: BLE001  (zip, zlib, EOF, OS errors: all mean "damaged")
            return self._reject(path, f"it does not load ({type(exc).__name__}: {exc})")
        stored_key = str(found.pop(KEY_FIELD, ""))
        stored_sum = str(found.pop(CHECKSUM_FIELD, ""))
        if not stored_key:  # written by an older version: one warning for the folder, not one per entry
            if not self._old_said:
                self._old_said = True
                self._reject(path, "written by an older version (no key, no checksum); it and the folder's other "
                             "such entries are")
            return None
        if stored_key != key:
            return self._reject(path, "it holds another chunk's result")
        if stored_sum != _checksum(found):
            return self._reject(path, "its checksum does not match its data")
        self.hits += 1
        return found

    @staticmethod
    def _reject(path: Path, why: str) -> None:
        import warnings

        plural = why.endswith(" are")
        warnings.warn(f"cache entry {path}: {why}{' recomputed' if plural else '; recomputing it'}", stacklevel=3)
        return None

    def put(self, key: str, result: dict[str, np.ndarray]) -> None:
        if self.directory is None:
            return

        arrays = {k: np.asarray(v) for k, v in result.items()}
        buf = io.BytesIO()
        np.savez(buf, **arrays, **{KEY_FIELD: np.array(key), CHECKSUM_FIELD: np.array(_checksum(arrays))})
        atomic_write_bytes(self._path(key), buf.getvalue())

    def __len__(self) -> int:
        return 0 if self.directory is None else len(list(self.directory.glob("*.npz")))


class LocalExecutor:
    """Chunks in this process, one after another (the kernels use every core)."""

    name = "local"

    def map(self, fn: Callable, payloads: Sequence, on_result: Callable[[int, object], None]) -> None:
        for i, payload in enumerate(payloads):
            on_result(i, fn(payload))

    def close(self) -> None:
        pass


class ProcessExecutor:
    """Chunks over ``workers`` local processes."""

    def __init__(self, workers: int):
        self.workers = workers
        self.name = f"processes:{workers}"

    def map(self, fn, payloads, on_result) -> None:
        import multiprocessing
        from concurrent.futures import as_completed

        # spawn, not fork: the parent may already run numba's worker threads
        from workbench.processes import deferred_signals, die_with_parent

        with ProcessPoolExecutor(max_workers=self.workers, mp_context=multiprocessing.get_context("spawn"),
                                 initializer=die_with_parent) as pool:
            with deferred_signals():  # the first submit starts the workers
                futures = {pool.submit(fn, p): i for i, p in enumerate(payloads)}
            for fut in as_completed(futures):
                on_result(futures[fut], fut.result())

    def close(self) -> None:
        pass


class DaskExecutor:
    """Chunks over a Dask distributed cluster given its scheduler address (or a Client)."""

    def __init__(self, address_or_client):
        require_extra("distributed", "cluster", "running a study on a Dask cluster (--executor dask://...)")
        from distributed import Client

        self._own = not isinstance(address_or_client, Client)
        self.client = Client(address_or_client) if self._own else address_or_client
        self.name = f"dask:{self.client.scheduler.address}"

    def map(self, fn, payloads, on_result) -> None:
        from distributed import as_completed

        try:
            futures = self.client.map(fn, list(payloads), pure=False)
            index = {f.key: i for i, f in enumerate(futures)}
            for fut in as_completed(futures):
                on_result(index[fut.key], fut.result())
        except (KeyboardInterrupt, WorkbenchError):
            raise
        except Exception as exc:  # noqa: BLE001  (CancelledError, CommClosedError, OSError: the cluster is gone)
            if self.client.status == "running" and not isinstance(exc, (OSError, TimeoutError)) \
                    and type(exc).__name__ not in ("FutureCancelledError", "CancelledError", "CommClosedError"):
                raise
            self._quiet()
            raise SchedulerLostError(
                f"the Dask scheduler {self.client.scheduler.address} was lost during the run ({type(exc).__name__}); "
                "every chunk finished so far is kept in the cache: run the same command again (with a "
                "running scheduler, or --executor local) and it resumes from there") from None

    @staticmethod
    def _quiet() -> None:
        """The scheduler is gone: the client's reconnect attempts and their cancellation at close
        would print tracebacks after the one line that says so."""
        import logging

        for name in ("distributed", "distributed.client", "distributed.comm", "distributed.core",
                     "distributed.batched", "distributed.utils"):
            logging.getLogger(name).setLevel(logging.CRITICAL + 1)

    def close(self) -> None:
        if self._own:
            import contextlib

            with contextlib.suppress(Exception):
                self.client.close(timeout=5)


def parse_executor(spec: str | None) -> tuple[str, object]:
    """Check an executor spec without connecting: ("local", None), ("processes", N) or ("dask", address)."""
    if spec in (None, "", "local"):
        return "local", None
    if not isinstance(spec, str):
        raise InputError(f"executor must be a string, got {spec!r}")
    if spec.startswith("processes"):
        head, _, n = spec.partition(":")
        if head != "processes":
            raise InputError(f"executor must be 'local', 'processes[:N]' or 'dask://host:port', got {spec!r}")
        try:
            workers = int(n) if n else (os.cpu_count() or 1)
        except ValueError:
            raise InputError(f"executor {spec!r}: the number of processes must be an integer, "
                             "e.g. 'processes:2'") from None
        if workers < 1:
            raise InputError(f"executor {spec!r}: need at least one process")
        return "processes", workers
    if spec.startswith("dask://") and len(spec) > len("dask://"):
        return "dask", "tcp://" + spec[len("dask://"):]
    if spec.startswith(("tcp://", "tls://", "inproc://", "ucx://")):
        return "dask", spec
    raise InputError("executor must be 'local', 'processes[:N]' or a Dask scheduler address 'dask://host:port', "
                     f"got {spec!r}")


def check_reachable(spec: str | None, timeout: float = 3.0) -> None:
    """Raise :class:`InputError` within ``timeout`` seconds if a Dask scheduler address does not
    answer (nothing listening, wrong host): a study must not wait or fail half-way for that."""
    kind, address = parse_executor(spec)
    if kind != "dask" or not str(address).startswith(("tcp://", "tls://")):
        return
    import socket

    hostport = str(address).split("://", 1)[1]
    host, _, port = hostport.rpartition(":")
    try:
        port_number = int(port)
    except ValueError:
        raise InputError(f"executor {spec!r}: a Dask scheduler address is 'dask://host:port' with a numeric port") \
            from None
    try:
        with socket.create_connection((host or "localhost", port_number), timeout=timeout):
            pass
    except OSError as exc:
        raise InputError(f"executor {spec!r}: no Dask scheduler answers at {host}:{port_number} within {timeout:g} s "
                         f"({exc.strerror or exc}); start one (`dask scheduler`) or use 'local' or 'processes:N'") \
            from None


def make_executor(spec: str | None):
    """``None``/"local", "processes[:N]", or a Dask scheduler address ("dask://host:port", "tcp://...")."""
    kind, arg = parse_executor(spec)
    if kind == "local":
        return LocalExecutor()
    if kind == "processes":
        return ProcessExecutor(arg)
    return DaskExecutor(arg)


def run_chunks(fn: Callable, payloads: Sequence, keys: Sequence[str], *, executor=None,
               cache: EvaluationCache | None = None, progress: Callable[[int], None] | None = None) -> list:
    """``[fn(p) for p in payloads]``, skipping chunks whose key is cached, caching each new one.

    ``fn`` must return a dict of arrays (picklable, for processes and Dask). Results come back in
    the payloads' order, whatever order the executor finishes them in.
    """
    executor = LocalExecutor() if executor is None else executor
    cache = EvaluationCache(None) if cache is None else cache  # an empty cache is falsy (len 0)
    results: list = [None] * len(payloads)
    todo = []
    for i, key in enumerate(keys):
        hit = cache.get(key)
        if hit is not None:
            results[i] = hit
            if progress:
                progress(i)
        else:
            todo.append(i)

    def done(j, result):
        i = todo[j]
        cache.put(keys[i], result)
        results[i] = result
        if progress:
            progress(i)

    executor.map(fn, [payloads[i] for i in todo], done)
    return results

"""The persistent side of a search: a journal file that repairs a torn last record, batch-atomic
writes, and trial-budget claims shared by every process on the study.

What optuna (5.1) already does, and what it does not
----------------------------------------------------
``optuna.storages.journal.JournalFileBackend`` appends one JSON line per operation under a lock
(``JournalFileSymlinkLock``: a symlink created with ``link``, forcibly broken after a 30 s grace
period when its holder died) and ``fsync``\\ s. Its reader skips a last line without a newline
(a write in progress), but nothing repairs it: the next append is written after the torn bytes,
the two form one undecodable line, and from then on every read raises ``JSONDecodeError``. A
write that fails (disk full) leaves the same torn tail. :class:`CheckedJournalBackend` keeps
optuna's file format, reader and lock and adds: at open and before each append (under the lock), a
torn tail is cut off and kept in ``<journal>.torn`` with a one-line warning; a line already merged
with a torn prefix (written by an earlier version) keeps its intact record; a failed append is
truncated back to the size before it; :meth:`CheckedJournalBackend.batch` writes many records in
one ``write`` + ``fsync``, so a killed process leaves every batch whole or absent.

Budget
------
``search.trials`` is a budget of the study, not of one process: :class:`TrialClaims` hands out
trial slots under an ``flock`` on ``<storage>.claims`` counting the finished trials in the storage
and the slots other live processes hold (a slot of a dead process is released: the kernel drops
its ``flock``, and its pid no longer exists). Storages that are not local files (a database
server) have no claims file: each process checks the count before each batch, so concurrent
processes may overshoot by up to one batch each.
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import json
import os
import socket
import time
import warnings
from pathlib import Path

from optuna.storages.journal import JournalFileBackend

from workbench.files import check_writable_folder, umask  # noqa: F401  (re-exported)

TORN_SUFFIX = ".torn"
RECORD_START = b'{"op_code":'  # how every optuna journal record begins (json.dumps of its dict)


@contextlib.contextmanager
def _held(lock):
    """Optuna's journal lock held for the block."""
    lock.acquire()
    try:
        yield
    finally:
        lock.release()


def _intact(line: bytes) -> bool:
    try:
        json.loads(line)
    except ValueError:
        return False
    return True


def split_intact(data: bytes) -> tuple[bytes, bytes, int]:
    """(intact records, set-aside bytes, records salvaged) of a journal's bytes: every complete
    line that decodes is kept; a line without its newline is set aside; an undecodable line keeps
    the last intact record it ends with (a torn write that the next append was written after)."""
    keep, aside, salvaged = [], [], 0
    pos = 0
    while pos < len(data):
        nl = data.find(b"\n", pos)
        if nl < 0:
            aside.append(data[pos:])
            break
        line = data[pos:nl + 1]
        pos = nl + 1
        if _intact(line):
            keep.append(line)
            continue
        start = line.rfind(RECORD_START)
        while start > 0 and not _intact(line[start:]):
            start = line.rfind(RECORD_START, 0, start)
        if start > 0:
            aside.append(line[:start] + b"\n")
            keep.append(line[start:])
            salvaged += 1
        else:
            aside.append(line)
    return b"".join(keep), b"".join(aside), salvaged


def _chmod_default(path: Path) -> None:
    """``path`` readable as the user's umask says (0644 by default), whoever created it."""
    with contextlib.suppress(OSError):
        os.chmod(path, 0o666 & ~umask())


class CheckedJournalBackend(JournalFileBackend):
    """Optuna's ``JournalFileBackend`` (same file, reader and lock) that repairs a torn tail and
    writes batches at once; see the module docstring."""

    def __init__(self, file_path: str | Path) -> None:
        super().__init__(str(file_path))
        _chmod_default(Path(file_path))
        self._buffer: list | None = None
        with _held(self._lock):
            self._repair()

    def _repair(self) -> None:
        p = Path(self._file_path)
        data = p.read_bytes()
        if not data or (data.endswith(b"\n") and all(_intact(x) for x in data.splitlines(keepends=True))):
            return
        keep, aside, salvaged = split_intact(data)
        if not aside:
            return
        torn = p.with_name(p.name + TORN_SUFFIX)
        with open(torn, "ab") as fh:
            fh.write(aside)
            fh.flush()
            os.fsync(fh.fileno())
        _chmod_default(torn)
        if keep == data[:len(keep)]:
            os.truncate(p, len(keep))
        else:  # an intact record after a torn one: rewrite the file whole
            tmp = p.with_name(f".{p.name}.repair")
            tmp.write_bytes(keep)
            _chmod_default(tmp)
            os.replace(tmp, p)
            self._log_number_offset = {0: 0}
        n = keep.count(b"\n")
        warnings.warn(f"{p}: a record cut short (a killed write or a full disk) was set aside in {torn} "
                      f"({len(aside)} bytes); the study resumes from the {n} intact records"
                      + (f", {salvaged} of them recovered from behind the cut" if salvaged else ""),
                      stacklevel=2)

    def append_logs(self, logs) -> None:
        if self._buffer is not None:
            self._buffer.extend(logs)
            return
        self._append(logs)

    def _append(self, logs) -> None:
        if not logs:
            return
        text = "".join(json.dumps(log, separators=(",", ":")) + "\n" for log in logs).encode("utf-8")
        with _held(self._lock):
            size = os.path.getsize(self._file_path)
            if size:
                with open(self._file_path, "rb") as fh:
                    fh.seek(size - 1)
                    if fh.read(1) != b"\n":
                        self._repair()
                        size = os.path.getsize(self._file_path)
            try:
                with open(self._file_path, "ab") as fh:
                    fh.write(text)
                    fh.flush()
                    os.fsync(fh.fileno())
            except OSError:
                with contextlib.suppress(OSError):
                    os.truncate(self._file_path, size)  # the journal stays readable
                raise

    @contextlib.contextmanager
    def batch(self):
        """Records appended inside go to the file in one write when the block ends (none if it
        raises)."""
        self._buffer = []
        try:
            yield
            logs = self._buffer
        finally:
            self._buffer = None
        self._append(logs)


def local_file(storage: str) -> Path | None:
    """The local file behind a storage (a journal path or ``sqlite:///file``), else None."""
    if "://" not in storage:
        return Path(storage)
    if storage.startswith("sqlite:///"):
        return Path(storage[len("sqlite:///"):])
    return None


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


class TrialClaims:
    """Trial slots of one study shared by every process through ``<file>.claims`` (see the module
    docstring); without a file (``None``) a process counts only the finished trials."""

    STALE_S = 3600.0  # a claim of another host older than this is dropped

    def __init__(self, base: Path | None, study_name: str):
        self.path = None if base is None else base.with_name(f"{base.name}.claims")
        self.study = study_name
        self.token = f"{socket.gethostname()}:{os.getpid()}:{id(self)}"
        self.held = 0

    @contextlib.contextmanager
    def _locked(self):
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX)
            with os.fdopen(os.dup(fd), "r+") as fh:
                text = fh.read()
                try:
                    claims = json.loads(text) if text.strip() else {}
                except ValueError:
                    claims = {}  # a torn claims file: the live processes claim again
                yield claims
                fh.seek(0)
                fh.truncate()
                fh.write(json.dumps(claims))
                fh.flush()
        finally:
            os.close(fd)

    @contextlib.contextmanager
    def exclusive(self):
        """The claims lock held for the block (no claim made); nothing without a claims file."""
        if self.path is None:
            yield
            return
        with self._locked():
            yield

    def _others(self, claims: dict) -> int:
        host, now = socket.gethostname(), time.time()
        mine = claims.setdefault(self.study, {})
        for token, c in list(mine.items()):
            dead = (c["host"] == host and not _alive(c["pid"])) or (c["host"] != host
                                                                      and now - c["time"] > self.STALE_S)
            if dead:
                del mine[token]
        return sum(c["n"] for t, c in mine.items() if t != self.token)

    def claim(self, want: int, total: int | None, finished) -> tuple[int, int, int]:
        """(slots granted now, 0..want; slots other live processes hold; the position of the
        first granted slot: finished trials + slots held by others). ``finished()`` counts the
        storage's finished trials (called under the lock). Positions are handed out once each,
        so every batch of every process gets its own sampler seed."""
        if self.path is None:
            done = finished()
            self.held = want if total is None else max(0, min(want, total - done))
            return self.held, 0, done
        with self._locked() as claims:
            others = self._others(claims)
            done = finished()
            self.held = want if total is None else max(0, min(want, total - done - others))
            if self.held:
                claims[self.study][self.token] = {"n": self.held, "pid": os.getpid(), "host": socket.gethostname(),
                                                  "time": time.time()}
        return self.held, others, done + others

    def release(self) -> None:
        if self.path is None or not self.held:
            self.held = 0
            return
        with self._locked() as claims:
            claims.get(self.study, {}).pop(self.token, None)
        self.held = 0


def is_disk_full(exc: BaseException) -> bool:
    return isinstance(exc, OSError) and exc.errno in (errno.ENOSPC, errno.EDQUOT)

"""File helpers of every layer: atomic writes, report folders replaced as a whole, checks before a run.

A reader never sees a half-written file: each is written to a temporary file in the same directory
and renamed into place (``os.replace`` is atomic on POSIX within one file system); a report folder
is staged beside its final place and swapped in whole (:func:`replace_folder`).
"""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
from pathlib import Path

from workbench.errors import InputError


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

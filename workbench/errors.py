"""Errors the workbench raises at its boundaries (user arrays, study files).

Every message names what was wrong, the offending value and what is allowed, so that a
user can fix the input without reading a traceback.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable


class WorkbenchError(Exception):
    """Base class of the workbench's own errors."""


class InputError(WorkbenchError, ValueError):
    """A non-physical or malformed input: names the parameter, its value and the allowed range."""


class StudyFileError(WorkbenchError):
    """A study file that cannot be run: names the file, the key path and the value."""

    def __init__(self, path, key_path: str, value, message: str):
        self.path = str(path)
        self.key_path = key_path
        self.value = value
        self.message = message
        super().__init__(self.__str__())

    def __str__(self) -> str:
        where = f"{self.path}: {self.key_path}" if self.key_path else self.path
        return f"{where}: {self.message} (got {self.value!r})"


def closest_names(name: str, valid: Iterable[str], n: int = 3) -> list[str]:
    """The valid names closest to ``name`` (for 'did you mean' suggestions)."""
    valid = list(valid)
    hits = difflib.get_close_matches(name, valid, n=n, cutoff=0.5)
    if not hits:
        lowered = {v.lower(): v for v in valid}
        hits = [lowered[h] for h in difflib.get_close_matches(name.lower(), list(lowered), n=n, cutoff=0.4)]
    return hits


def unknown_name_message(kind: str, name: str, valid: Iterable[str]) -> str:
    valid = sorted(valid)
    hints = closest_names(name, valid)
    hint = f"; did you mean {', '.join(repr(h) for h in hints)}?" if hints else ""
    return f"unknown {kind} {name!r}{hint} Valid: {', '.join(valid)}"

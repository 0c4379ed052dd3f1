"""Errors the workbench raises at its boundaries (user arrays, study files).

Every message names what was wrong, the offending value and what is allowed, so that a
user can fix the input without reading a traceback.
"""

from __future__ import annotations

import difflib
import importlib.util
from collections.abc import Iterable
from os import PathLike
from typing import Protocol


class WorkbenchError(Exception):
    """Base class of the workbench's own errors."""


class InputError(WorkbenchError, ValueError):
    """A non-physical or malformed input: names the parameter, its value and the allowed range."""


class StudyFileError(WorkbenchError):
    """A study file that cannot be run: names the file, the key path and the value."""

    def __init__(self, path: str | PathLike[str], key_path: str, value: object, message: str):
        self.path = str(path)
        self.key_path = key_path
        self.value = value
        self.message = message
        super().__init__(self.__str__())

    def __str__(self) -> str:
        key = self.key_path if self.key_path.isprintable() else self.key_path.encode("unicode_escape").decode()
        where = f"{self.path}: {key}" if key else self.path
        got = "" if self.value is None else f" (got {_short_repr(self.value, 200)})"
        return f"{where}: {self.message}{got}"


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


def check_choice(name: str, value: object, valid: Iterable[str]) -> None:
    """Raise :class:`InputError` unless ``value`` is one of ``valid`` (the message lists them and the
    closest names)."""
    valid = tuple(valid)
    if value not in valid:
        raise InputError(unknown_name_message(name, str(value), valid))


def _short_repr(value: object, limit: int = 80) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


class LineLookup(Protocol):
    """What gives a key path's line in its file (:class:`workbench.yamlfile.YamlDocument`)."""

    def line(self, *keys: str | int) -> int | None: ...


class FileProblem:
    """One problem of an input file: key path, value, what is wrong and how to fix it, line, severity."""

    __slots__ = ("path", "key", "value", "message", "line", "severity")

    def __init__(self, path: str | PathLike[str], key: str, value: object, message: str, line: int | None = None,
                 severity: str = "error"):
        self.path, self.key, self.value, self.message = str(path), key, value, message
        self.line, self.severity = line, severity

    def __str__(self) -> str:
        where = f"{self.path}" + (f":{self.line}" if self.line else "")
        key = f" {self.key}:" if self.key else ""
        got = "" if self.value is None else f" (got {_short_repr(self.value)})"
        return f"{where}:{key} {self.message}{got}"


class FileProblems(InputError):
    """Every error found in one or more input files, raised together (one line each)."""

    def __init__(self, problems: list[FileProblem]):
        self.problems = list(problems)
        errors = [p for p in self.problems if p.severity == "error"]
        head = f"{len(errors)} problem{'s' if len(errors) != 1 else ''} found:"
        super().__init__("\n".join([head] + [f"  {p}" for p in errors]))


class Problems:
    """A collector of :class:`FileProblem` for one file (``error``/``warning`` record, ``raise_errors`` raises)."""

    def __init__(self, path: str | PathLike[str]):
        self.path = path
        self.items: list[FileProblem] = []

    @staticmethod
    def key_text(keys: str | Iterable[str | int]) -> str:
        if isinstance(keys, str):
            return keys
        out = ""
        for k in keys:
            out += f"[{k}]" if isinstance(k, int) else (f".{k}" if out else str(k))
        return out

    def error(self, keys: str | Iterable[str | int], value: object, message: str, line: int | None = None) -> None:
        self.items.append(FileProblem(self.path, self.key_text(keys), value, message, line, "error"))

    def warning(self, keys: str | Iterable[str | int], value: object, message: str, line: int | None = None) -> None:
        self.items.append(FileProblem(self.path, self.key_text(keys), value, message, line, "warning"))

    def add(self, problem: FileProblem, doc: LineLookup | None = None) -> None:
        if problem.line is None and doc is not None and problem.key:
            parts = tuple(int(p) if p.isdigit() else p for p in problem.key.replace("[", ".").replace("]", "")
                          .split(".") if p)
            problem.line = doc.line(*parts)
        problem.path = str(self.path)
        self.items.append(problem)

    @property
    def errors(self) -> list[FileProblem]:
        return [p for p in self.items if p.severity == "error"]

    @property
    def warnings(self) -> list[FileProblem]:
        return [p for p in self.items if p.severity == "warning"]

    def raise_errors(self) -> None:
        if self.errors:
            raise FileProblems(self.items)


class MissingExtraError(WorkbenchError):
    """An optional part of the workbench whose packages are not installed: names the extra to install."""


def require_extra(module: str, extra: str, feature: str) -> None:
    """Raise :class:`MissingExtraError` unless ``module`` imports; ``extra`` is the pyproject extra that
    installs it (``pip install -e ".[extra]"``), ``feature`` what needs it."""
    if importlib.util.find_spec(module) is None:
        raise MissingExtraError(f"{feature} needs the package {module!r}, which is not installed; "
                                f"install the optional part with: pip install -e \".[{extra}]\" "
                                f"(or pip install \"workbench[{extra}]\")")

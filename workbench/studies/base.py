"""What every study file shares, and the loader that turns a YAML file into a validated config.

Validation errors become one :class:`~workbench.errors.StudyFileError` naming the file, the key
path and the value; unknown keys get the closest valid names suggested.
"""

from __future__ import annotations

import re
import types
import typing
from dataclasses import dataclass, field
from pathlib import Path

import pydantic
from pydantic import BaseModel

from workbench.errors import StudyFileError, closest_names
from workbench.studies.schema import StudyConfig, StudyModel  # noqa: F401  (re-exported for validate callers)


@dataclass
class StudyContext:
    """Where a study runs: its file, the (staging) output directory, options from the CLI."""

    study_path: Path
    out_dir: Path
    name: str
    options: dict = field(default_factory=dict)
    cache_dir: Path | None = None  # finished evaluations, kept across runs (resume after a kill)
    headline: str = ""  # one line the CLI prints at the end (the study's main result)
    warnings: list = field(default_factory=list)  # every warning the run printed, for its report

    _executor: object = None

    def executor(self, config):
        """The executor the CLI option or the study file asks for (CLI first); closed by
        :meth:`close` when the study ends."""
        from workbench.execution import make_executor

        if self._executor is None:
            self._executor = make_executor(self.options.get("executor") or getattr(config, "executor", None))
        return self._executor

    def close(self) -> None:
        if self._executor is not None:
            self._executor.close()
            self._executor = None

    def cache(self):
        from workbench.execution import EvaluationCache

        return EvaluationCache(self.cache_dir)

    def resolve(self, relative: str | Path) -> Path:
        """A path from the study file, relative to the file's own folder."""
        p = Path(relative)
        return p if p.is_absolute() else (self.study_path.parent / p)


def read_yaml(path: Path) -> dict:
    """A study file parsed strictly (:func:`workbench.yamlfile.load_yaml`: duplicate keys, aliases,
    oversized or non-regular files refused, each error with its line)."""
    from workbench.errors import InputError
    from workbench.yamlfile import load_yaml

    path = Path(path)
    if not path.exists():
        raise StudyFileError(path, "", str(path), "study file not found")
    try:
        data = load_yaml(path, "study file").data
    except InputError as exc:
        text = str(exc).replace(f"{path}: ", "", 1)
        raise StudyFileError(path, "", None, text) from None
    if not isinstance(data, dict):
        raise StudyFileError(path, "", type(data).__name__, "a study file must be a mapping of keys")
    return data


def _unwrap(annotation):
    """The model class(es) an annotation can contain (through Optional, list, dict, Union)."""
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _unwrap(typing.get_args(annotation)[0])
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    if origin in (typing.Union, types.UnionType, list, tuple, dict):
        found = []
        for arg in typing.get_args(annotation):
            found += _unwrap(arg)
        return found
    return []


def _valid_keys_at(model: type[BaseModel], loc: tuple) -> list[str]:
    """Field names of the (sub)model that holds the key at ``loc`` (for suggestions)."""
    models = [model]
    for part in loc[:-1]:
        if isinstance(part, int):
            continue
        nxt = []
        for m in models:
            f = m.model_fields.get(part)
            if f is not None:
                nxt += _unwrap(f.annotation)
        if nxt:
            models = nxt
    names = set()
    for m in models:
        names |= set(m.model_fields)
    return sorted(names)


_TYPE_TAG = re.compile(r"^(float|int|str|bool|bytes|none|list\[.*\]|dict\[.*\]|tuple\[.*\]|"
                       r"literal\[.*\]|function-.*|is-instance\[.*\]|constrained-.*|.*\[.*\])$")


def _model_names(cls=BaseModel) -> set[str]:
    names = set()
    for sub in cls.__subclasses__():
        names.add(sub.__name__)
        names |= _model_names(sub)
    return names


def _is_union_tag(part) -> bool:
    return isinstance(part, str) and (bool(_TYPE_TAG.match(part)) or part in _model_names())


def _key_path(loc: tuple) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


def validate(model: type[BaseModel], data: dict, path: Path):
    """Validate ``data`` against ``model``; the first error becomes a StudyFileError."""
    try:
        return model.model_validate(data)
    except pydantic.ValidationError as exc:
        errors = exc.errors(include_url=False)
        # a misspelt required key shows as "missing" and as "unknown key": name the typo first,
        # with its closest valid names
        err = next((e for e in errors if e["type"] == "extra_forbidden"), errors[0])
        # pydantic puts union members' tags (type or model names) in loc; they are not keys
        loc = tuple(p for p in err["loc"] if not _is_union_tag(p))
        value = err.get("input")
        if err["type"] == "extra_forbidden":
            key = loc[-1] if loc else "?"
            valid = _valid_keys_at(model, loc)
            hints = closest_names(str(key), valid)
            hint = f"; did you mean {', '.join(repr(h) for h in hints)}?" if hints else ""
            msg = f"unknown key {key!r}{hint} Valid keys here: {', '.join(valid)}"
            raise StudyFileError(path, _key_path(loc), value, msg) from None
        msg = err["msg"].removeprefix("Value error, ")
        if err["type"] == "missing":
            valid = _valid_keys_at(model, loc)
            msg = f"required key {loc[-1]!r} is missing"
            value = None if not valid else "(absent)"
        raise StudyFileError(path, _key_path(loc), value, msg) from None

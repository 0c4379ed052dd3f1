"""Input YAML files read strictly, with the line of every key.

Every file a study reads (study, design, installation, bench-data description) goes through
:func:`load_yaml`: it refuses what a careless or hostile file could do to a plain ``yaml.safe_load``

- a path that is not a regular file (``/dev/zero``, a folder, a FIFO) or is larger than
  :data:`MAX_BYTES`, before anything is read;
- a key given twice in one mapping (plain YAML keeps the last value silently): an error naming both lines;
- aliases (``*name``): an alias bomb of a kilobyte expands to gigabytes; no input file needs them;

and keeps the line of each key path (:attr:`YamlDocument.lines`), so that a problem found later
(a unit that does not exist, a value out of range) can say where it is.
"""

from __future__ import annotations

import dataclasses
import os
import stat
from pathlib import Path

import yaml

from workbench.errors import InputError

MAX_BYTES = 2_000_000  # [bytes] the largest study or design file is a few kB; bench data is CSV, not YAML


class _StrictLoader(yaml.SafeLoader):
    """SafeLoader without aliases and without duplicate keys."""

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            raise InputError(f"line {event.start_mark.line + 1}: YAML aliases (*{event.anchor}) are not accepted "
                             "in workbench files; write the value out")
        return super().compose_node(parent, index)

    def construct_mapping(self, node, deep=False):
        seen: dict = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            try:
                hash(key)
            except TypeError:
                raise InputError(f"line {key_node.start_mark.line + 1}: a mapping key must be a plain name, "
                                 f"got {key!r}") from None
            line = key_node.start_mark.line + 1
            if key in seen:
                raise InputError(f"key {key!r} is given twice (lines {seen[key]} and {line}); keep one")
            seen[key] = line
        return super().construct_mapping(node, deep=deep)


_StrictLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _StrictLoader.construct_mapping)


@dataclasses.dataclass(frozen=True)
class YamlDocument:
    """A parsed file: its data and the line (1-based) of every key path, e.g. ``("parameters", "d0")``."""

    data: object
    lines: dict

    def line(self, *path) -> int | None:
        """The line of the longest prefix of ``path`` that has one (``None`` if none)."""
        path = tuple(path)
        while path:
            if path in self.lines:
                return self.lines[path]
            path = path[:-1]
        return None


def _key_lines(node, prefix: tuple, out: dict) -> None:
    if isinstance(node, yaml.MappingNode):
        for key_node, value_node in node.value:
            if isinstance(key_node, yaml.ScalarNode):
                path = prefix + (key_node.value,)
                out[path] = key_node.start_mark.line + 1
                _key_lines(value_node, path, out)
    elif isinstance(node, yaml.SequenceNode):
        for k, item in enumerate(node.value):
            path = prefix + (k,)
            out[path] = item.start_mark.line + 1
            _key_lines(item, path, out)


def check_input_file(path: Path, what: str = "file", max_bytes: int = MAX_BYTES) -> None:
    """Raise :class:`InputError` unless ``path`` is an existing regular file of at most ``max_bytes``."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise InputError(f"{path}: {what} not found") from None
    except OSError as exc:
        raise InputError(f"{path}: {what} cannot be read ({exc.strerror})") from None
    if not stat.S_ISREG(st.st_mode):
        raise InputError(f"{path}: not a regular file (a {what} is a text file)")
    if st.st_size > max_bytes:
        raise InputError(f"{path}: {st.st_size:,} bytes is too large for a {what} (at most {max_bytes:,})")


def parse_yaml(text: str, name: str = "<text>") -> YamlDocument:
    """Parse YAML text strictly (see the module docstring); errors name ``name`` and the line."""
    loader = _StrictLoader(text)
    try:
        node = loader.get_single_node()
        lines: dict = {}
        if node is not None:
            _key_lines(node, (), lines)
        data = loader.construct_document(node) if node is not None else None
    except InputError as exc:
        raise InputError(f"{name}: {exc}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise InputError(f"{name}: not valid YAML{where}: {problem}") from None
    finally:
        loader.dispose()
    return YamlDocument(data, lines)


def load_yaml(path: str | Path, what: str = "file", max_bytes: int = MAX_BYTES) -> YamlDocument:
    """Read and parse an input file strictly; every error is an :class:`InputError` naming the file."""
    path = Path(path)
    check_input_file(path, what, max_bytes)
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"{path}: not a UTF-8 text file (byte {exc.start}); a {what} is YAML text") from None
    return parse_yaml(text, str(path))

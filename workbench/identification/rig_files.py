"""Bench data as test rigs write them: one file per test, metadata above the header, units in the headers.

A damper test rig exports each test as a text (or xlsx) file such as::

    Test rig;HDP-200
    Specimen;J6H36-02-00 s/n 0031
    Temperature;45 °C
                                          <- metadata lines above the header (kept, shown in the report)
    Time [s];Disp [mm];Force [kN]         <- the header: a name and a unit in brackets or parentheses
    0;-24,619;0,0101896

:func:`read_rig_data` reads such files as a :class:`RigSpec` describes them (which files, which header is
which quantity, the sign conventions, the test conditions) and returns every test in the workbench's SI
units and conventions (:class:`~workbench.identification.bench.BenchTest`: x extension positive, force
tension positive; the design note's *Sign conventions*), what was read from each file
(:class:`RigFileRecord`) and **every** problem found (:class:`Problem`, errors and warnings, each naming
the file, the line and the column), so that a file's problems can all be listed in one run.

Detected unless stated: the encoding (a byte-order mark, else UTF-8, else Windows-1252), the delimiter
(``;``, tab, ``,`` or ``|``: the one that splits the data lines into one constant number of fields), the
decimal mark (``,`` when data cells are written ``12,5``), the header line (the first line holding every
mapped column). Units come from the header (``Disp [mm]``, ``Force (kN)``) or from the column's stated
``unit``, and are converted with :mod:`workbench.units` (pint). Rows with an empty or ``NaN`` cell are
dropped and said so; cells that are not numbers, time that repeats or runs backwards, a time step
1000 times the typical one (a broken cell) are errors. The checks against the design (stroke, rating,
sampling rate for the excitation) are :mod:`workbench.identification.plausibility`'s.
"""

from __future__ import annotations

import glob
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from workbench.errors import FileProblem, InputError, StudyFileError
from workbench.identification.bench import MIN_SAMPLES, BenchTest, reconstruct_time, split_points
from workbench.identification.rig_formats import (
    Problem,
    StopFile,
    detect_decimal,
    parse_number,
    read_text_rows,
    read_xlsx_rows,
)
from workbench.units import check_unit, factor, to_si

__all__ = ["ROLES", "Column", "FileEntry", "Problem", "RigDataError", "RigFileRecord", "RigSpec", "RigData",
           "detect_columns", "file_problem", "header_unit", "problems_of_rig_file", "read_rig_data", "resolve_files",
           "si_file_record"]

#: Quantities a column may hold, with the SI unit the workbench stores them in.
ROLES = {"time": "s", "displacement": "m", "force": "N", "velocity": "m/s", "temperature": "degC",
         "pressure": "Pa"}
#: Test conditions a study or a file's metadata may state, with their SI units.
CONDITIONS = {"temperature": "degC", "amplitude": "m", "frequency": "Hz"}
_CONDITION_KEYS = {"temperature": re.compile(r"temp", re.I), "amplitude": re.compile(r"ampl", re.I),
                   "frequency": re.compile(r"freq", re.I)}
_MISSING = {"", "nan", "-nan", "na", "n/a", "-", "--", "null", "none"}
_UNIT_IN_HEADER = re.compile(r"^(.*?)\s*[\[(]\s*([^\])]*?)\s*[\])]\s*$")
#: A time step this many times the median is a broken cell, not a pause of the rig.
TIME_JUMP_FACTOR = 1000.0
#: At most this many lines are named in one message; the others are counted.
_LINES_SHOWN = 5


@dataclass(frozen=True)
class Column:
    """A file's column: its header as written (with or without the bracketed unit) and its unit."""

    header: str
    unit: str | None = None


@dataclass(frozen=True)
class FileEntry:
    """A file (or glob) of the data section, with its test id and conditions if the study states them."""

    path: str
    test_id: str | None = None
    conditions: Mapping = field(default_factory=dict)


@dataclass(frozen=True)
class RigSpec:
    """How to read the rig files (every field but ``files`` and ``columns`` is detected or defaulted).

    Attributes
    ----------
    files : tuple of FileEntry
        Paths or globs, relative to ``base_dir`` of :func:`read_rig_data`.
    columns : mapping role -> Column, or None
        ``time``, ``displacement``, ``force`` (and ``velocity``, ``temperature``, ``pressure``; ``test_id``
        for a file holding several tests). Displacement and force are needed, and time or velocity
        (or ``sample_rate_Hz``). None or empty: found in each file by their names (:func:`detect_columns`).
    delimiter, decimal, encoding : str or None
        Detected when None.
    header_row : int or None
        The header's line number (1-based); detected when None.
    extension : {"positive", "negative"}
        The sign the file gives the displacement as the damper extends.
    force : {"tension positive", "compression positive"}
        The sign convention of the file's force.
    conditions : mapping
        Test conditions of every file (``temperature``, ``amplitude``, ``frequency``; values with units).
    sample_rate_Hz : float or None
        For files without a time column.
    """

    files: tuple
    columns: Mapping
    delimiter: str | None = None
    decimal: str | None = None
    header_row: int | None = None
    encoding: str | None = None
    extension: str = "positive"
    force: str = "tension positive"
    conditions: Mapping = field(default_factory=dict)
    sample_rate_Hz: float | None = None


class RigDataError(StudyFileError, InputError):
    """Every error of a data section: the first as a :class:`StudyFileError`, the others listed below it;
    ``problems`` as :class:`~workbench.errors.FileProblem` (``workbench validate`` lists them one a line),
    ``data_problems`` as :class:`Problem`."""

    def __init__(self, problems: list[Problem]):
        self.data_problems = list(problems)
        self.problems = [file_problem(p) for p in self.data_problems]
        first = self.data_problems[0]
        StudyFileError.__init__(self, first.file, first.where, first.value, first.message)

    def __str__(self) -> str:
        text = StudyFileError.__str__(self)
        rest = self.data_problems[1:]
        if rest:
            text += f"\n  and {len(rest)} more problem(s) in the data:\n" + "\n".join(f"  {p}" for p in rest)
        return text


@dataclass(frozen=True)
class RigFileRecord:
    """What was read from one file (for the report's data section).

    Attributes
    ----------
    path : Path
    encoding, delimiter, decimal : str
        As detected or stated.
    header_line : int
        Line number of the header.
    metadata : tuple of str
        The lines above the header, as written.
    metadata_values : dict
        ``key: value`` pairs parsed from them.
    columns : tuple of dict
        Per column used: role, header, unit, scale and offset to SI, sign applied.
    rows : int
        Data lines below the header; ``dropped``: (line, reason) of those not used.
    tests : tuple of str
    conditions : dict test_id -> dict
        Conditions of each test in SI (temperature degC, amplitude m, frequency Hz) and where each came from.
    raw : dict role -> ndarray
        The used rows in the file's own units and signs (for the raw loops).
    lines : ndarray of int
        Line number of each used row.
    """

    path: Path
    encoding: str
    delimiter: str
    decimal: str
    header_line: int
    metadata: tuple
    metadata_values: dict
    columns: tuple
    rows: int
    dropped: tuple
    tests: tuple
    conditions: dict
    raw: dict
    lines: np.ndarray


@dataclass(frozen=True)
class RigData:
    """Every test read, what each file held, and every problem (errors and warnings)."""

    tests: list
    files: list
    problems: list

    @property
    def errors(self) -> list[Problem]:
        return [p for p in self.problems if p.severity == "error"]

    @property
    def warnings(self) -> list[Problem]:
        return [p for p in self.problems if p.severity == "warning"]


def header_unit(cell: str) -> tuple[str, str | None]:
    """``("Disp", "mm")`` from ``"Disp [mm]"`` or ``"Disp (mm)"``; ``(cell, None)`` without brackets."""
    m = _UNIT_IN_HEADER.match(cell.strip())
    return (m.group(1).strip(), m.group(2).strip() or None) if m else (cell.strip(), None)


def _lines_text(lines) -> str:
    lines = list(lines)
    shown = ", ".join(str(k) for k in lines[:_LINES_SHOWN])
    return shown + (f" and {len(lines) - _LINES_SHOWN} more" if len(lines) > _LINES_SHOWN else "")


# --- files -----------------------------------------------------------------------------------------
def resolve_files(spec: RigSpec, base_dir, key: str = "data.files") -> tuple[list, list[Problem]]:
    """The files of ``spec`` as (path, entry), globs expanded in sorted order; a pattern that matches
    nothing and a file listed twice are problems naming ``key``."""
    base = Path(base_dir)
    out, problems, seen = [], [], set()
    for k, entry in enumerate(spec.files):
        pattern = entry.path if Path(entry.path).is_absolute() else str(base / entry.path)
        matches = sorted(glob.glob(pattern)) if glob.has_magic(entry.path) else [pattern]
        matches = [m for m in matches if Path(m).is_file()]
        if not matches:
            problems.append(Problem(str(base), f"{key}[{k}]", entry.path,
                                    f"no file matches (paths are relative to the study file's folder {base.name!r})"))
        for m in matches:
            p = Path(m).resolve()
            if p in seen:
                problems.append(Problem(str(p), f"{key}[{k}]", entry.path, "this file is listed twice"))
                continue
            seen.add(p)
            out.append((Path(m), entry))
    return out, problems


def _matches(cell: str, header: str) -> bool:
    name, _ = header_unit(cell)
    h = header.strip().lower()
    return h in (cell.strip().lower(), name.lower())


def _find_header(rows, numbers, spec: RigSpec, path) -> int:
    wanted = [c.header for c in spec.columns.values()]
    if spec.header_row is not None:
        if spec.header_row not in numbers:
            raise StopFile(Problem(str(path), "data.header_row", spec.header_row,
                                f"line {spec.header_row} of the file is blank or beyond its {numbers[-1]} lines"))
        return numbers.index(spec.header_row)
    for i, row in enumerate(rows):
        if all(any(_matches(c, h) for c in row) for h in wanted):
            return i
    best = max(range(len(rows)), key=lambda i: sum(any(_matches(c, h) for c in rows[i]) for h in wanted))
    found = [h for h in wanted if any(_matches(c, h) for c in rows[best])]
    missing = [h for h in wanted if h not in found]
    raise StopFile(Problem(str(path), f"line {numbers[best]} (header)", rows[best],
                        f"no line holds every mapped column; missing {', '.join(repr(m) for m in missing)} "
                        f"(data.columns maps {', '.join(repr(h) for h in wanted)}; state data.header_row if the "
                        "header is there)"))


def _units(header_cells, header_line, spec: RigSpec, path, problems) -> dict:
    """role -> (index, header, unit, scale, offset) of every mapped column (test_id: no unit)."""
    out = {}
    for role, col in spec.columns.items():
        idx = next((i for i, c in enumerate(header_cells) if _matches(c, col.header)), None)
        if idx is None:  # a stated header_row that does not hold the column
            problems.append(Problem(str(path), f"line {header_line} (header)", header_cells,
                                    f"no column {col.header!r} (data.columns.{role}) on the header line"))
            continue
        cell = header_cells[idx]
        if role == "test_id":
            out[role] = (idx, cell, None, 1.0, 0.0)
            continue
        _, in_header = header_unit(cell)
        unit = col.unit or in_header
        where = f"line {header_line}, column {cell!r}"
        if unit is None:
            problems.append(Problem(str(path), where, cell, f"no unit: the header has none in brackets; state it "
                                    f"(data.columns.{role}: {{header: {col.header!r}, unit: ...}})"))
            continue
        if col.unit and in_header and col.unit != in_header:
            problems.append(Problem(str(path), where, cell, f"the header says {in_header!r} but data.columns.{role} "
                                    f"states unit {col.unit!r}; state one of them"))
            continue
        try:
            scale, offset = factor(unit, ROLES[role], key=f"data.columns.{role}")
        except InputError as exc:
            problems.append(Problem(str(path), where, unit, str(exc)))
            continue
        out[role] = (idx, cell, unit, scale, offset)
    return out


def _metadata(rows, decimal) -> tuple[tuple, dict]:
    """The lines above the header (cells joined: ``key: value``) and their ``key: value`` pairs
    (decimal commas of numbers made points)."""
    lines, values = [], {}
    for row in rows:
        cells = [c for c in row if c != ""]
        text = " ".join(cells).lstrip("#").strip()
        if len(cells) >= 2:
            key, value = cells[0].rstrip(":= ").lstrip("#").strip(), " ".join(cells[1:])
            text = f"{key}: {value}"
        elif re.search(r"[:=]", text):
            key, value = (s.strip() for s in re.split(r"[:=]", text, maxsplit=1))
        else:
            key = value = ""
        lines.append(text)
        if key:
            values[key] = re.sub(r"(\d),(\d)", r"\1.\2", value) if decimal == "," else value
    return tuple(lines), values


def _parse_rows(rows, numbers, start, units, decimal, path, problems):
    """Numbers of the mapped columns per data row (file units); rows with missing cells dropped."""
    width = len(rows[start])
    roles = [r for r in units if r != "test_id"]
    values = {r: [] for r in roles}
    ids, used, dropped = [], [], []
    bad: dict[tuple, list] = {}
    for row, line in zip(rows[start + 1:], numbers[start + 1:]):
        if len(row) != width and not (len(row) < width and all(units[r][0] < len(row) for r in units)):
            bad.setdefault(("fields", None), []).append((line, len(row)))
            continue
        cells = {r: row[units[r][0]] for r in units}
        missing = [r for r in roles if cells[r].lower() in _MISSING]
        if missing:
            dropped.append((line, f"no value ({cells[missing[0]] or 'empty'}) in column {units[missing[0]][1]!r}"))
            continue
        parsed = {}
        for r in roles:
            try:
                parsed[r] = parse_number(cells[r], decimal)
            except ValueError:
                bad.setdefault(("number", r), []).append((line, cells[r]))
                continue
            if not math.isfinite(parsed[r]):
                bad.setdefault(("finite", r), []).append((line, cells[r]))
        if len(parsed) < len(roles) or not all(math.isfinite(v) for v in parsed.values()):
            continue
        for r in roles:
            values[r].append(parsed[r])
        ids.append(cells.get("test_id"))
        used.append(line)
    for (kind, role), hits in bad.items():
        line, value = hits[0]
        more = f"; so are lines {_lines_text(h[0] for h in hits[1:])}" if len(hits) > 1 else ""
        if kind == "fields":
            problems.append(Problem(str(path), f"line {line}", value, f"expected {width} fields like the header on "
                                    f"line {numbers[start]}, got {value}{more}"))
        else:
            what = "not a number" + (f" with decimal mark {decimal!r}" if kind == "number" else "") \
                if kind == "number" else "must be a finite number"
            problems.append(Problem(str(path), f"line {line}, column {units[role][1]!r}", value, what + more))
    return {r: np.asarray(v, dtype=float) for r, v in values.items()}, ids, np.asarray(used, dtype=int), dropped


# --- from rows to tests ----------------------------------------------------------------------------
def _condition(value, name: str, key: str, path, problems, severity: str = "error"):
    try:
        return to_si(value, CONDITIONS[name], key=key)
    except InputError as exc:
        note = "; not used as the test's condition" if severity == "warning" else ""
        problems.append(Problem(str(path), key, value, str(exc).removeprefix(f"{key}: ") + note, severity))
        return None


def _conditions(entry: FileEntry, spec: RigSpec, meta: dict, path, problems) -> dict:
    """Each condition in SI with where it came from: the file's entry, the data section, the metadata."""
    out = {}
    from_meta = {}
    for key, text in meta.items():
        for name, pattern in _CONDITION_KEYS.items():
            if name not in from_meta and pattern.search(key):
                _, unit = header_unit(key)
                m = re.match(r"^\s*([-+]?\d[\d.]*(?:[eE][-+]?\d+)?)\s*(.*)$", text)
                if not m or not (m.group(2) or unit):
                    continue  # a condition without a number or a unit is left as text
                value = _condition(f"{m.group(1)} {m.group(2) or unit}".strip(), name, f"metadata {key!r}", path,
                                   problems, "warning")  # a rig's free text: never a reason to stop
                if value is not None:
                    from_meta[name] = value
    for name in CONDITIONS:
        for source, where in ((entry.conditions, "data.files"), (spec.conditions, "data.conditions")):
            if name in source:
                value = _condition(source[name], name, f"{where}.{name}", path, problems)
                if value is not None:
                    out[name] = (value, "study file")
                    m = from_meta.get(name)
                    if m is not None and not math.isclose(m, value, rel_tol=0.01, abs_tol=0.5 if name == "temperature"
                                                          else 0.0):
                        problems.append(Problem(str(path), f"metadata ({name})", m, f"the file's metadata says "
                                                f"{m:.6g} {CONDITIONS[name]}, the study {value:.6g}: the study's "
                                                "value is used", "warning"))
                break
        if name not in out and name in from_meta:
            out[name] = (from_meta[name], "file metadata")
    return out


def _time(t, lines, tid, path, col, problems) -> bool:
    """Time strictly increasing, no jump of 1000 typical steps; gaps said (they split the test)."""
    steps = np.diff(t)
    where = lambda k: f"line {lines[k]}, column {col!r}"
    rep = np.flatnonzero(steps == 0.0) + 1
    back = np.flatnonzero(steps < 0.0) + 1
    if rep.size:
        k = rep[0]
        also = "" if rep.size == 1 else f"; so do lines {_lines_text(lines[rep[1:]])}"
        problems.append(Problem(str(path), where(k), float(t[k]), f"time repeats in test {tid!r}: line {lines[k - 1]} "
                                f"has the same time{also}"))
    if back.size:
        k = back[0]
        problems.append(Problem(str(path), where(k), float(t[k]), f"time runs backwards in test {tid!r}: "
                                f"{t[k]!r} s follows {t[k - 1]!r} s on line {lines[k - 1]}"
                                + ("" if back.size == 1 else f"; so do lines {_lines_text(lines[back[1:]])}")))
    if rep.size or back.size:
        return False
    typical = float(np.median(steps))
    jump = np.flatnonzero(steps > TIME_JUMP_FACTOR * typical) + 1
    if jump.size:
        k = jump[0]
        problems.append(Problem(str(path), where(k), float(t[k]), f"time jumps by {steps[k - 1]:.6g} s after line "
                                f"{lines[k - 1]}, {steps[k - 1] / typical:.3g} times the typical step {typical:.6g} s: "
                                "a broken cell"))
        return False
    for k in split_points(t):
        problems.append(Problem(str(path), where(k), float(t[k]), f"a gap of {steps[k - 1]:.6g} s (the typical step "
                                f"is {typical:.6g} s) after line {lines[k - 1]}: test {tid!r} is fitted as separate "
                                "segments there", "warning"))
    return True


def _tests_of(path, entry, spec, arrays, ids, lines, units, problems) -> list[BenchTest]:
    x_sign = -1.0 if spec.extension == "negative" else 1.0
    f_sign = -1.0 if spec.force == "compression positive" else 1.0
    si = {r: a * units[r][3] + units[r][4] for r, a in arrays.items()}
    if "test_id" in units:
        keys = list(dict.fromkeys(ids))
        groups = [(str(k), np.array([i == k for i in ids])) for k in keys]
    else:
        groups = [(entry.test_id or path.stem, np.ones(lines.size, dtype=bool))]
    tests = []
    for tid, m in groups:
        if m.sum() < MIN_SAMPLES:
            problems.append(Problem(str(path), f"line {lines[m][0] if m.any() else '-'}", tid,
                                    f"test {tid!r} has {int(m.sum())} usable rows; at least {MIN_SAMPLES} are needed"))
            continue
        x = x_sign * si["displacement"][m]
        force = f_sign * si["force"][m]
        v = x_sign * si["velocity"][m] if "velocity" in si else None
        if "time" in si:
            t = si["time"][m]
            if not _time(t, lines[m], tid, path, units["time"][1], problems):
                continue
            source = "measured"
        elif spec.sample_rate_Hz:
            t, source = np.arange(x.size) / float(spec.sample_rate_Hz), "sample rate"
        elif v is not None:
            try:
                t, source = reconstruct_time(x, v), "rebuilt from x and v"
            except InputError as exc:
                problems.append(Problem(str(path), f"line {lines[m][0]}", tid, f"test {tid!r}: {exc}"))
                continue
        else:
            problems.append(Problem(str(path), "data.columns", list(spec.columns),
                                    "no time: map data.columns.time, or give data.sample_rate_Hz, or a velocity "
                                    "column"))
            continue
        if np.ptp(x) <= 0.0:
            problems.append(Problem(str(path), f"line {lines[m][0]}, column {units['displacement'][1]!r}", float(x[0]),
                                    f"test {tid!r}: the displacement never changes"))
            continue
        tests.append(BenchTest(tid, t, x, v, force, lines[m], source, str(path)))
    return tests


def _read_one(path: Path, entry: FileEntry, spec: RigSpec, problems: list) -> tuple[RigFileRecord | None, list]:
    if path.suffix.lower() in (".xlsx", ".xlsm"):
        rows, numbers, fmt = read_xlsx_rows(path)
    else:
        rows, numbers, fmt = read_text_rows(path, spec.encoding, spec.delimiter)
    if not spec.columns:  # found by their names in the header
        found = detect_columns(rows)
        if found is None:
            raise StopFile(Problem(str(path), "data.columns", None, _NO_COLUMNS + "; map them in data.columns"))
        spec = replace(spec, columns=found)
    start = _find_header(rows, numbers, spec, path)
    header = rows[start]
    if len(rows) <= start + 1:
        raise StopFile(Problem(str(path), f"line {numbers[start]} (header)", header, "no data rows below the header"))
    decimal = "." if fmt["encoding"] == "xlsx" else detect_decimal(rows[start + 1:], spec.decimal)
    if fmt["delimiter"] == "," and decimal == ",":
        raise StopFile(Problem(str(path), "data.decimal", ",", "the delimiter and the decimal mark are both ','; state "
                            "data.delimiter"))
    before = len(problems)
    units = _units(header, numbers[start], spec, path, problems)
    if len(problems) > before:
        return None, []
    arrays, ids, lines, dropped = _parse_rows(rows, numbers, start, units, decimal, path, problems)
    if dropped:
        problems.append(Problem(str(path), f"line {dropped[0][0]}", dropped[0][1], f"{len(dropped)} row(s) without a "
                                f"value dropped (lines {_lines_text(d[0] for d in dropped)}): {dropped[0][1]}",
                                "warning"))
    meta_lines, meta = _metadata(rows[:start], decimal)
    if any(p.severity == "error" for p in problems[before:]):
        return None, []
    tests = _tests_of(path, entry, spec, arrays, ids, lines, units, problems)
    conditions = {t.test_id: _conditions(entry, spec, meta, path, problems) for t in tests}
    x_sign = "negated (the file's extension is negative)" if spec.extension == "negative" else "as written"
    f_sign = "negated (the file's compression is positive)" if spec.force == "compression positive" else "as written"
    columns = tuple({"role": r, "header": h, "unit": u, "scale": s, "offset": o, "si_unit": ROLES.get(r, ""),
                     "sign": {"displacement": x_sign, "velocity": x_sign, "force": f_sign}.get(r, "as written")}
                    for r, (_, h, u, s, o) in units.items())
    record = RigFileRecord(path, fmt["encoding"], fmt["delimiter"], decimal, numbers[start], meta_lines, meta, columns,
                           len(rows) - start - 1, tuple(dropped), tuple(t.test_id for t in tests), conditions,
                           arrays, lines)
    return record, tests


def read_rig_data(spec: RigSpec, base_dir) -> RigData:
    """Read every file of ``spec``: the tests in SI, what each file held, and every problem found.

    Parameters
    ----------
    spec : RigSpec
    base_dir : path-like
        The folder relative paths and globs are taken from (the study file's).

    Returns
    -------
    RigData
        Never raises for a problem of the data: each is a :class:`Problem` in ``problems`` (an error
        stops only the file it is in, or only the test).
    """
    files, problems = resolve_files(spec, base_dir)
    tests, records, seen = [], [], {}
    for path, entry in files:
        try:
            record, found = _read_one(path, entry, spec, problems)
        except StopFile as stop:
            problems.append(stop.problem)
            continue
        except OSError as exc:
            problems.append(Problem(str(path), "", path.name, f"cannot be read ({exc.strerror or exc})"))
            continue
        if record is None:
            continue
        for t in found:
            if t.test_id in seen:
                problems.append(Problem(str(path), "test_id", t.test_id, f"test {t.test_id!r} is also in "
                                        f"{seen[t.test_id]}: every test needs its own id (data.files[].test_id)"))
                continue
            seen[t.test_id] = path.name
            tests.append(t)
        records.append(record)
    return RigData(tests, records, problems)


# --- one file on its own (``workbench validate FILE``) and the SI file ---------------------------
#: Header names (without the unit) taken for each quantity when no ``columns`` are stated.
_ROLE_NAMES = {"test_id": r"test[ _-]?id", "time": r"t|time|zeit|t_s", "displacement": r"x|s|disp\w*|displacement|"
               r"stroke|position|pos|travel|weg|x_m", "force": r"f|force|load|kraft|f_n",
               "velocity": r"v|vel\w*|velocity|speed|v_m_s", "temperature": r"temp\w*|temperature|t_oil|oil temp\w*",
               "pressure": r"p|press\w*|pressure|druck|chamber pressure"}
_SI_HEADERS = {"t_s": "s", "x_m": "m", "F_N": "N", "v_m_s": "m/s"}
_NO_COLUMNS = ("no line names the displacement, the force and the time (or velocity) columns, as 'Time [s]', "
               "'Disp [mm]', 'Force [kN]' or t_s, x_m, F_N")


def _unit_fits(unit: str | None, role: str) -> bool:
    """No unit, or a unit of the role's dimension ('T [degC]' is a temperature, not a time)."""
    if unit is None or role == "test_id":
        return True
    try:
        check_unit(unit, ROLES[role])
    except InputError:
        return False
    return True


def detect_columns(rows: list[list[str]]) -> dict[str, Column] | None:
    """The columns of the first row whose headers name displacement, force and time or velocity
    (:data:`_ROLE_NAMES`, case-insensitive; the SI file's ``t_s``, ``x_m``, ``F_N``, ``v_m_s`` with
    their units); None if no row does."""
    for row in rows[:200]:
        found: dict[str, Column] = {}
        for cell in row:
            name, unit = header_unit(cell)
            for role, pattern in _ROLE_NAMES.items():
                if role not in found and re.fullmatch(pattern, name.lower()) and _unit_fits(unit, role):
                    found[role] = Column(cell, _SI_HEADERS.get(cell.strip()))
                    break
        if {"displacement", "force"} <= set(found) and {"time", "velocity"} & set(found):
            return found
    return None


def si_file_record(path, tests: list[BenchTest]) -> RigFileRecord:
    """What was read from an SI bench file (``test_id, t_s, x_m, F_N``; :func:`~workbench.identification.bench.
    read_bench_csv`), in the form of a rig file's record."""
    path = Path(path)
    text = path.read_text(encoding="utf-8").splitlines()
    header = next(k for k, line in enumerate(text, start=1) if line.strip() and not line.lstrip().startswith("#"))
    meta = tuple(line.strip().lstrip("#").strip() for line in text[:header - 1] if line.strip())
    names = {"time": "t_s", "displacement": "x_m", "force": "F_N", "velocity": "v_m_s"}
    has_v = all(t.v is not None for t in tests)
    roles = ["time", "displacement", "force"] + (["velocity"] if has_v else [])
    columns = tuple({"role": r, "header": names[r], "unit": ROLES[r], "scale": 1.0, "offset": 0.0,
                     "si_unit": ROLES[r], "sign": "as written"} for r in roles)
    raw = {"time": np.concatenate([t.t for t in tests]), "displacement": np.concatenate([t.x for t in tests]),
           "force": np.concatenate([t.force for t in tests])}
    if has_v:
        raw["velocity"] = np.concatenate([t.v for t in tests])
    lines = np.concatenate([t.lines for t in tests])
    return RigFileRecord(path, "utf-8", ",", ".", header, meta, {}, columns, int(lines.size), (),
                         tuple(t.test_id for t in tests), {t.test_id: {} for t in tests}, raw, lines)


_WHERE = re.compile(r"^line (\d+)(?:\s*\(header\))?(?:,\s*(.*))?$")


def file_problem(problem: Problem) -> FileProblem:
    """A :class:`Problem` as a :class:`~workbench.errors.FileProblem` (the line number on its own)."""
    m = _WHERE.match(problem.where)
    line, key = (int(m.group(1)), m.group(2) or ("header" if "(header)" in problem.where else "")) if m \
        else (None, problem.where)
    return FileProblem(problem.file, key, problem.value, problem.message, line, problem.severity)


def problems_of_rig_file(path, **overrides) -> list[FileProblem]:
    """Every problem (errors and warnings) of one bench data file, each naming the file and the row.

    The file is read as :func:`read_rig_data` reads a study's ``data.files`` (encoding, delimiter,
    decimal mark, header line and units detected); the columns are found by their names
    (:func:`detect_columns`: ``Time [s]``, ``Disp [mm]``, ``Force (kN)``, the SI file's ``t_s, x_m, F_N``)
    unless stated.

    Parameters
    ----------
    path : path-like
        The file (text or, with the ``xlsx`` extra, ``.xlsx``); the problems name it as given.
    **overrides
        :class:`RigSpec` fields: ``columns`` (role -> header, :class:`Column` or ``{header:, unit:}``),
        ``delimiter``, ``decimal``, ``header_row``, ``encoding``, ``extension``, ``force``, ``conditions``,
        ``sample_rate_Hz``; and ``design`` (a :class:`~workbench.damper.DamperDesigns`): then the tests are
        also checked against it (:func:`workbench.identification.plausibility.plausibility_problems`).

    Returns
    -------
    list of FileProblem
        Empty for a clean file; ``severity`` "error" or "warning".
    """
    from workbench.identification.plausibility import plausibility_problems, record_problems

    path = Path(path)
    design = overrides.pop("design", None)
    unknown = set(overrides) - set(RigSpec.__dataclass_fields__) - {"files"}
    if unknown:
        raise InputError(f"problems_of_rig_file: unknown option(s) {sorted(unknown)}; allowed: "
                         f"{sorted(set(RigSpec.__dataclass_fields__) - {'files'})} and design")
    columns = overrides.pop("columns", None)
    if columns is None:
        try:
            rows = (read_xlsx_rows(path) if path.suffix.lower() in (".xlsx", ".xlsm")
                    else read_text_rows(path, overrides.get("encoding"), overrides.get("delimiter")))[0]
        except StopFile as stop:
            return [file_problem(stop.problem)]
        except OSError as exc:
            return [FileProblem(path, "", path.name, f"cannot be read ({exc.strerror or exc})")]
        columns = detect_columns(rows)
        if columns is None:
            return [FileProblem(path, "header", None, _NO_COLUMNS + "; state the columns")]
    columns = {r: (c if isinstance(c, Column) else Column(c) if isinstance(c, str) else Column(**c))
               for r, c in columns.items()}
    spec = RigSpec((FileEntry(glob.escape(str(path.resolve()))),), columns, **overrides)
    data = read_rig_data(spec, path.parent)
    problems = list(data.problems)
    cols = {tid: {c["role"]: c["header"] for c in r.columns} for r in data.files for tid in r.tests}
    problems += record_problems(data.tests, columns=cols)
    if design is not None:
        cond = {tid: c for r in data.files for tid, c in r.conditions.items()}
        problems += plausibility_problems(data.tests, design, columns=cols, conditions=cond)
    given, resolved = str(path), str(path.resolve())
    return [file_problem(replace(p, file=given) if p.file == resolved else p) for p in problems]

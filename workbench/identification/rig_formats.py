"""Reading the text of rig files: encoding, delimiter, decimal mark, cells; xlsx through openpyxl (optional).

The detection rules are :mod:`workbench.identification.rig_files`'s (its docstring); this module holds
the :class:`Problem` every reader reports and the functions that turn a file into rows of cells.
"""

from __future__ import annotations

import codecs
import re
from dataclasses import dataclass
from pathlib import Path

from workbench.errors import StudyFileError

__all__ = ["Problem", "StopFile", "decode", "detect_decimal", "detect_delimiter", "parse_number", "read_text_rows",
           "read_xlsx_rows", "split_cells"]

_DELIMITERS = (";", "\t", ",", "|")
_COMMA_NUMBER = re.compile(r"^[-+]?\d+,\d+(?:[eE][-+]?\d+)?$")

@dataclass(frozen=True)
class Problem:
    """One problem of a data file: ``where`` is "line 12, column 'Force [kN]'" (or a key of the study)."""

    file: str
    where: str
    value: object
    message: str
    severity: str = "error"

    def __str__(self) -> str:
        return str(self.error())

    def error(self) -> StudyFileError:
        return StudyFileError(self.file, self.where, self.value, self.message)


def decode(raw: bytes, encoding: str | None, path) -> tuple[str, str]:
    """The text and its encoding: as stated, else a byte-order mark, else UTF-8, else Windows-1252."""
    if encoding:
        try:
            return raw.decode(encoding), encoding
        except LookupError:
            raise StopFile(Problem(str(path), "data.encoding", encoding,
                                   "unknown encoding (e.g. utf-8, cp1252, latin-1)")) from None
        except UnicodeDecodeError as exc:
            line = raw[:exc.start].count(b"\n") + 1
            raise StopFile(Problem(str(path), f"line {line}", raw[exc.start:exc.start + 4],
                                f"not {encoding} text: byte {raw[exc.start]:#04x} cannot be decoded; state the "
                                "file's encoding (data.encoding: cp1252, latin-1, ...)")) from None
    for bom, enc in ((codecs.BOM_UTF8, "utf-8-sig"), (codecs.BOM_UTF16_LE, "utf-16"), (codecs.BOM_UTF16_BE, "utf-16")):
        if raw.startswith(bom):
            return raw.decode(enc, errors="replace"), enc
    if b"\x00" in raw:
        line = raw[:raw.index(b"\x00")].count(b"\n") + 1
        raise StopFile(Problem(str(path), f"line {line}", "NUL byte", "not a text file (binary data); an xlsx file "
                            "needs the .xlsx ending, other formats export as CSV/text"))
    for enc in ("utf-8", "cp1252"):
        try:
            return raw.decode(enc), enc
        except UnicodeDecodeError:
            continue
    return raw.decode("latin-1"), "latin-1"


class StopFile(Exception):
    """A problem after which nothing more of this file can be read."""

    def __init__(self, problem: Problem):
        self.problem = problem


def split_cells(line: str, delimiter: str) -> list[str]:
    """The cells of a line, quotes and blanks around each removed (``"whitespace"``: runs of blanks)."""
    cells = line.split(delimiter) if delimiter != "whitespace" else line.split()
    return [c.strip().strip('"').strip("'").strip() for c in cells]


def detect_delimiter(lines: list[str]) -> str:
    """The one of ``; tab , |`` that splits the most trailing lines (the data block, at the end of the file)
    into one number (>= 2) of fields; the earlier in that order on a tie; runs of blanks if none does."""
    tail = [ln for ln in lines if ln.strip()][-200:]
    best, best_run = "whitespace", 1
    for d in _DELIMITERS:
        counts = [len(ln.split(d)) for ln in tail]
        if not counts or counts[-1] < 2:
            continue
        run = next((k for k, c in enumerate(reversed(counts)) if c != counts[-1]), len(counts))
        if run > best_run:
            best, best_run = d, run
    return best


def read_text_rows(path: Path, encoding: str | None = None,
                   delimiter: str | None = None) -> tuple[list[list[str]], list[int], dict]:
    """Rows of cells with their line numbers, and the format found (encoding, delimiter; detected unless given)."""
    raw = path.read_bytes()
    if not raw.strip():
        raise StopFile(Problem(str(path), "", "(empty)", "the file is empty"))
    text, encoding = decode(raw, encoding, path)
    lines = text.splitlines()
    delimiter = delimiter or detect_delimiter(lines)
    rows, numbers = [], []
    for k, line in enumerate(lines, start=1):
        if line.strip():
            rows.append(split_cells(line, delimiter))
            numbers.append(k)
    return rows, numbers, {"encoding": encoding, "delimiter": delimiter}


def read_xlsx_rows(path: Path) -> tuple[list[list[str]], list[int], dict]:
    """Rows of cells of the first sheet with their row numbers (openpyxl, the ``xlsx`` extra)."""
    try:
        import openpyxl
    except ImportError:
        raise StopFile(Problem(str(path), "", path.suffix, "reading xlsx files needs the optional extra: "
                            "pip install -e '.[xlsx]' (openpyxl); or export the sheet as CSV")) from None
    try:
        book = openpyxl.load_workbook(path, read_only=True, data_only=True)
    except Exception as exc:  # openpyxl raises many kinds for a damaged file
        raise StopFile(Problem(str(path), "", path.name,
                               f"not a readable xlsx workbook ({type(exc).__name__}: {exc})")) from None
    sheet = book.worksheets[0]
    rows, numbers = [], []
    for k, row in enumerate(sheet.iter_rows(values_only=True), start=1):
        cells = ["" if c is None else (repr(c) if isinstance(c, float) else str(c)).strip() for c in row]
        while cells and cells[-1] == "":
            cells.pop()
        if cells:
            rows.append(cells)
            numbers.append(k)
    book.close()
    return rows, numbers, {"encoding": "xlsx", "delimiter": f"xlsx sheet {sheet.title!r}"}


def parse_number(text: str, decimal: str) -> float:
    """A cell as a number with decimal mark ``decimal`` (spaces as thousands separators); ValueError if not one."""
    t = text.replace(" ", "")
    if decimal == ",":
        if "." in t:  # a point where the decimal mark is a comma: a thousands separator or another file's cell
            raise ValueError(text)
        t = t.replace(",", ".")
    elif "," in t:
        raise ValueError(text)
    return float(t)


def detect_decimal(rows, decimal: str | None = None) -> str:
    """``decimal`` if stated, else ``","`` when a data cell is written ``12,5``, else ``"."``."""
    if decimal:
        return decimal
    sample = [c for row in rows[:200] for c in row]
    return "," if any(_COMMA_NUMBER.match(c) for c in sample) else "."



"""External FEA tables of the shim stack's lift (the paper's Table 1 layout): reading and checking.

A CSV with ``#`` comment lines and columns ``pressure_MPa``, ``fea_mm`` (lift under the real field),
``uniform_mm`` (lift under the uniform pressure) and optionally ``ce`` (the printed ratio), in the
units the paper prints; every problem names the file, the line and the column.
:func:`workbench.shim.ce.table_ce` turns a table into a Ce estimate.
"""

from __future__ import annotations

import csv
import math
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

from workbench.errors import InputError, StudyFileError

__all__ = ["CeTableError", "mean_lift_per_pressure", "read_ce_table"]

_REQUIRED_COLUMNS = ("pressure_MPa", "fea_mm", "uniform_mm")

# Printed ce values are rounded to 4 decimals and the lifts to 1e-6 mm (~0.3 % of the smallest);
# a printed ratio further than this from fea/uniform is suspicious, not wrong: warn.
_PRINTED_CE_RTOL = 1e-2

class CeTableError(StudyFileError, InputError):
    """A Ce table that cannot be read: names the table file, the line and column, and the value.

    A :class:`~workbench.errors.StudyFileError` (a study stops at validation, exit code 2, with the
    table's file, line and value) and an :class:`~workbench.errors.InputError` (for callers of the
    library functions).
    """


def _table_rows(path: Path):
    """The non-comment lines of a Ce table as (line number, fields); the header first."""
    if not path.is_file():
        raise CeTableError(path, "", str(path), "Ce table: no such file")
    try:
        with path.open(newline="", encoding="utf-8") as fh:
            lines = [(i, line) for i, line in enumerate(fh, start=1)
                     if line.strip() and not line.lstrip().startswith("#")]
    except UnicodeDecodeError:
        raise CeTableError(path, "", "binary data", "a Ce table must be a UTF-8 text (CSV) file") from None
    if not lines:
        raise CeTableError(path, "", "(empty)", "Ce table: no header line (only comments or empty)")
    rows = list(csv.reader([line for _, line in lines]))
    return [(n, row) for (n, _), row in zip(lines, rows)]


def _table_header(path: Path, lineno: int, row) -> list[str]:
    header = [h.strip() for h in row]
    missing = [c for c in _REQUIRED_COLUMNS if c not in header]
    if missing:
        raise CeTableError(path, f"line {lineno} (header)", header,
                           f"missing column(s) {', '.join(repr(m) for m in missing)}; a Ce table needs "
                           f"{', '.join(_REQUIRED_COLUMNS)} (and optionally ce)")
    dup = [h for h in header if header.count(h) > 1]
    if dup:
        raise CeTableError(path, f"line {lineno} (header)", header, f"column {dup[0]!r} appears twice")
    return header


def _table_cell(path: Path, lineno: int, column: str, text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise CeTableError(path, f"line {lineno}, column {column!r}", text, "not a number") from None
    if not math.isfinite(value) or value <= 0.0:
        raise CeTableError(path, f"line {lineno}, column {column!r}", value,
                           "must be positive and finite (a pressure [MPa], a lift [mm] or a ratio)")
    return value


def read_ce_table(path) -> pd.DataFrame:
    """Read a table of FEA and uniform-pressure lifts (the paper's Table 1 layout).

    CSV with ``#`` comment lines and columns ``pressure_MPa``, ``fea_mm`` (lift under the real
    field), ``uniform_mm`` (lift under the uniform pressure) and optionally ``ce`` (printed
    ratio); units as printed in the paper.

    Parameters
    ----------
    path : str or path-like
        The CSV file.

    Returns
    -------
    pandas.DataFrame
        Columns ``pressure`` [Pa], ``fea_lift`` [m], ``uniform_lift`` [m], ``ce`` [-]
        (= fea/uniform, recomputed) and, if the file has one, ``ce_printed`` [-]; index = the
        line number in the file.

    Raises
    ------
    CeTableError
        Missing file or column, a row with the wrong number of fields, a non-numeric,
        non-finite or non-positive value, a pressure given twice, or no data rows; naming the
        file, the line and the column.
    """
    path = Path(path)
    rows = _table_rows(path)
    header_line, header_row = rows[0]
    header = _table_header(path, header_line, header_row)
    if len(rows) < 2:
        raise CeTableError(path, "", "(no data)", "Ce table: no data rows below the header")
    columns = [c for c in (*_REQUIRED_COLUMNS, "ce") if c in header]
    data = {c: [] for c in columns}
    line_numbers = []
    for lineno, row in rows[1:]:
        if len(row) != len(header):
            raise CeTableError(path, f"line {lineno}", row, f"expected {len(header)} fields like the header "
                               f"on line {header_line}, got {len(row)}")
        line_numbers.append(lineno)
        for c in columns:
            data[c].append(_table_cell(path, lineno, c, row[header.index(c)].strip()))
    seen = {}
    for lineno, p in zip(line_numbers, data["pressure_MPa"]):
        if p in seen:
            raise CeTableError(path, f"line {lineno}, column 'pressure_MPa'", p,
                               f"pressure given twice (also on line {seen[p]})")
        seen[p] = lineno
    df = pd.DataFrame(
        {
            "pressure": np.array(data["pressure_MPa"]) * 1e6,
            "fea_lift": np.array(data["fea_mm"]) * 1e-3,
            "uniform_lift": np.array(data["uniform_mm"]) * 1e-3,
        },
        index=pd.Index(line_numbers, name="line"),
    )
    df["ce"] = df["fea_lift"] / df["uniform_lift"]
    if "ce" in data:
        df["ce_printed"] = data["ce"]
        off = np.abs(df["ce_printed"] - df["ce"]) > _PRINTED_CE_RTOL * df["ce"]
        if off.any():
            bad = df.index[off.to_numpy()][0]
            warnings.warn(
                f"Ce table {str(path)!r}, line {bad}: printed ce {df.loc[bad, 'ce_printed']!r} "
                f"differs from fea_mm/uniform_mm = {df.loc[bad, 'ce']:.6g} by more than "
                f"{_PRINTED_CE_RTOL:.0%}; using the recomputed ratio",
                stacklevel=2,
            )
    return df


def mean_lift_per_pressure(table: pd.DataFrame) -> tuple[float, float]:
    """Mean lift per unit pressure of a Ce table's two columns [m/Pa]: (FEA field, uniform).

    Parameters
    ----------
    table : pandas.DataFrame
        As :func:`read_ce_table` returns it.
    """
    return (float(np.mean(table["fea_lift"] / table["pressure"])),
            float(np.mean(table["uniform_lift"] / table["pressure"])))

"""One display policy for every report: what a number looks like on the page.

The CSV files keep SI values at full precision; what the reader sees is converted here, in one place:

- a quantity is recognised by the SI unit its column name ends with (``_Pa``, ``_m``, ``_N``, ``_J``,
  ``_s``) or by a ``unit`` column of a long table, and shown in its display unit (:data:`QUANTITIES`:
  MPa, mm, kN — or N where a value of the column is below 1 kN, so a valve plateau of a few hundred
  newtons reads as newtons and a column never holds "0.008926 kN");
- :func:`number` prints 4 significant digits in fixed notation (no ``e+04``); magnitudes no fixed
  notation can carry (below 1e-4, from 1e7) in powers of ten (``1.2×10⁻¹³``), never in e-notation;
- round-off prints as 0: a value below its quantity's resolution (:data:`QUANTITIES`), or, for a
  column of no known unit, below 1e-9 of the column's largest value or below 1e-15;
- a table shows at most :data:`MAX_COLUMNS` columns side by side: a wider one is transposed when it has
  few rows, otherwise split into parts that each repeat its first (key) column.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np
import pandas as pd

MAX_COLUMNS = 8  # columns a reader compares side by side in a 1,200 px page
DIGITS = 4  # significant digits an engineer reads
_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


@dataclass(frozen=True)
class Quantity:
    """How one SI unit is shown: ``factor`` times the SI value, in ``unit``; values whose SI
    magnitude is below ``resolution`` are round-off and print as 0."""

    unit: str
    factor: float
    resolution: float


#: SI unit (as a column-name suffix or in a ``unit`` column) -> how it is shown
QUANTITIES = {
    "Pa": Quantity("MPa", 1e-6, 1e-3),
    "m": Quantity("mm", 1e3, 1e-12),
    "N": Quantity("kN", 1e-3, 1e-9),
    "J": Quantity("J", 1.0, 1e-12),
    "s": Quantity("s", 1.0, 1e-12),
    "W": Quantity("W", 1.0, 1e-12),
}
SMALL_FORCE = Quantity("N", 1.0, 1e-9)  # a column with a force below 1 kN
SMALL_FORCE_LIMIT_N = 1e3
UNITLESS_ROUND_OFF = 1e-15  # a ratio or spread of doubles below this is round-off (a spread of 1.11e-16)


def _superscript(n: int) -> str:
    return str(n).translate(_SUPERSCRIPT)


def number(value, digits: int = DIGITS, resolution: float = 0.0) -> str:
    """``value`` for the reader: ``digits`` significant figures in fixed notation ("31.33", "0.0106",
    "99290"), 0 when ``|value| <= resolution``, powers of ten (not e-notation) beyond fixed notation's
    reach; empty for None/NaN; integers and text as they are."""
    if value is None:
        return ""
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if not isinstance(value, (float, np.floating)):
        return str(value)
    x = float(value)
    if math.isnan(x):
        return ""
    if math.isinf(x):
        return "∞" if x > 0 else "-∞"
    if abs(x) <= resolution or x == 0.0:
        return "0"
    exp = math.floor(math.log10(abs(x)))
    if exp < -4 or exp >= 7:
        mant = x / 10.0 ** exp
        if abs(round(mant, digits - 1)) >= 10:  # 9.9996 -> 10.00: one more power of ten
            mant, exp = mant / 10, exp + 1
        return f"{mant:.{digits - 1}f}".rstrip("0").rstrip(".") + f"×10{_superscript(exp)}"
    places = digits - 1 - exp  # negative: round to tens, hundreds (31326 -> 31330)
    decimals = max(0, places)
    text = f"{round(x, places):.{decimals}f}"
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def quantity(value_si, unit: str, digits: int = DIGITS) -> str:
    """An SI value with its display unit, for prose: ``quantity(3.133e4, "N")`` -> "31.33 kN";
    forces below 1 kN in N."""
    q = QUANTITIES.get(unit)
    if q is None:
        return f"{number(value_si, digits)} {unit}".strip()
    if unit == "N" and abs(float(value_si)) < SMALL_FORCE_LIMIT_N:
        q = SMALL_FORCE
    return f"{number(float(value_si) * q.factor, digits, q.resolution * q.factor)} {q.unit}"


def percent(share: float, digits: int = 3) -> str:
    """A share (0..1) in percent: "51.9 %"."""
    return f"{number(100.0 * float(share), digits)} %"


_SUFFIX = re.compile(r"^(?P<stem>.+)_(?P<unit>Pa|m|N|J|s|W)$")


def _column_quantity(name: str, values: pd.Series) -> tuple[str, Quantity] | None:
    """(display name, quantity) of a numeric column named after its SI unit, else None."""
    m = _SUFFIX.match(name) if isinstance(name, str) else None
    if m is None:
        return None
    q = QUANTITIES[m["unit"]]
    finite = values[np.isfinite(values.astype(float))]
    nonzero = finite[finite != 0].abs()
    if m["unit"] == "N" and (nonzero.empty or float(nonzero.min()) < SMALL_FORCE_LIMIT_N):
        q = SMALL_FORCE
    return f"{m['stem']}_{q.unit}", q


def _is_number_column(s: pd.Series) -> bool:
    return pd.api.types.is_numeric_dtype(s) and not pd.api.types.is_bool_dtype(s)


def display_frame(df: pd.DataFrame) -> pd.DataFrame:
    """``df`` as the reader sees it: every cell a string formatted by the policy above (SI columns
    converted and renamed, ``value`` cells of a long table with a ``unit`` column converted row by
    row, round-off as 0)."""
    out = pd.DataFrame(index=df.index)
    unit_col = next((c for c in df.columns if isinstance(c, str) and c.lower() == "unit"), None)
    row_q = None if unit_col is None else _row_quantities(df, unit_col)
    converted = False  # a unit column is relabelled only where its rows' values were converted
    row_scale = _row_scale(df)
    for col in df.columns:
        s = df[col]
        if not _is_number_column(s):
            out[str(col)] = [number(v) for v in s]
            continue
        found = _column_quantity(col, s)
        if found is not None:
            name, q = found
            out[name] = [number(v * q.factor, resolution=q.resolution * q.factor) for v in s.astype(float)]
        elif unit_col is not None and col != unit_col and pd.api.types.is_float_dtype(s):
            out[str(col)] = [_long_cell(v, q) for v, q in zip(s, row_q)]
            converted = True
        elif pd.api.types.is_float_dtype(s):
            finite = s[np.isfinite(s)]
            scale = float(finite.abs().max()) if len(finite) else 0.0
            # round-off is judged against the column, unless each row is another quantity (a
            # parameter table: 80 N of friction and a 5e-10 valve gain share no scale)
            res = row_scale * 1e-9 if row_scale is not None else np.full(len(s), 1e-9 * scale)
            out[str(col)] = [number(v, resolution=max(r, UNITLESS_ROUND_OFF)) for v, r in zip(s, res)]
        else:
            out[str(col)] = [number(v) for v in s]
    if unit_col is not None:
        out[str(unit_col)] = [q.unit if (converted and q is not None) else ("" if str(u) == "nan" else str(u))
                              for u, q in zip(df[unit_col], row_q)]
    return out


#: first columns that name a different quantity in each row
ROW_KEYS = ("parameter", "quantity", "criterion", "output")


def _row_scale(df: pd.DataFrame) -> np.ndarray | None:
    """Per row, the largest magnitude among its float cells, for a table whose first column names
    a different quantity in each row (:data:`ROW_KEYS`); None for any other table."""
    if df.empty or not isinstance(df.columns[0], str) or df.columns[0].lower() not in ROW_KEYS:
        return None
    floats = [c for c in df.columns if pd.api.types.is_float_dtype(df[c])]
    if not floats:
        return None
    vals = np.abs(df[floats].to_numpy(dtype=float))
    return np.nanmax(np.where(np.isfinite(vals), vals, np.nan), axis=1, initial=0.0)


def _row_quantities(df: pd.DataFrame, unit_col) -> list:
    """Per row of a long table, the :class:`Quantity` its values are shown in (None: as they are);
    a force row whose values all stay below 1 kN is shown in N."""
    floats = [c for c in df.columns if c != unit_col and pd.api.types.is_float_dtype(df[c])]
    out = []
    for k, u in zip(df.index, df[unit_col]):
        q = QUANTITIES.get(u)
        if u == "N" and floats:
            vals = np.abs(df.loc[k, floats].to_numpy(dtype=float))
            vals = vals[np.isfinite(vals)]
            if not vals.size or vals.max() < SMALL_FORCE_LIMIT_N:
                q = SMALL_FORCE
        out.append(q)
    return out


def _long_cell(value, q) -> str:
    if q is None:
        return number(value)
    return number(value * q.factor, resolution=q.resolution * q.factor)


_E_NUMBER = re.compile(r"(?<![\w.])(-?\d+(?:\.\d+)?)[eE]([+-]?\d+)(?![\w.])")


def without_e_notation(text: str) -> str:
    """``text`` with every number in e-notation ("1.24099e-09", "2.5e-8") in the policy's form."""
    return _E_NUMBER.sub(lambda m: number(float(m.group(0))), text)


def _cell(text: str) -> str:
    # a "|" inside a cell would end it ("|v|" in a definition): escape it; a cell is one line
    return without_e_notation(" ".join(str(text).split("\n"))).replace("|", "\\|")


def _markdown(frame: pd.DataFrame) -> str:
    header = [_cell(c) for c in frame.columns]
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join(" --- " for _ in header) + "|"]
    lines += ["| " + " | ".join(_cell(v) for v in row) + " |" for row in frame.itertuples(index=False)]
    return "\n".join(lines) + "\n"


def parts(frame: pd.DataFrame, max_columns: int = MAX_COLUMNS) -> list[pd.DataFrame]:
    """A display frame in page-wide pieces: itself if it fits, transposed if it has few rows,
    otherwise column groups that each start with the first (key) column."""
    if frame.shape[1] <= max_columns:
        return [frame]
    if len(frame) <= max_columns - 1:
        key = frame.columns[0]
        t = frame.set_index(key).T.reset_index()
        t.columns = [str(key)] + [str(c) for c in t.columns[1:]]
        return [t]
    key, rest = frame.columns[0], list(frame.columns[1:])
    step = max_columns - 1
    return [frame[[key] + rest[i:i + step]] for i in range(0, len(rest), step)]


def page_table(df: pd.DataFrame, index: bool = False, max_columns: int = MAX_COLUMNS) -> str:
    """Markdown for the page: ``df`` in display form, in pieces of at most ``max_columns``."""
    frame = display_frame(df.reset_index() if index else df)
    pieces = parts(frame, max_columns)
    if len(pieces) == 1:
        return _markdown(pieces[0])
    return "\n".join(f"*({k} of {len(pieces)})*\n\n{_markdown(p)}" for k, p in enumerate(pieces, 1))


__all__ = ["MAX_COLUMNS", "QUANTITIES", "Quantity", "display_frame", "number", "page_table", "parts", "percent",
           "quantity", "without_e_notation"]

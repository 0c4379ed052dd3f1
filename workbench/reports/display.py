"""One display policy for every report: what a number looks like on the page.

The CSV files keep SI values at full precision; what the reader sees is converted here, in one place,
and every table (:func:`page_table`, through :meth:`ReportWriter.table`) and every number of a sentence
(:func:`number`, :func:`quantity`, :func:`difference`, :func:`percent`) goes through it:

- **Digits.** :func:`number` prints :data:`DIGITS` (4) significant digits in fixed notation (no
  ``e+04``): the model's outputs are converged to better than 0.1 % (the studies' step and sample
  convergence checks), so a fifth digit would be noise and a third would hide real differences; shares
  in percent get 3 (:func:`percent`). Magnitudes fixed notation cannot carry (below 1e-4, from 1e7) are
  printed in powers of ten (``5.083×10⁻¹⁰``), never in e-notation.
- **Units.** A quantity is recognised by the SI unit its column name ends with (``_Pa``, ``_m``, ``_N``,
  ``_J``, ``_s``, ``_W``) or by a ``unit`` column of a long table, and shown in its display unit
  (:data:`QUANTITIES`): MPa, mm, J, s. **One display unit per quantity, in every report**: a force is
  shown in kN if it is one of :data:`KN_FORCES` (the loop's peak extension force, a linear damper's peak
  and the pantograph's impact force: quantities of tens of kN), and in N otherwise (the valve plateau,
  the open-holes and end-of-stroke forces, an envelope violation, friction, contact forces, RMS errors:
  quantities of a few to a few hundred newtons, with limits such as "≤ 1 N"). The unit depends on what
  the quantity is (its name), never on the values of one table, so the plateau reads "297.5 N" and an
  envelope violation "41.7 N" in the characteristic, the Sobol and the redesign report alike
  (:func:`workbench.sensitivity.methods.display_unit` returns this policy's units).
- **Zero.** A value is printed as "0" only if it is 0. The round-off of a computed zero is printed as
  "≈ 0" (:data:`ROUND_OFF`): a difference, change, spread, error or violation (a column whose name says
  so, :data:`DIFFERENCE_WORDS`, or one a report names in ``differences``; in prose :func:`difference`)
  whose magnitude is below what the model resolves: :data:`MODEL_RESOLUTION` (1e-9) of the values it
  is a difference of, or the quantity's absolute resolution (:attr:`Quantity.resolution`), or 1e-15 for
  a ratio; so a Markdown table shows "0" exactly where its CSV holds 0. A small physical value (a valve
  gain of 5×10⁻¹⁰ m⁴, a singular value of 10⁻¹²) is always printed as itself.
- **Width.** A table shows at most :data:`MAX_COLUMNS` columns side by side: a wider one is transposed
  when it has few rows, otherwise split into parts that each repeat its first (key) column.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
import pandas as pd

MAX_COLUMNS = 8  # columns a reader compares side by side in a 1,200 px page
DIGITS = 4  # significant digits an engineer reads
_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")
#: relative size below which a difference of two model results is round-off: the pressure iteration
#: of each time step converges to 1e-10 on sqrt(P), about 2e-10 on P (workbench/damper/solvers.py
#: ``_TOL``; 1e-12 in chambers.py), and every output is a sum or extreme of such steps
MODEL_RESOLUTION = 1e-9


@dataclass(frozen=True)
class Quantity:
    """How one SI unit is shown: ``factor`` times the SI value, in ``unit``, to ``digits``
    significant digits; a *difference* whose SI magnitude is below ``resolution`` (what the model
    resolves in absolute terms) is round-off and prints as 0. A value that is not a difference is
    never rounded to 0."""

    unit: str
    factor: float
    resolution: float
    digits: int = DIGITS


#: SI unit (as a column-name suffix or in a ``unit`` column) -> how it is shown; absolute
#: resolutions: pressure 2e-10 of a 10 MPa chamber pressure (the solver tolerance), force that
#: pressure times a piston area of order 1e-3 m^2, energy that force over a 25 mm stroke
QUANTITIES = {
    "Pa": Quantity("MPa", 1e-6, 1e-3),
    "m": Quantity("mm", 1e3, 1e-12),
    "N": Quantity("N", 1.0, 1e-6),
    "J": Quantity("J", 1.0, 1e-8),
    "s": Quantity("s", 1.0, 1e-12),
    "W": Quantity("W", 1.0, 1e-8),
}
KILONEWTON = Quantity("kN", 1e-3, 1e-6)
#: forces of tens of kN: shown in kN wherever they appear (a column or row whose name contains one)
KN_FORCES = ("peak_extension_force", "linear_peak_force", "impact_force")
#: words of a column name that make its values differences of model results (round-off prints as 0)
DIFFERENCE_WORDS = ("difference", "delta", "change", "spread", "error", "residual", "minus", "shift",
                    "deviation", "violation", "_std", "std_")
UNITLESS_ROUND_OFF = 1e-15  # a ratio or spread of doubles below this is round-off (a spread of 1.11e-16)
ROUND_OFF = "≈ 0"  # a difference below what the model resolves: zero but for round-off (the CSV keeps it)


def force_quantity(name: str = "") -> Quantity:
    """The display of a force called ``name`` (a column, an output ``metric@excitation``, a row key):
    kN for :data:`KN_FORCES`, N for every other force."""
    text = re.sub(r"[\s-]+", "_", str(name).lower())  # "peak extension force at v010" names it too
    return KILONEWTON if any(k in text for k in KN_FORCES) else QUANTITIES["N"]


def display_quantity(unit: str, name: str = "") -> Quantity | None:
    """The :class:`Quantity` an SI ``unit`` is shown in (None: shown as it is); forces by ``name``."""
    if unit == "N":
        return force_quantity(name)
    return QUANTITIES.get(unit)


def is_difference(name) -> bool:
    """Whether a column called ``name`` holds differences of model results (:data:`DIFFERENCE_WORDS`)."""
    text = str(name).lower()
    return any(w in text for w in DIFFERENCE_WORDS)


def _superscript(n: int) -> str:
    return str(n).translate(_SUPERSCRIPT)


def number(value, digits: int = DIGITS, resolution: float = 0.0) -> str:
    """``value`` for the reader: ``digits`` significant figures in fixed notation ("31.33", "0.0106",
    "99290"), "0" for 0, "≈ 0" (:data:`ROUND_OFF`) when ``0 < |value| <= resolution``, powers of ten
    (not e-notation) beyond fixed notation's reach; empty for None/NaN; integers and text as they are."""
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
    if x == 0.0:
        return "0"
    if abs(x) <= resolution:
        return ROUND_OFF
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
    return ROUND_OFF if text in ("-0", "0", "") else text


def _unit_text(unit: str) -> str:
    return "" if unit in ("1", "-", "") else unit


def quantity(value_si, unit: str, digits: int | None = None, *, of: str = "") -> str:
    """An SI value with its display unit, for prose: ``quantity(3.133e4, "N", of="peak_extension_force")``
    -> "31.33 kN", ``quantity(298.94, "N")`` -> "298.9 N" (forces by the name ``of``, :func:`force_quantity`);
    never 0 unless the value is 0 (a difference: :func:`difference`)."""
    q = display_quantity(unit, of)
    if q is None:
        return f"{number(value_si, digits or DIGITS)} {_unit_text(unit)}".strip()
    return f"{number(float(value_si) * q.factor, digits or q.digits)} {q.unit}"


def difference(value_si, unit: str, scale_si: float = 0.0, digits: int | None = None, *, of: str = "") -> str:
    """A difference (or change, spread, violation) of model results, for prose: as :func:`quantity`,
    but 0 when its magnitude is below what the model resolves: :data:`MODEL_RESOLUTION` of
    ``scale_si`` (the magnitude of the values it is the difference of) or the quantity's absolute
    resolution. ``difference(1e-13, "N", 3e4)`` -> "≈ 0 N"."""
    q = display_quantity(unit, of)
    floor = MODEL_RESOLUTION * abs(float(scale_si))
    if q is None:
        return f"{number(value_si, digits or DIGITS, max(floor, UNITLESS_ROUND_OFF))} {_unit_text(unit)}".strip()
    res = max(floor, q.resolution) * q.factor
    return f"{number(float(value_si) * q.factor, digits or q.digits, res)} {q.unit}"


def number_range(low: float, high: float, digits: int = DIGITS, sep: str = "..") -> str:
    """A range with both ends to the same decimals, ``digits`` significant at its larger end:
    ``number_range(34.03, 42.5)`` -> "34.03..42.50"."""
    lo, hi = float(low), float(high)
    big = max(abs(lo), abs(hi))
    if not (math.isfinite(lo) and math.isfinite(hi)) or big == 0.0 or not 1e-4 <= big < 1e7:
        return f"{number(lo, digits)}{sep}{number(hi, digits)}"
    decimals = max(0, digits - 1 - math.floor(math.log10(big)))
    return f"{lo:.{decimals}f}{sep}{hi:.{decimals}f}"


def percent_range(low: float, high: float) -> str:
    """An interval of shares (0..1) in percent, both ends to the same decimals: "54.5-63.0 %"
    (one decimal between 1 and 100 %, the policy's digits elsewhere)."""
    lo, hi = 100.0 * float(low), 100.0 * float(high)
    if all(v == 0.0 or 1.0 <= abs(v) <= 100.0 for v in (lo, hi)):
        return f"{lo:.1f}-{hi:.1f} %"
    return f"{number(lo, 3)}-{number(hi, 3)} %"


def signed(value, digits: int = DIGITS) -> str:
    """A change with its sign, for prose: "+12.5", "-3.1", "0"."""
    text = number(value, digits)
    return "+" + text if isinstance(value, (int, float, np.integer, np.floating)) and value > 0 else text


def percent(share: float, digits: int = 3) -> str:
    """A share (0..1) in percent: "51.9 %"."""
    return f"{number(100.0 * float(share), digits)} %"


_SUFFIX = re.compile(r"^(?P<stem>.+)_(?P<unit>Pa|m|N|J|s|W)$")


def _column_quantity(name) -> tuple[str, Quantity] | None:
    """(display name, quantity) of a numeric column named after its SI unit, else None."""
    m = _SUFFIX.match(name) if isinstance(name, str) else None
    if m is None:
        return None
    q = display_quantity(m["unit"], m["stem"])
    return f"{m['stem']}_{q.unit}", q


def _is_number_column(s: pd.Series) -> bool:
    return pd.api.types.is_numeric_dtype(s) and not pd.api.types.is_bool_dtype(s)


def _largest(values) -> float:
    v = np.abs(np.asarray(values, dtype=float))
    v = v[np.isfinite(v)]
    return float(v.max()) if v.size else 0.0


def display_frame(df: pd.DataFrame, differences: Iterable[str] = ()) -> pd.DataFrame:
    """``df`` as the reader sees it: every cell a string formatted by the policy above (SI columns
    converted and renamed, ``value`` cells of a long table with a ``unit`` column converted row by
    row). Only the cells of a difference column (:func:`is_difference`, or named in ``differences``)
    print round-off as 0: below :data:`MODEL_RESOLUTION` of the largest value of the same unit in the
    table, or the quantity's resolution."""
    differences = set(differences)
    out = pd.DataFrame(index=df.index)
    unit_col = next((c for c in df.columns if isinstance(c, str) and c.lower() == "unit"), None)
    row_q = None if unit_col is None else _row_quantities(df, unit_col)
    converted = False  # a unit column is relabelled only where its rows' values were converted
    scales = _unit_scales(df)
    for col in df.columns:
        s = df[col]
        diff = col in differences or is_difference(col)
        if not _is_number_column(s):
            out[str(col)] = [number(v) for v in s]
            continue
        found = _column_quantity(col)
        if found is not None:
            name, q = found
            unit = _SUFFIX.match(col)["unit"]
            res = max(q.resolution, MODEL_RESOLUTION * scales.get(unit, 0.0)) * q.factor if diff else 0.0
            out[name] = [number(v * q.factor, q.digits, res) for v in s.astype(float)]
        elif unit_col is not None and col != unit_col and pd.api.types.is_float_dtype(s):
            out[str(col)] = [_long_cell(v, q, diff, scale) for v, (q, scale) in zip(s, row_q)]
            converted = True
        elif pd.api.types.is_float_dtype(s):
            res = max(UNITLESS_ROUND_OFF, MODEL_RESOLUTION * _largest(s)) if diff else 0.0
            out[str(col)] = [number(v, resolution=res) for v in s]
        else:
            out[str(col)] = [number(v) for v in s]
    if unit_col is not None:
        out[str(unit_col)] = [q.unit if (converted and q is not None) else ("" if str(u) == "nan" else str(u))
                              for u, (q, _) in zip(df[unit_col], row_q)]
    return out


#: first columns that name a different quantity in each row (a long table's row key)
ROW_KEYS = ("parameter", "quantity", "criterion", "output", "metric", "name")


def _unit_scales(df: pd.DataFrame) -> dict[str, float]:
    """{SI unit: the largest magnitude among the table's columns of that unit}."""
    out: dict[str, float] = {}
    for col in df.columns:
        m = _SUFFIX.match(col) if isinstance(col, str) else None
        if m is not None and _is_number_column(df[col]):
            out[m["unit"]] = max(out.get(m["unit"], 0.0), _largest(df[col]))
    return out


def _row_quantities(df: pd.DataFrame, unit_col) -> list:
    """Per row of a long table, (the :class:`Quantity` its values are shown in or None, the row's
    largest magnitude); a force row by the name in its key column (:func:`force_quantity`)."""
    floats = [c for c in df.columns if c != unit_col and pd.api.types.is_float_dtype(df[c])]
    key = next((c for c in df.columns if isinstance(c, str) and c.lower() in ROW_KEYS), None)
    out = []
    for k, u in zip(df.index, df[unit_col]):
        name = "" if key is None else str(df.loc[k, key])
        q = display_quantity(u, name) if isinstance(u, str) else None
        scale = _largest(df.loc[k, floats].to_numpy(dtype=float)) if floats else 0.0
        out.append((q, scale))
    return out


def _long_cell(value, q, diff: bool, scale: float) -> str:
    if q is None:
        return number(value, resolution=max(UNITLESS_ROUND_OFF, MODEL_RESOLUTION * scale) if diff else 0.0)
    res = max(q.resolution, MODEL_RESOLUTION * scale) * q.factor if diff else 0.0
    return number(value * q.factor, q.digits, res)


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


def page_table(df: pd.DataFrame, index: bool = False, max_columns: int = MAX_COLUMNS,
               differences: Iterable[str] = ()) -> str:
    """Markdown for the page: ``df`` in display form (``differences``: columns of differences besides
    those :func:`is_difference` recognises), in pieces of at most ``max_columns``."""
    frame = display_frame(df.reset_index() if index else df, differences)
    pieces = parts(frame, max_columns)
    if len(pieces) == 1:
        return _markdown(pieces[0])
    return "\n".join(f"*({k} of {len(pieces)})*\n\n{_markdown(p)}" for k, p in enumerate(pieces, 1))


__all__ = ["DIFFERENCE_WORDS", "KN_FORCES", "MAX_COLUMNS", "MODEL_RESOLUTION", "QUANTITIES", "ROUND_OFF", "Quantity",
           "difference",
           "display_frame", "display_quantity", "force_quantity", "is_difference", "number", "page_table", "parts",
           "number_range", "percent", "percent_range", "quantity", "signed", "without_e_notation"]

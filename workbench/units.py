"""Units of every input file: values as an engineer writes them, SI inside.

A dimensional value in a design, installation, study or bench-data file may be written

- as a plain number, in the unit the key's schema states (its SI unit, or the ``unit:`` given beside it);
- as a string with its unit, ``"24.6 mm"``, ``"45 mPa s"``, ``"30 deg"``, ``"0.35 MPa"``;
- as a mapping ``{value: 24.6, unit: mm}``.

:func:`to_si` converts any of them to the key's SI unit with pint (https://pint.readthedocs.io);
an unknown unit, a unit of another dimension, a boolean or a string where a number belongs is an
:class:`~workbench.errors.InputError` that names the key, the value and what is allowed.

Two conventions of the workbench are not pint's defaults and are kept here:

- oil temperatures are stored in degC (only differences ``T - T0`` enter the model), so ``318.15 K``
  becomes 45 degC;
- angles are dimensionless in pint; here an angle unit (deg, rad) is accepted only where the key is an
  angle, and refused for a plain coefficient (a ``Cd`` of ``0.7 deg`` is a slip, not 0.0122).
"""

from __future__ import annotations

import functools
import math
import re
from collections.abc import Mapping, Sequence

import numpy as np

from workbench.errors import InputError

#: unit spellings of the workbench's own parameter files that pint does not read as written
_ALIASES = {"1": "dimensionless", "-": "dimensionless", "": "dimensionless", "degC": "degree_Celsius",
            "°C": "degree_Celsius", "deg C": "degree_Celsius", "°": "degree", "mm²": "mm**2"}
_ANGLE_UNITS = {"deg", "degree", "degrees", "rad", "radian", "radians", "arcmin", "arcminute", "arcsec",
                "arcsecond", "turn", "revolution", "grad", "gradian", "mrad", "milliradian", "°"}
_NUMBER_AND_UNIT = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[-+]?\.?inf)\s*(.*?)\s*$",
                              re.IGNORECASE)


@functools.lru_cache(maxsize=1)
def registry():
    """The one pint registry of the workbench (loaded on first use: pint's start costs ~0.2 s)."""
    import pint

    ureg = pint.UnitRegistry(autoconvert_offset_to_baseunit=True)
    return ureg


def _pint_unit(unit: str):
    ureg = registry()
    text = _ALIASES.get(unit.strip(), unit.strip())
    text = text.replace("^", "**")
    # "Pa s", "mPa s", "N s/m": pint reads a space as multiplication
    return ureg.parse_units(text)


def is_angle(unit: str) -> bool:
    """Whether ``unit`` names an angle (deg, rad, ...)."""
    return unit.strip() in _ANGLE_UNITS


def check_unit(unit: str, si_unit: str, key: str = "unit") -> None:
    """Raise :class:`InputError` unless ``unit`` is a known unit of the dimension of ``si_unit``."""

    if not isinstance(unit, str):
        raise InputError(f"{key}: a unit is a string such as 'mm' or 'mPa s', got {unit!r}")
    try:
        given = _pint_unit(unit)
    except Exception as exc:  # noqa: BLE001 - pint's parser raises many kinds (tokenize, syntax, lookup errors)
        raise InputError(f"{key}: unknown unit {unit!r} ({_short(exc)}); write a unit such as "
                         f"{_examples(si_unit)}") from None
    expected = _pint_unit(si_unit)
    angle_expected, angle_given = is_angle(si_unit), is_angle(unit)
    if given.dimensionality != expected.dimensionality or (angle_given and not angle_expected) or (
            angle_expected and not angle_given and unit.strip() not in ("1", "", "-")):
        raise InputError(f"{key}: unit {unit!r} is not a unit of {_dimension_name(si_unit)} "
                         f"(expected {si_unit!r} or a unit of the same kind, e.g. {_examples(si_unit)})")


def factor(unit: str, si_unit: str, key: str = "unit") -> tuple[float, float]:
    """``(scale, offset)`` such that ``value_si = value * scale + offset`` (offset only for temperatures)."""
    check_unit(unit, si_unit, key)
    ureg = registry()
    given, expected = _pint_unit(unit), _pint_unit(si_unit)
    zero = ureg.Quantity(0.0, given).to(expected).magnitude
    one = ureg.Quantity(1.0, given).to(expected).magnitude
    return float(one - zero), float(zero)


def _short(exc: Exception) -> str:
    text = " ".join(str(exc).split())
    return text if len(text) <= 80 else text[:77] + "..."


_EXAMPLES = {"m": "m, mm, um", "Pa": "Pa, kPa, MPa, bar", "Pa s": "Pa s, mPa s, cP", "degC": "degC, K",
             "rad": "deg, rad", "deg": "deg, rad", "N": "N, kN", "kg": "kg, g", "s": "s, ms",
             "1": "1 (dimensionless), %", "m^3": "m^3, cm^3, l", "kg/m^3": "kg/m^3, g/cm^3",
             "m^2": "m^2, mm^2, cm^2", "K": "K, degC", "1/K": "1/K", "1/Pa": "1/Pa, 1/MPa",
             "N/m": "N/m, kN/m, N/mm", "N s/m": "N s/m, kN s/m", "m/s": "m/s, mm/s, km/h", "Hz": "Hz, 1/s",
             "m^4": "m^4, mm^4", "m^3/s": "m^3/s, l/min", "m^3/(s Pa)": "m^3/(s Pa)"}


def _examples(si_unit: str) -> str:
    return _EXAMPLES.get(si_unit, si_unit)


def _dimension_name(si_unit: str) -> str:
    names = {"m": "length", "Pa": "pressure", "Pa s": "dynamic viscosity", "degC": "temperature",
             "K": "temperature", "rad": "angle", "deg": "angle", "N": "force", "kg": "mass", "s": "time",
             "1": "a dimensionless ratio", "m/s": "velocity", "Hz": "frequency", "kg/m^3": "density"}
    return names.get(si_unit, f"the dimension of {si_unit!r}")


def _number(value, key: str) -> float:
    if isinstance(value, bool) or value is None:
        raise InputError(f"{key}: expected a number, got {value!r}")
    if isinstance(value, (int, float, np.integer, np.floating)):
        return float(value)
    raise InputError(f"{key}: expected a number (optionally with a unit, as '24.6 mm'), got {value!r}")


def split(value, unit: str | None, key: str) -> tuple[float, str | None]:
    """``(number, unit)`` of a value written as a number, ``"24.6 mm"`` or ``{value:, unit:}``."""
    if isinstance(value, Mapping):
        extra = set(value) - {"value", "unit", "provenance", "description", "symbol"}
        if "value" not in value or extra:
            raise InputError(f"{key}: a value with a unit is written {{value: ..., unit: ...}}, got {dict(value)!r}")
        return split(value["value"], value.get("unit", unit), key)
    if isinstance(value, str):
        m = _NUMBER_AND_UNIT.match(value)
        if not m:
            raise InputError(f"{key}: expected a number with an optional unit (as '24.6 mm'), got {value!r}")
        number = float(m.group(1).replace(".inf", "inf").replace(".INF", "inf"))
        return number, (m.group(2) or unit)
    return _number(value, key), unit


def to_si(value, si_unit: str, *, unit: str | None = None, key: str = "value") -> float:
    """``value`` (a number in ``unit`` or ``si_unit``, ``"24.6 mm"`` or ``{value:, unit:}``) in ``si_unit``.

    Parameters
    ----------
    value : float, str or mapping
        The value as written in a file.
    si_unit : str
        The unit the workbench stores the key in ("m", "Pa s", "degC", "rad", "1", ...).
    unit : str, optional
        The unit a plain number is in (a ``unit:`` beside the value); default ``si_unit``.
    key : str
        The key path, for error messages.

    Returns
    -------
    float
        The value in ``si_unit``.

    Raises
    ------
    InputError
        For a boolean, a string that is not a number with a unit, an unknown unit or one of another
        dimension; the message names ``key``.
    """
    number, given = split(value, unit, key)
    if given is not None and not isinstance(given, str):
        raise InputError(f"{key}: a unit is text such as 'mm' or 'MPa', got {given!r}")
    if given is None or given.strip() == si_unit:
        return number
    scale, offset = factor(given, si_unit, key)
    return number * scale + offset


def array_to_si(values: Sequence, si_unit: str, *, unit: str | None = None, key: str = "values") -> np.ndarray:
    """A list of values (each as :func:`to_si` takes them; ``None`` = absent, NaN) in ``si_unit``."""
    if isinstance(values, (str, bytes, Mapping)) or not isinstance(values, Sequence):
        return np.array([to_si(values, si_unit, unit=unit, key=key)])
    out = []
    for k, v in enumerate(values):
        out.append(math.nan if v is None else to_si(v, si_unit, unit=unit, key=f"{key}[{k}]"))
    return np.array(out, dtype=float)


def from_si(value_si, si_unit: str, unit: str):
    """``value_si`` (in ``si_unit``) expressed in ``unit`` (for showing values in a file's own units)."""
    if unit == si_unit:
        return value_si
    scale, offset = factor(unit, si_unit)
    return (np.asarray(value_si, dtype=float) - offset) / scale

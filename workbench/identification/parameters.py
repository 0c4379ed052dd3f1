"""The parameters a calibration can identify: names, units, bounds, and how they enter a design.

Any scalar name :func:`workbench.damper.make_batch` accepts can be calibrated (``f_c``, ``Cd1``,
``Cd2``, ``eps0``, ``d0``, ``T``, ...), plus the **valve gain** ``valve_gain`` = ``Ce * Cw``
[m^4], the product through which the shim stack's lift enters eq. (17) (applied to a design as
``Ce = valve_gain / Cw`` with the design's Cw kept). ``Ce`` and ``Cw`` themselves are refused
beside ``valve_gain`` (they are the same information).

Default bounds: ``0 < Cd <= 1`` for the discharge coefficients, ``f_c >= 0``, ``valve_gain > 0``,
``0 <= eps0 < 1``, otherwise positive (``> 0``) unless the study says otherwise. Strict lower
bounds are taken as 1e-6 of the starting value (or 1e-3 for a discharge coefficient).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from workbench.damper import DamperDesigns, make_batch
from workbench.damper.design import ARRAY_FIELDS
from workbench.errors import InputError, unknown_name_message

__all__ = [
    "VALVE_GAIN",
    "CalibrationParameter",
    "calibration_parameters",
    "parameter_value",
    "apply_parameters",
]

#: Name of the valve gain G = Ce * Cw [m^4].
VALVE_GAIN = "valve_gain"

_DISCHARGE = ("Cd1", "Cd2")
_NONNEGATIVE = ("f_c", "eps0", "alpha_p", "lambda_T", "alpha_T", "delta1", "delta2", "delta3")
_SIGNED = ("T", "T0")


@dataclass(frozen=True)
class CalibrationParameter:
    """One parameter to identify.

    Attributes
    ----------
    name : str
        Design parameter name, or ``"valve_gain"``.
    initial : float
        Starting value (and the value it is held at if it turns out unidentifiable).
    lower, upper : float
        Bounds (SI units).
    unit : str
    description : str
    scale : float
        Typical magnitude: the optimiser works on ``value / scale``.
    """

    name: str
    initial: float
    lower: float
    upper: float
    unit: str
    description: str
    scale: float


def parameter_value(design: DamperDesigns, name: str) -> float:
    """Value of a calibration parameter in design 0 of ``design`` (SI units)."""
    if name == VALVE_GAIN:
        return float(design.params["Ce"][0] * design.params["Cw"][0])
    return float(design.value(name)[0])


def _unit_and_description(design, name):
    if name == VALVE_GAIN:
        return "m^4", "valve gain G = Ce*Cw of the shim stack, eq. (17)"
    info = design.info.get(name)
    return (info.unit, info.description) if info else ("", "")


def _default_bounds(name, initial):
    if name in _DISCHARGE:
        return 1e-3, 1.0
    if name == "eps0":
        return 0.0, 0.999
    if name in _NONNEGATIVE:
        return 0.0, math.inf
    if name in _SIGNED:
        return -60.0, 200.0
    return 1e-6 * abs(initial), math.inf


def calibration_parameters(design: DamperDesigns, specs) -> list[CalibrationParameter]:
    """Check the requested parameters against the design and fill in defaults.

    Parameters
    ----------
    design : DamperDesigns
        The starting design (batch of one).
    specs : mapping name -> mapping with optional ``initial``, ``lower``, ``upper``, or a list of
        names (all defaults).

    Returns
    -------
    list of CalibrationParameter, in the order given.

    Raises
    ------
    InputError
        Unknown name (with the closest valid names), ``Ce``/``Cw`` beside ``valve_gain``, bounds
        that do not contain the starting value.
    """
    if isinstance(specs, (list, tuple)):
        specs = {name: {} for name in specs}
    if not specs:
        raise InputError("no parameters to calibrate: name at least one")
    valid = [n for n in design.names() if n not in ARRAY_FIELDS] + [VALVE_GAIN]
    names = list(specs)
    if VALVE_GAIN in names and ({"Ce", "Cw"} & set(names)):
        raise InputError(f"{VALVE_GAIN!r} is Ce*Cw: calibrate it or Ce/Cw, not both "
                         f"(got {', '.join(names)})")
    out = []
    for name in names:
        if name not in valid:
            raise InputError(unknown_name_message("calibration parameter", name, valid))
        spec = dict(specs[name] or {})
        start = spec.get("initial")
        initial = parameter_value(design, name) if start is None else float(start)
        lo, hi = _default_bounds(name, initial)
        lo = lo if spec.get("lower") is None else float(spec["lower"])
        hi = hi if spec.get("upper") is None else float(spec["upper"])
        if not (lo < hi):
            raise InputError(f"parameter {name!r}: `lower < upper` must hold, but got ({lo=}, {hi=})")
        if not (lo <= initial <= hi):
            raise InputError(f"parameter {name!r}: the starting value must lie within its bounds, but "
                             f"got (initial={initial!r}, lower={lo!r}, upper={hi!r})")
        if name in _DISCHARGE and not (0.0 < lo and hi <= 1.0):
            raise InputError(f"parameter {name!r}: a discharge coefficient needs bounds within (0, 1], "
                             f"got ({lo=}, {hi=})")
        scale = abs(initial) if initial != 0.0 else max(abs(lo), abs(hi) if math.isfinite(hi) else 1.0, 1.0)
        unit, desc = _unit_and_description(design, name)
        out.append(CalibrationParameter(name, initial, lo, hi, unit, desc, scale))
    return out


def apply_parameters(design: DamperDesigns, names, values) -> DamperDesigns:
    """A batch of designs: ``design`` with the named parameters set to each row of ``values``.

    Parameters
    ----------
    design : DamperDesigns
        Base design (batch of one).
    names : sequence of str
        Parameter names (design names or ``"valve_gain"``).
    values : array_like, shape (n_sets, n_names)
        SI values.

    Returns
    -------
    DamperDesigns
        Batch of ``n_sets`` designs.
    """
    values = np.atleast_2d(np.asarray(values, dtype=float))
    overrides = {}
    for k, name in enumerate(names):
        col = values[:, k]
        if name == VALVE_GAIN:
            overrides["Ce"] = col / design.params["Cw"][0]
        else:
            overrides[name] = col
    return make_batch(design, overrides, n=values.shape[0])

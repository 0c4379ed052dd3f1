"""Can a design be built? Geometric consistency beyond "positive and finite".

:func:`workbench.damper.make_batch` refuses values that are not numbers or break a physical law
(a negative clearance, Cd above 1). A value can pass those and still be a unit slip — ``d0: 0.7``
typed in millimetres where metres are expected is a 0.7 m orifice in a 36 mm bore. These checks
compare the parts with each other (holes smaller than the rod they are drilled in, shims smaller
than the bore and thinner than a millimetre, the valve radii in order inside the bore) and, where
a factor of 1000 would make the value plausible, say so.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from workbench.errors import InputError

MAX_SHIM_THICKNESS = 1.0e-3  # [m] valve shims are spring-steel discs of 0.1-0.5 mm; a 1 mm "shim" is a plate
BORE_RANGE = (5.0e-3, 0.3)  # [m] the bore D of any pantograph or railway damper lies within this


@dataclasses.dataclass(frozen=True)
class Problem:
    """A value that cannot be built: parameter name, offending value [SI], rule, hint."""

    name: str
    value: float
    rule: str
    hint: str = ""

    def message(self) -> str:
        return f"parameter {self.name!r} = {self.value!r} m {self.rule}{self.hint}"


def _mm_hint(value: float, ok) -> str:
    """"; did you mean 0.7 mm = 0.0007 m?" when the value read as millimetres passes ``ok``."""
    if ok(value * 1e-3):
        return f"; did you mean {value:g} mm = {value * 1e-3:g} m? (lengths are in metres)"
    return ""


def _first(name, values, bad, rule, ok=None, columns=None) -> Problem | None:
    """The first offending value; for a per-hole/per-shim array, named by ``columns[j]`` (e.g. h3)
    or ``name[j]``."""
    values = np.asarray(values, dtype=float)
    bad = np.asarray(bad, dtype=bool)
    if not bad.any():
        return None
    idx = tuple(int(i[0]) for i in np.nonzero(bad))
    v = float(values[idx])
    if values.ndim == 2:
        j = idx[1]
        name = columns[j] if columns is not None and j < len(columns) else f"{name}[{j}]"
    return Problem(name, v, rule, _mm_hint(v, ok) if ok is not None else "")


def buildability_problems(ds) -> list[Problem]:
    """Every rule a batch of designs breaks (first offending value of each), in SI units.

    Parameters
    ----------
    ds : DamperDesigns
        The batch to check [SI]: lengths in metres.

    Returns
    -------
    list of Problem
        One per broken rule, with the first offending value [SI] and, where the value read in
        millimetres would pass, a hint saying so; empty when the batch can be built.

    Notes
    -----
    Geometric consistency (module docstring); no equation of the paper.
    """
    p = ds.params
    D, d = p["D"], p["d"]
    out = [
        _first("D", D, (D < BORE_RANGE[0]) | (D > BORE_RANGE[1]),
               f"(bore) must lie in {BORE_RANGE[0] * 1e3:g}-{BORE_RANGE[1] * 1e3:g} mm",
               lambda v: BORE_RANGE[0] <= v <= BORE_RANGE[1]),
        _first("d0", p["d0"], p["d0"] >= D, "(constant orifice) must be smaller than the bore D",
               lambda v: v < D.min()),
    ]
    for field, label in (("inlet_diameters", "inlet orifice"), ("outlet_diameters", "outlet orifice")):
        arr = getattr(ds, field)
        bad = np.isfinite(arr) & (arr >= d[:, None])
        out.append(_first(field, arr, bad, f"({label}) must be smaller than the rod diameter d it is drilled in",
                          lambda v: v < d.min()))
    h = ds.shim_thicknesses
    out.append(_first("shim_thicknesses", h, np.isfinite(h) & (h >= MAX_SHIM_THICKNESS),
                      f"(a valve shim) must be thinner than {MAX_SHIM_THICKNESS * 1e3:g} mm",
                      lambda v: v < MAX_SHIM_THICKNESS, columns=getattr(ds, "shim_symbols", None)))
    out.append(_first("r_s", p["r_s"], p["r_s"] >= D / 2,
                      "(shim outer radius) must be smaller than the bore radius D/2", lambda v: v < (D / 2).min()))
    for name in ("r0", "r1", "r2"):
        out.append(_first(name, p[name], p[name] >= p["r_s"], "(valve radius) must be smaller than the shim radius r_s",
                          lambda v: v < p["r_s"].min()))
    return [q for q in out if q is not None]


def check_buildable(ds) -> None:
    """Raise :class:`InputError` naming the first value that cannot be built.

    Parameters
    ----------
    ds : DamperDesigns
        The batch to check [SI]: lengths in metres.

    Returns
    -------
    None

    Raises
    ------
    InputError
        Naming the parameter, its value [m] and the rule, for the first problem of
        :func:`buildability_problems`.
    """
    problems = buildability_problems(ds)
    if problems:
        raise InputError(problems[0].message())

"""A batch of damper designs as a struct of arrays, its validation, and the names it takes.

A batch of ``n`` designs holds each scalar parameter as an array of shape ``(n,)`` and the
variable-length parts (inlet holes, outlet holes, shims) as padded arrays of shape ``(n, k)``
with NaN marking an absent entry. Every parameter carries its unit and provenance (paper table,
assumption and its reason, or "user" once overridden). A compression valve built as a shim stack
of its own (:mod:`workbench.damper.stack_batch`) rides in ``params[VALVE_STACK]`` (one encoded
stack per design) beside its lift table ``params[VALVE_LIFT_TABLE]``.

This module is the bottom of the design modules: readers (:mod:`workbench.damper.design_reader`),
builders (:mod:`workbench.damper.design`, :mod:`workbench.damper.stack_batch`) and the model
(:mod:`workbench.damper.model`) import it, never the reverse.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd

from workbench.damper.orifices import FLOW_NETWORKS, SHIELDING_LAWS
from workbench.errors import InputError, unknown_name_message
from workbench.shim.stack import ShimStack
from workbench.shim.variation import decode_stack, distinct_rows, parameter_column, stack_parameter_names

#: ``params`` key of the valve's lift table per design, shape (designs, <= LIFT_KNOTS, 2) [Pa, m]
VALVE_LIFT_TABLE = "valve_lift_table"
#: ``params`` key of a stack as built, one encoded row per design (:func:`workbench.shim.variation.encode_stack`)
VALVE_STACK = "valve_stack"
PARAMETER_DIR = Path(__file__).parent / "parameters"
ARRAY_FIELDS = ("inlet_positions", "inlet_diameters", "outlet_diameters", "shim_thicknesses")
PATTERN_NAMES = ("s1", "ds1", "ds2")
# parameters of the two-chamber model (docs/damper-model.md)
TWO_CHAMBER_PARAMETERS = ("check_crack", "check_gain", "foot_crack", "foot_gain", "relief_pressure", "relief_gain",
                          "vapour_pressure", "p_transition", "rated_pressure")
#: an indexed array entry: ``inlet_positions[2]``, ``shim_thicknesses[0]``
INDEXED = re.compile(r"^(inlet_positions|inlet_diameters|outlet_diameters|shim_thicknesses)\[(\d+)\]$")


@dataclasses.dataclass(frozen=True)
class ParameterInfo:
    """Unit (SI), provenance and meaning of a parameter; ``file_unit``: the unit its file wrote it in."""

    name: str
    unit: str
    provenance: str
    description: str = ""
    file_unit: str = ""


def pattern_offsets(ds1, ds2, pairs: int):
    """Offsets of the inlet holes from the first, eq. (12): pairs ``ds2`` apart, ``ds1`` within a pair.

    ``{0, ds1, ds2, ds1+ds2, 2 ds2, ds1+2 ds2}`` for three pairs. Arrays ``(n,)`` -> ``(n, 2 pairs)``.

    Parameters
    ----------
    ds1 : array_like, shape (n,)
        Spacing of the two holes of a pair [m].
    ds2 : array_like, shape (n,)
        Spacing of the pairs [m].
    pairs : int
        Number of hole pairs [-].

    Returns
    -------
    numpy.ndarray, shape (n, 2 pairs)
        Offset of each hole from the first [m].

    Notes
    -----
    The hole pattern of eq. (12) and Table 2 of the paper.
    """
    ds1 = np.asarray(ds1, dtype=float)[..., None]
    ds2 = np.asarray(ds2, dtype=float)[..., None]
    j = np.repeat(np.arange(pairs), 2)
    within = np.tile([0.0, 1.0], pairs)
    return j * ds2 + within * ds1


def pattern_positions(s_a, s1, ds1, ds2, pairs: int):
    """Inlet-hole positions [m]: ``x_k = (s_a/2 - s1) + offset_k`` (design note's reading of eq. 12).

    Parameters
    ----------
    s_a : array_like, shape (n,)
        Damper stroke [m].
    s1 : array_like, shape (n,)
        Distance of the first inlet hole from the extended end [m].
    ds1 : array_like, shape (n,)
        Spacing of the two holes of a pair [m].
    ds2 : array_like, shape (n,)
        Spacing of the pairs [m].
    pairs : int
        Number of hole pairs [-].

    Returns
    -------
    numpy.ndarray, shape (n, 2 pairs)
        Displacement from mid-stroke at which the seat edge passes each hole's centre [m].

    Notes
    -----
    Eq. (12) of the paper, read as in the design note.
    """
    first = np.asarray(s_a, dtype=float) / 2.0 - np.asarray(s1, dtype=float)
    return first[..., None] + pattern_offsets(ds1, ds2, pairs)


@dataclasses.dataclass(frozen=True)
class DamperDesigns:
    """A batch of damper designs (struct of arrays). Build with :func:`reference_design` and
    :func:`make_batch`; index with ``designs[i]`` or ``designs[i:j]``."""

    params: Mapping[str, np.ndarray]
    inlet_positions: np.ndarray
    inlet_diameters: np.ndarray
    outlet_diameters: np.ndarray
    shim_thicknesses: np.ndarray
    info: Mapping[str, ParameterInfo]
    pattern: Mapping[str, np.ndarray] | None = None
    pattern_pairs: int = 3
    outlet_groups: Mapping[str, tuple[int, ...]] = dataclasses.field(default_factory=dict)
    shim_symbols: tuple[str, ...] = ()
    flow_network: str = "physical"
    shielding: str = "step"
    name: str = "design"

    def __len__(self) -> int:
        return self.inlet_positions.shape[0]

    @property
    def n(self) -> int:
        return len(self)

    def __getattr__(self, item):
        # d.d0, d.Cd1, ...: scalar parameters as attributes
        params = object.__getattribute__(self, "params")
        if item in params:
            return params[item]
        raise AttributeError(item)

    def __getitem__(self, index) -> DamperDesigns:
        if isinstance(index, (int, np.integer)):
            index = slice(index, index + 1) if index != -1 else slice(index, None)
        sel = lambda a: a[index]  # noqa: E731
        return dataclasses.replace(
            self,
            params={k: sel(v) for k, v in self.params.items()},
            inlet_positions=sel(self.inlet_positions),
            inlet_diameters=sel(self.inlet_diameters),
            outlet_diameters=sel(self.outlet_diameters),
            shim_thicknesses=sel(self.shim_thicknesses),
            pattern=None if self.pattern is None else {k: sel(v) for k, v in self.pattern.items()},
        )

    def with_options(self, *, flow_network: str | None = None, shielding: str | None = None) -> DamperDesigns:
        """The same designs with another reading of eq. (12) or another shielding law."""
        if flow_network is not None and flow_network not in FLOW_NETWORKS:
            raise InputError(f"flow_network must be one of {FLOW_NETWORKS}, got {flow_network!r}")
        if shielding is not None and shielding not in SHIELDING_LAWS:
            raise InputError(f"shielding must be one of {SHIELDING_LAWS}, got {shielding!r}")
        return dataclasses.replace(
            self, flow_network=flow_network or self.flow_network, shielding=shielding or self.shielding
        )

    # --- derived quantities used by the model -------------------------------------------------
    @property
    def sum_h3(self) -> np.ndarray:
        """``sum h_i^3`` [m^3] of each stack (free-sliding shims, eq. 17)."""
        return np.nansum(self.shim_thicknesses**3, axis=1)

    @property
    def outlet_area(self) -> np.ndarray:
        """Total outlet area ``pi/4 sum d_j^2`` [m^2] (eq. 13)."""
        return np.nansum(np.pi / 4.0 * self.outlet_diameters**2, axis=1)

    @property
    def n_inlets(self) -> np.ndarray:
        return np.isfinite(self.inlet_positions).sum(axis=1)

    @property
    def n_shims(self) -> np.ndarray:
        return np.isfinite(self.shim_thicknesses).sum(axis=1)

    def names(self) -> list[str]:
        """Every name :func:`make_batch` accepts for this design."""
        out = list(self.params)
        if self.pattern is not None:
            out += list(PATTERN_NAMES)
        out += ["d1", "h", *self.outlet_groups, *self.shim_symbols, *ARRAY_FIELDS]
        out += [f"{f}[{k}]" for f in ARRAY_FIELDS for k in range(getattr(self, f).shape[1])]
        if VALVE_STACK in self.params:  # a stack as built: its per-shim parameters (workbench.shim.variation)
            out += stack_names(self)
        return out

    def value(self, name: str) -> np.ndarray:
        """The values ``(n,)`` of a named (scalar-like) parameter across the batch."""
        if name in self.params:
            return self.params[name]
        if self.pattern is not None and name in self.pattern:
            return self.pattern[name]
        if name == "d1":
            return np.nanmean(self.inlet_diameters, axis=1)
        if name == "h":  # make_batch's "h" sets every shim: their mean
            return np.nanmean(self.shim_thicknesses, axis=1)
        if name in self.outlet_groups:
            return self.outlet_diameters[:, self.outlet_groups[name][0]]
        if name in self.shim_symbols:
            return self.shim_thicknesses[:, self.shim_symbols.index(name)]
        m = INDEXED.match(name)
        if m:
            return getattr(self, m.group(1))[:, int(m.group(2))]
        if VALVE_STACK in self.params and name in self.names():
            return stack_values(self, name)
        raise InputError(unknown_name_message("design parameter", name, self.names()))

    def to_frame(self) -> pd.DataFrame:
        """One row per design, one column per scalar parameter, plus the holes and shims."""
        cols = {k: v for k, v in self.params.items() if np.ndim(v) == 1}
        if self.pattern is not None:
            cols.update(self.pattern)
        for f in ARRAY_FIELDS:
            arr = getattr(self, f)
            for k in range(arr.shape[1]):
                cols[f"{f}[{k}]"] = arr[:, k]
        return pd.DataFrame(cols)

    def validate(self) -> DamperDesigns:
        """Raise :class:`InputError` naming the parameter, value and design on non-physical input."""
        _validate(self)
        return self


# --- validation ------------------------------------------------------------------------------
_POSITIVE = ("D", "d", "s_a", "H", "H_p", "d0", "E", "r0", "r1", "r2", "r_s", "Cw", "Ce", "P0",
             "mu0", "rho0", "beta_e0", "L", "l_r", "R1", "R2", "valve_max_lift",
             "check_gain", "foot_gain", "relief_pressure", "relief_gain", "vapour_pressure", "p_transition",
             "rated_pressure")
_NONNEGATIVE = ("delta1", "delta2", "delta3", "alpha_p", "lambda_T", "alpha_T", "f_c", "check_crack", "foot_crack")
_MAY_BE_INFINITE = ("valve_max_lift", "relief_pressure", "rated_pressure")  # +inf = "no stop / off / unrated"


def _fail(designs: DamperDesigns, name: str, values: np.ndarray, bad: np.ndarray, rule: str):
    i = int(np.flatnonzero(bad.reshape(len(bad), -1).any(axis=1))[0]) if bad.ndim else 0
    row = np.asarray(values[i], dtype=float)
    v = float(row) if row.ndim == 0 else [float(a) for a in row]
    unit = designs.info[name].unit if name in designs.info else "m"
    where = f" (design {i} of {len(designs)})" if len(designs) > 1 else ""
    raise InputError(f"parameter {name!r} {rule}, got {v!r} {unit}{where}")


def _validate(ds: DamperDesigns) -> None:
    """Every rule of a batch, in three groups; the first broken one raises :class:`InputError`."""
    _validate_values(ds)
    _validate_geometry(ds)
    _validate_holes(ds)


def _validate_values(ds: DamperDesigns) -> None:
    """Each parameter on its own: finite, signs, ranges of coefficients and temperatures."""
    p = ds.params
    for name, values in p.items():
        if np.ndim(values) > 1:  # the as-built stack's lift table: NaN rows are unused knots
            continue
        if name in _MAY_BE_INFINITE:
            bad = np.isnan(values) | (values == -np.inf)
        else:
            bad = ~np.isfinite(values)
        if bad.any():
            _fail(ds, name, values, bad, "must be a finite number")
    for name in _POSITIVE:
        if name in p and (p[name] <= 0).any():
            _fail(ds, name, p[name], p[name] <= 0, "must be > 0")
    for name in _NONNEGATIVE:
        if name in p and (p[name] < 0).any():
            _fail(ds, name, p[name], p[name] < 0, "must be >= 0")
    _validate_ranges(ds)


def _validate_ranges(ds: DamperDesigns) -> None:
    """Coefficients and temperatures within their physical ranges."""
    p = ds.params
    for name in ("Cd1", "Cd2"):
        bad = (p[name] <= 0) | (p[name] > 1)
        if bad.any():
            _fail(ds, name, p[name], bad, "must be in (0, 1]")
    bad = (p["eps0"] < 0) | (p["eps0"] >= 1)
    if bad.any():
        _fail(ds, "eps0", p["eps0"], bad, "(entrained air ratio) must be in [0, 1)")
    if (p["nu"] <= 0).any() or (p["nu"] >= 0.5).any():
        _fail(ds, "nu", p["nu"], (p["nu"] <= 0) | (p["nu"] >= 0.5), "must be in (0, 0.5)")
    for name in ("T", "T0"):
        bad = (p[name] < -60) | (p[name] > 200)
        if bad.any():
            _fail(ds, name, p[name], bad, "must be a plausible oil temperature in [-60, 200] degC")
    if "vapour_pressure" in p and (p["vapour_pressure"] >= p["P0"]).any():
        bad = p["vapour_pressure"] >= p["P0"]
        _fail(ds, "vapour_pressure", p["vapour_pressure"], bad,
              f"(absolute cavitation floor) must be below the reservoir pressure P0 = {p['P0'][0]!r} Pa")


def _validate_geometry(ds: DamperDesigns) -> None:
    """Parts against each other: rod in bore, travel and stroke, port and valve radii in order."""
    p = ds.params
    if (p["d"] >= p["D"]).any():
        _fail(ds, "d", p["d"], p["d"] >= p["D"], f"(rod diameter) must be smaller than D = {p['D'][0]!r} m")
    travel = p["H"] - p["H_p"]
    if (travel < p["s_a"]).any():
        _fail(ds, "H", p["H"], travel < p["s_a"],
              "minus H_p (the piston travel) must be at least the stroke s_a")
    if (p["R2"] <= p["R1"]).any():
        _fail(ds, "R2", p["R2"], p["R2"] <= p["R1"], "must be larger than R1")
    if not ((p["r0"] < p["r1"]) & (p["r1"] < p["r2"]) & (p["r2"] <= p["r_s"])).all():
        bad = ~((p["r0"] < p["r1"]) & (p["r1"] < p["r2"]) & (p["r2"] <= p["r_s"]))
        _fail(ds, "r1", p["r1"], bad, "and r0, r2, r_s must satisfy r0 < r1 < r2 <= r_s")
    if ds.pattern is not None:
        for name in PATTERN_NAMES:
            if (ds.pattern[name] <= 0).any():
                _fail(ds, name, ds.pattern[name], ds.pattern[name] <= 0, "must be > 0")


def _validate_holes(ds: DamperDesigns) -> None:
    """The hole and shim lists: positive entries, matching absences, holes inside the stroke."""
    p = ds.params
    for field in ("inlet_diameters", "outlet_diameters", "shim_thicknesses"):
        arr = getattr(ds, field)
        bad = np.isfinite(arr) & (arr <= 0)
        if bad.any():
            _fail(ds, field, arr, bad, "entries must be > 0 (use NaN for an absent entry)")
    if (np.isfinite(ds.inlet_positions) != np.isfinite(ds.inlet_diameters)).any():
        bad = np.isfinite(ds.inlet_positions) != np.isfinite(ds.inlet_diameters)
        _fail(ds, "inlet_positions", ds.inlet_positions, bad, "and inlet_diameters must mark the same holes absent")
    half = p["s_a"][:, None] / 2.0
    pos = ds.inlet_positions
    bad = np.isfinite(pos) & ((pos < -half) | (pos > half))
    if bad.any():
        _fail(ds, "inlet_positions", pos, bad, "must lie within the stroke -s_a/2 .. s_a/2 (hole outside the stroke)")
    if (ds.n_shims < 1).any():
        _fail(ds, "shim_thicknesses", ds.shim_thicknesses, ds.n_shims < 1, "must hold at least one shim")
    if (np.isfinite(ds.outlet_diameters).sum(axis=1) < 1).any() and (ds.n_inlets > 0).any():
        bad = (np.isfinite(ds.outlet_diameters).sum(axis=1) < 1) & (ds.n_inlets > 0)
        if bad.any():
            _fail(ds, "outlet_diameters", ds.outlet_diameters, bad,
                  "must hold at least one outlet hole when there are inlet holes")


def as_column(name: str, value, n: int) -> np.ndarray:
    """An override as one value per design (n,): a scalar repeated, or an array of that length."""
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        return np.full(n, float(arr))
    if arr.ndim != 1 or arr.shape[0] != n:
        raise InputError(f"override {name!r} must be a scalar or an array of shape ({n},), got shape {arr.shape}")
    return arr


# --- a stack as built ------------------------------------------------------------------------
def stack_of(design, i: int = 0) -> ShimStack | None:
    """The as-built stack of design ``i`` of a batch (None: the design has equal shims, eq. 17)."""
    rows = design.params.get(VALVE_STACK)
    return None if rows is None else decode_stack(np.asarray(rows)[i])


def built_stack(design, i: int = 0) -> ShimStack:
    """:func:`stack_of` for a design that must have a stack as built (InputError naming it otherwise)."""
    stack = stack_of(design, i)
    if stack is None:
        raise InputError(f"design {getattr(design, 'name', '')!r} has no shim stack as built (shim_stack: "
                         "{clamp_radius:, shims: [...]} in its design file)")
    return stack


def stacks_of(design) -> tuple[list[ShimStack], np.ndarray]:
    """(the distinct stacks of a batch, inverse: design -> its stack)."""
    rows = np.asarray(design.params[VALVE_STACK])
    first, inverse = distinct_rows(rows)
    return [decode_stack(rows[i]) for i in first], inverse


def stack_names(design) -> list[str]:
    """The per-shim parameter names a design takes ([] without an as-built stack)."""
    stack = stack_of(design)
    return [] if stack is None else stack_parameter_names(stack)


def stack_values(design, name: str) -> np.ndarray:
    """Values (n,) of a per-shim parameter across a batch [SI]."""
    rows = np.asarray(design.params[VALVE_STACK])
    col, factor = parameter_column(built_stack(design), (rows.shape[1] - 6) // 4, name)
    return rows[:, col] / factor

"""Per-shim parameters of an as-built stack, and lift tables for whole batches of stacks.

A study on a design whose valve is a stack as built (:mod:`workbench.shim.stack`) may vary single
shims of it. The names, face to clamp with the index of the design file's ``shim_stack.shims[k]``
(0 is the face shim):

* ``shim[k].diameter``, ``shim[k].thickness`` -- outer diameter and thickness of shim k [m];
* ``crossover.diameter``, ``crossover.thickness`` -- the same for the stack's crossover (the first
  shim smaller than both its neighbours; :func:`crossover_index`);
* ``preload.height`` [m] or ``preload.force`` [N] -- the seat preload (the form the stack has; a
  stack without preload takes ``preload.height``);
* ``lift_stop.gap`` [m] -- the backing washer's gap (a stack with a lift stop).

A batch carries its stacks encoded as rows of numbers (:func:`encode_stack`, NaN-padded to a
common width), so that indexing and repeating a batch carries them along, and changing a shim is a
column assignment over the whole batch (:func:`set_parameter`). The kernels need one lift table per
design; :class:`LiftTables` builds one per *distinct* stack (rows compared as numbers, i.e.
:meth:`ShimStack.key`) and caches it, so a batch of the same few stacks costs a few contact solves.

When every sample of a study has its own stack (a Sobol study on a continuous shim diameter),
:class:`GridLiftTables` solves the contact problem on a coarse grid of the varied parameters
once and interpolates the lift curve multilinearly (at fixed pressures) between the grid nodes;
its error against direct solves is checked in ``tests/shim/test_variation.py``.
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Mapping, Sequence

import numpy as np
import scipy.interpolate

from workbench.errors import InputError, unknown_name_message
from workbench.shim.contact import lift_table, stack_response, stop_pressure, table_from_samples
from workbench.shim.stack import ShimStack, shim_stack

__all__ = ["STACK_NAME", "is_stack_name", "stack_parameter_names", "stack_parameter_unit", "crossover_index",
           "encode_stack", "decode_stack", "stack_width", "set_parameter", "stack_value", "vary_stack",
           "LiftTables", "GridLiftTables", "SAMPLE_PRESSURES", "distinct_rows", "parameter_column"]

#: A per-shim parameter name: ``shim[2].diameter``, ``crossover.thickness``, ``preload.height``, ...
STACK_NAME = re.compile(r"^(?:shim\[(\d+)\]\.(diameter|thickness)|crossover\.(diameter|thickness)"
                        r"|preload\.(height|force)|lift_stop\.gap)$")
_HEAD = 6  # r0, preload height, preload force (NaN: none), stop radius, stop gap (NaN: no stop), n_shims
#: Valve pressures [Pa] at which lift curves are sampled for stress look-ups and interpolation: 0 and
#: 96 pressures spread geometrically over the kernels' table range (kernel_lift_table's p_max, 100 MPa).
SAMPLE_PRESSURES = np.concatenate([[0.0], np.geomspace(1e4, 100e6, 96)])


def is_stack_name(name: str) -> bool:
    return STACK_NAME.match(str(name)) is not None


def crossover_index(stack: ShimStack) -> int | None:
    """The crossover: the first shim (not the face, not the last) smaller than both neighbours."""
    R = stack.outer_radii
    for k in range(1, stack.n_shims - 1):
        if R[k] < R[k - 1] and R[k] < R[k + 1]:
            return k
    return None


def stack_parameter_names(stack: ShimStack) -> list[str]:
    """Every per-shim parameter name ``stack`` takes (module docstring)."""
    out = [f"shim[{k}].{q}" for k in range(stack.n_shims) for q in ("diameter", "thickness")]
    if crossover_index(stack) is not None:
        out += ["crossover.diameter", "crossover.thickness"]
    out.append("preload.force" if stack.preload_force is not None else "preload.height")
    if stack.stop_radius is not None:
        out.append("lift_stop.gap")
    return out


def stack_parameter_unit(name: str) -> str:
    """SI unit of a per-shim parameter."""
    return "N" if name == "preload.force" else "m"


def stack_width(n_shims: int) -> int:
    """Length of an encoded stack row holding up to ``n_shims`` shims."""
    return _HEAD + 4 * int(n_shims)


def encode_stack(stack: ShimStack, n_shims: int | None = None) -> np.ndarray:
    """The stack as one row of numbers (SI; NaN: no preload force / no stop / no shim), room for
    ``n_shims`` shims (default its own)."""
    S = stack.n_shims if n_shims is None else int(n_shims)
    if S < stack.n_shims:
        raise InputError(f"a row for {S} shims cannot hold a stack of {stack.n_shims}")
    row = np.full(stack_width(S), np.nan)
    none = np.nan
    row[:_HEAD] = [stack.clamp_radius, stack.preload_height,
                   none if stack.preload_force is None else stack.preload_force,
                   none if stack.stop_radius is None else stack.stop_radius,
                   none if stack.stop_gap is None else stack.stop_gap, stack.n_shims]
    n = stack.n_shims
    for j, arr in enumerate((stack.outer_radii, stack.thicknesses, stack.youngs_modulus, stack.poisson_ratio)):
        row[_HEAD + j * S:_HEAD + j * S + n] = arr
    return row


def _blocks(row: np.ndarray) -> tuple[int, int]:
    S = (row.shape[-1] - _HEAD) // 4
    return S, int(row[5])


def decode_stack(row: np.ndarray) -> ShimStack:
    """The :class:`ShimStack` of an encoded row (checked by :func:`shim_stack`)."""
    row = np.asarray(row, dtype=float)
    S, n = _blocks(row)
    part = [row[_HEAD + j * S:_HEAD + j * S + n] for j in range(4)]

    def opt(v):
        return None if np.isnan(v) else float(v)

    height = float(row[1])
    return shim_stack(part[0], part[1], float(row[0]), youngs_modulus=part[2], poisson_ratio=part[3],
                      preload_height=height if height > 0.0 or np.isnan(row[2]) else None,
                      preload_force=opt(row[2]), stop_radius=opt(row[3]), stop_gap=opt(row[4]))


def parameter_column(stack: ShimStack, S: int, name: str) -> tuple[int, float]:
    """(column of ``name`` in a row of width ``stack_width(S)``, factor from the value to the entry)."""
    m = STACK_NAME.match(name)
    if m is None or name not in stack_parameter_names(stack):
        raise InputError(unknown_name_message("shim-stack parameter", name, stack_parameter_names(stack)))
    if m.group(1) is not None or m.group(3) is not None:
        k = int(m.group(1)) if m.group(1) is not None else crossover_index(stack)
        if k is None:  # names() lists crossover.* only for a stack with a crossover
            raise InputError(f"{name}: the stack has no crossover shim (one smaller than both neighbours)")
        what = m.group(2) or m.group(3)
        return (_HEAD + k, 0.5) if what == "diameter" else (_HEAD + S + k, 1.0)
    if name == "preload.height":
        return 1, 1.0
    if name == "preload.force":
        return 2, 1.0
    return 4, 1.0  # lift_stop.gap


def set_parameter(rows: np.ndarray, stack: ShimStack, name: str, values) -> np.ndarray:
    """``rows`` (n, width) with parameter ``name`` set to ``values`` (n,) [SI]; ``stack`` is the batch's
    base stack (it fixes which shim is the crossover and which preload form applies)."""
    rows = np.array(rows, dtype=float, copy=True)
    S = (rows.shape[1] - _HEAD) // 4
    col, factor = parameter_column(stack, S, name)
    rows[:, col] = factor * np.broadcast_to(np.asarray(values, dtype=float), rows.shape[:1])
    return rows


def stack_value(stack: ShimStack, name: str) -> float:
    """The value of parameter ``name`` of ``stack`` [SI]."""
    col, factor = parameter_column(stack, stack.n_shims, name)
    return float(encode_stack(stack)[col] / factor)


def vary_stack(stack: ShimStack, values: Mapping[str, float]) -> ShimStack:
    """``stack`` with the named parameters set (one stack; SI values)."""
    row = encode_stack(stack)[None, :]
    for name, v in values.items():
        row = set_parameter(row, stack, name, [v])
    return decode_stack(row[0])


def distinct_rows(rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(index of the first row of each distinct stack, inverse: row -> distinct stack)."""
    keyed = np.where(np.isnan(rows), -1.0, rows)  # NaN (absent) compares equal to NaN
    _, first, inverse = np.unique(keyed, axis=0, return_index=True, return_inverse=True)
    return first, inverse.ravel()


class LiftTables:
    """Lift tables, sampled lift and stress curves and stop pressures of stacks, built once per
    distinct stack and cached by :meth:`ShimStack.key` (a dict; ``max_size`` stacks, oldest dropped).

    The kernel table of a stack is :func:`workbench.shim.contact.kernel_lift_table`'s row (the one a
    design file's stack gets when it is read), so an unchanged stack gives today's results exactly.
    """

    def __init__(self, n_knots: int, *, p_max: float = 100e6, max_size: int = 4096):
        self.n_knots, self.p_max, self.max_size = int(n_knots), float(p_max), int(max_size)
        self._cache: dict = {}
        self.solves = 0  # contact tables built (cache misses), for reports and benchmarks

    def _entry(self, stack: ShimStack) -> dict:
        key = stack.key()
        hit = self._cache.get(key)
        if hit is None:
            if len(self._cache) >= self.max_size:
                self._cache.pop(next(iter(self._cache)))
            hit = self._cache[key] = {}
        return hit

    def table(self, stack: ShimStack) -> np.ndarray:
        """(n_knots, 2) kernel row; NaN rows for an equal-radius stack (eq. 17 with the design's Cw)."""
        e = self._entry(stack)
        if "table" not in e:
            self.solves += 1
            if stack.is_equal_radius:
                e["table"] = np.full((self.n_knots, 2), np.nan)
            else:
                e["table"] = lift_table(stack, n_knots=self.n_knots, p_max=self.p_max).padded(self.n_knots)
        return e["table"]

    def tables(self, stacks: Sequence[ShimStack]) -> np.ndarray:
        """(len(stacks), n_knots, 2) kernel rows of the given (distinct) stacks."""
        return np.stack([self.table(s) for s in stacks]) if stacks else np.zeros((0, self.n_knots, 2))

    def stress_curve(self, stack: ShimStack) -> np.ndarray:
        """Largest bending stress over the stack's shims [Pa] at :data:`SAMPLE_PRESSURES` (contact solution)."""
        e = self._entry(stack)
        if "stress" not in e:
            e["stress"] = stack_response(stack, SAMPLE_PRESSURES).max_bending_stress.max(axis=1)
        return e["stress"]

    def stop_pressure(self, stack: ShimStack) -> float:
        """Valve pressure [Pa] at which the stack reaches its lift stop (inf: never, or no stop)."""
        e = self._entry(stack)
        if "stop" not in e:
            e["stop"] = stop_pressure(stack)
        return e["stop"]


class GridLiftTables:
    """Lift tables of stacks that differ from ``base`` only in the named parameters, interpolated.

    The contact problem is solved at every node of the grid ``nodes`` per parameter (evenly spread
    over ``[low, high]``); the lift at :data:`SAMPLE_PRESSURES` is interpolated multilinearly
    (scipy ``RegularGridInterpolator``) at a stack's parameter values, and the kernel table is chosen
    from the interpolated curve as :func:`~workbench.shim.contact.lift_table` chooses it from a
    solved one. Costs ``nodes ** len(names)`` contact solves once, then none.

    Parameters
    ----------
    base : the study's stack
    names : the varied per-shim parameters (module docstring)
    lows, highs : the range of each [SI] (e.g. the support of its distribution)
    n_knots : knots of a kernel table
    nodes : grid nodes per parameter (>= 2)
    """

    def __init__(self, base: ShimStack, names: Sequence[str], lows, highs, n_knots: int, *, nodes: int = 5):
        if int(nodes) < 2:
            raise InputError(f"`nodes >= 2` must hold, got nodes={nodes!r}")
        self.base, self.names, self.n_knots = base, tuple(names), int(n_knots)
        for name in self.names:
            parameter_column(base, base.n_shims, name)  # unknown names raise here
        axes = [np.linspace(lo, hi, int(nodes)) if hi > lo else np.array([lo]) for lo, hi in zip(lows, highs)]
        self.axes = axes
        shape = tuple(a.size for a in axes)
        lift = np.empty(shape + (SAMPLE_PRESSURES.size,))
        for idx in itertools.product(*[range(s) for s in shape]):
            stack = vary_stack(base, {n: axes[j][i] for j, (n, i) in enumerate(zip(self.names, idx))})
            lift[idx] = stack_response(stack, SAMPLE_PRESSURES).lift
        self.solves = int(np.prod(shape))
        kept = [j for j, a in enumerate(axes) if a.size > 1]
        self._kept = kept
        self._interp = scipy.interpolate.RegularGridInterpolator(
            [axes[j] for j in kept], lift.reshape([a.size for a in axes if a.size > 1] + [-1]), method="linear")

    def values(self, stack: ShimStack) -> np.ndarray:
        return np.array([stack_value(stack, n) for n in self.names])

    def lift(self, stacks: Sequence[ShimStack]) -> np.ndarray:
        """Interpolated lift [m] at :data:`SAMPLE_PRESSURES`, shape (len(stacks), n_pressures)."""
        x = np.array([self.values(s) for s in stacks]).reshape(len(stacks), len(self.names))
        return self._interp(x[:, self._kept])

    def tables(self, stacks: Sequence[ShimStack]) -> np.ndarray:
        """(len(stacks), n_knots, 2) kernel rows of the given stacks (interpolated)."""
        curves = self.lift(stacks)
        return np.stack([table_from_samples(SAMPLE_PRESSURES, c, self.n_knots).padded(self.n_knots)
                         for c in curves]) if len(stacks) else np.zeros((0, self.n_knots, 2))

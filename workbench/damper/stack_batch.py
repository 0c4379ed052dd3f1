"""Batches of designs whose compression valve is a shim stack as built, with single shims changed.

A design read from a file with ``shim_stack: {shims: ...}`` carries its stack encoded in
``params["valve_stack"]`` (one row per design, :func:`workbench.shim.variation.encode_stack`) beside
the stack's lift table ``params["valve_lift_table"]`` (:data:`workbench.damper.model.VALVE_LIFT_TABLE`).
:func:`make_batch <workbench.damper.make_batch>` hands the overrides that change the stack to
:func:`apply_stack_overrides`: the per-shim names of :mod:`workbench.shim.variation`
(``shim[2].diameter``, ``crossover.thickness``, ``preload.height``, ``lift_stop.gap``), and the
names that mean a shim of the stack: ``h1``.. (shim k+1's thickness), ``h`` (every shim),
``shim_thicknesses`` / ``shim_thicknesses[k]``, ``E`` and ``nu`` (every shim's material), ``r0``
(the clamp radius). The face shim's radius is the valve radius ``r_s`` (eq. 18), so ``r_s`` follows
``shim[0].diameter`` and is not overridden directly.

The batch's lift tables are built once per distinct stack (:class:`workbench.shim.variation.LiftTables`,
a cache shared by every batch of the process) unless the caller passes its own ``stack_tables``
(e.g. :class:`workbench.shim.variation.GridLiftTables`).
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Callable, Mapping

import numpy as np

from workbench.damper.designs import (  # noqa: F401  (stack_names, stack_values re-exported)
    VALVE_LIFT_TABLE,
    VALVE_STACK,
    ParameterInfo,
    as_column,
    built_stack,
    stack_names,
    stack_of,
    stack_values,
    stacks_of,
)
from workbench.damper.valve import LIFT_KNOTS
from workbench.errors import InputError
from workbench.shim.stack import ShimStack
from workbench.shim.variation import (
    LiftTables,
    decode_stack,
    distinct_rows,
    encode_stack,
    is_stack_name,
    set_parameter,
    stack_parameter_unit,
)

__all__ = ["VALVE_STACK", "TABLES", "stack_of", "stacks_of", "stack_names", "stack_values", "split_stack_overrides",
           "apply_stack_overrides", "with_stack"]

#: The process-wide cache of lift tables, stress curves and stop pressures per distinct stack.
TABLES = LiftTables(LIFT_KNOTS)
_SHIM_INDEXED = re.compile(r"^shim_thicknesses\[(\d+)\]$")
_BOTH = ("E", "nu", "r0")  # parameters of the design that are also every shim's (or the clamp's)


def split_stack_overrides(base, overrides: Mapping) -> tuple[dict, dict]:
    """(overrides make_batch applies itself, overrides of the stack) for a base ``design``."""
    if VALVE_STACK not in base.params:
        named = sorted(k for k in overrides if is_stack_name(k))
        if named:
            raise InputError(f"{', '.join(named)}: design {base.name!r} has no shim stack as built (its shim_stack "
                             "gives equal-radius thicknesses:); per-shim parameters need shim_stack: {clamp_radius:, "
                             "shims: [{diameter:, thickness:}, ...]} in the design file")
        return dict(overrides), {}
    if "r_s" in overrides:
        raise InputError(f"r_s: design {base.name!r} has a shim stack as built, whose face shim's radius is the valve "
                         "radius; vary shim[0].diameter instead")
    symbols = set(base.shim_symbols)
    plain, stack = {}, {}
    for name, value in overrides.items():
        if (is_stack_name(name) or name in symbols or name in ("h", "shim_thicknesses")
                or _SHIM_INDEXED.match(name)):
            stack[name] = value
        elif name in _BOTH:
            plain[name] = stack[name] = value
        else:
            plain[name] = value
    return plain, stack


def _thickness_name(base, name: str) -> list[str]:
    if name in base.shim_symbols:
        return [f"shim[{base.shim_symbols.index(name)}].thickness"]
    m = _SHIM_INDEXED.match(name)
    if m:
        return [f"shim[{int(m.group(1))}].thickness"]
    return []


def apply_stack_overrides(batch, base, overrides: Mapping, *, stack_tables: Callable | None = None,
                          provenance: Mapping[str, str] | None = None):
    """``batch`` (made by make_batch from ``base``) with the stack overrides applied: stack rows, shim
    thicknesses, ``r0``, ``r_s`` and one lift table per distinct stack.

    ``stack_tables(stacks) -> (len(stacks), LIFT_KNOTS, 2)`` builds the tables (default: the shared
    :data:`TABLES` cache, exact contact solves)."""
    n = len(batch)
    stack = built_stack(base)
    rows = np.array(batch.params[VALVE_STACK], dtype=float)
    S = (rows.shape[1] - 6) // 4
    present = np.isfinite(rows[:, 6 + S:6 + 2 * S])
    info = dict(batch.info)
    for name, value in overrides.items():
        if name in ("shim_thicknesses", "h"):
            arr = np.asarray(value, dtype=float)
            if name == "h":  # every shim: a column (n,) or one value
                arr = np.where(present, as_column(name, value, n)[:, None], np.nan)
            arr = np.broadcast_to(arr, (n, arr.shape[-1]))
            if arr.shape[1] != S or np.any(np.isfinite(arr) != present):
                raise InputError(f"override {name!r}: the stack as built has {stack.n_shims} shims; their number "
                                 "cannot change by override (give one thickness per shim, or vary shim[k].thickness)")
            rows[:, 6 + S:6 + 2 * S] = arr
        elif name == "E":
            rows[:, 6 + 2 * S:6 + 2 * S + stack.n_shims] = as_column(name, value, n)[:, None]
        elif name == "nu":
            rows[:, 6 + 3 * S:6 + 3 * S + stack.n_shims] = as_column(name, value, n)[:, None]
        elif name == "r0":
            rows[:, 0] = as_column(name, value, n)
        else:
            for target in _thickness_name(base, name) or [name]:
                rows = set_parameter(rows, stack, target, as_column(name, value, n))
        info[name] = ParameterInfo(name, stack_parameter_unit(name) if is_stack_name(name) else
                                   (batch.info[name].unit if name in batch.info else "m"),
                                   (provenance or {}).get(name, "user"), "shim stack as built")
    return with_stack(batch, rows, info=info, stack_tables=stack_tables)


def with_stack(batch, rows: np.ndarray, *, info=None, stack_tables: Callable | None = None):
    """``batch`` with its stacks set to the encoded ``rows`` (n, width): the shim thicknesses, ``r0``,
    ``r_s`` and the lift tables follow."""
    first, inverse = distinct_rows(rows)
    stacks = []
    for i in first:
        try:
            stacks.append(decode_stack(rows[i]))
        except InputError as exc:
            where = f" (design {i} of {len(batch)})" if len(batch) > 1 else ""
            raise InputError(f"the shim stack as built{where} is not a valid stack: {exc}") from None
    build = stack_tables or TABLES.tables
    tables = np.asarray(build(stacks), dtype=float)[inverse]
    S = (rows.shape[1] - 6) // 4
    params = dict(batch.params)
    params[VALVE_STACK] = rows
    params["r0"] = rows[:, 0].copy()
    params["r_s"] = rows[:, 6].copy()  # the face shim (the largest) covers the seat: eq. (18)'s r_s
    if np.isfinite(tables[:, 0, 0]).any():
        params[VALVE_LIFT_TABLE] = tables
    else:
        params.pop(VALVE_LIFT_TABLE, None)
    thick = rows[:, 6 + S:6 + 2 * S].copy()
    return dataclasses.replace(batch, params=params, shim_thicknesses=thick, info=info or batch.info)


def encoded(stack: ShimStack) -> np.ndarray:
    """A design's ``params["valve_stack"]`` for one stack: shape (1, width)."""
    return encode_stack(stack)[None, :]


def grid_tables_for(base, names, supports, expected_stacks: int, *, budget: int = 64):
    """Interpolated lift tables (:class:`workbench.shim.variation.GridLiftTables`) for a study that
    varies the per-shim parameters ``names`` of ``base`` over ``supports`` [(low, high), SI], when a
    grid of at most ``budget`` contact solves is cheaper than the ``expected_stacks`` distinct stacks
    of its samples; None (exact solves, one per distinct stack) otherwise, or when the study varies
    anything else that changes the stack (h1.., E, nu, r0: not on the grid)."""
    from workbench.shim.variation import GridLiftTables

    if VALVE_STACK not in base.params:
        return None
    touch = [n for n in names if is_stack_name(n) or n in base.shim_symbols or n in _BOTH or n == "h"
             or _SHIM_INDEXED.match(n)]
    on_grid = [n for n in touch if is_stack_name(n)]
    if not on_grid or len(on_grid) != len(touch) or len(on_grid) > 3:
        return None
    nodes = int(np.clip(int(round(budget ** (1.0 / len(on_grid)))), 3, 17))
    if nodes ** len(on_grid) >= expected_stacks:
        return None
    lo = [supports[list(names).index(n)][0] for n in on_grid]
    hi = [supports[list(names).index(n)][1] for n in on_grid]
    return GridLiftTables(built_stack(base), on_grid, lo, hi, LIFT_KNOTS, nodes=nodes)


def stack_section(design, i: int = 0, provenance: str = "") -> dict | None:
    """The ``shim_stack`` section of a design file for design ``i``'s stack as built (SI values with
    ``unit: m``, which :func:`workbench.shim.stack.shim_stack_from_mapping` reads back exactly), or
    None for a design without one. A shim's E and nu are written where they differ from the design's."""
    stack = stack_of(design, i)
    if stack is None:
        return None
    E, nu = float(design.params["E"][i]), float(design.params["nu"][i])
    shims = []
    for k in range(stack.n_shims):
        shim = {"diameter": 2.0 * float(stack.outer_radii[k]), "thickness": float(stack.thicknesses[k]), "unit": "m"}
        if float(stack.youngs_modulus[k]) != E:
            shim["E"] = float(stack.youngs_modulus[k])
        if float(stack.poisson_ratio[k]) != nu:
            shim["nu"] = float(stack.poisson_ratio[k])
        shims.append(shim)
    out: dict = {"clamp_radius": {"value": float(stack.clamp_radius), "unit": "m"}, "shims": shims}
    if stack.preload_force is not None:
        out["preload"] = {"force": float(stack.preload_force), "unit": "N"}
    elif stack.preload_height > 0.0:
        out["preload"] = {"height": float(stack.preload_height), "unit": "m"}
    if stack.stop_radius is not None and stack.stop_gap is not None:
        out["lift_stop"] = {"radius": float(stack.stop_radius), "gap": float(stack.stop_gap), "unit": "m"}
    if provenance:
        out["provenance"] = str(provenance)
    return out

"""A damper design as data, and batches of designs as structs of arrays.

A batch of ``n`` designs holds each scalar parameter as an array of shape ``(n,)`` and the
variable-length parts (inlet holes, outlet holes, shims) as padded arrays of shape ``(n, k)``
with NaN marking an absent entry. Every parameter carries its unit and provenance (paper table,
assumption and its reason, or "user" once overridden).

Parameter names are the paper's symbols (glossary: :func:`parameter_table`). Besides the scalars,
overrides accept
- ``s1``, ``ds1``, ``ds2``: the paper's inlet pattern (regenerates the inlet positions),
- ``d1``: every inlet diameter; ``d2``, ``d3``, ``d4``: the outlet groups; ``h1``..``hN``: single
  shims; ``h``: every shim,
- ``inlet_positions[k]``, ``inlet_diameters[k]``, ``outlet_diameters[k]``, ``shim_thicknesses[k]``,
- the whole arrays ``inlet_positions`` etc. as ``(n, k)`` arrays (NaN = absent), which is how
  the number of holes or shims varies across a batch.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

import numpy as np
import pandas as pd

from workbench.damper.design_reader import DesignWarning, load_design, load_design_in_chain  # noqa: F401  (the loaders' home)
from workbench.damper.designs import (  # noqa: F401  (the batch's names, re-exported where they were)
    ARRAY_FIELDS,
    INDEXED,
    PARAMETER_DIR,
    PATTERN_NAMES,
    TWO_CHAMBER_PARAMETERS,
    VALVE_LIFT_TABLE,
    DamperDesigns,
    ParameterInfo,
    as_column,
    pattern_offsets,
    pattern_positions,
)
from workbench.damper.stack_batch import apply_stack_overrides, split_stack_overrides
from workbench.errors import InputError, unknown_name_message


def reference_design() -> DamperDesigns:
    """The J6H36-02-00 damper of the paper (Table 2, sec. 2.2.5.2, assumed values of the design note).

    Returns
    -------
    DamperDesigns
        A batch of one design [SI], from ``parameters/j6h36_02_00.yaml``.

    Notes
    -----
    Values from Table 2 and sec. 2.2.5.2 of the paper; the rest assumed, each with its reason, in
    the parameter file.
    """
    return load_design(PARAMETER_DIR / "j6h36_02_00.yaml")


def parameter_table(design: DamperDesigns | None = None) -> pd.DataFrame:
    """Glossary and provenance of every named parameter: name, value(s), unit, provenance.

    Parameters
    ----------
    design : DamperDesigns, optional
        The batch whose first design is tabulated [SI]; default :func:`reference_design`.

    Returns
    -------
    pandas.DataFrame
        Columns ``name``, ``value`` (in ``unit``, SI), ``unit``, ``as_written`` (the value in the unit
        its design file wrote it in, where that is not SI), ``provenance``, ``description``.
    """
    from workbench.damper.design_show import in_file_unit

    design = design if design is not None else reference_design()
    rows = []
    for name, inf in design.info.items():
        try:
            val = design.value(name)
        except InputError:
            continue
        v = float(np.ravel(val)[0])
        rows.append({"name": name, "value": v, "unit": inf.unit, "as_written": in_file_unit(v, inf.unit, inf.file_unit),
                     "provenance": inf.provenance, "description": inf.description})
    return pd.DataFrame(rows)


def make_batch(base: DamperDesigns, overrides: Mapping[str, object] | None = None, n: int | None = None,
               *, validate: bool = True, provenance: Mapping[str, str] | None = None,
               stack_tables=None) -> DamperDesigns:
    """A batch of designs: ``base`` (one design) with parameters overridden by name.

    Parameters
    ----------
    base : DamperDesigns
        A batch of one design (e.g. :func:`reference_design`), or of ``n`` designs [SI].
    overrides : mapping of str to array_like, optional
        Name -> scalar or array ``(n,)`` in the parameter's SI unit [unit of :func:`parameter_table`];
        whole-array names (hole positions and diameters [m], shim thicknesses [m]) take ``(n, k)``.
    n : int, optional
        Batch size [-] (default: the length of the override arrays).
    validate : bool
        Check the values (finite, within their physical bounds, geometrically consistent) [-]; default True.
    provenance : mapping of str to str, optional
        Where overridden values came from, by name [-] (default "user").
    stack_tables : callable, optional
        ``stacks -> (len(stacks), LIFT_KNOTS, 2)`` lift tables [Pa, m] of a design with a stack as built whose
        shims are overridden (:mod:`workbench.damper.stack_batch`); default: exact contact solves, one
        per distinct stack, cached.

    Returns
    -------
    DamperDesigns
        A batch of ``n`` designs [SI].

    Raises
    ------
    InputError
        For an unknown name (with the closest valid names), a shape that does not fit or, with
        ``validate``, a value that breaks a physical bound or a geometric rule.

    Examples
    --------
    >>> ref = reference_design()
    >>> batch = make_batch(ref, {"d0": [0.5e-3, 0.6e-3, 0.7e-3], "T": 45.0})
    """
    overrides = dict(overrides or {})
    plain, stack_overrides = split_stack_overrides(base, overrides)
    if n is None:
        lengths = {np.shape(v)[0] for v in overrides.values() if np.ndim(v) >= 1}
        if len(lengths) > 1:
            raise InputError(f"override arrays have different lengths {sorted(lengths)}")
        n = lengths.pop() if lengths else len(base)
    if len(base) not in (1, n):
        raise InputError(f"base batch has {len(base)} designs; cannot make a batch of {n}")
    rep = (lambda a: np.repeat(a, n, axis=0)) if len(base) == 1 else (lambda a: a.copy())
    params = {k: rep(v) for k, v in base.params.items()}
    arrays = {f: rep(getattr(base, f)) for f in ARRAY_FIELDS}
    pattern = None if base.pattern is None else {k: rep(v) for k, v in base.pattern.items()}
    info = dict(base.info)
    valid = base.names()
    provenance = dict(provenance or {})

    def user(name):
        old = info.get(name)
        info[name] = ParameterInfo(name, old.unit if old else "m", provenance.get(name, "user"),
                                   old.description if old else "")

    # whole arrays first, then scalars, then the pattern, then groups / single entries; the stack last
    overrides = plain
    pattern = _override_arrays(overrides, arrays, pattern, n, user)
    pattern, regenerate = _override_scalars(base, overrides, params, pattern, n, user, valid)
    if regenerate and pattern is not None:
        pos = pattern_positions(params["s_a"], pattern["s1"], pattern["ds1"], pattern["ds2"], base.pattern_pairs)
        width = arrays["inlet_positions"].shape[1]
        if pos.shape[1] == width:
            arrays["inlet_positions"] = np.where(np.isfinite(arrays["inlet_positions"]), pos, np.nan)
        else:
            arrays["inlet_positions"] = pos
    pattern = _override_entries(base, overrides, arrays, pattern, n, user)
    batch = dataclasses.replace(base, params=params, pattern=pattern, info=info, **arrays)
    if stack_overrides:
        batch = apply_stack_overrides(batch, base, stack_overrides, stack_tables=stack_tables, provenance=provenance)
    return batch.validate() if validate else batch


def _override_arrays(overrides, arrays, pattern, n, user):
    """Whole-array overrides ``(n, k)`` (hole and shim lists); an explicit hole list drops the pattern."""
    for name, value in overrides.items():
        if name in ARRAY_FIELDS:
            arr = np.asarray(value, dtype=float)
            if arr.ndim == 1:
                arr = np.broadcast_to(arr, (n, arr.shape[0]))
            if arr.ndim != 2 or arr.shape[0] != n:
                raise InputError(f"override {name!r} must have shape ({n}, k), got {arr.shape}")
            arrays[name] = arr.copy()
            if name == "inlet_positions":
                pattern = None
            user(name)
    return pattern


def _override_scalars(base, overrides, params, pattern, n, user, valid):
    """Scalar parameters and the s1/ds1/ds2 pattern; returns (pattern, whether to regenerate positions)."""
    regenerate = False
    for name, value in overrides.items():
        if name in ARRAY_FIELDS:
            continue
        if name in params:
            params[name] = as_column(name, value, n)
            user(name)
            regenerate |= name == "s_a"
        elif name in PATTERN_NAMES:
            if pattern is None:
                raise InputError(f"override {name!r} needs a design whose inlet holes follow the s1/ds1/ds2 pattern")
            pattern[name] = as_column(name, value, n)
            user(name)
            regenerate = True
        elif (name in ("d1", "h") or name in base.outlet_groups or name in base.shim_symbols
              or INDEXED.match(name)):
            continue
        else:
            raise InputError(unknown_name_message("design parameter", name, valid))
    return pattern, regenerate


def _override_entries(base, overrides, arrays, pattern, n, user):
    """Groups and single entries: d1 (every inlet), h (every shim), outlet groups, h1.., name[k]."""
    for name, value in overrides.items():
        if name == "d1":
            col = as_column(name, value, n)[:, None]
            arrays["inlet_diameters"] = np.where(np.isfinite(arrays["inlet_positions"]), col, np.nan)
        elif name == "h":
            col = as_column(name, value, n)[:, None]
            arrays["shim_thicknesses"] = np.where(np.isfinite(arrays["shim_thicknesses"]), col, np.nan)
        elif name in base.outlet_groups:
            arrays["outlet_diameters"][:, list(base.outlet_groups[name])] = as_column(name, value, n)[:, None]
        elif name in base.shim_symbols:
            k = base.shim_symbols.index(name)
            arrays["shim_thicknesses"][:, k] = as_column(name, value, n)
        else:
            m = INDEXED.match(name)
            if not m:
                continue
            field, k = m.group(1), int(m.group(2))
            if k >= arrays[field].shape[1]:
                raise InputError(f"override {name!r}: index {k} out of range, "
                                 f"the design has {arrays[field].shape[1]} entries")
            arrays[field][:, k] = as_column(name, value, n)
            if field == "inlet_positions":
                pattern = None
        user(name)
    return pattern


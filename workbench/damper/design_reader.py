"""Reading a damper design file: every problem of a file in one pass, values with units, nothing borrowed.

:func:`read_design_file` checks a file against :mod:`workbench.damper.design_schema` and returns the
design with the list of every :class:`Problem` it found (errors and warnings, each with its key path,
value, line and a hint that names the direction that fixes it). :func:`workbench.damper.load_design`
raises on the errors and warns on the rest.

Values a file does not set come only from its ``extends:`` design (provenance "inherited from ...")
or, for the few optional keys, from the schema's documented default (provenance "default of the
design-file schema: ..."); both are listed in the reports.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from workbench.damper import design_schema as schema
from workbench.damper.design_parts import inlet_holes, outlet_holes, shims
from workbench.damper.designs import PARAMETER_DIR, DamperDesigns, ParameterInfo
from workbench.damper.designs import VALVE_LIFT_TABLE as LIFT_TABLE
from workbench.damper.geometry_rules import geometry_problems
from workbench.errors import InputError, Problems, unknown_name_message
from workbench.units import check_unit, split, to_si
from workbench.yamlfile import YamlDocument, load_yaml

BUILTIN_NAMES = {"J6H36-02-00": "j6h36_02_00.yaml"}
_SI_TO_DIMENSION = {v: k for k, v in schema.DIMENSIONS.items()}


@dataclasses.dataclass
class _Reading:
    """The state of one file being read."""

    path: Path
    doc: YamlDocument
    problems: Problems
    units: dict
    provenance: str

    def convert(self, value, si_unit: str, keys: tuple, *, unit: str | None = None):
        """``value`` in ``si_unit`` (file units honoured), or ``None`` after recording the problem."""
        if unit is None and not isinstance(value, (str, Mapping)):
            unit = self.units.get(_SI_TO_DIMENSION.get(si_unit, ""))
        try:
            return to_si(value, si_unit, unit=unit, key=Problems.key_text(keys))
        except InputError as exc:
            self.problems.error(keys, value, str(exc).split(": ", 1)[-1], self.doc.line(*keys))
            return None

    def file_unit(self, value, si_unit: str, unit: str | None = None) -> str:
        """The unit the file wrote a value in (for showing it back in the file's units)."""
        try:
            _, given = split(value, unit, "")
        except InputError:
            given = None
        if given is None and not isinstance(value, (str, Mapping)):
            given = self.units.get(_SI_TO_DIMENSION.get(si_unit, ""))
        return (given or si_unit).strip()


def _resolve_extends(target: str, path: Path, chain: tuple):
    """The design a file extends: a built-in name or a file relative to ``path``."""
    if target in BUILTIN_NAMES:
        return load_design(PARAMETER_DIR / BUILTIN_NAMES[target])
    other = Path(target)
    other = other if other.is_absolute() else path.parent / other
    if other.resolve() in chain:
        raise InputError(f"extends {target!r} makes a circle ({' -> '.join(p.name for p in chain)} -> {other.name})")
    return load_design_in_chain(other, chain)


def read_design_file(path: str | Path, *, _chain: tuple = ()):
    """Read a design file; returns ``(design or None, problems)``.

    Parameters
    ----------
    path : str or Path
        The design file (YAML; :mod:`workbench.damper.design_schema`).

    Returns
    -------
    tuple of (DamperDesigns or None, Problems)
        The design (a batch of one, SI) when the file has no error, and every problem found.
    """
    path = Path(path)
    problems = Problems(path)
    try:
        doc = load_yaml(path, "design file")
    except InputError as exc:
        problems.error((), None, str(exc).replace(f"{path}: ", "", 1), None)
        return None, problems
    data = doc.data
    if not isinstance(data, Mapping):
        problems.error((), type(data).__name__, "a design file is a mapping of keys (name, source, parameters, ...)",
                       1)
        return None, problems
    reading = _Reading(path, doc, problems, {}, "")
    _top_level(reading, data)
    base = None
    if data.get("extends") is not None:
        try:
            base = _resolve_extends(str(data["extends"]), path, _chain + (path.resolve(),))
        except InputError as exc:
            problems.error(("extends",), data["extends"], f"the design it extends cannot be read: {exc}",
                           doc.line("extends"))
    design = _build(reading, data, base)
    return design, problems


def _top_level(reading: _Reading, data: Mapping) -> None:
    p, doc = reading.problems, reading.doc
    for key in data:
        if key not in schema.TOP_LEVEL:
            p.error((key,), data[key], unknown_name_message("design-file key", str(key), schema.TOP_LEVEL),
                    doc.line(key))
    if data.get("file") not in (None, "damper_design"):
        p.error(("file",), data.get("file"), "a design file says `file: damper_design` (or nothing)",
                doc.line("file"))
    for key in ("name", "source"):
        if key not in data and data.get("extends") is None:
            p.error((key,), None, f"required key {key!r} is missing ({schema.TOP_LEVEL[key]})", None)
        elif key in data and not isinstance(data[key], str):
            p.error((key,), data[key], f"{key!r} must be text", doc.line(key))
    reading.provenance = f"{reading.path.name}" + (f" ({data['source']})" if isinstance(data.get("source"), str)
                                                    else "")
    units = data.get("units") or {}
    if not isinstance(units, Mapping):
        p.error(("units",), units, "units: is a mapping such as {length: mm, pressure: MPa}", doc.line("units"))
        units = {}
    for dim, unit in units.items():
        if dim not in schema.DIMENSIONS:
            p.error(("units", dim), unit, unknown_name_message("dimension", str(dim), schema.DIMENSIONS),
                    doc.line("units", dim))
            continue
        try:
            check_unit(unit, schema.DIMENSIONS[dim], key=f"units.{dim}")
            reading.units[dim] = unit
        except InputError as exc:
            p.error(("units", dim), unit, str(exc).split(": ", 1)[-1], doc.line("units", dim))


def _entry_parts(entry):
    """``(value, unit, provenance, description)`` of a parameter entry in any of its forms."""
    if isinstance(entry, Mapping):
        return entry.get("value"), entry.get("unit"), entry.get("provenance"), entry.get("description", "")
    return entry, None, None, ""


def _parameters(reading: _Reading, data: Mapping, base):
    """Scalar parameters in SI with their info; missing ones from ``base`` or the schema's defaults."""
    p, doc = reading.problems, reading.doc
    entries = data.get("parameters") or {}
    if not isinstance(entries, Mapping):
        p.error(("parameters",), entries, "parameters: is a mapping of parameter names to values",
                doc.line("parameters"))
        entries = {}
    params, info = {}, {}
    for name, entry in entries.items():
        keys = ("parameters", name)
        if name not in schema.BY_NAME:
            p.error(keys, entry, unknown_name_message("design parameter", str(name), schema.BY_NAME), doc.line(*keys))
            continue
        key = schema.BY_NAME[name]
        value, unit, prov, desc = _entry_parts(entry)
        if isinstance(entry, Mapping) and "value" not in entry:
            p.error(keys, entry, "a parameter entry needs `value:`", doc.line(*keys))
            continue
        si = reading.convert(value, key.unit, keys + (("value",) if isinstance(entry, Mapping) else ()), unit=unit)
        if si is None:
            continue
        params[name] = si
        info[name] = ParameterInfo(name, key.unit, str(prov) if prov else reading.provenance,
                                   str(desc or key.description), reading.file_unit(value, key.unit, unit))
    missing = [k for k in schema.PARAMETERS if k.name not in params]
    if base is not None:
        for k in missing:
            if k.name in base.params:
                params[k.name] = float(base.params[k.name][0])
                old = base.info[k.name]
                info[k.name] = dataclasses.replace(old, provenance=f"inherited from {base.name}: {old.provenance}")
        missing = [k for k in missing if k.name not in params]
    required = [k.name for k in missing if k.required]
    if required:
        p.error(("parameters",), None,
                f"required parameters missing: {', '.join(required)} (set each, or write `extends: <design>` "
                "to inherit them; `workbench design template` lists every key)", doc.line("parameters"))
    for k in missing:
        if not k.required:
            params[k.name] = k.default
            info[k.name] = ParameterInfo(k.name, k.unit, f"default of the design-file schema: {k.default_reason}",
                                         k.description)
    return params, info


def _build(reading: _Reading, data: Mapping, base):

    params, info = _parameters(reading, data, base)
    _ranges(reading, params)
    inlets = inlet_holes(reading, data, params, base, info)
    outlets = outlet_holes(reading, data, base, info)
    stack = shims(reading, data, base, info, params)
    if inlets is None or outlets is None or stack is None:
        return None
    if reading.problems.errors:  # still check the drawing with what could be read, to name every problem
        _provisional_geometry(reading, data, params, inlets, outlets, stack, base)
        return None
    positions, diameters, pattern, pairs = inlets
    outlet_diameters, groups = outlets
    thicknesses, symbols, lift_table, stack_row = stack
    name = data.get("name") or (f"{base.name} ({reading.path.stem})" if base is not None else reading.path.stem)
    design = DamperDesigns(
        params={k: np.array([float(v)]) for k, v in params.items()},
        inlet_positions=positions[None, :], inlet_diameters=diameters[None, :],
        outlet_diameters=np.asarray(outlet_diameters, dtype=float)[None, :],
        shim_thicknesses=np.asarray(thicknesses, dtype=float)[None, :], info=info,
        pattern=None if pattern is None else {k: np.array([v]) for k, v in pattern.items()},
        pattern_pairs=pairs, outlet_groups=groups, shim_symbols=tuple(symbols), name=str(name))
    if lift_table is not None:  # the as-built stack's lift-pressure table, used by the kernels
        design.params[LIFT_TABLE] = np.asarray(lift_table, dtype=float)[None, :, :]
    if stack_row is not None:  # the stack as built itself, for per-shim parameters (workbench.damper.stack_batch)
        design.params["valve_stack"] = np.asarray(stack_row, dtype=float)[None, :]
    for problem in geometry_problems(design):
        reading.problems.add(problem, reading.doc)
    if reading.problems.errors:
        return None
    try:
        design.validate()
    except InputError as exc:  # a rule the schema's checks above do not cover
        reading.problems.error(("parameters",), None, str(exc), None)
        return None
    return design


def _provisional_geometry(reading: _Reading, data: Mapping, params: dict, inlets, outlets, stack, base) -> None:
    """Geometry rules on a file with errors elsewhere: values that could not be read are NaN, and a rule
    that needs one of them says nothing (every comparison with NaN is false)."""

    positions, diameters, pattern, pairs = inlets
    full = {k.name: np.nan for k in schema.PARAMETERS} | dict(params)
    design = DamperDesigns(
        params={k: np.array([float(v)]) for k, v in full.items()},
        inlet_positions=positions[None, :], inlet_diameters=diameters[None, :],
        outlet_diameters=np.asarray(outlets[0], dtype=float)[None, :],
        shim_thicknesses=np.asarray(stack[0], dtype=float)[None, :], info={}, pattern_pairs=pairs,
        outlet_groups=outlets[1], shim_symbols=tuple(stack[1]), name=str(data.get("name") or "design"))
    with np.errstate(invalid="ignore"):
        found = geometry_problems(design)
    for problem in found:
        if problem.severity == "error" and "nan" not in str(problem).lower():
            reading.problems.add(problem, reading.doc)


def _ranges(reading: _Reading, params: dict) -> None:
    """Allowed (error) and usual (warning) ranges of each scalar, with the direction that fixes it."""
    for name, value in params.items():
        key = schema.BY_NAME[name]
        keys = ("parameters", name)
        line = reading.doc.line(*keys)
        lo, hi = key.allowed
        if value == np.inf and key.may_be_infinite:
            continue
        if not np.isfinite(value):
            reading.problems.error(keys, value, f"must be a finite number in {key.unit}", line)
            continue
        too_low = value < lo or (key.low_open and value == lo)
        too_high = value > hi or (key.high_open and value == hi and hi != np.inf)
        if too_low or too_high:
            edge = "at least" if too_low else "at most"
            bound = lo if too_low else hi
            strict = (key.low_open if too_low else key.high_open)
            rule = f"must be {'above' if too_low and strict else 'below' if strict else edge} {bound:g} {key.unit}"
            reading.problems.error(keys, value, f"{rule} (allowed {key.allowed_text()} {key.unit}): "
                                   f"{'raise' if too_low else 'lower'} it{_unit_hint(key, value)}", line)
        elif key.usual is not None and not key.usual[0] <= value <= key.usual[1]:
            direction = "low" if value < key.usual[0] else "high"
            reading.problems.warning(keys, value, f"= {value:g} {key.unit} is unusually {direction} for "
                                     f"{key.description} (usual {key.usual[0]:g} .. {key.usual[1]:g} "
                                     f"{key.unit}){_unit_hint(key, value)}", line)


def _unit_hint(key, value: float) -> str:
    """"; did you mean 0.6 mm?" where a factor of 1000 puts the value in its usual range."""
    if key.usual is None or not np.isfinite(value):
        return ""
    for factor, note in ((1e-3, "a value in milli-units (mm, mPa s) written without its unit"),
                         (1e3, "a value in kilo-units (kPa, kN) written without its unit"),
                         (1e6, "a value in MPa written without its unit")):
        if key.usual[0] <= value * factor <= key.usual[1]:
            return f"; {value:g} x {factor:g} = {value * factor:g} {key.unit} would be usual: {note}? " \
                   f"Write the unit beside the value (e.g. '{value:g} {_unit_for(key.unit, factor)}')"
    return ""


def _unit_for(si_unit: str, factor: float) -> str:
    prefix = {1e-3: "m", 1e3: "k", 1e6: "M"}[factor]
    if si_unit == "m" and factor == 1e-3:
        return "mm"
    return f"{prefix}{si_unit}" if si_unit in ("Pa", "N", "Pa s") else f"{si_unit} x {factor:g}"


# --- loading, with a cache per file version ------------------------------------------------------
@functools.lru_cache(maxsize=32)
def _read_cached(path: str, mtime_ns: int, size: int, chain: tuple):
    return read_design_file(path, _chain=chain)


def load_design(path: str | Path) -> DamperDesigns:
    """A single design (batch of one) from a design file (:mod:`workbench.damper.design_schema`).

    Parameters
    ----------
    path : str or Path
        Design file [-]: every value with its unit (any unit of the right dimension) and provenance,
        or ``extends:`` a design whose values it inherits.

    Returns
    -------
    DamperDesigns
        A batch of one design [SI].

    Raises
    ------
    InputError
        :class:`~workbench.errors.FileProblems` listing every error of the file (key path, value,
        line, what is allowed); warnings (unusual values) are issued as :class:`DesignWarning`.
    """
    return load_design_in_chain(path, ())


def load_design_in_chain(path: str | Path, chain: tuple) -> DamperDesigns:
    """:func:`load_design` for a file another file ``extends:``.

    Parameters
    ----------
    path : str or Path
        Design file [-].
    chain : tuple of Path
        The files already being read, resolved [-]: a circle of ``extends:`` is refused.

    Returns
    -------
    DamperDesigns
        A batch of one design [SI].
    """
    import os
    import warnings

    path = Path(path)
    try:
        st = os.stat(path)
        stamp = (st.st_mtime_ns, st.st_size)
    except OSError:
        stamp = (0, 0)
    design, problems = _read_cached(str(path), *stamp, tuple(chain))
    problems.raise_errors()
    for w in problems.warnings:
        warnings.warn(str(w), DesignWarning, stacklevel=2)
    return design


class DesignWarning(UserWarning):
    """A design value that is unusual (outside its usual range) but can be simulated."""

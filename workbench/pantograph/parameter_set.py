"""The pantograph's parameters as data: named values with units and provenance, read from YAML.

One installation file per pantograph (``parameters/dsa_representative.yaml`` is the shipped
default); its keys, units and ranges are those of :mod:`workbench.pantograph.installation_schema`,
which also states the rule for numbers (a bare number is in the key's file unit: degrees for angles).
Values are stored in SI (angles in radians). :meth:`PantographParameters.replace` overrides named
values (stored units, or a value with its unit) and refuses unknown names with the closest valid
ones suggested.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import types
from collections.abc import Mapping
from pathlib import Path

import pandas as pd

from workbench import units
from workbench.errors import InputError, Problems, closest_names, unknown_name_message
from workbench.pantograph.installation_schema import (
    ENTRY_KEYS,
    FILE_MARK,
    SCHEMA,
    TOP_LEVEL_KEYS,
    InstallationProblem,
)
from workbench.yamlfile import load_yaml

PARAMETER_DIR = Path(__file__).parent / "parameters"
DEFAULT_FILE = PARAMETER_DIR / "dsa_representative.yaml"


@dataclasses.dataclass(frozen=True)
class ParameterInfo:
    """Where a value comes from: ``unit`` is the unit it is shown in (the file's, where it set one),
    ``si_unit`` the unit it is stored in."""

    name: str
    unit: str
    provenance: str
    description: str = ""
    si_unit: str = ""


def _unpickle_parameters(values: dict, info: dict, name: str, source: str, file: str = "") -> PantographParameters:
    return PantographParameters(values=types.MappingProxyType(values), info=types.MappingProxyType(info), name=name,
                                source=source, file=file)


@dataclasses.dataclass(frozen=True)
class PantographParameters:
    """Scalar pantograph parameters (SI; angles in rad). Read with :func:`load_parameters`.

    Values are attributes (``p.lower_arm_length``); ``p.info[name]`` holds unit and provenance.
    """

    values: Mapping[str, float]
    info: Mapping[str, ParameterInfo]
    name: str = "pantograph"
    source: str = ""
    file: str = ""  # the installation file read ("" when built in Python)

    def __getattr__(self, item):
        values = object.__getattribute__(self, "values")
        if item in values:
            return values[item]
        raise AttributeError(item)

    def names(self) -> list[str]:
        return list(self.values)

    def __reduce__(self):
        # the read-only mappings do not pickle: a copy goes as plain dicts (report figures are
        # built in worker processes from results that hold a parameter set)
        return (_unpickle_parameters, (dict(self.values), dict(self.info), self.name, self.source, self.file))

    def replace(self, **overrides) -> PantographParameters:
        """The same parameters with some values replaced: a number is in the stored unit (SI; angles
        in rad), a value with its unit (``"75.4 deg"``, ``{value: 75.4, unit: deg}``) is converted."""
        values = dict(self.values)
        info = dict(self.info)
        for key, value in overrides.items():
            if key not in values:
                raise InputError(unknown_name_message("pantograph parameter", key, values))
            si_unit = SCHEMA[key].si_unit if key in SCHEMA else info[key].unit
            values[key] = units.to_si(value, si_unit, key=f"pantograph parameter {key!r}")
            old = info[key]
            info[key] = dataclasses.replace(old, provenance="user")
        return dataclasses.replace(self, values=types.MappingProxyType(values),
                                   info=types.MappingProxyType(info)).validate()

    def validate(self) -> PantographParameters:
        """Raise :class:`InputError` naming the parameter and value on non-physical input (the ranges
        and cross-key rules of :mod:`workbench.pantograph.installation_schema`)."""
        problems = value_problems(self.values)
        if problems:
            p = problems[0]
            raise InputError(f"pantograph parameter {p.key.removeprefix('parameters.')!r}: {p.expected}, "
                             f"got {p.value!r}")
        return self

    def table(self) -> pd.DataFrame:
        """One row per parameter: name, value (in the file's unit), unit, provenance, description."""
        rows = []
        for name, value in self.values.items():
            i = self.info[name]
            rows.append({"name": name, "value": shown_value(value, i), "unit": i.unit, "provenance": i.provenance,
                         "description": i.description})
        return pd.DataFrame(rows)


def shown_value(value_si: float, info: ParameterInfo) -> float:
    """A stored value in the unit it is shown in (``info.unit``)."""
    si = info.si_unit or (SCHEMA[info.name].si_unit if info.name in SCHEMA else info.unit)
    if info.unit == si:
        return value_si
    if info.unit == "deg" and si == "rad":
        return math.degrees(value_si)
    return float(units.from_si(value_si, si, info.unit))


def load_parameters(path: str | Path | None = None, **overrides) -> PantographParameters:
    """Read a parameter file (default: the representative DSA-type pantograph) and apply overrides."""
    path = Path(path) if path is not None else DEFAULT_FILE
    if not path.exists():
        raise InputError(f"pantograph parameter file not found: {path}")
    params = _read(path.resolve(), path.stat().st_mtime_ns)
    return params.replace(**overrides) if overrides else params


@functools.lru_cache(maxsize=16)
def _read(path: Path, mtime_ns: int) -> PantographParameters:
    """Parse and validate an installation file (cached per file version: the result is immutable in use).
    Every error of the file is in the one :class:`~workbench.errors.FileProblems` raised."""
    params, problems = read_parameter_file(path)
    problems.raise_errors()
    return params


def read_parameter_file(path: str | Path) -> tuple[PantographParameters | None, Problems]:
    """The parameter set of an installation file and ALL its problems (read with
    :func:`workbench.yamlfile.load_yaml`: strict, duplicate keys refused, the line of every key).

    Returns ``(None, problems)`` when an error leaves the set undefined. The frame's geometry is
    not checked here (:func:`workbench.pantograph.installation.read_installation_file` does).
    """
    path = Path(path)
    problems = Problems(path)
    try:
        doc = load_yaml(path, "installation file")
    except InputError as exc:
        problems.error("", None, str(exc).removeprefix(f"{path}: "))
        return None, problems
    lines = {".".join(str(k) for k in key): line for key, line in doc.lines.items()}
    params, found = parse_installation(doc.data, lines, default_name=path.stem)
    add_problems(problems, found)
    if params is not None:
        params = dataclasses.replace(params, file=str(path))
    return (None if problems.errors else params), problems


def add_problems(problems: Problems, found) -> None:
    """Record :class:`InstallationProblem` items in a :class:`~workbench.errors.Problems` collector."""
    for p in found:
        record = problems.error if p.severity == "error" else problems.warning
        record(p.key, p.value, p.expected, p.line)


def _entry(name: str, raw, line) -> tuple[float | None, str | None, str | None, str, list[InstallationProblem]]:
    """(SI value, unit shown, provenance, description, problems) of one ``parameters.<name>`` entry."""
    spec, key = SCHEMA[name], f"parameters.{name}"
    problems = []
    provenance = description = None
    value, unit = raw, None
    if raw is None or (isinstance(raw, Mapping) and "value" in raw and raw["value"] is None):
        return None, None, None, "", [InstallationProblem(key, None, f"fill in a value: {spec.description} "
                                                          f"[{spec.unit}, {spec.range_text()}]", line)]
    if isinstance(raw, Mapping):
        extra = sorted(set(raw) - set(ENTRY_KEYS))
        for e in extra:
            hint = closest_names(str(e), ENTRY_KEYS)
            mean = f" (did you mean {hint[0]!r}?)" if hint else ""
            problems.append(InstallationProblem(f"{key}.{e}", raw[e], "unknown entry key; an entry holds "
                                                f"{', '.join(ENTRY_KEYS)}{mean}", line))
        if "value" not in raw:
            problems.append(InstallationProblem(f"{key}.value", None, f"a value in {spec.unit} (or with its unit)",
                                                line))
            return None, None, None, "", problems
        value, unit = raw["value"], raw.get("unit")
        provenance, description = raw.get("provenance"), raw.get("description")
        if unit is not None and not isinstance(unit, str):
            problems.append(InstallationProblem(f"{key}.unit", unit, f"a unit such as {spec.unit!r}", line))
            return None, None, None, "", problems
    try:
        number, written = units.split(value, unit if unit is not None else spec.unit, key)
        si = units.to_si(number, spec.si_unit, unit=written, key=key)
    except InputError as exc:
        text = str(exc).removeprefix(f"{key}: ")
        problems.append(InstallationProblem(key, raw if not isinstance(raw, Mapping) else value,
                                            f"{text}; the range is {spec.range_text()}", line))
        return None, None, None, "", problems
    if not spec.in_range(si):
        problems.append(InstallationProblem(key, value, f"must be {spec.range_text()}{_direction(spec, si)}", line))
    elif spec.typical is not None and not spec.typical[0] <= si <= spec.typical[1]:
        lo, hi = (spec.to_file_unit(v) for v in spec.typical)
        side = "below" if si < spec.typical[0] else "above"
        fix = "a larger" if side == "below" else "a smaller"
        problems.append(InstallationProblem(key, value, f"{side} the typical {lo:g} .. {hi:g} {spec.unit} of a "
                                            f"pantograph: {fix} value is usual; check the value and its unit "
                                            f"(a bare number is in {spec.unit})", line, "warning"))
    if provenance is None or not str(provenance).strip():
        problems.append(InstallationProblem(f"{key}.provenance", None, "say where the value comes from "
                                            "(published: / derived: / assumed: / measured: ...)", line, "warning"))
        provenance = "not stated"
    return si, written or spec.unit, str(provenance), str(description or spec.description), problems


def parse_installation(data, lines: Mapping[str, int] | None = None, *,
                       default_name: str = "pantograph") -> tuple[PantographParameters | None, list]:
    """The parameter set of an installation file's content and ALL its problems, in one pass.

    Parameters
    ----------
    data : the file's YAML content (a mapping)
    lines : {key path: line} (dotted paths, as ``parameters.lower_arm_length``) to put line numbers on the problems
    default_name : the name when the file gives none

    Returns
    -------
    (PantographParameters or None, list of InstallationProblem)
        None when an error leaves a value undefined; the problems in file order (missing keys last).
    """
    lines = lines or {}
    if not isinstance(data, Mapping) or not isinstance(data.get("parameters"), Mapping):
        got = None if not isinstance(data, Mapping) else data.get("parameters")
        return None, [InstallationProblem("parameters", got, "an installation file holds a 'parameters' mapping of "
                                          "named values", 1)]
    problems = [InstallationProblem(f"{k}", data[k], "unknown top-level key" + _hint(k, TOP_LEVEL_KEYS),
                                    lines.get(str(k))) for k in data if k not in TOP_LEVEL_KEYS]
    if data.get("file", FILE_MARK) != FILE_MARK:
        problems.append(InstallationProblem("file", data["file"], f"{FILE_MARK!r} (what `workbench validate` "
                                            "reads the file as)", lines.get("file")))
    values, info = {}, {}
    for name, raw in data["parameters"].items():
        line = lines.get(f"parameters.{name}")
        if name not in SCHEMA:
            problems.append(InstallationProblem(f"parameters.{name}", raw, "unknown key" + _hint(name, SCHEMA), line))
            continue
        si, unit, provenance, description, found = _entry(name, raw, line)
        problems += found
        if si is not None:
            values[name] = si
            info[name] = ParameterInfo(name, unit, provenance, description, SCHEMA[name].si_unit)
    for spec in SCHEMA.values():
        if spec.key in data["parameters"]:
            continue
        if spec.required:
            problems.append(InstallationProblem(f"parameters.{spec.key}", None, f"required: {spec.description} "
                                                f"[{spec.unit}, {spec.range_text()}]", lines.get("parameters")))
        elif not math.isnan(spec.default):
            values[spec.key] = spec.default_si()
            info[spec.key] = ParameterInfo(spec.key, spec.unit, f"default: {spec.default_provenance}",
                                           spec.description, spec.si_unit)
    if any(p.severity == "error" for p in problems):
        return None, problems
    problems += [dataclasses.replace(p, line=lines.get(p.key)) for p in value_problems(values, cross_only=True)]
    if any(p.severity == "error" for p in problems):
        return None, problems
    params = PantographParameters(values=types.MappingProxyType(values), info=types.MappingProxyType(info),
                                  name=str(data.get("name", default_name)), source=str(data.get("source", "")))
    return params, problems


def _direction(spec, si: float) -> str:
    """Which way a value outside its range must move: "; raise it" / "; lower it"."""
    if not math.isfinite(si):
        return "; write a finite number"
    below = si < spec.low or (spec.low_open and si == spec.low)
    return f"; raise it above {spec.to_file_unit(spec.low):g}" if below else \
        f"; lower it below {spec.to_file_unit(spec.high):g}"


def _hint(name, valid) -> str:
    hints = closest_names(str(name), valid)
    return f"; did you mean {', '.join(repr(h) for h in hints)}?" if hints else ""


def value_problems(v: Mapping[str, float], *, cross_only: bool = False) -> list[InstallationProblem]:
    """Values outside their range and the rules across keys (errors), for stored (SI) values."""
    out = []
    if not cross_only:
        for name, value in v.items():
            spec = SCHEMA.get(name)
            if spec is not None and not spec.in_range(value):
                out.append(InstallationProblem(f"parameters.{name}", spec.to_file_unit(value),
                                               f"must be {spec.range_text()}{_direction(spec, value)}"))
            elif not math.isfinite(value):
                out.append(InstallationProblem(f"parameters.{name}", value, "must be finite"))
    rules = (
        ("working_height", v.get("working_height", 0) < v.get("max_extension_height", math.inf),
         f"must be below max_extension_height = {v.get('max_extension_height')!r} m: lower working_height or "
         "raise max_extension_height"),
        ("catenary_dropper_variation",
         v.get("catenary_span_variation", 0) + v.get("catenary_dropper_variation", 0) < 1,
         "catenary_span_variation + catenary_dropper_variation must be < 1 (the stiffness stays > 0): lower "
         "one or both"),
        ("raising_speed_span_high", v.get("raising_speed_span_low", 0) < v.get("raising_speed_span_high", 1),
         f"must be above raising_speed_span_low = {v.get('raising_speed_span_low')!r}: raise "
         "raising_speed_span_high or lower raising_speed_span_low"),
        ("damper_housed_margin", v.get("damper_housed_margin", 0) < v.get("damper_stroke", math.inf) / 2,
         f"must be below damper_stroke / 2 = {v.get('damper_stroke', math.nan) / 2!r} m: lower the margin or "
         "lengthen damper_stroke"),
    )
    out += [InstallationProblem(f"parameters.{k}", v.get(k), text) for k, ok, text in rules if not ok]
    return out


def as_parameters(params: PantographParameters | Mapping | None) -> PantographParameters:
    """``None`` -> the default set; a mapping -> the default set with those overrides."""
    if params is None:
        return load_parameters()
    if isinstance(params, PantographParameters):
        return params
    if isinstance(params, Mapping):
        return load_parameters(**params)
    raise InputError("params must be PantographParameters, a mapping of overrides or None, "
                     f"got {type(params).__name__}")

"""The pantograph's parameters as data: named values with units and provenance, read from YAML.

One file per source (``parameters/dsa_representative.yaml``); every entry is
``{value, unit, provenance, description}``. Angles given in ``deg`` are stored in radians.
:meth:`PantographParameters.replace` overrides named values and refuses unknown names with the
closest valid ones suggested.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import types
from collections.abc import Mapping
from pathlib import Path

import pandas as pd
import yaml

from workbench.errors import InputError, unknown_name_message

PARAMETER_DIR = Path(__file__).parent / "parameters"
DEFAULT_FILE = PARAMETER_DIR / "dsa_representative.yaml"

# values that must be > 0, >= 0, or in [0, 1)
_POSITIVE = ("lower_arm_length", "upper_arm_length", "max_extension_height", "working_height",
             "lower_arm_mass", "upper_arm_mass", "head_mass", "damper_crank_radius", "damper_stroke",
             "static_contact_force", "bellows_set_pressure", "bellows_dead_volume", "bellows_effective_area",
             "raising_throttle_conductance", "lowering_throttle_conductance", "polytropic_exponent",
             "atmospheric_pressure", "air_gas_constant", "air_temperature", "air_reference_density",
             "air_reference_temperature", "buffer_stiffness",
             "head_stiffness", "catenary_stiffness", "buffer_damping_ramp", "span_length", "dropper_spacing",
             "op_head_mass",
             "op_upper_frame_mass", "op_upper_frame_stiffness", "op_lower_frame_mass",
             "clearance_distance", "clear_time_requirement", "settle_band", "impact_window", "gravity")
_NONNEGATIVE = ("elbow_mass", "buffer_damping", "contact_wire_impedance", "op_head_damping",
                "op_upper_frame_damping", "op_lower_frame_stiffness", "damper_housed_margin",
                "catenary_dropper_variation", "quick_exhaust_conductance", "throttle_critical_ratio")
_RATIOS = ("lower_arm_cg_ratio", "upper_arm_cg_ratio")


@dataclasses.dataclass(frozen=True)
class ParameterInfo:
    name: str
    unit: str
    provenance: str
    description: str = ""


def _unpickle_parameters(values: dict, info: dict, name: str, source: str) -> PantographParameters:
    return PantographParameters(values=types.MappingProxyType(values), info=types.MappingProxyType(info), name=name,
                                source=source)


@dataclasses.dataclass(frozen=True)
class PantographParameters:
    """Scalar pantograph parameters (SI; angles in rad). Read with :func:`load_parameters`.

    Values are attributes (``p.lower_arm_length``); ``p.info[name]`` holds unit and provenance.
    """

    values: Mapping[str, float]
    info: Mapping[str, ParameterInfo]
    name: str = "pantograph"
    source: str = ""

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
        return (_unpickle_parameters, (dict(self.values), dict(self.info), self.name, self.source))

    def replace(self, **overrides) -> PantographParameters:
        """The same parameters with some values replaced (SI units; angles in rad)."""
        values = dict(self.values)
        info = dict(self.info)
        for key, value in overrides.items():
            if key not in values:
                raise InputError(unknown_name_message("pantograph parameter", key, values))
            try:
                values[key] = float(value)
            except (TypeError, ValueError):
                raise InputError(f"pantograph parameter {key!r} must be a number, got {value!r}") from None
            old = info[key]
            info[key] = dataclasses.replace(old, provenance="user")
        return dataclasses.replace(self, values=types.MappingProxyType(values),
                                   info=types.MappingProxyType(info)).validate()

    def validate(self) -> PantographParameters:
        """Raise :class:`InputError` naming the parameter and value on non-physical input."""
        v = self.values
        for name, value in v.items():
            if not math.isfinite(value):
                raise InputError(f"pantograph parameter {name!r} must be finite, got {value!r}")
        for name in _POSITIVE:
            if name in v and not v[name] > 0:
                raise InputError(f"pantograph parameter {name!r} must be > 0, got {v[name]!r} {self.info[name].unit}")
        for name in _NONNEGATIVE:
            if name in v and not v[name] >= 0:
                raise InputError(f"pantograph parameter {name!r} must be >= 0, got {v[name]!r} {self.info[name].unit}")
        for name in _RATIOS:
            if name in v and not 0 <= v[name] <= 1:
                raise InputError(f"pantograph parameter {name!r} must be in [0, 1], got {v[name]!r}")
        if not 0 <= v["catenary_span_variation"] + v["catenary_dropper_variation"] < 1:
            raise InputError(
                "pantograph parameters 'catenary_span_variation' + 'catenary_dropper_variation' must be in [0, 1) "
                f"(stiffness stays > 0), got {v['catenary_span_variation']!r} + {v['catenary_dropper_variation']!r}")
        if not v["working_height"] < v["max_extension_height"]:
            raise InputError("pantograph parameter 'working_height' must be below 'max_extension_height' = "
                             f"{v['max_extension_height']!r} m, got {v['working_height']!r} m")
        for name in ("housed_lower_arm_angle", "housed_upper_arm_angle"):
            if not 0 < v[name] < math.pi / 2:
                raise InputError(f"pantograph parameter {name!r} must be in (0, 90) deg, "
                                 f"got {math.degrees(v[name])!r} deg")
        return self

    def table(self) -> pd.DataFrame:
        """One row per parameter: name, value (in the file's unit), unit, provenance, description."""
        rows = []
        for name, value in self.values.items():
            i = self.info[name]
            shown = math.degrees(value) if i.unit == "deg" else value
            rows.append({"name": name, "value": shown, "unit": i.unit, "provenance": i.provenance,
                         "description": i.description})
        return pd.DataFrame(rows)


def load_parameters(path: str | Path | None = None, **overrides) -> PantographParameters:
    """Read a parameter file (default: the representative DSA-type pantograph) and apply overrides."""
    path = Path(path) if path is not None else DEFAULT_FILE
    if not path.exists():
        raise InputError(f"pantograph parameter file not found: {path}")
    params = _read(path.resolve(), path.stat().st_mtime_ns)
    return params.replace(**overrides) if overrides else params


@functools.lru_cache(maxsize=16)
def _read(path: Path, mtime_ns: int) -> PantographParameters:
    """Parse and validate a parameter file (cached per file version: the result is immutable in use)."""
    if not path.exists():
        raise InputError(f"pantograph parameter file not found: {path}")
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    if not isinstance(data, dict) or not isinstance(data.get("parameters"), dict):
        raise InputError(f"{path}: a pantograph parameter file needs a 'parameters' mapping")
    values, info = {}, {}
    for name, entry in data["parameters"].items():
        missing = {"value", "unit", "provenance"} - set(entry)
        if missing:
            raise InputError(f"{path}: parameter {name!r} lacks {sorted(missing)}")
        value = float(entry["value"])
        if entry["unit"] == "deg":
            value = math.radians(value)
        values[name] = value
        info[name] = ParameterInfo(name, str(entry["unit"]), str(entry["provenance"]),
                                   str(entry.get("description", "")))
    missing = (set(_POSITIVE) | set(_NONNEGATIVE) | set(_RATIOS)) - set(values)
    if missing:
        raise InputError(f"{path}: missing pantograph parameters {sorted(missing)}")
    return PantographParameters(values=types.MappingProxyType(values), info=types.MappingProxyType(info),
                                name=str(data.get("name", path.stem)), source=str(data.get("source", ""))).validate()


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

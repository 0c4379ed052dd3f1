"""Catenary parameter sets: typed values with units and provenance, read from YAML data files.

A parameter set is data (``workbench/catenary/parameters/*.yaml``, one file per source). Every
leaf value is written as ``{value: ..., unit: ..., mark: ..., note: ...}`` where ``mark`` is the
confidence mark of ``docs/en50318-reference.md``:

* ``[2]`` seen in two independent secondary sources that agree;
* ``[1]`` one secondary source;
* ``[?]`` not verified anywhere: an assumption of this workbench, with its reason in ``note``.

:func:`load_parameter_set` returns a :class:`ParameterSet` holding a typed
:class:`CatenaryParameters`, the reference pantograph's values, the acceptance ranges (if any),
the analysis settings and a provenance table for reports. Unknown keys are refused with the
closest valid names suggested.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from workbench.errors import InputError, closest_names

__all__ = [
    "WireParameters",
    "CatenaryParameters",
    "ParameterSet",
    "load_parameter_set",
    "parameter_set_names",
    "parabolic_presag",
]

PARAMETER_DIR = Path(__file__).with_name("parameters")


@dataclass(frozen=True)
class WireParameters:
    """A tensioned wire (contact or messenger).

    Attributes
    ----------
    tension_N : float
        Axial tension [N].
    mass_per_length_kg_per_m : float
        Mass per unit length [kg/m].
    bending_stiffness_N_m2 : float
        Flexural rigidity EI [N m^2].
    """

    tension_N: float
    mass_per_length_kg_per_m: float
    bending_stiffness_N_m2: float

    @property
    def wave_speed_m_per_s(self) -> float:
        """Transverse wave speed of the wire as a string, ``sqrt(T/m)`` [m/s]."""
        return float(np.sqrt(self.tension_N / self.mass_per_length_kg_per_m))


@dataclass(frozen=True)
class CatenaryParameters:
    """A simple (no stitch wire) catenary of equal spans, vertical plane.

    Attributes
    ----------
    name : str
        Short name of the parameter set.
    n_spans : int
        Number of spans [-]; the wires are pinned at the first and last supports.
    span_length_m : float
        Distance between supports [m].
    dropper_positions_m : tuple of float
        Dropper positions in a span, from its left support [m].
    presag_at_droppers_m : tuple of float
        Designed contact-wire pre-sag at each dropper, below the support height [m].
    encumbrance_m : float
        Messenger-wire height above the contact wire at a support [m].
    contact_wire_height_m : float
        Designed contact-wire height at the supports [m] (a datum: no effect on dynamics).
    contact_wire, messenger_wire : WireParameters
        The two wires.
    dropper_stiffness_N_per_m : float or None
        Axial stiffness of every dropper [N/m]; or ``None`` to use
        ``dropper_axial_rigidity_N / length`` with the length from the static design.
    dropper_axial_rigidity_N : float or None
        Dropper EA [N], used when ``dropper_stiffness_N_per_m`` is ``None``.
    dropper_mass_per_length_kg_per_m : float
        Dropper wire mass [kg/m]; half of each dropper is lumped at each clamp.
    dropper_clamp_mass_contact_kg, dropper_clamp_mass_messenger_kg : float
        Clamp masses at the contact and messenger wire [kg].
    dropper_slack : bool
        ``True``: droppers carry no compression (bilinear); ``False``: linear springs.
    messenger_support_stiffness_N_per_m : float
        Vertical stiffness of a messenger-wire support [N/m].
    steady_arm_stiffness_N_per_m : float
        Vertical stiffness of a steady (registration) arm at the contact wire [N/m].
    steady_arm_mass_kg : float
        Mass of a steady arm lumped at the contact wire [kg].
    rayleigh_alpha_per_s, rayleigh_beta_s : float
        Structural damping ``C = alpha M + beta K`` [1/s], [s].
    gravity_m_per_s2 : float
        Acceleration of gravity [m/s^2].
    steady_arms_hold_design_height : bool
        Static design: ``False`` (default) — the steady arms carry no static vertical force and the
        contact wire hangs freely between the droppers either side of a support; ``True`` — they
        hold it at the designed height there.
    """

    name: str
    n_spans: int
    span_length_m: float
    dropper_positions_m: tuple
    presag_at_droppers_m: tuple
    encumbrance_m: float
    contact_wire_height_m: float
    contact_wire: WireParameters
    messenger_wire: WireParameters
    dropper_stiffness_N_per_m: float | None
    dropper_axial_rigidity_N: float | None
    dropper_mass_per_length_kg_per_m: float
    dropper_clamp_mass_contact_kg: float
    dropper_clamp_mass_messenger_kg: float
    dropper_slack: bool
    messenger_support_stiffness_N_per_m: float
    steady_arm_stiffness_N_per_m: float
    steady_arm_mass_kg: float
    rayleigh_alpha_per_s: float
    rayleigh_beta_s: float
    gravity_m_per_s2: float = 9.81
    steady_arms_hold_design_height: bool = False

    def __post_init__(self):
        _check_positive(self, "n_spans", "span_length_m", "encumbrance_m")
        d = np.asarray(self.dropper_positions_m, dtype=float)
        if d.ndim != 1 or d.size == 0:
            raise InputError(f"`dropper_positions_m` must be a non-empty list, got {self.dropper_positions_m!r}")
        if np.any(np.diff(d) <= 0) or d[0] <= 0 or d[-1] >= self.span_length_m:
            raise InputError(
                "`dropper_positions_m` must increase strictly inside (0, span_length_m), "
                f"got {self.dropper_positions_m!r} with span_length_m={self.span_length_m}"
            )
        if len(self.presag_at_droppers_m) != d.size:
            raise InputError(
                f"`presag_at_droppers_m` needs one value per dropper ({d.size}), "
                f"got {len(self.presag_at_droppers_m)}: {self.presag_at_droppers_m!r}"
            )
        if (self.dropper_stiffness_N_per_m is None) == (self.dropper_axial_rigidity_N is None):
            raise InputError(
                "give exactly one of `dropper_stiffness_N_per_m` and `dropper_axial_rigidity_N`, got "
                f"({self.dropper_stiffness_N_per_m=}, {self.dropper_axial_rigidity_N=})"
            )
        for w in ("contact_wire", "messenger_wire"):
            wire = getattr(self, w)
            for f in dataclasses.fields(wire):
                if not getattr(wire, f.name) > 0:
                    raise InputError(f"`{w}.{f.name}` must be > 0, got {getattr(wire, f.name)!r}")
        for name in (
            "dropper_mass_per_length_kg_per_m",
            "dropper_clamp_mass_contact_kg",
            "dropper_clamp_mass_messenger_kg",
            "messenger_support_stiffness_N_per_m",
            "steady_arm_stiffness_N_per_m",
            "steady_arm_mass_kg",
            "rayleigh_alpha_per_s",
            "rayleigh_beta_s",
        ):
            if getattr(self, name) < 0:
                raise InputError(f"`{name}` must be >= 0, got {getattr(self, name)!r}")

    @property
    def length_m(self) -> float:
        """Total length of the modelled section [m]."""
        return self.n_spans * self.span_length_m

    def replace(self, **changes) -> "CatenaryParameters":
        """A copy with some fields changed (unknown names are refused)."""
        valid = {f.name for f in dataclasses.fields(self)}
        for key in changes:
            if key not in valid:
                hints = closest_names(key, valid)
                hint = f"; did you mean {', '.join(map(repr, hints))}?" if hints else ""
                raise InputError(f"unknown catenary parameter {key!r}{hint}")
        return dataclasses.replace(self, **changes)


def _check_positive(obj, *names):
    for name in names:
        if not getattr(obj, name) > 0:
            raise InputError(f"`{name}` must be > 0, got {getattr(obj, name)!r}")


def parabolic_presag(dropper_positions_m, mid_span_presag_m: float) -> tuple:
    """Parabolic pre-sag, zero at the first and last droppers, largest half-way between them.

    Parameters
    ----------
    dropper_positions_m : array_like
        Dropper positions in the span [m].
    mid_span_presag_m : float
        Pre-sag half-way between the first and last droppers [m].

    Returns
    -------
    tuple of float
        Pre-sag at each dropper [m].

    Notes
    -----
    ``p(x) = 4 p_mid (x - x_1)(x_n - x) / (x_n - x_1)^2``. The 2015 benchmark's listed pre-sags
    (0/24/41/52/55 mm) follow this shape to 1 mm, which is why it is used for the EN 50318 case
    whose pre-sag shape is not in hand.
    """
    x = np.asarray(dropper_positions_m, dtype=float)
    x1, xn = x[0], x[-1]
    return tuple(float(v) for v in 4.0 * mid_span_presag_m * (x - x1) * (xn - x) / (xn - x1) ** 2)


# --------------------------------------------------------------------------------------------
# YAML parameter sets


@dataclass(frozen=True)
class ParameterSet:
    """A parameter set read from a YAML file.

    Attributes
    ----------
    name : str
        File stem (``en50318``, ``benchmark2015``).
    title : str
        Human-readable title.
    catenary : CatenaryParameters
        Typed catenary parameters.
    pantograph : dict
        Reference pantograph values: ``masses_kg``, ``stiffnesses_N_per_m``,
        ``dampings_N_s_per_m`` (head first), ``uplift`` (a law name or a force in N),
        ``uplift_on`` (``"lowest"`` or ``"head"``).
    acceptance : pandas.DataFrame or None
        Acceptance ranges: index = quantity, columns ``(speed, "low"/"high")``.
    analysis : dict
        ``central_spans``, ``filter_cutoff_Hz``, ``filter_order``.
    speeds_kmh : tuple of float
        The speeds of the reference runs [km/h].
    provenance : pandas.DataFrame
        One row per value: key, value, unit, mark, note.
    sources : dict
        Citations for the marks.
    """

    name: str
    title: str
    catenary: CatenaryParameters
    pantograph: dict
    acceptance: pd.DataFrame | None
    analysis: dict
    speeds_kmh: tuple
    provenance: pd.DataFrame
    sources: dict = field(default_factory=dict)


_CATENARY_KEYS = {
    "n_spans",
    "span_length_m",
    "dropper_positions_m",
    "presag_at_droppers_m",
    "presag_mid_span_m",
    "encumbrance_m",
    "contact_wire_height_m",
    "contact_wire",
    "messenger_wire",
    "dropper_stiffness_N_per_m",
    "dropper_axial_rigidity_N",
    "dropper_mass_per_length_kg_per_m",
    "dropper_clamp_mass_contact_kg",
    "dropper_clamp_mass_messenger_kg",
    "dropper_slack",
    "messenger_support_stiffness_N_per_m",
    "steady_arm_stiffness_N_per_m",
    "steady_arm_mass_kg",
    "rayleigh_alpha_per_s",
    "rayleigh_beta_s",
    "gravity_m_per_s2",
    "steady_arms_hold_design_height",
}
_WIRE_KEYS = {"tension_N", "mass_per_length_kg_per_m", "bending_stiffness_N_m2"}
_PANTOGRAPH_KEYS = {"masses_kg", "stiffnesses_N_per_m", "dampings_N_s_per_m", "uplift", "uplift_on"}
_ANALYSIS_KEYS = {"central_spans", "filter_cutoff_Hz", "filter_order"}
_LEAF_KEYS = {"value", "unit", "mark", "note"}
_MARKS = {"[2]", "[1]", "[?]"}
_TOP_KEYS = {"title", "sources", "catenary", "pantograph", "acceptance", "analysis", "speeds_kmh"}


def parameter_set_names() -> list[str]:
    """Names of the parameter sets shipped with the workbench."""
    return sorted(p.stem for p in PARAMETER_DIR.glob("*.yaml"))


def _refuse_unknown(keys, valid, where: str, path: Path):
    for key in keys:
        if key not in valid:
            hints = closest_names(str(key), sorted(valid))
            hint = f"; did you mean {', '.join(map(repr, hints))}?" if hints else ""
            raise InputError(f"{path}: {where}: unknown key {key!r}{hint} Valid keys: {', '.join(sorted(valid))}")


def _leaf(entry, key_path: str, path: Path, rows: list):
    if not isinstance(entry, dict) or "value" not in entry:
        raise InputError(f"{path}: {key_path}: expected a mapping with 'value', 'unit', 'mark', got {entry!r}")
    _refuse_unknown(entry, _LEAF_KEYS, key_path, path)
    mark = entry.get("mark")
    if mark not in _MARKS:
        raise InputError(f"{path}: {key_path}: 'mark' must be one of {sorted(_MARKS)}, got {mark!r}")
    rows.append(
        {
            "key": key_path,
            "value": entry["value"],
            "unit": entry.get("unit", ""),
            "mark": mark,
            "note": entry.get("note", ""),
        }
    )
    return entry["value"]


def load_parameter_set(name_or_path: str | Path) -> ParameterSet:
    """Read a catenary parameter set.

    Parameters
    ----------
    name_or_path : str or pathlib.Path
        A shipped set's name (see :func:`parameter_set_names`) or a path to a YAML file.

    Returns
    -------
    ParameterSet

    Raises
    ------
    workbench.errors.InputError
        Unknown set name or key (closest names suggested), a value without its mark, a bad value.
    """
    import yaml

    path = Path(name_or_path)
    if path.suffix not in (".yaml", ".yml"):
        names = parameter_set_names()
        if str(name_or_path) not in names:
            hints = closest_names(str(name_or_path), names)
            hint = f"; did you mean {', '.join(map(repr, hints))}?" if hints else ""
            raise InputError(f"unknown catenary parameter set {str(name_or_path)!r}{hint} Valid: {', '.join(names)}")
        path = PARAMETER_DIR / f"{name_or_path}.yaml"
    if not path.exists():
        raise InputError(f"catenary parameter file not found: {path}")
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    if not isinstance(data, dict):
        raise InputError(f"{path}: a parameter set must be a mapping, got {type(data).__name__}")
    _refuse_unknown(data, _TOP_KEYS, "top level", path)
    rows: list = []

    cat = data.get("catenary") or {}
    _refuse_unknown(cat, _CATENARY_KEYS, "catenary", path)
    values = {}
    for key, entry in cat.items():
        if key in ("contact_wire", "messenger_wire"):
            _refuse_unknown(entry, _WIRE_KEYS, f"catenary.{key}", path)
            wire = {k: float(_leaf(v, f"catenary.{key}.{k}", path, rows)) for k, v in entry.items()}
            missing = _WIRE_KEYS - set(wire)
            if missing:
                raise InputError(f"{path}: catenary.{key}: missing {sorted(missing)}")
            values[key] = WireParameters(**wire)
        else:
            values[key] = _leaf(entry, f"catenary.{key}", path, rows)
    if "presag_mid_span_m" in values:
        if "presag_at_droppers_m" in values:
            raise InputError(f"{path}: catenary: give `presag_at_droppers_m` or `presag_mid_span_m`, not both")
        values["presag_at_droppers_m"] = parabolic_presag(values["dropper_positions_m"],
                                                          float(values.pop("presag_mid_span_m")))
    values.setdefault("dropper_stiffness_N_per_m", None)
    values.setdefault("dropper_axial_rigidity_N", None)
    values["dropper_positions_m"] = tuple(float(v) for v in values.get("dropper_positions_m", ()))
    values["presag_at_droppers_m"] = tuple(float(v) for v in values.get("presag_at_droppers_m", ()))
    required = {f.name for f in dataclasses.fields(CatenaryParameters) if f.default is dataclasses.MISSING} - {"name"}
    missing = required - set(values)
    if missing:
        raise InputError(f"{path}: catenary: missing keys {sorted(missing)}")
    values["n_spans"] = int(values["n_spans"])
    values["dropper_slack"] = bool(values["dropper_slack"])
    if "steady_arms_hold_design_height" in values:
        values["steady_arms_hold_design_height"] = bool(values["steady_arms_hold_design_height"])
    catenary = CatenaryParameters(name=path.stem, **values)

    panto_raw = data.get("pantograph") or {}
    _refuse_unknown(panto_raw, _PANTOGRAPH_KEYS, "pantograph", path)
    pantograph = {k: _leaf(v, f"pantograph.{k}", path, rows) for k, v in panto_raw.items()}

    analysis_raw = data.get("analysis") or {}
    _refuse_unknown(analysis_raw, _ANALYSIS_KEYS, "analysis", path)
    analysis = {"central_spans": 2, "filter_cutoff_Hz": 20.0, "filter_order": 4}
    analysis.update({k: _leaf(v, f"analysis.{k}", path, rows) for k, v in analysis_raw.items()})

    speeds = (tuple(float(s) for s in _leaf(data["speeds_kmh"], "speeds_kmh", path, rows))
              if "speeds_kmh" in data else ())

    acceptance = None
    acc = data.get("acceptance")
    if acc:
        mark = acc.get("mark")
        if mark not in _MARKS:
            raise InputError(f"{path}: acceptance: 'mark' must be one of {sorted(_MARKS)}, got {mark!r}")
        ranges = acc.get("ranges") or {}
        records = {}
        for quantity, by_speed in ranges.items():
            for speed, bounds in by_speed.items():
                if not (isinstance(bounds, list) and len(bounds) == 2 and bounds[0] <= bounds[1]):
                    raise InputError(
                        f"{path}: acceptance.ranges.{quantity}.{speed}: expected [low, high], got {bounds!r}")
                records[(quantity, float(speed), "low")] = float(bounds[0])
                records[(quantity, float(speed), "high")] = float(bounds[1])
        s = pd.Series(records)
        acceptance = s.unstack([1, 2])
        acceptance = acceptance.reindex(list(ranges))
        rows.append({"key": "acceptance.ranges", "value": "table", "unit": "", "mark": mark,
                     "note": acc.get("note", "")})

    return ParameterSet(
        name=path.stem,
        title=str(data.get("title", path.stem)),
        catenary=catenary,
        pantograph=pantograph,
        acceptance=acceptance,
        analysis=analysis,
        speeds_kmh=speeds,
        provenance=pd.DataFrame(rows, columns=["key", "value", "unit", "mark", "note"]),
        sources=dict(data.get("sources") or {}),
    )

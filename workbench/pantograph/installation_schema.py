"""The schema of a pantograph installation file, as data: every key, its unit, range and meaning.

An installation file describes the pantograph a damper is fitted to: frame geometry, link masses,
the damper's attachment, the pneumatic drive, the housed stops, the operating three-mass model,
the contact with the line and the definitions of the reported figures. Its form::

    file: pantograph_installation       # tells `workbench validate` what the file is
    name: My-pantograph
    source: where the values come from, in a sentence or two
    parameters:
      lower_arm_length: {value: 1.70, unit: m, provenance: "measured: drawing 123-45"}
      damper_crank_angle: {value: 75.4, provenance: "derived: ..."}   # deg, the key's file unit
      upper_arm_length: "1950 mm"                                      # a value with its unit

**The rule for numbers** (the same in installation files and in the pantograph overrides of study
files): a bare number is in the key's *file unit*, the ``unit`` column of :func:`installation_schema`
(SI for every key except the angles, which are in degrees, and the aerodynamic coefficients, which
are per km/h as published); a number written with a unit (``"75.4 deg"``, ``"1.316 rad"``,
``{value: 1.316, unit: rad}``) is converted with :mod:`workbench.units`. Inside, every value is in
its stored unit (``si_unit``): angles in radians. In Python (:meth:`PantographParameters.replace
<workbench.pantograph.parameter_set.PantographParameters.replace>`) a bare number is in the stored
unit, as everywhere in the code.

Keys with a default may be left out: the value then comes from the schema with the default's
provenance (listed as such in every parameter table). Every other key is required.
"""

from __future__ import annotations

import dataclasses
import math

#: the top-level keys of an installation file
TOP_LEVEL_KEYS = ("file", "name", "source", "description", "parameters")
#: the ``file:`` line of an installation file
FILE_MARK = "pantograph_installation"
#: the keys of one parameter entry written as a mapping
ENTRY_KEYS = ("value", "unit", "provenance", "description")

_INF = math.inf


@dataclasses.dataclass(frozen=True)
class InstallationKey:
    """One key of an installation file.

    Attributes
    ----------
    key : the name under ``parameters:``
    group : the part of the installation it describes (frame, masses, damper, drive, ...)
    unit : the file unit: a bare number in a file is in this unit
    si_unit : the unit the value is stored in (the code's unit; radians for angles)
    low, high : the allowed range in ``si_unit``; ``low_open``/``high_open``: the bound itself is excluded
    description : what the value is
    default : the value (in ``unit``) used when the key is left out; None: the key is required
    default_provenance : where the default comes from
    typical : a plausible range in ``si_unit``; a value outside it is a warning (a unit slip?), not an error
    """

    key: str
    group: str
    unit: str
    si_unit: str
    low: float
    high: float
    description: str
    low_open: bool = False
    high_open: bool = False
    default: float | None = None
    default_provenance: str = ""
    typical: tuple[float, float] | None = None

    @property
    def required(self) -> bool:
        return self.default is None

    @property
    def is_angle(self) -> bool:
        return self.si_unit == "rad"

    def to_file_unit(self, value_si: float) -> float:
        """A stored value in the file unit (deg for angles; every other key's file unit is its stored unit)."""
        return math.degrees(value_si) if self.is_angle and self.unit == "deg" else value_si

    def default_si(self) -> float | None:
        """The default in ``si_unit`` (None for a required key)."""
        if self.default is None:
            return None
        return math.radians(self.default) if self.is_angle and self.unit == "deg" else float(self.default)

    def in_range(self, value_si: float) -> bool:
        lo_ok = value_si > self.low if self.low_open else value_si >= self.low
        hi_ok = value_si < self.high if self.high_open else value_si <= self.high
        return math.isfinite(value_si) and lo_ok and hi_ok

    def range_text(self) -> str:
        """The allowed range in the file unit, e.g. ``(0, 90) deg``, ``> 0 m``, ``any``."""
        lo, hi = self.to_file_unit(self.low), self.to_file_unit(self.high)
        unit = "" if self.unit == "1" else f" {self.unit}"
        if lo == -_INF and hi == _INF:
            return "any finite number"
        if hi == _INF:
            return f"{'>' if self.low_open else '>='} {lo:g}{unit}"
        if lo == -_INF:
            return f"{'<' if self.high_open else '<='} {hi:g}{unit}"
        return f"{'(' if self.low_open else '['}{lo:g}, {hi:g}{')' if self.high_open else ']'}{unit}"


def _k(key, group, unit, low, high, description, *, si_unit=None, lo_open=False, hi_open=False, default=None,
       provenance="", typical=None):
    return InstallationKey(key, group, unit, si_unit or unit, low, high, description, lo_open, hi_open, default,
                           provenance, typical)


def _pos(key, group, unit, description, **kw):
    return _k(key, group, unit, 0.0, _INF, description, lo_open=True, **kw)


def _nonneg(key, group, unit, description, **kw):
    return _k(key, group, unit, 0.0, _INF, description, **kw)


def _ratio(key, group, description, **kw):
    return _k(key, group, "1", 0.0, 1.0, description, **kw)


def _angle(key, group, low_deg, high_deg, description, **kw):
    return _k(key, group, "deg", math.radians(low_deg), math.radians(high_deg), description, si_unit="rad", **kw)


_G = "published: standard gravity (rounded)"
_EN50318 = "the EN 50318 reference catenary (docs/en50318-reference.md)"

#: every key of an installation file, in the order of the documentation
INSTALLATION_KEYS: tuple[InstallationKey, ...] = (
    # --- frame geometry: origin at the lower-arm pivot on the base frame, x forward, z up
    _pos("lower_arm_length", "frame", "m", "lower arm, pivot to elbow", typical=(0.3, 3.5)),
    _pos("upper_arm_length", "frame", "m", "upper arm, elbow to the head-suspension joint", typical=(0.3, 4.0)),
    _angle("housed_lower_arm_angle", "frame", 0.0, 90.0, "lower-arm angle above horizontal in the housed position",
           lo_open=True, hi_open=True),
    _angle("housed_upper_arm_angle", "frame", 0.0, 90.0, "upper-arm angle above horizontal in the housed position; "
           "fixes the vertical guidance line x_B = L1 cos(theta_h) - L2 cos(phi_h)", lo_open=True, hi_open=True),
    _pos("max_extension_height", "frame", "m", "head height above housed at the top of the range (within the "
         "frame's reach)", typical=(0.3, 4.0)),
    _pos("working_height", "frame", "m", "unloaded contact-wire height above the housed head position "
         "(below max_extension_height)", typical=(0.1, 4.0)),
    # --- link masses
    _pos("lower_arm_mass", "masses", "kg", "lower arm (slender rod)", typical=(0.5, 100.0)),
    _ratio("lower_arm_cg_ratio", "masses", "centre of mass from the pivot / lower_arm_length"),
    _pos("upper_arm_mass", "masses", "kg", "upper arm (slender rod)", typical=(0.5, 100.0)),
    _ratio("upper_arm_cg_ratio", "masses", "centre of mass from the elbow / upper_arm_length"),
    _pos("head_mass", "masses", "kg", "collector head with its suspension, translating with the head-suspension "
         "joint", typical=(0.5, 50.0)),
    _nonneg("elbow_mass", "masses", "kg", "point mass at the elbow (joint, half the coupling rod)",
            typical=(0.0, 30.0)),
    # --- damper attachment: base frame to a crank on the lower-arm shaft
    _k("damper_base_x", "damper", "m", -_INF, _INF, "damper's base attachment point, x (from the pivot)",
       typical=(-2.0, 2.0)),
    _k("damper_base_z", "damper", "m", -_INF, _INF, "damper's base attachment point, z (from the pivot)",
       typical=(-2.0, 2.0)),
    _pos("damper_crank_radius", "damper", "m", "crank radius of the lower-arm attachment", typical=(0.005, 0.5)),
    _angle("damper_crank_angle", "damper", -360.0, 360.0, "crank angle ahead of the lower arm"),
    _pos("damper_stroke", "damper", "m", "damper stroke the mounting is laid out for (must match the damper "
         "design's stroke s_a)", typical=(0.005, 0.5)),
    _nonneg("damper_housed_margin", "damper", "m", "s_a/2 - x in the housed position (the housed frame rests on "
            "its buffers this far short of the damper's full extension); below damper_stroke/2"),
    # --- the pneumatic drive
    _pos("static_contact_force", "drive", "N", "static contact force with the bellows at its set pressure",
         typical=(20.0, 300.0)),
    _pos("bellows_set_pressure", "drive", "Pa", "gauge bellows pressure of the static contact force (the "
         "regulator's set pressure)", typical=(0.5e5, 10e5)),
    _pos("bellows_dead_volume", "drive", "m^3", "air volume of bellows and pipework in the housed position",
         typical=(1e-5, 0.05)),
    _pos("bellows_effective_area", "drive", "m^2", "effective area A_e of the bellows", typical=(1e-4, 0.2)),
    _pos("raising_throttle_conductance", "drive", "m^3/(s Pa)", "ISO 6358 sonic conductance of the raising "
         "throttle (1 dm^3/(s bar) = 1e-8 m^3/(s Pa))", typical=(1e-11, 1e-6)),
    _pos("lowering_throttle_conductance", "drive", "m^3/(s Pa)", "ISO 6358 sonic conductance of the lowering "
         "(exhaust) throttle", typical=(1e-11, 1e-6)),
    _nonneg("quick_exhaust_conductance", "drive", "m^3/(s Pa)", "ISO 6358 sonic conductance of the automatic "
            "dropping device's quick exhaust (0: none), in parallel with the lowering throttle",
            typical=(0.0, 1e-5)),
    _k("throttle_critical_ratio", "drive", "1", 0.0, 0.999, "ISO 6358 critical pressure ratio b of every throttle",
       hi_open=True),
    _k("polytropic_exponent", "drive", "1", 1.0, 1.4, "n in p V^n = const for the bellows air (1.0 isothermal, "
       "1.4 adiabatic)", default=1.2, provenance="assumed: between isothermal (slow processes, the rubber wall "
       "exchanging heat) and adiabatic; the usual middle value for pneumatic actuators"),
    # --- air (constants of the drive's air)
    _pos("atmospheric_pressure", "air", "Pa", "p_atm, the exhaust's back-pressure", default=101325.0,
         provenance="published: ISO 2533 standard atmosphere at sea level", typical=(5e4, 1.1e5)),
    _pos("air_gas_constant", "air", "J/(kg K)", "specific gas constant R", default=287.05,
         provenance="published: specific gas constant of dry air"),
    _pos("air_temperature", "air", "K", "temperature of the air in the polytropic law and upstream of the "
         "throttles", default=293.15, provenance="assumed: supply and bellows air at 20 degC (the throttle law's "
         "reference temperature)", typical=(220.0, 340.0)),
    _pos("air_reference_density", "air", "kg/m^3", "rho0 of the sonic conductance", default=1.185,
         provenance="published: ISO 6358 / ISO 8778 standard reference atmosphere (20 degC, 100 kPa, 65 % RH)"),
    _pos("air_reference_temperature", "air", "K", "T0 of the sonic conductance", default=293.15,
         provenance="published: ISO 6358 / ISO 8778 reference temperature"),
    # --- housed stops (referred to the head height)
    _pos("buffer_stiffness", "stops", "N/m", "one-sided stiffness of the housed stops at the head"),
    _nonneg("buffer_damping", "stops", "N s/m", "one-sided damping of the housed stops at the head"),
    _pos("buffer_damping_ramp", "stops", "m", "penetration over which the stops' damping builds up (the force "
         "starts from zero)", default=1.0e-3, provenance="assumed: regularisation; the damping builds up over "
         "the first mm of the stops' static sag"),
    # --- contact with the line while raising and lowering; the stiffness catenary
    _pos("head_stiffness", "contact", "N/m", "head suspension stiffness (head to upper frame); the contact "
         "compliance of the one-DOF frame, k1 of the three-mass model"),
    _pos("catenary_stiffness", "contact", "N/m", "mean contact-point stiffness k0 of the line", default=3000.0,
         provenance=f"derived: {_EN50318}, FE statics ~2.1 kN/m mid-span and ~4.0 kN/m at the supports -> mean"),
    _k("catenary_span_variation", "contact", "1", 0.0, 1.0, "a in k = k0 (1 + a cos(2 pi s/L) + b cos(2 pi "
       "(s - s_d)/L_d)); a + b < 1", hi_open=True, default=0.30,
       provenance=f"derived: (k_support - k_mid)/(k_support + k_mid) of {_EN50318}"),
    _k("catenary_dropper_variation", "contact", "1", 0.0, 1.0, "b, the dropper-period ripple", hi_open=True,
       default=0.05, provenance=f"derived: local stiffening at the droppers of {_EN50318}, the lower end taken"),
    _pos("span_length", "contact", "m", "span L", default=60.0, provenance=f"published: {_EN50318}"),
    _pos("dropper_spacing", "contact", "m", "dropper spacing L_d", default=6.5, provenance=f"published: {_EN50318}"),
    _k("dropper_phase", "contact", "m", -_INF, _INF, "s_d, puts the ripple peaks on the droppers", default=4.0,
       provenance=f"derived: the droppers of {_EN50318} at 10.5, 17, ..., 49.5 m"),
    _nonneg("contact_wire_impedance", "contact", "N s/m", "damping of the contact point when raising and lowering "
            "(point impedance 2 sqrt(T rho) of the contact wire)", default=328.6,
            provenance="derived: contact wire of the EN 50318 reference catenary (20 kN, 1.35 kg/m)"),
    # --- operation: the three-mass model (the lower-frame damping is the damper's)
    _pos("op_head_mass", "operation", "kg", "m1, head of the three-mass model", typical=(0.5, 50.0)),
    _nonneg("op_head_damping", "operation", "N s/m", "c1, head to upper frame"),
    _pos("op_upper_frame_mass", "operation", "kg", "m2, upper frame", typical=(0.5, 100.0)),
    _pos("op_upper_frame_stiffness", "operation", "N/m", "k2, upper to lower frame"),
    _nonneg("op_upper_frame_damping", "operation", "N s/m", "c2, upper to lower frame"),
    _pos("op_lower_frame_mass", "operation", "kg", "m3, lower frame", typical=(0.5, 200.0)),
    _nonneg("op_lower_frame_stiffness", "operation", "N/m", "k3, lower frame to base"),
    _nonneg("op_published_lower_frame_damping", "operation", "N s/m", "c3 of the published model, which the "
            "damper replaces (kept for comparison in the report; leave out if not known)", default=math.nan,
            provenance="not known (no comparison made)"),
    _k("aero_c2", "operation", "N/(km/h)^2", -_INF, _INF, "aerodynamic uplift c2 v^2 + c1 v + c0 (v in km/h): c2"),
    _k("aero_c1", "operation", "N/(km/h)", -_INF, _INF, "aerodynamic uplift: c1"),
    _k("aero_c0", "operation", "N", -_INF, _INF, "aerodynamic uplift: c0"),
    # --- requirements and definitions of the reported figures
    _pos("clearance_distance", "figures", "m", "head-to-wire distance that counts as clear of the wire",
         default=0.20, provenance="assumed [?]: 200 mm, between the dynamic (150 mm) and static (270 mm) electrical "
         "air clearances for 25 kV AC of EN 50119 (check them for the line)"),
    _pos("clear_time_requirement", "figures", "s", "requirement on the time until clear of the wire", default=3.0,
         provenance="assumed [?]: the common 'clear of the wire within 3 s' requirement (check it for the vehicle)"),
    _k("settle_band", "figures", "1", 0.0, 1.0, "raising settle band, relative to the static contact force",
       lo_open=True, hi_open=True, default=0.10, provenance="assumed: +-10 % of the static contact force, a common "
       "tolerance on a steady force"),
    _pos("settle_hold_time", "figures", "s", "the contact force counts as settled once it stays in the band this "
         "long", default=1.0, provenance="assumed: 1 s in the band, several periods of the head's contact modes"),
    _pos("impact_window", "figures", "s", "window after first contact for the impact force", default=0.5,
         provenance="assumed: first impact and its rebounds are over within 0.5 s of first contact"),
    _k("raising_speed_span_low", "figures", "1", 0.0, 1.0, "raising speed measured from this fraction of the "
       "working height ...", hi_open=True, default=0.25,
       provenance="assumed: the middle half of the rise, clear of the start and of the contact"),
    _k("raising_speed_span_high", "figures", "1", 0.0, 1.0, "... to this one (above raising_speed_span_low)",
       lo_open=True, default=0.75, provenance="assumed: the middle half of the rise, clear of the start and of the "
       "contact"),
    _pos("gravity", "figures", "m/s^2", "g", default=9.81, provenance=_G, typical=(9.7, 9.9)),
)

#: {key: InstallationKey}
SCHEMA = {k.key: k for k in INSTALLATION_KEYS}

GROUP_TITLES = {
    "frame": "Frame geometry (origin at the lower-arm pivot on the base frame, x forward, z up)",
    "masses": "Link masses",
    "damper": "Damper attachment (base frame to a crank on the lower-arm shaft)",
    "drive": "Pneumatic drive (bellows through a constant-force cam, valve-plate throttles, quick exhaust)",
    "air": "Air",
    "stops": "Housed stops (referred to the head height)",
    "contact": "Contact with the line (raising, lowering, the stiffness catenary)",
    "operation": "Operation: the three-mass model (its lower-frame damping is the damper's)",
    "figures": "Requirements and definitions of the reported figures",
}


def installation_schema() -> list[dict]:
    """The schema as rows, one per key, for documentation generators.

    Returns
    -------
    list of dict
        ``key``, ``group``, ``unit`` (the file unit: a bare number is in it), ``si_unit`` (stored),
        ``required`` (bool), ``range`` (text, in the file unit), ``low``/``high`` (in ``si_unit``),
        ``description``, ``default`` (in the file unit; None if required, NaN: left out = not known)
        and ``default_provenance``.
    """
    return [{"key": k.key, "group": k.group, "unit": k.unit, "si_unit": k.si_unit, "required": k.required,
             "range": k.range_text(), "low": k.low, "high": k.high, "description": k.description,
             "default": k.default, "default_provenance": k.default_provenance} for k in INSTALLATION_KEYS]


def _cell(text: str) -> str:
    return str(text).replace("|", "\\|")


def installation_schema_markdown() -> str:
    """docs/installation-file.md, generated from :data:`INSTALLATION_KEYS` (the docs test compares)."""
    lines = ["# The installation file: the pantograph the damper is fitted to", "",
             "<!-- generated by workbench.pantograph.installation_schema.installation_schema_markdown(); "
             "do not edit by hand -->", "",
             "An installation file describes the pantograph a damper works in: its frame, link masses, the damper's",
             "attachment, the pneumatic drive, the housed stops, the operating three-mass model, the contact with",
             "the line and the definitions of the reported figures. Every pantograph study takes one",
             "(`installation: my_pantograph.yaml`, relative to the study file); the shipped default is",
             "`workbench/pantograph/parameters/dsa_representative.yaml`, a representative high-speed single-arm",
             "pantograph. `workbench installation template > my_pantograph.yaml` writes a commented file to "
             "fill in, `workbench validate my_pantograph.yaml` lists every problem of it.", "",
             "```yaml",
             "file: pantograph_installation     # tells `workbench validate` what the file is",
             "name: My-pantograph",
             "source: where the values come from",
             "parameters:",
             "  lower_arm_length: {value: 1.70, unit: m, provenance: \"measured: drawing 123-45\"}",
             "  damper_crank_angle: {value: 75.4, provenance: \"derived: crank normal to the damper\"}  # deg",
             "  upper_arm_length: \"1950 mm\"      # a value with its unit (no provenance: a warning)",
             "```", "",
             "## Units: the rule for numbers",
             "- A **bare number is in the key's unit** as the tables below state it: SI for every key except the",
             "  angles, which are in **degrees**, and the aerodynamic coefficients, which are per km/h as published.",
             "- A number may carry its unit (`\"1950 mm\"`, `\"75.4 deg\"`, `\"1.316 rad\"`,",
             "  `{value: 1.316, unit: rad}` or `unit:` beside `value:`); it is converted (pint). An unknown",
             "  unit, or one of another dimension, is an error naming the key.",
             "- The same rule holds for the pantograph overrides of study files (`pantograph.overrides` of a",
             "  `pantograph_compare` study, `pantograph.params` of the other kinds): `damper_crank_angle: 75.4`",
             "  is 75.4 degrees there too, and `\"1.316 rad\"` the same angle.",
             "- Inside, every value is in its stored unit (SI, angles in radians); in Python",
             "  (`PantographParameters.replace`) a bare number is in the stored unit.", "",
             "## Keys",
             "Every entry is a number, a number with its unit, or a mapping `{value, unit, provenance,",
             "description}`; `provenance` says where the value comes from (`published: ...`, `derived: ...`,",
             "`assumed: ...`, `measured: ...`) and is shown in every report's parameter table. A key with a",
             "default may be left out: the default is used with its provenance (and listed so). A value outside",
             "the range is an error; one outside the typical range of a pantograph (column `typical`) a warning.", ""]
    for group, title in GROUP_TITLES.items():
        keys = [k for k in INSTALLATION_KEYS if k.group == group]
        lines += [f"### {title}", "",
                  "| key | unit | required | range | typical | description | default (provenance) |",
                  "| --- | --- | --- | --- | --- | --- | --- |"]
        for k in keys:
            if k.required:
                default = ""
            elif k.default is not None and math.isnan(k.default):
                default = f"left out: {k.default_provenance}"
            else:
                default = f"{k.default:g} ({k.default_provenance})"
            typical = "" if k.typical is None else \
                f"{k.to_file_unit(k.typical[0]):g} .. {k.to_file_unit(k.typical[1]):g}"
            lines.append(f"| `{k.key}` | {_cell(k.unit)} | {'yes' if k.required else 'no'} | {_cell(k.range_text())} | "
                         f"{typical} | {_cell(k.description)} | {_cell(default)} |")
        lines.append("")
    lines += ["## Checks across keys",
              "- `working_height` < `max_extension_height`, and the frame reaches `max_extension_height`;",
              "- `catenary_span_variation` + `catenary_dropper_variation` < 1 (the stiffness stays > 0);",
              "- `raising_speed_span_low` < `raising_speed_span_high`;",
              "- `damper_housed_margin` < `damper_stroke` / 2;",
              "- the damper's stroke over the head travel (housed to `max_extension_height`) fits in `damper_stroke`;",
              "- in a study, `damper_stroke` equals the damper design's stroke `s_a`: a shorter design stroke is an",
              "  error (the frame would drive the damper past its ends), a longer one a warning (the damper fits;",
              "  the mounting was laid out for another).", ""]
    return "\n".join(lines)


def installation_template_text() -> str:
    """A commented installation file to fill in (``workbench design template`` style).

    Every required key is present with the value ``null`` (the file is refused, key by key, until each
    is filled in); every key with a default is commented out with its default and provenance. Each
    key's comment gives its meaning, its unit (a bare number is in it) and its allowed range.
    """
    out = ["# A pantograph installation file: the pantograph the damper is fitted to.",
           "# Fill in every `null`; a bare number is in the unit the comment gives (degrees for angles),",
           "# or write the unit: \"1950 mm\", \"75.4 deg\", {value: 1.316, unit: rad}.",
           "# Give each value its provenance: {value: 1.70, unit: m, provenance: \"measured: drawing 123-45\"}.",
           "# Keys commented out have a default (shown); uncomment to set another value.",
           "# Check it with: workbench validate <this file>",
           f"file: {FILE_MARK}",
           "name: My-pantograph",
           "source: where the values come from",
           "parameters:"]
    for group, title in GROUP_TITLES.items():
        out.append(f"  # --- {title}")
        for k in (k for k in INSTALLATION_KEYS if k.group == group):
            note = f"[{k.unit}] {k.range_text()}; {k.description}"
            if k.required:
                out.append(f"  {k.key}: null  # required. {note}")
            elif k.default is not None and math.isnan(k.default):
                out.append(f"  # {k.key}: null  # optional ({k.default_provenance}). {note}")
            else:
                out.append(f"  # {k.key}: {{value: {k.default:g}, provenance: \"{k.default_provenance}\"}}  # {note}")
    return "\n".join(out) + "\n"


@dataclasses.dataclass(frozen=True)
class InstallationProblem:
    """One problem of an installation file.

    Attributes
    ----------
    key : the key path (``parameters.lower_arm_length``; ``""`` for the file as a whole)
    value : the value as written (None if missing)
    expected : what is allowed, in words
    line : the line of the key in the file (1-based; None if unknown)
    severity : ``"error"`` (the file cannot be used) or ``"warning"`` (it can; look again)
    """

    key: str
    value: object
    expected: str
    line: int | None = None
    severity: str = "error"

    def __str__(self) -> str:
        where = f"line {self.line}: " if self.line is not None else ""
        got = "missing" if self.value is None else f"got {self.value!r}"
        return f"{where}{self.key or '(file)'}: {self.expected} ({got}) [{self.severity}]"

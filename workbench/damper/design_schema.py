"""The schema of a damper design file: every key, its meaning, SI unit, allowed and usual range.

This table is the one definition of a design file. The reader (:mod:`workbench.damper.design_reader`)
checks files against it, ``docs/design-file.md`` is generated from it (:func:`schema_markdown`) and
``workbench design template`` writes a commented file from it (:func:`template_text`).

A value outside its *allowed* range makes the physics meaningless (an error); outside its *usual*
range it is only unusual for a damper of this family (a warning, printed and listed in reports).
Ranges are stated in SI units; a file may write each value in any unit of the same dimension.
"""

from __future__ import annotations

import dataclasses
import math

INF = math.inf


@dataclasses.dataclass(frozen=True)
class Key:
    """One scalar key of ``parameters:``.

    ``allowed``: ``(low, high)`` [SI] the value must lie in (``low_open``/``high_open`` exclude the
    bound); ``usual``: the range beyond which a warning is given; ``default``: the value a file that
    omits the key gets, with ``default_reason`` (``None`` = required)."""

    name: str
    unit: str
    description: str
    allowed: tuple[float, float] = (0.0, INF)
    low_open: bool = True
    high_open: bool = True
    usual: tuple[float, float] | None = None
    default: float | None = None
    default_reason: str = ""
    may_be_infinite: bool = False
    group: str = "geometry"

    @property
    def required(self) -> bool:
        return self.default is None

    def allowed_text(self) -> str:
        lo, hi = self.allowed
        left = "(" if self.low_open else "["
        right = ")" if self.high_open or hi == INF else "]"
        hi_text = "inf" if hi == INF else f"{hi:g}"
        return f"{left}{lo:g}, {hi_text}{right}" + (" (inf = off)" if self.may_be_infinite else "")


def _k(name, unit, description, **kw) -> Key:
    return Key(name, unit, description, **kw)


#: every scalar parameter of a design, in the order a template lists them
PARAMETERS: tuple[Key, ...] = (
    # --- body and stroke
    _k("D", "m", "piston (bore) diameter", allowed=(5e-3, 0.3), low_open=False, high_open=False,
       usual=(0.015, 0.12)),
    _k("d", "m", "rod diameter (the inlet and outlet holes are drilled in the hollow rod)", usual=(5e-3, 0.08)),
    _k("s_a", "m", "damper stroke (full travel; the model runs x in -s_a/2 .. s_a/2 about mid-stroke)",
       allowed=(1e-3, 2.0), usual=(0.01, 0.3)),
    _k("H", "m", "inner tube height", usual=(0.02, 1.0)),
    _k("H_p", "m", "piston height", usual=(2e-3, 0.1)),
    # --- orifices
    _k("d0", "m", "constant orifice in the inner tube, eq. (12)", usual=(1e-4, 5e-3), group="orifices"),
    _k("Cd1", "1", "discharge coefficient of the orifices, eqs. (12)-(13)", allowed=(0.0, 1.0), high_open=False,
       usual=(0.5, 0.9), group="orifices"),
    # --- shim-stack valve
    _k("Cd2", "1", "discharge coefficient of the shim-stack valve, eq. (18)", allowed=(0.0, 1.0), high_open=False,
       usual=(0.5, 0.9), group="valve"),
    _k("E", "Pa", "elastic modulus of the shim steel, eq. (17)", allowed=(1e9, 1e12), usual=(1.5e11, 2.3e11),
       group="valve"),
    _k("nu", "1", "Poisson ratio of the shim steel", allowed=(0.0, 0.5), usual=(0.25, 0.35), group="valve"),
    _k("r0", "m", "shim clamp (inner) radius", usual=(5e-4, 0.03), group="valve"),
    _k("r1", "m", "inner radius of the uniform-pressure annulus (valve seat ports)", usual=(5e-4, 0.04),
       group="valve"),
    _k("r2", "m", "outer radius of the uniform-pressure annulus (valve seat)", usual=(1e-3, 0.05), group="valve"),
    _k("r_s", "m", "shim outer radius", usual=(1e-3, 0.06), group="valve"),
    _k("Ce", "1", "equivalent-pressure correction factor, eq. (17) (a study may set it from plate theory or "
       "an FEA table instead)", usual=(0.05, 2.0), group="valve"),
    _k("Cw", "m^4", "shim deflection coefficient of eq. (17) (a study may set it from plate theory)",
       usual=(1e-12, 1e-6), group="valve"),
    _k("valve_max_lift", "m", "lift limit of the shim stack (a backing washer)", may_be_infinite=True,
       default=INF, default_reason="no lift stop", group="valve"),
    # --- oil and air
    _k("P0", "Pa", "reservoir (atmospheric) pressure, absolute", allowed=(1e4, 1e7), usual=(8e4, 1.2e6),
       group="oil"),
    _k("T", "degC", "oil temperature", allowed=(-60.0, 200.0), low_open=False, high_open=False,
       usual=(-40.0, 120.0), group="oil"),
    _k("T0", "degC", "reference oil temperature of mu0, rho0, eps0", allowed=(-60.0, 200.0), low_open=False,
       high_open=False, usual=(0.0, 50.0), group="oil"),
    _k("eps0", "1", "entrained air ratio at P0, T0, eq. (5)", allowed=(0.0, 1.0), low_open=False, usual=(0.0, 0.05),
       group="oil"),
    _k("mu0", "Pa s", "dynamic viscosity at P0, T0", allowed=(1e-4, 10.0), usual=(2e-3, 0.5), group="oil"),
    _k("rho0", "kg/m^3", "oil density at P0, T0", allowed=(300.0, 3000.0), usual=(750.0, 1000.0), group="oil"),
    _k("alpha_p", "1/Pa", "viscosity-pressure coefficient", allowed=(0.0, 1e-6), low_open=False,
       usual=(5e-9, 4e-8), group="oil"),
    _k("lambda_T", "1/K", "viscosity-temperature coefficient (the paper's lambda)", allowed=(0.0, 1.0),
       low_open=False, usual=(5e-3, 0.1), group="oil"),
    _k("alpha_T", "1/K", "volumetric thermal expansion coefficient", allowed=(0.0, 1e-2), low_open=False,
       usual=(4e-4, 1.2e-3), group="oil"),
    _k("beta_e0", "Pa", "bulk modulus of air-free oil", allowed=(1e7, 1e11), usual=(8e8, 2.5e9), group="oil"),
    # --- leakage
    _k("delta1", "m", "piston seal clearance, eq. (10)", allowed=(0.0, 1e-3), low_open=False, usual=(0.0, 5e-5),
       group="leakage"),
    _k("L", "m", "piston seal width, eq. (10)", usual=(1e-3, 0.1), group="leakage"),
    _k("delta2", "m", "rod guide clearance, eq. (10)", allowed=(0.0, 1e-3), low_open=False, usual=(0.0, 5e-5),
       group="leakage"),
    _k("l_r", "m", "rod guide width (the paper's l), eq. (10)", usual=(1e-3, 0.1), group="leakage"),
    _k("delta3", "m", "inner-tube port restriction clearance, eq. (10)", allowed=(0.0, 1e-3), low_open=False,
       usual=(0.0, 5e-5), group="leakage"),
    _k("R1", "m", "inner radius of the port restriction", usual=(1e-3, 0.1), group="leakage"),
    _k("R2", "m", "outer radius of the port restriction", usual=(1e-3, 0.1), group="leakage"),
    _k("f_c", "N", "Coulomb (seal) friction force", allowed=(0.0, 1e5), low_open=False, usual=(0.0, 1000.0),
       group="leakage"),
    # --- the two-chamber model's valves (docs/damper-model.md, "Two chambers")
    _k("check_crack", "Pa", "cracking pressure of the piston check valve (bore chamber to annulus)",
       allowed=(0.0, 1e7), low_open=False, usual=(0.0, 2e5), group="chambers"),
    _k("check_gain", "m^3/(s Pa)", "flow gain of the piston check valve above its cracking pressure",
       usual=(1e-11, 1e-6), group="chambers"),
    _k("foot_crack", "Pa", "cracking pressure of the foot (refill) valve (reservoir to bore chamber)",
       allowed=(0.0, 1e7), low_open=False, usual=(0.0, 2e5), group="chambers"),
    _k("foot_gain", "m^3/(s Pa)", "flow gain of the foot valve above its cracking pressure", usual=(1e-11, 1e-6),
       group="chambers"),
    _k("relief_pressure", "Pa", "cracking pressure of a relief valve from each chamber to the reservoir",
       may_be_infinite=True, default=INF, default_reason="no relief valve", group="chambers"),
    _k("relief_gain", "m^3/(s Pa)", "flow gain of the relief valve above its setting (needed with "
       "relief_pressure)", usual=(1e-13, 1e-7), default=1.0e-10,
       default_reason="unused while relief_pressure is off (inf)", group="chambers"),
    _k("vapour_pressure", "Pa", "lowest absolute chamber pressure (cavitation floor); below P0",
       usual=(10.0, 2e4), group="chambers"),
    _k("p_transition", "Pa", "pressure drop below which the orifice laws are smoothed (two-chamber model)",
       allowed=(0.0, 1e6), usual=(1.0, 1e4), group="chambers"),
    _k("rated_pressure", "Pa", "rated (maximum working) chamber pressure; pressures above it are flagged",
       may_be_infinite=True, usual=(2e6, 1e8), group="chambers"),
)
BY_NAME = {k.name: k for k in PARAMETERS}
GROUPS = {"geometry": "Body and stroke", "orifices": "Constant orifice", "valve": "Shim-stack valve",
          "oil": "Oil and entrained air", "leakage": "Leakage and friction",
          "chambers": "Two-chamber valves and rating"}

#: top-level keys of a design file
TOP_LEVEL = {
    "file": "optional marker: damper_design (lets `workbench validate` tell a design file from others)",
    "name": "the design's name, used in every report title (required)",
    "source": "where the values come from: drawing number, datasheet, measurement (required)",
    "extends": "optional: a built-in design (J6H36-02-00) or another design file whose values this file "
               "inherits; every inherited value is listed in the reports",
    "units": "optional: default units of plain numbers by dimension, e.g. {length: mm, pressure: MPa}",
    "parameters": "the scalar parameters below",
    "inlet_orifices": "the inlet holes in the rod (extension, eq. 12): `holes:`, `positions:` + `diameters:`, "
                      "or the paper's `pattern:` + `diameter:`",
    "outlet_orifices": "the outlet holes (eq. 13): a list of groups {symbol, count, diameter}",
    "shim_stack": "the compression valve's shims (eq. 17): `thicknesses:` (face to clamp), or the stack as built "
                  "(`clamp_radius:`, `shims:` with diameters and thicknesses)",
}

#: what a plain number is in, for `units:` defaults (by the SI unit of the key)
DIMENSIONS = {"length": "m", "pressure": "Pa", "viscosity": "Pa s", "temperature": "degC", "force": "N",
              "density": "kg/m^3"}

POSITION_MEANING = ("an inlet hole's position is the piston displacement x from mid-stroke (extension "
                    "positive) at which the seat edge passes the hole's centre; the paper's s1 is the distance "
                    "of the first hole from the extended end, so position = s_a/2 - s1")


def schema_rows() -> list[dict]:
    """One row per scalar key: name, unit, required, allowed, usual, default, description, group."""
    rows = []
    for k in PARAMETERS:
        usual = "" if k.usual is None else f"{k.usual[0]:g} .. {k.usual[1]:g}"
        default = "" if k.required else (f"{k.default:g} ({k.default_reason})")
        rows.append({"name": k.name, "unit": k.unit, "required": k.required, "allowed": k.allowed_text(),
                     "usual": usual, "default": default, "description": k.description, "group": GROUPS[k.group]})
    return rows


def schema_markdown() -> str:
    """``docs/design-file.md``: the design-file schema as Markdown (generated; a test keeps the file equal)."""
    out = ["# The damper design file", "",
           "<!-- generated by workbench.damper.design_schema.schema_markdown(); do not edit by hand -->", "",
           "A design file describes one damper. `workbench design template > my_damper.yaml` writes a commented "
           "file to fill in, `workbench validate my_damper.yaml` lists every problem of it in one run, and "
           "`workbench design show my_damper.yaml` prints the resolved design in SI and in the file's units, "
           "each value with where it came from. Any study loads it with `design: {base: my_damper.yaml}`.", "",
           "## Top-level keys", "", "| key | meaning |", "| --- | --- |"]
    out += [f"| `{k}` | {v} |" for k, v in TOP_LEVEL.items()]
    out += ["", "## Values and units", "",
            "Every value may carry its unit: `d0: 0.6 mm`, `mu0: 38.1 mPa s`, `T: 45 degC`, "
            "`d0: {value: 0.6, unit: mm, provenance: drawing 4711}`. A plain number is in the key's SI unit "
            "below, unless `units:` at the top of the file says otherwise for its dimension "
            f"({', '.join(f'`{d}`' for d in DIMENSIONS)}). Units are read with pint; an unknown unit, or "
            "one of another dimension, is an error naming the key. Temperatures are stored in degC, angles in rad.",
            "", "A key without `provenance:` gets the file's `source`. Nothing is filled in silently: a file "
            "sets every required key, or says `extends:`, and then every inherited value is listed in each "
            "report's sources.", ""]
    for title in GROUPS.values():
        out += [f"## {title}", "", "| key | SI unit | required | allowed | usual | default | meaning |",
                "| --- | --- | --- | --- | --- | --- | --- |"]
        for r in schema_rows():
            if r["group"] == title:
                out.append(f"| `{r['name']}` | {r['unit']} | {'yes' if r['required'] else 'no'} | {r['allowed']} | "
                           f"{r['usual']} | {r['default']} | {r['description']} |")
        out.append("")
    out += ["## Inlet holes", "", f"Vocabulary: {POSITION_MEANING}.", "",
            "Write them as a list of holes (each with its own diameter),", "", "```yaml", "inlet_orifices:",
            "  holes:", "    - {position: -4.0 mm, diameter: 1.1 mm}", "    - {position: -2.6 mm, diameter: 1.1 mm}",
            "```", "", "as two lists (`positions:` and `diameters:`, or one `diameter:` for every hole),", "",
            "```yaml", "inlet_orifices:", "  positions: {value: [-4.0, -2.6, 0.8], unit: mm}",
            "  diameter: 1.1 mm", "```", "",
            "or as the paper's pattern of pairs (eq. 12: offsets 0, ds1, ds2, ds1+ds2, ... from the first hole):", "",
            "```yaml", "inlet_orifices:", "  pattern: {s1: 21 mm, ds1: 1.4 mm, ds2: 3.2 mm, pairs: 3}",
            "  diameter: 1.1 mm", "```", "",
            "Every hole must lie inside the stroke (|position| + diameter/2 <= s_a/2) and holes must not overlap "
            "(centres at least the mean of their diameters apart); an empty list (`holes: []`) is a damper with "
            "d0 only.", "",
            "## Outlet holes", "", "```yaml", "outlet_orifices:", "  - {symbol: d2, count: 2, diameter: 1.2 mm}",
            "  - {symbol: d3, count: 2, diameter: 1.1 mm}", "```", "",
            "## Shim stack", "", "```yaml", "shim_stack:",
            "  thicknesses: {value: [0.5, 0.5, 0.5], unit: mm}   # face to clamp; symbols h1, h2, ... by default",
            "```", "", "Each shim must be thinner than 1 mm, and the stack's radii must satisfy "
            "r0 < r1 < r2 <= r_s < D/2.", "",
            "Or the stack as built, each shim with its own diameter (a taper, a crossover), with an optional "
            "preload and lift stop; the valve then uses the stack's lift-pressure curve from its contact "
            "mechanics (`workbench.shim.contact`) instead of eq. (17)'s straight line:", "",
            "```yaml", "shim_stack:", "  clamp_radius: 2.2 mm        # r0",
            "  shims:                      # face to clamp",
            "    - {diameter: 13 mm, thickness: 0.25 mm}   # shims[0], the face shim: r_s is its radius",
            "    - {diameter: 6 mm, thickness: 0.10 mm}    # a crossover",
            "    - {diameter: 13 mm, thickness: 0.40 mm}",
            "  preload: {height: 0.05 mm}  # optional; or {force: 20 N}",
            "  lift_stop: {radius: 5 mm, gap: 0.3 mm}   # optional backing washer", "```", "",
            "Studies name single shims of such a stack (Sobol `parameters:`, redesign `variables:`), face to clamp "
            "with the index of `shims[k]` (0 is the face shim): `shim[k].diameter` and `shim[k].thickness` [m]; "
            "`crossover.diameter` and `crossover.thickness` [m] (the first shim smaller than both neighbours); "
            "`preload.height` [m] or `preload.force` [N] (the form the stack has); `lift_stop.gap` [m]. "
            "`h1`, `h2`, ... are the shims' thicknesses, `E` and `nu` every shim's material, `r0` the clamp radius; "
            "`r_s` follows `shim[0].diameter`.", ""]
    return "\n".join(out)


def _template_value(k: Key) -> str:
    if k.unit in ("m",):
        return "<mm> mm"
    if k.unit == "Pa s":
        return "<mPa s> mPa s"
    if k.unit == "degC":
        return "<degC> degC"
    if k.unit == "Pa" and k.name not in ("E", "beta_e0"):
        return "<Pa> Pa"
    if k.unit == "1":
        return "<number>"
    return f"<{k.unit}> {k.unit}"


def template_text() -> str:
    """A commented design file to fill in (``workbench design template``): every key, its unit and range."""
    out = ["# A damper design file for the pantograph damper workbench.",
           "# Fill in every <...>; `workbench validate <this file>` lists every problem in one run.",
           "# Each value may carry a unit (0.6 mm, 38 mPa s, 45 degC) or be {value: ..., unit: ..., provenance: ...}.",
           "# Instead of filling in every key, `extends: J6H36-02-00` (or another design file) inherits the rest;",
           "# the reports then list every inherited value.", "file: damper_design", "name: <your damper's name>",
           "source: <drawing number, datasheet or measurement the values come from>", "parameters:"]
    for group, title in GROUPS.items():
        out.append(f"  # --- {title}")
        for k in PARAMETERS:
            if k.group != group:
                continue
            usual = f"; usual {k.usual[0]:g}..{k.usual[1]:g} {k.unit}" if k.usual else ""
            if k.required:
                out.append(f"  {k.name}: {_template_value(k)}   # {k.description} [{k.unit}{usual}]")
            else:
                out.append(f"  # {k.name}: {_template_value(k)}   # optional, default {k.default:g} "
                           f"({k.default_reason}): {k.description}")
    out += ["inlet_orifices:", f"  # {POSITION_MEANING}",
            "  holes:", "    - {position: <mm> mm, diameter: <mm> mm}", "outlet_orifices:",
            "  - {symbol: d2, count: <n>, diameter: <mm> mm}", "shim_stack:",
            "  thicknesses: {value: [<mm>, <mm>], unit: mm}   # face to clamp", ""]
    return "\n".join(out)

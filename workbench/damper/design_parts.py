"""The hole and shim sections of a design file: inlet holes, outlet groups, the shim stack.

Each reader takes the file's reading state (:mod:`workbench.damper.design_reader`), records every
problem it finds and returns ``None`` for a section it cannot build. A section the file leaves out
comes from its ``extends:`` design, marked "inherited from ..." in the design's provenance.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence

import numpy as np

from workbench.damper.design_schema import POSITION_MEANING
from workbench.damper.designs import VALVE_LIFT_TABLE as LIFT_TABLE
from workbench.damper.designs import ParameterInfo, pattern_positions
from workbench.errors import unknown_name_message

INLET_FORMS = ("holes", "positions", "diameters", "diameter", "pattern")
HOLE_KEYS = ("position", "diameter", "provenance")
PATTERN_KEYS = ("s1", "ds1", "ds2", "pairs")


def _info(name, unit, provenance, description, file_unit=""):
    return ParameterInfo(name, unit, provenance, description, file_unit)


def _inherit(base, info: dict, names: Sequence[str], what: str) -> None:
    for n in names:
        if n in base.info:
            old = base.info[n]
            info[n] = dataclasses.replace(old, provenance=f"inherited from {base.name}: {old.provenance}")
    info.setdefault(what, _info(what, "m", f"inherited from {base.name}", what))


def _values(reading, value, keys: tuple, unit=None) -> np.ndarray | None:
    """A list (or a {value: [...], unit:} mapping) of lengths in metres; None after a problem."""
    if isinstance(value, Mapping):
        unit = value.get("unit", unit)
        value = value.get("value")
    if not isinstance(value, Sequence) or isinstance(value, str):
        value = [value]
    out = []
    for k, v in enumerate(value):
        si = reading.convert(v, "m", keys + (k,), unit=unit)
        if si is None:
            return None
        out.append(si)
    return np.array(out, dtype=float)


def _file_unit(reading, value) -> str:
    if isinstance(value, Mapping):
        return str(value.get("unit") or reading.units.get("length") or "m")
    return reading.file_unit(value, "m")


def inlet_holes(reading, data: Mapping, params: dict, base, info: dict):
    """``(positions, diameters, pattern or None, pairs)`` [m] of the inlet holes, or None."""
    p, doc = reading.problems, reading.doc
    section = data.get("inlet_orifices")
    if section is None:
        if base is None:
            p.error(("inlet_orifices",), None, "required section missing: the inlet holes (write `holes: []` for "
                    "a damper without them)", None)
            return None
        _inherit(base, info, ("d1", "s1", "ds1", "ds2"), "inlet_positions")
        pattern = None if base.pattern is None else {k: float(v[0]) for k, v in base.pattern.items()}
        positions = base.inlet_positions[0]
        if pattern is not None:  # a child's stroke moves the pattern with it
            positions = pattern_positions(np.array([params["s_a"]]), pattern["s1"], pattern["ds1"], pattern["ds2"],
                                          base.pattern_pairs)[0]
        return positions.copy(), base.inlet_diameters[0].copy(), pattern, base.pattern_pairs
    if not isinstance(section, Mapping):
        p.error(("inlet_orifices",), section, "inlet_orifices: is a mapping (holes:, positions: + diameters:, "
                "or pattern: + diameter:)", doc.line("inlet_orifices"))
        return None
    for key in section:
        if key not in INLET_FORMS:
            p.error(("inlet_orifices", key), section[key], unknown_name_message("inlet_orifices key", str(key),
                    INLET_FORMS), doc.line("inlet_orifices", key))
    given = [k for k in ("holes", "positions", "pattern") if k in section]
    if len(given) != 1:
        p.error(("inlet_orifices",), given or None, "give exactly one of holes:, positions: or pattern: "
                f"({POSITION_MEANING})", doc.line("inlet_orifices"))
        return None
    if given[0] == "holes":
        return _hole_list(reading, section["holes"], info)
    if given[0] == "pattern":
        return _pattern(reading, section, params, info)
    return _position_lists(reading, section, info)


def _hole_list(reading, holes, info: dict):
    p, doc = reading.problems, reading.doc
    keys = ("inlet_orifices", "holes")
    if not isinstance(holes, Sequence) or isinstance(holes, str):
        p.error(keys, holes, "holes: is a list of {position:, diameter:}", doc.line(*keys))
        return None
    positions, diameters, units = [], [], set()
    for k, hole in enumerate(holes):
        if not isinstance(hole, Mapping) or not {"position", "diameter"} <= set(hole):
            p.error(keys + (k,), hole, "each hole is {position: ..., diameter: ...}", doc.line(*keys, k))
            continue
        for extra in set(hole) - set(HOLE_KEYS):
            p.error(keys + (k, extra), hole[extra], unknown_name_message("hole key", str(extra), HOLE_KEYS),
                    doc.line(*keys, k))
        x = reading.convert(hole["position"], "m", keys + (k, "position"))
        dia = reading.convert(hole["diameter"], "m", keys + (k, "diameter"))
        units.add(reading.file_unit(hole["diameter"], "m"))
        if x is not None and dia is not None:
            positions.append(x)
            diameters.append(dia)
    given = {str(h["provenance"]) for h in holes if isinstance(h, Mapping) and h.get("provenance")}
    prov = given.pop() if len(given) == 1 else reading.provenance
    info["inlet_positions"] = _info("inlet_positions", "m", prov, "inlet hole positions (" + POSITION_MEANING + ")")
    info["d1"] = _info("d1", "m", prov, "inlet orifice diameter", units.pop() if len(units) == 1 else "m")
    return np.array(positions, dtype=float), np.array(diameters, dtype=float), None, 3


def _position_lists(reading, section, info: dict):
    p, doc = reading.problems, reading.doc
    pos = _values(reading, section["positions"], ("inlet_orifices", "positions"))
    if "diameters" in section and "diameter" in section:
        p.error(("inlet_orifices",), None, "give diameters: (one per hole) or diameter: (every hole), not both",
                doc.line("inlet_orifices"))
        return None
    dkey = "diameters" if "diameters" in section else "diameter"
    if dkey not in section:
        p.error(("inlet_orifices", "diameters"), None, "the holes' diameters are missing (diameters: or diameter:)",
                doc.line("inlet_orifices"))
        return None
    dia = _values(reading, section[dkey], ("inlet_orifices", dkey))
    if pos is None or dia is None:
        return None
    if dia.size == 1:
        dia = np.full(pos.shape, dia[0])
    if dia.shape != pos.shape:
        p.error(("inlet_orifices", dkey), section[dkey], f"{dia.size} diameters for {pos.size} positions",
                doc.line("inlet_orifices", dkey))
        return None
    entry = section[dkey] if isinstance(section[dkey], Mapping) else {}
    prov = str(entry.get("provenance") or reading.provenance)
    pentry = section["positions"] if isinstance(section["positions"], Mapping) else {}
    info["inlet_positions"] = _info("inlet_positions", "m", str(pentry.get("provenance") or reading.provenance),
                                    "inlet hole positions (" + POSITION_MEANING + ")",
                                    _file_unit(reading, section["positions"]))
    info["d1"] = _info("d1", "m", prov, str(entry.get("description") or "inlet orifice diameter"),
                       _file_unit(reading, section[dkey]))
    return pos, dia, None, 3


def _pattern(reading, section, params: dict, info: dict):
    p, doc = reading.problems, reading.doc
    pat = section["pattern"]
    keys = ("inlet_orifices", "pattern")
    if not isinstance(pat, Mapping):
        p.error(keys, pat, "pattern: is {s1:, ds1:, ds2:, pairs:}", doc.line(*keys))
        return None
    values = {}
    for k in PATTERN_KEYS[:3]:
        if k not in pat:
            p.error(keys + (k,), None, f"the pattern needs {k}", doc.line(*keys))
            continue
        entry = pat[k]
        value, unit = (entry.get("value"), entry.get("unit")) if isinstance(entry, Mapping) else (entry, None)
        v = reading.convert(value, "m", keys + (k,), unit=unit)
        if v is not None:
            if v <= 0:
                p.error(keys + (k,), value, "must be > 0 (a distance along the rod)", doc.line(*keys, k))
            values[k] = v
            prov = entry.get("provenance") if isinstance(entry, Mapping) else None
            desc = entry.get("description", "") if isinstance(entry, Mapping) else ""
            info[k] = _info(k, "m", str(prov or reading.provenance), str(desc), reading.file_unit(value, "m", unit))
    for extra in set(pat) - set(PATTERN_KEYS):
        p.error(keys + (extra,), pat[extra], unknown_name_message("pattern key", str(extra), PATTERN_KEYS),
                doc.line(*keys, extra))
    pairs = pat.get("pairs", 3)
    if isinstance(pairs, bool) or not isinstance(pairs, int) or not 0 <= pairs <= 20:
        p.error(keys + ("pairs",), pairs, "pairs is a whole number of hole pairs, 0 .. 20", doc.line(*keys, "pairs"))
        return None
    if "diameter" not in section:
        p.error(("inlet_orifices", "diameter"), None, "the pattern's hole diameter is missing", doc.line(*keys))
        return None
    dia = _values(reading, section["diameter"], ("inlet_orifices", "diameter"))
    if len(values) < 3 or dia is None or "s_a" not in params:
        return None
    entry = section["diameter"] if isinstance(section["diameter"], Mapping) else {}
    info["d1"] = _info("d1", "m", str(entry.get("provenance") or reading.provenance),
                       str(entry.get("description") or "inlet orifice diameter"),
                       _file_unit(reading, section["diameter"]))
    positions = pattern_positions(np.array([params["s_a"]]), values["s1"], values["ds1"], values["ds2"], pairs)[0]
    diameters = np.broadcast_to(dia, positions.shape).copy() if dia.size in (1, positions.size) else None
    if diameters is None:
        p.error(("inlet_orifices", "diameter"), section["diameter"],
                f"one diameter, or one per hole ({positions.size})", doc.line("inlet_orifices", "diameter"))
        return None
    return positions, diameters, values, pairs


def outlet_holes(reading, data: Mapping, base, info: dict):
    """``(diameters, groups)`` of the outlet holes [m], or None."""
    p, doc = reading.problems, reading.doc
    section = data.get("outlet_orifices")
    if section is None:
        if base is None:
            p.error(("outlet_orifices",), None, "required section missing: the outlet holes, a list of "
                    "{symbol, count, diameter}", None)
            return None
        _inherit(base, info, tuple(base.outlet_groups), "outlet_diameters")
        return base.outlet_diameters[0].copy(), dict(base.outlet_groups)
    if not isinstance(section, Sequence) or isinstance(section, str):
        p.error(("outlet_orifices",), section, "outlet_orifices: is a list of {symbol, count, diameter}",
                doc.line("outlet_orifices"))
        return None
    diameters, groups = [], {}
    for k, entry in enumerate(section):
        keys = ("outlet_orifices", k)
        if not isinstance(entry, Mapping):
            p.error(keys, entry, "each outlet group is {symbol: d2, count: 2, diameter: 1.2 mm}", doc.line(*keys))
            continue
        allowed = ("symbol", "count", "diameter", "value", "unit", "provenance", "description")
        for extra in set(entry) - set(allowed):
            p.error(keys + (extra,), entry[extra], unknown_name_message("outlet key", str(extra), allowed),
                    doc.line(*keys))
        symbol = str(entry.get("symbol", f"d{k + 2}"))
        count = entry.get("count", 1)
        if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= 50:
            p.error(keys + ("count",), count, "count is a whole number of holes, 1 .. 50", doc.line(*keys))
            continue
        value = entry.get("diameter", entry.get("value"))
        if value is None:
            p.error(keys, entry, "the group's diameter is missing (diameter:)", doc.line(*keys))
            continue
        dia = reading.convert(value, "m", keys + ("diameter",), unit=entry.get("unit"))
        if dia is None:
            continue
        if symbol in groups:
            p.error(keys + ("symbol",), symbol, "each outlet group needs its own symbol", doc.line(*keys))
            continue
        groups[symbol] = tuple(range(len(diameters), len(diameters) + count))
        diameters += [dia] * count
        info[symbol] = _info(symbol, "m", str(entry.get("provenance") or reading.provenance),
                             "outlet orifice diameter", reading.file_unit(value, "m", entry.get("unit")))
    return np.array(diameters, dtype=float), groups


def shims(reading, data: Mapping, base, info: dict, params: Mapping | None = None):
    """``(thicknesses, symbols, lift table or None, encoded stack or None)`` of the shim stack [m], face to
    clamp, or None (the encoded stack: :func:`workbench.shim.variation.encode_stack`, for a stack as built)."""
    p, doc = reading.problems, reading.doc
    section = data.get("shim_stack")
    if section is None:
        if base is None:
            p.error(("shim_stack",), None, "required section missing: the shim stack (thicknesses:, face to clamp)",
                    None)
            return None
        _inherit(base, info, base.shim_symbols, "shim_thicknesses")
        table, row = base.params.get(LIFT_TABLE), base.params.get("valve_stack")
        return (base.shim_thicknesses[0].copy(), base.shim_symbols, None if table is None else table[0],
                None if row is None else row[0])
    if isinstance(section, Mapping) and "shims" in section:
        return _as_built(reading, section, params, info)
    if not isinstance(section, Mapping) or "thicknesses" not in section:
        p.error(("shim_stack",), section, "shim_stack: needs thicknesses: (equal-radius shims, face to clamp) or "
                "shims: with clamp_radius: (the stack as built, each shim its diameter and thickness)",
                doc.line("shim_stack"))
        return None
    for extra in set(section) - {"thicknesses"}:
        p.error(("shim_stack", extra), section[extra], unknown_name_message("shim_stack key", str(extra),
                ["thicknesses"]), doc.line("shim_stack", extra))
    entry = section["thicknesses"]
    h = _values(reading, entry, ("shim_stack", "thicknesses"))
    if h is None:
        return None
    symbols = list(entry.get("symbols", [])) if isinstance(entry, Mapping) else []
    if len(symbols) != h.size:
        if symbols:
            p.error(("shim_stack", "thicknesses", "symbols"), symbols, f"{len(symbols)} symbols for {h.size} shims",
                    doc.line("shim_stack", "thicknesses"))
        symbols = [f"h{k + 1}" for k in range(h.size)]
    prov = str(entry.get("provenance") or reading.provenance) if isinstance(entry, Mapping) else reading.provenance
    for s in symbols:
        info[s] = _info(s, "m", prov, "shim thickness", _file_unit(reading, entry))
    return h, symbols, None, None


def _as_built(reading, section: Mapping, params: Mapping, info: dict):
    """A stack as built (shims of their own diameters, clamp, preload, stop): the thicknesses, and the
    valve's lift-pressure table from the stack's contact mechanics (:mod:`workbench.shim.contact`);
    an equal-radius stack without preload or stop keeps eq. (17) (no table)."""
    from workbench.damper.valve import LIFT_KNOTS
    from workbench.errors import InputError
    from workbench.shim import kernel_lift_table, shim_stack_from_mapping
    from workbench.shim.variation import encode_stack

    p, doc = reading.problems, reading.doc
    E, nu = params.get("E", 200e9), params.get("nu", 0.3)
    try:
        stack = shim_stack_from_mapping(section, youngs_modulus=float(E), poisson_ratio=float(nu))
    except InputError as exc:
        p.error(("shim_stack",), None, str(exc), doc.line("shim_stack"))
        return None
    for name, value, what in (("r0", stack.clamp_radius, "the stack's clamp radius"),
                              ("r_s", float(np.max(stack.outer_radii)), "the largest shim's radius")):
        if name in params and abs(params[name] - value) > 1e-9:
            p.error(("parameters", name), params[name], f"must equal {what} in shim_stack ({value * 1e3:g} mm): "
                    f"set {name} to {value * 1e3:g} mm or change the stack", doc.line("parameters", name))
    h = np.asarray(stack.thicknesses, dtype=float)
    symbols = [f"h{k + 1}" for k in range(h.size)]
    prov = str(section.get("provenance") or reading.provenance)
    for s in symbols:
        info[s] = _info(s, "m", prov, "shim thickness (stack as built)", "mm")
    try:
        table = kernel_lift_table(stack, LIFT_KNOTS)
    except (InputError, ValueError, ArithmeticError) as exc:
        p.error(("shim_stack",), None, f"the stack's lift curve cannot be computed: {exc}", doc.line("shim_stack"))
        return None
    return h, symbols, table, encode_stack(stack)

"""A design written back as a parameter file, and what differs between a design and its base.

:func:`parameter_file` turns one design (a batch of one) into the layout of the built-in
parameter sets (``workbench/damper/parameters/j6h36_02_00.yaml``): every value in SI units with
its unit, provenance and description, so that :func:`workbench.damper.load_design` (and a study's
``design.base:``) reads it back. A calibration uses it to hand its result on: each calibrated
value carries where it came from, every other value keeps the base's provenance.

:func:`changes_from_base` lists the scalar parameters in which a design differs from its base
(for report titles such as "J6H36-02-00 with d0 = 0.0007 m (base 0.0006 m)").
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import yaml

from workbench.damper import DamperDesigns, pattern_positions
from workbench.damper.design import PATTERN_NAMES
from workbench.errors import InputError

__all__ = ["parameter_file", "parameter_file_text", "changes_from_base"]


def _entry(design: DamperDesigns, name: str, value: float, provenance: Mapping[str, str]) -> dict:
    info = design.info.get(name)
    out = {"value": float(value), "unit": info.unit if info else "",
           "provenance": provenance.get(name, info.provenance if info else "")}
    if info is not None and info.description:
        out["description"] = info.description
    return out


def _inlets(design: DamperDesigns, provenance: Mapping[str, str]) -> dict:
    positions = design.inlet_positions[0]
    diameters = design.inlet_diameters[0]
    open_ = np.isfinite(positions)
    d = np.unique(diameters[open_])
    if d.size > 1:  # holes of several diameters: the list of holes, each with its own
        prov = provenance.get("inlet_positions", design.info["inlet_positions"].provenance
                              if "inlet_positions" in design.info else "design's inlet holes")
        return {"holes": [{"position": {"value": float(x), "unit": "m"}, "diameter": {"value": float(dd), "unit": "m"},
                           "provenance": prov} for x, dd in zip(positions[open_], diameters[open_])]}
    d1 = float(d[0]) if d.size else float(design.value("d1")[0])
    out: dict = {}
    if design.pattern is not None:
        pat = {k: float(design.pattern[k][0]) for k in PATTERN_NAMES}
        from_pattern = pattern_positions(design.params["s_a"][:1], pat["s1"], pat["ds1"], pat["ds2"],
                                         design.pattern_pairs)[0]
        if from_pattern.shape == positions.shape and np.allclose(from_pattern, positions, rtol=0, atol=1e-12):
            out["pattern"] = {k: _entry(design, k, pat[k], provenance) for k in PATTERN_NAMES}
            out["pattern"]["pairs"] = int(design.pattern_pairs)
    if "pattern" not in out:
        out["positions"] = {"value": [float(p) for p in positions[open_]], "unit": "m",
                            "provenance": provenance.get("inlet_positions", "design's inlet-hole positions")}
    out["diameter"] = {"symbol": "d1", **_entry(design, "d1", d1, provenance)}
    return out


def parameter_file(design: DamperDesigns, *, name: str, source: str,
                   provenance: Mapping[str, str] | None = None) -> dict:
    """One design as the content of a parameter file (the layout of the built-in sets).

    Parameters
    ----------
    design : DamperDesigns
        A batch of one design.
    name : str
        The name the file gives the design.
    source : str
        Where the parameter set comes from (the file's ``source``).
    provenance : mapping name -> str, optional
        Provenance of the named values; every other value keeps the design's own.

    Returns
    -------
    dict
        Keys ``name``, ``source``, ``parameters``, ``inlet_orifices``, ``outlet_orifices``,
        ``shim_stack`` (values in SI units), ready for :func:`parameter_file_text`.

    Raises
    ------
    InputError
        A batch of more than one design, or inlet holes of several diameters (the layout has
        one ``d1``).
    """
    if design.n != 1:
        raise InputError(f"a parameter file holds one design, got a batch of {design.n}")
    provenance = dict(provenance or {})
    from workbench.damper.stack_batch import stack_section

    params = {k: _entry(design, k, v[0], provenance) for k, v in design.params.items() if np.ndim(v) == 1}
    outlets = []
    for symbol, idx in design.outlet_groups.items():
        outlets.append({"symbol": symbol, "count": len(idx),
                        **_entry(design, symbol, design.outlet_diameters[0, idx[0]], provenance)})
    h = design.shim_thicknesses[0]
    keep = np.isfinite(h)
    symbols = [s for s, k in zip(design.shim_symbols, keep) if k] or [f"h{i + 1}" for i in range(int(keep.sum()))]
    first = design.info.get(symbols[0]) if symbols else None
    shims = {"symbols": symbols, "value": [float(x) for x in h[keep]], "unit": first.unit if first else "m",
             "provenance": provenance.get("shim_stack", first.provenance if first else "")}
    first_prov = design.info[symbols[0]].provenance if symbols and symbols[0] in design.info else ""
    as_built = stack_section(design, 0, provenance.get("shim_stack", first_prov))  # a stack as built stays one
    return {"file": "damper_design", "name": name, "source": source, "parameters": params,
            "inlet_orifices": _inlets(design, provenance),
            "outlet_orifices": outlets, "shim_stack": as_built or {"thicknesses": shims}}


def parameter_file_text(content: dict, header: list[str] | tuple[str, ...] = ()) -> str:
    """YAML text of :func:`parameter_file` content, with ``#`` comment lines on top."""
    body = yaml.safe_dump(content, sort_keys=False, allow_unicode=True, width=160, default_flow_style=None)
    return "".join(f"# {line}\n" for line in header) + body


def changes_from_base(design: DamperDesigns, base: DamperDesigns, rtol: float = 1e-12) -> dict:
    """The scalar parameters in which ``design`` differs from ``base`` (both batches of one).

    Returns
    -------
    dict name -> (value, base value, unit)
        In SI units, in the order of the design's parameters.
    """
    out = {}
    for k, v in design.params.items():
        if k not in base.params or np.ndim(v) != 1:
            continue
        a, b = float(v[0]), float(base.params[k][0])
        if a != b and not (np.isfinite(a) and np.isfinite(b) and abs(a - b) <= rtol * max(abs(a), abs(b))):
            info = design.info.get(k)
            out[k] = (a, b, info.unit if info and info.unit != "1" else "")
    return out

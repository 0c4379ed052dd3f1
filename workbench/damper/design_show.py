"""A resolved design as a table: every value in SI and in the unit its file wrote it in, with its source.

``workbench design show FILE`` prints :func:`design_text`; reports use :func:`design_rows` and
:func:`not_set_by_file` (the values a file inherited or took from the schema's defaults).
"""

from __future__ import annotations

import numpy as np

from workbench.units import from_si

INHERITED = "inherited from "
SCHEMA_DEFAULT = "default of the design-file schema"


def in_file_unit(value_si: float, si_unit: str, unit: str) -> str:
    """``value_si`` written in ``unit`` (e.g. "32 mPa s"), or "" where that is SI already or cannot be shown."""
    if not unit or unit == si_unit or not np.isfinite(value_si):
        return ""
    try:
        return f"{from_si(value_si, si_unit, unit):.6g} {unit}"
    except Exception:  # noqa: BLE001 - a display nicety; the SI value is always shown
        return ""


def design_rows(design) -> list[dict]:
    """One row per value of design 0: ``key``, ``si`` (text), ``file`` (in the file's unit), ``source``."""
    rows = []
    for name, values in design.params.items():
        if np.ndim(values) > 1:  # a table (the as-built stack's lift curve), not a value
            continue
        info = design.info.get(name)
        unit = info.unit if info else ""
        v = float(np.asarray(values)[0])
        rows.append({"key": f"parameters.{name}", "si": f"{v:.6g} {unit}".strip(),
                     "file": in_file_unit(v, unit, info.file_unit if info else ""),
                     "source": info.provenance if info else ""})
    for name, values in (design.pattern or {}).items():  # the paper's pattern (eq. 12) that made the holes
        info = design.info.get(name)
        v = float(np.asarray(values)[0])
        rows.append({"key": f"inlet_orifices.pattern.{name}", "si": f"{v:.6g} m",
                     "file": in_file_unit(v, "m", info.file_unit if info else ""),
                     "source": info.provenance if info else ""})
    pos_info, dia_info = design.info.get("inlet_positions"), design.info.get("d1")
    for k, (x, dia) in enumerate(zip(design.inlet_positions[0], design.inlet_diameters[0])):
        info = pos_info or dia_info
        fu = (dia_info.file_unit if dia_info else "") or (info.file_unit if info else "")
        rows.append({"key": f"inlet_orifices.holes[{k}]", "si": f"position {x:.6g} m, diameter {dia:.6g} m",
                     "file": (f"position {from_si(x, 'm', fu):.6g} {fu}, diameter {from_si(dia, 'm', fu):.6g} {fu}"
                              if fu and fu != "m" else ""),
                     "source": info.provenance if info else ""})
    n_out = design.outlet_diameters.shape[1]
    symbols = [f"outlet {j + 1}" for j in range(n_out)]
    for sym, indices in design.outlet_groups.items():
        for j in indices:
            symbols[j] = sym
    for j, dia in enumerate(design.outlet_diameters[0]):
        sym = symbols[j]
        info = design.info.get(sym)
        fu = info.file_unit if info else ""
        rows.append({"key": f"outlet_orifices[{j}]", "si": f"{sym}: diameter {dia:.6g} m",
                     "file": in_file_unit(dia, "m", fu), "source": info.provenance if info else ""})
    for j, h in enumerate(design.shim_thicknesses[0]):
        sym = design.shim_symbols[j] if j < len(design.shim_symbols) else f"h{j + 1}"
        info = design.info.get(sym)
        fu = info.file_unit if info else ""
        rows.append({"key": f"shim_stack.thicknesses[{j}]", "si": f"{sym}: {h:.6g} m", "file": in_file_unit(h, "m", fu),
                     "source": info.provenance if info else ""})
    return rows


def not_set_by_file(design) -> list[tuple[str, str]]:
    """``(name, provenance)`` of every value the design's file did not set itself (inherited or default)."""
    return [(name, info.provenance) for name, info in design.info.items()
            if info.provenance.startswith(INHERITED) or info.provenance.startswith(SCHEMA_DEFAULT)]


def design_text(design) -> str:
    """The resolved design as plain text (a table a terminal shows), in SI and the file's units."""
    rows = design_rows(design)
    widths = [max(len(r[c]) for r in rows + [{"key": "key", "si": "SI", "file": "as written"}])
              for c in ("key", "si", "file")]
    head = [f"design {design.name}", "",
            f"{'key':<{widths[0]}}  {'SI':<{widths[1]}}  {'as written':<{widths[2]}}  source"]
    body = [f"{r['key']:<{widths[0]}}  {r['si']:<{widths[1]}}  {r['file']:<{widths[2]}}  {r['source']}" for r in rows]
    missing = not_set_by_file(design)
    tail = ["", f"{len(missing)} value(s) not set by the file itself (inherited or schema defaults):"
            if missing else "every value is set by the file itself."]
    tail += [f"  {name}: {prov}" for name, prov in missing]
    return "\n".join(head + body + tail)

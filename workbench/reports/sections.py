"""Report sections every study kind writes the same way: sources, assumptions, failures,
provenance of the design. Each returns Markdown lines built from data, never literals."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path

import pandas as pd

from workbench.reports.display import number

ROOT = Path(__file__).resolve().parents[2]  # the checkout: sources are named relative to it


def relative_path(path: str | Path) -> str:
    """A path as a reader can find it: relative to the repository (or the current folder), never
    a machine path such as /home/... when it can be avoided."""
    p = Path(path).resolve()
    for base in (ROOT, Path.cwd().resolve()):
        try:
            return p.relative_to(base).as_posix()
        except ValueError:
            continue
    return p.name


def sources_section(sources: Iterable[str], title: str = "Sources") -> list[str]:
    """``## Sources`` with one bullet per source."""
    items = [s for s in sources if s]
    return [f"## {title}", ""] + [f"- {s}" for s in items] + [""] if items else []


def assumptions_section(provenance: pd.DataFrame | None, extra: Iterable[str] = (), *,
                        title: str = "Assumptions") -> list[str]:
    """``## Assumptions``: every design parameter whose provenance says "assumed" (from a
    parameter table with columns ``name``, ``value``, ``unit``, ``provenance``), then ``extra``."""
    lines = [f"## {title}", ""]
    if provenance is not None and len(provenance):
        cols = {c.lower(): c for c in provenance.columns}
        prov_col = cols.get("provenance") or cols.get("source")
        name_col = cols.get("name") or cols.get("parameter") or provenance.columns[0]
        if prov_col is not None:
            assumed = provenance[provenance[prov_col].astype(str).str.contains("assum", case=False)]
            for _, r in assumed.iterrows():
                unit = f" {r[cols['unit']]}" if "unit" in cols and str(r[cols["unit"]]) not in ("", "nan") else ""
                value = f" = {number(r[cols['value']])}{unit}" if "value" in cols else ""
                lines.append(f"- `{r[name_col]}`{value}: {r[prov_col]}")
    lines += [f"- {e}" for e in extra if e]
    return lines + [""] if len(lines) > 2 else []


def failures_section(counts: Mapping[str, int], total: int, what: str = "designs") -> list[str]:
    """``## Numerical failures``: how many of ``total`` failed, per pass; says so when none did."""
    failed = {k: int(v) for k, v in counts.items() if int(v) > 0}
    if not failed:
        return ["## Numerical failures", "", f"None: every one of the {total} {what} converged.", ""]
    lines = ["## Numerical failures", ""]
    for k, v in failed.items():
        lines.append(f"- {k}: {v} of {total} {what} did not converge ({number(100 * v / max(total, 1), 2)} %); "
                     "they are left out of the statistics and counted here.")
    return lines + [""]


def design_title(name: str, overrides: Mapping[str, tuple[float, float, str]] | None = None) -> str:
    """"J6H36-02-00 with d0 = 0.70 mm (base 0.60 mm)": a design's name with every override and its
    base value. ``overrides``: {parameter: (value, base value, display unit)} in display units."""
    if not overrides:
        return name
    def unit(u: str) -> str:
        return " " + u if u and u != "1" else ""

    parts = [f"{k} = {number(v, 4)}{unit(u)} (base {number(b, 4)}{unit(u)})" for k, (v, b, u) in overrides.items()]
    return f"{name} with " + ", ".join(parts)


NOT_SET_BY_FILE = ("inherited from ", "default of the design-file schema")


def inherited_values_section(provenance: Iterable[tuple[str, str]], design_name: str) -> list[str]:
    """``## Values the design file did not set``: every inherited or schema-default value, by name.

    ``provenance``: (name, provenance) of every value of the design."""
    rows = [(name, str(p)) for name, p in provenance if str(p).startswith(NOT_SET_BY_FILE)]
    lines = ["## Values the design file did not set", ""]
    if not rows:
        return lines + [f"None: every value of {design_name} is set in its own design file.", ""]
    lines.append(f"{len(rows)} value(s) of {design_name} come from elsewhere than its own file:")
    lines.append("")
    lines += [f"- `{name}`: {prov}" for name, prov in rows]
    return lines + [""]

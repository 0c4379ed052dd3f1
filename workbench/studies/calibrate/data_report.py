"""The ``calibrate`` report's data section: per file what was read, the raw loops, what was dropped and why.

Every number is formatted from the :class:`~workbench.studies.calibrate.data.BenchData` of the
:class:`~workbench.studies.calibrate.result.Result`.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from workbench.reports import ReportWriter
from workbench.reports.display import number
from workbench.reports.plotting import pyplot
from workbench.reports.sections import relative_path
from workbench.studies.calibrate.result import Result

_CONDITION_UNITS = {"temperature": ("degC", 1.0), "amplitude": ("mm", 1e3), "frequency": ("Hz", 1.0)}


def data_words(result: Result) -> str:
    """The bench data as the study names it (the SI file, or the rig files)."""
    data = result.data
    if len(data.files) == 1:
        return relative_path(data.first_file)
    return f"{len(data.files)} bench files ({data.label})"


def _rate(result: Result, tests) -> str:
    by_id = {t.test_id: t for t in result.data.tests}
    rates = [1.0 / float(np.median(np.diff(by_id[tid].t))) for tid in tests if tid in by_id]
    if not rates:
        return "—"
    lo, hi = min(rates), max(rates)
    return f"{number(lo, 4)} Hz" if np.isclose(lo, hi, rtol=1e-3) else f"{number(lo, 4)}–{number(hi, 4)} Hz"


def _conversions(record) -> str:
    parts = []
    for c in record.columns:
        if c["role"] == "test_id":
            continue
        conv = "as SI" if c["unit"] == c["si_unit"] and c["offset"] == 0.0 else (
            f"{c['unit']} → {c['si_unit']} (× {number(c['scale'], 6)}" + (f" + {number(c['offset'], 6)}" if c["offset"]
                                                                          else "") + ")")
        sign = "" if c["sign"] == "as written" else f", {c['sign']}"
        parts.append(f"{c['header']}: {conv}{sign}")
    return "; ".join(parts)


def _conditions(record) -> str:
    out = []
    for tid, cond in record.conditions.items():
        items = [f"{name} {number(value * _CONDITION_UNITS[name][1], 4)} {_CONDITION_UNITS[name][0]} ({source})"
                 for name, (value, source) in cond.items()]
        if items:
            out.append((f"{tid}: " if len(record.conditions) > 1 else "") + ", ".join(items))
    return "; ".join(out) or "none stated"


def files_table(result: Result) -> pd.DataFrame:
    """One row per file read: tests, rows, rows used and dropped, sample rate, format, units converted, conditions."""
    rows = []
    for r in result.data.files:
        rows.append({"file": relative_path(r.path), "tests": ", ".join(r.tests), "data rows": r.rows,
                     "rows used": int(r.lines.size), "rows dropped": len(r.dropped), "sample rate": _rate(result, r.tests),
                     "format": f"{r.encoding}, delimiter {r.delimiter!r}, decimal {r.decimal!r}, header line "
                               f"{r.header_line}",
                     "units converted": _conversions(r), "conditions": _conditions(r)})
    return pd.DataFrame(rows)


def raw_loops_figure(result: Result, out: ReportWriter) -> str:
    """Force against displacement of every file as written (its own units and signs), before any conversion."""
    plt = pyplot()
    files = result.data.files
    fig, axes = plt.subplots(1, len(files), figsize=(min(4.2 * len(files), 12), 3.6), squeeze=False)
    for ax, r in zip(axes[0], files):
        cols = {c["role"]: c for c in r.columns}
        x, f = r.raw["displacement"], r.raw["force"]
        if "time" in r.raw:  # one line per test: break where the time starts again
            breaks = np.flatnonzero(np.diff(r.raw["time"]) <= 0) + 1
            x, f = np.insert(x, breaks, np.nan), np.insert(f, breaks, np.nan)
        ax.plot(x, f, lw=0.7)
        ax.set(xlabel=f"{cols['displacement']['header']} (as written)", ylabel=f"{cols['force']['header']} (as written)",
               title=r.path.name)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    out.figure("raw_loops", fig)
    return "raw_loops.png"


def _dropped_lines(result: Result) -> list[str]:
    out = []
    for r in result.data.files:
        if not r.dropped:
            continue
        shown = "; ".join(f"line {line}: {why}" for line, why in r.dropped[:10])
        more = f"; and {len(r.dropped) - 10} more" if len(r.dropped) > 10 else ""
        out.append(f"- `{relative_path(r.path)}`: {len(r.dropped)} row(s) dropped — {shown}{more}")
    return out


def warning_sentences(result: Result) -> list[str]:
    """Every warning of the data and of its plausibility against the design, one sentence each."""
    return [f"{relative_path(p.file)}: {p.where}: {p.message}" if p.where else f"{relative_path(p.file)}: {p.message}"
            for p in result.data.warnings]


def lines(result: Result, md_files: str, raw_figure: str) -> list[str]:
    """The report's data section (Markdown lines, without its title)."""
    data = result.data
    out = [f"Read {len(data.tests)} test(s) from {len(data.files)} file(s) ({data.label}); every value converted to "
           "SI and to the workbench's signs (x grows as the damper extends, force positive in tension) before the "
           "fit. Checked against the design before fitting: strokes within s_a/2, forces within the rating, time "
           "increasing without repeats or jumps, enough samples per excitation cycle, stated conditions against "
           "the record. Per file (`data_files.csv`):", "", md_files, "",
           f"The raw loops, force against displacement as each file holds them (its units and signs): "
           f"`{raw_figure}`.", ""]
    dropped = _dropped_lines(result)
    out += (["**Rows dropped**, and why:", "", *dropped, ""] if dropped else
            ["No row was dropped: every data row below each header was used.", ""])
    warnings = warning_sentences(result)
    out += (["**Warnings** about the data (none stops the calibration):", "", *(f"- {w}" for w in warnings), ""]
            if warnings else ["The data raised no warning.", ""])
    for r in data.files:
        meta = "\n".join(r.metadata) if r.metadata else "(no metadata lines)"
        out += [f"Metadata of `{relative_path(r.path)}` (the lines above its header, as written):", "",
                "```text\n" + meta + "\n```", ""]
    return out

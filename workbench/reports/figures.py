"""Figures several study kinds draw: one implementation each, labelled the same everywhere.

Every function takes plain arrays in SI units (metres, newtons, seconds) and converts to display
units (mm, kN, N) itself, so a figure reads the same in every report:

- :func:`fx_loop_figure`: the F-x loop (kN against mm) with the compression stroke in detail
  (force magnitude in N, where the shim-stack valve plateau of a few hundred newtons is visible),
  target envelopes on their branch and the inlet-hole positions;
- :func:`mark_holes`: the inlet-hole positions as vertical lines with one legend entry.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np

from workbench.reports.display import number
from workbench.reports.plotting import pyplot


@dataclasses.dataclass(frozen=True)
class LoopCurve:
    """One loop to draw: displacement ``x`` [m], force ``force`` [N] (tension positive) and velocity
    ``v`` [m/s] (its sign picks the compression samples), with matplotlib ``style`` keywords."""

    label: str
    x: np.ndarray
    force: np.ndarray
    v: np.ndarray
    style: dict = dataclasses.field(default_factory=dict)
    markers: bool = False  # points (measured data) instead of a line


@dataclasses.dataclass(frozen=True)
class EnvelopeBand:
    """A target envelope to shade: ``x`` [m], ``lower`` / ``upper`` [N] (signed), on ``branch``."""

    label: str
    x: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    branch: str = "extension"


def format_value(value, digits: int = 4) -> str:
    """A number for report prose: ``digits`` significant figures in fixed notation (the reports'
    display policy, :func:`workbench.reports.display.number`), empty for None/NaN."""
    if value is None or (isinstance(value, float) and not np.isfinite(value)):
        return ""
    return number(float(value), digits)


def mark_holes(ax, positions_m: Sequence[float], *, label: str = "inlet-hole positions", scale: float = 1e3) -> None:
    """Vertical dotted lines at the inlet-hole positions [m] (drawn in mm), one legend entry."""
    first = True
    for p in positions_m:
        if np.isfinite(p):
            ax.axvline(p * scale, color="0.55", ls=":", lw=0.8, label=label if first else None)
            first = False


#: an envelope side beyond this [N] is unbounded (stored as +-1e12 N)
UNBOUNDED_N = 1e11


def finite_bounds(lower, upper) -> list[np.ndarray]:
    """The bounded values of an envelope's sides [N]."""
    return [np.asarray(b, float)[np.abs(np.asarray(b, float)) < UNBOUNDED_N] for b in (lower, upper)]


def envelope_bounds(lower, upper, *, far: float) -> tuple[np.ndarray, np.ndarray]:
    """An envelope's sides as drawn: finite bounds exactly as they are, an unbounded side at
    ``far`` (beyond the axis, which the figure clips instead of the data)."""
    lo, hi = np.asarray(lower, float), np.asarray(upper, float)
    return np.where(np.abs(lo) < UNBOUNDED_N, lo, -far), np.where(np.abs(hi) < UNBOUNDED_N, hi, far)


def legend_below(ax, ncol: int = 2, fontsize: int = 8) -> None:
    """The legend under the axes, outside the data it would otherwise cover."""
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=fontsize, loc="upper center", bbox_to_anchor=(0.5, -0.18), ncol=ncol, frameon=False)


def legend_right(ax, fontsize: int = 8) -> None:
    """The legend right of the axes (for panels stacked in a column), outside the data."""
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=fontsize, loc="center left", bbox_to_anchor=(1.01, 0.5), frameon=False)


def _draw(ax, c: LoopCurve, x, y):
    if c.markers:
        ax.plot(x, y, ".", ms=2, label=c.label, **({"color": "0.6"} | c.style))
    else:
        ax.plot(x, y, label=c.label, **c.style)


def fx_loop_figure(curves: Sequence[LoopCurve], *, title: str, envelopes: Sequence[EnvelopeBand] = (),
                   holes_m: Sequence[float] = (), compression_detail: bool = True):
    """The F-x loop (left, F [kN] against x [mm]) and, if ``compression_detail``, the compression
    stroke alone (right, force magnitude |F| [N] — positive numbers — against x [mm]).

    Returns the matplotlib figure (the caller writes it with the report writer)."""
    plt = pyplot()
    ncols = 2 if compression_detail else 1
    fig, axes = plt.subplots(1, ncols, figsize=(6.5 * ncols, 4.8), squeeze=False)
    ax_loop = axes[0, 0]
    for c in curves:
        _draw(ax_loop, c, np.asarray(c.x) * 1e3, np.asarray(c.force) / 1e3)
    reach = max([float(np.nanmax(np.abs(c.force))) for c in curves] + [1.0])
    spans = [float(np.nanmin(c.force)) for c in curves] + [float(np.nanmax(c.force)) for c in curves] + [0.0]
    for e in envelopes:
        if compression_detail and e.branch == "compression":
            continue  # drawn on the compression panel, where its scale of newtons is visible
        lo, hi = envelope_bounds(e.lower, e.upper, far=100.0 * reach)
        spans += [float(v) for b in finite_bounds(e.lower, e.upper) for v in (np.min(b, initial=0.0),
                                                                                np.max(b, initial=0.0))]
        ax_loop.fill_between(e.x * 1e3, lo / 1e3, hi / 1e3, alpha=0.15, color="tab:green",
                             label=f"envelope {e.label} ({e.branch})")
    mark_holes(ax_loop, holes_m)
    ax_loop.axhline(0.0, color="0.3", lw=0.5)
    # the axis (not the envelope) is clipped: it holds the curves and every finite envelope bound
    pad = 0.06 * (max(spans) - min(spans))
    ax_loop.set_ylim((min(spans) - pad) / 1e3, (max(spans) + pad) / 1e3)
    ax_loop.set(xlabel="damper displacement x [mm] (extension →)", ylabel="damper force F [kN] (tension +)",
                title=title)
    if compression_detail:
        ax_c = axes[0, 1]
        top = 1.0
        for c in curves:
            m = np.asarray(c.v) < 0
            x = np.where(m, np.asarray(c.x) * 1e3, np.nan)  # NaN breaks the line between strokes
            y = np.where(m, -np.asarray(c.force), np.nan)
            _draw(ax_c, c, x, y)
            top = max(top, float(np.nanmax(y, initial=0.0)) if m.any() else 0.0)
        for e in envelopes:
            if e.branch == "compression":
                top = max([top] + [float(np.max(np.abs(b), initial=0.0)) for b in finite_bounds(e.lower, e.upper)])
                lo, hi = envelope_bounds(-e.upper, -e.lower, far=100.0 * top)
                ax_c.fill_between(e.x * 1e3, np.maximum(lo, 0.0), hi, alpha=0.15, color="tab:green",
                                  label=f"envelope {e.label}")
        ax_c.set_ylim(0.0, 1.15 * top)  # magnitudes from zero to above the curves and every finite bound
        ax_c.set(xlabel="damper displacement x [mm]", ylabel="compression force |F| [N]",
                 title="compression stroke (shim-stack valve plateau)")
    for ax in axes[0]:
        ax.grid(alpha=0.3)
        legend_below(ax)
    fig.tight_layout()
    return fig

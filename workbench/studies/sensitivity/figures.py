"""The figures of a sensitivity study's report, each a module-level builder the report writer
runs in its figure workers (:meth:`~workbench.reports.writer.ReportWriter.plot`): arguments from
the :class:`~.result.Result`, a matplotlib figure back. Display units as the report's tables.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from workbench.reports.display import number
from workbench.reports.figures import LoopCurve, fx_loop_figure, legend_below
from workbench.reports.plotting import pyplot
from workbench.reports.writer import laid_out
from workbench.sensitivity.methods import display_unit
from workbench.studies.schema import BIG_FORCE
from workbench.studies.sensitivity.result import Result


def percent(p: float) -> str:
    """A share as a percentage for labels and prose: 0.95 -> "95"."""
    return f"{number(100 * p)}"


#: parameters drawn per output in the indices figure (largest ST first; all in the tables)
INDICES_TOP = 8


def _label_inches(labels, fontsize: float) -> float:
    """The width [inch] a column of tick labels takes (DejaVu Sans: ~0.6 em per character)."""
    return 0.6 * fontsize / 72 * max((len(str(t)) for t in labels), default=1)


def indices_figure(idx: pd.DataFrame, conf_level: float, top: int = INDICES_TOP):
    """One panel per output: ``S1`` and ``ST`` with their bootstrap intervals for the output's
    ``top`` parameters of largest ``ST``, the largest at the top."""
    plt = pyplot()
    outputs = list(dict.fromkeys(idx["output"]))
    k = min(top, int(idx.groupby("output").size().max()))
    ncol = min(2, len(outputs))
    nrow = math.ceil(len(outputs) / ncol)
    panel, gap = 0.24 * k + 0.35, 0.75  # inches: the bars, the space for the next panel's title and ticks
    height = nrow * panel + (nrow - 1) * gap + 1.25
    labels = _label_inches(idx["parameter"], 8) + 0.2
    width = 10.0
    fig, axes = plt.subplots(nrow, ncol, figsize=(width, height), squeeze=False)
    for ax, out in zip(axes.flat, outputs):
        sub = idx[idx["output"] == out].sort_values("ST", ascending=False, kind="stable").head(k)[::-1]
        y = np.arange(len(sub))
        ax.barh(y - 0.2, sub["S1"], 0.4, xerr=sub["S1_conf"], label="first order S1", color="#4c72b0", capsize=2)
        ax.barh(y + 0.2, sub["ST"], 0.4, xerr=sub["ST_conf"], label="total ST", color="#dd8452", capsize=2)
        ax.set_yticks(y, sub["parameter"])
        ax.set_ylim(-0.6, k - 0.4)
        ax.tick_params(labelsize=8)
        ax.axvline(0, color="k", lw=0.6)
        ax.set_title(out, fontsize=9)
    for ax in list(axes.flat)[len(outputs):]:
        ax.set_visible(False)
    fig.supxlabel(f"Sobol index [-] (bars: {percent(conf_level)} % bootstrap interval)", fontsize=10,
                  y=0.35 / height, va="bottom")
    fig.legend(*axes[0, 0].get_legend_handles_labels(), loc="lower center", ncol=2, fontsize=8, frameon=False)
    fig.subplots_adjust(left=labels / width, right=1 - 0.15 / width, bottom=0.95 / height, top=1 - 0.3 / height,
                        wspace=(labels + 0.2) / ((width - labels - 0.15) / ncol), hspace=gap / panel)
    return laid_out(fig)


#: parameters drawn per output in the convergence figure (largest final ST first)
CONVERGENCE_TOP = 4


def convergence_figure(conv: pd.DataFrame, top: int = CONVERGENCE_TOP):
    """One panel per output: ``ST`` (solid, its bootstrap interval shaded) and ``S1`` (dashed) of
    the output's ``top`` parameters (by final ``ST``) on the nested prefixes N. A parameter has one
    colour in every panel."""
    from matplotlib.ticker import FixedFormatter, FixedLocator, NullLocator

    plt = pyplot()
    outputs = list(dict.fromkeys(conv["output"]))
    final = conv[conv["N"] == conv["N"].max()].sort_values("ST", ascending=False, kind="stable")
    keep = {o: list(final.loc[final["output"] == o, "parameter"][:top]) for o in outputs}
    shown = list(dict.fromkeys(p for o in outputs for p in keep[o]))
    style = {p: {"color": f"C{i % 10}", "marker": "os^"[i // 10 % 3]} for i, p in enumerate(shown)}
    ns = sorted(conv["N"].unique())
    ncol = min(2, len(outputs))
    nrow = math.ceil(len(outputs) / ncol)
    height = 2.3 * nrow + 0.9  # inches: the panels, the axis label and the legend
    fig, axes = plt.subplots(nrow, ncol, figsize=(10, height), sharex=True, squeeze=False)
    for ax, out in zip(axes.flat, outputs):
        sub = conv[conv["output"] == out]
        for p in keep[out]:
            s = sub[sub["parameter"] == p]
            n = s["N"].to_numpy()
            st, c = s["ST"].to_numpy(), s["ST_conf"].to_numpy()
            ax.plot(n, st, ms=3, lw=1.2, **style[p])
            ax.fill_between(n, st - c, st + c, color=style[p]["color"], alpha=0.15, lw=0)
            ax.plot(n, s["S1"].to_numpy(), color=style[p]["color"], lw=0.9, ls="--")
        ax.set_xscale("log", base=2)
        # ticks at the prefixes themselves, no minor ticks: the N the table holds, and a cheaper draw
        ax.xaxis.set_major_locator(FixedLocator(ns))
        ax.xaxis.set_major_formatter(FixedFormatter([f"{number(n)}" for n in ns]))
        ax.xaxis.set_minor_locator(NullLocator())
        ax.axhline(0, color="k", lw=0.6)
        ax.set_title(out, fontsize=9)
    for ax in axes[:, 0]:
        ax.set_ylabel("index [-]")
    for ax in list(axes.flat)[len(outputs):]:
        ax.set_visible(False)
    handles = [plt.Line2D([], [], ms=4, lw=1.2, **style[p]) for p in shown]
    handles += [plt.Line2D([], [], color="0.3", lw=1.2), plt.Line2D([], [], color="0.3", lw=0.9, ls="--")]
    labels = shown + ["ST (band: bootstrap interval)", "S1"]
    rows = math.ceil(len(labels) / 9)  # legend rows at the bottom, the axis label above them
    fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 9), fontsize=8, frameon=False)
    fig.supxlabel("base samples N (nested prefix of the Sobol' sequence)", fontsize=10,
                  y=(0.08 + 0.22 * rows) / height, va="bottom")
    fig.subplots_adjust(left=0.07, right=0.98, bottom=(0.6 + 0.22 * rows) / height, top=1 - 0.3 / height,
                        wspace=0.15, hspace=0.35)
    return laid_out(fig)


def histogram_figure(result: Result, values: pd.DataFrame, band_q):
    plt = pyplot()
    units, nominal, bins = result.plan.units, result.nominal, result.config.uncertainty.histogram_bins
    cols = list(values.columns)
    ncol = min(3, len(cols))
    nrow = math.ceil(len(cols) / ncol)
    width, height = 4.2 * ncol, 3.0 * nrow
    fig, axes = plt.subplots(nrow, ncol, figsize=(width, height), squeeze=False)
    # fixed margins [inch] (a tight layout pass over every panel costs ~40 % of this figure's time)
    fig.subplots_adjust(left=0.55 / width, right=1 - 0.15 / width, bottom=0.5 / height, top=1 - 0.3 / height,
                        wspace=0.25, hspace=0.45)
    for ax, col in zip(axes.flat, cols):
        unit, f = display_unit(units[col], col)
        y = values[col].to_numpy(dtype=float)
        y = y[np.isfinite(y)] * f
        if y.size:
            # one stepped patch per panel, not a patch per bar: the same histogram, drawn several times faster
            counts, edges = np.histogram(y, bins=bins)
            ax.stairs(counts, edges, fill=True, color="#8da0cb")
            for q in np.quantile(y, band_q):
                ax.axvline(q, color="#555555", ls="--", lw=1)
        if np.isfinite(nominal.get(col, np.nan)):
            ax.axvline(nominal[col] * f, color="k", lw=1.5, label="nominal")
        for lim in result.plan.limits:
            if lim.output == col:
                for v in (lim.low, lim.high):
                    if v is not None:
                        ax.axvline(v * f, color="#d62728", lw=1.5, label="limit")
        ax.set_title(col, fontsize=9)
        ax.set_xlabel(f"[{unit}]")
    for ax in list(axes.flat)[len(cols):]:
        ax.set_visible(False)
    return laid_out(fig)


def _draw_envelope(ax, env, label: str, *, magnitude: bool) -> None:
    """Shade the allowed region of a target envelope and draw its finite bounds.

    ``magnitude``: the axis shows |F| [N] of the compression stroke (bounds mirrored), else the
    signed force F [kN]. The axis grows to hold every finite bound (the envelope is never clipped);
    an unbounded side (``BIG_FORCE``) runs to the axis limits, so it never rescales the axis."""
    x = np.linspace(env.x[0], env.x[-1], 2000)  # dense: an unbounded side meets a finite one steeply
    lo, up = np.interp(x, env.x, env.lower), np.interp(x, env.x, env.upper)
    # a sample between an unbounded and a finite node is unbounded (its interpolated value is no bound)
    unbounded_lo = np.interp(x, env.x, (np.asarray(env.lower) <= -BIG_FORCE / 2).astype(float)) > 0
    unbounded_up = np.interp(x, env.x, (np.asarray(env.upper) >= BIG_FORCE / 2).astype(float)) > 0
    if magnitude:
        lo, up, unbounded_lo, unbounded_up = -up, -lo, unbounded_up, unbounded_lo
        scale = 1.0
    else:
        scale = 1e-3
    ymin, ymax = ax.get_ylim()
    finite = np.concatenate([lo[~unbounded_lo], up[~unbounded_up]]) * scale
    if finite.size:
        pad = 0.05 * (max(ymax, finite.max()) - min(ymin, finite.min()))
        ymin = min(ymin, finite.min() - pad) if finite.min() < ymin else ymin
        ymax = max(ymax, finite.max() + pad) if finite.max() > ymax else ymax
    lo_d = np.where(unbounded_lo, ymin, lo * scale)
    up_d = np.where(unbounded_up, ymax, up * scale)
    ax.fill_between(x * 1e3, lo_d, up_d, color="tab:green", alpha=0.12, lw=0, label=f"envelope {label}")
    for bound, free in ((lo, unbounded_lo), (up, unbounded_up)):
        ax.plot(x * 1e3, np.where(free, np.nan, bound * scale), color="tab:green", lw=1.2)
    ax.set_ylim(ymin, ymax)


def band_figure(result: Result, title: str):
    """The F-x band (quantiles across the sampled designs) with the nominal loop, the inlet-hole
    positions and the study's target envelopes at this excitation; the compression stroke in
    detail (|F| in N) on the right."""
    plan, band, loop = result.plan, result.band, result.nominal_loop
    spec = result.config.uncertainty.band
    qlo, qhi = f"q{percent(spec.quantiles[0])}", f"q{percent(spec.quantiles[1])}"
    holes = np.asarray(plan.base.inlet_positions[0], dtype=float)
    fig = fx_loop_figure([LoopCurve("nominal design", loop.x_m, loop.force_N, loop.v_m_s,
                                    style={"color": "k", "lw": 0.8, "ls": "--"})],
                         title=title, holes_m=holes, compression_detail=True)
    ax_loop, ax_c = fig.axes[0], fig.axes[1]
    colours = {"extension": "#4c72b0", "compression": "#dd8452"}
    for branch, sub in band.groupby("branch", sort=False):
        x = sub["x_m"].to_numpy() * 1e3
        ax_loop.fill_between(x, sub[qlo] * 1e-3, sub[qhi] * 1e-3, color=colours[branch], alpha=0.3,
                             label=f"{branch}: {qlo[1:]}-{qhi[1:]} % band")
        ax_loop.plot(x, sub["q50"] * 1e-3, color=colours[branch], lw=1.2, label=f"{branch}: median")
        if branch == "compression":
            ax_c.fill_between(x, -sub[qhi], -sub[qlo], color=colours[branch], alpha=0.3,
                              label=f"{qlo[1:]}-{qhi[1:]} % band")
            ax_c.plot(x, -sub["q50"], color=colours[branch], lw=1.2, label="median")
            # fx_loop_figure fixed this axis to the nominal loop: widen it to the whole band
            ax_c.set_ylim(0.0, max(ax_c.get_ylim()[1], 1.05 * float(np.nanmax(-sub[qlo]))))
        lo_y, hi_y = ax_loop.get_ylim()  # and the loop axis to the whole band
        ax_loop.set_ylim(min(lo_y, 1.05e-3 * float(np.nanmin(sub[qlo]))), max(hi_y, 1.05e-3 * float(np.nanmax(sub[qhi]))))
    for name, env in plan.envelopes.items():
        if plan.envelope_excitation[name] == plan.nominal_excitation:
            magnitude = env.branch == "compression"
            _draw_envelope(ax_c if magnitude else ax_loop, env, f"{name} ({env.branch})", magnitude=magnitude)
    for ax in (ax_loop, ax_c):
        legend_below(ax)
    return fig


def morris_figure(indices: pd.DataFrame):
    plt = pyplot()
    outs = list(dict.fromkeys(indices["output"]))
    ncol = min(3, len(outs))
    nrow = math.ceil(len(outs) / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.4 * ncol, 3.6 * nrow), squeeze=False)
    for ax, out in zip(axes.flat, outs):
        sub = indices[indices["output"] == out]
        scale = sub["mu_star_over_std"].max() / max(1e-300, sub["mu_star"].max())  # sigma on the mu*/std scale
        ax.scatter(sub["mu_star_over_std"], sub["sigma"] * scale, s=12)
        for _, r in sub.sort_values("rank").head(6).iterrows():
            ax.annotate(r["parameter"], (r["mu_star_over_std"], r["sigma"] * scale), fontsize=7)
        ax.set_xlabel("mu* / std(output) [-]")
        ax.set_ylabel("sigma (same scale) [-]")
        ax.set_title(out, fontsize=9)
    for ax in list(axes.flat)[len(outs):]:
        ax.set_visible(False)
    fig.tight_layout()
    return fig

"""Figures of a ``pantograph_compare`` result (matplotlib; called by :mod:`.report` only)."""

from __future__ import annotations

import math

import numpy as np

from workbench.reports.display import number, percent
from workbench.reports.figures import legend_below, legend_right
from workbench.reports.plotting import pyplot

COLORS = {"linear": "tab:blue", "nonlinear": "tab:red"}
STYLES = {"lowering_throttle": "-", "quick_exhaust": "--"}


def fig_raising(labels, result):
    """The paper's Fig. 10 with the drive: (a) head height, (b) contact force, (c) bellows level."""
    plt = pyplot()
    params, band = result.params, result.settle_band
    fig, (a, b, c) = plt.subplots(3, 1, figsize=(8, 8.5), sharex=True)
    for k, r in result.raising.items():
        a.plot(r.t, r.history["z"][0], color=COLORS[k], label=labels[k])
        b.plot(r.t, r.history["contact_force"][0], color=COLORS[k], label=labels[k])
        c.plot(r.t, r.history["bellows"][0], color=COLORS[k], label=labels[k])
    a.axhline(params.working_height, color="0.5", ls=":", lw=1, label="unloaded contact wire")
    F = params.static_contact_force
    b.axhspan(F * (1 - band), F * (1 + band), color="0.85", zorder=0, label=f"static force +-{percent(band)}")
    c.axhline(result.mechanisms["lift_off_level"], color="0.5", ls=":", lw=1, label="level that carries the frame")
    a.set_ylabel("head height above housed [m]")
    b.set_ylabel("contact force [N]")
    c.set_ylabel("bellows gauge / set pressure [-]")
    c.set_xlabel("time from the raise command [s]")
    a.set_title("(a) collector-head height while raising")
    b.set_title("(b) contact force while raising")
    c.set_title("(c) bellows pressure: it sags as the bellows grows, the throttle holds the rise steady")
    legend_right(a)
    legend_right(b)
    legend_right(c)
    fig.tight_layout()
    return fig


def fig_operation(labels, result):
    """The paper's Fig. 11: contact force on the verdict catenary at the headline speed."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(9, 4.2))
    any_r = next(iter(result.operation.values()))
    lo, hi = any_r.figures.band_low_N[0], any_r.figures.band_high_N[0]
    ax.axhspan(lo, hi, color="0.88", zorder=0, label=f"normal band {number(lo)}-{number(hi)} N")
    for k, r in result.operation.items():
        w = r.window
        ax.plot(r.position_m[w], r.contact_force_filtered[0, w], color=COLORS[k], lw=1, label=labels[k])
    ax.axhline(any_r.nominal_force_N, color="0.4", ls=":", lw=1, label=f"nominal mean {number(any_r.nominal_force_N)} N")
    span = result.params.span_length
    s0, s1 = any_r.position_m[any_r.window][[0, -1]]
    for s in np.arange(math.ceil(s0 / span) * span, s1 + 1e-9, span):
        ax.axvline(s, color="0.7", lw=0.6)
    ax.set_xlabel("position along the line [m] (grey lines: every span length)")
    ax.set_ylabel("contact force, 20 Hz low-pass [N]")
    ax.set_title(f"Contact force in operation at {number(any_r.speed_kmh)} km/h ({any_r.model.replace('_', '-')} catenary)")
    legend_below(ax)
    fig.tight_layout()
    return fig


def fig_lowering(labels, result):
    """The paper's Fig. 12: (a) velocity, (b) acceleration of the head while lowering, per exhaust."""
    plt = pyplot()
    fig, (a, b) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    his, los = [], []
    for (k, ex), r in result.lowering.items():
        lab = f"{labels[k]}, {ex.replace('_', ' ')}"
        a.plot(r.t, r.history["vz"][0], color=COLORS[k], ls=STYLES.get(ex, "-"), label=lab)
        b.plot(r.t, r.history["az"][0], color=COLORS[k], ls=STYLES.get(ex, "-"), label=lab, lw=0.9)
        t_h = r.metrics.lowering_time_s[0]
        before = r.t < (t_h if np.isfinite(t_h) else r.t[-1])
        his.append(np.nanmax(r.history["az"][0][before]))
        los.append(np.nanmin(r.history["az"][0]))
    a.set_ylabel("head velocity [m/s] (up +)")
    b.set_ylabel("head acceleration [m/s^2] (up +)")
    b.set_xlabel("time from the lower command [s]")
    a.set_title("(a) velocity of the head-suspension joint while lowering")
    b.set_title("(b) acceleration while lowering (clipped: the spikes are the rubber stops)")
    b.set_ylim(min(min(los), -1.0) * 1.1, max(3.0 * max(his), 5.0))
    legend_right(a)
    fig.tight_layout()
    return fig


def fig_lowering_stroke(labels, result):
    """Head height and damper stroke while lowering, with the inlet-hole zone."""
    plt = pyplot()
    fig, (a, b) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for (k, ex), r in result.lowering.items():
        lab = f"{labels[k]}, {ex.replace('_', ' ')}"
        a.plot(r.t, r.history["z"][0], color=COLORS[k], ls=STYLES.get(ex, "-"), label=lab)
        b.plot(r.t, 1e3 * r.history["damper_x"][0], color=COLORS[k], ls=STYLES.get(ex, "-"), label=lab)
    clear = result.clearance_m
    a.axhline(result.params.working_height - clear, color="0.5", ls=":", lw=1, label=f"clear of the wire ({number(clear * 1e3)} mm)")
    holes = 1e3 * result.inlet_positions_m
    if holes.size:
        b.axhspan(holes.min(), holes.max(), color="0.9", zorder=0, label="inlet holes being covered")
    b.axhline(1e3 * result.params.damper_stroke / 2, color="k", lw=0.8, ls="--", label="end of stroke")
    a.set_ylabel("head height [m]")
    b.set_ylabel("damper x [mm] (+ = extended)")
    b.set_xlabel("time from the lower command [s]")
    legend_right(a)
    legend_right(b)
    fig.tight_layout()
    return fig


def fig_geometry(result):
    """Damper stroke, lever ratio and bellows against head height, with the working point."""
    plt = pyplot()
    g, params = result.geometry, result.params
    wp = result.working_point_table
    fig, (a, b, c) = plt.subplots(1, 3, figsize=(14, 4))
    a.plot(g["z_m"], g["damper_x_mm"], color="k")
    for h in 1e3 * result.inlet_positions_m:
        a.axhline(h, color="tab:red", lw=0.6, alpha=0.6)
    a.axvline(params.working_height, color="0.5", ls=":", label="working height")
    if len(wp):
        lo, hi = wp["x_min_mm"].min(), wp["x_max_mm"].max()
        if np.isfinite([lo, hi]).all():
            a.axhspan(lo, hi, color="tab:orange", alpha=0.3, label="damper band in operation")
    a.set_xlabel("head height above housed [m]")
    a.set_ylabel("damper x [mm] (red: inlet holes covered above)")
    legend_below(a)
    b.plot(g["z_m"], g["lever"], color="k")
    b.set_xlabel("head height above housed [m]")
    b.set_ylabel("|dz_head / dx_damper| [-]")
    b.set_title("lever ratio from the frame geometry")
    c.plot(g["z_m"], g["bellows_volume_l"], color="k", label="bellows volume [l]")
    c2 = c.twinx()
    c2.plot(g["z_m"], g["cam_lever_mm"], color="tab:green", label="cam lever arm [mm]")
    c.set_xlabel("head height above housed [m]")
    c.set_ylabel("bellows volume [l]")
    c2.set_ylabel("cam lever arm [mm]", color="tab:green")
    c.set_title("bellows through the constant-force cam")
    fig.tight_layout()
    return fig


def fig_speeds(labels, tabs):
    """Contact-force std and share in the normal band against speed; ``tabs`` {catenary label: table}."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for (cat, tab), style in zip(tabs.items(), ("-", "--", ":")):
        for k, g in tab.groupby("damper", sort=False):
            axes[0].plot(g["speed_km_h"], g["std_N"], style, color=COLORS.get(k), marker="o", label=f"{labels.get(k, k)}, {cat}")
            axes[1].plot(g["speed_km_h"], g["in_band_percent"], style, color=COLORS.get(k), marker="o",
                         label=f"{labels.get(k, k)}, {cat}")
    axes[0].set(xlabel="speed [km/h]", ylabel="contact-force std [N]", title="standard deviation (20 Hz)")
    axes[1].set(xlabel="speed [km/h]", ylabel="time in the normal band [%]", title="share in the normal band")
    for ax in axes:
        ax.grid(alpha=0.3)
    legend_below(axes[1])
    return fig

"""Report of a characteristic study: tables, figures and the Markdown/HTML text, from the Result.

Tables keep SI values in CSV columns whose names give the display unit they are written in
(mm, kN, MPa) — the same units as the prose. Every number in the prose is read from the Result."""

from __future__ import annotations

import numpy as np
import pandas as pd

from workbench.damper import metrics, parameter_table
from workbench.reports import ReportWriter
from workbench.reports.display import number, percent, quantity
from workbench.reports.figures import format_value, legend_below, mark_holes
from workbench.reports.page import Figure, KeyNumber, Page, Section, Summary, run_warnings, write_page
from workbench.reports.plotting import pyplot
from workbench.reports.sections import inherited_values_section, relative_path

PEAK = "peak_extension_force"  # the display policy shows it in kN
LOOP_TABLE = "loop_figures.csv"  # the table the summary box reads (result.loop_figures)


def _signed_percent(share: float) -> str:
    """A relative change in percent with its sign: "+12.3 %"."""
    return ("+" if share > 0 else "") + percent(share)


def section_display(sections: pd.DataFrame) -> pd.DataFrame:
    """A Fig. 8 section table with SI columns (the page shows them in mm and N/kN)."""
    return sections[["section", "meaning", "x_from_m", "x_to_m", "force_min_N", "force_max_N", "force_mean_N"]]


def sweep_display(fv: pd.DataFrame) -> pd.DataFrame:
    """The velocity sweep in SI columns, the ones the verdict is about first (the page shows the
    first eight side by side and the rest in a second part)."""
    return pd.DataFrame({"velocity_amplitude_m_s": fv["velocity_amplitude_m_s"],
                         "peak_extension_force_N": fv["peak_extension_force"],
                         "compression_plateau_N": fv["compression_plateau"],
                         "max_pressure_Pa": fv["max_pressure"],
                         "rated_pressure_ratio": fv["rated_pressure_ratio"],
                         "above_rated_pressure": fv["rated_pressure_ratio"] > 1.0,
                         "energy_per_cycle_J": fv["energy_per_cycle"], "converged": fv["converged"],
                         "frequency_Hz": fv["frequency_Hz"],
                         "peak_position_m": fv["cushion_peak_position"],
                         "max_extension_chamber_pressure_Pa": fv["max_extension_chamber_pressure"],
                         "max_compression_chamber_pressure_Pa": fv["max_compression_chamber_pressure"],
                         "linear_peak_force_N": fv["linear_peak_force"]})


def readings_display(readings: pd.DataFrame) -> pd.DataFrame:
    if readings.empty:
        return readings
    return pd.DataFrame({"flow_network": readings["flow_network"], "shielding": readings["shielding"],
                         "peak_extension_force_N": readings["peak_extension_force"],
                         "cushion_onset_m": readings["cushion_onset"],
                         "peak_position_m": readings["cushion_peak_position"],
                         "energy_per_cycle_J": readings["energy_per_cycle"]})


def section_at(sections: pd.DataFrame, x: float) -> str:
    """The extension section whose displacement range holds ``x`` [m]."""
    ext = sections[sections["section"] != "d-e-a"]
    for r in ext.itertuples():
        if r.x_from_m - 1e-12 <= x <= r.x_to_m + 1e-12:
            return r.section
    return "?"


# --- figures -------------------------------------------------------------------------------------
def _linear_label(result) -> str:
    kind = "bidirectional" if result.linear_bidirectional else "extension only"
    return f"linear C = {number(result.linear_C_N_s_m / 1e3)} kN s/m ({kind})"


def _nominal_figure(plt, result):
    ex, dyn, qs = result.excitation, result.dynamic, result.quasi_static
    last = ex.last_cycle()
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.plot(ex.x[last] * 1e3, qs.force[0, last] / 1e3, "--", color="tab:gray", label="quasi-static")
    ax.plot(ex.x[last] * 1e3, dyn.force[0, last] / 1e3, color="tab:blue", label="dynamic (compressible oil)")
    for label, j in result.section_points.items():
        ax.annotate(label, (ex.x[j] * 1e3, dyn.force[0, j] / 1e3), textcoords="offset points", xytext=(6, 6),
                    fontsize=11, fontweight="bold")
        ax.plot(ex.x[j] * 1e3, dyn.force[0, j] / 1e3, "ko", ms=4)
    mark_holes(ax, result.design.inlet_positions[0], label="inlet holes: position where each starts to be covered")
    ax.set(xlabel="damper displacement x [mm] (extension →)", ylabel="damper force F [kN] (tension +)",
           title=f"{result.design_label}: F-x loop, {ex.label}")
    legend_below(ax)
    ax.grid(alpha=0.3)
    return fig


def _low_force_figure(plt, result):
    ex, dyn, qs = result.excitation, result.dynamic, result.quasi_static
    last = ex.last_cycle()
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(ex.x[last] * 1e3, qs.force[0, last], "--", color="tab:gray", label="quasi-static")
    ax.plot(ex.x[last] * 1e3, dyn.force[0, last], color="tab:blue", label="dynamic")
    lim = 3 * max(abs(metrics.open_holes_force(dyn)[0]), metrics.peak_compression_force(dyn)[0])
    ax.set_ylim(-lim, lim)
    ax.set(xlabel="damper displacement x [mm]", ylabel="damper force F [N] (tension +)",
           title="low-force detail (Fig. 8(b)): dynamic hysteresis")
    legend_below(ax)
    ax.grid(alpha=0.3)
    return fig


def _sweep_figure(plt, result):
    fig, ax = plt.subplots(figsize=(8, 5))
    for r, _ in result.sweep:
        sx = r.excitation
        m = sx.last_cycle()
        ax.plot(sx.x[m] * 1e3, r.force[0, m] / 1e3, label=f"{number(sx.velocity_amplitude)} m/s")
    mark_holes(ax, result.design.inlet_positions[0])
    ax.set(xlabel="damper displacement x [mm]", ylabel="damper force F [kN] (tension +)",
           title="F-x loops at several velocity amplitudes (Fig. 9)")
    legend_below(ax)
    ax.grid(alpha=0.3)
    return fig


def _peak_force_figure(plt, result):
    """Peak force against velocity amplitude: extension (kN) and compression (N, its own panel, so
    the plateau of a few hundred newtons is visible)."""
    fv = result.sweep_figures
    va = fv["velocity_amplitude_m_s"]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.5))
    ax1.plot(va, fv["peak_extension_force"] / 1e3, "o-", label=f"{result.design.name}: peak extension force")
    ax1.plot(va, fv["linear_peak_force"] / 1e3, "k--", label=_linear_label(result) + ": peak force")
    ax1.set(xlabel="velocity amplitude of the sinusoid [m/s]", ylabel="peak extension force [kN]",
            title="extension: peak force against velocity amplitude")
    ax2.plot(va, fv["compression_plateau"], "s-", color="tab:red", label=f"{result.design.name}: compression plateau")
    ax2.set_ylim(bottom=0.0)
    ax2.set(xlabel="velocity amplitude of the sinusoid [m/s]", ylabel="compression force |F| [N]",
            title="compression: valve plateau against velocity amplitude")
    for ax in (ax1, ax2):
        legend_below(ax)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def _linear_figure(plt, result):
    ex = result.excitation
    last = ex.last_cycle()
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.plot(ex.x[last] * 1e3, result.dynamic.force[0, last] / 1e3, label=f"nonlinear {result.design.name}")
    ax.plot(ex.x[last] * 1e3, result.linear.force[0, last] / 1e3, "k--", label=_linear_label(result))
    mark_holes(ax, result.design.inlet_positions[0])
    ax.set(xlabel="damper displacement x [mm]", ylabel="damper force F [kN] (tension +)",
           title="nonlinear against conventional linear damper")
    legend_below(ax)
    ax.grid(alpha=0.3)
    return fig


# --- the text ------------------------------------------------------------------------------------
def _loop_text(result, fd) -> str:
    design = result.design
    peak_d, peak_q = fd.loc["peak_extension_force", "dynamic"], fd.loc["peak_extension_force", "quasi_static"]
    x_peak_d = fd.loc["cushion_peak_position", "dynamic"]
    x_peak_q = fd.loc["cushion_peak_position", "quasi_static"]
    sec_d = section_at(result.sections, x_peak_d)
    sec_q = section_at(result.sections_quasi_static, x_peak_q)
    first, lastpos = fd.loc["first_hole_position", "dynamic"], fd.loc["last_hole_position", "dynamic"]
    where = ("after the last hole has closed, in section c-d: the pressure is still building up when the "
             "rod path is shut" if sec_d == "c-d" else f"in section {sec_d}")
    return f"""## What the loop shows (the paper's Fig. 8)
- **a-b** (all rod orifices open, x < {quantity(first, 'm')}): the force stays low,
  at most {quantity(fd.loc['open_holes_force', 'dynamic'], 'N', of='open_holes_force')}, though the speed rises — the pantograph may fall fast.
- **b-c** (holes covered one after another, {number(first * 1e3)} to {quantity(lastpos, 'm')}): the force rises
  steeply; it reaches 5 % of its rise at x = {quantity(fd.loc['cushion_onset', 'dynamic'], 'm')}.
- The dynamic peak, **{quantity(peak_d, 'N', of=PEAK)} at x = {quantity(x_peak_d, 'm')}**, lies {where}.
  Quasi-statically the peak is {quantity(peak_q, 'N', of=PEAK)} at {quantity(x_peak_q, 'm')} (section {sec_q}):
  the oil's compressibility ({percent(design.eps0[0])} entrained air, bulk modulus
  {number(design.beta_e0[0] / 1e9)} GPa) delays the pressure build-up in the shrinking extension chamber and
  changes the peak by {_signed_percent(peak_d / peak_q - 1)} — the paper's "dynamic hysteresis".
- **c-d** (only d0 left, x > {quantity(lastpos, 'm')}): the speed falls to zero at the end of stroke and the
  force with it ({quantity(fd.loc['end_of_stroke_force', 'dynamic'], 'N', of='end_of_stroke_force')} at point d).
- **d-e-a** (compression): the shim-stack valve acts as a relief valve; the force is low,
  {quantity(fd.loc['compression_plateau', 'dynamic'], 'N', of='compression_plateau')} (median over \\|v\\| ≥ v_max/2), spread
  {percent(fd.loc['compression_plateau_spread', 'dynamic'])} over that window (valve flow ~ P^1.5).

Energy dissipated per cycle: {quantity(fd.loc['energy_per_cycle', 'dynamic'], 'J')} (dynamic).
"""


def _rated_flags(result) -> list[str]:
    """Every excitation whose chamber pressure exceeds the rated pressure, said in words (once)."""
    design = result.design
    rated = float(design.params["rated_pressure"][0])
    source = design.info["rated_pressure"].provenance if "rated_pressure" in design.info else ""
    fv = result.sweep_figures
    over = fv[fv["rated_pressure_ratio"] > 1.0]
    nominal = float(result.loop_figures.set_index("metric").loc["rated_pressure_ratio", "dynamic"])
    lines = []
    if nominal > 1.0:
        lines.append(f"At the nominal excitation the chamber pressure reaches {quantity(nominal * rated, 'Pa')}, "
                     f"{number(nominal, 3)} × the rated pressure of {quantity(rated, 'Pa')} ({source}).")
    if len(over):
        speeds = ", ".join(number(v) for v in over["velocity_amplitude_m_s"])
        lines.append(f"Above the rated pressure of {quantity(rated, 'Pa')} in the velocity sweep at {speeds} m/s "
                     f"(up to {number(over['rated_pressure_ratio'].max(), 3)} × rated): the damper would need a relief "
                     "valve (`relief_pressure`) or a higher rating there.")
    bad = fv[~fv["converged"].astype(bool)]
    if len(bad):
        lines.append("The solver did not converge at " + ", ".join(number(v) for v in bad["velocity_amplitude_m_s"])
                     + " m/s (velocity sweep).")
    return lines


def _sweep_text(result) -> str:
    fv = result.sweep_figures
    lo, hi = fv.iloc[0], fv.iloc[-1]
    return (f"From {number(lo['velocity_amplitude_m_s'])} to {number(hi['velocity_amplitude_m_s'])} m/s the peak "
            f"extension force goes from {quantity(lo['peak_extension_force'], 'N', of=PEAK)} to "
            f"{quantity(hi['peak_extension_force'], 'N', of=PEAK)} and the compression plateau from "
            f"{quantity(lo['compression_plateau'], 'N')} to {quantity(hi['compression_plateau'], 'N')}; "
            f"the largest chamber pressure is {quantity(fv['max_pressure'].max(), 'Pa')} "
            f"(at {number(fv.loc[fv['max_pressure'].idxmax(), 'velocity_amplitude_m_s'])} m/s); against the rated "
            "pressure: "
            "see *Outside a limit or flagged*.\n")


ASSUMPTIONS = """## Assumptions
- The equations are the paper's (1)-(18) as read in `docs/damper-model.md`; the parameter
  provenance is in `parameters.csv` (Table 2, sec. 2.2.5.2, or "assumed" with the reason).
- This is the model's loop, not a comparison with a bench test (a `calibrate` study fits the model to
  measured loops).
- The dynamic solver carries two chamber pressures (annulus and bore) joined by the piston and foot
  check valves (`workbench/damper/chambers.py`), so the force stays continuous at each stroke
  reversal; the quasi-static solver is the paper's single-pressure form (1)-(2).
- Friction sign regularised with tanh(v / 1 mm/s) in dynamic runs; isothermal oil; absolute pressure
  never below the vapour pressure (`vapour_pressure`).
- The figures are over the last simulated cycle.
"""


def _knots(design) -> int:
    table = np.asarray(design.params["valve_lift_table"])[0]
    return int(np.isfinite(table[:, 0]).sum())


def _summary(result, fd) -> Summary:
    design, fv = result.design, result.sweep_figures
    rated = float(design.params["rated_pressure"][0])
    nominal_p = fd.loc["max_pressure", "dynamic"]
    sweep_p = float(fv["max_pressure"].max())
    v_sweep = fv.loc[fv["max_pressure"].idxmax(), "velocity_amplitude_m_s"]
    flags = _rated_flags(result)
    over = nominal_p > rated or sweep_p > rated
    numbers = [
        KeyNumber("peak extension force (dynamic)", f"{quantity(fd.loc['peak_extension_force', 'dynamic'], 'N', of=PEAK)} "
                  f"at x = {quantity(fd.loc['cushion_peak_position', 'dynamic'], 'm')}", table=LOOP_TABLE),
        KeyNumber("compression plateau (shim-stack valve)", quantity(fd.loc["compression_plateau", "dynamic"], "N"),
                  table=LOOP_TABLE),
        KeyNumber("largest chamber pressure, nominal excitation", quantity(nominal_p, "Pa"),
                  f"≤ {quantity(rated, 'Pa')} (rated)", nominal_p > rated, LOOP_TABLE),
        KeyNumber(f"largest chamber pressure, velocity sweep (at {number(v_sweep)} m/s)", quantity(sweep_p, "Pa"),
                  f"≤ {quantity(rated, 'Pa')} (rated)", sweep_p > rated, "fv_characteristic.csv"),
        KeyNumber("energy dissipated per cycle", quantity(fd.loc["energy_per_cycle", "dynamic"], "J"), table=LOOP_TABLE),
    ]
    verdict = (f"At {result.excitation.label} the damper peaks at "
               f"{quantity(fd.loc['peak_extension_force', 'dynamic'], 'N', of=PEAK)} at x = "
               f"{quantity(fd.loc['cushion_peak_position', 'dynamic'], 'm')} (section "
               f"{section_at(result.sections, fd.loc['cushion_peak_position', 'dynamic'])}) "
               f"with a {quantity(fd.loc['compression_plateau', 'dynamic'], 'N')} compression plateau; "
               + (f"its chamber pressure exceeds the rated {quantity(rated, 'Pa')} "
                  f"(up to {quantity(sweep_p, 'Pa')} in the sweep)." if over else
                  f"its chamber pressure stays below the rated {quantity(rated, 'Pa')} at every excitation."))
    step = (f"Soften the cushion (a redesign study, `kind: optimize`, searches for one) or fit a "
            f"relief valve cracking at or below the rated {quantity(rated, 'Pa')} (`relief_pressure` in the design "
            "file), and run this study again; then run the sensitivity study "
            "(`kind: sensitivity`) for the spread the tolerances give." if over else
            "Run a sensitivity study (`kind: sensitivity`) to see how the manufacturing tolerances spread "
            "these numbers.")
    return Summary(verdict=verdict, numbers=numbers, next_step=step, outside=flags)


def write(result, context) -> None:
    plt = pyplot()
    out = ReportWriter(context.out_dir)
    design, ex = result.design, result.excitation
    for name, fn in (("fx_loop_nominal", _nominal_figure), ("fx_loop_low_force_detail", _low_force_figure),
                     ("fx_loops_velocity_sweep", _sweep_figure), ("fv_characteristic", _peak_force_figure),
                     ("fx_linear_vs_nonlinear", _linear_figure)):
        out.figure(name, fn(plt, result))

    md_sections = out.table("sections_dynamic", section_display(result.sections))
    out.table("sections_quasi_static", section_display(result.sections_quasi_static))
    md_metrics = out.table("loop_figures", result.loop_figures)
    md_fv = out.table("fv_characteristic", sweep_display(result.sweep_figures))
    md_params = out.table("parameters", parameter_table(design))
    out.table("loop_nominal", pd.DataFrame({"t_s": ex.t, "x_m": ex.x, "v_m_s": ex.v,
                                            "force_dynamic_N": result.dynamic.force[0],
                                            "force_quasi_static_N": result.quasi_static.force[0],
                                            "pressure_dynamic_Pa": result.dynamic.pressure[0],
                                            "force_linear_N": result.linear.force[0]}), markdown=False)
    md_readings = "" if result.readings.empty else out.table("readings_of_eq12", readings_display(result.readings))
    fd = result.loop_figures.set_index("metric")
    intro = (f"Study file: `{relative_path(context.study_path)}`. Excitation: {ex.label} (velocity amplitude "
             f"{number(ex.velocity_amplitude)} m/s), T = {number(design.T[0])} °C, eps0 = {percent(design.eps0[0])}. "
             f"Reading of eq. (12): **{design.flow_network}** network, **{design.shielding}** shielding law. "
             f"Valve coefficients used: Ce = {number(design.Ce[0])} ({design.info['Ce'].provenance}); "
             + (f"the shim stack as built: its lift against pressure is the table of {_knots(design)} knots computed "
                "from the stack's contact mechanics (workbench.shim.contact), in place of eq. (17)'s Cw."
                if "valve_lift_table" in design.params else
                f"Cw = {format_value(design.Cw[0])} m⁴ ({design.info['Cw'].provenance})."))
    findings = f"""{_loop_text(result, fd)}
### Velocity amplitudes (the paper's Fig. 9)
{_sweep_text(result)}
{md_fv}
### The conventional linear damper beside it
The {_linear_label(result)} peaks at {quantity(result.linear.force[0].max(), 'N', of='linear_peak_force')} at mid-stroke, where the
nonlinear damper gives {quantity(abs(fd.loc['open_holes_force', 'dynamic']), 'N')}.
"""
    appendix = [Section("Sections of the loop (dynamic solver)", md_sections),
                Section("Figures of the loop (definitions; values in display units)", md_metrics)]
    if md_readings:
        appendix.append(Section("Readings of eq. (12)", (
            "The paper's literal form puts d0 in parallel with the inlet holes before the outlets; the physical "
            "reading (default) lets d0 see the full pressure drop. The step law is the paper's; the "
            "partial-coverage law closes each hole as a circular segment.\n\n" + md_readings)))
    unset = "\n".join(inherited_values_section(((k, i.provenance) for k, i in design.info.items()), design.name)[2:])
    appendix += [Section("Assumptions", ASSUMPTIONS.removeprefix("## Assumptions\n")),
                 Section("Values the design file did not set (inherited or schema defaults)", unset),
                 Section("Design parameters and their provenance (`parameters.csv`)", md_params)]
    page = Page(title=f"{result.design_label}: the damper characteristic", intro=intro,
                summary=_summary(result, fd), findings=findings, appendix=appendix, warnings=run_warnings(context),
                figures=[Figure("fx_loop_nominal.png", f"F-x loop at {ex.label}, dynamic and quasi-static, with the "
                                "sections of the paper's Fig. 8"),
                         Figure("fx_loop_low_force_detail.png", "low-force detail (Fig. 8(b)): dynamic hysteresis"),
                         Figure("fx_loops_velocity_sweep.png", "F-x loops at several velocity amplitudes (Fig. 9)"),
                         Figure("fv_characteristic.png", "peak force against velocity amplitude"),
                         Figure("fx_linear_vs_nonlinear.png", "nonlinear against the conventional linear damper")])
    write_page(out, page)
    context.headline = (f"peak {quantity(fd.loc['peak_extension_force', 'dynamic'], 'N', of=PEAK)} at "
                        f"{quantity(fd.loc['cushion_peak_position', 'dynamic'], 'm')}; compression plateau "
                        f"{quantity(fd.loc['compression_plateau', 'dynamic'], 'N')}; "
                        f"{quantity(fd.loc['energy_per_cycle', 'dynamic'], 'J')} per cycle")


__all__ = ["section_at", "section_display", "write"]

"""Study kind ``characteristic``: the damper's F-x loop, F-v characteristic and the paper's Fig. 8-9.

Writes the loop at the nominal excitation with the sections a-e marked (dynamic against
quasi-static), loops at several velocity amplitudes and the F-v characteristic, the linear
damper beside it, the figures that describe each section, and a short report.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from pydantic import Field

from workbench.damper import linear_damper, metrics, parameter_table, simulate
from workbench.excitation import sinusoid
from workbench.reports import ReportWriter
from workbench.reports.plotting import pyplot
from workbench.studies.base import StudyConfig, StudyContext, StudyModel
from workbench.studies.common import DesignSpec, SinusoidSpec, check_stroke


class SweepSpec(StudyModel):
    velocity_amplitudes_m_s: list[float] = Field(default=[0.02, 0.05, 0.1, 0.15, 0.2, 0.3], min_length=1)


class LinearSpec(StudyModel):
    C_N_s_m: float = Field(default=172e3, gt=0)
    bidirectional: bool = False


class Config(StudyConfig):
    kind: str = "characteristic"
    design: DesignSpec = Field(default_factory=DesignSpec)
    excitation: SinusoidSpec = Field(default_factory=lambda: SinusoidSpec(amplitude_m=24.619e-3, frequency_Hz=0.64))
    sweep: SweepSpec = Field(default_factory=SweepSpec)
    linear_damper: LinearSpec = Field(default_factory=LinearSpec)
    compare_readings: bool = True


def check(config: Config, path) -> None:
    design = config.design.build(path)
    check_stroke(design, config.excitation.build(), path, "excitation.amplitude_m")
    for k, va in enumerate(config.sweep.velocity_amplitudes_m_s):
        if va <= 0:
            from workbench.errors import StudyFileError

            raise StudyFileError(path, f"sweep.velocity_amplitudes_m_s[{k}]", va, "must be > 0 m/s")


SECTION_NAMES = {
    "a-b": "all rod orifices open",
    "b-c": "orifices covered one after another",
    "c-d": "only d0 left, to the end of stroke",
    "d-e-a": "compression: shim-stack valve plateau",
}


def section_table(res) -> pd.DataFrame:
    """Force levels of the paper's Fig. 8 sections for design 0 of a result (display units)."""
    ex = res.excitation
    last = ex.last_cycle()
    F, x = res.force[0], ex.x
    first = metrics.first_hole_position(res)[0]
    lastpos = metrics.last_hole_position(res)[0]
    eps = 1e-9 * ex.velocity_amplitude
    ext = last & (ex.v > eps)
    masks = {
        "a-b": ext & (x < first),
        "b-c": ext & (x >= first) & (x < lastpos),
        "c-d": ext & (x >= lastpos),
        "d-e-a": last & (ex.v < -eps),
    }
    rows = []
    for name, m in masks.items():
        f = np.abs(F[m]) if name == "d-e-a" else F[m]
        rows.append({"section": name, "meaning": SECTION_NAMES[name],
                     "x_from_mm": x[m].min() * 1e3, "x_to_mm": x[m].max() * 1e3,
                     "force_min_kN": f.min() / 1e3, "force_max_kN": f.max() / 1e3, "force_mean_kN": f.mean() / 1e3})
    return pd.DataFrame(rows)


def metric_table(results: dict) -> pd.DataFrame:
    names = ["open_holes_force", "cushion_onset", "cushion_peak_position", "peak_extension_force",
             "end_of_stroke_force", "compression_plateau", "compression_plateau_spread", "peak_compression_force",
             "energy_per_cycle", "max_pressure", "first_hole_position", "last_hole_position"]
    rows = []
    for name in names:
        m = metrics.metric(name)
        row = {"metric": name, "unit": m.unit}
        for label, res in results.items():
            row[label] = float(metrics.evaluate(res, [name])[name][0])
        row["definition"] = " ".join(m.description.split())
        rows.append(row)
    return pd.DataFrame(rows)


def _mark_sections(ax, res):
    ex, F = res.excitation, res.force[0]
    last = ex.last_cycle()
    idx = np.flatnonzero(last)
    first = metrics.first_hole_position(res)[0]
    lastpos = metrics.last_hole_position(res)[0]
    eps = 1e-9 * ex.velocity_amplitude
    ext = idx[ex.v[idx] > eps]
    cmp_ = idx[ex.v[idx] < -eps]
    pts = {
        "a": ext[0],
        "b": ext[np.searchsorted(ex.x[ext], first)],
        "c": ext[min(np.searchsorted(ex.x[ext], lastpos), len(ext) - 1)],
        "d": ext[-1],
        "e": cmp_[np.argmax(np.abs(ex.v[cmp_]))],
    }
    for label, j in pts.items():
        ax.annotate(label, (ex.x[j] * 1e3, F[j] / 1e3), textcoords="offset points", xytext=(6, 6),
                    fontsize=11, fontweight="bold")
        ax.plot(ex.x[j] * 1e3, F[j] / 1e3, "ko", ms=4)


def run(config: Config, context: StudyContext) -> None:
    plt = pyplot()
    out = ReportWriter(context.out_dir)
    design = config.design.build(context.study_path)
    ex = config.excitation.build()
    dyn = simulate(design, ex, "dynamic")
    qs = simulate(design, ex, "quasi_static")
    lin = simulate(linear_damper(config.linear_damper.C_N_s_m, bidirectional=config.linear_damper.bidirectional), ex)
    last = ex.last_cycle()
    x_mm = ex.x[last] * 1e3

    # Fig. 8(a): the nominal loop, dynamic against quasi-static, sections marked
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.plot(x_mm, qs.force[0, last] / 1e3, "--", color="tab:gray", label="quasi-static")
    ax.plot(x_mm, dyn.force[0, last] / 1e3, color="tab:blue", label="dynamic (compressible oil)")
    _mark_sections(ax, dyn)
    for xk in design.inlet_positions[0]:
        ax.axvline(xk * 1e3, color="tab:orange", lw=0.5, alpha=0.6)
    ax.set(xlabel="displacement x [mm] (extension to the right)", ylabel="damper force F [kN] (tension +)",
           title=f"{design.name}: F-x loop, {ex.label}")
    ax.legend()
    ax.grid(alpha=0.3)
    out.figure("fx_loop_nominal", fig)

    # Fig. 8(b): the low-force part
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(x_mm, qs.force[0, last], "--", color="tab:gray", label="quasi-static")
    ax.plot(x_mm, dyn.force[0, last], color="tab:blue", label="dynamic")
    lim = 3 * max(abs(metrics.open_holes_force(dyn)[0]), metrics.peak_compression_force(dyn)[0])
    ax.set_ylim(-lim, lim)
    ax.set(xlabel="x [mm]", ylabel="F [N]", title="low-force detail (Fig. 8(b)): dynamic hysteresis")
    ax.legend()
    ax.grid(alpha=0.3)
    out.figure("fx_loop_low_force_detail", fig)

    # Fig. 9: loops at several velocity amplitudes, and the F-v characteristic
    sweep = [sinusoid(amplitude=config.excitation.amplitude_m, velocity_amplitude=va, cycles=config.excitation.cycles,
                      samples_per_cycle=config.excitation.samples_per_cycle)
             for va in config.sweep.velocity_amplitudes_m_s]
    fig, ax = plt.subplots(figsize=(8, 5))
    rows = []
    for sx in sweep:
        r = simulate(design, sx, "dynamic")
        rl = simulate(linear_damper(config.linear_damper.C_N_s_m, bidirectional=config.linear_damper.bidirectional), sx)
        m = sx.last_cycle()
        ax.plot(sx.x[m] * 1e3, r.force[0, m] / 1e3, label=f"{sx.velocity_amplitude:.2f} m/s")
        vals = metrics.evaluate(r, ["peak_extension_force", "compression_plateau", "energy_per_cycle",
                                    "cushion_peak_position", "max_pressure"])
        rows.append({"velocity_amplitude_m_s": sx.velocity_amplitude, "frequency_Hz": sx.frequency,
                     "peak_extension_force_kN": vals["peak_extension_force"][0] / 1e3,
                     "compression_plateau_kN": vals["compression_plateau"][0] / 1e3,
                     "energy_per_cycle_J": vals["energy_per_cycle"][0],
                     "peak_position_mm": vals["cushion_peak_position"][0] * 1e3,
                     "max_pressure_MPa": vals["max_pressure"][0] / 1e6,
                     "linear_peak_force_kN": rl.force[0, m].max() / 1e3,
                     "converged": bool(r.converged[0])})
    ax.set(xlabel="x [mm]", ylabel="F [kN]", title="F-x loops at several velocity amplitudes (Fig. 9)")
    ax.legend(title="velocity amplitude")
    ax.grid(alpha=0.3)
    out.figure("fx_loops_velocity_sweep", fig)
    fv = pd.DataFrame(rows)

    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(fv["velocity_amplitude_m_s"], fv["peak_extension_force_kN"], "o-", label="nonlinear: peak extension force")
    ax.plot(fv["velocity_amplitude_m_s"], -fv["compression_plateau_kN"], "s-", label="nonlinear: compression plateau")
    ax.plot(fv["velocity_amplitude_m_s"], fv["linear_peak_force_kN"], "k--",
            label=f"linear C = {config.linear_damper.C_N_s_m / 1e3:.0f} kN s/m")
    ax.axhline(0, color="k", lw=0.5)
    ax.set(xlabel="velocity amplitude [m/s]", ylabel="force [kN]", title="F-v characteristic")
    ax.legend()
    ax.grid(alpha=0.3)
    out.figure("fv_characteristic", fig)

    # the linear damper beside the nonlinear one
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.plot(x_mm, dyn.force[0, last] / 1e3, label=f"nonlinear {design.name}")
    ax.plot(x_mm, lin.force[0, last] / 1e3, "k--", label=f"linear C = {config.linear_damper.C_N_s_m / 1e3:.0f} kN s/m"
            + (" (bidirectional)" if config.linear_damper.bidirectional else " (extension only)"))
    ax.set(xlabel="x [mm]", ylabel="F [kN]", title="nonlinear against conventional linear damper")
    ax.legend()
    ax.grid(alpha=0.3)
    out.figure("fx_linear_vs_nonlinear", fig)

    sections = section_table(dyn)
    sections_qs = section_table(qs)
    figures = metric_table({"dynamic": dyn, "quasi_static": qs})
    md_sections = out.table("sections_dynamic", sections)
    out.table("sections_quasi_static", sections_qs)
    md_metrics = out.table("loop_figures", figures)
    md_fv = out.table("fv_characteristic", fv)
    out.table("parameters", parameter_table(design))
    out.table("loop_nominal", pd.DataFrame({"t_s": ex.t, "x_m": ex.x, "v_m_s": ex.v,
                                            "force_dynamic_N": dyn.force[0], "force_quasi_static_N": qs.force[0],
                                            "pressure_dynamic_Pa": dyn.pressure[0],
                                            "force_linear_N": lin.force[0]}), markdown=False)

    md_readings = ""
    if config.compare_readings:
        rows = []
        for network in ("physical", "literal"):
            for law in ("step", "partial"):
                d = design.with_options(flow_network=network, shielding=law)
                r = simulate(d, ex, "dynamic")
                v = metrics.evaluate(r, ["peak_extension_force", "cushion_onset", "cushion_peak_position",
                                         "energy_per_cycle"])
                rows.append({"flow_network": network, "shielding": law,
                             "peak_extension_force_kN": v["peak_extension_force"][0] / 1e3,
                             "cushion_onset_mm": v["cushion_onset"][0] * 1e3,
                             "peak_position_mm": v["cushion_peak_position"][0] * 1e3,
                             "energy_per_cycle_J": v["energy_per_cycle"][0]})
        md_readings = out.table("readings_of_eq12", pd.DataFrame(rows))

    fd = figures.set_index("metric")
    peak_d, peak_q = fd.loc["peak_extension_force", "dynamic"], fd.loc["peak_extension_force", "quasi_static"]
    text = f"""# {design.name}: the damper characteristic

Study file: `{context.study_path}`. Excitation: {ex.label} (velocity amplitude {ex.velocity_amplitude:.3f} m/s),
T = {design.T[0]:.1f} degC, eps0 = {design.eps0[0] * 100:.3f} %. Reading of eq. (12): **{design.flow_network}**
network, **{design.shielding}** shielding law.
Valve coefficients used: Ce = {design.Ce[0]:.4f} ({design.info['Ce'].provenance}); Cw = {design.Cw[0]:.4g} m^4
({design.info['Cw'].provenance}).

![F-x loop](fx_loop_nominal.png)

## What the loop shows (the paper's Fig. 8)
- **a-b** (all rod orifices open, x < {fd.loc['first_hole_position', 'dynamic'] * 1e3:.1f} mm): the force stays low,
  at most {fd.loc['open_holes_force', 'dynamic']:.0f} N, though the speed rises — the pantograph may fall fast.
- **b-c** (holes covered one after another up to {fd.loc['last_hole_position', 'dynamic'] * 1e3:.1f} mm): the force rises
  steeply; it reaches 5 % of its rise at x = {fd.loc['cushion_onset', 'dynamic'] * 1e3:.2f} mm and peaks at
  {peak_d / 1e3:.1f} kN at x = {fd.loc['cushion_peak_position', 'dynamic'] * 1e3:.2f} mm (dynamic).
  Quasi-statically the peak is {peak_q / 1e3:.1f} kN at {fd.loc['cushion_peak_position', 'quasi_static'] * 1e3:.2f} mm,
  right where the last hole closes: the oil's compressibility (0.05 % entrained air, bulk modulus
  {design.beta_e0[0] / 1e9:.1f} GPa) delays the pressure build-up in the shrinking extension chamber and
  lowers the peak by {100 * (1 - peak_d / peak_q):.0f} % — the paper's "dynamic hysteresis".
- **c-d** (only d0 left): the speed falls to zero at the end of stroke and the force with it
  ({fd.loc['end_of_stroke_force', 'dynamic']:.0f} N at point d).
- **d-e-a** (compression): the shim-stack valve acts as a relief valve; the force is low,
  {fd.loc['compression_plateau', 'dynamic']:.0f} N (median over |v| >= v_max/2), spread
  {100 * fd.loc['compression_plateau_spread', 'dynamic']:.0f} % over that window (valve flow ~ P^1.5).

Energy dissipated per cycle: {fd.loc['energy_per_cycle', 'dynamic']:.1f} J (dynamic).

### Sections (dynamic solver)
{md_sections}
### Figures of the loop
{md_metrics}
![low-force detail](fx_loop_low_force_detail.png)

## Velocity amplitudes (the paper's Fig. 9) and the F-v characteristic
![sweep](fx_loops_velocity_sweep.png)
![F-v](fv_characteristic.png)

{md_fv}
## The conventional linear damper beside it
![linear vs nonlinear](fx_linear_vs_nonlinear.png)

The linear damper (C = {config.linear_damper.C_N_s_m / 1e3:.0f} kN s/m,
{'bidirectional' if config.linear_damper.bidirectional else 'extension only'}) peaks at
{lin.force[0].max() / 1e3:.1f} kN at mid-stroke, where the nonlinear damper gives {abs(fd.loc['open_holes_force', 'dynamic']):.0f} N.
"""
    if md_readings:
        text += f"""
## Readings of eq. (12)
The paper's literal form puts d0 in parallel with the inlet holes before the outlets; the physical
reading (default) lets d0 see the full pressure drop. The step law is the paper's; the partial-coverage
law closes each hole as a circular segment.

{md_readings}"""
    text += """
## Assumptions
- The equations are the paper's (1)-(18) as read in `shared/design/damper-model.md`; the parameter
  provenance is in `parameters.csv` (Table 2, sec. 2.2.5.2, or "assumed" with the reason).
- The paper's bench curves are not available (figures lost), so this is the model's loop, not a
  comparison with the JS-30 test; the paper claims agreement "in a macro sense".
- Friction sign regularised with tanh(v / 1 mm/s) in dynamic runs; no cavitation (P >= 0);
  isothermal oil.
- The figures are over the last simulated cycle.
"""
    out.report(text, title=f"{design.name} characteristic")

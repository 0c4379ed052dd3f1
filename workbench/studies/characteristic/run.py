"""Run a characteristic study: the nominal loop (dynamic, quasi-static, linear), the velocity sweep
(the paper's Fig. 9) and the readings of eq. (12). Orchestration only: the physics is in
:mod:`workbench.damper`, the loop figures in :mod:`workbench.damper.metrics`."""

from __future__ import annotations

import pandas as pd

from workbench.damper import linear_damper, metrics, simulate
from workbench.excitation import sinusoid
from workbench.studies.characteristic.result import Result

#: the loop figures the report tabulates, in this order
LOOP_FIGURES = ["open_holes_force", "cushion_onset", "cushion_peak_position", "peak_extension_force",
                "end_of_stroke_force", "compression_plateau", "compression_plateau_spread", "peak_compression_force",
                "energy_per_cycle", "max_pressure", "max_extension_chamber_pressure", "max_compression_chamber_pressure",
                "rated_pressure_ratio", "first_hole_position", "last_hole_position"]
SWEEP_FIGURES = ["peak_extension_force", "compression_plateau", "energy_per_cycle", "cushion_peak_position",
                 "max_pressure", "max_extension_chamber_pressure", "max_compression_chamber_pressure",
                 "rated_pressure_ratio"]
READING_FIGURES = ["peak_extension_force", "cushion_onset", "cushion_peak_position", "energy_per_cycle"]


def loop_figures(results: dict) -> pd.DataFrame:
    """Catalogue metrics of design 0 of each result: metric, unit, one column per result, definition."""
    rows = []
    for name in LOOP_FIGURES:
        m = metrics.metric(name)
        row = {"metric": name, "unit": m.unit}
        for label, res in results.items():
            row[label] = float(metrics.evaluate(res, [name])[name][0])
        row["definition"] = " ".join(m.description.split())
        rows.append(row)
    return pd.DataFrame(rows)


def execute(config, context) -> Result:
    design = config.design.build(context.study_path)
    ex = config.excitation.build()
    lin_damper = linear_damper(config.linear_damper.C_N_s_m, bidirectional=config.linear_damper.bidirectional)
    dyn = simulate(design, ex, "dynamic")
    qs = simulate(design, ex, "quasi_static")
    lin = simulate(lin_damper, ex)

    sweep, rows = [], []
    for va in config.sweep.velocity_amplitudes_m_s:
        sx = sinusoid(amplitude=config.excitation.amplitude_m, velocity_amplitude=va, cycles=config.excitation.cycles,
                      samples_per_cycle=config.excitation.samples_per_cycle)
        r, rl = simulate(design, sx, "dynamic"), simulate(lin_damper, sx)
        sweep.append((r, rl))
        vals = metrics.evaluate(r, SWEEP_FIGURES)
        rows.append({"velocity_amplitude_m_s": sx.velocity_amplitude, "frequency_Hz": sx.frequency,
                     **{k: vals[k][0] for k in SWEEP_FIGURES},
                     "linear_peak_force": rl.force[0, sx.last_cycle()].max(), "converged": bool(r.converged[0])})

    readings = []
    if config.compare_readings:
        for network in ("physical", "literal"):
            for law in ("step", "partial"):
                r = simulate(design.with_options(flow_network=network, shielding=law), ex, "dynamic")
                v = metrics.evaluate(r, READING_FIGURES)
                readings.append({"flow_network": network, "shielding": law, **{k: v[k][0] for k in READING_FIGURES}})

    return Result(design=design, excitation=ex, dynamic=dyn, quasi_static=qs, linear=lin,
                  linear_C_N_s_m=config.linear_damper.C_N_s_m, linear_bidirectional=config.linear_damper.bidirectional,
                  sweep=tuple(sweep), sweep_figures=pd.DataFrame(rows),
                  loop_figures=loop_figures({"dynamic": dyn, "quasi_static": qs}),
                  sections=metrics.section_table(dyn), sections_quasi_static=metrics.section_table(qs),
                  section_points=metrics.section_points(dyn), readings=pd.DataFrame(readings),
                  design_label=config.design.label(context.study_path))

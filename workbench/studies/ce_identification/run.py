"""Orchestration of a ``ce_identification`` study: plate theory, the table, the damper runs.

The physics is in :mod:`workbench.shim` (plate solver, Ce, Cw), :mod:`workbench.damper.valve`
(eq. 17) and :mod:`workbench.damper.metrics`; this module only calls it and collects the
numbers into a :class:`~workbench.studies.ce_identification.result.Result`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from workbench.damper import make_batch, metrics, simulate
from workbench.damper.valve import shim_lift
from workbench.identification import changes_from_base
from workbench.reports.sections import relative_path
from workbench.shim import (
    STACK_MODES,
    bending_thickness,
    mean_lift_per_pressure,
    paper_pressure_field,
    plate_ce,
    read_ce_table,
    reference_pressure_field,
    resolve_ce,
    resolve_cw,
    shear_correction_ratio,
    shim_stack_deflection,
    stack_response,
    table_ce,
)
from workbench.studies.base import StudyContext
from workbench.studies.ce_identification.result import Result
from workbench.studies.ce_identification.schema import PAPER_CE, Config, coefficient_spec, shim_geometry
from workbench.studies.ce_identification.stack_curve import STACK_CASE, stack_curve, study_stack, with_lift_table

_ANNULUS = {"whole_face": "r0..r_s", "plateau": "r1..r2"}


def _geometry_table(geom, stack: str) -> pd.DataFrame:
    r0, r1, r2, rs, h, E, nu = geom
    equal = bool(np.all(h == h[0]))
    return pd.DataFrame([
        {"quantity": "r0 (clamp radius)", "value": r0 * 1e3, "unit": "mm"},
        {"quantity": "r1 (plateau inner radius)", "value": r1 * 1e3, "unit": "mm"},
        {"quantity": "r2 (plateau outer radius)", "value": r2 * 1e3, "unit": "mm"},
        {"quantity": "r_s (shim outer radius)", "value": rs * 1e3, "unit": "mm"},
        {"quantity": "shims", "value": float(h.size), "unit": "-"},
        {"quantity": "shim thicknesses", "value": float(h[0] * 1e3) if equal else np.nan,
         "unit": "mm" if equal else ", ".join(f"{x * 1e3:.3g}" for x in h) + " mm"},
        {"quantity": "E", "value": E / 1e9, "unit": "GPa"},
        {"quantity": "nu", "value": nu, "unit": "-"},
        {"quantity": "stack", "value": np.nan, "unit": stack},
    ])


def _cw_table(geom, stack: str, table_path: str, table_label: str) -> tuple[pd.DataFrame, dict, float]:
    """Cw from plate theory (both uniform references) and from the table; lifts per MPa by eq. (17)."""
    r0, r1, r2, rs, h, E, nu = geom
    sum_h3 = float(np.sum(h**3))
    rows, plate = [], {}
    for ref in ("whole_face", "plateau"):
        val, prov = resolve_cw("plate", *geom, reference=ref, stack=stack)
        plate[ref] = float(val)
        rows.append({"source": "Kirchhoff plate theory",
                     "uniform pressure over": "r0..r_s (whole face)" if ref == "whole_face" else "r1..r2 (plateau)",
                     "Cw_m4": float(val), "lift_um_per_MPa": shim_lift(1e6, 1.0, float(val), E, sum_h3) * 1e6,
                     "provenance": prov})
    cw_tab, prov = resolve_cw(table_path, *geom, table_name=relative_path(table_path))
    rows.append({"source": f"table ({table_label})", "uniform pressure over": "not stated (FEA 'theoretical')",
                 "Cw_m4": float(cw_tab), "lift_um_per_MPa": shim_lift(1e6, 1.0, float(cw_tab), E, sum_h3) * 1e6,
                 "provenance": prov})
    return pd.DataFrame(rows), plate, rows[0]["lift_um_per_MPa"]


def _ce_table(config: Config, geom, table_est) -> tuple[pd.DataFrame, dict]:
    """Ce from plate theory for every decay shape and reference, beside the table's and the paper's."""
    r0, r1, r2, rs, h, E, nu = geom
    P_list = np.array(config.pressures_MPa) * 1e6
    rows, plate = [], {}
    for fa in config.flat_at:
        for ref in config.references:
            est = plate_ce(r0, r1, r2, rs, h, E, nu, flat_at=fa, reference=ref, pressures=P_list, stack=config.stack)
            plate[(fa, ref)] = float(est.value)
            rows.append({"source": "Kirchhoff plate theory", "decay shape (flat_at)": fa,
                         "uniform reference": ref, "Ce": float(est.value),
                         "spread_over_pressures": float(est.maximum - est.minimum),
                         "ratio_to_paper": float(est.value) / PAPER_CE})
    rows.append({"source": f"table: {config.ce_table_label} (mean fea/uniform)", "decay shape (flat_at)": "quadratic (FEA)",
                 "uniform reference": "not stated", "Ce": float(table_est.value),
                 "spread_over_pressures": float(table_est.maximum - table_est.minimum),
                 "ratio_to_paper": float(table_est.value) / PAPER_CE})
    if table_est.printed_mean is not None:
        rows.append({"source": "table: mean of the printed ce column", "decay shape (flat_at)": "quadratic (FEA)",
                     "uniform reference": "not stated", "Ce": table_est.printed_mean,
                     "spread_over_pressures": np.nan, "ratio_to_paper": table_est.printed_mean / PAPER_CE})
    rows.append({"source": "paper, sec. 2.2.5.2", "decay shape (flat_at)": "quadratic", "uniform reference": "not stated",
                 "Ce": PAPER_CE, "spread_over_pressures": np.nan, "ratio_to_paper": 1.0})
    return pd.DataFrame(rows), plate


def _table_input(table: pd.DataFrame) -> pd.DataFrame:
    rows = table.reset_index().assign(pressure_MPa=lambda d: d["pressure"] / 1e6,
                                      fea_um=lambda d: d["fea_lift"] * 1e6,
                                      uniform_um=lambda d: d["uniform_lift"] * 1e6)
    return rows[["line", "pressure_MPa", "fea_um", "uniform_um", "ce"] + (["ce_printed"] if "ce_printed" in rows else [])]


def _fields(config: Config, geom) -> dict:
    """The pressure fields of the profiles, stresses and shear correction, by label."""
    r0, r1, r2, rs = geom[:4]
    fields = {f"paper field, flat_at={fa}": paper_pressure_field(r0, r1, r2, rs, flat_at=fa) for fa in config.flat_at}
    fields.update({f"uniform over {_ANNULUS[ref]}": reference_pressure_field(r0, r1, r2, rs, reference=ref)
                   for ref in config.references})
    return fields


def _stress_and_shear(config: Config, geom, fields) -> tuple[pd.DataFrame, pd.DataFrame]:
    r0, r1, r2, rs, h, E, nu = geom
    P_list = np.array(config.pressures_MPa) * 1e6
    stress_rows, shear_rows = [], []
    for label, fld in fields.items():
        d = shim_stack_deflection(P_list, fld, r0, rs, h, E, nu, stack=config.stack,
                                  shear_coefficient=config.shear_coefficient)
        for j, P in enumerate(P_list):
            row = {"field": label, "pressure_MPa": P / 1e6}
            for i in range(h.size):
                row[f"shim{i + 1}_MPa"] = float(d.max_bending_stress[j, i]) / 1e6
            stress_rows.append(row)
        for st in dict.fromkeys([config.stack, *STACK_MODES]):
            ratio = float(shear_correction_ratio(fld, r0, rs, h, E, nu, stack=st,
                                                 shear_coefficient=config.shear_coefficient))
            shear_rows.append({"field": label, "stack": st, "shear_over_bending_lift_percent": 100 * ratio})
    return pd.DataFrame(stress_rows), pd.DataFrame(shear_rows)


def _table_name(spec):
    """A table path as the reports name it (relative to the repository); None for the rest."""
    return relative_path(spec) if isinstance(spec, str) and spec.strip().lower() != "plate" else None


def _damper_effect(config: Config, design, geom, study_path: Path, stack=None, table=None):
    """Simulate the design with each case's Ce and Cw (one batch); per case the valve figures. With
    an as-built ``stack`` and its lift ``table``, one more case: the design's Ce on that table."""
    r0, r1, r2, rs, h, E, nu = geom
    sum_h3 = float(np.sum(h**3))
    ex = config.excitation.build()
    ces, cws, provs = [], [], []
    for case in config.damper_cases:
        ce_spec, cw_spec = coefficient_spec(case.Ce, study_path), coefficient_spec(case.Cw, study_path)
        ce, pce = resolve_ce(ce_spec, *geom, flat_at=case.flat_at, reference=case.reference,
                             table_name=_table_name(ce_spec))
        cw, pcw = resolve_cw(cw_spec, *geom, reference=case.reference, stack=config.stack,
                             table_name=_table_name(cw_spec))
        ces.append(float(ce))
        cws.append(float(cw))
        provs.append((pce, pcw))
    labels = [case.label for case in config.damper_cases]
    flats = [case.flat_at for case in config.damper_cases]
    if stack is not None:
        ces.append(float(design.params["Ce"][0]))
        cws.append(float(design.params["Cw"][0]))
        provs.append((design.info["Ce"].provenance, "not used: the stack's lift table (workbench.shim.contact)"))
        labels.append(STACK_CASE)
        flats.append(config.damper_cases[0].flat_at)
    batch = make_batch(design, {"Ce": np.array(ces), "Cw": np.array(cws)})
    if stack is not None:
        batch = with_lift_table(batch, table, [len(labels) - 1])
    res = simulate(batch, ex, "dynamic")
    vals = metrics.evaluate(res, ["compression_plateau", "peak_compression_force", "compression_plateau_spread",
                                  "peak_extension_force", "energy_per_cycle"])
    p_cmp = metrics.peak_compression_pressure(res)
    lift = shim_lift(p_cmp, np.array(ces), np.array(cws), E, sum_h3, batch.params["valve_max_lift"])
    rows = []
    for k, label in enumerate(labels):
        d = shim_stack_deflection(p_cmp[k], paper_pressure_field(r0, r1, r2, rs, flat_at=flats[k]), r0, rs, h, E,
                                  nu, stack=config.stack)
        stress = float(np.max(d.max_bending_stress))
        if label == STACK_CASE:
            lift[k] = min(float(table(ces[k] * p_cmp[k])), float(batch.params["valve_max_lift"][k]))
            stress = float(np.max(stack_response(stack, [ces[k] * p_cmp[k]]).max_bending_stress))
            cws[k] = lift[k] * stack.youngs_modulus[0] * stack.sum_h3 / (ces[k] * p_cmp[k])  # the stack's secant Cw
        rows.append({"case": label, "Ce": ces[k], "Cw_m4": cws[k], "valve_gain_CeCw_m4": ces[k] * cws[k],
                     "compression_plateau_N": float(vals["compression_plateau"][k]),
                     "peak_compression_force_N": float(vals["peak_compression_force"][k]),
                     "plateau_spread_percent": 100 * float(vals["compression_plateau_spread"][k]),
                     "max_compression_pressure_MPa": p_cmp[k] / 1e6,
                     "valve_lift_at_max_pressure_um": lift[k] * 1e6,
                     "max_shim_stress_at_max_pressure_MPa": stress / 1e6,
                     "peak_extension_force_kN": float(vals["peak_extension_force"][k]) / 1e3,
                     "converged": bool(res.converged[k]),
                     "Ce_source": provs[k][0], "Cw_source": provs[k][1]})
    last = ex.last_cycle()
    loops = {label: (ex.x[last], ex.v[last], res.force[k, last]) for k, label in enumerate(labels)}
    return pd.DataFrame(rows), loops, ex


def _lift_profiles(config: Config, geom, fields):
    r0, r1, r2, rs, h, E, nu = geom
    P_prof = config.profile_pressure_MPa * 1e6
    radii = np.linspace(r0, rs, 201)
    pressure, lift, outer = {}, {}, {}
    for label, fld in fields.items():
        d = shim_stack_deflection(P_prof, fld, r0, rs, h, E, nu, stack=config.stack, radii=radii,
                                  shear_coefficient=config.shear_coefficient)
        pressure[label] = fld(radii)
        lift[label] = d.lift
        outer[label] = float(d.outer_lift)
    return radii, pressure, lift, outer


def execute(config: Config, ctx: StudyContext) -> Result:
    """Cw, Ce from plate theory and the table, lift profiles, stresses, shear, damper runs."""
    design = config.design.build(ctx.study_path)
    base = config.design.model_copy(update={"overrides": {}, "Ce": None, "Cw": None}).build(ctx.study_path)
    geom = shim_geometry(design)
    r0, r1, r2, rs, h, E, nu = geom
    table_path = coefficient_spec(config.ce_table, ctx.study_path)
    table = read_ce_table(table_path)
    table_est = table_ce(table_path, name=relative_path(table_path))
    cw_df, cw_plate, cw_lift = _cw_table(geom, config.stack, table_path, config.ce_table_label)
    ce_df, ce_plate = _ce_table(config, geom, table_est)

    # absolute lifts per MPa: plate theory against the table
    fa0 = config.flat_at[0]
    kw = {"stack": config.stack, "shear_coefficient": config.shear_coefficient}
    d_field = shim_stack_deflection(1e6, paper_pressure_field(r0, r1, r2, rs, flat_at=fa0), r0, rs, h, E, nu, **kw)
    d_face = shim_stack_deflection(1e6, reference_pressure_field(r0, r1, r2, rs, reference="whole_face"),
                                   r0, rs, h, E, nu, **kw)
    tab_fea, tab_uni = mean_lift_per_pressure(table)
    w_tab_fea, w_tab_uni = tab_fea * 1e6, tab_uni * 1e6  # m per MPa
    abs_df = pd.DataFrame([
        {"lift at r_s per MPa": "uniform P over r0..r_s", "plate_theory_um": float(d_face.outer_lift) * 1e6,
         "table_um": w_tab_uni * 1e6, "plate_over_table": float(d_face.outer_lift) / w_tab_uni},
        {"lift at r_s per MPa": f"paper's field (flat_at={fa0!r})", "plate_theory_um": float(d_field.outer_lift) * 1e6,
         "table_um": w_tab_fea * 1e6, "plate_over_table": float(d_field.outer_lift) / w_tab_fea},
    ])
    fields = _fields(config, geom)
    radii, prof_p, prof_w, prof_out = _lift_profiles(config, geom, fields)
    stress_df, shear_df = _stress_and_shear(config, geom, fields)
    stack = study_stack(config.shim_stack, geom)
    curve, curve_summary = stack_curve(stack, config.stack_curve_MPa)
    as_built = config.shim_stack is not None
    damper_df, loops, ex = _damper_effect(config, design, geom, ctx.study_path, stack if as_built else None,
                                          curve_summary["table"] if as_built else None)
    thickness = {st: bending_thickness(h, st) for st in STACK_MODES}
    return Result(
        config=config, design=design, design_changes=changes_from_base(design, base), geometry=geom,
        table_path=Path(table_path), geometry_table=_geometry_table(geom, config.stack), cw=cw_df, ce=ce_df,
        table_input=_table_input(table), absolute_lifts=abs_df, stress=stress_df, shear=shear_df,
        cw_plate=cw_plate, cw_lift_per_MPa_um=float(cw_lift), ce_plate=ce_plate, table_ce=float(table_est.value),
        table_ce_printed=float("nan") if table_est.printed_mean is None else float(table_est.printed_mean),
        table_lift_fea=tab_fea, table_lift_uniform=tab_uni,
        plate_lift_face=float(d_face.outer_lift) / 1e6, plate_lift_field=float(d_field.outer_lift) / 1e6,
        radii=radii, profile_pressure=prof_p, profile_lift=prof_w, profile_outer_lift=prof_out,
        slenderness={st: (rs - r0) / t for st, t in thickness.items()}, bending_thickness=thickness,
        damper=damper_df, loops=loops, excitation_label=ex.label, velocity_amplitude=float(ex.velocity_amplitude),
        cycles=int(ex.cycles), stack_curve=curve, stack_summary=curve_summary,
    )

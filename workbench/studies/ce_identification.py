"""Study kind ``ce_identification``: the shim-stack valve's Cw and Ce (sec. 2.2.5.2, Table 1).

Reports, for the compression shim stack of the design:

- ``Cw`` from Kirchhoff plate theory (uniform reference pressure over r0..r_s and over r1..r2)
  and from the external table's uniform column;
- ``Ce`` of the paper's pressure field from plate theory, for each decay shape and reference
  annulus, beside the table's (the paper's Table 1: 0.3153) and why they differ;
- the lift profile w(r) under the paper's field and under the uniform reference, the largest
  bending stress in each shim, the Mindlin shear correction;
- the effect on the damper: the compression plateau force with each choice of Ce and Cw,
  simulated at the study's excitation (default the nominal bench case, 24.619 mm, 0.64 Hz).

The plate solver is :mod:`workbench.shim`; this module only orchestrates and writes.
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

import numpy as np
import pandas as pd
from pydantic import Field

from workbench.damper import make_batch, metrics, simulate
from workbench.errors import InputError, StudyFileError
from workbench.reports import ReportWriter
from workbench.reports.plotting import pyplot
from workbench.shim import (
    paper_pressure_field,
    plate_ce,
    read_ce_table,
    reference_pressure_field,
    resolve_ce,
    resolve_cw,
    shear_correction_ratio,
    shim_stack_deflection,
    table_ce,
)
from workbench.studies.base import StudyConfig, StudyContext, StudyModel
from workbench.studies.common import DesignSpec, SinusoidSpec, check_stroke

PAPER_CE = 0.3153  # sec. 2.2.5.2: mean of Table 1


class DamperCase(StudyModel):
    """One choice of Ce and Cw for the damper comparison: a number, "plate" or a table path."""

    label: str
    Ce: float | str
    Cw: float | str = "plate"
    flat_at: Literal["peak", "zero"] = "peak"
    reference: Literal["whole_face", "plateau"] = "whole_face"


def _default_cases():
    return [
        DamperCase(label="paper Ce (0.3153), plate Cw", Ce=PAPER_CE, Cw="plate"),
        DamperCase(label="plate-theory Ce, plate Cw", Ce="plate", Cw="plate"),
    ]


class Config(StudyConfig):
    kind: str = "ce_identification"
    design: DesignSpec = Field(default_factory=DesignSpec)
    ce_table: str = "data/table1_ce.csv"
    ce_table_label: str = "the paper's Table 1"
    flat_at: list[Literal["peak", "zero"]] = Field(default=["peak", "zero"], min_length=1)
    references: list[Literal["whole_face", "plateau"]] = Field(default=["whole_face", "plateau"],
                                                               min_length=1)
    pressures_MPa: list[float] = Field(default=[0.5, 1.0, 1.5, 2.0, 2.5], min_length=1)
    profile_pressure_MPa: float = Field(default=1.0, gt=0)
    stack: Literal["free", "locked"] = "free"
    shear_coefficient: float = Field(default=5.0 / 6.0, gt=0)
    excitation: SinusoidSpec = Field(default_factory=lambda: SinusoidSpec(
        amplitude_m=24.619e-3, frequency_Hz=0.64, cycles=2))
    damper_cases: list[DamperCase] = Field(default_factory=_default_cases, min_length=1)


def _geometry(design):
    p = design.params
    h = design.shim_thicknesses[0]
    h = h[np.isfinite(h)]
    return (float(p["r0"][0]), float(p["r1"][0]), float(p["r2"][0]), float(p["r_s"][0]), h,
            float(p["E"][0]), float(p["nu"][0]))


def _spec(value, study_path: Path):
    """A Ce/Cw spec from the study file: numbers as is, 'plate', or a path relative to the file."""
    if isinstance(value, str) and value.strip().lower() != "plate":
        p = Path(value)
        return str(p if p.is_absolute() else study_path.parent / p)
    return value


def check(config: Config, path) -> None:
    path = Path(path)
    design = config.design.build(path)
    check_stroke(design, config.excitation.build(), path, "excitation.amplitude_m")
    table = _spec(config.ce_table, path)
    try:
        read_ce_table(table)
    except InputError as exc:
        raise StudyFileError(path, "ce_table", config.ce_table, str(exc)) from None
    for k, p in enumerate(config.pressures_MPa):
        if not p > 0:
            raise StudyFileError(path, f"pressures_MPa[{k}]", p, "must be > 0 MPa")
    geom = _geometry(design)
    labels = set()
    for k, case in enumerate(config.damper_cases):
        if case.label in labels:
            raise StudyFileError(path, f"damper_cases[{k}].label", case.label, "labels must be unique")
        labels.add(case.label)
        for key in ("Ce", "Cw"):
            try:
                if key == "Ce":
                    resolve_ce(_spec(case.Ce, path), *geom, flat_at=case.flat_at, reference=case.reference)
                else:
                    resolve_cw(_spec(case.Cw, path), *geom, reference=case.reference, stack=config.stack)
            except InputError as exc:
                raise StudyFileError(path, f"damper_cases[{k}].{key}", getattr(case, key), str(exc)) from None


def _fmt(x, digits=4):
    return f"{x:.{digits}g}"


def run(config: Config, context: StudyContext) -> None:
    plt = pyplot()
    out = ReportWriter(context.out_dir)
    design = config.design.build(context.study_path)
    r0, r1, r2, rs, h, E, nu = geom = _geometry(design)
    sum_h3 = float(np.sum(h**3))
    table_path = _spec(config.ce_table, context.study_path)
    table = read_ce_table(table_path)
    table_est = table_ce(table_path)
    P_list = np.array(config.pressures_MPa) * 1e6
    stack = config.stack

    # --- geometry --------------------------------------------------------------------------
    geo = pd.DataFrame([
        {"quantity": "r0 (clamp radius)", "value": r0 * 1e3, "unit": "mm"},
        {"quantity": "r1 (plateau inner radius)", "value": r1 * 1e3, "unit": "mm"},
        {"quantity": "r2 (plateau outer radius)", "value": r2 * 1e3, "unit": "mm"},
        {"quantity": "r_s (shim outer radius)", "value": rs * 1e3, "unit": "mm"},
        {"quantity": "shims", "value": float(h.size), "unit": "-"},
        {"quantity": "shim thicknesses", "value": float(h[0] * 1e3) if np.all(h == h[0]) else np.nan,
         "unit": "mm" if np.all(h == h[0]) else ", ".join(f"{x * 1e3:.3g}" for x in h) + " mm"},
        {"quantity": "E", "value": E / 1e9, "unit": "GPa"},
        {"quantity": "nu", "value": nu, "unit": "-"},
        {"quantity": "stack", "value": np.nan, "unit": stack},
    ])
    md_geo = out.table("geometry", geo)

    # --- Cw ------------------------------------------------------------------------------
    cw_rows = []
    cw_plate = {}
    for ref in ("whole_face", "plateau"):
        val, prov = resolve_cw("plate", *geom, reference=ref, stack=stack)
        cw_plate[ref] = float(val)
        cw_rows.append({"source": "Kirchhoff plate theory",
                        "uniform pressure over": "r0..r_s (whole face)" if ref == "whole_face" else "r1..r2 (plateau)",
                        "Cw_m4": float(val), "lift_um_per_MPa": float(val) * 1e6 / (E * sum_h3) * 1e6,
                        "provenance": prov})
    cw_tab, prov = resolve_cw(table_path, *geom)
    cw_rows.append({"source": f"table ({config.ce_table_label})", "uniform pressure over": "not stated (FEA 'theoretical')",
                    "Cw_m4": float(cw_tab), "lift_um_per_MPa": float(cw_tab) * 1e6 / (E * sum_h3) * 1e6,
                    "provenance": prov})
    cw_df = pd.DataFrame(cw_rows)
    md_cw = out.table("cw", cw_df, float_format=".5g")

    # --- Ce ------------------------------------------------------------------------------
    ce_rows = []
    ce_plate = {}
    for fa in config.flat_at:
        for ref in config.references:
            est = plate_ce(r0, r1, r2, rs, h, E, nu, flat_at=fa, reference=ref, pressures=P_list, stack=stack)
            ce_plate[(fa, ref)] = float(est.value)
            ce_rows.append({"source": "Kirchhoff plate theory", "decay shape (flat_at)": fa,
                            "uniform reference": ref, "Ce": float(est.value),
                            "spread_over_pressures": float(est.maximum - est.minimum),
                            "ratio_to_paper": float(est.value) / PAPER_CE})
    ce_rows.append({"source": f"table: {config.ce_table_label} (mean fea/uniform)", "decay shape (flat_at)": "quadratic (FEA)",
                    "uniform reference": "not stated", "Ce": float(table_est.value),
                    "spread_over_pressures": float(table_est.maximum - table_est.minimum),
                    "ratio_to_paper": float(table_est.value) / PAPER_CE})
    if table_est.printed_mean is not None:
        ce_rows.append({"source": "table: mean of the printed ce column", "decay shape (flat_at)": "quadratic (FEA)",
                        "uniform reference": "not stated", "Ce": table_est.printed_mean,
                        "spread_over_pressures": np.nan, "ratio_to_paper": table_est.printed_mean / PAPER_CE})
    ce_rows.append({"source": "paper, sec. 2.2.5.2", "decay shape (flat_at)": "quadratic", "uniform reference": "not stated",
                    "Ce": PAPER_CE, "spread_over_pressures": np.nan, "ratio_to_paper": 1.0})
    ce_df = pd.DataFrame(ce_rows)
    md_ce = out.table("ce", ce_df)
    tab_rows = table.reset_index().assign(pressure_MPa=lambda d: d["pressure"] / 1e6,
                                          fea_um=lambda d: d["fea_lift"] * 1e6,
                                          uniform_um=lambda d: d["uniform_lift"] * 1e6)
    tab_show = tab_rows[["line", "pressure_MPa", "fea_um", "uniform_um", "ce"] +
                        (["ce_printed"] if "ce_printed" in tab_rows else [])]
    md_table = out.table("ce_table_input", tab_show)

    # --- absolute lifts: plate theory against the table --------------------------------------
    fa0, ref0 = config.flat_at[0], config.references[0]
    field0 = paper_pressure_field(r0, r1, r2, rs, flat_at=fa0)
    uni_face = reference_pressure_field(r0, r1, r2, rs, reference="whole_face")
    d_field = shim_stack_deflection(1e6, field0, r0, rs, h, E, nu, stack=stack, shear_coefficient=config.shear_coefficient)
    d_face = shim_stack_deflection(1e6, uni_face, r0, rs, h, E, nu, stack=stack, shear_coefficient=config.shear_coefficient)
    w_tab_uni = float(np.mean(table["uniform_lift"] / table["pressure"])) * 1e6  # m per MPa
    w_tab_fea = float(np.mean(table["fea_lift"] / table["pressure"])) * 1e6
    abs_df = pd.DataFrame([
        {"lift at r_s per MPa": "uniform P over r0..r_s", "plate_theory_um": float(d_face.outer_lift) * 1e6,
         "table_um": w_tab_uni * 1e6, "plate_over_table": float(d_face.outer_lift) / w_tab_uni},
        {"lift at r_s per MPa": f"paper's field (flat_at={fa0!r})", "plate_theory_um": float(d_field.outer_lift) * 1e6,
         "table_um": w_tab_fea * 1e6, "plate_over_table": float(d_field.outer_lift) / w_tab_fea},
    ])
    md_abs = out.table("absolute_lifts", abs_df)

    # --- lift profiles --------------------------------------------------------------------
    P_prof = config.profile_pressure_MPa * 1e6
    fields = {f"paper field, flat_at={fa}": paper_pressure_field(r0, r1, r2, rs, flat_at=fa) for fa in config.flat_at}
    fields.update({f"uniform over {'r0..r_s' if ref == 'whole_face' else 'r1..r2'}":
                   reference_pressure_field(r0, r1, r2, rs, reference=ref) for ref in config.references})
    fig, (ax_p, ax_w) = plt.subplots(2, 1, figsize=(8, 7), sharex=True, gridspec_kw={"height_ratios": [1, 2]})
    prof_cols = {}
    radii = np.linspace(r0, rs, 201)
    for label, fld in fields.items():
        d = shim_stack_deflection(P_prof, fld, r0, rs, h, E, nu, stack=stack, radii=radii,
                                  shear_coefficient=config.shear_coefficient)
        style = "-" if label.startswith("paper") else "--"
        ax_p.plot(radii * 1e3, fld(radii), style, label=label)
        ax_w.plot(radii * 1e3, d.lift * 1e6, style, label=f"{label}: w(r_s) = {float(d.outer_lift) * 1e6:.2f} um")
        prof_cols[f"w_um [{label}]"] = d.lift * 1e6
    ax_w.axhline(w_tab_fea * 1e6 * config.profile_pressure_MPa, color="k", lw=0.8, ls=":",
                 label=f"table FEA lift at r_s ({w_tab_fea * 1e6 * config.profile_pressure_MPa:.2f} um)")
    for r in (r1, r2):
        ax_p.axvline(r * 1e3, color="gray", lw=0.5)
        ax_w.axvline(r * 1e3, color="gray", lw=0.5)
    ax_p.set(ylabel="p(r) / P", title=f"shim-stack pressure fields and lift profiles (P = {config.profile_pressure_MPa:g} MPa)")
    ax_p.legend(fontsize=8)
    ax_w.set(xlabel="radius r [mm] (clamped at r0, free at r_s)", ylabel="lift w(r) [um] (Kirchhoff)")
    ax_w.legend(fontsize=8)
    ax_w.grid(alpha=0.3)
    out.figure("lift_profiles", fig)
    out.table("lift_profiles", pd.DataFrame({"r_mm": radii * 1e3, **prof_cols}), markdown=False)

    # --- stresses and shear correction ----------------------------------------------------
    stress_rows = []
    shear_rows = []
    for label, fld in fields.items():
        d = shim_stack_deflection(P_list, fld, r0, rs, h, E, nu, stack=stack, shear_coefficient=config.shear_coefficient)
        for j, P in enumerate(P_list):
            row = {"field": label, "pressure_MPa": P / 1e6}
            for i in range(h.size):
                row[f"shim{i + 1}_MPa"] = float(d.max_bending_stress[j, i]) / 1e6
            stress_rows.append(row)
        for st in dict.fromkeys([stack, "free", "locked"]):
            ratio = float(shear_correction_ratio(fld, r0, rs, h, E, nu, stack=st,
                                                 shear_coefficient=config.shear_coefficient))
            shear_rows.append({"field": label, "stack": st, "shear_over_bending_lift_percent": 100 * ratio})
    stress_df = pd.DataFrame(stress_rows)
    md_stress = out.table("max_bending_stress", stress_df)
    shear_df = pd.DataFrame(shear_rows)
    md_shear = out.table("shear_correction", shear_df)

    # --- effect on the damper -------------------------------------------------------------
    ex = config.excitation.build()
    ces, cws, provs = [], [], []
    for case in config.damper_cases:
        ce, pce = resolve_ce(_spec(case.Ce, context.study_path), *geom, flat_at=case.flat_at, reference=case.reference)
        cw, pcw = resolve_cw(_spec(case.Cw, context.study_path), *geom, reference=case.reference, stack=stack)
        ces.append(float(ce))
        cws.append(float(cw))
        provs.append((pce, pcw))
    batch = make_batch(design, {"Ce": np.array(ces), "Cw": np.array(cws)})
    res = simulate(batch, ex, "dynamic")
    vals = metrics.evaluate(res, ["compression_plateau", "peak_compression_force", "compression_plateau_spread",
                                  "peak_extension_force", "energy_per_cycle"])
    last = ex.last_cycle()
    cmp_mask = last & (ex.v < -1e-9 * ex.velocity_amplitude)
    p_cmp = res.pressure[:, cmp_mask].max(axis=1)
    case_rows = []
    for k, case in enumerate(config.damper_cases):
        gain = ces[k] * cws[k]
        lift = gain * p_cmp[k] / (E * sum_h3)
        d = shim_stack_deflection(p_cmp[k], paper_pressure_field(r0, r1, r2, rs, flat_at=case.flat_at), r0, rs, h, E,
                                  nu, stack=stack)
        case_rows.append({"case": case.label, "Ce": ces[k], "Cw_m4": cws[k], "valve_gain_CeCw_m4": gain,
                          "compression_plateau_N": float(vals["compression_plateau"][k]),
                          "peak_compression_force_N": float(vals["peak_compression_force"][k]),
                          "plateau_spread_percent": 100 * float(vals["compression_plateau_spread"][k]),
                          "max_compression_pressure_MPa": p_cmp[k] / 1e6,
                          "valve_lift_at_max_pressure_um": lift * 1e6,
                          "max_shim_stress_at_max_pressure_MPa": float(np.max(d.max_bending_stress)) / 1e6,
                          "peak_extension_force_kN": float(vals["peak_extension_force"][k]) / 1e3,
                          "converged": bool(res.converged[k]),
                          "Ce_source": provs[k][0], "Cw_source": provs[k][1]})
    case_df = pd.DataFrame(case_rows)
    md_cases = out.table("damper_effect", case_df.drop(columns=["Ce_source", "Cw_source"]))
    out.table("damper_effect_sources", case_df[["case", "Ce_source", "Cw_source"]])

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.5))
    xm = ex.x[last] * 1e3
    for k, case in enumerate(config.damper_cases):
        ax1.plot(xm, res.force[k, last] / 1e3, label=case.label)
        ax2.plot(xm[ex.v[last] < 0], -res.force[k, last][ex.v[last] < 0], label=case.label)
    ax1.set(xlabel="x [mm]", ylabel="F [kN]", title=f"F-x loop, {ex.label}")
    ax2.set(xlabel="x [mm]", ylabel="compression force |F| [N]", title="compression stroke (shim-stack valve plateau)")
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    out.figure("damper_effect", fig)

    # --- report ---------------------------------------------------------------------------
    cf = case_df.set_index("case")
    plate_default = ce_plate.get((fa0, ref0))
    ratio_uni = float(abs_df["plate_over_table"].iloc[0])
    ratio_fld = float(abs_df["plate_over_table"].iloc[1])
    shear_default = shear_df[(shear_df["stack"] == stack)]
    case_lines = "\n".join(
        f"- **{c}**: Ce = {r['Ce']:.4f}, Cw = {r['Cw_m4']:.4g} m^4 (G = Ce*Cw = {r['valve_gain_CeCw_m4']:.4g} m^4): "
        f"compression plateau **{r['compression_plateau_N']:.0f} N**, peak compression force "
        f"{r['peak_compression_force_N']:.0f} N, chamber pressure up to {r['max_compression_pressure_MPa']:.2f} MPa, "
        f"valve lift {r['valve_lift_at_max_pressure_um']:.1f} um there."
        for c, r in cf.iterrows())
    src_lines = "\n".join(f"- {c}: {r['Ce_source']}; {r['Cw_source']}" for c, r in cf.iterrows())
    first, second = case_df.iloc[0], case_df.iloc[min(1, len(case_df) - 1)]
    delta = 100 * (second["compression_plateau_N"] / first["compression_plateau_N"] - 1)
    text = f"""# {design.name}: the compression shim-stack valve, Cw and Ce (sec. 2.2.5.2)

Study file: `{context.study_path}`. Shim stack: {h.size} shims, {', '.join(f'{x * 1e3:g}' for x in h)} mm,
clamped at r0 = {r0 * 1e3:g} mm, free at r_s = {rs * 1e3:g} mm, E = {E / 1e9:g} GPa, nu = {nu:g}, {stack} stack
(free-sliding shims bend together, stiffness E sum(h^3)/(12(1-nu^2)), the assumption behind eq. (17)).
Plate solver: exact axisymmetric Kirchhoff solution of eqs. (15)-(16) (`workbench.shim`).
External table: `{config.ce_table}` — **{config.ce_table_label}**.

{md_geo}
## Cw: the deflection coefficient of eq. (17)
`Cw = w(r_s) E sum(h^3) / P` under a uniform pressure P. The paper does not say over which annulus its
"uniform P" acts. **This workbench uses the uniform pressure over the whole face r0..r_s** (the design
note's choice): **Cw = {cw_plate['whole_face']:.4e} m^4**, i.e. w(r_s) = {cw_rows[0]['lift_um_per_MPa']:.3f} um per MPa
on this stack. Over the plateau r1..r2 only it would be {cw_plate['plateau']:.4e} m^4.

{md_cw}
## Ce: the equivalent-pressure correction factor
The paper's field: uniform P on r1..r2 = {r1 * 1e3:g}..{r2 * 1e3:g} mm, falling quadratically to zero on r0..r1 and
on r2..r_s. "Quadratic" leaves the shape open (`flat_at="peak"`: p = P(1 - x^2), slope continuous at the
plateau; `"zero"`: p = P(1 - x)^2, zero slope at the zero-pressure edge), and the uniform reference
annulus is not stated either; each combination is below. Ce = lift under the field / lift under the
uniform reference, at each pressure of {', '.join(f'{p:g}' for p in config.pressures_MPa)} MPa, averaged (the paper's
procedure). The plate is linear, so the ratio does not depend on the pressure (spread ~1e-16).

{md_ce}
**Plate theory does not give the paper's 0.3153** (with the whole-face reference, flat_at={fa0!r}:
Ce = {plate_default:.4f}, {plate_default / PAPER_CE:.2f} times the paper's), **and nothing is tuned to make it.**
The reason is in the absolute lifts: Table 1's "theoretical result under uniform pressure P" is
{w_tab_uni * 1e6:.3f} um per MPa, while Kirchhoff theory for the stated geometry gives
{float(d_face.outer_lift) * 1e6:.3f} um per MPa for uniform P over r0..r_s — **{ratio_uni:.1f} times more**
(and {ratio_fld:.1f} times Table 1's FEA lift under the real field). No choice of annulus closes a gap
of that size, so the FEA model behind Table 1 (and its "theoretical" reference) had details the paper
does not give — the clamp or seat geometry, contact between the shims or with a seat, a different
loaded annulus or stack model. What the workbench reproduces is the *procedure* (ratio of a
non-uniform-field solution to a uniform one, averaged over the pressures of Table 1) and the table's
own ratio, {table_est.value:.4f} (recomputed fea/uniform; the printed column averages to
{table_est.printed_mean if table_est.printed_mean is not None else float('nan'):.5f}; the paper rounds both to 0.3153).

{md_abs}
Table 1 as read (`{config.ce_table}`, lifts converted to um):

{md_table}
## The lift profile
![lift profiles](lift_profiles.png)

Under the paper's field the lift at r_s is {float(d_field.outer_lift) * 1e6:.2f} um per MPa against
{float(d_face.outer_lift) * 1e6:.2f} um per MPa under uniform pressure over the whole face: the ramps carry
less load, and the load sits nearer the clamp.

## Stresses in the shims
Largest |sigma_r| or |sigma_t| over the radius in each shim (outer fibre; free stack: shim i carries
the share h_i^3 / sum(h^3) of the moments; the clamped edge governs), Kirchhoff theory:

{md_stress}
## Mindlin shear correction
The shear deflection adds `int Q/(kappa G sum h) dr` (kappa = {config.shear_coefficient:.4g}) to the Kirchhoff lift
at r_s; relative to the bending lift:

{md_shear}
For the free stack it is {shear_default['shear_over_bending_lift_percent'].min():.2f}..{shear_default['shear_over_bending_lift_percent'].max():.2f} %
over these fields: thin-plate theory is adequate for Cw and Ce here; a locked stack (one 2.5 mm plate)
would need the correction.

## Effect on the damper
Simulated with the dynamic model at {ex.label} (velocity amplitude {ex.velocity_amplitude:.3f} m/s), everything
else as the design; last of {ex.cycles} cycles. The design itself (`{config.design.base}`) carries
Ce = {design.params['Ce'][0]:.4g} ({design.info['Ce'].provenance}) and Cw = {design.params['Cw'][0]:.4g} m^4
({design.info['Cw'].provenance}); each case below replaces both.

{case_lines}

Going from the first case to the second changes the compression plateau by **{delta:+.0f} %**. The valve
flow grows as G P^1.5 (eq. 18), so the plateau force scales roughly as G^(-2/3) where the valve dominates
(d0 carries the rest).

{md_cases}
![damper effect](damper_effect.png)

Which Ce and Cw each case used:

{src_lines}

## Sources and assumptions
- The paper, sec. 2.2.5 (eqs. 14-18), Table 1 (copied to `{config.ce_table}`), Table 2 (geometry);
  `shared/design/damper-model.md` (uniform reference over r0..r_s for Cw; Table 1 not to be tuned to).
- Kirchhoff plate theory for a clamped-free annulus; free-sliding shims of equal radius; no seat
  contact, no preload, no lift stop (the design's `valve_max_lift` = {design.params['valve_max_lift'][0]:g} m).
- The damper runs use the dynamic solver (compressible oil, implicit BDF2); the plateau is the median
  compression force while |v| >= half its amplitude.
"""
    out.report(text, title=f"{design.name} Ce identification")

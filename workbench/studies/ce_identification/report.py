"""The ``ce_identification`` report: tables, figures and the Markdown text.

Every number in the prose is formatted from the
:class:`~workbench.studies.ce_identification.result.Result`.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from workbench.reports import ReportWriter
from workbench.reports.display import MODEL_RESOLUTION, difference, number, number_range, quantity, signed
from workbench.reports.figures import LoopCurve, fx_loop_figure
from workbench.reports.page import Figure, KeyNumber, Page, Section, Summary, run_warnings, write_page
from workbench.reports.plotting import pyplot
from workbench.reports.sections import design_title, inherited_values_section, relative_path
from workbench.reports.writer import markdown_table
from workbench.studies.base import StudyContext
from workbench.studies.ce_identification.result import Result
from workbench.studies.ce_identification.schema import PAPER_CE
from workbench.studies.ce_identification.stack_curve import stack_figure

#: Thin-plate (Kirchhoff) theory counts as adequate where the Mindlin shear deflection adds less
#: than this to the bending lift [%]: below the other uncertainties of eq. (17) (Ce, the loaded
#: annulus), which are tens of per cent.
SHEAR_ADEQUATE_PERCENT = 5.0

# The damper-effect table in the report: the columns a reader needs, in display units (N, MPa, um).
_DAMPER_COLUMNS = {
    "case": "case",
    "Ce": "Ce [-]",
    "valve_gain_CeCw_m4": "G = Ce Cw [m^4]",
    "compression_plateau_N": "compression plateau [N]",
    "peak_compression_force_N": "peak compression force [N]",
    "max_compression_pressure_MPa": "peak chamber pressure [MPa]",
    "valve_lift_at_max_pressure_um": "valve lift there [um]",
    "max_shim_stress_at_max_pressure_MPa": "largest shim stress there [MPa]",
}


def _tables(result: Result, out: ReportWriter) -> dict[str, str]:
    md = {"geometry": out.table("geometry", result.geometry_table),
          "cw": out.table("cw", result.cw, float_format=".5g"),
          "ce": out.table("ce", result.ce),
          "table": out.table("ce_table_input", result.table_input) if len(result.table_input) else "",
          "absolute": out.table("absolute_lifts", result.absolute_lifts),
          "stress": out.table("max_bending_stress", result.stress),
          "shear": out.table("shear_correction", result.shear)}
    prof = {f"w_um [{label}]": w * 1e6 for label, w in result.profile_lift.items()}
    out.table("lift_profiles", pd.DataFrame({"r_mm": result.radii * 1e3, **prof}), markdown=False)
    df = result.damper
    out.table("damper_effect", df.drop(columns=["Ce_source", "Cw_source"]), markdown=False)
    md["damper"] = markdown_table(df[list(_DAMPER_COLUMNS)].rename(columns=_DAMPER_COLUMNS))
    out.text("damper_effect.md", md["damper"])
    out.table("damper_effect_sources", df[["case", "Ce_source", "Cw_source"]])
    md["stack_curve"] = out.table("stack_curve", result.stack_curve, float_format=".4g")
    return md


def stack_lines(result: Result, md_curve: str) -> list[str]:
    """The compression stack as built: its lift against pressure, knee, stop and the kernels' table."""
    s, cfg = result.stack_summary, result.config
    t = s["table"]
    what = ("the study's `shim_stack` (as built)" if cfg.shim_stack is not None
            else "the design's stack of equal shims (eq. 17: a straight line, Cw)")
    k = result.stack_curve["stiffness_MPa_per_mm"].to_numpy()
    knee = (f"The tangent stiffness goes from {number(k[0], 4)} to {number(k[-1], 4)} MPa/mm over the pressures shown"
            + (" (a knee: a gap closes)." if abs(k[-1] / k[0] - 1.0) > 0.01 else " (linear)."))
    lines = ["## The compression stack: lift against pressure",
             f"Stack: {what}, {s['n_shims']} shims; each shim an annular Kirchhoff plate clamped at r0, shims in",
             "frictionless contact where they overlap (`workbench.shim.contact`). The pressure is the valve",
             "pressure on the face shim (uniform over r0..r_s: Ce times the chamber pressure in the damper).", "",
             knee,
             ("No preload" if s["cracking_pressure"] == 0.0 else
              f"Cracking pressure (preload): {quantity(s['cracking_pressure'], 'Pa')}") + "; the lift stop is reached at "
             + (quantity(s['stop_pressure'], 'Pa') if s['stop_pressure'] < float('inf') else "no pressure (no stop)")
             + f". The damper kernels interpolate a {t.pressure.size}-knot table of this curve"
             + (" (the damper case `as-built stack (lift table)`)." if cfg.shim_stack is not None else "."), "", md_curve, ""]
    return lines


def _lift_figure(result: Result, out: ReportWriter) -> None:
    plt = pyplot()
    r0, r1, r2, rs = result.geometry[:4]
    p_mpa = result.config.profile_pressure_MPa
    fig, (ax_p, ax_w) = plt.subplots(2, 1, figsize=(8, 7), sharex=True, gridspec_kw={"height_ratios": [1, 2]})
    r_mm = result.radii * 1e3
    for label, p in result.profile_pressure.items():
        style = "-" if label.startswith("paper") else "--"
        ax_p.plot(r_mm, p, style, label=label)
        ax_w.plot(r_mm, result.profile_lift[label] * 1e6, style,
                  label=f"{label}: w(r_s) = {number(result.profile_outer_lift[label] * 1e6)} um")
    tab = result.table_lift_fea * 1e6 * p_mpa * 1e6  # um at the profile pressure
    if np.isfinite(tab):
        ax_w.axhline(tab, color="k", lw=0.8, ls=":", label=f"table FEA lift at r_s ({number(tab)} um)")
    for r in (r1, r2):
        ax_p.axvline(r * 1e3, color="gray", lw=0.5)
        ax_w.axvline(r * 1e3, color="gray", lw=0.5)
    ax_p.set(ylabel="pressure p(r) / P [-]",
             title=f"shim-stack pressure fields and lift profiles (P = {number(p_mpa)} MPa)")
    ax_p.legend(fontsize=8)
    ax_w.set(xlabel="radius r [mm] (clamped at r0, free at r_s)", ylabel="lift w(r) [um] (Kirchhoff)")
    ax_w.legend(fontsize=8)
    ax_w.grid(alpha=0.3)
    out.figure("lift_profiles", fig)


def _damper_figure(result: Result, out: ReportWriter) -> None:
    curves = [LoopCurve(label, x, f, v) for label, (x, v, f) in result.loops.items()]
    out.figure("damper_effect", fx_loop_figure(curves, title=f"F-x loop, {result.excitation_label}"))


# --- prose --------------------------------------------------------------------------------------
def _intro(result: Result, ctx: StudyContext, md_geo: str) -> list[str]:
    cfg = result.config
    r0, r1, r2, rs, h, E, nu = result.geometry
    title = design_title(result.design.name, result.design_changes)
    return [
        f"# {title}: the compression shim-stack valve, Cw and Ce (sec. 2.2.5.2)", "",
        f"Study file: `{relative_path(ctx.study_path)}`. Shim stack: {h.size} shims, "
        f"{', '.join(f'{number(x * 1e3)}' for x in h)} mm,",
        f"clamped at r0 = {number(r0 * 1e3)} mm, free at r_s = {number(rs * 1e3)} mm, E = {number(E / 1e9)} GPa, nu = {number(nu)}, "
        f"{cfg.stack} stack",
        "(free-sliding shims bend together, stiffness E sum(h^3)/(12(1-nu^2)), the assumption behind eq. (17)).",
        "Plate solver: exact axisymmetric Kirchhoff solution of eqs. (15)-(16) (`workbench.shim`).",
        (f"External table: `{cfg.ce_table}` — **{cfg.ce_table_label}**." if cfg.ce_table is not None else
         "No FEA or measured table of this valve (`ce_table: null`): plate theory only."), "", md_geo,
    ]


def _cw_ce_lines(result: Result, md: dict) -> list[str]:
    cfg = result.config
    r1, r2 = result.geometry[1:3]
    fa0, ref0 = cfg.flat_at[0], cfg.references[0]
    plate = result.ce_plate.get((fa0, ref0))
    face_um, field_um = result.plate_lift_face * 1e12, result.plate_lift_field * 1e12  # um per MPa
    uni_um, fea_um = result.table_lift_uniform * 1e12, result.table_lift_fea * 1e12
    spread = float(result.ce[result.ce["source"] == "Kirchhoff plate theory"]["spread_over_pressures"].max())
    return [
        "## Cw: the deflection coefficient of eq. (17)",
        "`Cw = w(r_s) E sum(h^3) / P` under a uniform pressure P. The paper does not say over which annulus its",
        "\"uniform P\" acts. **This workbench uses the uniform pressure over the whole face r0..r_s** (the design",
        f"note's choice): **Cw = {number(result.cw_plate['whole_face'])} m^4**, i.e. w(r_s) = "
        f"{number(result.cw_lift_per_MPa_um)} um per MPa",
        f"on this stack. Over the plateau r1..r2 only it would be {number(result.cw_plate['plateau'])} m^4.", "",
        md["cw"],
        "## Ce: the equivalent-pressure correction factor",
        f"The paper's field: uniform P on r1..r2 = {number(r1 * 1e3)}..{number(r2 * 1e3)} mm, falling quadratically to zero on "
        "r0..r1 and",
        "on r2..r_s. \"Quadratic\" leaves the shape open (`flat_at=\"peak\"`: p = P(1 - x^2), slope continuous at the",
        "plateau; `\"zero\"`: p = P(1 - x)^2, zero slope at the zero-pressure edge), and the uniform reference",
        "annulus is not stated either; each combination is below. Ce = lift under the field / lift under the",
        f"uniform reference, at each pressure of {', '.join(f'{number(p)}' for p in cfg.pressures_MPa)} MPa, averaged "
        "(the paper's",
        "procedure). The plate is linear, so the ratio does not depend on the pressure (largest spread "
        f"{difference(spread, '1', 1.0, 2)}{', round-off' if 0 < spread <= MODEL_RESOLUTION else ''}).", "",
        md["ce"],
        *(_table_lines(result, md, plate, face_um, field_um, uni_um, fea_um) if cfg.ce_table is not None else [
            "No table of this valve was given, so Ce and Cw are plate theory's alone: the paper's field and",
            "reference are assumptions (above, each combination), and the real valve (seat, clamp, preload, contact",
            "between shims) may differ from them by a large factor. Calibrate the valve gain G = Ce Cw on bench",
            "tests before trusting the compression plateau.", "", md["absolute"]]),
    ]


def _table_lines(result: Result, md: dict, plate, face_um, field_um, uni_um, fea_um) -> list[str]:
    cfg = result.config
    fa0, ref0 = cfg.flat_at[0], cfg.references[0]
    return [
        f"**Plate theory does not give the paper's {PAPER_CE}** (with the {ref0} reference, flat_at={fa0!r}:",
        f"Ce = {number(plate)}, {number(plate / PAPER_CE)} times the paper's), **and nothing is tuned to make it.**",
        "The reason is in the absolute lifts: the table's \"theoretical result under uniform pressure P\" is",
        f"{number(uni_um)} um per MPa, while Kirchhoff theory for the stated geometry gives",
        f"{number(face_um)} um per MPa for uniform P over r0..r_s — **{number(face_um / uni_um, 3)} times more**",
        f"(and {number(field_um / fea_um)} times the table's FEA lift under the real field). No choice of annulus "
        "closes a gap",
        "of that size, so the FEA model behind the table (and its \"theoretical\" reference) had details the paper",
        "does not give — the clamp or seat geometry, contact between the shims or with a seat, a different",
        "loaded annulus or stack model. What the workbench reproduces is the *procedure* (ratio of a",
        "non-uniform-field solution to a uniform one, averaged over the table's pressures) and the table's",
        f"own ratio, {number(result.table_ce)} (recomputed fea/uniform; the printed column averages to",
        f"{number(result.table_ce_printed)}; the paper gives {PAPER_CE}).", "",
        md["absolute"],
        f"The table as read (`{cfg.ce_table}`, lifts converted to um):", "", md["table"],
    ]


def _profile_stress_lines(result: Result, md: dict) -> list[str]:
    face_um, field_um = result.plate_lift_face * 1e12, result.plate_lift_field * 1e12
    return [
        "## The lift profile", "",
        f"Under the paper's field the lift at r_s is {number(field_um)} um per MPa against",
        f"{number(face_um)} um per MPa under uniform pressure over the whole face"
        + (": the ramps carry less load, and the load sits nearer the clamp." if field_um < face_um else "."), "",
        "## Stresses in the shims",
        "Largest |sigma_r| or |sigma_t| over the radius in each shim (outer fibre; free stack: shim i carries",
        "the share h_i^3 / sum(h^3) of the moments; the clamped edge governs), Kirchhoff theory:", "",
        md["stress"],
    ]


def _stack_words(result: Result, stack: str) -> str:
    h = result.geometry[4]
    t = result.bending_thickness[stack] * 1e3
    if stack == "free":
        return f"each shim bends about its own mid-plane, the thickest {number(t)} mm"
    return f"the {h.size} shims as one {number(t)} mm plate"


def shear_lines(result: Result, md_shear: str) -> list[str]:
    """The Mindlin correction, and whether thin-plate theory holds, from the computed numbers."""
    cfg = result.config
    r0, rs = result.geometry[0], result.geometry[3]
    lines = ["## Mindlin shear correction",
             f"The shear deflection adds `int Q/(kappa G sum h) dr` (kappa = {number(cfg.shear_coefficient, 4)}) to the "
             "Kirchhoff lift", "at r_s; relative to the bending lift:", "", md_shear]
    sentences = []
    for stack in dict.fromkeys([cfg.stack, *result.bending_thickness]):
        pct = result.shear[result.shear["stack"] == stack]["shear_over_bending_lift_percent"]
        lo, hi = float(pct.min()), float(pct.max())
        ok = hi < SHEAR_ADEQUATE_PERCENT
        head = (f"For the {stack} stack of this study" if stack == cfg.stack else f"A {stack} stack")
        verb = "it is" if stack == cfg.stack else "would give"
        sentences.append(
            f"{head} ({_stack_words(result, stack)}; annulus width r_s - r0 = {number((rs - r0) * 1e3)} mm, "
            f"{number(result.slenderness[stack])} times that thickness) {verb} {number_range(lo, hi)} % over these fields: "
            + (f"thin-plate theory is adequate for Cw and Ce (below {number(SHEAR_ADEQUATE_PERCENT, 3)} %)." if ok else
               f"**thin-plate theory is not adequate** (above {number(SHEAR_ADEQUATE_PERCENT, 3)} %): Cw and Ce would need "
               "the shear correction."))
    return lines + [" ".join(sentences), ""]


def _damper_lines(result: Result, md_damper: str) -> list[str]:
    cfg, d = result.config, result.design
    cf = result.damper.set_index("case")
    lines = ["## Effect on the damper",
             f"Simulated with the dynamic model at {result.excitation_label} (velocity amplitude "
             f"{number(result.velocity_amplitude)} m/s), everything",
             f"else as the design; last of {result.cycles} cycles. The design itself (`{cfg.design.base}`) carries",
             f"Ce = {number(d.params['Ce'][0], 4)} ({d.info['Ce'].provenance}) and Cw = {number(d.params['Cw'][0])} m^4",
             f"({d.info['Cw'].provenance}); each case below replaces both.", ""]
    lines += [f"- **{c}**: Ce = {number(r['Ce'])}, Cw = {number(r['Cw_m4'])} m^4 (G = Ce*Cw = {number(r['valve_gain_CeCw_m4'])} "
              f"m^4): compression plateau **{number(r['compression_plateau_N'])} N**, peak compression force "
              f"{number(r['peak_compression_force_N'])} N, chamber pressure up to {number(r['max_compression_pressure_MPa'])} "
              f"MPa, valve lift {number(r['valve_lift_at_max_pressure_um'])} um there." for c, r in cf.iterrows()]
    failed = [c for c, r in cf.iterrows() if not r["converged"]]
    if failed:
        lines += ["", f"**The simulation did not converge for {', '.join(failed)}**: its figures are not "
                  "to be used."]
    if len(cf) > 1:
        first, second = result.damper.iloc[0], result.damper.iloc[1]
        delta = 100 * (second["compression_plateau_N"] / first["compression_plateau_N"] - 1)
        lines += ["", f"Going from the first case to the second changes the compression plateau by **{signed(delta, 3)} %**. "
                  "The valve", "flow grows as G P^1.5 (eq. 18), so the plateau force scales roughly as G^(-2/3) where "
                  "the valve dominates", "(d0 carries the rest)."]
    lines += ["", md_damper, "(Cw of each case: `damper_effect.csv`; its F-x loops under *Figures*.)", "",
              "Which Ce and Cw each case used:", ""]
    lines += [f"- {c}: {r['Ce_source']}; {r['Cw_source']}" for c, r in cf.iterrows()]
    return lines + [""]


def _summary(result: Result) -> Summary:
    cfg = result.config
    fa0, ref0 = cfg.flat_at[0], cfg.references[0]
    plate = float(result.ce_plate.get((fa0, ref0)))
    face_um, uni_um = result.plate_lift_face * 1e12, result.table_lift_uniform * 1e12
    cf = result.damper
    shear = result.shear[result.shear["stack"] == cfg.stack]["shear_over_bending_lift_percent"]
    tabled = cfg.ce_table is not None
    numbers = [
        KeyNumber(f"Ce, plate theory ({ref0} reference, flat_at={fa0!r})", number(plate),
                  f"paper: {PAPER_CE}" if tabled else "", table="ce.csv"),
        *([KeyNumber("Ce, the table's own ratio (FEA / uniform)", number(result.table_ce), f"paper: {PAPER_CE}",
                     table="ce.csv")]
          if tabled else []),
        KeyNumber("Cw, uniform pressure over the whole face", f"{number(result.cw_plate['whole_face'])} m⁴", table="cw.csv"),
        *([KeyNumber("lift under uniform P: plate theory / the table's", number(face_um / uni_um, 3))]
          if tabled else []),
        KeyNumber(f"Mindlin shear over bending lift ({cfg.stack} stack)", f"{number(float(shear.max()), 3)} %",
                  f"< {number(SHEAR_ADEQUATE_PERCENT, 3)} % for thin-plate theory", float(shear.max()) >= SHEAR_ADEQUATE_PERCENT,
                  "shear_correction.csv"),
    ]
    delta = ""
    if len(cf) > 1:
        a, b = cf.iloc[0], cf.iloc[1]
        change = 100 * (b["compression_plateau_N"] / a["compression_plateau_N"] - 1)
        numbers.append(KeyNumber(f"compression plateau: {a['case']} → {b['case']}",
                                 f"{quantity(a['compression_plateau_N'], 'N')} → {quantity(b['compression_plateau_N'], 'N')}"
                                 f" ({signed(change, 3)} %)", table="damper_effect.csv"))
        delta = f"; on the damper the two give compression plateaus {number(abs(change), 3)} % apart"
    outside = [f"The damper simulation did not converge for {c}: its figures are not to be used."
               for c, ok in zip(cf["case"], cf["converged"]) if not ok]
    if float(shear.max()) >= SHEAR_ADEQUATE_PERCENT:
        outside.append(f"Thin-plate theory is not adequate for the {cfg.stack} stack: the shear deflection adds "
                       f"{number(float(shear.max()), 3)} % to the bending lift.")
    if not tabled:
        verdict = (f"For the {result.design.name} valve, Kirchhoff plate theory gives Ce = {number(plate)} and Cw = "
                   f"{number(result.cw_plate['whole_face'])} m⁴ (no FEA or measured table to compare with){delta}.")
        step = ("Use `Ce: plate` and `Cw: plate` in the damper studies, and calibrate the valve gain G = Ce Cw on "
                "bench tests (a study of `kind: calibrate`) before trusting the compression plateau.")
        return Summary(verdict=verdict, numbers=numbers, next_step=step, outside=outside)
    verdict = (f"Kirchhoff plate theory gives Ce = {number(plate)}, {number(plate / PAPER_CE)} × the paper's {PAPER_CE}, "
               f"and nothing is tuned to close the gap: its lift under uniform pressure is {number(face_um / uni_um)} × "
               f"the table's, so the paper's FEA model had details it does not give{delta}.")
    step = ("Keep the paper's Ce in the damper studies, and calibrate the valve gain G = Ce Cw on bench tests "
            "(a study of `kind: calibrate`) before trusting the compression plateau to better than that spread.")
    return Summary(verdict=verdict, numbers=numbers, next_step=step, outside=outside)


def write(result: Result, ctx: StudyContext) -> None:
    """Write the tables, figures and report of a Ce identification."""
    out = ReportWriter(ctx.out_dir)
    md = _tables(result, out)
    _lift_figure(result, out)
    _damper_figure(result, out)
    stack_figure(result.stack_curve, result.stack_summary, out)
    cfg = result.config
    intro = _intro(result, ctx, "")
    cw_ce = _cw_ce_lines(result, md)
    split = cw_ce.index("## Ce: the equivalent-pressure correction factor")
    i_ce, i_abs = cw_ce.index(md["ce"]), cw_ce.index(md["absolute"])
    findings = [*_damper_lines(result, md["damper"]), *cw_ce[split:i_ce], *cw_ce[i_ce + 1:i_abs],
                *shear_lines(result, md["shear"]), *stack_lines(result, md["stack_curve"])]
    appendix = [Section("Geometry", md["geometry"]),
                Section("Cw: the deflection coefficient of eq. (17)", "\n".join(cw_ce[1:split])),
                Section("Ce of every field shape and reference", md["ce"]),
                Section("Absolute lifts and the table as read", "\n".join(cw_ce[i_abs:])),
                Section("Lift profile and stresses in the shims", "\n".join(_profile_stress_lines(result, md)[1:])),
                Section("Values the design file did not set (inherited or schema defaults)", "\n".join(
                    inherited_values_section(((k, i.provenance) for k, i in result.design.info.items()),
                                             result.design.name)[2:])),
                Section("Sources and assumptions", "\n".join([
                    (f"- The paper, sec. 2.2.5 (eqs. 14-18), Table 1 (copied to `{cfg.ce_table}`), Table 2 (geometry);"
                     if cfg.ce_table is not None else
                     f"- The paper's sec. 2.2.5 (eqs. 14-18) for the method; the geometry of `{cfg.design.base}`;"),
                    "  `docs/damper-model.md` (uniform reference over r0..r_s for Cw; a table not to be tuned to).",
                    "- Kirchhoff plate theory for a clamped-free annulus; free-sliding shims of equal radius; no seat",
                    "  contact, no preload; the design's lift stop `valve_max_lift` = "
                    f"{quantity(result.design.params['valve_max_lift'][0], 'm')}.",
                    "- The damper runs use the dynamic solver (compressible oil, implicit BDF2); the plateau is the median",
                    "  compression force while |v| >= half its amplitude."]))]
    page = Page(title=intro[0].removeprefix("# "), intro="\n".join(intro[2:-1]), summary=_summary(result),
                findings="\n".join(findings), appendix=appendix, warnings=run_warnings(ctx),
                figures=[Figure("damper_effect.png", f"F-x loop of each case, {result.excitation_label}"),
                         Figure("lift_profiles.png", "shim-stack pressure fields and lift profiles"),
                         Figure("stack_curve.png", "the compression stack's lift and stiffness against pressure")])
    write_page(out, page)
    plate = result.ce.iloc[0]
    table_words = f"Table 1 {number(result.table_ce)}, " if cfg.ce_table is not None else ""
    ctx.headline = (f"Ce: {table_words}{plate['source']} {number(plate['Ce'])} "
                    f"({plate['decay shape (flat_at)']} decay, {plate['uniform reference']} reference)")

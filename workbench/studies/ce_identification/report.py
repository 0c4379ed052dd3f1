"""The ``ce_identification`` report: tables, figures and the Markdown text.

Every number in the prose is formatted from the
:class:`~workbench.studies.ce_identification.result.Result`.
"""

from __future__ import annotations

import pandas as pd

from workbench.reports import ReportWriter
from workbench.reports.display import number, quantity
from workbench.reports.figures import LoopCurve, fx_loop_figure
from workbench.reports.page import Figure, KeyNumber, Page, Section, Summary, run_warnings, write_page
from workbench.reports.plotting import pyplot
from workbench.reports.sections import design_title, relative_path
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
          "table": out.table("ce_table_input", result.table_input),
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
    knee = (f"The tangent stiffness goes from {k[0]:.4g} to {k[-1]:.4g} MPa/mm over the pressures shown"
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
                  label=f"{label}: w(r_s) = {result.profile_outer_lift[label] * 1e6:.2f} um")
    tab = result.table_lift_fea * 1e6 * p_mpa * 1e6  # um at the profile pressure
    ax_w.axhline(tab, color="k", lw=0.8, ls=":", label=f"table FEA lift at r_s ({tab:.2f} um)")
    for r in (r1, r2):
        ax_p.axvline(r * 1e3, color="gray", lw=0.5)
        ax_w.axvline(r * 1e3, color="gray", lw=0.5)
    ax_p.set(ylabel="pressure p(r) / P [-]",
             title=f"shim-stack pressure fields and lift profiles (P = {p_mpa:g} MPa)")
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
        f"{', '.join(f'{x * 1e3:g}' for x in h)} mm,",
        f"clamped at r0 = {r0 * 1e3:g} mm, free at r_s = {rs * 1e3:g} mm, E = {E / 1e9:g} GPa, nu = {nu:g}, "
        f"{cfg.stack} stack",
        "(free-sliding shims bend together, stiffness E sum(h^3)/(12(1-nu^2)), the assumption behind eq. (17)).",
        "Plate solver: exact axisymmetric Kirchhoff solution of eqs. (15)-(16) (`workbench.shim`).",
        f"External table: `{cfg.ce_table}` — **{cfg.ce_table_label}**.", "", md_geo,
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
        f"{result.cw_lift_per_MPa_um:.3f} um per MPa",
        f"on this stack. Over the plateau r1..r2 only it would be {number(result.cw_plate['plateau'])} m^4.", "",
        md["cw"],
        "## Ce: the equivalent-pressure correction factor",
        f"The paper's field: uniform P on r1..r2 = {r1 * 1e3:g}..{r2 * 1e3:g} mm, falling quadratically to zero on "
        "r0..r1 and",
        "on r2..r_s. \"Quadratic\" leaves the shape open (`flat_at=\"peak\"`: p = P(1 - x^2), slope continuous at the",
        "plateau; `\"zero\"`: p = P(1 - x)^2, zero slope at the zero-pressure edge), and the uniform reference",
        "annulus is not stated either; each combination is below. Ce = lift under the field / lift under the",
        f"uniform reference, at each pressure of {', '.join(f'{p:g}' for p in cfg.pressures_MPa)} MPa, averaged "
        "(the paper's",
        "procedure). The plate is linear, so the ratio does not depend on the pressure (largest spread "
        f"{'0, to round-off' if spread < 1e-12 else number(spread, 2)}).", "",
        md["ce"],
        f"**Plate theory does not give the paper's {PAPER_CE}** (with the {ref0} reference, flat_at={fa0!r}:",
        f"Ce = {plate:.4f}, {plate / PAPER_CE:.2f} times the paper's), **and nothing is tuned to make it.**",
        "The reason is in the absolute lifts: the table's \"theoretical result under uniform pressure P\" is",
        f"{uni_um:.3f} um per MPa, while Kirchhoff theory for the stated geometry gives",
        f"{face_um:.3f} um per MPa for uniform P over r0..r_s — **{face_um / uni_um:.1f} times more**",
        f"(and {field_um / fea_um:.1f} times the table's FEA lift under the real field). No choice of annulus "
        "closes a gap",
        "of that size, so the FEA model behind the table (and its \"theoretical\" reference) had details the paper",
        "does not give — the clamp or seat geometry, contact between the shims or with a seat, a different",
        "loaded annulus or stack model. What the workbench reproduces is the *procedure* (ratio of a",
        "non-uniform-field solution to a uniform one, averaged over the table's pressures) and the table's",
        f"own ratio, {result.table_ce:.4f} (recomputed fea/uniform; the printed column averages to",
        f"{result.table_ce_printed:.5f}; the paper gives {PAPER_CE}).", "",
        md["absolute"],
        f"The table as read (`{cfg.ce_table}`, lifts converted to um):", "", md["table"],
    ]


def _profile_stress_lines(result: Result, md: dict) -> list[str]:
    face_um, field_um = result.plate_lift_face * 1e12, result.plate_lift_field * 1e12
    return [
        "## The lift profile", "",
        f"Under the paper's field the lift at r_s is {field_um:.2f} um per MPa against",
        f"{face_um:.2f} um per MPa under uniform pressure over the whole face"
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
        return f"each shim bends about its own mid-plane, the thickest {t:g} mm"
    return f"the {h.size} shims as one {t:g} mm plate"


def shear_lines(result: Result, md_shear: str) -> list[str]:
    """The Mindlin correction, and whether thin-plate theory holds, from the computed numbers."""
    cfg = result.config
    r0, rs = result.geometry[0], result.geometry[3]
    lines = ["## Mindlin shear correction",
             f"The shear deflection adds `int Q/(kappa G sum h) dr` (kappa = {cfg.shear_coefficient:.4g}) to the "
             "Kirchhoff lift", "at r_s; relative to the bending lift:", "", md_shear]
    sentences = []
    for stack in dict.fromkeys([cfg.stack, *result.bending_thickness]):
        pct = result.shear[result.shear["stack"] == stack]["shear_over_bending_lift_percent"]
        lo, hi = float(pct.min()), float(pct.max())
        ok = hi < SHEAR_ADEQUATE_PERCENT
        head = (f"For the {stack} stack of this study" if stack == cfg.stack else f"A {stack} stack")
        verb = "it is" if stack == cfg.stack else "would give"
        sentences.append(
            f"{head} ({_stack_words(result, stack)}; annulus width r_s - r0 = {(rs - r0) * 1e3:g} mm, "
            f"{result.slenderness[stack]:.1f} times that thickness) {verb} {lo:.2f}..{hi:.2f} % over these fields: "
            + (f"thin-plate theory is adequate for Cw and Ce (below {SHEAR_ADEQUATE_PERCENT:g} %)." if ok else
               f"**thin-plate theory is not adequate** (above {SHEAR_ADEQUATE_PERCENT:g} %): Cw and Ce would need "
               "the shear correction."))
    return lines + [" ".join(sentences), ""]


def _damper_lines(result: Result, md_damper: str) -> list[str]:
    cfg, d = result.config, result.design
    cf = result.damper.set_index("case")
    lines = ["## Effect on the damper",
             f"Simulated with the dynamic model at {result.excitation_label} (velocity amplitude "
             f"{result.velocity_amplitude:.3f} m/s), everything",
             f"else as the design; last of {result.cycles} cycles. The design itself (`{cfg.design.base}`) carries",
             f"Ce = {d.params['Ce'][0]:.4g} ({d.info['Ce'].provenance}) and Cw = {number(d.params['Cw'][0])} m^4",
             f"({d.info['Cw'].provenance}); each case below replaces both.", ""]
    lines += [f"- **{c}**: Ce = {r['Ce']:.4f}, Cw = {number(r['Cw_m4'])} m^4 (G = Ce*Cw = {number(r['valve_gain_CeCw_m4'])} "
              f"m^4): compression plateau **{r['compression_plateau_N']:.0f} N**, peak compression force "
              f"{r['peak_compression_force_N']:.0f} N, chamber pressure up to {r['max_compression_pressure_MPa']:.2f} "
              f"MPa, valve lift {r['valve_lift_at_max_pressure_um']:.1f} um there." for c, r in cf.iterrows()]
    failed = [c for c, r in cf.iterrows() if not r["converged"]]
    if failed:
        lines += ["", f"**The simulation did not converge for {', '.join(failed)}**: its figures are not "
                  "to be used."]
    if len(cf) > 1:
        first, second = result.damper.iloc[0], result.damper.iloc[1]
        delta = 100 * (second["compression_plateau_N"] / first["compression_plateau_N"] - 1)
        lines += ["", f"Going from the first case to the second changes the compression plateau by **{delta:+.0f} %**. "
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
    numbers = [
        KeyNumber(f"Ce, plate theory ({ref0} reference, flat_at={fa0!r})", number(plate), f"paper: {PAPER_CE}"),
        KeyNumber("Ce, the table's own ratio (FEA / uniform)", number(result.table_ce), f"paper: {PAPER_CE}"),
        KeyNumber("Cw, uniform pressure over the whole face", f"{number(result.cw_plate['whole_face'])} m⁴"),
        KeyNumber("lift under uniform P: plate theory / the table's", number(face_um / uni_um, 3)),
        KeyNumber(f"Mindlin shear over bending lift ({cfg.stack} stack)", f"{number(float(shear.max()), 3)} %",
                  f"< {number(SHEAR_ADEQUATE_PERCENT)} % for thin-plate theory", float(shear.max()) >= SHEAR_ADEQUATE_PERCENT),
    ]
    delta = ""
    if len(cf) > 1:
        a, b = cf.iloc[0], cf.iloc[1]
        change = 100 * (b["compression_plateau_N"] / a["compression_plateau_N"] - 1)
        numbers.append(KeyNumber(f"compression plateau: {a['case']} → {b['case']}",
                                 f"{quantity(a['compression_plateau_N'], 'N')} → {quantity(b['compression_plateau_N'], 'N')}"
                                 f" ({change:+.0f} %)"))
        delta = f"; on the damper the two give compression plateaus {abs(change):.0f} % apart"
    outside = [f"The damper simulation did not converge for {c}: its figures are not to be used."
               for c, ok in zip(cf["case"], cf["converged"]) if not ok]
    if float(shear.max()) >= SHEAR_ADEQUATE_PERCENT:
        outside.append(f"Thin-plate theory is not adequate for the {cfg.stack} stack: the shear deflection adds "
                       f"{number(float(shear.max()), 3)} % to the bending lift.")
    verdict = (f"Kirchhoff plate theory gives Ce = {number(plate)}, {plate / PAPER_CE:.2f} × the paper's {PAPER_CE}, "
               f"and nothing is tuned to close the gap: its lift under uniform pressure is {face_um / uni_um:.1f} × "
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
                Section("Sources and assumptions", "\n".join([
                    f"- The paper, sec. 2.2.5 (eqs. 14-18), Table 1 (copied to `{cfg.ce_table}`), Table 2 (geometry);",
                    "  `docs/damper-model.md` (uniform reference over r0..r_s for Cw; Table 1 not to be tuned to).",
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
    ctx.headline = (f"Ce: Table 1 {result.table_ce:.4f}, {plate['source']} {plate['Ce']:.4f} "
                    f"({plate['decay shape (flat_at)']} decay, {plate['uniform reference']} reference)")

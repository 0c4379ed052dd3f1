"""``write(result, ctx)``: the tables, figures and report of a ``pantograph_compare`` run.

Every number in the prose is formatted from the :class:`~.result.Result`; nothing here runs physics.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from workbench.pantograph import aerodynamic_uplift
from workbench.pantograph.parameter_set import DEFAULT_FILE
from workbench.reports import ReportWriter
from workbench.reports.display import number, percent, quantity, signed
from workbench.reports.page import Figure, KeyNumber, Page, Section, Summary, run_warnings, write_page
from workbench.reports.sections import inherited_values_section, relative_path
from workbench.studies.base import StudyContext
from workbench.studies.pantograph_compare import figures
from workbench.studies.pantograph_compare.result import Result

CATENARY_NAMES = {"finite_element": "finite-element", "stiffness": "lumped stiffness"}
NEAR_REST = 0.2  # touchdown at most this share of the peak speed counts as "nearly at rest" (Fig. 12 c-d)
CLAIM_TITLES = {1: "1. raising: softer first contact, raising time not longer",
                2: "2. operation: better contact quality",
                3: "3. lowering: lowering time cut nearly in half"}


def labels_of(result: Result) -> dict[str, str]:
    d = result.config.dampers
    return {"linear": f"linear ({number(d.linear_C_N_s_per_m / 1e3)} kN s/m, "
                      f"{'both ways' if d.linear_bidirectional else 'extension only'})",
            "nonlinear": f"nonlinear ({result.nonlinear_name or d.nonlinear.base})"}


def judged_speeds(result: Result) -> list[float]:
    """The speeds claim 2 is judged at: those within the line's design range."""
    s = result.speeds_table
    return sorted(s.loc[s["within_design_range"].astype(bool), "speed_km_h"].unique())


def excluded_speeds(result: Result) -> list[float]:
    s = result.speeds_table
    return sorted(s.loc[~s["within_design_range"].astype(bool), "speed_km_h"].unique())


def _range_words(result: Result) -> str:
    """"within the line's design range (up to 307 km/h; 350 km/h left out)"."""
    out = excluded_speeds(result)
    if not out:
        return "run"
    return (f"within the line's design range (up to {number(result.design_speed_limit_km_h)} km/h, 70 % of the contact "
            f"wire's wave speed; {', '.join(f'{number(v)}' for v in out)} km/h left out)")


def _change(new: float, old: float) -> str:
    """'12.3 % lower' / '4.0 % higher' of ``new`` against ``old``."""
    if not (np.isfinite(new) and np.isfinite(old)) or old == 0:
        return "not comparable"
    d = 100.0 * (new / old - 1.0)
    return f"{number(abs(d), 3)} % {'lower' if d < 0 else 'higher'}"


def claims_table(result: Result) -> pd.DataFrame:
    """claims.csv: claim, verdict, measure and criterion in words, from the numbers of the result."""
    th, c = result.config.thresholds(), result.claims.set_index("claim")
    speeds = judged_speeds(result)
    cat = CATENARY_NAMES[result.config.operation.catenary.model]
    m2 = "; ".join(f"{number(v)} km/h: std ratio {number(c.loc[2, f'std_ratio@{v:g}'], 3)}, in-band "
                   f"{signed(c.loc[2, f'in_band_gain_points@{v:g}'], 3)} points, actual-max ratio "
                   f"{number(c.loc[2, f'actual_max_ratio@{v:g}'], 3)}" for v in speeds)
    ex = result.config.lowering.exhausts[0].replace("_", " ")
    return pd.DataFrame([
        {"claim": CLAIM_TITLES[1], "verdict": c.loc[1, "verdict"],
         "measure": f"impact force ratio {number(c.loc[1, 'impact_ratio'], 3)}; time-to-contact ratio "
                    f"{number(c.loc[1, 'contact_time_ratio'], 3)}; settle-time ratio "
                    f"{number(c.loc[1, 'settle_time_ratio'], 3)}",
         "criterion": f"impact ratio <= {number(th['softer_impact_ratio'])} and time ratios <= {number(th['raising_time_ratio'])}"},
        {"claim": CLAIM_TITLES[2], "verdict": c.loc[2, "verdict"],
         "measure": f"{cat} catenary, {int(c.loc[2, 'criteria_met'])}/{int(c.loc[2, 'criteria_total'])} criteria met; {m2}",
         "criterion": f"at every speed {_range_words(result)}: std ratio <= {number(th['contact_std_ratio'])}, in-band share "
                      f">= +{number(th['in_band_gain_points'])} points, actual-max ratio <= {number(th['actual_max_ratio'])} "
                      "('partly': all three at some speed, or half of them)"},
        {"claim": CLAIM_TITLES[3], "verdict": c.loc[3, "verdict"],
         "measure": f"lowering-time ratio {number(c.loc[3, 'lowering_time_ratio'], 3)} ({ex})",
         "criterion": f"{number(th['half_low'])} <= ratio <= {number(th['half_high'])} ('partly' if shorter but not by that much)"},
    ])


def _raising_text(r: Result) -> str:
    ra = r.raising_table.set_index("damper")
    lin, non = ra.loc["linear"], ra.loc["nonlinear"]
    mech, p, verdict = r.mechanisms, r.params, r.claims.set_index("claim").verdict
    F_s = p.static_contact_force
    return f"""- **1. Raising ({verdict[1]}).** First contact {number(lin.time_to_contact_s)} s (linear) and
  {number(non.time_to_contact_s)} s (nonlinear) after the raise command, the head rising at a mean
  {number(lin.raising_speed_m_s)} and {number(non.raising_speed_m_s)} m/s (between 25 and 75 % of the working height) and meeting the wire at {number(lin.contact_speed_m_s)} and
  {number(non.contact_speed_m_s)} m/s. Peak contact force within {number(p.impact_window)} s of contact {number(lin.impact_force_N)} N and
  {number(non.impact_force_N)} N ({number(lin.impact_force_N / F_s)} and {number(non.impact_force_N / F_s)} times the static
  {number(F_s)} N): the nonlinear damper's is {_change(non.impact_force_N, lin.impact_force_N)}. The force settles within
  ±{percent(r.settle_band)} of {number(F_s)} N at {number(lin.settle_time_s)} s and {number(non.settle_time_s)} s. Why: the raising throttle
  limits the air the bellows receives; as the bellows grows its pressure stays near the level that just
  carries the frame ({number(mech['lift_off_level'])} of the set pressure at the working height; at contact
  {number(mech['bellows_at_contact_linear'])} and {number(mech['bellows_at_contact_nonlinear'])}), so on average the head rises
  at the speed the throttle's flow allows, not faster. The frame rides on
  the bellows' air as on a spring ({number(mech['air_spring_N_per_m'])} N/m at the head, a period of
  {number(mech['air_spring_period_s'])} s with the frame's {number(mech['inertia_at_head_kg'])} kg), which nothing damps on the way up: the
  rise surges at that period and the head meets the wire at whatever phase of the surge it is in
  (the working-height rows of the sensitivity table). The impact is the head's momentum against the
  head suspension and the wire; the head then leaves the wire again for {number(lin.rebound_time_s)} s (linear)
  and {number(non.rebound_time_s)} s (nonlinear) before the rising pressure holds it there. On the way up the nonlinear damper is in
  compression, where its force reached at most {number(mech['raise_damper_N'])} N at the damper,
  {number(mech['raise_damper_at_head_N'])} N at the head through the lever 1/{number(1 / mech['lever_at_contact'])}; the
  linear damper is extension only and gives none (`fig10_raising.png`)."""


def _operation_text(r: Result) -> str:
    oc, verdict = r.config.operation, r.claims.set_index("claim").verdict
    cat = CATENARY_NAMES[oc.catenary.model]
    s = r.speeds_table
    lines = []
    judged = judged_speeds(r)
    for v, g in s.groupby("speed_km_h", sort=True):
        x = g.set_index("damper")
        lin, non = x.loc["linear"], x.loc["nonlinear"]
        note = "" if v in judged else " *(outside the line's design range: shown, not judged)*"
        lines.append(f"  - {number(v)} km/h{note}: σ {number(lin.std_N)} N (linear) and {number(non.std_N)} N (nonlinear, "
                     f"{_change(non.std_N, lin.std_N)}); in the normal band {number(lin.in_band_percent, 3)} % and "
                     f"{number(non.in_band_percent, 3)} % ({signed(non.in_band_percent - lin.in_band_percent)} points); actual maximum "
                     f"{number(lin.actual_max_N)} N and {number(non.actual_max_N)} N ({_change(non.actual_max_N, lin.actual_max_N)}); "
                     f"actual minimum {number(lin.actual_min_N)} N and {number(non.actual_min_N)} N.")
    wp = r.working_point_table
    head = wp[wp["speed_km_h"] == oc.speed_km_h].set_index("damper")
    mech = r.mechanisms
    reach = wp[wp["band_reaches_first_hole"]]
    reach_txt = ("In no run does the band reach the first hole: every inlet hole stays open in operation."
                 if reach.empty else
                 "The band reaches the first hole in " + ", ".join(f"{k} at {number(v)} km/h" for v, k in
                                                                  zip(reach["speed_km_h"], reach["damper"])) + ".")
    band = " and ".join(f"{number(head.loc[k, 'x_min_mm'])}..{number(head.loc[k, 'x_max_mm'])} mm ({k})" for k in head.index)
    quick = ""
    if r.cross_speeds_table is not None:
        c = r.cross_speeds_table.set_index(["speed_km_h", "damper"])
        v = oc.speed_km_h
        if (v, "linear") in c.index:
            std_q = c.loc[(v, "nonlinear"), "std_N"]
            std_v = s[(s.speed_km_h == v) & (s.damper == "nonlinear")].std_N.iloc[0]
            quick = (f" On the {CATENARY_NAMES[oc.cross_check.model]} catenary (a quick option, not used for the verdict) "
                     f"the same runs give σ {number(c.loc[(v, 'linear'), 'std_N'])} N and {number(std_q)} N at "
                     f"{number(v)} km/h and an actual minimum of {number(c.loc[(v, 'nonlinear'), 'actual_min_N'])} N (nonlinear): "
                     f"the lumped model {'overstates' if std_q > std_v else 'understates'} the variation "
                     f"({_change(std_q, std_v)} than on the {cat} catenary).")
    return (f"""- **2. Operation ({verdict[2]}), decided on the {cat} catenary at every speed {_range_words(r)}.**
""" + "\n".join(lines) + f"""
  Where the damper works: at the working height it sits at x = {number(mech['x_w_mm'])} mm,
  {number(head['gap_to_first_hole_mm'].iloc[0])} mm short of its first inlet hole ({number(head['first_hole_mm'].iloc[0])} mm);
  at {number(oc.speed_km_h)} km/h its stroke moves within {band} (`working_point.csv`, all speeds). {reach_txt}
  The linear damper gives the lower frame C r^2 = {number(mech['linear_lower_frame_damping_N_s_per_m'])} N s/m through
  the lever 1/{number(1 / mech['lever_at_working_point'])} (the published DSA380 lower-frame damping is
  {number(r.params.op_published_lower_frame_damping)} N s/m).{quick}""")


def _lowering_text(r: Result) -> str:
    lo = r.lowering_table.set_index(["exhaust", "damper"])
    exhausts = r.config.lowering.exhausts
    verdict = r.claims.set_index("claim").verdict
    ex0 = exhausts[0]
    lin, non = lo.loc[(ex0, "linear")], lo.loc[(ex0, "nonlinear")]
    meets = [k for k in ("linear", "nonlinear") if lo.loc[(ex0, k), "clear_time_s"] <= r.requirement_s]
    meets_txt = {2: "met by both", 1: f"met by the {meets[0]} damper only" if meets else "", 0: "met by neither"}[len(meets)]
    out = f"""- **3. Lowering ({verdict[3]}), through the {ex0.replace('_', ' ')}.** The head leaves the wire
  {number(lin.release_time_s)} s (linear) and {number(non.release_time_s)} s (nonlinear) after the command, is clear of it
  ({number(r.clearance_m * 1e3)} mm below) after {number(lin.clear_time_s)} s and {number(non.clear_time_s)} s (requirement
  {number(r.requirement_s)} s: {meets_txt}) and on the housed stops after {number(lin.lowering_time_s)} s and
  {number(non.lowering_time_s)} s: ratio {number(non.lowering_time_s / lin.lowering_time_s, 3)}. Touchdown at
  {number(lin.touchdown_velocity_m_s)} and {number(non.touchdown_velocity_m_s)} m/s ({number(lin.touchdown_deceleration_m_s2)} and
  {number(non.touchdown_deceleration_m_s2)} m/s² on the stops) after a peak speed of {number(lin.peak_speed_m_s)} and
  {number(non.peak_speed_m_s)} m/s."""
    for ex in exhausts[1:]:
        a, b = lo.loc[(ex, "linear")], lo.loc[(ex, "nonlinear")]
        out += f"""
  Through the {ex.replace('_', ' ')} (the automatic dropping device): housed after {number(a.lowering_time_s)} s and
  {number(b.lowering_time_s)} s (ratio {number(b.lowering_time_s / a.lowering_time_s, 3)}), clear after {number(a.clear_time_s)} s and
  {number(b.clear_time_s)} s, touchdown at {number(a.touchdown_velocity_m_s)} and {number(b.touchdown_velocity_m_s)} m/s."""
    share, air = r.mechanisms["lowering_damper_energy_share"], r.mechanisms["lowering_air_energy_share"]
    pace = ("the exhaust, not the damper, sets the pace" if air > share else
            "the damper, more than the exhaust, sets the pace")
    out += f"""
  Why: through a throttle the weight has to push the air out. In the {ex0.replace('_', ' ')} lowering with the
  nonlinear damper the air takes {percent(air)} of the potential energy lost and the damper dissipates
  {percent(share)} (`energy_balance.csv`): {pace}."""
    cushion = ", ".join(f"{k} {number(lo.loc[(ex, k), 'touchdown_to_peak_speed'])} ({ex.replace('_', ' ')})"
                        for ex in exhausts for k in ("linear", "nonlinear"))
    out += f"""
  The paper's Fig. 12 (quick descent a–b, sharp reduction b–c, zero speed c–d before the base frame):
  touchdown over peak speed {cushion}; a value near 0 would be the damper's cushion bringing the head
  nearly to rest before the stops, near 1 a head that lands at full speed (`fig12_lowering.png`)."""
    ratios = {ex: lo.loc[(ex, "nonlinear"), "touchdown_to_peak_speed"] for ex in exhausts}
    rest = [ex.replace("_", " ") for ex, v in ratios.items() if v <= NEAR_REST]
    out += (f" Taking 'nearly at rest' as at most {percent(NEAR_REST)} of the peak speed, the nonlinear damper's cushion "
            + (f"does so through the {' and the '.join(rest)}." if rest else
               f"does not bring the head nearly to rest before the stops through any exhaust: it lands at "
               f"{percent(min(ratios.values()))} of its peak speed or more."))
    return out


def _sensitivity_text(r: Result, md: dict) -> str:
    if not md:
        return ""
    p = r.params
    return f"""
## How robust the verdicts are to the installation
One value at a time, every other at the parameter file's value: the damper's position at the working
height (`working_height`, file {number(p.working_height)} m), the lever ratio (`damper_crank_radius`, file
{number(p.damper_crank_radius * 1e3)} mm; scaled), the throttles (`raising_throttle_conductance` /
`lowering_throttle_conductance`, file {number(p.raising_throttle_conductance, 3)} / {number(p.lowering_throttle_conductance, 3)} m³/(s Pa);
scaled) and the wire's damping at the contact point (`contact_wire_impedance`, file
{number(p.contact_wire_impedance)} N s/m). Each row carries the verdict it gives.

Lowering (`sensitivity_lowering.csv`):

{md.get('lowering', '')}
Raising (`sensitivity_raising.csv`; blank: the force had not settled by the end of the run):

{md.get('raising', '')}"""


def flags(r: Result) -> list[str]:
    """Every figure outside a limit, said in words (one "- " item each)."""
    out = []
    for name, tab in (("raising", r.raising_table), ("lowering", r.lowering_table)):
        for _, row in tab.iterrows():
            tag = f"{name} ({row['damper']}{', ' + row['exhaust'] if 'exhaust' in row else ''})"
            if not bool(row["converged"]):
                out.append(f"- {tag}: the time step's iteration did not converge everywhere (flagged run).")
            if not bool(row["stroke_ok"]):
                out.append(f"- {tag}: the damper left its stroke.")
    for _, row in r.lowering_table.iterrows():
        if not row["meets_clear_requirement"]:
            out.append(f"- lowering ({row['damper']}, {row['exhaust']}): clear after {number(row['clear_time_s'])} s, "
                       f"beyond the {number(r.requirement_s)} s requirement.")
    bad = r.speeds_table[~r.speeds_table["converged"].astype(bool)]
    out += [f"- operation ({row['damper']}, {number(row['speed_km_h'])} km/h): not converged." for _, row in bad.iterrows()]
    lost = r.speeds_table[r.speeds_table["loss_of_contact_percent"] > 0]
    out += [f"- operation ({row['damper']}, {number(row['speed_km_h'])} km/h): contact lost {number(row['loss_of_contact_percent'], 3)} % "
            "of the time." for _, row in lost.iterrows()]
    neg = r.speeds_table[r.speeds_table["statistical_min_N"] <= 0]
    out += [f"- operation ({row['damper']}, {number(row['speed_km_h'])} km/h): statistical minimum {number(row['statistical_min_N'])} N "
            "is not above zero." for _, row in neg.iterrows()]
    for v in excluded_speeds(r):
        out.append(f"- operation at {number(v)} km/h: above the line's design speed of {number(r.design_speed_limit_km_h)} km/h "
                   "(70 % of the contact wire's wave speed, EN 50119): expect a poor contact; left out of claim 2.")
    for v, g in r.speeds_table.groupby("speed_km_h", sort=True):
        up = g["max_support_uplift_mm"].dropna()
        if up.empty:
            continue
        ref = r.support_uplift_ranges_mm.get(float(v))
        lo_up, hi_up = float(up.min()), float(up.max())
        if ref is not None and hi_up > ref[1]:
            rise = f"{number(lo_up)}" if f"{number(lo_up)}" == f"{number(hi_up)}" else f"{number(lo_up)}–{number(hi_up)}"
            out.append(f"- operation at {number(v)} km/h: the contact wire rises {rise} mm at the supports, "
                       f"above the {number(ref[0])}–{number(ref[1])} mm of the EN 50318 reference case at that speed: the "
                       "steady arms must allow that uplift.")
    return out



def _model_text(r: Result) -> str:
    p, g, mech = r.params, r.geometry, r.mechanisms
    oc = r.config.operation
    housed_lever = g["lever"].iloc[0]
    return f"""## The model, and what it rests on
- Frame: one degree of freedom (lower-arm angle), Lagrange's equation with the generalised inertia
  of the lower arm, upper arm, elbow and head (`workbench/pantograph/frame.py`); the upper arm is
  guided so that the head moves vertically (the coupling rod's four-bar idealised). At the
  working height the inertia referred to the head is {number(mech['inertia_at_head_kg'])} kg and gravity referred to
  the head {number(mech['weight_at_head_N'])} N.
- Damper: between the base frame and a crank on the lower-arm shaft; its stroke
  ({number(1e3 * p.damper_stroke)} mm) spans the {number(p.max_extension_height)} m head travel; lever ratio |dz/dx| between
  {number(g['lever'].min())} and {number(g['lever'].max())} over the travel ({number(housed_lever)} housed),
  {number(1 / mech['lever_at_working_point'])} at the working height.
- Pneumatic drive (`workbench/pantograph/pneumatic.py`): the bellows' air mass changes with the flow
  through the valve plate's raising throttle (from the regulator at {number(p.bellows_set_pressure / 1e5)} bar gauge,
  sonic conductance {number(p.raising_throttle_conductance, 3)} m³/(s Pa)), its lowering throttle
  ({number(p.lowering_throttle_conductance, 3)} m³/(s Pa)) or the automatic dropping device's quick exhaust
  ({number(p.quick_exhaust_conductance, 3)} m³/(s Pa)), ISO 6358 law with b = {number(p.throttle_critical_ratio)}; polytropic air
  (n = {number(p.polytropic_exponent)}); the bellows volume grows with the frame angle through an ideal
  constant-force cam, from {number(g['bellows_volume_l'].iloc[0])} l housed to {number(g['bellows_volume_l'].iloc[-1])} l at the
  top (a stroke of {number(g['bellows_stroke_mm'].iloc[-1])} mm with the {number(p.bellows_effective_area)} m² effective area).
- Housed stops: one-sided rubber spring–damper at the head ({number(p.buffer_stiffness)} N/m, {number(p.buffer_damping)} N s/m).
  Contact when raising: the head suspension ({number(p.head_stiffness)} N/m) against the wire (stiffness
  {number(p.catenary_stiffness)} N/m in parallel with its point impedance {number(p.contact_wire_impedance)} N s/m; massless).
- Operation: the DSA380 three-mass data (docs/en50318-reference.md), the damper through the
  lever ratio at the working height with its full force law, static uplift on the lower frame and
  aerodynamic uplift on the head ({number(float(aerodynamic_uplift(oc.speed_km_h, p)))} N at {number(oc.speed_km_h)} km/h); the
  verdict catenary is `{oc.catenary.parameter_set}` of `workbench.catenary`
  ({CATENARY_NAMES[oc.catenary.model]}), assessed over its central spans, 20 Hz low-pass.
- Integration: fixed step, every design at once; a symmetric discrete-gradient scheme for the frame
  with the bellows' mass balance stepped implicitly inside each step (energy balance to round-off,
  `energy_balance.csv`), midpoint rule / Newmark for the three-mass chain."""


def write(result: Result, ctx: StudyContext) -> None:
    """Write the tables, figures and the report of ``result`` into ``ctx.out_dir``."""
    r, cfg = result, result.config
    writer = ReportWriter(ctx.out_dir)
    labels = labels_of(r)
    claims = claims_table(r)
    md = {
        "claims": writer.table("claims", claims),
        "raising": writer.table("raising", r.raising_table),
        "lowering": writer.table("lowering", r.lowering_table),
        "energy": writer.table("energy_balance", r.energy_table, float_format=".6g"),
        "operation": writer.table("operation", r.operation_table),
        "speeds": writer.table("operation_speeds", r.speeds_table),
        "working_point": writer.table("working_point", r.working_point_table),
        "params": writer.table("pantograph_parameters", r.params.table()),
    }
    speed_tabs = {CATENARY_NAMES[cfg.operation.catenary.model]: r.speeds_table}
    cross = ""
    if r.cross_table is not None:
        name = CATENARY_NAMES[cfg.operation.cross_check.model]
        speed_tabs[name] = r.cross_speeds_table
        cross = (f"\n### The same runs on the {name} catenary (quick option, not used for the verdict)\n"
                 f"`operation_cross_check.csv` at {number(cfg.operation.speed_km_h)} km/h and across speeds "
                 "(`operation_cross_check_speeds.csv`):\n\n" + writer.table("operation_cross_check", r.cross_table)
                 + "\n" + writer.table("operation_cross_check_speeds", r.cross_speeds_table))
    sens_md = {k: writer.table(f"sensitivity_{k}", v) for k, v in r.sensitivity.items()}
    writer.plot("fig10_raising", figures.fig_raising, labels, r)
    writer.plot("fig11_operation", figures.fig_operation, labels, r)
    writer.plot("fig12_lowering", figures.fig_lowering, labels, r)
    writer.plot("lowering_stroke", figures.fig_lowering_stroke, labels, r)
    writer.plot("frame_geometry", figures.fig_geometry, r)
    writer.plot("operation_vs_speed", figures.fig_speeds, labels, speed_tabs)
    write_page(writer, _page(r, md, cross, sens_md, run_warnings(ctx)))
    ctx.headline = "paper's claims: " + "; ".join(
        f"{str(c).split(':')[0].strip()} {v}" for c, v in zip(claims["claim"], claims["verdict"]))


def _summary(r: Result) -> Summary:
    th, c = r.config.thresholds(), r.claims.set_index("claim")
    oc, verdict = r.config.operation, c["verdict"]
    v = oc.speed_km_h
    lo = r.lowering_table.set_index(["exhaust", "damper"])
    ex0 = r.config.lowering.exhausts[0]
    nonlinear_clear = float(lo.loc[(ex0, "nonlinear"), "clear_time_s"])
    numbers = [
        KeyNumber("1. raising: impact force, nonlinear / linear", number(c.loc[1, "impact_ratio"], 3),
                  f"≤ {number(th['softer_impact_ratio'])}", not c.loc[1, "impact_ratio"] <= th["softer_impact_ratio"],
                  "claims.csv"),
    ]
    if f"std_ratio@{v:g}" in c.columns:
        std = c.loc[2, f"std_ratio@{v:g}"]
        numbers.append(KeyNumber(f"2. operation at {number(v)} km/h: contact-force σ, nonlinear / linear", number(std, 3),
                                 f"≤ {number(th['contact_std_ratio'])}", not std <= th["contact_std_ratio"], "claims.csv"))
    numbers += [
        KeyNumber(f"3. lowering ({ex0.replace('_', ' ')}): lowering time, nonlinear / linear",
                  number(c.loc[3, "lowering_time_ratio"], 3), f"{number(th['half_low'])} to {number(th['half_high'])}",
                  not th["half_low"] <= c.loc[3, "lowering_time_ratio"] <= th["half_high"], "claims.csv"),
        KeyNumber("time until clear of the wire (nonlinear)", quantity(nonlinear_clear, "s"),
                  f"≤ {quantity(r.requirement_s, 's')}", nonlinear_clear > r.requirement_s),
    ]
    up = r.speeds_table[r.speeds_table["speed_km_h"] == v]["max_support_uplift_mm"].dropna()
    ref = r.support_uplift_ranges_mm.get(float(v))
    if len(up):
        numbers.append(KeyNumber(f"largest support uplift at {number(v)} km/h", f"{number(float(up.max()), 3)} mm",
                                 f"EN 50318 reference {number(ref[0])}–{number(ref[1])} mm" if ref else "",
                                 bool(ref and float(up.max()) > ref[1])))
    verdict_text = (f"Of the paper's three claims, in the pantograph {r.params.name}: "
                    + "; ".join(f"{k}. {CLAIM_TITLES[k].split(': ')[0].split('. ')[1]} {verdict[k]}" for k in (1, 2, 3))
                    + (f" — claim 2 judged {_range_words(r)}." if excluded_speeds(r) else "."))
    step = ("Measure the installation values the sensitivity tables show the verdicts turn on (the damper's position "
            "at the working height, the lever ratio, the throttles) on the real pantograph, set them in "
            "`pantograph.overrides`, and run this study again." if r.config.sensitivity.enabled else
            "Run this study with `sensitivity: {enabled: true}` to see which installation values (the damper's "
            "position at the working height, the lever ratio, the throttles) the verdicts turn on, then measure "
            "those on the real pantograph.")
    return Summary(verdict=verdict_text, numbers=numbers, next_step=step,
                   outside=[f.removeprefix("- ") for f in flags(r)])


def _installation_words(r: Result) -> str:
    """The installation the study ran, named: its name, file and (for a user's file) source."""
    p = r.params
    shipped = not p.file or Path(p.file).resolve() == DEFAULT_FILE.resolve()
    if shipped:
        return (f"**{p.name}**, our representative high-speed single-arm pantograph with a pneumatic drive, whose "
                "every parameter was chosen from physics and published data before the comparison was run "
                "(the shipped installation `workbench/pantograph/parameters/dsa_representative.yaml`; table at "
                "the end)")
    source = " ".join(p.source.split()).rstrip(".") or "no source stated"
    return f"**{p.name}** (installation file `{relative_path(p.file)}`; source: {source}; table at the end)"


def _page(r: Result, md: dict, cross: str, sens_md: dict, warned) -> Page:
    cfg, p = r.config, r.params
    oc = cfg.operation
    wall = sum(r.phase_times_s.values())
    name, t = max(r.phase_times_s.items(), key=lambda kv: kv[1], default=("none", 0.0))
    longest = f"{name.split(' (')[0]}: {number(t)} s"
    intro = f"""{cfg.description}

The paper compares, in its Figs. 10–12, a conventional linear damper with its nonlinear damper
in a pantograph it does not publish. This study puts both dampers — here the
{labels_of(r)['linear']} and the {labels_of(r)['nonlinear']} one — into the pantograph
{_installation_words(r)}, and reports what follows. The nonlinear
damper is the two-chamber model of every other study (`workbench.damper.chambers`: annulus and bore
chambers with their check valves, compressible oil), stepped with the frame one backward-Euler step at a
time (`workbench.damper.coupled.DamperStepper`)."""
    findings = f"""{md['claims']}
{_raising_text(r)}
{_operation_text(r)}
{_lowering_text(r)}
"""
    appendix = f"""## Raising (`raising.csv`)
Time from the raise command; impact force = peak contact force within {number(p.impact_window)} s of first
contact; overshoot = the peak contact force after contact over the static {number(p.static_contact_force)} N;
settle time = until the force stays within ±{percent(r.settle_band)} of it (for at least {number(p.settle_hold_time)} s before the
end of the run); raising speed = mean head speed between {percent(p.raising_speed_span_low)} and
{percent(p.raising_speed_span_high)} of the working height.

{md['raising']}
## Lowering (`lowering.csv`)
Time from the lower command; release = the contact force reaches zero; clear time = head
{number(r.clearance_m * 1e3)} mm below the (relaxing) contact wire; lowering time = first contact with the housed
stops; peak deceleration = largest upward head acceleration before touchdown (the damper's braking);
touchdown deceleration = on the stops.

{md['lowering']}
Energy balance of every run [J] (`energy_balance.csv`): potential energy lost + the air's work
(its gauge pressure times the bellows' volume change) = kinetic energy + damper dissipation + stops
(stored and dissipated) + work on the contact (`-contact_on_frame`); `residual` is what is left over
(round-off and the step iteration's tolerance).

{md['energy']}
## Operation (`operation.csv`, `operation_speeds.csv`, `working_point.csv`)
The {CATENARY_NAMES[oc.catenary.model]} catenary `{oc.catenary.parameter_set}` at {number(oc.speed_km_h)} km/h (and every speed below);
contact force low-pass filtered at {number(oc.lowpass_Hz)} Hz; loss of contact from the raw force. Normal band: nominal
mean force (static {number(p.static_contact_force)} N + aerodynamic) × (1 ∓ {number(oc.band)}) — the paper's "normal contact
zone" comes from a reference not in hand; the half-width matches the TSI limit σ ≤ 0.3 Fm. The
mean force can differ between dampers: an extension-only damper rectifies the frame's oscillation
into a net upward force.

{md['operation']}
Across speeds:

{md['speeds']}
The damper at the working height and its band in operation (x + = extended; inlet holes are covered
as x grows past them):

{md['working_point']}{cross}
{_sensitivity_text(r, sens_md)}
{_model_text(r)}

Parameters (`pantograph_parameters.csv`):

{md['params']}
## Left open
- The paper's own pantograph is not in hand; a different frame, lever ratio or drive gives other
  numbers (see the sensitivity tables).
- The drive's set pressure, volumes, throttle diameters and the quick exhaust's conductance are
  assumptions marked in the parameter table; the cam is ideal (constant static force), the air
  temperature constant in the flow law, the frame joints frictionless.
- The operation figures are those of the catenary parameter set `{oc.catenary.parameter_set}` as it
  stands in `workbench/catenary/parameters/`.
- Wall time of this run's phases: {number(wall)} s; the longest, {longest}.
"""
    figs = [Figure("fig10_raising.png", "the paper's Fig. 10: (a) head height, (b) contact force, (c) bellows pressure"),
            Figure("fig11_operation.png", "the paper's Fig. 11: contact force in operation with the normal band"),
            Figure("fig12_lowering.png", "the paper's Fig. 12: (a) velocity, (b) acceleration of the head-suspension "
                   "joint while lowering, through each exhaust"),
            Figure("lowering_stroke.png", "head height and damper stroke while lowering, with the inlet-hole zone"),
            Figure("frame_geometry.png", "damper stroke with the operating band, lever ratio, bellows volume and cam"),
            Figure("operation_vs_speed.png", "contact-force σ and share in the normal band against speed")]
    unset = "\n".join(inherited_values_section(r.nonlinear_provenance, r.nonlinear_name or "the nonlinear damper")[2:])
    title = (f"{r.nonlinear_name} in the pantograph {r.params.name}: linear vs nonlinear damper (the paper's section 4)"
             if r.nonlinear_name else "The pantograph around the damper: linear vs nonlinear (the paper's section 4)")
    return Page(title=title, intro=intro, summary=_summary(r), findings=findings, figures=figs, warnings=warned,
                appendix=[Section("Tables, model and parameters", appendix),
                          Section("Values the damper's design file did not set (inherited or schema defaults)",
                                  unset)])

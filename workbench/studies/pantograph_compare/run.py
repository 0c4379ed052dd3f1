"""``execute(config, ctx)``: the raising, lowering and operating runs of both dampers, and their tables.

Orchestration only: the physics is :mod:`workbench.pantograph` (and through it the FE catenary of
:mod:`workbench.catenary`); this module picks the runs, collects their figures into tables and
decides the claims (:mod:`.claims`). A progress line per phase goes to stderr.
"""

from __future__ import annotations

import math
import os
import sys
import time

import numpy as np
import pandas as pd

from workbench.catenary.parameter_sets import load_parameter_set
from workbench.damper import linear_damper
from workbench.pantograph import (
    Frame,
    air_spring_stiffness,
    bellows_geometry,
    energy_balance,
    simulate,
    simulate_operation,
)
from workbench.studies.base import StudyContext
from workbench.studies.pantograph_compare.claims import decide_claims, lowering_claim, raising_claim
from workbench.studies.pantograph_compare.result import Result
from workbench.studies.pantograph_compare.schema import Config, OperationSpec

RAISE_COLUMNS = ["time_to_contact_s", "contact_speed_m_s", "impact_force_N", "peak_contact_force_N",
                 "overshoot_percent", "rebound_time_s", "settle_time_s", "final_contact_force_N", "raising_speed_m_s",
                 "damper_x_min_m", "damper_x_max_m", "stroke_ok", "converged"]
LOWER_COLUMNS = ["release_time_s", "clear_time_s", "lowering_time_s", "touchdown_velocity_m_s", "peak_speed_m_s",
                 "touchdown_to_peak_speed", "peak_deceleration_m_s2", "touchdown_deceleration_m_s2",
                 "damper_x_min_m", "damper_x_max_m", "stroke_ok", "converged"]


class _Progress:
    """``pantograph_compare: <what> (k/N) ...`` on stderr, and the wall time of each phase."""

    def __init__(self, total: int):
        self.k, self.total, self.times, self._t = 0, total, {}, None
        self._name = None

    def __call__(self, what: str) -> None:
        self._close()
        self.k += 1
        print(f"pantograph_compare: {what} ({self.k}/{self.total}) ...", file=sys.stderr, flush=True)
        self._name, self._t = what, time.perf_counter()

    def _close(self):
        if self._name is not None:
            self.times[self._name] = time.perf_counter() - self._t

    def done(self) -> dict[str, float]:
        self._close()
        self._name = None
        return self.times


def _dampers(config: Config, path):
    return {"linear": linear_damper(config.dampers.linear_C_N_s_per_m, bidirectional=config.dampers.linear_bidirectional),
            "nonlinear": config.dampers.nonlinear.build(path, "dampers.nonlinear")}


def _rows(results: dict, columns: list[str], key: str = "damper") -> pd.DataFrame:
    return pd.DataFrame([{key: k, **r.metrics.iloc[0][columns].to_dict()} for k, r in results.items()])


def _operation_run(damper, params, oc: OperationSpec, spec, speed: float):
    cat, kw = spec.options()
    return simulate_operation(damper, params, speed_kmh=speed, catenary=cat, dt=oc.dt_s, n_spans=oc.n_spans,
                              skip_spans=oc.skip_spans, band=oc.band, cutoff_Hz=oc.lowpass_Hz, record=True, **kw)


def _operation_worker(payload):
    """One operation passage in a worker process, built from the study file (the parameter objects do
    not pickle); returns its result and the warnings it gave, which the parent gives again."""
    from workbench.processes import call_recording_warnings

    config, path, which, k, v = payload
    return call_recording_warnings(lambda: _operation_run(_dampers(config, path)[k], config.pantograph.build(path, config.installation),
                                                          config.operation, getattr(config.operation, which), v))


def _parallel_passages(config: Config, path, which: str, keys: list, workers: int) -> dict:
    """``{(damper, speed): run}`` on ``workers`` processes (spawned: the parent may already run numba's
    threads, which do not survive a fork)."""
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    from workbench.processes import deferred_signals, die_with_parent, reissue_warnings

    with ProcessPoolExecutor(max_workers=min(workers, len(keys)), mp_context=mp.get_context("spawn"),
                             initializer=die_with_parent) as pool:
        with deferred_signals():  # the first submit starts the workers
            futures = [pool.submit(_operation_worker, (config, path, which, k, v)) for k, v in keys]
        out = [f.result() for f in futures]
    for _, caught in out:
        reissue_warnings(caught)
    return {key: result for key, (result, _) in zip(keys, out)}


def _operation_runs(dampers, params, config: Config, path, which: str, progress,
                    label) -> tuple[dict, pd.DataFrame, dict]:
    """Every speed for both dampers on one catenary (``config.operation.<which>``): (headline runs,
    speed table, {speed: {damper: run}}). The FE passages (seconds each) run side by side on the
    machine's cores."""
    oc = config.operation
    spec = getattr(oc, which)
    speeds = sorted({*oc.speeds_km_h, oc.speed_km_h})
    keys = [(k, v) for v in speeds for k in dampers]
    workers = len(os.sched_getaffinity(0)) if spec.model == "finite_element" else 1
    progress(f"operation on the {label} catenary at {', '.join(f'{v:g}' for v in speeds)} km/h")
    if workers > 1 and len(keys) > 1:
        done = _parallel_passages(config, path, which, keys, workers)
    else:
        done = {(k, v): _operation_run(dampers[k], params, oc, spec, v) for k, v in keys}
    runs: dict = {v: {k: done[(k, v)] for k in dampers} for v in speeds}
    rows = []
    for v in speeds:
        if v not in oc.speeds_km_h and v != oc.speed_km_h:
            continue
        for k, r in runs[v].items():
            f = r.figures.iloc[0]
            rows.append({"speed_km_h": v, "damper": k, "nominal_N": r.nominal_force_N, "mean_N": f.mean_N,
                         "std_N": f.std_N, "statistical_min_N": f.statistical_min_N, "actual_max_N": f.actual_max_N,
                         "actual_min_N": f.actual_min_N, "loss_of_contact_percent": f.loss_of_contact_percent,
                         "in_band_percent": f.in_band_percent,
                         "max_support_uplift_mm": float(f.get("max_support_uplift_mm", np.nan)),
                         "converged": bool(f.converged)})
    return runs[oc.speed_km_h], pd.DataFrame(rows), runs


def _figures_table(runs: dict) -> pd.DataFrame:
    tab = pd.concat([r.figures.assign(damper=k) for k, r in runs.items()], ignore_index=True)
    return tab[["damper"] + [c for c in tab.columns if c != "damper"]]


def _working_points(runs_by_speed: dict, holes: np.ndarray) -> pd.DataFrame:
    """The damper at the working height and its band in operation, per speed and damper [mm]."""
    first = float(np.min(holes)) if holes.size else float("nan")
    rows = []
    for v, runs in sorted(runs_by_speed.items()):
        for k, r in runs.items():
            wp = r.working_point
            x = r.damper_x[0, r.window] if r.damper_x is not None else np.array([np.nan])
            rows.append({"speed_km_h": v, "damper": k, "x_w_mm": 1e3 * wp.damper_x, "first_hole_mm": 1e3 * first,
                         "gap_to_first_hole_mm": 1e3 * (first - wp.damper_x), "x_min_mm": 1e3 * float(x.min()),
                         "x_max_mm": 1e3 * float(x.max()), "band_reaches_first_hole": bool(x.max() >= first),
                         "lever_dz_per_dx": 1.0 / wp.lever})
    return pd.DataFrame(rows)


def _energy(raising: dict, lowering: dict) -> pd.DataFrame:
    rows = [{"damper": k, "mode": "raising", "exhaust": "", **{e: float(v[0]) for e, v in energy_balance(r).items()}}
            for k, r in raising.items()]
    rows += [{"damper": k, "mode": "lowering", "exhaust": ex, **{e: float(v[0]) for e, v in energy_balance(r).items()}}
             for (k, ex), r in lowering.items()]
    return pd.DataFrame(rows)


def _geometry(params) -> pd.DataFrame:
    frame = Frame(params)
    th = np.linspace(frame.theta_housed, frame.theta_top, 400)
    st = frame.state(th)
    b = bellows_geometry(frame, th)
    return pd.DataFrame({"z_m": st.z, "damper_x_mm": 1e3 * st.x, "lever": -1.0 / st.lever_ratio,
                         "bellows_volume_l": 1e3 * b["volume_m3"], "bellows_stroke_mm": 1e3 * b["stroke_m"],
                         "cam_lever_mm": 1e3 * b["cam_lever_m"]})


def _mechanisms(raising, lowering, operation, params, exhaust, linear_C) -> dict[str, float]:
    """Numbers behind the verdicts, read from the runs (not asserted beforehand)."""
    frame = Frame(params)
    r = raising["nonlinear"]
    t_c = r.metrics.time_to_contact_s[0]
    before = r.t < t_c if np.isfinite(t_c) else np.ones_like(r.t, dtype=bool)
    st_c = frame.state(frame.theta_at_height(params.working_height))
    out = {"raise_damper_N": float(np.max(np.abs(r.history["damper_force"][0][before]))),
           "lever_at_contact": float(-st_c.lever_ratio), "weight_at_head_N": float(st_c.head_weight),
           "inertia_at_head_kg": float(st_c.head_inertia),
           "lift_off_level": float(st_c.head_weight / (st_c.head_weight + params.static_contact_force))}
    out["raise_damper_at_head_N"] = out["raise_damper_N"] * out["lever_at_contact"]
    # the frame on its air spring (closed bellows at the level that carries it): its period
    k_air = float(air_spring_stiffness(frame, st_c.theta, out["lift_off_level"]))
    out["air_spring_N_per_m"] = k_air
    out["air_spring_period_s"] = 2.0 * np.pi * np.sqrt(out["inertia_at_head_kg"] / k_air)
    for k, run in raising.items():  # the bellows level at first contact: the air holding the frame
        tc = run.metrics.time_to_contact_s[0]
        out[f"bellows_at_contact_{k}"] = float(np.interp(tc, run.t, run.history["bellows"][0]))
    op = operation["nonlinear"]
    if op.damper_x is not None:
        w = op.window
        out["op_x_min_mm"], out["op_x_max_mm"] = 1e3 * float(op.damper_x[0, w].min()), 1e3 * float(op.damper_x[0, w].max())
    if op.damper_force is not None:
        out["op_damper_N"] = float(np.max(np.abs(op.damper_force[0, op.window])))
    wp = op.working_point
    out["linear_lower_frame_damping_N_s_per_m"] = linear_C * wp.lever**2  # C r^2, the study's linear damper
    out["lever_at_working_point"] = wp.lever
    out["x_w_mm"] = 1e3 * wp.damper_x
    e = energy_balance(lowering[("nonlinear", exhaust)])
    out["lowering_damper_energy_share"] = float(e["damper_dissipated"][0] / e["potential_lost"][0])
    out["lowering_air_energy_share"] = float(-e["bellows_work"][0] / e["potential_lost"][0])
    return out


def _sensitivity(dampers, params, config: Config, progress) -> dict[str, pd.DataFrame]:
    """One installation value at a time from the parameter set; each row with its verdict."""
    s, lc, rc, th = config.sensitivity, config.lowering, config.raising, config.thresholds()
    radius, c_up, c_down = params.damper_crank_radius, params.raising_throttle_conductance, params.lowering_throttle_conductance
    common = ([("working_height", v) for v in s.working_heights_m]
              + [("damper_crank_radius", radius * f) for f in s.crank_radius_scales])
    lowering_cases = common + [("lowering_throttle_conductance", c_down * f) for f in s.lowering_throttle_scales]
    raising_cases = (common + [("raising_throttle_conductance", c_up * f) for f in s.raising_throttle_scales]
                     + [("contact_wire_impedance", v) for v in s.contact_dampings_N_s_per_m])
    progress(f"sensitivity of the lowering ({len(lowering_cases)} installations x {len(lc.exhausts)} exhausts)")
    rows = []
    for name, value in lowering_cases:
        p = params.replace(**{name: value})
        for ex in lc.exhausts:
            m = {k: simulate(d, "lowering", p, dt=lc.dt_s, t_end=3 * lc.t_end_s, clearance=lc.clearance_m,
                             exhaust=ex).metrics.iloc[0] for k, d in dampers.items()}
            c = lowering_claim(m["linear"], m["nonlinear"], th)
            rows.append({"varied": name, "value": value, "exhaust": ex,
                         "lowering_time_linear_s": m["linear"].lowering_time_s,
                         "lowering_time_nonlinear_s": m["nonlinear"].lowering_time_s,
                         "ratio_nonlinear_to_linear": c["lowering_time_ratio"],
                         "clear_time_linear_s": m["linear"].clear_time_s, "clear_time_nonlinear_s": m["nonlinear"].clear_time_s,
                         "touchdown_linear_m_s": m["linear"].touchdown_velocity_m_s,
                         "touchdown_nonlinear_m_s": m["nonlinear"].touchdown_velocity_m_s, "claim3": c["verdict"]})
    out = {"lowering": pd.DataFrame(rows)}
    progress(f"sensitivity of the raising ({len(raising_cases)} installations)")
    rows = []
    for name, value in raising_cases:
        p = params.replace(**{name: value})
        m = {k: simulate(d, "raising", p, dt=rc.dt_s, t_end=3 * rc.t_end_s, settle_band=rc.settle_band,
                         impact_window=rc.impact_window_s).metrics.iloc[0] for k, d in dampers.items()}
        c = raising_claim(m["linear"], m["nonlinear"], th)
        rows.append({"varied": name, "value": value,
                     "impact_linear_N": m["linear"].impact_force_N, "impact_nonlinear_N": m["nonlinear"].impact_force_N,
                     "impact_ratio": c["impact_ratio"], "contact_speed_linear_m_s": m["linear"].contact_speed_m_s,
                     "contact_speed_nonlinear_m_s": m["nonlinear"].contact_speed_m_s,
                     "contact_time_linear_s": m["linear"].time_to_contact_s,
                     "contact_time_nonlinear_s": m["nonlinear"].time_to_contact_s,
                     "settle_linear_s": m["linear"].settle_time_s, "settle_nonlinear_s": m["nonlinear"].settle_time_s,
                     "claim1": c["verdict"]})
    out["raising"] = pd.DataFrame(rows)
    return out


def _line_design_range(oc: OperationSpec) -> tuple[float, dict]:
    """The verdict catenary's design speed [km/h] (70 % of the contact wire's wave speed, EN 50119;
    inf for the lumped model, which has no wave speed) and its reference support-uplift ranges [mm]
    per speed (EN 50318 acceptance ranges of the parameter set, where it has them)."""
    if oc.catenary.model != "finite_element":
        return math.inf, {}
    line = load_parameter_set(oc.catenary.parameter_set)
    limit = 0.7 * 3.6 * line.catenary.contact_wire.wave_speed_m_per_s
    acc = line.acceptance
    ranges = {}
    if acc is not None and "max_support_uplift_mm" in acc.index:
        row = acc.loc["max_support_uplift_mm"]
        ranges = {float(v): (float(row[(v, "low")]), float(row[(v, "high")])) for v in row.index.get_level_values(0)}
    return float(limit), ranges


def execute(config: Config, ctx: StudyContext) -> Result:
    """Run the study (see the package docstring); returns the :class:`Result`."""
    path = ctx.study_path
    params = config.pantograph.build(path, config.installation)
    dampers = _dampers(config, path)
    rc, lc, oc = config.raising, config.lowering, config.operation
    total = 3 + (oc.cross_check is not None) + 2 * config.sensitivity.enabled
    progress = _Progress(total)
    fe_label = {"finite_element": "FE", "stiffness": "lumped stiffness"}

    progress("raising with the pneumatic drive")
    raising = {k: simulate(d, "raising", params, dt=rc.dt_s, t_end=rc.t_end_s, record=True, settle_band=rc.settle_band,
                           impact_window=rc.impact_window_s) for k, d in dampers.items()}
    progress(f"lowering through {', '.join(lc.exhausts)}")
    lowering = {(k, ex): simulate(d, "lowering", params, dt=lc.dt_s, t_end=lc.t_end_s, record=True,
                                  clearance=lc.clearance_m, exhaust=ex)
                for ex in lc.exhausts for k, d in dampers.items()}
    operation, speeds_tab, by_speed = _operation_runs(dampers, params, config, path, "catenary", progress,
                                                      fe_label[oc.catenary.model])
    cross_tab = cross_speeds = None
    if oc.cross_check is not None:
        cross, cross_speeds, _ = _operation_runs(dampers, params, config, path, "cross_check", progress,
                                                 fe_label[oc.cross_check.model])
        cross_tab = _figures_table(cross)
    sens = _sensitivity(dampers, params, config, progress) if config.sensitivity.enabled else {}

    raise_tab = _rows(raising, RAISE_COLUMNS)
    lower_tab = pd.DataFrame([{"damper": k, "exhaust": ex, **r.metrics.iloc[0][LOWER_COLUMNS].to_dict()}
                              for (k, ex), r in lowering.items()])
    requirement = lc.clear_time_requirement_s if lc.clear_time_requirement_s is not None else params.clear_time_requirement
    lower_tab["meets_clear_requirement"] = lower_tab["clear_time_s"] <= requirement
    holes = dampers["nonlinear"].inlet_positions[0]
    holes = holes[np.isfinite(holes)]
    limit_kmh, uplift_ranges = _line_design_range(oc)
    speeds_tab["within_design_range"] = speeds_tab["speed_km_h"] <= limit_kmh
    # claim 2 is judged where the line is meant to run: a speed past 70 % of the wave speed is reported, not judged
    claims = decide_claims(raise_tab, lower_tab, speeds_tab[speeds_tab["within_design_range"]], config.thresholds(),
                           lc.exhausts[0])
    return Result(
        config=config, params=params, raising=raising, lowering=lowering, operation=operation,
        raising_table=raise_tab, lowering_table=lower_tab, energy_table=_energy(raising, lowering),
        operation_table=_figures_table(operation), speeds_table=speeds_tab,
        working_point_table=_working_points(by_speed, holes), claims=claims, geometry=_geometry(params),
        inlet_positions_m=holes, mechanisms=_mechanisms(raising, lowering, operation, params, lc.exhausts[0],
                                                                 config.dampers.linear_C_N_s_per_m),
        requirement_s=float(requirement),
        clearance_m=float(lc.clearance_m if lc.clearance_m is not None else params.clearance_distance),
        settle_band=float(rc.settle_band if rc.settle_band is not None else params.settle_band),
        cross_table=cross_tab, cross_speeds_table=cross_speeds, sensitivity=sens, phase_times_s=progress.done(),
        design_speed_limit_km_h=limit_kmh, support_uplift_ranges_mm=uplift_ranges)

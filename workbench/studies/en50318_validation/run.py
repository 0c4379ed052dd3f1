"""Orchestration of ``en50318_validation``: plan the passages, run them on a process pool, collect.

The physics is in :mod:`workbench.catenary` (model, passage, statistics); this module only decides
which passages to run and gathers their statistics into a :class:`~.result.Result`.
"""

from __future__ import annotations

import sys
import time

import numpy as np
import pandas as pd

from workbench.catenary import (
    STATISTICS,
    UPLIFT_LAWS,
    Catenary,
    LumpedPantograph,
    central_span_window,
    compare_with_ranges,
    contact_statistics,
    load_parameter_set,
    parabolic_presag,
    reference_pantograph,
    refiltered,
    simulate_passage,
)
from workbench.studies.base import StudyContext
from workbench.studies.en50318_validation.result import CatenaryOutcome, Result, StaticGeometry
from workbench.studies.en50318_validation.schema import CASES, Config

__all__ = ["execute", "plan"]

#: Statistics of the convergence table.
_CONVERGENCE_QUANTITIES = ("mean_N", "std_N", "actual_max_N", "actual_min_N", "max_support_uplift_mm")


def _uplift_force(law, speed_kmh: float) -> float:
    """A parameter file's uplift (law name or force [N]) at a speed [N]."""
    return float(UPLIFT_LAWS[law](speed_kmh)) if isinstance(law, str) else float(law)


def _passage(task: dict):
    """One passage (a task): the reference pantograph, plus constant-uplift variants batched with it."""
    t0 = time.perf_counter()
    pset = load_parameter_set(task["parameter_set"])
    cat = Catenary.from_parameters(pset, element_size_m=task["element_size_m"], **task["overrides"])
    speed = task["speed_kmh"]
    batch = LumpedPantograph.stack(
        [reference_pantograph(pset, speed, name="adopted")]
        + [reference_pantograph(pset, speed, uplift_force_N=_uplift_force(law, speed), name=name)
           for name, law in task["uplifts"]])
    res = simulate_passage(cat, batch, speed, time_step_s=task["time_step_s"],
                           contact_stiffness_N_per_m=task["contact_stiffness_N_per_m"],
                           central_spans=task["central_spans"], filter_cutoff_Hz=float(pset.analysis["filter_cutoff_Hz"]),
                           filter_order=int(pset.analysis["filter_order"]))
    stats = contact_statistics(res)
    stats.insert(2, "uplift_force_N", batch.total_uplift_N)
    info = {"catenary": pset.name, "speed_kmh": speed, "variants": res.n_variants, "steps": res.time_s.size,
            "simulated_s": res.simulated_time_s, "wall_s": time.perf_counter() - t0, "free_dofs": cat.n_dof,
            "element_size_m": task["element_size_m"], "time_step_s": task["time_step_s"],
            "contact_stiffness_N_per_m": task["contact_stiffness_N_per_m"]}
    return res, stats, info


def _cost(task: dict) -> float:
    """Relative cost of a passage: DOFs x steps x variants ~ L^2 / (h v dt)."""
    return task["length_m"] ** 2 / (task["element_size_m"] * task["speed_kmh"] * task["time_step_s"]) * (1 + len(task["uplifts"]))


def _progress(done: int, total: int, key: tuple, info: dict) -> None:
    print(f"en50318_validation: [{done}/{total}] {key[0]} / {key[1]} / {key[2]:g} km/h: {info['variants']} variant(s), "
          f"{info['steps']} steps, {info['wall_s']:.1f} s wall", file=sys.stderr, flush=True)


def _execute(tasks: dict, workers: int) -> dict:
    """Run independent passages, on a small process pool when ``workers > 1``; a line per passage on stderr."""
    order = sorted(tasks, key=lambda k: -_cost(tasks[k]))  # longest first, for an even load
    out = {}
    if workers <= 1 or len(tasks) <= 1:
        for key in order:
            out[key] = _passage(tasks[key])
            _progress(len(out), len(tasks), key, out[key][2])
        return {key: out[key] for key in tasks}
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor, as_completed

    from workbench.processes import call_recording_warnings, reissue_warnings

    with ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("fork")) as pool:
        futures = {pool.submit(call_recording_warnings, _passage, tasks[key]): key for key in order}
        for fut in as_completed(futures):
            key = futures[fut]
            out[key], caught = fut.result()
            reissue_warnings(caught)  # a worker's warnings belong in the report too
            _progress(len(out), len(tasks), key, out[key][2])
    return {key: out[key] for key in tasks}


def _catenary_overrides(pset, base: dict, settings: dict) -> dict:
    """Keyword overrides of ``Catenary.from_parameters`` for a catenary case."""
    over = dict(base)
    for key, value in settings.items():
        if key == "presag_mid_span_m":
            over["presag_at_droppers_m"] = parabolic_presag(pset.catenary.dropper_positions_m, value)
        elif key == "benchmark2015_masses":
            bm = load_parameter_set("benchmark2015").catenary
            over.update(dropper_mass_per_length_kg_per_m=bm.dropper_mass_per_length_kg_per_m,
                        dropper_clamp_mass_contact_kg=bm.dropper_clamp_mass_contact_kg,
                        dropper_clamp_mass_messenger_kg=bm.dropper_clamp_mass_messenger_kg)
        else:
            over[key] = value
    return over


def _is_adopted(pset, base: dict, name: str, config: Config, central: int, speeds) -> bool:
    """True when a case's inputs equal the adopted ones (nothing to run)."""
    case = CASES[name]
    s = case.settings
    if case.stage == "uplift":
        law = pset.pantograph["uplift"]
        return all(_uplift_force(s["uplift"], v) == _uplift_force(law, v) for v in speeds)
    if case.stage == "catenary":
        cat = pset.catenary.replace(**base)
        return cat.replace(**_catenary_overrides(pset, base, s)) == cat
    if case.stage == "passage":
        return s["contact_stiffness_N_per_m"] == config.contact_stiffness_N_per_m
    return s.get("central_spans") == central


def plan(config: Config) -> tuple[dict, dict]:
    """Every passage of the study, keyed ``(catenary, case, speed)``, and the cases not run.

    Returns
    -------
    tasks : dict
        ``(catenary, case, speed) -> task`` (the keyword arguments of one passage).
    not_run : dict
        Catenary name -> names of the sensitivity cases equal to the adopted inputs.
    """
    tasks, not_run = {}, {}
    for run_cfg in config.catenaries:
        pset = load_parameter_set(run_cfg.parameter_set)
        base = {"n_spans": run_cfg.n_spans} if run_cfg.n_spans else {}
        central = config.central_spans or int(pset.analysis["central_spans"])
        speeds = [float(v) for v in (run_cfg.speeds_kmh or pset.speeds_kmh)]
        reference = pset.acceptance is not None
        cases = [c for c in config.sensitivity if reference]
        not_run[pset.name] = tuple(c for c in cases if _is_adopted(pset, base, c, config, central, speeds))
        cases = [c for c in cases if c not in not_run[pset.name]]

        def task(over, speed, h=config.element_size_m, dt=config.time_step_s, kc=config.contact_stiffness_N_per_m,
                 uplifts=(), pset=pset, central=central):
            n = over.get("n_spans", pset.catenary.n_spans)
            return {"parameter_set": pset.name, "overrides": over, "element_size_m": h, "speed_kmh": speed,
                    "time_step_s": dt, "contact_stiffness_N_per_m": kc, "central_spans": central,
                    "uplifts": uplifts, "length_m": n * pset.catenary.span_length_m}

        uplifts = tuple((c, CASES[c].settings["uplift"]) for c in cases if CASES[c].stage == "uplift")
        for speed in speeds:
            tasks[(pset.name, "adopted", speed)] = task(base, speed, uplifts=uplifts)
        if not reference:
            continue
        if config.convergence_check:
            speed, h, dt = max(speeds), config.element_size_m, config.time_step_s
            tasks[(pset.name, "half element size", speed)] = task(base, speed, h=h / 2)
            tasks[(pset.name, "half time step", speed)] = task(base, speed, dt=dt / 2)
        for case in cases:
            stage, settings = CASES[case].stage, CASES[case].settings
            for speed in speeds:
                if stage == "catenary":
                    tasks[(pset.name, case, speed)] = task(_catenary_overrides(pset, base, settings), speed)
                elif stage == "passage":
                    tasks[(pset.name, case, speed)] = task(base, speed, kc=settings["contact_stiffness_N_per_m"])
    return tasks, not_run


def _post_case(settings: dict, res) -> pd.DataFrame:
    """Statistics of the adopted run post-processed another way (a post-processing case)."""
    if "central_spans" in settings:
        window = central_span_window(res.support_positions_m, int(settings["central_spans"]))
        return contact_statistics(res, window_m=window)
    return contact_statistics(refiltered(res, method=settings["filter_method"]))


def _sensitivity(config: Config, name: str, speeds, done: dict, stats: pd.DataFrame, ranges, skipped):
    """The sensitivity tables of a reference case: values, changes from the adopted model, verdicts."""
    rows = [stats[stats.variant == "adopted"].assign(case="adopted")]
    for case in config.sensitivity:
        if case in skipped:
            continue
        stage = CASES[case].stage
        if stage == "uplift":
            rows.append(stats[stats.variant == case].assign(case=case))
            continue
        for speed in speeds:
            if stage == "post":
                res, st, _ = done[(name, "adopted", speed)]
                post = _post_case(CASES[case].settings, res).iloc[:1]
                post.insert(2, "uplift_force_N", st["uplift_force_N"].iloc[0])
                rows.append(post.assign(case=case))
            else:
                rows.append(done[(name, case, speed)][1].iloc[:1].assign(case=case))
    sens = pd.concat(rows, ignore_index=True)[["case", "speed_kmh", "uplift_force_N", *STATISTICS]]
    sens = sens.sort_values("speed_kmh", kind="stable").reset_index(drop=True)
    adopted = sens[sens.case == "adopted"].set_index("speed_kmh")
    change = sens[["case", "speed_kmh"]].copy()
    for q in STATISTICS:
        change[q] = sens[q].to_numpy() - adopted.loc[sens.speed_kmh, q].to_numpy()
    verdict = sens[["case", "speed_kmh"]].copy()
    inside, checked = [], []
    flags = {q: [] for q in ranges.index}
    for row in sens.to_dict("records"):
        c = compare_with_ranges(row, ranges, row["speed_kmh"]).set_index("quantity")
        for q in ranges.index:
            flags[q].append(bool(c.loc[q, "pass"]))
        inside.append(int(c["pass"].sum()))
        checked.append(len(c))
    for q in ranges.index:
        verdict[q] = flags[q]
    sens["inside"], sens["checked"] = inside, checked
    return sens, change, verdict


def _convergence(config: Config, name: str, speeds, done: dict, stats: pd.DataFrame) -> pd.DataFrame:
    speed = max(speeds)
    base = stats[(stats.speed_kmh == speed) & (stats.variant == "adopted")].iloc[0]
    conv = [{"run": "stated", "element_size_m": config.element_size_m, "time_step_s": config.time_step_s,
             **{q: base[q] for q in _CONVERGENCE_QUANTITIES}}]
    for label in ("half element size", "half time step"):
        _, st, info = done[(name, label, speed)]
        conv.append({"run": label, "element_size_m": info["element_size_m"], "time_step_s": info["time_step_s"],
                     **{q: st.iloc[0][q] for q in _CONVERGENCE_QUANTITIES}})
    conv = pd.DataFrame(conv)
    conv["std_change_percent"] = 100 * (conv["std_N"] / conv.loc[0, "std_N"] - 1)
    return conv


def _geometry(cat: Catenary) -> StaticGeometry:
    s, p = cat.static, cat.parameters
    mid = p.n_spans // 2
    sel = (cat.x_nodes_m >= (mid - 1) * p.span_length_m - 1e-9) & (cat.x_nodes_m <= (mid + 1) * p.span_length_m + 1e-9)
    x = cat.x_nodes_m[sel]
    dsel = (cat.dropper_positions_m >= x.min()) & (cat.dropper_positions_m <= x.max())
    nodes = cat.dropper_nodes[dsel]
    return StaticGeometry(x, s.contact_wire_height_m[sel], s.messenger_height_m[sel], cat.dropper_positions_m[dsel],
                          s.contact_wire_height_m[nodes], s.messenger_height_m[nodes], cat.static_elasticity(x))


def _outcome(config: Config, run_cfg, done: dict, not_run: dict) -> CatenaryOutcome:
    pset = load_parameter_set(run_cfg.parameter_set)
    name, p = pset.name, pset.catenary
    overrides = {"n_spans": run_cfg.n_spans} if run_cfg.n_spans else {}
    cat = Catenary.from_parameters(pset, element_size_m=config.element_size_m, **overrides)
    central = config.central_spans or int(pset.analysis["central_spans"])
    speeds = tuple(float(v) for v in (run_cfg.speeds_kmh or pset.speeds_kmh))
    passages = {v: done[(name, "adopted", v)][0] for v in speeds}
    stats = pd.concat([done[(name, "adopted", v)][1] for v in speeds], ignore_index=True)
    ranges = pset.acceptance
    extra = {}
    if ranges is not None:
        rows = []
        for v in speeds:
            if (v, "low") in ranges.columns:
                c = compare_with_ranges(stats[(stats.speed_kmh == v) & (stats.variant == "adopted")].iloc[0], ranges, v)
                c.insert(0, "speed_kmh", v)
                rows.append(c)
        extra["validation"] = pd.concat(rows, ignore_index=True) if rows else None
        sens, change, verdict = _sensitivity(config, name, speeds, done, stats, ranges, not_run[name])
        extra.update(acceptance=ranges, sensitivity=sens, sensitivity_change=change, sensitivity_pass=verdict,
                     sensitivity_not_run=not_run[name])
        if config.convergence_check:
            extra["convergence"] = _convergence(config, name, speeds, done, stats)
    inner = cat.support_nodes[1:-1]
    dip = float(np.max(p.contact_wire_height_m - cat.static.contact_wire_height_m[inner], initial=0.0))
    return CatenaryOutcome(
        name=name, title=pset.title, n_spans=cat.parameters.n_spans, central_spans=central, n_dof=cat.n_dof,
        span_length_m=p.span_length_m, analysis_window_m=passages[speeds[0]].analysis_window_m, speeds_kmh=speeds,
        filter_cutoff_Hz=float(pset.analysis["filter_cutoff_Hz"]), filter_order=int(pset.analysis["filter_order"]),
        uplift_law=pset.pantograph["uplift"],
        uplift_force_N={v: float(stats[(stats.speed_kmh == v) & (stats.variant == "adopted")]["uplift_force_N"].iloc[0])
                        for v in speeds},
        presag_mid_span_m=float(max(p.presag_at_droppers_m)), steady_arms_hold_design_height=p.steady_arms_hold_design_height,
        support_dip_m=dip,
        encumbrance_affects_dynamics=bool(p.dropper_mass_per_length_kg_per_m > 0 or p.dropper_stiffness_N_per_m is None),
        geometry=_geometry(cat),
        model_summary=pd.DataFrame([{"quantity": k, "value": v} for k, v in cat.summary().items()]),
        parameters=pset.provenance.assign(value=pset.provenance["value"].astype(str)),
        passages=passages, statistics=stats.assign(catenary=name)[["catenary", *stats.columns]], **extra)


def execute(config: Config, context: StudyContext | None = None) -> Result:
    """Run every passage of the study and gather the statistics (see :class:`~.result.Result`)."""
    t0 = time.perf_counter()
    tasks, not_run = plan(config)
    done = _execute(tasks, config.workers)
    outcomes = tuple(_outcome(config, run_cfg, done, not_run) for run_cfg in config.catenaries)
    runs = pd.DataFrame([dict(info, case=key[1]) for key, (_, _, info) in done.items()])
    runs = runs[["catenary", "case"] + [c for c in runs.columns if c not in ("catenary", "case")]]
    return Result(catenaries=outcomes, runs=runs, statistics=pd.concat([o.statistics for o in outcomes], ignore_index=True),
                  element_size_m=config.element_size_m, time_step_s=config.time_step_s,
                  contact_stiffness_N_per_m=config.contact_stiffness_N_per_m, workers=config.workers,
                  wall_time_s=time.perf_counter() - t0, description=config.description)

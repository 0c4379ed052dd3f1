"""Running an ``optimize`` study: the convex seed, the batched search on its optuna storage, and
the re-evaluation of the baseline and the proposals. Orchestration only: the physics and the
search live in :mod:`workbench.damper`, :mod:`workbench.pantograph` and
:mod:`workbench.optimization`; nothing here writes a report."""

from __future__ import annotations

import math
import os
import sys
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

from workbench.errors import InputError
from workbench.optimization import CONSTRAINT_TOLERANCE
from workbench.optimization.proposals import (
    design_summary,
    feasible,
    parameter_file,
    pareto_mask,
    stack_designs,
    trials_frame,
)
from workbench.optimization.refine import binding_parameters
from workbench.studies.base import StudyContext
from workbench.studies.optimize.adaptive import STOP_BUDGET, run_local, sequential_signoff
from workbench.studies.optimize.criteria import criteria_table, significance
from workbench.studies.optimize.problem import Problem
from workbench.studies.optimize.result import Loop, Result, SeedCurves
from workbench.studies.optimize.schema import Config, ImportanceSpec
from workbench.studies.optimize.selection import choose, condition_label, full_outcome

#: the sign-off's criteria are re-evaluated at this many times the samples per cycle: the change is
#: what the model resolves, and a difference from the baseline below it reads "same"
RESOLUTION_CHECK = 2
PROGRESS_STEPS = 10  # progress lines on stderr per search (and one per batch at most)


def _progress(search, total: int, label: str, unit: str):
    """A callback printing ``optimize: 400/2000 trials, best violation 12 N`` to stderr at each
    tenth of the run (the best feasible value of the first objective so far)."""
    step = max(1, total // PROGRESS_STEPS)
    state = {"next": step}

    def report(done: int, n: int) -> None:
        if done < state["next"] and done < n:
            return
        state["next"] = (done // step + 1) * step
        best = search.best_feasible[0] if search.best_feasible else math.nan
        best_text = "no feasible trial yet" if not math.isfinite(best) else f"best feasible {label} {best:.4g} {unit}"
        print(f"optimize: {done}/{n} trials, {best_text}", file=sys.stderr, flush=True)

    return report


def _units(problem: Problem) -> list[str]:
    from workbench import evaluation as ev

    cat = ev.output_catalogue()
    return [cat[o.output].unit if o.output in cat else "1" for o in problem.objectives]  # yield: [1]


def worker(config: Config, study_path, n_trials: int | None = None) -> dict:
    """Join the study's storage and run ``n_trials`` trials (default: until the study has
    ``search.trials`` finished trials). Each worker seeds its sampler with ``seed + pid``; prints
    progress and a closing line on stderr."""
    problem = Problem(config, Path(study_path))
    search = problem.search(seed=config.seed + os.getpid())
    total = config.search.trials
    todo = n_trials if n_trials is not None else max(0, total - search.completed())
    names = problem.evaluator.objective_names
    stats = search.run(todo, config.search.batch_size, until_total=total,
                       progress=_progress(search, todo, names[0], _units(problem)[0]))
    print(f"optimize worker {os.getpid()}: {stats.trials} trials in {stats.wall_s:.1f} s; study "
          f"{problem.study_name()} now holds {search.completed()} finished trials", file=sys.stderr, flush=True)
    return stats.as_dict()


def execute(config: Config, ctx: StudyContext) -> Result:
    """Seed, search (resuming the storage), re-evaluate the baseline and the proposals."""
    from workbench.optimization.convex_seed import convex_seed

    problem = Problem(config, ctx.study_path)
    search = problem.search(seed=config.seed, options=ctx.options)
    seed_info = None
    if problem.seed_envelope is not None:
        te, c, s = problem.seed_envelope, problem.constraints, config.search.convex_seed
        seed_info = convex_seed(problem.space, te.envelope, problem.excitations[te.excitation],
                                ligament=c.ligament_min or 0.0, rows=c.ligament_rows, l1_weight=s.l1_weight,
                                centre_weight=s.centre_weight, storage=s.storage_term, solver=s.solver)
        if not search.has_origin("convex_seed"):
            search.enqueue(seed_info.point, "convex_seed")
    left = max(0, config.search.trials - search.completed())
    names = problem.evaluator.objective_names
    stats = search.run(left, config.search.batch_size, until_total=config.search.trials,
                       progress=_progress(search, left, names[0], _units(problem)[0]))
    search.sync()
    local = run_local(problem, search, config.search.batch_size)
    search.sync()
    return collect(problem, search, stats, seed_info, ctx.options, local=local)


# --- from the finished search to a Result -------------------------------------------------------
def _pareto(problem: Problem, complete: list, names: list[str]):
    vals = np.array([t.values for t in complete], float)
    feas = np.array([feasible(t) for t in complete])
    par = np.zeros(len(complete), bool)  # non-dominated among the feasible trials
    if feas.any():
        par[feas] = pareto_mask(vals[feas], problem.directions())
    history = pd.DataFrame({"trial": [t.number for t in complete], **{n: vals[:, j] for j, n in enumerate(names)},
                            "feasible": feas, "pareto": par & feas})
    rows = []
    for t, p_, f_ in zip(complete, par, feas):
        if p_ and f_:
            row = {"trial": t.number, "origin": t.user_attrs.get("origin", "sampler")}
            row.update({n: v for n, v in zip(names, t.values)})
            row.update(design_summary(problem.space.design(problem.space.round(t.params))))
            rows.append(row)
    pareto = pd.DataFrame(rows).sort_values(names[0]) if rows else pd.DataFrame(columns=["trial", "origin", *names])
    return history, pareto


def _seed(problem: Problem, seed_info, seed_trial, names):
    from workbench.optimization.convex_seed import seed_summary

    if seed_info is None:
        return None, None
    seed_fine = problem.evaluator.evaluate([problem.space.round(seed_info.point)],
                                           excitations=problem.excitations, solver="dynamic")
    has = seed_trial is not None and seed_trial.values
    table = pd.DataFrame([{**seed_summary(seed_info),
                           **{f"{n} (search)": (seed_trial.values[j] if has else np.nan) for j, n in enumerate(names)},
                           **{f"{n} (dynamic, full)": seed_fine.objectives[0, j] for j, n in enumerate(names)},
                           "feasible (full)": bool(seed_fine.feasible[0])}])
    sc = seed_info.schedule
    xs = np.linspace(sc.x.min(), sc.x.max(), 600)
    fit = seed_info.fit
    curves = SeedCurves(
        x_m=sc.x, needed_m2=sc.inlet_area, allowed_min_m2=sc.inlet_area_min, allowed_max_m2=sc.inlet_area_max,
        fit_x_m=xs, fitted_m2=((xs[:, None] < fit.candidates[None, :]) * fit.areas[None, :]).sum(axis=1),
        rounded_m2=((xs[:, None] < seed_info.positions[None, :])
                    * (np.pi / 4 * seed_info.diameters**2)[None, :]).sum(axis=1),
        d0_m=float(sc.d0), solver=fit.solver, status=fit.status)
    return table, curves


PROPOSAL_DETAILS = ("envelope_margin", "max_pressure_Pa", "shim_stress_Pa", "ligament_m")


def _proposal_table(problem, base_out, fine, labels, trials, designs, names, yields) -> pd.DataFrame:
    """Baseline and proposals at full resolution. The yield is the sign-off's (percent, interval,
    copies); an objective ``yield`` is the search's estimate of the drawing (the search's copies
    and resolution), in its own labelled column, in percent."""
    spec = problem.config.tolerances
    stated = None if yields is None else yields[yields["halved"] == ""].set_index("design")

    def columns(outc, i, label):
        row = {}
        for j, n in enumerate(names):
            if n == "yield":
                row[f"search yield estimate [%] ({spec.samples} copies, search resolution)"] = \
                    100.0 * outc.objectives[i, j]
            else:
                row[n] = outc.objectives[i, j]
        if stated is not None and label in stated.index:
            r = stated.loc[label]
            row.update({"yield [%]": 100.0 * r["yield"], "yield low [%]": 100.0 * r["yield_low"],
                        "yield high [%]": 100.0 * r["yield_high"], "yield copies": int(r["samples"])})
        row["feasible"] = bool(outc.feasible[i])
        row.update({k: outc.details[k].iloc[i] for k in outc.details if k in PROPOSAL_DETAILS})
        return row

    rows = [{"design": "baseline", **columns(base_out, 0, "baseline"), **design_summary(problem.baseline)}]
    for k, (lab, t, d) in enumerate(zip(labels, trials, designs)):
        rows.append({"design": f"{lab} (trial {t.number})", **columns(fine, k, lab), **design_summary(d)})
    return pd.DataFrame(rows)


def _rows(outc, first: int):
    """The rows ``first:`` of a BatchOutcome (the proposals after the baseline)."""
    import dataclasses

    return dataclasses.replace(outc, objectives=outc.objectives[first:], constraints=outc.constraints[first:],
                               ok=outc.ok[first:], details=outc.details.iloc[first:].reset_index(drop=True))


def _robust_table(problem, outcomes) -> pd.DataFrame:
    ev = problem.evaluator
    m = len(ev.conditions)
    rows = []
    for label, outc, i in outcomes:
        for j, cond in enumerate(ev.conditions):
            r = {"design": label, "condition": condition_label(cond)}
            for e in problem.envelopes:
                col = f"violation:{e.name}" + (f"|c{j}" if m > 1 else "")
                if col in outc.details:
                    r[f"violation {e.name} [N]"] = outc.details[col].iloc[i]
            for ex in ev.used_excitations():
                col = f"peak_extension_force@{ex}" + (f"|c{j}" if m > 1 else "")
                if col in outc.details:
                    r[f"peak extension force {ex} [kN]"] = outc.details[col].iloc[i] / 1e3
            rows.append(r)
    return pd.DataFrame(rows)


def _loops(problem, batch, labels) -> dict[str, list[Loop]]:
    """The last-cycle F-x loops of baseline and proposals at each excitation the search uses (one
    vectorised dynamic simulation of the whole batch per excitation)."""
    from workbench.damper import simulate

    out = {}
    for exname in problem.evaluator.used_excitations():
        exc = problem.excitations[exname]
        last = exc.last_cycle()
        res = simulate(batch, exc, "dynamic")
        out[exname] = [Loop(lab, exc.x[last], res.force[k, last], exc.v[last]) for k, lab in enumerate(labels)]
    return out


LOWERING_COLUMNS = ["design", "lowering_time_s", "clear_time_s", "touchdown_velocity_m_s", "peak_deceleration_m_s2",
                    "touchdown_deceleration_m_s2", "converged"]


def _lowering(problem, batch, labels) -> pd.DataFrame | None:
    """Pantograph lowering of baseline and proposals (one batch) and of the paper's linear damper."""
    if not problem.config.pantograph.compare:
        return None
    from workbench.damper import linear_damper
    from workbench.pantograph import lowering_metrics

    options = problem.pantograph_options
    low = lowering_metrics(batch, **options).reset_index(drop=True)
    lin_damper = linear_damper()
    lin = lowering_metrics(lin_damper, **options).reset_index(drop=True)
    low.insert(0, "design", labels)
    lin.insert(0, "design", [f"linear {float(lin_damper.C[0]) / 1e3:g} kN s/m"])
    low = pd.concat([low, lin], ignore_index=True)
    return low[[c for c in LOWERING_COLUMNS if c in low.columns]]


RAISING_COLUMNS = ["design", "time_to_contact_s", "contact_speed_m_s", "impact_force_N", "settle_time_s",
                   "converged"]


def _raising(problem, batch, labels) -> pd.DataFrame | None:
    """Pantograph raising of baseline and proposals (one batch): contact time and impact force."""
    if not problem.config.pantograph.compare:
        return None
    from workbench.pantograph import raising_metrics

    up = raising_metrics(batch, **problem.pantograph_options).reset_index(drop=True)
    up.insert(0, "design", labels)
    return up[[c for c in RAISING_COLUMNS if c in up.columns]]


def _yields(problem: Problem, batch, labels) -> tuple[pd.DataFrame | None, pd.DataFrame | None]:
    """Manufacturing-tolerance yield of baseline and proposals (``proposal_samples`` copies each,
    doubled while the interval contains the sign-off target, up to ``max_proposal_samples``;
    every robust condition) at the proposals' full resolution (dynamic solver, excitations as
    given), and of each proposal with one tolerance halved (tolerance allocation). Columns:
    design, halved ("" = as stated), samples, passed, yield, yield_low, yield_high (Wilson interval
    at ``conf_level``), decision (as stated: signed, not signed, undecided at the cap). Second
    table: the stated yield at both resolutions (the same copies):
    design, samples, yield_full, yield_search, difference (full - search) [1]."""
    import copy

    from workbench.optimization import expand_conditions, yield_estimate

    spec = problem.config.tolerances
    if spec is None:
        return None, None
    ev = problem.evaluator
    M = spec.proposal_samples
    full = {"excitations": problem.excitations, "solver": "dynamic"}
    expanded = expand_conditions(batch, ev.conditions)
    runs = [("", ev, expanded, labels, full), ("search", ev, expanded, labels, {})]
    if len(labels) > 1:
        props = expand_conditions(batch[np.arange(1, len(labels))], ev.conditions)
        for name in spec.parameters:
            halved = copy.copy(ev)
            halved.yield_settings = problem.yield_settings(problem.tolerances_halved(name))
            runs.append((name, halved, props, labels[1:], full))
    rows, search = [], {}
    seq = sequential_signoff(problem, batch)  # the stated yield: copies doubled until decided, or the cap
    for k, lab in enumerate(labels):
        rows.append({"design": lab, "halved": "", "samples": int(seq["samples"][k]), "passed": int(seq["passed"][k]),
                     "yield": seq["yield"][k], "yield_low": seq["yield_low"][k], "yield_high": seq["yield_high"][k],
                     "decision": seq["decision"][k]})
    for name, evaluator, designs, labs, where in runs[1:]:
        # the stated yield counts every limit on every copy, pantograph limits included (a lowering
        # per copy and condition); the search's estimate and the halved-tolerance yields judge the
        # copies on the damper's criteria, as the search does (the drawing meets the pantograph limits)
        _, passed = evaluator.yield_of(designs, len(labs), samples=M, system_limits=name == "", **where)
        y, lo, hi = yield_estimate(passed, spec.conf_level)
        if name == "search":
            search = dict(zip(labs, y))
            continue
        for k, lab in enumerate(labs):
            rows.append({"design": lab, "halved": name, "samples": M, "passed": int(passed[k].sum()),
                         "yield": y[k], "yield_low": lo[k], "yield_high": hi[k], "decision": ""})
    table = pd.DataFrame(rows)
    stated = table[table["halved"] == ""]
    # the two resolutions compared on the first proposal_samples copies (the sign-off may have used more)
    res = pd.DataFrame({"design": stated["design"], "samples": M, "yield_full": seq["first_yield"],
                        "yield_search": [search[d] for d in stated["design"]]})
    res["difference"] = res["yield_full"] - res["yield_search"]
    return table, res.reset_index(drop=True)


SOBOL_BASE_SAMPLES = 64  # Saltelli base samples N of the tolerance Sobol' indices (N (d + 2) copies)


def _tolerance_sobol(problem: Problem, designs, labels) -> pd.DataFrame | None:
    """First-order and total Sobol' indices of each proposal's envelope violation (root-sum-square
    over the envelopes, worst robust condition [N]) over its manufacturing tolerances (the
    sensitivity machinery: Saltelli design, SALib analysis), summed per kind of tolerance (every
    hole and shim is its own input). One evaluation of all proposals' copies."""
    spec = problem.config.tolerances
    if spec is None or not designs:
        return None
    from workbench.optimization import expand_conditions, stack_designs
    from workbench.sensitivity.methods import analyze_sobol, sobol_samples

    ev, ts = problem.evaluator, problem.tolerances
    m = len(ev.conditions)
    batch = stack_designs(designs)
    names = ts.names(batch)
    u, _ = sobol_samples(names, ts.distributions_per_dimension(batch), SOBOL_BASE_SAMPLES, seed=spec.seed)
    copies = ts.apply(batch, u)                                   # (i * rows + r)
    # the sign-off's resolution; only the envelope violation is analysed: no pantograph run
    out = ev.evaluate_designs(expand_conditions(copies, ev.conditions), len(copies), with_yield=False,
                              pantograph_limits=False, excitations=problem.excitations, solver="dynamic")
    cols = [[f"violation:{e.name}" + (f"|c{j}" if m > 1 else "") for e in problem.envelopes] for j in range(m)]
    rss = np.stack([np.sqrt(sum(out.details[c].to_numpy() ** 2 for c in cj)) for cj in cols], axis=1)
    viol = rss.max(axis=1).reshape(len(designs), len(u))
    rows = []
    tol = problem.config.proposals.violation_tolerance_N
    for k, lab in enumerate(labels):
        idx, _, _, _, notes = analyze_sobol(pd.DataFrame({"violation": viol[k]}), names, convergence=False,
                                            seed=spec.seed + 1)
        if idx.empty:
            continue
        idx["tolerance"] = [n if n in ts.distributions else n.rsplit("_", 1)[0] for n in idx["parameter"]]
        for name, g in idx.groupby("tolerance", sort=False):
            rows.append({"design": lab, "tolerance": name, "inputs": len(g), "S1_sum": float(g["S1"].sum()),
                         "ST_sum": float(g["ST"].sum()), "ST_max": float(g["ST"].max()),
                         "violation_mean_N": float(viol[k].mean()), "base_samples": SOBOL_BASE_SAMPLES,
                         "samples": int(viol.shape[1]), "samples_outside": int((viol[k] > tol).sum()),
                         "note": "; ".join(n.split(": ", 1)[-1].replace("; increase N", f" at {SOBOL_BASE_SAMPLES} "
                                                                       "base samples") for n in notes)})
    return pd.DataFrame(rows)


def _grid_note(problem: Problem, name: str) -> str:
    var = problem.space.variables.get(name)
    if var is None:
        return ""
    v = var.values
    if v.choices:
        return f"from the stock {', '.join(f'{c * 1e3:g}' for c in v.choices)} mm"
    if v.step:
        return f"rounded to the {v.step * 1e3:g} mm grid"
    return ""


def _design_files(problem: Problem, designs, labels, trials) -> dict[str, dict]:
    name = problem.config.name or problem.path.stem
    notes = {"d0": _grid_note(problem, "d0"),
             "inlet_positions": _grid_note(problem, "inlet_gap") or _grid_note(problem, "inlet_first"),
             "inlet_diameters": _grid_note(problem, "inlet_diameter"),
             "shim_thicknesses": _grid_note(problem, "shim_thickness")}
    out = {}
    for d, lab, tn in zip(designs, labels, trials):
        origin = f"proposal {lab} of study {name}, trial {tn}"
        out[lab] = parameter_file(d, problem.baseline, name=f"{name} {lab}", origin=origin, notes=notes)
    return out


def _overrides(problem: Problem) -> dict[str, tuple[float, float, str]]:
    """Scalar overrides of the design section, {name: (value, base value, unit)} (m shown in mm)."""
    spec = problem.config.design
    if not spec.overrides:
        return {}
    base = spec.model_copy(update={"overrides": {}}).build(problem.path)
    out = {}
    for k, v in spec.overrides.items():
        if isinstance(v, list) or k not in base.params:
            continue
        unit = base.info[k].unit if k in base.info else ""
        scale, unit = (1e3, "mm") if unit == "m" else (1.0, unit)
        out[k] = (float(v) * scale, float(base.params[k][0]) * scale, unit)
    return out


def collect(problem: Problem, search, stats, seed_info, options: dict | None = None, local: dict | None = None
            ) -> Result:
    """The Result of a finished search (re-evaluates baseline and proposals at full sampling)."""
    from optuna.trial import TrialState

    cfg = problem.config
    ev = problem.evaluator
    names = ev.objective_names
    trials = search.persistent.get_trials(deepcopy=False)
    finished = [t for t in trials if t.state in (TrialState.COMPLETE, TrialState.FAIL)]
    complete = [t for t in finished if t.state == TrialState.COMPLETE]
    if not complete:
        raise InputError("the search finished no trial: nothing to propose")
    sel = choose(problem, complete)
    history, pareto = _pareto(problem, complete, names)
    seed_trial = next((t for t in finished if t.user_attrs.get("origin") == "convex_seed"), None)
    seed_table, seed_curves = _seed(problem, seed_info, seed_trial, names)
    designs = [] if sel is None else sel.designs
    ptrials = [] if sel is None else sel.trials
    labels = [f"P{k + 1}" for k in range(len(designs))]
    batch = stack_designs([problem.baseline, *designs])
    fine = full_outcome(problem, batch, len(labels) + 1)  # baseline first: one batch for all
    loops = _loops(problem, batch, [f"baseline {problem.baseline.name}", *labels])
    lowering = _lowering(problem, batch, ["baseline", *labels])
    raising = _raising(problem, batch, ["baseline", *labels])
    yields, yield_resolutions = _yields(problem, batch, ["baseline", *labels])
    tolerance_sobol = _tolerance_sobol(problem, designs, labels)
    prop_obj = fine.objectives[1:].reshape(len(labels), len(names))
    outcomes = [("baseline", fine, 0)] + [(lab, fine, k + 1) for k, lab in enumerate(labels)]
    criteria = criteria_table(problem, outcomes, lowering, condition_label, raising=raising, yields=yields)
    finer = problem.config.excitations
    fine2_spc = {k: RESOLUTION_CHECK * v.samples_per_cycle for k, v in finer.items()}
    fine2 = full_outcome(problem, batch, len(labels) + 1, refine=RESOLUTION_CHECK)
    criteria = significance(criteria, criteria_table(problem, [(lab, fine2, i) for lab, _, i in outcomes], None,
                                                     condition_label), yields, labels)
    imp, how = (None, "")
    if cfg.proposals.importance.enabled and len(complete) >= 10:
        imp, how = _importances(search, complete, cfg.proposals.importance, cfg.seed)
    trial_numbers = [t.number for t in ptrials]
    return Result(
        config=cfg, study_path=problem.path, study_name=problem.study_name(),
        storage=problem.storage_location(options), baseline_name=problem.baseline.name,
        design_overrides=_overrides(problem), objective_names=names, objective_units=_units(problem),
        directions=problem.directions(), constraint_names=ev.constraint_names,
        constraint_tolerance=CONSTRAINT_TOLERANCE, conditions=ev.conditions, envelopes=problem.envelopes,
        excitation_labels={k: v.label for k, v in problem.excitations.items()}, stats=stats.as_dict(),
        n_finished=len(finished), n_complete=len(complete), n_feasible=int(history["feasible"].sum()),
        trials=trials_frame(finished, names), history=history, pareto=pareto, seed=seed_table,
        seed_curves=seed_curves, seed_trial=None if seed_trial is None else seed_trial.number,
        seed_trial_values=tuple(seed_trial.values) if seed_trial is not None and seed_trial.values else None,
        baseline=problem.baseline, baseline_objectives=fine.objectives[0],
        baseline_feasible=bool(fine.feasible[0]),
        proposals=_proposal_table(problem, fine, _rows(fine, 1), labels, ptrials, designs, names, yields),
        proposal_labels=labels, proposal_trials=trial_numbers, proposal_designs=designs,
        proposal_objectives=prop_obj, robust_set=_robust_table(problem, outcomes), loops=loops,
        lowering=lowering, raising=raising, yields=yields, tolerance_sobol=tolerance_sobol, criteria=criteria, importances=imp, importance_how=how,
        design_files=_design_files(problem, designs, labels, trial_numbers) if cfg.proposals.design_files else {},
        working_point_x_m=problem.working_point_x, yield_resolutions=yield_resolutions,
        simplified=[] if sel is None else sel.simplified, families=pd.DataFrame([] if sel is None else sel.families),
        n_families=0 if sel is None else sel.n_families, check_samples=None if sel is None else sel.check_samples,
        signoff_samples_per_cycle={k: v.samples_per_cycle for k, v in finer.items()},
        search_samples_per_cycle=cfg.search.samples_per_cycle, resolution_check_samples_per_cycle=fine2_spc,
        pressure_rating=problem.pressure_rating,
        search_x_step_m=max(float(np.max(np.abs(np.diff(e.x)))) for e in problem.search_excitations.values()),
        signoff_x_step_m=max(float(np.max(np.abs(np.diff(e.x)))) for e in problem.excitations.values()),
        baseline_bounds=dict(problem.baseline_bounds), proposals_nearest=int(history["feasible"].sum()) == 0,
        local_stage=local, stop_reason=STOP_BUDGET if local is None else local["stop"],
        binding_parameters=binding_parameters(problem.space, problem.space.round(ptrials[0].params)) if ptrials else [])


def _importances(search, complete, spec: ImportanceSpec, seed: int):
    """Parameter importances for the first objective on the last ``max_trials`` complete trials
    (a capped copy of the study: fANOVA cost grows with the trials); returns (table, how)."""
    import optuna

    sub = [t for t in complete if t.values is not None][-spec.max_trials:]
    if len(sub) < 10:
        return None, ""
    study = optuna.create_study(directions=search.directions)
    study.add_trials(sub)
    how = spec.evaluator
    try:
        if how == "fanova":
            evaluator = optuna.importance.FanovaImportanceEvaluator(n_trees=32, seed=seed)
        elif how == "mean_decrease_impurity":
            evaluator = optuna.importance.MeanDecreaseImpurityImportanceEvaluator(n_trees=32, seed=seed)
        else:
            evaluator = optuna.importance.PedAnovaImportanceEvaluator()
    except ImportError:  # fANOVA and MDI need scikit-learn
        how = f"ped_anova (scikit-learn for {spec.evaluator} is not installed)"
        evaluator = optuna.importance.PedAnovaImportanceEvaluator()
    try:
        with warnings.catch_warnings():  # PED-ANOVA warns that it ranks for low targets: ours are minimised
            warnings.simplefilter("ignore", UserWarning)
            sign = 1.0 if search.directions[0] == "minimize" else -1.0
            imp = optuna.importance.get_param_importances(study, evaluator=evaluator,
                                                          target=lambda t: sign * t.values[0])
    except (RuntimeError, ValueError) as exc:  # e.g. a constant objective
        return pd.DataFrame({"parameter": [f"(not computed: {exc})"], "importance": [math.nan]}), how
    return (pd.DataFrame({"parameter": list(imp), "importance": list(imp.values())}),
            f"{how}, last {len(sub)} trials")



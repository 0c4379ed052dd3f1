"""Study kind ``optimize``: a redesign search over orifice layouts and shim stacks with optuna.

The study file names the design variables (ranges on standard drill/shim grids, or choices), the
target F-x envelopes (a table in the file or a CSV), the objectives (envelope violation, loop
metrics, pantograph lowering/raising figures, each optionally robust over a set of oil
temperatures and entrained-air ratios), the constraints and the search settings. ``run`` seeds
the search with the convex start, runs it in batches (one vectorised simulation per batch) on a
journal-file optuna storage, and writes the proposals; ``worker`` joins the same storage
(``workbench worker <study.yaml> --trials N``).
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from pathlib import Path
from typing import Literal

import numpy as np
import pandas as pd
from pydantic import Field, model_validator

from workbench.damper import make_batch, metrics, simulate
from workbench.errors import InputError, StudyFileError
from workbench.studies.base import StudyConfig, StudyContext, StudyModel
from workbench.studies.common import DesignSpec, SinusoidSpec, check_stroke


# --- study-file schema ------------------------------------------------------------------------
class VariableSpec(StudyModel):
    """Values of one design variable [SI units]: ``low``/``high`` (with ``step`` for a grid such as
    0.05 mm drills), or ``choices`` (e.g. shim stock); ``each``: one value per hole or shim."""

    low: float | None = None
    high: float | None = None
    step: float | None = Field(default=None, gt=0)
    choices: list[float] | None = Field(default=None, min_length=1)
    each: bool = False

    @model_validator(mode="after")
    def _shape(self):
        if self.choices is None and (self.low is None or self.high is None):
            raise ValueError("give low and high (optionally step), or choices")
        if self.choices is not None and (self.low is not None or self.high is not None or self.step is not None):
            raise ValueError("give either choices or low/high/step, not both")
        if self.low is not None and self.high is not None and self.low > self.high:
            raise ValueError(f"`low <= high` must hold, but got (low={self.low!r}, high={self.high!r})")
        return self


class EnvelopeTable(StudyModel):
    x_m: list[float] = Field(min_length=2)
    lower_N: list[float] = Field(min_length=2)
    upper_N: list[float] = Field(min_length=2)


class EnvelopeSpec(StudyModel):
    """A target envelope: force bounds against displacement on one branch at one excitation, as a
    ``table`` or a ``csv`` file (columns ``x_m, lower_N, upper_N``; with an ``envelope`` column the
    rows of this envelope's name are used)."""

    name: str
    excitation: str
    branch: Literal["extension", "compression"] = "extension"
    table: EnvelopeTable | None = None
    csv: str | None = None

    @model_validator(mode="after")
    def _one_source(self):
        if (self.table is None) == (self.csv is None):
            raise ValueError("give exactly one of table or csv")
        return self


class ObjectiveSpec(StudyModel):
    output: str
    direction: Literal["minimize", "maximize"] = "minimize"
    excitation: str | None = None
    envelopes: list[str] = Field(default_factory=list)
    robust: Literal["nominal", "worst", "mean", "quantile"] = "nominal"
    quantile: float = Field(default=0.9, gt=0, lt=1)
    name: str | None = None


class LimitSpec(StudyModel):
    output: str
    excitation: str | None = None
    max: float | None = None
    min: float | None = None


class ConstraintSpec(StudyModel):
    ligament_min_m: float | None = Field(default=0.5e-3, ge=0)
    ligament_rows: int = Field(default=2, ge=1, le=12)
    stroke_clearance_m: float | None = 0.0
    max_chamber_pressure_Pa: float | None = Field(default=None, gt=0)
    shim_stress_allowable_Pa: float | None = Field(default=None, gt=0)
    limits: list[LimitSpec] = Field(default_factory=list)


class RobustSpec(StudyModel):
    """The robust set: parameter overrides per condition; the first is the nominal condition."""

    conditions: list[dict[str, float]] = Field(default_factory=lambda: [{}], min_length=1)


class SeedSpec(StudyModel):
    enabled: bool = True
    envelope: str | None = None
    l1_weight: float = Field(default=1e-3, ge=0)
    centre_weight: float = Field(default=0.1, ge=0)
    storage_term: bool = True
    solver: Literal["CLARABEL", "SCS", "OSQP"] = "CLARABEL"


class SearchSpec(StudyModel):
    sampler: Literal["auto", "tpe", "nsga2", "gp", "random"] = "auto"
    trials: int = Field(default=500, ge=1)
    batch_size: int = Field(default=50, ge=1, le=5000)
    population_size: int = Field(default=50, ge=2)
    n_startup_trials: int | None = Field(default=None, ge=1)
    solver: Literal["dynamic", "quasi_static"] = "dynamic"
    samples_per_cycle: int = Field(default=250, ge=50, le=200000)
    cycles: int = Field(default=1, ge=1, le=50)
    storage: str | None = None
    study_name: str | None = None
    convex_seed: SeedSpec = Field(default_factory=SeedSpec)


class ImportanceSpec(StudyModel):
    enabled: bool = True
    max_trials: int = Field(default=800, ge=10)
    evaluator: Literal["fanova", "ped_anova", "mean_decrease_impurity"] = "ped_anova"


class ProposalSpec(StudyModel):
    count: int = Field(default=3, ge=1, le=20)
    candidates: int = Field(default=12, ge=1, le=200)
    violation_tolerance_N: float = Field(default=1.0, ge=0)
    importance: ImportanceSpec = Field(default_factory=ImportanceSpec)


class PantographSpec(StudyModel):
    options: dict[str, float | int | bool | dict] = Field(default_factory=dict)
    compare: bool = True


class Config(StudyConfig):
    kind: str = "optimize"
    design: DesignSpec = Field(default_factory=DesignSpec)
    variables: dict[str, VariableSpec] = Field(min_length=1)
    excitations: dict[str, SinusoidSpec] = Field(min_length=1)
    envelopes: list[EnvelopeSpec] = Field(default_factory=list)
    robust: RobustSpec = Field(default_factory=RobustSpec)
    objectives: list[ObjectiveSpec] = Field(min_length=1)
    constraints: ConstraintSpec = Field(default_factory=ConstraintSpec)
    search: SearchSpec = Field(default_factory=SearchSpec)
    proposals: ProposalSpec = Field(default_factory=ProposalSpec)
    pantograph: PantographSpec = Field(default_factory=PantographSpec)


# --- building the problem ---------------------------------------------------------------------
class Problem:
    """Everything the search needs, built from a validated config (errors name file and key)."""

    def __init__(self, config: Config, study_path: Path):
        from workbench.optimization import (
            Constraints,
            DesignSpace,
            Evaluator,
            Objective,
            OutputLimit,
            TargetEnvelope,
            Values,
            Variable,
        )

        self.config = config
        self.path = Path(study_path)
        path = self.path
        self.baseline = config.design.build(path)
        variables = []
        for name, spec in config.variables.items():
            integer = name in ("inlet_count", "shim_count")
            try:
                if spec.choices is not None:
                    vals = Values(choices=tuple(spec.choices))
                else:
                    vals = Values(low=spec.low, high=spec.high, step=spec.step, integer=integer)
                variables.append(Variable(name, vals, each=spec.each))
            except InputError as exc:
                raise StudyFileError(path, f"variables.{name}", spec.model_dump(exclude_none=True), str(exc)) from None
        try:
            self.space = DesignSpace(self.baseline, variables)
        except InputError as exc:
            raise StudyFileError(path, "variables", sorted(config.variables), str(exc)) from None
        self.excitations = {}      # as given: for re-evaluating proposals (dynamic solver)
        self.search_excitations = {}
        for name, ex in config.excitations.items():
            full = ex.build()
            check_stroke(self.baseline, full, path, f"excitations.{name}.amplitude_m")
            self.excitations[name] = full
            coarse = ex.model_copy(update={"samples_per_cycle": config.search.samples_per_cycle,
                                           "cycles": config.search.cycles})
            self.search_excitations[name] = coarse.build()
        self.envelopes = []
        for k, spec in enumerate(config.envelopes):
            key = f"envelopes[{k}]"
            if spec.excitation not in self.excitations:
                raise StudyFileError(path, f"{key}.excitation", spec.excitation,
                                     f"unknown excitation; one of {sorted(self.excitations)}")
            env = _envelope(spec, path, key)
            self.envelopes.append(TargetEnvelope(spec.name, spec.excitation, env))
        names = [e.name for e in self.envelopes]
        if len(set(names)) != len(names):
            raise StudyFileError(path, "envelopes", names, "envelope names must be distinct")
        self.objectives = []
        for k, o in enumerate(config.objectives):
            try:
                self.objectives.append(Objective(o.output, o.direction, o.excitation, tuple(o.envelopes), o.robust,
                                                 o.quantile, o.name))
            except InputError as exc:
                raise StudyFileError(path, f"objectives[{k}]", o.model_dump(exclude_none=True), str(exc)) from None
        c = config.constraints
        try:
            limits = tuple(OutputLimit(lim.output, lim.excitation, lim.max, lim.min) for lim in c.limits)
        except InputError as exc:
            raise StudyFileError(path, "constraints.limits", [lim.model_dump() for lim in c.limits], str(exc)) from None
        self.constraints = Constraints(c.ligament_min_m, c.ligament_rows, c.stroke_clearance_m,
                                       c.max_chamber_pressure_Pa, c.shim_stress_allowable_Pa, limits)
        try:
            self.evaluator = Evaluator(self.space, self.objectives, self.constraints,
                                       excitations=self.search_excitations, envelopes=self.envelopes,
                                       conditions=config.robust.conditions, solver=config.search.solver,
                                       pantograph_options=config.pantograph.options)
        except InputError as exc:
            raise StudyFileError(path, "objectives", [o.output for o in config.objectives], str(exc)) from None
        seed = config.search.convex_seed
        if seed.enabled:
            ext = [e for e in self.envelopes if e.envelope.branch == "extension"]
            if seed.envelope is not None:
                ext = [e for e in self.envelopes if e.name == seed.envelope]
                if not ext or ext[0].envelope.branch != "extension":
                    raise StudyFileError(path, "search.convex_seed.envelope", seed.envelope,
                                         "must name an extension envelope of this study")
            self.seed_envelope = ext[0] if ext else None
        else:
            self.seed_envelope = None

    # ------------------------------------------------------------------------------------------
    def fingerprint(self) -> str:
        """Hash of what defines the search problem (a changed problem is a new optuna study)."""
        c = self.config
        keep = {k: c.model_dump()[k] for k in ("design", "variables", "excitations", "envelopes", "robust",
                                               "objectives", "constraints")}
        keep["search"] = {k: getattr(c.search, k) for k in ("solver", "samples_per_cycle", "cycles")}
        keep["envelope_data"] = [[e.envelope.x.tolist(), e.envelope.lower.tolist(), e.envelope.upper.tolist()]
                                 for e in self.envelopes]
        return hashlib.sha256(json.dumps(keep, sort_keys=True, default=str).encode()).hexdigest()[:10]

    def study_name(self) -> str:
        return self.config.search.study_name or f"{self.config.name or self.path.stem}-{self.fingerprint()}"

    def storage_location(self, options: dict | None = None) -> str:
        """The storage: ``search.storage`` (a journal-file path or a storage URL), else the
        ``storage`` CLI option, else ``runs/<study name>.journal`` under the working directory."""
        text = self.config.search.storage or (options or {}).get("storage")
        if text is None:
            return str(Path("runs") / f"{self.config.name or self.path.stem}.journal")
        return str(text)

    def directions(self) -> list[str]:
        return [o.direction for o in self.objectives]

    def outcome(self, points):
        """Evaluate points for the search (coarse excitations, search solver)."""
        from workbench.optimization.search import Outcome

        res = self.evaluator.evaluate(points)
        attrs = res.details.to_dict(orient="records")
        return Outcome(res.objectives, res.constraints, res.constraint_names, attrs)

    def search(self, *, seed: int, options: dict | None = None):
        from workbench.optimization.search import BatchSearch, create_sampler

        s = self.config.search
        sampler = create_sampler(s.sampler, seed=seed, n_objectives=len(self.objectives),
                                 population_size=s.population_size, n_startup_trials=s.n_startup_trials)
        return BatchSearch(storage=self.storage_location(options), study_name=self.study_name(),
                           directions=self.directions(), metric_names=self.evaluator.objective_names,
                           sampler=sampler, suggest=self.space.suggest, evaluate=self.outcome,
                           study_attrs={"workbench_study": str(self.path), "constraints": self.evaluator.constraint_names})

    def expand(self, designs):
        """A batch of n designs repeated over the robust conditions (point-major)."""
        conds = self.evaluator.conditions
        m = len(conds)
        idx = np.repeat(np.arange(len(designs)), m)
        rep = designs[idx]
        over = {}
        for name in sorted({k for c in conds for k in c}):
            nominal = designs.value(name)
            over[name] = np.array([c.get(name, nominal[i // m]) for i, c in zip(idx, conds * len(designs))])
        return make_batch(rep, over) if over else rep


def _envelope(spec: EnvelopeSpec, path: Path, key: str) -> metrics.Envelope:
    if spec.table is not None:
        x, lo, up = spec.table.x_m, spec.table.lower_N, spec.table.upper_N
        where = f"{key}.table"
    else:
        csv = Path(spec.csv)
        csv = csv if csv.is_absolute() else path.parent / csv
        where = f"{key}.csv"
        if not csv.exists():
            raise StudyFileError(path, where, spec.csv, "envelope CSV file not found")
        df = pd.read_csv(csv, comment="#")
        need = {"x_m", "lower_N", "upper_N"}
        if not need <= set(df.columns):
            raise StudyFileError(path, where, sorted(df.columns), f"the CSV needs columns {sorted(need)}")
        if "envelope" in df.columns:
            df = df[df["envelope"] == spec.name]
            if df.empty:
                raise StudyFileError(path, where, spec.name, "no rows of this envelope in the CSV's 'envelope' column")
        x, lo, up = df["x_m"].to_numpy(float), df["lower_N"].to_numpy(float), df["upper_N"].to_numpy(float)
    try:
        return metrics.Envelope(np.asarray(x, float), np.asarray(lo, float), np.asarray(up, float), spec.branch)
    except InputError as exc:
        raise StudyFileError(path, where, {"x_m": list(x)[:4]}, str(exc)) from None


def check(config: Config, path) -> None:
    """Everything that can be checked before a run: names, envelopes, the pantograph if needed."""
    Problem(config, Path(path))


# --- running ----------------------------------------------------------------------------------
def worker(config: Config, study_path, n_trials: int | None = None) -> dict:
    """Join the study's storage and run ``n_trials`` trials (default: until the study has
    ``search.trials`` finished trials). Each worker seeds its sampler with ``seed + pid``."""
    problem = Problem(config, Path(study_path))
    search = problem.search(seed=config.seed + os.getpid())
    total = config.search.trials
    todo = n_trials if n_trials is not None else max(0, total - search.completed())
    stats = search.run(todo, config.search.batch_size, until_total=None if n_trials is not None else total)
    return stats.as_dict()


def run(config: Config, context: StudyContext) -> None:
    from workbench.optimization.convex_seed import convex_seed

    problem = Problem(config, context.study_path)
    search = problem.search(seed=config.seed, options=context.options)
    seed_info = None
    if problem.seed_envelope is not None:
        te = problem.seed_envelope
        c = problem.constraints
        seed = convex_seed(problem.space, te.envelope, problem.excitations[te.excitation],
                           ligament=c.ligament_min or 0.0, rows=c.ligament_rows,
                           l1_weight=config.search.convex_seed.l1_weight,
                           centre_weight=config.search.convex_seed.centre_weight,
                           storage=config.search.convex_seed.storage_term, solver=config.search.convex_seed.solver)
        seed_info = seed
        if not search.has_origin("convex_seed"):
            search.enqueue(seed.point, "convex_seed")
    left = max(0, config.search.trials - search.completed())
    stats = search.run(left, config.search.batch_size, until_total=config.search.trials)
    search.sync()
    write_report(problem, search, stats, seed_info, context)


# --- report -----------------------------------------------------------------------------------
def _condition_label(c: dict) -> str:
    return ", ".join(f"{k}={v:g}" for k, v in c.items()) or "nominal"


def _fine_outcome(problem: Problem, designs_expanded, n: int, positions=None):
    """Re-evaluate with the excitations as given (full sampling) and the dynamic solver."""
    return problem.evaluator.evaluate_designs(designs_expanded, n, positions=positions,
                                              excitations=problem.excitations, solver="dynamic")


def write_report(problem: Problem, search, stats, seed_info, context: StudyContext) -> None:
    from optuna.trial import TrialState

    from workbench.optimization.convex_seed import seed_summary
    from workbench.optimization.proposals import change_list, design_summary, pareto_mask, rank_trials, trials_frame
    from workbench.reports import ReportWriter
    from workbench.reports.plotting import pyplot

    plt = pyplot()
    out = ReportWriter(context.out_dir)
    cfg = problem.config
    ev = problem.evaluator
    names = ev.objective_names
    cnames = ev.constraint_names
    trials = search.persistent.get_trials(deepcopy=False)
    finished = [t for t in trials if t.state in (TrialState.COMPLETE, TrialState.FAIL)]
    complete = [t for t in finished if t.state == TrialState.COMPLETE]
    if not complete:
        raise InputError("the search finished no trial: nothing to propose")
    md = [f"# Redesign search: {cfg.name or problem.path.stem}", "", cfg.description or "", ""]

    # baseline (fine re-evaluation over the robust set)
    base_out = _fine_outcome(problem, problem.expand(problem.baseline), 1)

    # candidates: ranked feasible trials; re-evaluate the best few with the full dynamic solver
    ranked = rank_trials(complete, problem.directions(), tolerance=cfg.proposals.violation_tolerance_N)
    chosen = []
    seen = set()
    for t in ranked:
        pt = problem.space.round(t.params)
        key = json.dumps(pt, sort_keys=True)
        if key in seen:
            continue
        seen.add(key)
        chosen.append((t, pt))
        if len(chosen) >= cfg.proposals.candidates:
            break
    fine = None
    if chosen:
        points = [p for _, p in chosen]
        fine = problem.evaluator.evaluate(points, excitations=problem.excitations, solver="dynamic")
    # proposals: candidates that stay feasible after rounding and re-evaluation, ranked by the fine values
    proposals = []
    if fine is not None:
        order = list(range(len(chosen)))
        tol = cfg.proposals.violation_tolerance_N
        def fine_key(i):
            v = fine.objectives[i] * np.array([1 if d == "minimize" else -1 for d in problem.directions()])
            first = 0.0 if (names[0].startswith("envelope_violation") and v[0] <= tol) else v[0]
            return (not fine.feasible[i], first, *v[1:], -float(fine.details["envelope_margin"].iloc[i])
                    if "envelope_margin" in fine.details else 0.0)
        order.sort(key=fine_key)
        proposals = [(chosen[i][0], chosen[i][1], i) for i in order[:cfg.proposals.count]]

    # --- tables
    tf = trials_frame(finished, names)
    out.table("trials", tf, markdown=False)
    feas = np.array([all(v <= 0 for v in t.constraints.values()) for t in complete])
    par = np.zeros(len(complete), bool)  # non-dominated among the feasible trials
    if feas.any():
        par[feas] = pareto_mask(np.array([t.values for t in complete], float)[feas], problem.directions())
    pareto_rows = []
    for t, p_, f_ in zip(complete, par, feas):
        if p_ and f_:
            row = {"trial": t.number, "origin": t.user_attrs.get("origin", "sampler")}
            row.update({n: v for n, v in zip(names, t.values)})
            row.update(design_summary(problem.space.design(problem.space.round(t.params))))
            pareto_rows.append(row)
    pareto_df = (pd.DataFrame(pareto_rows).sort_values(names[0]) if pareto_rows
                 else pd.DataFrame(columns=["trial", "origin", *names]))
    md += ["## Search", "",
           f"- optuna study `{problem.study_name()}` in `{problem.storage_location(context.options)}` "
           f"(open it with `optuna-dashboard {problem.storage_location(context.options)}`); "
           f"{len(finished)} finished trials ({len(complete)} complete, {len(finished) - len(complete)} failed), "
           f"{int(feas.sum())} feasible.",
           f"- sampler: {_sampler_label(cfg, len(names))}, seed {cfg.seed}; batches of {cfg.search.batch_size} "
           f"trials, each one vectorised simulation of {cfg.search.batch_size} × {len(ev.conditions)} designs "
           f"(robust set) per excitation.",
           f"- search solver: {cfg.search.solver}, {cfg.search.samples_per_cycle} samples per cycle, "
           f"{cfg.search.cycles} cycle(s); proposals re-evaluated with the dynamic solver at the excitations as given.",
           f"- time this run: {stats.wall_s:.1f} s for {stats.trials} trials: sampler {stats.sampler_s:.1f} s "
           f"({100 * stats.shares()['sampler']:.0f} %), evaluation {stats.evaluation_s:.1f} s "
           f"({100 * stats.shares()['evaluation']:.0f} %), storage {stats.storage_s:.1f} s.",
           "- constraints (optuna 5 `Trial.set_constraint`, feasible when <= 0, relative excess over the limit): "
           + ", ".join(f"`{c}`" for c in cnames), ""]
    out.table("search_stats", pd.DataFrame([stats.as_dict()]))

    # --- convex seed
    seed_trial = next((t for t in finished if t.user_attrs.get("origin") == "convex_seed"), None)
    seed_fine = None
    if seed_info is not None:
        seed_fine = problem.evaluator.evaluate([problem.space.round(seed_info.point)],
                                               excitations=problem.excitations, solver="dynamic")
        md += ["## Convex seed", "",
               "From the extension envelope the quasi-static inversion gives the inlet open area the target "
               "needs (centre line) and the band it allows; a sparse set of holes on a 0.2 mm grid of candidate "
               "positions is fitted to it by a convex QP (cvxpy, "
               f"`cp.{seed_info.fit.solver}`, status {seed_info.fit.status}), d0 chosen by a scan over the drill "
               "sizes, then rounded to drill sizes with the ligament enforced, and enqueued as the first trial "
               "(`study.enqueue_trial`)." + (" The oil-compressibility storage term of eq. (8) is kept in the "
                                            "inversion." if cfg.search.convex_seed.storage_term else ""), ""]
        s = seed_summary(seed_info)
        seed_tab = pd.DataFrame([{**s, **{f"{n} (search)": (seed_trial.values[j] if seed_trial is not None and
                                                           seed_trial.values else np.nan) for j, n in enumerate(names)},
                                  **{f"{n} (dynamic, full)": seed_fine.objectives[0, j] for j, n in enumerate(names)},
                                  "feasible (full)": bool(seed_fine.feasible[0])}])
        md += [out.table("convex_seed", seed_tab), ""]
        fig, ax = plt.subplots(figsize=(8, 4.5))
        sc = seed_info.schedule
        ax.plot(sc.x * 1e3, sc.inlet_area * 1e6, label="needed (envelope centre line)")
        ax.fill_between(sc.x * 1e3, sc.inlet_area_min * 1e6, np.minimum(sc.inlet_area_max, 10 * sc.inlet_area.max()) * 1e6,
                        alpha=0.2, label="allowed by the envelope")
        xs = np.linspace(sc.x.min(), sc.x.max(), 600)
        fitted = ((xs[:, None] < seed_info.fit.candidates[None, :]) * seed_info.fit.areas[None, :]).sum(axis=1)
        ax.plot(xs * 1e3, fitted * 1e6, "--", label="convex fit (continuous areas)")
        rounded = ((xs[:, None] < seed_info.positions[None, :]) * (np.pi / 4 * seed_info.diameters**2)[None, :]).sum(axis=1)
        ax.plot(xs * 1e3, rounded * 1e6, "k", lw=1.2, label="seed after rounding to drills")
        ax.set_ylim(0, max(1.2 * sc.inlet_area[np.isfinite(sc.inlet_area)].max() * 1e6, 1e-3))
        ax.set(xlabel="x [mm]", ylabel="inlet open area [mm²]", title=f"convex seed, d0 = {sc.d0 * 1e3:.2f} mm")
        ax.grid(alpha=0.3)
        ax.legend()
        out.figure("convex_seed_schedule", fig)

    # --- Pareto and history figures
    vals = np.array([t.values for t in complete], float)
    nums = np.array([t.number for t in complete])
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.scatter(nums[~feas], vals[~feas, 0], s=6, c="tab:gray", alpha=0.5, label="infeasible")
    ax.scatter(nums[feas], vals[feas, 0], s=6, c="tab:blue", alpha=0.6, label="feasible")
    sign = 1 if problem.directions()[0] == "minimize" else -1
    best = np.minimum.accumulate(np.where(feas, sign * vals[:, 0], np.inf)) * sign
    ax.plot(nums, best, "k-", lw=1.5, label="best feasible so far")
    if seed_trial is not None and seed_trial.values:
        ax.plot([seed_trial.number], [seed_trial.values[0]], "r*", ms=14, label="convex seed")
    ax.axhline(base_out.objectives[0, 0], color="tab:orange", ls="--", label="baseline J6H36-02-00")
    ax.set_yscale("symlog", linthresh=max(1.0, cfg.proposals.violation_tolerance_N))
    ax.set(xlabel="trial", ylabel=names[0], title="optimisation history")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    out.figure("history", fig)
    if len(names) >= 2:
        fig, ax = plt.subplots(figsize=(7, 5))
        ax.scatter(vals[~feas, 0], vals[~feas, 1], s=5, c="tab:gray", alpha=0.4, label="infeasible")
        ax.scatter(vals[feas, 0], vals[feas, 1], s=6, c="tab:blue", alpha=0.5, label="feasible")
        pm = par & feas
        ax.scatter(vals[pm, 0], vals[pm, 1], s=25, c="tab:red", label="Pareto set")
        ax.plot(base_out.objectives[0, 0], base_out.objectives[0, 1], "ks", ms=9, label="baseline (full dynamic)")
        for k, (t, _, i) in enumerate(proposals):
            ax.annotate(f"P{k + 1}", (fine.objectives[i, 0], fine.objectives[i, 1]), fontsize=9, fontweight="bold")
        ax.set_xscale("symlog", linthresh=max(1.0, cfg.proposals.violation_tolerance_N))
        ax.set(xlabel=names[0], ylabel=names[1], title="objective space")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        out.figure("pareto", fig)
    md += ["## Pareto set", "", f"{len(pareto_df)} feasible non-dominated trials (search resolution).", "",
           out.table("pareto", pareto_df.head(40)) if len(pareto_df) else (out.table("pareto", pareto_df) and
                                                                             "(no feasible trial)"), ""]

    # --- proposals
    base_vals = {n: base_out.objectives[0, j] for j, n in enumerate(names)}
    md += ["## Proposals", "",
           "Top trials rounded to manufacturable values (drill and shim grids) and re-evaluated with the dynamic "
           "solver at full sampling over the robust set. Baseline J6H36-02-00 for comparison.", ""]
    rows = [{"design": "baseline", **{f"{n}": v for n, v in base_vals.items()}, "feasible": bool(base_out.feasible[0]),
             **{k: base_out.details[k].iloc[0] for k in base_out.details if k in ("envelope_margin", "max_pressure_Pa",
                                                                                    "shim_stress_Pa", "ligament_m")},
             **design_summary(problem.baseline)}]
    changes = {}
    prop_designs = []
    for k, (t, pt, i) in enumerate(proposals):
        d = problem.space.design(pt)
        prop_designs.append(d)
        rows.append({"design": f"P{k + 1} (trial {t.number})",
                     **{n: fine.objectives[i, j] for j, n in enumerate(names)}, "feasible": bool(fine.feasible[i]),
                     **{c: fine.details[c].iloc[i] for c in fine.details if c in ("envelope_margin", "max_pressure_Pa",
                                                                               "shim_stress_Pa", "ligament_m")},
                     **design_summary(d)})
        changes[f"P{k + 1}"] = change_list(problem.baseline, d, scalars=list(problem.space.variables))
    prop_df = pd.DataFrame(rows)
    md += [out.table("proposals", prop_df), ""]
    for label, items in changes.items():
        md += [f"**{label}** against the baseline:", ""] + [f"- {c}" for c in items] + [""]

    # robust set table
    rob_rows = []
    m = len(ev.conditions)
    for label, outc, i in [("baseline", base_out, 0)] + [(f"P{k + 1}", fine, i) for k, (_, _, i) in enumerate(proposals)]:
        for j, cond in enumerate(ev.conditions):
            r = {"design": label, "condition": _condition_label(cond)}
            for e in problem.envelopes:
                col = f"violation:{e.name}" + (f"|c{j}" if m > 1 else "")
                if col in outc.details:
                    r[f"violation {e.name} [N]"] = outc.details[col].iloc[i]
            for ex in ev.used_excitations():
                col = f"peak_extension_force@{ex}" + (f"|c{j}" if m > 1 else "")
                if col in outc.details:
                    r[f"peak extension force {ex} [kN]"] = outc.details[col].iloc[i] / 1e3
            rob_rows.append(r)
    md += ["### Across the robust set", "", out.table("robust_set", pd.DataFrame(rob_rows)), ""]

    # F-x loops: baseline, proposals, envelopes
    for exname in ev.used_excitations():
        exc = problem.excitations[exname]
        designs = [("baseline J6H36-02-00", problem.baseline)] + [(f"P{k + 1}", d) for k, d in enumerate(prop_designs)]
        fig, axes = plt.subplots(1, 2, figsize=(13, 5))
        last = exc.last_cycle()
        for label, d in designs:
            r = simulate(d, exc, "dynamic")
            for ax in axes:
                ax.plot(exc.x[last] * 1e3, r.force[0, last] / (1e3 if ax is axes[0] else 1.0), label=label,
                        lw=2 if label == "P1" else 1)
        for e in problem.envelopes:
            if e.excitation != exname:
                continue
            ax = axes[0] if e.envelope.branch == "extension" else axes[1]
            scale = 1e3 if ax is axes[0] else 1.0
            ax.fill_between(e.envelope.x * 1e3, e.envelope.lower / scale, e.envelope.upper / scale, color="tab:green",
                            alpha=0.15, label=f"envelope {e.name}")
        axes[0].set(xlabel="x [mm]", ylabel="F [kN]", title=f"F-x loops at {exname} ({exc.label})")
        axes[1].set(xlabel="x [mm]", ylabel="F [N]", title="compression branch (detail)")
        lo = min(-1000.0, *(e.envelope.lower.min() * 1.5 for e in problem.envelopes if e.envelope.branch == "compression"))
        axes[1].set_ylim(lo, 1000.0)
        for ax in axes:
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
        out.figure(f"fx_loops_{exname}", fig)
        md += [f"![F-x loops at {exname}](fx_loops_{exname}.png)", ""]

    # lowering-time comparison

    if cfg.pantograph.compare:
        from workbench.damper import linear_damper
        from workbench.pantograph import lowering_metrics

        pd_list = [problem.baseline] + prop_designs
        batch = make_batch(problem.baseline, {
            f: np.vstack([_pad(getattr(d, f), max(getattr(x, f).shape[1] for x in pd_list)) for d in pd_list])
            for f in ("inlet_positions", "inlet_diameters", "outlet_diameters", "shim_thicknesses")
        } | {"d0": np.concatenate([d.params["d0"] for d in pd_list])})
        low = lowering_metrics(batch, **dict(cfg.pantograph.options)).reset_index(drop=True)
        lin = lowering_metrics(linear_damper(), **dict(cfg.pantograph.options)).reset_index(drop=True)
        low.insert(0, "design", ["baseline"] + [f"P{k + 1}" for k in range(len(prop_designs))])
        lin.insert(0, "design", ["linear 172 kN s/m"])
        low = pd.concat([low, lin], ignore_index=True)
        keep = ["design", "lowering_time_s", "clear_time_s", "touchdown_velocity_m_s", "peak_deceleration_m_s2",
                "touchdown_deceleration_m_s2", "converged"]
        low = low[[c for c in keep if c in low.columns]]
        md += ["## Lowering (pantograph model)", "", out.table("lowering", low), ""]
        fig, ax = plt.subplots(figsize=(7, 4))
        ax.bar(low["design"], low["lowering_time_s"], color=["tab:orange"] + ["tab:blue"] * len(prop_designs) + ["tab:gray"])
        ax.set(ylabel="lowering time [s]", title="lowering time: command to housed position")
        ax.grid(alpha=0.3, axis="y")
        out.figure("lowering_time", fig)
        md += ["![lowering time](lowering_time.png)", ""]

    # parameter importances
    if cfg.proposals.importance.enabled and len(complete) >= 10:
        imp = _importances(search, complete, names, cfg.proposals.importance, cfg.seed)
        if imp is not None:
            md += ["## Parameter importances", "", out.table("importances", imp.head(25)), ""]
            fig, ax = plt.subplots(figsize=(7, max(3, 0.25 * min(25, len(imp)))))
            top = imp.head(25).iloc[::-1]
            ax.barh(top["parameter"], top["importance"])
            ax.set(xlabel=f"importance for {names[0]}", title=f"parameter importances ({imp.attrs.get('how', '')})")
            out.figure("importances", fig)

    md += ["## Figures", "", "![history](history.png)", ""]
    if len(names) >= 2:
        md += ["![objective space](pareto.png)", ""]
    if seed_info is not None:
        md += ["![convex seed](convex_seed_schedule.png)", ""]
    md += ["## Sources and assumptions", "",
           "- damper model: the design note's reading of the paper (eqs. 1-18), J6H36-02-00 parameters (Table 2 plus "
           "the assumed values of the parameter file);",
           "- shim stress: Kirchhoff clamped-free annulus (workbench.shim) under the paper's pressure field, at the "
           "largest compression-chamber pressure of the loop;",
           f"- ligament: holes drilled in {problem.constraints.ligament_rows} angular rows taken in turn; the wall between "
           "the edges of neighbouring holes of a row must be at least the stated minimum;",
           "- robust set: " + "; ".join(_condition_label(c) for c in ev.conditions) + ".", ""]
    out.report("\n".join(md), title=f"Redesign search {cfg.name or ''}")


def _pad(a: np.ndarray, k: int) -> np.ndarray:
    if a.shape[1] >= k:
        return a[:, :k]
    return np.hstack([a, np.full((a.shape[0], k - a.shape[1]), np.nan)])


def _sampler_label(cfg: Config, n_obj: int) -> str:
    from workbench.optimization.search import sampler_kind

    kind = sampler_kind(cfg.search.sampler, n_obj)
    return {"tpe": "TPE (multivariate, constant liar)", "nsga2": f"NSGA-II (population {cfg.search.population_size})",
            "gp": "GP", "random": "random"}[kind]


def _importances(search, complete, names, spec: ImportanceSpec, seed: int):
    """Parameter importances for the first objective on the last ``max_trials`` complete trials
    (a capped copy of the study: fANOVA cost grows with the trials)."""
    import optuna

    sub = [t for t in complete if t.values is not None][-spec.max_trials:]
    if len(sub) < 10:
        return None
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
    import warnings

    try:
        with warnings.catch_warnings():  # PED-ANOVA warns that it ranks for low targets: ours are minimised
            warnings.simplefilter("ignore", UserWarning)
            sign = 1.0 if search.directions[0] == "minimize" else -1.0
            imp = optuna.importance.get_param_importances(study, evaluator=evaluator,
                                                          target=lambda t: sign * t.values[0])
    except (RuntimeError, ValueError) as exc:  # e.g. a constant objective
        return pd.DataFrame({"parameter": [f"(not computed: {exc})"], "importance": [math.nan]})
    df = pd.DataFrame({"parameter": list(imp), "importance": list(imp.values())})
    df.attrs["how"] = f"{how}, last {len(sub)} trials"
    return df

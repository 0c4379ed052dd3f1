"""Run a sensitivity study: sample, evaluate (with a progress bar on stderr), analyse.

Orchestration only: the SALib methods and statistics are :mod:`workbench.sensitivity.methods`,
the outputs :mod:`workbench.evaluation`, the physics :mod:`workbench.damper` and
:mod:`workbench.pantograph`. Returns a frozen :class:`~.result.Result`; writes nothing but the
evaluation cache.
"""

from __future__ import annotations

import contextlib
import math
import sys
import time
import warnings
from importlib.metadata import PackageNotFoundError, version

import numpy as np
import pandas as pd

from workbench import evaluation as ev
from workbench.damper import make_batch, parameter_table, simulate
from workbench.damper.stack_batch import TABLES, grid_tables_for, stack_names
from workbench.errors import InputError, StudyFileError
from workbench.sensitivity.methods import (
    SensitivityWarning,
    exceedance_counts,
    limit_table,
    run_morris,
    run_sobol,
    sobol_row_kind,
    uncertainty_summary,
)
from workbench.studies.sensitivity.result import NominalLoop, Result
from workbench.studies.sensitivity.schema import Config, Plan, build_plan


def _band_rows(config: Config, plan: Plan, n_rows: int) -> np.ndarray | None:
    """Rows of the Sobol design whose loops enter the F-x band (the independent A and B rows)."""
    m, uq = config.method, config.uncertainty
    if m.name != "sobol" or not uq.enabled or uq.band is None:
        return None
    kind = sobol_row_kind(n_rows, len(plan.names), m.with_second_order)
    rows = (kind == "A") | (kind == "B")
    if uq.band.max_designs is not None:
        rows &= np.cumsum(rows) <= uq.band.max_designs
    return rows


@contextlib.contextmanager
def design_progress(n_designs: int, work_units: int, desc: str, show: bool = True, file=None):
    """A tqdm bar on stderr counting the ``n_designs`` designs of a batch, fed with the evaluation's
    ``work_units`` (a design counts once per excitation and pantograph pass: 9728 designs at three
    excitations are 29184 units, shown as 9728 designs). Yields the ``progress(units)`` callback."""
    from tqdm import tqdm

    per_design = work_units / n_designs if n_designs else 1.0
    passes = max(1, round(per_design))
    unit = "design" + (f" ({passes} excitations or passes each)" if passes > 1 else "")
    with tqdm(total=n_designs, desc=desc, file=file or sys.stderr, disable=not show, dynamic_ncols=True,
              leave=False, bar_format="{l_bar}{bar}| {n:.0f}/{total_fmt} " + unit
              + " [{elapsed}<{remaining}]") as bar:
        def advance(units: int) -> None:
            bar.update(units / per_design)

        advance.bar = bar  # what is counted (for a test)
        yield advance


def _model(config: Config, plan: Plan, ctx, state: dict):
    """The vectorised model SALib's seam calls: parameter samples -> output columns [SI]."""
    executor = ctx.executor(config)
    cache = ctx.cache()
    state["cache"] = cache
    show = ctx.options.get("progress", True)
    pantograph = config.pantograph.keyword_arguments(ctx.study_path, config.installation)

    def model_fn(X: pd.DataFrame) -> pd.DataFrame:
        tables = grid_tables_for(plan.base, plan.names, [d.support for d in plan.distributions], len(X))
        solves = TABLES.solves
        state["stack_tables"] = (None, solves) if tables is None else (tables, 0)
        try:
            batch = make_batch(plan.base, {c: X[c].to_numpy() for c in X.columns},
                               stack_tables=None if tables is None else tables.tables)
        except InputError as exc:
            raise StudyFileError(ctx.study_path, "parameters", list(X.columns),
                                 f"a combination of sampled values is not a valid design: {exc}") from None
        rows = _band_rows(config, plan, len(X))
        band = None if rows is None else ev.LoopBand(plan.excitations[plan.nominal_excitation],
                                                      config.uncertainty.band.bins, rows)
        state["band"] = band
        with design_progress(len(batch), ev.work_units(len(batch), plan.outputs), f"{ctx.name}: evaluating",
                             show) as advance:
            result = ev.evaluate_outputs(
                batch, plan.outputs, excitations=plan.excitations, envelopes=plan.envelopes,
                solver=config.solver, chunk_size=config.chunk_size, progress=advance,
                bands=None if band is None else {plan.nominal_excitation: band},
                pantograph_options=pantograph, executor=executor, cache=cache)
        state["evaluation"] = result
        return result.values

    return model_fn


def _analyse(config: Config, plan: Plan, model_fn):
    """SALib: sample, evaluate once, analyse; the method's notes re-emitted as warnings."""
    m = config.method
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", SensitivityWarning)
        if m.name == "sobol":
            res = run_sobol(plan.names, plan.distributions, model_fn, N=m.base_samples,
                            second_order=m.with_second_order, seed=config.seed, analysis_seed=m.analysis_seed,
                            num_resamples=m.bootstrap, conf_level=m.conf_level, convergence=m.with_convergence,
                            wide_interval=m.wide_interval)
        else:
            res = run_morris(plan.names, plan.distributions, model_fn, trajectories=m.trajectories or 20,
                             levels=m.levels or 4, seed=config.seed, analysis_seed=m.analysis_seed,
                             num_resamples=m.bootstrap, conf_level=m.conf_level)
    for w in caught:
        if not issubclass(w.category, SensitivityWarning):
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    for w in res.warnings:
        warnings.warn(w, SensitivityWarning, stacklevel=3)
    return res


def _band(config: Config, plan: Plan, band) -> tuple[pd.DataFrame, NominalLoop] | tuple[None, None]:
    """The band quantiles [N] and, beside them, the nominal design's binned loop and its history."""
    if band is None or not band.designs:
        return None, None
    spec = config.uncertainty.band
    table = band.quantiles((spec.quantiles[0], 0.5, spec.quantiles[1]))
    exc = plan.excitations[plan.nominal_excitation]
    nominal_res = simulate(plan.base, exc, config.solver)
    nominal_band = ev.LoopBand(exc, spec.bins)
    nominal_band.update(nominal_res)
    table["nominal"] = nominal_band.quantiles([0.5])["q50"]
    last = exc.last_cycle()
    loop = NominalLoop(exc.x[last], nominal_res.force[0, last], exc.v[last])
    return table, loop


def design_changes(config: Config, plan: Plan) -> dict[str, tuple[float, float]]:
    """{parameter: (study value, base value)} [SI] for each value the study's design section sets."""
    names = []
    for key, value in config.design.overrides.items():
        names += [f"{key}[{k}]" for k in range(len(value))] if isinstance(value, list) else [key]
    names += [k for k in ("Ce", "Cw") if getattr(config.design, k) is not None]
    out = {}
    for name in names:
        try:
            new, old = float(plan.base.value(name)[0]), float(plan.unmodified.value(name)[0])
        except InputError:  # a group name (h) with no single value: its members are listed instead
            continue
        if not (new == old or (math.isnan(new) and math.isnan(old))):
            out[name] = (new, old)
    return out


def _salib_version() -> str:
    try:
        return version("SALib")
    except PackageNotFoundError:  # pragma: no cover
        return "(version unknown)"


def execute(config: Config, ctx) -> Result:
    """Run the study of ``config`` in the context ``ctx`` (paths, CLI options, executor, cache)."""
    t_start = time.perf_counter()
    plan = build_plan(config, ctx.study_path)
    state: dict = {}
    res = _analyse(config, plan, _model(config, plan, ctx, state))

    # the nominal design: its outputs (one design: cheap)
    nominal_eval = ev.evaluate_outputs(plan.base, plan.outputs, excitations=plan.excitations,
                                       envelopes=plan.envelopes, solver=config.solver,
                                       pantograph_options=config.pantograph.keyword_arguments(
                                           ctx.study_path, config.installation))
    nominal = {c: float(nominal_eval.values[c].iloc[0]) for c in nominal_eval.values.columns}
    missing = state["evaluation"].missing().merge(
        res.dropped.rename(columns={"dropped": "dropped_from_analysis"}), on="output", how="left")

    uncertainty = limits = None
    exceedances: dict[str, tuple[int, int]] = {}
    band, loop = None, None
    uq = config.uncertainty
    if config.method.name == "sobol" and uq.enabled:
        values = res.outputs[res.independent_rows()].reset_index(drop=True)
        uncertainty = uncertainty_summary(values, plan.units, nominal, uq.quantiles)
        exceedances = exceedance_counts(values, [o.column for o in plan.outputs if o.metric == "envelope_violation"])
        if plan.limits:
            limits = limit_table(values, plan.limits, plan.units, config.method.conf_level)
        band, loop = _band(config, plan, state.get("band"))
    converged = state["evaluation"].converged
    binned = state.get("band")
    cache = state["cache"]
    return Result(
        config=config, plan=plan, analysis=res, missing=missing, nominal=nominal,
        not_converged={k: int((~converged[k].to_numpy()).sum()) for k in converged.columns},
        design_changes=design_changes(config, plan), design_parameters=parameter_table(plan.base),
        uncertainty=uncertainty, envelope_exceedances=exceedances, limit_probabilities=limits, band=band,
        band_designs=0 if binned is None else binned.designs, band_failed=0 if binned is None else binned.failed,
        nominal_loop=loop, evaluation_s=res.elapsed_evaluation_s, elapsed_s=time.perf_counter() - t_start,
        cache_chunks_reused=cache.hits, cache_chunks_looked_up=cache.lookups, salib_version=_salib_version(),
        stack_tables=_stack_tables_text(plan, state.get("stack_tables")))


def _stack_tables_text(plan: Plan, made) -> str:
    """How the samples' lift tables of a stack as built were made, for the method paragraph."""
    varied = [n for n in plan.names if n in stack_names(plan.base)]
    if not varied or made is None:
        return ""
    grid, before = made
    if grid is not None:
        nodes = " x ".join(str(a.size) for a in grid.axes)
        return (f" The samples' shim stacks (varying {', '.join(varied)}) took their lift tables from {grid.solves} "
                f"contact solves on a {nodes} grid over the parameters' ranges, interpolated multilinearly at fixed "
                "pressures (workbench.shim.variation.GridLiftTables; within 1 % of the lift of direct solves in "
                "its test).")
    return (f" The samples' shim stacks (varying {', '.join(varied)}) took their lift tables from one contact solve "
            f"per distinct stack ({TABLES.solves - before} solved in this run, the others cached).")

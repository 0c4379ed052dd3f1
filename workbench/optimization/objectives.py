"""Objectives and constraints of a redesign search, evaluated for a whole batch of points at once.

A batch of ``n`` points becomes one batch of ``n * m`` designs (each point under each of the
``m`` operating conditions of the robust set, :meth:`DesignSpace.batch`), which is simulated once
per excitation through the shared evaluation layer
(:func:`workbench.evaluation.evaluate_outputs`); pantograph outputs (lowering time,
touchdown velocity, raising impact force) come through the same layer. Robust objectives reduce
the ``m`` values of a point (worst case, mean or a quantile).

Constraint values follow optuna's convention: feasible when ``<= 0``. Each is scaled to be
dimensionless (relative excess over its limit), so that the constraint-dominance of NSGA-II and
the infeasibility score of TPE weigh them alike. A value within :data:`CONSTRAINT_TOLERANCE`
above zero is set to zero: a design exactly at a bound (a ligament of exactly the minimum wall
on the drill grid computes as 1e-15 m short of it) meets the constraint.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from workbench.damper import metrics as damper_metrics
from workbench.damper.design import DamperDesigns
from workbench.errors import InputError, unknown_name_message
from workbench.excitation import Excitation
from workbench.optimization.space import DesignSpace, ligament_widths, stroke_clearances, working_point_clearances
from workbench.optimization.stack_constraints import shim_stress, shim_stress_per_pascal, stop_pressures  # noqa: F401

ROBUST_STATISTICS = ("nominal", "worst", "mean", "quantile")
YIELD = "yield"  # the manufacturing-tolerance yield (:mod:`workbench.optimization.tolerances`) [1]
DIRECTIONS = ("minimize", "maximize")
FAILED_CONSTRAINT = 1.0e3  # constraint value given to a design whose simulation failed
#: constraint values (relative excess over the limit, dimensionless) up to this count as met:
#: far above float round-off (~1e-12 relative for a ligament on the 0.05 mm grid), far below any
#: manufacturing tolerance (1e-9 of a 0.5 mm ligament is 0.5 pm)
CONSTRAINT_TOLERANCE = 1.0e-9


@dataclasses.dataclass(frozen=True)
class TargetEnvelope:
    """A named target envelope (:class:`workbench.damper.metrics.Envelope`) at a named excitation."""

    name: str
    excitation: str
    envelope: damper_metrics.Envelope


@dataclasses.dataclass(frozen=True)
class Objective:
    """One objective of the search.

    Attributes
    ----------
    output : an output of :func:`workbench.evaluation.output_catalogue` (loop metrics,
        ``envelope_violation``, ``lowering_time``, ``touchdown_velocity``, ``impact_force``, ...)
    direction : "minimize" or "maximize"
    excitation : the excitation of a loop output (not for ``envelope_violation``: each envelope
        names its own excitation)
    envelopes : for ``envelope_violation``: the envelopes it covers (root-sum-square of their
        violations, zero exactly when the loops stay inside all of them); empty = all
    robust : "nominal" (condition 0 only), "worst" (max for minimize, min for maximize over the
        robust set), "mean", or "quantile" (``quantile`` for minimize, ``1 - quantile`` for
        maximize)
    """

    output: str
    direction: str = "minimize"
    excitation: str | None = None
    envelopes: tuple[str, ...] = ()
    robust: str = "nominal"
    quantile: float = 0.9
    name: str | None = None

    def __post_init__(self):
        if self.direction not in DIRECTIONS:
            raise InputError(f"objective direction must be one of {DIRECTIONS}, got {self.direction!r}")
        if self.robust not in ROBUST_STATISTICS:
            raise InputError(f"robust statistic must be one of {ROBUST_STATISTICS}, got {self.robust!r}")
        if not 0.0 < self.quantile < 1.0:
            raise InputError(f"quantile must be in (0, 1), got {self.quantile!r}")

    @property
    def column(self) -> str:
        if self.name:
            return self.name
        base = self.output if self.excitation is None else f"{self.output}@{self.excitation}"
        if self.robust == "nominal":
            return base
        tag = f"q{100 * self.quantile:g}" if self.robust == "quantile" else self.robust
        return f"{base}[{tag}]"


@dataclasses.dataclass(frozen=True)
class OutputLimit:
    """A bound on any catalogue output (worst case over the robust set): ``min <= value <= max``.
    The compression-force limits are of this kind (``peak_compression_force``,
    ``compression_plateau``)."""

    output: str
    excitation: str | None = None
    max: float | None = None
    min: float | None = None

    def __post_init__(self):
        if self.max is None and self.min is None:
            raise InputError(f"output limit on {self.output!r} needs max, min or both")
        if self.max is not None and self.min is not None and self.min > self.max:
            raise InputError(f"output limit on {self.output!r}: `min <= max` must hold, "
                             f"got ({self.min!r}, {self.max!r})")

    @property
    def column(self) -> str:
        return self.output if self.excitation is None else f"{self.output}@{self.excitation}"


@dataclasses.dataclass(frozen=True)
class Constraints:
    """Manufacturing and strength constraints (SI units; ``None`` switches one off).

    Attributes
    ----------
    ligament_min : smallest wall between the edges of neighbouring holes of a row [m]
    ligament_rows : angular rows the inlet holes are drilled in, taken in turn (see
        :func:`~workbench.optimization.space.ligament_widths`)
    stroke_clearance : hole edges at least this far inside the stroke ends [m]
    max_chamber_pressure : largest chamber pressure over every excitation and condition [Pa]
    shim_stress_allowable : largest shim bending stress at the largest compression-chamber
        pressure [Pa] (Kirchhoff plate solution under the paper's pressure field)
    limits : bounds on outputs (:class:`OutputLimit`)
    working_point_x : the damper's displacement at the pantograph's working height [m]
        (:func:`workbench.pantograph.working_point`); with it the details hold each design's
        ``working_point_clearance_m`` (:func:`~workbench.optimization.space.working_point_clearances`)
    working_point_clearance : no inlet-hole edge within this distance of ``working_point_x`` [m]
    stop_pressure_min : a stack as built reaches its lift stop at no chamber pressure below this [Pa]
        (:mod:`workbench.optimization.stack_constraints`, as is the stress of a stack as built)
    """

    ligament_min: float | None = 0.5e-3
    ligament_rows: int = 2
    stroke_clearance: float | None = 0.0
    max_chamber_pressure: float | None = None
    shim_stress_allowable: float | None = None
    limits: tuple[OutputLimit, ...] = ()
    working_point_x: float | None = None
    working_point_clearance: float | None = None
    stop_pressure_min: float | None = None

    def __post_init__(self):
        if self.working_point_clearance is not None and self.working_point_x is None:
            raise InputError("a working-point clearance needs the damper's x at the working height (working_point_x)")

    def names(self) -> list[str]:
        out = []
        if self.ligament_min is not None:
            out.append("ligament")
        if self.stroke_clearance is not None:
            out.append("stroke")
        if self.max_chamber_pressure is not None:
            out.append("chamber_pressure")
        if self.shim_stress_allowable is not None:
            out.append("shim_stress")
        if self.stop_pressure_min is not None:
            out.append("lift_stop")
        if self.working_point_clearance is not None:
            out.append("working_point")
        for lim in self.limits:
            if lim.max is not None:
                out.append(f"{lim.column}<=max")
            if lim.min is not None:
                out.append(f"{lim.column}>=min")
        return out


@dataclasses.dataclass(frozen=True)
class YieldSettings:
    """Manufacturing-tolerance yield during the search: the tolerance set
    (:class:`~workbench.optimization.tolerances.ToleranceSet`), ``samples`` manufactured copies
    per drawing (a power of two), the Sobol' ``seed``, the envelope-violation tolerance [N] a copy
    may have and still pass, and ``min_yield`` (a constraint ``yield >= min_yield``, or None)."""

    tolerances: object
    samples: int = 32
    seed: int = 1
    violation_tolerance: float = 1.0
    min_yield: float | None = None


def expand_conditions(designs: DamperDesigns, conditions: Sequence[Mapping[str, float]]) -> DamperDesigns:
    """A batch of n designs repeated over the robust conditions, point-major (design ``i * m + j``
    is design ``i`` under condition ``j``; a parameter a condition does not name keeps the
    design's own value)."""
    from workbench.damper import make_batch

    conds = [dict(c) for c in conditions]
    m = len(conds)
    idx = np.repeat(np.arange(len(designs)), m)
    rep = designs[idx]
    over = {}
    for name in sorted({k for c in conds for k in c}):
        nominal = designs.value(name)[idx]
        col = np.array([c.get(name, np.nan) for c in conds] * len(designs), dtype=float)
        over[name] = np.where(np.isnan(col), nominal, col)
    return make_batch(rep, over) if over else rep


@dataclasses.dataclass
class BatchOutcome:
    """What a batch of points gave: objective values ``(n, objectives)`` (NaN where a simulation
    failed), constraint values ``(n, constraints)`` (feasible <= 0), ``ok`` per point, and a
    ``details`` table (one row per point: per-condition figures, margins, raw constraint
    quantities, in SI units)."""

    objectives: np.ndarray
    constraints: np.ndarray
    ok: np.ndarray
    details: pd.DataFrame
    objective_names: list[str]
    constraint_names: list[str]

    @property
    def feasible(self) -> np.ndarray:
        return self.ok & (self.constraints <= 0.0).all(axis=1)


def pantograph_outputs() -> dict[str, str]:
    """{output name: source} of the pantograph outputs of the shared catalogue."""
    from workbench import evaluation as ev
    return {k: v.source for k, v in ev.output_catalogue().items() if v.source != ev.LOOP}


class Evaluator:
    """Evaluates objectives and constraints for batches of points of a :class:`DesignSpace`.

    Parameters
    ----------
    space : the design space
    objectives : the objectives (at least one)
    constraints : the constraints
    excitations : {name: Excitation} used by loop outputs, envelopes and limits
    envelopes : target envelopes (:class:`TargetEnvelope`)
    conditions : the robust set: list of parameter overrides, condition 0 the nominal one
        (``[{}]``: the base design's own values only)
    solver : damper solver during the search ("dynamic" or "quasi_static")
    pantograph_options : keyword arguments of ``lowering_metrics`` / ``raising_metrics``
    """

    def __init__(self, space: DesignSpace, objectives: Sequence[Objective], constraints: Constraints, *,
                 excitations: Mapping[str, Excitation], envelopes: Sequence[TargetEnvelope] = (),
                 conditions: Sequence[Mapping[str, float]] | None = None, solver: str = "dynamic",
                 pantograph_options: Mapping[str, object] | None = None,
                 yield_settings: YieldSettings | None = None):
        if not objectives:
            raise InputError("a search needs at least one objective")
        self.space = space
        self.objectives = list(objectives)
        self.constraints = constraints
        self.excitations = dict(excitations)
        self.envelopes = {e.name: e for e in envelopes}
        self.conditions = [dict(c) for c in (conditions or [{}])] or [{}]
        self.solver = solver
        self.pantograph_options = dict(pantograph_options or {})
        self.yield_settings = yield_settings
        self._check()

    # ------------------------------------------------------------------------------------------
    def _check(self) -> None:
        from workbench import evaluation as ev
        cat = ev.output_catalogue()
        cols = [o.column for o in self.objectives]
        dup = sorted({c for c in cols if cols.count(c) > 1})
        if dup:
            raise InputError(f"objectives must be distinct, got {dup} twice (give them names)")
        for e in self.envelopes.values():
            if e.excitation not in self.excitations:
                raise InputError(f"envelope {e.name!r}: "
                                 + unknown_name_message("excitation", e.excitation, self.excitations))
        self._check_yield()
        for item in [*self.objectives, *self.constraints.limits]:
            if item.output == YIELD:
                continue
            if item.output not in cat:
                raise InputError(unknown_name_message("output", item.output, cat))
            kind = cat[item.output]
            if item.output == "envelope_violation":
                if not self.envelopes:
                    raise InputError("output 'envelope_violation' needs target envelopes")
                for name in getattr(item, "envelopes", ()):
                    if name not in self.envelopes:
                        raise InputError(unknown_name_message("envelope", name, self.envelopes))
                if item.excitation is not None:
                    raise InputError("'envelope_violation' takes its excitations from its envelopes; "
                                     "give no excitation")
            elif kind.source == ev.LOOP:
                if item.excitation is None:
                    raise InputError(f"loop output {item.output!r} needs an excitation; "
                                     f"one of {sorted(self.excitations)}")
                if item.excitation not in self.excitations:
                    raise InputError(unknown_name_message("excitation", item.excitation, self.excitations))
            elif item.excitation is not None:
                raise InputError(f"output {item.output!r} comes from the {kind.source} and takes no excitation")
        names = set(self.space.base.names())
        for j, c in enumerate(self.conditions):
            for k in c:
                if k not in names:
                    raise InputError(f"robust condition {j}: " + unknown_name_message("design parameter", k, names))
                if k in self.space.variables:
                    raise InputError(f"robust condition {j}: {k!r} is a design variable")

    def _check_yield(self) -> None:
        if any(lim.output == YIELD for lim in self.constraints.limits):
            raise InputError("bound the yield with the tolerances' `min_yield`, not as an output limit")
        for o in self.objectives:
            if o.output != YIELD:
                continue
            if self.yield_settings is None:
                raise InputError("output 'yield' needs manufacturing tolerances (a `tolerances:` section)")
            if o.robust != "nominal" or o.excitation is not None:
                raise InputError("'yield' already covers every robust condition and envelope: give no robust "
                                 "statistic and no excitation")

    @property
    def objective_names(self) -> list[str]:
        return [o.column for o in self.objectives]

    @property
    def constraint_names(self) -> list[str]:
        ys = self.yield_settings
        return self.constraints.names() + (["yield>=min"] if ys is not None and ys.min_yield is not None else [])

    @property
    def needs_yield(self) -> bool:
        """Whether the search itself evaluates the yield (an objective or a constraint)."""
        ys = self.yield_settings
        return ys is not None and (ys.min_yield is not None or any(o.output == YIELD for o in self.objectives))

    def yield_of(self, designs: DamperDesigns, n: int, *, samples: int | None = None,
                 excitations: Mapping[str, Excitation] | None = None, solver: str | None = None,
                 with_violation: bool = False, system_limits: bool = True):
        """Manufacturing-tolerance yield of ``n`` drawings given as ``n * m`` designs (point-major
        over the ``m`` conditions): ``(yield (n,), passed (n, M))``, and with ``with_violation`` also
        each drawing's mean over its copies of the worst envelope violation [N] (inf where a copy's
        solve failed). All ``n * M * m`` copies go through one evaluation; copy ``s`` of a drawing has
        the same deviations under every condition (it is one damper). ``system_limits=False``: the
        copies are judged on the damper's own criteria only, not on limits of pantograph outputs
        (the search's estimate: a lowering per copy would multiply its cost by the copies; the
        drawing itself is still held to those limits, and the sign-off yield counts them)."""
        ys = self.yield_settings
        if ys is None:
            raise InputError("no manufacturing tolerances given: the yield is not defined")
        M = samples or ys.samples
        m = len(self.conditions)
        copies = ys.tolerances.manufacture(designs, M, ys.seed)          # ((i*m + j)*M + s)
        i, j, s = np.meshgrid(np.arange(n), np.arange(m), np.arange(M), indexing="ij")
        order = ((i * m + j) * M + s).transpose(0, 2, 1).ravel()          # -> ((i*M + s)*m + j)
        out = self.evaluate_designs(copies[order], n * M, excitations=excitations, solver=solver,
                                    with_yield=False, pantograph_limits=system_limits)
        ok = out.ok.copy()
        worst = np.zeros(len(ok))
        for e in self.envelopes.values():
            for c in range(m):
                col = f"violation:{e.name}" + (f"|c{c}" if m > 1 else "")
                if col in out.details:
                    v = out.details[col].to_numpy()
                    ok &= v <= ys.violation_tolerance
                    worst = np.fmax(worst, v)
        violation = np.where(out.ok, worst, np.inf).reshape(n, M).mean(axis=1)
        skip = {"ligament", "stroke", "working_point", "yield>=min"}
        if not system_limits:
            skip |= self.pantograph_limit_names()
        functional = [k for k, name in enumerate(out.constraint_names) if name not in skip]
        if functional:
            ok &= (out.constraints[:, functional] <= 0.0).all(axis=1)
        passed = ok.reshape(n, M)
        if with_violation:
            return passed.mean(axis=1), passed, violation
        return passed.mean(axis=1), passed

    @property
    def directions(self) -> list[str]:
        return [o.direction for o in self.objectives]

    def _envelopes_of(self, obj: Objective) -> list[str]:
        return list(obj.envelopes) or list(self.envelopes)

    def pantograph_sources(self) -> set[str]:
        from workbench import evaluation as ev
        cat = ev.output_catalogue()
        return {cat[i.output].source for i in [*self.objectives, *self.constraints.limits]
                if i.output != YIELD and cat[i.output].source != ev.LOOP}

    def used_excitations(self) -> list[str]:
        """Excitations the search simulates (loop outputs, envelopes, limits; pressure and shim
        constraints use all of these)."""
        used = []
        for o in [*self.objectives, *self.constraints.limits]:
            if o.output == "envelope_violation":
                used += [self.envelopes[e].excitation for e in self._envelopes_of(o)]
            elif o.excitation is not None:
                used.append(o.excitation)
        if not used and (self.constraints.max_chamber_pressure is not None or
                         self.constraints.shim_stress_allowable is not None):
            used = list(self.excitations)[:1]
        return list(dict.fromkeys(used))

    def _needs_all_conditions(self) -> bool:
        return len(self.conditions) > 1

    # ------------------------------------------------------------------------------------------
    def evaluate(self, points: Sequence[Mapping[str, float]], *, excitations: Mapping[str, Excitation] | None = None,
                 solver: str | None = None) -> BatchOutcome:
        """Objectives, constraints and details of every point (one vectorised pass per
        excitation; ``excitations``/``solver`` override the search settings, e.g. to re-evaluate
        proposals with the full dynamic solver)."""
        designs = self.space.batch(points, self.conditions)
        return self.evaluate_designs(designs, len(points), positions=self._hole_arrays(points),
                                     excitations=excitations, solver=solver)

    def _hole_arrays(self, points):
        k = self.space.max_inlets
        P = np.full((len(points), k), np.nan)
        D = np.full((len(points), k), np.nan)
        for i, p in enumerate(points):
            pos, dia = self.space.holes(p)
            P[i, :len(pos)], D[i, :len(dia)] = pos, dia
        return P, D

    def evaluate_designs(self, designs: DamperDesigns, n: int, *, positions=None,
                         excitations: Mapping[str, Excitation] | None = None,
                         solver: str | None = None, with_yield: bool = True,
                         pantograph_objectives: bool | None = None,
                         pantograph_limits: bool = True) -> BatchOutcome:
        """As :meth:`evaluate` for a batch of ``n * m`` designs (point-major, ``m`` conditions),
        e.g. the baseline design. ``positions`` = (positions, diameters) of the holes before they
        were clipped into the stroke (default: the designs' own). With tolerances that the search
        uses (``needs_yield``), the yield of each point is evaluated too (``with_yield``).
        ``pantograph_objectives``: run the pantograph outputs of the objectives, not only those a
        limit bounds (default: ``with_yield``; manufactured copies need only the limits);
        ``pantograph_limits=False``: no pantograph run (those limits read as failed; :meth:`yield_of`)."""
        from workbench import evaluation as ev
        excitations = {**self.excitations, **dict(excitations or {})}
        solver = solver or self.solver
        m = len(self.conditions)
        if len(designs) != n * m:
            raise InputError(f"expected {n} x {m} designs, got {len(designs)}")
        used = self.used_excitations()
        specs, seen = [], set()

        def add(spec):
            if spec.column not in seen:
                seen.add(spec.column)
                specs.append(spec)

        for o in [*self.objectives, *self.constraints.limits]:
            if o.output == "envelope_violation":
                for e in self._envelopes_of(o):
                    add(ev.OutputSpec("envelope_violation", excitation=self.envelopes[e].excitation, envelope=e,
                                      name=f"violation:{e}"))
            elif o.output != YIELD and ev.output_catalogue()[o.output].source == ev.LOOP:
                add(ev.OutputSpec(o.output, excitation=o.excitation))
        for e in self.envelopes.values():  # every envelope's violation, for the report
            if e.excitation in used:
                add(ev.OutputSpec("envelope_violation", excitation=e.excitation, envelope=e.name,
                                  name=f"violation:{e.name}"))
        for ex in used:
            add(ev.OutputSpec("peak_extension_force", excitation=ex))
            add(ev.OutputSpec("peak_compression_force", excitation=ex))
            add(ev.OutputSpec("max_pressure", excitation=ex))
        extras: dict[str, np.ndarray] = {}
        N = len(designs)

        def on_chunk(exc_name, res, first):
            sl = slice(first, first + res.n)
            for e in self.envelopes.values():
                if e.excitation == exc_name:
                    arr = extras.setdefault(f"margin:{e.name}", np.full(N, np.nan))
                    arr[sl] = np.where(res.converged, damper_metrics.envelope_margin(res, e.envelope), np.nan)
            arr = extras.setdefault(f"compression_pressure@{exc_name}", np.full(N, np.nan))
            arr[sl] = np.where(res.converged, damper_metrics.peak_compression_pressure(res), np.nan)

        loop_specs = [s for s in specs]
        evaluation = ev.evaluate_outputs(designs, loop_specs, excitations={k: excitations[k] for k in used},
                                         envelopes={k: v.envelope for k, v in self.envelopes.items()},
                                         solver=solver, on_chunk=on_chunk) if loop_specs else None
        values = {} if evaluation is None else {c: evaluation.values[c].to_numpy() for c in evaluation.values}
        ok = (np.ones(N, bool) if evaluation is None
              else np.array(evaluation.converged.all(axis=1).to_numpy(), dtype=bool))
        values.update(extras)

        # manufactured copies (with_yield=False) need only the pantograph outputs a limit bounds
        with_pantograph = with_yield if pantograph_objectives is None else pantograph_objectives
        values.update(self._pantograph_values(designs, m, limits_only=not with_pantograph,
                                              run=pantograph_limits or with_pantograph))
        yield_values = copy_violation = None
        if with_yield and self.needs_yield:
            yield_values, _, copy_violation = self.yield_of(designs, n, excitations=excitations, solver=solver,
                                                            with_violation=True, system_limits=False)

        per_point = {k: np.asarray(v, float).reshape(n, m) for k, v in values.items()}
        ok_pt = ok.reshape(n, m).all(axis=1)

        obj = self._objective_values(per_point, ok_pt, n, yield_values)
        con, details = self._constraint_values(designs, per_point, positions, used, ok_pt, n, m, yield_values,
                                               copy_violation)

        for k, v in per_point.items():
            if m == 1:
                details[k] = v[:, 0]
            else:
                for j in range(m):
                    details[f"{k}|c{j}"] = v[:, j]
        for j, name in enumerate(self.objective_names):
            details[f"objective:{name}"] = obj[:, j]
        margins = [k for k in per_point if k.startswith("margin:")]
        if margins:
            details["envelope_margin"] = np.min(np.stack([per_point[k] for k in margins]), axis=(0, 2))
        return BatchOutcome(obj, con, ok_pt, pd.DataFrame(details), self.objective_names, self.constraint_names)

    def pantograph_limit_columns(self) -> set[str]:
        """Columns of the limits on pantograph outputs (lowering, touchdown, raising)."""
        from workbench import evaluation as ev
        return {lim.column for lim in self.constraints.limits if ev.output_catalogue()[lim.output].source != ev.LOOP}

    def pantograph_limit_names(self) -> set[str]:
        """Constraint names (:attr:`constraint_names`) of the limits on pantograph outputs."""
        cols = self.pantograph_limit_columns()
        return {n for n in self.constraint_names if n.rsplit("<=", 1)[0].rsplit(">=", 1)[0] in cols}

    def _pantograph_values(self, designs: DamperDesigns, m: int, limits_only: bool = False,
                           run: bool = True) -> dict[str, np.ndarray]:
        """Pantograph outputs (one value per design, NaN where not run or failed): only on the
        conditions they need (the nominal one unless a robust statistic asks for all);
        ``run=False``: none run, the limits' columns all NaN."""
        from workbench import evaluation as ev

        N = len(designs)
        if not run:
            return {col: np.full(N, np.nan) for col in self.pantograph_limit_columns()}
        values: dict[str, np.ndarray] = {}
        pant = [o for o in [*([] if limits_only else self.objectives), *self.constraints.limits]
                if o.output != YIELD and ev.output_catalogue()[o.output].source != ev.LOOP]
        if pant:
            robust = any(getattr(o, "robust", "worst") != "nominal" for o in pant)
            rows = np.arange(N) if robust else np.arange(0, N, m)
            sub = designs[rows] if len(rows) < N else designs
            pspecs = list({o.output: ev.OutputSpec(o.output) for o in pant}.values())
            pev = ev.evaluate_outputs(sub, pspecs, pantograph_options=self.pantograph_options)
            pok = pev.converged.all(axis=1).to_numpy()
            for s in pspecs:
                full = np.full(N, np.nan)
                full[rows] = np.where(pok, pev.values[s.column].to_numpy(), np.nan)
                values[s.column] = full
            # a pantograph run that failed leaves NaN in its outputs: an objective that needs it fails,
            # a limit on it counts as violated; the damper's own figures of the point stay valid
        return values

    def _objective_values(self, per_point: dict[str, np.ndarray], ok_pt: np.ndarray, n: int,
                          yield_values: np.ndarray | None = None) -> np.ndarray:
        """Objectives (n, objectives) from the per-point values (n, m); NaN where a point failed."""
        obj = np.empty((n, len(self.objectives)))
        for j, o in enumerate(self.objectives):
            if o.output == YIELD:
                obj[:, j] = yield_values
                continue
            if o.output == "envelope_violation":
                vals = np.sqrt(sum(per_point[f"violation:{e}"] ** 2 for e in self._envelopes_of(o)))
            else:
                col = o.output if o.excitation is None else f"{o.output}@{o.excitation}"
                if col not in per_point:  # a pantograph objective not run on manufactured copies
                    obj[:, j] = np.nan
                    continue
                vals = per_point[col]
            obj[:, j] = _reduce(vals, o)
        obj[~ok_pt] = np.nan
        obj[~np.isfinite(obj)] = np.nan

        return obj

    def _constraint_values(self, designs, per_point, positions, used, ok_pt, n: int, m: int, yield_values=None,
                           copy_violation=None):
        """Constraint values (n, constraints), feasible <= 0 (values within CONSTRAINT_TOLERANCE
        above zero set to zero), and the raw constraint quantities [SI] for the details."""
        c = self.constraints
        details = {}
        cons = []
        P, D = positions if positions is not None else (designs.inlet_positions[::m], designs.inlet_diameters[::m])
        if c.ligament_min is not None:
            lig = ligament_widths(P, D, c.ligament_rows)
            details["ligament_m"] = lig
            cons.append((c.ligament_min - np.where(np.isfinite(lig), lig, 1.0)) / c.ligament_min)
        if c.stroke_clearance is not None:
            room = stroke_clearances(P, D, designs.params["s_a"][::m])
            details["stroke_clearance_m"] = room
            cons.append((c.stroke_clearance - room) / 1.0e-3)
        if c.max_chamber_pressure is not None or c.shim_stress_allowable is not None:
            pmax = (np.nanmax(np.stack([per_point[f"max_pressure@{e}"] for e in used]), axis=(0, 2)) if used
                    else np.zeros(n))
            details["max_pressure_Pa"] = pmax
            if c.max_chamber_pressure is not None:
                cons.append(pmax / c.max_chamber_pressure - 1.0)
        if c.shim_stress_allowable is not None:
            pc = np.nanmax(np.stack([per_point[f"compression_pressure@{e}"] for e in used]), axis=(0, 2))
            sigma = shim_stress(designs[::m], pc)
            details["shim_stress_Pa"] = sigma
            cons.append(sigma / c.shim_stress_allowable - 1.0)
        if c.stop_pressure_min is not None:
            p_stop = stop_pressures(designs[::m])
            details["stop_pressure_Pa"] = p_stop
            cons.append(1.0 - np.minimum(p_stop / c.stop_pressure_min, 10.0))  # inf (no stop): met, finite
        if c.working_point_x is not None:
            wp = working_point_clearances(P, D, c.working_point_x)
            details["working_point_clearance_m"] = wp
            if c.working_point_clearance is not None:
                cons.append((c.working_point_clearance - np.minimum(wp, 1.0)) / 1.0e-3)
        for lim in c.limits:
            vals = per_point[lim.column]
            allnan = ~np.isfinite(vals).any(axis=1)
            vals = np.where(allnan[:, None], np.inf if lim.max is not None else -np.inf, vals)
            if lim.max is not None:
                worst = np.nanmax(np.where(np.isfinite(vals), vals, -np.inf), axis=1)
                worst = np.where(allnan, np.inf, worst)
                details[f"{lim.column}[max]"] = worst
                cons.append((worst - lim.max) / max(abs(lim.max), 1e-12))
            if lim.min is not None:
                worst = np.nanmin(np.where(np.isfinite(vals), vals, np.inf), axis=1)
                worst = np.where(allnan, -np.inf, worst)
                details[f"{lim.column}[min]"] = worst
                cons.append((lim.min - worst) / max(abs(lim.min), 1e-12))
        if yield_values is not None:
            details["yield"] = yield_values
            if self.yield_settings.min_yield is not None:
                cons.append(yield_shortfall(yield_values, self.yield_settings.min_yield, copy_violation))
        con = np.stack(cons, axis=1) if cons else np.zeros((n, 0))
        con = np.where(np.isfinite(con) & ok_pt[:, None], con, FAILED_CONSTRAINT)
        con = np.where((con > 0.0) & (con <= CONSTRAINT_TOLERANCE), 0.0, con)  # at the bound: met

        return con, details

#: [N] scale of the copies' mean envelope violation in the yield constraint (:func:`yield_shortfall`)
YIELD_VIOLATION_SCALE = 1000.0


def yield_shortfall(yield_values, min_yield: float, copy_violation=None) -> np.ndarray:
    """The ``yield >= min_yield`` constraint (feasible <= 0): the relative shortfall
    ``(min_yield - yield) / min_yield``, and for a drawing short of it also ``v / (v + 1 kN)`` with
    ``v`` its copies' mean worst envelope violation [N]. Without that term every drawing none of
    whose copies passes scores the same 1, and a constrained NSGA-II (which ranks infeasible trials by
    their total violation) has no way towards the envelope; the term is in [0, 1), so it never
    makes a drawing that meets the yield infeasible nor one that misses it feasible."""
    y = np.asarray(yield_values, dtype=float)
    short = (min_yield - y) / min_yield
    if copy_violation is None:
        return short
    v = np.asarray(copy_violation, dtype=float)
    with np.errstate(invalid="ignore"):  # inf / inf where no copy was evaluated: taken as 1 below
        near = np.where(np.isfinite(v), v / (v + YIELD_VIOLATION_SCALE), 1.0)
    return np.where(short > 0.0, short + near, short)


def _reduce(vals: np.ndarray, o: Objective) -> np.ndarray:
    """Values (n, m) over the robust set -> (n,) by the objective's statistic."""
    if o.robust == "nominal":
        return vals[:, 0]
    if np.isnan(vals).any():
        bad = np.isnan(vals).any(axis=1)
        vals = np.where(bad[:, None], np.nan, vals)
    if o.robust == "worst":
        return vals.max(axis=1) if o.direction == "minimize" else vals.min(axis=1)
    if o.robust == "mean":
        return vals.mean(axis=1)
    q = o.quantile if o.direction == "minimize" else 1.0 - o.quantile
    return np.quantile(vals, q, axis=1)


def robust_reduce(vals: np.ndarray, objective: Objective) -> np.ndarray:
    """Public form of the robust reduction (n, m) -> (n,) used for the objectives."""
    return _reduce(np.asarray(vals, dtype=float), objective)


__all__ = ["YIELD", "YieldSettings", "expand_conditions", "BatchOutcome", "CONSTRAINT_TOLERANCE", "Constraints",
           "Evaluator", "FAILED_CONSTRAINT", "Objective", "OutputLimit", "TargetEnvelope", "pantograph_outputs",
           "robust_reduce", "shim_stress_per_pascal"]

"""The search problem of an ``optimize`` study: the validated file turned into a design space,
objectives, constraints and an evaluator (:mod:`workbench.optimization`), with every error naming
the study file and key."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from pathlib import Path

import numpy as np

from workbench.errors import InputError, StudyFileError
from workbench.optimization import (
    Constraints,
    DesignSpace,
    Evaluator,
    Objective,
    OutputLimit,
    TargetEnvelope,
    ToleranceSet,
    Values,
    Variable,
    YieldSettings,
    expand_conditions,
)
from workbench.studies.optimize.schema import BoundSpec, Config
from workbench.studies.schema import check_stroke

INTEGER_VARIABLES = ("inlet_count", "shim_count")
BASELINE = "baseline"


def _limit(lim: BoundSpec) -> OutputLimit:
    """An :class:`OutputLimit` in SI units (``output@excitation`` is accepted for the output); a
    ``baseline`` bound is a placeholder (+-inf) until :meth:`Problem._baseline_bounds` sets it."""
    output, excitation = lim.output, lim.excitation
    if "@" in output and excitation is None:
        output, excitation = output.split("@", 1)
    low, high = lim.bounds_si()
    return OutputLimit(output, excitation, math.inf if high == BASELINE else high,
                       -math.inf if low == BASELINE else low)


class Problem:
    """Everything the search needs, built from a validated config (errors name file and key)."""

    def __init__(self, config: Config, study_path: Path):
        self.config = config
        self.path = path = Path(study_path)
        self.baseline = config.design.build(path)
        self.space = self._space()
        self.excitations = {}      # as given: for re-evaluating proposals (dynamic solver)
        self.search_excitations = {}
        for name, ex in config.excitations.items():
            full = ex.build()
            check_stroke(self.baseline, full, path, f"excitations.{name}.amplitude_m")
            self.excitations[name] = full
            coarse = ex.model_copy(update={"samples_per_cycle": config.search.samples_per_cycle,
                                           "cycles": config.search.cycles})
            self.search_excitations[name] = coarse.build()
        self.envelopes = self._envelopes()
        self._excitation_specs = dict(config.excitations)
        self.objectives = []
        for k, o in enumerate(config.objectives):
            try:
                self.objectives.append(Objective(o.output, o.direction, o.excitation, tuple(o.envelopes), o.robust,
                                                 o.quantile, o.name))
            except InputError as exc:
                raise StudyFileError(path, f"objectives[{k}]", o.model_dump(exclude_none=True), str(exc)) from None
        c = config.constraints
        try:
            limits = tuple(_limit(lim) for lim in c.limits)
        except InputError as exc:
            raise StudyFileError(path, "constraints.limits", [lim.model_dump() for lim in c.limits], str(exc)) from None
        self.working_point_x = self._working_point_x()
        self.pressure_rating = self._pressure_rating()
        self.constraints = Constraints(c.ligament_min_m, c.ligament_rows, c.stroke_clearance_m,
                                       self.pressure_rating["limit_Pa"], c.shim_stress_allowable_Pa, limits,
                                       working_point_x=self.working_point_x,
                                       working_point_clearance=c.working_point_clearance_m,
                                       stop_pressure_min=c.stop_pressure_min_Pa)
        self.tolerances = self._tolerances()
        self.evaluator = self._evaluator()
        #: {limit column: (bound, value)} of the limits given as ``baseline`` [SI]
        self.baseline_bounds: dict[str, tuple[str, float]] = {}
        if any(BASELINE in (lim.max, lim.min) for lim in c.limits):
            self._baseline_bounds()
        self.seed_envelope = self._seed_envelope()

    def excitations_refined(self, factor: int) -> dict:
        """The excitations as given at ``factor`` times their samples per cycle (the resolution
        check of the sign-off)."""
        return {name: ex.model_copy(update={"samples_per_cycle": int(factor * ex.samples_per_cycle)}).build()
                for name, ex in self._excitation_specs.items()}

    def _tolerances(self, halve: str | None = None):
        """The tolerance set of the ``tolerances:`` section (deviations in SI units), with the
        tolerance ``halve`` at half its width (tolerance allocation); None without the section."""
        spec = self.config.tolerances
        if spec is None:
            return None
        dists = {}
        for name, p in spec.parameters.items():
            if name == halve:
                p = p.model_copy(update={k: (None if getattr(p, k) is None else
                                             (tuple(0.5 * b for b in p.bounds) if k == "bounds" else
                                              0.5 * getattr(p, k)))
                                         for k in ("tolerance", "std", "bounds")}
                                 | ({"values": tuple(0.5 * v for v in p.values)} if p.values else {}))
            try:
                dists[name] = p.to_distribution(0.0)
            except InputError as exc:
                raise StudyFileError(self.path, f"tolerances.parameters.{name}", p.model_dump(exclude_none=True),
                                     str(exc)) from None
        try:
            return ToleranceSet(dists)
        except InputError as exc:
            raise StudyFileError(self.path, "tolerances.parameters", sorted(spec.parameters), str(exc)) from None

    def tolerances_halved(self, name: str) -> ToleranceSet:
        """The tolerance set with tolerance ``name`` at half its width."""
        return self._tolerances(halve=name)

    def yield_settings(self, tolerances=None) -> YieldSettings | None:
        spec = self.config.tolerances
        if spec is None:
            return None
        return YieldSettings(tolerances or self.tolerances, samples=spec.samples, seed=spec.seed,
                             violation_tolerance=self.config.proposals.violation_tolerance_N,
                             min_yield=spec.min_yield)

    def _evaluator(self) -> Evaluator:
        config = self.config
        try:
            return Evaluator(self.space, self.objectives, self.constraints, excitations=self.search_excitations,
                             envelopes=self.envelopes, conditions=config.robust.conditions,
                             solver=config.search.solver, pantograph_options=self.pantograph_options,
                             yield_settings=self.yield_settings())
        except InputError as exc:
            raise StudyFileError(self.path, "objectives", [o.output for o in config.objectives], str(exc)) from None

    def _pressure_rating(self) -> dict:
        """The chamber-pressure limit and where it comes from: {"rated_Pa": the design's
        ``rated_pressure`` (inf: unrated), "provenance": of the rating, "limit_Pa": the limit the
        search applies (None: off), "source": "rated" | "study" | "off" | "unrated"}."""
        b = self.baseline
        rated = float(b.params["rated_pressure"][0]) if "rated_pressure" in b.params else math.inf
        prov = b.info["rated_pressure"].provenance if "rated_pressure" in b.info else ""
        given = self.config.constraints.max_chamber_pressure_Pa
        if given is None:
            return {"rated_Pa": rated, "provenance": prov, "limit_Pa": None, "source": "off"}
        if given == "rated":
            if not math.isfinite(rated):
                return {"rated_Pa": rated, "provenance": prov, "limit_Pa": None, "source": "unrated"}
            return {"rated_Pa": rated, "provenance": prov, "limit_Pa": rated, "source": "rated"}
        return {"rated_Pa": rated, "provenance": prov, "limit_Pa": float(given),
                "source": "rated" if float(given) == rated else "study"}

    def _working_point_x(self) -> float | None:
        """The damper's x at the pantograph's working height [m] (None if the pantograph model is
        not asked for: no comparison and no working-point clearance)."""
        c = self.config
        if not (c.pantograph.compare or c.constraints.working_point_clearance_m is not None):
            return None
        from workbench.pantograph import working_point

        try:
            return float(working_point(self.pantograph_options.get("params")).damper_x)
        except InputError as exc:
            raise StudyFileError(self.path, "pantograph.params", c.pantograph.params, str(exc)) from None

    def _baseline_bounds(self) -> None:
        """Replace the ``baseline`` bounds by the baseline's own worst value over the robust set
        (search resolution: the trials are measured the same way)."""
        with np.errstate(invalid="ignore"):  # the placeholder bounds (inf) give inf/inf in the constraints
            out = self.evaluator.evaluate_designs(self.expand(self.baseline), 1)
        limits = []
        for k, (spec, lim) in enumerate(zip(self.config.constraints.limits, self.constraints.limits)):
            new = {}
            for side, key in (("max", "max"), ("min", "min")):
                if getattr(spec, side) == BASELINE:
                    value = float(out.details[f"{lim.column}[{key}]"].iloc[0])
                    if not math.isfinite(value):
                        raise StudyFileError(self.path, f"constraints.limits[{k}].{side}", BASELINE,
                                             f"the baseline's {lim.column} could not be computed ({value})")
                    new[side] = value
                    self.baseline_bounds[f"{lim.column}[{key}]"] = (side, value)
            limits.append(dataclasses.replace(lim, **new))
        self.constraints = dataclasses.replace(self.constraints, limits=tuple(limits))
        self.evaluator = self._evaluator()

    @property
    def pantograph_options(self) -> dict:
        """Keyword arguments of the pantograph model (``pantograph:`` section)."""
        return self.config.pantograph.keyword_arguments(self.path, self.config.installation)

    def _space(self) -> DesignSpace:
        variables = []
        for name, spec in self.config.variables.items():
            try:
                if spec.catalogue:
                    vals = Values(choices=tuple(self._catalogue(name)))
                elif spec.choices is not None:
                    vals = Values(choices=tuple(spec.choices))
                else:
                    vals = Values(low=spec.low, high=spec.high, step=spec.step, integer=name in INTEGER_VARIABLES)
                variables.append(Variable(name, vals, each=spec.each))
            except InputError as exc:
                raise StudyFileError(self.path, f"variables.{name}", spec.model_dump(exclude_none=True), str(exc)) from None
        try:
            return DesignSpace(self.baseline, variables)
        except InputError as exc:
            raise StudyFileError(self.path, "variables", sorted(self.config.variables), str(exc)) from None

    def _catalogue(self, name: str) -> list[float]:
        """The stock sizes [m] a ``catalogue: true`` variable takes (diameters or thicknesses)."""
        cat = self.config.shim_catalogue
        what = "diameters" if name.endswith(".diameter") else "thicknesses" if name.endswith(".thickness") else None
        if what is None:
            raise InputError(f"catalogue: true applies to a shim's diameter or thickness (shim[k].diameter, "
                             f"crossover.thickness, ...), not {name!r}")
        if cat is None or not getattr(cat, what):
            raise InputError(f"catalogue: true needs shim_catalogue.{what} (the stock sizes) in the study")
        return cat.si(what)

    def _envelopes(self) -> list[TargetEnvelope]:
        out = []
        for k, spec in enumerate(self.config.envelopes):
            key = f"envelopes[{k}]"
            if spec.name is None:
                raise StudyFileError(self.path, f"{key}.name", None, "an envelope of a redesign study needs a name")
            if spec.excitation not in self.excitations:
                raise StudyFileError(self.path, f"{key}.excitation", spec.excitation,
                                     f"unknown excitation; one of {sorted(self.excitations)}")
            out.append(TargetEnvelope(spec.name, spec.excitation, spec.build(self.path, key)))
        names = [e.name for e in out]
        if len(set(names)) != len(names):
            raise StudyFileError(self.path, "envelopes", names, "envelope names must be distinct")
        return out

    def _seed_envelope(self) -> TargetEnvelope | None:
        seed = self.config.search.convex_seed
        if not seed.enabled:
            return None
        ext = [e for e in self.envelopes if e.envelope.branch == "extension"]
        if seed.envelope is not None:
            ext = [e for e in self.envelopes if e.name == seed.envelope]
            if not ext or ext[0].envelope.branch != "extension":
                raise StudyFileError(self.path, "search.convex_seed.envelope", seed.envelope,
                                     "must name an extension envelope of this study")
        return ext[0] if ext else None

    # ------------------------------------------------------------------------------------------
    def fingerprint(self) -> str:
        """Hash of what defines the search problem (a changed problem is a new optuna study)."""
        c = self.config
        dump = c.model_dump()
        keep = {k: dump[k] for k in ("design", "variables", "excitations", "envelopes", "robust",
                                     "objectives", "constraints")}
        # keys the shared sections added with their defaults do not change the problem: drop
        # them so that a journal written before the shared schema still resumes
        for env in keep["envelopes"]:
            for k, default in (("x_unit", "mm"), ("force_unit", "kN"), ("points", None)):
                if env.get(k) == default:
                    env.pop(k, None)
        if keep["constraints"].get("working_point_clearance_m") is None:
            keep["constraints"].pop("working_point_clearance_m", None)
        for lim in keep["constraints"]["limits"]:
            if lim.get("unit") is None:
                lim.pop("unit", None)
        uses_yield = any(o.output == "yield" for o in c.objectives)
        if c.tolerances is not None and (uses_yield or c.tolerances.min_yield is not None):
            # the yield steers the search (objective, constraint); the proposals' copies, the interval
            # and the sign-off yield are the report's
            keep["tolerances"] = {k: v for k, v in dump["tolerances"].items()
                                  if k not in ("proposal_samples", "max_proposal_samples", "conf_level",
                                                  "signoff_yield")}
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
                                 population_size=s.population_size, n_startup_trials=s.n_startup_trials,
                                 crossover=s.crossover)
        return BatchSearch(storage=self.storage_location(options), study_name=self.study_name(),
                           directions=self.directions(), metric_names=self.evaluator.objective_names,
                           sampler=sampler, suggest=self.space.suggest, evaluate=self.outcome, seed=seed,
                           study_attrs={"workbench_study": str(self.path), "constraints": self.evaluator.constraint_names},
                           accept_other_model=bool((options or {}).get("accept_other_model")))

    def expand(self, designs):
        """A batch of n designs repeated over the robust conditions (point-major)."""
        return expand_conditions(designs, self.evaluator.conditions)


def check(config: Config, path) -> None:
    """Everything that can be checked before a run: names, envelopes, the pantograph if needed
    (building the search problem raises a :class:`~workbench.errors.StudyFileError` naming the
    key)."""
    Problem(config, Path(path))

"""Study-file schema of the ``optimize`` kind (see the package docstring for the sections).

The shared sections (design, excitations, envelopes, limits, pantograph options) are the ones
of :mod:`workbench.studies.schema`; what only a redesign search has (variables, objectives,
robust set, constraints, search and proposal settings) is defined here. Cross-field checks that
need the files or the model are in :func:`check`.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, model_validator

from workbench.sensitivity.distributions import ParameterSpec
from workbench.studies.schema import (
    DesignSpec,
    EnvelopeSpec,
    ExcitationSpec,
    LimitSpec,
    PantographSpec,
    StudyConfig,
    StudyModel,
)


class VariableSpec(StudyModel):
    """Values of one design variable [SI units]: ``low``/``high`` (with ``step`` for a grid such as
    0.05 mm drills), or ``choices`` (e.g. shim stock); ``each``: one value per hole or shim."""

    low: float | None = None
    high: float | None = None
    step: float | None = Field(default=None, gt=0)
    choices: list[float] | None = Field(default=None, min_length=1)
    each: bool = False
    catalogue: bool = False  # a shim's diameter or thickness from the study's shim_catalogue

    @model_validator(mode="after")
    def _shape(self):
        if self.catalogue:
            if self.choices is not None or self.low is not None or self.high is not None or self.step is not None:
                raise ValueError("catalogue: true takes its choices from shim_catalogue; give no choices/low/high/step")
            return self
        if self.choices is None and (self.low is None or self.high is None):
            raise ValueError("give low and high (optionally step), or choices")
        if self.choices is not None and (self.low is not None or self.high is not None or self.step is not None):
            raise ValueError("give either choices or low/high/step, not both")
        if self.low is not None and self.high is not None and self.low > self.high:
            raise ValueError(f"`low <= high` must hold, but got (low={self.low!r}, high={self.high!r})")
        return self


class ObjectiveSpec(StudyModel):
    """An objective: a catalogue ``output`` (:func:`workbench.evaluation.output_catalogue`), its
    ``direction``, the ``excitation`` of a loop output, the ``envelopes`` of
    ``envelope_violation`` (default all) and the ``robust`` statistic over the conditions."""

    output: str
    direction: Literal["minimize", "maximize"] = "minimize"
    excitation: str | None = None
    envelopes: list[str] = Field(default_factory=list)
    robust: Literal["nominal", "worst", "mean", "quantile"] = "nominal"
    quantile: float = Field(default=0.9, gt=0, lt=1)
    name: str | None = None


class BoundSpec(LimitSpec):
    """A limit on an output (:class:`workbench.studies.schema.LimitSpec`) whose ``max`` or ``min``
    may also be ``baseline``: the baseline design's own value (worst over the robust set, at the
    search's resolution), e.g. ``{output: touchdown_velocity, max: baseline}``: no harder landing
    than the baseline."""

    max: float | Literal["baseline"] | None = None
    min: float | Literal["baseline"] | None = None

    @model_validator(mode="after")
    def _bounds(self):
        if self.max is None and self.min is None:
            raise ValueError("a limit needs `max`, `min` or both")
        for v in (self.max, self.min):
            if isinstance(v, float) and not math.isfinite(v):
                raise ValueError(f"limits must be finite numbers or 'baseline', got {v!r}")
        if isinstance(self.max, float) and isinstance(self.min, float) and not self.min < self.max:
            raise ValueError(f"`min < max` must hold, but got (min={self.min!r}, max={self.max!r})")
        if self.unit is not None:
            from workbench.errors import unknown_name_message
            from workbench.sensitivity.distributions import UNITS

            if self.unit not in UNITS:
                raise ValueError(unknown_name_message("unit", self.unit, UNITS))
        return self

    def bounds_si(self) -> tuple[float | str | None, float | str | None]:
        """``(min, max)`` in SI units; ``"baseline"`` and ``None`` (unbounded) as given."""
        from workbench.sensitivity.distributions import UNITS

        scale = 1.0 if self.unit is None else UNITS[self.unit][1]
        return tuple(v if v is None or v == "baseline" else v * scale for v in (self.min, self.max))


class ShimCatalogueSpec(StudyModel):
    """Stock shims: the outer ``diameters`` and ``thicknesses`` the workshop has, in ``unit``
    (default SI metres). A variable ``shim[k].diameter: {catalogue: true}`` takes the diameters as its
    choices (a point is snapped to the nearest stock size), ``shim[k].thickness`` the thicknesses."""

    diameters: list[float] = Field(default_factory=list)
    thicknesses: list[float] = Field(default_factory=list)
    unit: str | None = None

    def si(self, what: str) -> list[float]:
        from workbench.units import to_si

        return [to_si(v, "m", unit=self.unit, key=f"shim_catalogue.{what}") for v in getattr(self, what)]


class ConstraintSpec(StudyModel):
    """Manufacturing and strength constraints [SI units]; ``null`` switches one off.
    ``working_point_clearance_m``: no inlet-hole edge within this distance of the damper's x at
    the pantograph's working height (:func:`workbench.pantograph.working_point`).
    ``max_chamber_pressure_Pa``: ``rated`` (the default) is the design's ``rated_pressure``, the
    rating every study judges chamber pressure against; a number is the study's own limit (its
    report says it differs from the rating)."""

    ligament_min_m: float | None = Field(default=0.5e-3, ge=0)
    ligament_rows: int = Field(default=2, ge=1, le=12)
    stroke_clearance_m: float | None = 0.0
    max_chamber_pressure_Pa: float | Literal["rated"] | None = "rated"
    shim_stress_allowable_Pa: float | None = Field(default=None, gt=0)
    stop_pressure_min_Pa: float | None = Field(default=None, gt=0)  # the lift stop not reached below it
    working_point_clearance_m: float | None = Field(default=None, ge=0)
    limits: list[BoundSpec] = Field(default_factory=list)

    @model_validator(mode="after")
    def _pressure(self):
        v = self.max_chamber_pressure_Pa
        if isinstance(v, float) and not (math.isfinite(v) and v > 0):
            raise ValueError(f"max_chamber_pressure_Pa must be 'rated', null or a pressure > 0 Pa, got {v!r}")
        return self


class RobustSpec(StudyModel):
    """The robust set: parameter overrides per condition; the first is the nominal condition."""

    conditions: list[dict[str, float]] = Field(default_factory=lambda: [{}], min_length=1)


class SeedSpec(StudyModel):
    """The convex start (:func:`workbench.optimization.convex_seed.convex_seed`)."""

    enabled: bool = True
    envelope: str | None = None
    l1_weight: float = Field(default=1e-3, ge=0)
    centre_weight: float = Field(default=0.1, ge=0)
    storage_term: bool = True
    solver: Literal["CLARABEL", "SCS", "OSQP"] = "CLARABEL"


class LocalSpec(StudyModel):
    """The local stage after the sampler (:mod:`workbench.optimization.refine`): a pattern search
    over the drawing grid from ``incumbents`` distinct families at once, scored on ``copies``
    manufactured copies (common random numbers, their own Sobol' seed, not the sign-off's) by their
    smoothed yield (``score: yield``) or the mean of the lowest ``tail`` share of their requirement
    margins (``score: tail``), the drawing's own margins at full resolution, trying the copies'
    tolerance-centring moves with the grid neighbours (``centring``); each round ends when every family has stalled or ``max_evaluations`` drawings
    were scored. A round whose best drawing does not sign off (sequential yield at full
    resolution) is followed by a restart from the next distinct families (after ``extend_trials``
    more sampler trials), up to ``max_rounds``: the stated cap. The round's best family goes on
    into the next round when it was still gaining as the evaluations ran out (not stalled). A
    round's drawings near the sign-off are polished on ``polish_copies`` copies before it."""

    enabled: bool = False
    incumbents: int = Field(default=3, ge=1, le=20)
    copies: int = Field(default=32, ge=2, le=1024)
    tail: float = Field(default=0.05, gt=0, lt=1)
    first_step: int = Field(default=4, ge=1, le=64)
    max_evaluations: int = Field(default=1500, ge=10)
    max_rounds: int = Field(default=3, ge=1, le=50)
    extend_trials: int = Field(default=0, ge=0)
    # "yield": the copies' smoothed yield (refine.smoothed_yield); "tail": their lower-tail mean
    score: Literal["yield", "tail"] = "yield"
    centring: bool = True  # also try the tolerance-centring moves of the copies (refine.centring_points)
    # a round's drawings near the sign-off (POLISH_GATE of its yield) go on at a step of one grid point
    # on polish_copies copies simulated at the proposals' resolution (0: no polish), until they stall or
    # polish_evaluations drawings were scored
    polish_copies: int = Field(default=64, ge=0, le=4096)
    polish_evaluations: int = Field(default=120, ge=0)

    @model_validator(mode="after")
    def _copies(self):
        if self.copies & (self.copies - 1):
            raise ValueError(f"local copies must be a power of two (Sobol' points), got {self.copies}")
        if self.polish_copies and self.polish_copies & (self.polish_copies - 1):
            raise ValueError(f"local polish_copies must be 0 or a power of two (Sobol' points), got {self.polish_copies}")
        return self


class SearchSpec(StudyModel):
    """Sampler, budget, batch size, the damper solver and sampling during the search, storage."""

    sampler: Literal["auto", "tpe", "nsga2", "gp", "random"] = "auto"
    trials: int = Field(default=500, ge=1)
    batch_size: int = Field(default=50, ge=1, le=5000)
    population_size: int = Field(default=50, ge=2)
    # NSGA-II's crossover of the numerical variables: "uniform" swaps each value between two parents
    # (optuna's default); "sbx" (simulated binary) draws it near the parents' values, a local search
    # that moves e.g. d0 by a grid step or two towards the middle of its window
    crossover: Literal["uniform", "sbx"] = "uniform"
    n_startup_trials: int | None = Field(default=None, ge=1)
    solver: Literal["dynamic", "dynamic_single_pressure", "quasi_static"] = "dynamic"  # single pressure: eqs. (1)-(2) as printed
    samples_per_cycle: int = Field(default=250, ge=50, le=200000)
    cycles: int = Field(default=1, ge=1, le=50)
    storage: str | None = None
    study_name: str | None = None
    convex_seed: SeedSpec = Field(default_factory=SeedSpec)
    local: LocalSpec = Field(default_factory=LocalSpec)


class ToleranceSpec(StudyModel):
    """Manufacturing tolerances and the yield (:mod:`workbench.optimization.tolerances`).

    ``parameters``: one deviation distribution per kind (``d0``, ``inlet_diameter``,
    ``inlet_position``, ``outlet_diameter``, ``shim_thickness``), drawn independently for every
    hole and shim, in the vocabulary of the sensitivity parameters
    (:class:`workbench.sensitivity.distributions.ParameterSpec`) centred on the drawing value:
    ``{distribution: uniform, tolerance: 0.02, unit: mm}`` is +-0.02 mm,
    ``{distribution: uniform, bounds: [0, 0.05], unit: mm}`` an H-type band,
    ``{distribution: normal, tolerance: 0.05, sigmas: 3, unit: mm}``. ``samples``: manufactured
    copies per trial during the search, ``proposal_samples`` for the proposals and the baseline
    (powers of two, scrambled Sobol'; doubled while the interval straddles ``signoff_yield``, up to
    ``max_proposal_samples``); ``min_yield``: a constraint ``yield >= min_yield`` (the
    output ``yield`` is also an objective, ``direction: maximize``); ``conf_level`` of the
    Wilson interval; ``signoff_yield``: the yield the report judges each proposal against
    (0.95 by default; it does not steer the search)."""

    signoff_yield: float = Field(default=0.95, gt=0, le=1)  # the yield a sign-off asks for (report only)
    # the sign-off's copies double from proposal_samples until the interval lies on one side of
    # signoff_yield, at most to max_proposal_samples (then undecided: not signed)
    max_proposal_samples: int = Field(default=4096, ge=2, le=65536)
    parameters: dict[str, ParameterSpec] = Field(min_length=1)
    samples: int = Field(default=32, ge=2, le=4096)
    proposal_samples: int = Field(default=1024, ge=2, le=65536)
    seed: int = Field(default=1, ge=1)
    min_yield: float | None = Field(default=None, gt=0, le=1)
    conf_level: float = Field(default=0.95, gt=0, lt=1)

    @model_validator(mode="after")
    def _deviations(self):
        if self.max_proposal_samples < self.proposal_samples:
            raise ValueError(f"max_proposal_samples ({self.max_proposal_samples}) must be >= proposal_samples "
                             f"({self.proposal_samples})")
        for n in (self.samples, self.proposal_samples, self.max_proposal_samples):
            if n & (n - 1):
                raise ValueError(f"tolerance samples must be powers of two (Sobol' points), got {n}")
        for name, spec in self.parameters.items():
            if spec.nominal is not None or spec.relative_tolerance is not None:
                raise ValueError(f"tolerance {name!r}: a deviation from each drawing value takes `tolerance`, "
                                 "`std` or `bounds` (absolute), not `nominal` or `relative_tolerance`")
            if spec.resolved_distribution() == "loguniform":
                raise ValueError(f"tolerance {name!r}: a deviation cannot be log-uniform")
        return self


class ImportanceSpec(StudyModel):
    enabled: bool = True
    max_trials: int = Field(default=800, ge=10)
    evaluator: Literal["fanova", "ped_anova", "mean_decrease_impurity"] = "ped_anova"


class ProposalSpec(StudyModel):
    """How many proposals, from how many re-evaluated candidates; ``violation_tolerance_N``: an
    envelope violation below it counts as inside [N]; ``design_files``: write each proposal as a
    parameter file ``designs/P<k>.yaml``."""

    count: int = Field(default=3, ge=1, le=20)
    candidates: int = Field(default=12, ge=1, le=200)
    violation_tolerance_N: float = Field(default=1.0, ge=0)
    importance: ImportanceSpec = Field(default_factory=ImportanceSpec)
    design_files: bool = True


class Config(StudyConfig):
    kind: Literal["optimize"] = "optimize"
    design: DesignSpec = Field(default_factory=DesignSpec)
    variables: dict[str, VariableSpec] = Field(min_length=1)
    excitations: dict[str, ExcitationSpec] = Field(min_length=1)
    envelopes: list[EnvelopeSpec] = Field(default_factory=list)
    robust: RobustSpec = Field(default_factory=RobustSpec)
    objectives: list[ObjectiveSpec] = Field(min_length=1)
    constraints: ConstraintSpec = Field(default_factory=ConstraintSpec)
    search: SearchSpec = Field(default_factory=SearchSpec)
    proposals: ProposalSpec = Field(default_factory=ProposalSpec)
    pantograph: PantographSpec = Field(default_factory=PantographSpec)
    installation: str | None = None  # the pantograph installation file (relative to the study; default the shipped one)
    tolerances: ToleranceSpec | None = None
    shim_catalogue: ShimCatalogueSpec | None = None

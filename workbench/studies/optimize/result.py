"""What a run of an ``optimize`` study found: numbers, arrays and tables, no prose, no figures."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pandas as pd

from workbench.damper import DamperDesigns
from workbench.optimization import TargetEnvelope
from workbench.studies.optimize.schema import Config


@dataclasses.dataclass(frozen=True)
class Loop:
    """One simulated F-x loop (last cycle): ``x_m`` [m], ``force_N`` [N], ``v_m_s`` [m/s]."""

    label: str
    x_m: np.ndarray
    force_N: np.ndarray
    v_m_s: np.ndarray


@dataclasses.dataclass(frozen=True)
class SeedCurves:
    """The convex seed's inlet open-area schedule [m^2] against x [m]: needed (envelope centre
    line), allowed band, the continuous convex fit and the seed after rounding to drills."""

    x_m: np.ndarray
    needed_m2: np.ndarray
    allowed_min_m2: np.ndarray
    allowed_max_m2: np.ndarray
    fit_x_m: np.ndarray
    fitted_m2: np.ndarray
    rounded_m2: np.ndarray
    d0_m: float
    solver: str
    status: str


@dataclasses.dataclass(frozen=True)
class Result:
    """A redesign search and its proposals.

    Tables (SI units unless a column name says otherwise):

    - ``trials``: every finished trial (objectives, constraint values, parameters);
    - ``history``: complete trials: ``trial``, one column per objective, ``feasible``, ``pareto``;
    - ``pareto``: every feasible non-dominated trial (search resolution);
    - ``seed``: the convex seed's figures (search and full re-evaluation);
    - ``proposals``: baseline and proposals re-evaluated at full sampling (objectives,
      ``feasible``, ``ligament_m``, ``max_pressure_Pa``, ``shim_stress_Pa``, ``envelope_margin``,
      design summary in mm);
    - ``robust_set``: envelope violations [N] and peak extension force [kN] per condition;
    - ``lowering``: pantograph lowering figures of baseline, proposals and the linear damper;
    - ``raising``: pantograph raising figures (contact time [s], impact force [N]) of baseline and proposals;
    - ``criteria``: the sign-off table: one row per criterion (``criterion``, ``unit``, ``better``
      "lower"/"higher"/"", ``limit_min``, ``limit_max`` in ``unit``), a column per design
      (``baseline``, ``P1``, ...);
    - ``importances``: parameter importances for the first objective.
    """

    config: Config
    study_path: Path
    study_name: str
    storage: str
    baseline_name: str
    design_overrides: dict[str, tuple[float, float, str]]  # {name: (value, base, unit)} display units
    objective_names: list[str]
    objective_units: list[str]
    directions: list[str]
    constraint_names: list[str]
    constraint_tolerance: float  # constraint values (relative excess) up to this count as met [1]
    conditions: list[dict[str, float]]
    envelopes: list[TargetEnvelope]
    excitation_labels: dict[str, str]
    stats: dict[str, float]
    n_finished: int
    n_complete: int
    n_feasible: int
    trials: pd.DataFrame
    history: pd.DataFrame
    pareto: pd.DataFrame
    seed: pd.DataFrame | None
    seed_curves: SeedCurves | None
    seed_trial: int | None
    seed_trial_values: tuple[float, ...] | None
    baseline: DamperDesigns
    baseline_objectives: np.ndarray      # (objectives,) full re-evaluation
    baseline_feasible: bool
    proposals: pd.DataFrame
    proposal_labels: list[str]
    proposal_trials: list[int]
    proposal_designs: list[DamperDesigns]
    proposal_objectives: np.ndarray      # (proposals, objectives) full re-evaluation
    robust_set: pd.DataFrame
    loops: dict[str, list[Loop]]
    lowering: pd.DataFrame | None
    raising: pd.DataFrame | None
    yields: pd.DataFrame | None          # yield [1] of baseline and proposals, and with one tolerance halved
    search_x_step_m: float               # largest displacement step between samples of the search excitations [m]
    tolerance_sobol: pd.DataFrame | None  # Sobol' indices of each proposal's violation, summed per tolerance kind
    criteria: pd.DataFrame
    importances: pd.DataFrame | None
    importance_how: str
    design_files: dict[str, dict]       # {label: parameter-file mapping} (written by the report)
    working_point_x_m: float | None     # the damper's x at the pantograph's working height [m]
    baseline_bounds: dict[str, tuple[str, float]]  # {limit column: ("max"|"min", value [SI])} set from the baseline
    proposals_nearest: bool = False     # no trial was feasible: the proposals are the trials nearest to it
    #: the stated yield at the sign-off's and at the search's resolution (the same copies):
    #: design, samples, yield_full, yield_search, difference [1]
    yield_resolutions: pd.DataFrame | None = None
    #: per proposal its simplification (:class:`workbench.optimization.simplify.Simplified`), or
    #: None where the candidate did not meet every requirement as drawn
    simplified: list = dataclasses.field(default_factory=list)
    #: every candidate after simplification: trial, rank, meets_requirements, changes, family,
    #: proposal (index, -1: none), distance_to_family_lead, distance_to_P1, objectives (full)
    families: pd.DataFrame = dataclasses.field(default_factory=pd.DataFrame)
    n_families: int = 0                  # families among the candidates that meet every requirement
    check_samples: int | None = None     # copies of the yield requirement in the simplification
    signoff_samples_per_cycle: dict[str, int] = dataclasses.field(default_factory=dict)
    search_samples_per_cycle: int = 0
    resolution_check_samples_per_cycle: dict[str, int] = dataclasses.field(default_factory=dict)
    #: the chamber-pressure limit: rated_Pa, provenance, limit_Pa (None: off), source
    #: ("rated" | "study" | "off" | "unrated"; :meth:`Problem._pressure_rating`)
    pressure_rating: dict = dataclasses.field(default_factory=dict)
    signoff_x_step_m: float = float("nan")  # largest displacement step between samples at the sign-off's resolution [m]
    #: the local stage's record (:func:`~workbench.studies.optimize.adaptive.run_local`): rounds,
    #: stop, scored drawings; None when it is off
    local_stage: dict | None = None
    stop_reason: str = ""               # what ended the search: signed off, or which cap
    #: P1's trial values at an end of their range: (parameter, "low" | "high", value [SI])
    #: (:func:`workbench.optimization.refine.binding_parameters`)
    binding_parameters: list = dataclasses.field(default_factory=list)

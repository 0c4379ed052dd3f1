"""What a ``calibrate`` study computes (numbers and tables; the report turns them into words)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from workbench.damper import DamperDesigns
from workbench.identification import ModelFormAssessment
from workbench.studies.calibrate.data import BenchData
from workbench.studies.calibrate.schema import Config


@dataclass(frozen=True)
class Result:
    """The calibration of one design against bench tests.

    Attributes
    ----------
    config : Config
        The study file's settings (confidence, thresholds, solver, ...).
    design_name : str
        Name of the starting design.
    start_design : DamperDesigns
        The starting design (batch of one), with the provenance of its values.
    design_changes : dict name -> (value, base value, unit)
        Where the starting design differs from its base (SI units).
    data : BenchData
        The tests read, what each file held (format, metadata, units, rows dropped, conditions) and the
        warnings of the data and of its plausibility against the design.
    data_file : Path
        The (first) bench data file read.
    data_header : tuple of str
        Its metadata (``#`` comment lines of an SI file, the lines above a rig file's header), in order;
        empty when several files were read (each file's is in ``data``).
    n_tests, n_samples : int
        Tests and samples in the data file.
    time_sources : tuple of str
        Where each test's time came from (measured, sample rate, rebuilt).
    estimates, tests, stages, correlation, identifiability, fitted : pandas.DataFrame
        As :class:`workbench.identification.CalibrationResult` (forces in N, SI units);
        ``stages`` are the convex first pass's solves.
    recovery : pandas.DataFrame or None
        Estimates against the study's ``known_truth`` (:func:`workbench.identification.recovery_table`).
    calibrated_design : DamperDesigns
        The calibrated design (batch of one).
    calibrated_parameters : pandas.DataFrame
        Its parameter table (name, value, unit, provenance, description).
    messages : tuple of str
        What the calibration flagged, in order.
    optimizer : dict
        Counters and settings of the refinement (evaluations, residual variance, seconds, ...).
    start_choice : dict
        Where the refinement started and the weighted costs of both candidates.
    first_pass_error : pandas.DataFrame
        Per test: where the first pass's quasi-static error sits (``share`` of the squared error
        in ``sample_fraction`` of the samples, at ``x_low_m`` .. ``x_high_m`` [m]).
    last_hole_m : float
        Position of the last inlet hole of the design [m] (the cushion starts past it).
    solver : str
        The model form of the estimates and the calibrated design (the best ranked of those fitted).
    assessment : ModelFormAssessment
        Every form fitted, its residual checks and leave-one-out predictions, the ranking, the
        spread of the estimates between forms and the signed intervals
        (:func:`workbench.identification.assess_model_forms`). ``estimates`` carry the signed
        interval (``ci_low``, ``ci_high``; the Jacobian one as ``jacobian_ci_*``).
    """

    config: Config
    design_name: str
    start_design: DamperDesigns
    design_changes: dict
    data: BenchData
    data_file: Path
    data_header: tuple
    n_tests: int
    n_samples: int
    time_sources: tuple
    estimates: pd.DataFrame
    tests: pd.DataFrame
    stages: pd.DataFrame
    correlation: pd.DataFrame
    identifiability: pd.DataFrame
    fitted: pd.DataFrame
    recovery: pd.DataFrame | None
    calibrated_design: DamperDesigns
    calibrated_parameters: pd.DataFrame
    messages: tuple
    optimizer: dict
    start_choice: dict
    first_pass_error: pd.DataFrame
    last_hole_m: float
    solver: str
    assessment: ModelFormAssessment

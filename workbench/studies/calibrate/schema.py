"""The ``calibrate`` study file: its sections and the checks that need the data file or the design."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import Field, field_validator

from workbench.damper import DamperDesigns
from workbench.errors import InputError, StudyFileError
from workbench.identification import BenchTest, CalibrationParameter, calibration_parameters, read_bench_csv
from workbench.studies.schema import DesignSpec, StudyConfig, StudyModel

Solver = Literal["dynamic", "dynamic_single_pressure", "quasi_static"]


class ParameterSpec(StudyModel):
    """Starting value and bounds of one parameter (SI); each defaults from the design."""

    initial: float | None = None
    lower: float | None = None
    upper: float | None = None


class DataSpec(StudyModel):
    """The bench data file (relative to the study file), its sample rate [Hz] if it has no time
    column, and the time [s] at the start of each test that is simulated but not fitted."""

    path: str
    sample_rate_Hz: float | None = Field(default=None, gt=0)
    skip_initial_s: float = Field(default=0.0, ge=0)


class IdentifiabilitySpec(StudyModel):
    """Largest relative interval half-width, and the collinearity threshold of the Jacobian."""

    max_relative_ci: float = Field(default=0.5, gt=0)
    collinearity_tol: float = Field(default=1e-6, gt=0, lt=1)


class Config(StudyConfig):
    kind: Literal["calibrate"] = "calibrate"
    design: DesignSpec = Field(default_factory=DesignSpec)
    data: DataSpec
    parameters: dict[str, ParameterSpec | None] = Field(min_length=1)
    # one model form, or several to fit, check and rank (single pressure: eqs. (1)-(2) as printed)
    solver: Solver | list[Solver] = "dynamic"
    max_step_s: float = Field(default=1e-4, gt=0, le=1e-2)
    weighting: Literal["per_test", "uniform"] = "per_test"
    confidence: float = Field(default=0.95, gt=0, lt=1)
    identifiability: IdentifiabilitySpec = Field(default_factory=IdentifiabilitySpec)
    bootstrap: int = Field(default=0, ge=0, le=500)
    bootstrap_block_s: float = Field(default=0.0, ge=0)  # resampled blocks of residuals [s]; 0: one sample
    max_evaluations: int = Field(default=50, ge=2, le=1000)
    first_pass: bool = True
    known_truth: dict[str, float] | None = None

    @field_validator("solver")
    @classmethod
    def _forms(cls, v):
        if isinstance(v, list):
            if not v:
                raise ValueError("name at least one model form")
            if len(set(v)) != len(v):
                dup = next(f for f in v if v.count(f) > 1)
                raise ValueError(f"each model form at most once: {dup!r} is listed {v.count(dup)} times")
        return v

    @property
    def solvers(self) -> list[str]:
        """The model forms to fit, in the order given."""
        return list(self.solver) if isinstance(self.solver, list) else [self.solver]


def data_path(config: Config, study_path: Path) -> Path:
    """The bench data file, relative paths taken from the study file's folder."""
    p = Path(config.data.path)
    return p if p.is_absolute() else Path(study_path).parent / p


def parameter_specs(config: Config) -> dict:
    """The ``parameters`` section as {name: {initial, lower, upper}}."""
    return {k: ({} if v is None else v.model_dump()) for k, v in config.parameters.items()}


def _check_stroke(design: DamperDesigns, tests: list[BenchTest], path: Path) -> None:
    half = float(design.params["s_a"][0]) / 2
    for t in tests:
        k = int(np.argmax(np.abs(t.x)))
        if abs(t.x[k]) > half + 1e-12:
            raise StudyFileError(path, f"line {t.lines[k]}, column 'x_m'", float(t.x[k]),
                                 f"test {t.test_id!r} reaches |x| = {abs(t.x[k]):.6g} m, beyond the "
                                 f"design's half stroke s_a/2 = {half:.6g} m")


def load(config: Config, path: Path) -> tuple[DamperDesigns, list[BenchTest], list[CalibrationParameter], Path]:
    """The design, the bench tests, the calibration parameters and the data file; every error a
    :class:`StudyFileError` naming the study file and key, or the data file, line and column."""
    path = Path(path)
    design = config.design.build(path)
    file = data_path(config, path)
    if not file.is_file():
        raise StudyFileError(path, "data.path", config.data.path, f"bench data file {str(file)!r} not found")
    tests = read_bench_csv(file, sample_rate_Hz=config.data.sample_rate_Hz)
    _check_stroke(design, tests, file)
    specs = parameter_specs(config)
    for name, spec in specs.items():  # one by one, so that an error names its key
        try:
            calibration_parameters(design, {name: spec})
        except InputError as exc:
            raise StudyFileError(path, f"parameters.{name}", spec, str(exc)) from None
    try:
        params = calibration_parameters(design, specs)
    except InputError as exc:
        raise StudyFileError(path, "parameters", list(specs), str(exc)) from None
    for k, v in (config.known_truth or {}).items():
        if k not in config.parameters:
            raise StudyFileError(path, f"known_truth.{k}", v,
                                 f"not one of the calibrated parameters ({', '.join(config.parameters)})")
    return design, tests, params, file


def check(config: Config, path) -> None:
    """Cross-field checks at load time: the data file, the stroke, the parameter names."""
    load(config, Path(path))

"""The ``calibrate`` study file: its sections and the checks that need the data file or the design."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import Field, field_validator, model_validator

from workbench.damper import DamperDesigns
from workbench.errors import InputError, StudyFileError
from workbench.identification import CalibrationParameter, calibration_parameters
from workbench.identification.rig_files import CONDITIONS, Column, FileEntry, RigSpec
from workbench.studies.calibrate.data import BenchData, load_data
from workbench.studies.schema import DesignSpec, StudyConfig, StudyModel
from workbench.units import to_si

Solver = Literal["dynamic", "dynamic_single_pressure", "quasi_static"]


class ParameterSpec(StudyModel):
    """Starting value and bounds of one parameter (SI); each defaults from the design."""

    initial: float | None = None
    lower: float | None = None
    upper: float | None = None


Value = float | str | dict[str, float | str]  # a number in SI, "24.6 mm" or {value: 24.6, unit: mm}
Role = Literal["time", "displacement", "force", "velocity", "temperature", "pressure", "test_id"]


class ColumnSpec(StudyModel):
    """A rig file's column: its header (with or without the bracketed unit) and its unit if the header has none."""

    header: str = Field(min_length=1)
    unit: str | None = None


class ConditionsSpec(StudyModel):
    """Test conditions: oil temperature, displacement amplitude, excitation frequency (values with units)."""

    temperature: Value | None = None
    amplitude: Value | None = None
    frequency: Value | None = None

    @model_validator(mode="after")
    def _units(self):
        for name, value in self.stated().items():
            to_si(value, CONDITIONS[name], key=name)  # an InputError (a ValueError) names the key and the unit
        return self

    def stated(self) -> dict:
        return {k: getattr(self, k) for k in CONDITIONS if getattr(self, k) is not None}


class FileSpec(ConditionsSpec):
    """One rig file (or glob) with its test id and conditions."""

    path: str = Field(min_length=1)
    test_id: str | None = None


class SignSpec(StudyModel):
    """The rig's sign conventions (the workbench's: x grows as the damper extends, force positive in tension)."""

    extension: Literal["positive", "negative"] = "positive"
    force: Literal["tension positive", "compression positive"] = "tension positive"


class DataSpec(StudyModel):
    """The bench data: an SI file (``path``: test_id, t_s, x_m, F_N) or rig files (``files``, their ``columns``
    mapped or found by their names), relative to the study file; the sample rate [Hz] of files without time,
    and the time [s] at the start of each test that is simulated but not fitted."""

    path: str | None = None
    files: str | list[str | FileSpec] | None = None
    columns: dict[Role, str | ColumnSpec] | None = None
    delimiter: str | None = Field(default=None, min_length=1, max_length=1)
    decimal: Literal[".", ","] | None = None
    header_row: int | None = Field(default=None, ge=1)
    encoding: str | None = None
    sign: SignSpec = Field(default_factory=SignSpec)
    conditions: ConditionsSpec = Field(default_factory=ConditionsSpec)
    sample_rate_Hz: float | None = Field(default=None, gt=0)
    skip_initial_s: float = Field(default=0.0, ge=0)

    @model_validator(mode="after")
    def _one_form(self):
        if (self.path is None) == (self.files is None):
            raise ValueError("give either `path` (an SI bench file: test_id, t_s, x_m, F_N) or `files` (rig files, "
                             "with `columns`), not both or neither")
        rig_keys = [k for k in ("columns", "delimiter", "decimal", "header_row", "encoding") if getattr(self, k)]
        rig_keys += [k for k in ("sign", "conditions") if k in self.model_fields_set]
        if self.path is not None and rig_keys:
            raise ValueError(f"{', '.join(rig_keys)} describe rig files (`files`); the SI file of `path` needs none")
        if self.files is not None:
            missing = [r for r in ("displacement", "force") if r not in self.columns] if self.columns else []
            if missing:  # no columns at all: found by their names in each file's header
                raise ValueError(f"`columns` must map {' and '.join(missing)} (and time, or velocity) to the "
                                 "files' headers, e.g. columns: {time: 'Time [s]', displacement: 'Disp [mm]', "
                                 "force: 'Force [kN]'}")
        return self

    def rig_spec(self) -> RigSpec:
        """The rig-file description for :func:`workbench.identification.read_rig_data`."""
        files = [self.files] if isinstance(self.files, str) else list(self.files)
        entries = tuple(FileEntry(f) if isinstance(f, str) else FileEntry(f.path, f.test_id, f.stated())
                        for f in files)
        columns = {r: (ColumnSpec(header=c) if isinstance(c, str) else c) for r, c in (self.columns or {}).items()}
        return RigSpec(entries, {r: Column(c.header, c.unit) for r, c in columns.items()}, self.delimiter,
                       self.decimal, self.header_row, self.encoding, self.sign.extension, self.sign.force,
                       self.conditions.stated(), self.sample_rate_Hz)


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
    # default: both forms, so that an estimate that moves with the model form is never signed as if it did not
    solver: Solver | list[Solver] = Field(default_factory=lambda: ["dynamic", "dynamic_single_pressure"])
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


def parameter_specs(config: Config) -> dict:
    """The ``parameters`` section as {name: {initial, lower, upper}}."""
    return {k: ({} if v is None else v.model_dump()) for k, v in config.parameters.items()}


def load(config: Config, path: Path) -> tuple[DamperDesigns, BenchData, list[CalibrationParameter]]:
    """The design, the bench data and the calibration parameters; every error a :class:`StudyFileError`
    naming the study file and key, or (:class:`~workbench.identification.RigDataError`, every error of the
    data listed) the data file, line and column."""
    path = Path(path)
    design = config.design.build(path)
    data = load_data(config, path, design)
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
    return design, data, params


def check(config: Config, path) -> None:
    """Cross-field checks at load time: the data files against the design, the parameter names."""
    load(config, Path(path))

"""What a ``pantograph_compare`` study file may say: the pydantic ``Config`` and its cross-field checks."""

from __future__ import annotations

import warnings
from pathlib import Path
from typing import Literal

from pydantic import Field

from workbench.errors import StudyFileError
from workbench.pantograph import EXHAUSTS
from workbench.pantograph.installation import damper_stroke_problem
from workbench.pantograph.parameter_set import PantographParameters
from workbench.studies.schema import DesignSpec, PantographValue, StudyConfig, StudyModel, build_installation

#: claim thresholds and their defaults (what counts as reproducing a claim; the report quotes them)
CLAIM_THRESHOLDS = {
    "softer_impact_ratio": 0.9,     # claim 1: impact force at least 10 % lower
    "raising_time_ratio": 1.1,      # claim 1: time to contact and settle time at most 10 % longer
    "contact_std_ratio": 0.95,      # claim 2: contact-force std at least 5 % lower ...
    "in_band_gain_points": 1.0,     # ... at least 1 point more of the time in the normal band ...
    "actual_max_ratio": 0.95,       # ... and an actual maximum at least 5 % lower
    "half_low": 0.4,                # claim 3: lowering-time ratio in [half_low, half_high]
    "half_high": 0.6,
}


class DampersSpec(StudyModel):
    """The two dampers compared."""

    linear_C_N_s_per_m: float = Field(default=172e3, gt=0)
    linear_bidirectional: bool = False
    nonlinear: DesignSpec = Field(default_factory=DesignSpec)


class PantographSpec(StudyModel):
    """Overrides of the installation's parameters by name, written as in an installation file (a bare
    number in the key's unit, degrees for angles; or with its unit: ``"30 deg"``). The installation
    is the study's top-level ``installation:`` file; ``parameters`` is its older spelling here."""

    parameters: str | None = None
    overrides: dict[str, PantographValue] = Field(default_factory=dict)

    def build(self, study_path: Path, installation: str | None = None, key: str = "pantograph") -> PantographParameters:
        """The installation (relative to the study file; default the shipped one) with the overrides."""
        if installation is not None and self.parameters is not None:
            raise StudyFileError(study_path, f"{key}.parameters", self.parameters,
                                 f"the installation is given twice (also `installation: {installation}`); keep "
                                 "the top-level `installation`")
        given, where = (installation, "installation") if self.parameters is None else (self.parameters,
                                                                                       f"{key}.parameters")
        return build_installation(study_path, given, self.overrides, installation_key=where,
                                  overrides_key=f"{key}.overrides")


class RaisingSpec(StudyModel):
    t_end_s: float = Field(default=14.0, gt=0)
    dt_s: float = Field(default=1e-3, gt=0, le=5e-3)
    settle_band: float | None = Field(default=None, gt=0, lt=1, description="relative; default from the parameter file")
    impact_window_s: float | None = Field(default=None, gt=0)


class LoweringSpec(StudyModel):
    t_end_s: float = Field(default=6.0, gt=0)
    dt_s: float = Field(default=1e-3, gt=0, le=5e-3)
    clearance_m: float | None = Field(default=None, gt=0, description="default from the parameter file")
    clear_time_requirement_s: float | None = Field(default=None, gt=0)
    exhausts: list[Literal["lowering_throttle", "quick_exhaust"]] = Field(
        default_factory=lambda: list(EXHAUSTS),
        description="lowering paths run; the first decides claim 3 (the valve plate's throttle: a normal lowering)")


class CatenarySpec(StudyModel):
    """``model: finite_element`` (workbench.catenary's FE passage, the validated catenary) or
    ``model: stiffness`` (contact-point stiffness along the span: a quick lumped option)."""

    model: Literal["stiffness", "finite_element"] = "finite_element"
    damping_N_s_per_m: float = Field(default=0.0, ge=0, description="stiffness model: contact-point dashpot")
    parameter_set: str = "en50318"
    element_size_m: float = Field(default=0.25, gt=0)

    def options(self):
        """(catenary argument, extra keyword arguments) of :func:`workbench.pantograph.simulate_operation`."""
        if self.model == "stiffness":
            return "stiffness", {"catenary_damping": self.damping_N_s_per_m}
        return {"model": "finite_element", "parameter_set": self.parameter_set,
                "element_size_m": self.element_size_m}, {}


class OperationSpec(StudyModel):
    speed_km_h: float = Field(default=300.0, gt=0)
    speeds_km_h: list[float] = Field(default_factory=lambda: [250.0, 300.0, 350.0])
    dt_s: float = Field(default=1e-3, gt=0, le=2e-3)
    n_spans: int = Field(default=12, ge=2)
    skip_spans: int = Field(default=4, ge=0)
    band: float = Field(default=0.3, gt=0, lt=1, description="normal band: nominal mean force x (1 -/+ band)")
    lowpass_Hz: float = Field(default=20.0, gt=0)
    catenary: CatenarySpec = Field(default_factory=CatenarySpec, description="decides claim 2")
    cross_check: CatenarySpec | None = Field(default=None, description="the same runs on a second catenary, shown")


class SensitivitySpec(StudyModel):
    """Raising and lowering figures against the installation, one value at a time (the others at
    the parameter file's values): the damper's position at the working height (working height),
    the lever ratio (crank radius, scaled), the throttle sizes (conductances, scaled) and the wire's
    damping at the contact point."""

    enabled: bool = True
    working_heights_m: list[float] = Field(default_factory=lambda: [0.9, 1.5, 1.8])
    crank_radius_scales: list[float] = Field(default_factory=lambda: [0.9, 1.1])
    raising_throttle_scales: list[float] = Field(default_factory=lambda: [0.5, 2.0])
    lowering_throttle_scales: list[float] = Field(default_factory=lambda: [0.5, 2.0])
    contact_dampings_N_s_per_m: list[float] = Field(default_factory=lambda: [0.0])
    # the first-order bellows is gone: its time constants are refused with a pointer (check)
    vent_time_constants_s: list[float] | None = None
    fill_time_constants_s: list[float] | None = None


class Config(StudyConfig):
    kind: Literal["pantograph_compare"] = "pantograph_compare"
    dampers: DampersSpec = Field(default_factory=DampersSpec)
    pantograph: PantographSpec = Field(default_factory=PantographSpec)
    installation: str | None = Field(default=None, description="the pantograph installation file, relative to the "
                                     "study file (default: workbench/pantograph/parameters/dsa_representative.yaml)")
    raising: RaisingSpec = Field(default_factory=RaisingSpec)
    lowering: LoweringSpec = Field(default_factory=LoweringSpec)
    operation: OperationSpec = Field(default_factory=OperationSpec)
    sensitivity: SensitivitySpec = Field(default_factory=SensitivitySpec)
    claim_thresholds: dict[str, float] = Field(default_factory=dict,
                                               description="what counts as reproducing a claim (see the report)")

    def thresholds(self) -> dict[str, float]:
        """The claim thresholds: the defaults with the file's values over them."""
        return {**CLAIM_THRESHOLDS, **self.claim_thresholds}


def check(config: Config, path) -> None:
    """Cross-field checks: the installation and damper build and fit each other, spans, speeds, thresholds."""
    params = config.pantograph.build(Path(path), config.installation)
    design = config.dampers.nonlinear.build(Path(path), "dampers.nonlinear")
    fit = damper_stroke_problem(params, float(design.params["s_a"][0]))
    if fit is not None and fit.severity == "error":
        raise StudyFileError(path, "installation" if config.pantograph.parameters is None else "pantograph.parameters",
                             config.installation or config.pantograph.parameters or "(shipped)",
                             f"{fit.expected} (dampers.nonlinear)")
    if fit is not None:
        warnings.warn(f"{path}: {fit.expected}", stacklevel=2)
    op = config.operation
    if op.skip_spans >= op.n_spans:
        raise StudyFileError(path, "operation.skip_spans", op.skip_spans, f"must be below operation.n_spans = {op.n_spans}")
    for k, v in enumerate(op.speeds_km_h):
        if v <= 0:
            raise StudyFileError(path, f"operation.speeds_km_h[{k}]", v, "must be > 0 km/h")
    if not config.lowering.exhausts:
        raise StudyFileError(path, "lowering.exhausts", [], f"name at least one of {list(EXHAUSTS)}")
    unknown = set(config.claim_thresholds) - set(CLAIM_THRESHOLDS)
    if unknown:
        raise StudyFileError(path, "claim_thresholds", sorted(unknown),
                             f"unknown threshold names; known: {sorted(CLAIM_THRESHOLDS)}")
    s = config.sensitivity
    for key in ("vent_time_constants_s", "fill_time_constants_s"):
        if getattr(s, key):
            raise StudyFileError(path, f"sensitivity.{key}", getattr(s, key),
                                 "the bellows is no longer a first-order pressure law (pneumatic drive): vary "
                                 "sensitivity.raising_throttle_scales / lowering_throttle_scales instead")
    for key in ("crank_radius_scales", "raising_throttle_scales", "lowering_throttle_scales"):
        for k, v in enumerate(getattr(s, key)):
            if not v > 0:
                raise StudyFileError(path, f"sensitivity.{key}[{k}]", v, "must be > 0")

"""Study-file schema of ``en50318_validation`` and its sensitivity cases (what each one changes)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from pydantic import Field

from workbench.catenary import parameter_set_names
from workbench.errors import StudyFileError, unknown_name_message
from workbench.studies.schema import StudyConfig, StudyModel

__all__ = ["CatenaryRun", "Config", "SensitivityCase", "CASES", "SENSITIVITY_CASES", "DEFAULT_SENSITIVITY", "check"]


#: Uplift laws in words (the laws themselves: workbench.catenary.pantograph.UPLIFT_LAWS).
_LAW_WORDS = {"en50367_ac_upper": "the EN 50367 AC mean-force curve at the run's speed (en50367_ac_upper)"}


@dataclass(frozen=True)
class SensitivityCase:
    """One alternative input of the reference case, run (or post-processed) beside the adopted one.

    Attributes
    ----------
    stage : {"uplift", "catenary", "passage", "post"}
        Where it acts: the pantograph's uplift (batched with the adopted run), the catenary's
        parameters (its own run), the passage's numerics (its own run), or the post-processing of
        the adopted run (no run).
    settings : dict
        What it sets: ``uplift`` (a law name or a force [N]); catenary parameter names (and
        ``presag_mid_span_m`` [m], parabolic as in the parameter files; ``benchmark2015_masses``:
        the 2015 benchmark's dropper and clamp masses); ``contact_stiffness_N_per_m`` [N/m];
        ``central_spans`` [-] or ``filter_method``.
    """

    stage: str
    settings: dict

    @property
    def description(self) -> str:
        """What the case changes, in words, formatted from its settings."""
        s = self.settings
        if self.stage == "uplift":
            u = s["uplift"]
            return f"uplift: {_LAW_WORDS.get(u, u)}" if isinstance(u, str) else f"uplift: constant {u:g} N"
        if "presag_mid_span_m" in s:
            v = s["presag_mid_span_m"]
            return (f"contact-wire pre-sag {1e3 * v:g} mm at mid-span (parabolic, the 2015 benchmark's shape)"
                    if v else "no contact-wire pre-sag")
        if "steady_arms_hold_design_height" in s:
            return ("steady arms hold the contact wire at its design height" if s["steady_arms_hold_design_height"]
                    else "steady arms carry no static force (the wire dips at the supports)")
        if "dropper_slack" in s:
            return "droppers slack in compression" if s["dropper_slack"] else "droppers that also push (no slack)"
        if "benchmark2015_masses" in s:
            return "dropper and clamp masses of the 2015 benchmark"
        if "steady_arm_mass_kg" in s:
            return f"steady-arm mass {s['steady_arm_mass_kg']:g} kg at the contact wire"
        if "n_spans" in s:
            return f"{s['n_spans']} spans (assessed over the same number of central spans)"
        if "contact_stiffness_N_per_m" in s:
            return f"contact stiffness {s['contact_stiffness_N_per_m'] / 1e3:g} kN/m"
        if "central_spans" in s:
            return f"statistics over the {s['central_spans']} central spans"
        return {"one_way": "one-way Butterworth filter (forward only, a phase lag)",
                "ideal": "ideal (FFT brick-wall) filter at the cut-off"}[s["filter_method"]]


#: Every sensitivity case a study file may name. ``no_presag`` and ``steady_arms_hold`` are the
#: adopted inputs today (kept so that older study files validate: they are reported, not run).
CASES: dict[str, SensitivityCase] = {
    "uplift_en50367": SensitivityCase("uplift", {"uplift": "en50367_ac_upper"}),
    "uplift_mid_range": SensitivityCase("uplift", {"uplift": 115.0}),
    "presag_55mm": SensitivityCase("catenary", {"presag_mid_span_m": 0.055}),
    "no_presag": SensitivityCase("catenary", {"presag_mid_span_m": 0.0}),
    "free_steady_arms": SensitivityCase("catenary", {"steady_arms_hold_design_height": False}),
    "steady_arms_hold": SensitivityCase("catenary", {"steady_arms_hold_design_height": True}),
    "linear_droppers": SensitivityCase("catenary", {"dropper_slack": False}),
    "benchmark_masses": SensitivityCase("catenary", {"benchmark2015_masses": True}),
    "steady_arm_1kg": SensitivityCase("catenary", {"steady_arm_mass_kg": 1.0}),
    "spans_20": SensitivityCase("catenary", {"n_spans": 20}),
    "contact_stiffness_100kN": SensitivityCase("passage", {"contact_stiffness_N_per_m": 100e3}),
    "contact_stiffness_200kN": SensitivityCase("passage", {"contact_stiffness_N_per_m": 200e3}),
    "four_central_spans": SensitivityCase("post", {"central_spans": 4}),
    "one_way_filter": SensitivityCase("post", {"filter_method": "one_way"}),
    "ideal_filter": SensitivityCase("post", {"filter_method": "ideal"}),
}

#: Name -> description of every case (the public table of earlier versions, kept).
SENSITIVITY_CASES: dict[str, str] = {name: case.description for name, case in CASES.items()}

#: Cases run when a study file names none: every alternative except the two that are adopted.
DEFAULT_SENSITIVITY = [n for n in CASES if n not in ("no_presag", "steady_arms_hold")]


class CatenaryRun(StudyModel):
    """One catenary of the study and the speeds it is run at."""

    parameter_set: str = Field(description="name of a shipped catenary parameter set")
    speeds_kmh: list[float] | None = Field(default=None, min_length=1, description="default: the set's speeds")
    n_spans: int | None = Field(default=None, ge=3, description="override the number of spans")


class Config(StudyConfig):
    kind: Literal["en50318_validation"] = "en50318_validation"
    catenaries: list[CatenaryRun] = Field(
        default_factory=lambda: [CatenaryRun(parameter_set="en50318"), CatenaryRun(parameter_set="benchmark2015")],
        min_length=1,
    )
    element_size_m: float = Field(default=0.25, gt=0, le=5.0)
    time_step_s: float = Field(default=1e-3, gt=0, le=0.01)
    contact_stiffness_N_per_m: float = Field(default=50e3, gt=0)
    central_spans: int | None = Field(default=None, ge=1, description="default: the set's analysis.central_spans")
    sensitivity: list[str] = Field(default_factory=lambda: list(DEFAULT_SENSITIVITY))
    workers: int = Field(default=2, ge=1, le=64, description="processes running independent passages")
    convergence_check: bool = Field(
        default=False,
        description="rerun the reference case at its highest speed with half the element size and half the time step",
    )


def check(config: Config, path) -> None:
    """Cross-field checks: known parameter sets, positive speeds, known sensitivity cases."""
    names = parameter_set_names()
    for i, run in enumerate(config.catenaries):
        if run.parameter_set not in names:
            raise StudyFileError(path, f"catenaries[{i}].parameter_set", run.parameter_set,
                                 unknown_name_message("catenary parameter set", run.parameter_set, names))
        for j, v in enumerate(run.speeds_kmh or []):
            if not v > 0:
                raise StudyFileError(path, f"catenaries[{i}].speeds_kmh[{j}]", v, "must be > 0 km/h")
    for i, case in enumerate(config.sensitivity):
        if case not in CASES:
            raise StudyFileError(path, f"sensitivity[{i}]", case, unknown_name_message("sensitivity case", case, CASES))
    from workbench.catenary import load_parameter_set

    wanted = [config.central_spans or 0] + [CASES[c].settings.get("central_spans", 0) for c in config.sensitivity]
    for i, run in enumerate(config.catenaries):
        n = run.n_spans or load_parameter_set(run.parameter_set).catenary.n_spans
        if max(wanted) > n:
            raise StudyFileError(path, f"catenaries[{i}].n_spans", n,
                                 f"statistics over {max(wanted)} central spans need at least as many spans")

"""Study file of kind ``characteristic``.

::

    kind: characteristic
    name: j6h36_characteristic          # report folder reports/<name>/ (default: the file's stem)
    design: {base: J6H36-02-00, overrides: {d0: 0.7e-3}}   # workbench.studies.schema.DesignSpec
    excitation: {amplitude_m: 24.619e-3, frequency_Hz: 0.64, cycles: 2, samples_per_cycle: 2000}
    sweep: {velocity_amplitudes_m_s: [0.02, 0.05, 0.1, 0.15, 0.2, 0.3]}   # the paper's Fig. 9
    linear_damper: {C_N_s_m: 172e3, bidirectional: false}                # the conventional damper
    compare_readings: true              # the four readings of eq. (12): network x shielding law
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from workbench.errors import StudyFileError
from workbench.studies.schema import DesignSpec, ExcitationSpec, StudyConfig, StudyModel, check_stroke


class SweepSpec(StudyModel):
    """Velocity amplitudes [m/s] of the sweep (same amplitude as the nominal excitation)."""

    velocity_amplitudes_m_s: list[float] = Field(default=[0.02, 0.05, 0.1, 0.15, 0.2, 0.3], min_length=1)


class LinearSpec(StudyModel):
    """The conventional linear damper drawn beside the nonlinear one: ``C`` [N s/m]."""

    C_N_s_m: float = Field(default=172e3, gt=0)
    bidirectional: bool = False


class Config(StudyConfig):
    kind: Literal["characteristic"] = "characteristic"
    design: DesignSpec = Field(default_factory=DesignSpec)
    excitation: ExcitationSpec = Field(default_factory=lambda: ExcitationSpec(amplitude_m=24.619e-3, frequency_Hz=0.64))
    sweep: SweepSpec = Field(default_factory=SweepSpec)
    linear_damper: LinearSpec = Field(default_factory=LinearSpec)
    compare_readings: bool = True


def check(config: Config, path) -> None:
    """The design builds, the excitation stays inside the stroke, the sweep velocities are > 0."""
    design = config.design.build(path)
    check_stroke(design, config.excitation.build(), path, "excitation.amplitude_m")
    for k, va in enumerate(config.sweep.velocity_amplitudes_m_s):
        if va <= 0:
            raise StudyFileError(path, f"sweep.velocity_amplitudes_m_s[{k}]", va, "must be > 0 m/s")

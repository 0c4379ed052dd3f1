"""Study-file sections shared by several study kinds: the design and the excitation."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import Field, model_validator

from workbench.damper import DamperDesigns, load_design, make_batch, reference_design
from workbench.errors import InputError, StudyFileError
from workbench.excitation import Excitation, sinusoid
from workbench.studies.base import StudyModel

BUILTIN_DESIGNS = {"J6H36-02-00": reference_design}


class DesignSpec(StudyModel):
    """Which damper: a built-in parameter set or a parameter file, with overrides by name (SI)."""

    base: str = "J6H36-02-00"
    overrides: dict[str, float | list[float | None]] = Field(default_factory=dict)
    flow_network: Literal["physical", "literal"] = "physical"
    shielding: Literal["step", "partial"] = "step"
    Ce: float | str | None = Field(default=None, description='a number, "plate" or the path of an FEA table')
    Cw: float | str | None = Field(default=None, description='a number [m^4] or "plate"')

    def build(self, study_path: Path, key: str = "design") -> DamperDesigns:
        """The design (batch of one); errors name the study file and key path."""
        if self.base in BUILTIN_DESIGNS:
            base = BUILTIN_DESIGNS[self.base]()
        else:
            path = Path(self.base)
            path = path if path.is_absolute() else study_path.parent / path
            if not path.is_file():
                raise StudyFileError(study_path, f"{key}.base", self.base,
                                     f"neither a built-in design ({', '.join(BUILTIN_DESIGNS)}) nor an existing file")
            base = load_design(path)
        base = base.with_options(flow_network=self.flow_network, shielding=self.shielding)
        overrides = {k: (np.array([np.nan if a is None else a for a in v], dtype=float)[None, :]
                         if isinstance(v, list) else v) for k, v in self.overrides.items()}
        try:
            design = make_batch(base, overrides, n=1)
            return self._valve_coefficients(design, study_path, key)
        except InputError as exc:
            name = next((k for k in self.overrides if repr(k) in str(exc)), None)
            path = f"{key}.overrides" + (f".{name}" if name else "")
            raise StudyFileError(study_path, path, self.overrides.get(name) if name else self.overrides, str(exc)) from None


    def _valve_coefficients(self, design: DamperDesigns, study_path: Path, key: str) -> DamperDesigns:
        """Resolve ``Ce`` (number, "plate", table) and ``Cw`` (number, "plate") for eq. (17)."""
        from workbench.shim import resolve_ce, resolve_cw

        p = {k: float(design.params[k][0]) for k in ("r0", "r1", "r2", "r_s", "E", "nu")}
        geometry = (p["r0"], p["r1"], p["r2"], p["r_s"], design.shim_thicknesses[0], p["E"], p["nu"])
        values, sources = {}, {}
        for name, spec, resolve in (("Ce", self.Ce, resolve_ce), ("Cw", self.Cw, resolve_cw)):
            if spec is None:
                continue
            if isinstance(spec, str) and spec != "plate":
                path = Path(spec) if Path(spec).is_absolute() else study_path.parent / spec
                if name == "Cw" or not path.is_file():
                    raise StudyFileError(study_path, f"{key}.{name}", spec,
                                         'must be a number, "plate"' + (" or an existing table file" if name == "Ce" else ""))
                spec = str(path)
            value, source = resolve(spec, *geometry)
            values[name], sources[name] = float(np.asarray(value).ravel()[0]), source
        return make_batch(design, values, n=1, provenance=sources) if values else design


class SinusoidSpec(StudyModel):
    """A sinusoid: amplitude and either frequency or velocity amplitude (SI units in the key names)."""

    amplitude_m: float = Field(gt=0)
    frequency_Hz: float | None = Field(default=None, gt=0)
    velocity_amplitude_m_s: float | None = Field(default=None, gt=0)
    cycles: int = Field(default=1, ge=1, le=50)
    samples_per_cycle: int = Field(default=2000, ge=50, le=200000)

    @model_validator(mode="after")
    def _one_rate(self):
        if (self.frequency_Hz is None) == (self.velocity_amplitude_m_s is None):
            raise ValueError("give exactly one of frequency_Hz or velocity_amplitude_m_s")
        return self

    def build(self) -> Excitation:
        return sinusoid(amplitude=self.amplitude_m, frequency=self.frequency_Hz,
                        velocity_amplitude=self.velocity_amplitude_m_s, cycles=self.cycles,
                        samples_per_cycle=self.samples_per_cycle)


def check_stroke(design: DamperDesigns, excitation: Excitation, study_path: Path, key: str) -> None:
    half = float(design.params["s_a"][0]) / 2
    reach = float(np.max(np.abs(excitation.x)))
    if reach > half + 1e-12:
        raise StudyFileError(study_path, key, reach,
                             f"the excitation reaches |x| = {reach:.6g} m, beyond the damper's half stroke {half:.6g} m")

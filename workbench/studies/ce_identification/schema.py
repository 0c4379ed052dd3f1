"""The ``ce_identification`` study file: its sections and the checks that need the table or design."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import Field

from workbench.damper import DamperDesigns
from workbench.errors import InputError, StudyFileError
from workbench.shim import read_ce_table, resolve_ce, resolve_cw
from workbench.shim.stack import shim_stack_from_mapping
from workbench.studies.schema import DesignSpec, ExcitationSpec, StudyConfig, StudyModel, check_stroke

#: sec. 2.2.5.2: Ce = 0.3153, the mean of Table 1
PAPER_CE = 0.3153


class DamperCase(StudyModel):
    """One choice of Ce and Cw for the damper comparison: a number, "plate" or a table path."""

    label: str
    Ce: float | str
    Cw: float | str = "plate"
    flat_at: Literal["peak", "zero"] = "peak"
    reference: Literal["whole_face", "plateau"] = "whole_face"


def _default_cases():
    return [
        DamperCase(label=f"paper Ce ({PAPER_CE}), plate Cw", Ce=PAPER_CE, Cw="plate"),
        DamperCase(label="plate-theory Ce, plate Cw", Ce="plate", Cw="plate"),
    ]


class Config(StudyConfig):
    kind: Literal["ce_identification"] = "ce_identification"
    design: DesignSpec = Field(default_factory=DesignSpec)
    ce_table: str = "data/table1_ce.csv"
    ce_table_label: str = "the paper's Table 1"
    flat_at: list[Literal["peak", "zero"]] = Field(default=["peak", "zero"], min_length=1)
    references: list[Literal["whole_face", "plateau"]] = Field(default=["whole_face", "plateau"],
                                                               min_length=1)
    pressures_MPa: list[float] = Field(default=[0.5, 1.0, 1.5, 2.0, 2.5], min_length=1)
    profile_pressure_MPa: float = Field(default=1.0, gt=0)
    stack: Literal["free", "locked"] = "free"
    shear_coefficient: float = Field(default=5.0 / 6.0, gt=0)
    excitation: ExcitationSpec = Field(default_factory=lambda: ExcitationSpec(
        amplitude_m=24.619e-3, frequency_Hz=0.64, cycles=2))
    damper_cases: list[DamperCase] = Field(default_factory=_default_cases, min_length=1)
    # the compression stack as built (workbench.shim.stack.shim_stack_from_mapping); None: the design's
    shim_stack: dict | None = None
    stack_curve_MPa: list[float] = Field(default=[0.1, 0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0], min_length=2)


def shim_geometry(design: DamperDesigns):
    """(r0, r1, r2, r_s [m], shim thicknesses [m], E [Pa], nu [-]) of design 0."""
    p = design.params
    h = design.shim_thicknesses[0]
    h = h[np.isfinite(h)]
    return (float(p["r0"][0]), float(p["r1"][0]), float(p["r2"][0]), float(p["r_s"][0]), h,
            float(p["E"][0]), float(p["nu"][0]))


def coefficient_spec(value, study_path: Path):
    """A Ce/Cw spec from the study file: numbers as is, 'plate', or a path relative to the file."""
    if isinstance(value, str) and value.strip().lower() != "plate":
        p = Path(value)
        return str(p if p.is_absolute() else Path(study_path).parent / p)
    return value


def _check_case(config: Config, k: int, case: DamperCase, geom, path: Path) -> None:
    for key in ("Ce", "Cw"):
        try:
            if key == "Ce":
                resolve_ce(coefficient_spec(case.Ce, path), *geom, flat_at=case.flat_at, reference=case.reference)
            else:
                resolve_cw(coefficient_spec(case.Cw, path), *geom, reference=case.reference, stack=config.stack)
        except StudyFileError:
            raise  # a broken table: its own file, line and value
        except InputError as exc:
            raise StudyFileError(path, f"damper_cases[{k}].{key}", getattr(case, key), str(exc)) from None


def check(config: Config, path) -> None:
    """Cross-field checks at load time: the design, the stroke, the Ce table, each damper case."""
    path = Path(path)
    design = config.design.build(path)
    check_stroke(design, config.excitation.build(), path, "excitation.amplitude_m")
    table = Path(coefficient_spec(config.ce_table, path))
    if not table.is_file():
        raise StudyFileError(path, "ce_table", config.ce_table, f"Ce table file {str(table)!r} not found")
    read_ce_table(table)  # a broken table raises naming its file, line and column
    for k, p in enumerate(config.pressures_MPa):
        if not p > 0:
            raise StudyFileError(path, f"pressures_MPa[{k}]", p, "must be > 0 MPa")
    geom = shim_geometry(design)
    labels = set()
    for k, case in enumerate(config.damper_cases):
        if case.label in labels:
            raise StudyFileError(path, f"damper_cases[{k}].label", case.label, "labels must be unique")
        labels.add(case.label)
        _check_case(config, k, case, geom, path)
    if config.shim_stack is not None:
        try:
            shim_stack_from_mapping(config.shim_stack, youngs_modulus=geom[5], poisson_ratio=geom[6])
        except InputError as exc:
            raise StudyFileError(path, "shim_stack", config.shim_stack, str(exc)) from None
    for k, p in enumerate(config.stack_curve_MPa):
        if not p >= 0:
            raise StudyFileError(path, f"stack_curve_MPa[{k}]", p, "must be >= 0 MPa")

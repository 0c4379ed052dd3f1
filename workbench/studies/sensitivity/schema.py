"""What a ``kind: sensitivity`` study file may say, and the cross-field checks that resolve it into
a :class:`Plan` (the base design, the parameter distributions, excitations, envelopes, outputs
and limits in SI units) before anything runs or is written.

The shared sections (design, excitations, envelopes, limits, outputs, pantograph options) are
those of :mod:`workbench.studies.schema`; this module adds the method and the uncertainty
sections. Every error names the study file, the key path and the value.
"""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import Field, field_validator, model_validator

from workbench import evaluation as ev
from workbench.damper import DamperDesigns, make_batch
from workbench.damper.metrics import Envelope
from workbench.errors import InputError, StudyFileError, unknown_name_message
from workbench.excitation import Excitation
from workbench.sensitivity.distributions import UNITS, Distribution, ParameterSpec
from workbench.sensitivity.methods import ResolvedLimit
from workbench.studies.schema import (
    DesignSpec,
    EnvelopeSpec,
    ExcitationSpec,
    LimitSpec,
    OutputEntry,
    PantographSpec,
    StudyConfig,
    StudyModel,
)

_SOBOL_KEYS = {"N", "second_order", "convergence"}
_MORRIS_KEYS = {"trajectories", "levels"}


class MethodSpec(StudyModel):
    """``name``: sobol (``N`` base samples, a power of two; ``second_order``; ``convergence``) or
    morris (``trajectories``, ``levels``); both: ``bootstrap`` resamples, ``conf_level``,
    ``analysis_seed`` (default: the study seed + 1), ``wide_interval`` (warn when a bootstrap
    half-width of an index exceeds it: the precision the study is meant to give)."""

    name: Literal["sobol", "morris"] = "sobol"
    N: int | None = None
    second_order: bool | None = None
    convergence: bool | None = None
    trajectories: int | None = Field(default=None, ge=2)
    levels: int | None = Field(default=None, ge=2)
    bootstrap: int = Field(default=100, ge=10)
    conf_level: float = Field(default=0.95, gt=0, lt=1)
    analysis_seed: int | None = None
    wide_interval: float = Field(default=0.1, gt=0)

    @field_validator("analysis_seed")
    @classmethod
    def _seed(cls, s):
        if s is not None and s <= 0:
            raise ValueError(f"analysis_seed must be a positive integer (SALib treats 0 as 'no seed'), got {s}")
        return s

    @model_validator(mode="after")
    def _fits_method(self):
        given = {k for k in self.model_fields_set if getattr(self, k) is not None}
        if self.name == "sobol":
            wrong = given & _MORRIS_KEYS
            if wrong:
                raise ValueError(f"{sorted(wrong)} apply to the morris method only; this study uses sobol")
        else:
            wrong = given & _SOBOL_KEYS
            if self.second_order:
                raise ValueError("second-order indices need the sobol method; morris screening gives mu* and "
                                 "sigma only")
            if wrong:
                raise ValueError(f"{sorted(wrong)} apply to the sobol method only; this study uses morris")
        return self

    @property
    def base_samples(self) -> int:
        return self.N if self.N is not None else 256

    @property
    def with_second_order(self) -> bool:
        return bool(self.second_order)

    @property
    def with_convergence(self) -> bool:
        return True if self.convergence is None else bool(self.convergence)


class BandSpec(StudyModel):
    """The F-x band: ``bins`` displacement bins per branch, ``quantiles`` (low, high), at most
    ``max_designs`` sample designs (default all the independent ones)."""

    bins: int = Field(default=60, ge=4, le=2000)
    quantiles: tuple[float, float] = (0.05, 0.95)
    max_designs: int | None = Field(default=None, ge=2)

    @field_validator("quantiles")
    @classmethod
    def _q(cls, q):
        if not (0 < q[0] < q[1] < 1):
            raise ValueError(f"band quantiles must satisfy 0 < low < high < 1, got {list(q)}")
        return q


class UncertaintySpec(StudyModel):
    """Uncertainty propagation from the Sobol samples: output ``quantiles``, ``histogram_bins``,
    the F-x ``band`` (``band: null`` to skip it)."""

    enabled: bool = True
    quantiles: tuple[float, ...] = (0.05, 0.25, 0.5, 0.75, 0.95)
    histogram_bins: int = Field(default=30, ge=5, le=500)
    band: BandSpec | None = BandSpec()

    @field_validator("quantiles")
    @classmethod
    def _q(cls, q):
        if not q or any(not 0 < p < 1 for p in q) or list(q) != sorted(set(q)):
            raise ValueError(f"quantiles must be increasing, distinct and in (0, 1), got {list(q)}")
        return q


class Config(StudyConfig):
    """A ``kind: sensitivity`` study file (schema in :mod:`workbench.studies.sensitivity`)."""

    kind: Literal["sensitivity"] = "sensitivity"
    design: DesignSpec = Field(default_factory=DesignSpec)
    solver: Literal["dynamic", "dynamic_single_pressure", "quasi_static"] = "dynamic"  # single pressure: eqs. (1)-(2) as printed
    chunk_size: int = Field(default=2048, ge=1)
    excitations: dict[str, ExcitationSpec] = Field(min_length=1)
    nominal_excitation: str | None = None
    # {name: ParameterSpec mapping}; each entry is validated in check() so that errors name the
    # parameter (the shared loader drops capitalised key-path parts such as T or Cd1)
    parameters: dict[str, Any] = Field(min_length=1)
    outputs: list[str | OutputEntry] = Field(min_length=1)
    envelopes: dict[str, EnvelopeSpec] = {}
    limits: list[LimitSpec] = []
    method: MethodSpec = MethodSpec()
    uncertainty: UncertaintySpec = UncertaintySpec()
    pantograph: PantographSpec = PantographSpec()
    installation: str | None = None  # the pantograph installation file (relative to the study; default the shipped one)
    write_samples: bool = False

    @field_validator("seed")
    @classmethod
    def _seed(cls, s):
        if s <= 0:
            raise ValueError(f"seed must be a positive integer (SALib treats seed 0 as 'no seed'), got {s}")
        return s


# =============================================================================================
# Cross-field checks: resolve the study into a plan (before anything is written)
# =============================================================================================
@dataclasses.dataclass(frozen=True)
class Plan:
    """A checked study, everything in SI units.

    Attributes
    ----------
    base : the design every sample starts from (batch of one; overrides, Ce and Cw applied)
    unmodified : the base parameter set before the study's overrides, Ce and Cw
    names, specs, distributions : the varied parameters, their study-file form, their distributions
    excitations : {name: Excitation}; ``nominal_excitation`` names the one of the F-x band
    envelopes : {name: Envelope} [m, N]; ``envelope_excitation`` {name: excitation it is checked at}
    outputs : the output columns (:class:`workbench.evaluation.OutputSpec`)
    limits : the limits in SI units
    """

    base: DamperDesigns
    unmodified: DamperDesigns
    names: tuple[str, ...]
    specs: tuple[ParameterSpec, ...]
    distributions: tuple[Distribution, ...]
    excitations: dict[str, Excitation]
    envelopes: dict[str, Envelope]
    envelope_excitation: dict[str, str]
    outputs: tuple[ev.OutputSpec, ...]
    limits: tuple[ResolvedLimit, ...]
    nominal_excitation: str

    @property
    def columns(self) -> list[str]:
        return [o.column for o in self.outputs]

    @property
    def units(self) -> dict[str, str]:
        """{output column: SI unit}."""
        return {o.column: o.unit for o in self.outputs}


def _fail(path, key, value, msg):
    raise StudyFileError(path, key, value, msg)


def parameter_spec(raw, path, key: str) -> ParameterSpec:
    """Validate one ``parameters.<name>`` entry; errors carry the full key path."""
    from workbench.studies.base import validate

    if isinstance(raw, (list, tuple)) and len(raw) == 2:
        raw = {"bounds": list(raw)}  # shorthand: `T: [20, 70]` is uniform bounds
    if not isinstance(raw, dict):
        _fail(path, key, raw, "a parameter needs a mapping such as {bounds: [low, high]} or "
                              "{distribution: normal, tolerance: 0.02, unit: mm}")
    try:
        return validate(ParameterSpec, raw, path)
    except StudyFileError as exc:
        raise StudyFileError(path, key + (f".{exc.key_path}" if exc.key_path else ""), exc.value,
                             exc.message) from None


def parameter_unit(base: DamperDesigns, name: str) -> str:
    """SI unit of a design parameter (indexed hole and shim entries are lengths)."""
    from workbench.shim.variation import is_stack_name, stack_parameter_unit

    if is_stack_name(name):  # a shim of a stack as built (workbench.shim.variation)
        return stack_parameter_unit(name)
    info = base.info.get(name)
    return info.unit if info is not None else "m"


_GROUP_MEMBERS = {"d1": r"inlet_diameters\[\d+\]", "h": r"(h\d+|shim_thicknesses\[\d+\])"}
_ARRAY_NAMES = ("inlet_positions", "inlet_diameters", "outlet_diameters", "shim_thicknesses")


def _base_designs(config: Config, path: Path) -> tuple[DamperDesigns, DamperDesigns]:
    """The design the samples start from and the parameter set before the study changed it."""
    try:
        base = config.design.build(path, "design")
        plain = config.design.model_copy(update={"overrides": {}, "Ce": None, "Cw": None}).build(path, "design")
    except (OSError, KeyError, TypeError) as exc:  # e.g. base: '' (the study's folder) or a broken file
        _fail(path, "design.base", config.design.base, f"cannot load this parameter file: {exc}")
    return base, plain


def _distribution(config: Config, base: DamperDesigns, name: str, raw, path: Path):
    """One varied parameter: its spec and distribution, checked against the design."""
    key = f"parameters.{name}"
    valid = [n for n in base.names() if n not in _ARRAY_NAMES]
    if name in config.design.overrides:
        _fail(path, key, name, f"{name!r} is both fixed (design.overrides.{name}) and varied")
    if name not in valid:
        from workbench.pantograph.installation_schema import SCHEMA as INSTALLATION_KEYS

        if name in INSTALLATION_KEYS:
            _fail(path, key, name, f"{name!r} is a value of the pantograph installation, not of the damper: this study "
                                   "samples the damper's parameters; set it in `pantograph.params` (units as in an "
                                   "installation file: 76 or '76 deg' for an angle) or in the `installation` file")
        _fail(path, key, name, unknown_name_message("design parameter", name, valid))
    spec = parameter_spec(raw, path, key)
    unit = parameter_unit(base, name)
    if spec.unit is not None and spec.si_unit != unit:
        _fail(path, f"{key}.unit", spec.unit, f"{name!r} is in {unit!r}; unit {spec.unit!r} is in {spec.si_unit!r}")
    try:
        dist = spec.to_distribution(float(base.value(name)[0]))
    except InputError as exc:
        _fail(path, key, spec.model_dump(exclude_none=True), str(exc))
    lo, hi = dist.support
    try:
        make_batch(base, {name: np.array([lo, hi])})
    except InputError as exc:
        _fail(path, key, [lo, hi], f"the distribution reaches non-physical values over its support "
                                  f"[{lo:.6g}, {hi:.6g}] (inverse CDF at u = 1e-9 and 1 - 1e-9): {exc}")
    return spec, dist


def _parameters(config: Config, base: DamperDesigns, path: Path):
    names, specs, dists = [], [], []
    for name, raw in config.parameters.items():
        spec, dist = _distribution(config, base, name, raw, path)
        names.append(name)
        specs.append(spec)
        dists.append(dist)
    for group, pattern in _GROUP_MEMBERS.items():
        members = [n for n in names if re.fullmatch(pattern, n)]
        if group in names and members:
            _fail(path, f"parameters.{members[0]}", members[0],
                  f"{members[0]!r} overlaps {group!r} (which sets every one of them); vary one or the other")
    return names, specs, dists


def _check_method(config: Config, names: list[str], path: Path) -> None:
    n_base = config.method.N
    if n_base is not None and (n_base < 8 or n_base & (n_base - 1)):
        lo = 2 ** max(3, int(math.floor(math.log2(max(n_base, 1)))))
        _fail(path, "method.N", n_base, f"N must be a power of two >= 8 (Sobol' sequences are balanced only then); "
                                        f"use {lo} or {2 * lo}")
    if config.method.name == "sobol" and config.method.with_second_order and len(names) < 2:
        _fail(path, "method.second_order", True, "second-order indices need at least two parameters")


def _excitations(config: Config, base: DamperDesigns, names, dists, path: Path):
    excitations = {}
    half = float(np.min(base.params["s_a"])) / 2.0
    for name, spec in config.excitations.items():
        try:
            excitations[name] = spec.build()
        except InputError as exc:
            _fail(path, f"excitations.{name}", spec.model_dump(exclude_none=True), str(exc))
        if spec.amplitude_m > half + 1e-12:
            _fail(path, f"excitations.{name}.amplitude_m", spec.amplitude_m,
                  f"the excitation reaches beyond the half stroke s_a/2 = {half:.6g} m")
    if "s_a" in names:
        lo = dists[names.index("s_a")].support[0]
        amp = max(s.amplitude_m for s in config.excitations.values())
        if lo / 2 < amp:
            _fail(path, "parameters.s_a", lo, f"the stroke can fall to {lo:.6g} m, below twice the excitation "
                                              f"amplitude {amp:.6g} m")
    nominal = config.nominal_excitation or next(iter(config.excitations))
    if nominal not in excitations:
        _fail(path, "nominal_excitation", nominal, unknown_name_message("excitation", nominal, excitations))
    return excitations, nominal


def _envelopes(config: Config, excitations, nominal: str, path: Path):
    envelopes, at = {}, {}
    for name, spec in config.envelopes.items():
        envelopes[name] = spec.build(path, f"envelopes.{name}")
        e = spec.excitation or nominal
        if e not in excitations:
            _fail(path, f"envelopes.{name}.excitation", e, unknown_name_message("excitation", e, excitations))
        at[name] = e
    return envelopes, at


def _as_list(excitation) -> list[str]:
    return [excitation] if isinstance(excitation, str) else list(excitation or [])


def _envelope_outputs(entry: OutputEntry, key: str, envelopes, at, excitations, path) -> list[ev.OutputSpec]:
    if not envelopes:
        _fail(path, key, entry.metric, "envelope_violation needs a target envelope: add an `envelopes` "
                                       "table to the study")
    out = []
    for env in [entry.envelope] if entry.envelope else list(envelopes):
        if env not in envelopes:
            _fail(path, f"{key}.envelope", env, unknown_name_message("envelope", env, envelopes))
        for e in _as_list(entry.excitation) or [at[env]]:
            if e not in excitations:
                _fail(path, f"{key}.excitation", e, unknown_name_message("excitation", e, excitations))
            label = "envelope_violation" if len(envelopes) == 1 else f"envelope_violation_{env}"
            out.append(ev.OutputSpec(entry.metric, excitation=e, envelope=env, name=entry.name or f"{label}@{e}"))
    return out


def _output_entry(raw, key: str, catalogue, envelopes, at, excitations, path) -> list[ev.OutputSpec]:
    """The output columns one ``outputs[i]`` entry asks for."""
    short = isinstance(raw, str)  # `metric@excitation`: errors point at the entry itself
    if short:
        metric, _, exc_name = raw.partition("@")
        entry = OutputEntry(metric=metric, excitation=exc_name or None)
    else:
        entry = raw
    if entry.metric not in catalogue:
        _fail(path, key if short else f"{key}.metric", entry.metric,
              unknown_name_message("output", entry.metric, catalogue) + " (full table: output_catalogue.md)")
    if catalogue[entry.metric].source != ev.LOOP:
        if entry.excitation is not None:
            _fail(path, key, entry.excitation, f"output {entry.metric!r} comes from the "
                                               f"{catalogue[entry.metric].source} and takes no excitation")
        return [ev.OutputSpec(entry.metric, name=entry.name)]
    if entry.metric == "envelope_violation":
        return _envelope_outputs(entry, key, envelopes, at, excitations, path)
    if entry.envelope is not None:
        _fail(path, f"{key}.envelope", entry.envelope, f"output {entry.metric!r} takes no envelope")
    excs = _as_list(entry.excitation) or list(excitations)
    if entry.name and len(excs) > 1:
        _fail(path, f"{key}.name", entry.name, f"a name fits one column; this entry makes {len(excs)} "
                                               f"(one per excitation {excs})")
    for e in excs:
        if e not in excitations:
            _fail(path, key if short else f"{key}.excitation", e, unknown_name_message("excitation", e, excitations))
    return [ev.OutputSpec(entry.metric, excitation=e, name=entry.name) for e in excs]


def _outputs(config: Config, envelopes, at, excitations, path: Path) -> list[ev.OutputSpec]:
    catalogue = ev.output_catalogue()
    outputs: list[ev.OutputSpec] = []
    for i, raw in enumerate(config.outputs):
        outputs += _output_entry(raw, f"outputs[{i}]", catalogue, envelopes, at, excitations, path)
    columns = [o.column for o in outputs]
    for i, c in enumerate(columns):
        if columns.index(c) != i:
            _fail(path, "outputs", c, f"output column {c!r} appears twice")
    return outputs


def _limits(config: Config, outputs: list[ev.OutputSpec], path: Path) -> list[ResolvedLimit]:
    columns = [o.column for o in outputs]
    limits = []
    for i, lim in enumerate(config.limits):
        key = f"limits[{i}]"
        column = lim.output if lim.excitation is None else f"{lim.output}@{lim.excitation}"
        if column not in columns:
            _fail(path, f"{key}.output", column, unknown_name_message("output column", column, columns))
        unit = outputs[columns.index(column)].unit
        if lim.unit is not None and UNITS[lim.unit][0] != unit:
            _fail(path, f"{key}.unit", lim.unit, f"{column!r} is in {unit!r}; {lim.unit!r} is in {UNITS[lim.unit][0]!r}")
        low, high = lim.bounds_si()
        limits.append(ResolvedLimit(column, low, high, lim.unit, key))
    if config.method.name == "morris" and config.limits:
        _fail(path, "limits", [lim.output for lim in config.limits],
              "limits are checked on the propagated uncertainty, which needs the sobol method "
              "(Morris trajectories sample a grid, not the distributions)")
    return limits


def build_plan(config: Config, path: str | Path) -> Plan:
    """Resolve and check the study against the model; raise StudyFileError(file, key, value)."""
    path = Path(path)
    base, unmodified = _base_designs(config, path)
    names, specs, dists = _parameters(config, base, path)
    _check_method(config, names, path)
    excitations, nominal = _excitations(config, base, names, dists, path)
    envelopes, at = _envelopes(config, excitations, nominal, path)
    outputs = _outputs(config, envelopes, at, excitations, path)
    limits = _limits(config, outputs, path)
    return Plan(base, unmodified, tuple(names), tuple(specs), tuple(dists), excitations, envelopes, at,
                tuple(outputs), tuple(limits), nominal)


def check(config: Config, path) -> None:
    """Cross-field checks the loader runs before anything is written."""
    try:
        build_plan(config, path)
        config.pantograph.keyword_arguments(path, config.installation)  # the installation and its overrides
    except StudyFileError:
        raise
    except (InputError, ValueError, TypeError, KeyError, ArithmeticError, OSError) as exc:  # a last net
        raise StudyFileError(path, "", type(exc).__name__, f"cannot set up the study: {exc}") from None
    except Exception as exc:  # e.g. a YAML error in a parameter file the design section points to
        if type(exc).__module__.split(".")[0] in ("yaml", "pydantic", "pydantic_core"):
            raise StudyFileError(path, "", type(exc).__name__, f"cannot set up the study: {exc}") from None
        raise

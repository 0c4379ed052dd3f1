"""Sensitivity and uncertainty studies (``kind: sensitivity``) with SALib.

A study file names the parameters to vary (any name :func:`workbench.damper.make_batch`
accepts, each with a distribution, :mod:`workbench.sensitivity.distributions`), the outputs
(:mod:`workbench.studies.evaluation`'s catalogue, at the excitations listed in the file) and the
method:

- **Sobol** (``SALib.sample.sobol`` / ``SALib.analyze.sobol``): first-order ``S1``, total ``ST``
  and optionally second-order ``S2`` indices with bootstrap confidence intervals; their
  convergence as the number of base samples doubles (computed on the nested first ``2^k`` base
  samples of the Sobol sequence: no extra evaluations); and, from the independent ``A`` and ``B``
  rows of the same design, the propagated uncertainty: quantiles and histograms of every output,
  the 5-95 % band of the F-x loops and the probability of breaking each limit.
- **Morris** screening (``SALib.sample.morris`` / ``SALib.analyze.morris``): ``mu*`` and
  ``sigma`` of the elementary effects, a cheap first pass over many parameters.

The two SALib seams :func:`run_sobol` and :func:`run_morris` take any vectorised model
``model_fn(samples: DataFrame) -> DataFrame``; the study runner plugs the damper in, the tests the
Ishigami function. Same file and seed -> byte-identical CSV tables.

Numerical failures (a solve that did not converge gives NaN) are never passed to SALib: Sobol
estimators need complete blocks (each base sample ``i`` owns the rows ``A_i, AB_i^(j), [BA_i^(j)],
B_i``), so every block with a missing value of an output is dropped for that output (the
estimators stay unbiased; the effective ``N`` shrinks) with a warning and a count in the report;
Morris drops the trajectories with a missing value the same way.

Study-file schema (``kind: sensitivity``; SI units unless a ``unit`` key says otherwise)::

    kind: sensitivity
    name: ...                     # report folder reports/<name>/ (default: the file's stem)
    description: ...
    seed: 12345                   # > 0: Sobol'/Morris sampling; the analysis uses method.analysis_seed
    design:                       # the shared design section (workbench.studies.common.DesignSpec)
      base: J6H36-02-00           # built-in set or a parameter file (relative to the study file)
      overrides: {T: 45.0}        # fixed values (not varied)
      flow_network: physical      # physical | literal (eq. 12 as printed)
      shielding: partial          # step (paper) | partial (progressive coverage)
      Ce: ..., Cw: ...            # number | "plate" | FEA table
    solver: dynamic               # dynamic | quasi_static
    chunk_size: 2048              # designs per simulate call (memory bound)
    excitations:                  # named sinusoids (workbench.studies.common.SinusoidSpec)
      v010: {amplitude_m: 24.619e-3, velocity_amplitude_m_s: 0.1, cycles: 1, samples_per_cycle: 1000}
    nominal_excitation: v010      # for the F-x band and envelopes (default: the first)
    parameters:                   # any name make_batch accepts (design.names()), each a distribution
      d0:  {distribution: normal, tolerance: 0.02, sigmas: 3, unit: mm, provenance: "..."}
      h1:  {distribution: truncnormal, tolerance: 0.015, sigmas: 2, unit: mm}   # truncated at +-tol
      T:   {bounds: [20, 70], unit: degC}                                       # uniform
      eps0: {distribution: loguniform, bounds: [0.01, 1.0], unit: "%"}
      Cd1: {distribution: uniform, relative_tolerance: 0.10}                    # about the nominal
      d1:  {values: [1.0, 1.05, 1.1], weights: [1, 2, 1], unit: mm}             # discrete set
    outputs:                      # catalogue names (evaluation.output_catalogue(), in the report)
      - peak_extension_force      # a loop metric alone: one column per excitation, metric@excitation
      - energy_per_cycle@v010     # at one excitation
      - {metric: compression_plateau, excitation: [v005, v010], name: ...}
      - envelope_violation        # against every envelope below, at its excitation
      - lowering_time             # pantograph outputs (workbench.pantograph.lowering_metrics)
    envelopes:
      target: {branch: extension, x_unit: mm, force_unit: kN, excitation: v010,
               points: [[x, lower | null, upper | null], ...]}
    limits:                       # probability of breaking each (with a Wilson interval)
      - {output: peak_extension_force@v010, max: 38, unit: kN}
      - {output: cushion_onset_interpolated@v010, min: 10.6, max: 11.0, unit: mm}
    method:
      name: sobol                 # sobol | morris
      N: 512                      # sobol: base samples, a power of two >= 8 (designs: N (d + 2), or
                                  #   N (2d + 2) with second_order)
      second_order: false         # sobol only
      convergence: true           # sobol only: indices on the nested first 2^k base samples
      trajectories: 20            # morris only
      levels: 4                   # morris only
      bootstrap: 100              # resamples for the confidence intervals
      conf_level: 0.95
      analysis_seed: null         # default: seed + 1 (never 0: SALib reads 0 as "no seed")
      wide_interval: 0.1          # warn when a half-width exceeds it
    uncertainty:                  # sobol only: from the 2N independent rows (A and B)
      enabled: true
      quantiles: [0.05, 0.25, 0.5, 0.75, 0.95]
      histogram_bins: 30
      band: {bins: 60, quantiles: [0.05, 0.95], max_designs: null}   # null: no F-x band
    pantograph: {t_end: 4.0}      # keyword arguments of lowering_metrics / raising_metrics
    write_samples: false          # samples.csv with every design's parameters and outputs
"""

from __future__ import annotations

import dataclasses
import math
import re
import sys
import time
import warnings
from pathlib import Path
from typing import Any, Literal

import numpy as np
import pandas as pd
from pydantic import Field, field_validator, model_validator

from workbench.errors import InputError, StudyFileError, unknown_name_message
from workbench.sensitivity.distributions import UNITS, Distribution, ParameterSpec
from workbench.sensitivity.methods import (
    ResolvedLimit,
    SensitivityWarning,
    display_unit,
    limit_table,
    parameter_display,
    run_morris,
    run_sobol,
    sobol_row_kind,
    uncertainty_summary,
)
from workbench.studies.base import StudyConfig, StudyModel
from workbench.studies.common import DesignSpec, SinusoidSpec


# =============================================================================================
# Study-file schema
# =============================================================================================
class EnvelopeSpec(StudyModel):
    """A target envelope as a table: rows ``[x, lower, upper]`` (``null`` = unbounded) in
    ``x_unit`` and ``force_unit``, on one ``branch``, checked at ``excitation`` (default: the
    nominal excitation). Forces are signed (compression negative)."""

    branch: Literal["extension", "compression"] = "extension"
    x_unit: Literal["m", "mm"] = "mm"
    force_unit: Literal["N", "kN"] = "kN"
    excitation: str | None = None
    points: list[tuple[float, float | None, float | None]] = Field(min_length=2)

    @field_validator("points")
    @classmethod
    def _finite(cls, pts):
        for k, p in enumerate(pts):
            if not all(v is None or math.isfinite(v) for v in p):
                raise ValueError(f"envelope point {k} must hold finite numbers (or null for unbounded), got {list(p)}")
        return pts

    def build(self):
        from workbench.damper.metrics import Envelope

        sx = UNITS[self.x_unit][1]
        sf = UNITS[self.force_unit][1]
        big = 1e12  # an "unbounded" side: far beyond any damper force [N]
        x = [p[0] * sx for p in self.points]
        lo = [-big if p[1] is None else p[1] * sf for p in self.points]
        up = [big if p[2] is None else p[2] * sf for p in self.points]
        return Envelope(x=np.array(x), lower=np.array(lo), upper=np.array(up), branch=self.branch)


class OutputEntry(StudyModel):
    """An output: a catalogue ``metric`` at ``excitation`` (one name or a list; default every
    excitation of the study), against ``envelope`` (envelope_violation), with an optional column
    ``name``."""

    metric: str
    excitation: str | list[str] | None = None
    envelope: str | None = None
    name: str | None = None


class LimitSpec(StudyModel):
    """A limit on an output column: ``max`` and/or ``min`` in ``unit`` (default SI)."""

    output: str
    max: float | None = None
    min: float | None = None
    unit: str | None = None

    @model_validator(mode="after")
    def _bounds(self):
        if self.max is None and self.min is None:
            raise ValueError("a limit needs `max`, `min` or both")
        for v in (self.max, self.min):
            if v is not None and not math.isfinite(v):
                raise ValueError(f"limits must be finite numbers, got {v!r}")
        if self.max is not None and self.min is not None and not self.min < self.max:
            raise ValueError(f"`min < max` must hold, but got (min={self.min!r}, max={self.max!r})")
        if self.unit is not None and self.unit not in UNITS:
            raise ValueError(unknown_name_message("unit", self.unit, UNITS))
        return self


_SOBOL_KEYS = {"N", "second_order", "convergence"}
_MORRIS_KEYS = {"trajectories", "levels"}


class MethodSpec(StudyModel):
    """``name``: sobol (``N`` base samples, a power of two; ``second_order``; ``convergence``) or
    morris (``trajectories``, ``levels``); both: ``bootstrap`` resamples, ``conf_level``,
    ``analysis_seed`` (default: the study seed + 1), ``wide_interval`` (warn when a 95 %
    half-width exceeds it)."""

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
    """A ``kind: sensitivity`` study file (see the module docstring and ``studies/j6h36_sobol.yaml``)."""

    kind: Literal["sensitivity"]
    design: DesignSpec = Field(default_factory=DesignSpec)
    solver: Literal["dynamic", "quasi_static"] = "dynamic"
    chunk_size: int = Field(default=2048, ge=1)
    excitations: dict[str, SinusoidSpec] = Field(min_length=1)
    nominal_excitation: str | None = None
    # {name: ParameterSpec mapping}; each entry is validated in check() so that errors name the
    # parameter (the shared loader drops capitalised key-path parts such as T or Cd1)
    parameters: dict[str, Any] = Field(min_length=1)
    outputs: list[str | OutputEntry] = Field(min_length=1)
    envelopes: dict[str, EnvelopeSpec] = {}
    limits: list[LimitSpec] = []
    method: MethodSpec = MethodSpec()
    uncertainty: UncertaintySpec = UncertaintySpec()
    pantograph: dict[str, Any] = {}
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


@dataclasses.dataclass
class Plan:
    """A checked study: the base design, parameter distributions, excitations, outputs, limits."""

    base: Any
    names: list[str]
    specs: list[ParameterSpec]
    distributions: list[Distribution]
    excitations: dict
    envelopes: dict
    outputs: list
    limits: list[ResolvedLimit]
    nominal_excitation: str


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


def _parameter_unit(base, name: str) -> str:
    info = base.info.get(name)
    if info is not None:
        return info.unit
    return "m"  # inlet_positions[k], inlet_diameters[k], ...: lengths


_GROUP_MEMBERS = {"d1": r"inlet_diameters\[\d+\]", "h": r"(h\d+|shim_thicknesses\[\d+\])"}


def build_plan(config: Config, path: str | Path) -> Plan:
    """Resolve and check the study against the model; raise StudyFileError(file, key, value)."""
    from workbench import evaluation as ev
    from workbench.damper import make_batch

    path = Path(path)
    # --- base design -------------------------------------------------------------------------
    try:
        base = config.design.build(path, "design")
    except (OSError, KeyError, TypeError) as exc:  # e.g. base: '' (the study's folder) or a broken file
        _fail(path, "design.base", config.design.base, f"cannot load this parameter file: {exc}")
    valid = [n for n in base.names() if n not in ("inlet_positions", "inlet_diameters", "outlet_diameters",
                                                  "shim_thicknesses")]
    for name in config.parameters:
        if name in config.design.overrides:
            _fail(path, f"parameters.{name}", name, f"{name!r} is both fixed (design.overrides.{name}) and varied")

    # --- parameters ----------------------------------------------------------------------------
    names, specs, dists = [], [], []
    for name, raw in config.parameters.items():
        key = f"parameters.{name}"
        if name not in valid:
            _fail(path, key, name, unknown_name_message("design parameter", name, valid))
        spec = parameter_spec(raw, path, key)
        unit = _parameter_unit(base, name)
        if spec.unit is not None and spec.si_unit != unit:
            _fail(path, f"{key}.unit", spec.unit, f"{name!r} is in {unit!r}; unit {spec.unit!r} is in "
                                                  f"{spec.si_unit!r}")
        try:
            nominal = float(base.value(name)[0])
            dist = spec.to_distribution(nominal)
        except InputError as exc:
            _fail(path, key, spec.model_dump(exclude_none=True), str(exc))
        lo, hi = dist.support
        try:
            make_batch(base, {name: np.array([lo, hi])})
        except InputError as exc:
            _fail(path, key, [lo, hi], f"the distribution reaches non-physical values over its support "
                                      f"[{lo:.6g}, {hi:.6g}] (inverse CDF at u = 1e-9 and 1 - 1e-9): {exc}")
        names.append(name)
        specs.append(spec)
        dists.append(dist)
    for group, pattern in _GROUP_MEMBERS.items():
        members = [n for n in names if re.fullmatch(pattern, n)]
        if group in names and members:
            _fail(path, f"parameters.{members[0]}", members[0],
                  f"{members[0]!r} overlaps {group!r} (which sets every one of them); vary one or the other")
    n_base = config.method.N
    if n_base is not None and (n_base < 8 or n_base & (n_base - 1)):
        lo = 2 ** max(3, int(math.floor(math.log2(max(n_base, 1)))))
        _fail(path, "method.N", n_base, f"N must be a power of two >= 8 (Sobol' sequences are balanced only then); "
                                        f"use {lo} or {2 * lo}")
    if config.method.name == "sobol" and config.method.with_second_order and len(names) < 2:
        _fail(path, "method.second_order", True, "second-order indices need at least two parameters")

    # --- excitations ---------------------------------------------------------------------------
    excitations = {}
    half = float(np.min(base.params["s_a"])) / 2.0
    for name, spec in config.excitations.items():
        try:
            exc = spec.build()
        except InputError as exc:
            _fail(path, f"excitations.{name}", spec.model_dump(exclude_none=True), str(exc))
        if spec.amplitude_m > half + 1e-12:
            _fail(path, f"excitations.{name}.amplitude_m", spec.amplitude_m,
                  f"the excitation reaches beyond the half stroke s_a/2 = {half:.6g} m")
        excitations[name] = exc
    if "s_a" in names:
        lo = dists[names.index("s_a")].support[0]
        amp = max(s.amplitude_m for s in config.excitations.values())
        if lo / 2 < amp:
            _fail(path, "parameters.s_a", lo, f"the stroke can fall to {lo:.6g} m, below twice the excitation "
                                              f"amplitude {amp:.6g} m")
    nominal = config.nominal_excitation or next(iter(config.excitations))
    if nominal not in excitations:
        _fail(path, "nominal_excitation", nominal, unknown_name_message("excitation", nominal, excitations))

    # --- envelopes -----------------------------------------------------------------------------
    envelopes, envelope_exc = {}, {}
    for name, spec in config.envelopes.items():
        try:
            envelopes[name] = spec.build()
        except InputError as exc:
            _fail(path, f"envelopes.{name}.points", [list(p) for p in spec.points], str(exc))
        e = spec.excitation or nominal
        if e not in excitations:
            _fail(path, f"envelopes.{name}.excitation", e, unknown_name_message("excitation", e, excitations))
        envelope_exc[name] = e

    # --- outputs -------------------------------------------------------------------------------
    catalogue = ev.output_catalogue()
    outputs: list[ev.OutputSpec] = []
    for i, entry in enumerate(config.outputs):
        key = f"outputs[{i}]"
        if isinstance(entry, str):
            metric, _, at = entry.partition("@")
            entry = OutputEntry(metric=metric, excitation=at or None)
        if entry.metric not in catalogue:
            _fail(path, f"{key}.metric" if not isinstance(config.outputs[i], str) else key, entry.metric,
                  unknown_name_message("output", entry.metric, catalogue) + " (full table: output_catalogue.md)")
        kind = catalogue[entry.metric]
        if kind.source != ev.LOOP:
            if entry.excitation is not None:
                _fail(path, key, entry.excitation, f"output {entry.metric!r} comes from the {kind.source} and "
                                                   "takes no excitation")
            outputs.append(ev.OutputSpec(entry.metric, name=entry.name))
            continue
        if entry.metric == "envelope_violation":
            if not envelopes:
                _fail(path, key, entry.metric, "envelope_violation needs a target envelope: add an `envelopes` "
                                               "table to the study")
            env_names = [entry.envelope] if entry.envelope else list(envelopes)
            for env in env_names:
                if env not in envelopes:
                    _fail(path, f"{key}.envelope", env, unknown_name_message("envelope", env, envelopes))
                excs = ([entry.excitation] if isinstance(entry.excitation, str) else entry.excitation) \
                    or [envelope_exc[env]]
                for e in excs:
                    if e not in excitations:
                        _fail(path, f"{key}.excitation", e, unknown_name_message("excitation", e, excitations))
                    label = "envelope_violation" if len(envelopes) == 1 else f"envelope_violation_{env}"
                    outputs.append(ev.OutputSpec(entry.metric, excitation=e, envelope=env,
                                                 name=entry.name or f"{label}@{e}"))
            continue
        if entry.envelope is not None:
            _fail(path, f"{key}.envelope", entry.envelope, f"output {entry.metric!r} takes no envelope")
        excs = [entry.excitation] if isinstance(entry.excitation, str) else (entry.excitation or list(excitations))
        if entry.name and len(excs) > 1:
            _fail(path, f"{key}.name", entry.name, f"a name fits one column; this entry makes {len(excs)} "
                                                   f"(one per excitation {excs})")
        for e in excs:
            if e not in excitations:
                _fail(path, f"{key}.excitation" if not isinstance(config.outputs[i], str) else key, e,
                      unknown_name_message("excitation", e, excitations))
            outputs.append(ev.OutputSpec(entry.metric, excitation=e, name=entry.name))
    columns = [o.column for o in outputs]
    for i, c in enumerate(columns):
        if columns.index(c) != i:
            _fail(path, "outputs", c, f"output column {c!r} appears twice")

    # --- limits --------------------------------------------------------------------------------
    limits = []
    for i, lim in enumerate(config.limits):
        key = f"limits[{i}]"
        if lim.output not in columns:
            _fail(path, f"{key}.output", lim.output, unknown_name_message("output column", lim.output, columns))
        unit = outputs[columns.index(lim.output)].unit
        scale = 1.0
        if lim.unit is not None:
            si, scale = UNITS[lim.unit]
            if si != unit:
                _fail(path, f"{key}.unit", lim.unit, f"{lim.output!r} is in {unit!r}; {lim.unit!r} is in {si!r}")
        limits.append(ResolvedLimit(lim.output, None if lim.min is None else lim.min * scale,
                                    None if lim.max is None else lim.max * scale, lim.unit, key))
    if config.method.name == "morris" and config.limits:
        _fail(path, "limits", [lim.output for lim in config.limits],
              "limits are checked on the propagated uncertainty, which needs the sobol method "
              "(Morris trajectories sample a grid, not the distributions)")
    return Plan(base, names, specs, dists, excitations, envelopes, outputs, limits, nominal)


def check(config: Config, path) -> None:
    """Cross-field checks the loader runs before anything is written."""
    try:
        build_plan(config, path)
    except StudyFileError:
        raise
    except (InputError, ValueError, TypeError, KeyError, ArithmeticError, OSError) as exc:  # a last net
        raise StudyFileError(path, "", type(exc).__name__, f"cannot set up the study: {exc}") from None
    except Exception as exc:  # e.g. a YAML error in a parameter file the design section points to
        if type(exc).__module__.split(".")[0] in ("yaml", "pydantic", "pydantic_core"):
            raise StudyFileError(path, "", type(exc).__name__, f"cannot set up the study: {exc}") from None
        raise


# =============================================================================================
# The study runner
# =============================================================================================
def _file_part(column: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", column.replace("@", "_at_"))


def run(config: Config, context) -> None:
    """Run the study: sample, evaluate (with a progress bar on stderr), analyse, write the report."""
    from tqdm import tqdm

    from workbench import evaluation as ev
    from workbench.damper import make_batch
    from workbench.reports.writer import ReportWriter

    t_start = time.perf_counter()
    plan = build_plan(config, context.study_path)
    m = config.method
    uq = config.uncertainty
    state: dict[str, Any] = {}
    show = context.options.get("progress", True)
    executor = context.executor(config)
    cache = context.cache()

    def model_fn(X: pd.DataFrame) -> pd.DataFrame:
        try:
            batch = make_batch(plan.base, {c: X[c].to_numpy() for c in X.columns})
        except InputError as exc:
            raise StudyFileError(context.study_path, "parameters", list(X.columns),
                                 f"a combination of sampled values is not a valid design: {exc}") from None
        band = None
        if m.name == "sobol" and uq.enabled and uq.band is not None:
            rows = (sobol_row_kind(len(X), len(plan.names), m.with_second_order) == "A") | \
                   (sobol_row_kind(len(X), len(plan.names), m.with_second_order) == "B")
            if uq.band.max_designs is not None:
                rows &= np.cumsum(rows) <= uq.band.max_designs
            band = ev.LoopBand(plan.excitations[plan.nominal_excitation], uq.band.bins, rows)
        state["band"] = band
        total = ev.work_units(len(batch), plan.outputs)
        with tqdm(total=total, desc=f"{context.name}: evaluating", unit="design", file=sys.stderr,
                  disable=not show, dynamic_ncols=True, leave=False) as bar:
            result = ev.evaluate_outputs(
                batch, plan.outputs, excitations=plan.excitations, envelopes=plan.envelopes,
                solver=config.solver, chunk_size=config.chunk_size, progress=bar.update,
                bands=None if band is None else {plan.nominal_excitation: band},
                pantograph_options=config.pantograph, executor=executor, cache=cache)
        state["evaluation"] = result
        return result.values

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", SensitivityWarning)
        if m.name == "sobol":
            res = run_sobol(plan.names, plan.distributions, model_fn, N=m.base_samples,
                            second_order=m.with_second_order, seed=config.seed, analysis_seed=m.analysis_seed,
                            num_resamples=m.bootstrap, conf_level=m.conf_level, convergence=m.with_convergence,
                            wide_interval=m.wide_interval)
        else:
            res = run_morris(plan.names, plan.distributions, model_fn, trajectories=m.trajectories or 20,
                             levels=m.levels or 4, seed=config.seed, analysis_seed=m.analysis_seed,
                             num_resamples=m.bootstrap, conf_level=m.conf_level)
    for w in caught:
        if not issubclass(w.category, SensitivityWarning):
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    for w in res.warnings:
        warnings.warn(w, SensitivityWarning, stacklevel=2)

    # nominal design: its outputs and its loop (one design: cheap)
    nominal_eval = ev.evaluate_outputs(plan.base, plan.outputs, excitations=plan.excitations,
                                       envelopes=plan.envelopes, solver=config.solver,
                                       pantograph_options=config.pantograph)
    nominal = {c: float(nominal_eval.values[c].iloc[0]) for c in nominal_eval.values.columns}

    write_report(config, context, plan, res, state, nominal, ReportWriter(context.out_dir),
                 evaluation_s=res.elapsed_evaluation_s, started=t_start)


# =============================================================================================
# The report
# =============================================================================================
def _fmt(x: float, digits: int = 4) -> str:
    return "" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{digits}g}"


def _parameter_table(plan: Plan) -> pd.DataFrame:
    rows = []
    for name, spec, dist in zip(plan.names, plan.specs, plan.distributions):
        unit = _parameter_unit(plan.base, name)
        du, f = parameter_display(unit, name)
        lo, hi = dist.support
        info = plan.base.info.get(name)
        rows.append({"parameter": name, "unit": du, "nominal": float(plan.base.value(name)[0]) * f,
                     "distribution": dist.describe(1.0 / f, du), "low": lo * f, "high": hi * f,
                     "range_provenance": spec.provenance or "study file",
                     "nominal_provenance": info.provenance if info is not None else "",
                     "description": info.description if info is not None else ""})
    return pd.DataFrame(rows)


def _output_table(plan: Plan, config: Config) -> pd.DataFrame:
    rows = []
    for o in plan.outputs:
        unit, _ = display_unit(o.unit)
        exc = ""
        if o.excitation is not None:
            e = plan.excitations[o.excitation]
            exc = f"{o.excitation} ({e.velocity_amplitude:.3g} m/s)"
        rows.append({"output": o.column, "metric": o.metric, "excitation": exc,
                     "envelope": o.envelope or "", "unit": unit, "definition": o.kind.description})
    return pd.DataFrame(rows)


def _excitation_table(config: Config, plan: Plan) -> pd.DataFrame:
    rows = []
    for name, spec in config.excitations.items():
        e = plan.excitations[name]
        rows.append({"excitation": name, "amplitude_mm": spec.amplitude_m * 1e3, "frequency_Hz": e.frequency,
                     "velocity_amplitude_m_s": e.velocity_amplitude, "cycles": spec.cycles,
                     "samples_per_cycle": spec.samples_per_cycle,
                     "nominal": "yes" if name == plan.nominal_excitation else ""})
    return pd.DataFrame(rows)


def _ranking_table(indices: pd.DataFrame, key: str = "ST") -> pd.DataFrame:
    cols = {}
    for out, sub in indices.groupby("output", sort=False):
        sub = sub.sort_values("rank", kind="stable")
        conf = f"{key}_conf" if f"{key}_conf" in sub else None
        cols[out] = [f"{p} ({v:.3f}" + (f" ± {c:.3f})" if conf else ")")
                     for p, v, c in zip(sub["parameter"], sub[key], sub[conf] if conf else sub[key])]
    if not cols:
        return pd.DataFrame()
    depth = max(len(v) for v in cols.values())
    frame = pd.DataFrame({"rank": range(1, depth + 1)})
    for k, v in cols.items():
        frame[k] = v + [""] * (depth - len(v))
    return frame


def _bar_figure(plt, sub: pd.DataFrame, title: str, conf_level: float):
    sub = sub.sort_values("ST", ascending=True, kind="stable")
    y = np.arange(len(sub))
    fig, ax = plt.subplots(figsize=(6.4, 0.32 * len(sub) + 1.4))
    ax.barh(y - 0.2, sub["S1"], 0.4, xerr=sub["S1_conf"], label="first order S1", color="#4c72b0", capsize=2)
    ax.barh(y + 0.2, sub["ST"], 0.4, xerr=sub["ST_conf"], label="total ST", color="#dd8452", capsize=2)
    ax.set_yticks(y, sub["parameter"])
    ax.axvline(0, color="k", lw=0.6)
    ax.set_xlabel(f"Sobol index (bars: {100 * conf_level:g} % bootstrap interval)")
    ax.set_title(title)
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    return fig


def _convergence_figure(plt, sub: pd.DataFrame, title: str, top: int = 6):
    final = sub[sub["N"] == sub["N"].max()].sort_values("ST", ascending=False, kind="stable")
    keep = list(final["parameter"][:top])
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8), sharex=True)
    for ax, key in zip(axes, ("S1", "ST")):
        for p in keep:
            s = sub[sub["parameter"] == p]
            n, v, c = s["N"].to_numpy(), s[key].to_numpy(), s[f"{key}_conf"].to_numpy()
            line, = ax.plot(n, v, marker="o", ms=3, label=p)
            ax.fill_between(n, v - c, v + c, color=line.get_color(), alpha=0.15, lw=0)
        ax.set_xscale("log", base=2)
        ax.axhline(0, color="k", lw=0.6)
        ax.set_xlabel("base samples N (nested prefix of the Sobol' sequence)")
        ax.set_ylabel(f"{key} (band: bootstrap interval)")
    axes[0].legend(fontsize=7)
    fig.suptitle(title)
    fig.subplots_adjust(left=0.07, right=0.98, bottom=0.14, top=0.88, wspace=0.22)
    return fig


def _histogram_figure(plt, values: pd.DataFrame, units: dict, nominal: dict, limits, bins: int, band_q):
    cols = list(values.columns)
    ncol = min(3, len(cols))
    nrow = math.ceil(len(cols) / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 3.0 * nrow), squeeze=False)
    for ax, col in zip(axes.flat, cols):
        unit, f = display_unit(units[col])
        y = values[col].to_numpy(dtype=float)
        y = y[np.isfinite(y)] * f
        if y.size:
            ax.hist(y, bins=bins, color="#8da0cb", edgecolor="white")
            for q in np.quantile(y, band_q):
                ax.axvline(q, color="#555555", ls="--", lw=1)
        if np.isfinite(nominal.get(col, np.nan)):
            ax.axvline(nominal[col] * f, color="k", lw=1.5, label="nominal")
        for lim in limits:
            if lim.output == col:
                for v in (lim.low, lim.high):
                    if v is not None:
                        ax.axvline(v * f, color="#d62728", lw=1.5, label="limit")
        ax.set_title(col, fontsize=9)
        ax.set_xlabel(unit)
    for ax in list(axes.flat)[len(cols):]:
        ax.set_visible(False)
    fig.tight_layout()
    return fig


def _band_figure(plt, band_df: pd.DataFrame, qlo: str, qhi: str, nominal_loop, title: str):
    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    colours = {"extension": "#4c72b0", "compression": "#dd8452"}
    for branch, sub in band_df.groupby("branch", sort=False):
        x = sub["x_mm"].to_numpy()
        ax.fill_between(x, sub[f"{qlo}_kN"], sub[f"{qhi}_kN"], color=colours[branch], alpha=0.3,
                        label=f"{branch}: {qlo[1:]}-{qhi[1:]} % band")
        ax.plot(x, sub["q50_kN"], color=colours[branch], lw=1.2, label=f"{branch}: median")
    if nominal_loop is not None:
        ax.plot(nominal_loop[0] * 1e3, nominal_loop[1] * 1e-3, color="k", lw=0.8, ls="--", label="nominal design")
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel("displacement x [mm] (extension ->)")
    ax.set_ylabel("damper force F [kN] (tension > 0)")
    ax.set_title(title)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def _morris_figure(plt, indices: pd.DataFrame):
    outs = list(dict.fromkeys(indices["output"]))
    ncol = min(3, len(outs))
    nrow = math.ceil(len(outs) / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.4 * ncol, 3.6 * nrow), squeeze=False)
    for ax, out in zip(axes.flat, outs):
        sub = indices[indices["output"] == out]
        ax.scatter(sub["mu_star_over_std"], sub["sigma"] / max(1e-300, sub["mu_star"].max()) *
                   sub["mu_star_over_std"].max(), s=12)
        for _, r in sub.sort_values("rank").head(6).iterrows():
            ax.annotate(r["parameter"], (r["mu_star_over_std"], r["sigma"] / max(1e-300, sub["mu_star"].max()) *
                                         sub["mu_star_over_std"].max()), fontsize=7)
        ax.set_xlabel("mu* / std(output)")
        ax.set_ylabel("sigma (same scale)")
        ax.set_title(out, fontsize=9)
    for ax in list(axes.flat)[len(outs):]:
        ax.set_visible(False)
    fig.tight_layout()
    return fig


def write_report(config: Config, context, plan: Plan, res, state: dict, nominal: dict, writer, *,
                 evaluation_s: float, started: float) -> None:
    """Tables (CSV + Markdown), figures and report.md/.html of a sensitivity study."""
    from workbench import evaluation as ev
    from workbench.damper import simulate
    from workbench.reports.plotting import pyplot

    plt = pyplot()
    m = config.method
    evaluation = state["evaluation"]
    units = {o.column: o.unit for o in plan.outputs}
    figs: list[tuple[str, str]] = []
    md: list[str] = []
    title = f"Sensitivity study: {context.name}"
    n_designs = len(res.samples)

    # --- tables common to both methods ---------------------------------------------------------
    par_md = writer.table("parameters", _parameter_table(plan))
    out_md = writer.table("outputs", _output_table(plan, config))
    exc_md = writer.table("excitations", _excitation_table(config, plan))
    missing = evaluation.missing()
    missing = missing.merge(res.dropped.rename(columns={"dropped": "dropped_from_analysis"}), on="output", how="left")
    miss_md = writer.table("failures", missing)
    if config.write_samples:
        writer.table("samples", pd.concat([res.samples, res.outputs], axis=1))

    md.append(f"# {title}\n")
    if config.description:
        md.append(config.description.strip() + "\n")
    if m.name == "sobol":
        d = len(plan.names)
        md.append(
            f"**Method**: Sobol' variance-based sensitivity (SALib {_salib_version()}: `sample.sobol`, "
            f"`analyze.sobol`), N = {res.N} base samples, {d} parameters, "
            f"{'first, second and total' if res.second_order else 'first and total'} order indices: "
            f"{n_designs} designs, each simulated at {len({o.excitation for o in plan.outputs if o.excitation})} "
            f"excitation(s){' and the pantograph model' if any(o.excitation is None for o in plan.outputs) else ''}. "
            f"Bootstrap intervals: {m.bootstrap} resamples at {100 * m.conf_level:g} %. Seeds: sampling "
            f"{res.seed}, analysis {res.analysis_seed}. Evaluation took {evaluation_s:.1f} s.\n")
    else:
        md.append(
            f"**Method**: Morris elementary-effects screening (SALib {_salib_version()}: `sample.morris`, "
            f"`analyze.morris`), {res.trajectories} trajectories on a {res.levels}-level grid, "
            f"{len(plan.names)} parameters: {n_designs} designs. Seeds: sampling {res.seed}, analysis "
            f"{res.analysis_seed}. Evaluation took {evaluation_s:.1f} s.\n")

    md.append("## Parameters\n")
    md.append("Every parameter is sampled independently of the others from the distribution below "
              "(display units); the unit-hypercube samples of SALib are mapped through each inverse CDF, "
              "so the indices are those of the distributed inputs. `low`/`high` are the extreme values "
              "the sampling can reach. Everything not listed keeps the nominal value of the base design "
              f"(`{config.design.base}`"
              + (f", with {', '.join(f'{k} = {v}' for k, v in config.design.overrides.items())} fixed"
                 if config.design.overrides else "")
              + ").\n")
    md.append(par_md)
    md.append("## Outputs\n")
    md.append("Outputs in SI inside the code, shown here in display units; the whole catalogue of outputs a "
              "study can ask for is in `output_catalogue.md`.\n")
    md.append(out_md)

    # --- method-specific results ------------------------------------------------------------------
    if m.name == "sobol":
        idx = res.indices.copy()
        writer.table("sobol_indices", idx)
        rank_md = writer.table("ranking", _ranking_table(idx, "ST"))
        md.append("## Sobol' indices\n")
        md.append("`S1` is the share of an output's variance caused by a parameter alone, `ST` the share it "
                  "takes part in (alone or through interactions); `ST - S1` measures interactions and "
                  "`ST` ~ 0 means the parameter can be fixed at any value within its range without changing "
                  "the output. Intervals are bootstrap estimates of the estimator noise "
                  f"({100 * m.conf_level:g} %). Full table: `sobol_indices.csv`. Ranking by `ST` "
                  "(`parameter (ST ± half-width)`):\n")
        md.append(rank_md)
        if res.second is not None:
            writer.table("sobol_second_order", res.second)
            top = res.second.reindex(res.second["S2"].abs().sort_values(ascending=False).index).head(10)
            md.append("Second-order indices `S2` (the ten largest; all in `sobol_second_order.csv`):\n")
            md.append(writer.table("sobol_second_order_top", top))
        for out in dict.fromkeys(idx["output"]):
            sub = idx[idx["output"] == out]
            name = f"sobol_{_file_part(out)}"
            writer.figure(name, _bar_figure(plt, sub, out, m.conf_level))
            figs.append((name, out))
        md.append("\n".join(f"![{t}]({n}.png)" for n, t in figs) + "\n")
        if res.convergence is not None and len(res.convergence):
            writer.table("sobol_convergence", res.convergence)
            md.append("## Convergence of the indices\n")
            md.append("The indices recomputed on the first 2^k base samples (Sobol' sequences are nested, so "
                      "these prefixes are balanced designs in their own right: no extra evaluations). The "
                      "estimates should settle and their intervals shrink roughly as 1/sqrt(N); an index "
                      "that still moves or an interval that is still wide asks for a larger N. Table: "
                      "`sobol_convergence.csv`.\n")
            for out in dict.fromkeys(res.convergence["output"]):
                name = f"convergence_{_file_part(out)}"
                writer.figure(name, _convergence_figure(plt, res.convergence[res.convergence["output"] == out],
                                                        f"{out}: indices as N doubles"))
                md.append(f"![convergence {out}]({name}.png)\n")
    else:
        writer.table("morris_indices", res.indices)
        rank_md = writer.table("ranking", _ranking_table(res.indices.assign(
            mu_star_over_std=res.indices["mu_star_over_std"]), "mu_star_over_std"))
        writer.figure("morris", _morris_figure(plt, res.indices))
        md.append("## Morris screening\n")
        md.append("`mu*` is the mean absolute elementary effect (the change of the output for a step across "
                  "the parameter's range, in the output's unit; shown divided by the output's standard "
                  "deviation), `sigma` the spread of the effects: a large `sigma` against `mu*` signals "
                  "non-linearity or interactions. Parameters with a small `mu*` can be left out of a Sobol' "
                  "study. The grid spans each bounded distribution's whole range (classic Morris); a normal one "
                  "between its 0.5 and 99.5 % quantiles. "
                  "Ranking by `mu*/std` (full table: `morris_indices.csv`):\n")
        md.append(rank_md)
        md.append("![Morris mu* and sigma](morris.png)\n")

    # --- uncertainty ---------------------------------------------------------------------------
    uq = config.uncertainty
    if m.name == "sobol" and uq.enabled:
        rows = res.independent_rows()
        values = res.outputs[rows].reset_index(drop=True)
        summ = uncertainty_summary(values, units, nominal, uq.quantiles)
        md.append("## Uncertainty propagation\n")
        md.append(f"From the {int(rows.sum())} independent rows (the `A` and `B` matrices) of the same Sobol' "
                  "design: each is a draw from the joint input distribution (a scrambled quasi-random one, "
                  "so the statistics converge faster than for plain Monte Carlo). Missing values are "
                  "excluded and counted. Display units.\n")
        md.append(writer.table("uncertainty", summ))
        band_q = (uq.band.quantiles if uq.band is not None else (0.05, 0.95))
        writer.figure("histograms", _histogram_figure(plt, values, units, nominal, plan.limits,
                                                        uq.histogram_bins, band_q))
        md.append(f"![output histograms](histograms.png)\n\nHistograms: dashed lines at the "
                  f"{100 * band_q[0]:g} and {100 * band_q[1]:g} % quantiles, black the nominal design, red the "
                  "limits.\n")
        if plan.limits:
            lt = limit_table(values, plan.limits, units, m.conf_level)
            md.append("### Probability of breaking a limit\n")
            md.append(f"Share of the samples outside the limits, with a {100 * m.conf_level:g} % Wilson "
                      "interval (binomial; conservative for quasi-random samples).\n")
            md.append(writer.table("limits", lt))
        band = state.get("band")
        if band is not None and band.designs:
            qlo, qhi = (f"q{100 * uq.band.quantiles[0]:g}", f"q{100 * uq.band.quantiles[1]:g}")
            qs = (uq.band.quantiles[0], 0.5, uq.band.quantiles[1])
            bq = band.quantiles(qs)
            exc = plan.excitations[plan.nominal_excitation]
            nom_res = simulate(plan.base, exc, config.solver)
            nom_band = ev.LoopBand(exc, uq.band.bins)
            nom_band.update(nom_res)
            nom_q = nom_band.quantiles([0.5])
            table = pd.DataFrame({"branch": bq["branch"], "x_mm": bq["x_m"] * 1e3})
            for c in [c for c in bq.columns if c.startswith("q")]:
                table[f"{c}_kN"] = bq[c] * 1e-3
            table["nominal_kN"] = nom_q["q50"] * 1e-3
            writer.table("fx_band", table)
            last = exc.last_cycle()
            writer.figure("fx_band", _band_figure(plt, table, qlo, qhi, (exc.x[last], nom_res.force[0, last]),
                                                  f"F-x loops at {plan.nominal_excitation} "
                                                  f"({exc.velocity_amplitude:.3g} m/s): {band.designs} samples"))
            md.append("### Band of F-x loops\n")
            md.append(f"The loops of {band.designs} sampled designs at the nominal excitation "
                      f"`{plan.nominal_excitation}`, each averaged in {uq.band.bins} displacement bins per branch; "
                      f"per bin the {qs[0] * 100:g}, 50 and {qs[2] * 100:g} % quantiles across the designs "
                      f"({band.failed} failed designs excluded). Only these bin averages are kept, never the "
                      "time histories, so memory stays bounded. Table: `fx_band.csv`.\n")
            md.append("![F-x band](fx_band.png)\n")
    elif m.name == "morris":
        md.append("## Uncertainty propagation\n")
        md.append("Not computed: Morris trajectories sample a grid, not the input distributions. Run the study "
                  "with `method: {name: sobol}` for quantiles, the F-x band and limit probabilities.\n")

    # --- failures, assumptions, warnings -------------------------------------------------------
    md.append("## Numerical failures\n")
    md.append("A design whose solve did not converge gives no value (NaN), and some metrics are undefined for "
              "some loops. SALib's estimators need complete samples, so for each output the base samples "
              "(Sobol': the whole block A, AB_j, [BA_j], B of one base sample; Morris: the whole trajectory) "
              "holding a missing value are dropped from that output's analysis; the estimators stay "
              "consistent with a smaller N. Nothing is imputed. The uncertainty statistics exclude missing "
              "values and count them.\n")
    md.append(miss_md)
    md.append("## Assumptions\n")
    from workbench.damper import parameter_table
    from workbench.studies.common import BUILTIN_DESIGNS

    writer.table("design_parameters", parameter_table(plan.base))
    design_desc = (f"the built-in {config.design.base} parameter set (the paper's Table 2 and the design note's "
                   "assumed values; every nominal value with its provenance in `design_parameters.csv`)"
                   if config.design.base in BUILTIN_DESIGNS else
                   f"the parameter file `{config.design.base}` (nominal values and provenance in "
                   "`design_parameters.csv`)")
    if config.design.overrides:
        design_desc += f", with {', '.join(f'{k} = {v}' for k, v in config.design.overrides.items())} set by the study"
    if config.design.Ce is not None or config.design.Cw is not None:
        design_desc += f"; Ce = {config.design.Ce!r}, Cw = {config.design.Cw!r} as the study file sets them"
    shield = plan.base.shielding
    cycles = {s.cycles for s in config.excitations.values()}
    lines = [
        f"- Model: {design_desc}; flow network `{plan.base.flow_network}`, shielding law `{shield}`"
        + (" (partial coverage: a hole's open area shrinks continuously as the guide seat covers it; the "
           "paper's step law would make the outputs jump at the sample spacing and quantise the effect of "
           "hole-position tolerances)" if shield == "partial" else " (the paper's step law: outputs that depend "
           "on hole positions change in steps of the sample spacing)") + ".",
        f"- Solver: `{config.solver}`"
        + (" (compressible oil, implicit BDF2: shows the paper's dynamic hysteresis)" if config.solver == "dynamic"
           else " (incompressible oil: no dynamic hysteresis)") + ".",
        "- Excitations: sinusoids starting at full compression, at rest with P = 0; outputs from "
        + ("the single cycle" if cycles == {1} else "the last cycle") + ":\n\n" + exc_md,
        "- Parameters are sampled independently (no correlation between them); ranges and their provenance "
        "are in the parameter table above.",
    ]
    if "d1" in plan.names:
        lines.append("- `d1` sets every inlet hole of a design to one diameter (one drill for all of them).")
    shims = [n for n in plan.names if n in plan.base.shim_symbols]
    if shims:
        lines.append(f"- The shims {', '.join(f'`{n}`' for n in shims)} vary independently of each other.")
    if any(o.metric in ("cushion_onset", "cushion_peak_position", "first_hole_position", "last_hole_position",
                        "open_holes_force") for o in plan.outputs):
        lines.append("- Displacement-located metrics (`cushion_onset`, `open_holes_force`, ...) are resolved to "
                     "the sample spacing of their excitation (2 pi a / samples_per_cycle at mid-stroke).")
    sources = sorted({o.kind.source for o in plan.outputs if o.excitation is None})
    for src in sources:
        fn = "lowering_metrics" if src == ev.LOWERING else "raising_metrics"
        lines.append(f"- {src.capitalize()} outputs from `workbench.pantograph.{fn}` (its representative "
                     f"parameter set unless the study's `pantograph` options say otherwise) with options "
                     f"{dict(config.pantograph) or '(defaults)'}; designs it flags as not converged count as "
                     "missing.")
    md.append("\n".join(lines) + "\n")
    md.append("## Output catalogue\n")
    md.append("Every output a sensitivity study can ask for (`outputs:` in the study file; loop outputs take an "
              "excitation as `name@excitation`):\n")
    md.append(writer.table("output_catalogue", ev.catalogue_table()))
    md.append("\n## Warnings\n")
    if res.warnings:
        md.append("\n".join(f"- {w}" for w in res.warnings) + "\n")
    else:
        md.append("None: every output had complete samples, intervals below "
                  f"{m.wide_interval:g} and no index negative beyond its interval.\n")
    total = time.perf_counter() - started
    md.append(f"\n---\nRun time {total:.1f} s (evaluation {evaluation_s:.1f} s), {n_designs} designs.\n")
    writer.report("\n".join(md), title=title)


def _salib_version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("SALib")
    except PackageNotFoundError:  # pragma: no cover
        return "(version unknown)"

"""Parameter distributions for sensitivity and uncertainty studies.

A study varies named design or operating parameters (any name :func:`workbench.damper.make_batch`
accepts). Each gets a distribution; samplers (SALib's Sobol and Morris designs) work on the unit
hypercube and :meth:`Distribution.ppf` maps a unit sample ``u`` to the parameter through the
inverse cumulative distribution function (the probability-integral transform). Sobol indices are
then indices of the *distributed* inputs, not of their uniform stand-ins.

Distributions (values in SI units unless the study gives ``unit``):

============  ===========================================  ==========================================
name          parameters                                   typical use
============  ===========================================  ==========================================
uniform       ``low, high``                                a range with no preferred value (T, Cd)
loguniform    ``low, high`` (> 0)                          a range over decades (entrained air eps0)
normal        ``mean, std`` (tolerance ``t`` at ``k``      a machining tolerance (drilled holes)
              sigmas: ``std = t / k``)
truncnormal   ``mean, std, low, high``                     a tolerance with inspection limits (shims)
discrete      ``values`` (sorted), optional ``weights``    standard drill sizes, catalogue shims
============  ===========================================  ==========================================

The study-file form of a parameter is :class:`ParameterSpec`, which resolves to a
:class:`Distribution` once the nominal value (by default the reference design's) is known.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, model_validator
from scipy import stats

from workbench.errors import InputError

#: Unit samples are clipped to [U_CLIP, 1 - U_CLIP] before the inverse CDF, so that an unbounded
#: distribution (normal) is sampled within +-6 sigma at most and never at +-inf.
U_CLIP = 1e-9

#: Units a study file may give a parameter in: unit -> (SI unit, factor to SI).
UNITS: dict[str, tuple[str, float]] = {
    "m": ("m", 1.0), "mm": ("m", 1e-3), "um": ("m", 1e-6),
    "1": ("1", 1.0), "%": ("1", 1e-2),
    "degC": ("degC", 1.0),
    "Pa": ("Pa", 1.0), "kPa": ("Pa", 1e3), "MPa": ("Pa", 1e6), "GPa": ("Pa", 1e9),
    "N": ("N", 1.0), "kN": ("N", 1e3),
    "m^4": ("m^4", 1.0),
    "Pa s": ("Pa s", 1.0), "mPa s": ("Pa s", 1e-3),
    "kg/m^3": ("kg/m^3", 1.0),
    "1/Pa": ("1/Pa", 1.0), "1/K": ("1/K", 1.0),
}


@dataclasses.dataclass(frozen=True)
class Distribution:
    """A one-dimensional distribution with an inverse CDF. Subclasses fill :meth:`ppf`."""

    def ppf(self, u) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

    def __call__(self, u) -> np.ndarray:
        return self.ppf(u)

    @property
    def support(self) -> tuple[float, float]:
        """The range the mapped samples can take (after clipping ``u``)."""
        lo, hi = self.ppf(np.array([U_CLIP, 1 - U_CLIP]))
        return float(lo), float(hi)

    @property
    def kind(self) -> str:
        return type(self).__name__.lower()

    def describe(self, scale: float = 1.0, unit: str = "") -> str:  # pragma: no cover - abstract
        raise NotImplementedError


def _unit_array(u) -> np.ndarray:
    u = np.asarray(u, dtype=float)
    if np.any(~np.isfinite(u)) or np.any((u < 0) | (u > 1)):
        raise InputError(f"unit-hypercube samples must lie in [0, 1], got min {np.nanmin(u)!r}, max {np.nanmax(u)!r}")
    return np.clip(u, U_CLIP, 1.0 - U_CLIP)


def _g(x: float, scale: float) -> str:
    return f"{x / scale:.6g}"


@dataclasses.dataclass(frozen=True)
class Uniform(Distribution):
    """Uniform on ``[low, high]``."""

    low: float
    high: float

    def __post_init__(self):
        if not (np.isfinite(self.low) and np.isfinite(self.high) and self.low < self.high):
            raise InputError(f"uniform: `low < high` must hold, but got (low={self.low!r}, high={self.high!r})")

    def ppf(self, u):
        u = _unit_array(u)
        return self.low + (self.high - self.low) * u

    @property
    def mean(self) -> float:
        return 0.5 * (self.low + self.high)

    def describe(self, scale=1.0, unit=""):
        return f"uniform [{_g(self.low, scale)}, {_g(self.high, scale)}] {unit}".strip()


@dataclasses.dataclass(frozen=True)
class LogUniform(Distribution):
    """Log-uniform on ``[low, high]``, ``0 < low < high``: uniform in ``log x``."""

    low: float
    high: float

    def __post_init__(self):
        if not (np.isfinite(self.low) and np.isfinite(self.high) and 0 < self.low < self.high):
            raise InputError(f"loguniform: `0 < low < high` must hold, but got (low={self.low!r}, high={self.high!r})")

    def ppf(self, u):
        u = _unit_array(u)
        return np.exp(np.log(self.low) + (np.log(self.high) - np.log(self.low)) * u)

    @property
    def mean(self) -> float:
        return (self.high - self.low) / math.log(self.high / self.low)

    def describe(self, scale=1.0, unit=""):
        return f"log-uniform [{_g(self.low, scale)}, {_g(self.high, scale)}] {unit}".strip()


@dataclasses.dataclass(frozen=True)
class Normal(Distribution):
    """Normal with ``mean`` and standard deviation ``std``."""

    mean: float
    std: float

    def __post_init__(self):
        if not (np.isfinite(self.mean) and np.isfinite(self.std) and self.std > 0):
            raise InputError(f"normal: needs a finite mean and `std > 0`, but got "
                             f"(mean={self.mean!r}, std={self.std!r})")

    def ppf(self, u):
        return self.mean + self.std * stats.norm.ppf(_unit_array(u))

    def describe(self, scale=1.0, unit=""):
        return f"normal mean {_g(self.mean, scale)}, std {_g(self.std, scale)} {unit}".strip()


@dataclasses.dataclass(frozen=True)
class TruncNormal(Distribution):
    """Normal ``(mean, std)`` truncated to ``[low, high]`` (renormalised; exact inverse CDF)."""

    mean: float
    std: float
    low: float
    high: float

    def __post_init__(self):
        if not (np.isfinite(self.std) and self.std > 0):
            raise InputError(f"truncnormal: `std > 0` must hold, but got (std={self.std!r})")
        if not (self.low < self.high):
            raise InputError(f"truncnormal: `low < high` must hold, but got (low={self.low!r}, high={self.high!r})")
        a, b = (self.low - self.mean) / self.std, (self.high - self.mean) / self.std
        if stats.norm.cdf(b) - stats.norm.cdf(a) < 1e-6:
            raise InputError(f"truncnormal: the bounds [{self.low!r}, {self.high!r}] hold almost none of the normal's "
                             f"probability (mean={self.mean!r}, std={self.std!r})")

    def _frozen(self):
        return stats.truncnorm((self.low - self.mean) / self.std, (self.high - self.mean) / self.std,
                               loc=self.mean, scale=self.std)

    def ppf(self, u):
        out = self._frozen().ppf(_unit_array(u))
        return np.clip(out, self.low, self.high)

    @property
    def support(self):
        return float(self.low), float(self.high)

    def describe(self, scale=1.0, unit=""):
        return (f"normal mean {_g(self.mean, scale)}, std {_g(self.std, scale)}, truncated to "
                f"[{_g(self.low, scale)}, {_g(self.high, scale)}] {unit}").strip()


@dataclasses.dataclass(frozen=True)
class Discrete(Distribution):
    """A discrete set ``values`` (strictly increasing) with probabilities ``weights`` (default equal).

    The inverse CDF of a discrete variable: ``u`` in the k-th slice of the cumulative weights maps
    to ``values[k]``. Sorting the values keeps the map monotone, which Morris and Sobol rely on
    (neighbouring unit samples give neighbouring values).
    """

    values: tuple[float, ...]
    weights: tuple[float, ...] | None = None

    def __post_init__(self):
        v = np.asarray(self.values, dtype=float)
        if v.ndim != 1 or v.size < 2:
            raise InputError(f"discrete: needs at least two values, got {list(self.values)!r}")
        if not np.all(np.isfinite(v)) or not np.all(np.diff(v) > 0):
            raise InputError(f"discrete: values must be finite and strictly increasing, got {list(self.values)!r}")
        if self.weights is not None:
            w = np.asarray(self.weights, dtype=float)
            if w.shape != v.shape or np.any(~np.isfinite(w)) or np.any(w < 0) or w.sum() <= 0:
                raise InputError(f"discrete: weights must be {v.size} non-negative numbers with a positive sum, "
                                 f"got {list(self.weights)!r}")

    @property
    def probabilities(self) -> np.ndarray:
        w = np.ones(len(self.values)) if self.weights is None else np.asarray(self.weights, dtype=float)
        return w / w.sum()

    def ppf(self, u):
        u = _unit_array(u)
        cum = np.cumsum(self.probabilities)
        cum[-1] = 1.0
        k = np.searchsorted(cum, u, side="left")
        return np.asarray(self.values, dtype=float)[np.minimum(k, len(self.values) - 1)]

    @property
    def support(self):
        return float(self.values[0]), float(self.values[-1])

    @property
    def mean(self) -> float:
        return float(np.dot(self.probabilities, self.values))

    def describe(self, scale=1.0, unit=""):
        vals = ", ".join(_g(v, scale) for v in self.values)
        w = "" if self.weights is None else " weights " + ", ".join(f"{p:.3g}" for p in self.probabilities)
        return f"discrete {{{vals}}}{w} {unit}".strip()


# --- the study-file form -------------------------------------------------------------------
DistributionName = Literal["uniform", "loguniform", "normal", "truncnormal", "discrete"]

_ALLOWED = {
    "uniform": {"bounds", "nominal", "tolerance", "relative_tolerance"},
    "loguniform": {"bounds"},
    "normal": {"nominal", "tolerance", "relative_tolerance", "sigmas", "std"},
    "truncnormal": {"nominal", "tolerance", "relative_tolerance", "sigmas", "std", "bounds"},
    "discrete": {"values", "weights"},
}
_COMMON = {"distribution", "unit", "provenance"}


class ParameterSpec(BaseModel):
    """One varied parameter in a study file (a mapping under ``parameters: {name: ...}``).

    Keys: ``distribution`` (uniform, loguniform, normal, truncnormal, discrete; may be left out
    with ``bounds`` alone -> uniform, or ``values`` -> discrete), ``bounds: [low, high]``,
    ``nominal`` (default: the reference design's value), ``tolerance`` (half-width, absolute) or
    ``relative_tolerance`` (fraction of the nominal),
    ``sigmas`` (how many standard deviations the tolerance spans, default 3), ``std``,
    ``values``, ``weights``, ``unit`` (of every number given here; default SI) and ``provenance``
    (where the range comes from; listed in the report).
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    distribution: DistributionName | None = None
    bounds: tuple[float, float] | None = None
    nominal: float | None = None
    tolerance: float | None = None
    relative_tolerance: float | None = None
    sigmas: float | None = None
    std: float | None = None
    values: tuple[float, ...] | None = None
    weights: tuple[float, ...] | None = None
    unit: str | None = None
    provenance: str = ""

    @model_validator(mode="after")
    def _consistent(self):
        given = {k for k in type(self).model_fields if getattr(self, k) not in (None, "")}
        kind = self.resolved_distribution(given)
        extra = given - _ALLOWED[kind] - _COMMON
        if extra:
            raise ValueError(f"key(s) {sorted(extra)} do not apply to a {kind} distribution; "
                             f"it takes {sorted(_ALLOWED[kind])}")
        self._check_numbers(kind)
        if kind in ("normal", "truncnormal"):
            self._check_normal(kind)
        elif kind == "discrete":
            self._check_discrete()
        else:
            self._check_range(kind)
        return self

    def _check_numbers(self, kind: str) -> None:
        """Unit, bounds and positive spreads, whatever the distribution."""
        if self.unit is not None and self.unit not in UNITS:
            from workbench.errors import unknown_name_message
            raise ValueError(unknown_name_message("unit", self.unit, UNITS))
        if self.bounds is not None:
            lo, hi = self.bounds
            if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
                raise ValueError(f"`bounds[0] < bounds[1]` must hold, but got bounds={list(self.bounds)!r}")
            if kind == "loguniform" and lo <= 0:
                raise ValueError(f"loguniform bounds must be > 0, got bounds={list(self.bounds)!r}")
        if self.tolerance is not None and self.relative_tolerance is not None:
            raise ValueError("give `tolerance` or `relative_tolerance`, not both")
        for key in ("tolerance", "relative_tolerance", "std", "sigmas"):
            v = getattr(self, key)
            if v is not None and not (math.isfinite(v) and v > 0):
                raise ValueError(f"`{key} > 0` must hold, but got {key}={v!r}")

    def _check_normal(self, kind: str) -> None:
        no_spread = self.std is None and self.tolerance is None and self.relative_tolerance is None
        if kind == "normal" and no_spread:
            raise ValueError("a normal distribution needs `std` or a `tolerance` (at `sigmas`, default 3)")
        if kind == "normal" and self.std is not None and (self.tolerance or self.relative_tolerance or self.sigmas):
            raise ValueError("give `std`, or `tolerance` with `sigmas`, not both")
        if kind == "truncnormal":
            if no_spread:
                raise ValueError("a truncnormal distribution needs `std` or a `tolerance` (at `sigmas`)")
            if self.std is not None and (self.tolerance or self.relative_tolerance):
                raise ValueError("give `std`, or `tolerance` with `sigmas`, not both")
            if self.bounds is None and self.tolerance is None and self.relative_tolerance is None:
                raise ValueError("a truncnormal distribution needs `bounds`, or a `tolerance` at `sigmas` "
                                 "standard deviations (then it is truncated at the tolerance)")

    def _check_range(self, kind: str) -> None:
        """uniform and loguniform."""
        if kind == "uniform" and self.bounds is None and self.tolerance is None and self.relative_tolerance is None:
            raise ValueError("a uniform distribution needs `bounds` or a `tolerance` band around the nominal")
        if kind == "uniform" and self.bounds is not None and (self.tolerance or self.relative_tolerance or
                                                               self.nominal is not None):
            raise ValueError("a uniform distribution takes `bounds`, or a `tolerance` around `nominal`, not both")
        if kind == "loguniform" and self.bounds is None:
            raise ValueError("a loguniform distribution needs `bounds`")

    def _check_discrete(self) -> None:
        if self.values is None or len(self.values) < 2:
            raise ValueError(f"a discrete distribution needs at least two `values`, got {self.values!r}")
        if any(b <= a for a, b in zip(self.values, self.values[1:])):
            raise ValueError(f"discrete `values` must be strictly increasing, got {list(self.values)!r}")
        if self.weights is not None and (len(self.weights) != len(self.values) or min(self.weights) < 0
                                         or sum(self.weights) <= 0):
            raise ValueError(f"`weights` must be {len(self.values)} non-negative numbers with a positive sum, "
                             f"got {list(self.weights)!r}")

    def resolved_distribution(self, given: set | None = None) -> str:
        """The distribution name; left out, it is inferred only in the two unambiguous cases:
        ``bounds`` alone -> uniform, ``values`` -> discrete."""
        if self.distribution is not None:
            return self.distribution
        given = given if given is not None else {k for k in type(self).model_fields
                                                 if getattr(self, k) not in (None, "")}
        if "values" in given or "weights" in given:
            return "discrete"
        if given - _COMMON <= {"bounds"}:
            return "uniform"
        raise ValueError(f"say which `distribution` ({', '.join(_ALLOWED)}) the keys {sorted(given - _COMMON)} "
                         "describe; it is inferred only from `bounds` alone (uniform) or `values` (discrete)")

    @property
    def scale(self) -> float:
        """Factor from the spec's unit to SI."""
        return 1.0 if self.unit is None else UNITS[self.unit][1]

    @property
    def si_unit(self) -> str | None:
        return None if self.unit is None else UNITS[self.unit][0]

    def to_distribution(self, nominal_si: float | None = None) -> Distribution:
        """The distribution in SI units; ``nominal_si`` is used when the spec gives no ``nominal``."""
        s = self.scale
        kind = self.resolved_distribution()
        nominal = self.nominal * s if self.nominal is not None else nominal_si
        bounds = None if self.bounds is None else (self.bounds[0] * s, self.bounds[1] * s)
        values = None if self.values is None else tuple(v * s for v in self.values)
        needs_nominal = kind in ("normal", "truncnormal") or (kind == "uniform" and bounds is None)
        if needs_nominal and nominal is None:
            raise InputError(f"{kind}: needs a `nominal` value (none given and no reference value)")
        if self.relative_tolerance is not None:
            tol = abs(nominal) * self.relative_tolerance
        else:
            tol = None if self.tolerance is None else self.tolerance * s
        if kind == "uniform":
            return Uniform(*bounds) if bounds is not None else Uniform(nominal - tol, nominal + tol)
        if kind == "loguniform":
            return LogUniform(*bounds)
        if kind == "discrete":
            return Discrete(values, None if self.weights is None else tuple(self.weights))
        sigmas = self.sigmas if self.sigmas is not None else 3.0
        std = self.std * s if self.std is not None else tol / sigmas
        if kind == "normal":
            return Normal(nominal, std)
        if bounds is None:  # truncated at the tolerance band
            half = tol if tol is not None else sigmas * std
            bounds = (nominal - half, nominal + half)
        return TruncNormal(nominal, std, bounds[0], bounds[1])


def map_unit_samples(u: np.ndarray, distributions: Sequence[Distribution]) -> np.ndarray:
    """Columns of unit-hypercube samples ``u`` (n, k) mapped through each distribution's inverse CDF."""
    u = np.asarray(u, dtype=float)
    if u.ndim != 2 or u.shape[1] != len(distributions):
        raise InputError(f"unit samples must have shape (n, {len(distributions)}), got {u.shape}")
    return np.column_stack([d.ppf(u[:, j]) for j, d in enumerate(distributions)]) if len(distributions) else u

"""Manufacturing-tolerance yield: the share of manufactured dampers that meet the requirements.

A drawing (a point of the design space) is made with deviations: each drilled hole's diameter
and axial position, each shim's thickness, the constant orifice ``d0``. A :class:`ToleranceSet`
holds one distribution per kind of deviation (:mod:`workbench.sensitivity.distributions`, the
same classes and study-file vocabulary as the sensitivity parameters, here centred on zero: a
deviation from the drawing value), drawn independently for every hole and shim.

The yield of a drawing is estimated from ``M`` manufactured copies, their deviations taken from
a scrambled Sobol' sequence (:class:`scipy.stats.qmc.Sobol`, the same ``M`` points for every
drawing: common random numbers, so that two drawings are compared on the same workshop
outcomes): ``yield = passed / M`` with a Wilson score interval
(:func:`workbench.sensitivity.methods.wilson_interval`). A copy passes when it meets every
envelope (violation at most the tolerance) under every robust condition and every functional
constraint (chamber pressure, shim stress, output limits); the geometric drawing rules
(ligament, stroke clearance, working-point clearance) are checked on the drawing, not on its
copies.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

import numpy as np

from workbench.damper import make_batch
from workbench.damper.design import DamperDesigns
from workbench.errors import InputError
from workbench.sensitivity.distributions import Distribution

#: deviations a tolerance set may hold: name -> (design field or parameter, per entry)
TOLERANCE_TARGETS = {
    "d0": ("d0", False),
    "inlet_diameter": ("inlet_diameters", True),
    "inlet_position": ("inlet_positions", True),
    "outlet_diameter": ("outlet_diameters", True),
    "shim_thickness": ("shim_thicknesses", True),
}
MIN_SIZE = 1.0e-6  # [m] a diameter or thickness never drawn below this (a deviation cannot remove the part)


@dataclasses.dataclass(frozen=True)
class ToleranceSet:
    """Deviation distributions [SI units, centred on 0] by name (:data:`TOLERANCE_TARGETS`)."""

    distributions: Mapping[str, Distribution]

    def __post_init__(self):
        bad = sorted(set(self.distributions) - set(TOLERANCE_TARGETS))
        if bad:
            raise InputError(f"unknown tolerance(s) {bad}; allowed: {sorted(TOLERANCE_TARGETS)}")

    def dimensions(self, designs: DamperDesigns) -> dict[str, int]:
        """Sobol' dimensions per tolerance: one per hole or shim slot of the batch."""
        out = {}
        for name in self.distributions:
            field, each = TOLERANCE_TARGETS[name]
            out[name] = getattr(designs, field).shape[1] if each else 1
        return out

    def unit_samples(self, M: int, d: int, seed: int) -> np.ndarray:
        """``M`` scrambled Sobol' points in ``[0, 1)^d`` (``M`` a power of two)."""
        from scipy.stats import qmc

        if M < 2 or M & (M - 1):
            raise InputError(f"tolerance samples must be a power of two >= 2, got {M!r}")
        return qmc.Sobol(d, scramble=True, seed=seed).random(M)

    def names(self, designs: DamperDesigns) -> list[str]:
        """One name per Sobol' dimension, in the order :meth:`apply` reads them
        (``inlet_diameter_0`` ... for per-hole tolerances)."""
        out = []
        for name, k in self.dimensions(designs).items():
            each = TOLERANCE_TARGETS[name][1]
            out += [f"{name}_{j}" for j in range(k)] if each else [name]
        return out

    def distributions_per_dimension(self, designs: DamperDesigns) -> list[Distribution]:
        """The deviation distribution of each dimension of :meth:`names`."""
        return [self.distributions[name] for name, k in self.dimensions(designs).items() for _ in range(k)]

    def manufacture(self, designs: DamperDesigns, M: int, seed: int) -> DamperDesigns:
        """``len(designs) * M`` manufactured copies, design-major (copy ``i * M + s`` is sample
        ``s`` of design ``i``), from ``M`` scrambled Sobol' points (:meth:`apply`)."""
        return self.apply(designs, self.unit_samples(M, max(1, sum(self.dimensions(designs).values())), seed))

    def apply(self, designs: DamperDesigns, u: np.ndarray) -> DamperDesigns:
        """Copies of every design for each row of unit samples ``u`` (M, dimensions of
        :meth:`names`), design-major: each drawing value plus its deviation (inverse CDF of
        ``u``), sizes kept above :data:`MIN_SIZE` and hole positions inside the stroke."""
        n = len(designs)
        dims = self.dimensions(designs)
        u = np.atleast_2d(np.asarray(u, dtype=float))
        M = len(u)
        if u.shape[1] < sum(dims.values()):
            raise InputError(f"unit samples need {sum(dims.values())} columns, got {u.shape[1]}")
        rep = designs[np.repeat(np.arange(n), M)]
        over: dict[str, np.ndarray] = {}
        col = 0
        half = rep.params["s_a"][:, None] / 2.0
        for name, dist in self.distributions.items():
            field, each = TOLERANCE_TARGETS[name]
            k = dims[name]
            dev = np.column_stack([dist.ppf(u[:, col + j]) for j in range(k)])  # (M, k)
            col += k
            dev = np.tile(dev, (n, 1))
            if not each:
                over[field] = np.maximum(rep.params[field] + dev[:, 0], MIN_SIZE)
                continue
            value = getattr(rep, field) + dev  # NaN (absent) entries stay NaN
            if field == "inlet_positions":
                value = np.clip(value, -half, half)
            else:
                value = np.where(np.isfinite(value), np.maximum(value, MIN_SIZE), value)
            over[field] = value
        return make_batch(rep, over, n=len(rep)) if over else rep


def yield_estimate(passed: np.ndarray, conf_level: float = 0.95) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Yield per drawing from ``passed`` (drawings, M) booleans: ``(yield, low, high)`` with the
    Wilson score interval at ``conf_level``."""
    from workbench.sensitivity.methods import wilson_interval

    passed = np.asarray(passed, dtype=bool)
    M = passed.shape[1]
    k = passed.sum(axis=1)
    lo_hi = np.array([wilson_interval(int(x), M, conf_level) for x in k]).reshape(-1, 2)
    return k / M, lo_hi[:, 0], lo_hi[:, 1]


#: what a sequential yield estimate decided: its interval above the target, below it, or neither at the cap
SIGNED, NOT_SIGNED, UNDECIDED = "signed", "not signed", "undecided at the cap"


def sequential_yield(passed_of, n: int, *, start: int, cap: int, target: float, conf_level: float = 0.95) -> dict:
    """The yield of ``n`` drawings estimated sequentially: ``start`` copies each, doubled for the
    drawings whose Wilson interval still contains ``target``, until it lies on one side (lower
    bound ``>= target``: :data:`SIGNED`; upper bound ``< target``: :data:`NOT_SIGNED`) or the next
    doubling would pass ``cap`` (:data:`UNDECIDED`). ``passed_of(indices, M)`` gives the
    ``(len(indices), M)`` pass flags of those drawings' first ``M`` copies (scrambled Sobol' points
    of one seed: the first ``M`` of ``2 M`` are the same copies). Returns arrays (n,): ``yield``,
    ``yield_low``, ``yield_high``, ``samples``, ``passed``, ``decision``, and ``first_yield`` (on the
    first ``start`` copies)."""
    out = {"yield": np.full(n, np.nan), "yield_low": np.full(n, np.nan), "yield_high": np.full(n, np.nan),
           "samples": np.zeros(n, int), "passed": np.zeros(n, int), "decision": np.array([UNDECIDED] * n, object),
           "first_yield": np.full(n, np.nan)}
    todo, M = np.arange(n), int(start)
    while len(todo):
        passed = np.asarray(passed_of(todo, M), dtype=bool)
        y, lo, hi = yield_estimate(passed, conf_level)
        if M == start:
            out["first_yield"][todo] = y
        out["yield"][todo], out["yield_low"][todo], out["yield_high"][todo] = y, lo, hi
        out["samples"][todo], out["passed"][todo] = M, passed.sum(axis=1)
        signed, below = lo >= target, hi < target
        out["decision"][todo[signed]] = SIGNED
        out["decision"][todo[below]] = NOT_SIGNED
        todo = todo[~(signed | below)]
        if 2 * M > cap:
            break
        M *= 2
    return out

"""Design variables of a redesign search, and how points of the search space become batches.

A *point* is a plain mapping ``{parameter name: value}`` in SI units: what an optuna trial
suggests, what is enqueued as a seed and what is stored in the journal. :class:`DesignSpace`
turns a list of points into one :class:`~workbench.damper.DamperDesigns` batch (optionally
repeated over a robust set of operating conditions), so that a whole batch of trials is a single
vectorised simulation.

Variables
---------
Besides any scalar name :func:`workbench.damper.make_batch` accepts (``d0``, ``d2``, ``d3``, ``d4``,
``Cd1``, ``h1``, ...), the space knows the variable-length parts of a design:

* ``inlet_count`` -- number of inlet holes (integer range);
* ``inlet_first`` and ``inlet_gap`` -- a *free* layout: the displacement at which the first hole
  is covered, then the centre spacing to each next hole (``each: true``: one gap per hole);
* ``s1``, ``ds1``, ``ds2`` -- the paper's *pattern* layout instead (eq. 12 as read in the design
  note), of which the first ``inlet_count`` holes are used;
* ``inlet_diameter`` (``d1`` is the same variable with one diameter for every hole);
* ``shim_count``, ``shim_thickness`` (``h``: one thickness for every shim);
* on a design with a shim stack as built, its per-shim parameters (``shim[2].diameter``,
  ``crossover.thickness``, ``preload.height``, ``lift_stop.gap``: :mod:`workbench.shim.variation`),
  typically with ``choices`` from a shim catalogue.

Variables with ``each=True`` become one optuna parameter per hole or shim, for the largest count
(``inlet_diameter_0`` ... ``inlet_diameter_7``); the entries beyond a trial's count are unused. The
search space therefore has a fixed dimension, which the multivariate TPE, NSGA-II and GP samplers
need.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence

import numpy as np

from workbench.damper import DamperDesigns, make_batch, pattern_positions
from workbench.damper.stack_batch import stack_names
from workbench.errors import InputError, unknown_name_message

INLET_NAMES = ("inlet_count", "inlet_first", "inlet_gap", "inlet_diameter")
SHIM_NAMES = ("shim_count", "shim_thickness")
PATTERN_NAMES = ("s1", "ds1", "ds2")
SPECIAL_NAMES = INLET_NAMES + SHIM_NAMES
ALIASES = {"d1": "inlet_diameter", "h": "shim_thickness"}
_REL = 1e-9  # relative slack of grid comparisons (values given in mm become inexact floats)


@dataclasses.dataclass(frozen=True)
class Values:
    """The values one design variable may take [SI units]: a range (optionally on a step grid),
    an integer range, or a list of choices (e.g. shim stock)."""

    low: float | None = None
    high: float | None = None
    step: float | None = None
    choices: tuple[float, ...] | None = None
    integer: bool = False

    def __post_init__(self):
        if self.choices is not None:
            if self.low is not None or self.high is not None or self.step is not None:
                raise InputError(f"give either choices or low/high/step, got {self!r}")
            ch = tuple(sorted({float(c) for c in self.choices}))
            if not ch or not all(math.isfinite(c) for c in ch):
                raise InputError(f"choices must be a non-empty list of finite numbers, got {self.choices!r}")
            object.__setattr__(self, "choices", ch)
            return
        if self.low is None or self.high is None:
            raise InputError(f"a range needs both low and high, got low={self.low!r}, high={self.high!r}")
        if not (math.isfinite(self.low) and math.isfinite(self.high)) or self.low > self.high:
            raise InputError(f"`low <= high` must hold, but got (low={self.low!r}, high={self.high!r}).")
        if self.step is not None and not (self.step > 0 and math.isfinite(self.step)):
            raise InputError(f"step must be > 0, got step={self.step!r}")
        if self.integer:
            if self.low != int(self.low) or self.high != int(self.high):
                raise InputError(f"an integer range needs integer bounds, got ({self.low!r}, {self.high!r})")
            object.__setattr__(self, "step", float(self.step or 1.0))
        elif self.step is not None:
            # optuna needs (high - low) to be a multiple of step: trim high onto the grid
            k = math.floor((self.high - self.low) / self.step * (1 + _REL) + _REL)
            object.__setattr__(self, "high", round(self.low + k * self.step, 12))

    # ------------------------------------------------------------------------------------------
    @classmethod
    def fixed(cls, value: float, integer: bool = False) -> Values:
        return cls(low=value, high=value, integer=integer)

    @property
    def lowest(self) -> float:
        return self.choices[0] if self.choices is not None else float(self.low)

    @property
    def highest(self) -> float:
        return self.choices[-1] if self.choices is not None else float(self.high)

    @property
    def is_fixed(self) -> bool:
        return self.lowest == self.highest

    def _even_choices(self) -> float | None:
        """The spacing when the choices lie on an even grid (then a stepped float is used)."""
        ch = self.choices
        if ch is None or len(ch) < 3:
            return None
        d = np.diff(ch)
        return float(d.mean()) if np.allclose(d, d.mean(), rtol=1e-6, atol=0) else None

    def grid(self) -> np.ndarray | None:
        """Every allowed value, for a discrete variable (else None)."""
        if self.choices is not None:
            return np.asarray(self.choices)
        if self.step is None:
            return None
        k = int(round((self.high - self.low) / self.step))
        return np.round(self.low + self.step * np.arange(k + 1), 12)

    def round(self, value: float) -> float:
        """The allowed value nearest to ``value`` (clipped into the range; snapped to the grid)."""
        value = float(value)
        if self.choices is not None:
            ch = np.asarray(self.choices)
            return float(ch[np.argmin(np.abs(ch - value))])
        value = min(max(value, float(self.low)), float(self.high))
        if self.step is not None:
            k = round((value - self.low) / self.step)
            value = round(float(self.low + k * self.step), 12)  # SI: 1e-12 m is far below any tolerance
            value = min(value, float(self.high))
        if self.integer:
            return float(int(round(value)))
        return value

    def contains(self, value: float) -> bool:
        return abs(self.round(value) - float(value)) <= _REL * max(1e-12, abs(float(value)))

    def distribution(self):
        """The optuna distribution of this variable."""
        import optuna.distributions as od

        if self.integer:
            return od.IntDistribution(int(self.low), int(self.high))
        if self.choices is not None:
            step = self._even_choices()
            if step is not None:
                return od.FloatDistribution(self.choices[0], self.choices[-1], step=step)
            return od.CategoricalDistribution(self.choices)
        return od.FloatDistribution(float(self.low), float(self.high), step=self.step)

    def suggest(self, trial, name: str) -> float:
        """Ask an optuna trial for this variable's value (snapped onto the allowed values)."""
        dist = self.distribution()
        import optuna.distributions as od

        if isinstance(dist, od.IntDistribution):
            return float(trial.suggest_int(name, dist.low, dist.high))
        if isinstance(dist, od.CategoricalDistribution):
            return float(trial.suggest_categorical(name, dist.choices))
        return self.round(trial.suggest_float(name, dist.low, dist.high, step=dist.step))


@dataclasses.dataclass(frozen=True)
class Variable:
    """A named design variable; ``each=True``: one value per hole (``inlet_gap``,
    ``inlet_diameter``) or per shim (``shim_thickness``)."""

    name: str
    values: Values
    each: bool = False


def _free_positions(first, gaps):
    """Hole positions of a free layout: ``x_0 = first``, ``x_k = x_{k-1} + gap_k``."""
    return np.concatenate([[first], first + np.cumsum(gaps)])


class DesignSpace:
    """The search space of a redesign: which parts of ``base`` vary, and over which values.

    Parameters
    ----------
    base : a batch of one design (the baseline, e.g. :func:`workbench.damper.reference_design`)
    variables : the design variables (:class:`Variable`), at most one per name
    """

    def __init__(self, base: DamperDesigns, variables: Sequence[Variable]):
        if len(base) != 1:
            raise InputError(f"the base of a design space must be one design, got a batch of {len(base)}")
        self.base = base
        names = [ALIASES.get(v.name, v.name) for v in variables]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise InputError(f"design variables given twice (d1 is inlet_diameter, h is shim_thickness): {dup}")
        self.variables: dict[str, Variable] = {}
        for v, n in zip(variables, names):
            each = v.each if v.name not in ALIASES else False
            self.variables[n] = dataclasses.replace(v, name=n, each=each)
        self._check()

    # --- validation ---------------------------------------------------------------------------
    def _check(self) -> None:
        valid = set(self.base.names()) | set(SPECIAL_NAMES)
        scalar_ok = (set(self.base.params) | set(PATTERN_NAMES) | set(self.base.outlet_groups)
                     | set(self.base.shim_symbols) | set(stack_names(self.base)))  # shim[k].diameter, ...
        for name, var in self.variables.items():
            if name not in valid:
                raise InputError(unknown_name_message("design variable", name, sorted(valid - {"inlet_positions",
                                 "inlet_diameters", "outlet_diameters", "shim_thicknesses"})))
            if name not in SPECIAL_NAMES and name not in scalar_ok and not name.startswith("outlet_diameters["):
                raise InputError(f"design variable {name!r} cannot be varied directly; use inlet_count, inlet_first, "
                                 "inlet_gap, inlet_diameter, shim_count, shim_thickness or a scalar parameter")
            if var.each and name not in ("inlet_gap", "inlet_diameter", "shim_thickness"):
                raise InputError(f"'each' applies to inlet_gap, inlet_diameter and shim_thickness, not {name!r}")
            if name in ("inlet_count", "shim_count") and not var.values.integer:
                raise InputError(f"{name} must be an integer range (low, high), got {var.values!r}")
            if name in ("inlet_count", "shim_count") and var.values.lowest < 1:
                raise InputError(f"{name} must be at least 1, got low={var.values.lowest!r}")
        free = {"inlet_first", "inlet_gap"} & set(self.variables)
        pattern = set(PATTERN_NAMES) & set(self.variables)
        if free and pattern:
            raise InputError(f"a layout is either free (inlet_first, inlet_gap) or the s1/ds1/ds2 pattern; "
                             f"got both {sorted(free)} and {sorted(pattern)}")
        if free and free != {"inlet_first", "inlet_gap"}:
            raise InputError(f"a free layout needs both inlet_first and inlet_gap, got only {sorted(free)}")
        if pattern and self.base.pattern is None and pattern != set(PATTERN_NAMES):
            raise InputError("the base design has no s1/ds1/ds2 pattern: give all of s1, ds1, ds2, "
                             f"got {sorted(pattern)}")
        shim_symbols = set(self.base.shim_symbols) & set(self.variables)
        if shim_symbols and ({"shim_count", "shim_thickness"} & set(self.variables)):
            raise InputError(f"single shims {sorted(shim_symbols)} cannot be varied together with "
                             "shim_count/shim_thickness")
        if self.layout == "fixed" and "inlet_count" in self.variables:
            if self.max_inlets > self.base.n_inlets[0]:
                raise InputError(f"inlet_count up to {self.max_inlets} needs a free (inlet_first, inlet_gap) or "
                                 "pattern (s1, ds1, ds2) layout: the base design has only "
                                 f"{self.base.n_inlets[0]} holes")

    # --- structure ----------------------------------------------------------------------------
    @property
    def layout(self) -> str:
        """"free", "pattern" or "fixed" (the base design's positions)."""
        if "inlet_first" in self.variables:
            return "free"
        if set(PATTERN_NAMES) & set(self.variables):
            return "pattern"
        return "fixed"

    @property
    def max_inlets(self) -> int:
        v = self.variables.get("inlet_count")
        return int(v.values.highest) if v else int(self.base.n_inlets[0])

    @property
    def max_shims(self) -> int:
        v = self.variables.get("shim_count")
        return int(v.values.highest) if v else int(self.base.n_shims[0])

    def parameters(self) -> dict[str, Values]:
        """Every optuna parameter of the space: {parameter name: values}, in a fixed order."""
        out = {}
        for name, var in self.variables.items():
            if not var.each:
                out[name] = var.values
                continue
            if name == "inlet_gap":
                keys = range(1, self.max_inlets)
            elif name == "inlet_diameter":
                keys = range(self.max_inlets)
            else:
                keys = range(self.max_shims)
            for k in keys:
                out[f"{name}_{k}"] = var.values
        return out

    def distributions(self) -> dict:
        return {k: v.distribution() for k, v in self.parameters().items()}

    def suggest(self, trial) -> dict[str, float]:
        """A point from an optuna trial (every parameter of the space is suggested)."""
        return {k: v.suggest(trial, k) for k, v in self.parameters().items()}

    def round(self, point: Mapping[str, float]) -> dict[str, float]:
        """The point with every value snapped to its allowed values (manufacturable sizes)."""
        params = self.parameters()
        missing = sorted(set(params) - set(point))
        if missing:
            raise InputError(f"point lacks parameters {missing}")
        return {k: params[k].round(point[k]) for k in params}

    def random_points(self, n: int, seed: int) -> list[dict[str, float]]:
        """``n`` points drawn uniformly over the allowed values (tests, benchmarks)."""
        rng = np.random.default_rng(seed)
        out = []
        for _ in range(n):
            p = {}
            for k, v in self.parameters().items():
                g = v.grid()
                p[k] = float(rng.choice(g)) if g is not None else float(rng.uniform(v.lowest, v.highest))
            out.append(p)
        return out

    # --- points -> design arrays --------------------------------------------------------------
    def _inlets(self, point) -> tuple[np.ndarray, np.ndarray]:
        """Positions and diameters [m] of the inlet holes of one point (unsorted, no NaN)."""
        base = self.base
        count = int(point["inlet_count"]) if "inlet_count" in self.variables else int(base.n_inlets[0])
        if self.layout == "free":
            gap = self.variables["inlet_gap"]
            gaps = [point[f"inlet_gap_{k}"] if gap.each else point["inlet_gap"] for k in range(1, count)]
            pos = _free_positions(point["inlet_first"], np.asarray(gaps, dtype=float))
        elif self.layout == "pattern":
            pat = {k: (point[k] if k in self.variables else float(base.pattern[k][0])) for k in PATTERN_NAMES}
            pairs = math.ceil(count / 2)
            pos = pattern_positions(base.params["s_a"][:1], np.array([pat["s1"]]), np.array([pat["ds1"]]),
                                    np.array([pat["ds2"]]), pairs)[0, :count]
        else:
            bp = base.inlet_positions[0]
            pos = bp[np.isfinite(bp)][:count]
        dia_var = self.variables.get("inlet_diameter")
        if dia_var is None:
            bd = base.inlet_diameters[0]
            bd = bd[np.isfinite(bd)]
            dia = bd[:count] if len(bd) >= count else np.full(count, float(np.mean(bd)))
        elif dia_var.each:
            dia = np.array([point[f"inlet_diameter_{k}"] for k in range(count)])
        else:
            dia = np.full(count, point["inlet_diameter"])
        return np.asarray(pos, dtype=float), np.asarray(dia, dtype=float)

    def _shims(self, point) -> np.ndarray:
        base = self.base
        bt = base.shim_thicknesses[0]
        bt = bt[np.isfinite(bt)]
        count = int(point["shim_count"]) if "shim_count" in self.variables else len(bt)
        var = self.variables.get("shim_thickness")
        if var is None:
            return bt[:count] if len(bt) >= count else np.full(count, float(np.mean(bt)))
        if var.each:
            return np.array([point[f"shim_thickness_{k}"] for k in range(count)])
        return np.full(count, point["shim_thickness"])

    def holes(self, point) -> tuple[np.ndarray, np.ndarray]:
        """Inlet positions and diameters of one point, sorted by position [m]."""
        pos, dia = self._inlets(point)
        order = np.argsort(pos, kind="stable")
        return pos[order], dia[order]

    def overrides(self, points: Sequence[Mapping[str, float]]) -> dict[str, np.ndarray]:
        """:func:`make_batch` overrides for a list of points (whole arrays for holes and shims)."""
        n = len(points)
        out: dict[str, np.ndarray] = {}
        s_half = float(self.base.params["s_a"][0]) / 2.0
        varies_inlets = bool(set(INLET_NAMES) & set(self.variables)) or self.layout == "pattern"
        if varies_inlets:
            k = self.max_inlets
            P = np.full((n, k), np.nan)
            D = np.full((n, k), np.nan)
            for i, p in enumerate(points):
                pos, dia = self.holes(p)
                # a hole beyond the stroke is never covered: simulate it at the stroke end (the
                # stroke constraint reports it), so that the batch stays a valid design
                P[i, :len(pos)] = np.clip(pos, -s_half, s_half)
                D[i, :len(dia)] = dia
            out["inlet_positions"] = P
            out["inlet_diameters"] = D
        if {"shim_count", "shim_thickness"} & set(self.variables):
            S = np.full((n, self.max_shims), np.nan)
            for i, p in enumerate(points):
                t = self._shims(p)
                S[i, :len(t)] = t
            out["shim_thicknesses"] = S
        for name in self.variables:
            if name in SPECIAL_NAMES or name in PATTERN_NAMES:
                continue
            out[name] = np.array([p[name] for p in points], dtype=float)
        return out

    def batch(self, points: Sequence[Mapping[str, float]],
              conditions: Sequence[Mapping[str, float]] | None = None) -> DamperDesigns:
        """One batch of ``len(points) * len(conditions)`` designs, point-major: design
        ``i * m + j`` is point ``i`` under condition ``j`` (e.g. ``{"T": 20.0, "eps0": 5e-3}``)."""
        conditions = list(conditions) if conditions else [{}]
        m = len(conditions)
        over = {k: np.repeat(v, m, axis=0) for k, v in self.overrides(points).items()}
        cond_names = sorted({k for c in conditions for k in c})
        for name in cond_names:
            if name in over:
                raise InputError(f"condition parameter {name!r} is also a design variable")
            nominal = float(self.base.value(name)[0]) if name in self.base.names() else np.nan
            col = np.array([c.get(name, nominal) for c in conditions], dtype=float)
            over[name] = np.tile(col, len(points))
        n = len(points) * m
        return make_batch(self.base, over, n=n)

    def design(self, point: Mapping[str, float]) -> DamperDesigns:
        """The design (batch of one) of a point."""
        return self.batch([point])

    def with_base(self, base: DamperDesigns) -> DesignSpace:
        return DesignSpace(base, list(self.variables.values()))


# --- geometric constraints ------------------------------------------------------------------
def ligament_widths(positions: np.ndarray, diameters: np.ndarray, rows: int = 1) -> np.ndarray:
    """Smallest wall between the edges of neighbouring inlet holes of one row [m], per design.

    The holes of a design, sorted by the displacement at which they are covered, are drilled in
    ``rows`` angular rows around the rod, taken in turn (hole ``k`` in row ``k mod rows``: the
    paper's pairs are two rows). Within a row, neighbours ``j`` and ``k`` leave the wall
    ``|x_k - x_j| - (d_j + d_k) / 2`` between their edges. ``inf`` when no row has two holes.

    Parameters
    ----------
    positions, diameters : (designs, holes) [m], NaN = absent
    rows : number of angular rows (>= 1)
    """
    if rows < 1:
        raise InputError(f"rows must be >= 1, got {rows!r}")
    positions = np.atleast_2d(np.asarray(positions, dtype=float))
    diameters = np.atleast_2d(np.asarray(diameters, dtype=float))
    out = np.full(positions.shape[0], np.inf)
    for i in range(positions.shape[0]):
        ok = np.isfinite(positions[i])
        p, d = positions[i][ok], diameters[i][ok]
        order = np.argsort(p, kind="stable")
        p, d = p[order], d[order]
        if len(p) > rows:
            wall = (p[rows:] - p[:-rows]) - 0.5 * (d[rows:] + d[:-rows])
            out[i] = wall.min()
    return out


def stroke_clearances(positions: np.ndarray, diameters: np.ndarray, stroke) -> np.ndarray:
    """Smallest distance of an inlet-hole edge inside the stroke ends ``-s_a/2 .. s_a/2`` [m]
    (negative: a hole reaches beyond the stroke), per design."""
    positions = np.atleast_2d(np.asarray(positions, dtype=float))
    diameters = np.atleast_2d(np.asarray(diameters, dtype=float))
    half = np.asarray(stroke, dtype=float).reshape(-1, 1) / 2.0
    r = diameters / 2.0
    room = np.minimum(half - (positions + r), (positions - r) + half)
    room = np.where(np.isfinite(positions), room, np.inf)
    return room.min(axis=1)


def working_point_clearances(positions: np.ndarray, diameters: np.ndarray, x_working) -> np.ndarray:
    """Distance from the damper's displacement at the pantograph's working height ``x_working``
    [m] to the nearest inlet-hole edge [m], per design (negative: the working point lies over a
    hole, whose coverage then changes with every oscillation in operation; +inf: no hole).

    A hole at ``p`` of diameter ``d`` spans ``p - d/2 .. p + d/2`` along the stroke."""
    positions = np.atleast_2d(np.asarray(positions, dtype=float))
    diameters = np.atleast_2d(np.asarray(diameters, dtype=float))
    xw = np.asarray(x_working, dtype=float).reshape(-1, 1)
    gap = np.abs(positions - xw) - diameters / 2.0
    return np.where(np.isfinite(positions), gap, np.inf).min(axis=1)

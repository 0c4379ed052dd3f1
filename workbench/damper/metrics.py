"""Figures that describe a damper's F-x loop, per design, vectorised: the metric catalogue.

Every metric takes a :class:`~workbench.damper.simulate.SimulationResult` and returns an array
of shape (designs,), computed over the last cycle of a periodic excitation. The catalogue
(:data:`CATALOGUE`) gives each a unit and a one-line definition; studies refer to them by name.

Sections of the paper's Fig. 8 (design note): a-b all rod holes open, b-c holes being covered
(the steep rise), c-d only d0 left until the end of stroke, d-e-a compression (valve plateau).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np
import pandas as pd

from workbench.errors import InputError


@dataclasses.dataclass(frozen=True)
class Metric:
    name: str
    unit: str
    description: str
    fn: Callable


def _branch(res, extension: bool):
    """Masks (samples,) of the extension (v > 0) or compression (v < 0) samples of the last cycle."""
    last = res.excitation.last_cycle()
    v = res.excitation.v
    eps = 1e-9 * res.excitation.velocity_amplitude  # rounding: sin(2 pi k) is not exactly 0
    return last & ((v > eps) if extension else (v < -eps))


def peak_extension_force(res):
    """Largest tension force during extension [N]."""
    m = _branch(res, True)
    return res.force[:, m].max(axis=1)


def peak_compression_force(res):
    """Largest compression force magnitude during compression [N]."""
    m = _branch(res, False)
    return (-res.force[:, m]).max(axis=1)


def compression_plateau(res):
    """Median compression force magnitude while |v| >= half its amplitude [N] (section d-e-a)."""
    m = _branch(res, False) & (np.abs(res.excitation.v) >= 0.5 * res.excitation.velocity_amplitude)
    return np.median(-res.force[:, m], axis=1)


def compression_plateau_spread(res):
    """(max - min) / median of the compression force while |v| >= half its amplitude [-]."""
    m = _branch(res, False) & (np.abs(res.excitation.v) >= 0.5 * res.excitation.velocity_amplitude)
    f = -res.force[:, m]
    return (f.max(axis=1) - f.min(axis=1)) / np.median(f, axis=1)


def first_hole_position(res):
    """Displacement where the first inlet hole starts to be covered: end of section a-b [m]."""
    pos = getattr(res.designs, "inlet_positions", None)
    if pos is None:
        return np.full(res.n, np.nan)
    return np.nanmin(np.where(np.isfinite(pos), pos, np.inf), axis=1)


def last_hole_position(res):
    """Displacement where the last inlet hole is covered: end of section b-c [m]."""
    pos = getattr(res.designs, "inlet_positions", None)
    if pos is None:
        return np.full(res.n, np.nan)
    return np.nanmax(np.where(np.isfinite(pos), pos, -np.inf), axis=1)


def open_holes_force(res):
    """Largest extension force while every inlet hole is open (section a-b) [N]."""
    m = _branch(res, True)
    x = res.excitation.x[m]
    first = first_hole_position(res)
    inside = x[None, :] < first[:, None]
    f = np.where(inside, res.force[:, m], -np.inf)
    return np.where(inside.any(axis=1), f.max(axis=1), np.nan)


def _first_crossing_x(res, level):
    """First extension displacement where the force reaches ``level`` (designs,) [m]."""
    m = _branch(res, True)
    f = res.force[:, m]
    x = res.excitation.x[m]
    hit = f >= level[:, None]
    j = np.argmax(hit, axis=1)
    return np.where(hit.any(axis=1), x[j], np.nan)


def cushion_onset(res):
    """Displacement where the extension force has risen 5 % of the way from the a-b level to its
    peak: where the steep rise (the cushion) starts [m]."""
    low = np.nan_to_num(open_holes_force(res), nan=0.0)
    return _first_crossing_x(res, low + 0.05 * (peak_extension_force(res) - low))


def cushion_peak_position(res):
    """Displacement of the peak extension force [m] (end of the rise, start of c-d)."""
    m = _branch(res, True)
    return res.excitation.x[m][np.argmax(res.force[:, m], axis=1)]


def energy_per_cycle(res):
    """Energy dissipated over the last cycle, ``oint F dx = int F v dt`` [J]."""
    return res.dissipated_energy()


def extension_energy(res):
    """Energy dissipated in the extension stroke of the last cycle [J]."""
    return res.dissipated_energy(_branch(res, True))


def max_pressure(res):
    """Largest chamber pressure (gauge) over the last cycle [Pa]."""
    return res.pressure[:, res.excitation.last_cycle()].max(axis=1)


def end_of_stroke_force(res):
    """Extension force at the end of the extension stroke, where v returns to 0 (point d) [N]."""
    idx = np.flatnonzero(_branch(res, True))
    return res.force[:, idx[-1]]


CATALOGUE: dict[str, Metric] = {
    m.name: m
    for m in [
        Metric("peak_extension_force", "N", peak_extension_force.__doc__, peak_extension_force),
        Metric("peak_compression_force", "N", peak_compression_force.__doc__, peak_compression_force),
        Metric("compression_plateau", "N", compression_plateau.__doc__, compression_plateau),
        Metric("compression_plateau_spread", "1", compression_plateau_spread.__doc__, compression_plateau_spread),
        Metric("open_holes_force", "N", open_holes_force.__doc__, open_holes_force),
        Metric("cushion_onset", "m", cushion_onset.__doc__, cushion_onset),
        Metric("cushion_peak_position", "m", cushion_peak_position.__doc__, cushion_peak_position),
        Metric("first_hole_position", "m", first_hole_position.__doc__, first_hole_position),
        Metric("last_hole_position", "m", last_hole_position.__doc__, last_hole_position),
        Metric("energy_per_cycle", "J", energy_per_cycle.__doc__, energy_per_cycle),
        Metric("extension_energy", "J", extension_energy.__doc__, extension_energy),
        Metric("max_pressure", "Pa", max_pressure.__doc__, max_pressure),
        Metric("end_of_stroke_force", "N", end_of_stroke_force.__doc__, end_of_stroke_force),
    ]
}


def metric(name: str) -> Metric:
    from workbench.errors import unknown_name_message

    if name not in CATALOGUE:
        raise InputError(unknown_name_message("metric", name, CATALOGUE))
    return CATALOGUE[name]


def evaluate(res, names) -> dict[str, np.ndarray]:
    """Named metrics of a result: {name: (designs,) array}; NaN where a design did not converge."""
    out = {}
    for name in names:
        val = np.asarray(metric(name).fn(res), dtype=float)
        out[name] = np.where(res.converged, val, np.nan)
    return out


def catalogue_table() -> pd.DataFrame:
    return pd.DataFrame([{"metric": m.name, "unit": m.unit, "definition": " ".join(m.description.split())}
                         for m in CATALOGUE.values()])


# --- target envelopes ----------------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class Envelope:
    """Upper and lower force bounds against displacement on one branch of the loop.

    ``x`` [m] increasing, ``upper``/``lower`` [N] (signed: compression forces negative), linear
    interpolation in between; outside ``x[0]..x[-1]`` the branch is not constrained.
    """

    x: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    branch: str = "extension"

    def __post_init__(self):
        x, lo, up = (np.asarray(a, dtype=float) for a in (self.x, self.lower, self.upper))
        if x.ndim != 1 or x.size < 2 or lo.shape != x.shape or up.shape != x.shape:
            raise InputError(f"envelope needs x, lower, upper of the same length >= 2, "
                             f"got {x.shape}, {lo.shape}, {up.shape}")
        if not np.all(np.diff(x) > 0):
            raise InputError(f"envelope x must be strictly increasing, got {x.tolist()}")
        if np.any(lo > up):
            k = int(np.argmax(lo > up))
            raise InputError(f"envelope lower bound above upper bound at x = {x[k]!r} m: "
                             f"lower={lo[k]!r}, upper={up[k]!r} N")
        if self.branch not in ("extension", "compression"):
            raise InputError(f"envelope branch must be 'extension' or 'compression', got {self.branch!r}")
        for k, a in (("x", x), ("lower", lo), ("upper", up)):
            object.__setattr__(self, k, a)


def envelope_violation(res, envelope: Envelope) -> np.ndarray:
    """Root-mean-square force outside the envelope over the branch samples it covers [N].

    ``sqrt(mean((F - upper)_+^2 + (lower - F)_+^2))`` over the samples of the branch with
    ``x`` in the envelope's range; zero exactly when the loop stays inside.
    """
    m = _branch(res, envelope.branch == "extension")
    x = res.excitation.x
    m &= (x >= envelope.x[0]) & (x <= envelope.x[-1])
    if not m.any():
        raise InputError("the excitation never reaches the envelope's displacement range on its branch")
    up = np.interp(x[m], envelope.x, envelope.upper)
    lo = np.interp(x[m], envelope.x, envelope.lower)
    f = res.force[:, m]
    excess = np.maximum(f - up, 0.0) ** 2 + np.maximum(lo - f, 0.0) ** 2
    return np.sqrt(excess.mean(axis=1))


# --- chamber pressures against the rating (issue 14) -------------------------------------------
# Not registered in CATALOGUE here (the lead wires them into the studies): CHAMBER_METRICS below.
def _chamber_pressures(res):
    """(P_e, P_c) [Pa gauge], (designs, samples): the two chambers' histories, or for a single-pressure
    result its one pressure as the loaded chamber's (annulus in extension, both chambers in compression)."""
    if getattr(res, "pressure_extension", None) is not None:
        return res.pressure_extension, res.pressure_compression
    ext = res.excitation.v >= 0.0
    return res.pressure, np.where(ext, 0.0, res.pressure)


def max_extension_chamber_pressure(res):
    """Largest gauge pressure of the extension (annulus) chamber over the last cycle [Pa]."""
    pe, _ = _chamber_pressures(res)
    return pe[:, res.excitation.last_cycle()].max(axis=1)


def max_compression_chamber_pressure(res):
    """Largest gauge pressure of the compression (bore) chamber over the last cycle [Pa]."""
    _, pc = _chamber_pressures(res)
    return pc[:, res.excitation.last_cycle()].max(axis=1)


def _rated(res):
    params = getattr(res.designs, "params", {})
    return params["rated_pressure"] if "rated_pressure" in params else np.full(res.n, np.inf)


def rated_pressure_ratio(res):
    """Largest chamber pressure over the last cycle divided by the design's rated pressure [-]
    (> 1: the excitation overloads the damper; 0 for an unrated design)."""
    return np.maximum(max_extension_chamber_pressure(res), max_compression_chamber_pressure(res)) / _rated(res)


def exceeds_rated_pressure(res):
    """1 where a chamber pressure exceeds the design's rated pressure in the last cycle, else 0 [-]."""
    return (rated_pressure_ratio(res) > 1.0).astype(float)


CHAMBER_METRICS: tuple[Metric, ...] = tuple(
    Metric(fn.__name__, unit, fn.__doc__, fn)
    for fn, unit in ((max_extension_chamber_pressure, "Pa"), (max_compression_chamber_pressure, "Pa"),
                     (rated_pressure_ratio, "1"), (exceeds_rated_pressure, "1")))

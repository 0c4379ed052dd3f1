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


def branch_mask(res, branch: str) -> np.ndarray:
    """Mask (samples,) of the ``"extension"`` or ``"compression"`` samples of the last cycle
    (:meth:`workbench.excitation.Excitation.branch`)."""
    return res.excitation.branch(branch)


def columns(a: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """``a[:, mask]`` for a (designs, samples) history: a view when the masked samples are one
    contiguous run (a stroke, the last cycle), a copy otherwise. The same numbers either way."""
    idx = np.flatnonzero(mask)
    if len(idx) and idx[-1] - idx[0] + 1 == len(idx):
        return a[:, idx[0]:idx[-1] + 1]
    return a[:, mask]


def peak_extension_force(res):
    """Largest tension force during extension [N]."""
    m = branch_mask(res, "extension")
    return columns(res.force, m).max(axis=1)


def peak_compression_force(res):
    """Largest compression force magnitude during compression [N]."""
    m = branch_mask(res, "compression")
    return (-columns(res.force, m)).max(axis=1)


def compression_plateau(res):
    """Median compression force magnitude while |v| ≥ half its amplitude [N] (section d-e-a)."""
    m = branch_mask(res, "compression") & (np.abs(res.excitation.v) >= 0.5 * res.excitation.velocity_amplitude)
    return np.median(-columns(res.force, m), axis=1)


def compression_plateau_spread(res):
    """(max − min) / median of the compression force while |v| ≥ half its amplitude [-]."""
    m = branch_mask(res, "compression") & (np.abs(res.excitation.v) >= 0.5 * res.excitation.velocity_amplitude)
    f = -columns(res.force, m)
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
    m = branch_mask(res, "extension")
    x = res.excitation.x[m]
    first = first_hole_position(res)
    inside = x[None, :] < first[:, None]
    f = np.where(inside, columns(res.force, m), -np.inf)
    return np.where(inside.any(axis=1), f.max(axis=1), np.nan)


def _first_crossing_x(res, level):
    """First extension displacement where the force reaches ``level`` (designs,) [m]."""
    m = branch_mask(res, "extension")
    f = columns(res.force, m)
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
    m = branch_mask(res, "extension")
    return res.excitation.x[m][np.argmax(columns(res.force, m), axis=1)]


def energy_per_cycle(res):
    """Energy dissipated over the last cycle, ∮F dx = ∫F v dt [J]."""
    return res.dissipated_energy()


def extension_energy(res):
    """Energy dissipated in the extension stroke of the last cycle [J]."""
    return res.dissipated_energy(branch_mask(res, "extension"))


def max_pressure(res):
    """Largest chamber pressure (gauge) over the last cycle [Pa]."""
    return columns(res.pressure, res.excitation.last_cycle()).max(axis=1)


def end_of_stroke_force(res):
    """Extension force at the end of the extension stroke, where v returns to 0 (point d) [N]."""
    idx = np.flatnonzero(branch_mask(res, "extension"))
    return res.force[:, idx[-1]]


def cushion_onset_interpolated(res):
    """Displacement where the extension force has risen 5 % of the way from the a-b level to its
    peak, interpolated linearly between the two samples that bracket the crossing [m].

    The same definition as :func:`cushion_onset`, which reports the first sample past the crossing
    and so moves in steps of the sample spacing (about 0.08 mm at 2000 samples per cycle): too
    coarse for hole-position tolerances of +-0.05 mm.
    """
    m = branch_mask(res, "extension")
    low = np.nan_to_num(open_holes_force(res), nan=0.0)
    level = low + 0.05 * (peak_extension_force(res) - low)
    f = columns(res.force, m)
    x = res.excitation.x[m]
    hit = f >= level[:, None]
    j = np.argmax(hit, axis=1)
    rows = np.arange(f.shape[0])
    j0 = np.maximum(j - 1, 0)
    f0, f1 = f[rows, j0], f[rows, j]
    rise = f1 - f0
    frac = np.clip(np.divide(level - f0, rise, out=np.ones_like(rise), where=rise > 0), 0.0, 1.0)
    xi = np.where(j > 0, x[j0] + frac * (x[j] - x[j0]), x[j])
    return np.where(hit.any(axis=1), xi, np.nan)


def peak_compression_pressure(res):
    """Largest chamber pressure (gauge) during the compression stroke of the last cycle [Pa]:
    the pressure that lifts the shim stack, eq. (17)."""
    m = branch_mask(res, "compression")
    return columns(res.pressure, m).max(axis=1) if m.any() else np.zeros(res.n)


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
        Metric("cushion_onset_interpolated", "m", cushion_onset_interpolated.__doc__, cushion_onset_interpolated),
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
    """The catalogue as a table: metric, unit and definition (the docstring's first paragraph)."""
    rows = [{"metric": m.name, "unit": m.unit, "definition": " ".join(m.description.split("\n\n")[0].split())}
            for m in CATALOGUE.values()]
    return pd.DataFrame(rows)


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
            raise InputError("envelope needs x, lower, upper of the same length >= 2, "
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


def envelope_margin(res, envelope: Envelope) -> np.ndarray:
    """Smallest distance of the loop to the nearer bound, as a fraction of the band width [-],
    per design: positive inside (0.5 = on the centre line everywhere), negative outside."""
    m = branch_mask(res, envelope.branch)
    x = res.excitation.x
    m &= (x >= envelope.x[0]) & (x <= envelope.x[-1])
    up = np.interp(x[m], envelope.x, envelope.upper)
    lo = np.interp(x[m], envelope.x, envelope.lower)
    width = np.maximum(up - lo, 1e-9)
    f = columns(res.force, m)
    return np.min(np.minimum(up - f, f - lo) / width, axis=1)


def envelope_violation(res, envelope: Envelope) -> np.ndarray:
    """Root-mean-square force outside the envelope over the branch samples it covers [N].

    ``sqrt(mean((F - upper)_+^2 + (lower - F)_+^2))`` over the samples of the branch with
    ``x`` in the envelope's range; zero exactly when the loop stays inside.
    """
    m = branch_mask(res, envelope.branch)
    x = res.excitation.x
    m &= (x >= envelope.x[0]) & (x <= envelope.x[-1])
    if not m.any():
        raise InputError("the excitation never reaches the envelope's displacement range on its branch")
    up = np.interp(x[m], envelope.x, envelope.upper)
    lo = np.interp(x[m], envelope.x, envelope.lower)
    f = columns(res.force, m)
    over = f - up                      # (F - upper)_+^2 + (lower - F)_+^2 in two temporaries
    np.maximum(over, 0.0, out=over)
    over *= over
    under = lo - f
    np.maximum(under, 0.0, out=under)
    under *= under
    over += under
    return np.sqrt(over.mean(axis=1))


# --- the paper's Fig. 8 sections -----------------------------------------------------------
SECTION_NAMES = {
    "a-b": "all rod orifices open",
    "b-c": "orifices covered one after another",
    "c-d": "only d0 left, to the end of stroke",
    "d-e-a": "compression: shim-stack valve plateau",
}


def section_masks(res, design: int = 0) -> dict[str, np.ndarray]:
    """Sample masks (samples,) of the Fig. 8 sections of one design's last cycle: a-b before the
    first inlet hole, b-c while the holes are being covered, c-d after the last one, d-e-a the
    compression stroke."""
    x = res.excitation.x
    first = first_hole_position(res)[design]
    last = last_hole_position(res)[design]
    ext = branch_mask(res, "extension")
    return {"a-b": ext & (x < first), "b-c": ext & (x >= first) & (x < last), "c-d": ext & (x >= last),
            "d-e-a": branch_mask(res, "compression")}


def section_table(res, design: int = 0) -> pd.DataFrame:
    """Force levels of the Fig. 8 sections of one design [m, N]: displacement range and the
    minimum, maximum and mean force (magnitude in compression, section d-e-a)."""
    x, force = res.excitation.x, res.force[design]
    rows = []
    for name, m in section_masks(res, design).items():
        f = np.abs(force[m]) if name == "d-e-a" else force[m]
        rows.append({"section": name, "meaning": SECTION_NAMES[name], "x_from_m": x[m].min(), "x_to_m": x[m].max(),
                     "force_min_N": f.min(), "force_max_N": f.max(), "force_mean_N": f.mean()})
    return pd.DataFrame(rows)


def section_points(res, design: int = 0) -> dict[str, int]:
    """Sample indices of the points a-e of Fig. 8 for one design: a start of extension, b the
    first hole reached, c the last hole covered, d end of extension, e fastest compression."""
    ex = res.excitation
    ext = np.flatnonzero(branch_mask(res, "extension"))
    cmp_ = np.flatnonzero(branch_mask(res, "compression"))
    first = first_hole_position(res)[design]
    last = last_hole_position(res)[design]
    return {"a": int(ext[0]), "b": int(ext[np.searchsorted(ex.x[ext], first)]),
            "c": int(ext[min(np.searchsorted(ex.x[ext], last), len(ext) - 1)]), "d": int(ext[-1]),
            "e": int(cmp_[np.argmax(np.abs(ex.v[cmp_]))])}


# --- chamber pressures against the rating ------------------------------------------------------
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
    return columns(pe, res.excitation.last_cycle()).max(axis=1)


def max_compression_chamber_pressure(res):
    """Largest gauge pressure of the compression (bore) chamber over the last cycle [Pa]."""
    _, pc = _chamber_pressures(res)
    return columns(pc, res.excitation.last_cycle()).max(axis=1)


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
CATALOGUE.update({m.name: m for m in CHAMBER_METRICS})

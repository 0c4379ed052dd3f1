"""The extension-stroke orifice network, eqs. (12)-(13), and the guide-seat shielding laws.

Inlet hole k is described by the displacement ``x_k`` at which the guide-seat edge passes its
centre, and its diameter. The paper's step law shuts it at once when ``x >= x_k``; the
partial-coverage law closes it gradually as a circular segment over ``x_k - r .. x_k + r``.

The scalar laws are ``register_jitable``: plain numpy functions from Python, compiled into the
kernels from numba code. The batch function :func:`inlet_open_area` runs compiled over
(designs, samples, holes).
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numba.extending import register_jitable

SHIELDING_LAWS = ("step", "partial")
FLOW_NETWORKS = ("physical", "literal")
_TINY = 1e-300  # keeps a/b-type formulas finite when both areas are zero, without branches


def circle_area(diameter):
    return np.pi / 4.0 * diameter**2


@register_jitable
def circular_segment_area(r, h):
    """Area [m^2] of a circle of radius ``r`` cut by a chord at height ``h`` (0..2r) from its edge.

    ``r^2 acos((r-h)/r) - (r-h) sqrt(2 r h - h^2)`` (design note, partial coverage). Scalars.
    """
    if h <= 0.0 or r <= 0.0:
        return 0.0
    if h >= 2.0 * r:
        return math.pi * r * r
    return r * r * math.acos((r - h) / r) - (r - h) * math.sqrt(2.0 * r * h - h * h)


@register_jitable
def hole_open_area(x, position, diameter, partial):
    """Open area [m^2] of one inlet hole at seat displacement ``x`` (scalars).

    step (eq. 12): open while ``x < position``; partial: uncovered height ``r - (x - position)``.
    """
    r = 0.5 * diameter
    if not partial:
        return math.pi * r * r if x < position else 0.0
    return circular_segment_area(r, r - (x - position))


@register_jitable
def series_area(a, b):
    """Equivalent area of two sharp-edged orifices in series [m^2]: ``a b / sqrt(a^2 + b^2)``.

    Eliminates the passage pressure P_i of eqs. (12)-(13) in closed form (same Cd on both).
    """
    return a * b / np.sqrt(a * a + b * b + _TINY)


@register_jitable
def extension_effective_area(inlet_area, outlet_area, d0_area, literal):
    """Effective orifice area [m^2] of the extension paths: ``Q = Cd1 A_eff sqrt(2P/rho)``.

    physical (default, ``literal=False``): d0 sees the full drop to the reservoir, the rod path
    is inlets in series with outlets. literal: eq. (12) as printed: d0 in parallel with the
    inlets (both see P - P_i), their sum in series with the outlets, eq. (13).
    """
    if literal:
        return series_area(d0_area + inlet_area, outlet_area)
    return d0_area + series_area(inlet_area, outlet_area)


def path_split(inlet_area, outlet_area, d0_area, literal=False):
    """Shares (d0, rod) of the extension flow (they sum to 1); arrays."""
    if literal:
        share_d0 = d0_area / (d0_area + inlet_area)
    else:
        share_d0 = d0_area / extension_effective_area(inlet_area, outlet_area, d0_area, False)
    return share_d0, 1.0 - share_d0


@numba.njit(cache=True, inline="always")
def _inlet_area_at(x, positions, diameters, partial):
    """Open area of one design's inlet holes (rows of the padded arrays) at displacement x."""
    a = 0.0
    for k in range(positions.shape[0]):
        if np.isfinite(positions[k]) and np.isfinite(diameters[k]):
            a += hole_open_area(x, positions[k], diameters[k], partial)
    return a


@numba.njit(cache=True, parallel=True)
def _open_areas(x, positions, diameters, partial):
    n, m = x.shape
    out = np.zeros((n, m))
    for i in numba.prange(n):
        for j in range(m):
            out[i, j] = _inlet_area_at(x[i, j], positions[i], diameters[i], partial)
    return out


@numba.njit(cache=True, parallel=True)
def _extension_coefficients(x, positions, diameters, outlet_area, d0_area, cd1, partial, literal):
    n = positions.shape[0]
    m = x.shape[0]
    out = np.empty((n, m))
    for i in numba.prange(n):
        for j in range(m):
            a = _inlet_area_at(x[j], positions[i], diameters[i], partial)
            out[i, j] = cd1[i] * extension_effective_area(a, outlet_area[i], d0_area[i], literal)
    return out


def extension_coefficients(x, positions, diameters, outlet_area, d0_area, cd1, law="step", network="physical"):
    """``Cd1 A_eff(x)`` [m^2], shape (designs, samples), for displacements ``x`` (samples,) shared
    by all designs: the open inlet area of each hole, then the network of eqs. (12)-(13)."""
    if law not in SHIELDING_LAWS:
        raise ValueError(f"shielding law must be one of {SHIELDING_LAWS}, got {law!r}")
    if network not in FLOW_NETWORKS:
        raise ValueError(f"flow network must be one of {FLOW_NETWORKS}, got {network!r}")
    f = lambda a: np.ascontiguousarray(a, dtype=float)  # noqa: E731
    return _extension_coefficients(f(x), f(positions), f(diameters), f(outlet_area), f(d0_area), f(cd1),
                                   law == "partial", network == "literal")


def inlet_open_area(x, positions, diameters, law="step"):
    """Open inlet area [m^2] at displacements ``x``, shape (designs, samples).

    Parameters
    ----------
    x : array (samples,) shared by all designs, or (designs, samples) [m]
    positions, diameters : arrays (designs, holes) [m]; NaN marks an absent hole.
    law : "step" (eq. 12) or "partial" (circular segment).
    """
    if law not in SHIELDING_LAWS:
        raise ValueError(f"shielding law must be one of {SHIELDING_LAWS}, got {law!r}")
    positions = np.ascontiguousarray(positions, dtype=float)
    x = np.ascontiguousarray(np.broadcast_to(np.asarray(x, float), (positions.shape[0], np.shape(x)[-1])))
    return _open_areas(x, positions, np.ascontiguousarray(diameters, dtype=float), law == "partial")

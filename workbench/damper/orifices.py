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
    """Area of a circular orifice [m^2], ``pi/4 diameter^2``.

    Parameters
    ----------
    diameter : array_like
        Orifice diameter [m].

    Returns
    -------
    array_like
        Orifice area [m^2].

    Notes
    -----
    The orifice areas of eqs. (12)-(13) of the paper.
    """
    return np.pi / 4.0 * diameter**2


@register_jitable
def circular_segment_area(r, h):
    """Area [m^2] of a circle of radius ``r`` cut by a chord at height ``h`` (0..2r) from its edge.

    ``r^2 acos((r-h)/r) - (r-h) sqrt(2 r h - h^2)`` (design note, partial coverage). Scalars.

    Parameters
    ----------
    r : float
        Hole radius [m].
    h : float
        Height of the segment from the circle's edge [m]; clipped to 0..2r.

    Returns
    -------
    float
        Segment area [m^2] (0 for ``h <= 0``, the full circle for ``h >= 2r``).

    Notes
    -----
    Partial-coverage shielding law of the design note (no equation in the paper).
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

    Parameters
    ----------
    x : float
        Displacement of the guide seat (piston), positive in extension [m].
    position : float
        Displacement at which the seat edge passes the hole's centre [m].
    diameter : float
        Hole diameter [m].
    partial : bool
        True for the partial-coverage (circular segment) law, False for the paper's step law [-].

    Returns
    -------
    float
        Open area of the hole [m^2].

    Notes
    -----
    Step law: eq. (12) of the paper; partial law: design note.
    """
    r = 0.5 * diameter
    if not partial:
        return math.pi * r * r if x < position else 0.0
    return circular_segment_area(r, r - (x - position))


@register_jitable
def series_area(a, b):
    """Equivalent area of two sharp-edged orifices in series [m^2]: ``a b / sqrt(a^2 + b^2)``.

    Eliminates the passage pressure P_i of eqs. (12)-(13) in closed form (same Cd on both).

    Parameters
    ----------
    a : array_like
        Area of the first orifice [m^2].
    b : array_like
        Area of the second orifice [m^2].

    Returns
    -------
    array_like
        Equivalent single-orifice area [m^2] (0 when both are 0).

    Notes
    -----
    Eqs. (12)-(13) of the paper with the passage pressure eliminated.
    """
    return a * b / np.sqrt(a * a + b * b + _TINY)


@register_jitable
def extension_effective_area(inlet_area, outlet_area, d0_area, literal):
    """Effective orifice area [m^2] of the extension paths: ``Q = Cd1 A_eff sqrt(2P/rho)``.

    physical (default, ``literal=False``): d0 sees the full drop to the reservoir, the rod path
    is inlets in series with outlets. literal: eq. (12) as printed: d0 in parallel with the
    inlets (both see P - P_i), their sum in series with the outlets, eq. (13).

    Parameters
    ----------
    inlet_area : array_like
        Open area of the inlet holes [m^2].
    outlet_area : array_like
        Area of the outlet holes [m^2].
    d0_area : array_like
        Area of the constant orifice d0 [m^2].
    literal : bool
        True for the network of eq. (12) as printed, False for the physical network [-].

    Returns
    -------
    array_like
        Effective area A_eff [m^2].

    Notes
    -----
    Eqs. (12)-(13) of the paper.
    """
    if literal:
        return series_area(d0_area + inlet_area, outlet_area)
    return d0_area + series_area(inlet_area, outlet_area)


def path_split(inlet_area, outlet_area, d0_area, literal=False):
    """Shares (d0, rod) of the extension flow (they sum to 1); arrays.

    Parameters
    ----------
    inlet_area : array_like
        Open area of the inlet holes [m^2].
    outlet_area : array_like
        Area of the outlet holes [m^2].
    d0_area : array_like
        Area of the constant orifice d0 [m^2].
    literal : bool, optional
        True for the network of eq. (12) as printed, False (default) for the physical network [-].

    Returns
    -------
    share_d0, share_rod : tuple of array_like
        Fractions of the extension flow through d0 and through the rod path [-].

    Notes
    -----
    Splits the flow of eqs. (12)-(13) of the paper.
    """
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


@numba.njit(cache=True, inline="always")
def _hole_span(positions, diameters):
    """(lo, hi) [m]: every hole is wholly open for x < lo and wholly covered for x > hi, under
    either coverage law; (inf, -inf) without holes. Outside the span the inlet area is a constant
    the kernels compute once per design (a speed-up: see workbench/damper/NOTES.md)."""
    lo = math.inf
    hi = -math.inf
    for k in range(positions.shape[0]):
        if np.isfinite(positions[k]) and np.isfinite(diameters[k]):
            r = 0.5 * diameters[k]
            lo = min(lo, positions[k] - r)
            hi = max(hi, positions[k] + r)
    return lo, hi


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
    by all designs: the open inlet area of each hole, then the network of eqs. (12)-(13).

    Parameters
    ----------
    x : array_like, shape (samples,)
        Piston displacement, positive in extension, shared by all designs [m].
    positions : array_like, shape (designs, holes)
        Displacement at which the seat edge passes each inlet hole's centre [m]; NaN marks an absent hole.
    diameters : array_like, shape (designs, holes)
        Inlet hole diameters [m]; NaN marks an absent hole.
    outlet_area : array_like, shape (designs,)
        Total outlet hole area [m^2].
    d0_area : array_like, shape (designs,)
        Area of the constant orifice d0 [m^2].
    cd1 : array_like, shape (designs,)
        Discharge coefficient of the extension orifices [-].
    law : {"step", "partial"}
        Shielding law [-]: the paper's step (eq. 12) or the partial-coverage circular segment.
    network : {"physical", "literal"}
        Flow network [-] (see :func:`extension_effective_area`).

    Returns
    -------
    numpy.ndarray, shape (designs, samples)
        ``Cd1 A_eff`` [m^2]; the extension flow is this times ``sqrt(2 P / rho)``.

    Raises
    ------
    ValueError
        For an unknown ``law`` or ``network``.

    Notes
    -----
    Eqs. (12)-(13) of the paper.
    """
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
    x : array_like, shape (samples,) or (designs, samples)
        Piston displacement, positive in extension [m]; a 1-d array is shared by all designs.
    positions : array_like, shape (designs, holes)
        Displacement at which the seat edge passes each hole's centre [m]; NaN marks an absent hole.
    diameters : array_like, shape (designs, holes)
        Inlet hole diameters [m]; NaN marks an absent hole.
    law : {"step", "partial"}
        Shielding law [-]: "step" (eq. 12) or "partial" (circular segment).

    Returns
    -------
    numpy.ndarray, shape (designs, samples)
        Sum of the open inlet-hole areas [m^2].

    Raises
    ------
    ValueError
        For an unknown ``law``.

    Notes
    -----
    Step law: eq. (12) of the paper; partial law: design note.
    """
    if law not in SHIELDING_LAWS:
        raise ValueError(f"shielding law must be one of {SHIELDING_LAWS}, got {law!r}")
    positions = np.ascontiguousarray(positions, dtype=float)
    x = np.ascontiguousarray(np.broadcast_to(np.asarray(x, float), (positions.shape[0], np.shape(x)[-1])))
    return _open_areas(x, positions, np.ascontiguousarray(diameters, dtype=float), law == "partial")

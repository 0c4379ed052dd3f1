"""The compression shim-stack valve, eqs. (14)-(18).

The lift of the stack is a piecewise-linear function of the chamber pressure,
``w(P) = sum_k s_k max(P - p_k, 0)`` (at most :data:`LIFT_KNOTS` knots per design, in the constant
columns ``lift_p0..``, ``lift_s0..`` of :mod:`workbench.damper.model`): eq. (17) is the one-knot
case ``p_0 = 0``, ``s_0 = Ce Cw / (E sum h^3)``; an as-built stack (tapered, crossover, preload,
stop) gives the table of its contact solution (:func:`workbench.shim.contact.lift_table`), with
the valve pressure on the face shim ``Ce P``. Unused knots sit at ``p = inf`` with ``s = 0``.
"""

from __future__ import annotations

import numba
import numpy as np

#: Knots of the lift table per design (constant columns ``lift_p0..``, ``lift_s0..``).
LIFT_KNOTS = 8


@numba.njit(cache=True, inline="always", error_model="numpy")
def table_lift(P, c, kp, ks):
    """Lift and its slope of the piecewise-linear lift table at ``P``; branch-free (vector lanes).

    Parameters
    ----------
    P : float
        Gauge pressure across the valve [Pa].
    c : ndarray
        One design's constants [SI] (:data:`workbench.damper.model.CONSTANTS`).
    kp, ks : int
        Column of the first knot pressure [Pa] and of the first slope increment [m/Pa] [-].

    Returns
    -------
    (float, float)
        Lift [m] and dlift/dP [m/Pa].

    Notes
    -----
    ``w = sum_k s_k max(P - p_k, 0)``; eq. (17) (one knot at 0): exactly ``s_0 P`` and ``s_0`` for
    ``P > 0``, 0 and 0 otherwise.
    """
    lift = 0.0
    slope = 0.0
    for k in range(LIFT_KNOTS):
        x = P - c[kp + k]
        on = x > 0.0
        lift += c[ks + k] * (x if on else 0.0)
        slope += c[ks + k] if on else 0.0
    return lift, slope


@numba.njit(cache=True, inline="always", error_model="numpy")
def table_segment(P, c, kp):
    """How many knots after the first lie below ``P``: the table's piece (kinks between pieces).

    Parameters
    ----------
    P : float
        Gauge pressure across the valve [Pa].
    c : ndarray
        One design's constants [SI].
    kp : int
        Column of the first knot pressure [-].

    Returns
    -------
    int
        The piece [-] (always 0 for eq. 17).
    """
    n = 0
    for k in range(1, LIFT_KNOTS):
        n += 1 if P > c[kp + k] else 0
    return n


@numba.njit(cache=True, inline="always", error_model="numpy")
def lift_bend_crossed(P, dP, c, kp, ks, wmax):
    """Whether the step ``P -> P + dP`` crosses the lift stop or a knot of the table, where the lift
    bends (a step's error is first order there); branch-free.

    Parameters
    ----------
    P, dP : float
        Pressure and its step [Pa].
    c : ndarray
        One design's constants [SI].
    kp, ks : int
        Columns of the first knot pressure and slope increment [-].
    wmax : float
        Lift stop [m].

    Returns
    -------
    bool
    """
    w0 = table_lift(P, c, kp, ks)[0]
    w1 = table_lift(P + dP, c, kp, ks)[0]
    lo = w0 if w0 < w1 else w1
    hi = w1 if w0 < w1 else w0
    return ((hi >= wmax) & (lo <= wmax)) | (table_segment(P, c, kp) != table_segment(P + dP, c, kp))


def tabulated_lift(P, knot_pressure, knot_slope, max_lift=np.inf):
    """:func:`table_lift` for arrays, clipped at ``max_lift`` like :func:`shim_lift`.

    Parameters
    ----------
    P : array_like, shape (designs, samples)
        Gauge pressure across the valve [Pa].
    knot_pressure : ndarray, shape (designs, K)
        Knot pressures [Pa] (unused: inf).
    knot_slope : ndarray, shape (designs, K)
        Slope increments [m/Pa] (unused: 0).
    max_lift : array_like, shape (designs, 1)
        Lift stop [m].

    Returns
    -------
    ndarray, shape (designs, samples)
        Shim lift at the outer radius [m].
    """
    P = np.asarray(P, dtype=float)
    with np.errstate(invalid="ignore"):
        x = P[..., None] - knot_pressure[:, None, :]
    lift = np.sum(knot_slope[:, None, :] * np.where(x > 0.0, x, 0.0), axis=-1)
    return np.minimum(lift, max_lift)


def shim_lift(P, Ce, Cw, E, sum_h3, max_lift=np.inf):
    """Lift of the shim stack at its outer radius [m], eq. (17): ``Ce Cw P / (E sum h_i^3)``.

    ``max_lift`` models a backing plate or stop (off by default: infinite).

    Parameters
    ----------
    P : array_like
        Gauge pressure across the valve (compression chamber above the reservoir) [Pa].
    Ce : array_like
        Equivalent-pressure correction factor [-].
    Cw : array_like
        Shim deflection coefficient of eq. (17) [m^4].
    E : array_like
        Elastic modulus of the shim steel [Pa].
    sum_h3 : array_like
        Sum of the cubed shim thicknesses, sum h_i^3 [m^3].
    max_lift : array_like, optional
        Lift limit of a backing plate or stop [m]; infinite (no stop) by default.

    Returns
    -------
    array_like
        Shim lift w at the outer radius [m].

    Notes
    -----
    Eq. (17) of the paper, clipped at ``max_lift``.
    """
    return np.minimum(Ce * Cw * P / (E * sum_h3), max_lift)


def valve_flow(P, rho, Cd2, r_s, lift):
    """Flow through the lifted shims [m^3/s], eq. (18): ``Cd2 2 pi r_s w sqrt(2P/rho)``.

    Parameters
    ----------
    P : array_like
        Gauge pressure across the valve [Pa]; negative values give no flow.
    rho : array_like
        Oil density [kg/m^3].
    Cd2 : array_like
        Discharge coefficient of the shim-stack valve [-].
    r_s : array_like
        Shim outer radius [m].
    lift : array_like
        Shim lift w at the outer radius [m] (:func:`shim_lift`).

    Returns
    -------
    array_like
        Volume flow through the valve [m^3/s].

    Notes
    -----
    Eq. (18) of the paper.
    """
    return Cd2 * 2.0 * np.pi * r_s * lift * np.sqrt(2.0 * np.maximum(P, 0.0) / rho)

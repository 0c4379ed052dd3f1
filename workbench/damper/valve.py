"""The compression shim-stack valve, eqs. (14)-(18)."""

from __future__ import annotations

import numpy as np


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

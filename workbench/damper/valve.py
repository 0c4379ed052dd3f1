"""The compression shim-stack valve, eqs. (14)-(18)."""

from __future__ import annotations

import numpy as np


def shim_lift(P, Ce, Cw, E, sum_h3, max_lift=np.inf):
    """Lift of the shim stack at its outer radius [m], eq. (17): ``Ce Cw P / (E sum h_i^3)``.

    ``max_lift`` models a backing plate or stop (off by default: infinite).
    """
    return np.minimum(Ce * Cw * P / (E * sum_h3), max_lift)


def valve_flow(P, rho, Cd2, r_s, lift):
    """Flow through the lifted shims [m^3/s], eq. (18): ``Cd2 2 pi r_s w sqrt(2P/rho)``."""
    return Cd2 * 2.0 * np.pi * r_s * lift * np.sqrt(2.0 * np.maximum(P, 0.0) / rho)

"""Areas and chamber volumes of the damper (eqs. 1-4 and the design note's reading of eq. 9)."""

from __future__ import annotations

import numpy as np


def annulus_area(D, d):
    """Piston annulus area [m^2], ``pi/4 (D^2 - d^2)`` (eqs. 1, 3)."""
    return np.pi / 4.0 * (D**2 - d**2)


def rod_area(d):
    """Rod cross-section [m^2], ``pi/4 d^2`` (eqs. 2, 4)."""
    return np.pi / 4.0 * d**2


def bore_area(D):
    """Full bore area [m^2]."""
    return np.pi / 4.0 * D**2


def chamber_volumes(x, D, d, H, H_p):
    """Extension- and compression-chamber volumes [m^3] at displacement ``x`` [m].

    Eq. (9) as printed uses ``|x|`` and is symmetric about mid-stroke, which a chamber that
    shrinks as the damper extends cannot be; the design note derives it from the geometry with the
    travel ``l = H - H_p``: ``V_ext = A_ann (l/2 - x)``, ``V_cmp = pi/4 D^2 (l/2 + x)``.
    """
    travel = H - H_p
    return annulus_area(D, d) * (travel / 2.0 - x), bore_area(D) * (travel / 2.0 + x)

"""Areas and chamber volumes of the damper (eqs. 1-4 and the design note's reading of eq. 9)."""

from __future__ import annotations

import numpy as np


def annulus_area(D, d):
    """Piston annulus area [m^2], ``pi/4 (D^2 - d^2)`` (eqs. 1, 3).

    Parameters
    ----------
    D : array_like
        Piston (bore) diameter [m].
    d : array_like
        Piston-rod diameter [m].

    Returns
    -------
    array_like
        Annulus area A_ann [m^2].

    Notes
    -----
    Eqs. (1) and (3) of the paper.
    """
    return np.pi / 4.0 * (D**2 - d**2)


def rod_area(d):
    """Rod cross-section [m^2], ``pi/4 d^2`` (eqs. 2, 4).

    Parameters
    ----------
    d : array_like
        Piston-rod diameter [m].

    Returns
    -------
    array_like
        Rod area A_rod [m^2].

    Notes
    -----
    Eqs. (2) and (4) of the paper.
    """
    return np.pi / 4.0 * d**2


def bore_area(D):
    """Full bore area [m^2].

    Parameters
    ----------
    D : array_like
        Piston (bore) diameter [m].

    Returns
    -------
    array_like
        Bore area ``pi/4 D^2`` [m^2].

    Notes
    -----
    Enters the compression-chamber volume (design note's reading of eq. 9).
    """
    return np.pi / 4.0 * D**2


def chamber_volumes(x, D, d, H, H_p):
    """Extension- and compression-chamber volumes [m^3] at displacement ``x`` [m].

    Eq. (9) as printed uses ``|x|`` and is symmetric about mid-stroke, which a chamber that
    shrinks as the damper extends cannot be; the design note derives it from the geometry with the
    travel ``l = H - H_p``: ``V_ext = A_ann (l/2 - x)``, ``V_cmp = pi/4 D^2 (l/2 + x)``.

    Parameters
    ----------
    x : array_like
        Piston displacement from mid-stroke, positive in extension [m].
    D : array_like
        Piston (bore) diameter [m].
    d : array_like
        Piston-rod diameter [m].
    H : array_like
        Inner tube height [m].
    H_p : array_like
        Piston height [m].

    Returns
    -------
    V_ext, V_cmp : tuple of array_like
        Extension (annulus) and compression (bore) chamber volumes [m^3].

    Notes
    -----
    Eq. (9) of the paper, read as in the design note (signed ``x``).
    """
    travel = H - H_p
    return annulus_area(D, d) * (travel / 2.0 - x), bore_area(D) * (travel / 2.0 + x)

"""Leakage through the seal clearances and the port restriction, eq. (10).

``Q_leak = c P / mu``: laminar flow through annular clearances (first two terms) and radial flow
between parallel faces (third term). The paper's labels of the two cases are swapped relative to
the sign convention used here (design note): extension is ``v > 0``.
"""

from __future__ import annotations

import numpy as np


def extension_leak_conductance(D, d, delta1, L, delta2, l_r, delta3, R1, R2):
    """``c`` [m^3] with ``Q_leak = c P / mu`` in extension, eq. (10).

    Parameters
    ----------
    D : array_like
        Piston (bore) diameter [m].
    d : array_like
        Piston-rod diameter [m].
    delta1 : array_like
        Piston seal radial clearance [m].
    L : array_like
        Piston seal width (length of the clearance) [m].
    delta2 : array_like
        Rod guide radial clearance [m].
    l_r : array_like
        Rod guide width (the paper's l) [m].
    delta3 : array_like
        Port restriction gap between parallel faces [m].
    R1 : array_like
        Inner radius of the port restriction [m].
    R2 : array_like
        Outer radius of the port restriction [m].

    Returns
    -------
    array_like
        Leak conductance c [m^3]: ``Q_leak [m^3/s] = c P [Pa gauge] / mu [Pa s]``.

    Notes
    -----
    Eq. (10) of the paper, extension case (labels as in the design note).
    """
    return np.pi / 6.0 * (D * delta1**3 / (2 * L) + d * delta2**3 / (2 * l_r) + delta3**3 / np.log(R2 / R1))


def compression_leak_conductance(d, delta2, l_r, delta3, R1, R2):
    """``c`` [m^3] with ``Q_leak = c P / mu`` in compression, eq. (10).

    Parameters
    ----------
    d : array_like
        Piston-rod diameter [m].
    delta2 : array_like
        Rod guide radial clearance [m].
    l_r : array_like
        Rod guide width (the paper's l) [m].
    delta3 : array_like
        Port restriction gap between parallel faces [m].
    R1 : array_like
        Inner radius of the port restriction [m].
    R2 : array_like
        Outer radius of the port restriction [m].

    Returns
    -------
    array_like
        Leak conductance c [m^3]: ``Q_leak [m^3/s] = c P [Pa gauge] / mu [Pa s]``.

    Notes
    -----
    Eq. (10) of the paper, compression case (labels as in the design note).
    """
    return np.pi / 3.0 * (d * delta2**3 / (4 * l_r) + delta3**3 / np.log(R2 / R1))


def leak_path_conductances(D, d, delta1, L, delta2, l_r, delta3, R1, R2):
    """The three leak paths of eq. (10) apart, for the two-chamber model, each ``c`` [m^3] in ``Q = c dP / mu``.

    Returns ``(piston_seal, rod_guide, port)``:
    - piston seal, annulus chamber -> bore chamber: ``pi D delta1^3 / (12 L)`` (annular clearance);
    - rod guide, annulus chamber -> reservoir: ``pi d delta2^3 / (12 l_r)``;
    - port restriction: ``pi delta3^3 / (6 ln(R2/R1))`` (radial flow between parallel faces).

    With the annulus at P and the bore chamber at the reservoir's pressure (extension) the sum is
    :func:`extension_leak_conductance`; with both chambers at P (compression) the rod guide plus the
    port from each chamber (the paper's compression form counts the port term twice) is
    :func:`compression_leak_conductance`. The two-chamber model therefore connects the port from
    the annulus and from the bore chamber to the reservoir.

    Parameters
    ----------
    D : array_like
        Piston (bore) diameter [m].
    d : array_like
        Piston-rod diameter [m].
    delta1 : array_like
        Piston seal radial clearance [m].
    L : array_like
        Piston seal width (length of the clearance) [m].
    delta2 : array_like
        Rod guide radial clearance [m].
    l_r : array_like
        Rod guide width (the paper's l) [m].
    delta3 : array_like
        Port restriction gap between parallel faces [m].
    R1 : array_like
        Inner radius of the port restriction [m].
    R2 : array_like
        Outer radius of the port restriction [m].

    Returns
    -------
    piston_seal, rod_guide, port : tuple of array_like
        Conductances c [m^3] of each path: ``Q [m^3/s] = c dP [Pa] / mu [Pa s]``.

    Notes
    -----
    The three terms of eq. (10) of the paper.
    """
    return (np.pi * D * delta1**3 / (12 * L), np.pi * d * delta2**3 / (12 * l_r),
            np.pi * delta3**3 / (6 * np.log(R2 / R1)))

"""Leakage through the seal clearances and the port restriction, eq. (10).

``Q_leak = c P / mu``: laminar flow through annular clearances (first two terms) and radial flow
between parallel faces (third term). The paper's labels of the two cases are swapped relative to
the sign convention used here (design note): extension is ``v > 0``.
"""

from __future__ import annotations

import numpy as np


def extension_leak_conductance(D, d, delta1, L, delta2, l_r, delta3, R1, R2):
    """``c`` [m^3] with ``Q_leak = c P / mu`` in extension, eq. (10)."""
    return np.pi / 6.0 * (D * delta1**3 / (2 * L) + d * delta2**3 / (2 * l_r) + delta3**3 / np.log(R2 / R1))


def compression_leak_conductance(d, delta2, l_r, delta3, R1, R2):
    """``c`` [m^3] with ``Q_leak = c P / mu`` in compression, eq. (10)."""
    return np.pi / 3.0 * (d * delta2**3 / (4 * l_r) + delta3**3 / np.log(R2 / R1))

"""Two-node Hermite beam elements for a tensioned wire in the vertical plane.

Each node carries a vertical displacement ``w`` [m] (positive up) and a rotation ``theta`` [rad]
(``dw/dx``). Element DOF order: ``(w1, theta1, w2, theta2)``. The functions are vectorised over
element lengths: an array of ``n`` lengths gives ``(n, 4, 4)`` matrices.

The wire is an Euler–Bernoulli beam under a constant axial tension ``T``; the equation of motion
is ``m w_tt + EI w_xxxx - T w_xx = q`` [1, ch. 2]; its finite-element discretisation with cubic
Hermite shape functions gives the bending stiffness, the geometric (tension) stiffness and the
consistent mass below [2, sections 7.3 and 16.4].

References
----------
.. [1] Poetsch G. et al., "Pantograph/catenary dynamics and control", Vehicle System Dynamics
   28 (1997) 159-195.
.. [2] Cook R. D., Malkus D. S., Plesha M. E., Witt R. J., *Concepts and Applications of Finite
   Element Analysis*, 4th ed., Wiley 2002.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "hermite_shape_functions",
    "bending_stiffness",
    "geometric_stiffness",
    "consistent_mass",
    "uniform_load_vector",
]


def hermite_shape_functions(xi, length):
    """Cubic Hermite shape functions of a 2-node beam element.

    Parameters
    ----------
    xi : array_like
        Local coordinate along the element, 0 at node 1 and 1 at node 2 [-].
    length : array_like
        Element length [m].

    Returns
    -------
    numpy.ndarray
        ``(..., 4)`` values multiplying ``(w1, theta1, w2, theta2)``; ``w(xi) = N @ u_e`` [m].
    """
    xi = np.asarray(xi, dtype=float)
    L = np.asarray(length, dtype=float)
    xi2 = xi * xi
    xi3 = xi2 * xi
    return np.stack(
        [
            1.0 - 3.0 * xi2 + 2.0 * xi3,
            L * (xi - 2.0 * xi2 + xi3),
            3.0 * xi2 - 2.0 * xi3,
            L * (-xi2 + xi3),
        ],
        axis=-1,
    )


def bending_stiffness(bending_stiffness_N_m2, length):
    """Bending stiffness matrix ``EI/L^3 [[12, 6L, -12, 6L], ...]`` [N/m, N, N m].

    Parameters
    ----------
    bending_stiffness_N_m2 : float
        Flexural rigidity ``EI`` [N m^2].
    length : array_like
        Element lengths ``L`` [m], shape ``(n,)``.

    Returns
    -------
    numpy.ndarray
        ``(n, 4, 4)`` element matrices.
    """
    L = np.atleast_1d(np.asarray(length, dtype=float))
    c = bending_stiffness_N_m2 / L**3
    one = np.ones_like(L)
    k = np.array(
        [
            [12 * one, 6 * L, -12 * one, 6 * L],
            [6 * L, 4 * L**2, -6 * L, 2 * L**2],
            [-12 * one, -6 * L, 12 * one, -6 * L],
            [6 * L, 2 * L**2, -6 * L, 4 * L**2],
        ]
    )  # (4, 4, n)
    return np.moveaxis(k, -1, 0) * c[:, None, None]


def geometric_stiffness(tension_N, length):
    """Geometric stiffness from a constant tension ``T/(30 L) [[36, 3L, -36, 3L], ...]``.

    Parameters
    ----------
    tension_N : float
        Axial tension ``T`` [N] (positive in tension).
    length : array_like
        Element lengths [m], shape ``(n,)``.

    Returns
    -------
    numpy.ndarray
        ``(n, 4, 4)`` element matrices.

    Notes
    -----
    From the second-order work ``1/2 T int w_x^2 dx`` with the Hermite shape functions [2, Eq.
    18.3-7]; exact for the string part of the tensioned-beam equation in the limit of fine meshes.
    """
    L = np.atleast_1d(np.asarray(length, dtype=float))
    c = tension_N / (30.0 * L)
    one = np.ones_like(L)
    k = np.array(
        [
            [36 * one, 3 * L, -36 * one, 3 * L],
            [3 * L, 4 * L**2, -3 * L, -(L**2)],
            [-36 * one, -3 * L, 36 * one, -3 * L],
            [3 * L, -(L**2), -3 * L, 4 * L**2],
        ]
    )
    return np.moveaxis(k, -1, 0) * c[:, None, None]


def consistent_mass(mass_per_length_kg_per_m, length):
    """Consistent mass matrix ``m L/420 [[156, 22L, 54, -13L], ...]`` [kg, kg m, kg m^2].

    Parameters
    ----------
    mass_per_length_kg_per_m : float
        Mass per unit length [kg/m].
    length : array_like
        Element lengths [m], shape ``(n,)``.

    Returns
    -------
    numpy.ndarray
        ``(n, 4, 4)`` element matrices.
    """
    L = np.atleast_1d(np.asarray(length, dtype=float))
    c = mass_per_length_kg_per_m * L / 420.0
    one = np.ones_like(L)
    m = np.array(
        [
            [156 * one, 22 * L, 54 * one, -13 * L],
            [22 * L, 4 * L**2, 13 * L, -3 * L**2],
            [54 * one, 13 * L, 156 * one, -22 * L],
            [-13 * L, -3 * L**2, -22 * L, 4 * L**2],
        ]
    )
    return np.moveaxis(m, -1, 0) * c[:, None, None]


def uniform_load_vector(load_N_per_m, length):
    """Consistent nodal loads of a uniform distributed load ``q L [1/2, L/12, 1/2, -L/12]``.

    Parameters
    ----------
    load_N_per_m : float
        Distributed load [N/m], positive up (gravity: ``-m g``).
    length : array_like
        Element lengths [m], shape ``(n,)``.

    Returns
    -------
    numpy.ndarray
        ``(n, 4)`` nodal forces [N] and moments [N m].
    """
    L = np.atleast_1d(np.asarray(length, dtype=float))
    q = load_N_per_m * L
    return np.stack([q / 2, q * L / 12, q / 2, -q * L / 12], axis=-1)

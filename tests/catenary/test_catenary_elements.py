"""Tensioned-beam elements against closed forms: static sag under a point load, natural frequencies.

A pinned-pinned beam of tension T and bending stiffness EI (the contact wire of EN 50318) has
  * under a mid-span point load P, ``w(L/2) = P / (2 T lam) (lam L/2 - tanh(lam L/2))`` with
    ``lam = sqrt(T/EI)`` (tensioned-beam solution; ``P L / (4 T)`` for a string);
  * natural frequencies ``w_n^2 = ((n pi/L)^4 EI + (n pi/L)^2 T) / m`` (exact for pinned ends), i.e.
    for a string ``f_n = n c / (2 L)`` with the wave speed ``c = sqrt(T/m)``.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sl
import scipy.sparse.linalg as spla

from workbench.catenary import elements
from workbench.catenary.model import _assemble

L, T, EI, MASS = 60.0, 20000.0, 195.0, 1.35  # EN 50318 contact wire


def _pinned_beam(h):
    ne = int(round(L / h))
    le = np.full(ne, L / ne)
    dofs = np.stack([2 * np.arange(ne), 2 * np.arange(ne) + 1, 2 * np.arange(ne) + 2, 2 * np.arange(ne) + 3], axis=1)
    n = 2 * (ne + 1)
    K = _assemble(elements.bending_stiffness(EI, le) + elements.geometric_stiffness(T, le), dofs, n)
    M = _assemble(elements.consistent_mass(MASS, le), dofs, n)
    free = np.ones(n, dtype=bool)
    free[[0, n - 2]] = False  # w = 0 at both ends, rotations free
    return K[free][:, free].tocsc(), M[free][:, free].tocsc(), free, ne


@pytest.mark.parametrize("h, rtol", [(0.25, 1e-4), (0.05, 1e-6)])
def test_point_load_sag_matches_tensioned_beam(h, rtol):
    # the bending boundary layer (1/lam = 0.1 m) is what the coarse mesh misses: 6e-5 at 0.25 m
    P = 100.0
    K, _, free, ne = _pinned_beam(h)
    f = np.zeros(free.size)
    f[2 * (ne // 2)] = P
    w = np.zeros(free.size)
    w[free] = spla.spsolve(K, f[free])
    lam = np.sqrt(T / EI)
    exact = P / (2 * T * lam) * (lam * L / 2 - np.tanh(lam * L / 2))
    assert w[2 * (ne // 2)] == pytest.approx(exact, rel=rtol)
    # and the string limit it approaches
    assert w[2 * (ne // 2)] == pytest.approx(P * L / (4 * T), rel=5e-3)


def test_clamped_tensioned_beam_under_its_weight():
    """Clamped ends, uniform load q: ``w(a/2) = q a^2/(8T) - q a/(2 T lam) tanh(lam a/4)``."""
    a, h = 6.5, 0.125
    ne = int(round(a / h))
    le = np.full(ne, a / ne)
    dofs = np.stack([2 * np.arange(ne), 2 * np.arange(ne) + 1, 2 * np.arange(ne) + 2, 2 * np.arange(ne) + 3], axis=1)
    n = 2 * (ne + 1)
    K = _assemble(elements.bending_stiffness(EI, le) + elements.geometric_stiffness(T, le), dofs, n)
    q = MASS * 9.81
    f = np.zeros(n)
    np.add.at(f, dofs.ravel(), elements.uniform_load_vector(-q, le).ravel())
    free = np.ones(n, dtype=bool)
    free[[0, 1, n - 2, n - 1]] = False
    w = np.zeros(n)
    w[free] = spla.spsolve(K.tocsc()[free][:, free], f[free])
    lam = np.sqrt(T / EI)
    exact = q * a**2 / (8 * T) - q * a / (2 * T * lam) * np.tanh(lam * a / 4)
    assert -w[2 * (ne // 2)] == pytest.approx(exact, rel=1e-4)


def test_natural_frequencies_give_the_wave_speed():
    K, M, _, _ = _pinned_beam(0.5)
    n = np.arange(1, 21)
    omega2 = sl.eigh(K.toarray(), M.toarray(), eigvals_only=True, subset_by_index=[0, n.size - 1])
    f_fe = np.sqrt(omega2) / (2 * np.pi)
    k = n * np.pi / L
    f_exact = np.sqrt((k**4 * EI + k**2 * T) / MASS) / (2 * np.pi)
    # cubic Hermite elements with consistent mass: error O((k h)^4), < 1e-6 up to 20 Hz at 0.5 m
    np.testing.assert_allclose(f_fe, f_exact, rtol=1e-6)
    c = np.sqrt(T / MASS)
    # the wire carries waves at sqrt(T/m): f_n = n c / (2 L), raised by EI by k^2 EI / (2 T), 0.53 %
    # at the 20th mode (20 Hz)
    np.testing.assert_allclose(f_fe, n * c / (2 * L) * (1 + k**2 * EI / (2 * T)), rtol=1e-4)
    np.testing.assert_allclose(f_fe[:5], n[:5] * c / (2 * L), rtol=5e-4)


def test_element_matrices_are_symmetric_and_rigid_modes_are_free():
    le = np.array([0.3, 0.25])
    for mat in (elements.bending_stiffness(EI, le), elements.geometric_stiffness(T, le),
                elements.consistent_mass(MASS, le)):
        np.testing.assert_allclose(mat, np.swapaxes(mat, 1, 2), atol=1e-12)
    K = elements.bending_stiffness(EI, le) + elements.geometric_stiffness(T, le)
    translation = np.array([1.0, 0.0, 1.0, 0.0])
    np.testing.assert_allclose(K @ translation, 0.0, atol=1e-9)
    M = elements.consistent_mass(MASS, le)
    assert translation @ M[0] @ translation == pytest.approx(MASS * le[0], rel=1e-12)
    f = elements.uniform_load_vector(-10.0, le)
    np.testing.assert_allclose(f[:, 0] + f[:, 2], -10.0 * le)


def test_shape_functions_interpolate_nodes_and_slopes():
    h = 0.4
    N = elements.hermite_shape_functions(np.array([0.0, 1.0]), h)
    np.testing.assert_allclose(N, [[1, 0, 0, 0], [0, 0, 1, 0]], atol=1e-15)
    # a cubic is reproduced exactly
    x = np.linspace(0, 1, 7)
    w = lambda s: 1 + 2 * s - 3 * s**2 + 0.5 * s**3  # noqa: E731
    dw = lambda s: 2 - 6 * s + 1.5 * s**2  # noqa: E731
    u = np.array([w(0), dw(0), w(h), dw(h)])
    np.testing.assert_allclose(elements.hermite_shape_functions(x, h) @ u, w(x * h), atol=1e-13)

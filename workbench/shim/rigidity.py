"""Bending stiffness of a shim and of a shim stack, eqs. (16)-(17), and the stress in each shim.

Free-sliding shims of equal radius bend together (same ``w``); their stiffnesses add,
``D = E sum(h_i^3) / (12 (1 - nu^2))``, the assumption behind eq. (17), and shim ``i`` carries the
share ``h_i^3 / sum(h^3)`` of the moments. A locked (bonded) stack bends as one plate of thickness
``sum(h_i)``. :mod:`workbench.shim.plate` solves the plate; this module holds what depends on the
thicknesses alone.
"""

from __future__ import annotations

import numpy as np

from workbench.errors import check_choice

__all__ = ["STACK_MODES", "bending_thickness", "fibre_stress_factor", "flexural_rigidity", "stack_flexural_rigidity"]

#: How the shims of a stack act together: "free" (free-sliding, eq. 17) or "locked" (bonded).
STACK_MODES = ("free", "locked")


def flexural_rigidity(youngs_modulus, thickness, poisson_ratio):
    """Bending stiffness of a plate, eq. (16): ``K_w = E h^3 / (12 (1 - nu^2))``.

    Parameters
    ----------
    youngs_modulus : float or array_like
        Elastic modulus E [Pa].
    thickness : float or array_like
        Plate thickness h [m].
    poisson_ratio : float or array_like
        Poisson's ratio nu [-].

    Returns
    -------
    ndarray
        Flexural rigidity [N m].
    """
    nu = np.asarray(poisson_ratio)
    return youngs_modulus * np.asarray(thickness) ** 3 / (12.0 * (1.0 - nu**2))


def stack_flexural_rigidity(youngs_modulus, thicknesses, poisson_ratio, stack: str = "free"):
    """Bending stiffness of a shim stack [N m].

    Parameters
    ----------
    youngs_modulus : float or array_like
        Elastic modulus E [Pa], shape broadcasting with the design axes.
    thicknesses : array_like, shape (..., n_shims)
        Shim thicknesses [m]; the last axis runs over the shims of a stack (NaN = absent).
    poisson_ratio : float or array_like
        Poisson's ratio [-].
    stack : {"free", "locked"}
        ``"free"``: free-sliding shims, ``E sum(h_i^3) / (12 (1 - nu^2))`` (the stiffness eq. 17
        assumes); ``"locked"``: one plate of thickness ``sum(h_i)``.

    Returns
    -------
    ndarray
        Flexural rigidity of the stack [N m], design shape.
    """
    check_choice("stack", stack, STACK_MODES)
    h = np.asarray(thicknesses, dtype=float)
    # NaN marks an absent shim in a padded batch (as workbench.damper.design does).
    h_eff3 = np.nansum(h**3, axis=-1) if stack == "free" else np.nansum(h, axis=-1) ** 3
    return flexural_rigidity(youngs_modulus, np.cbrt(h_eff3), poisson_ratio)


def bending_thickness(thicknesses, stack: str = "free"):
    """Thickness of the plate that bends as one [m]: the thickest shim of a free-sliding stack
    (each shim bends about its own mid-plane), the whole stack ``sum(h_i)`` of a locked one.

    With the annulus width ``rs - r0`` it gives the slenderness that decides whether thin-plate
    (Kirchhoff) theory holds: the Mindlin shear correction grows as ``(h / (rs - r0))^2``.

    Parameters
    ----------
    thicknesses : array_like, shape (..., n_shims)
        Shim thicknesses [m] (NaN = absent shim).
    stack : {"free", "locked"}

    Returns
    -------
    float or ndarray, shape (...)
    """
    check_choice("stack", stack, STACK_MODES)
    h = np.asarray(thicknesses, dtype=float)
    out = np.nanmax(h, axis=-1) if stack == "free" else np.nansum(h, axis=-1)
    return float(out) if np.ndim(out) == 0 else out


def fibre_stress_factor(h, stack):
    """Stress per unit stack moment in each shim's outermost fibre [1/m^2], batch + (n_shims,).

    Free stack: shim i carries ``M h_i^3/sum(h^3)`` and ``sigma_i = 6 M_i / h_i^2``. Locked stack:
    ``sigma = 12 M z / H^3`` through the whole thickness H, at each shim's face farthest from
    the mid-plane (6 M / H^2 in the outer shims).
    """
    if stack == "free":
        return 6.0 * h / np.nansum(h**3, axis=-1, keepdims=True)  # NaN for absent shims
    present = np.where(np.isnan(h), 0.0, h)
    H = np.sum(present, axis=-1, keepdims=True)
    z_top = np.cumsum(present, axis=-1) - H / 2.0
    z_far = np.maximum(np.abs(z_top), np.abs(z_top - present))
    return np.where(np.isnan(h), np.nan, 12.0 * z_far / H**3)

"""Strength and lift-stop constraints of a redesign on the shim stack (SI units).

:func:`shim_stress_per_pascal` is the equal-radius stack of eq. (17) (free-sliding shims of one
radius under the paper's pressure field). A design with a stack as built
(:mod:`workbench.damper.stack_batch`) takes its stresses and its stop pressure from the stack's
contact solution (:mod:`workbench.shim.contact`), once per distinct stack (the shared cache
:data:`workbench.damper.stack_batch.TABLES`): :func:`shim_stress`, :func:`stop_pressures`.
"""

from __future__ import annotations

import numpy as np

from workbench.damper.design import DamperDesigns
from workbench.damper.stack_batch import TABLES, VALVE_STACK, stacks_of
from workbench.shim.variation import SAMPLE_PRESSURES

__all__ = ["shim_stress_per_pascal", "shim_stress", "stop_pressures"]


def shim_stress_per_pascal(designs: DamperDesigns) -> np.ndarray:
    """Largest bending stress in any shim of each stack per unit chamber pressure [Pa/Pa].

    Kirchhoff solution (:func:`workbench.shim.shim_stack_deflection`) of the clamped-free annulus
    under the paper's pressure field (uniform on r1..r2, quadratic to zero at r0 and r_s). The
    stack moments do not depend on the thicknesses, and a free-sliding shim i carries
    ``6 M h_i / sum(h^3)``; so one solution per geometry with a reference shim gives every stack:
    ``sigma_i = sigma_ref h_ref^2 h_i / sum(h^3)``.
    """
    from workbench.shim import paper_pressure_field, shim_stack_deflection

    p = designs.params
    geo = np.stack([p["r0"], p["r1"], p["r2"], p["r_s"], p["nu"]], axis=1)
    uniq, inverse = np.unique(geo, axis=0, return_inverse=True)
    h_ref = 1.0e-3
    sig_ref = np.empty(len(uniq))
    for j, (r0, r1, r2, rs, nu) in enumerate(uniq):
        prof = paper_pressure_field(r0, r1, r2, rs)
        res = shim_stack_deflection(1.0, prof, r0, rs, np.array([h_ref]), 2.0e11, nu, n_radii=81)
        sig_ref[j] = float(np.max(res.max_bending_stress))
    h = designs.shim_thicknesses
    per_shim = sig_ref[inverse.ravel()][:, None] * h_ref**2 * h / np.nansum(h**3, axis=1, keepdims=True)
    return np.nanmax(per_shim, axis=1)


def shim_stress(designs: DamperDesigns, chamber_pressure) -> np.ndarray:
    """Largest shim bending stress of each design [Pa] at its compression-chamber pressure [Pa] (n,).

    A stack as built: the contact solution's largest ``6 max(|M_r|, |M_t|) / h^2`` over its shims
    (:func:`workbench.shim.contact.stack_response`) at the valve pressure ``Ce P`` (eq. 17's
    equivalent uniform pressure on the face shim), interpolated linearly between the stack's
    :data:`~workbench.shim.variation.SAMPLE_PRESSURES` (the solution is piecewise linear in the
    pressure). Otherwise :func:`shim_stress_per_pascal` times the pressure.
    """
    pc = np.asarray(chamber_pressure, dtype=float)
    if VALVE_STACK not in designs.params:
        return shim_stress_per_pascal(designs) * pc
    stacks, inverse = stacks_of(designs)
    face = np.maximum(designs.params["Ce"] * pc, 0.0)
    out = np.full(len(designs), np.nan)
    for j, stack in enumerate(stacks):  # a loop over distinct stacks, each design looked up at once
        sel = inverse == j
        out[sel] = np.interp(face[sel], SAMPLE_PRESSURES, TABLES.stress_curve(stack))
    return np.where(np.isfinite(pc), out, np.nan)


def stop_pressures(designs: DamperDesigns) -> np.ndarray:
    """Compression-chamber pressure [Pa] at which each design's stack reaches its lift stop, (n,):
    the stack's stop pressure (:func:`workbench.shim.contact.stop_pressure`, on the face shim)
    over ``Ce``; inf without a stack as built or without a stop."""
    if VALVE_STACK not in designs.params:
        return np.full(len(designs), np.inf)
    stacks, inverse = stacks_of(designs)
    face = np.array([TABLES.stop_pressure(s) for s in stacks])
    return face[inverse] / designs.params["Ce"]

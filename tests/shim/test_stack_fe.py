"""The shim-stack contact solver against an axisymmetric finite-element model written apart from it.

The FE model (:mod:`fe_stack` beside this file) discretises each shim by Hermite-cubic plate
elements, imposes node-to-node contact and solves the contact QP with cvxpy/Clarabel; the solver
under test (:mod:`workbench.shim.contact`) uses the exact Kirchhoff Green's functions of each shim,
cell contact forces and a non-negative least-squares active set. Both are small-deflection
Kirchhoff theory with frictionless contact, so they must agree to their discretisation errors
(measured: < 0.3 % for the stacks below; the tolerance asked of the solver is 3 %).
"""

from __future__ import annotations

import numpy as np
import pytest
from fe_stack import fe_stack_lift

from workbench.shim.contact import stack_response, stop_pressure
from workbench.shim.plate import deflection_coefficient
from workbench.shim.stack import shim_stack

R0 = 2.6e-3  # clamp radius of the paper's valve [m] (Table 2)
RS = 8.0e-3  # face shim radius [m] (Table 2)
RTOL = 0.03  # agreement asked of the solver (lift at three pressures)

TAPER = dict(outer_radii=[RS, 7.0e-3, 6.0e-3], thicknesses=[0.3e-3, 0.3e-3, 0.3e-3])
# face shim, crossover (a small thin shim leaving a gap), then a two-shim taper
CROSSOVER = dict(outer_radii=[RS, 5.0e-3, RS, 7.0e-3], thicknesses=[0.2e-3, 0.1e-3, 0.3e-3, 0.3e-3])


def test_fe_model_reproduces_the_single_shim_cw():
    """The FE model itself: one shim gives Cw of eq. (17) (plate solver checked against Roark)."""
    cw = float(deflection_coefficient(R0, RS, 0.3))
    lift = fe_stack_lift([RS], [0.5e-3], R0, [1e6])
    assert lift[0] == pytest.approx(cw * 1e6 / (200e9 * 0.5e-3**3), rel=1e-5)


@pytest.mark.parametrize("stack", [TAPER, CROSSOVER], ids=["taper3", "crossover"])
def test_lift_agrees_with_fe_at_three_pressures(stack):
    P = np.array([0.1e6, 0.5e6, 1.5e6])  # below, through and above the crossover's knee
    fe = fe_stack_lift(stack["outer_radii"], stack["thicknesses"], R0, P)
    solver = stack_response(shim_stack(stack["outer_radii"], stack["thicknesses"], R0), P).lift
    np.testing.assert_allclose(solver, fe, rtol=RTOL)
    assert np.all(np.abs(solver / fe - 1.0) < 0.005)  # what is measured, with margin


def test_crossover_knee_in_solver_and_fe():
    """Soft until the crossover gap closes, then stiff: the tangent stiffness jumps at the knee."""
    stack = shim_stack(CROSSOVER["outer_radii"], CROSSOVER["thicknesses"], R0)
    P = np.array([0.05e6, 0.15e6, 1.0e6, 1.5e6])
    r = stack_response(stack, P)
    soft, stiff = r.stiffness[0], r.stiffness[-1]
    assert r.stiffness[1] == pytest.approx(soft, rel=1e-6)  # linear before the gap closes
    assert stiff > 1.8 * soft
    fe = fe_stack_lift(CROSSOVER["outer_radii"], CROSSOVER["thicknesses"], R0, P)
    fe_soft = (P[1] - P[0]) / (fe[1] - fe[0])
    fe_stiff = (P[3] - P[2]) / (fe[3] - fe[2])
    assert fe_soft == pytest.approx(soft, rel=RTOL)
    assert fe_stiff == pytest.approx(stiff, rel=RTOL)
    # a taper without gaps stays linear (contact between shims of zero gap scales with P)
    t = stack_response(shim_stack(TAPER["outer_radii"], TAPER["thicknesses"], R0), P)
    np.testing.assert_allclose(t.stiffness, t.stiffness[0], rtol=1e-6)


def test_lift_stop_and_preload_agree_with_fe():
    stop = dict(stop_radius=6.5e-3, stop_gap=0.05e-3)
    stack = shim_stack(TAPER["outer_radii"], TAPER["thicknesses"], R0, **stop)
    p_stop = stop_pressure(stack)
    P = np.array([0.5, 2.0, 4.0]) * p_stop
    fe = fe_stack_lift(TAPER["outer_radii"], TAPER["thicknesses"], R0, P, **stop)
    r = stack_response(stack, P)
    np.testing.assert_allclose(r.lift, fe, rtol=RTOL)
    assert r.stop_force[0] == 0.0 and np.all(r.stop_force[1:] > 0.0)
    pre = shim_stack(TAPER["outer_radii"][:2], TAPER["thicknesses"][:2], R0, preload_height=0.02e-3)
    P = np.array([0.3e6, 0.6e6, 1.2e6])  # above the cracking pressure (~0.2 MPa)
    fe = fe_stack_lift(TAPER["outer_radii"][:2], TAPER["thicknesses"][:2], R0, P, preload_height=0.02e-3)
    np.testing.assert_allclose(stack_response(pre, P).lift, fe, rtol=RTOL)

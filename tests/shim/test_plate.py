"""Tests of the Kirchhoff annular shim solver (eqs. 15-17) against closed forms and invariants.

Tolerances: the solver integrates closed-form kernels by 24-point Gauss-Legendre quadrature in
ln r, whose error is ~1e-14 here; comparisons with closed forms use 1e-10 relative (round-off
in Roark's cancellation-prone plate functions, e.g. C3 at b/a = 0.7, stays far below it). Limits
(ring load, tabulated fields) have their discretisation error stated at each test.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import integrate

from workbench.errors import InputError
from workbench.shim.plate import (
    deflection_coefficient,
    linear_ramp,
    outer_lift,
    quadratic_ramp,
    shear_correction_ratio,
    shim_stack_deflection,
    tabulated_pressure,
    uniform_pressure,
)
from workbench.shim.rigidity import flexural_rigidity, stack_flexural_rigidity

NU = 0.3
RATIOS = (0.1, 0.3, 0.5, 0.7)  # b/a, the radius ratios tabulated in Roark Table 11.2
CLOSED_FORM_RTOL = 1e-10

# The paper's shim (Table 2): r0, rs [m], five 0.5 mm shims, E [Pa].
R0, R1, R2, RS = 2.6e-3, 3.75e-3, 6.5e-3, 8.0e-3
H5 = np.full(5, 0.5e-3)
E_STEEL = 200e9


# --- Roark's Formulas, 7th ed., Table 11.2 (a outer, b inner radius; y positive upward) --------


def _roark_C(r, b, nu):
    """Plate functions F2, F3, F8 (= C8 at r = a), F9 of Roark Table 11.2."""
    x = b / r
    F2 = 0.25 * (1.0 - x**2 * (1.0 + 2.0 * np.log(r / b)))
    F3 = x / 4.0 * ((x**2 + 1.0) * np.log(r / b) + x**2 - 1.0)
    F8 = 0.5 * (1.0 + nu + (1.0 - nu) * x**2)
    F9 = x * ((1.0 + nu) / 2.0 * np.log(r / b) + (1.0 - nu) / 4.0 * (1.0 - x**2))
    return F2, F3, F8, F9


def _roark_L(r, r_load, nu):
    """Load functions G3, G9, G11, G17 of Roark Table 11.2 (zero inside the load radius)."""
    r = np.asarray(r, dtype=float)
    rl = np.minimum(r_load, r)  # so the formulas are finite for r < r_load; masked below
    x = rl / r
    ln = np.log(r / rl)
    step = (r >= r_load).astype(float)
    G3 = x / 4.0 * ((x**2 + 1.0) * ln + x**2 - 1.0)
    G9 = x * ((1.0 + nu) / 2.0 * ln + (1.0 - nu) / 4.0 * (1.0 - x**2))
    G11 = (1.0 + 4.0 * x**2 - 5.0 * x**4 - 4.0 * x**2 * (2.0 + x**2) * ln) / 64.0
    G17 = 0.25 * (1.0 - (1.0 - nu) / 4.0 * (1.0 - x**4) - x**2 * (1.0 + (1.0 + nu) * ln))
    return G3 * step, G9 * step, G11 * step, G17 * step


def roark_2L(r, a, b, r_load, q, D, nu):
    """Case 2L: uniform pressure q on r_load..a, outer edge free, inner edge fixed.

    Returns (y(r), M_rb) with Roark's signs (y < 0 for a downward load).
    """
    _, _, C8, C9 = _roark_C(a, b, nu)
    L17 = _roark_L(a, r_load, nu)[3]
    Qb = q / (2.0 * b) * (a**2 - r_load**2)
    Mrb = (q * a**2 * L17 - Qb * a * C9) / C8
    F2, F3, _, _ = _roark_C(r, b, nu)
    G11 = _roark_L(r, r_load, nu)[2]
    return Mrb * r**2 / D * F2 + Qb * r**3 / D * F3 - q * r**4 / D * G11, Mrb


def roark_1L(r, a, b, r_load, w, D, nu):
    """Case 1L: line load w [N/m] on the circle r_load, outer edge free, inner edge fixed."""
    _, _, C8, C9 = _roark_C(a, b, nu)
    L9 = _roark_L(a, r_load, nu)[1]
    Qb = w * r_load / b
    Mrb = -w * a / C8 * (r_load / b * C9 - L9)
    F2, F3, _, _ = _roark_C(r, b, nu)
    G3 = _roark_L(r, r_load, nu)[0]
    return Mrb * r**2 / D * F2 + Qb * r**3 / D * F3 - w * r**3 / D * G3


def _unit_plate(b, a=1.0):
    """A plate with D = 1 (E chosen for h = 1) so that lifts are in units of q a^4 / D."""
    E = 12.0 * (1.0 - NU**2)
    return dict(inner_radius=b, outer_radius=a, thicknesses=[1.0], youngs_modulus=E,
                poisson_ratio=NU)


# --- Closed-form textbook cases ------------------------------------------------------------------


@pytest.mark.parametrize("ratio", RATIOS)
def test_uniform_whole_annulus_matches_roark_2L(ratio):
    a, b = 1.0, ratio
    res = shim_stack_deflection(1.0, uniform_pressure(b, a), **_unit_plate(b), n_radii=17)
    y, Mrb = roark_2L(res.radius, a, b, b, 1.0, 1.0, NU)
    # Roark's y is positive upward; here w is positive along the pressure.
    np.testing.assert_allclose(res.lift[1:], -y[1:], rtol=CLOSED_FORM_RTOL)
    np.testing.assert_allclose(res.outer_lift, -y[-1], rtol=CLOSED_FORM_RTOL)
    # Radial moment at the clamp: same sign convention as Roark's M_rb.
    np.testing.assert_allclose(res.radial_moment[0], Mrb, rtol=CLOSED_FORM_RTOL)


@pytest.mark.parametrize("ratio", RATIOS)
@pytest.mark.parametrize("load_at", (0.25, 0.8))  # fraction of the way from b to a
def test_uniform_partial_annulus_matches_roark_2L(ratio, load_at):
    a, b = 1.0, ratio
    r_load = b + load_at * (a - b)
    res = shim_stack_deflection(1.0, uniform_pressure(r_load, a), **_unit_plate(b), n_radii=23)
    y, _ = roark_2L(res.radius, a, b, r_load, 1.0, 1.0, NU)
    np.testing.assert_allclose(res.lift[1:], -y[1:], rtol=CLOSED_FORM_RTOL)


@pytest.mark.parametrize("ratio", RATIOS)
def test_ring_load_at_outer_edge_is_limit_of_narrow_annulus(ratio):
    """Roark 1L with the line load at the free edge, as the limit of a load on a - delta..a.

    The annulus shifts the load inward by delta/2 and carries 1 - delta/(2a) of the ring's force,
    so the error is first order, 1.4 delta/a (b/a = 0.1) to 2.9 delta/a (b/a = 0.7): below
    5 delta/a, falling 10x per decade of delta, and within 1e-6 of the closed form at
    delta = 1e-7 a.
    """
    a, b = 1.0, ratio
    exact = -roark_1L(a, a, b, a, 1.0, 1.0, NU)
    errors = []
    for delta in (1e-3, 1e-4, 1e-5):
        w = outer_lift(1.0 / delta, uniform_pressure(a - delta, a), **_unit_plate(b))
        errors.append(abs(w / exact - 1.0))
        assert errors[-1] < 5.0 * delta / a
    assert errors[0] / errors[1] == pytest.approx(10.0, rel=0.01)
    assert errors[1] / errors[2] == pytest.approx(10.0, rel=0.01)
    w = outer_lift(1e7, uniform_pressure(a - 1e-7, a), **_unit_plate(b))
    assert w == pytest.approx(exact, rel=1e-6)


@pytest.mark.parametrize("ratio", RATIOS)
def test_interior_ring_load_matches_roark_1L(ratio):
    """Roark 1L with the ring inside the plate, as a narrow annulus centred on it.

    Centred, the annulus has exactly the ring's force and the error is second order in its width
    (1e-5 a here: ~1e-10); 1e-8 relative covers that.
    """
    a, b = 1.0, ratio
    r_load, delta = b + 0.6 * (a - b), 1e-5
    profile = uniform_pressure(r_load - delta / 2, r_load + delta / 2) * (1.0 / delta)
    res = shim_stack_deflection(1.0, profile, **_unit_plate(b), n_radii=13)
    y = roark_1L(res.radius, a, b, r_load, 1.0, 1.0, NU)
    np.testing.assert_allclose(res.lift[1:], -y[1:], rtol=1e-8)


def test_reciprocity_of_ring_loads():
    """Maxwell-Betti: w at r2 from a unit ring at r1 equals w at r1 from a unit ring at r2.

    Narrow centred annuli of width 1e-5 (second-order error ~1e-10): 1e-8 relative.
    """
    b, delta = 0.3, 1e-5
    plate = _unit_plate(b)

    def ring(rl):  # unit total force on the circle rl
        return uniform_pressure(rl - delta / 2, rl + delta / 2) * (1.0 / (2 * np.pi * rl * delta))

    r1, r2 = 0.45, 0.85
    w12 = shim_stack_deflection(1.0, ring(r1), radii=[r2], **plate).lift[0]
    w21 = shim_stack_deflection(1.0, ring(r2), radii=[r1], **plate).lift[0]
    assert w12 == pytest.approx(w21, rel=1e-8)


# --- Linearity, tabulated profiles, equilibrium -------------------------------------------------


def test_superposition_and_linearity():
    """Lifts, moments and shear add and scale with the load; exact up to round-off (1e-12)."""
    A = quadratic_ramp(R0, R1, zero_at="start")
    B = uniform_pressure(R1, R2) * 0.7
    C = linear_ramp(R2, RS, zero_at="end")
    kw = dict(inner_radius=R0, outer_radius=RS, thicknesses=H5, youngs_modulus=E_STEEL,
              poisson_ratio=NU)
    total = shim_stack_deflection(1.3e6, A + B + C, **kw)
    parts = [shim_stack_deflection(1.3e6, X, **kw) for X in (A, B, C)]
    for name in ("lift", "radial_moment", "tangential_moment", "shear_force", "shear_lift"):
        np.testing.assert_allclose(getattr(total, name), sum(getattr(p, name) for p in parts),
                                   rtol=1e-12, atol=1e-12 * np.max(np.abs(getattr(total, name))))
    double = shim_stack_deflection(2.6e6, A + B + C, **kw)
    np.testing.assert_allclose(double.lift, 2.0 * total.lift, rtol=1e-13)
    scaled = shim_stack_deflection(1.3e6, (A + B + C) * 2.0, **kw)
    np.testing.assert_allclose(scaled.lift, double.lift, rtol=1e-13)
    # the per-unit-pressure coefficient does not change with P
    assert double.lift_coefficient == pytest.approx(total.lift_coefficient, rel=1e-13)


def test_tabulated_piecewise_linear_equals_analytic():
    """A table reproduces a piecewise-linear field exactly (linear interpolation): 1e-12."""
    kw = dict(inner_radius=R0, outer_radius=RS, thicknesses=H5, youngs_modulus=E_STEEL,
              poisson_ratio=NU)
    analytic = linear_ramp(R0, R1, zero_at="start") + uniform_pressure(R1, R2) \
        + linear_ramp(R2, RS, zero_at="end")
    table = tabulated_pressure([R0, R1, R2, RS], [0.0, 1.0, 1.0, 0.0])
    a = shim_stack_deflection(1e6, analytic, **kw)
    t = shim_stack_deflection(1e6, table, **kw)
    np.testing.assert_allclose(t.lift, a.lift, rtol=1e-12, atol=1e-12 * a.outer_lift)
    np.testing.assert_allclose(t.radial_moment, a.radial_moment, rtol=1e-12,
                               atol=1e-12 * np.abs(a.radial_moment).max())


def test_tabulated_quadratic_field_converges_second_order():
    """A curved field sampled in a table converges as spacing^2 (linear interpolation)."""
    kw = dict(inner_radius=R0, outer_radius=RS, thicknesses=H5, youngs_modulus=E_STEEL,
              poisson_ratio=NU)
    analytic = quadratic_ramp(R0, R1, zero_at="start") + uniform_pressure(R1, R2) \
        + quadratic_ramp(R2, RS, zero_at="end")
    exact = outer_lift(1e6, analytic, **kw)
    errors = []
    for n in (10, 20, 40):  # points per ramp
        r = np.unique(np.concatenate([np.linspace(R0, R1, n + 1), [R2],
                                      np.linspace(R2, RS, n + 1)]))
        table = tabulated_pressure(r, analytic(r))
        errors.append(abs(outer_lift(1e6, table, **kw) / exact - 1.0))
    assert errors[-1] < 1e-4
    assert errors[0] / errors[1] == pytest.approx(4.0, rel=0.05)
    assert errors[1] / errors[2] == pytest.approx(4.0, rel=0.05)


@pytest.mark.parametrize("flat_at", ("peak", "zero"))
def test_equilibrium_and_boundary_conditions(flat_at):
    """Shear at the clamp carries the whole load; w = w' = 0 at r0; M_r = Q = 0 at rs.

    The total load comes from scipy quad of the profile (1e-12); the clamp values are exact
    zeros of the kernels and the free-edge moment vanishes to round-off (1e-12 of the clamp
    moment).
    """
    profile = quadratic_ramp(R0, R1, zero_at="start", flat_at=flat_at) + uniform_pressure(R1, R2) \
        + quadratic_ramp(R2, RS, zero_at="end", flat_at=flat_at)
    P = 1.7e6
    res = shim_stack_deflection(P, profile, R0, RS, H5, E_STEEL, NU)
    total, _ = integrate.quad(lambda r: 2 * np.pi * r * profile(np.array([r]))[0], R0, RS,
                              points=[R1, R2], epsabs=0, epsrel=1e-13)
    assert 2 * np.pi * R0 * res.shear_force[0] == pytest.approx(P * total, rel=1e-12)
    assert res.lift[0] == 0.0
    assert res.shear_force[-1] == 0.0
    assert abs(res.radial_moment[-1]) < 1e-12 * abs(res.radial_moment[0])
    # at the clamp w' = 0, so M_t = nu M_r there
    assert res.tangential_moment[0] == pytest.approx(NU * res.radial_moment[0], rel=1e-12)
    # the lift grows monotonically from the clamp to the free edge
    assert np.all(np.diff(res.lift) > 0)


def test_quadratic_ramp_shapes():
    """The two quadratics: end values, vertex placement and mean pressure (2/3 and 1/3)."""
    r = np.linspace(R0, R1, 5)
    peak = quadratic_ramp(R0, R1, zero_at="start", flat_at="peak")(r)
    zero = quadratic_ramp(R0, R1, zero_at="start", flat_at="zero")(r)
    xi = (r - R0) / (R1 - R0)
    np.testing.assert_allclose(peak, 1.0 - (1.0 - xi) ** 2, atol=1e-15)  # 1-((R1-r)/(R1-R0))^2
    np.testing.assert_allclose(zero, xi**2, atol=1e-15)  # ((r-R0)/(R1-R0))^2
    r2 = np.linspace(R2, RS, 5)
    x2 = (r2 - R2) / (RS - R2)
    np.testing.assert_allclose(quadratic_ramp(R2, RS, zero_at="end", flat_at="peak")(r2),
                               1.0 - x2**2, atol=1e-15)
    np.testing.assert_allclose(quadratic_ramp(R2, RS, zero_at="end", flat_at="zero")(r2),
                               (1.0 - x2) ** 2, atol=1e-15)


# --- The paper's stack ---------------------------------------------------------------------------


def test_reference_stack_cw():
    """The design note's numbers: w(rs) ~ 9.9 um per MPa, Cw ~ 1.24e-9 m^4 (uniform on r0..rs).

    Computed: 9.928 um and 1.2410e-9 m^4; checked to 1e-4 (they are quoted to 4 digits here).
    """
    res = shim_stack_deflection(1e6, uniform_pressure(R0, RS), R0, RS, H5, E_STEEL, NU)
    assert res.outer_lift == pytest.approx(9.928e-6, rel=1e-4)
    assert res.lift_coefficient == pytest.approx(1.2410e-9, rel=1e-4)
    # Cw is a property of the geometry and nu only, for free shims
    cw = float(res.lift_coefficient)
    assert deflection_coefficient(R0, RS, NU) == pytest.approx(cw, rel=1e-13)
    thick = shim_stack_deflection(1e6, uniform_pressure(R0, RS), R0, RS, [0.8e-3, 0.3e-3], 70e9, NU)
    assert thick.lift_coefficient == pytest.approx(float(res.lift_coefficient), rel=1e-13)


def test_free_and_locked_stacks():
    """Locked stack: (sum h)^3 stiffness; stresses follow the load shares of each mode (1e-13)."""
    kw = dict(pressure=1e6, profile=uniform_pressure(R0, RS), inner_radius=R0, outer_radius=RS,
              thicknesses=H5, youngs_modulus=E_STEEL, poisson_ratio=NU)
    free = shim_stack_deflection(**kw, stack="free")
    locked = shim_stack_deflection(**kw, stack="locked")
    np.testing.assert_allclose(locked.lift, free.lift / 25.0, rtol=1e-13)  # 5 h^3 vs (5 h)^3
    h = H5[0]
    M0 = abs(free.radial_moment[0])  # the largest moment: at the clamp
    np.testing.assert_allclose(free.max_radial_stress, 6 * M0 / (5 * h**2), rtol=1e-13)
    # locked: sigma = 12 M z / (5h)^3 at each shim's farthest face: z = 2.5h, 1.5h, 0.5h
    z = np.array([2.5, 1.5, 0.5, 1.5, 2.5]) * h
    np.testing.assert_allclose(locked.max_radial_stress, 12 * M0 * z / (5 * h) ** 3, rtol=1e-13)
    assert np.all(free.max_bending_stress >= free.max_tangential_stress)
    # the design note's stack: about 114 MPa per MPa of uniform pressure in each free shim
    assert free.max_bending_stress[0] == pytest.approx(1.1400e8, rel=1e-4)
    # unequal free shims: the moment splits as h_i^3 / sum h^3, sigma_i = 6 M h_i / sum h^3
    hs = np.array([0.3e-3, 0.5e-3, 0.2e-3])
    mixed = shim_stack_deflection(1e6, uniform_pressure(R0, RS), R0, RS, hs, E_STEEL, NU)
    np.testing.assert_allclose(mixed.max_radial_stress,
                               6 * abs(mixed.radial_moment[0]) * hs / np.sum(hs**3), rtol=1e-13)
    # one shim: both modes coincide
    one_f = shim_stack_deflection(1e6, uniform_pressure(R0, RS), R0, RS, [1e-3], E_STEEL, NU)
    one_l = shim_stack_deflection(1e6, uniform_pressure(R0, RS), R0, RS, [1e-3], E_STEEL, NU,
                                  stack="locked")
    np.testing.assert_allclose(one_l.lift, one_f.lift, rtol=1e-13)
    np.testing.assert_allclose(one_l.max_bending_stress, one_f.max_bending_stress, rtol=1e-13)


def test_flexural_rigidity_eq16():
    assert flexural_rigidity(200e9, 0.5e-3, 0.3) == pytest.approx(200e9 * 0.125e-9 / (12 * 0.91))
    one = flexural_rigidity(200e9, 0.5e-3, 0.3)
    assert stack_flexural_rigidity(200e9, H5, 0.3) == pytest.approx(5 * one)
    assert stack_flexural_rigidity(200e9, H5, 0.3, "locked") == pytest.approx(
        flexural_rigidity(200e9, 2.5e-3, 0.3))


def test_vectorised_over_designs_and_pressures():
    """A batch (pressures x designs) equals one call per design: identical arithmetic (1e-13)."""
    r0 = np.array([2.0e-3, 2.6e-3, 3.0e-3])
    rs = np.array([7.0e-3, 8.0e-3, 9.0e-3])
    h = np.array([[0.4e-3] * 5, [0.5e-3] * 5, [0.6e-3] * 5])
    E = np.array([190e9, 200e9, 210e9])
    P = np.array([0.5e6, 1e6, 2e6, 3e6])[:, None]
    profile = uniform_pressure(r0 + 0.5e-3, rs - 0.5e-3) + linear_ramp(r0, r0 + 0.5e-3)
    batch = shim_stack_deflection(P, profile, r0, rs, h, E, NU, n_radii=11)
    assert batch.lift.shape == (4, 3, 11)
    assert batch.outer_lift.shape == (4, 3)
    assert batch.max_bending_stress.shape == (4, 3, 5)
    for j in range(3):
        one = uniform_pressure(r0[j] + 0.5e-3, rs[j] - 0.5e-3) + linear_ramp(r0[j], r0[j] + 0.5e-3)
        single = shim_stack_deflection(P[:, 0], one, r0[j], rs[j], h[j], E[j], NU, n_radii=11)
        np.testing.assert_allclose(batch.lift[:, j], single.lift, rtol=1e-13)
        np.testing.assert_allclose(batch.max_bending_stress[:, j], single.max_bending_stress,
                                   rtol=1e-13)
    np.testing.assert_allclose(outer_lift(P, profile, r0, rs, h, E, NU), batch.outer_lift,
                               rtol=1e-13)


# --- Mindlin shear correction --------------------------------------------------------------------


def test_shear_correction_of_reference_stack():
    """Mindlin correction w_s(rs)/w(rs) for 5 x 0.5 mm over the 5.4 mm annulus: 1.36 %.

    Checked against the closed form for uniform load: w_s = q [rs^2/2 ln(rs/r0) - (rs^2 - r0^2)/4]
    / (kappa G sum h) (1e-12), positive and small (< 5 %), and 25x larger for a locked stack.
    """
    profile = uniform_pressure(R0, RS)
    ratio = shear_correction_ratio(profile, R0, RS, H5, E_STEEL, NU)
    G = E_STEEL / (2 * (1 + NU))
    w_s = (RS**2 / 2 * np.log(RS / R0) - (RS**2 - R0**2) / 4) / (5 / 6 * G * H5.sum())
    w_b = outer_lift(1.0, profile, R0, RS, H5, E_STEEL, NU)
    assert ratio == pytest.approx(w_s / w_b, rel=1e-12)
    assert 0.0 < ratio < 0.05
    assert ratio == pytest.approx(0.01361, rel=1e-3)
    res = shim_stack_deflection(1e6, profile, R0, RS, H5, E_STEEL, NU)
    assert res.shear_lift[-1] / res.outer_lift == pytest.approx(ratio, rel=1e-12)
    locked = shear_correction_ratio(profile, R0, RS, H5, E_STEEL, NU, stack="locked")
    assert locked == pytest.approx(25 * ratio, rel=1e-12)


# --- Input errors --------------------------------------------------------------------------------


def test_input_errors_name_the_value():
    good = dict(inner_radius=R0, outer_radius=RS, thicknesses=H5, youngs_modulus=E_STEEL,
                poisson_ratio=NU)
    with pytest.raises(InputError, match="outer_radius"):
        shim_stack_deflection(1e6, uniform_pressure(R0, RS), **{**good, "outer_radius": 2e-3})
    with pytest.raises(InputError, match="thicknesses"):
        shim_stack_deflection(1e6, uniform_pressure(R0, RS),
                              **{**good, "thicknesses": [0.5e-3, -1e-3]})
    with pytest.raises(InputError, match="poisson_ratio"):
        shim_stack_deflection(1e6, uniform_pressure(R0, RS), **{**good, "poisson_ratio": 0.6})
    with pytest.raises(InputError, match="shim face"):
        shim_stack_deflection(1e6, uniform_pressure(1e-3, RS), **good)
    with pytest.raises(InputError, match="did you mean 'locked'"):
        shim_stack_deflection(1e6, uniform_pressure(R0, RS), **good, stack="lockd")
    with pytest.raises(InputError, match="start < end"):
        uniform_pressure(RS, R0)
    with pytest.raises(InputError, match="increase strictly"):
        tabulated_pressure([R0, R1, R1, RS], [0, 1, 1, 0])
    with pytest.raises(InputError, match="flat_at"):
        quadratic_ramp(R0, R1, flat_at="vertex")
    with pytest.raises(InputError, match="radii"):
        shim_stack_deflection(1e6, uniform_pressure(R0, RS), **good, radii=[1e-3, 5e-3])


def test_profile_scaled_by_an_array_is_a_batch():
    """Scaling a profile by an array of factors makes a design axis (linearity: 1e-13)."""
    kw = dict(inner_radius=R0, outer_radius=RS, thicknesses=H5, youngs_modulus=E_STEEL,
              poisson_ratio=NU)
    base = uniform_pressure(R1, R2) + quadratic_ramp(R0, R1)
    scaled = base * np.array([1.0, 2.0, 3.0])
    assert scaled.batch_shape == (3,)
    np.testing.assert_allclose(outer_lift(1e6, scaled, **kw),
                               np.array([1.0, 2.0, 3.0]) * outer_lift(1e6, base, **kw), rtol=1e-13)


def test_nan_padded_stacks():
    """NaN marks an absent shim (padded batches, as in workbench.damper.design): a 3-shim stack
    padded to 5 equals the 3-shim stack (1e-13); absent shims get NaN stresses."""
    h = np.array([[0.5e-3] * 5, [0.5e-3, 0.5e-3, 0.5e-3, np.nan, np.nan]])
    for stack in ("free", "locked"):
        batch = shim_stack_deflection(1e6, uniform_pressure(R0, RS), R0, RS, h, E_STEEL, NU,
                                      stack=stack)
        three = shim_stack_deflection(1e6, uniform_pressure(R0, RS), R0, RS, h[1, :3], E_STEEL, NU,
                                      stack=stack)
        np.testing.assert_allclose(batch.lift[1], three.lift, rtol=1e-13)
        np.testing.assert_allclose(batch.max_bending_stress[1, :3], three.max_bending_stress,
                                   rtol=1e-13)
        assert np.all(np.isnan(batch.max_bending_stress[1, 3:]))
        assert np.all(np.isfinite(batch.max_bending_stress[0]))
    with pytest.raises(InputError, match="at least one shim"):
        outer_lift(1e6, uniform_pressure(R0, RS), R0, RS, [np.nan, np.nan], E_STEEL, NU)

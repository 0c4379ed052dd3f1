"""The as-built shim stack: its description, the equal-radius special case (eq. 17), the lift table."""

from __future__ import annotations

import numpy as np
import pytest

from workbench.damper.design import reference_design
from workbench.damper.valve import shim_lift
from workbench.errors import InputError
from workbench.shim.contact import cracking_pressure, kernel_lift_table, lift_table, stack_response
from workbench.shim.plate import deflection_coefficient
from workbench.shim.stack import build_stack, equal_radius_stack, shim_stack, shim_stack_from_mapping

R0, RS = 2.6e-3, 8.0e-3  # the paper's clamp and face-shim radii [m] (Table 2)
CROSSOVER = ([RS, 5.0e-3, RS, 7.0e-3], [0.2e-3, 0.1e-3, 0.3e-3, 0.3e-3])


def _j6h36():
    d = reference_design()
    p = d.params
    return d, p["r0"][0], p["r_s"][0], d.shim_thicknesses[0], p["E"][0]


def test_equal_radius_stack_gives_todays_cw_and_lift():
    """The J6H36 stack (five equal shims) is eq. (17) exactly: Cw of the plate solver, lift Cw P/(E sum h^3)."""
    _, r0, rs, h, E = _j6h36()
    stack = equal_radius_stack(h, r0, rs, youngs_modulus=E)
    P = np.array([0.5e6, 2e6, 8e6])
    r = stack_response(stack, P)
    cw = float(deflection_coefficient(r0, rs, 0.3))
    np.testing.assert_allclose(r.effective_cw, cw, rtol=1e-9)
    np.testing.assert_allclose(r.lift, shim_lift(P, 1.0, cw, E, np.sum(h**3)), rtol=1e-9)
    table = lift_table(stack)
    np.testing.assert_allclose(table(P), r.lift, rtol=1e-9)
    assert table.pressure.size == 1


def test_contact_solver_on_equal_radii_reproduces_cw():
    """The general contact path (forced by a stop never reached) on equal radii: shims bend alike."""
    stack = shim_stack([RS, RS], [0.5e-3, 0.3e-3], R0, stop_radius=7e-3, stop_gap=1.0)
    r = stack_response(stack, [1e6])
    assert r.effective_cw[0] == pytest.approx(float(deflection_coefficient(R0, RS, 0.3)), rel=1e-5)


def test_mesh_convergence_of_the_crossover_stack():
    stack = shim_stack(*CROSSOVER, R0)
    lifts = [stack_response(stack, [1e6], n_cells=n).lift[0] for n in (12, 24, 48)]
    assert abs(lifts[1] / lifts[2] - 1.0) < 3e-3
    assert abs(lifts[1] - lifts[2]) < abs(lifts[0] - lifts[2])


def test_lift_table_follows_the_curve_and_the_knee():
    stack = shim_stack(*CROSSOVER, R0)
    table = lift_table(stack, n_knots=8, p_max=20e6)
    P = np.geomspace(0.05e6, 20e6, 25)
    exact = stack_response(stack, P).lift
    np.testing.assert_allclose(table(P), exact, rtol=0.02)
    assert table.pressure.size <= 8 and table.pressure[0] == 0.0
    assert np.any(table.slope[1:-1] < 0.0)  # the slope falls at the knee (stiffer after the gap closes)


def test_preload_cracking_pressure_and_table():
    stack = shim_stack([RS, 7e-3], [0.3e-3, 0.3e-3], R0, preload_height=0.02e-3)
    pc = cracking_pressure(stack)
    r = stack_response(stack, [0.9 * pc, 1.1 * pc])
    assert r.seat_force[0] > 0.0 and r.seat_force[1] == 0.0
    assert r.lift[0] < 1e-3 * r.lift[1] + 1e-9
    table = lift_table(stack)
    assert table.pressure[0] == pytest.approx(pc) and table(0.5 * pc) == 0.0


def test_build_stack_reads_parsed_si_values():
    s = build_stack([{"outer_radius": RS, "thickness": 0.2e-3},
                     {"outer_radius": 6e-3, "thickness": 0.15e-3, "inner_radius": 1e-3,
                      "material": {"youngs_modulus": 190e9, "poisson_ratio": 0.29}}],
                    R0, preload={"force": 5.0}, lift_stop={"radius": 6.5e-3, "gap": 0.3e-3})
    np.testing.assert_array_equal(s.outer_radii, [RS, 6e-3])
    np.testing.assert_array_equal(s.youngs_modulus, [200e9, 190e9])
    assert s.preload_force == 5.0 and s.stop_gap == 0.3e-3 and not s.is_equal_radius


@pytest.mark.parametrize("shims, kwargs, match", [
    ([{"outer_radius": 6e-3, "thickness": 2e-4}, {"outer_radius": 7e-3, "thickness": 2e-4}], {},
     "larger than the face shim"),
    ([{"outer_radius": 2e-3, "thickness": 2e-4}], {}, "clamp must be smaller"),
    ([{"outer_radius": RS, "thickness": 0.0}], {}, "thicknesses"),
    ([{"outer_radius": RS, "thickness": 2e-4, "inner_radius": 3e-3}], {}, "inner_radius"),
    ([{"outer_radius": RS, "thickness": 2e-4, "diameter": 1.0}], {}, "unknown key"),
    ([{"outer_radius": RS}], {}, "thickness` is required"),
    ([{"outer_radius": RS, "thickness": 2e-4}], {"preload": {"height": 1e-5, "force": 2.0}}, "one of"),
    ([{"outer_radius": RS, "thickness": 2e-4}], {"lift_stop": {"radius": 6e-3}}, "both"),
    ([], {}, "non-empty list"),
])
def test_build_stack_refuses_impossible_stacks(shims, kwargs, match):
    with pytest.raises(ValueError, match=match):
        build_stack(shims, R0, **kwargs)


def test_design_file_form_with_units():
    s = shim_stack_from_mapping({
        "clamp_radius": "2.6 mm",
        "shims": [{"diameter": "16 mm", "thickness": "0.2 mm"}, {"diameter": 12.0, "thickness": 0.15, "unit": "mm"}],
        "lift_stop": {"radius": "7 mm", "gap": "0.4 mm"},
    })
    np.testing.assert_allclose(s.outer_radii, [8e-3, 6e-3])
    np.testing.assert_allclose(s.thicknesses, [0.2e-3, 0.15e-3])
    assert s.stop_radius == pytest.approx(7e-3)
    with pytest.raises(InputError, match="shim_stack.shims\\[1\\].thickness"):
        shim_stack_from_mapping({"clamp_radius": "2.6 mm", "shims": [
            {"diameter": "16 mm", "thickness": "0.2 mm"}, {"diameter": "12 mm", "thickness": "2 bar"}]})


def test_preload_force_seats_the_face_shim_with_that_force():
    """A preload given as a force: the seat carries it at P = 0; the cracking pressure is linear in it."""
    s10 = shim_stack([RS, 7e-3], [0.3e-3, 0.3e-3], R0, preload_force=10.0)
    s20 = shim_stack([RS, 7e-3], [0.3e-3, 0.3e-3], R0, preload_force=20.0)
    assert stack_response(s10, [0.0]).seat_force[0] == pytest.approx(10.0, rel=1e-9)
    assert cracking_pressure(s20) == pytest.approx(2.0 * cracking_pressure(s10), rel=1e-6)


def test_mindlin_shear_adds_a_little_lift():
    stack = shim_stack([RS, 7e-3, 6e-3], [0.3e-3] * 3, R0)
    ratio = stack_response(stack, [1e6], shear=True).lift[0] / stack_response(stack, [1e6]).lift[0]
    assert 1.0 < ratio < 1.02  # thin shims: about 0.5 %


def test_kernel_lift_table_rows():
    assert kernel_lift_table(equal_radius_stack([0.5e-3] * 5, R0, RS), 8) is None  # eq. (17), the design's Cw
    row = kernel_lift_table(shim_stack(*CROSSOVER, R0), 8)
    assert row.shape == (8, 2) and row[0, 0] == 0.0 and np.all(np.diff(row[:, 0]) > 0.0)
    with pytest.raises(InputError, match="more than"):
        lift_table(shim_stack(*CROSSOVER, R0), n_knots=8).padded(4)

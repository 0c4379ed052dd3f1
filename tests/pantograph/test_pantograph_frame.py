"""Frame geometry and kinematics: derivatives, generalised inertia, damper stroke and lever ratio."""

import math

import numpy as np
import pytest

from workbench.errors import InputError
from workbench.pantograph import Frame, load_parameters, size_damper_crank

FRAME = Frame()
THETA = np.linspace(FRAME.theta_housed, FRAME.theta_top, 25)
H = 1e-6  # [rad] central differences: truncation ~H^2, round-off ~1e-16/H, both far below 1e-7


def central(f, theta):
    return (f(theta + H) - f(theta - H)) / (2 * H)


def test_lever_ratio_matches_finite_difference_of_damper_length():
    # dx/dz from the analytic derivatives against the ratio of finite differences of x and z
    fd = (FRAME.damper_x(THETA + H) - FRAME.damper_x(THETA - H)) / (FRAME.height(THETA + H) - FRAME.height(THETA - H))
    np.testing.assert_allclose(FRAME.lever_ratio(THETA), fd, rtol=1e-7)


@pytest.mark.parametrize("value, derivative", [("z", "dz"), ("M", "dM"), ("V", "dV"), ("x", "dx")])
def test_analytic_derivatives_match_finite_differences(value, derivative):
    fd = central(lambda t: getattr(FRAME.state(t), value), THETA)
    np.testing.assert_allclose(getattr(FRAME.state(THETA), derivative), fd, rtol=1e-6, atol=1e-9)


def test_generalised_inertia_equals_kinetic_energy_of_the_links():
    # independent of frame.py's algebra: positions of the bodies, velocities by finite differences
    p = load_parameters()
    L1, L2 = p.lower_arm_length, p.upper_arm_length
    x_B = L1 * math.cos(p.housed_lower_arm_angle) - L2 * math.cos(p.housed_upper_arm_angle)

    def bodies(th):
        A = L1 * np.array([math.cos(th), math.sin(th)])
        B = np.array([x_B, A[1] + math.sqrt(L2**2 - (A[0] - x_B) ** 2)])
        G1 = p.lower_arm_cg_ratio * A
        G2 = A + p.upper_arm_cg_ratio * (B - A)
        phi = math.atan2(B[1] - A[1], A[0] - B[0])
        return G1, G2, A, B, phi

    for th in THETA[::6]:
        after, before = bodies(th + H), bodies(th - H)
        v = [(a - b) / (2 * H) for a, b in zip(after, before)]  # per unit theta-rate
        T2 = (p.lower_arm_mass * (v[0] @ v[0]) + p.lower_arm_mass * L1**2 / 12 * 1.0
              + p.upper_arm_mass * (v[1] @ v[1]) + p.upper_arm_mass * L2**2 / 12 * v[4] ** 2
              + p.elbow_mass * (v[2] @ v[2]) + p.head_mass * (v[3] @ v[3]))
        assert FRAME.state(th).M == pytest.approx(T2, rel=1e-7)
        # the head-suspension joint moves vertically (the idealised coupling rod)
        assert abs(v[3][0]) < 1e-6


def test_damper_stroke_spans_the_head_travel():
    s_a = load_parameters().damper_stroke
    assert FRAME.height(FRAME.theta_top) == pytest.approx(2.40, abs=1e-9)
    x_housed, x_top = FRAME.damper_x(FRAME.theta_housed), FRAME.damper_x(FRAME.theta_top)
    assert x_housed == pytest.approx(s_a / 2 - 1e-3, abs=1e-12)  # the housed margin
    assert -s_a / 2 < x_top < -s_a / 2 + 1.2e-3                # ~1 mm to spare at the top (rounded crank)
    # lever ~1/40-1/60 over the whole travel (design note), damper compressed as the head rises
    lever = FRAME.lever_ratio(THETA)
    assert np.all(lever < 0)
    assert np.all((1 / 60 < -lever) & (-lever < 1 / 40))


def test_crank_sizing_reproduces_the_parameter_file():
    p = load_parameters()
    r, alpha = size_damper_crank(p)
    assert r == pytest.approx(p.damper_crank_radius, abs=1e-4)
    assert math.degrees(alpha) == pytest.approx(math.degrees(p.damper_crank_angle), abs=0.1)


def test_inertia_and_weight_at_the_working_height_are_those_of_a_dsa_type_frame():
    # consistency with published data, not a fit: the DSA380 three-mass model sums to 18.92 kg
    th = FRAME.theta_at_height(load_parameters().working_height)
    st = FRAME.state(th)
    assert st.head_inertia == pytest.approx(18.92, rel=0.15)
    assert 150 < st.head_weight < 300  # [N] ~ 15-30 kg of weight referred to the head


def test_theta_at_height_inverts_height():
    z = np.array([0.0, 0.5, 1.2, 2.4])
    np.testing.assert_allclose(FRAME.height(FRAME.theta_at_height(z)), z, atol=1e-10)
    with pytest.raises(InputError, match="outside the frame's reach"):
        FRAME.theta_at_height(10.0)


def test_parameters_refuse_unknown_names_and_non_physical_values():
    with pytest.raises(InputError, match="working_height"):
        load_parameters(working_hieght=1.0)
    with pytest.raises(InputError, match="lower_arm_mass"):
        load_parameters(lower_arm_mass=-1.0)
    with pytest.raises(InputError, match="max_extension_height"):
        load_parameters(working_height=3.0)
    table = load_parameters().table()
    assert {"name", "value", "unit", "provenance"} <= set(table.columns)
    assert table["provenance"].str.len().min() > 5

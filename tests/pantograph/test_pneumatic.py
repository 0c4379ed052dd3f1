"""The pneumatic drive: ISO 6358 throttle law, polytropic bellows, and what it does to raising and lowering."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from workbench.damper import linear_damper, reference_design
from workbench.errors import InputError
from workbench.pantograph import (
    Frame,
    air_spring_stiffness,
    bellows_geometry,
    energy_balance,
    load_parameters,
    lowering_metrics,
    pneumatic_drive,
    raising_metrics,
    simulate,
    throttle_mass_flow,
)
from workbench.pantograph.pneumatic import bellows_pressure_step

PARAMS = load_parameters()
RHO0 = 1.185  # [kg/m^3] ISO 6358 reference density


def test_throttle_law_choked_subsonic_laminar():
    C, b = 1e-8, 0.5
    # choked: the flow does not depend on the downstream pressure, C p_up rho0
    choked = throttle_mass_flow(6e5, np.array([1e5, 2e5, 3e5]), C, b)
    np.testing.assert_allclose(choked, C * 6e5 * RHO0, rtol=1e-12)
    # continuous at b, at the laminar limit, zero at equal pressures, odd in the direction
    r = np.array([b - 1e-9, b + 1e-9, 0.999 - 1e-9, 0.999 + 1e-9])
    f = throttle_mass_flow(1e5, 1e5 * r, C, b)
    # (near r = 0.999 the flow changes by ~100 psi per unit r: a 2e-9 step moves it by ~2e-6 of itself)
    assert abs(f[0] - f[1]) < 1e-6 * f[0] and abs(f[2] - f[3]) < 1e-5 * f[2]
    assert throttle_mass_flow(4e5, 4e5, C, b) == 0.0
    assert throttle_mass_flow(2e5, 5e5, C, b) == pytest.approx(-throttle_mass_flow(5e5, 2e5, C, b), rel=1e-12)
    # the elliptic subsonic branch at r = 0.75: sqrt(1 - 0.25) of the choked flow
    assert throttle_mass_flow(4e5, 3e5, C, b) == pytest.approx(C * 4e5 * RHO0 * np.sqrt(0.75), rel=1e-12)
    with pytest.raises(InputError, match="critical pressure ratio"):
        throttle_mass_flow(2e5, 1e5, C, 1.0)


def test_closed_bellows_is_polytropic_and_a_filled_one_follows_the_mass_balance():
    drive = pneumatic_drive()
    n = drive.air[0]
    # no flow: p V^n is kept exactly, whatever the step
    p1, ok = bellows_pressure_step(3e5, 2e-3, 2.5e-3, 0.1, 1e5, 0.0, drive.air)
    assert ok and p1 == pytest.approx(3e5 * (2e-3 / 2.5e-3) ** n, rel=1e-14)
    # filling a fixed volume from the atmosphere through the raising throttle, against an
    # independent integration of p' = n R T m'(p) / V (RK45)
    R, T, V, C = drive.air[1], drive.air[2], 2e-3, drive.raising_conductance
    dt, steps = 1e-3, 3000
    p = drive.atmospheric_pressure
    for _ in range(steps):
        p, ok = bellows_pressure_step(p, V, V, dt, drive.supply_pressure, C, drive.air)
        assert ok
    ref = solve_ivp(lambda t, y: [n * R * T / V * float(throttle_mass_flow(drive.supply_pressure, y[0], C, 0.5))],
                    (0.0, steps * dt), [drive.atmospheric_pressure], rtol=1e-10, atol=1e-6, max_step=1e-3)
    assert p == pytest.approx(ref.y[0, -1], rel=1e-5)
    assert drive.atmospheric_pressure < p < drive.supply_pressure


def test_bellows_volume_grows_with_the_frame_angle_through_the_constant_force_cam():
    frame = Frame()
    th = np.linspace(frame.theta_housed, frame.theta_top, 50)
    g = bellows_geometry(frame, th)
    assert np.all(np.diff(g["volume_m3"]) > 0) and np.all(g["cam_lever_m"] > 0)
    # virtual work: p_set dV_b = dV + F_s dz, i.e. the stroke to the top is (V + F_s z)/(p_set A_e)
    st = frame.state(frame.theta_top)
    expected = (float(st.V) + PARAMS.static_contact_force * float(st.z)) / (PARAMS.bellows_set_pressure
                                                                           * PARAMS.bellows_effective_area)
    assert g["stroke_m"][-1] == pytest.approx(expected, rel=1e-12)
    assert 0.05 < g["stroke_m"][-1] < 0.3  # [m] an air-spring stroke, not a cylinder's


@pytest.mark.slow
def test_raising_speed_follows_the_throttle():
    # steady rise: the supply's mass flow fills the growing bellows at a nearly constant pressure,
    # so the head speed is proportional to the throttle's conductance (subsonic at a fixed pressure
    # ratio). Halve the conductance: half the speed, within the drift of that ratio (10 %)
    full = raising_metrics(linear_damper(), PARAMS)
    halved = PARAMS.replace(raising_throttle_conductance=0.5 * PARAMS.raising_throttle_conductance)
    half = raising_metrics(linear_damper(), halved, t_end=40.0)
    ratio = half.raising_speed_m_s[0] / full.raising_speed_m_s[0]
    assert ratio == pytest.approx(0.5, rel=0.1)
    assert half.time_to_contact_s[0] == pytest.approx(2.0 * full.time_to_contact_s[0], rel=0.1)


@pytest.mark.parametrize("design", [linear_damper(), reference_design()], ids=["linear", "nonlinear"])
def test_the_shipped_pantograph_meets_the_wire_slowly(design):
    m = raising_metrics(design, PARAMS).iloc[0]
    assert m.converged and m.stroke_ok
    # a raising time in the 5-8 s of metro drives, a head at walking pace at contact
    assert 5.0 < m.time_to_contact_s < 8.0
    assert 0.1 < m.contact_speed_m_s < 0.6
    # the impact: within twice the static force, and what the head's kinetic energy at contact
    # gives against the head suspension in series with the wire, F = v sqrt(m k) (the bellows'
    # surplus adds, the wire's impedance takes away: within 30 %)
    assert m.impact_force_N < 2.0 * PARAMS.static_contact_force
    frame = Frame(PARAMS)
    m_head = float(frame.state(frame.theta_at_height(PARAMS.working_height)).head_inertia)
    k = 1.0 / (1.0 / PARAMS.head_stiffness + 1.0 / PARAMS.catenary_stiffness)
    assert m.impact_force_N == pytest.approx(m.contact_speed_m_s * np.sqrt(m_head * k), rel=0.3)


@pytest.mark.parametrize("mode, exhaust", [("raising", "lowering_throttle"), ("lowering", "quick_exhaust")])
def test_energy_balance_with_the_air(mode, exhaust):
    # the air's work is its mid-step gauge pressure times the volume change: the same discrete
    # balance as the other forces (tolerance as in the lowering test)
    r = simulate(linear_damper(), mode, t_end=9.0, exhaust=exhaust)
    e = energy_balance(r)
    scale = abs(e["bellows_work"][0]) + abs(e["potential_lost"][0])
    assert scale > 100.0
    assert abs(e["residual"][0]) <= 1e-7 * scale
    if mode == "raising":
        assert e["bellows_work"][0] > -e["potential_lost"][0] > 0  # the air lifted the frame and more


def test_quick_exhaust_lowers_faster_than_the_throttle():
    slow = lowering_metrics(reference_design())
    fast = lowering_metrics(reference_design(), exhaust="quick_exhaust")
    assert fast.lowering_time_s[0] < 0.5 * slow.lowering_time_s[0]
    assert fast.release_time_s[0] < slow.release_time_s[0]
    assert slow.clear_time_s[0] < PARAMS.clear_time_requirement  # a normal lowering clears in time
    with pytest.raises(InputError, match="exhaust"):
        lowering_metrics(reference_design(), exhaust="add")


def test_air_spring_stiffness_is_the_closed_bellows_force_gradient():
    # independent of the formula: the force at the head, p_g dV_b/dz, of a closed bellows moved by
    # +-1 mm from the working height (p V^n kept), by central differences
    frame = Frame()
    drive = pneumatic_drive()
    th0 = frame.theta_at_height(PARAMS.working_height)
    level = 0.8
    p0 = drive.atmospheric_pressure + level * drive.set_pressure
    F_s = PARAMS.static_contact_force

    def head_force(dz):
        st0, st = frame.state(th0), frame.state(frame.theta_at_height(PARAMS.working_height + dz))
        V0, V1 = drive.volume(st0.V, st0.z, F_s), drive.volume(st.V, st.z, F_s)
        p = p0 * (V0 / V1) ** drive.air[0]
        return (p - drive.atmospheric_pressure) * (st.head_weight + F_s) / drive.set_pressure

    h = 1e-3
    k_fd = -(head_force(h) - head_force(-h)) / (2 * h)
    # the formula is the air's part; the cam's lever also changes with height (p_g d2V_b/dz2, the
    # weight referred to the head varying along the travel), ~1 % here: agreement to 2 %
    assert float(air_spring_stiffness(frame, th0, level)) == pytest.approx(k_fd, rel=2e-2)

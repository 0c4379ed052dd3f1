"""Raising and lowering: static equilibrium, energy balance, stroke limits, batches, events."""

import numpy as np
import pytest

from workbench.damper import linear_damper, make_batch, reference_design
from workbench.errors import InputError
from workbench.pantograph import energy_balance, load_parameters, lowering_metrics, raising_metrics, simulate

PARAMS = load_parameters()
DAMPERS = {"linear": linear_damper(), "nonlinear": reference_design()}


@pytest.fixture(scope="module")
def lowering_runs():
    # the valve plate's lowering throttle sets a normal lowering of ~3-4 s: 5 s to rest on the stops
    return {k: simulate(d, "lowering", record=True, t_end=5.0) for k, d in DAMPERS.items()}


@pytest.fixture(scope="module")
def raising_runs():
    return {k: simulate(d, "raising", record=True, t_end=12.0) for k, d in DAMPERS.items()}


@pytest.mark.parametrize("kind", DAMPERS)
def test_static_equilibrium_at_the_working_height(kind):
    # before the lower command (at 0.4 s) the frame must stay put pressing the wire with 70 N:
    # the bellows at its set pressure balances gravity and the contact exactly
    r = simulate(DAMPERS[kind], "lowering", record=True, record_every=1, t_end=0.6, command_time=0.4)
    before = r.t <= 0.4
    np.testing.assert_allclose(r.history["contact_force"][0, before], PARAMS.static_contact_force, atol=1e-6)
    assert np.ptp(r.history["z"][0, before]) < 1e-9
    assert r.history["z"][0, 0] == pytest.approx(PARAMS.working_height + 70 / PARAMS.catenary_stiffness
                                                 + 70 / PARAMS.head_stiffness, abs=1e-9)
    assert r.history["contact_force"][0, -1] < 70.0  # and it lets go after the command


def test_raising_ends_at_the_static_contact_force():
    # after contact the bellows fills to the regulator's set pressure through the raising throttle;
    # near it the flow is laminar (time constant ~0.1 s for 2.5 l through 0.28 dm^3/(s bar)), so 12 s
    # after first contact the bellows has reached the set pressure and the force is 70 N
    r = simulate(DAMPERS["linear"], "raising", t_end=18.0, stop_early=False, record=True)
    assert r.metrics.final_contact_force_N[0] == pytest.approx(70.0, abs=0.01)
    assert r.history["bellows"][0, -1] == pytest.approx(1.0, abs=1e-4)


@pytest.mark.parametrize("kind", DAMPERS)
def test_energy_balance_of_a_lowering_run(kind, lowering_runs):
    # potential energy lost + bellows work = kinetic + damper + buffer + contact; the scheme
    # (discrete gradient, work = force x displacement) balances to round-off, and each step's
    # fixed-point iteration stops within 1e-4 of the step's change, contracted: 1e-7 is ample
    e = energy_balance(lowering_runs[kind])
    lost = e["potential_lost"][0]
    assert 200 < lost < 350  # [J] ~ 218 N of weight at the head over 1.2 m
    assert abs(e["residual"][0]) <= 1e-7 * lost
    assert abs(e["contact_residual"][0]) <= 1e-7 * lost
    assert e["damper_dissipated"][0] > 0.01 * lost      # the damper dissipates a share
    assert e["buffer_absorbed"][0] > 0                  # the buffer took the touchdown
    # the throttled exhaust holds the frame back: the air it compresses takes most of the energy
    assert -e["bellows_work"][0] > 0.5 * lost
    assert e["kinetic"][0] < 1e-6 * lost       # at rest at the end


@pytest.mark.parametrize("kind", DAMPERS)
def test_damper_stroke_stays_within_its_limits(kind, lowering_runs, raising_runs):
    half = 0.5 * PARAMS.damper_stroke
    for run in (lowering_runs[kind], raising_runs[kind]):
        x = run.history["damper_x"][0]
        assert x.max() <= half and x.min() >= -half
        m = run.metrics.iloc[0]
        assert m.stroke_ok and m.converged
        assert m.damper_x_max_m <= half and m.damper_x_min_m >= -half


def test_events_come_in_order(lowering_runs, raising_runs):
    for kind in DAMPERS:
        lo, ra = lowering_runs[kind].metrics.iloc[0], raising_runs[kind].metrics.iloc[0]
        assert 0 < lo.release_time_s < lo.clear_time_s < lo.lowering_time_s < 5.0
        assert lo.touchdown_velocity_m_s > 0 and lo.touchdown_deceleration_m_s2 > lo.peak_deceleration_m_s2 > 0
        assert 0 < ra.time_to_contact_s < ra.settle_time_s
        assert 0 < ra.contact_speed_m_s and 0 < lo.touchdown_to_peak_speed <= 1.0
        assert ra.impact_force_N > PARAMS.static_contact_force
    # the linear damper is extension only: it never pushes in compression while raising
    assert raising_runs["linear"].history["damper_force"][0].min() >= 0.0


def test_batch_gives_the_single_design_results():
    ref = reference_design()
    batch = make_batch(ref, {"d0": np.array([0.5e-3, 0.6e-3, 0.7e-3])})
    together = lowering_metrics(batch)
    cols = ["lowering_time_s", "clear_time_s", "touchdown_velocity_m_s"]
    for i in range(3):
        alone = lowering_metrics(batch[i])
        # the batch shares the step's fixed-point passes: equal to their tolerance
        np.testing.assert_allclose(together.iloc[i][cols].astype(float), alone.iloc[0][cols].astype(float), rtol=1e-6)
    assert together.lowering_time_s.is_monotonic_decreasing  # a larger constant orifice -> faster


def test_time_step_converged():
    # the metrics at the default 1 ms step against 0.5 ms: below 0.1 %
    fine = lowering_metrics(DAMPERS["nonlinear"], dt=0.5e-3)
    coarse = lowering_metrics(DAMPERS["nonlinear"], dt=1e-3)
    for col in ("lowering_time_s", "clear_time_s", "touchdown_velocity_m_s"):
        assert coarse[col][0] == pytest.approx(fine[col][0], rel=1e-3)


def test_metrics_api_columns_and_options():
    lo = lowering_metrics(DAMPERS["linear"])
    assert {"lowering_time_s", "clear_time_s", "touchdown_velocity_m_s", "peak_deceleration_m_s2", "release_time_s",
            "touchdown_to_peak_speed", "converged"} <= set(lo)
    ra = raising_metrics(DAMPERS["linear"], t_end=10.0)
    assert {"time_to_contact_s", "contact_speed_m_s", "impact_force_N", "settle_time_s", "raising_speed_m_s",
            "overshoot_percent", "rebound_time_s", "converged"} <= set(ra)
    # a larger clearance takes longer to reach
    far = lowering_metrics(DAMPERS["linear"], clearance=0.5)
    assert far.clear_time_s[0] > lo.clear_time_s[0]
    with pytest.raises(InputError, match="mode"):
        simulate(DAMPERS["linear"], "sideways")
    with pytest.raises(InputError, match="time step"):
        simulate(DAMPERS["linear"], "lowering", dt=0.1)
    with pytest.raises(InputError, match="pantograph parameter"):
        lowering_metrics(DAMPERS["linear"], {"vent_time_konstant": 1.0})


def test_a_run_flagged_unconverged_is_repeated_at_half_the_step(monkeypatch):
    # the fixed-point check flags design 0 at 1 ms (as the single-pressure damper's force jump at
    # v = 0 made it chatter in j6h36_sobol_lowering): lowering_metrics runs it again at 0.5 ms and
    # keeps every other design's 1 ms figures
    from workbench.pantograph import raise_lower

    real = raise_lower.simulate
    calls = []

    def flagging(designs, mode, params=None, **options):
        res = real(designs, mode, params, **options)
        calls.append((len(designs), options.get("dt", raise_lower.DEFAULT_DT)))
        if options.get("dt", raise_lower.DEFAULT_DT) >= 1e-3:
            res.metrics.loc[0, "converged"] = False
        return res

    monkeypatch.setattr(raise_lower, "simulate", flagging)
    batch = make_batch(reference_design(), {"d0": [0.5e-3, 0.6e-3, 0.7e-3]})
    opts = {"exhaust": "quick_exhaust", "t_end": 4.0}
    m = lowering_metrics(batch, **opts)
    assert calls == [(3, 1e-3), (1, 0.5e-3)]
    assert m["converged"].all() and list(m["dt_s"]) == [0.5e-3, 1e-3, 1e-3]
    once = real(batch, "lowering", **opts).metrics
    fine = real(batch[[0]], "lowering", dt=0.5e-3, **opts).metrics
    cols = ["lowering_time_s", "touchdown_velocity_m_s", "clear_time_s"]
    np.testing.assert_array_equal(m.loc[1:, cols].to_numpy(float), once.loc[1:, cols].to_numpy(float))
    np.testing.assert_array_equal(m.loc[0, cols].to_numpy(float), fine.loc[0, cols].to_numpy(float))
    # a finer step, not another answer: the two steps agree to a fraction of a step
    assert abs(fine.loc[0, "lowering_time_s"] - once.loc[0, "lowering_time_s"]) < 1e-3

"""The lanes kernel (the default engine) against the per-design kernel and the Python stepper.

The lanes kernel does the per-design kernel's arithmetic with vmath's polynomial exp, log, sin and cos
and the throttle's slope in place of the math library's: its figures agree with it to round-off
(1e-9 relative here; measured <= 2e-11, and 1e-10 on the overshoot, a difference of two near-equal
numbers), every design takes the same number of passes and stops at the same step, and with the
stepper every figure is within the 0.5 % that tests/pantograph/test_compiled_engine.py holds.
"""

import numba
import numpy as np
import pytest

from workbench.damper import linear_damper, make_batch, reference_design, vmath
from workbench.errors import InputError
from workbench.pantograph import energy_balance, simulate
from workbench.pantograph.raise_lower import ENGINES

ROUND_OFF = 1e-9
STEPPER_RTOL = 5e-3
STEPPER_ATOL = {"rebound_time_s": 1.0e-3, "overshoot_percent": 0.05, "touchdown_to_peak_speed": 1.0e-3}
# 11 designs: a full group of 8 lanes and a partial one of 3
D0 = np.linspace(0.5e-3, 0.7e-3, 11)
DESIGNS = make_batch(reference_design(), {"d0": D0})
CASES = [("lowering", {"exhaust": "quick_exhaust", "t_end": 4.0}), ("lowering", {"t_end": 6.0}),
         ("raising", {"t_end": 12.0})]


def _assert_round_off(a, b):
    """Every figure of run ``a`` equals run ``b``'s to round-off; flags and ends exactly."""
    assert list(a.metrics.columns) == list(b.metrics.columns)
    for col in a.metrics.columns:
        x, y = a.metrics[col].to_numpy(), b.metrics[col].to_numpy()
        if x.dtype == bool or col == "end_time_s":
            np.testing.assert_array_equal(x, y, err_msg=col)
        else:
            np.testing.assert_array_equal(np.isnan(x), np.isnan(y), err_msg=col)
            np.testing.assert_allclose(x, y, rtol=ROUND_OFF, atol=1e-12, err_msg=col)
    assert a.passes_per_step == b.passes_per_step


@pytest.fixture(scope="module", params=CASES, ids=["quick_exhaust", "lowering_throttle", "raising"])
def runs(request):
    mode, options = request.param
    return tuple(simulate(DESIGNS, mode, engine=e, **options) for e in ("compiled", "per_design"))


def test_the_lanes_kernel_is_the_default_and_the_per_design_one_selectable():
    assert ENGINES[0] == "compiled" and "per_design" in ENGINES
    with pytest.raises(InputError, match="per_design"):
        simulate(DESIGNS[:1], "lowering", engine="lanes")


def test_lanes_agree_with_the_per_design_kernel_to_round_off(runs):
    lanes, per_design = runs
    assert lanes.converged.all()
    _assert_round_off(lanes, per_design)


def test_energy_residual_no_larger_than_the_per_design_kernels(runs):
    e_lanes, e_ref = (energy_balance(r) for r in runs)
    lost = np.abs(e_ref["potential_lost"])
    # no larger, up to the round-off of summing the work terms (1e-9 of the energy at stake)
    assert np.all(np.abs(e_lanes["residual"]) <= np.abs(e_ref["residual"]) + 1e-9 * lost)
    assert np.all(np.abs(e_lanes["contact_residual"]) <= np.abs(e_ref["contact_residual"]) + 1e-9 * lost)


def test_a_design_gives_the_same_figures_in_any_lane():
    # design 9 is lane 1 of the partial second group of the batch; alone it is lane 0 with seven frozen
    # lanes beside it: the same instructions, the same result to the last bit
    batch = simulate(DESIGNS, "lowering", exhaust="quick_exhaust", t_end=4.0)
    alone = simulate(DESIGNS[9], "lowering", exhaust="quick_exhaust", t_end=4.0)
    for col in alone.metrics.columns:
        np.testing.assert_array_equal(alone.metrics[col].to_numpy(), batch.metrics[col].to_numpy()[9:10], col)


def test_a_partial_group_within_half_a_percent_of_the_stepper():
    # the 3 designs of the partial group (and one of the full group), lowering by the quick exhaust
    pick = [0, 8, 9, 10]
    lanes = simulate(DESIGNS[pick], "lowering", exhaust="quick_exhaust", t_end=4.0)
    ref = simulate(DESIGNS[pick], "lowering", exhaust="quick_exhaust", t_end=4.0, engine="python")
    assert lanes.converged.all() and ref.converged.all()
    for col in lanes.metrics.columns:
        a, b = lanes.metrics[col].to_numpy(), ref.metrics[col].to_numpy()
        if col == "end_time_s":
            assert np.all(a <= b + 1e-12)
        elif a.dtype == bool:
            np.testing.assert_array_equal(a, b, err_msg=col)
        else:
            np.testing.assert_allclose(a, b, rtol=STEPPER_RTOL, atol=STEPPER_ATOL.get(col, 1e-12), err_msg=col)
    lost = np.abs(energy_balance(ref)["potential_lost"])
    assert np.all(np.abs(energy_balance(lanes)["residual"]) <= 2.0 * np.abs(energy_balance(ref)["residual"])
                  + 1e-9 * lost)


def test_linear_dampers_in_lanes_agree_with_the_per_design_kernel():
    dampers = linear_damper(np.linspace(40e3, 200e3, 10))
    for mode, options in (("lowering", {"exhaust": "quick_exhaust", "t_end": 3.0}), ("raising", {"t_end": 10.0})):
        lanes, per_design = (simulate(dampers, mode, engine=e, **options) for e in ("compiled", "per_design"))
        assert lanes.converged.all()
        _assert_round_off(lanes, per_design)


def test_a_failing_design_is_flagged_and_its_lane_neighbours_unharmed():
    # a linear damper so stiff that the step's fixed-point passes cannot contract (dt C / M >> 1):
    # that design is flagged, with finite energy sums (its lane frozen at its own end), and the
    # designs beside it in its group give the figures they give alone
    dampers = linear_damper(np.array([60e3, 5e8, 172e3]))
    runs = [simulate(dampers, "lowering", exhaust="quick_exhaust", t_end=3.0, engine=e)
            for e in ("compiled", "per_design")]
    for r in runs:
        np.testing.assert_array_equal(r.converged, [True, False, True])
        assert all(np.isfinite(v[1]) for v in r.energy.values())
    lanes, per_design = runs
    np.testing.assert_array_equal(lanes.metrics.end_time_s, per_design.metrics.end_time_s)
    good = simulate(dampers[[0, 2]], "lowering", exhaust="quick_exhaust", t_end=3.0)
    for col in good.metrics.columns:
        np.testing.assert_array_equal(good.metrics[col].to_numpy(), lanes.metrics[col].to_numpy()[[0, 2]], col)


def test_recorded_histories_match_the_per_design_kernel():
    # recording with each design stopping at its own end: the same samples, NaN past each end
    opts = {"exhaust": "quick_exhaust", "t_end": 2.5, "record": True, "record_every": 5, "stop_early": True}
    pick = DESIGNS[[0, 5, 10]]
    lanes, per_design = (simulate(pick, "lowering", engine=e, **opts) for e in ("compiled", "per_design"))
    np.testing.assert_array_equal(lanes.t, per_design.t)
    assert set(lanes.history) == set(per_design.history)
    for k, h in lanes.history.items():
        ref = per_design.history[k]
        np.testing.assert_array_equal(np.isnan(h), np.isnan(ref), err_msg=k)
        # 1e-6 of each history's scale: the round-off grows where the head rests on the stiff buffers
        # ~0.4 s after touchdown (measured: az 2e-7 of its scale, vz 2e-8, the others <= 3e-9)
        scale = np.nanmax(np.abs(ref))
        np.testing.assert_allclose(h, ref, rtol=0, atol=1e-6 * scale, err_msg=k)
    end = lanes.metrics.end_time_s.to_numpy()
    assert np.ptp(end) > 0.01 and np.isnan(lanes.history["z"][np.argmin(end), -1])  # stopped before the last


@numba.njit(fastmath=vmath.FASTMATH)
def _sincos(x):
    s, c = np.empty_like(x), np.empty_like(x)
    for i in range(x.shape[0]):
        s[i], c[i] = vmath.sincos(x[i])
    return s, c


@pytest.mark.parametrize("span", [np.pi, 100.0, 1e5])
def test_vector_sincos_within_two_ulp(span):
    x = np.random.default_rng(3).uniform(-span, span, 1_000_000)
    s, c = _sincos(x)
    # within 2 ulp of the result, and 1.2e-16 absolute (measured: 1 ulp up to |x| = 100, 2 ulp to 1e5)
    for got, want in ((s, np.sin(x)), (c, np.cos(x))):
        err = np.abs(got - want)
        assert np.all(err <= 2.0 * np.spacing(np.abs(want)) + 1e-300)
        assert err.max() <= 1.2e-16

"""The compiled raising/lowering (the default engine) against the Python stepper it replaces.

Same model, same step: every figure within 0.5 % (or an absolute floor where it can be near zero),
the energy balance as tight, the histories alike, and the fixed-point check flagging the same runs.
"""

import numpy as np
import pytest

from workbench.damper import linear_damper, make_batch, reference_design
from workbench.errors import InputError
from workbench.pantograph import energy_balance, simulate

RTOL = 5e-3
# absolute floors [column unit] for figures that can be zero or near it: a step (1 ms) of time off the
# wire; 0.05 percentage points of overshoot; 1e-3 of the touchdown-to-peak-speed ratio
ATOL = {"rebound_time_s": 1.0e-3, "overshoot_percent": 0.05, "touchdown_to_peak_speed": 1.0e-3}
DESIGNS = make_batch(reference_design(), {"d0": np.array([0.5e-3, 0.6e-3, 0.7e-3])})
CASES = [("lowering", {"exhaust": "quick_exhaust", "t_end": 4.0}), ("lowering", {"t_end": 6.0}),
         ("raising", {"t_end": 12.0})]


def _runs(designs, mode, options):
    return (simulate(designs, mode, engine="compiled", **options),
            simulate(designs, mode, engine="python", **options))


@pytest.fixture(scope="module", params=CASES, ids=["quick_exhaust", "lowering_throttle", "raising"])
def runs(request):
    mode, options = request.param
    return _runs(DESIGNS, mode, options)


def _assert_same_figures(fast, ref):
    assert list(fast.metrics.columns) == list(ref.metrics.columns)
    for col in fast.metrics.columns:
        a, b = fast.metrics[col].to_numpy(), ref.metrics[col].to_numpy()
        if col == "end_time_s":  # each design stops when its own figures are final: never later
            assert np.all(a <= b + 1e-12)
        elif a.dtype == bool:
            np.testing.assert_array_equal(a, b, err_msg=col)
        else:
            assert np.all(np.isfinite(a) == np.isfinite(b)), col
            np.testing.assert_allclose(a, b, rtol=RTOL, atol=ATOL.get(col, 1e-12), err_msg=col)


def test_every_figure_agrees_with_the_python_stepper(runs):
    fast, ref = runs
    assert fast.converged.all() and ref.converged.all()
    _assert_same_figures(fast, ref)


def test_energy_balance_as_tight_as_the_python_stepper(runs):
    fast, ref = runs
    e_fast, e_ref = energy_balance(fast), energy_balance(ref)
    lost = np.abs(e_ref["potential_lost"])
    # the residual is the fixed-point iteration's (1e-4 of each step's change, contracted):
    # per design within twice the stepper's, and 1e-6 of the energy at stake
    assert np.all(np.abs(e_fast["residual"]) <= 2.0 * np.abs(e_ref["residual"]) + 1e-9 * lost)
    assert np.all(np.abs(e_fast["residual"]) <= 1e-6 * lost)
    assert np.all(np.abs(e_fast["contact_residual"]) <= 1e-6 * lost)


def test_linear_dampers_agree_with_the_python_stepper():
    dampers = linear_damper(np.array([60e3, 172e3]))
    for mode, options in (("lowering", {"exhaust": "quick_exhaust", "t_end": 3.0}), ("raising", {"t_end": 10.0})):
        _assert_same_figures(*_runs(dampers, mode, options))


def test_recorded_histories_agree():
    fast, ref = _runs(DESIGNS[1], "lowering", {"exhaust": "quick_exhaust", "t_end": 1.5, "record": True})
    np.testing.assert_array_equal(fast.t, ref.t)
    assert set(fast.history) == set(ref.history)
    for k in ("z", "contact_force", "damper_x", "bellows"):
        scale = np.abs(ref.history[k]).max()
        np.testing.assert_allclose(fast.history[k], ref.history[k], rtol=0, atol=1e-3 * scale, err_msg=k)


def test_one_pass_per_step_is_flagged_by_both_engines():
    # a single fixed-point pass cannot meet the step's tolerance once the frame moves: both engines
    # must flag the run (the check can fail), and with the default passes neither does
    fast, ref = _runs(DESIGNS[:1], "lowering", {"exhaust": "quick_exhaust", "t_end": 1.0, "iterations": 1})
    assert not fast.converged[0] and not ref.converged[0]
    assert fast.passes_per_step == pytest.approx(1.0)


def test_each_design_stops_when_its_own_figures_are_final():
    fast = simulate(DESIGNS, "lowering", exhaust="quick_exhaust", t_end=4.0)
    end = fast.metrics.end_time_s.to_numpy()
    # touchdown + TOUCHDOWN_HOLD (0.5 s), to the step
    np.testing.assert_allclose(end, fast.metrics.lowering_time_s + 0.5, atol=1.5e-3)
    assert np.ptp(end) > 0.01  # d0 sets the lowering time: the designs stop at different times


def test_unknown_engine_is_refused():
    with pytest.raises(InputError, match="engine"):
        simulate(DESIGNS[:1], "lowering", engine="fortran")

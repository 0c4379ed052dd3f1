"""The damper as a stateful lower-frame element on the finite-element catenary."""

import numpy as np
import pytest

from workbench.damper import reference_design
from workbench.damper.coupled import DamperStepper
from workbench.pantograph.operation import _FEDamper, simulate_operation


def test_calls_within_a_step_do_not_change_the_state_and_end_step_advances_it():
    stepper = DamperStepper(reference_design(), dynamic=True)
    fe = _FEDamper(stepper, np.array([1e-3]), lever=0.02, dt=1e-3)
    a = fe(np.array([-0.5]))  # frame moving down: damper extends
    b = fe(np.array([-0.5]))
    assert a == b and stepper.pressure[0] == 0.0 and fe.x[0] == 1e-3
    fe.end_step(np.array([-0.5]))
    # trapezoid from rest: x += dt/2 (0 + r 0.5)
    assert fe.x[0] == pytest.approx(1e-3 + 0.5e-3 * 0.02 * 0.5, rel=1e-12)
    assert stepper.pressure[0] > 0.0  # the extension chamber took pressure
    # the force on the lower frame opposes its motion (interface: F = c v for a linear damper)
    assert a[0] < 0.0


@pytest.mark.slow
def test_fe_operation_with_the_dynamic_damper():
    ref = reference_design()
    dyn = simulate_operation(ref, speed_kmh=250, catenary={"model": "finite_element"}, record=False)
    qs = simulate_operation(ref, speed_kmh=250, catenary={"model": "finite_element"}, dynamic=False, record=False)
    fd, fq = dyn.figures.iloc[0], qs.figures.iloc[0]
    assert bool(fd.converged) and bool(fq.converged)
    assert np.isfinite([fd.mean_N, fd.std_N]).all()
    # the mean contact force is set by the uplift, not by the damper's compressibility
    assert fd.mean_N == pytest.approx(fq.mean_N, rel=0.05)
    # the damper's stroke starts at the working point and stays within a few mm of it
    assert dyn.damper_x.shape == dyn.contact_force.shape
    assert dyn.damper_x[0, 0] == pytest.approx(dyn.working_point.damper_x, abs=1e-12)
    assert np.ptp(dyn.damper_x[0, dyn.window]) < 5e-3

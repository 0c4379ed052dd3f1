"""The compiled passage stepper against the numpy reference stepper (engine="python").

Same equations, same iterations; only the summation order of the banded products and solves
differs, so every record agrees to round-off amplified by the step count: contact force within
1e-7 N, displacements within 1e-10 m, and the slack-dropper counts exactly.
"""

from __future__ import annotations

import numpy as np
import pytest

from workbench.catenary import Catenary, LumpedPantograph, reference_pantograph, simulate_passage
from workbench.errors import InputError

#: Agreement of the two engines (round-off over a few thousand steps; the forces are ~100 N).
FORCE_ATOL_N = 1e-7
DISPLACEMENT_ATOL_M = 1e-10


@pytest.fixture(scope="module")
def short_line():
    return Catenary.from_parameters("en50318", element_size_m=0.25, n_spans=4)


def _assert_same(a, b):
    np.testing.assert_allclose(a.contact_force_N, b.contact_force_N, rtol=0, atol=FORCE_ATOL_N)
    np.testing.assert_allclose(a.contact_force_filtered_N, b.contact_force_filtered_N, rtol=0, atol=FORCE_ATOL_N)
    for name in ("pantograph_displacement_m", "contact_wire_uplift_m", "support_uplift_m"):
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=0, atol=DISPLACEMENT_ATOL_M, err_msg=name)
    np.testing.assert_array_equal(a.slack_droppers, b.slack_droppers)


def test_compiled_engine_equals_the_python_stepper_with_slack_droppers_and_contact_loss(short_line):
    # a batch: the reference pantograph and one that loses contact (10 N uplift) at 300 km/h
    batch = LumpedPantograph.stack([reference_pantograph("en50318", 300.0, name="ref"),
                                    reference_pantograph("en50318", 300.0, uplift_force_N=10.0, name="light")])
    compiled = simulate_passage(short_line, batch, 300.0, engine="compiled")
    python = simulate_passage(short_line, batch, 300.0, engine="python")
    assert compiled.slack_droppers.max() > 0  # the active set is exercised
    assert (compiled.contact_force_N[:, 1] == 0.0).any()  # and the loss of contact
    _assert_same(compiled, python)


def test_compiled_engine_equals_the_python_stepper_with_a_damper_callable(short_line):
    one_way = LumpedPantograph.chain([7.2, 15.0], [4200.0, 50.0], [10.0, 0.0], 120.0,
                                     lower_frame_damping_force=lambda v: 90.0 * np.minimum(v, 0.0))
    compiled = simulate_passage(short_line, one_way, 250.0, end_m=150.0, engine="compiled")
    python = simulate_passage(short_line, one_way, 250.0, end_m=150.0, engine="python")
    _assert_same(compiled, python)


def test_unknown_engine_is_refused(short_line):
    with pytest.raises(InputError, match="engine"):
        simulate_passage(short_line, reference_pantograph("en50318", 250.0), 250.0, end_m=10.0, engine="fortran")

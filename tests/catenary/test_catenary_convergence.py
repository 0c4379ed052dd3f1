"""Mesh and time-step convergence of the EN 50318 run at 300 km/h (the harder speed).

The workbench states element size 0.25 m and time step 1 ms; halving either changes the standard
deviation of the filtered contact force over the central spans by less than 2 % (the convergence
criterion); it actually changes it by well under 1 % (0.03 % and 0.4 %).
"""

from __future__ import annotations

import pytest

from workbench.catenary import Catenary, contact_statistics, reference_pantograph, simulate_passage


@pytest.mark.slow
def test_halving_element_size_and_time_step_changes_std_by_less_than_2_percent(en50318, en50318_run_300,
                                                                               stated_numerics):
    h, dt = stated_numerics
    assert en50318_run_300.element_size_m == h and en50318_run_300.time_step_s == dt
    panto = reference_pantograph("en50318", 300.0)
    base = contact_statistics(en50318_run_300).iloc[0]
    fine_mesh = Catenary.from_parameters("en50318", element_size_m=h / 2)
    half_h = contact_statistics(simulate_passage(fine_mesh, panto, 300.0, time_step_s=dt)).iloc[0]
    half_dt = contact_statistics(simulate_passage(en50318, panto, 300.0, time_step_s=dt / 2)).iloc[0]
    for other in (half_h, half_dt):
        assert abs(other["std_N"] / base["std_N"] - 1) < 0.02
        assert abs(other["mean_N"] / base["mean_N"] - 1) < 0.005
        assert abs(other["max_support_uplift_mm"] / base["max_support_uplift_mm"] - 1) < 0.02

"""Design space: points -> batches, grids and rounding, geometric constraints, change lists."""

import numpy as np
import pytest

from workbench.damper import reference_design
from workbench.errors import InputError
from workbench.optimization import DesignSpace, Values, Variable, ligament_widths, stroke_clearances
from workbench.optimization.proposals import change_list, pareto_mask

DRILL = Values(low=0.5e-3, high=1.6e-3, step=0.05e-3)
STOCK = Values(choices=(1.0e-4, 1.5e-4, 2.0e-4, 2.5e-4, 3.0e-4, 4.0e-4, 5.0e-4))


def free_space():
    return DesignSpace(reference_design(), [
        Variable("d0", Values(low=0.4e-3, high=1.0e-3, step=0.05e-3)),
        Variable("inlet_count", Values(low=3, high=8, integer=True)),
        Variable("inlet_first", Values(low=-2e-3, high=14e-3, step=1e-4)),
        Variable("inlet_gap", Values(low=0.5e-3, high=5e-3, step=1e-4), each=True),
        Variable("inlet_diameter", DRILL, each=True),
        Variable("shim_count", Values(low=2, high=6, integer=True)),
        Variable("shim_thickness", STOCK, each=True),
    ])


def test_values_grid_and_rounding():
    # 0.05 mm drills: rounding snaps to the grid and clips into the range (exact to 1e-12 m)
    assert DRILL.round(0.6234e-3) == pytest.approx(0.60e-3, abs=1e-12)
    assert DRILL.round(3e-3) == pytest.approx(1.6e-3, abs=1e-12)
    assert len(DRILL.grid()) == 23
    assert STOCK.round(0.44e-3) == 0.4e-3
    with pytest.raises(InputError, match="low <= high"):
        Values(low=2.0, high=1.0)


def test_points_become_one_batch_with_varying_hole_and_shim_counts():
    space = free_space()
    pts = space.random_points(20, seed=3)
    conditions = [{}, {"T": 20.0}, {"T": 70.0}]
    batch = space.batch(pts, conditions)
    assert len(batch) == 60
    # point-major: design 3*i + j is point i under condition j
    assert np.allclose(batch.params["T"][:3], [45.0, 20.0, 70.0])
    for i, p in enumerate(pts):
        assert batch.n_inlets[3 * i] == int(p["inlet_count"])
        assert batch.n_shims[3 * i] == int(p["shim_count"])
        assert batch.params["d0"][3 * i + 2] == pytest.approx(p["d0"])
        pos, dia = space.holes(p)
        assert np.allclose(np.sort(batch.inlet_positions[3 * i][np.isfinite(batch.inlet_positions[3 * i])]),
                           np.clip(pos, -0.025, 0.025))
    # the free layout: x_k = first + sum of gaps
    p = dict(pts[0], inlet_count=3.0, inlet_first=1e-3, inlet_gap_1=2e-3, inlet_gap_2=3e-3)
    assert np.allclose(space.holes(p)[0], [1e-3, 3e-3, 6e-3])


def test_unknown_and_conflicting_variables_are_refused():
    with pytest.raises(InputError, match="did you mean 'd0'"):
        DesignSpace(reference_design(), [Variable("d00", DRILL)])
    with pytest.raises(InputError, match="free"):
        DesignSpace(reference_design(), [Variable("inlet_first", DRILL), Variable("inlet_gap", DRILL),
                                         Variable("s1", DRILL)])
    with pytest.raises(InputError, match="twice"):
        DesignSpace(reference_design(), [Variable("d1", DRILL), Variable("inlet_diameter", DRILL)])


def test_pattern_layout_reproduces_the_reference_positions():
    ref = reference_design()
    space = DesignSpace(ref, [Variable("s1", Values(low=0.015, high=0.025, step=1e-4)),
                              Variable("ds1", Values(low=1e-3, high=3e-3, step=1e-4)),
                              Variable("ds2", Values(low=2e-3, high=5e-3, step=1e-4))])
    d = space.design({"s1": 0.021, "ds1": 1.4e-3, "ds2": 3.2e-3})
    assert np.allclose(d.inlet_positions[0], ref.inlet_positions[0])


def test_ligament_and_stroke_clearance():
    # two rows: holes 0, 2, 4 in one row and 1, 3 in the other; walls = spacing - (d_j + d_k)/2
    pos = np.array([[0.0, 1.4e-3, 3.2e-3, 4.6e-3, 6.4e-3]])
    dia = np.full_like(pos, 1.1e-3)
    assert ligament_widths(pos, dia, rows=1)[0] == pytest.approx(1.4e-3 - 1.1e-3)
    assert ligament_widths(pos, dia, rows=2)[0] == pytest.approx(3.2e-3 - 1.1e-3)
    ref = reference_design()
    assert ligament_widths(ref.inlet_positions, ref.inlet_diameters, rows=2)[0] == pytest.approx(2.1e-3)
    assert stroke_clearances(np.array([[0.0245]]), np.array([[1e-3]]), [0.05])[0] == pytest.approx(0.0e-3, abs=1e-12)
    assert stroke_clearances(np.array([[0.0250]]), np.array([[1e-3]]), [0.05])[0] == pytest.approx(-0.5e-3)


def test_change_list_reads_like_a_drawing_change():
    space = free_space()
    ref = reference_design()
    p = {k: v.lowest for k, v in space.parameters().items()}
    p.update(d0=0.65e-3, inlet_count=6.0, inlet_first=6.1e-3, shim_count=4.0)
    p.update({f"shim_thickness_{k}": 0.4e-3 for k in range(6)})
    p.update({f"inlet_diameter_{k}": 1.1e-3 for k in range(8)})
    text = change_list(ref, space.design(p))
    assert "d0 0.60 → 0.65 mm" in text
    assert "first inlet hole 2.1 mm later (4.0 → 6.1 mm)" in text
    assert "shims 5 × 0.50 → 4 × 0.40 mm" in text


def test_pareto_mask():
    v = np.array([[0.0, 2.0], [1.0, 1.0], [1.0, 2.0], [np.nan, 0.0]])
    assert pareto_mask(v, ["minimize", "minimize"]).tolist() == [True, True, False, False]
    assert pareto_mask(v, ["minimize", "maximize"]).tolist() == [True, False, False, False]  # (0, 2) dominates (1, 2)


def test_manufactured_copies_carry_one_deviation_per_hole_and_the_same_under_every_condition():
    from workbench.optimization import ToleranceSet, expand_conditions
    from workbench.sensitivity.distributions import Uniform

    base = reference_design()
    tol = ToleranceSet({"inlet_diameter": Uniform(-3e-5, 3e-5), "inlet_position": Uniform(-5e-5, 5e-5)})
    M = 16
    drawn = expand_conditions(base, [{"T": 45.0}, {"T": 20.0}])          # one drawing, two conditions
    copies = tol.manufacture(drawn, M, seed=7)
    assert len(copies) == 2 * M
    dev_d = copies.inlet_diameters - base.inlet_diameters
    dev_p = copies.inlet_positions - base.inlet_positions
    assert np.abs(dev_d).max() <= 3e-5 and np.abs(dev_p).max() <= 5e-5
    assert np.abs(dev_d).max() > 2e-5                       # the band is filled, not collapsed to 0
    assert np.ptp(dev_d[0]) > 0                             # each hole its own deviation
    assert np.array_equal(dev_d[:M], dev_d[M:])             # copy s is the same damper under both conditions
    assert np.array_equal(copies.params["T"][:M], np.full(M, 45.0))
    assert np.array_equal(copies.params["T"][M:], np.full(M, 20.0))
    # a scrambled Sobol' sample of a uniform deviation: mean close to 0 (within 5 % of the half-width)
    assert abs(dev_d.mean()) < 0.05 * 3e-5


def test_yield_interval_is_wilson():
    from workbench.optimization import yield_estimate
    from workbench.sensitivity.methods import wilson_interval

    passed = np.zeros((2, 64), bool)
    passed[0, :48] = True
    y, lo, hi = yield_estimate(passed)
    assert y[0] == 0.75 and (lo[0], hi[0]) == wilson_interval(48, 64)
    assert (y[1], lo[1]) == (0.0, 0.0) and 0.0 < hi[1] < 0.1


def test_points_that_differ_only_in_unused_variables_are_one_drawing():
    # the proposals are distinct drawings: a gap after the last hole, the diameter of a hole beyond
    # the count or the thickness of a shim beyond the stack do not make another damper
    from workbench.optimization.proposals import drawing_key

    space = free_space()
    pt = space.round(space.random_points(1, seed=11)[0])
    pt.update(inlet_count=3.0, shim_count=2.0)
    other = dict(pt, inlet_gap_5=pt["inlet_gap_5"] + 1e-3 if pt["inlet_gap_5"] < 4e-3 else 0.5e-3,
                 inlet_diameter_6=1.5e-3 if pt["inlet_diameter_6"] != 1.5e-3 else 0.5e-3,
                 shim_thickness_4=5e-4 if pt["shim_thickness_4"] != 5e-4 else 1e-4)
    assert other != pt and drawing_key(space.design(other)) == drawing_key(space.design(pt))
    used = dict(pt, inlet_diameter_2=1.5e-3 if pt["inlet_diameter_2"] != 1.5e-3 else 0.5e-3)
    assert drawing_key(space.design(used)) != drawing_key(space.design(pt))
    thinner = dict(pt, shim_thickness_1=5e-4 if pt["shim_thickness_1"] != 5e-4 else 1e-4)
    assert drawing_key(space.design(thinner)) != drawing_key(space.design(pt))


def test_the_yield_constraint_ranks_drawings_no_copy_of_which_passes_by_their_distance_to_the_envelope():
    from workbench.optimization.objectives import yield_shortfall

    y = np.array([0.0, 0.0, 0.5, 0.95, 1.0])
    v = np.array([3000.0, 10.0, 50.0, 0.0, np.inf])
    c = yield_shortfall(y, 0.95, v)
    assert c[1] < c[0]                          # both without a passing copy: the nearer ranks better
    assert (c[:3] > 0).all() and (c[3:] <= 0).all()  # feasibility is the yield's alone
    np.testing.assert_allclose(c[3:], (0.95 - y[3:]) / 0.95)
    np.testing.assert_allclose(yield_shortfall(y, 0.95), (0.95 - y) / 0.95)

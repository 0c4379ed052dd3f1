"""The vector (lanes) single-pressure kernels, dynamic and quasi-static, against the scalar kernels they
are checked by (workbench/damper/lanes_single.py)."""

import numpy as np
import pytest

from workbench.damper import lanes_single, make_batch, metrics, reference_design, simulate, solvers
from workbench.excitation import sinusoid

MODELS = ("dynamic_single_pressure", "quasi_static")


def _designs(n):
    """A spread over what the single-pressure laws see: air, bulk modulus, temperature, orifice sizes,
    discharge coefficients, friction."""
    rng = np.random.default_rng(11)
    return make_batch(reference_design(), {
        "d0": rng.uniform(0.45e-3, 0.75e-3, n), "d1": rng.uniform(1.5e-3, 2.5e-3, n), "T": rng.uniform(10, 80, n),
        "eps0": rng.uniform(1e-4, 5e-3, n), "beta_e0": rng.uniform(0.5e9, 5e9, n), "Cd1": rng.uniform(0.6, 0.8, n),
        "Cd2": rng.uniform(0.6, 0.8, n), "f_c": rng.uniform(0, 300, n)})


def _relative(got, ref):
    return float((np.abs(got - ref) / np.abs(ref).max(axis=1, keepdims=True)).max())


# quasi-static at 0.3 m/s: the reference design and half of these have no root at the end of stroke (the
# flag is the same in both kernels); 0.2 m/s keeps most of them
@pytest.mark.parametrize(("solver", "velocity"), [("dynamic_single_pressure", 0.1), ("dynamic_single_pressure", 0.3),
                                                  ("quasi_static", 0.1), ("quasi_static", 0.2)])
def test_lanes_kernels_agree_with_the_scalar_kernels(solver, velocity):
    # 21 designs: two full groups of 8 lanes and a partial one
    b = _designs(21)
    ex = sinusoid(amplitude=24.619e-3, velocity_amplitude=velocity, cycles=2, samples_per_cycle=1000)
    a = simulate(b, ex, solver, kernel="scalar")
    v = simulate(b, ex, solver)  # the default: lanes
    np.testing.assert_array_equal(v.converged, a.converged)
    ok = a.converged
    assert ok.sum() >= 14  # the comparison is not vacuous
    assert _relative(v.force[ok], a.force[ok]) <= 1e-9
    assert _relative(v.pressure[ok], a.pressure[ok]) <= 1e-9
    for name in ("peak_extension_force", "peak_compression_force", "energy_per_cycle", "compression_plateau"):
        got, ref = metrics.evaluate(v, [name])[name][ok], metrics.evaluate(a, [name])[name][ok]
        assert np.abs(got / ref - 1).max() <= 1e-9, name
    for i in np.flatnonzero(ok)[:3]:  # the Fig. 8 sections' force levels
        got, ref = metrics.section_table(v, i), metrics.section_table(a, i)
        cols = ["force_min_N", "force_max_N", "force_mean_N"]
        assert np.abs(got[cols].to_numpy() - ref[cols].to_numpy()).max() <= 1e-9 * np.abs(a.force[i]).max()
    # the same Newton path where the lockstep takes it: evaluations within 1 % of the scalar kernel's
    assert abs(v.newton_iterations_total[ok].sum() / a.newton_iterations_total[ok].sum() - 1) < 0.01


def test_a_lane_that_leaves_the_lockstep_is_solved_by_the_scalar_solver():
    # a coarse sampling (100 samples per cycle): the guess is poor where the holes are covered and some
    # steps take more evaluations than the lockstep does; the scalar solver solves those lanes again
    # from their guess (its evaluations come on top of the lockstep's), the others do not wait
    b = _designs(8)
    ex = sinusoid(amplitude=24.619e-3, velocity_amplitude=0.2, cycles=2, samples_per_cycle=100)
    a = simulate(b, ex, "dynamic_single_pressure", kernel="scalar")
    v = simulate(b, ex, "dynamic_single_pressure")
    assert v.converged.all() and a.converged.all()
    long = a.newton_iterations > lanes_single._LOCKSTEP_ITER
    assert 0 < long.sum() < len(b)
    np.testing.assert_array_equal(v.newton_iterations[long], a.newton_iterations[long] + lanes_single._LOCKSTEP_ITER)
    np.testing.assert_array_equal(v.newton_iterations[~long], a.newton_iterations[~long])
    assert _relative(v.force, a.force) <= 1e-9


@pytest.mark.parametrize("solver", MODELS)
def test_a_design_gets_the_same_bits_in_any_lane(solver):
    # each lane's arithmetic does not depend on the others': a design's history is the same to the
    # last bit whatever its place in the batch (and so whatever the chunk size)
    b = _designs(13)
    ex = sinusoid(amplitude=24.619e-3, velocity_amplitude=0.2, cycles=1, samples_per_cycle=500)
    perm = np.random.default_rng(0).permutation(13)
    whole = simulate(b, ex, solver)
    shuffled = simulate(b[perm], ex, solver, chunk_size=5)
    np.testing.assert_array_equal(shuffled.force, whole.force[perm])
    np.testing.assert_array_equal(shuffled.newton_iterations, whole.newton_iterations[perm])


def test_initial_pressure_and_stored_part_agree_with_the_scalar_kernel():
    b = _designs(9)
    ex = sinusoid(amplitude=24.619e-3, velocity_amplitude=0.2, cycles=2, samples_per_cycle=400)
    fsign = np.tanh(ex.v / 1e-3)
    p0 = np.linspace(0.0, 2e6, 9)
    kw = dict(dynamic=True, p_initial=p0, store_from=350)
    a = solvers.history(ex.t, ex.x, ex.v, fsign, b, kernel="scalar", **kw)
    v = solvers.history(ex.t, ex.x, ex.v, fsign, b, **kw)
    assert v["F"].shape == a["F"].shape == (9, ex.samples - 350) and v["converged"].all()
    assert _relative(v["F"], a["F"]) <= 1e-9
    # the same Newton path (a step the lockstep leaves costs its evaluations on top of the scalar's)
    assert (v["iterations_total"] >= a["iterations_total"]).all()
    assert (v["iterations_total"] <= 1.02 * a["iterations_total"]).all()

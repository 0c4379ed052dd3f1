"""The vector (lanes) two-chamber kernel against the scalar one it is checked by, and the polynomial
exp and log it is built on."""

import numba
import numpy as np
import pytest

from workbench.damper import make_batch, reference_design, simulate, vmath
from workbench.excitation import sinusoid


@numba.njit(fastmath=vmath.FASTMATH, error_model="numpy")
def _apply(x, which):
    out = np.empty_like(x)
    for i in range(x.shape[0]):
        out[i] = vmath.exp(x[i]) if which == 0 else (vmath.log(x[i]) if which == 1 else vmath.log1p(x[i]))
    return out


def _ulps(got, ref):
    return float(np.max(np.abs(got - ref) / np.spacing(np.abs(ref))))


def test_polynomial_exp_log_log1p_are_within_two_ulp_of_numpy():
    rng = np.random.default_rng(0)
    x = np.concatenate([rng.uniform(-700, 700, 100_000), rng.uniform(-1, 1, 100_000), [0.0, -708.0, 709.0]])
    assert _ulps(_apply(x, 0), np.exp(x)) <= 1.0
    y = np.concatenate([np.exp(rng.uniform(-700, 700, 100_000)), rng.uniform(0.5, 2.0, 100_000), [1.0, 2.0, 0.5]])
    assert _ulps(_apply(y, 1), np.log(y)) <= 2.0
    s = np.concatenate([10 ** rng.uniform(-18, 2, 100_000), -(10 ** rng.uniform(-18, -0.01, 100_000))])
    assert _ulps(_apply(s, 2), np.log1p(s)) <= 2.0


def _designs(n):
    """A spread over the laws' regimes: air, valves' cracking and gains, relief on and off, vapour
    pressure, bulk modulus, temperature, orifice sizes."""
    rng = np.random.default_rng(7)
    relief = np.where(rng.random(n) < 0.3, rng.uniform(1e6, 5e7, n), np.inf)
    return make_batch(reference_design(), {
        "d0": rng.uniform(0.45e-3, 0.75e-3, n), "d1": rng.uniform(1.5e-3, 2.5e-3, n), "T": rng.uniform(10, 80, n),
        "eps0": rng.uniform(1e-4, 5e-3, n), "check_crack": rng.uniform(0, 1e5, n),
        "check_gain": 10 ** rng.uniform(-10, -6, n), "foot_gain": 10 ** rng.uniform(-10, -6, n),
        "relief_pressure": relief, "vapour_pressure": rng.uniform(1e3, 3e4, n),
        "beta_e0": rng.uniform(0.5e9, 5e9, n), "f_c": rng.uniform(0, 300, n)})


@pytest.mark.parametrize("velocity", [0.1, 0.3])
def test_lanes_kernel_agrees_with_the_scalar_kernel(velocity):
    # 21 designs: two full groups of 8 lanes and a partial one
    b = _designs(21)
    ex = sinusoid(amplitude=24.619e-3, velocity_amplitude=velocity, cycles=2, samples_per_cycle=1000)
    a = simulate(b, ex, kernel="scalar")
    v = simulate(b, ex, kernel="lanes")
    peak = np.abs(a.force).max(axis=1, keepdims=True)
    assert (np.abs(v.force - a.force) / peak).max() <= 1e-9
    for got, ref in ((v.pressure, a.pressure), (v.pressure_extension, a.pressure_extension),
                     (v.pressure_compression, a.pressure_compression)):
        assert (np.abs(got - ref) / np.abs(ref).max(axis=1, keepdims=True)).max() <= 1e-9
    np.testing.assert_array_equal(v.converged, a.converged)
    np.testing.assert_array_equal(v.floor_samples, a.floor_samples)
    # the same Newton path where the lockstep takes it: evaluations within 5 % of the scalar kernel's
    assert abs(v.newton_iterations_total.sum() / a.newton_iterations_total.sum() - 1) < 0.05


def test_lanes_kernel_metrics_only_path_and_fallback_lane():
    # the extreme design of test_chambers' fallback test among ordinary ones: its lane leaves the
    # lockstep for the scalar solver (Newton with line search, Gauss-Seidel), the others do not wait
    ref = reference_design()
    extreme = {"d0": 4.8776e-4, "T": 37.52, "eps0": 1.8664e-5, "check_gain": 2.8357e-11, "foot_gain": 7.1143e-7,
               "check_crack": 93120.8, "foot_crack": 84255.9, "relief_pressure": 1.0827e6,
               "relief_gain": 3.9023e-10, "vapour_pressure": 123.93, "beta_e0": 5.5414e9, "f_c": 283.41,
               "d1": 1.95892e-3}
    n = 10
    base = {**{k: ref.params[k][0] for k in extreme if k != "d1"}, "d1": ref.inlet_diameters[0, 0]}
    b = make_batch(ref, {k: np.where(np.arange(n) == 3, val, base[k]) for k, val in extreme.items()})
    ex = sinusoid(amplitude=24.619e-3, velocity_amplitude=0.3, cycles=2, samples_per_cycle=1000)
    a = simulate(b, ex, kernel="scalar", keep_chambers=False, last_cycle_only=True)
    v = simulate(b, ex, kernel="lanes", keep_chambers=False, last_cycle_only=True)
    assert v.pressure_extension is None and v.force.shape == a.force.shape == (n, 1001)  # the last cycle
    assert v.converged.all() and np.isfinite(v.force).all()
    assert v.newton_iterations[3] > 60 and v.newton_iterations[np.arange(n) != 3].max() < 30  # design 3's fallback
    assert (np.abs(v.force - a.force) / np.abs(a.force).max(axis=1, keepdims=True)).max() <= 1e-9

"""The vectorised solvers against the physics: balances, limits, convergence, an independent
integrator, and the features of the paper's Fig. 8."""

import numpy as np
import pytest

from workbench.damper import linear_damper, make_batch, metrics, model, oil, reference_design, simulate
from workbench.damper.coupled import DamperStepper
from workbench.damper.reference_ivp import simulate_ivp
from workbench.errors import InputError
from workbench.excitation import sinusoid, velocity_sweep

NOMINAL = dict(amplitude=24.619e-3, frequency=0.64)  # the paper's Fig. 8 bench case (0.1 m/s)


@pytest.fixture(scope="module")
def ref():
    return reference_design()


@pytest.fixture(scope="module")
def nominal(ref):
    ex = sinusoid(**NOMINAL)
    return {s: simulate(ref, ex, s) for s in ("dynamic", "dynamic_single_pressure", "quasi_static")}


def test_shapes_and_flags(ref):
    batch = make_batch(ref, {"d0": np.linspace(0.5e-3, 0.7e-3, 5)})
    res = simulate(batch, sinusoid(**NOMINAL, samples_per_cycle=400))
    for name in ("t", "x", "v", "pressure", "force"):
        assert getattr(res, name).shape == (5, 401)
    assert res.converged.shape == (5,) and res.converged.all()
    # gauge pressures: the two-chamber model may dip below the reservoir's, never below the cavitation floor
    assert np.isfinite(res.pressure).all() and (res.pressure >= ref.vapour_pressure[0] - ref.P0[0]).all()


def test_quasi_static_solves_continuity_exactly(nominal):
    # A|v| = Q_work + Q_leak at every sample (Newton tolerance 1e-10 on sqrt(P))
    q = nominal["quasi_static"].flows
    out = q["d0"] + q["rod"] + q["valve"] + q["leak"]
    np.testing.assert_allclose(out, q["displaced"], rtol=1e-7, atol=1e-12)


def test_volume_balance_over_a_cycle(ref, nominal):
    # displaced volume = outflow + volume stored by compressibility (sum of V dS), to 0.1 %:
    # trapezoidal outflow against the solver's BDF2 storage differ at O(dt^2) (single pressure;
    # the two-chamber balance per chamber is in test_chambers.py)
    res = nominal["dynamic_single_pressure"]
    ex, q = res.excitation, res.flows
    out = q["d0"] + q["rod"] + q["valve"] + q["leak"]
    p = {k: float(v[0]) for k, v in ref.params.items()}
    S = oil.storage_integral(res.pressure[0] + p["P0"], p["eps0"], p["P0"], p["beta_e0"])
    V = model.pressurised_volume(ref, ex.x[None], ex.v[None])[0]
    stored = np.sum(V[1:] * np.diff(S))
    displaced = np.trapezoid(q["displaced"][0], ex.t)
    outflow = np.trapezoid(out[0], ex.t)
    assert abs(displaced - outflow - stored) < 1e-3 * displaced


def test_loop_area_equals_dissipated_energy(ref, nominal):
    # oint F dx = orifice + leak dissipation + friction + net compression work, to 0.1 % (single pressure)
    res = nominal["dynamic_single_pressure"]
    ex, q, P = res.excitation, res.flows, res.pressure[0]
    out = q["d0"] + q["rod"] + q["valve"] + q["leak"]
    friction = ref.f_c[0] * np.tanh(ex.v / 1e-3) * ex.v
    hydraulic = np.trapezoid(P * out[0] + friction, ex.t)
    storage_work = np.trapezoid(P * q["storage"][0], ex.t)
    loop = res.loop_area()[0]
    assert loop == pytest.approx(hydraulic + storage_work, rel=1e-3)
    assert abs(storage_work) < 0.02 * loop  # compressibility stores little over a cycle
    assert res.dissipated_energy()[0] == pytest.approx(loop, rel=1e-3)


@pytest.mark.parametrize("solver", ["dynamic", "quasi_static"])
def test_force_sign_follows_velocity(nominal, solver):
    res = nominal[solver]
    moving = np.abs(res.excitation.v) > 0.02 * res.excitation.velocity_amplitude
    assert np.all(np.sign(res.force[0, moving]) == np.sign(res.excitation.v[moving]))


def test_dynamic_tends_to_quasi_static_for_incompressible_oil(ref):
    # bulk modulus 1e14 Pa and no air: storage time constants ~1e-7 s, peaks within 0.1 %
    stiff = make_batch(ref, {"beta_e0": 1e14, "eps0": 0.0})
    ex = sinusoid(**NOMINAL)
    dyn, qs = simulate(stiff, ex, "dynamic"), simulate(stiff, ex, "quasi_static")
    assert dyn.force.max() == pytest.approx(qs.force.max(), rel=1e-3)
    # and with the real oil the lag is visible: the dynamic peak comes later than the quasi-static one
    real = simulate(ref, ex, "dynamic")
    assert metrics.cushion_peak_position(real)[0] > metrics.cushion_peak_position(qs)[0] + 1e-3


@pytest.mark.parametrize("shielding", ["step", "partial"])
def test_halving_the_time_step_changes_the_peak_by_less_than_half_a_percent(ref, shielding):
    d = ref.with_options(shielding=shielding)
    peaks = [simulate(d, sinusoid(**NOMINAL, samples_per_cycle=n)).force.max() for n in (2000, 4000)]
    assert abs(peaks[1] - peaks[0]) < 0.005 * peaks[1]


@pytest.mark.parametrize("shielding", ["step", "partial"])
def test_against_solve_ivp(ref, shielding):
    # independent per-design LSODA integration (rtol 1e-8) of the same ODE: peak within 1 %
    d = ref.with_options(shielding=shielding)
    ex = sinusoid(**NOMINAL)
    _, F_ivp, sol = simulate_ivp(d, ex)
    assert sol.success
    res = simulate(d, ex)
    assert res.force.max() == pytest.approx(F_ivp.max(), rel=0.01)
    # and the whole loop, not only its peak: within 2 % of the peak everywhere
    assert np.max(np.abs(model.force(d, ex.v, res.pressure) - F_ivp)) < 0.02 * F_ivp.max()


def test_results_do_not_depend_on_the_chunk_size(ref):
    batch = make_batch(ref, {"d0": np.linspace(0.5e-3, 0.7e-3, 23), "T": np.linspace(20, 70, 23)})
    ex = sinusoid(**NOMINAL, samples_per_cycle=500)
    a = simulate(batch, ex, chunk_size=5)
    b = simulate(batch, ex, chunk_size=64)
    np.testing.assert_array_equal(a.force, b.force)
    single = simulate(batch[7], ex)
    np.testing.assert_array_equal(single.force[0], a.force[7])


@pytest.mark.parametrize("solver", ["quasi_static", "dynamic"])
def test_fig8_features(ref, nominal, solver):
    res = nominal[solver]
    ex, F = res.excitation, res.force[0]
    ext = ex.v > 0
    x_mm = ex.x * 1e3
    peak = F[ext].max()
    # a-b: all holes open (x < 4.0 mm): low force, below 2 % of the peak
    ab = ext & (x_mm < 4.0)
    assert F[ab].max() < 0.02 * peak
    # b-c: the steep rise between the first (4.0 mm) and last (11.8 mm) hole covered
    before, after = F[ext & (x_mm < 4.0)].max(), F[ext & (x_mm > 11.8)].max()
    assert after > 30 * before
    if solver == "quasi_static":
        # each covered hole raises the force (step law): a jump up at every hole position
        for x_k in res.designs.inlet_positions[0] * 1e3:
            j = np.flatnonzero(ext & (x_mm >= x_k))[0]
            assert F[j] > 1.1 * F[j - 1]
        assert 11.8 <= metrics.cushion_peak_position(res)[0] * 1e3 < 12.5
    # c-d: decay to the end of stroke (v -> 0)
    assert metrics.end_of_stroke_force(res)[0] < 0.05 * peak
    # d-e-a: compression force low and bounded: below 2 % of the extension peak
    cmp = ex.v < 0
    assert (-F[cmp]).max() < 0.02 * peak
    assert 100 < metrics.compression_plateau(res)[0] < 1000


def test_literal_network_differs_by_a_few_percent(ref):
    ex = sinusoid(**NOMINAL)
    phys = simulate(ref, ex, "quasi_static")
    lit = simulate(ref.with_options(flow_network="literal"), ex, "quasi_static")
    rel = abs(lit.force.max() - phys.force.max()) / phys.force.max()
    assert 0 < rel < 0.1


def test_partial_coverage_removes_the_force_jumps(ref):
    ex = sinusoid(**NOMINAL, samples_per_cycle=4000)
    step = simulate(ref, ex, "quasi_static").force[0]
    partial = simulate(ref.with_options(shielding="partial"), ex, "quasi_static").force[0]
    assert np.abs(np.diff(partial)).max() < 0.5 * np.abs(np.diff(step)).max()


def test_velocity_sweep_gives_a_rising_force_velocity_characteristic(ref):
    exs = velocity_sweep(amplitude=NOMINAL["amplitude"], velocity_amplitudes=[0.02, 0.05, 0.1, 0.2],
                         samples_per_cycle=1000)
    peaks = [simulate(ref, ex).force.max() for ex in exs]
    assert np.all(np.diff(peaks) > 0)


def test_linear_damper():
    ex = sinusoid(**NOMINAL, samples_per_cycle=400)
    uni = simulate(linear_damper(), ex)
    assert uni.force.max() == pytest.approx(172e3 * ex.velocity_amplitude, rel=1e-12)
    assert np.all(uni.force[0, ex.v < 0] == 0)
    bi = simulate(linear_damper(bidirectional=True), ex)
    np.testing.assert_allclose(bi.force[0], 172e3 * ex.v)
    # energy per cycle of a bidirectional linear damper: pi C w a^2
    w = 2 * np.pi * NOMINAL["frequency"]
    assert bi.dissipated_energy()[0] == pytest.approx(np.pi * 172e3 * w * NOMINAL["amplitude"] ** 2, rel=1e-4)


def test_coupled_stepper_matches_simulate(ref):
    # backward Euler step by step against the BDF2 trajectory solver: peaks within 0.5 %
    ex = sinusoid(**NOMINAL, samples_per_cycle=2000)
    stepper = DamperStepper(ref)
    F = [stepper.force(ex.x[j], ex.v[j], ex.t[j] - ex.t[j - 1]) for j in range(1, ex.samples)]
    assert np.max(F) == pytest.approx(simulate(ref, ex).force.max(), rel=5e-3)
    assert stepper.converged.all()


def test_excitation_beyond_the_stroke_is_refused(ref):
    with pytest.raises(InputError, match="beyond the stroke"):
        simulate(ref, sinusoid(amplitude=0.03, frequency=0.5))
    with pytest.raises(InputError, match="solver must be one of"):
        simulate(ref, sinusoid(**NOMINAL), solver="explicit")


def test_tidy_forms(ref):
    from workbench.damper import force_velocity_characteristic

    ex = sinusoid(**NOMINAL, cycles=2, samples_per_cycle=500)
    res = simulate(make_batch(ref, {"d0": [0.55e-3, 0.65e-3]}), ex)
    peaks = res.stroke_peaks()
    assert len(peaks) == 2 * 4  # two designs, two cycles of two strokes
    assert set(peaks["direction"]) == {"extension", "compression"}
    ext = peaks[peaks["direction"] == "extension"]
    assert (ext["peak_force_N"] > 0).all()
    assert (peaks.loc[peaks["direction"] == "compression", "peak_force_N"] < 0).all()
    # the second cycle's peak is the metric's peak (metrics use the last cycle)
    last = ext[ext["stroke"] == ext["stroke"].max()]
    np.testing.assert_allclose(last["peak_force_N"].to_numpy(), metrics.peak_extension_force(res))
    loop = res.loop_frame(1)
    assert set(loop["branch"]) == {"extension", "compression"} and len(loop) == 501
    assert len(res.to_frame()) == 2 * ex.samples
    fv = force_velocity_characteristic(ref, amplitude=NOMINAL["amplitude"], velocity_amplitudes=[0.05, 0.1],
                                       samples_per_cycle=500)
    assert fv["peak_extension_force_N"].is_monotonic_increasing and len(fv) == 2


def test_a_design_that_cannot_converge_is_flagged_alone(ref):
    # a 1 nm constant orifice, no leakage, holes covered: no finite pressure passes the flow;
    # that design is flagged (its metrics NaN with the flag), its neighbour is untouched
    batch = make_batch(ref, {"d0": [6e-4, 1e-9], "delta1": [1e-5, 0.0], "delta2": [1e-5, 0.0], "delta3": [5e-6, 0.0]})
    ex = sinusoid(**NOMINAL, samples_per_cycle=500)
    with np.errstate(all="ignore"):  # the failed design overflows in post-processing, by design
        res = simulate(batch, ex, "quasi_static")
    assert res.converged.tolist() == [True, False]
    values = metrics.evaluate(res, ["peak_extension_force"])["peak_extension_force"]
    assert np.isfinite(values[0]) and np.isnan(values[1])
    alone = simulate(batch[0], ex, "quasi_static")
    np.testing.assert_array_equal(alone.force[0], res.force[0])


def test_coupled_stepper_has_two_chambers_and_a_continuous_reversal(ref):
    # the stepper the pantograph and catenary runs use is the two-chamber model of simulate: at
    # 0.3 m/s the force passes the extension -> compression reversal without the single-pressure
    # jump (~49 kN there), and its loop follows simulate's two-chamber one
    ex = sinusoid(amplitude=NOMINAL["amplitude"], velocity_amplitude=0.3, samples_per_cycle=4000)
    runs = {}
    for two in (True, False):
        stepper = DamperStepper(ref, two_chambers=two)
        runs[two] = np.array([stepper.force(ex.x[j], ex.v[j], ex.t[j] - ex.t[j - 1])[0] for j in range(1, ex.samples)])
        assert stepper.converged.all()
    turn = int(np.argmax(ex.x[1:]))  # the extension stroke ends here
    window = slice(turn - 3, turn + 4)
    jump_two = np.max(np.abs(np.diff(runs[True][window])))
    jump_one = np.max(np.abs(np.diff(runs[False][window])))
    assert jump_one > 2.0e4 and jump_two < 0.05 * jump_one
    two = simulate(ref, ex).force[0, 1:]
    assert np.max(runs[True]) == pytest.approx(two.max(), rel=5e-3)  # backward Euler against BDF2

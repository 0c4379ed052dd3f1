"""Operation: three-mass pantograph with the damper through the lever ratio, against a catenary."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from workbench.damper import LinearDampers, linear_damper, make_batch, reference_design
from workbench.errors import InputError
from workbench.pantograph import (
    aerodynamic_uplift,
    catenary_stiffness,
    contact_force_figures,
    load_parameters,
    simulate_operation,
    working_point,
)
from workbench.pantograph.operation import three_mass_matrices

PARAMS = load_parameters()


def test_catenary_stiffness_along_the_span():
    s = np.linspace(0.0, PARAMS.span_length, 6001)
    k = catenary_stiffness(s)
    k0, a = PARAMS.catenary_stiffness, PARAMS.catenary_span_variation
    # mean k0 over a span (the dropper ripple is not commensurate with the span: < 0.5 %)
    assert k.mean() == pytest.approx(k0, rel=5e-3)
    # stiffest near the supports, softest at mid-span, ripple peaks at the EN 50318 droppers
    assert k[0] > k0 * (1 + a - 0.06) and k[3000] < k0 * (1 - a + 0.06)
    np.testing.assert_allclose(catenary_stiffness(s + 3 * PARAMS.span_length), k)
    ripple = catenary_stiffness(s, PARAMS.replace(catenary_span_variation=0.0))
    peaks = s[1:-1][(ripple[1:-1] > ripple[:-2]) & (ripple[1:-1] > ripple[2:])]
    np.testing.assert_allclose(peaks[1:8], [10.5, 17.0, 23.5, 30.0, 36.5, 43.0, 49.5], atol=0.01)


def test_aerodynamic_uplift_is_the_dsa380_law():
    assert float(aerodynamic_uplift(300.0)) == pytest.approx(0.00095 * 300**2 + 0.0017 * 300 - 0.2)


def test_working_point_lever_gives_the_published_lower_frame_damping():
    wp = working_point()
    # 172 kN s/m through the lever: the order of the DSA380's 70 N s/m (design note)
    assert 172e3 * wp.lever**2 == pytest.approx(70.0, rel=0.15)
    assert 0.0 < wp.damper_x < 4.0e-3  # below the first inlet hole at the working height


def test_linear_damper_through_the_lever_matches_an_independent_three_mass_model():
    # a bidirectional linear damper C = 70 / r^2 through the lever must act exactly as the
    # published lower-frame damping of 70 N s/m; reference: scipy's RK45 on the same equations
    wp = working_point()
    speed = 300.0
    run = simulate_operation(linear_damper(70.0 / wp.lever**2, bidirectional=True), speed_kmh=speed,
                             n_spans=3, skip_spans=1)
    M, C, K = three_mass_matrices()
    C = C.copy()
    C[2, 2] += 70.0
    Minv = np.linalg.inv(M)
    F_a, F_s, v = float(aerodynamic_uplift(speed)), PARAMS.static_contact_force, speed / 3.6

    def rhs(t, y):
        q, qd = y[:3], y[3:]
        Fc = catenary_stiffness(v * t) * max(q[0], 0.0)
        f = np.array([F_a - Fc, 0.0, F_s])
        return np.concatenate([qd, Minv @ (f - K @ q - C @ qd)])

    K0 = K.copy()
    K0[0, 0] += float(catenary_stiffness(0.0))
    q0 = np.linalg.solve(K0, [F_a, 0.0, F_s])
    sol = solve_ivp(rhs, (0.0, run.t[-1]), np.concatenate([q0, np.zeros(3)]), t_eval=run.t, rtol=1e-10,
                    atol=1e-12, max_step=2e-3)
    Fc_ref = catenary_stiffness(v * sol.t) * np.maximum(sol.y[0], 0.0)
    # midpoint rule at 1 ms against RK45: 0.1 N on a force swinging by ~100 N
    assert np.max(np.abs(run.contact_force[0, 1:] - Fc_ref[1:])) < 0.1


def test_uniform_catenary_gives_a_constant_contact_force():
    p = PARAMS.replace(catenary_span_variation=0.0, catenary_dropper_variation=0.0)
    for d in (linear_damper(), reference_design()):
        run = simulate_operation(d, p, speed_kmh=250.0, n_spans=3, skip_spans=1)
        f = run.figures.iloc[0]
        # the nominal uplift less what the lower frame's 0.1 N/m spring to the base takes
        assert f.mean_N == pytest.approx(run.nominal_force_N, abs=0.01)
        assert f.std_N < 1e-6 and f.loss_of_contact_percent == 0.0 and f.in_band_percent == 100.0
        assert f.converged


def test_operation_runs_both_dampers_within_the_stroke():
    for d in (linear_damper(), reference_design()):
        run = simulate_operation(d, speed_kmh=300.0, n_spans=4, skip_spans=2)
        assert run.converged.all()
        assert np.all(np.abs(run.damper_x) < 0.025)
        if isinstance(d, LinearDampers):
            assert run.damper_force.min() >= 0.0  # extension only


def test_contact_force_figures_of_a_known_signal():
    t = np.arange(0, 10, 1e-3)
    F = 100.0 + 40.0 * np.sin(2 * np.pi * 1.0 * t)
    fig = contact_force_figures(F[None, :], 1000.0, t > 1.0, nominal_N=100.0, band=0.3).iloc[0]
    assert fig.mean_N == pytest.approx(100.0, abs=0.05)
    assert fig.std_N == pytest.approx(40.0 / np.sqrt(2), rel=1e-3)
    # |sin| <= 0.75 for a share 2 asin(0.75)/pi of the time
    assert fig.in_band_percent == pytest.approx(100 * 2 * np.arcsin(0.75) / np.pi, abs=0.2)
    lost = contact_force_figures(np.where(F > 130, F, 0.0)[None, :], 1000.0, t > 1.0, nominal_N=100.0)
    assert lost.loss_of_contact_percent[0] == pytest.approx(100 * (1 - np.arccos(0.75) / np.pi), abs=0.2)


def test_catenary_switch():
    with pytest.raises(InputError, match="finite_element"):
        simulate_operation(linear_damper(), catenary="finite_elements")
    with pytest.raises(InputError, match="no options"):
        simulate_operation(linear_damper(), catenary={"model": "stiffness", "parameter_set": "en50318"})


@pytest.mark.parametrize("which", ["nonlinear", "linear"])
def test_compiled_stiffness_run_equals_the_python_loop(which):
    """The compiled kernel is the default on the stiffness catenary; the numpy loop its reference:
    every contact-force figure, the histories and the flags agree to round-off (1e-9 relative),
    each design run on its own (the loop waits for the whole batch, the kernel does not)."""
    dampers = (make_batch(reference_design(), {"d0": np.array([0.5e-3, 0.7e-3])}) if which == "nonlinear"
               else linear_damper(np.array([172e3, 90e3])))
    kw = {"speed_kmh": 320.0, "n_spans": 3, "skip_spans": 1}
    fast = simulate_operation(dampers, **kw)
    for i in range(2):
        ref = simulate_operation(dampers[i : i + 1] if which == "nonlinear" else linear_damper(dampers.C[i : i + 1]),
                                 engine="python", **kw)
        scale = ref.contact_force.max()
        assert np.abs(fast.contact_force[i] - ref.contact_force[0]).max() <= 1e-9 * scale
        assert np.abs(fast.damper_x[i] - ref.damper_x[0]).max() <= 1e-12
        assert np.abs(fast.damper_force[i] - ref.damper_force[0]).max() <= 1e-9 * np.abs(ref.damper_force).max()
        for col in ("mean_N", "std_N", "statistical_min_N", "actual_max_N"):
            assert fast.figures[col].iloc[i] == pytest.approx(ref.figures[col].iloc[0], rel=1e-9)
        assert fast.converged[i] and ref.converged[0]
    with pytest.raises(InputError, match="engine"):
        simulate_operation(dampers, engine="numba", **kw)

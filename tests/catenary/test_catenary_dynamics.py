"""Passage dynamics: integrator energy, quasi-static limit, contact loss, batching, damper callback."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from workbench.catenary import (
    Catenary,
    LumpedPantograph,
    contact_statistics,
    free_vibration,
    reference_pantograph,
    simulate_passage,
)
from workbench.catenary.dynamics import _static_start
from workbench.catenary.parameter_sets import parabolic_presag
from workbench.errors import InputError


@pytest.fixture(scope="module")
def short_line():
    """Four EN 50318 spans (central spans 2 and 3), 0.25 m elements."""
    return Catenary.from_parameters("en50318", element_size_m=0.25, n_spans=4)


def test_free_vibration_conserves_energy_without_damping(short_line):
    import scipy.sparse.linalg as spla

    cat = short_line
    dofs, N = cat.contact_interpolation([90.0])
    b = np.zeros(cat.n_dof)
    np.add.at(b, dofs[0], 100.0 * N[0])
    u0 = spla.spsolve(cat.K, b)  # released from the static deflection under 100 N
    undamped = free_vibration(cat, u0, time_step_s=1e-3, n_steps=400, damping=False)
    E = undamped["total_J"]
    # Newmark average acceleration conserves the energy of a linear system exactly (round-off)
    np.testing.assert_allclose(E, E[0], rtol=1e-9)
    assert undamped["kinetic_J"].max() > 0.5 * E[0]  # it does move
    damped = free_vibration(cat, u0, time_step_s=1e-3, n_steps=400, damping=True)
    assert np.all(np.diff(damped["total_J"]) <= 1e-12 * E[0])
    assert damped["total_J"][-1] < E[-1]


def test_quasi_static_passage_follows_the_static_contact_force(short_line):
    """At 3.6 km/h the contact force is the coupled static solution at each position (< 0.5 %)."""
    cat = short_line
    panto = reference_pantograph("en50318", 250.0)
    res = simulate_passage(cat, panto, 3.6, time_step_s=5e-3, start_m=100.0, end_m=106.0, dropper_slack=False)
    kc = res.contact_stiffness_N_per_m
    x = res.position_m[::100]
    F_static = []
    for xi in x:
        z0 = cat.contact_wire_static_height([xi])[0] - cat.parameters.contact_wire_height_m
        F_static.append(_static_start(cat, panto, float(xi), float(z0), kc, slack=False)[1][0])
    np.testing.assert_allclose(res.contact_force_N[::100, 0], F_static, rtol=5e-3)
    # the wire is lifted by F times its static elasticity
    np.testing.assert_allclose(res.contact_wire_uplift_m[::100, 0], np.array(F_static) * cat.static_elasticity(x),
                               rtol=5e-3)


def test_tiny_uplift_loses_contact(short_line):
    panto = reference_pantograph("en50318", 300.0, uplift_force_N=10.0)
    res = simulate_passage(short_line, panto, 300.0)
    st = contact_statistics(res).iloc[0]
    assert st["loss_of_contact_percent"] > 0.0
    assert res.contact_force_N.min() == 0.0  # one-sided: never pulls


def test_variants_share_the_factorisation_and_match_separate_runs(short_line):
    a = reference_pantograph("en50318", 250.0, name="a")
    b = LumpedPantograph.chain([6.0, 12.0], [5000.0, 60.0], [0.0, 70.0], 120.0, names=["b"])
    both = simulate_passage(short_line, LumpedPantograph.stack([a, b]), 250.0, end_m=100.0)
    alone_a = simulate_passage(short_line, a, 250.0, end_m=100.0)
    alone_b = simulate_passage(short_line, b, 250.0, end_m=100.0)
    np.testing.assert_allclose(both.contact_force_N[:, 0], alone_a.contact_force_N[:, 0], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(both.contact_force_N[:, 1], alone_b.contact_force_N[:, 0], rtol=1e-9, atol=1e-9)
    assert both.variant_names == ("a", "b")
    assert not np.allclose(both.contact_force_N[:, 0], both.contact_force_N[:, 1])


def test_banded_and_superlu_factorisations_agree(short_line):
    panto = reference_pantograph("en50318", 250.0)
    r1 = simulate_passage(short_line, panto, 250.0, end_m=120.0, factorisation="banded")
    r2 = simulate_passage(short_line, panto, 250.0, end_m=120.0, factorisation="splu")
    np.testing.assert_allclose(r1.contact_force_N, r2.contact_force_N, rtol=1e-8, atol=1e-8)


def test_linear_damper_as_callback_reproduces_the_linear_pantograph(short_line):
    c2 = 90.0
    linear = reference_pantograph("en50318", 250.0)
    as_callback = LumpedPantograph.chain(
        [7.2, 15.0], [4200.0, 50.0], [10.0, 0.0], linear.total_uplift_N[0], lower_frame_damping_force=lambda v: c2 * v
    )
    r_lin = simulate_passage(short_line, linear, 250.0, end_m=100.0)
    r_cb = simulate_passage(short_line, as_callback, 250.0, end_m=100.0, damper_tolerance_N=1e-10)
    np.testing.assert_allclose(r_cb.contact_force_N, r_lin.contact_force_N, rtol=1e-6, atol=1e-6)
    # a stiff damper (c dt / 2m = 1: a plain fixed-point iteration would not converge) also matches
    stiff_lin = LumpedPantograph.chain([7.2, 15.0], [4200.0, 50.0], [10.0, 30e3], linear.total_uplift_N[0])
    stiff_cb = LumpedPantograph.chain(
        [7.2, 15.0], [4200.0, 50.0], [10.0, 0.0], linear.total_uplift_N[0], lower_frame_damping_force=lambda v: 30e3 * v
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r_stiff = simulate_passage(short_line, stiff_cb, 250.0, end_m=60.0, damper_tolerance_N=1e-9)
    r_stiff_lin = simulate_passage(short_line, stiff_lin, 250.0, end_m=60.0)
    np.testing.assert_allclose(r_stiff.contact_force_N, r_stiff_lin.contact_force_N, rtol=1e-6, atol=1e-6)
    # an extension-only damper (no damping while the frame rises) is a different pantograph
    one_way = LumpedPantograph.chain(
        [7.2, 15.0], [4200.0, 50.0], [10.0, 0.0], linear.total_uplift_N[0],
        lower_frame_damping_force=lambda v: c2 * np.minimum(v, 0.0)
    )
    r_ow = simulate_passage(short_line, one_way, 250.0, end_m=100.0)
    assert np.max(np.abs(r_ow.contact_force_N - r_lin.contact_force_N)) > 1.0


def test_mean_contact_force_is_the_mean_net_uplift(en50318_run_300):
    """Momentum of the pantograph over the central spans: mean F = F0 - k_ground mean(y_frame).

    Holds up to the change of the masses' momentum over the window divided by its duration,
    which the filtered force of a steady run keeps within 1 N.
    """
    r = en50318_run_300
    sel = (r.position_m >= r.analysis_window_m[0]) & (r.position_m <= r.analysis_window_m[1])
    F0 = reference_pantograph("en50318", 300.0).total_uplift_N[0]
    net_uplift = F0 - 50.0 * r.pantograph_displacement_m[sel, 0, 1].mean()
    assert r.contact_force_N[sel, 0].mean() == pytest.approx(net_uplift, abs=1.0)


def test_droppers_go_slack_under_the_pantograph(en50318_run_300):
    assert en50318_run_300.slack_droppers.max() >= 1


def test_speed_above_the_wave_speed_limit_warns(short_line):
    panto = reference_pantograph("en50318", 320.0)
    with pytest.warns(UserWarning, match="70 %"):
        simulate_passage(short_line, panto, 320.0, end_m=5.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        simulate_passage(short_line, panto, 300.0, end_m=5.0)


def test_bad_inputs_are_refused(short_line):
    panto = reference_pantograph("en50318", 250.0)
    with pytest.raises(InputError, match="speed_kmh"):
        simulate_passage(short_line, panto, 0.0)
    with pytest.raises(InputError, match="start_m"):
        simulate_passage(short_line, panto, 250.0, start_m=300.0)
    with pytest.raises(InputError, match="masses_kg"):
        LumpedPantograph.chain([-1.0, 2.0], [1.0, 1.0], [0.0, 0.0], 100.0)
    with pytest.raises(InputError, match="uplift position"):
        LumpedPantograph.chain([1.0, 2.0], [1.0, 1.0], [0.0, 0.0], 100.0, uplift_on="middle")


def _static_with_slack(cat, panto, x, kc):
    """Independent static solution with slack droppers: remove slack droppers from K (and their
    pre-tension from the loads), iterate on the set. Returns (contact force, wire uplift, slack set)."""
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla

    dofs, N = cat.contact_interpolation([x])
    b = np.zeros(cat.n_dof)
    np.add.at(b, dofs[0], N[0])
    _, _, Kp = panto.matrices()
    Kp_inv = np.linalg.inv(Kp[0])
    a = (Kp_inv @ panto.uplift_forces_N[0])[0]
    c = Kp_inv[0, 0]
    zs = cat.contact_wire_static_height([x])[0] - cat.parameters.contact_wire_height_m
    dc, dm = cat.dropper_contact_dofs, cat.dropper_messenger_dofs
    T0, kd = cat.static.dropper_tension_N, cat.dropper_stiffness_N_per_m
    slack = np.zeros(T0.size, dtype=bool)
    for _ in range(30):
        D = sp.csc_matrix((np.r_[np.ones(slack.sum()), -np.ones(slack.sum())],
                           (np.r_[dc[slack], dm[slack]], np.r_[np.arange(slack.sum()), np.arange(slack.sum())])),
                          shape=(cat.n_dof, int(slack.sum())))
        K_A = (cat.K - D @ sp.diags(kd[slack]) @ D.T).tocsc()
        f_T = -(D @ T0[slack]) if slack.any() else np.zeros(cat.n_dof)  # a slack dropper no longer holds T0
        lu = spla.splu(K_A)
        phi, u_T = lu.solve(b), lu.solve(f_T)
        g = b @ phi
        F = kc * (a - zs - b @ u_T) / (1 + kc * (c + g))
        u = u_T + phi * F
        new = (u[dm] - u[dc]) < -T0 / kd  # shortened past its static stretch: slack
        if np.array_equal(new, slack):
            return F, b @ u, slack
        slack = new
    raise AssertionError("static slack set did not settle")


@pytest.mark.parametrize("presag_mid_span_m, uplift_N", [(0.0, 400.0), (0.055, 300.0)])
def test_quasi_static_passage_with_slack_droppers_matches_a_static_solution(short_line, presag_mid_span_m, uplift_N):
    """A large force lifts the wire by 0.1-0.2 m: the droppers round the head go slack (carry nothing).

    Without pre-sag (the adopted EN 50318 inputs) 400 N slackens one to three droppers along the run
    (300 N only one, briefly); with the 2015 benchmark's 55 mm pre-sag 300 N slackens one or two, the
    wire starting lower between the droppers.
    """
    if presag_mid_span_m:
        p = short_line.parameters
        cat = Catenary.from_parameters("en50318", element_size_m=0.25, n_spans=4,
                                       presag_at_droppers_m=parabolic_presag(p.dropper_positions_m, presag_mid_span_m))
    else:
        cat = short_line
    panto = reference_pantograph("en50318", 250.0, uplift_force_N=uplift_N)
    res = simulate_passage(cat, panto, 3.6, time_step_s=5e-3, start_m=100.0, end_m=106.0, dropper_slack=True)
    assert res.slack_droppers[-1, 0] >= 1
    assert res.slack_droppers[:, 0].min() < res.slack_droppers[:, 0].max()  # the slack set changes along the run
    kc = res.contact_stiffness_N_per_m
    for i in range(0, res.time_s.size, 300):
        F, w, slack = _static_with_slack(cat, panto, float(res.position_m[i]), kc)
        assert slack.sum() == res.slack_droppers[i, 0]
        assert res.contact_force_N[i, 0] == pytest.approx(F, rel=5e-3)
        assert res.contact_wire_uplift_m[i, 0] == pytest.approx(w, rel=5e-3)


def test_windowed_contact_influence_equals_a_solve_per_step(short_line, monkeypatch):
    """phi = K_eff^-1 b from the probed, windowed columns equals a full solve at every step."""
    import workbench.catenary.dynamics as dyn

    panto = reference_pantograph("en50318", 300.0)
    windowed = simulate_passage(short_line, panto, 300.0, end_m=100.0)
    solver = dyn.NewmarkSolver(short_line, 1e-3)
    solver._influence = False  # no windowed columns: solve for phi at every step
    monkeypatch.setattr(dyn, "get_solver", lambda cat, dt, method="banded": solver)
    direct = simulate_passage(short_line, panto, 300.0, end_m=100.0)
    np.testing.assert_allclose(windowed.contact_force_N, direct.contact_force_N, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(windowed.support_uplift_m, direct.support_uplift_m, rtol=1e-9, atol=1e-12)

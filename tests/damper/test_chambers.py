"""The two-chamber model: balances per chamber, the reversal, its limits, relief,
cavitation floor and the rated-pressure metrics."""

import numpy as np
import pytest

from workbench.damper import make_batch, metrics, model, oil, parameter_table, reference_design, simulate
from workbench.errors import InputError
from workbench.excitation import sinusoid

NOMINAL = dict(amplitude=24.619e-3, frequency=0.64)  # the paper's Fig. 8 bench case (0.1 m/s)
IDEAL = {"check_crack": 0.0, "foot_crack": 0.0, "check_gain": 1e-5, "foot_gain": 1e-5}  # ~10 Pa per 0.1 L/s
FAST = dict(amplitude=24.619e-3, velocity_amplitude=0.3)


@pytest.fixture(scope="module")
def ref():
    return reference_design()


@pytest.fixture(scope="module")
def nominal(ref):
    return simulate(ref, sinusoid(**NOMINAL, cycles=2))


def _storage(res, chamber):
    """V_j (S_j - S_{j-1}) of one chamber per step, from the solver's pressures (eq. 8 integrated)."""
    p = {k: float(v[0]) for k, v in res.designs.params.items()}
    ex = res.excitation
    P = res.pressure_extension[0] if chamber == "annulus" else res.pressure_compression[0]
    S = oil.storage_integral(P + p["P0"], p["eps0"], p["P0"], p["beta_e0"])
    v_ext, v_cmp = model.geometry.chamber_volumes(ex.x, p["D"], p["d"], p["H"], p["H_p"])
    V = v_ext if chamber == "annulus" else v_cmp
    return P, V[1:] * np.diff(S)


@pytest.mark.parametrize("chamber", ["annulus", "bore"])
def test_volume_balance_per_chamber_over_a_cycle(nominal, chamber):
    # net inflow of the chamber (displaced -dV/dt plus its paths) = volume its oil stores, to 0.1 % of the
    # displaced volume: trapezoidal flows against the solver's BDF2 storage differ at O(dt^2)
    res = nominal
    ex, q = res.excitation, res.flows
    net = np.trapezoid(q[f"storage_{chamber}"][0], ex.t)
    _, stored = _storage(res, chamber)
    displaced = np.trapezoid(np.abs(q[f"displaced_{chamber}"][0]), ex.t)
    assert abs(net - stored.sum()) < 1e-3 * displaced
    # and the balance is not trivially zero: the paths carry the displaced volume
    assert np.trapezoid(np.abs(q["d0"][0]), ex.t) > 0.05 * displaced


@pytest.mark.parametrize("excitation", [NOMINAL, FAST])
def test_loop_energy_equals_path_dissipation_plus_storage_work(ref, excitation):
    # oint F dx = sum over paths of int dP Q dt + friction + net storage work (from the solver's S), to 0.5 %
    res = simulate(ref, sinusoid(**excitation, samples_per_cycle=4000))
    ex, q = res.excitation, res.flows
    pe, pc = res.pressure_extension[0], res.pressure_compression[0]
    power = (pe * q["d0"][0] + (pe - pc) * (q["rod"][0] + q["leak_seal"][0]) + (pc - pe) * q["check"][0]
             - pc * q["foot"][0] + pc * q["valve"][0] + pe * q["leak_annulus"][0] + pc * q["leak_bore"][0]
             + pe * q["relief_annulus"][0] + pc * q["relief_bore"][0])
    assert (power > -1e-6 * np.abs(power).max()).all()  # every path dissipates
    friction = np.trapezoid(ref.f_c[0] * np.tanh(ex.v / 1e-3) * ex.v, ex.t)
    storage = 0.0
    for chamber in ("annulus", "bore"):
        P, stored = _storage(res, chamber)
        storage += np.sum(0.5 * (P[1:] + P[:-1]) * stored)
    loop = res.loop_area()[0]
    assert loop == pytest.approx(np.trapezoid(power, ex.t) + friction + storage, rel=5e-3)


def test_force_is_continuous_across_the_reversal_at_0_3_m_s(ref):
    # the jump between the last extension sample and the first compression one is what the step allows:
    # it halves with the step (a continuous force), and stays below 1 % of the peak;
    # the single-pressure form jumps by ~50 kN whatever the step
    jumps = {}
    for solver in ("dynamic", "dynamic_single_pressure"):
        for n in (4000, 8000):
            ex = sinusoid(**FAST, samples_per_cycle=n)
            F = simulate(ref, ex, solver).force[0]
            j = np.flatnonzero((ex.v[:-1] > 0) & (ex.v[1:] <= 0))[0]
            jumps[solver, n] = abs(F[j + 1] - F[j])
            peak = F.max()
        if solver == "dynamic":
            assert jumps[solver, 4000] < 0.01 * peak
            assert 1.6 < jumps[solver, 4000] / jumps[solver, 8000] < 2.5
        else:
            assert jumps[solver, 4000] > 0.2 * peak
            assert jumps[solver, 4000] / jumps[solver, 8000] < 1.1


def test_ideal_valves_agree_with_the_single_pressure_model_on_the_bench_case(ref):
    # peak, section forces and energy within 0.5 %
    ideal = make_batch(ref, IDEAL)
    ex = sinusoid(**NOMINAL, cycles=2)
    names = ["peak_extension_force", "open_holes_force", "cushion_onset", "cushion_peak_position",
             "end_of_stroke_force", "compression_plateau", "peak_compression_force", "energy_per_cycle",
             "extension_energy"]
    two = metrics.evaluate(simulate(ideal, ex), names)
    one = metrics.evaluate(simulate(ideal, ex, "dynamic_single_pressure"), names)
    for name in names:
        assert two[name][0] == pytest.approx(one[name][0], rel=5e-3), name


def test_ideal_valves_and_stiff_oil_give_the_quasi_static_single_pressure_solution(ref):
    stiff = make_batch(ref, {**IDEAL, "beta_e0": 1e14, "eps0": 0.0})
    ex = sinusoid(**NOMINAL)
    dyn = simulate(stiff, ex)
    qs = simulate(stiff, ex, "quasi_static")
    assert dyn.converged.all()
    assert dyn.force.max() == pytest.approx(qs.force.max(), rel=1e-3)
    moving = np.abs(ex.v) > 0.05 * ex.velocity_amplitude
    assert np.max(np.abs(dyn.force[0, moving] - qs.force[0, moving])) < 0.01 * qs.force.max()
    # compression: the chambers are one (P_e = P_c to within the ideal valve's drop)
    cmp = ex.v < -0.05 * ex.velocity_amplitude
    gap = dyn.pressure_compression[0, cmp] - dyn.pressure_extension[0, cmp]
    assert (np.abs(gap) < 1e3).all()


def test_relief_valve_caps_the_chamber_pressure_within_its_gain(ref):
    ex = sinusoid(**NOMINAL)
    setting, gain = 10e6, 1e-10
    free = simulate(ref, ex)
    relieved = simulate(make_batch(ref, {"relief_pressure": setting, "relief_gain": gain}), ex)
    assert free.pressure_extension.max() > 2 * setting  # the relief has work to do
    overshoot = model.design_constants(ref)[0, model.IDX["A_ann"]] * ex.velocity_amplitude / gain
    p_max = relieved.pressure_extension.max()
    assert setting < p_max <= setting + overshoot
    a_ann = model.design_constants(ref)[0, model.IDX["A_ann"]]
    assert relieved.force.max() < a_ann * (setting + overshoot) + ref.f_c[0]
    assert relieved.flows["relief_annulus"].max() > 0 and free.flows["relief_annulus"].max() == 0


def test_cavitation_floor_holds_the_absolute_pressure(ref):
    # a foot valve that can hardly refill: the bore chamber falls to the floor in the fast extension
    weak = make_batch(ref, {"foot_gain": 1e-12, "foot_crack": 5e4})
    res = simulate(weak, sinusoid(**FAST))
    floor = ref.vapour_pressure[0] - ref.P0[0]
    assert res.converged.all() and res.floor_samples[0] > 0
    assert res.pressure_compression.min() >= floor
    assert np.isclose(res.pressure_compression.min(), floor)
    # there the bore side pulls with at most A_bore (P0 - p_vap): the force stays finite and bounded
    a_bore = model.design_constants(ref)[0, model.IDX["A_bore"]]
    on_floor = res.pressure_compression[0] <= floor
    suction = -a_bore * res.pressure_compression[0, on_floor]
    assert np.isfinite(res.force).all() and np.all(suction <= a_bore * ref.P0[0])


def test_new_parameters_have_provenance_and_are_checked(ref):
    table = parameter_table(ref).set_index("name")
    for name in ("check_crack", "check_gain", "foot_crack", "foot_gain", "relief_pressure", "relief_gain",
                 "vapour_pressure", "rated_pressure", "p_transition"):
        assert table.loc[name, "provenance"].startswith("assumed:"), name
        assert table.loc[name, "unit"]
    with pytest.raises(InputError, match="vapour_pressure"):
        make_batch(ref, {"vapour_pressure": 2e5})
    with pytest.raises(InputError, match="check_gain"):
        make_batch(ref, {"check_gain": 0.0})


def test_rated_pressure_metrics(ref):
    ex = sinusoid(**FAST)
    res = simulate(make_batch(ref, {"rated_pressure": [25e6, 400e6]}), ex)
    pe = metrics.max_extension_chamber_pressure(res)
    pc = metrics.max_compression_chamber_pressure(res)
    assert pe[0] == pytest.approx(res.pressure_extension[0].max())
    assert pc[0] == pytest.approx(res.pressure_compression[0].max()) and pc[0] < pe[0]
    ratio = metrics.rated_pressure_ratio(res)
    np.testing.assert_allclose(ratio, pe / np.array([25e6, 400e6]))
    assert metrics.exceeds_rated_pressure(res).tolist() == [1.0, 0.0]
    # the single-pressure reading gives the same names a meaning
    single = simulate(ref, ex, "dynamic_single_pressure")
    assert metrics.max_extension_chamber_pressure(single)[0] == pytest.approx(single.pressure.max())
    assert {m.name for m in metrics.CHAMBER_METRICS} >= {"rated_pressure_ratio", "exceeds_rated_pressure"}


@pytest.mark.parametrize("solver", ["dynamic", "dynamic_single_pressure", "quasi_static"])
def test_metrics_only_path_gives_the_same_figures(ref, solver):
    # last cycle only, no chamber histories: the catalogue's figures are those of the full run (to the
    # rounding of sums over differently laid-out arrays)
    batch = make_batch(ref, {"d0": [0.55e-3, 0.65e-3]})
    ex = sinusoid(**NOMINAL, cycles=2, samples_per_cycle=500)
    names = list(metrics.CATALOGUE)
    full = metrics.evaluate(simulate(batch, ex, solver), names)
    lean = simulate(batch, ex, solver, keep_chambers=False, last_cycle_only=True)
    assert lean.force.shape == (2, 501) and lean.pressure_extension is None
    part = metrics.evaluate(lean, names)
    for name in names:
        np.testing.assert_allclose(part[name], full[name], rtol=1e-12, err_msg=name)
    from workbench.damper import map_chunks

    red = map_chunks(batch, ex, lambda r: metrics.evaluate(r, ["energy_per_cycle"]), solver, chunk_size=1,
                     keep_chambers=False, last_cycle_only=True)
    np.testing.assert_allclose(red["energy_per_cycle"], full["energy_per_cycle"], rtol=1e-12)


def test_a_parameter_file_without_the_two_chamber_parameters_is_refused_naming_every_one(tmp_path):
    # nothing is borrowed silently: the required two-chamber keys are listed together, in one error
    import yaml

    from workbench.damper import load_design
    from workbench.damper.design import PARAMETER_DIR, TWO_CHAMBER_PARAMETERS
    from workbench.damper.design_schema import BY_NAME
    from workbench.errors import FileProblems

    data = yaml.safe_load((PARAMETER_DIR / "j6h36_02_00.yaml").read_text(encoding="utf-8"))
    for k in TWO_CHAMBER_PARAMETERS:
        del data["parameters"][k]
    path = tmp_path / "old_style.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    with pytest.raises(FileProblems) as err:
        load_design(path)
    required = [k for k in TWO_CHAMBER_PARAMETERS if BY_NAME[k].required]
    assert len(required) >= 5
    assert sum("required parameters missing" in str(p) for p in err.value.problems) == 1
    for k in required:
        assert k in str(err.value)


def test_a_file_that_extends_the_reference_inherits_the_two_chamber_values_and_says_so(tmp_path):
    import yaml

    from workbench.damper import load_design
    from workbench.damper.design import PARAMETER_DIR, TWO_CHAMBER_PARAMETERS

    data = yaml.safe_load((PARAMETER_DIR / "j6h36_02_00.yaml").read_text(encoding="utf-8"))
    for k in TWO_CHAMBER_PARAMETERS:
        del data["parameters"][k]
    data["extends"] = "J6H36-02-00"
    path = tmp_path / "extends.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    old = load_design(path)
    ref = reference_design()
    for k in TWO_CHAMBER_PARAMETERS:
        assert old.params[k][0] == ref.params[k][0]
        assert old.info[k].provenance.startswith("inherited from J6H36-02-00")
    ex = sinusoid(**NOMINAL, samples_per_cycle=400)
    np.testing.assert_array_equal(simulate(old, ex).force, simulate(ref, ex).force)


def test_a_step_newton_cannot_solve_falls_back_to_gauss_seidel(ref):
    # an extreme design of a random search: almost no air, a 124 Pa floor, a weak piston check valve
    # and a relief valve; Newton stalls where the annulus sits near the floor in compression
    # (checked: flagged before the fallback), the Gauss-Seidel sweeps of bracketed 1-D solves converge
    from workbench.damper import chambers

    extreme = make_batch(ref, {"d0": 4.8776e-4, "T": 37.52, "eps0": 1.8664e-5, "check_gain": 2.8357e-11,
                               "foot_gain": 7.1143e-7, "check_crack": 93120.8, "foot_crack": 84255.9,
                               "relief_pressure": 1.0827e6, "relief_gain": 3.9023e-10, "vapour_pressure": 123.93,
                               "beta_e0": 5.5414e9, "f_c": 283.41, "d1": 1.95892e-3})
    res = simulate(extreme, sinusoid(amplitude=24.619e-3, velocity_amplitude=0.3, cycles=2, samples_per_cycle=1000))
    assert res.newton_iterations[0] > chambers._NEWTON_MAX_ITER  # the fallback ran
    assert res.converged.all() and np.isfinite(res.force).all()
    assert res.pressure_extension.min() >= 123.93 - ref.P0[0] - 1e-9  # never below the floor


def test_reused_output_buffers_never_overwrite_a_result_still_held(ref, monkeypatch):
    # large outputs come from a pool of buffers (first touch of fresh memory costs system
    # time on this VM); a buffer is handed out again only once no array of an earlier result uses it
    import importlib

    sim_module = importlib.import_module("workbench.damper.simulate")
    monkeypatch.setattr(sim_module, "_HUGE", 1 << 12)  # pool even these small outputs
    monkeypatch.setattr(sim_module, "_POOL", [])
    ex = sinusoid(**NOMINAL, samples_per_cycle=400)
    a = simulate(make_batch(ref, {"d0": [0.55e-3, 0.60e-3]}), ex)
    kept = a.force.copy(), a.pressure_extension.copy()
    view = a.pressure_compression[:, ::7]            # a view keeps its buffer in use too
    view_copy = view.copy()
    b = simulate(make_batch(ref, {"d0": [0.65e-3, 0.70e-3]}), ex)
    np.testing.assert_array_equal(a.force, kept[0])
    np.testing.assert_array_equal(a.pressure_extension, kept[1])
    assert not np.shares_memory(a.force, b.force) and not np.shares_memory(view, b.pressure_compression)
    held = {id(buf) for buf in sim_module._POOL}
    del a
    c = simulate(make_batch(ref, {"d0": [0.65e-3, 0.70e-3]}), ex)
    np.testing.assert_array_equal(view, view_copy)    # the view still holds its buffer
    assert not np.shares_memory(view, c.pressure_compression)
    np.testing.assert_array_equal(c.force, b.force)   # a reused buffer gives the same results
    # c reused a's three released buffers and needed one new one (the view holds the fourth)
    assert len({id(buf) for buf in sim_module._POOL} - held) == 1


def test_default_call_stores_force_and_pressure_and_the_chambers_on_request(ref):
    # a first call pays for the memory it fills: the chamber histories are computed when asked for
    ex = sinusoid(**NOMINAL, samples_per_cycle=500)
    lazy = simulate(ref, ex)
    assert lazy.chamber_histories is None and lazy.two_chamber
    kept = simulate(ref, ex, keep_chambers=True)
    np.testing.assert_array_equal(lazy.pressure_extension, kept.pressure_extension)
    np.testing.assert_array_equal(lazy.pressure_compression, kept.pressure_compression)
    np.testing.assert_array_equal(lazy.force, kept.force)
    assert simulate(ref, ex, keep_chambers=False).pressure_extension is None

"""The output-evaluation layer: same numbers as simulate + metrics, chunk independence, failures, bands."""

import numpy as np
import pandas as pd
import pytest

from workbench import evaluation as ev
from workbench.damper import make_batch, metrics, reference_design, simulate
from workbench.errors import InputError
from workbench.evaluation import LoopBand, OutputSpec, evaluate_outputs
from workbench.excitation import sinusoid

EXC = {"v010": sinusoid(amplitude=24.619e-3, velocity_amplitude=0.10, samples_per_cycle=400),
       "v005": sinusoid(amplitude=24.619e-3, velocity_amplitude=0.05, samples_per_cycle=300)}
ENV = {"target": metrics.Envelope(x=[-0.024, 0.006, 0.012, 0.024], lower=[-1e9, -1e9, 0.0, 0.0],
                                  upper=[1e3, 1e3, 3.0e4, 3.0e4])}


@pytest.fixture(scope="module")
def batch():
    ref = reference_design().with_options(shielding="partial")
    rng = np.random.default_rng(3)
    n = 7
    return make_batch(ref, {"d0": 0.6e-3 + rng.uniform(-3e-5, 3e-5, n), "T": rng.uniform(20, 70, n),
                            "Cd1": rng.uniform(0.65, 0.79, n)})


OUTS = [OutputSpec("peak_extension_force", "v010"), OutputSpec("peak_extension_force", "v005"),
        OutputSpec("compression_plateau", "v010"), OutputSpec("energy_per_cycle", "v005"),
        OutputSpec("envelope_violation", "v010", envelope="target")]


def test_outputs_equal_a_direct_simulation(batch):
    e = evaluate_outputs(batch, OUTS, excitations=EXC, envelopes=ENV, solver="dynamic")
    assert list(e.values.columns) == ["peak_extension_force@v010", "peak_extension_force@v005",
                                      "compression_plateau@v010", "energy_per_cycle@v005", "envelope_violation@v010"]
    r10 = simulate(batch, EXC["v010"], "dynamic")
    r05 = simulate(batch, EXC["v005"], "dynamic")
    m10 = metrics.evaluate(r10, ["peak_extension_force", "compression_plateau"])
    m05 = metrics.evaluate(r05, ["peak_extension_force", "energy_per_cycle"])
    # exact: the same kernels on the same designs (tolerance 0)
    np.testing.assert_array_equal(e.values["peak_extension_force@v010"], m10["peak_extension_force"])
    np.testing.assert_array_equal(e.values["compression_plateau@v010"], m10["compression_plateau"])
    np.testing.assert_array_equal(e.values["peak_extension_force@v005"], m05["peak_extension_force"])
    np.testing.assert_array_equal(e.values["energy_per_cycle@v005"], m05["energy_per_cycle"])
    np.testing.assert_array_equal(e.values["envelope_violation@v010"], metrics.envelope_violation(r10, ENV["target"]))
    assert e.converged.all().all() and list(e.converged.columns) == ["v010", "v005"]


def test_results_do_not_depend_on_the_chunk_size_and_progress_counts_every_design(batch):
    seen = []
    a = evaluate_outputs(batch, OUTS, excitations=EXC, envelopes=ENV, chunk_size=3, progress=seen.append)
    b = evaluate_outputs(batch, OUTS, excitations=EXC, envelopes=ENV, chunk_size=2048)
    # equal to round-off (numpy's vectorised trapezoid sums rows of a chunk in a layout-dependent order)
    pd.testing.assert_frame_equal(a.values, b.values, check_exact=False, rtol=1e-12)
    assert sum(seen) == ev.work_units(len(batch), OUTS) == 2 * len(batch)
    assert seen == [3, 3, 1, 3, 3, 1]


def test_a_failed_solve_gives_nan_and_is_counted(batch, monkeypatch):
    real = ev.outputs.simulate

    def failing(designs, excitation, solver, **options):
        res = real(designs, excitation, solver, **options)
        res.converged[:] = np.arange(res.n) != 1  # design 1 "did not converge"
        return res

    monkeypatch.setattr(ev.outputs, "simulate", failing)
    e = evaluate_outputs(batch, OUTS[:2], excitations=EXC)
    assert np.isnan(e.values.iloc[1]).all() and np.isfinite(e.values.drop(index=1)).all().all()
    miss = e.missing().set_index("output")
    assert (miss["not_converged"] == 1).all() and (miss["valid"] == len(batch) - 1).all()


def test_catalogue_lists_every_loop_metric_the_envelope_and_the_pantograph_outputs():
    cat = ev.output_catalogue()
    assert set(metrics.CATALOGUE) <= set(cat)
    assert {"envelope_violation", "lowering_time", "touchdown_velocity"} <= set(cat)
    table = ev.catalogue_table()
    assert list(table.columns) == ["output", "unit", "source", "needs", "definition"]
    assert (table["definition"].str.len() > 10).all()


@pytest.mark.parametrize("spec, match", [
    (OutputSpec("peak_extension_forse", "v010"), "did you mean 'peak_extension_force'"),
    (OutputSpec("peak_extension_force"), "needs an excitation"),
    (OutputSpec("peak_extension_force", "v999"), "unknown excitation 'v999'"),
    (OutputSpec("envelope_violation", "v010"), "needs an envelope"),
    (OutputSpec("energy_per_cycle", "v010", envelope="target"), "takes no envelope"),
])
def test_bad_output_requests_are_refused(batch, spec, match):
    with pytest.raises(InputError, match=match):
        evaluate_outputs(batch, [spec], excitations=EXC, envelopes=ENV)


def test_duplicate_columns_are_refused(batch):
    with pytest.raises(InputError, match="distinct"):
        evaluate_outputs(batch, [OUTS[0], OUTS[0]], excitations=EXC)


def test_pantograph_outputs_come_from_lowering_metrics(batch):
    import workbench.pantograph as pantograph

    outs = [OutputSpec("lowering_time"), OutputSpec("touchdown_velocity"), OutputSpec("peak_extension_force", "v010")]
    seen = []
    e = evaluate_outputs(batch[:3], outs, excitations=EXC, pantograph_options={"t_end": 5.0}, progress=seen.append)
    direct = pantograph.lowering_metrics(batch[:3], t_end=5.0)
    ok = direct["converged"].to_numpy()
    np.testing.assert_array_equal(e.values["lowering_time"].to_numpy(),
                                  np.where(ok, direct["lowering_time_s"].to_numpy(), np.nan))
    np.testing.assert_array_equal(e.values["touchdown_velocity"].to_numpy(),
                                  np.where(ok, direct["touchdown_velocity_m_s"].to_numpy(), np.nan))
    assert list(e.converged.columns) == ["v010", ev.LOWERING]
    assert sum(seen) == ev.work_units(3, outs) == 6
    assert np.all(e.values["lowering_time"].to_numpy()[ok] > 0)


def test_loop_band_quantiles_equal_a_direct_computation_on_the_selected_rows(batch):
    exc = EXC["v010"]
    rows = np.array([True, False, True, True, False, True, True])
    band = LoopBand(exc, bins=20, rows=rows)
    evaluate_outputs(batch, OUTS[:1], excitations=EXC, chunk_size=3,
                     on_chunk=lambda name, res, first: band.update(res, first))
    assert band.designs == rows.sum() and band.failed == 0
    got = band.quantiles([0.05, 0.5, 0.95])
    res = simulate(batch, exc, "dynamic")
    ext = exc.v > 0
    x = exc.x[ext]
    edges = np.linspace(-np.abs(exc.x).max(), np.abs(exc.x).max(), 21)
    k = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, 19)
    means = np.array([[res.force[i, ext][k == b].mean() for b in range(20)] for i in np.flatnonzero(rows)])
    want = np.quantile(means, [0.05, 0.5, 0.95], axis=0)
    g = got[got["branch"] == "extension"]
    for j, q in enumerate(("q5", "q50", "q95")):
        np.testing.assert_allclose(g[q].to_numpy(), want[j], rtol=1e-12, atol=1e-9)  # round-off only
    # memory: the band keeps (designs, bins) per branch, never the histories
    assert band.binned("extension").shape == (rows.sum(), 20)


def test_interpolated_cushion_onset_is_the_fine_sampled_one_between_samples():
    """Same definition as metrics.cushion_onset, without the sample-grid steps: at 1000 samples per
    cycle it lies within one fine spacing below cushion_onset at 16,000 samples (the first sample
    past the crossing, 0.0097 mm apart), agrees with itself at 16,000 samples within 0.003 mm, and
    moves smoothly with the hole position s1 (no steps)."""
    ref = reference_design().with_options(shielding="partial")
    b = make_batch(ref, {"s1": 21e-3 + np.linspace(-0.1e-3, 0.1e-3, 9)})
    coarse = simulate(b, sinusoid(amplitude=24.619e-3, velocity_amplitude=0.1, samples_per_cycle=1000))
    fine = simulate(b, sinusoid(amplitude=24.619e-3, velocity_amplitude=0.1, samples_per_cycle=16000))
    xi = metrics.cushion_onset_interpolated(coarse)
    spacing = 2 * np.pi * 24.619e-3 / 16000
    gap = metrics.cushion_onset(fine) - xi
    assert np.all(gap >= -2e-6) and np.all(gap <= spacing + 2e-6)
    np.testing.assert_allclose(xi, metrics.cushion_onset_interpolated(fine), atol=3e-6)
    steps = np.diff(xi)
    assert np.all(steps < 0) and steps.max() / steps.min() < 1.5  # s1 up -> holes earlier -> onset earlier
    e = evaluate_outputs(b, [OutputSpec("cushion_onset_interpolated", "v010")], excitations=EXC)
    assert np.isfinite(e.values.iloc[:, 0]).all()


def test_the_metrics_only_simulation_gives_the_figures_of_the_full_histories(batch):
    # evaluate_outputs stores the last cycle only and no chamber histories: every loop
    # output, envelope violation and F-x band of a two-cycle excitation equals the full run's
    two = sinusoid(amplitude=24.619e-3, velocity_amplitude=0.10, cycles=2, samples_per_cycle=300)
    outs = [OutputSpec("peak_extension_force", "two"), OutputSpec("energy_per_cycle", "two"),
            OutputSpec("max_compression_chamber_pressure", "two"),
            OutputSpec("envelope_violation", "two", envelope="target")]
    band = LoopBand(two, bins=15)
    e = evaluate_outputs(batch, outs, excitations={"two": two}, envelopes=ENV, bands={"two": band})
    full = simulate(batch, two, "dynamic")
    assert full.force.shape[1] == two.samples  # the reference keeps both cycles
    want = metrics.evaluate(full, ["peak_extension_force", "energy_per_cycle", "max_compression_chamber_pressure"])
    for name, w in want.items():
        np.testing.assert_allclose(e.values[f"{name}@two"], w, rtol=1e-12, err_msg=name)
    np.testing.assert_allclose(e.values["envelope_violation@two"], metrics.envelope_violation(full, ENV["target"]),
                               rtol=1e-12)
    direct = LoopBand(two, bins=15)
    direct.update(full)
    for branch in ("extension", "compression"):
        np.testing.assert_allclose(band.binned(branch), direct.binned(branch), rtol=1e-12)

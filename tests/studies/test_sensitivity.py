"""The sensitivity study end to end: study-file checks, the CLI on broken files, determinism, physics."""

import contextlib
import io
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from workbench import studies
from workbench.cli import main
from workbench.errors import StudyFileError

ROOT = Path(__file__).resolve().parents[2]

SMALL = """\
kind: sensitivity
name: small_sobol
seed: 4242
design: {base: J6H36-02-00, shielding: partial}
solver: dynamic
chunk_size: 64
excitations:
  v010: {amplitude_m: 24.619e-3, velocity_amplitude_m_s: 0.10, samples_per_cycle: 300}
  v005: {amplitude_m: 24.619e-3, velocity_amplitude_m_s: 0.05, samples_per_cycle: 200}
parameters:
  d0:  {distribution: normal, tolerance: 0.02, unit: mm, provenance: "test: drill tolerance"}
  d1:  {distribution: normal, tolerance: 0.03, unit: mm}
  Cd1: {distribution: uniform, relative_tolerance: 0.1}
  Cd2: {distribution: uniform, relative_tolerance: 0.1}
  h1:  {distribution: truncnormal, tolerance: 0.015, sigmas: 2, unit: mm}
  T:   {bounds: [20, 70], unit: degC}
outputs:
  - peak_extension_force
  - compression_plateau@v010
  - energy_per_cycle@v010
  - envelope_violation
envelopes:
  target:
    points: [[-24.6, null, 1.0], [6.0, null, 1.0], [12.0, null, 35.0], [24.6, null, 35.0]]
limits:
  - {output: peak_extension_force@v010, max: 34, unit: kN}
method: {name: sobol, N: 64, bootstrap: 50}
uncertainty:
  band: {bins: 30, max_designs: 100}
write_samples: true
"""


def write(tmp_path, text, name="study.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def edited(**changes):
    data = yaml.safe_load(SMALL)
    for path, value in changes.items():
        node = data
        keys = path.split("__")
        for k in keys[:-1]:
            node = node[int(k)] if isinstance(node, list) else node[k]
        if value is DELETE:
            del node[keys[-1]]
        else:
            node[keys[-1]] = value
    return yaml.safe_dump(data, sort_keys=False)


DELETE = object()


# --- the shipped studies ------------------------------------------------------------------------
def test_the_shipped_sensitivity_studies_validate():
    module, config = studies.load_study(ROOT / "studies" / "j6h36_sobol.yaml")
    assert config.method.name == "sobol" and config.method.N & (config.method.N - 1) == 0
    assert set(config.parameters) >= {"d0", "d1", "d2", "d3", "d4", "s1", "ds1", "ds2", "h1", "h5", "T", "eps0",
                                      "Cd1", "Cd2"}
    lowering = ROOT / "studies" / "j6h36_sobol_lowering.yaml"
    studies.load_study(lowering)


def test_the_shipped_sobol_limits_are_met_by_the_nominal_design():
    """A worked example: the probability of breaking a limit is about the tolerances, so the nominal
    design meets every limit of j6h36_sobol.yaml (nominal plateau 302 N against 150-700 N, peak 31.6
    kN against 38 kN, onset 10.75 mm in 10.6-11.0 mm, open-holes force 333 N against 400 N)."""
    import workbench.evaluation as ev
    from workbench.studies.sensitivity.schema import build_plan

    path = ROOT / "studies" / "j6h36_sobol.yaml"
    _, config = studies.load_study(path)
    plan = build_plan(config, path)
    assert plan.limits
    outputs = [o for o in plan.outputs if o.column in {lim.output for lim in plan.limits}]
    nominal = ev.evaluate_outputs(plan.base, outputs, excitations=plan.excitations, envelopes=plan.envelopes,
                                  solver=config.solver).values.iloc[0]
    for lim in plan.limits:
        value = nominal[lim.output]
        assert (lim.low is None or value >= lim.low) and (lim.high is None or value <= lim.high), (lim, value)


# --- study-file checks: file, key path, value, suggestion ------------------------------------------
@pytest.mark.parametrize("text, key, value_or_hint", [
    (SMALL.replace("  d1:  {", "  d1x: {"), "parameters.d1x", "did you mean 'd1'"),
    (SMALL.replace("bounds: [20, 70]", "bounds: [70, 20]"), "parameters.T", "bounds[0] < bounds[1]"),
    (SMALL.replace("N: 64", "N: 100"), "method.N", "power of two"),
    (SMALL.replace("{name: sobol, N: 64, bootstrap: 50}", "{name: morris, second_order: true}"), "method",
     "second-order indices need the sobol method"),
    (SMALL.replace("{name: sobol, N: 64, bootstrap: 50}", "{name: sobol, N: 64, trajectories: 10}"), "method",
     "morris method only"),
    (SMALL.replace("seed: 4242", "seed: 0"), "seed", "SALib treats seed 0"),
    (SMALL.replace("compression_plateau@v010", "compresion_plateau@v010"), "outputs[1]",
     "did you mean 'compression_plateau'"),
    (SMALL.replace("energy_per_cycle@v010", "energy_per_cycle@v999"), "outputs[2]", "unknown excitation 'v999'"),
    (SMALL.replace("output: peak_extension_force@v010", "output: peak_force@v010"), "limits[0].output",
     "unknown output column"),
    (SMALL.replace("max: 34, unit: kN", "max: 34, unit: mm"), "limits[0].unit", "is in 'N'"),
    (SMALL.replace("bounds: [20, 70], unit: degC", "bounds: [20, 70], unit: mm"), "parameters.T.unit", "degC"),
    (SMALL.replace("tolerance: 0.02, unit: mm, provenance", "tolerance: 2.0, unit: mm, provenance"),
     "parameters.d0", "non-physical"),
    (SMALL.replace("relative_tolerance: 0.1}\n  Cd2", "relative_tolerence: 0.1}\n  Cd2"),
     "parameters.Cd1.relative_tolerence", "did you mean 'relative_tolerance'"),
    (SMALL.replace("amplitude_m: 24.619e-3, velocity_amplitude_m_s: 0.10",
                   "amplitude_m: 30.0e-3, velocity_amplitude_m_s: 0.10"), "excitations.v010.amplitude_m", "stroke"),
    (SMALL.replace("method: {name: sobol", "methd: {name: sobol"), "methd", "did you mean 'method'"),
])
def test_inconsistent_study_files_are_refused_naming_file_key_and_value(tmp_path, text, key, value_or_hint):
    p = write(tmp_path, text)
    with pytest.raises(StudyFileError) as err:
        studies.load_study(p)
    e = err.value
    assert e.path == str(p)
    assert e.key_path == key, str(e)
    assert value_or_hint in str(e)


def test_parameter_both_fixed_and_varied_is_refused(tmp_path):
    p = write(tmp_path, SMALL.replace("design: {base: J6H36-02-00, shielding: partial}",
                                      "design: {base: J6H36-02-00, shielding: partial, overrides: {T: 45.0}}"))
    with pytest.raises(StudyFileError, match="both fixed"):
        studies.load_study(p)


def test_cli_on_a_broken_study_exits_2_with_one_clear_line_and_writes_nothing(tmp_path):
    p = write(tmp_path, SMALL.replace("  d0:  {", "  d00: {"))
    out = tmp_path / "reports" / "small"
    before = sorted(tmp_path.rglob("*"))
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(["run", str(p), "--out", str(out)])
    text = err.getvalue()
    assert code == 2
    assert str(p) in text and "parameters.d00" in text and "'d00'" in text and "did you mean 'd0'" in text
    assert "Traceback" not in text and text.count("\n") == 1
    assert sorted(tmp_path.rglob("*")) == before and not out.exists()


# --- running it ---------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def two_runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("sens")
    study = write(tmp, SMALL)
    opts = {"progress": False}
    with pytest.warns(Warning):  # N = 64 is small: the study warns about wide intervals
        a = studies.run_study(study, tmp / "a", opts)
    b = studies.run_study(study, tmp / "b", opts)
    return a, b


def test_same_file_and_seed_give_byte_identical_csv_tables(two_runs):
    a, b = two_runs
    csvs = sorted(p.name for p in a.glob("*.csv"))
    assert {"sobol_indices.csv", "sobol_convergence.csv", "uncertainty.csv", "fx_band.csv", "limits.csv",
            "ranking.csv", "parameters.csv", "outputs.csv", "failures.csv", "samples.csv",
            "design_parameters.csv", "output_catalogue.csv"} <= set(csvs)
    assert csvs == sorted(p.name for p in b.glob("*.csv"))
    for name in csvs:
        assert (a / name).read_bytes() == (b / name).read_bytes(), name


def test_report_has_the_tables_figures_and_explanations(two_runs):
    out, _ = two_runs
    for name in ("report.md", "report.html", "fx_band.png", "histograms.png", "sobol_indices.md",
                 "indices.png", "convergence.png",
                 "output_catalogue.md"):
        assert (out / name).exists(), name
    md = (out / "report.md").read_text()
    for phrase in ("## Sobol' indices", "## Convergence of the indices", "## Uncertainty propagation",
                   "### Band of F-x loops", "### Probability of breaking a limit", "## Numerical failures",
                   "## Assumptions", "Solver: `dynamic`", "test: drill tolerance", "## Warnings"):
        assert phrase in md, phrase
    idx = pd.read_csv(out / "sobol_indices.csv")
    assert len(idx) == 5 * 6 and set(idx["parameter"]) == {"d0", "d1", "Cd1", "Cd2", "h1", "T"}
    conv = pd.read_csv(out / "sobol_convergence.csv")
    assert sorted(conv["N"].unique()) == [8, 16, 32, 64]
    unc = pd.read_csv(out / "uncertainty.csv").set_index("output")
    assert (unc["valid"] + unc["missing"] == 2 * 64).all()  # the A and B rows
    assert unc.loc["peak_extension_force@v010", "unit"] == "kN"
    assert unc.loc["peak_extension_force@v010", "q5"] < unc.loc["peak_extension_force@v010", "q95"]
    assert "The loops of 100 sampled designs" in md  # band.max_designs
    samples = pd.read_csv(out / "samples.csv")
    assert len(samples) == 64 * 8 and {"d0", "T", "peak_extension_force@v010"} <= set(samples.columns)
    band = pd.read_csv(out / "fx_band.csv")
    ext = band[band["branch"] == "extension"]
    assert (ext["q5_kN"] <= ext["q50_kN"] + 1e-12).all() and (ext["q50_kN"] <= ext["q95_kN"] + 1e-12).all()
    lim = pd.read_csv(out / "limits.csv")
    assert 0 <= lim.loc[0, "probability"] <= 1 and lim.loc[0, "ci_low"] <= lim.loc[0, "probability"]
    # the limit is said in words with the counts of the table
    assert f"above its maximum 34 kN in {lim.loc[0, 'broken']} of {lim.loc[0, 'valid']} samples" in md


def test_output_table_units_agree_with_the_definitions(two_runs):
    """Each output's SI unit is the one its definition states; the display unit is the one of the
    uncertainty and limit tables."""
    out, _ = two_runs
    outputs = pd.read_csv(out / "outputs.csv", keep_default_na=False).set_index("output")
    unc = pd.read_csv(out / "uncertainty.csv").set_index("output")
    for col, row in outputs.iterrows():
        assert row["definition"].rstrip(".").endswith(f"[{row['si_unit']}]") or f"[{row['si_unit']}]" in \
            row["definition"], (col, row["definition"])
        assert unc.loc[col, "unit"] == row["display_unit"], col
    assert outputs.loc["peak_extension_force@v010", ["si_unit", "display_unit"]].tolist() == ["N", "kN"]


def test_physics_inlet_holes_do_not_act_in_compression(two_runs):
    """In compression the rod orifices carry no flow (eqs. 14-18: d0 and the shim valve only), so the
    total index of the inlet-hole diameter d1 on the compression plateau is zero within its interval."""
    out, _ = two_runs
    idx = pd.read_csv(out / "sobol_indices.csv").set_index(["output", "parameter"])
    row = idx.loc[("compression_plateau@v010", "d1")]
    assert abs(row["ST"]) <= max(row["ST_conf"], 0.01)
    # ... while d0, Cd1 (the d0 orifice) and Cd2 (the valve) carry it
    plateau = idx.loc["compression_plateau@v010"]
    assert set(plateau.sort_values("ST", ascending=False).index[:3]) == {"d0", "Cd1", "Cd2"}
    # and the peak extension force is set by d0 and Cd1 (only d0 is left beyond the last hole)
    peak = idx.loc["peak_extension_force@v010"]
    assert set(peak.sort_values("ST", ascending=False).index[:2]) <= {"d0", "Cd1", "T"}
    assert peak.loc["d1", "ST"] < 0.05


def test_morris_study_runs_and_ranks(tmp_path):
    text = SMALL.replace("method: {name: sobol, N: 64, bootstrap: 50}", "method: {name: morris, trajectories: 8}")
    text = text.replace("limits:\n  - {output: peak_extension_force@v010, max: 34, unit: kN}\n", "")
    out = studies.run_study(write(tmp_path, text), tmp_path / "m", {"progress": False})
    mor = pd.read_csv(out / "morris_indices.csv")
    assert len(mor) == 5 * 6 and (mor["mu_star"] >= 0).all()
    top = mor[mor["output"] == "peak_extension_force@v010"].sort_values("rank")["parameter"].iloc[0]
    assert top in {"d0", "Cd1"}
    assert "## Morris screening" in (out / "report.md").read_text()


def test_morris_with_limits_is_refused(tmp_path):
    text = SMALL.replace("method: {name: sobol, N: 64, bootstrap: 50}", "method: {name: morris, trajectories: 8}")
    with pytest.raises(StudyFileError, match="needs the sobol method"):
        studies.load_study(write(tmp_path, text))


def test_no_band_and_the_quasi_static_solver(tmp_path):
    text = SMALL.replace("band: {bins: 30, max_designs: 100}", "band: null").replace(
        "solver: dynamic", "solver: quasi_static").replace(
        "N: 64", "N: 16").replace("limits:\n  - {output: peak_extension_force@v010, max: 34, unit: kN}\n", "")
    out = studies.run_study(write(tmp_path, text), tmp_path / "nb", {"progress": False})
    assert (out / "uncertainty.csv").exists() and not (out / "fx_band.csv").exists()
    assert np.isfinite(pd.read_csv(out / "sobol_indices.csv")["ST"]).all()
    assert "Solver: `quasi_static`" in (out / "report.md").read_text()


LOWERING = """\
kind: sensitivity
seed: 77
design: {base: J6H36-02-00, shielding: partial}
excitations:
  v010: {amplitude_m: 24.619e-3, velocity_amplitude_m_s: 0.10, samples_per_cycle: 200}
parameters:
  d0:  {values: [0.55, 0.6, 0.65], unit: mm}
  T:   {bounds: [20, 70], unit: degC}
  Cd1: {distribution: uniform, relative_tolerance: 0.1}
outputs: [lowering_time, touchdown_velocity, peak_extension_force@v010]
limits:
  - {output: touchdown_velocity, max: 2.0}
pantograph: {t_end: 6.0}
method: {name: sobol, N: 8, bootstrap: 20, convergence: false}
uncertainty: {band: null}
"""


def test_lowering_outputs_from_the_pantograph_model(tmp_path):
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        out = studies.run_study(write(tmp_path, LOWERING, "lowering.yaml"), tmp_path / "low", {"progress": False})
    idx = pd.read_csv(out / "sobol_indices.csv")
    fail = pd.read_csv(out / "failures.csv").set_index("output")
    assert fail.loc["lowering_time", "designs"] == 8 * 5
    # the pantograph's own convergence flags are honoured: missing values are counted, never analysed
    used = fail.loc["lowering_time", "used"]
    assert used + fail.loc["lowering_time", "dropped_from_analysis"] == 8
    assert ("lowering_time" in set(idx["output"])) == (used >= 8)  # SALib needs 8 complete blocks
    unc = pd.read_csv(out / "uncertainty.csv").set_index("output")
    assert 1.0 < unc.loc["lowering_time", "q50"] < 5.0  # seconds: the throttled exhaust lowers in a few
    assert (out / "limits.csv").exists()
    md = (out / "report.md").read_text()
    assert "workbench.pantograph.lowering_metrics" in md and "{'t_end': 6.0}" in md


# --- the Result and the report items -------------------------------------------------------
TINY = """\
kind: sensitivity
seed: 31
design: {base: J6H36-02-00, shielding: partial, overrides: {T: 30.0}}
chunk_size: 16
excitations:
  v010: {amplitude_m: 24.619e-3, velocity_amplitude_m_s: 0.10, samples_per_cycle: 200}
parameters:
  d0:  {distribution: normal, tolerance: 0.02, unit: mm}
  Cd1: {distribution: uniform, relative_tolerance: 0.1}
outputs: [peak_extension_force@v010, compression_plateau@v010]
envelopes:
  target:
    points: [[-24.6, null, 1.0], [6.0, null, 1.0], [12.0, null, 35.0], [14.0, 20.0, 35.0], [24.6, null, 35.0]]
method: {name: sobol, N: 8, bootstrap: 20, convergence: false, wide_interval: 10.0}
uncertainty:
  band: {bins: 20}
"""


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    """Two executions of a tiny study sharing one evaluation cache: (results, contexts)."""
    from workbench.studies.base import StudyContext
    from workbench.studies.sensitivity import execute

    tmp = tmp_path_factory.mktemp("tiny")
    path = write(tmp, TINY, "tiny.yaml")
    _, config = studies.load_study(path)
    results, contexts = [], []
    for k in range(2):
        ctx = StudyContext(study_path=path, out_dir=tmp / f"out{k}", name="tiny", options={"progress": False},
                           cache_dir=tmp / "cache")
        results.append(execute(config, ctx))
        contexts.append(ctx)
    return results, contexts


def test_result_is_frozen_and_the_cache_counts_reused_chunks(tiny):
    import dataclasses

    (first, second), _ = tiny
    with pytest.raises(dataclasses.FrozenInstanceError):
        first.elapsed_s = 0.0
    chunks = -(-first.designs // 16)  # one loop pass, chunk_size 16
    assert (first.cache_chunks_looked_up, first.cache_chunks_reused) == (chunks, 0)
    assert (second.cache_chunks_looked_up, second.cache_chunks_reused) == (chunks, chunks)
    pd.testing.assert_frame_equal(first.analysis.outputs, second.analysis.outputs, check_exact=True)


def test_report_says_how_many_chunks_came_from_the_cache(tiny):
    from workbench.studies.sensitivity import report

    (first, second), (ctx1, ctx2) = tiny
    for result, ctx in ((first, ctx1), (second, ctx2)):
        report.write(result, ctx)
    n = second.cache_chunks_looked_up
    assert f"{n} of the {n} chunks of loop evaluations were reused from the evaluation cache" in \
        (ctx2.out_dir / "report.md").read_text()
    assert f"None of the {n} chunks" in (ctx1.out_dir / "report.md").read_text()


def test_title_names_the_values_the_study_changed(tiny):
    from workbench.studies.sensitivity import report

    (result, _), (ctx, _) = tiny
    base_T = float(result.plan.unmodified.value("T")[0])
    assert result.design_changes == {"T": (30.0, base_T)} and base_T != 30.0
    expected = f"Sensitivity study: tiny — J6H36-02-00 with T = 30 degC (base {base_T:.4g} degC)"
    assert report.title(result, ctx) == expected


def test_fx_band_figure_draws_the_target_envelope_without_rescaling(tiny):
    from workbench.studies.sensitivity import report

    (result, _), _ = tiny
    fig = report.band_figure(result, "test")
    ax = fig.axes[0]
    labels = [c.get_label() for c in ax.collections] + [line.get_label() for line in ax.lines]
    assert "envelope target (extension)" in labels
    # the unbounded sides (1e12 N) are clipped to the data: the force axis stays within the loops' scale
    lo, hi = ax.get_ylim()
    peak_kN = result.band["q95"].max() * 1e-3
    assert -5 < lo < 0 < peak_kN < hi < 2 * max(peak_kN, 35.0)
    # the finite bounds are drawn as lines in kN: the 1 kN of the open holes and the 35 kN ceiling
    drawn = [line for line in ax.lines if line.get_color() == "tab:green"]
    y = np.concatenate([np.asarray(line.get_ydata(), float) for line in drawn])
    assert np.isclose(y, 1.0).any() and np.isclose(y, 35.0).any() and np.nanmax(y) <= hi


@pytest.mark.slow
@pytest.mark.parametrize("stem", ["j6h36_sobol", "j6h36_sobol_lowering"])
def test_shipped_studies_do_not_warn_about_their_own_settings_and_their_comments_hold(tmp_path, stem):
    import re
    import warnings

    from workbench.sensitivity.methods import SensitivityWarning

    path = ROOT / "studies" / f"{stem}.yaml"
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", SensitivityWarning)
        out = studies.run_study(path, tmp_path / stem, {"progress": False})
    wide = [str(w.message) for w in caught if "still wide" in str(w.message) or "negative beyond" in str(w.message)]
    assert not wide
    text = path.read_text()
    if stem == "j6h36_sobol_lowering":
        # the comment's count of runs flagged at 1 ms is what the pantograph model gives on the study's
        # designs, and after the repeat at half the step none is left out of the analysis
        n = re.search(r"none of the (\d+) quick-exhaust lowerings is flagged", text).group(1)
        fail = pd.read_csv(out / "failures.csv").set_index("output").loc["lowering_time"]
        assert fail["not_converged"] == 0 and fail["designs"] == int(n)
        from workbench.damper import make_batch
        from workbench.pantograph.raise_lower import simulate as lower_once
        from workbench.sensitivity.methods import sobol_samples
        from workbench.studies.sensitivity.schema import build_plan

        _, config = studies.load_study(path)
        plan = build_plan(config, path)
        _, samples = sobol_samples(plan.names, plan.distributions, config.method.N, seed=config.seed)
        batch = make_batch(plan.base, {c: samples[c].to_numpy() for c in samples.columns})
        flagged = int((~lower_once(batch, "lowering", **config.pantograph.keyword_arguments()).converged).sum())
        assert flagged == 0


def test_next_step_without_limits_does_not_say_they_hold(tiny):
    """A study with no limits (and narrow intervals) is told to set them, not that "every limit holds"."""
    import dataclasses

    from workbench.studies.sensitivity.summary import summary

    (first, _), _ = tiny
    plain = dataclasses.replace(first, analysis=dataclasses.replace(first.analysis, warnings=[]),
                                limit_probabilities=None)
    step = summary(plain).next_step
    assert "limit holds" not in step and "`limits:`" in step

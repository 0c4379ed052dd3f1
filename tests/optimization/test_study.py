"""The optimize study kind end to end: schema errors, a small run with its report, a worker."""

import copy
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from workbench.damper import load_design
from workbench.errors import StudyFileError
from workbench.studies import load_study, run_study
from workbench.studies.optimize import Problem

ROOT = Path(__file__).resolve().parents[2]


def small_study(tmp_path, *, trials=100, extra=""):
    text = (ROOT / "studies" / "j6h36_redesign.yaml").read_text()
    text = re.sub(r"(?m)^  trials: \d+", f"  trials: {trials}", text, count=1)
    # the local stage is the seeds benchmark's (benchmarks/bench_redesign_seeds.py) and refine's tests'
    text = text.replace("local: {enabled: true", "local: {enabled: false")
    text = text.replace("samples_per_cycle: 2000", "samples_per_cycle: 500")
    text = text.replace("csv: data/", f"csv: {ROOT / 'studies' / 'data'}/")
    text = text.replace("storage: null", f"storage: {tmp_path / 'opt.journal'}")
    text = text.replace("candidates: 12", "candidates: 4").replace("count: 3", "count: 2")
    text = text.replace("proposal_samples: 512 ", "proposal_samples: 128 ")
    # the yield multiplies each trial by its copies: the tests that need it as an objective or a
    # constraint set it themselves (the report-level yield of the proposals stays)
    # likewise a pantograph limit puts a lowering per copy into the sign-off yield: the tests that
    # need one add it
    text = "".join(line for line in text.splitlines(keepends=True)
                   if not line.lstrip().startswith(("min_yield:", "- {output: yield",
                                                    "- {output: touchdown_velocity")))
    path = tmp_path / "redesign.yaml"
    path.write_text(text + extra)
    return path


def test_default_study_is_valid_and_the_baseline_violates_its_envelope(tmp_path):
    path = ROOT / "studies" / "j6h36_redesign.yaml"
    _, config = load_study(path)
    assert config.kind == "optimize" and [o.output for o in config.objectives] == [
        "envelope_violation", "yield", "lowering_time"]  # the shipped search maximises the yield
    problem = Problem(config, path)
    # the optuna study name (the journal a run resumes) follows the search problem only: report-only
    # tolerance settings leave it alone, the search's copies or a changed constraint give a new one
    import yaml

    data = yaml.safe_load(path.read_text())
    names = {}
    for label, edit in (("as shipped", lambda d: None),
                        ("report only", lambda d: d["tolerances"].update(proposal_samples=1024)),
                        ("search copies", lambda d: d["tolerances"].update(samples=64)),
                        ("clearance", lambda d: d["constraints"].update(working_point_clearance_m=1.0e-3))):
        d = copy.deepcopy(data)
        edit(d)
        for env in d["envelopes"]:
            env["csv"] = str(path.parent / env["csv"])
        other = tmp_path / f"{label.replace(' ', '_')}.yaml"
        other.write_text(yaml.safe_dump(d))
        names[label] = Problem(load_study(other)[1], other).study_name()
    assert names["report only"] == names["as shipped"]
    assert len({names["as shipped"], names["search copies"], names["clearance"]}) == 3
    out = problem.evaluator.evaluate_designs(problem.expand(problem.baseline), 1)  # search resolution
    # the baseline's cushion (27-32 kN over 14-19 mm) is above the target's 20 kN on every condition
    ext = [out.details[f"violation:extension_v010|c{j}"].iloc[0] for j in range(len(config.robust.conditions))]
    assert min(ext) > 1000.0
    assert out.details["violation:compression_v010|c0"].iloc[0] == 0.0  # its compression plateau meets it
    # and its chamber pressure (about 40 MPa) is above the study's 35 MPa limit
    k = problem.evaluator.constraint_names.index("chamber_pressure")
    assert out.constraints[0, k] > 0.0 and out.details["max_pressure_Pa"].iloc[0] > 3.5e7
    assert not out.feasible[0]


@pytest.mark.parametrize("edit, key", [
    (("d0:             {low", "d00:            {low"), "variables"),
    (("branch: compression, csv", "branch: compression, excitation2: x, csv"), "envelopes"),
    (("{output: lowering_time}", "{output: lowering_tim}"), "objectives"),
])
def test_broken_study_files_name_the_key(tmp_path, edit, key):
    path = small_study(tmp_path)
    path.write_text(path.read_text().replace(*edit))
    with pytest.raises(StudyFileError) as err:
        load_study(path)
    assert key in str(err.value)


def test_small_run_writes_proposals_and_a_worker_joins(tmp_path, capfd):
    path = small_study(tmp_path)
    out = run_study(path, tmp_path / "report")
    for name in ("report.md", "report.html", "pareto.csv", "proposals.csv", "robust_set.csv", "trials.csv",
                 "convex_seed.csv", "history.png", "pareto.png", "fx_loops_v010.png", "lowering.csv",
                 "search_stats.csv", "signoff.csv", "designs/P1.yaml"):
        assert (out / name).exists(), name
    err = capfd.readouterr().err
    assert "optimize: 100/100 trials" in err  # progress on stderr, the last line at the end
    text = (out / "report.md").read_text()
    pareto = pd.read_csv(out / "pareto.csv")
    assert f"{len(pareto)} feasible non-dominated trials" in text  # the count is what the CSV holds
    # the baseline's chamber pressure above the study's limit is said in words, with its value
    signoff = pd.read_csv(out / "signoff.csv").set_index("criterion")
    row = signoff.loc["peak chamber pressure at v010 (worst condition)"]
    assert row["baseline"] > row["limit_max"] == 35e6  # the study's own limit, not the design's rating
    assert (f"The baseline is outside the study's limit on peak chamber pressure at v010 (worst condition): "
            f"{row['baseline'] / 1e6:.4g} MPa") in text
    # the yield: one row per design as stated, one per proposal and halved tolerance; on the sign-off table
    yields = pd.read_csv(out / "yield.csv", keep_default_na=False)
    stated = yields[yields["halved"] == ""].set_index("design")
    assert list(stated.index) == ["baseline", "P1", "P2"] and (stated["samples"] == 128).all()
    assert stated.loc["baseline", "yield"] == 0.0  # the baseline misses the envelope: no copy passes
    assert (stated["yield"] == stated["passed"] / 128).all()
    row = signoff.loc["manufacturing-tolerance yield"]
    assert row["P1"] == pytest.approx(stated.loc["P1", "yield"])
    assert len(yields) == 3 + 2 * 4  # 4 tolerances halved for each of the 2 proposals
    sob = pd.read_csv(out / "tolerance_sobol.csv")
    assert set(sob["tolerance"]) <= {"d0", "inlet_diameter", "inlet_position", "shim_thickness"}
    assert (sob["samples_outside"] <= sob["samples"]).all()
    for lab, g in sob.groupby("design"):  # a proposal no tolerance moves out of the envelope is said so
        said = f"- {lab}: the loop stays inside the envelope" in text
        assert said == (g["samples_outside"].iloc[0] == 0)
    # one yield per design: the sign-off's, in percent with its interval and copies, in every table
    props = pd.read_csv(out / "proposals.csv").set_index("design")
    p1 = next(i for i in props.index if i.startswith("P1 "))
    assert props.loc[p1, "yield [%]"] == pytest.approx(100 * stated.loc["P1", "yield"])
    assert props.loc[p1, "yield copies"] == 128 and "yield" not in props.columns
    # no sign-off row calls a difference within its threshold better or worse
    assert signoff["threshold"].notna().all()
    for lab in ("P1", "P2"):
        diff = (signoff[lab] - signoff["baseline"]).abs()
        changed = signoff[f"{lab} vs baseline"].isin(["better", "worse"])
        assert (diff[changed] > signoff["threshold"][changed]).all()
        assert (signoff[f"{lab} vs baseline"][diff <= signoff["threshold"]] == "same").all()
    assert "this study sets 35 MPa, not the design's rated pressure of 25 MPa" in text
    fam = pd.read_csv(out / "families.csv")
    assert len(fam) >= 2 and set(fam["proposal"]) >= {0, 1}
    # every criterion on which P1 is worse than the baseline has its sentence
    for crit in signoff.index[signoff["P1 vs baseline"] == "worse"]:
        assert f"P1 is worse than the baseline on {crit}:" in text
    trials = pd.read_csv(out / "trials.csv")
    assert len(trials) == 100 and (trials["origin"] == "convex_seed").sum() == 1
    props = pd.read_csv(out / "proposals.csv")
    assert props["design"].iloc[0] == "baseline" and not props["feasible"].iloc[0]
    assert props.iloc[0]["envelope_violation[worst]"] > 1000.0  # the baseline misses the target
    text = (out / "report.md").read_text()
    assert "against the baseline" in text and "set_constraint" in text
    # a worker joins the same journal and adds trials; a second run resumes without repeating them
    from workbench.studies import optimize

    module, config = load_study(path)
    import optuna

    def n_trials():
        return len(optuna.load_study(study_name=optimize.Problem(config, path).study_name(),
                                     storage=optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(
                                         str(tmp_path / "opt.journal")))).trials)

    optimize.worker(config, path, n_trials=20)
    assert n_trials() == 100  # the budget (search.trials) is the study's, whichever process runs it
    bigger = config.model_copy(update={"search": config.search.model_copy(update={"trials": 120})})
    optimize.worker(bigger, path, n_trials=20)  # a larger budget extends the same study
    assert n_trials() == 120


def test_a_constraint_at_its_bound_is_met_within_the_tolerance():
    """A ligament a round-off short of the minimum wall (the shipped convex seed: 1.7e-15) meets
    it; one short by 1e-6 relative does not."""
    from workbench.optimization import CONSTRAINT_TOLERANCE, Constraints, Evaluator, Objective

    path = ROOT / "studies" / "j6h36_redesign.yaml"
    _, config = load_study(path)
    problem = Problem(config, path)
    point = problem.space.random_points(1, 3)[0]
    point.update({"inlet_count": 3, "inlet_first": 2.0e-3, "inlet_gap_1": 1.0e-3, "inlet_gap_2": 1.0e-3,
                  "inlet_diameter_0": 1.5e-3, "inlet_diameter_1": 0.6e-3, "inlet_diameter_2": 1.5e-3})
    pos, dia = problem.space.holes(point)
    wall = (pos[2] - pos[0]) - (dia[0] + dia[2]) / 2  # holes 0 and 2 share a row (rows = 2)
    values = {}
    for rel in (1e-12, 1e-6):
        ev = Evaluator(problem.space, [Objective("envelope_violation")],
                       Constraints(ligament_min=wall * (1 + rel), ligament_rows=2, stroke_clearance=None),
                       excitations=problem.search_excitations, envelopes=problem.envelopes)
        out = ev.evaluate([point])
        values[rel] = (out.constraints[0, 0], bool(out.feasible[0]))
    assert 1e-12 < CONSTRAINT_TOLERANCE < 1e-6
    assert values[1e-12] == (0.0, True)
    assert values[1e-6][0] == pytest.approx(1e-6, rel=1e-3) and not values[1e-6][1]


@pytest.mark.slow
def test_a_proposal_file_runs_in_the_characteristic_study(tmp_path):
    """designs/P1.yaml loads as a design and the characteristic study draws the loop the redesign
    report drew for P1."""
    path = small_study(tmp_path, trials=60)
    out = run_study(path, tmp_path / "report")
    p1 = load_design(out / "designs" / "P1.yaml")
    props = pd.read_csv(out / "proposals.csv")
    assert props["inlet_positions_mm"].iloc[1] == " ".join(f"{x * 1e3:.1f}" for x in p1.inlet_positions[0])
    study = tmp_path / "char.yaml"
    study.write_text(f"""kind: characteristic
name: p1_characteristic
design: {{base: {out / 'designs' / 'P1.yaml'}}}
excitation: {{amplitude_m: 0.024619, velocity_amplitude_m_s: 0.1, cycles: 1, samples_per_cycle: 500}}
sweep: {{velocity_amplitudes_m_s: [0.1]}}
compare_readings: false
""")
    char = run_study(study, tmp_path / "char")
    loop = pd.read_csv(char / "loop_nominal.csv")
    drawn = pd.read_csv(out / "fx_loops_v010.csv")
    drawn = drawn[drawn["design"] == "P1"]
    tail = loop.tail(len(drawn))
    assert tail["x_m"].to_numpy() == pytest.approx(drawn["x_m"].to_numpy(), abs=1e-12)
    peak = float(drawn["force_N"].abs().max())
    assert tail["force_dynamic_N"].to_numpy() == pytest.approx(drawn["force_N"].to_numpy(), abs=1e-6 * peak)


def test_working_point_clearance_is_the_distance_to_the_nearest_hole_edge():
    from workbench.optimization import working_point_clearances

    pos = np.array([[-1.1e-3, 4.0e-3, np.nan], [0.5e-3, 8.0e-3, np.nan]])
    dia = np.array([[1.2e-3, 1.0e-3, np.nan], [1.2e-3, 1.0e-3, np.nan]])
    # x_w = 1 mm: the first design's nearest edge is at -0.5 mm (1.5 mm away); the second's hole
    # spans -0.1 .. 1.1 mm, over the working point (negative clearance)
    got = working_point_clearances(pos, dia, 1.0e-3)
    assert got == pytest.approx([1.5e-3, -0.1e-3], abs=1e-15)


@pytest.mark.slow
def test_a_limit_bounded_by_the_baseline_and_the_working_point_clearance(tmp_path):
    from workbench.pantograph import lowering_metrics, working_point

    path = small_study(tmp_path)
    import re

    text = re.sub(r"(?m)^  working_point_clearance_m:.*\n", "", path.read_text())  # set once, below
    text = text.replace("  limits:\n", "  working_point_clearance_m: 0.5e-3\n  limits:\n"
                        "    - {output: touchdown_velocity, max: baseline}\n")
    path.write_text(text)
    _, config = load_study(path)
    problem = Problem(config, path)
    # the bound is the baseline's own touchdown velocity, worst over the robust set (hot oil lands
    # hardest), computed here independently
    side, bound = problem.baseline_bounds["touchdown_velocity[max]"]
    direct = float(lowering_metrics(problem.expand(problem.baseline))["touchdown_velocity_m_s"].max())
    assert side == "max" and bound == pytest.approx(direct, rel=1e-9)
    names = problem.evaluator.constraint_names
    assert "working_point" in names and "touchdown_velocity<=max" in names
    out = problem.evaluator.evaluate_designs(problem.expand(problem.baseline), 1)
    assert out.constraints[0, names.index("touchdown_velocity<=max")] == 0.0  # the baseline meets its own bound
    xw = working_point().damper_x
    pos, dia = problem.baseline.inlet_positions[0], problem.baseline.inlet_diameters[0]
    clearance = np.min(np.abs(pos - xw) - dia / 2)
    assert out.details["working_point_clearance_m"].iloc[0] == pytest.approx(clearance, abs=1e-15)
    k = names.index("working_point")
    assert (out.constraints[0, k] <= 0.0) == (clearance >= 0.5e-3)


def test_yield_as_objective_and_constraint_in_one_batch(tmp_path):
    """With `output: yield` and `min_yield`, every point's copies are evaluated and the yield is the
    share that passes; the constraint is the relative shortfall."""
    path = small_study(tmp_path)
    text = path.read_text().replace("  - {output: lowering_time}", "  - {output: yield, direction: maximize}")
    text = text.replace("  samples: 32 ", "  samples: 8 ").replace("tolerances:", "tolerances:\n  min_yield: 0.5")
    path.write_text(text)
    _, config = load_study(path)
    problem = Problem(config, path)
    ev = problem.evaluator
    assert ev.needs_yield and "yield>=min" in ev.constraint_names and ev.objective_names[1] == "yield"
    points = problem.space.random_points(2, 5) + [problem.space.round(p) for p in problem.space.random_points(1, 9)]
    out = ev.evaluate(points)
    y, passed, v = ev.yield_of(problem.space.batch(points, ev.conditions), len(points), with_violation=True)
    assert passed.shape == (3, 8)
    assert out.objectives[:, 1] == pytest.approx(y)
    k = ev.constraint_names.index("yield>=min")
    # the relative shortfall, and for a drawing short of the yield how far its copies are from the
    # envelope (mean worst violation v [N], as v / (v + 1 kN)): a way towards it for the sampler
    near = np.where(np.isfinite(v), v / (v + 1000.0), 1.0)
    want = np.where(y < 0.5, (0.5 - y) / 0.5 + near, (0.5 - y) / 0.5)
    assert out.constraints[:, k] == pytest.approx(want)
    assert ((out.constraints[:, k] <= 0) == (y >= 0.5)).all()


def test_the_search_yield_leaves_pantograph_limits_to_the_drawing_and_the_signoff_counts_them(tmp_path):
    """In the search, a copy is judged on the damper's criteria (no lowering per copy); the drawing
    itself is held to the touchdown limit, and the sign-off yield (system limits on) counts it on
    every copy: with a bound no lowering meets, every copy fails there and none in the search."""
    path = small_study(tmp_path)
    text = path.read_text().replace("  limits:\n", "  limits:\n    - {output: touchdown_velocity, max: 0.01}\n")
    path.write_text(text.replace("  samples: 32 ", "  samples: 4 "))
    _, config = load_study(path)
    problem = Problem(config, path)
    ev = problem.evaluator
    assert ev.pantograph_limit_names() == {"touchdown_velocity<=max"}
    designs = problem.expand(problem.baseline)
    calls = []
    run = ev._pantograph_values
    ev._pantograph_values = lambda *a, **k: (k.get("run", True) and calls.append(len(a[0])), run(*a, **k))[1]
    y_search, _ = ev.yield_of(designs, 1, system_limits=False)
    assert calls == []  # no pantograph run for the search's copies
    y_signoff, _ = ev.yield_of(designs, 1)
    assert calls and calls[0] == 4 * len(ev.conditions)  # every copy under every condition
    assert y_signoff[0] == 0.0  # no copy lands at 0.01 m/s
    # without the limit, the search's yield is the same: the limit did not enter it
    path.write_text(path.read_text().replace("    - {output: touchdown_velocity, max: 0.01}\n", ""))
    _, config = load_study(path)
    y_plain, _ = Problem(config, path).evaluator.yield_of(designs, 1)
    assert y_search == pytest.approx(y_plain)
    out = ev.evaluate_designs(designs, 1, with_yield=False)
    assert out.constraints[0, ev.constraint_names.index("touchdown_velocity<=max")] > 0.0  # the drawing fails it


def test_without_a_feasible_trial_the_nearest_ones_are_proposed_and_what_they_miss_is_said(tmp_path):
    # a chamber-pressure limit no design can meet: the study still proposes, names the trials as the
    # nearest to feasible, and the sign-off says the limit each misses, with its value
    path = small_study(tmp_path, trials=40)
    path.write_text(path.read_text().replace("max_chamber_pressure_Pa: 3.5e7", "max_chamber_pressure_Pa: 1.0e5"))
    from workbench.studies import execute_study

    outcome = execute_study(path, tmp_path / "report")
    out = outcome.report_dir
    text = (out / "report.md").read_text()
    assert "No trial meets every constraint" in text
    assert outcome.headline.startswith("no feasible trial of 40; nearest P1 (trial")
    signoff = pd.read_csv(out / "signoff.csv").set_index("criterion")
    row = signoff.loc["peak chamber pressure at v010 (worst condition)"]
    assert row["P1"] > row["limit_max"] == 1.0e5
    assert "- P1 is outside the study's limit on peak chamber pressure at v010 (worst condition): " in text
    # the summary box says how close P1 came and what would get there
    box = text.split("</div>")[0]
    approach = box.split("Closest approach (P1): ")[1].split("\n")[0]
    assert re.search(r"peak chamber pressure at v010 \(worst condition\) [\d.]+ MPa \([\d.]+ MPa outside ≤ 0.1 MPa\)",
                     approach)
    assert re.search(r"yield [\d.]+ % \([\d.]+-[\d.]+ %, \d+ copies: not signed\)", approach)
    assert "Do not release P1. What would get there: a looser criterion: " in box
    assert "a larger budget (the run ended at: trial budget (search.trials)" in box

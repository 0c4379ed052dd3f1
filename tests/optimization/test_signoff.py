"""The sign-off of a redesign: one chamber-pressure rating across studies, thresholds that
separate a change from what the model resolves."""

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from workbench.studies import load_study
from workbench.studies.optimize import Problem
from workbench.studies.optimize.criteria import REL_FLOOR, YIELD_CRITERION, assessments, significance

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = ROOT / "studies" / "j6h36_redesign.yaml"


def _study(tmp_path, old, new):
    text = SHIPPED.read_text().replace("csv: data/", f"csv: {ROOT / 'studies' / 'data'}/")
    assert old in text
    path = tmp_path / "redesign.yaml"
    path.write_text(text.replace(old, new))
    return path


def test_every_study_judges_chamber_pressure_against_the_design_rating(tmp_path):
    from workbench.damper import simulate
    from workbench.damper.metrics import (
        max_compression_chamber_pressure,
        max_extension_chamber_pressure,
        rated_pressure_ratio,
    )
    from workbench.studies.optimize.report import _pressure_text

    # the default, and `rated`: the design's rating, the one the characteristic study's ratio uses
    path = _study(tmp_path, "  max_chamber_pressure_Pa: 3.5e7", "  # no pressure key")
    problem = Problem(load_study(path)[1], path)
    rated = float(problem.baseline.params["rated_pressure"][0])
    assert np.isfinite(rated)
    assert problem.pressure_rating["source"] == "rated"
    assert problem.constraints.max_chamber_pressure == rated == problem.pressure_rating["limit_Pa"]
    res = simulate(problem.baseline, problem.search_excitations["v010"], "dynamic")
    peak = np.maximum(max_extension_chamber_pressure(res), max_compression_chamber_pressure(res))
    assert rated_pressure_ratio(res)[0] == pytest.approx(peak[0] / problem.pressure_rating["limit_Pa"], rel=1e-12)
    path = _study(tmp_path, "  max_chamber_pressure_Pa: 3.5e7", "  max_chamber_pressure_Pa: rated")
    assert Problem(load_study(path)[1], path).constraints.max_chamber_pressure == rated
    assert "judged against the design's rated pressure of 25 MPa" in _pressure_text(
        SimpleNamespace(pressure_rating=problem.pressure_rating))
    # the shipped redesign sets its own limit (its reason is in the study file): told apart, and its
    # report says so with both numbers
    own = Problem(load_study(SHIPPED)[1], SHIPPED)
    assert own.constraints.max_chamber_pressure == 3.5e7 and own.pressure_rating["source"] == "study"
    text = _pressure_text(SimpleNamespace(pressure_rating=own.pressure_rating))
    assert f"this study sets 35 MPa, not the design's rated pressure of {rated / 1e6:g} MPa" in text
    off = _study(tmp_path, "  max_chamber_pressure_Pa: 3.5e7", "  max_chamber_pressure_Pa: null")
    pr = Problem(load_study(off)[1], off).pressure_rating
    assert pr["limit_Pa"] is None
    assert "does not limit chamber pressure" in _pressure_text(SimpleNamespace(pressure_rating=pr))


def _criteria(rows):
    return pd.DataFrame([{"criterion": c, "unit": u, "better": "lower", "limit_min": np.nan, "limit_max": np.nan,
                          "abs_tol": tol, "baseline": b, "P1": p} for c, u, tol, b, p in rows])


def test_no_criterion_reads_better_or_worse_within_its_threshold():
    crit = _criteria([
        ("impact", "N", 0.0, 80.68, 80.57),            # 0.14 %: below the relative floor
        ("shim stress", "Pa", 0.0, 131.4e6, 129.1e6),  # 1.8 %: the finer sampling moves it 3 %
        ("peak force", "N", 0.0, 31.8e3, 17.9e3),      # a real change
        ("violation", "N", 1.0, 0.2, 0.9),             # within the envelope tolerance
        (YIELD_CRITERION, "1", 0.0, 0.95, 0.96),       # within the yields' interval
    ])
    crit.loc[crit["criterion"] == YIELD_CRITERION, "better"] = "higher"
    refined = crit.copy()
    refined.loc[1, ["baseline", "P1"]] = [135.4e6, 129.0e6]     # +4 MPa at twice the samples
    refined.loc[2, ["baseline", "P1"]] = [31.9e3, 17.95e3]
    yields = pd.DataFrame({"design": ["baseline", "P1"], "halved": "", "yield_low": [0.93, 0.94],
                           "yield_high": [0.965, 0.973]})
    table = significance(crit, refined, yields, ["P1"])
    by = table.set_index("criterion")
    assert by.loc["impact", "threshold_basis"] == "relative floor"
    assert by.loc["impact", "threshold"] == pytest.approx(REL_FLOOR * 80.68)
    assert by.loc["shim stress", "threshold_basis"] == "resolution"
    assert by.loc["shim stress", "threshold"] == pytest.approx(4.0e6)
    assert by.loc["violation", "threshold_basis"] == "envelope tolerance"
    assert by.loc[YIELD_CRITERION, "threshold_basis"] == "yield interval"
    verdicts = assessments(table, ["P1"], 1e-3).query("design == 'P1'").set_index("criterion")["verdict"]
    assert verdicts.to_dict() == {"impact": "same", "shim stress": "same", "peak force": "better", "violation": "same",
                                  YIELD_CRITERION: "same"}
    # the invariant: every better/worse is beyond its threshold
    for name, v in verdicts.items():
        diff = abs(by.loc[name, "P1"] - by.loc[name, "baseline"])
        assert (v != "same") == (diff > by.loc[name, "threshold"])


def test_the_hole_position_tolerance_is_resolved_at_the_signoff_resolution():
    """Hole-position deviations of +-0.05 mm (3 sigma) are below the search's displacement step
    (0.6 mm at 250 samples per cycle): there every copy closes its holes at the same sample and has
    the same envelope violation, and the position's Sobol' index is exactly zero. At the sign-off's
    2,000 samples per cycle (step 0.08 mm) the copies spread and the index is no longer zero."""
    from workbench.optimization import ToleranceSet
    from workbench.sensitivity.methods import analyze_sobol, sobol_samples

    _, config = load_study(SHIPPED)
    problem = Problem(config, SHIPPED)
    ev, b = problem.evaluator, problem.baseline
    spec = config.tolerances.parameters
    only = ToleranceSet({"inlet_position": spec["inlet_position"].to_distribution(0.0)})
    both = ToleranceSet({"inlet_position": spec["inlet_position"].to_distribution(0.0),
                         "d0": spec["d0"].to_distribution(0.0)})
    copies = only.manufacture(b, 32, seed=1)
    names = both.names(b)
    u, _ = sobol_samples(names, both.distributions_per_dimension(b), 16, seed=1)
    saltelli = both.apply(b, u)
    spread, st = {}, {}
    for label, ex in (("search", problem.search_excitations), ("signoff", problem.excitations)):
        out = ev.evaluate_designs(problem.expand(copies), len(copies), with_yield=False, excitations=ex,
                                  solver="dynamic")
        spread[label] = float(np.ptp(out.details["violation:extension_v010|c0"]))
        sal = ev.evaluate_designs(problem.expand(saltelli), len(saltelli), with_yield=False, excitations=ex,
                                  solver="dynamic")
        idx = analyze_sobol(pd.DataFrame({"v": sal.details["violation:extension_v010|c0"].to_numpy()}), names,
                            convergence=False, seed=2)[0]
        st[label] = float(idx[idx["parameter"].str.startswith("inlet_position")]["ST"].sum())
    assert spread["search"] < 1e-6 and abs(st["search"]) < 1e-9  # N; round-off only
    assert spread["signoff"] > 5.0          # N: copies differ at the sign-off's resolution
    assert st["signoff"] > 1e-4


def test_candidates_that_meet_every_requirement_rank_by_their_signoff_yield_not_the_search_estimate():
    # both at 100 % on the search's 32 copies; at the sign-off 95.5 % against 99.0 %: the second
    # leads, although its lowering is 0.4 ms longer
    from types import SimpleNamespace

    import pandas as pd

    from workbench.studies.optimize.selection import _rank_key

    objectives = [SimpleNamespace(output="envelope_violation"), SimpleNamespace(output="yield"),
                  SimpleNamespace(output="lowering_time")]
    problem = SimpleNamespace(
        evaluator=SimpleNamespace(objective_names=["envelope_violation[worst]", "yield", "lowering_time"]),
        config=SimpleNamespace(proposals=SimpleNamespace(violation_tolerance_N=1.0)), objectives=objectives,
        directions=lambda: ["minimize", "maximize", "minimize"])
    fine = SimpleNamespace(objectives=np.array([[0.0, 1.0, 3.0328], [0.0, 1.0, 3.0332]]), feasible=[True, True],
                           details=pd.DataFrame({"envelope_margin": [0.06, 0.07]}))
    signoff = np.array([0.955, 0.990])
    keys = [_rank_key(problem, fine, i, True, 2, signoff) for i in range(2)]
    assert keys[1] < keys[0]
    assert [_rank_key(problem, fine, i, True, 2) for i in range(2)][0] < [_rank_key(problem, fine, 1, True, 2)][0]

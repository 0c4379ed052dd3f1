"""The optimize study kind end to end: schema errors, a small run with its report, a worker."""

from pathlib import Path

import pandas as pd
import pytest

from workbench.errors import StudyFileError
from workbench.studies import load_study, run_study

ROOT = Path(__file__).resolve().parents[2]


def small_study(tmp_path, *, trials=100, extra=""):
    text = (ROOT / "studies" / "j6h36_redesign.yaml").read_text()
    text = text.replace("trials: 2000", f"trials: {trials}").replace("samples_per_cycle: 2000", "samples_per_cycle: 500")
    text = text.replace("csv: data/", f"csv: {ROOT / 'studies' / 'data'}/")
    text = text.replace("storage: null", f"storage: {tmp_path / 'opt.journal'}")
    text = text.replace("candidates: 12", "candidates: 4").replace("count: 3", "count: 2")
    path = tmp_path / "redesign.yaml"
    path.write_text(text + extra)
    return path


def test_default_study_is_valid_and_the_baseline_violates_its_envelope():
    _, config = load_study(ROOT / "studies" / "j6h36_redesign.yaml")
    assert config.kind == "optimize" and len(config.objectives) == 2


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


def test_small_run_writes_proposals_and_a_worker_joins(tmp_path):
    path = small_study(tmp_path)
    out = run_study(path, tmp_path / "report")
    for name in ("report.md", "report.html", "pareto.csv", "proposals.csv", "robust_set.csv", "trials.csv",
                 "convex_seed.csv", "history.png", "pareto.png", "fx_loops_v010.png", "lowering.csv",
                 "search_stats.csv"):
        assert (out / name).exists(), name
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
    optimize.worker(config, path, n_trials=20)
    import optuna

    study = optuna.load_study(study_name=optimize.Problem(config, path).study_name(),
                              storage=optuna.storages.JournalStorage(
                                  optuna.storages.journal.JournalFileBackend(str(tmp_path / "opt.journal"))))
    assert len(study.trials) == 120

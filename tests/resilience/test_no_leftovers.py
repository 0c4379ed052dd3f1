"""After a run -- finished, refused half-way or interrupted -- no lock, claims or temporary file is
left: ``reports/.cache/<name>.lock`` (a :class:`filelock.FileLock`) and ``runs/<name>.journal.claims``
are removed on every exit path short of ``kill -9``, and one a killed run left is taken over with a
one-line note."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from workbench.studies import _run_lock, run_study

ROOT = Path(__file__).resolve().parents[2]
LEFTOVER = ("*.lock", "*.claims", "*.tmp", ".*.staging-*", ".*.old-*")


def leftovers(folder: Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for pat in LEFTOVER for p in folder.rglob(pat))


@pytest.fixture(autouse=True)
def _no_figure_workers(monkeypatch):
    monkeypatch.setenv("WORKBENCH_FIGURE_WORKERS", "0")


def test_a_redesign_and_a_sobol_study_leave_no_lock_claims_or_temporary_file(tmp_path, make_redesign, make_sobol,
                                                                          monkeypatch):
    monkeypatch.chdir(tmp_path)
    redesign = make_redesign(tmp_path, trials=20, batch=10)
    run_study(redesign, tmp_path / "reports" / "redesign_small")
    run_study(redesign, tmp_path / "reports" / "redesign_small")  # again in this process: its own lock is gone
    run_study(make_sobol(tmp_path, N=8), tmp_path / "reports" / "sobol_small")
    assert (tmp_path / "runs" / "redesign_small.journal").exists()
    assert leftovers(tmp_path) == []


def test_the_characteristic_leaves_nothing_but_its_report_and_cache(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    from workbench.cli import main

    study = tmp_path / "c.yaml"
    study.write_text("kind: characteristic\nsweep: {velocity_amplitudes_m_s: [0.1]}\ncompare_readings: false\n")
    assert main(["run", str(study)]) == 0
    assert leftovers(tmp_path) == []
    assert sorted(p.name for p in (tmp_path / "reports").iterdir()) == [".cache", "c"]


def test_a_run_that_fails_half_way_leaves_no_lock(tmp_path, make_sobol, monkeypatch):
    import workbench.studies.sensitivity as sensitivity

    def boom(config, ctx):
        raise RuntimeError("half-way")

    monkeypatch.setattr(sensitivity, "run", boom)
    with pytest.raises(RuntimeError):
        run_study(make_sobol(tmp_path, N=8), tmp_path / "reports" / "s")
    assert leftovers(tmp_path) == [] and not (tmp_path / "reports" / "s").exists()


def test_an_interrupted_search_leaves_no_lock_or_claims(tmp_path, make_redesign, faulted):
    study = make_redesign(tmp_path, trials=30, batch=10)
    run = subprocess.run([sys.executable, "-m", "workbench.cli", "run", str(study), "--out",
                          str(tmp_path / "reports" / "r")], env=faulted("sigint-after-trial:10"),
                         capture_output=True, text=True, timeout=900, cwd=tmp_path)
    assert run.returncode == 130, run.stderr[-2000:]
    assert leftovers(tmp_path) == []


def test_a_lock_a_killed_run_left_is_taken_over_in_one_line(tmp_path, capsys):
    final = tmp_path / "reports" / "s"
    lock = tmp_path / "reports" / ".cache" / "s.lock"
    lock.parent.mkdir(parents=True)
    child = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    gone = int(child.stdout)  # a process that has ended
    lock.write_text(f"pid {gone}, started 2026-01-01 00:00:00")
    with _run_lock(final, tmp_path / "s.yaml"):
        assert lock.read_text().startswith(f"pid {os.getpid()},")
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "took over the lock" in err[0] and str(gone) in err[0]
    assert not lock.exists()


def test_a_held_lock_still_refuses_a_second_run_in_the_same_process(tmp_path):
    from workbench.errors import InputError

    final = tmp_path / "reports" / "s"
    with _run_lock(final, tmp_path / "s.yaml"):
        with pytest.raises(InputError, match="another run of this study"):
            with _run_lock(final, tmp_path / "s.yaml"):
                pass
        assert (tmp_path / "reports" / ".cache" / "s.lock").exists()
    assert leftovers(tmp_path) == []


def test_a_journal_refused_as_another_models_leaves_no_claims_file(tmp_path, make_redesign, monkeypatch):
    import workbench.fingerprint as fingerprint
    from workbench.errors import InputError

    study = make_redesign(tmp_path, trials=10, batch=10)
    run_study(study, tmp_path / "reports" / "redesign_small")
    monkeypatch.setattr(fingerprint, "model_fingerprint", lambda: "0" * 64)  # the physics changed since
    with pytest.raises(InputError, match="another model"):
        run_study(study, tmp_path / "reports" / "redesign_small")
    assert leftovers(tmp_path) == []


@pytest.mark.slow
def test_the_shipped_studies_at_their_test_scale_leave_no_lock_claims_or_temporary_file(tmp_path_factory):
    """The shipped files as the page tests run them (tests/reports/shipped.py), the redesign included."""
    sys.path.insert(0, str(ROOT / "tests" / "reports"))
    from shipped import shipped_report

    base = tmp_path_factory.mktemp("shipped")
    reports = {name: shipped_report(name, base)  # run once per session: maybe under another test's folder
               for name in ("j6h36_characteristic", "j6h36_ce", "j6h36_sobol", "j6h36_redesign")}
    for report in reports.values():
        assert (report / "report.html").exists()
    assert (reports["j6h36_redesign"].parent / "runs" / "j6h36_redesign.journal").exists()
    pytest_lock = tmp_path_factory.getbasetemp() / ".lock"  # pytest's own, held while the session runs
    for folder in {report.parent for report in reports.values()}:
        assert [p for p in leftovers(folder) if folder / p != pytest_lock] == []

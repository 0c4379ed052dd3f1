"""The report replaces its folder as a whole; folders that cannot take it are refused up front."""

import errno
import os

import pytest

from workbench import files
from workbench.cli import main
from workbench.files import KIND_FILE, remove_leftovers, replace_folder
from workbench.reports import writer


@pytest.fixture
def sobol(tmp_path, make_sobol, monkeypatch):
    monkeypatch.setenv("WORKBENCH_FIGURE_WORKERS", "0")
    return make_sobol(tmp_path, N=8)


def _old_report(folder, kind="sensitivity"):
    folder.mkdir(parents=True)
    (folder / "report.html").write_text("old")
    (folder / "stale_table.csv").write_text("old")
    (folder / "designs").mkdir()
    (folder / "designs" / "P1.yaml").write_text("old")
    (folder / KIND_FILE).write_text(kind + "\n")


def test_a_rerun_leaves_no_file_of_the_old_report(tmp_path, sobol, capsys):
    out = tmp_path / "reports" / "s"
    _old_report(out)
    assert main(["run", str(sobol), "--out", str(out)]) == 0
    assert not (out / "stale_table.csv").exists() and not (out / "designs").exists()
    assert (out / "report.html").read_text() != "old"
    assert (out / KIND_FILE).read_text().strip() == "sensitivity"
    assert [p.name for p in out.parent.iterdir() if p.name.startswith(".s.")] == []  # nothing left aside
    modes = {p.stat().st_mode & 0o777 for p in out.rglob("*") if p.is_file()}
    assert modes == {0o666 & ~files.umask()}
    assert out.stat().st_mode & 0o777 == 0o777 & ~files.umask()


def test_another_kinds_report_is_refused_unless_forced(tmp_path, sobol, capsys):
    out = tmp_path / "reports" / "s"
    _old_report(out, kind="optimize")
    assert main(["run", str(sobol), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "'optimize'" in err and "--force" in err and len(err.strip().splitlines()) == 1
    assert (out / "designs" / "P1.yaml").exists()  # untouched
    assert main(["run", str(sobol), "--out", str(out), "--force"]) == 0
    assert not (out / "designs").exists()


def test_a_folder_of_other_files_is_refused(tmp_path, sobol, capsys):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("keep me")
    assert main(["run", str(sobol), "--out", str(out)]) == 2
    assert "not a workbench report" in capsys.readouterr().err
    assert (out / "notes.txt").read_text() == "keep me"


def test_a_crash_between_the_renames_leaves_the_old_report(tmp_path, monkeypatch):
    final, staging = tmp_path / "r", tmp_path / ".r.staging-x"
    _old_report(final)
    staging.mkdir()
    (staging / "report.html").write_text("new")
    monkeypatch.setattr(files, "_exchange", lambda a, b: False)  # the two-rename path (no renameat2)
    real = os.replace
    calls = []

    def crash_on_second(a, b):
        calls.append(1)
        if len(calls) == 3:  # 1: the kind file, 2: old aside, 3: new in
            raise KeyboardInterrupt
        return real(a, b)

    monkeypatch.setattr(os, "replace", crash_on_second)
    with pytest.raises(KeyboardInterrupt):
        replace_folder(staging, final, "sensitivity")
    monkeypatch.setattr(os, "replace", real)
    remove_leftovers(final)  # what the next run does first
    assert (final / "report.html").read_text() == "old" and (final / "stale_table.csv").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r"]  # the unfinished staging is gone too


def test_the_swap_gives_the_new_report_alone(tmp_path):
    final, staging = tmp_path / "r", tmp_path / ".r.staging-x"
    _old_report(final)
    staging.mkdir()
    (staging / "report.html").write_text("new")
    replace_folder(staging, final, "sensitivity")
    assert sorted(p.name for p in final.iterdir()) == [KIND_FILE, "report.html"]
    assert (final / "report.html").read_text() == "new" and not staging.exists()


def test_an_output_folder_that_cannot_be_written_is_refused_before_the_study_runs(tmp_path, sobol, capsys,
                                                                                  monkeypatch):
    from workbench import studies

    ran = []
    monkeypatch.setattr(studies, "study_module", lambda kind, path, _m=studies.study_module: _spy(_m(kind, path), ran))
    parent = tmp_path / "ro"
    parent.mkdir()
    real = os.access
    monkeypatch.setattr(os, "access", lambda p, mode, _r=real: False if str(p) == str(parent) else _r(p, mode))
    assert main(["run", str(sobol), "--out", str(parent / "s")]) == 2
    err = capsys.readouterr().err
    assert str(parent) in err and "not writable" in err and len(err.strip().splitlines()) == 1
    assert ran == [] and list(parent.iterdir()) == []


def test_an_existing_report_folder_that_cannot_be_written_is_refused_up_front(tmp_path, sobol, capsys, monkeypatch):
    out = tmp_path / "reports" / "s"
    _old_report(out)
    real = os.access
    monkeypatch.setattr(os, "access", lambda p, mode, _r=real: False if str(p) == str(out / "designs") else _r(p, mode))
    assert main(["run", str(sobol), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "designs is not writable" in err and len(err.strip().splitlines()) == 1
    assert (out / "stale_table.csv").exists()


def test_a_full_disk_is_refused_up_front(tmp_path, sobol, capsys, monkeypatch):
    class Full:
        f_bavail, f_frsize = 10, 4096

    monkeypatch.setattr(os, "statvfs", lambda p: Full())
    assert main(["run", str(sobol), "--out", str(tmp_path / "s")]) == 2
    err = capsys.readouterr().err
    assert "disk is full" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "s").exists()


def test_a_disk_that_fills_during_the_run_is_one_line(tmp_path, sobol, capsys, monkeypatch):
    def full(path, data):
        raise OSError(errno.ENOSPC, "No space left on device", str(path))

    monkeypatch.setattr(writer, "atomic_write_bytes", full)
    assert main(["run", str(sobol), "--out", str(tmp_path / "s")]) == 2
    err = capsys.readouterr().err
    errors = [line for line in err.splitlines() if line.startswith("workbench: error")]
    assert len(errors) == 1 and "disk is full" in errors[0] and "Traceback" not in err
    assert not (tmp_path / "s").exists()
    assert [p.name for p in tmp_path.iterdir() if ".staging-" in p.name] == []


def _spy(module, ran):
    class Spy:
        def __getattr__(self, name):
            if name == "run":
                ran.append(1)
            return getattr(module, name)

    return Spy()

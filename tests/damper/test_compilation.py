"""The notice and progress bar on stderr when a workbench kernel is compiled (cold numba cache), once
per process; the kernel table of workbench/compile_times.csv and compiling it up front."""

from __future__ import annotations

import csv

import numba
import pytest

import workbench.damper  # noqa: F401  (registers the listener)
from workbench.cli import main
from workbench.damper import compilation, solvers


def _kernel(module: str):
    def add_one(x):
        return x + 1.0
    add_one.__module__ = module
    return numba.njit(add_one)  # no cache: compiled on its first call


@pytest.fixture
def fresh(monkeypatch):
    monkeypatch.setattr(compilation, "_LISTENER", compilation._LISTENER)
    monkeypatch.setattr(compilation._LISTENER, "announced", False)
    monkeypatch.setattr(compilation._LISTENER, "expected", None)
    yield compilation._LISTENER
    compilation._LISTENER.close()


def test_notice_once_for_workbench_kernels_only(capsys, fresh):
    assert _kernel("some_user_module")(1.0) == 2.0
    assert compilation.NOTICE not in capsys.readouterr().err  # not our kernel: no notice
    assert _kernel("workbench.damper.fake")(1.0) == 2.0
    err = capsys.readouterr().err
    assert err.count(compilation.NOTICE) == 1
    assert "damper.fake._kernel.<locals>.add_one" in err  # names what is being compiled
    assert _kernel("workbench.damper.other")(2.0) == 3.0
    assert compilation.NOTICE not in capsys.readouterr().err  # once per process


def test_no_notice_for_a_kernel_already_compiled(capsys, fresh):
    k = _kernel("workbench.damper.fake2")
    k(1.0)
    fresh.announced = False
    capsys.readouterr()
    k(5.0)  # same signature: no compilation, no event
    assert compilation.NOTICE not in capsys.readouterr().err


def _table(tmp_path, rows):
    path = tmp_path / "compile_times.csv"
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["kernel", "signature", "seconds", "kinds"])
        w.writerows(rows)
    return path


ARRAY = "Array(float64, 1, 'C', False, aligned=True)"
ROWS = [["workbench.damper.chambers._step_coefficients", f"({ARRAY},)", "0.5", "characteristic;sensitivity"],
        ["workbench.damper.solvers._guess_coefficients", f"({ARRAY}, bool)", "0.7", "sensitivity"]]


def test_known_kernels_by_kind_and_their_types(tmp_path):
    from numba.core import types

    path = _table(tmp_path, ROWS)
    assert [k.name for k in compilation.known_kernels(["characteristic"], path)] == [ROWS[0][0]]
    assert len(compilation.known_kernels(None, path)) == 2
    guess = compilation.known_kernels(["sensitivity"], path)[1]
    assert guess.argument_types() == (types.float64[::1], types.boolean)
    assert guess.dispatcher() is solvers._guess_coefficients
    assert compilation.known_kernels(None, tmp_path / "missing.csv") == []


def test_bar_counts_the_expected_kernels(capsys, fresh, monkeypatch):
    todo = [compilation.Kernel("workbench.damper.fake3._kernel.<locals>.add_one", "", 12.0, ("characteristic",)),
            compilation.Kernel("workbench.damper.other3", "", 30.0, ("characteristic",))]
    fresh.expected = todo
    _kernel("workbench.damper.fake3")(1.0)
    err = capsys.readouterr().err
    assert "2 kernels; about 42 s" in err
    assert fresh.bar is not None and fresh.bar.n == 1 and fresh.bar.total == 2
    compilation.finished()
    assert fresh.bar is None


def test_compile_kernels_in_worker_processes(tmp_path):
    bad = ["workbench.damper.solvers._guess_coefficients", f"({ARRAY}, NoSuchType)", "0.1", "characteristic"]
    results = compilation.compile_kernels(["characteristic"], workers=2, path=_table(tmp_path, [ROWS[0], bad]))
    by_name = {name: err for name, _, err in results}
    assert by_name[ROWS[0][0]] == ""
    assert "NoSuchType" in by_name[bad[0]]  # reported, the others still compiled


def test_cli_compile_refuses_zero_workers(capsys):
    assert main(["compile", "--workers", "0"]) == 2
    assert "--workers: 0" in capsys.readouterr().err


def test_prepare_compiles_ahead_only_what_spans_two_modules(monkeypatch, fresh):
    calls = []
    monkeypatch.setattr(compilation, "compile_kernels", lambda kinds, only: calls.append(only) or [])
    monkeypatch.setattr(compilation.Kernel, "cached", lambda self: False)
    monkeypatch.setattr(compilation.os, "cpu_count", lambda: 2)
    one = [compilation.Kernel("workbench.damper.lanes._history", "", 30.0, ("characteristic",))]
    two = [*one, compilation.Kernel("workbench.damper.lanes_single._history_quasi_static", "", 20.0,
                                    ("characteristic",))]
    monkeypatch.setattr(compilation, "known_kernels", lambda kinds, path=None: one)
    compilation.prepare(["characteristic"])
    assert calls == [] and fresh.expected == one  # one module: compiled as the run calls it, counted
    monkeypatch.setattr(compilation, "known_kernels", lambda kinds, path=None: two)
    compilation.prepare(["characteristic"])
    assert calls == [two] and fresh.announced  # two modules: in parallel first, one notice
    monkeypatch.setenv("WORKBENCH_COMPILE_AHEAD", "0")
    compilation.prepare(["characteristic"])
    assert len(calls) == 1

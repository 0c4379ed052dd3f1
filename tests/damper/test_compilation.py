"""The notice on stderr when a workbench kernel is compiled (cold numba cache), once per process."""

from __future__ import annotations

import numba

import workbench.damper  # noqa: F401  (registers the listener)
from workbench.damper import compilation


def _kernel(module: str):
    def add_one(x):
        return x + 1.0
    add_one.__module__ = module
    return numba.njit(add_one)  # no cache: compiled on its first call


def test_notice_once_for_workbench_kernels_only(capsys, monkeypatch):
    monkeypatch.setattr(compilation._LISTENER, "announced", False)
    assert _kernel("some_user_module")(1.0) == 2.0
    assert compilation.NOTICE not in capsys.readouterr().err  # not our kernel: no notice
    assert _kernel("workbench.damper.fake")(1.0) == 2.0
    assert capsys.readouterr().err.count(compilation.NOTICE) == 1
    assert _kernel("workbench.damper.other")(2.0) == 3.0
    assert compilation.NOTICE not in capsys.readouterr().err  # once per process


def test_no_notice_for_a_kernel_already_compiled(capsys, monkeypatch):
    k = _kernel("workbench.damper.fake2")
    k(1.0)
    monkeypatch.setattr(compilation._LISTENER, "announced", False)
    capsys.readouterr()
    k(5.0)  # same signature: no compilation, no event
    assert compilation.NOTICE not in capsys.readouterr().err

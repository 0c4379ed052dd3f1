"""Optional parts (extras) that are not installed are refused with the extra to install, exit 2."""

import importlib.util
import tomllib
from pathlib import Path

import pytest

from workbench import cli
from workbench.errors import MissingExtraError, require_extra

ROOT = Path(__file__).resolve().parents[1]


def _hide(monkeypatch, name):
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda mod, *a: None if mod == name else real(mod, *a))


def test_the_explorer_without_bokeh_names_its_extra(monkeypatch, capsys):
    _hide(monkeypatch, "bokeh")
    code = cli.main(["explore", "--no-browser"])
    err = capsys.readouterr().err
    assert code == 2
    assert "bokeh" in err and '".[explorer]"' in err and "Traceback" not in err


def test_a_dask_executor_without_distributed_names_its_extra(monkeypatch):
    from workbench.execution import DaskExecutor

    _hide(monkeypatch, "distributed")
    with pytest.raises(MissingExtraError, match=r"\[cluster\]"):
        DaskExecutor("tcp://127.0.0.1:1")


def test_an_installed_module_passes():
    require_extra("numpy", "none", "anything")


def test_every_extra_the_messages_name_exists_and_the_test_extra_holds_them():
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    extras = meta["optional-dependencies"]
    for name in ("explorer", "cluster", "docs", "dev"):
        assert name in extras
        assert name in extras["test"][0]  # "workbench[explorer,cluster,docs,dev]"
    deps = " ".join(meta["dependencies"])
    assert "bokeh" not in deps and "dask" not in deps  # optional parts stay optional
    assert "version" in meta.get("dynamic", [])

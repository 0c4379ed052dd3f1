"""The eight shipped studies (``studies/*.yaml``) run as a new user runs them, once per test
session, each into its own folder: the reports the page tests read."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = sorted(p.stem for p in (ROOT / "studies").glob("*.yaml"))
_DONE: dict[str, Path] = {}


def shipped_report(name: str, base: Path, monkeypatch=None) -> Path:
    """The report folder of ``studies/<name>.yaml``, run once per session under ``base``."""
    from workbench.studies import run_study

    if name not in _DONE:
        import os

        here = os.getcwd()
        os.chdir(base)  # a redesign's optuna journal goes to runs/ here, not into the checkout
        try:
            _DONE[name] = run_study(ROOT / "studies" / f"{name}.yaml", base / name)
        finally:
            os.chdir(here)
    return _DONE[name]

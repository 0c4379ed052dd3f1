"""The shipped studies (``studies/*.yaml``) run as a new user runs them, once per test session,
each into its own folder: the reports the page tests read.

The page tests check layout and number format, which do not depend on a study's size; the
studies that take a minute or more at full size run at a test scale (the same file with the keys
of :data:`TEST_SCALE` made smaller; every other key, the data files and the report are the
shipped ones). Their full-size results are checked by their own tests (e.g. the redesign's
proposals in ``tests/optimization/test_shipped_proposals.py``)."""

from __future__ import annotations

import shutil
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = sorted(p.stem for p in (ROOT / "studies").glob("*.yaml"))
#: {study: {dotted key: test-scale value}}
TEST_SCALE = {
    "j6h36_redesign": {"search.trials": 300, "tolerances.proposal_samples": 64, "proposals.candidates": 8,
                       "proposals.importance.max_trials": 200, "search.local.max_evaluations": 40,
                       "search.local.max_rounds": 1, "tolerances.max_proposal_samples": 64},
    "j6h36_redesign_stiff": {"search.trials": 300, "tolerances.proposal_samples": 64, "proposals.candidates": 8,
                             "proposals.importance.max_trials": 200, "search.local.max_evaluations": 40,
                             "search.local.max_rounds": 1, "tolerances.max_proposal_samples": 64},
    "j6h36_sobol_raising": {"method.N": 64},
    "j6h36_sobol_lowering": {"method.N": 64},
    "j6h36_sobol": {"method.N": 64},
    "j6h36_calibrate": {"bootstrap": 3, "max_step_s": 2.0e-4},
}
_DONE: dict[str, Path] = {}


def _scaled_copy(name: str, base: Path) -> Path:
    """``studies/<name>.yaml`` with its :data:`TEST_SCALE` keys set, beside a copy of ``studies/data``."""
    src = ROOT / "studies" / f"{name}.yaml"
    if name not in TEST_SCALE:
        return src
    folder = base / "studies"
    if not (folder / "data").exists():
        shutil.copytree(ROOT / "studies" / "data", folder / "data")
    doc = yaml.safe_load(src.read_text())
    for dotted, value in TEST_SCALE[name].items():
        *path, last = dotted.split(".")
        node = doc
        for k in path:
            node = node[k]
        assert last in node, f"{name}: no key {dotted} to scale"
        node[last] = value
    out = folder / src.name
    out.write_text(yaml.safe_dump(doc, sort_keys=False))
    return out


def shipped_report(name: str, base: Path, monkeypatch=None) -> Path:
    """The report folder of ``studies/<name>.yaml`` (at its test scale), run once per session under ``base``."""
    from workbench.studies import run_study

    if name not in _DONE:
        import os

        here = os.getcwd()
        os.chdir(base)  # a redesign's optuna journal goes to runs/ here, not into the checkout
        try:
            _DONE[name] = run_study(_scaled_copy(name, base), base / name)
        finally:
            os.chdir(here)
    return _DONE[name]

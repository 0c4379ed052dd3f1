"""The model fingerprint keys every cached result: a change to the physics is never served stale."""

from __future__ import annotations

import shutil

import numpy as np

import workbench.fingerprint as fp
from workbench.execution import EvaluationCache, digest, run_chunks


def _copy_package(tmp_path):
    root = tmp_path / "workbench"
    shutil.copytree(fp.PACKAGE, root, ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc"))
    return root


def test_a_changed_law_changes_the_fingerprint_and_a_changed_report_does_not(tmp_path):
    root = _copy_package(tmp_path)
    before = fp.compute_fingerprint(root)
    assert fp.compute_fingerprint(root) == before  # deterministic
    report = root / "reports" / "page.py"
    report.write_text(report.read_text(encoding="utf-8") + "\n# wording\n", encoding="utf-8")
    assert fp.compute_fingerprint(root) == before
    law = root / "damper" / "orifices.py"
    text = law.read_text(encoding="utf-8")
    assert "np.pi / 4.0 * diameter**2" in text
    law.write_text(text.replace("np.pi / 4.0 * diameter**2", "np.pi / 4.0 * diameter**2 * 1.01", 1), encoding="utf-8")
    assert fp.compute_fingerprint(root) != before
    params = root / "damper" / "parameters" / "j6h36_02_00.yaml"
    shutil.copy(fp.PACKAGE / "damper" / "orifices.py", law)
    assert fp.compute_fingerprint(root) == before
    params.write_text(params.read_text(encoding="utf-8").replace("7.20e-1", "7.10e-1"), encoding="utf-8")
    assert fp.compute_fingerprint(root) != before


def test_a_cached_chunk_of_another_model_is_recomputed_not_served(tmp_path, monkeypatch):
    calls = []

    def chunk(p):
        calls.append(p)
        return {"y": np.asarray([2.0 * p])}

    cache = EvaluationCache(tmp_path / "cache")
    keys = [digest("chunk", p) for p in (1, 2)]
    first = run_chunks(chunk, [1, 2], keys, cache=cache)
    again = run_chunks(chunk, [1, 2], [digest("chunk", p) for p in (1, 2)], cache=cache)
    assert len(calls) == 2 and cache.hits == 2  # same model: served from the cache
    monkeypatch.setattr(fp, "model_fingerprint", lambda: "another model")
    other = run_chunks(chunk, [1, 2], [digest("chunk", p) for p in (1, 2)], cache=cache)
    assert len(calls) == 4 and cache.hits == 2  # another model: recomputed
    for a, b, c in zip(first, again, other):
        np.testing.assert_array_equal(a["y"], b["y"])
        np.testing.assert_array_equal(a["y"], c["y"])

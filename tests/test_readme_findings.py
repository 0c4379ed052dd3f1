"""The README's findings are the shipped studies' numbers: generated from their report tables
(``tools/readme_findings.py``), stored with the model fingerprint, and re-checked against a run."""

from __future__ import annotations

import copy
import importlib.util
import re
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]


def _tool(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "tools" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


findings = _tool("readme_findings")
readme_blocks = _tool("readme_blocks")


def test_the_readme_embeds_the_findings_file_as_it_is():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    assert "docs/findings.md" in readme_blocks.blocks(text)
    assert readme_blocks.filled(text) == text, "run python tools/readme_blocks.py"
    section = text.split("What the shipped studies find", 1)[1].split("\n## ", 1)[0]
    assert findings.MARKDOWN.read_text(encoding="utf-8").strip() in section


def test_the_findings_are_the_template_filled_with_the_stored_values():
    assert findings.problems() == [], findings.problems()
    # every number of the text comes from the values: the template holds no digit outside a placeholder
    # but those of the one sentence no shipped study reports (commented in the template)
    template = findings.TEMPLATE.read_text(encoding="utf-8")
    prose = re.sub(r"\{\{.*?\}\}|\{#.*?#\}", "", template, flags=re.S)
    prose = re.sub(r"J6H36-02-00|EN 50318", "", prose)  # names, not numbers
    literal = re.findall(r"(?<![\w.])\d+(?:\.\d+)?(?![\w])", prose)
    # the quantile levels "5-95 %" (a definition) and the test case's sentence
    assert sorted(set(literal)) == sorted({"5", "95", "1", "3", "8.7", "5.5", "50.1", "69.8", "65"}), literal


def test_a_number_edited_by_hand_is_caught():
    text = findings.MARKDOWN.read_text(encoding="utf-8")
    m = re.search(r"(\d+)\.(\d) kN", text)
    edited = text[:m.start(2)] + str((int(m.group(2)) + 1) % 10) + text[m.end(2):]
    found = findings.problems(markdown=edited)
    assert len(found) == 1 and "edited by hand" in found[0] and "--render" in found[0]


def test_a_value_that_no_longer_bears_out_a_sentence_is_not_rendered():
    rec = copy.deepcopy(findings.stored())
    rec["values"]["r"]["proposals"] = 1.0
    with pytest.raises(ValueError, match="two proposals"):
        findings.render(rec["values"])


def test_the_stored_findings_are_of_this_model_and_these_study_files():
    rec = findings.stored()
    from workbench.fingerprint import model_fingerprint

    assert rec["model_fingerprint"] == model_fingerprint(), findings.REGENERATE
    other = findings.problems(fingerprint="0" * 64)
    assert len(other) == 1 and "another model" in other[0] and "python tools/readme_findings.py" in other[0] \
        and "workbench run studies/" in other[0]
    for _stem, s in rec["studies"].items():
        assert s["sha256"] == findings.file_hash(ROOT / s["file"]), f"{s['file']}: {findings.REGENERATE}"


def test_a_run_of_the_characteristic_gives_the_stored_numbers(tmp_path, monkeypatch):
    from workbench.studies import run_study

    monkeypatch.setenv("WORKBENCH_FIGURE_WORKERS", "0")
    out = run_study(ROOT / "studies" / "j6h36_characteristic.yaml", tmp_path / "reports" / "j6h36_characteristic")
    got = findings.characteristic(out)
    want = findings.stored()["values"]["c"]
    assert got.keys() == want.keys()
    for k in want:
        assert np.isclose(got[k], want[k], rtol=1e-6, atol=0.0), (k, got[k], want[k])

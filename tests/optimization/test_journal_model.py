"""A search journal made by another model is not resumed silently."""

from __future__ import annotations

import workbench.fingerprint as fp
from tests.optimization.test_study import small_study
from workbench.cli import main


def test_a_journal_of_another_model_is_refused_unless_accepted_and_then_said(tmp_path, monkeypatch, capsys):
    import re

    path = small_study(tmp_path, trials=20)
    out = tmp_path / "report"
    assert main(["run", str(path), "--out", str(out)]) == 0
    monkeypatch.setattr(fp, "model_fingerprint", lambda: "f" * 64)  # the physics changed since
    path.write_text(re.sub(r"(?m)^  trials: \d+", "  trials: 30", path.read_text(), count=1))  # extend it
    capsys.readouterr()
    assert main(["run", str(path), "--out", str(tmp_path / "again")]) == 2
    err = capsys.readouterr().err
    assert "another model" in err and "--accept-other-model" in err and "Traceback" not in err
    assert not (tmp_path / "again").exists()
    assert main(["run", str(path), "--out", str(tmp_path / "accepted"), "--accept-other-model"]) == 0
    text = (tmp_path / "accepted" / "report.md").read_text(encoding="utf-8")
    assert "accept-other-model" in text and "other model version" in text

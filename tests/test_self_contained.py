"""The project stands on its own: no shipped data, study, parameter or documentation file points
outside the repository or speaks of how the team works instead of where a value comes from."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
OUTSIDE = re.compile(r"\.\./shared|\bshared/(paper|design|reference)")
PROCESS = re.compile(r"\bissue \d+|issue's|\bthe brief\b|brief's|from memory|being revised", re.I)
# developer logs (measurements per change) may name what they measured for; they are not shipped text
DEVELOPER_NOTES = {"NOTES.md"}


def _shipped_text_files():
    files = [ROOT / "README.md", ROOT / "pyproject.toml"]
    for folder in ("docs", "studies", "workbench", "tests/data"):
        for ext in ("*.md", "*.yaml", "*.yml", "*.csv"):
            files += [p for p in (ROOT / folder).rglob(ext) if p.name not in DEVELOPER_NOTES]
    return sorted(files)


def test_there_are_files_to_check():
    names = {p.relative_to(ROOT).as_posix() for p in _shipped_text_files()}
    assert {"README.md", "docs/damper-model.md", "docs/pantograph.md", "docs/en50318-reference.md",
            "tests/data/table1_ce.csv", "workbench/damper/parameters/j6h36_02_00.yaml"} <= names


@pytest.mark.parametrize("pattern", [OUTSIDE, PROCESS], ids=["points outside", "process words"])
def test_no_shipped_text_points_outside_or_names_the_process(pattern):
    hits = [f"{p.relative_to(ROOT)}:{i}: {line.strip()[:100]}"
            for p in _shipped_text_files()
            for i, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1) if pattern.search(line)]
    assert not hits, "\n".join(hits)


def test_the_readme_links_exist():
    """Every relative link of README.md and docs/ resolves inside the repository."""
    missing = []
    for doc in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        for target in re.findall(r"\]\(([^)#:]+)(?:#[^)]*)?\)", doc.read_text(encoding="utf-8")):
            if not (doc.parent / target).exists():
                missing.append(f"{doc.relative_to(ROOT)} -> {target}")
    assert not missing, missing


def test_cli_help_is_plain_text(capsys):
    """``workbench --help`` and each command's help read as plain text: no reST markup."""
    from workbench.cli import main

    for argv in (["--help"], ["run", "--help"], ["validate", "--help"], ["worker", "--help"]):
        with pytest.raises(SystemExit) as done:
            main(argv)
        assert done.value.code == 0
        out = capsys.readouterr().out
        assert "``" not in out and ":func:" not in out, (argv, out)
        assert "usage: workbench" in out

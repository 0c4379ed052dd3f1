"""The README's benchmark tables are the benchmarks' own output, not numbers typed by hand."""

from __future__ import annotations

import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
spec = importlib.util.spec_from_file_location("readme_blocks", ROOT / "tools" / "readme_blocks.py")
readme_blocks = importlib.util.module_from_spec(spec)
spec.loader.exec_module(readme_blocks)


def test_every_generated_block_of_the_readme_is_its_files_content():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    assert readme_blocks.blocks(text), "the README has no generated block"
    assert readme_blocks.filled(text) == text, "run python tools/readme_blocks.py"


def test_a_number_edited_by_hand_in_a_block_is_caught():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    path = readme_blocks.blocks(text)[0]
    content = (ROOT / path).read_text(encoding="utf-8")
    digit = next(i for i, c in enumerate(content) if c.isdigit())
    edited = text.replace(content.rstrip("\n"), content[:digit] + str((int(content[digit]) + 1) % 10)
                          + content[digit + 1:].rstrip("\n"), 1)
    assert edited != text and readme_blocks.filled(edited) != edited

"""Fill the README's generated blocks from the files that hold their numbers.

A block is ``<!-- generated from <path> -->`` ... ``<!-- end generated -->``; its body is replaced by
the file's content (a benchmark's Markdown table, as the benchmark wrote it). Run after a benchmark::

    python tools/readme_blocks.py            # rewrite README.md
    python tools/readme_blocks.py --check    # exit 1 if a block differs from its file

``tests/test_readme_blocks.py`` runs the check, so a number edited by hand in a block fails the tests.
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BLOCK = re.compile(r"(<!-- generated from (?P<path>[^ ]+) -->\n)(?P<body>.*?)(<!-- end generated -->)", re.S)


def filled(text: str, root: Path = ROOT) -> str:
    """``text`` with every generated block's body replaced by its file's content."""
    def body(m: re.Match) -> str:
        content = (root / m.group("path")).read_text(encoding="utf-8").rstrip("\n") + "\n"
        return m.group(1) + content + m.group(4)

    return BLOCK.sub(body, text)


def blocks(text: str) -> list[str]:
    """The source paths of the generated blocks in ``text``."""
    return [m.group("path") for m in BLOCK.finditer(text)]


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--check", action="store_true", help="only check; exit 1 if a block is out of date")
    args = p.parse_args(argv)
    readme = ROOT / "README.md"
    text = readme.read_text(encoding="utf-8")
    new = filled(text)
    if args.check:
        if new != text:
            print("README.md: a generated block differs from its file; run python tools/readme_blocks.py",
                  file=sys.stderr)
            return 1
        return 0
    readme.write_text(new, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The schema pages in docs/ are generated from the schemas in the code: a test fails when they drift."""

from __future__ import annotations

from pathlib import Path

import pytest

from workbench.damper.design_schema import schema_markdown
from workbench.pantograph.installation_schema import installation_schema_markdown

DOCS = Path(__file__).resolve().parents[1] / "docs"


@pytest.mark.parametrize("page, make", [("design-file.md", schema_markdown),
                                        ("installation-file.md", installation_schema_markdown)])
def test_a_schema_page_is_what_its_schema_generates(page, make):
    text = (DOCS / page).read_text(encoding="utf-8")
    assert text.strip() == make().strip(), (
        f"docs/{page} differs from its schema; regenerate it: python -c \"from {make.__module__} import "
        f"{make.__name__} as m; print(m())\" > docs/{page}")

"""The documentation site (mkdocs.yml) holds every page of docs/ and a page per study kind."""

from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]


def _nav_pages(nav):
    for entry in nav:
        if isinstance(entry, str):
            yield entry
        else:
            for value in entry.values():
                yield from ([value] if isinstance(value, str) else _nav_pages(value))


def test_every_docs_page_is_in_the_site_navigation():
    config = yaml.safe_load((ROOT / "mkdocs.yml").read_text())
    pages = set(_nav_pages(config["nav"]))
    on_disk = {str(p.relative_to(ROOT / "docs")) for p in (ROOT / "docs").rglob("*.md")}
    assert on_disk - pages == set(), "pages of docs/ missing from mkdocs.yml's nav"
    assert pages - on_disk == set(), "mkdocs.yml's nav names pages that do not exist"


def test_every_study_kind_has_its_page():
    from workbench.studies import KINDS

    for kind in KINDS:
        page = ROOT / "docs" / "studies" / f"{kind}.md"
        assert page.exists(), f"no documentation page for kind {kind!r}"
        text = page.read_text()
        assert f"::: workbench.studies.{kind}.schema.Config" in text  # the study-file reference

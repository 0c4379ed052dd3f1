"""The page every report is: one skeleton (Jinja2 templates in ``templates/``), filled from data.

A report is a :class:`Page`: a :class:`Summary` box first (the verdict in one sentence, the few numbers
it rests on beside their limits, what is outside a limit, the next step), then the findings, the
figures, and an appendix (full tables, provenance, method; collapsed in HTML). The study's report
module computes the words and numbers; the templates hold the wording of the skeleton and the layout.
Every warning the run printed (:attr:`Page.warnings`) is listed in the summary and under "Outside a
limit or flagged".
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Sequence
from pathlib import Path

import jinja2

from workbench.reports.display import without_e_notation

TEMPLATES = Path(__file__).resolve().parent / "templates"
BOX_FLAGS = 5  # flags the summary box lists before it refers to the section (the box fits one screen)


@dataclasses.dataclass(frozen=True)
class KeyNumber:
    """One number the verdict rests on: what it is, its value with unit, its limit ("" if none),
    whether it is outside that limit and the report's table (CSV) it is read from, which the box names
    so that a reader can check it against the full table."""

    what: str
    value: str
    limit: str = ""
    outside: bool = False
    table: str = ""  # the CSV file of the report the value is read from ("limits.csv")


@dataclasses.dataclass(frozen=True)
class Summary:
    verdict: str
    numbers: Sequence[KeyNumber]
    next_step: str
    outside: Sequence[str] = ()  # every criterion outside a limit, one sentence each


@dataclasses.dataclass(frozen=True)
class Figure:
    file: str  # the PNG's name in the report folder
    caption: str


@dataclasses.dataclass(frozen=True)
class Section:
    title: str
    markdown: str


@dataclasses.dataclass(frozen=True)
class Page:
    title: str
    summary: Summary
    findings: str  # Markdown
    figures: Sequence[Figure] = ()
    appendix: Sequence[Section] = ()
    intro: str = ""  # one short paragraph under the title: what was studied
    warnings: Sequence[str] = ()  # what the run printed

    @property
    def box_flags(self) -> tuple[list[str], int]:
        """What the summary box lists: every warning the run printed, then the first of the other
        flags up to :data:`BOX_FLAGS` in all; and how many more the "Outside a limit" section has."""
        flags = self.flags
        warned = [f for f in flags if f.startswith("The run warned: ")]
        rest = [f for f in flags if not f.startswith("The run warned: ")]
        shown = warned + rest[:max(0, BOX_FLAGS - len(warned))]
        return shown, len(flags) - len(shown)

    @property
    def flags(self) -> list[str]:
        """Everything outside a limit, then every warning the run printed (once each)."""
        said = {" ".join(t.split()) for t in self.summary.outside}
        seen, out = set(), []
        warned = [f"The run warned: {w}" for w in self.warnings if " ".join(w.split()) not in said]
        for text in [*self.summary.outside, *warned]:
            if text not in seen:
                seen.add(text)
                out.append(text)
        return out


_IMAGE = re.compile(r"!\[([^\]]*)\]\(([^)\s]+)\)")


def take_figures(markdown_text: str) -> tuple[str, list[Figure]]:
    """The images of a Markdown text moved out of it: (text without them, their :class:`Figure`s),
    for reports whose sections were written with their figures inline."""
    figures = [Figure(file, alt) for alt, file in _IMAGE.findall(markdown_text)]
    return _IMAGE.sub("", markdown_text), figures


def summary_tables(summary: Summary) -> list[str]:
    """The tables the box's numbers are read from, once each, in order."""
    return list(dict.fromkeys(n.table for n in summary.numbers if n.table))


def _environment() -> jinja2.Environment:
    return jinja2.Environment(loader=jinja2.FileSystemLoader(TEMPLATES), autoescape=False,
                              undefined=jinja2.StrictUndefined, keep_trailing_newline=True,
                              trim_blocks=True, lstrip_blocks=True)


def _demote(markdown_text: str) -> str:
    """Headings of a section's body one level below the section's own ("## x" -> "### x")."""
    return re.sub(r"^(#{2,5}) ", r"#\1 ", markdown_text, flags=re.MULTILINE)


def fixed_notation(markdown_text: str) -> str:
    """Numbers a study module printed in e-notation ("2.66e-10", also in messages of lower layers)
    in the display policy's form ("2.66×10⁻¹⁰"); code spans and blocks are left as they are."""
    pieces = re.split(r"(```.*?```|`[^`\n]*`)", markdown_text, flags=re.DOTALL)
    return "".join(p if p.startswith("`") else without_e_notation(p) for p in pieces)


def render_markdown(page: Page) -> str:
    env = _environment()
    env.filters["demote"] = _demote
    box, more = page.box_flags
    return fixed_notation(env.get_template("report.md.j2").render(page=page, flags=page.flags, box=box, more=more,
                                                                   tables=summary_tables(page.summary)))


_HEADER_CELL = re.compile(r"(<th[^>]*>)(.*?)(</th>)", re.DOTALL)
_JOINT = re.compile(r"(?<=[A-Za-z0-9)\]])([_@/])(?=[A-Za-z0-9(\[])")


def breakable_headers(html: str) -> str:
    """Every table header with a break opportunity (``<wbr>``) after each ``_``, ``@`` and ``/`` that
    joins two words ("peak_extension_force@v010_kN"): a narrow column wraps its header between the
    words of a name, never inside one (the CSS forbids breaking a word)."""
    def cell(m: re.Match) -> str:
        pieces = re.split(r"(<[^>]+>)", m.group(2))  # leave tags (a <code> span) as they are
        text = "".join(p if p.startswith("<") else _JOINT.sub(r"\1<wbr>", p) for p in pieces)
        return m.group(1) + text + m.group(3)

    return _HEADER_CELL.sub(cell, html)


def render_html(markdown_text: str, title: str) -> str:
    import markdown as md

    body = breakable_headers(md.markdown(markdown_text, extensions=["tables", "fenced_code", "md_in_html"]))
    # a table wider than its box scrolls inside it (the display policy keeps tables to 8 columns)
    body = body.replace("<table>", '<div class="table-scroll"><table>').replace("</table>", "</table></div>")
    return _environment().get_template("report.html.j2").render(title=title, body=body)


def write_page(writer, page: Page, name: str = "report") -> Path:
    """Write ``name.md`` and ``name.html`` of ``page`` with ``writer`` (a ReportWriter), after every
    figure it is still rendering."""
    writer.finish()
    if getattr(writer, "collection", None) is not None:
        writer.collection.pages[name] = page
    from workbench.fingerprint import fingerprint_words

    text = render_markdown(page).rstrip("\n") + "\n\n---\n\n" + fingerprint_words() + "\n"
    path = writer.text(f"{name}.md", text)
    writer.text(f"{name}.html", render_html(text, page.title))
    return path


def run_warnings(context) -> list[str]:
    """The warnings the study printed so far (collected by the study runner), once each."""
    out = []
    for w in getattr(context, "warnings", ()) or ():
        text = " ".join(str(w).split())
        if text not in out:
            out.append(text)
    return out


__all__ = ["Figure", "KeyNumber", "Page", "Section", "Summary", "breakable_headers", "render_html", "render_markdown",
           "run_warnings", "summary_tables", "take_figures", "write_page"]

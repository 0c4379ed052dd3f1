"""The HTML page at 1,200 px: figures as wide as the text column (>= 90 %) and table headers that
wrap between the words of a name, never inside one (headless Chromium; skipped, saying why, where it
cannot be had). A small synthetic page: fast, and independent of any study."""

from __future__ import annotations

import re

import numpy as np
import pandas as pd
import pytest
from headless import chromium  # tests/headless.py

from workbench.reports.display import page_table
from workbench.reports.page import Figure, KeyNumber, Page, Summary, breakable_headers, render_html, render_markdown
from workbench.reports.plotting import pyplot
from workbench.reports.writer import SAVEFIG

#: a header's words: the runs between spaces, "_", "@", "/" (where it may wrap)
MEASURE = """
const body = document.body, cs = getComputedStyle(body);
const column = body.clientWidth - parseFloat(cs.paddingLeft) - parseFloat(cs.paddingRight);
const out = {column: column, images: [], split: []};
document.querySelectorAll('img').forEach(i => out.images.push({src: i.getAttribute('src'),
  width: i.getBoundingClientRect().width, natural: i.naturalWidth}));
document.querySelectorAll('th').forEach(th => {
  const walker = document.createTreeWalker(th, NodeFilter.SHOW_TEXT);
  let node;
  while ((node = walker.nextNode())) {
    const re = /[^\\s_@\\/\\u200b]+/g; let m;
    while ((m = re.exec(node.textContent))) {
      const r = document.createRange(); r.setStart(node, m.index); r.setEnd(node, m.index + m[0].length);
      const tops = new Set(Array.from(r.getClientRects()).map(b => Math.round(b.top)));
      if (tops.size > 1) out.split.push(m[0]);
    }
  }
});
return out;
"""


def _page(tmp_path):
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(4, 2.5))  # a small figure: 440 px at the reports' 110 dpi
    ax.plot([0, 1], [0, 1])
    fig.savefig(tmp_path / "small.png", **SAVEFIG)
    plt.close(fig)
    wide = pd.DataFrame({"case": ["a", "b"], **{f"peak_extension_force_at_velocity_{k}_N": np.array([3.1e4, 2.9e4])
                                                for k in range(7)}})
    page = Page(title="T", summary=Summary("v.", [KeyNumber("p", "1 MPa")], "n."),
                findings="## Table\n\n" + page_table(wide), figures=[Figure("small.png", "a small figure")])
    html = tmp_path / "report.html"
    html.write_text(render_html(render_markdown(page), "T"))
    return html


def test_the_page_style_never_breaks_a_word_of_a_header():
    html = render_html("| peak_extension_force@v010_kN | b |\n| --- | --- |\n| 1 | 2 |\n", "T")
    style = html[html.index("<style>"):html.index("</style>")]
    assert "break-all" not in style and re.search(r"(?<![,\w])th\{[^}]*word-break:normal", style)
    assert "overflow-wrap:normal" in re.search(r"(?<![,\w])th\{[^}]*\}", style).group(0)
    assert "peak_<wbr>extension_<wbr>force@<wbr>v010_<wbr>kN" in html
    assert re.search(r"img\{[^}]*width:100%", style)
    assert breakable_headers("<td>a_b</td>") == "<td>a_b</td>"  # cells are left as they are


@pytest.fixture(scope="module")
def driver():
    d = chromium(900)
    yield d
    d.quit()


def test_figures_fill_the_text_column_and_headers_wrap_between_words(driver, tmp_path):
    html = _page(tmp_path)
    driver.get(html.resolve().as_uri())
    got = driver.execute_script(MEASURE)
    assert got["images"], "no figure on the page"
    for img in got["images"]:
        assert img["width"] >= 0.9 * got["column"], (f"{img['src']}: {img['width']:.0f} px wide in a "
                                                    f"{got['column']:.0f} px text column")
    assert not got["split"], f"header words split across lines: {got['split'][:5]}"

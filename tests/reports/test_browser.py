"""The HTML reports as a reader sees them: headless Chromium opens them at 1,200 px and checks that
every table is fully visible or scrolls, every image loads and no cell holds a stray "|"; and, for
each of the eight shipped reports, that its summary box is on the first screen, that no table (the
appendix opened) is wider than the page, that every table's first column is in view, that every
figure is at least 90 % of the text column wide and that no header word is split across lines.

Needs Debian's ``chromium`` and ``chromium-driver`` (``.ci/run`` installs them) and selenium; the
test is skipped, saying why, where they cannot be had."""

from __future__ import annotations

import time
from pathlib import Path

import pytest
from headless import chromium  # tests/headless.py
from shipped import SHIPPED, shipped_report  # tests/reports/shipped.py
from test_page_layout import MEASURE  # tests/reports/test_page_layout.py

from workbench.studies import run_study

ROOT = Path(__file__).resolve().parents[2]

SENSITIVITY = """
kind: sensitivity
name: small_sobol
design: {base: J6H36-02-00, overrides: {T: 45.0}, shielding: partial}
excitations:
  v010: {amplitude_m: 24.619e-3, velocity_amplitude_m_s: 0.1, cycles: 1, samples_per_cycle: 400}
parameters:
  d0: {distribution: normal, tolerance: 0.02, sigmas: 3, unit: mm}
  Cd1: {distribution: uniform, relative_tolerance: 0.10}
outputs:
  - peak_extension_force@v010
  - compression_plateau@v010
method: {name: sobol, N: 8, bootstrap: 20, convergence: false, wide_interval: 10}
uncertainty: {band: {bins: 20}}
"""

REDESIGN_TRIALS = 24


def _driver():
    return chromium(900)


CHECK = """
const out = {tables: [], images: [], pipes: []};
document.querySelectorAll('table').forEach((t, i) => {
  const box = t.parentElement;
  const scrolls = box && box.classList.contains('table-scroll') && getComputedStyle(box).overflowX === 'auto';
  const right = t.getBoundingClientRect().right;
  const visible = right <= document.documentElement.clientWidth + 1;
  out.tables.push({i: i, visible: visible, scrolls: scrolls, fits: box ? t.scrollWidth <= box.scrollWidth + 1 : true});
});
document.querySelectorAll('img').forEach(img => out.images.push({src: img.getAttribute('src'),
  ok: img.complete && img.naturalWidth > 0}));
// a "|" that split a row (a cell "a | b") or a table that did not render (a paragraph of "| ... |")
document.querySelectorAll('td, th').forEach(c => { if (c.textContent.includes(' | ')) out.pipes.push(c.textContent); });
document.querySelectorAll('p').forEach(p => {
  if (/^\\s*\\|.*\\|\\s*$/m.test(p.textContent)) out.pipes.push(p.textContent); });
return out;
"""


def _check(driver, html: Path):
    driver.get(html.resolve().as_uri())
    # a loaded machine may still be decoding the figures when the page's load event has fired
    deadline = time.monotonic() + 30.0
    while time.monotonic() < deadline and not driver.execute_script(
            "return Array.from(document.images).every(i => i.complete && i.naturalWidth > 0)"):
        time.sleep(0.2)
    got = driver.execute_script(CHECK)
    assert got["tables"], f"{html}: no table"
    for t in got["tables"]:
        assert t["visible"] or t["scrolls"], f"{html}: table {t['i']} runs off the page without a scrollbar"
    bad = [i["src"] for i in got["images"] if not i["ok"]]
    assert got["images"] and not bad, f"{html}: images not loaded: {bad}"
    assert not got["pipes"], f"{html}: stray '|' in cells: {got['pipes'][:3]}"


@pytest.fixture(scope="module")
def driver():
    d = _driver()
    yield d
    d.quit()


@pytest.mark.slow
def test_main_study_report_reads_in_a_browser(driver, tmp_path):
    out = run_study(ROOT / "studies" / "j6h36_characteristic.yaml", tmp_path / "characteristic")
    _check(driver, out / "report.html")


@pytest.mark.slow
def test_sensitivity_report_reads_in_a_browser(driver, tmp_path):
    study = tmp_path / "small_sobol.yaml"
    study.write_text(SENSITIVITY)
    out = run_study(study, tmp_path / "sobol")
    _check(driver, out / "report.html")


@pytest.mark.slow
def test_redesign_report_reads_in_a_browser(driver, tmp_path, monkeypatch):
    import yaml

    cfg = yaml.safe_load((ROOT / "studies" / "j6h36_redesign.yaml").read_text())
    cfg["search"].update(trials=REDESIGN_TRIALS, batch_size=12)
    cfg["tolerances"].pop("min_yield", None)  # a few trials: proposals (and their sign-off tables) to look at
    cfg["name"] = "small_redesign"
    for env in cfg.get("envelopes", []):
        if "csv" in env:
            env["csv"] = str(ROOT / "studies" / env["csv"])
    study = tmp_path / "small_redesign.yaml"
    study.write_text(yaml.safe_dump(cfg))
    monkeypatch.chdir(tmp_path)  # the optuna journal goes to runs/ here
    out = run_study(study, tmp_path / "redesign")
    _check(driver, out / "report.html")


PAGE = """
document.querySelectorAll('details').forEach(d => { d.open = false; });
const box = document.querySelector('.summary');
const out = {summary: box ? box.getBoundingClientRect().bottom : null, height: window.innerHeight,
             width: document.documentElement.clientWidth, tables: []};
document.querySelectorAll('details').forEach(d => { d.open = true; });  // the appendix too
document.querySelectorAll('table').forEach((t, i) => {
  const r = t.getBoundingClientRect();
  const first = t.querySelector('tr > :first-child');
  const f = first ? first.getBoundingClientRect() : r;
  out.tables.push({i: i, right: r.right, first_left: f.left, first_right: f.right,
                   head: (t.querySelector('tr') || t).textContent.trim().slice(0, 60)});
});
return out;
"""


@pytest.mark.slow
@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_report_opens_with_its_summary_and_fits_the_page(driver, name, tmp_path_factory):
    out = shipped_report(name, tmp_path_factory.getbasetemp())
    _check(driver, out / "report.html")
    got = driver.execute_script(PAGE)
    assert got["summary"] is not None, f"{name}: no summary box"
    assert got["summary"] <= got["height"], (f"{name}: the summary box ends at {got['summary']:.0f} px, below the "
                                             f"first screen ({got['height']} px)")
    measured = driver.execute_script(MEASURE)  # the appendix is open (PAGE opened it)
    narrow = [(i["src"], round(i["width"])) for i in measured["images"] if i["width"] < 0.9 * measured["column"]]
    assert not narrow, f"{name}: figures narrower than 90 % of the {measured['column']:.0f} px text column: {narrow}"
    assert not measured["split"], f"{name}: header words split across lines: {measured['split'][:5]}"
    for t in got["tables"]:
        assert t["right"] <= got["width"] + 1, f"{name}: table {t['i']} ({t['head']}) is wider than the page"
        assert 0 <= t["first_left"] and t["first_right"] <= got["width"] + 1, \
            f"{name}: the first column of table {t['i']} ({t['head']}) is out of view"

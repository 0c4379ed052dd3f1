"""The display policy: fixed notation, one display unit per quantity, round-off as 0 only in a difference,
tables at most 8 columns wide;
and every shipped report's tables read that way (slow: runs the eight shipped studies)."""

from __future__ import annotations

import re

import numpy as np
import pandas as pd
import pytest
from shipped import SHIPPED, shipped_report  # tests/reports/shipped.py

from workbench.reports.display import MAX_COLUMNS, difference, number, page_table, quantity
from workbench.reports.page import Figure, KeyNumber, Page, Section, Summary, render_html, render_markdown

E_NOTATION = re.compile(r"(?<![\w.])\d+(?:\.\d+)?[eE][+-]?\d+(?![\w.])")
ROUND_OFF = re.compile(r"×10⁻(1[5-9]|[2-9]\d)")  # below 1e-15 in a display unit: round-off, not data


def test_numbers_read_in_fixed_notation_and_only_a_difference_rounds_to_zero():
    assert number(31325.7) == "31330" and number(0.010552) == "0.01055" and number(0.3018) == "0.3018"
    assert quantity(31325.7, "N", of="peak_extension_force@v010") == "31.33 kN"
    assert quantity(298.94, "N", of="compression_plateau") == "298.9 N" and quantity(298.94, "N") == "298.9 N"
    assert quantity(3.8035376e7, "Pa") == "38.04 MPa" and quantity(0.010552, "m") == "10.55 mm"
    assert quantity(5.84789e-26, "J") == "5.848×10⁻²⁶ J"  # not a difference: printed as it is
    assert difference(5.84789e-26, "J") == "≈ 0 J"  # a kinetic energy that is a computed zero
    assert difference(1e-7, "N", 3.1e4, of="peak_extension_force") == "≈ 0 kN"  # below 1e-9 of 31 kN
    assert difference(0.0, "N", 3.1e4) == "0 N"  # "0" only for 0
    assert difference(2.0, "N", 3.1e4) == "2 N"
    assert number(1.24e-9) == "1.24×10⁻⁹"  # a valve coefficient: powers of ten, never e-notation
    assert quantity(5e-10, "m^4") == "5×10⁻¹⁰ m^4"
    assert number(float("nan")) == "" and number(True) == "yes"


def test_a_table_in_the_page_is_in_display_units_and_at_most_8_columns():
    df = pd.DataFrame({"case": ["a", "b", "c"] * 4, **{f"f{k}_N": np.linspace(1e3, 5e4, 12) for k in range(12)},
                       "spread": [1.11e-16] + [0.05] * 11, "x_m": [0.0106] * 12})
    md = page_table(df)
    tables = [t for t in md.split("\n\n") if t.startswith("|")]
    assert len(tables) == 2
    for t in tables:
        header = t.splitlines()[0]
        assert header.startswith("| case |")  # every part starts with the key column
        assert header.count("|") - 1 <= MAX_COLUMNS
    assert "f0_N" in md and "x_mm" in md and "10.6" in md and "e+" not in md and "e-" not in md
    assert "| ≈ 0 | 10.6" in md  # the 1.11e-16 spread is round-off, not 0 and not a value
    few = page_table(df.head(3))  # few rows: transposed, not split
    assert few.count("\n|") + 1 == df.shape[1] + 1 and few.splitlines()[0].count("|") - 1 == 4


def test_the_page_opens_with_the_summary_and_says_every_warning():
    page = Page(title="T", summary=Summary("verdict in one sentence.", [KeyNumber("p", "38 MPa", "≤ 25 MPa", True,
                                                                                "loop_figures.csv")],
                                           "do this next.", outside=["p above its rating."]),
                findings="## Details\nmore", figures=[Figure("f.png", "a figure")],
                appendix=[Section("Full table", page_table(pd.DataFrame({"a": [1.0], "b": [2.0]})))],
                warnings=["speed 350 km/h is above 70 % of the wave speed"])
    md = render_markdown(page)
    box = md[md.index('<div class="summary"'):md.index("</div>")]
    assert "verdict in one sentence." in box and "do this next." in box and "**38 MPa** (outside)" in box
    assert "The run warned: speed 350 km/h" in box and md.count("The run warned: speed 350 km/h") == 2
    assert "*Read from [`loop_figures.csv`](loop_figures.csv) in this folder.*" in box
    assert md.index("## Findings") < md.index("### Details") < md.index("## Figures")
    html = render_html(md, "T")
    assert html.index('<div class="summary">') < html.index("<details>") < html.rindex("<table>")
    assert "<details>" in html and '<div class="summary">' in html and "<table>" in html


def check_tables(markdown_text: str, where: str) -> list[str]:
    """Every display table of a report: at most 8 columns, no e-notation, no round-off as data."""
    problems = []
    text = re.sub(r"`[^`\n]*`", "", re.sub(r"```.*?```", "", markdown_text, flags=re.DOTALL))
    for block in re.split(r"\n\s*\n", text):
        rows = [r for r in block.splitlines() if r.startswith("|")]
        if len(rows) < 2:
            continue
        cols = len(re.split(r"(?<!\\)\|", rows[0])) - 2
        if cols > MAX_COLUMNS:
            problems.append(f"{where}: a table of {cols} columns: {rows[0][:80]}")
        for r in rows:
            if E_NOTATION.search(r):
                problems.append(f"{where}: e-notation in {r[:120]}")
            if ROUND_OFF.search(r):
                problems.append(f"{where}: round-off printed as a value in {r[:120]}")
    return problems


@pytest.mark.slow
@pytest.mark.parametrize("name", SHIPPED)
def test_every_shipped_report_reads_in_the_display_policy(name, tmp_path_factory):
    out = shipped_report(name, tmp_path_factory.getbasetemp())
    text = (out / "report.md").read_text()
    problems = check_tables(text, name)
    assert not problems, "\n".join(problems[:10])
    assert not E_NOTATION.search(re.sub(r"`[^`\n]*`", "", re.sub(r"```.*?```", "", text, flags=re.DOTALL))), \
        f"{name}: e-notation in the prose"
    # the box names the tables its numbers are read from, and each is in the folder
    box = text[text.index('<div class="summary"'):text.index("</div>")]
    named = re.findall(r"\[`([\w.@-]+\.csv)`\]", box)
    assert named, f"{name}: the summary box names no table"
    assert all((out / t).is_file() for t in named), f"{name}: the box names missing tables {named}"


def test_a_unit_column_is_relabelled_only_where_its_values_are_converted():
    # a table whose values a report already formatted keeps its own units (the sign-off table once
    # printed "kN" beside values in N); converted rows get their display unit, small forces in N
    from workbench.reports.display import display_frame

    formatted = pd.DataFrame({"criterion": ["violation", "pressure"], "unit": ["N", "MPa"],
                              "baseline": ["3908", "40.38"]})
    assert list(display_frame(formatted)["unit"]) == ["N", "MPa"]
    si = pd.DataFrame({"criterion": ["peak_extension_force@v010", "compression_plateau@v010", "pressure"],
                       "unit": ["N", "N", "Pa"], "baseline": [31330.0, 297.5, 4.038e7]})
    shown = display_frame(si)
    assert list(shown["unit"]) == ["kN", "N", "MPa"]
    assert list(shown["baseline"]) == ["31.33", "297.5", "40.38"]


def test_a_small_physical_value_is_never_printed_as_zero():
    # each row another quantity: a 5e-10 valve gain beside 80 N of friction and an error of a few
    # percent is a value, not round-off (the recovery table once printed it "0")
    from workbench.reports.display import display_frame

    params = pd.DataFrame({"parameter": ["f_c", "Cd1", "valve_gain"], "true": [80.0, 0.68, 5.082636e-10],
                           "estimate": [79.1, 0.6801, 5.1e-10], "error_percent": [-1.1, 0.01, 0.34]})
    shown = display_frame(params)
    assert list(shown["true"]) == ["80", "0.68", "5.083×10⁻¹⁰"] and shown["estimate"].iloc[2] == "5.1×10⁻¹⁰"
    # the identifiability table: singular values relative to the largest, 1e-12 is the finding
    ident = display_frame(pd.DataFrame({"where": ["start", "start"], "singular_value_relative": [1.0, 1.2e-12]}))
    assert list(ident["singular_value_relative"]) == ["1", "1.2×10⁻¹²"]
    # a plain column: a small value is itself; a spread or difference column: round-off is 0
    assert list(display_frame(pd.DataFrame({"energy": [1.0, 1e-16]}))["energy"]) == ["1", "1×10⁻¹⁶"]
    assert list(display_frame(pd.DataFrame({"energy_spread": [1.0, 1e-16, 0.0]}))["energy_spread"]) == ["1", "≈ 0", "0"]
    forces = display_frame(pd.DataFrame({"baseline_N": [31330.0, 297.5], "change_N": [1e-9, 12.5]}))
    assert list(forces["change_N"]) == ["≈ 0", "12.5"] and list(forces["baseline_N"]) == ["31330", "297.5"]
    named = display_frame(pd.DataFrame({"a": [1.0, 1e-17]}), differences=["a"])
    assert list(named["a"]) == ["1", "≈ 0"]


def test_a_markdown_table_shows_0_exactly_where_its_csv_holds_0(tmp_path):
    # the Ce table: a spread over pressures of 1.1e-16 (round-off of a constant) in three rows, 0 in one
    from workbench.reports import ReportWriter

    ce = pd.DataFrame({"source": ["plate"] * 4 + ["table"], "Ce": [0.7543, 2.096, 0.5419, 1.506, 0.3153],
                       "spread_over_pressures": [1.110223025e-16, 0.0, 1.110223025e-16, 2.220446049e-16, 0.0012],
                       "ratio_to_paper": [2.392, 6.648, 1.719, 4.776, 0.9999]})
    md = ReportWriter(tmp_path).table("ce", ce)
    csv = pd.read_csv(tmp_path / "ce.csv")
    cells = [r.split("|")[1:-1] for r in md.splitlines()[2:]]
    shown_zero = sum(c.strip() == "0" for row in cells for c in row)
    assert shown_zero == int((csv.select_dtypes("number") == 0).sum().sum()) == 1
    assert [row[2].strip() for row in cells] == ["≈ 0", "0", "≈ 0", "≈ 0", "0.0012"]


def test_one_display_unit_per_force_in_every_table_and_sentence():
    # the unit follows what the force is, never the values of one table: the plateau is in N and the
    # peak extension force in kN in every report, as in the sensitivity module's own tables
    from workbench.evaluation.catalogue import output_catalogue
    from workbench.reports.display import display_frame, force_quantity
    from workbench.sensitivity.methods import display_unit

    for name, kind in output_catalogue().items():
        if kind.unit == "N":
            assert force_quantity(name).unit == display_unit("N", name)[0], name
    small = display_frame(pd.DataFrame({"peak_extension_force_N": [31330.0, 900.0]}))
    large = display_frame(pd.DataFrame({"peak_extension_force_N": [31330.0, 35000.0]}))
    assert list(small.columns) == list(large.columns) == ["peak_extension_force_kN"]
    plateau = display_frame(pd.DataFrame({"compression_plateau_N": [297.5, 1200.0]}))
    assert list(plateau.columns) == ["compression_plateau_N"] and list(plateau.iloc[:, 0]) == ["297.5", "1200"]
    # the redesign's sign-off rows, named in words: by what they are, not by their size
    from workbench.studies.optimize.summary import shown

    assert shown(9000.0, "N", "peak extension force at v010 (worst condition)") == "9 kN"
    assert shown(12000.0, "N", "compression plateau at v010 (worst condition)") == "12000 N"
    assert shown(41.7, "N", "envelope extension_v010 violation (T=20)") == "41.7 N"
    assert display_unit("N", "envelope_violation@v010") == ("N", 1.0)  # the Sobol report's unit too

"""The explorer on a design with a shim stack as built: the page draws the shims and their lift curve,
a changed shim diameter is the same change as in a study file, and the drawing and the curve follow it."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from workbench.damper import load_design, make_batch, reference_design
from workbench.damper.model import lift_knots
from workbench.explorer import model

ROOT = Path(__file__).resolve().parents[2]
CROSSOVER = ROOT / "studies" / "examples" / "own_damper" / "pd28_crossover.yaml"


@pytest.fixture(scope="module")
def design():
    return load_design(CROSSOVER)


def test_the_drawing_holds_each_shims_diameter_and_a_change_is_a_study_files_change(design):
    drawing = model.drawing_of(design, amplitude_mm=18.0, velocity_m_s=0.1)  # the PD-28's half stroke is 20 mm
    assert drawing.shim_diameters_mm == (13.0, 6.0, 13.0)
    wider = dataclasses.replace(drawing, shim_diameters_mm=(13.0, 7.5, 13.0))
    got = model.design_of(design, wider)
    want = make_batch(design, {"crossover.diameter": 7.5e-3})
    a, b = got.params["valve_lift_table"], want.params["valve_lift_table"]  # thicknesses via mm: round-off
    np.testing.assert_allclose(a[..., 0], b[..., 0], rtol=1e-9)
    np.testing.assert_allclose(a[..., 1], b[..., 1], rtol=0, atol=1e-6 * np.abs(b[..., 1]).max())
    assert model.drawing_of(reference_design()).shim_diameters_mm == ()  # equal shims: no diameters


def test_the_stack_view_draws_every_shim_and_the_kernels_lift(design):
    view = model.stack_view(design)
    assert view["right"] == pytest.approx([6.5, 3.0, 6.5]) and view["left"] == pytest.approx([2.2] * 3)
    assert view["bottom"] == pytest.approx([0.0, 0.25, 0.35]) and view["top"] == pytest.approx([0.25, 0.35, 0.75])
    kp, ks = lift_knots(design)
    P = view["P_MPa"] * 1e6
    expected = np.minimum(np.sum(ks[0] * np.maximum(P[:, None] - kp[0], 0.0), axis=1),
                          design.params["valve_max_lift"][0])
    np.testing.assert_allclose(view["lift_mm"], expected * 1e3, rtol=1e-12)
    stiffer = model.stack_view(make_batch(design, {"crossover.diameter": 8e-3}))
    assert stiffer["lift_mm"][-1] < view["lift_mm"][-1]  # a wider crossover makes the stack stiffer
    equal = model.stack_view(reference_design())
    assert len(set(equal["right"])) == 1 and equal["lift_mm"][-1] > 0


def test_the_page_redraws_the_stack_for_a_changed_shim_diameter(design):
    from workbench.explorer.page import Explorer, Start

    drawing = model.drawing_of(design, amplitude_mm=18.0, velocity_m_s=0.1)  # within the PD-28's stroke
    page = Explorer.__new__(Explorer)  # the controls and the stack plots (the loop, sweep and lowering apart)
    page.start = Start(design, "PD-28 crossover valve", drawing, None, None, [], Path("explorer_design.yaml"))
    page.drawing, page.design, page.version = drawing, design, 0
    page._controls()
    page._stack_plots()
    assert [w.name for w in page.shim_dia] == ["shim_diameter_0", "shim_diameter_1", "shim_diameter_2"]
    assert page.shim_count.disabled  # the stack as built keeps its shims; their sizes change
    assert page.read_drawing().shim_diameters_mm == (13.0, 6.0, 13.0)
    before = list(page.lift_src.data["lift_mm"])
    changed = dataclasses.replace(page.read_drawing(), shim_diameters_mm=(13.0, 8.0, 13.0))
    page._show_stack(model.design_of(design, changed))  # what a change of the box does after the loop
    assert page.stack_src.data["right"][1] == pytest.approx(4.0)
    assert page.lift_src.data["lift_mm"][-1] < before[-1]

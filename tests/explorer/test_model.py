"""The explorer's model without a browser: the controls' drawing is the design it shows, bad values
get the study files' messages, the saved design file loads and keeps its provenance."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import yaml

import workbench
from workbench.damper import load_design, make_batch, reference_design, simulate
from workbench.errors import InputError, StudyFileError
from workbench.explorer import model
from workbench.pantograph import lowering_metrics

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def ref():
    return reference_design()


def test_the_start_drawing_is_the_start_design(ref):
    drawing = model.drawing_of(ref)
    assert drawing.d0_mm == pytest.approx(0.6) and len(drawing.inlet_positions_mm) == 6
    ex = drawing.excitation()
    a, b = simulate(ref, ex).force, simulate(model.design_of(ref, drawing), ex).force
    np.testing.assert_allclose(b, a, rtol=0, atol=1e-9 * np.abs(a).max())


def test_a_changed_control_is_the_same_change_as_in_a_study_file(ref):
    drawing = dataclasses.replace(model.drawing_of(ref), d0_mm=0.8, T_degC=20.0)
    ex = drawing.excitation()
    got = simulate(model.design_of(ref, drawing), ex).force
    want = simulate(make_batch(ref, {"d0": 0.8e-3, "T": 20.0}), ex).force
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-9 * np.abs(want).max())
    assert np.abs(got - simulate(ref, ex).force).max() > 1e3  # and it is a change [N]


@pytest.mark.parametrize("edit, override", [
    ({"d0_mm": 700.0}, {"d0": 0.7}),
    ({"shims_mm": (2.0, 0.5, 0.5, 0.5, 0.5)}, {"h1": 2.0e-3}),
    ({"inlet_diameters_mm": (20.0,) * 6}, {"d1": 20.0e-3}),
])
def test_bad_values_get_the_study_files_plausibility_messages(ref, edit, override):
    with pytest.raises(InputError) as page:
        model.design_of(ref, dataclasses.replace(model.drawing_of(ref), **edit))
    with pytest.raises(StudyFileError) as study:
        workbench.study_config(kind="characteristic", design={"overrides": override})
    rule = study.value.message.split(" must ", 1)[1]
    assert " must " + rule in str(page.value)


def test_an_excitation_beyond_the_stroke_is_refused(ref):
    with pytest.raises(InputError, match="beyond the damper's half stroke 25 mm"):
        model.design_of(ref, dataclasses.replace(model.drawing_of(ref), amplitude_mm=30.0))


def test_saved_design_loads_with_explorer_provenance(ref, tmp_path):
    drawing = dataclasses.replace(model.drawing_of(ref), d0_mm=0.75, inlet_positions_mm=(5.0, 6.4, 8.0),
                                  inlet_diameters_mm=(1.1, 1.0, 0.9), shims_mm=(0.3, 0.3, 0.3),
                                  outlets=(("d2", 3, 1.2), ("d3", 2, 1.1), ("d4", 1, 1.1)))
    design = model.design_of(ref, drawing)
    path = model.save_design(design, ref, tmp_path / "drawn.yaml", start="J6H36-02-00")
    text = yaml.safe_load(path.read_text())
    assert text["parameters"]["d0"]["provenance"] == "explorer"
    assert text["parameters"]["D"]["provenance"] == ref.info["D"].provenance  # unchanged: the start's
    assert text["inlet_orifices"]["positions"]["provenance"] == "explorer"
    assert [o["provenance"] for o in text["outlet_orifices"]] == ["explorer", ref.info["d3"].provenance,
                                                                 ref.info["d4"].provenance]
    back = load_design(path)
    ex = drawing.excitation()
    np.testing.assert_allclose(simulate(back, ex).force, simulate(design, ex).force, rtol=0, atol=1e-6)
    with pytest.raises(InputError, match="ends in .yaml|ending in .yaml"):
        model.save_design(design, ref, tmp_path / "drawn.txt", start="J6H36-02-00")


def test_envelopes_and_details(ref):
    envelopes = model.read_envelopes(ROOT / "studies" / "data" / "j6h36_redesign_envelope.csv")
    assert [(n, e.branch) for n, e in envelopes] == [("extension_v010", "extension"),
                                                     ("compression_v010", "compression")]
    lp = model.loop(ref, model.drawing_of(ref).excitation())
    det = model.details(lp, envelopes)
    low = lowering_metrics(ref).iloc[0]
    for k in ("lowering_time_s", "touchdown_velocity_m_s", "clear_time_s"):
        assert det.figures[k] == pytest.approx(low[k], rel=1e-9), k
    assert det.figures["envelope_violation:extension_v010"] > 1000  # the baseline's cushion is above 20 kN
    assert det.figures["envelope_violation:compression_v010"] == 0.0
    rows = model.signoff_rows(det.figures, det.figures)
    flagged = {r["what"]: r["flag"] for r in rows if r["flag"]}
    assert "above the rated 25 MPa" in flagged["largest annulus pressure"]  # 38 MPa against 25
    assert len(det.sweep) == len(model.SWEEP_M_S)


def test_explore_command_refuses_bad_start_files_in_one_line(tmp_path, capsys):
    from workbench.cli import main

    assert main(["explore", str(tmp_path / "absent.yaml"), "--no-browser"]) == 2
    assert "absent.yaml: design file not found" in capsys.readouterr().err
    (tmp_path / "bad.csv").write_text("x_m,lower_N\n0,1\n")
    assert main(["explore", "--envelope", str(tmp_path / "bad.csv"), "--no-browser"]) == 2
    assert "needs columns ['x_m', 'lower_N', 'upper_N']" in capsys.readouterr().err


def test_a_study_file_or_a_design_file_can_be_the_start(tmp_path):
    design, label = model.load_start(ROOT / "studies" / "j6h36_characteristic.yaml")
    assert design.n == 1 and "design of the study" in label
    design, label = model.load_start(ROOT / "tests" / "optimization" / "data" / "j6h36_redesign" / "P1.yaml")
    assert label == "j6h36_redesign P1 (P1.yaml)" and model.drawing_of(design).inlet_diameters_mm == (1.1, 1.1, 0.5)

"""A shim stack as built in a design file: the equal-radius case is today's eq. (17) exactly; a
tapered or crossover stack gives the valve its lift table; a stale table is never used."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from workbench.cli import main
from workbench.damper import load_design, make_batch, simulate
from workbench.damper.model import VALVE_LIFT_TABLE
from workbench.errors import InputError
from workbench.excitation import sinusoid

EXAMPLE = Path(__file__).resolve().parents[2] / "studies" / "examples" / "own_damper" / "pd28_damper.yaml"
EXCITATION = dict(amplitude=0.018, velocity_amplitude=0.1, samples_per_cycle=300, cycles=2)


def variant(tmp_path: Path, stack: dict, **parameters) -> Path:
    data = {"file": "damper_design", "name": "PD-28 variant", "source": "test", "extends": str(EXAMPLE),
            "parameters": parameters, "shim_stack": stack}
    path = tmp_path / "variant.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path


def test_an_equal_radius_stack_written_as_built_is_the_thickness_list_exactly(tmp_path):
    ref = load_design(EXAMPLE)
    stack = {"clamp_radius": "2.2 mm", "shims": [{"diameter": "13 mm", "thickness": "0.4 mm"} for _ in range(4)]}
    same = load_design(variant(tmp_path, stack))
    assert VALVE_LIFT_TABLE not in same.params  # eq. (17), with the design's own Cw
    ex = sinusoid(**EXCITATION)
    np.testing.assert_array_equal(simulate(same, ex).force, simulate(ref, ex).force)


def test_a_crossover_stack_gives_a_lift_table_with_a_knee_and_a_different_compression_force(tmp_path):
    stack = {"clamp_radius": "2.2 mm", "shims": [{"diameter": "13 mm", "thickness": "0.25 mm"},
                                                 {"diameter": "6 mm", "thickness": "0.1 mm"},
                                                 {"diameter": "13 mm", "thickness": "0.4 mm"}]}
    design = load_design(variant(tmp_path, stack))
    table = design.params[VALVE_LIFT_TABLE][0]
    knots = table[np.isfinite(table[:, 0])]
    assert knots.shape[0] >= 2  # the crossover closes: the slope changes
    res = simulate(design, sinusoid(**EXCITATION))
    assert res.converged.all()
    ref = simulate(load_design(EXAMPLE), sinusoid(**EXCITATION))
    assert not np.allclose(res.force, ref.force, rtol=1e-3)


def test_a_stack_that_disagrees_with_the_valve_radii_is_named(tmp_path, capsys):
    stack = {"clamp_radius": "2.0 mm", "shims": [{"diameter": "14 mm", "thickness": "0.3 mm"}]}
    assert main(["validate", str(variant(tmp_path, stack))]) == 2
    err = capsys.readouterr().err
    assert "parameters.r0" in err and "parameters.r_s" in err and "Traceback" not in err


def test_overriding_a_shim_of_an_as_built_stack_gives_the_table_of_a_file_with_that_shim(tmp_path):
    stack = {"clamp_radius": "2.2 mm", "shims": [{"diameter": "13 mm", "thickness": "0.3 mm"},
                                                 {"diameter": "10 mm", "thickness": "0.3 mm"}]}
    design = load_design(variant(tmp_path, stack))
    assert VALVE_LIFT_TABLE in design.params
    batch = make_batch(design, {"h1": [0.3e-3, 0.35e-3]})  # h1 is shim 0 of the stack: its table is rebuilt
    stack["shims"][0]["thickness"] = "0.35 mm"
    thicker = load_design(variant(tmp_path, stack))
    np.testing.assert_array_equal(batch.params[VALVE_LIFT_TABLE][0], design.params[VALVE_LIFT_TABLE][0])
    np.testing.assert_array_equal(batch.params[VALVE_LIFT_TABLE][1], thicker.params[VALVE_LIFT_TABLE][0])
    assert batch.shim_thicknesses[1, 0] == pytest.approx(0.35e-3)
    with pytest.raises(InputError, match="r_s.*shim\\[0\\].diameter"):
        make_batch(design, {"r_s": 6.6e-3})
    batch = make_batch(design, {"d0": [0.5e-3, 0.55e-3]})  # other parameters vary as usual
    assert batch.params[VALVE_LIFT_TABLE].shape[0] == 2

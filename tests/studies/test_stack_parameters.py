"""Studies on a design with a shim stack as built: per-shim parameters in batches, Sobol parameter
files and the redesign space (stock sizes), the stress and lift-stop constraints from the contact
solution, and designs written back as files that load to the same results."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from workbench.cli import main
from workbench.damper import load_design, make_batch, simulate
from workbench.damper.model import VALVE_LIFT_TABLE
from workbench.damper.stack_batch import TABLES, stack_of
from workbench.errors import InputError
from workbench.excitation import sinusoid
from workbench.optimization import Constraints, Objective
from workbench.optimization.objectives import Evaluator
from workbench.optimization.space import DesignSpace, Values, Variable
from workbench.shim import stack_response, stop_pressure

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "studies" / "examples" / "own_damper"
CROSSOVER = EXAMPLE / "pd28_crossover.yaml"
EXCITATION = dict(amplitude=0.018, velocity_amplitude=0.1, samples_per_cycle=200, cycles=2)


def _variant(tmp_path: Path, crossover_mm: float, **stack) -> Path:
    shims = [{"diameter": "13 mm", "thickness": "0.25 mm"}, {"diameter": f"{crossover_mm} mm", "thickness": "0.1 mm"},
             {"diameter": "13 mm", "thickness": "0.4 mm"}]
    data = {"file": "damper_design", "name": "PD-28 crossover variant", "source": "test", "extends": str(CROSSOVER),
            "shim_stack": {"clamp_radius": "2.2 mm", "shims": shims, **stack}}
    path = tmp_path / f"variant_{crossover_mm}_{len(stack)}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def design():
    return load_design(CROSSOVER)


def test_a_batch_of_crossover_diameters_has_the_tables_of_the_design_files_with_them(design, tmp_path):
    before = TABLES.solves
    batch = make_batch(design, {"crossover.diameter": [6e-3, 7e-3, 6e-3, 7e-3, 7e-3]})
    assert TABLES.solves - before <= 2  # one table per distinct stack (6 mm may be cached already)
    np.testing.assert_array_equal(batch.params[VALVE_LIFT_TABLE][0], design.params[VALVE_LIFT_TABLE][0])
    seven = load_design(_variant(tmp_path, 7.0))
    for i in (1, 3, 4):
        np.testing.assert_array_equal(batch.params[VALVE_LIFT_TABLE][i], seven.params[VALVE_LIFT_TABLE][0])
    np.testing.assert_array_equal(batch.value("crossover.diameter"), [6e-3, 7e-3, 6e-3, 7e-3, 7e-3])
    ex = sinusoid(**EXCITATION)
    np.testing.assert_allclose(simulate(batch[1], ex).force, simulate(seven, ex).force, rtol=1e-12, atol=0)


def test_a_face_shim_change_moves_the_valve_radius_and_a_bad_stack_names_the_design(design):
    batch = make_batch(design, {"shim[0].diameter": [13e-3, 13.2e-3], "shim[2].diameter": [13e-3, 13.2e-3]})
    np.testing.assert_allclose(batch.params["r_s"], [6.5e-3, 6.6e-3])
    with pytest.raises(InputError, match=r"design 1 of 2.*larger than the face shim"):
        make_batch(design, {"shim[0].diameter": [13e-3, 12e-3]})
    with pytest.raises(InputError, match="lift_stop.gap"):
        make_batch(design, {"lift_stop.gap": 1e-4})  # this stack has no lift stop
    with pytest.raises(InputError, match="no shim stack as built"):
        make_batch(load_design(EXAMPLE / "pd28_damper.yaml"), {"shim[0].diameter": 13e-3})


def test_a_sobol_study_takes_per_shim_parameters_in_their_units(tmp_path):
    from workbench.studies import load_study
    from workbench.studies.sensitivity.schema import build_plan

    data = yaml.safe_load((EXAMPLE / "sobol.yaml").read_text(encoding="utf-8"))
    data["design"]["base"] = str(CROSSOVER)
    data["parameters"] = {"crossover.diameter": {"bounds": [5.5, 7.5], "unit": "mm", "provenance": "test"},
                          "shim[0].thickness": {"distribution": "normal", "tolerance": 0.01, "unit": "mm",
                                                "provenance": "test"}}
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    _, config = load_study(path)
    plan = build_plan(config, path)
    assert plan.names == ("crossover.diameter", "shim[0].thickness")
    assert plan.distributions[0].support == pytest.approx((5.5e-3, 7.5e-3))
    data["parameters"]["crossover.diameter"]["unit"] = "N"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    assert main(["validate", str(path)]) == 2


def test_the_redesign_space_snaps_a_shim_to_the_catalogue(design):
    space = DesignSpace(design, [Variable("crossover.diameter", Values(choices=(5e-3, 6e-3, 8e-3)))])
    point = space.round({"crossover.diameter": 7.2e-3})
    assert point == {"crossover.diameter": 8e-3}
    batch = space.batch([point, {"crossover.diameter": 5e-3}])
    np.testing.assert_array_equal(batch.value("crossover.diameter"), [8e-3, 5e-3])


def test_stress_and_stop_constraints_come_from_the_contact_solution(tmp_path):
    stopped = load_design(_variant(tmp_path, 6.0, lift_stop={"radius": "5 mm", "gap": "0.3 mm"}))
    space = DesignSpace(stopped, [Variable("lift_stop.gap", Values(choices=(0.05e-3, 0.3e-3)))])
    ex = {"v010": sinusoid(**EXCITATION)}
    limits = Constraints(ligament_min=None, stroke_clearance=None, shim_stress_allowable=1.2e9,
                         stop_pressure_min=2.0e6)
    ev = Evaluator(space, [Objective("peak_compression_force", excitation="v010")], limits, excitations=ex)
    assert ev.constraint_names[-2:] == ["shim_stress", "lift_stop"]
    out = ev.evaluate([{"lift_stop.gap": 0.05e-3}, {"lift_stop.gap": 0.3e-3}])
    ce = float(stopped.params["Ce"][0])
    for i, gap in enumerate((0.05e-3, 0.3e-3)):
        stack = stack_of(space.batch([{"lift_stop.gap": gap}]))
        p_stop = stop_pressure(stack) / ce
        assert out.details["stop_pressure_Pa"].iloc[i] == pytest.approx(p_stop, rel=1e-12)
        assert out.constraints[i, -1] == pytest.approx(1.0 - min(p_stop / 2.0e6, 10.0), abs=1e-12)
        pc = float(out.details["compression_pressure@v010"].iloc[i])
        sigma = float(out.details["shim_stress_Pa"].iloc[i])
        direct = stack_response(stack, [ce * pc]).max_bending_stress.max()
        assert sigma == pytest.approx(direct, rel=2e-2)  # linear between the sampled pressures
        assert out.constraints[i, -2] == pytest.approx(sigma / 1.2e9 - 1.0, rel=1e-12, abs=1e-12)
    assert out.details["stop_pressure_Pa"].iloc[0] < out.details["stop_pressure_Pa"].iloc[1]


@pytest.mark.parametrize("writer", ["calibration", "proposal"])
def test_a_changed_stack_written_back_loads_to_the_same_results(design, tmp_path, writer):
    from workbench.identification.design_file import parameter_file, parameter_file_text
    from workbench.optimization.proposals import parameter_file as proposal_file

    changed = make_batch(design, {"crossover.diameter": 7e-3, "shim[2].thickness": 0.35e-3, "d0": 0.62e-3})
    ex = sinusoid(**EXCITATION)
    before = simulate(changed, ex).force
    if writer == "calibration":
        text = parameter_file_text(parameter_file(changed, name="calibrated", source="test"))
    else:
        text = yaml.safe_dump({"file": "damper_design", **proposal_file(changed, design, name="P1", origin="test")},
                              sort_keys=False)
    path = tmp_path / f"{writer}.yaml"
    path.write_text(text, encoding="utf-8")
    assert main(["validate", str(path)]) == 0
    loaded = load_design(path)
    assert stack_of(loaded).key() == stack_of(changed).key()
    np.testing.assert_allclose(simulate(loaded, ex).force, before, rtol=1e-9, atol=1e-9 * np.max(np.abs(before)))

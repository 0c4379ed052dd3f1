"""Design files as an engineer writes them: units honoured, every problem named in one run, nothing
borrowed without ``extends:``, the schema documented from itself."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from workbench.cli import main
from workbench.damper import load_design, simulate
from workbench.damper.design_schema import PARAMETERS, template_text
from workbench.damper.design_show import design_text, not_set_by_file
from workbench.errors import FileProblems
from workbench.excitation import sinusoid

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "studies" / "examples" / "own_damper" / "pd28_damper.yaml"


def example_data() -> dict:
    return yaml.safe_load(EXAMPLE.read_text(encoding="utf-8"))


def si_version(design) -> dict:
    """The same damper written in SI: every value a bare number in its SI unit, no ``units:``."""
    params = {}
    for name, values in design.params.items():
        if name in ("valve_max_lift", "relief_pressure", "relief_gain"):
            continue  # left to the schema's defaults, as in the example file
        params[name] = float(values[0])
    return {"file": "damper_design", "name": design.name, "source": "the example in SI", "parameters": params,
            "inlet_orifices": {"holes": [{"position": float(x), "diameter": float(d)} for x, d in
                                         zip(design.inlet_positions[0], design.inlet_diameters[0])]},
            "outlet_orifices": [{"symbol": "d2", "count": 2, "diameter": float(design.outlet_diameters[0, 0])},
                                {"symbol": "d3", "count": 2, "diameter": float(design.outlet_diameters[0, 2])}],
            "shim_stack": {"thicknesses": [float(h) for h in design.shim_thicknesses[0]]}}


def write(tmp_path: Path, data: dict, name: str = "damper.yaml") -> Path:
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path


def test_the_example_in_mm_and_the_same_damper_in_si_are_the_same_design(tmp_path):
    mm = load_design(EXAMPLE)
    si = load_design(write(tmp_path, si_version(mm)))
    assert mm.params["D"][0] == pytest.approx(0.028, rel=1e-12)
    assert mm.params["mu0"][0] == pytest.approx(0.032, rel=1e-12)  # 32 mPa s
    assert mm.params["P0"][0] == pytest.approx(101325.0, rel=1e-12)  # 0.101325 MPa
    assert mm.params["eps0"][0] == pytest.approx(1e-3, rel=1e-12)  # 0.1 percent
    for name in mm.params:
        np.testing.assert_allclose(si.params[name], mm.params[name], rtol=1e-12, err_msg=name)
    np.testing.assert_allclose(si.inlet_positions, mm.inlet_positions, rtol=1e-12)
    np.testing.assert_allclose(si.shim_thicknesses, mm.shim_thicknesses, rtol=1e-12)
    ex = sinusoid(amplitude=0.018, velocity_amplitude=0.1, samples_per_cycle=300)
    np.testing.assert_allclose(simulate(si, ex).force, simulate(mm, ex).force, rtol=1e-9, atol=1e-9)


def test_design_show_gives_si_and_the_file_units_with_the_source():
    text = design_text(load_design(EXAMPLE))
    line = next(row for row in text.splitlines() if row.startswith("parameters.mu0 "))
    assert "0.032 Pa s" in line and "32 mPa s" in line and "pd28_damper.yaml" in line
    assert "3 value(s) not set by the file itself" in text


def test_the_schema_defaults_a_file_leaves_out_are_listed_and_nothing_else():
    names = [name for name, _ in not_set_by_file(load_design(EXAMPLE))]
    assert sorted(names) == sorted(k.name for k in PARAMETERS if not k.required)


def test_a_file_that_extends_another_lists_every_inherited_value(tmp_path):
    child = {"file": "damper_design", "name": "PD-28 with a 0.6 mm d0", "source": "variant",
             "extends": str(EXAMPLE), "parameters": {"d0": "0.6 mm"}}
    design = load_design(write(tmp_path, child))
    assert design.params["d0"][0] == pytest.approx(6e-4)
    inherited = dict(not_set_by_file(design))
    assert "d0" not in inherited
    assert inherited["D"].startswith("inherited from PD-28")
    assert {"D", "mu0", "inlet_positions", "h1"} <= set(inherited)


def test_the_template_names_every_required_key_and_validate_lists_each_one_left_blank(tmp_path, capsys):
    text = template_text()
    for key in PARAMETERS:
        assert f"{key.name}:" in text, key.name
    path = tmp_path / "blank.yaml"
    path.write_text(text, encoding="utf-8")
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    for key in PARAMETERS:
        if key.required:
            assert f"parameters.{key.name}" in err, key.name


def _broken_cases():
    """(label, change to the example's data, substrings every one of which the validation must print)."""
    def drop(*keys):
        def f(d):
            for k in keys:
                del d["parameters"][k]
        return f

    def setp(**values):
        def f(d):
            d["parameters"].update(values)
        return f

    def holes(*positions, diameter=1.0):
        def f(d):
            d["inlet_orifices"] = {"holes": [{"position": p, "diameter": diameter} for p in positions]}
        return f

    def both(*fs):
        def f(d):
            for g in fs:
                g(d)
        return f

    return [
        ("five missing keys in one run", drop("D", "d0", "mu0", "T", "Cw"), ["D", "d0", "mu0", "T", "Cw"]),
        ("a length in kilograms", setp(D="28 kg"), ["parameters.D", "kg"]),
        ("a unit that does not exist", setp(d0="0.5 mmm"), ["parameters.d0", "mmm"]),
        ("an unknown key", setp(d00=0.5), ["parameters.d00", "d0"]),
        ("overlapping inlet holes", holes(3.0, 3.5), ["overlap"]),
        ("a rod as wide as the bore", setp(d=28), ["parameters.d", "smaller"]),
        ("a 27 mm rod in a 28 mm bore", setp(d=27), ["parameters.d", "smaller"]),
        ("a hole beyond the stroke", holes(3.0, 25.0), ["inlet_orifices", "stroke"]),
        ("a negative viscosity", setp(mu0=-32), ["parameters.mu0"]),
        ("a shim stack wider than the bore", setp(r_s=15), ["parameters.r_s"]),
        ("a default unit of the wrong dimension", lambda d: d["units"].update(length="kPa"), ["units.length"]),
        ("a travel shorter than the stroke", setp(H=40), ["parameters.H", "stroke"]),
        ("three problems at once", both(setp(d0="0.5 parsec s"), holes(3.0, 3.4), setp(d=30)),
         ["parameters.d0", "overlap", "parameters.d"]),
    ]


@pytest.mark.parametrize("label, change, expected", _broken_cases(), ids=[c[0] for c in _broken_cases()])
def test_validate_names_every_problem_of_a_broken_design_file(tmp_path, capsys, label, change, expected):
    data = example_data()
    change(data)
    path = write(tmp_path, data)
    assert main(["validate", str(path)]) == 2, label
    err = capsys.readouterr().err
    assert "Traceback" not in err
    for text in expected:
        assert text in err, (label, text, err)
    with pytest.raises(FileProblems):
        load_design(path)


def test_a_duplicated_key_is_an_error_with_both_lines(tmp_path, capsys):
    text = EXAMPLE.read_text(encoding="utf-8").replace("  d0: 0.5\n", "  d0: 0.5\n  d0: 0.6\n")
    path = tmp_path / "dup.yaml"
    path.write_text(text, encoding="utf-8")
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert "d0" in err and "line" in err


def test_an_unusual_value_is_a_warning_that_points_at_the_unit(tmp_path, capsys):
    data = example_data()
    del data["units"]["viscosity"]
    data["parameters"]["mu0"] = 0.032  # fine in Pa s
    data["parameters"]["d0"] = "0.5 mm"
    data["parameters"]["delta1"] = "0.01 mm"
    path = write(tmp_path, data)
    assert main(["validate", str(path)]) == 0
    capsys.readouterr()
    data["parameters"]["f_c"] = 40000  # 40 kN of seal friction: possible, but unusual
    assert main(["validate", str(write(tmp_path, data))]) == 0
    out = capsys.readouterr().out
    assert "parameters.f_c" in out and "unusually high" in out and "40 N would be usual" in out
    data["parameters"]["f_c"] = -40  # a negative friction force is meaningless
    assert main(["validate", str(write(tmp_path, data))]) == 2
    err = capsys.readouterr().err
    assert "parameters.f_c" in err and "raise it" in err


def test_a_design_with_holes_of_several_diameters_is_written_as_a_list_of_holes_and_read_back(tmp_path):
    import dataclasses

    from workbench.identification.design_file import parameter_file, parameter_file_text

    base = load_design(EXAMPLE)
    dia = base.inlet_diameters.copy()
    dia[0, -1] = 1.2e-3
    design = dataclasses.replace(base, inlet_diameters=dia)
    content = parameter_file(design, name="PD-28 variant", source="test")
    assert "holes" in content["inlet_orifices"]
    path = tmp_path / "variant.yaml"
    path.write_text(parameter_file_text(content), encoding="utf-8")
    back = load_design(path)
    np.testing.assert_allclose(back.inlet_diameters, dia, rtol=1e-12)
    np.testing.assert_allclose(back.inlet_positions, base.inlet_positions, rtol=1e-12)
    for name in base.params:
        np.testing.assert_allclose(back.params[name], base.params[name], rtol=1e-12, err_msg=name)

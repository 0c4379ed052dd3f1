"""The installation file: the shipped default, units (degrees on every path), every problem at once."""

import math
import re
from pathlib import Path

import pytest
import yaml

from workbench.errors import FileProblems, StudyFileError
from workbench.pantograph import load_parameters, lowering_metrics
from workbench.pantograph.installation import load_installation, read_installation_file
from workbench.pantograph.installation_schema import (
    INSTALLATION_KEYS,
    SCHEMA,
    installation_schema_markdown,
    installation_template_text,
)
from workbench.pantograph.parameter_set import DEFAULT_FILE
from workbench.studies.pantograph_compare.schema import PantographSpec as CompareSpec
from workbench.studies.schema import PantographSpec, build_installation

ANGLES = [k.key for k in INSTALLATION_KEYS if k.is_angle]
RAW = yaml.safe_load(DEFAULT_FILE.read_text(encoding="utf-8"))


def _write(tmp_path: Path, parameters: dict, filename="inst.yaml", **top) -> Path:  # top: top-level keys
    path = tmp_path / filename
    path.write_text(yaml.safe_dump({"name": "test", "source": "test", **top, "parameters": parameters},
                                   sort_keys=False), encoding="utf-8")
    return path


def _default_entries() -> dict:
    return {k: dict(v) for k, v in RAW["parameters"].items()}


def test_the_shipped_file_is_the_representative_pantograph_of_before_value_for_value():
    # the rule the parameter file was read with until now: SI, degrees converted with math.radians
    params, problems = read_installation_file(DEFAULT_FILE)
    assert problems.items == [] and params.name == "DSA-representative"
    for key, entry in RAW["parameters"].items():
        before = math.radians(entry["value"]) if entry["unit"] == "deg" else float(entry["value"])
        assert params.values[key] == pytest.approx(before, rel=1e-15, abs=0.0), key
    # the figure definitions that were constants in the code are the file's, with the same values
    assert (params.settle_hold_time, params.raising_speed_span_low, params.raising_speed_span_high) == (1.0, 0.25, 0.75)
    assert load_parameters() == load_installation()


# raising and lowering figures of the representative pantograph as the code gave them before the
# installation file (commit 6647116: parameters read by the old loader, the settle hold and the
# raising-speed span constants of raise_lower.py), measured with the two calls of the test below
BEFORE = {
    "lowering": {"lowering_time_s": 3.1167545169633417, "clear_time_s": 1.623648686868876,
                 "touchdown_velocity_m_s": 0.49447821916918444},
    "raising": {"time_to_contact_s": 6.316496484855961, "impact_force_N": 86.96331877509817,
                "settle_time_s": 8.945, "raising_speed_m_s": 0.3098456731357148},
}


def test_the_shipped_installation_gives_the_raising_and_lowering_of_before():
    from workbench.damper import linear_damper, reference_design
    from workbench.pantograph import raising_metrics

    now = {"lowering": lowering_metrics(reference_design(), load_installation(DEFAULT_FILE), t_end=5.0),
           "raising": raising_metrics(linear_damper(), load_installation(DEFAULT_FILE), t_end=10.0)}
    for mode, figures in BEFORE.items():
        for col, value in figures.items():
            assert now[mode][col][0] == pytest.approx(value, rel=1e-9), (mode, col)


def test_the_same_installation_in_degrees_radians_and_mm_gives_the_same_lowering(tmp_path):
    deg = _default_entries()
    rad, mixed = _default_entries(), _default_entries()
    for key in ANGLES:
        rad[key] = {**rad[key], "value": math.radians(deg[key]["value"]), "unit": "rad"}
        mixed[key] = f"{deg[key]['value']!r} deg"       # the unit in the string
    for key in ("damper_crank_radius", "damper_stroke", "lower_arm_length"):
        mixed[key] = {"value": round(deg[key]["value"] * 1e3, 9), "unit": "mm", "provenance": "test"}
    sets = [read_installation_file(_write(tmp_path, p, f"{n}.yaml")) for n, p in
            (("deg", deg), ("rad", rad), ("mixed", mixed))]
    assert all(not pr.errors for _, pr in sets)
    base = sets[0][0]
    for params, _ in sets[1:]:
        for key in SCHEMA:
            if key in base.values:
                assert params.values[key] == base.values[key], key   # the same floats
    from workbench.damper import linear_damper

    runs = [lowering_metrics(linear_damper(), params, t_end=5.0) for params, _ in sets]
    for other in runs[1:]:
        for col in ("lowering_time_s", "clear_time_s", "touchdown_velocity_m_s"):
            assert other[col][0] == pytest.approx(runs[0][col][0], rel=1e-12), col
    # the file shows a value in the unit it was written in
    table = sets[2][0].table().set_index("name")
    assert table.loc["damper_crank_radius", "unit"] == "mm"
    assert table.loc["damper_crank_radius", "value"] == pytest.approx(62.1, rel=1e-12)


@pytest.mark.parametrize(("written", "degrees"), [(30, 30.0), ("30 deg", 30.0), ({"value": 30, "unit": "deg"}, 30.0),
                                                  (f"{math.radians(30)!r} rad", 30.0),
                                                  ({"value": math.radians(30), "unit": "rad"}, 30.0),
                                                  ("0.25 turn", 90.0), ("1800 arcmin", 30.0)])
def test_an_angle_override_in_a_study_means_the_same_angle_on_every_path(tmp_path, written, degrees):
    study = tmp_path / "study.yaml"
    want = math.radians(degrees)
    shared = PantographSpec(params={"damper_crank_angle": written}).keyword_arguments(study)["params"]
    compare = CompareSpec(overrides={"damper_crank_angle": written}).build(study)
    for p in (shared, compare):
        assert p.damper_crank_angle == pytest.approx(want, rel=1e-12)
        assert p.info["damper_crank_angle"].provenance == "user"
    # Python keeps SI for a bare number, and converts a value with its unit
    assert load_parameters().replace(damper_crank_angle="30 deg").damper_crank_angle == pytest.approx(math.radians(30))
    assert load_parameters().replace(damper_crank_angle=0.5).damper_crank_angle == 0.5


def test_an_override_in_degrees_and_in_radians_gives_the_same_lowering(tmp_path):
    from workbench.damper import linear_damper

    study = tmp_path / "study.yaml"
    runs = [lowering_metrics(linear_damper(), **PantographSpec(params={"damper_crank_angle": v}, t_end=5.0)
                             .keyword_arguments(study)) for v in (80.0, "80 deg", f"{math.radians(80.0)!r} rad")]
    for other in runs[1:]:
        for col in ("lowering_time_s", "clear_time_s", "touchdown_velocity_m_s"):
            assert other[col][0] == pytest.approx(runs[0][col][0], rel=1e-12)
    # and it is not the default's 75.4 deg: the override acts
    default = lowering_metrics(linear_damper(), t_end=5.0)
    assert default["lowering_time_s"][0] != runs[0]["lowering_time_s"][0]


def test_bad_overrides_name_the_key(tmp_path):
    study = tmp_path / "study.yaml"
    cases = {"30 mm": "not a unit of angle", "30 blorps": "unknown unit", "thirty": "expected a number",
             "400 deg": r"\[-360, 360\] deg"}
    for value, message in cases.items():
        with pytest.raises(StudyFileError, match=message) as err:
            PantographSpec(params={"damper_crank_angle": value}).keyword_arguments(study)
        assert err.value.key_path == "pantograph.params.damper_crank_angle"
    with pytest.raises(StudyFileError, match="did you mean 'damper_crank_angle'") as err:
        CompareSpec(overrides={"damper_crank_angel": 3}).build(study)
    assert err.value.key_path == "pantograph.overrides.damper_crank_angel"


def test_a_study_names_its_installation_relative_to_the_study_file(tmp_path):
    entries = _default_entries()
    entries["head_mass"] = {**entries["head_mass"], "value": 7.5}
    (tmp_path / "pantos").mkdir()
    _write(tmp_path / "pantos", entries, "mine.yaml", name="Mine")
    study = tmp_path / "study.yaml"
    params = build_installation(study, "pantos/mine.yaml", {"working_height": "1300 mm"})
    assert params.name == "Mine" and params.head_mass == 7.5 and params.working_height == pytest.approx(1.3)
    assert Path(params.file) == tmp_path / "pantos" / "mine.yaml"
    assert CompareSpec().build(study, "pantos/mine.yaml").head_mass == 7.5
    with pytest.raises(StudyFileError, match="given twice"):
        CompareSpec(parameters="pantos/mine.yaml").build(study, "pantos/mine.yaml")
    with pytest.raises(StudyFileError, match="installation file not found") as err:
        build_installation(study, "pantos/missing.yaml", None)
    assert err.value.key_path == "installation"
    entries["head_mass"] = {**entries["head_mass"], "value": "7.5 blorps"}
    _write(tmp_path / "pantos", entries, "broken.yaml")
    with pytest.raises(StudyFileError, match=r"parameters\.head_mass.*unknown unit") as err:
        build_installation(study, "pantos/broken.yaml", None)
    assert err.value.key_path == "installation"


def _broken(entries: dict, case: str):
    """One broken installation (the parameters mapping) and the key paths its errors must name."""
    e = {k: dict(v) for k, v in entries.items()}
    if case == "missing keys":
        del e["lower_arm_length"], e["head_stiffness"], e["damper_stroke"]
        return e, ["parameters.lower_arm_length", "parameters.head_stiffness", "parameters.damper_stroke"]
    if case == "unknown unit":
        e["upper_arm_length"]["unit"] = "smoots_per_fortnight"
        e["head_mass"] = "9 kilofurlong"
        return e, ["parameters.upper_arm_length", "parameters.head_mass"]
    if case == "wrong dimension":
        e["damper_crank_angle"]["unit"] = "mm"
        e["lower_arm_length"]["unit"] = "deg"
        e["static_contact_force"] = "70 kg"
        return e, ["parameters.damper_crank_angle", "parameters.lower_arm_length", "parameters.static_contact_force"]
    if case == "out of range":
        e["housed_lower_arm_angle"]["value"] = 95.0
        e["lower_arm_mass"]["value"] = -2.0
        e["lower_arm_cg_ratio"]["value"] = 1.5
        e["throttle_critical_ratio"]["value"] = 1.0
        return e, ["parameters.housed_lower_arm_angle", "parameters.lower_arm_mass", "parameters.lower_arm_cg_ratio",
                   "parameters.throttle_critical_ratio"]
    if case == "unknown and misspelt keys":
        e["lower_arm_lenght"] = e.pop("lower_arm_length")
        e["head_mass"]["units"] = "kg"
        return e, ["parameters.lower_arm_lenght", "parameters.lower_arm_length", "parameters.head_mass.units"]
    if case == "not numbers":
        e["head_mass"]["value"] = "heavy"
        e["elbow_mass"]["value"] = True
        e["buffer_stiffness"] = None
        return e, ["parameters.head_mass", "parameters.elbow_mass", "parameters.buffer_stiffness"]
    if case == "across keys":
        e["working_height"]["value"] = 2.6
        e["catenary_span_variation"]["value"] = 0.7
        e["catenary_dropper_variation"]["value"] = 0.4
        e["damper_housed_margin"]["value"] = 0.03
        return e, ["parameters.working_height", "parameters.catenary_dropper_variation",
                   "parameters.damper_housed_margin"]
    if case == "frame too short":
        e["max_extension_height"]["value"] = 3.9   # the arms reach ~3.6 m
        e["working_height"]["value"] = 1.2
        return e, ["parameters.max_extension_height"]
    if case == "crank too long":
        e["damper_crank_radius"]["value"] = 0.12   # the damper leaves its 50 mm stroke
        return e, ["parameters.damper_crank_radius"]
    raise AssertionError(case)


CASES = ["missing keys", "unknown unit", "wrong dimension", "out of range", "unknown and misspelt keys",
         "not numbers", "across keys", "frame too short", "crank too long"]


@pytest.mark.parametrize("case", CASES)
def test_every_problem_of_a_broken_installation_is_named_in_one_run(tmp_path, case):
    entries, keys = _broken(_default_entries(), case)
    path = _write(tmp_path, entries)
    params, problems = read_installation_file(path)
    assert params is None
    named = {p.key for p in problems.errors}
    assert set(keys) <= named, (case, [str(p) for p in problems.errors])
    text = "\n".join(str(p) for p in problems.errors)
    assert str(path) in text
    for p in problems.errors:
        assert p.path == str(path) and p.message
        if p.key.startswith("parameters.") and p.key.count(".") == 1 and p.key.split(".")[1] in entries:
            assert p.line is not None and p.line > 1, str(p)   # the key's own line
    with pytest.raises(FileProblems) as err:
        load_installation(path)
    assert {p.key for p in err.value.problems if p.severity == "error"} == named


def test_hints_name_the_direction_that_fixes_it(tmp_path):
    entries, _ = _broken(_default_entries(), "out of range")
    entries["polytropic_exponent"] = {"value": 1.6, "provenance": "test"}
    _, problems = read_installation_file(_write(tmp_path, entries))
    msg = {p.key: p.message for p in problems.errors}
    assert "lower it below 90" in msg["parameters.housed_lower_arm_angle"]
    assert "raise it above 0" in msg["parameters.lower_arm_mass"]
    assert "lower it below 1.4" in msg["parameters.polytropic_exponent"]
    entries, _ = _broken(_default_entries(), "across keys")
    _, problems = read_installation_file(_write(tmp_path, entries))
    msg = {p.key: p.message for p in problems.errors}
    assert "lower working_height or raise max_extension_height" in msg["parameters.working_height"]
    # a value 1000 times too large (mm written as m) is a warning that says which way is usual
    entries = _default_entries()
    entries["upper_arm_length"] = {**entries["upper_arm_length"], "value": 1950.0}
    entries["max_extension_height"] = {**entries["max_extension_height"], "value": 2.4}
    entries["head_mass"] = {**entries["head_mass"], "value": 0.009}
    _, problems = read_installation_file(_write(tmp_path, entries))
    warn = {p.key: p.message for p in problems.warnings}
    assert "a smaller value is usual" in warn["parameters.upper_arm_length"]
    assert "a larger value is usual" in warn["parameters.head_mass"]


def test_a_file_yaml_refuses_is_one_problem_not_a_traceback(tmp_path):
    path = tmp_path / "dup.yaml"
    path.write_text("name: x\nparameters:\n  head_mass: 9\n  head_mass: 10\n", encoding="utf-8")
    params, problems = read_installation_file(path)
    assert params is None and len(problems.errors) == 1 and "given twice" in problems.errors[0].message
    params, problems = read_installation_file(tmp_path / "absent.yaml")
    assert params is None and "not found" in problems.errors[0].message
    path.write_text("name: x\n", encoding="utf-8")
    assert read_installation_file(path)[1].errors[0].key == "parameters"


def test_the_template_lists_every_key_and_filled_in_gives_the_shipped_pantograph(tmp_path):
    text = installation_template_text()
    tpl = yaml.safe_load(text)
    required = [k.key for k in INSTALLATION_KEYS if k.required]
    assert sorted(tpl["parameters"]) == sorted(required)
    for k in INSTALLATION_KEYS:
        assert re.search(rf"^\s*#?\s*{k.key}:", text, re.M), k.key
    path = tmp_path / "blank.yaml"
    path.write_text(text, encoding="utf-8")
    _, problems = read_installation_file(path)
    assert {p.key for p in problems.errors} == {f"parameters.{k}" for k in required}
    assert all("fill in a value" in p.message for p in problems.errors)
    # every null filled in with the shipped file's entry: the shipped pantograph (defaults for the rest)
    filled = {k: RAW["parameters"][k] for k in required}
    for k in INSTALLATION_KEYS:
        if not k.required and k.default is not None and not math.isnan(k.default):
            assert RAW["parameters"][k.key]["value"] == pytest.approx(k.default), k.key
    params, problems = read_installation_file(_write(tmp_path, filled, "filled.yaml"))
    assert not problems.errors, [str(p) for p in problems.errors]
    shipped = load_parameters()
    for key, value in params.values.items():
        assert value == pytest.approx(shipped.values[key], rel=1e-15), key


def test_the_schema_document_covers_every_key_with_unit_and_range():
    md = installation_schema_markdown()
    for k in INSTALLATION_KEYS:
        row = next(line for line in md.splitlines() if line.startswith(f"| `{k.key}` |"))
        assert k.range_text().replace("|", "\\|") in row and ("yes" if k.required else "no") in row


def test_a_damper_that_uses_little_of_its_stroke_is_a_warning_that_says_which_way(tmp_path):
    entries = _default_entries()
    entries["damper_crank_radius"] = {**entries["damper_crank_radius"], "value": 0.02}
    params, problems = read_installation_file(_write(tmp_path, entries))
    assert params is not None and not problems.errors
    warn = {p.key: p.message for p in problems.warnings}
    assert "a longer crank" in warn["parameters.damper_crank_radius"]
    assert read_installation_file(DEFAULT_FILE)[1].warnings == []


def test_workbench_validate_reads_the_shipped_file_the_template_and_a_broken_file_as_installations(tmp_path):
    from workbench.studies.input_files import check_file

    assert check_file(DEFAULT_FILE) == ("installation", [])
    path = tmp_path / "blank.yaml"
    path.write_text(installation_template_text(), encoding="utf-8")
    kind, problems = check_file(path)
    assert kind == "installation" and len([p for p in problems if p.severity == "error"]) == \
        len([k for k in INSTALLATION_KEYS if k.required])
    entries, keys = _broken(_default_entries(), "wrong dimension")
    kind, problems = check_file(_write(tmp_path, entries, file="pantograph_installation"))
    assert kind == "installation" and set(keys) <= {p.key for p in problems}
    _, problems = read_installation_file(_write(tmp_path, _default_entries(), file="damper_design"))
    assert [p.key for p in problems.errors] == ["file"]

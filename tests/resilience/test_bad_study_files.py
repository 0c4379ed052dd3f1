"""Property-based: broken study files always get one clear message, exit code 2, nothing written."""

import contextlib
import copy
import io
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from workbench.cli import main

ROOT = Path(__file__).resolve().parents[2]
STUDIES = sorted((ROOT / "studies").glob("*.yaml"))

junk = st.one_of(st.none(), st.booleans(), st.integers(-10**6, 10**6), st.floats(allow_nan=True, allow_infinity=True),
                 st.text(max_size=8), st.lists(st.integers(), max_size=3),
                 st.dictionaries(st.text(max_size=4), st.integers(), max_size=2))


def _paths(node, prefix=()):
    """Every key path of a nested mapping/list."""
    if isinstance(node, dict):
        for k, v in node.items():
            yield prefix + (k,)
            yield from _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield prefix + (i,)
            yield from _paths(v, prefix + (i,))


def _set(node, path, value):
    for p in path[:-1]:
        node = node[p]
    node[path[-1]] = value


@st.composite
def broken_study(draw):
    source = draw(st.sampled_from(STUDIES))
    data = yaml.safe_load(source.read_text())
    paths = [p for p in _paths(data) if p and p[0] not in ("name", "description")]
    mutation = draw(st.sampled_from(["value", "unknown_key", "drop_key"]))
    data = copy.deepcopy(data)
    path = draw(st.sampled_from(paths))
    if mutation == "value":
        _set(data, path, draw(junk))
    elif mutation == "unknown_key":
        parent = data
        for p in path[:-1]:
            parent = parent[p]
        if isinstance(parent, dict):
            parent[str(path[-1]) + draw(st.sampled_from(["x", "_", "s"]))] = draw(junk)
    else:
        parent = data
        for p in path[:-1]:
            parent = parent[p]
        if isinstance(parent, dict):
            parent.pop(path[-1], None)
    return source, data


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(case=broken_study())
def test_broken_study_files_fail_cleanly(tmp_path_factory, case):
    source, data = case
    tmp = tmp_path_factory.mktemp("bad")
    study = tmp / source.name
    study.write_text(yaml.safe_dump(data))
    out = tmp / "out"
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(["validate", str(study)])
    if code == 0:
        return  # the mutation happened to leave a valid file
    assert code == 2
    text = err.getvalue()
    assert "Traceback" not in text and text.count("\n") == 1 and str(study) in text
    assert not out.exists()


def _load(name):
    return yaml.safe_load((ROOT / "studies" / name).read_text())


def _sobol(edit):
    d = _load("j6h36_sobol.yaml")
    edit(d)
    return "j6h36_sobol.yaml", d


def _calibrate(edit):
    d = _load("j6h36_calibrate.yaml")
    d["data"]["path"] = str(ROOT / "studies" / d["data"]["path"])
    edit(d)
    return "j6h36_calibrate.yaml", d


NAMED_CASES = {
    "second order without Sobol": (_sobol(lambda d: d["method"].update(name="morris", second_order=True)), "method"),
    "N not a power of two": (_sobol(lambda d: d["method"].update(N=6)), "method.N"),
    "bounds reversed": (_sobol(lambda d: d["parameters"].update(T={"bounds": [70, 20], "unit": "degC"})),
                        "parameters.T"),
    "no parameters": (_sobol(lambda d: d.update(parameters={})), "parameters"),
    "unknown parameter": (_sobol(lambda d: d["parameters"].update(dO={"bounds": [1, 2]})), "parameters"),
    "missing data file": (_calibrate(lambda d: d["data"].update(path="/nonexistent/bench.csv")), "data"),
}


@pytest.mark.parametrize("case", sorted(NAMED_CASES))
def test_named_kinds_of_broken_files(tmp_path, case, capsys):
    (name, data), key = NAMED_CASES[case]
    study = tmp_path / name
    study.write_text(yaml.safe_dump(data))
    assert main(["run", str(study), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err and str(study) in err and key in err
    assert not (tmp_path / "out").exists()


def test_malformed_csv_names_file_line_and_column(tmp_path, capsys):
    bad = tmp_path / "bench.csv"
    bad.write_text("t_s,x_m,F_N\n0.0,0.0,1.0\n0.1,abc,2.0\n0.2,0.001,3.0\n")
    (name, data), _ = _calibrate(lambda d: d["data"].update(path=str(bad))), None
    study = tmp_path / name
    study.write_text(yaml.safe_dump(data))
    assert main(["run", str(study), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert str(bad) in err and "x_m" in err and "Traceback" not in err
    assert not (tmp_path / "out").exists()


# --- the files a study reads: design files, envelope, bench and Ce tables -------------------------
DESIGN_FILE = ROOT / "workbench" / "damper" / "parameters" / "j6h36_02_00.yaml"
DATA = ROOT / "studies" / "data"
cell_junk = st.one_of(st.sampled_from(["", "abc", "nan", "inf", "-1e300", "1e308", "1,2", "\"", "0x10", "--"]),
                      st.floats(allow_nan=True, allow_infinity=True).map(repr), st.text(max_size=6))


def _validate_cleanly(study: Path, data_file: Path | None = None) -> None:
    """Valid, or exit 2 with one line naming the study file or the data file at fault (a design file's
    problems follow it, one indented line each, every one naming the design file)."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(["validate", str(study)])
    text = err.getvalue()
    assert code in (0, 2), text
    if code == 2:
        first, *more = text.rstrip("\n").split("\n")
        assert "Traceback" not in text and first.startswith("workbench: error: "), text
        assert all(line.startswith("  ") and str(study.parent) in line for line in more), text
        assert str(study) in text or (data_file is not None and data_file.name in text), text


@settings(max_examples=40, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_broken_design_files_fail_cleanly(tmp_path_factory, data):
    design = yaml.safe_load(DESIGN_FILE.read_text())
    path = data.draw(st.sampled_from([p for p in _paths(design) if p]))
    if data.draw(st.booleans()):
        _set(design, path, data.draw(junk))
    else:
        parent = design
        for p in path[:-1]:
            parent = parent[p]
        if isinstance(parent, dict):
            parent.pop(path[-1], None)
    tmp = tmp_path_factory.mktemp("design")
    (tmp / "mine.yaml").write_text(yaml.safe_dump(design))
    study = tmp / "study.yaml"
    study.write_text("kind: characteristic\ndesign: {base: mine.yaml}\n")
    _validate_cleanly(study)


def _mutated_csv(data, source: Path) -> str:
    lines = source.read_text().splitlines()
    body = [k for k, line in enumerate(lines) if line and not line.startswith("#")][1:]  # after the header
    k = data.draw(st.sampled_from(body[:40]))
    cells = lines[k].split(",")
    j = data.draw(st.integers(0, len(cells) - 1))
    how = data.draw(st.sampled_from(["cell", "drop_cell", "drop_row_tail"]))
    if how == "cell":
        cells[j] = data.draw(cell_junk)
    elif how == "drop_cell":
        cells.pop(j)
    else:
        lines = lines[:k + 1]
    lines[k] = ",".join(cells)
    return "\n".join(lines) + "\n"


@settings(max_examples=60, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data(), which=st.sampled_from(["envelope", "bench", "ce_table"]))
def test_broken_data_files_fail_cleanly(tmp_path_factory, data, which):
    tmp = tmp_path_factory.mktemp("data")
    if which == "envelope":
        study_data = _load("j6h36_redesign.yaml")
        (tmp / "env.csv").write_text(_mutated_csv(data, DATA / "j6h36_redesign_envelope.csv"))
        for env in study_data.get("envelopes", []):
            if "csv" in env:
                env["csv"] = "env.csv"
        name = "j6h36_redesign.yaml"
    elif which == "bench":
        study_data = _load("j6h36_calibrate.yaml")
        (tmp / "bench.csv").write_text(_mutated_csv(data, DATA / "j6h36_bench_synthetic.csv"))
        study_data["data"]["path"] = "bench.csv"
        name = "j6h36_calibrate.yaml"
    else:
        study_data = _load("j6h36_ce.yaml")
        (tmp / "table.csv").write_text(_mutated_csv(data, DATA / "table1_ce.csv"))
        study_data["ce_table"] = "table.csv"
        for case in study_data.get("damper_cases", []):
            for key in ("Ce", "Cw"):
                if str(case.get(key, "")).endswith(".csv"):
                    case[key] = "table.csv"
        name = "j6h36_ce.yaml"
    study = tmp / name
    study.write_text(yaml.safe_dump(study_data))
    _validate_cleanly(study, tmp / {"envelope": "env.csv", "bench": "bench.csv", "ce_table": "table.csv"}[which])

"""Fuzz: mutants of the shipped study files and of the bench data files -- a key deleted, a value of
another type, a huge, negative or NaN number, a unit string, a line duplicated, the file truncated --
through ``workbench validate`` in this process: exit 0 or 2, never a traceback, and nothing written
outside the temporary folder the mutants live in."""

from __future__ import annotations

import contextlib
import copy
import io
import os
import shutil
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tests.resilience.test_bad_study_files import _paths  # every key path of a nested mapping
from workbench.cli import main

ROOT = Path(__file__).resolve().parents[2]
# every shipped study but the stiff-envelope twin of the redesign (the same keys, the slowest to check)
STUDIES = sorted(p.relative_to(ROOT) for p in (ROOT / "studies").glob("*.yaml") if p.stem != "j6h36_redesign_stiff")
BENCH = [Path("studies/data/j6h36_bench_synthetic.csv"), Path("studies/examples/own_damper/pd28_bench_synthetic.csv")]
MUTANTS = 200  # per run, over all the files
SKIP = {"__pycache__", ".git", ".pytest_cache", ".hypothesis", "reports", "runs"}

odd_number = st.sampled_from([1e308, -1e308, 1e300, -1.0, -0.001, 0.0, float("nan"), float("inf"), 10**30, -7])
odd_value = st.one_of(odd_number, st.sampled_from(["12 mm", "3 furlongs", "0.5 MPa", "degC", "", "nan", "[1, 2",
                                                   "yes", "1e999"]),
                      st.none(), st.booleans(), st.lists(st.integers(-3, 3), max_size=3),
                      st.dictionaries(st.sampled_from(["a", "value", "unit"]), st.integers(), max_size=2))


def _parent(node, path):
    for p in path[:-1]:
        node = node[p]
    return node


def _text_mutation(draw, text: str) -> str:
    lines = text.splitlines(keepends=True)
    how = draw(st.sampled_from(["duplicate_line", "truncate", "delete_line"]))
    if how == "truncate":
        return text[:draw(st.integers(0, max(0, len(text) - 1)))]
    k = draw(st.integers(0, len(lines) - 1))
    if how == "duplicate_line":
        return "".join(lines[:k + 1] + [lines[k]] + lines[k + 1:])
    return "".join(lines[:k] + lines[k + 1:])


@st.composite
def study_mutant(draw):
    source = draw(st.sampled_from(STUDIES))
    text = (ROOT / source).read_text()
    if draw(st.booleans()):
        return source, _text_mutation(draw, text)
    data = copy.deepcopy(yaml.safe_load(text))
    path = draw(st.sampled_from([p for p in _paths(data) if p]))
    parent = _parent(data, path)
    if draw(st.sampled_from(["delete", "value"])) == "delete":
        del parent[path[-1]]
    else:
        parent[path[-1]] = draw(odd_value)
    return source, yaml.safe_dump(data, sort_keys=False)


@st.composite
def bench_mutant(draw):
    source = draw(st.sampled_from(BENCH))
    text = (ROOT / source).read_text()
    if draw(st.booleans()):
        return source, _text_mutation(draw, text)
    lines = text.splitlines(keepends=True)
    body = [i for i, line in enumerate(lines) if line.strip() and not line.lstrip().startswith("#")]
    data_rows = body[1:]  # after the header
    k = draw(st.sampled_from(data_rows))
    cells = lines[k].rstrip("\n").split(",")
    j = draw(st.integers(0, len(cells) - 1))
    cell = draw(st.one_of(odd_number.map(repr), st.sampled_from(["", "abc", "1,5", "12 mm", "1e999", "NaN"])))
    if draw(st.booleans()):
        del cells[j]  # a cell missing
    else:
        cells[j] = cell
    lines[k] = ",".join(cells) + "\n"
    return source, "".join(lines)


def _tree(root: Path) -> dict[str, tuple[int, int]]:
    out = {}
    for folder, dirs, files in os.walk(root):
        dirs[:] = [d for d in dirs if d not in SKIP]
        for f in files:
            p = os.path.join(folder, f)
            with contextlib.suppress(OSError):
                st_ = os.stat(p)
                out[p] = (st_.st_mtime_ns, st_.st_size)
    return out


@pytest.fixture(scope="module")
def sandbox(tmp_path_factory):
    """A copy of ``studies/`` (the mutants sit where the originals do, so their relative paths to
    data files hold), the working directory while validating."""
    base = tmp_path_factory.mktemp("fuzz")
    shutil.copytree(ROOT / "studies", base / "studies", ignore=shutil.ignore_patterns("__pycache__"))
    return base


def _validate(sandbox: Path, source: Path, text: str) -> tuple[int, str]:
    target = sandbox / source
    original = (ROOT / source).read_text()
    target.write_text(text)
    err = io.StringIO()
    cwd = os.getcwd()
    try:
        os.chdir(sandbox)
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            code = main(["validate", str(source)])
    finally:
        os.chdir(cwd)
        target.write_text(original)
    return code, err.getvalue()


mutant = st.one_of(study_mutant(), bench_mutant())


def test_mutants_of_the_shipped_files_exit_0_or_2_without_a_traceback(sandbox):
    before_repo, before_box = _tree(ROOT), _tree(sandbox)
    seen: list[int] = []

    @settings(max_examples=MUTANTS, deadline=None, database=None, derandomize=False,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
    @given(case=mutant)
    def check(case):
        source, text = case
        code, err = _validate(sandbox, source, text)  # an exception here is a traceback: the test fails
        assert code in (0, 2), (source, err)
        assert "Traceback" not in err, err
        if code == 2:
            assert err.startswith("workbench: error:"), err
        seen.append(code)

    check()
    assert len(seen) >= 200
    assert 2 in seen  # the mutations do break files
    assert _tree(ROOT) == before_repo  # nothing written into the project
    assert set(_tree(sandbox)) == set(before_box)  # no new file beside the mutants

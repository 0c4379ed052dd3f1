"""The package's shape, checked: no private name crosses a package boundary, study code stays in
readable pieces. (The import layers are checked by import-linter in .ci/run.)"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "workbench"
MAX_FUNCTION_LINES = 120  # in workbench/studies/: an orchestration step a reader takes in at once
MAX_MODULE_LINES = 700


def _modules():
    return sorted(PACKAGE.rglob("*.py"))


def _package_of(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:2]) if len(parts) > 1 else parts[0]


def _private_imports(path: Path):
    """(line, text) of imports of ``_private`` names from another workbench package, and of
    ``module._private`` attribute use on a module imported from another package."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    own = _package_of(path)
    foreign_aliases = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("workbench"):
            other = ".".join(node.module.split(".")[:2])
            for a in node.names:
                if other != own and a.name.startswith("_") and not a.name.startswith("__"):
                    yield node.lineno, f"from {node.module} import {a.name}"
                if other != own or node.module.count(".") == 0:
                    foreign_aliases[a.asname or a.name] = f"{node.module}.{a.name}"
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name.startswith("workbench") and ".".join(a.name.split(".")[:2]) != own:
                    foreign_aliases[a.asname or a.name] = a.name
    for node in ast.walk(tree):
        if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id in foreign_aliases
                and node.attr.startswith("_") and not node.attr.startswith("__")):
            target = foreign_aliases[node.value.id]
            if ".".join(target.split(".")[:2]) != own:
                yield node.lineno, f"{node.value.id}.{node.attr} ({target})"


def test_no_private_name_crosses_a_package_boundary():
    found = [f"{p.relative_to(PACKAGE.parent)}:{line}: {text}"
             for p in _modules() for line, text in _private_imports(p)]
    assert not found, "private names used across packages (give them a public name):\n" + "\n".join(found)


def test_study_functions_and_modules_stay_short():
    long_functions, long_modules = [], []
    for path in _modules():
        lines = path.read_text(encoding="utf-8").count("\n")
        if lines > MAX_MODULE_LINES:
            long_modules.append(f"{path.relative_to(PACKAGE.parent)}: {lines} lines")
        if "studies" not in path.parts:
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                n = node.end_lineno - node.lineno + 1
                if n > MAX_FUNCTION_LINES:
                    long_functions.append(f"{path.relative_to(PACKAGE.parent)}:{node.lineno} {node.name}: {n} lines")
    assert not long_functions, "functions too long:\n" + "\n".join(long_functions)
    assert not long_modules, "modules too long:\n" + "\n".join(long_modules)


@pytest.mark.parametrize("kind", ["characteristic"])
def test_a_study_kind_is_schema_run_result_report(kind):
    folder = PACKAGE / "studies" / kind
    assert {p.name for p in folder.glob("*.py")} >= {"__init__.py", "schema.py", "run.py", "result.py", "report.py"}
    report = (folder / "report.py").read_text(encoding="utf-8")
    assert f"studies.{kind}.run" not in report and "from .run" not in report  # the report reads the Result only
    run = (folder / "run.py").read_text(encoding="utf-8")
    assert "matplotlib" not in run and "pyplot" not in run and "ReportWriter" not in run

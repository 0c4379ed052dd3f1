"""Every kind of input file the workbench reads, recognised and checked: ``workbench validate FILE``.

A file is recognised by its ``file:`` line (``damper_design``, ``pantograph_installation``), by a
study's ``kind:``, by the keys a design file has, or by a bench-data extension (.csv, .txt, .dat,
.xlsx). :func:`check_file` returns every problem found (errors and warnings, each naming the file, key
path or row, value and line); it writes nothing.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from workbench.errors import FileProblem, InputError, Problems

BENCH_SUFFIXES = (".csv", ".txt", ".dat", ".tsv", ".xlsx")
DESIGN_KEYS = ("parameters", "inlet_orifices", "outlet_orifices", "shim_stack", "extends")
KINDS = ("study", "design", "installation", "bench data")


def file_kind(path: Path, data) -> str:
    """``study``, ``design``, ``installation`` or ``bench data``; an InputError if none fits."""
    if path.suffix.lower() in BENCH_SUFFIXES:
        return "bench data"
    if not isinstance(data, Mapping):
        raise InputError(f"{path}: not an input file of the workbench (a YAML mapping, or a bench-data file "
                         f"{', '.join(BENCH_SUFFIXES)}); accepted kinds: {', '.join(KINDS)}")
    declared = data.get("file")
    if declared == "damper_design":
        return "design"
    if declared == "pantograph_installation":
        return "installation"
    if declared is not None:
        raise InputError(f"{path}: file: {declared!r} is not a kind of file the workbench reads; "
                         "write `file: damper_design` or `file: pantograph_installation` "
                         "(a study file says `kind:` instead)")
    if "kind" in data:
        return "study"
    from workbench.damper.design_schema import TOP_LEVEL

    if any(k in data for k in DESIGN_KEYS) and set(data) <= set(TOP_LEVEL):
        return "design"
    if any(k in data for k in ("design", "excitation", "excitations", "outputs", "method", "data", "search",
                               "catenaries", "sweep", "name", "description", "seed")):
        return "study"  # a study whose `kind:` is missing: the study loader says so
    raise InputError(f"{path}: cannot tell what kind of file this is: a study says `kind:`, a design file "
                     "`file: damper_design` (or has `parameters:`), an installation `file: pantograph_installation`")


def _study_problems(path: Path) -> list[FileProblem]:
    from workbench import studies

    problems = Problems(path)
    try:
        studies.load_study(path)
    except InputError as exc:
        if hasattr(exc, "problems"):
            return list(exc.problems)
        problems.error((), None, str(exc).replace(f"{path}: ", "", 1))
    return problems.items


def _design_problems(path: Path) -> list[FileProblem]:
    from workbench.damper.design_reader import read_design_file

    return read_design_file(path)[1].items


def _installation_problems(path: Path) -> list[FileProblem]:
    from workbench.pantograph.installation import read_installation_file

    return read_installation_file(path)[1].items


def _bench_problems(path: Path) -> list[FileProblem]:
    from workbench.identification.rig_files import problems_of_rig_file

    return list(problems_of_rig_file(path))


CHECKS = {"study": _study_problems, "design": _design_problems, "installation": _installation_problems,
          "bench data": _bench_problems}


def check_file(path: str | Path) -> tuple[str, list[FileProblem]]:
    """``(kind, problems)`` of one input file; every problem found, errors and warnings."""
    from workbench.yamlfile import load_yaml

    path = Path(path)
    if not path.is_file():
        raise InputError(f"{path}: no such file" if not path.exists() else f"{path}: not a regular file")
    data = None
    if path.suffix.lower() not in BENCH_SUFFIXES:
        try:
            data = load_yaml(path, "input file").data
        except InputError as exc:
            problems = Problems(path)
            problems.error((), None, str(exc).replace(f"{path}: ", "", 1))
            return "file", problems.items
    kind = file_kind(path, data)
    return kind, CHECKS[kind](path)

"""The ``calibrate`` study's bench data: the SI file or the rig files, read and checked against the design."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from workbench.damper import DamperDesigns
from workbench.errors import StudyFileError
from workbench.identification import read_bench_csv
from workbench.identification.bench import BenchTest
from workbench.identification.plausibility import plausibility_problems
from workbench.identification.rig_files import Problem, RigDataError, RigFileRecord, read_rig_data, si_file_record

__all__ = ["BenchData", "data_path", "load_data"]


@dataclass(frozen=True)
class BenchData:
    """The bench tests of a study and what was read.

    Attributes
    ----------
    tests : list of BenchTest
        SI units, x extension positive, force tension positive.
    files : list of RigFileRecord
        What each file held (format, metadata, columns and their units, rows dropped, conditions).
    warnings : list of Problem
        Every warning of the data and of its plausibility against the design (errors are raised).
    label : str
        The data as the study file names it (the path, or the files).
    """

    tests: list
    files: list
    warnings: list
    label: str

    @property
    def first_file(self) -> Path:
        return Path(self.files[0].path)


def data_path(config, study_path: Path) -> Path:
    """The SI bench data file, relative paths taken from the study file's folder."""
    p = Path(config.data.path)
    return p if p.is_absolute() else Path(study_path).parent / p


def _si_data(config, path: Path) -> tuple[list[BenchTest], list[RigFileRecord], list[Problem]]:
    file = data_path(config, path)
    if not file.is_file():
        raise StudyFileError(path, "data.path", config.data.path, f"bench data file {str(file)!r} not found")
    tests = read_bench_csv(file, sample_rate_Hz=config.data.sample_rate_Hz)  # raises at the first problem
    return tests, [si_file_record(file, tests)], []


def load_data(config, path, design: DamperDesigns) -> BenchData:
    """The study's bench data, read and checked against ``design``
    (:func:`~workbench.identification.plausibility.plausibility_problems`).

    Raises
    ------
    StudyFileError
        For an SI file, its first problem (of reading, then of the checks); for rig files a :class:`~workbench.identification.rig_files.RigDataError`
        listing every error of every file (file, line, column, value).
    """
    path = Path(path)
    spec = config.data
    if spec.path is not None:
        tests, records, problems = _si_data(config, path)
        label = spec.path
    else:
        rig = read_rig_data(spec.rig_spec(), path.parent)
        tests, records, problems = rig.tests, rig.files, list(rig.problems)
        files = [spec.files] if isinstance(spec.files, str) else [f if isinstance(f, str) else f.path
                                                                    for f in spec.files]
        label = ", ".join(files)
        if not tests and not any(p.severity == "error" for p in problems):
            problems.append(Problem(str(path), "data.files", files, "no bench test was read from these files"))
    columns = {tid: {c["role"]: c["header"] for c in r.columns} for r in records for tid in r.tests}
    conditions = {tid: c for r in records for tid, c in r.conditions.items()}
    problems += plausibility_problems(tests, design, columns=columns, conditions=conditions)
    errors = [p for p in problems if p.severity == "error"]  # the warnings are not the cause
    if errors:
        # an SI file's reader stops at its first problem, and so do its checks; rig files: every error at once
        raise RigDataError(errors[:1] if spec.path is not None else errors)
    return BenchData(tests, records, problems, label)

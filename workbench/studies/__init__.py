"""Study runners: read a validated study file, orchestrate models, write a report.

Each kind lives in its own module exposing ``Config`` (a pydantic model) and
``run(config, context)``. Modules are imported lazily so that ``workbench --help`` is fast.
"""

from __future__ import annotations

import contextlib
import dataclasses
import importlib
import os
import shutil
import tempfile
import warnings
from pathlib import Path

from workbench.errors import StudyFileError, unknown_name_message
from workbench.studies.base import StudyContext, read_yaml, validate

KINDS = {
    "characteristic": "workbench.studies.characteristic",
    "sensitivity": "workbench.studies.sensitivity",
    "optimize": "workbench.studies.optimize",
    "calibrate": "workbench.studies.calibrate",
    "ce_identification": "workbench.studies.ce_identification",
    "pantograph_compare": "workbench.studies.pantograph_compare",
    "en50318_validation": "workbench.studies.en50318_validation",
}


def study_module(kind: str, path: Path):
    if not isinstance(kind, str) or kind not in KINDS:
        raise StudyFileError(path, "kind", kind, unknown_name_message("study kind", str(kind), KINDS))
    try:
        return importlib.import_module(KINDS[kind])
    except ModuleNotFoundError as exc:
        if exc.name == KINDS[kind]:
            raise StudyFileError(path, "kind", kind, "this study kind is not implemented yet") from None
        raise


def load_study(path: str | Path):
    """Read and validate a study file; returns (module, config). Writes nothing."""
    path = Path(path)
    data = read_yaml(path)
    kind = data.get("kind")
    if kind is None:
        raise StudyFileError(path, "kind", None, f"required key 'kind' is missing; one of {sorted(KINDS)}")
    module = study_module(kind, path)
    config = validate(module.Config, data, path)
    if getattr(config, "executor", None) is not None:
        from workbench.errors import InputError
        from workbench.execution import parse_executor

        try:
            parse_executor(config.executor)
        except InputError as exc:
            raise StudyFileError(path, "executor", config.executor, str(exc)) from None
    if hasattr(module, "check"):
        module.check(config, path)  # cross-field checks that need files or the model
    return module, config


def default_name(path: Path, config) -> str:
    return getattr(config, "name", None) or Path(path).stem


@dataclasses.dataclass(frozen=True)
class StudyOutcome:
    """Where a study's report went and its one-line headline (the study's main result)."""

    report_dir: Path
    headline: str = ""

    @property
    def report_html(self) -> Path:
        return (self.report_dir / "report.html").resolve()


def run_study(path: str | Path, out_dir: str | Path | None = None, options: dict | None = None) -> Path:
    """Validate, run in a staging folder, then move the report into place; returns the report
    folder. On any error nothing is left in ``out_dir``: the staging folder is removed."""
    return execute_study(path, out_dir, options).report_dir


def _check_executor(path: Path, config, options: dict | None) -> None:
    """Executor specs from the CLI and the file are valid and, for Dask, answer (within seconds)."""
    from workbench.errors import InputError
    from workbench.execution import check_reachable, parse_executor

    if options and options.get("executor"):
        try:
            parse_executor(options["executor"])
            check_reachable(options["executor"])
        except InputError as exc:
            raise InputError(f"--executor: {exc}") from None
    elif getattr(config, "executor", None):
        try:
            check_reachable(config.executor)
        except InputError as exc:
            raise StudyFileError(path, "executor", config.executor, str(exc)) from None


@contextlib.contextmanager
def _warnings_to(ctx: StudyContext):
    """Every warning shown while the study runs is still shown, and also kept in ``ctx.warnings``
    so that the report says it."""
    with warnings.catch_warnings():
        shown = warnings.showwarning

        def keep(message, category, filename, lineno, file=None, line=None):
            ctx.warnings.append(str(message))
            shown(message, category, filename, lineno, file, line)

        warnings.showwarning = keep
        yield


def execute_study(path: str | Path, out_dir: str | Path | None = None, options: dict | None = None) -> StudyOutcome:
    """:func:`run_study`, returning the report folder and the study's headline."""
    path = Path(path)
    module, config = load_study(path)
    _check_executor(path, config, options)
    name = default_name(path, config)
    final = Path(out_dir) if out_dir is not None else Path("reports") / name
    final.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{final.name}.staging-", dir=final.parent))
    ctx = StudyContext(study_path=path, out_dir=staging, name=name, options=options or {},
                       cache_dir=final.parent / ".cache" / final.name)
    try:
        with _warnings_to(ctx):
            module.run(config, ctx)
        final.mkdir(parents=True, exist_ok=True)
        for item in sorted(staging.rglob("*")):
            target = final / item.relative_to(staging)
            if item.is_dir():
                target.mkdir(parents=True, exist_ok=True)
            else:
                target.parent.mkdir(parents=True, exist_ok=True)
                os.replace(item, target)
    finally:
        ctx.close()
        shutil.rmtree(staging, ignore_errors=True)
    return StudyOutcome(final, ctx.headline)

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
import warnings
from pathlib import Path

from workbench.errors import StudyFileError, unknown_name_message
from workbench.files import run_lock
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
    return load_mapping(read_yaml(path), path)


def load_mapping(data: dict, path: Path):
    """Validate the keys of a study (a file's, or a mapping built in Python) as :func:`load_study`
    does, errors naming ``path``; returns (module, config). Writes nothing."""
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
    if getattr(config, "name", "") is None:  # the report folder is named after the file: checked as `name:` is
        from workbench.studies.schema import STUDY_NAME

        stem = Path(path).stem
        if not STUDY_NAME.match(stem) or ".." in stem:
            raise StudyFileError(path, "name", None, f"the file name {Path(path).name!r} cannot name the report "
                                 "folder (a plain identifier: letters, digits, '_', '-', '.'); add `name:` to the "
                                 "study file or rename it")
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
    result: object = None  # the kind's Result (what its report was written from)
    config: object = None
    warnings: tuple[str, ...] = ()  # every warning the run printed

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


def _check_out_folder(final: Path, kind: str, force: bool) -> None:
    """Before the study runs: the report folder's parent can be written, an existing report
    folder can be replaced (writable, holding a report of the same kind), the disk is not full."""
    from workbench.errors import InputError
    from workbench.files import check_free_space, check_writable_folder, folder_kind

    check_writable_folder(final.parent, "output folder")
    check_free_space(final.parent, "output folder")
    if not final.exists():
        return
    if not final.is_dir():
        raise InputError(f"report folder {final}: exists and is not a folder; remove it or choose another --out")
    for folder, _dirs, _files in os.walk(final):
        if not os.access(folder, os.W_OK | os.X_OK):
            raise InputError(f"report folder {final}: {folder} is not writable, so the old report cannot be "
                             "replaced; fix its permissions or choose another --out")
    if force:
        return
    found = folder_kind(final)
    if found is None and any(final.iterdir()) and not (final / "report.html").exists():
        raise InputError(f"report folder {final}: holds files that are not a workbench report, and the report "
                         "replaces the folder as a whole; choose another --out, or add --force to replace it")
    if found is not None and found != kind:
        raise InputError(f"report folder {final}: holds a report of a '{found}' study, not '{kind}'; choose "
                         "another name or --out, or add --force to replace it")


@contextlib.contextmanager
def _run_lock(final: Path, study: Path):
    """Held while a study writes ``final`` (``reports/.cache/<name>.lock``; :func:`workbench.files.run_lock`):
    a second run of it, in this process or another, is refused in one line."""
    busy = (f"{final}: another run of this study is writing it ({{holder}}); wait for it to finish (an optimize "
            f"study's search takes more processes with `workbench worker {study}`)")
    with run_lock(final.parent / ".cache" / f"{final.name}.lock", busy):
        yield


@contextlib.contextmanager
def _warnings_to(ctx: StudyContext):
    """Every warning shown while the study runs is still shown, and also kept in ``ctx.warnings``
    so that the report says it. The workbench's own warnings are findings, never errors (not even under
    ``python -W error``): they go into the report's flags."""
    with warnings.catch_warnings():
        warnings.filterwarnings("default", module=r"workbench(\.|$)")
        shown = warnings.showwarning

        def keep(message, category, filename, lineno, file=None, line=None):
            ctx.warnings.append(str(message))
            shown(message, category, filename, lineno, file, line)

        warnings.showwarning = keep
        yield


def execute_study(path: str | Path, out_dir: str | Path | None = None, options: dict | None = None, *,
                  loaded: tuple | None = None) -> StudyOutcome:
    """:func:`run_study`, returning the report folder, the study's headline and its Result. The
    report replaces ``out_dir`` as a whole (:func:`~workbench.files.replace_folder`); a
    folder holding another kind's report is refused unless ``options["force"]``. ``loaded``: the
    (module, config) of :func:`load_mapping` for a study built in Python (``path`` then only names it)."""
    from workbench.files import check_writable_folder, remove_leftovers, replace_folder, staging_folder

    path = Path(path)
    module, config = loaded if loaded is not None else load_study(path)
    options = dict(options or {})
    force = bool(options.pop("force", False))
    _check_executor(path, config, options)
    name = default_name(path, config)
    kind = getattr(config, "kind", module.__name__.rsplit(".", 1)[-1])
    final = Path(out_dir) if out_dir is not None else Path("reports") / name
    _check_out_folder(final, kind, force)
    cache_dir = final.parent / ".cache" / final.name
    check_writable_folder(cache_dir, "cache folder")
    from workbench.damper import compilation

    compilation.prepare([kind])  # a cold kernel cache: compiled in parallel first, or counted by the notice's bar
    with _run_lock(final, path):
        remove_leftovers(final)
        staging = staging_folder(final)
        ctx = StudyContext(study_path=path, out_dir=staging, name=name, options=options, cache_dir=cache_dir)
        try:
            with _warnings_to(ctx):
                result = module.run(config, ctx)
            replace_folder(staging, final, kind)
        finally:
            compilation.finished()
            ctx.close()
            shutil.rmtree(staging, ignore_errors=True)
    return StudyOutcome(final, ctx.headline, result, config, tuple(ctx.warnings))

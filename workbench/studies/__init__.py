"""Study runners: read a validated study file, orchestrate models, write a report.

Each kind lives in its own module exposing ``Config`` (a pydantic model) and
``run(config, context)``. Modules are imported lazily so that ``workbench --help`` is fast.
"""

from __future__ import annotations

import importlib
import os
import shutil
import tempfile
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


def run_study(path: str | Path, out_dir: str | Path | None = None, options: dict | None = None) -> Path:
    """Validate, run in a staging folder, then move the report into place.

    On any error nothing is left in ``out_dir``: the staging folder is removed.
    """
    path = Path(path)
    module, config = load_study(path)
    if options and options.get("executor"):
        from workbench.errors import InputError
        from workbench.execution import parse_executor

        try:
            parse_executor(options["executor"])
        except InputError as exc:
            raise InputError(f"--executor: {exc}") from None
    name = default_name(path, config)
    final = Path(out_dir) if out_dir is not None else Path("reports") / name
    final.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{final.name}.staging-", dir=final.parent))
    ctx = StudyContext(study_path=path, out_dir=staging, name=name, options=options or {},
                       cache_dir=final.parent / ".cache" / final.name)
    try:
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
    return final

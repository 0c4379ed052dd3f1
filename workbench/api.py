"""The workbench from Python (a notebook, a script): run a study and get its numbers back.

::

    import workbench
    cfg = workbench.study_config(kind="characteristic", name="d0_07",
                                 design={"base": "J6H36-02-00", "overrides": {"d0": 0.7e-3}})
    res = workbench.run_study(cfg, out="reports/d0_07")      # or a study file's path
    res.headline                       # the line the command line prints
    res.tables["loop_figures"]         # every table of the report, a DataFrame (SI units, as its CSV)
    res.figures["fx_loop"]             # every figure, a matplotlib Figure
    res.report_dir                     # the report folder (report.html, the CSV and PNG files)
    res.dynamic.force                  # anything of the kind's frozen Result

:func:`run_study` is the command line's ``workbench run``: the same validation, the same staging
folder and atomic replacement of the report, the same report. :func:`study_config` validates a
mapping as a study file is validated (same messages, the cross-field checks included), the
"file" in a message being ``<name> (built in Python)``; relative paths in it (a design file, an
envelope CSV) are read from the current folder.
"""

from __future__ import annotations

import dataclasses
import html
import types
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pydantic import BaseModel

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.figure import Figure

    from workbench.reports.page import Page

__all__ = ["StudyResult", "run_study", "study_config"]

#: per kind, the table its Jupyter view shows under the summary (else the first table written)
MAIN_TABLES = {
    "characteristic": ("loop_figures",),
    "sensitivity": ("sobol_indices", "morris_indices"),
    "optimize": ("signoff",),
    "calibrate": ("estimates",),
    "ce_identification": ("ce",),
    "pantograph_compare": ("claims",),
    "en50318_validation": ("statistics",),
}
SHOWN_ROWS = 25  # rows of the main table in the Jupyter view (the report has them all)


def _python_label(data: Mapping[str, Any]) -> Path:
    """What names a study built in Python in error messages and its report; its parent is the
    current folder, so relative paths in the study resolve there."""
    return Path(f"{data.get('name') or data.get('kind') or 'study'} (built in Python)")


def _as_mapping(config: object) -> dict[str, Any]:
    if isinstance(config, BaseModel):
        return config.model_dump(mode="python", exclude_unset=True) | {"kind": getattr(config, "kind", None)}
    if isinstance(config, Mapping):
        return dict(config)
    raise TypeError(f"run_study takes a study file's path, a study config (workbench.study_config) or a mapping, "
                    f"got {type(config).__name__}")


def _load(data: dict[str, Any]) -> tuple[Path, types.ModuleType, BaseModel]:
    """(label path, module, config) of a study given as a mapping; its name defaults to its kind."""
    from workbench.studies import KINDS, load_mapping

    data = dict(data)
    if data.get("kind") in KINDS and not data.get("name"):
        data["name"] = data["kind"]
    path = _python_label(data)
    module, config = load_mapping(data, path)
    return path, module, config


def study_config(data: Mapping[str, Any] | None = None, /, **keys: Any) -> BaseModel:
    """A validated study config (the kind's pydantic model) from a mapping and/or keywords, the keys
    of a study file (``kind`` first). Raises :class:`~workbench.errors.StudyFileError` with the
    messages a study file gets: the key path, the value, what is allowed, the closest valid names."""
    return _load({**dict(data or {}), **keys})[2]


@dataclasses.dataclass(frozen=True)
class StudyResult:
    """A finished study: the kind's frozen Result (``result``; its attributes are also read
    through this object), the report's tables as DataFrames [SI units, as the CSV files] and
    figures as matplotlib Figures (by file name, without extension), the headline, every warning
    the run printed and the report folder."""

    kind: str
    config: BaseModel
    result: Any
    tables: Mapping[str, pd.DataFrame]
    figures: Mapping[str, Figure]
    headline: str
    warnings: tuple[str, ...]
    report_dir: Path
    page: Page | None = None  # the report's Page (verdict, the numbers it rests on, next step)

    @property
    def report_html(self) -> Path:
        return (self.report_dir / "report.html").resolve()

    def __getattr__(self, item: str) -> Any:
        if item.startswith("__"):
            raise AttributeError(item)
        result = object.__getattribute__(self, "result")
        try:
            return getattr(result, item)
        except AttributeError:
            raise AttributeError(f"{type(self).__name__} of a {self.kind!r} study has no attribute {item!r} "
                                 f"(nor has its Result); its tables: {', '.join(self.tables)}") from None

    def main_table(self) -> tuple[str | None, pd.DataFrame | None]:
        """The name and DataFrame the Jupyter view shows: the kind's main table."""
        for name in MAIN_TABLES.get(self.kind, ()):
            if name in self.tables:
                return name, self.tables[name]
        return next(iter(self.tables.items()), (None, None))

    def _summary_html(self) -> str:
        import markdown as md

        from workbench.reports.page import render_markdown

        if self.page is None:
            return f"<p>{html.escape(self.headline)}</p>"
        text = render_markdown(self.page)
        start = text.find('<div class="summary"')
        end = text.find("\n</div>", start)
        box = text[start:end + len("\n</div>")] if start >= 0 and end >= 0 else ""
        return str(md.markdown(box, extensions=["tables", "md_in_html"]))

    def _repr_html_(self) -> str:
        name, table = self.main_table()
        title = html.escape(getattr(self.page, "title", "") or f"{self.kind} study")
        parts = [f"<h3>{title}</h3>", self._summary_html()]
        if table is not None:
            shown = table.head(SHOWN_ROWS)
            more = f" (first {SHOWN_ROWS} of {len(table)} rows)" if len(table) > SHOWN_ROWS else ""
            label = html.escape(name or "")
            parts.append(f"<p><b>{label}</b>{more}, SI units as in {label}.csv:</p>")
            parts.append(shown.to_html(index=False, float_format=lambda v: f"{v:.5g}", border=0))
        parts.append(f"<p>Report: <code>{html.escape(str(self.report_html))}</code>; tables: "
                     f"{html.escape(', '.join(self.tables))}.</p>")
        return "\n".join(parts)


def run_study(path_or_config: str | Path | BaseModel | Mapping[str, Any], out: str | Path | None = None, *,
              executor: str | None = None,
              force: bool = False) -> StudyResult:
    """Run a study as ``workbench run`` does and return what it found.

    Parameters
    ----------
    path_or_config : str, Path, study config or mapping
        A study file, a config of :func:`study_config` (or any kind's ``Config``, validated again
        here with the study file's messages) or a mapping of a study file's keys.
    out : str or Path, optional
        The report folder (default ``reports/<study name>``, as on the command line).
    executor, force : as ``workbench run --executor`` and ``--force``.

    Returns
    -------
    StudyResult
        The kind's Result, the report's tables and figures, the headline and the report folder.

    Raises
    ------
    workbench.errors.WorkbenchError
        A study that cannot be run (the message names the file or ``(built in Python)``, the key
        and the value); nothing is left in ``out``.
    """
    from workbench.reports.writer import collecting
    from workbench.studies import execute_study

    options: dict[str, object] = {"executor": executor} if executor else {}
    if force:
        options["force"] = True
    loaded: tuple[types.ModuleType, BaseModel] | None = None
    if isinstance(path_or_config, (str, Path)):
        path = Path(path_or_config)
    else:
        path, module, study = _load(_as_mapping(path_or_config))
        loaded = (module, study)
    with collecting() as kept:
        outcome = execute_study(path, out, options, loaded=loaded)
    config = outcome.config
    if not isinstance(config, BaseModel):  # execute_study returns the validated config of every run
        raise TypeError(f"the study {path} returned no validated config")
    return StudyResult(kind=getattr(config, "kind", ""), config=config, result=outcome.result,
                       tables=types.MappingProxyType(dict(kept.tables)),
                       figures=types.MappingProxyType(dict(kept.figures)), headline=outcome.headline,
                       warnings=outcome.warnings, report_dir=Path(outcome.report_dir),
                       page=kept.pages.get("report"))

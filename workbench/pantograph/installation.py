"""Installation files: read one, list every problem of one, apply a study's overrides, match the damper.

- :func:`read_installation_file` reads a file and lists ALL its problems in one pass (missing and unknown keys,
  units, ranges, values that are not numbers, rules across keys, a frame that cannot reach its
  range or a damper stroke that does not cover the head travel), each with its key path, value,
  what is allowed and its line: what ``workbench validate`` reports;
- :func:`load_installation` reads a file (default: the representative pantograph) and applies
  overrides written as in a file (:func:`overrides_to_si`: a bare number in the key's file unit,
  degrees for angles);
- :func:`damper_stroke_problem` compares the installation's ``damper_stroke`` with a damper design's.

The keys, units and ranges are :mod:`workbench.pantograph.installation_schema`'s.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from pathlib import Path

from workbench import units
from workbench.errors import FileProblem, InputError, Problems, unknown_name_message
from workbench.pantograph.installation_schema import SCHEMA, InstallationProblem
from workbench.pantograph.parameter_set import (
    DEFAULT_FILE,
    PantographParameters,
    add_problems,
    read_parameter_file,
)
from workbench.yamlfile import load_yaml

#: below this fraction of its stroke used over the head travel, the damper's mounting is unusual (a warning)
MIN_STROKE_USE = 0.5
#: relative tolerance within which the installation's and the design's strokes count as equal
STROKE_RTOL = 1e-6


def read_installation_file(path: str | Path) -> tuple[PantographParameters | None, Problems]:
    """Read an installation file and list ALL its problems in one pass.

    Parameters
    ----------
    path : the installation file (YAML; keys of :mod:`workbench.pantograph.installation_schema`)

    Returns
    -------
    (PantographParameters or None, Problems)
        The parameter set (SI; angles in rad; ``file`` the path) or None when the file has an
        error; the :class:`~workbench.errors.Problems` collector holds every error and warning,
        each with its key path (``parameters.damper_crank_angle``), the value as written, what is
        allowed (with the direction that fixes it) and its line. ``problems.raise_errors()``
        raises them all at once.
    """
    params, problems = read_parameter_file(path)
    if params is not None:
        lines = _lines(path)
        add_problems(problems, [p if p.line is not None else dataclasses.replace(p, line=lines.get(p.key))
                                for p in geometry_problems(params)])
    return (None if problems.errors else params), problems


def installation_problems(path: str | Path) -> list[FileProblem]:
    """Every problem (errors and warnings) of the installation file ``path``; empty: the file is good."""
    return read_installation_file(path)[1].items


def _lines(path) -> dict[str, int]:
    try:
        doc = load_yaml(path, "installation file")
    except InputError:
        return {}
    return {".".join(str(k) for k in key): line for key, line in doc.lines.items()}


def geometry_problems(params: PantographParameters) -> list[InstallationProblem]:
    """The frame built from ``params``: it must reach ``max_extension_height`` and the damper's
    stroke over the head travel must fit in ``damper_stroke`` (errors); a damper that uses less than
    :data:`MIN_STROKE_USE` of its stroke is a warning."""
    from workbench.pantograph.frame import Frame

    try:
        frame = Frame(params)
    except InputError as exc:
        return [InstallationProblem("parameters.max_extension_height", params.max_extension_height,
                                    f"the frame must reach it: {exc}")]
    out = []
    x_housed, x_top = (float(frame.damper_x(t)) for t in (frame.theta_housed, frame.theta_top))
    half = params.damper_stroke / 2
    for x, where in ((x_housed, "housed"), (x_top, "at max_extension_height")):
        if not -half - 1e-12 <= x <= half + 1e-12:
            out.append(InstallationProblem(
                "parameters.damper_crank_radius", 1e3 * params.damper_crank_radius,
                f"the damper must stay within its stroke: {where} it is at x = {1e3 * x:.2f} mm, beyond "
                f"+-{1e3 * half:.2f} mm (damper_stroke / 2); a shorter crank, or a crank angle that puts the "
                "crank across the damper, moves it less [value in mm]"))
    used = abs(x_top - x_housed) / params.damper_stroke
    if not out and used < MIN_STROKE_USE:
        out.append(InstallationProblem(
            "parameters.damper_crank_radius", 1e3 * params.damper_crank_radius,
            f"the damper moves {1e3 * abs(x_top - x_housed):.1f} mm over the head travel, {used:.0%} of its "
            f"{1e3 * params.damper_stroke:g} mm stroke: its end holes may never be reached; a longer crank (or one "
            "more nearly across the damper) uses more of it [value in mm]", severity="warning"))
    return out


def overrides_to_si(params: PantographParameters, overrides: Mapping | None, key: str = "overrides") -> dict:
    """Overrides as written in a study file -> stored (SI) values.

    A bare number is in the key's file unit (degrees for angles; the rule of
    :mod:`workbench.pantograph.installation_schema`), a value with its unit (``"1.316 rad"``,
    ``{value: 75.4, unit: deg}``) is converted. Unknown names are refused with suggestions.
    """
    out = {}
    for name, value in (overrides or {}).items():
        if name not in params.values:
            raise InputError(unknown_name_message("pantograph parameter", name, params.values))
        spec = SCHEMA[name]
        out[name] = units.to_si(value, spec.si_unit, unit=spec.unit, key=f"{key}.{name}")
    return out


def load_installation(path: str | Path | None = None, overrides: Mapping | None = None) -> PantographParameters:
    """The installation file ``path`` (default: the representative pantograph) with ``overrides``
    written as in a file (bare numbers in the file unit: degrees for angles); provenance "user".

    Raises :class:`~workbench.errors.FileProblems` with every error of the file (geometry included).
    """
    params, problems = read_installation_file(Path(path) if path is not None else DEFAULT_FILE)
    problems.raise_errors()
    return params.replace(**overrides_to_si(params, overrides)) if overrides else params


def damper_stroke_problem(params: PantographParameters, design_stroke: float) -> InstallationProblem | None:
    """The installation's ``damper_stroke`` against the damper design's stroke ``s_a`` [m].

    Returns None when they agree (to :data:`STROKE_RTOL`); an error when the design's stroke is
    shorter (the frame would drive the damper past its ends: the model has no end stop in the
    damper, so the results would mean nothing); a warning when it is longer (the damper fits, but
    the mounting was laid out for another stroke: its mid-stroke length is the installation's).
    """
    s_i, s_d = float(params.damper_stroke), float(design_stroke)
    if not math.isfinite(s_d) or math.isclose(s_i, s_d, rel_tol=STROKE_RTOL):
        return None
    text = (f"the installation's damper_stroke {1e3 * s_i:g} mm differs from the damper design's stroke s_a = "
            f"{1e3 * s_d:g} mm")
    if s_d < s_i:
        return InstallationProblem("parameters.damper_stroke", s_i, text + ": the frame would drive the damper past "
                                   "its ends; set damper_stroke (and the crank) for this damper")
    return InstallationProblem("parameters.damper_stroke", s_i, text + ": the damper is longer than the mounting "
                               "was laid out for; it works around the installation's mid-stroke", severity="warning")

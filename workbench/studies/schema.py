"""The study-file sections every kind shares: ONE definition of each.

- :class:`StudyModel` / :class:`StudyConfig`: the base of every section and the keys common to
  every study file (``kind``, ``name``, ``description``, ``seed``, ``executor``);
- :class:`DesignSpec`: which damper (a built-in parameter set or a parameter file, overrides by
  name in SI units, the valve coefficients Ce and Cw);
- :class:`ExcitationSpec`: a sinusoid (SI units in the key names);
- :class:`EnvelopeSpec`: a target force envelope, as inline points (units stated), an SI table
  or a CSV file;
- :class:`LimitSpec`: a bound on an output; :class:`OutputEntry`: an output of the catalogue
  (:mod:`workbench.evaluation`) requested by a study; :class:`PantographSpec`: options of the
  pantograph model.

Every section refuses unknown keys (the loader suggests the closest valid ones).
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Literal

import numpy as np
import pandas as pd
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from workbench.damper import DamperDesigns, load_design, make_batch, reference_design
from workbench.damper.metrics import Envelope
from workbench.errors import InputError, StudyFileError, unknown_name_message
from workbench.excitation import Excitation, sinusoid
from workbench.sensitivity.distributions import UNITS

#: a study name is a folder name under reports/ and runs/: a plain identifier, no path
STUDY_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,99}$")


class StudyModel(BaseModel):
    """Base of every study-file section: unknown keys are refused."""

    model_config = ConfigDict(extra="forbid", frozen=True)


class StudyConfig(StudyModel):
    """Keys common to every study file."""

    kind: str
    name: str | None = None
    description: str = ""
    seed: int = 12345
    executor: str | None = None  # "local" (default), "processes[:N]" or "dask://host:port"

    @field_validator("name")
    @classmethod
    def _plain_name(cls, name):
        if name is not None and (not STUDY_NAME.match(name) or ".." in name):
            raise ValueError(f"a study name is a plain identifier (letters, digits, '_', '-', '.'; no '/' and "
                             f"no '..'): it names the folders reports/<name>/ and runs/<name>, got {name!r}")
        return name


BUILTIN_DESIGNS = {"J6H36-02-00": reference_design}


class DesignSpec(StudyModel):
    """Which damper: a built-in parameter set or a parameter file, with overrides by name (SI)."""

    base: str = "J6H36-02-00"
    overrides: dict[str, float | str | dict | list[float | str | None]] = Field(default_factory=dict)
    flow_network: Literal["physical", "literal"] = "physical"
    shielding: Literal["step", "partial"] = "step"
    Ce: float | str | None = Field(default=None, description='a number, "plate" or the path of an FEA table')
    Cw: float | str | None = Field(default=None, description='a number [m^4] or "plate"')

    def build(self, study_path: Path, key: str = "design") -> DamperDesigns:
        """The design (batch of one); errors name the study file and key path. Values that pass
        the parameter rules but cannot be built (a hole wider than the rod, a unit slip) are refused
        (:mod:`workbench.damper.plausibility`)."""
        from workbench.damper.plausibility import check_buildable

        base = self.base_design(study_path, key)
        base = base.with_options(flow_network=self.flow_network, shielding=self.shielding)
        overrides = {k: (np.array([np.nan if a is None else a for a in v], dtype=float)[None, :]
                         if isinstance(v, list) else v) for k, v in self.si_overrides(base, study_path, key).items()}
        try:
            design = make_batch(base, overrides, n=1)
            check_buildable(design)
            return self._valve_coefficients(design, study_path, key)
        except InputError as exc:
            name = next((k for k in self.overrides if repr(k) in str(exc)), None)
            path = f"{key}.overrides" + (f".{name}" if name else "")
            if name is None and self.base not in BUILTIN_DESIGNS:
                path = f"{key}.base"
            value = self.overrides.get(name) if name else (self.overrides or self.base)
            raise StudyFileError(study_path, path, value, str(exc)) from None

    def si_overrides(self, base: DamperDesigns, study_path: Path, key: str = "design") -> dict:
        """The overrides in SI: a value written with a unit (``0.7 mm``, ``{value: 40, unit: degC}``)
        is converted to the parameter's SI unit; a bare number is SI already."""
        from workbench.units import to_si

        out = {}
        for name, value in self.overrides.items():
            unit = base.info[name].unit if name in base.info else "m"
            try:
                if isinstance(value, list):
                    out[name] = [None if a is None else to_si(a, unit, key=f"{key}.overrides.{name}") for a in value]
                else:
                    out[name] = to_si(value, unit, key=f"{key}.overrides.{name}")
            except InputError as exc:
                raise StudyFileError(study_path, f"{key}.overrides.{name}", value, str(exc)) from None
        return out

    def base_design(self, study_path: Path, key: str = "design") -> DamperDesigns:
        """The base parameter set, before overrides (built-in or file)."""
        if self.base in BUILTIN_DESIGNS:
            return BUILTIN_DESIGNS[self.base]()
        path = Path(self.base)
        path = path if path.is_absolute() else Path(study_path).parent / path
        if not path.is_file():
            raise StudyFileError(study_path, f"{key}.base", self.base,
                                 f"neither a built-in design ({', '.join(BUILTIN_DESIGNS)}) nor an existing file")
        try:
            return load_design(path)
        except InputError as exc:
            raise StudyFileError(study_path, f"{key}.base", None,
                                 f"the design file {self.base!r} cannot be used (`workbench validate {path}` lists "
                                 f"the same): {exc}") from None

    def label(self, study_path: Path) -> str:
        """The design's name and every override with its base value, in display units:
        "J6H36-02-00 with d0 = 0.7 mm (base 0.6 mm)"."""
        from workbench.reports.sections import design_title
        from workbench.sensitivity.methods import parameter_display

        base = self.base_design(study_path)
        changes = {}
        for name, value in self.si_overrides(base, study_path).items():
            if isinstance(value, list):
                changes[name] = None
                continue
            unit = base.info[name].unit if name in base.info else ""
            du, f = parameter_display(unit, name)
            try:
                old = float(base.value(name)[0]) * f
            except InputError:
                old = float("nan")
            if np.isclose(float(value) * f, old, rtol=1e-12, atol=0.0):
                continue  # set to the base value: not a change
            changes[name] = (float(value) * f, old, du)
        title = design_title(base.name, {k: v for k, v in changes.items() if v is not None})
        lists = [k for k, v in changes.items() if v is None]
        return title + (f" (and {', '.join(lists)} changed)" if lists else "")

    def _valve_coefficients(self, design: DamperDesigns, study_path: Path, key: str) -> DamperDesigns:
        """Resolve ``Ce`` (number, "plate", table) and ``Cw`` (number, "plate") for eq. (17)."""
        from workbench.shim import resolve_ce, resolve_cw

        p = {k: float(design.params[k][0]) for k in ("r0", "r1", "r2", "r_s", "E", "nu")}
        geometry = (p["r0"], p["r1"], p["r2"], p["r_s"], design.shim_thicknesses[0], p["E"], p["nu"])
        values, sources = {}, {}
        for name, spec, resolve in (("Ce", self.Ce, resolve_ce), ("Cw", self.Cw, resolve_cw)):
            if spec is None:
                continue
            if isinstance(spec, str) and spec != "plate":
                path = Path(spec) if Path(spec).is_absolute() else study_path.parent / spec
                if name == "Cw" or not path.is_file():
                    raise StudyFileError(study_path, f"{key}.{name}", spec,
                                         'must be a number, "plate"' + (" or an existing table file" if name == "Ce" else ""))
                spec = str(path)
            value, source = resolve(spec, *geometry)
            values[name], sources[name] = float(np.asarray(value).ravel()[0]), source
        return make_batch(design, values, n=1, provenance=sources) if values else design


class ExcitationSpec(StudyModel):
    """A sinusoid: amplitude and either frequency or velocity amplitude (SI units in the key names)."""

    amplitude_m: float = Field(gt=0)
    frequency_Hz: float | None = Field(default=None, gt=0)
    velocity_amplitude_m_s: float | None = Field(default=None, gt=0)
    cycles: int = Field(default=1, ge=1, le=50)
    samples_per_cycle: int = Field(default=2000, ge=50, le=200000)

    @model_validator(mode="after")
    def _one_rate(self):
        if (self.frequency_Hz is None) == (self.velocity_amplitude_m_s is None):
            raise ValueError("give exactly one of frequency_Hz or velocity_amplitude_m_s")
        return self

    def build(self) -> Excitation:
        return sinusoid(amplitude=self.amplitude_m, frequency=self.frequency_Hz,
                        velocity_amplitude=self.velocity_amplitude_m_s, cycles=self.cycles,
                        samples_per_cycle=self.samples_per_cycle)


SinusoidSpec = ExcitationSpec  # the name the study kinds used first


def check_stroke(design: DamperDesigns, excitation: Excitation, study_path: Path, key: str) -> None:
    half = float(design.params["s_a"][0]) / 2
    reach = float(np.max(np.abs(excitation.x)))
    if reach > half + 1e-12:
        raise StudyFileError(study_path, key, reach,
                             f"the excitation reaches |x| = {reach:.6g} m, beyond the damper's half stroke {half:.6g} m")


# --- target envelopes -------------------------------------------------------------------------
BIG_FORCE = 1e12  # [N] an "unbounded" side of an envelope: far beyond any damper force


class EnvelopeTable(StudyModel):
    """An envelope as three SI columns of equal length."""

    x_m: list[float] = Field(min_length=2)
    lower_N: list[float] = Field(min_length=2)
    upper_N: list[float] = Field(min_length=2)


class EnvelopeSpec(StudyModel):
    """A target envelope: force bounds against displacement on one ``branch``, checked at
    ``excitation``. Give exactly one of

    - ``points``: rows ``[x, lower, upper]`` (``null`` = unbounded) in ``x_unit`` and
      ``force_unit`` (default mm and kN);
    - ``table``: ``{x_m, lower_N, upper_N}`` in SI units;
    - ``csv``: a file (relative to the study file) with columns ``x_m, lower_N, upper_N``; with an
      ``envelope`` column, the rows of this envelope's ``name``.

    Forces are signed (compression negative)."""

    name: str | None = None
    excitation: str | None = None
    branch: Literal["extension", "compression"] = "extension"
    x_unit: Literal["m", "mm"] = "mm"
    force_unit: Literal["N", "kN"] = "kN"
    points: list[tuple[float, float | None, float | None]] | None = Field(default=None, min_length=2)
    table: EnvelopeTable | None = None
    csv: str | None = None

    @field_validator("points")
    @classmethod
    def _finite(cls, pts):
        for k, p in enumerate(pts or []):
            if not all(v is None or math.isfinite(v) for v in p):
                raise ValueError(f"envelope point {k} must hold finite numbers (or null for unbounded), got {list(p)}")
        return pts

    @model_validator(mode="after")
    def _one_source(self):
        given = [k for k in ("points", "table", "csv") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(f"give exactly one of points, table or csv, got {given or 'none'}")
        return self

    def build(self, study_path: Path | None = None, key: str = "envelopes") -> Envelope:
        """The envelope in SI units; errors name the study file, key and value."""
        where = key
        if self.points is not None:
            sx, sf = UNITS[self.x_unit][1], UNITS[self.force_unit][1]
            x = [p[0] * sx for p in self.points]
            lo = [-BIG_FORCE if p[1] is None else p[1] * sf for p in self.points]
            up = [BIG_FORCE if p[2] is None else p[2] * sf for p in self.points]
            where = f"{key}.points"
        elif self.table is not None:
            x, lo, up = self.table.x_m, self.table.lower_N, self.table.upper_N
            where = f"{key}.table"
        else:
            x, lo, up = self._read_csv(study_path, f"{key}.csv")
            where = f"{key}.csv"
        try:
            return Envelope(np.asarray(x, float), np.asarray(lo, float), np.asarray(up, float), self.branch)
        except InputError as exc:
            raise StudyFileError(study_path or Path("<study>"), where, {"x_m": list(x)[:4]}, str(exc)) from None

    def _read_csv(self, study_path: Path | None, where: str):
        path = Path(self.csv)
        if not path.is_absolute() and study_path is not None:
            path = Path(study_path).parent / path
        study = Path(study_path) if study_path is not None else path
        if not path.is_file():
            raise StudyFileError(study, where, self.csv, "envelope CSV file not found")
        try:
            df = pd.read_csv(path, comment="#")
        except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
            raise StudyFileError(study, where, self.csv, f"not a readable CSV table ({exc})") from None
        need = ["x_m", "lower_N", "upper_N"]
        if not set(need) <= set(df.columns):
            raise StudyFileError(study, where, sorted(df.columns), f"the CSV needs columns {need}")
        if "envelope" in df.columns:
            df = df[df["envelope"] == self.name]
            if df.empty:
                raise StudyFileError(study, where, self.name, "no rows of this envelope in the CSV's 'envelope' column")
        for col in need:
            values = pd.to_numeric(df[col], errors="coerce")
            bad = values.isna() & df[col].notna() | ~np.isfinite(values.fillna(0.0))
            if bad.any() or values.isna().any():
                row = int(np.flatnonzero((bad | values.isna()).to_numpy())[0])
                raise StudyFileError(study, where, f"{self.csv}, data row {row + 1}, column {col}: {df[col].iloc[row]!r}",
                                     "every cell of x_m, lower_N and upper_N must be a finite number")
        return (df["x_m"].to_numpy(float), df["lower_N"].to_numpy(float), df["upper_N"].to_numpy(float))


# --- limits, outputs, pantograph options ---------------------------------------------------------
class LimitSpec(StudyModel):
    """A bound on an output: ``max`` and/or ``min`` in ``unit`` (default SI), at ``excitation``
    for a loop output (or written ``output@excitation``)."""

    output: str
    excitation: str | None = None
    max: float | None = None
    min: float | None = None
    unit: str | None = None

    @model_validator(mode="after")
    def _bounds(self):
        if self.max is None and self.min is None:
            raise ValueError("a limit needs `max`, `min` or both")
        for v in (self.max, self.min):
            if v is not None and not math.isfinite(v):
                raise ValueError(f"limits must be finite numbers, got {v!r}")
        if self.max is not None and self.min is not None and not self.min < self.max:
            raise ValueError(f"`min < max` must hold, but got (min={self.min!r}, max={self.max!r})")
        if self.unit is not None and self.unit not in UNITS:
            raise ValueError(unknown_name_message("unit", self.unit, UNITS))
        return self

    def bounds_si(self) -> tuple[float | None, float | None]:
        """``(min, max)`` in SI units (``None`` = unbounded)."""
        scale = 1.0 if self.unit is None else UNITS[self.unit][1]
        return tuple(None if v is None else v * scale for v in (self.min, self.max))


class OutputEntry(StudyModel):
    """An output a study asks for: a catalogue ``metric`` (:func:`workbench.evaluation.output_catalogue`)
    at ``excitation`` (one name or a list; default every excitation of the study), against
    ``envelope`` (``envelope_violation``), with an optional column ``name``."""

    metric: str
    excitation: str | list[str] | None = None
    envelope: str | None = None
    name: str | None = None


#: a pantograph parameter override as a study file writes it: a number (in the key's file unit of the
#: installation schema: degrees for angles), a number with its unit ("30 deg") or {value:, unit:}
PantographValue = float | str | dict


def build_installation(study_path, installation: str | None, overrides: dict | None, *,
                       installation_key: str = "installation", overrides_key: str = "pantograph.params"):
    """The pantograph parameter set of a study: the installation file (relative to the study file;
    default the shipped representative pantograph) with the overrides applied.

    An override is written as in an installation file: a bare number is in the key's file unit
    (:mod:`workbench.pantograph.installation_schema`: SI, but degrees for angles), a number with its
    unit (``"30 deg"``, ``"0.52 rad"``, ``{value: 30, unit: deg}``) is converted. Every error is a
    :class:`StudyFileError` naming the key (``installation`` or ``pantograph.params.<name>``).
    """
    from workbench.errors import FileProblems
    from workbench.pantograph.installation import load_installation, overrides_to_si

    study_path = Path(study_path)
    path = None
    if installation is not None:
        path = Path(installation)
        path = path if path.is_absolute() else study_path.parent / path
        if not path.is_file():
            raise StudyFileError(study_path, installation_key, installation,
                                 f"installation file not found (looked for {path}; a path is relative to the study file)")
    try:
        base = load_installation(path)
    except FileProblems as exc:
        raise StudyFileError(study_path, installation_key, installation,
                             "the installation file has errors:\n" + "\n".join(f"  {p}" for p in exc.problems
                                                                               if p.severity == "error")) from None
    except InputError as exc:
        raise StudyFileError(study_path, installation_key, installation, str(exc)) from None
    done = {}
    for name, value in (overrides or {}).items():
        try:
            done.update(overrides_to_si(base, {name: value}, overrides_key))
        except InputError as exc:
            raise StudyFileError(study_path, f"{overrides_key}.{name}", value,
                                 str(exc).removeprefix(f"{overrides_key}.{name}: ")) from None
    try:
        return base.replace(**done) if done else base
    except InputError as exc:
        name = next((k for k in done if repr(k) in str(exc)), None)
        where = overrides_key + (f".{name}" if name else "")
        raise StudyFileError(study_path, where, overrides.get(name) if name else overrides, str(exc)) from None


class PantographSpec(StudyModel):
    """Options of the pantograph model (:func:`workbench.pantograph.lowering_metrics` /
    ``raising_metrics``): ``t_end`` [s] and ``dt`` [s] of the simulation, ``params``
    (overrides of the installation's parameters, written as in an installation file: a bare number
    in the key's unit, degrees for angles, or with its unit, ``"30 deg"``), any other keyword in
    ``options``; ``compare``: report the pantograph figures of the baseline and the proposals
    (redesign studies). The installation itself is the study's top-level ``installation:`` file."""

    t_end: float | None = Field(default=None, gt=0)
    dt: float | None = Field(default=None, gt=0)
    params: dict[str, PantographValue] | None = None
    options: dict[str, float | int | bool | str | dict] = Field(default_factory=dict)
    compare: bool = True

    def keyword_arguments(self, study_path=None, installation: str | None = None) -> dict:
        """The keyword arguments for ``lowering_metrics`` / ``raising_metrics``: ``params`` is the
        installation (``installation`` relative to ``study_path``; default the shipped one) with the
        overrides applied (:func:`build_installation`), absent when neither is given."""
        out = dict(self.options)
        out.update({k: getattr(self, k) for k in ("t_end", "dt") if getattr(self, k) is not None})
        if self.params or installation is not None:
            out["params"] = build_installation(study_path if study_path is not None else Path("study.yaml"),
                                               installation, self.params)
        return out

    def described(self, installation: str | None = None) -> str:
        """The options as a report states them: the keyword arguments as written (overrides as
        ``params``) and the installation by its file name."""
        out = dict(self.options)
        out.update({k: getattr(self, k) for k in ("t_end", "dt", "params") if getattr(self, k) is not None})
        where = f"`{installation}`" if installation else \
            "the shipped representative pantograph (`workbench/pantograph/parameters/dsa_representative.yaml`)"
        return f"{out or '(defaults)'} on the installation {where}"

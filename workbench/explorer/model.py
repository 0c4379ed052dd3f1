"""What the explorer computes: its controls (a :class:`Drawing`, display units) -> a damper design
-> the loop, the F-v peaks, the chamber pressures, the pantograph's lowering and the numbers a
sign-off needs. No web code: the page (:mod:`.page`) only shows what these functions return.

The design goes through :func:`workbench.damper.make_batch` and
:func:`workbench.damper.plausibility.check_buildable`, so a value that cannot be built gets the
message a study file gets. The physics is the study kinds': :func:`workbench.damper.simulate`
(dynamic and quasi-static, eqs. 1-19 of the paper), :func:`workbench.damper.force_velocity_characteristic`
(Fig. 9), :func:`workbench.damper.metrics.section_points` (Fig. 8) and the compiled pantograph
stepper (:func:`workbench.pantograph.simulate`, ``lowering_metrics``).
"""

from __future__ import annotations

import dataclasses
import datetime
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from workbench.damper import DamperDesigns, force_velocity_characteristic, load_design, make_batch, metrics, simulate
from workbench.damper.metrics import Envelope
from workbench.damper.model import lift_knots
from workbench.damper.plausibility import check_buildable
from workbench.damper.stack_batch import stack_of
from workbench.errors import InputError
from workbench.excitation import Excitation, sinusoid

MAX_HOLES = 8  # inlet holes the page offers (the redesign study searches 3-8)
MAX_SHIMS = 8
#: velocity amplitudes of the F-v peaks [m/s]: the paper's Fig. 9 sweep
SWEEP_M_S = (0.02, 0.05, 0.1, 0.15, 0.2, 0.3)
SWEEP_SAMPLES_PER_CYCLE = 500  # one cycle each (a sweep point's peak to ~0.1 %, far below a drill step)
LOOP_SAMPLES_PER_CYCLE = 2000  # the characteristic study's default resolution
LOWERING_T_END_S = 6.0  # [s] the lowering is over in ~3-4 s for the shipped dampers
NOMINAL = {"amplitude_mm": 24.619, "velocity_m_s": 0.099}  # the paper's bench case: 24.619 mm at 0.64 Hz


#: the range of each control [in the unit the page shows]: (low, high); a typed value outside it is
#: clamped to the nearest end and the page says so (:func:`clamp`). The bounds are the page's: a drill
#: of 0.05-5 mm, shims from 0.01 mm, the oil from -40 to 120 degC, up to 20 % entrained air; every
#: other rule of a buildable design is :func:`check_buildable`'s.
RANGES = {"d0": (0.05, 5.0), "inlet_count": (1, MAX_HOLES), "inlet_position": (-np.inf, np.inf),
          "inlet_diameter": (0.05, np.inf), "outlet_count": (0, 8), "outlet_diameter": (0.05, np.inf),
          "shim_count": (1, MAX_SHIMS), "shim": (0.01, np.inf), "shim_diameter": (0.5, np.inf),
          "T": (-40.0, 120.0), "air": (0.0, 20.0),
          "amplitude": (0.5, np.inf), "velocity": (0.001, np.inf)}


def clamp(control: str, value: float, title: str = "") -> tuple[float, str]:
    """``value`` of the control ``control`` (a key of :data:`RANGES`) inside its range, and what the
    page says about it ("" when it was inside): ``clamp("d0", 10.0, "d0 [mm]")`` -> (5.0, "d0 [mm]:
    10 is above the largest allowed value 5; set to 5"). NaN (an empty box) is left for the
    design's own message."""
    low, high = RANGES[control]
    what = title or control
    if not np.isfinite(value) and not np.isinf(value):
        return value, ""
    if value < low:
        return low, f"{what}: {value:g} is below the smallest allowed value {low:g}; set to {low:g}"
    if value > high:
        return high, f"{what}: {value:g} is above the largest allowed value {high:g}; set to {high:g}"
    return value, ""


@dataclasses.dataclass(frozen=True)
class Drawing:
    """What the controls hold, in the units the page shows: lengths [mm], oil temperature [degC],
    entrained air [%], excitation amplitude [mm] and velocity amplitude [m/s]. ``outlets``: per
    outlet group its symbol, hole count and diameter [mm]."""

    d0_mm: float
    inlet_positions_mm: tuple[float, ...]
    inlet_diameters_mm: tuple[float, ...]
    outlets: tuple[tuple[str, int, float], ...]
    shims_mm: tuple[float, ...]
    T_degC: float
    air_percent: float
    amplitude_mm: float
    velocity_m_s: float
    shim_diameters_mm: tuple[float, ...] = ()  # a stack as built: each shim's outer diameter, face to clamp

    def excitation(self, samples_per_cycle: int = LOOP_SAMPLES_PER_CYCLE) -> Excitation:
        """One cycle of the sinusoid (from full compression: periodic from the start)."""
        if not (np.isfinite(self.amplitude_mm) and self.amplitude_mm > 0):
            raise InputError(f"excitation amplitude must be > 0 mm, got {self.amplitude_mm!r}")
        if not (np.isfinite(self.velocity_m_s) and self.velocity_m_s > 0):
            raise InputError(f"velocity amplitude must be > 0 m/s, got {self.velocity_m_s!r}")
        return sinusoid(amplitude=self.amplitude_mm / 1e3, velocity_amplitude=self.velocity_m_s, cycles=1,
                        samples_per_cycle=samples_per_cycle)


def drawing_of(design: DamperDesigns, amplitude_mm: float = NOMINAL["amplitude_mm"],
               velocity_m_s: float = NOMINAL["velocity_m_s"]) -> Drawing:
    """The controls' values for design 0 of ``design``."""
    pos, dia = design.inlet_positions[0], design.inlet_diameters[0]
    ok = np.isfinite(pos)
    order = np.argsort(pos[ok], kind="stable")
    h = design.shim_thicknesses[0]
    stack = stack_of(design)
    outlets = tuple((sym, len(idx), round(float(design.outlet_diameters[0, idx[0]]) * 1e3, 9))
                    for sym, idx in design.outlet_groups.items())
    return Drawing(d0_mm=round(float(design.params["d0"][0]) * 1e3, 9),
                   inlet_positions_mm=tuple(round(float(v) * 1e3, 9) for v in pos[ok][order]),
                   inlet_diameters_mm=tuple(round(float(v) * 1e3, 9) for v in dia[ok][order]),
                   outlets=outlets, shims_mm=tuple(round(float(v) * 1e3, 9) for v in h[np.isfinite(h)]),
                   T_degC=float(design.params["T"][0]), air_percent=float(design.params["eps0"][0]) * 100,
                   amplitude_mm=float(amplitude_mm), velocity_m_s=float(velocity_m_s),
                   shim_diameters_mm=() if stack is None else
                   tuple(round(2e3 * float(r), 9) for r in stack.outer_radii))


def design_of(base: DamperDesigns, drawing: Drawing) -> DamperDesigns:
    """The design the drawing describes (``base`` for everything the page does not show).

    Raises
    ------
    InputError
        The message of :func:`make_batch` or :func:`check_buildable` (the same as a study file's):
        the parameter, its value in SI units and the rule.
    """
    if len(drawing.inlet_positions_mm) != len(drawing.inlet_diameters_mm) or not drawing.inlet_positions_mm:
        raise InputError("the design needs at least one inlet hole, each with a position and a diameter")
    if not drawing.shims_mm:
        raise InputError("the shim stack needs at least one shim")
    groups, diameters = {}, []
    for sym, count, d_mm in drawing.outlets:
        if count < 0 or int(count) != count:
            raise InputError(f"outlet group {sym}: the hole count must be a whole number >= 0, got {count!r}")
        if count:
            groups[sym] = tuple(range(len(diameters), len(diameters) + int(count)))
            diameters += [d_mm / 1e3] * int(count)
    if not diameters:
        raise InputError("the design needs at least one outlet hole (the compression flow has no other way out)")
    order = np.argsort(drawing.inlet_positions_mm, kind="stable")
    overrides = {"d0": drawing.d0_mm / 1e3, "T": drawing.T_degC, "eps0": drawing.air_percent / 100,
                 "inlet_positions": np.asarray(drawing.inlet_positions_mm, float)[order][None, :] / 1e3,
                 "inlet_diameters": np.asarray(drawing.inlet_diameters_mm, float)[order][None, :] / 1e3,
                 "shim_thicknesses": np.asarray(drawing.shims_mm, float)[None, :] / 1e3}
    if drawing.shim_diameters_mm and stack_of(base) is not None:  # a stack as built: each shim's diameter too
        if len(drawing.shim_diameters_mm) != len(drawing.shims_mm):
            raise InputError(f"the stack as built has {len(drawing.shims_mm)} shims thick and "
                             f"{len(drawing.shim_diameters_mm)} diameters; give one diameter per shim")
        overrides.update({f"shim[{k}].diameter": d / 1e3 for k, d in enumerate(drawing.shim_diameters_mm)})
    design = make_batch(base, overrides, n=1, validate=False,
                        provenance={k: "explorer" for k in overrides})
    design = dataclasses.replace(design, outlet_diameters=np.asarray(diameters, float)[None, :], outlet_groups=groups,
                                 shim_symbols=tuple(f"h{k + 1}" for k in range(len(drawing.shims_mm))))
    design.validate()
    check_buildable(design)
    reach, half = drawing.amplitude_mm / 1e3, float(design.params["s_a"][0]) / 2
    if reach > half + 1e-12:
        raise InputError(f"the excitation reaches |x| = {drawing.amplitude_mm:g} mm, beyond the damper's half "
                         f"stroke {half * 1e3:g} mm")
    return design


def load_start(path: str | Path | None) -> tuple[DamperDesigns, str]:
    """The design the explorer starts from: a parameter file, a study file (its ``design``
    section) or, without a path, the built-in J6H36-02-00; and what to call it."""
    from workbench.damper import reference_design

    if path is None:
        return reference_design(), "J6H36-02-00"
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{path}: design file not found")
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (yaml.YAMLError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: not a readable YAML file ({exc})") from None
    if isinstance(data, dict) and "kind" in data:
        from workbench.studies import load_study

        _module, config = load_study(path)
        if getattr(config, "design", None) is None:
            raise InputError(f"{path}: a {config.kind!r} study has no 'design' section to start from")
        return config.design.build(path), f"{path.name} (design of the study)"
    try:
        design = load_design(path)
        return design, f"{design.name} ({path.name})"
    except InputError as exc:
        raise InputError(f"{path}: not a usable damper parameter file: {exc}") from None
    except (KeyError, TypeError, ValueError, AttributeError, IndexError) as exc:
        raise InputError(f"{path}: not a damper parameter file in the format of the built-in ones: {exc}") from None


def read_envelopes(path: str | Path) -> list[tuple[str, Envelope]]:
    """Target envelopes from a CSV (columns ``x_m, lower_N, upper_N`` [SI], optional ``envelope``
    naming several). The branch: from the name ("extension"/"compression" in it), else compression
    when every upper bound is <= 0 N (compression forces are negative)."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{path}: envelope CSV file not found")
    try:
        df = pd.read_csv(path, comment="#")
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: not a readable CSV table ({exc})") from None
    need = ["x_m", "lower_N", "upper_N"]
    if not set(need) <= set(df.columns):
        raise InputError(f"{path}: the envelope CSV needs columns {need}, got {list(df.columns)}")
    groups = df.groupby("envelope", sort=False) if "envelope" in df.columns else [(path.stem, df)]
    out = []
    for name, rows in groups:
        vals = [pd.to_numeric(rows[c], errors="coerce").to_numpy(float) for c in need]
        if not all(np.isfinite(v).all() for v in vals):
            raise InputError(f"{path}: envelope {name!r}: every x_m, lower_N, upper_N must be a finite number")
        text = str(name).lower()
        branch = ("compression" if "compression" in text else "extension" if "extension" in text
                  else "compression" if (vals[2] <= 0).all() else "extension")
        out.append((str(name), Envelope(*vals, branch=branch)))
    return out


@dataclasses.dataclass(frozen=True)
class Loop:
    """The dynamic F-x loop of the drawing (the part of an update the page sends first): the
    excitation, the result and the Fig. 8 points (name -> sample index)."""

    design: DamperDesigns
    excitation: Excitation
    dynamic: object
    points: dict


def loop(design: DamperDesigns, excitation: Excitation) -> Loop:
    dyn = simulate(design, excitation, "dynamic")
    return Loop(design, excitation, dyn, metrics.section_points(dyn))


@dataclasses.dataclass(frozen=True)
class Details:
    """The rest of an update: the quasi-static loop, the F-v peaks (Fig. 9), the lowering's
    histories and figures, the sign-off figures {name: value [SI]}."""

    quasi_static: object
    sweep: pd.DataFrame
    lowering_t: np.ndarray
    lowering_z: np.ndarray
    lowering_v: np.ndarray
    lowering: dict
    figures: dict


def quasi_static_step(lp: Loop, got: dict) -> None:
    got["quasi_static"] = simulate(lp.design, lp.excitation, "quasi_static")


def sweep_step(lp: Loop, got: dict) -> None:
    """Half of the F-v sweep: the lower velocities the first time, the higher ones the second (a
    change that comes in meanwhile waits for at most half of it)."""
    done = got.get("sweep")
    half = len(SWEEP_M_S) // 2
    todo = SWEEP_M_S[:half] if done is None else SWEEP_M_S[half:]
    part = force_velocity_characteristic(lp.design, amplitude=lp.excitation.amplitude, velocity_amplitudes=todo,
                                         cycles=1, samples_per_cycle=SWEEP_SAMPLES_PER_CYCLE)
    got["sweep"] = part if done is None else pd.concat([done, part], ignore_index=True)


def lowering_step(lp: Loop, got: dict) -> None:
    """The lowering through the compiled pantograph stepper, recorded for the plot; its figures
    at a finer step where the fixed-point check flags it (:func:`workbench.pantograph.lowering_metrics`)."""
    from workbench.pantograph import lowering_metrics
    from workbench.pantograph import simulate as pantograph_simulate

    low = pantograph_simulate(lp.design, "lowering", record=True, t_end=LOWERING_T_END_S)
    table = low.metrics
    if not bool(table["converged"].iloc[0]):
        table = lowering_metrics(lp.design, t_end=LOWERING_T_END_S)
    got.update(lowering_t=np.asarray(low.t), lowering_z=low.history["z"][0], lowering_v=low.history["vz"][0],
               lowering=table.iloc[0].to_dict())


#: the steps of :func:`details`, one per tick of the page (a newer change stops the rest)
STEPS = (quasi_static_step, sweep_step, sweep_step, lowering_step)


def finish(lp: Loop, got: dict, envelopes=()) -> Details:
    """The :class:`Details` from what the steps computed, with the sign-off figures."""
    dyn, qs, low_row = lp.dynamic, got["quasi_static"], got["lowering"]
    names = ["peak_extension_force", "cushion_peak_position", "cushion_onset", "compression_plateau",
             "energy_per_cycle", "max_extension_chamber_pressure", "max_compression_chamber_pressure",
             "rated_pressure_ratio"]
    figs = {k: float(v[0]) for k, v in metrics.evaluate(dyn, names).items()}
    figs["rated_pressure"] = float(lp.design.params["rated_pressure"][0])
    figs["converged"] = bool(dyn.converged[0]) and bool(qs.converged[0])
    for name, env in envelopes:
        figs[f"envelope_violation:{name}"] = float(metrics.envelope_violation(dyn, env)[0])
    for k in ("lowering_time_s", "clear_time_s", "touchdown_velocity_m_s", "peak_deceleration_m_s2"):
        figs[k] = float(low_row[k])
    figs["lowering_converged"] = bool(low_row["converged"])
    figs["stroke_ok"] = bool(low_row["stroke_ok"])
    return Details(figures=figs, **got)


def details(lp: Loop, envelopes: list[tuple[str, Envelope]] = ()) -> Details:
    """Every step at once (the start design, tests)."""
    got: dict = {}
    for step in STEPS:
        step(lp, got)
    return finish(lp, got, envelopes)


#: the sign-off rows: figure name, what, display unit, factor from SI, digits
SIGNOFF = [
    ("peak_extension_force", "peak extension force (cushion)", "kN", 1e-3, 2),
    ("cushion_peak_position", "at x", "mm", 1e3, 2),
    ("cushion_onset", "cushion onset", "mm", 1e3, 2),
    ("compression_plateau", "compression plateau", "N", 1.0, 1),
    ("energy_per_cycle", "energy per cycle", "J", 1.0, 1),
    ("max_extension_chamber_pressure", "largest annulus pressure", "MPa", 1e-6, 2),
    ("max_compression_chamber_pressure", "largest bore pressure", "MPa", 1e-6, 2),
    ("lowering_time_s", "pantograph lowering time", "s", 1.0, 3),
    ("clear_time_s", "time to clear the wire", "s", 1.0, 3),
    ("touchdown_velocity_m_s", "touchdown velocity", "m/s", 1.0, 3),
    ("peak_deceleration_m_s2", "peak braking deceleration", "m/s²", 1.0, 2),
]


def signoff_rows(figs: dict, base: dict) -> list[dict]:
    """The sign-off table: what, value, the start design's value, and what is wrong (empty if
    nothing): above the rated pressure, a solve that did not converge, the stroke overrun."""
    rows = []
    for key, what, unit, f, digits in SIGNOFF:
        v, b = figs.get(key, np.nan), base.get(key, np.nan)
        flag = ""
        if key.startswith("max_") and np.isfinite(v) and v > figs["rated_pressure"]:
            flag = f"above the rated {figs['rated_pressure'] * 1e-6:g} MPa"
        rows.append({"what": what, "value": f"{v * f:.{digits}f} {unit}", "start": f"{b * f:.{digits}f} {unit}",
                     "flag": flag})
    for key in sorted(k for k in figs if k.startswith("envelope_violation:")):
        v, b = figs[key], base.get(key, np.nan)
        rows.append({"what": f"outside envelope {key.split(':', 1)[1]} (RMS)", "value": f"{v:.1f} N",
                     "start": f"{b:.1f} N", "flag": "outside the envelope" if v > 0 else ""})
    checks = [("converged", "the damper solve did not converge: do not read these numbers"),
              ("lowering_converged", "the lowering did not converge at the finest step"),
              ("stroke_ok", "the damper runs out of stroke while lowering")]
    for key, text in checks:
        if not figs.get(key, True):
            rows.append({"what": text, "value": "", "start": "", "flag": "check"})
    return rows


def save_design(design: DamperDesigns, base: DamperDesigns, path: str | Path, *, start: str) -> Path:
    """Write the drawing as a parameter file that a study's ``design.base`` (and
    :func:`workbench.damper.load_design`) reads: every value with its provenance, the start
    design's where unchanged, ``explorer`` where the page changed it. The file is read back before
    this returns (a file that does not load is an error, not a saved design)."""
    from workbench.files import atomic_write_text
    from workbench.identification.design_file import parameter_file_text
    from workbench.optimization.proposals import parameter_file

    path = Path(path)
    if path.suffix.lower() not in (".yaml", ".yml"):
        raise InputError(f"{path}: a design file is YAML; give a name ending in .yaml")
    if path.is_dir():
        raise InputError(f"{path}: is a folder; give a file name ending in .yaml")
    when = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")
    width = design.outlet_diameters.shape[1]
    padded = np.full((1, max(width, base.outlet_diameters.shape[1])), np.nan)
    padded[:, :base.outlet_diameters.shape[1]] = base.outlet_diameters[:1]
    content = parameter_file(design, dataclasses.replace(base[0], outlet_diameters=padded),
                             name=f"{base.name} (explorer)", origin="explorer")
    content["outlet_orifices"] = _outlet_entries(design, base)
    header = [f"design drawn in the workbench explorer on {when}, from {start}",
              "values changed there carry provenance 'explorer'; every other value keeps the start design's",
              f"use it in a study as   design: {{base: {path.name}}}"]
    try:
        atomic_write_text(path, parameter_file_text(content, header))
    except OSError as exc:
        raise InputError(f"{path}: cannot write it ({exc.strerror})") from None
    load_design(path)
    return path


def _outlet_entries(design: DamperDesigns, base: DamperDesigns) -> list[dict]:
    """The outlet groups of the file: provenance "explorer" where the count or the diameter differs
    from the start design's group of that symbol."""
    out = []
    for sym, idx in design.outlet_groups.items():
        d = float(design.outlet_diameters[0, idx[0]])
        info = base.info.get(sym)
        old = base.outlet_groups.get(sym)
        same = old is not None and len(old) == len(idx) and float(base.outlet_diameters[0, old[0]]) == d
        out.append({"symbol": sym, "count": len(idx), "value": d, "unit": "m",
                    "provenance": info.provenance if same and info else "explorer"})
    return out


def stack_view(design: DamperDesigns, n_points: int = 121) -> dict:
    """The shim stack of design 0 as the page draws it, and its valve lift against the chamber pressure.

    Returns
    -------
    dict
        ``left``, ``right``, ``bottom``, ``top`` [mm]: one rectangle per shim in a radial section
        (radius from the clamp to the shim's outer radius, thicknesses stacked face first from 0);
        ``P_MPa``, ``lift_mm``: the lift the kernels use (:func:`workbench.damper.model.lift_knots`:
        eq. 17's line, or the stack's lift table over Ce) from 0 to the rated pressure (or 25 MPa).
    """
    stack = stack_of(design)
    h = design.shim_thicknesses[0]
    h = h[np.isfinite(h)]
    if stack is None:
        radii, r0 = np.full(h.shape, float(design.params["r_s"][0])), float(design.params["r0"][0])
    else:
        radii, r0 = stack.outer_radii, stack.clamp_radius
    top = np.cumsum(h)
    rated = float(design.params["rated_pressure"][0]) if "rated_pressure" in design.params else np.inf
    P = np.linspace(0.0, rated if np.isfinite(rated) else 25e6, int(n_points))
    kp, ks = lift_knots(design[:1])
    lift = np.sum(ks[0] * np.maximum(P[:, None] - kp[0], 0.0), axis=1)  # valve.table_lift
    lift = np.minimum(lift, float(design.params["valve_max_lift"][0]))  # the kernels' lift limit
    return {"left": [r0 * 1e3] * h.size, "right": list(radii * 1e3), "bottom": list((top - h) * 1e3),
            "top": list(top * 1e3), "P_MPa": P / 1e6, "lift_mm": lift * 1e3}

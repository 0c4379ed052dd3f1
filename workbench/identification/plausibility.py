"""Bench data against the design, before any fit: is this a record of this damper, in these units?

:func:`plausibility_problems` checks every test (SI, the workbench's signs) and returns every problem as a
:class:`~workbench.identification.rig_files.Problem` naming the file, the line and the column:

- **stroke**: ``|x| > s_a/2`` is an error (the piston cannot be there; ten times beyond is a unit slip);
- **force**: beyond the rated force ``P_rated max(A_ann, A_rod)`` (eqs. (1)-(2) at the rated pressure) a
  warning (the model is not validated there), beyond ten times it an error (absurd: a unit slip or a
  broken cell);
- **sign**: in the strokes (``|v|`` above 20 % of its peak) the force has the sign of the velocity, both
  in extension (``F = A_ann P + f_c > 0``) and compression (``F = -(A_rod P + f_c) < 0``), eqs. (1)-(2);
  agreement in fewer than 30 % of those samples is an error (the file's sign convention is the other);
- **sampling**: fewer than :data:`MIN_SAMPLES_PER_CYCLE` samples per excitation cycle is an error (a cubic
  spline through n samples per cycle of a sinusoid errs by ``(5/384) (2 pi/n)^4`` of the amplitude
  [de Boor, *A practical guide to splines*, 1978, ch. V]: 1e-4 at n = 20, the velocity it gives far more),
  samples more than :data:`SLOW_SAMPLING_S` apart a warning (the chamber pressure builds up in ~10 ms
  when the orifices close, the design note's *Flow balance*);
- **conditions**: a stated amplitude 10 % off the record's half range, or a temperature more than 2 K
  from the design's oil temperature ``T`` (the model is simulated at ``T``), are warnings.
"""

from __future__ import annotations

import numpy as np

from workbench.damper import DamperDesigns
from workbench.errors import InputError
from workbench.identification.bench import BenchTest
from workbench.identification.rig_formats import Problem

__all__ = ["MIN_SAMPLES_PER_CYCLE", "SLOW_SAMPLING_S", "SPIKE", "excitation_frequency", "plausibility_problems",
           "rated_force", "record_problems"]

#: Fewest samples per excitation cycle that rebuild the motion (error below).
MIN_SAMPLES_PER_CYCLE = 20
#: Sample intervals above this [s] do not resolve the pressure build-up (warning).
SLOW_SAMPLING_S = 5e-3
_ABSURD = 10.0  # times the stroke or the rated force
_SIGN_SHARE = 0.3
_STROKE_VELOCITY = 0.2
_AMPLITUDE_TOL = 0.10
_TEMPERATURE_TOL_K = 2.0
SI_COLUMNS = {"time": "t_s", "displacement": "x_m", "force": "F_N", "velocity": "v_m_s"}
#: A sample this many times its test's 95th percentile of |value| is a broken cell or a unit slip (error).
#: A damper's record is bounded by its cushion peak, a few times the 95th percentile (J6H36 bench tests:
#: 1.3-3x); a thousand times it no force or stroke of the same record reaches.
SPIKE = 1e3


def record_problems(tests: list[BenchTest], *, columns: dict | None = None) -> list[Problem]:
    """Problems a record shows without a design (``workbench validate <bench file>``): a force or
    displacement sample :data:`SPIKE` times beyond its test's 95th percentile of ``|value|``, named by
    file, line and column. The values are compared, never squared: a 1e300 cell gives no overflow."""
    out = []
    for test in tests:
        cols = {**SI_COLUMNS, **((columns or {}).get(test.test_id, {}))}
        for role, values, unit in (("force", test.force, "N"), ("displacement", test.x, "m")):
            mag = np.abs(np.asarray(values, dtype=float))
            level = float(np.percentile(mag, 95)) if mag.size else 0.0
            if not level > 0.0:
                continue
            spikes = mag > SPIKE * level
            if spikes.any():
                k = int(np.argmax(mag))
                out.append(Problem(test.source, f"line {test.lines[k]}, column {cols[role]!r}", float(values[k]),
                                   f"test {test.test_id!r}: |{'F' if role == 'force' else 'x'}| = {mag[k]:.6g} {unit}, "
                                   f"more than {SPIKE:g} times the test's 95th percentile ({level:.6g} {unit}): a "
                                   f"broken cell or a unit slip{_rows(test.lines, spikes)}"))
    return out


def rated_force(design: DamperDesigns) -> float:
    """``P_rated max(A_ann, A_rod)`` [N] (eqs. (1)-(2) without friction); inf if the design is unrated."""
    p = design.params
    D, d = float(p["D"][0]), float(p["d"][0])
    area = max(np.pi / 4 * (D**2 - d**2), np.pi / 4 * d**2)
    return float(p["rated_pressure"][0]) * area


def excitation_frequency(t: np.ndarray, x: np.ndarray) -> float:
    """Cycles per second of a record [Hz]: crossings of the mid-range with 30 % hysteresis (robust to
    noise), over the record's duration; NaN with less than half a cycle."""
    mid, half = 0.5 * (x.max() + x.min()), 0.5 * np.ptp(x)
    state = np.where(x > mid + 0.3 * half, 1, np.where(x < mid - 0.3 * half, -1, 0))
    state = state[state != 0]
    changes = int(np.count_nonzero(np.diff(state)))
    duration = float(t[-1] - t[0])
    return changes / 2.0 / duration if changes and duration > 0 else float("nan")


def _rows(lines, mask) -> str:
    hit = lines[mask]
    more = f" (and {hit.size - 1} more rows)" if hit.size > 1 else ""
    return more


def plausibility_problems(tests: list[BenchTest], design: DamperDesigns, *, columns: dict | None = None,
                          conditions: dict | None = None) -> list[Problem]:
    """Every problem of the tests against the design (module docstring).

    Parameters
    ----------
    tests : list of BenchTest
        SI units, x extension positive, force tension positive.
    design : DamperDesigns
        The design the data are said to be of (batch of one).
    columns : dict test_id -> dict role -> str, optional
        The file's header of each quantity (for messages); default the SI file's ``x_m``, ``F_N``, ``t_s``.
    conditions : dict test_id -> dict name -> (value, source), optional
        Stated conditions (temperature degC, amplitude m, frequency Hz).

    Returns
    -------
    list of Problem
    """
    half = float(design.params["s_a"][0]) / 2
    rated = rated_force(design)
    T = float(design.params["T"][0])
    out = []
    for test in tests:
        cols = {**SI_COLUMNS, **((columns or {}).get(test.test_id, {}))}
        cond = (conditions or {}).get(test.test_id, {})
        file, lines, tid = test.source, test.lines, test.test_id

        def at(k, role):
            return f"line {lines[k]}, column {cols[role]!r}"

        beyond = np.abs(test.x) > half + 1e-12
        if beyond.any():
            k = int(np.argmax(np.abs(test.x)))
            slip = " — ten times beyond: is the unit right?" if abs(test.x[k]) > _ABSURD * half else ""
            out.append(Problem(file, at(k, "displacement"), float(test.x[k]),
                               f"test {tid!r} reaches |x| = {abs(test.x[k]):.6g} m, beyond the design's half stroke "
                               f"s_a/2 = {half:.6g} m{_rows(lines, beyond)}{slip}"))
        f_abs = np.abs(test.force)
        if np.isfinite(rated) and (f_abs > rated).any():
            k = int(np.argmax(f_abs))
            absurd = f_abs[k] > _ABSURD * rated
            out.append(Problem(file, at(k, "force"), float(test.force[k]),
                               f"test {tid!r} reaches |F| = {f_abs[k]:.6g} N, "
                               + (f"more than {_ABSURD:g} times the design's rated force {rated:.6g} N: not a "
                                  "plausible force (a unit slip or a broken cell)" if absurd else
                                  f"beyond the design's rated force {rated:.6g} N (rated pressure on the larger "
                                  "piston area): the model is not validated there")
                               + _rows(lines, f_abs > rated), "error" if absurd else "warning"))
        if beyond.any():
            continue  # velocity and sign from a broken displacement mean nothing
        out += _sign_and_sampling(test, cols, cond, at)
        if "amplitude" in cond:
            a, src = cond["amplitude"]
            seen = 0.5 * float(np.ptp(test.x))
            if abs(seen - a) > _AMPLITUDE_TOL * a:
                out.append(Problem(file, f"conditions of test {tid!r}", a,
                                   f"the stated amplitude ({src}) is {a:.6g} m, the record's half range {seen:.6g} m",
                                   "warning"))
        if "temperature" in cond and abs(cond["temperature"][0] - T) > _TEMPERATURE_TOL_K:
            out.append(Problem(file, f"conditions of test {tid!r}", cond["temperature"][0],
                               f"the test ran at {cond['temperature'][0]:.4g} degC ({cond['temperature'][1]}), the "
                               f"design's oil temperature T is {T:.4g} degC and the model is simulated at T: set "
                               "design.overrides.T, or calibrate tests of one temperature together", "warning"))
    return out


def _sign_and_sampling(test: BenchTest, cols, cond, at) -> list[Problem]:
    out = []
    file, tid = test.source, test.test_id
    try:
        v = test.velocity
    except (InputError, ValueError) as exc:  # segments too short for a spline
        return [Problem(file, at(0, "time"), tid, f"test {tid!r}: no velocity can be had from the record ({exc})")]
    strokes = np.abs(v) > _STROKE_VELOCITY * np.max(np.abs(v))
    agree = float(np.mean(np.sign(test.force[strokes]) == np.sign(v[strokes]))) if strokes.any() else 1.0
    if agree < _SIGN_SHARE:
        k = int(np.flatnonzero(strokes)[0])
        out.append(Problem(file, at(k, "force"), float(test.force[k]),
                           f"test {tid!r}: the force has the sign of the velocity in only {agree:.0%} of the stroke "
                           "samples (a damper resists the motion: tension in extension, eqs. (1)-(2)); the sign "
                           "convention of the force or of the displacement is the other one (data.sign)"))
    dt = float(np.median(np.diff(test.t)))
    f, src = cond.get("frequency", (excitation_frequency(test.t, test.x), "estimated from the record"))
    if np.isfinite(f) and f > 0:
        per_cycle = 1.0 / (f * dt)
        if per_cycle < MIN_SAMPLES_PER_CYCLE:
            out.append(Problem(file, at(1, "time"), dt,
                               f"test {tid!r}: {per_cycle:.3g} samples per cycle of the {f:.4g} Hz excitation ({src});"
                               f" at least {MIN_SAMPLES_PER_CYCLE} are needed to rebuild the motion"))
            return out
    if dt > SLOW_SAMPLING_S:
        out.append(Problem(file, at(1, "time"), dt,
                           f"test {tid!r}: samples {dt * 1e3:.3g} ms apart; the chamber pressure builds up in about "
                           f"10 ms, so the cushion is not resolved (sample at {1 / SLOW_SAMPLING_S:g} Hz or faster)",
                           "warning"))
    return out

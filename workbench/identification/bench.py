"""Bench-test records of a damper: reading, checking and preparing them for the model.

A bench test drives the damper with a (sinusoidal) displacement and records the force. The file
layout (SI units in the column names, ``#`` comment lines allowed anywhere)::

    test_id,t_s,x_m,F_N          # time, displacement, force
    test_id,x_m,v_m_s,F_N        # displacement, velocity, force (no time column)

``test_id`` is optional (one test if absent); ``t_s`` and ``v_m_s`` may both be present. Other
columns are ignored. Conventions are the design note's: ``x`` grows as the damper extends, the
force is positive in tension.

Every problem is a :class:`~workbench.errors.StudyFileError` naming the file, the line and the
column: a missing column (with the closest names found), a cell that is not a finite number,
time that does not increase strictly within a test, a test with too few samples.

For the dynamic model a test is cut into *segments* (contiguous runs of samples; a gap in time,
e.g. a record that keeps only the extension strokes, starts a new segment) and each segment is
simulated on a time grid refined to ``max_step`` between the samples, the displacement
interpolated by a cubic spline through the measured samples (its derivative is the velocity
where none was measured).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.interpolate import CubicSpline

from workbench.errors import InputError, StudyFileError, closest_names
from workbench.excitation import Excitation, sampled

__all__ = [
    "BenchTest",
    "Segment",
    "read_bench_csv",
    "bench_test",
    "segments",
    "reconstruct_time",
    "header_comments",
    "split_points",
    "MIN_SAMPLES",
]

#: Fewest samples a test (and a segment) must have.
MIN_SAMPLES = 10

# A gap in time larger than this many median sample intervals starts a new segment.
_GAP_FACTOR = 5.0
# Velocity below this fraction of the test's peak is treated as a reversal when rebuilding time.
_REVERSAL_FRACTION = 0.05

_FORCE, _X, _T, _V, _ID = "F_N", "x_m", "t_s", "v_m_s", "test_id"
_KNOWN = (_ID, _T, _X, _V, _FORCE)


@dataclass(frozen=True)
class BenchTest:
    """One bench test (one excitation), SI units.

    Attributes
    ----------
    test_id : str
        Name of the test (the ``test_id`` column, or the file stem).
    t : ndarray, shape (m,)
        Sample times [s]: measured, given by a sample rate, or rebuilt from x and v
        (:attr:`time_source` says which).
    x : ndarray, shape (m,)
        Displacement [m], extension positive.
    v : ndarray or None
        Measured velocity [m/s], if the file had a ``v_m_s`` column.
    force : ndarray, shape (m,)
        Measured force [N], tension positive.
    lines : ndarray of int, shape (m,)
        Line number of each sample in the file (for messages); 0 for arrays.
    time_source : str
        ``"measured"``, ``"sample rate"`` or ``"rebuilt from x and v"``.
    source : str
        The file (or ``"arrays"``).
    """

    test_id: str
    t: np.ndarray
    x: np.ndarray
    v: np.ndarray | None
    force: np.ndarray
    lines: np.ndarray
    time_source: str = "measured"
    source: str = "arrays"

    @property
    def samples(self) -> int:
        return self.x.shape[0]

    @property
    def peak_force(self) -> float:
        """Largest |F| of the record [N]."""
        return float(np.max(np.abs(self.force)))

    @property
    def velocity(self) -> np.ndarray:
        """Velocity at the samples [m/s]: measured, else the derivative of the x spline."""
        if self.v is not None:
            return self.v
        v = np.gradient(self.x, self.t)  # for samples in segments too short for a spline
        for seg in segments(self, max_step=np.inf):
            v[seg.data_index] = seg.v
        return v

    @property
    def velocity_amplitude(self) -> float:
        return float(np.max(np.abs(self.velocity)))


@dataclass(frozen=True)
class Segment:
    """A contiguous run of samples of one test, ready to simulate.

    Attributes
    ----------
    test_id : str
    data_index : ndarray of int
        Indices of the segment's samples in the test.
    excitation : Excitation
        The refined time grid (samples plus interpolated points) with x and v on it.
    sample_index : ndarray of int
        Position of each measured sample on the refined grid.
    v : ndarray
        Velocity at the measured samples [m/s] (measured or from the spline).
    """

    test_id: str
    data_index: np.ndarray
    excitation: Excitation
    sample_index: np.ndarray
    v: np.ndarray


# ---------------------------------------------------------------------------------------------
# Reading
# ---------------------------------------------------------------------------------------------


def _fail(path, lineno, column, value, message):
    where = f"line {lineno}" + (f", column {column!r}" if column else "")
    raise StudyFileError(path, where, value, message)


def read_bench_csv(path, *, sample_rate_Hz: float | None = None) -> list[BenchTest]:
    """Read a bench-test CSV file: one :class:`BenchTest` per ``test_id``, in file order.

    Parameters
    ----------
    path : str or path-like
        The CSV file (layout in the module docstring).
    sample_rate_Hz : float, optional
        For a file without ``t_s``: the (uniform) sample rate [Hz]. Without it, time is rebuilt
        from x and v (:func:`reconstruct_time`).

    Returns
    -------
    list of BenchTest

    Raises
    ------
    StudyFileError
        Naming the file, the line and the column of the first problem.
    """
    path = Path(path)
    if not path.is_file():
        raise StudyFileError(path, "", str(path), "bench data file not found")
    try:
        with path.open(newline="", encoding="utf-8") as fh:
            lines = [(i, line) for i, line in enumerate(fh, start=1)
                     if line.strip() and not line.lstrip().startswith("#")]
    except UnicodeDecodeError:
        raise StudyFileError(path, "", "binary data", "bench data must be a UTF-8 text (CSV) file") from None
    if not lines:
        raise StudyFileError(path, "", "(empty)", "no header line (the file holds only comments or nothing)")
    rows = []
    for lineno, line in lines:  # one record per line: a stray quote must not swallow the lines after it
        try:
            rows.append(next(csv.reader([line], strict=True)))
        except csv.Error as exc:
            raise StudyFileError(path, f"line {lineno}", line.strip()[:80], f"not a CSV record ({exc})") from None
    header_line = lines[0][0]
    header = [h.strip() for h in rows[0]]
    need = [_X, _FORCE]
    missing = [c for c in need if c not in header]
    if _T not in header and _V not in header:
        missing.append(f"{_T} or {_V}")
    if missing:
        hints = []
        for m in missing:
            for alt in m.split(" or "):
                hints += closest_names(alt, [h for h in header if h not in _KNOWN])
        hint = f"; did you mean {', '.join(repr(h) for h in dict.fromkeys(hints))}?" if hints else ""
        raise StudyFileError(
            path, f"line {header_line} (header)", header,
            f"missing column(s) {', '.join(repr(m) for m in missing)}{hint} A bench file needs "
            f"columns ({_T}, {_X}, {_FORCE}) or ({_X}, {_V}, {_FORCE}), optionally {_ID}; SI units",
        )
    if len(set(header)) != len(header):
        dup = next(h for h in header if header.count(h) > 1)
        raise StudyFileError(path, f"line {header_line} (header)", header, f"column {dup!r} appears twice")
    if len(rows) < 2:
        raise StudyFileError(path, "", "(no data)", "no data rows below the header")
    numeric = [c for c in (_T, _X, _V, _FORCE) if c in header]
    col = {c: header.index(c) for c in header}
    order: list[str] = []
    data: dict[str, dict[str, list]] = {}
    for (lineno, _), row in zip(lines[1:], rows[1:]):
        if len(row) != len(header):
            _fail(path, lineno, None, row,
                  f"expected {len(header)} fields like the header on line {header_line}, got {len(row)}")
        tid = row[col[_ID]].strip() if _ID in col else path.stem
        if tid == "":
            _fail(path, lineno, _ID, "", "empty test_id")
        if tid not in data:
            order.append(tid)
            data[tid] = {c: [] for c in (*numeric, "line")}
        for c in numeric:
            text = row[col[c]].strip()
            try:
                value = float(text)
            except ValueError:
                _fail(path, lineno, c, text, "not a number")
            if not math.isfinite(value):
                _fail(path, lineno, c, text, "must be a finite number")
            data[tid][c].append(value)
        data[tid]["line"].append(lineno)
    tests = []
    for tid in order:
        d = {k: np.asarray(v, dtype=float if k != "line" else int) for k, v in data[tid].items()}
        tests.append(_make_test(tid, d, path, sample_rate_Hz))
    return tests


def header_comments(path) -> list[str]:
    """The ``#`` comment lines at the top of a bench (or any CSV) file, without the ``#``, in order.

    Parameters
    ----------
    path : str or path-like
        The file.

    Returns
    -------
    list of str
        One entry per comment line before the first other line (blank comment lines give "").
    """
    out = []
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            if not line.lstrip().startswith("#"):
                break
            out.append(line.strip().lstrip("#").strip())
    return out


def _make_test(tid, d, path, sample_rate_Hz):
    lines = d["line"]
    if lines.size < MIN_SAMPLES:
        raise StudyFileError(path, f"line {lines[0]}, column {_ID!r}", tid,
                             f"test {tid!r} has {lines.size} samples; at least {MIN_SAMPLES} are needed")
    x, force = d[_X], d[_FORCE]
    v = d.get(_V)
    if _T in d:
        t = d[_T]
        steps = np.diff(t)
        if np.any(steps <= 0.0):
            k = int(np.argmax(steps <= 0.0)) + 1
            raise StudyFileError(
                path, f"line {lines[k]}, column {_T!r}", float(t[k]),
                f"time must increase strictly within test {tid!r}, but {t[k]!r} s follows "
                f"{t[k - 1]!r} s on line {lines[k - 1]}",
            )
        source = "measured"
    elif sample_rate_Hz is not None:
        t = np.arange(x.size) / float(sample_rate_Hz)
        source = "sample rate"
    else:
        try:
            t = reconstruct_time(x, v)
        except InputError as exc:
            raise StudyFileError(path, f"line {lines[0]}, column {_V!r}", tid, f"test {tid!r}: {exc}") from None
        source = "rebuilt from x and v"
    if np.ptp(x) <= 0.0:
        raise StudyFileError(path, f"line {lines[0]}, column {_X!r}", float(x[0]),
                             f"test {tid!r}: the displacement never changes")
    return BenchTest(tid, t, x, v, force, lines, source, str(path))


def bench_test(t=None, x=None, force=None, *, v=None, test_id: str = "test") -> BenchTest:
    """A :class:`BenchTest` from arrays (SI units), checked like a file.

    Parameters
    ----------
    t : array_like, optional
        Times [s], strictly increasing; rebuilt from x and v if omitted.
    x, force : array_like
        Displacement [m] and force [N].
    v : array_like, optional
        Velocity [m/s].
    test_id : str
    """
    x = np.asarray(x, dtype=float)
    force = np.asarray(force, dtype=float)
    if x.ndim != 1 or force.shape != x.shape or x.size < MIN_SAMPLES:
        raise InputError(f"x and force must be 1-D arrays of one length >= {MIN_SAMPLES}, got "
                         f"{x.shape} and {force.shape}")
    v = None if v is None else np.asarray(v, dtype=float)
    if v is not None and v.shape != x.shape:
        raise InputError(f"v must have the shape of x {x.shape}, got {v.shape}")
    for name, arr in (("x", x), ("force", force), ("v", v)):
        if arr is not None and not np.all(np.isfinite(arr)):
            raise InputError(f"{name} must be finite, got a non-finite value at index "
                             f"{int(np.argmax(~np.isfinite(arr)))}")
    if t is None:
        if v is None:
            raise InputError("need the time t or the velocity v")
        t, source = reconstruct_time(x, v), "rebuilt from x and v"
    else:
        t, source = np.asarray(t, dtype=float), "measured"
        if t.shape != x.shape or not np.all(np.diff(t) > 0):
            raise InputError("t must have the shape of x and increase strictly")
    return BenchTest(test_id, t, x, v, force, np.zeros(x.size, dtype=int), source)


def reconstruct_time(x, v) -> np.ndarray:
    """Sample times [s] of a record of displacement and velocity only (t[0] = 0).

    ``dt_k = 2 (x_{k+1} - x_k) / (v_k + v_{k+1})`` (trapezoidal rule for ``dx = v dt``); across a
    stroke reversal, where the mean velocity is below 5 % of the peak and this ratio is
    meaningless, the median step of the others is used. Exact for uniform sampling of smooth
    motion up to O(dt^2).

    Parameters
    ----------
    x : array_like
        Displacement [m].
    v : array_like
        Velocity [m/s].
    """
    x = np.asarray(x, dtype=float)
    v = np.asarray(v, dtype=float)
    if v is None or v.shape != x.shape:
        raise InputError("rebuilding time needs a velocity for every displacement sample")
    vbar = 0.5 * (v[1:] + v[:-1])
    dx = np.diff(x)
    vmax = np.max(np.abs(v))
    if vmax <= 0.0:
        raise InputError("the velocity is zero throughout: no time base can be rebuilt")
    ok = np.abs(vbar) >= _REVERSAL_FRACTION * vmax
    with np.errstate(divide="ignore", invalid="ignore"):
        dt = dx / vbar
    ok &= np.isfinite(dt) & (dt > 0.0)
    if ok.sum() < max(2, dt.size // 2):
        raise InputError("displacement and velocity do not describe a motion (dx and v disagree "
                         "in sign for most samples); give t_s or a sample rate")
    dt = np.where(ok, dt, np.median(dt[ok]))
    return np.concatenate([[0.0], np.cumsum(dt)])


# ---------------------------------------------------------------------------------------------
# Segments for the model
# ---------------------------------------------------------------------------------------------


def split_points(t: np.ndarray) -> np.ndarray:
    """Indices where a new contiguous segment starts: a time step larger than 5 median steps."""
    steps = np.diff(t)
    typical = np.median(steps)
    return np.flatnonzero(steps > _GAP_FACTOR * typical) + 1


def segments(test: BenchTest, *, max_step: float = 1e-4) -> list[Segment]:
    """Cut a test into contiguous segments and build each one's refined excitation.

    Parameters
    ----------
    test : BenchTest
    max_step : float
        Largest time step of the refined grid [s]; each sample interval is split into
        ``ceil(dt / max_step)`` equal steps (``inf``: the samples only).

    Returns
    -------
    list of Segment
        Segments of fewer than 3 samples are dropped (they cannot be interpolated).
    """
    if not (max_step > 0.0):
        raise InputError(f"`max_step > 0` must hold [s], got {max_step!r}")
    bounds = np.concatenate([[0], split_points(test.t), [test.samples]])
    out = []
    for lo, hi in zip(bounds[:-1], bounds[1:]):
        if hi - lo < 3:
            continue
        idx = np.arange(lo, hi)
        t, x = test.t[idx], test.x[idx]
        spline = CubicSpline(t, x)
        steps = np.diff(t)
        k = np.maximum(1, np.ceil(steps / max_step - 1e-9)).astype(int) if np.isfinite(max_step) \
            else np.ones(steps.size, dtype=int)
        sample_index = np.concatenate([[0], np.cumsum(k)])
        frac = np.concatenate([np.arange(kk) / kk for kk in k])
        start = np.repeat(t[:-1], k)
        t_fine = np.concatenate([start + frac * np.repeat(steps, k), [t[-1]]])
        x_fine = spline(t_fine)
        x_fine[sample_index] = x  # exactly the measured displacement at the samples
        if test.v is not None:
            v_meas = test.v[idx]
            v_fine = CubicSpline(t, v_meas)(t_fine)
            v_fine[sample_index] = v_meas
        else:
            v_fine = spline(t_fine, 1)
            v_meas = v_fine[sample_index]
        ex = sampled(t_fine, x_fine, v_fine)
        ex = Excitation(t=ex.t, x=ex.x, v=ex.v, label=f"bench test {test.test_id}")
        out.append(Segment(test.test_id, idx, ex, sample_index, v_meas))
    if not out:
        raise InputError(f"test {test.test_id!r}: no segment of 3 or more contiguous samples")
    return out

"""Post-processing of contact forces the EN 50318 way: 20 Hz low-pass, statistics over central spans.

EN 50318 assesses a simulation by the contact force low-pass filtered at 20 Hz [1 in
docs/en50318-reference.md], taken over the central spans of the modelled section, away from the
transients of the ends [1, section 6]. The statistics are the mean ``Fm``, the standard deviation ``sigma``,
the statistical maximum and minimum ``Fm +/- 3 sigma``, the actual maximum and minimum of the
filtered force, the share of time without contact, and the largest uplift at a support.

The filter here is a Butterworth low-pass of order 4 (:func:`scipy.signal.butter`, second-order
sections) run forward and backward (:func:`scipy.signal.sosfiltfilt`): zero phase, an effective
order of 8 and a gain of 1/2 (−6 dB) at the cut-off.

References
----------
.. [1] EN 50318:2002, *Railway applications – Current collection systems – Validation of
   simulation of the dynamic interaction between pantograph and overhead contact line*.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy import signal

from workbench.errors import InputError

__all__ = [
    "FILTER_METHODS",
    "lowpass_filter",
    "refiltered",
    "central_span_window",
    "contact_statistics",
    "compare_with_ranges",
    "share_in_band",
    "STATISTICS",
]

#: The statistics of :func:`contact_statistics`, with their units.
STATISTICS = {
    "mean_N": "N",
    "std_N": "N",
    "statistical_max_N": "N",
    "statistical_min_N": "N",
    "actual_max_N": "N",
    "actual_min_N": "N",
    "loss_of_contact_percent": "%",
    "max_support_uplift_mm": "mm",
}


#: Low-pass filter methods of :func:`lowpass_filter`.
FILTER_METHODS = ("zero_phase", "one_way", "ideal")


def lowpass_filter(values, sample_rate_Hz: float, cutoff_Hz: float = 20.0, order: int = 4, axis: int = 0,
                   *, method: str = "zero_phase"):
    """Low-pass filter of a uniformly sampled signal.

    Parameters
    ----------
    values : array_like
        Signal, sampled uniformly along ``axis``.
    sample_rate_Hz : float
        Sampling rate [Hz]; must exceed twice the cut-off.
    cutoff_Hz : float, optional
        Cut-off (−3 dB of one Butterworth pass; the edge of the ideal filter) [Hz], default 20 Hz
        (EN 50318).
    order : int, optional
        Butterworth order of one pass (default 4; forward-backward doubles it; unused by ``ideal``).
    axis : int, optional
        Time axis.
    method : {"zero_phase", "one_way", "ideal"}, optional
        ``zero_phase`` (default): Butterworth run forward and backward (:func:`scipy.signal.sosfiltfilt`);
        ``one_way``: the same Butterworth run forward only (:func:`scipy.signal.sosfilt`, a phase lag);
        ``ideal``: a brick-wall filter in the frequency domain (every FFT component above the cut-off
        set to zero; the record is treated as periodic, so its ends ring).

    Returns
    -------
    numpy.ndarray
        Filtered signal, same shape.
    """
    if not (0 < cutoff_Hz < 0.5 * sample_rate_Hz):
        raise InputError(f"`cutoff_Hz` must be in (0, sample_rate_Hz/2), got ({cutoff_Hz=}, {sample_rate_Hz=})")
    if int(order) != order or order < 1:
        raise InputError(f"`order` must be a positive integer, got {order!r}")
    if method not in FILTER_METHODS:
        raise InputError(f"`method` must be one of {FILTER_METHODS}, got {method!r}")
    x = np.asarray(values, dtype=float)
    if method == "ideal":
        spectrum = np.fft.rfft(x, axis=axis)
        freq = np.fft.rfftfreq(x.shape[axis], d=1.0 / sample_rate_Hz)
        keep = (freq <= cutoff_Hz).reshape([-1 if a == axis % x.ndim else 1 for a in range(x.ndim)])
        return np.fft.irfft(spectrum * keep, n=x.shape[axis], axis=axis)
    sos = signal.butter(int(order), cutoff_Hz, btype="low", fs=sample_rate_Hz, output="sos")
    if method == "one_way":
        return signal.sosfilt(sos, x, axis=axis)
    return signal.sosfiltfilt(sos, x, axis=axis)


def refiltered(result, *, cutoff_Hz: float | None = None, order: int | None = None, method: str = "zero_phase"):
    """A passage with its contact force filtered again, another way (the raw force is kept).

    Parameters
    ----------
    result : workbench.catenary.dynamics.PassageResult
        A simulated passage.
    cutoff_Hz, order : float, int, optional
        Cut-off [Hz] and Butterworth order; default the passage's own.
    method : {"zero_phase", "one_way", "ideal"}
        See :func:`lowpass_filter`.

    Returns
    -------
    workbench.catenary.dynamics.PassageResult
        A copy whose ``contact_force_filtered_N`` and ``filter`` follow the new filter.
    """
    import dataclasses

    cutoff = float(result.filter.get("cutoff_Hz", 20.0) if cutoff_Hz is None else cutoff_Hz)
    order = int(result.filter.get("order", 4) if order is None else order)
    filtered = lowpass_filter(result.contact_force_N, 1.0 / result.time_step_s, cutoff, order, axis=0, method=method)
    return dataclasses.replace(result, contact_force_filtered_N=filtered,
                               filter={"cutoff_Hz": cutoff, "order": order, "type": method})


def central_span_window(support_positions_m, central_spans: int = 2) -> tuple[float, float]:
    """Abscissae bounding the central spans of a section.

    Parameters
    ----------
    support_positions_m : array_like
        Support abscissae, anchors included [m] (``n_spans + 1`` values).
    central_spans : int
        Number of central spans (default 2, "the two central spans of the ten").

    Returns
    -------
    (float, float)
        Start and end [m]. When ``n_spans - central_spans`` is odd the window cannot be centred
        on whole spans; it is then shifted half a span towards the start.
    """
    s = np.asarray(support_positions_m, dtype=float)
    n_spans = s.size - 1
    if not (1 <= central_spans <= n_spans):
        raise InputError(f"`central_spans` must be in [1, {n_spans}], got {central_spans!r}")
    first = (n_spans - central_spans) // 2
    return float(s[first]), float(s[first + central_spans])


def share_in_band(force_N, low_N: float, high_N: float, axis: int = 0):
    """Share of samples with the force inside ``[low_N, high_N]`` [-]."""
    f = np.asarray(force_N, dtype=float)
    return np.mean((f >= low_N) & (f <= high_N), axis=axis)


def contact_statistics(result, window_m: tuple[float, float] | None = None) -> pd.DataFrame:
    """EN 50318 statistics of a passage, one row per pantograph variant.

    Parameters
    ----------
    result : workbench.catenary.dynamics.PassageResult
        A simulated passage (its filtered force is used for the force statistics, its raw force
        for the loss of contact).
    window_m : (float, float), optional
        Abscissae of the assessed section [m]; default ``result.analysis_window_m``.

    Returns
    -------
    pandas.DataFrame
        Columns ``variant``, ``speed_kmh`` and the :data:`STATISTICS`: ``mean_N``, ``std_N``,
        ``statistical_max_N`` (Fm + 3 sigma), ``statistical_min_N`` (Fm − 3 sigma),
        ``actual_max_N``, ``actual_min_N`` (of the filtered force), ``loss_of_contact_percent``
        (share of time with a zero raw force), ``max_support_uplift_mm`` (largest dynamic uplift
        of the contact wire at the supports inside the window, bounds included).
    """
    x0, x1 = result.analysis_window_m if window_m is None else window_m
    pos = result.position_m
    sel = (pos >= x0) & (pos <= x1)
    if sel.sum() < 2:
        raise InputError(f"the window [{x0}, {x1}] m holds fewer than 2 samples of the passage")
    filt = result.contact_force_filtered_N[sel]
    raw = result.contact_force_N[sel]
    mean = filt.mean(axis=0)
    std = filt.std(axis=0)
    sup = (result.support_positions_m >= x0 - 1e-9) & (result.support_positions_m <= x1 + 1e-9)
    uplift = result.support_uplift_m[:, sup, :]
    max_uplift = uplift.max(axis=(0, 1)) if uplift.size else np.full(mean.shape, np.nan)
    return pd.DataFrame(
        {
            "variant": list(result.variant_names),
            "speed_kmh": result.speed_kmh,
            "mean_N": mean,
            "std_N": std,
            "statistical_max_N": mean + 3 * std,
            "statistical_min_N": mean - 3 * std,
            "actual_max_N": filt.max(axis=0),
            "actual_min_N": filt.min(axis=0),
            "loss_of_contact_percent": 100.0 * np.mean(raw <= 0.0, axis=0),
            "max_support_uplift_mm": 1e3 * max_uplift,
        }
    )


def compare_with_ranges(statistics_row, ranges: pd.DataFrame, speed_kmh: float) -> pd.DataFrame:
    """Each statistic against its acceptance range at one speed.

    Parameters
    ----------
    statistics_row : mapping or pandas.Series
        One row of :func:`contact_statistics`.
    ranges : pandas.DataFrame
        Acceptance ranges: index = statistic name, columns ``(speed, "low"/"high")``.
    speed_kmh : float
        The run's speed; must be one of the ranges' speeds.

    Returns
    -------
    pandas.DataFrame
        Columns ``quantity``, ``unit``, ``value``, ``low``, ``high``, ``pass``, ``deviation``
        (distance outside the range, 0 inside, signed: negative below).
    """
    speeds = sorted({c[0] for c in ranges.columns})
    if float(speed_kmh) not in speeds:
        raise InputError(f"no acceptance ranges at {speed_kmh} km/h; ranges are given at {speeds}")
    rows = []
    for q in ranges.index:
        lo = float(ranges.loc[q, (float(speed_kmh), "low")])
        hi = float(ranges.loc[q, (float(speed_kmh), "high")])
        v = float(statistics_row[q])
        # loss of contact "0 %": a tolerance of half a sample is not meaningful; require exactly 0
        ok = bool(lo <= v <= hi)
        dev = 0.0 if ok else (v - hi if v > hi else v - lo)
        rows.append({"quantity": q, "unit": STATISTICS.get(q, ""), "value": v, "low": lo, "high": hi, "pass": ok,
                     "deviation": dev})
    return pd.DataFrame(rows)

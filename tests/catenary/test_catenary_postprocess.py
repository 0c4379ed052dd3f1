"""The 20 Hz low-pass and the EN 50318 statistics on synthetic signals."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from workbench.catenary import (
    central_span_window,
    compare_with_ranges,
    contact_statistics,
    lowpass_filter,
    share_in_band,
)
from workbench.catenary.dynamics import PassageResult
from workbench.errors import InputError

FS = 1000.0


def _amplitude(sig, f, t):
    """Amplitude of the f-Hz component (least squares), away from the ends."""
    A = np.stack([np.sin(2 * np.pi * f * t), np.cos(2 * np.pi * f * t)], axis=1)
    coef, *_ = np.linalg.lstsq(A, sig, rcond=None)
    return float(np.hypot(*coef))


def test_5_hz_passes_and_60_hz_is_removed():
    t = np.arange(0, 4.0, 1 / FS)
    mid = (t > 0.5) & (t < 3.5)
    s5 = np.sin(2 * np.pi * 5 * t)
    s60 = np.sin(2 * np.pi * 60 * t)
    f5 = lowpass_filter(s5, FS)
    f60 = lowpass_filter(s60, FS)
    # order 4 forward and backward: gain 1/(1 + (f/fc)^8): 0.99998 at 5 Hz, 1.5e-4 at 60 Hz
    assert _amplitude(f5[mid], 5, t[mid]) == pytest.approx(1.0, abs=1e-3)
    assert _amplitude(f60[mid], 60, t[mid]) < 1e-3
    # zero phase: the filtered 5 Hz sine is not delayed
    np.testing.assert_allclose(f5[mid], s5[mid], atol=2e-3)
    # a mixture keeps its mean and its slow part
    mix = 120 + 30 * s5 + 20 * s60
    np.testing.assert_allclose(lowpass_filter(mix, FS)[mid], (120 + 30 * s5)[mid], atol=0.1)


def test_filter_refuses_a_cutoff_above_nyquist():
    with pytest.raises(InputError, match="cutoff_Hz"):
        lowpass_filter(np.zeros(100), 30.0, 20.0)


def test_central_spans_of_ten():
    assert central_span_window(60.0 * np.arange(11), 2) == (240.0, 360.0)
    assert central_span_window(55.0 * np.arange(11), 4) == (165.0, 385.0)
    with pytest.raises(InputError):
        central_span_window(np.arange(3), 5)


def _synthetic_result(force, position, uplift):
    nt = force.size
    return PassageResult(
        time_s=np.arange(nt) / FS,
        position_m=position,
        contact_force_N=force[:, None],
        contact_force_filtered_N=force[:, None],
        pantograph_displacement_m=np.zeros((nt, 1, 2)),
        contact_wire_uplift_m=np.zeros((nt, 1)),
        support_positions_m=np.array([0.0, 50.0, 100.0]),
        support_uplift_m=uplift,
        slack_droppers=np.zeros((nt, 1), dtype=int),
        analysis_window_m=(50.0, 100.0),
        speed_kmh=180.0,
        time_step_s=1 / FS,
        element_size_m=0.25,
        contact_stiffness_N_per_m=5e4,
        variant_names=("synthetic",),
        catenary_name="synthetic",
    )


def test_statistics_of_a_known_signal():
    t = np.arange(0, 2.0, 1 / FS)
    x = 50.0 * t  # 50 m/s
    force = 100 + 20 * np.sin(2 * np.pi * 3 * t)
    force[(x > 70) & (x < 71)] = 0.0  # 1 m without contact inside the window
    uplift = np.zeros((t.size, 3, 1))
    uplift[:, 1, 0] = 0.01 * np.sin(2 * np.pi * t)
    uplift[:, 0, 0] = 0.5  # outside the window: ignored
    st = contact_statistics(_synthetic_result(force, x, uplift)).iloc[0]
    sel = (x >= 50) & (x <= 100)
    assert st["mean_N"] == pytest.approx(force[sel].mean())
    assert st["std_N"] == pytest.approx(force[sel].std())
    assert st["statistical_max_N"] == pytest.approx(st["mean_N"] + 3 * st["std_N"])
    assert st["statistical_min_N"] == pytest.approx(st["mean_N"] - 3 * st["std_N"])
    assert st["actual_min_N"] == 0.0 and st["actual_max_N"] == pytest.approx(120.0, abs=1e-3)
    assert st["loss_of_contact_percent"] == pytest.approx(100 * 1 / 50, abs=0.2)  # 1 m of 50 m, +/- a sample
    assert st["max_support_uplift_mm"] == pytest.approx(10.0, abs=1e-3)


def test_compare_with_ranges():
    ranges = pd.DataFrame(
        {(250.0, "low"): [110.0, 0.0], (250.0, "high"): [120.0, 0.0]}, index=["mean_N", "loss_of_contact_percent"]
    )
    table = compare_with_ranges({"mean_N": 125.0, "loss_of_contact_percent": 0.0}, ranges, 250)
    assert table["pass"].tolist() == [False, True]
    assert table["deviation"].tolist() == [5.0, 0.0]
    with pytest.raises(InputError, match="no acceptance ranges at 300"):
        compare_with_ranges({}, ranges, 300)


def test_share_in_band():
    assert share_in_band(np.array([0, 50, 100, 150]), 40, 120) == 0.5


def test_one_way_and_ideal_filters():
    """One-way Butterworth: gain 1/sqrt(1 + (f/fc)^8) and a phase lag; ideal: exact cut at fc."""
    t = np.arange(0, 4.0, 1 / FS)  # 4 s: 5, 19 and 21 Hz are whole periods, the FFT bins exact
    mid = (t > 0.5) & (t < 3.5)
    s5, s19, s21 = (np.sin(2 * np.pi * f * t) for f in (5, 19, 21))
    one5 = lowpass_filter(s5, FS, method="one_way")
    assert _amplitude(one5[mid], 5, t[mid]) == pytest.approx(1 / np.sqrt(1 + (5 / 20) ** 8), abs=1e-3)
    assert np.abs(one5[mid] - s5[mid]).max() > 0.05  # delayed, unlike the zero-phase pass
    ideal = lowpass_filter(np.stack([s19, s21], axis=1), FS, method="ideal")
    np.testing.assert_allclose(ideal[:, 0], s19, atol=1e-9)
    np.testing.assert_allclose(ideal[:, 1], 0.0, atol=1e-9)
    with pytest.raises(InputError, match="method"):
        lowpass_filter(s5, FS, method="fft")

"""Bench files: reading, the errors that name file, line and column, rebuilt time, segments."""

from __future__ import annotations

import numpy as np
import pytest

from workbench.errors import StudyFileError
from workbench.identification import bench_test, read_bench_csv, reconstruct_time, segments

A, F_HZ = 24.619e-3, 0.64


def _sinusoid(n=400, fs=500.0, cycles=None):
    t = np.arange(n) / fs
    w = 2 * np.pi * F_HZ
    return t, -A * np.cos(w * t), A * w * np.sin(w * t)


def _write(tmp_path, text, name="bench.csv"):
    p = tmp_path / name
    p.write_text(text)
    return p


def _good_text(n=20, with_id=True):
    t, x, _ = _sinusoid(n)
    rows = [("a," if with_id else "") + f"{ti:.17g},{xi:.17g},{100.0 * k:.17g}" for k, (ti, xi) in enumerate(zip(t, x))]
    return "# a comment\n" + ("test_id," if with_id else "") + "t_s,x_m,F_N\n" + "\n".join(rows) + "\n"


def test_reads_tests_in_file_order(tmp_path):
    t, x, _ = _sinusoid(30)
    lines = ["# synthetic", "test_id,t_s,x_m,F_N"]
    lines += [f"slow,{a:.17g},{b:.17g},1.0" for a, b in zip(t, x)]
    lines += ["# a comment between tests"]
    lines += [f"fast,{a:.17g},{b:.17g},2.0" for a, b in zip(t, x)]
    tests = read_bench_csv(_write(tmp_path, "\n".join(lines) + "\n"))
    assert [tt.test_id for tt in tests] == ["slow", "fast"]
    assert tests[0].samples == 30 and tests[1].force[0] == 2.0
    assert tests[0].lines[0] == 3 and tests[1].lines[0] == 34  # file line numbers, comments counted
    np.testing.assert_array_equal(tests[1].t, t)
    assert tests[0].time_source == "measured"


def test_without_test_id_one_test_named_after_the_file(tmp_path):
    tests = read_bench_csv(_write(tmp_path, _good_text(with_id=False), "run7.csv"))
    assert len(tests) == 1 and tests[0].test_id == "run7"


def test_missing_column_names_file_line_and_suggests(tmp_path):
    text = _good_text().replace("F_N", "F_kN")
    p = _write(tmp_path, text)
    with pytest.raises(StudyFileError) as err:
        read_bench_csv(p)
    msg = str(err.value)
    assert str(p) in msg and "line 2 (header)" in msg and "'F_N'" in msg
    assert "did you mean 'F_kN'" in msg
    assert err.value.path == str(p)


def test_neither_time_nor_velocity_is_an_error(tmp_path):
    p = _write(tmp_path, "x_m,F_N\n" + "\n".join(f"{0.001 * k},{k}" for k in range(20)) + "\n")
    with pytest.raises(StudyFileError, match=r"missing column\(s\) 't_s or v_m_s'"):
        read_bench_csv(p)


def test_non_numeric_cell_names_line_and_column(tmp_path):
    text = _good_text().splitlines()
    fields = text[5].split(",")
    fields[3] = "12.5 kN"
    text[5] = ",".join(fields)
    p = _write(tmp_path, "\n".join(text) + "\n")
    with pytest.raises(StudyFileError) as err:
        read_bench_csv(p)
    assert err.value.key_path == "line 6, column 'F_N'"
    assert err.value.value == "12.5 kN" and "not a number" in str(err.value)


def test_non_finite_cell_is_an_error(tmp_path):
    text = _good_text().splitlines()
    fields = text[4].split(",")
    fields[2] = "nan"
    text[4] = ",".join(fields)
    with pytest.raises(StudyFileError, match=r"line 5, column 'x_m'.*finite"):
        read_bench_csv(_write(tmp_path, "\n".join(text) + "\n"))


def test_non_monotone_time_names_the_row(tmp_path):
    text = _good_text().splitlines()
    a, b = text[8].split(","), text[9].split(",")
    a[1], b[1] = b[1], a[1]  # swap two times
    text[8], text[9] = ",".join(a), ",".join(b)
    p = _write(tmp_path, "\n".join(text) + "\n")
    with pytest.raises(StudyFileError) as err:
        read_bench_csv(p)
    assert err.value.key_path == "line 10, column 't_s'"
    assert "increase strictly within test 'a'" in str(err.value) and "line 9" in str(err.value)


def test_ragged_row_and_too_few_samples(tmp_path):
    text = _good_text().splitlines()
    text[6] = text[6] + ",7"
    with pytest.raises(StudyFileError, match=r"line 7.*expected 4 fields"):
        read_bench_csv(_write(tmp_path, "\n".join(text) + "\n"))
    with pytest.raises(StudyFileError, match="at least 10 are needed"):
        read_bench_csv(_write(tmp_path, _good_text(n=5), "short.csv"))


def test_missing_file_and_empty_file(tmp_path):
    with pytest.raises(StudyFileError, match="not found"):
        read_bench_csv(tmp_path / "nope.csv")
    with pytest.raises(StudyFileError, match="no header"):
        read_bench_csv(_write(tmp_path, "# only a comment\n", "empty.csv"))


def test_time_rebuilt_from_displacement_and_velocity(tmp_path):
    """Two full cycles at 500 Hz: the trapezoidal rebuild of dt = dx / v-bar is exact to O(dt^2)
    away from the reversals; over ~3 s the accumulated error stays below 2e-4 s (1/10 sample)."""
    t, x, v = _sinusoid(int(2 / F_HZ * 500))
    text = "x_m,v_m_s,F_N\n" + "\n".join(f"{a:.17g},{b:.17g},0.0" for a, b in zip(x, v)) + "\n"
    (test,) = read_bench_csv(_write(tmp_path, text))
    assert test.time_source == "rebuilt from x and v"
    assert np.max(np.abs(test.t - t)) < 2e-4
    (test,) = read_bench_csv(_write(tmp_path, text), sample_rate_Hz=500.0)
    np.testing.assert_allclose(test.t, t, rtol=0, atol=1e-12)


def test_reconstruct_time_refuses_inconsistent_motion():
    x = np.linspace(0, 0.01, 50)
    with pytest.raises(Exception, match="do not describe a motion"):
        reconstruct_time(x, -np.ones(50) * 0.1)


def test_segments_split_at_gaps_and_refine_the_grid():
    t, x, v = _sinusoid(int(1 / F_HZ * 500) + 1)
    keep = v > 0  # extension strokes only: a gap where the compression stroke was
    t2, x2 = np.concatenate([t[keep], t[keep] + 1 / F_HZ]), np.concatenate([x[keep], x[keep]])
    test = bench_test(t2, x2, np.zeros_like(x2))
    segs = segments(test, max_step=2e-4)
    assert len(segs) == 2
    seg = segs[0]
    dt = np.diff(seg.excitation.t)
    assert dt.max() <= 2e-4 + 1e-12
    np.testing.assert_array_equal(seg.excitation.x[seg.sample_index], x2[seg.data_index])
    # the spline's derivative is the velocity: compare with the analytic one (interior samples)
    w = 2 * np.pi * F_HZ
    v_true = A * w * np.sin(w * t2[seg.data_index])
    assert np.max(np.abs(seg.v - v_true)[2:-2]) < 1e-5 * A * w

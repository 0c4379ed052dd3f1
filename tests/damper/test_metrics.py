"""Loop metrics against loops built by hand, where every figure is known in closed form.

The loop: x = -a cos(w t) over one cycle (extension first), force set piecewise so that each
metric has an exact value: a-b (before the first hole) a constant 200 N, b-c a linear rise to
30 kN at the last hole, c-d a constant 30 kN, compression a constant -300 N."""

import numpy as np
import pytest

from workbench.damper import SimulationResult, metrics, reference_design
from workbench.excitation import sinusoid

A = 24.619e-3
FIRST, LAST = 4.0e-3, 11.8e-3  # the reference design's first and last inlet-hole positions [m]


@pytest.fixture(scope="module")
def loop():
    ex = sinusoid(amplitude=A, velocity_amplitude=0.1, samples_per_cycle=20000)
    design = reference_design()
    assert np.isclose(np.nanmin(design.inlet_positions), FIRST) and np.isclose(np.nanmax(design.inlet_positions), LAST)
    x, v = ex.x, ex.v
    rise = 200.0 + (30e3 - 200.0) * np.clip((x - FIRST) / (LAST - FIRST), 0.0, 1.0)
    f = np.where(v > 0, np.where(x < FIRST, 200.0, rise), -300.0)
    p = np.where(v > 0, f / 1e-3, 300.0 / 1e-4)  # any positive history: only its maxima are read
    res = SimulationResult(designs=design, excitation=ex, solver="hand", pressure=p[None], force=f[None],
                           converged=np.array([True]), newton_iterations=np.zeros((1, ex.samples)))
    return res


def test_levels_and_positions(loop):
    assert metrics.peak_extension_force(loop)[0] == pytest.approx(30e3)
    assert metrics.open_holes_force(loop)[0] == pytest.approx(200.0)
    assert metrics.peak_compression_force(loop)[0] == pytest.approx(300.0)
    assert metrics.compression_plateau(loop)[0] == pytest.approx(300.0)
    assert metrics.compression_plateau_spread(loop)[0] == pytest.approx(0.0, abs=1e-12)
    assert metrics.end_of_stroke_force(loop)[0] == pytest.approx(30e3)
    # the cushion reaches 5 % of its rise where the ramp does: x = FIRST + 0.05 (LAST - FIRST)
    onset = FIRST + 0.05 * (LAST - FIRST)
    spacing = 2 * np.pi * A / 20000
    assert metrics.cushion_onset_interpolated(loop)[0] == pytest.approx(onset, abs=1e-3 * spacing + 1e-9)
    assert 0 <= metrics.cushion_onset(loop)[0] - onset <= spacing
    assert LAST - spacing <= metrics.cushion_peak_position(loop)[0] <= LAST + spacing


def test_energy_is_the_area_of_the_loop(loop):
    """∮F dx by hand: the extension branch's area under F(x) minus the compression branch's."""
    ext = 200.0 * (FIRST + A) + 0.5 * (200.0 + 30e3) * (LAST - FIRST) + 30e3 * (A - LAST)
    cmp_ = 300.0 * 2 * A  # compression force -300 N moved back over 2a
    assert metrics.extension_energy(loop)[0] == pytest.approx(ext, rel=1e-4)
    assert metrics.energy_per_cycle(loop)[0] == pytest.approx(ext + cmp_, rel=1e-4)


def test_sections_follow_the_holes(loop):
    table = metrics.section_table(loop).set_index("section")
    assert table.loc["a-b", "force_max_N"] == pytest.approx(200.0)
    assert table.loc["b-c", "x_to_m"] < LAST <= table.loc["c-d", "x_from_m"]
    assert table.loc["c-d", "force_min_N"] == pytest.approx(30e3)
    assert table.loc["d-e-a", "force_mean_N"] == pytest.approx(300.0)
    pts = metrics.section_points(loop)
    x = loop.excitation.x
    assert x[pts["a"]] == pytest.approx(-A, abs=1e-6) and x[pts["d"]] == pytest.approx(A, abs=1e-6)
    assert x[pts["b"]] >= FIRST and x[pts["c"]] >= LAST and abs(x[pts["e"]]) < 1e-5


def test_envelope_violation_and_margin(loop):
    inside = metrics.Envelope(np.array([-A, A]), np.array([0.0, 0.0]), np.array([40e3, 40e3]))
    assert metrics.envelope_violation(loop, inside)[0] == 0.0
    assert metrics.envelope_margin(loop, inside)[0] == pytest.approx(200.0 / 40e3)
    # a ceiling of 20 kN: the RMS excess over the samples it covers, by hand on the same samples
    low = metrics.Envelope(np.array([-A, A]), np.array([-1e9, -1e9]), np.array([20e3, 20e3]))
    m = loop.excitation.branch("extension")
    excess = np.maximum(loop.force[0, m] - 20e3, 0.0)
    assert metrics.envelope_violation(loop, low)[0] == pytest.approx(np.sqrt(np.mean(excess**2)))
    assert metrics.envelope_margin(loop, low)[0] < 0

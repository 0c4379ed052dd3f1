"""An envelope is drawn to its true bounds: the axis is clipped, never the envelope (a compression
envelope of 150-700 N beside a ~500 N curve shows its 700 N top), and no legend sits on the data."""

import numpy as np

from workbench.reports.figures import EnvelopeBand, LoopCurve, fx_loop_figure


def _loop(n=400, peak=30e3, plateau=500.0):
    t = np.linspace(0, 2 * np.pi, n)
    x = 0.02 * np.sin(t)
    v = np.cos(t)
    force = np.where(v > 0, peak * np.sin(t / 2) ** 2, -plateau)
    return LoopCurve("model", x, force, v)


def _filled_extent(ax):
    """(min, max) of the y values of every filled band on ``ax``."""
    ys = np.concatenate([p.get_paths()[0].vertices[:, 1] for p in ax.collections if p.get_paths()])
    return float(ys.min()), float(ys.max())


def test_finite_envelope_bounds_are_drawn_as_they_are_and_fit_in_the_axis():
    c = _loop()
    x = np.linspace(-0.02, 0.02, 50)
    comp = EnvelopeBand("C", x, lower=np.full_like(x, -700.0), upper=np.full_like(x, -150.0), branch="compression")
    ext = EnvelopeBand("E", x, lower=np.full_like(x, 0.0), upper=np.full_like(x, 45e3), branch="extension")
    fig = fx_loop_figure([c], title="t", envelopes=[comp, ext])
    ax_loop, ax_c = fig.axes[:2]
    lo, hi = _filled_extent(ax_c)
    assert (lo, hi) == (150.0, 700.0)  # N, exactly the envelope, not clipped at 1.5 x the curve (750 N) or below
    assert ax_c.get_ylim()[1] >= 700.0 and ax_c.get_ylim()[0] == 0.0
    lo, hi = _filled_extent(ax_loop)
    assert hi == 45.0 and ax_loop.get_ylim()[1] >= 45.0  # kN: the 45 kN bound is inside the axis
    for ax in (ax_loop, ax_c):  # the legend is below the axes, outside the data
        box = ax.get_legend().get_window_extent(fig.canvas.get_renderer())
        assert box.y1 <= ax.get_window_extent(fig.canvas.get_renderer()).y0 + 1


def test_an_unbounded_side_reaches_past_the_axis_without_stretching_it():
    c = _loop()
    x = np.linspace(-0.02, 0.02, 50)
    ext = EnvelopeBand("E", x, lower=np.full_like(x, 20e3), upper=np.full_like(x, 1e12), branch="extension")
    fig = fx_loop_figure([c], title="t", envelopes=[ext], compression_detail=False)
    ax = fig.axes[0]
    lo, hi = _filled_extent(ax)
    assert lo == 20.0 and hi > ax.get_ylim()[1]  # open upwards: the band runs off the top of the axis
    assert ax.get_ylim()[1] < 40.0  # the axis follows the 30 kN curve, not the 1e12 N "no bound"

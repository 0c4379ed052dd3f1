"""Report figures rendered in worker processes: the same bytes as in the study's process, all
written before the report appears."""

import os

import pytest

from workbench.reports import writer as writer_module
from workbench.reports.writer import ReportWriter


class _DeadPool:
    """A figure pool whose every worker has died."""

    def submit(self, fn, *args):
        from concurrent.futures import Future
        from concurrent.futures.process import BrokenProcessPool

        f = Future()
        f.set_exception(BrokenProcessPool("a worker died"))
        return f


def _figure(k: int):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(3, 2))
    ax = fig.add_subplot()
    ax.plot([0, 1, 2], [0, k, 2 * k], label=f"line {k}")
    ax.set(xlabel="x [mm]", ylabel="F [kN]", title=f"figure {k}")
    ax.legend()
    return fig


@pytest.mark.skipif(not hasattr(os, "fork"), reason="figure workers need fork")
def test_figures_from_workers_equal_the_in_process_ones_and_report_waits_for_them(tmp_path, monkeypatch):
    monkeypatch.setenv("WORKBENCH_FIGURE_WORKERS", "0")
    serial = ReportWriter(tmp_path / "serial")
    for k in range(4):
        serial.figure(f"f{k}", _figure(k))
    serial.report("# serial\n")
    monkeypatch.setenv("WORKBENCH_FIGURE_WORKERS", "2")
    parallel = ReportWriter(tmp_path / "parallel")
    for k in range(4):
        parallel.figure(f"f{k}", _figure(k))
    assert len(parallel._pending) == 4  # rendering elsewhere while the study goes on
    parallel.report("# parallel\n")
    assert not parallel._pending
    for k in range(4):
        a = (tmp_path / "serial" / f"f{k}.png").read_bytes()
        b = (tmp_path / "parallel" / f"f{k}.png").read_bytes()
        assert a[:8] == b"\x89PNG\r\n\x1a\n" and a == b
    assert {p.name for p in parallel.written} >= {f"f{k}.png" for k in range(4)} | {"report.html"}
    assert not list((tmp_path / "parallel").glob(".*.tmp"))  # nothing half-written left behind


def test_a_bad_worker_count_renders_in_process(monkeypatch):
    monkeypatch.setenv("WORKBENCH_FIGURE_WORKERS", "two")
    assert writer_module.figure_workers() == 0


@pytest.mark.skipif(not hasattr(os, "fork"), reason="figure workers need fork")
def test_a_figure_whose_worker_died_is_rendered_in_process(tmp_path, monkeypatch):
    monkeypatch.setenv("WORKBENCH_FIGURE_WORKERS", "0")
    serial = ReportWriter(tmp_path / "serial")
    serial.figure("f", _figure(3))
    monkeypatch.setenv("WORKBENCH_FIGURE_WORKERS", "2")

    monkeypatch.setattr(writer_module, "_pool", lambda: _DeadPool())
    w = ReportWriter(tmp_path / "dead")
    w.figure("f", _figure(3))
    w.report("# dead pool\n")
    assert (tmp_path / "dead" / "f.png").read_bytes() == (tmp_path / "serial" / "f.png").read_bytes()


@pytest.mark.skipif(not hasattr(os, "fork"), reason="figure workers need fork")
def test_figures_built_in_workers_equal_the_in_process_ones(tmp_path, monkeypatch):
    """``plot``: the worker builds the figure as well as drawing it; the same bytes as built here,
    and the same when the worker died (rebuilt here from the builder and its arguments)."""
    monkeypatch.setenv("WORKBENCH_FIGURE_WORKERS", "0")
    serial = ReportWriter(tmp_path / "serial")
    for k in range(3):
        serial.plot(f"f{k}", _figure, k)
    assert not serial._pending
    monkeypatch.setenv("WORKBENCH_FIGURE_WORKERS", "2")
    parallel = ReportWriter(tmp_path / "parallel")
    for k in range(3):
        parallel.plot(f"f{k}", _figure, k)
    assert len(parallel._pending) == 3
    parallel.report("# parallel\n")
    for k in range(3):
        a = (tmp_path / "serial" / f"f{k}.png").read_bytes()
        assert a[:8] == b"\x89PNG\r\n\x1a\n" and a == (tmp_path / "parallel" / f"f{k}.png").read_bytes()

    monkeypatch.setattr(writer_module, "_pool", lambda: _DeadPool())
    dead = ReportWriter(tmp_path / "dead")
    dead.plot("f1", _figure, 1)
    dead.report("# dead pool\n")
    assert (tmp_path / "dead" / "f1.png").read_bytes() == (tmp_path / "serial" / "f1.png").read_bytes()


def test_plot_keeps_the_figure_object_when_collecting(tmp_path, monkeypatch):
    monkeypatch.setenv("WORKBENCH_FIGURE_WORKERS", "2")
    with writer_module.collecting() as found:
        w = ReportWriter(tmp_path)
        w.plot("f", _figure, 2)
        w.report("# collected\n")
    assert found.figures["f"].axes[0].get_title() == "figure 2"
    assert (tmp_path / "f.png").exists()


def test_plot_with_arguments_that_do_not_pickle_builds_here(tmp_path, monkeypatch):
    import threading

    monkeypatch.setenv("WORKBENCH_FIGURE_WORKERS", "2")
    w = ReportWriter(tmp_path)
    w.plot("f", lambda k, lock: _figure(k), 1, threading.Lock())  # neither a lambda nor a lock pickles
    w.report("# built here\n")
    assert (tmp_path / "f.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _laid_out_figure(k: int):
    fig = _figure(k)
    fig.subplots_adjust(left=0.25, bottom=0.25, top=0.85)
    return writer_module.laid_out(fig)


@pytest.mark.parametrize("workers", ["0", "2"])
def test_a_laid_out_figure_keeps_its_size_and_any_other_is_cropped(tmp_path, monkeypatch, workers):
    """A figure its builder laid out is written at figsize x dpi, also through a worker's pickle; an
    ordinary one is saved at its tight bounding box (here wider and taller: labels outside the axes)."""
    from PIL import Image

    monkeypatch.setenv("WORKBENCH_FIGURE_WORKERS", workers)
    w = ReportWriter(tmp_path)
    w.figure("kept", _laid_out_figure(1))
    w.plot("built", _laid_out_figure, 2)
    w.figure("cropped", _figure(3))
    w.finish()
    dpi = writer_module.figure_dpi(3)  # a 3 in figure gets the dpi that makes it a page wide
    for name in ("kept", "built"):
        assert Image.open(tmp_path / f"{name}.png").size == (3 * dpi, 2 * dpi)
    width, height = Image.open(tmp_path / "cropped.png").size
    assert width != 3 * dpi and height != 2 * dpi


def test_a_narrow_figure_is_written_wide_enough_for_the_page(tmp_path, monkeypatch):
    # a 4 in histogram at the reports' 110 dpi would be 440 px, scaled up (blurred) to the 960 px text
    # column; it is written at the dpi that makes it the page's width, a wide one at the usual dpi
    from matplotlib.figure import Figure
    from PIL import Image

    monkeypatch.setenv("WORKBENCH_FIGURE_WORKERS", "0")
    w = ReportWriter(tmp_path)
    w.figure("narrow", writer_module.laid_out(Figure(figsize=(4, 2.5))))
    w.figure("wide", writer_module.laid_out(Figure(figsize=(12, 4))))
    assert Image.open(tmp_path / "narrow.png").size[0] >= writer_module.PAGE_PX
    dpi = writer_module.SAVEFIG["dpi"]
    assert Image.open(tmp_path / "wide.png").size == (12 * dpi, 4 * dpi)

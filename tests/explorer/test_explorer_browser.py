"""The explorer in a real browser: ``workbench explore`` started as a user starts it, opened in
headless Chromium; a typed change of d0 redraws the loop with what :func:`workbench.damper.simulate`
gives for that design, a bad value shows the plausibility message, the save button writes a design
file that a characteristic study loads, and the time from a control change to the redrawn loop is
measured (printed: a speed figure, not a pass/fail threshold).

Needs Debian's ``chromium`` and ``chromium-driver`` (``.ci/run`` installs them) and selenium; the
test is skipped, saying why, where they cannot be had."""

from __future__ import annotations

import os
import queue
import signal
import socket
import statistics
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from headless import CHROMIUM, DRIVER, chromium  # tests/headless.py

import workbench
from workbench.damper import make_batch, reference_design, simulate
from workbench.excitation import sinusoid

ROOT = Path(__file__).resolve().parents[2]
START_TIMEOUT_S = 900  # a fresh install compiles the numerical kernels before the page is served
CHANGES = 12  # control changes timed

# every element in the page, through Bokeh's shadow roots; the number box under a given label
DEEP_INPUT = """
function walk(root, out) { for (const el of root.querySelectorAll('*')) { out.push(el);
  if (el.shadowRoot) walk(el.shadowRoot, out); } return out; }
for (const el of walk(document, [])) {
  if (arguments[1] === 'button' && el.tagName === 'BUTTON' && el.textContent.trim() === arguments[0]) return el;
  if (arguments[1] === 'input' && el.tagName === 'LABEL' && el.textContent.trim() === arguments[0]) {
    const inp = el.parentNode.querySelector('input'); if (inp) return inp; } }
return null;
"""
MODEL = "return Bokeh.documents.length ? Bokeh.documents[0].get_model_by_name(arguments[0]) : null;"
LOOP = """const s = Bokeh.documents[0].get_model_by_name('loop_dynamic');
return [Array.from(s.data.x_mm), Array.from(s.data.F_kN)];"""
TEXT = "return Bokeh.documents[0].get_model_by_name(arguments[0]).text;"
# the time from a change of the number box (the event the browser sends when the user presses Enter)
# to the new loop arriving, and to the frame after the one that drew it
TIMED_CHANGE = """
const done = arguments[arguments.length - 1];
const inp = arguments[0], value = arguments[1];
const src = Bokeh.documents[0].get_model_by_name('loop_dynamic');
let fired = false;
const t0 = performance.now();
src.connect(src.change, () => { if (fired) return; fired = true; const t1 = performance.now();
  requestAnimationFrame(() => requestAnimationFrame(() => done([t1 - t0, performance.now() - t0]))); });
inp.value = String(value); inp.dispatchEvent(new Event('change'));
setTimeout(() => { if (!fired) done(null); }, 20000);
"""


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _driver():
    return chromium(1300)


@pytest.fixture
def explorer(tmp_path):
    """``workbench explore`` on a free port of 127.0.0.1; yields (url, saved design path)."""
    if CHROMIUM is None or DRIVER is None:  # before starting the server: nothing to look at it with
        pytest.skip("headless Chromium is not installed (apt-get install chromium chromium-driver)")
    port = _free_port()
    save_as = tmp_path / "drawn.yaml"
    proc = subprocess.Popen([sys.executable, "-m", "workbench.cli", "explore", "--port", str(port), "--no-browser",
                             "--save-as", str(save_as)], cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env={**os.environ, "PYTHONUNBUFFERED": "1"})
    lines: queue.Queue = queue.Queue()
    threading.Thread(target=lambda: [lines.put(x) for x in proc.stdout], daemon=True).start()
    deadline, url = time.monotonic() + START_TIMEOUT_S, None
    try:
        while url is None:
            try:
                line = lines.get(timeout=max(0.1, deadline - time.monotonic()))
            except queue.Empty:
                raise AssertionError(f"the explorer did not start within {START_TIMEOUT_S} s") from None
            if "http://" in line:
                assert "ready at http://" in line, line  # said when the server answers
                url = line.split("ready at ")[1].split()[0]
        assert url == f"http://127.0.0.1:{port}/"  # bound to this machine only
        yield url, save_as
    finally:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def _wait(driver, script, *args, timeout=30.0, until=bool):
    end = time.monotonic() + timeout
    while True:
        value = driver.execute_script(script, *args)
        if until(value):
            return value
        if time.monotonic() > end:
            raise AssertionError(f"timed out waiting in the page for {script[:60]!r}: {value!r}")
        time.sleep(0.05)


def _type(driver, label: str, text: str):
    from selenium.webdriver.common.keys import Keys

    box = driver.execute_script(DEEP_INPUT, label, "input")
    assert box is not None, f"no number box labelled {label!r}"
    box.send_keys(Keys.END, *[Keys.BACKSPACE] * (len(box.get_attribute("value")) + 2), text, Keys.ENTER)
    return box


def test_explorer_in_a_browser(explorer, tmp_path):
    url, save_as = explorer
    driver = _driver()
    try:
        driver.set_script_timeout(60)
        driver.get(url)
        _wait(driver, "return window.Bokeh && " + MODEL.removeprefix("return ").rstrip(";"), "loop_dynamic",
              until=lambda m: m is not None)
        x0, f0 = _wait(driver, LOOP, until=lambda v: len(v[1]) > 0)
        ref = reference_design()
        ex = sinusoid(amplitude=24.619e-3, velocity_amplitude=0.099, cycles=1, samples_per_cycle=2000)
        last = ex.last_cycle()
        start = simulate(ref, ex).force[0, last]
        np.testing.assert_allclose(np.array(f0) * 1e3, start, rtol=0, atol=1e-6 * np.abs(start).max())

        # the user types a new d0: the loop is redrawn with what simulate gives for that design
        _type(driver, "d0 constant orifice [mm]", "0.8")
        x1, f1 = _wait(driver, LOOP, until=lambda v: v[1] != f0)
        want = simulate(make_batch(ref, {"d0": 0.8e-3}), ex).force[0, last]
        np.testing.assert_allclose(np.array(x1) * 1e-3, ex.x[last], rtol=0, atol=1e-12)
        np.testing.assert_allclose(np.array(f1) * 1e3, want, rtol=0, atol=1e-6 * np.abs(want).max())
        assert np.abs(np.array(f1) * 1e3 - start).max() > 1e3  # a visible change [N]

        # a shim of 2 mm cannot be built: the study files' message, the loop stays as it was
        _type(driver, "h1 [mm]", "2")
        msg = _wait(driver, TEXT, "message", until=lambda t: "must be thinner than 1 mm" in t)
        assert "h1" in msg and "lengths are in metres" not in msg  # the page's boxes are in mm
        _type(driver, "h1 [mm]", "0.5")
        _wait(driver, TEXT, "message", until=lambda t: t == "")

        # save: a design file that a characteristic study loads, giving the loop on the page
        driver.execute_script(DEEP_INPUT, "save design file", "button").click()
        _wait(driver, TEXT, "save_status", until=lambda t: t.startswith("saved"))
        assert save_as.is_file() and "provenance: explorer" in save_as.read_text()
        cfg = workbench.study_config(
            kind="characteristic", name="from_explorer", design={"base": str(save_as)},
            excitation={"amplitude_m": 24.619e-3, "velocity_amplitude_m_s": 0.099, "samples_per_cycle": 2000},
            sweep={"velocity_amplitudes_m_s": [0.1]}, compare_readings=False)
        study = workbench.run_study(cfg, out=tmp_path / "from_explorer")
        np.testing.assert_allclose(study.dynamic.force[0, last], want, rtol=0, atol=1e-6 * np.abs(want).max())

        # control change -> redrawn loop, timed in the page
        box = driver.execute_script(DEEP_INPUT, "d0 constant orifice [mm]", "input")
        times = []
        for k in range(CHANGES):  # each from a settled page: the previous change's sign-off shown
            before = driver.execute_script(TEXT, "signoff")
            times.append(driver.execute_async_script(TIMED_CHANGE, box, f"{0.6 + 0.01 * (k % 2 + 1):.2f}"))
            _wait(driver, TEXT, "signoff", until=lambda t, b=before: t != b)
        assert all(t is not None for t in times), "a change did not redraw the loop within 20 s"
        arrived, drawn = sorted(t[0] for t in times), sorted(t[1] for t in times)
        print(f"\nexplorer: control change -> new loop in the page: best {arrived[0]:.0f} ms, median "
              f"{statistics.median(arrived):.0f} ms; -> loop drawn: best {drawn[0]:.0f} ms, median "
              f"{statistics.median(drawn):.0f} ms, worst {drawn[-1]:.0f} ms ({CHANGES} changes; target 200 ms; "
              f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores)")
    finally:
        driver.quit()

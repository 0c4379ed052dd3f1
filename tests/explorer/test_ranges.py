"""The explorer says what it does with a value outside a control's range (clamps it to the nearest
end, and the page says so: the browser no longer clamps silently), and the command prints
"ready at http://..." once the page can be opened."""

from __future__ import annotations

import os
import queue
import signal
import socket
import subprocess
import sys
import threading
import time
import urllib.request
from pathlib import Path

import pytest
from bokeh.document import Document

from workbench.damper import reference_design
from workbench.explorer import model
from workbench.explorer.page import Explorer, prepare

ROOT = Path(__file__).resolve().parents[2]


def test_clamp_says_what_it_did():
    assert model.clamp("d0", 0.6) == (0.6, "")
    value, note = model.clamp("d0", 10.0, "d0 constant orifice [mm]")
    assert value == 5.0 and note == "d0 constant orifice [mm]: 10 is above the largest allowed value 5; set to 5"
    value, note = model.clamp("T", -80.0, "oil temperature [°C]")
    assert value == -40.0 and "below the smallest allowed value -40" in note
    assert model.clamp("amplitude", float("nan"))[1] == ""  # an empty box: the design's own message


@pytest.fixture(scope="module")
def page():
    start = prepare(reference_design(), "J6H36-02-00")
    return Explorer(Document(), start)


def test_an_out_of_range_value_is_clamped_and_the_page_says_so(page):
    # no range is left to the browser, which would clamp a typed value without a word
    assert all(getattr(w, "high", None) is None and getattr(w, "low", None) is None for w in page.numbers)
    page.d0.value = 10.0
    assert page.d0.value == 5.0
    assert "clamped: d0 constant orifice [mm]: 10 is above the largest allowed value 5; set to 5" in page.message.text
    assert page.design is not None and float(page.design.params["d0"][0]) == pytest.approx(5e-3)
    page.T.value = 250.0
    assert page.T.value == 120.0 and "oil temperature [°C]: 250 is above" in page.message.text
    page.d0.value = 0.6
    assert "clamped" not in page.message.text  # a value in range: the note is gone


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_the_command_prints_ready_at_its_url_when_the_page_answers(tmp_path):
    port = _free_port()
    proc = subprocess.Popen([sys.executable, "-m", "workbench.cli", "explore", "--port", str(port), "--no-browser",
                             "--save-as", str(tmp_path / "d.yaml")], cwd=tmp_path, stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL, text=True,
                            env={**os.environ, "PYTHONUNBUFFERED": "1",  # this checkout's workbench
                                 "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])})
    lines: queue.Queue = queue.Queue()
    threading.Thread(target=lambda: [lines.put(x) for x in proc.stdout], daemon=True).start()
    try:
        line = ""
        deadline = time.monotonic() + 600  # a cold install compiles the kernels first
        while "http://" not in line:
            line = lines.get(timeout=max(0.1, deadline - time.monotonic()))
        url = f"http://127.0.0.1:{port}/"
        assert line.strip().startswith(f"workbench explore: ready at {url}"), line
        with urllib.request.urlopen(url, timeout=30) as r:  # it answers when it says so
            assert r.status == 200
    finally:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()

"""Headless Chromium for the browser tests (the reports' pages, the explorer): one place that finds
the browser, starts it at 1,200 px and skips, saying why, where it cannot."""

from __future__ import annotations

import shutil

import pytest

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver")


def chromium(height: int = 900):
    """A selenium driver of headless Chromium, 1,200 px wide and ``height`` px high."""
    if CHROMIUM is None or DRIVER is None:
        pytest.skip("headless Chromium is not installed (apt-get install chromium chromium-driver)")
    webdriver = pytest.importorskip("selenium.webdriver", reason="selenium is not installed")
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 f"--window-size=1200,{height}"):
        opts.add_argument(flag)
    try:
        return webdriver.Chrome(service=Service(DRIVER), options=opts)
    except Exception as exc:  # a broken browser install: say so rather than fail the suite
        pytest.skip(f"headless Chromium does not start here: {exc}")

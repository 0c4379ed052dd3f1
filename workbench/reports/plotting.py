"""Matplotlib set-up for reports: headless backend, imported lazily by study runners."""

from __future__ import annotations


def pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt

"""Matplotlib set-up for reports: headless backend, imported lazily by study runners."""

from __future__ import annotations

import os


def pyplot():
    """``matplotlib.pyplot`` on the headless Agg backend, except in a Jupyter kernel (whose inline
    backend also renders off screen): forcing Agg there would stop the notebook's own figures
    from showing after the first study ran (the kernel names its backend in ``MPLBACKEND``)."""
    import matplotlib

    if "inline" not in os.environ.get("MPLBACKEND", ""):
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt

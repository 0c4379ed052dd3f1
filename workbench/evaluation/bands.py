"""F-x bands: quantiles of the loops of many designs at one excitation, in bounded memory."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from workbench.errors import InputError
from workbench.excitation import Excitation


def bin_loops(res, weights) -> dict[str, np.ndarray]:
    """Each design's force averaged in displacement bins on each branch: {branch: (n, bins)}."""
    out = {}
    ok = np.asarray(res.converged)
    for branch, (m, w, filled) in weights.items():
        # a metrics-only result stores the last cycle only: the tail of the full-length mask
        binned = res.force[:, m[m.size - res.force.shape[1]:]] @ w
        binned[:, ~filled] = np.nan
        binned[~ok] = np.nan
        out[branch] = binned
    return out


class LoopBand:
    """Quantile band of the F-x loops of many designs at one excitation, in bounded memory.

    Each design's force on each branch (extension ``v > 0``, compression ``v < 0``, last cycle) is
    averaged within ``bins`` equal bins of displacement over ``[-a, a]``; only these ``(designs,
    bins)`` averages are kept (not the ``(designs, samples)`` histories), and quantiles across the
    designs are taken per bin at the end. ``rows`` selects which designs of the batch contribute
    (e.g. the independent sample rows of a Sobol design).
    """

    def __init__(self, excitation: Excitation, bins: int = 60, rows: np.ndarray | None = None):
        if bins < 2:
            raise InputError(f"a loop band needs at least 2 bins, got {bins!r}")
        self.excitation = excitation
        self.bins = int(bins)
        self.rows = None if rows is None else np.asarray(rows, dtype=bool)
        reach = float(np.max(np.abs(excitation.x)))
        self.edges = np.linspace(-reach, reach, self.bins + 1)
        last = excitation.last_cycle()
        self._weights = {}
        for branch, sel in (("extension", excitation.v > 0), ("compression", excitation.v < 0)):
            m = last & sel  # every sample of the stroke (reversal samples included): bins stay filled
            idx = np.clip(np.searchsorted(self.edges, excitation.x[m], side="right") - 1, 0, self.bins - 1)
            w = np.zeros((int(m.sum()), self.bins))
            w[np.arange(idx.size), idx] = 1.0
            counts = w.sum(axis=0)
            w = np.divide(w, counts, out=np.zeros_like(w), where=counts > 0)
            self._weights[branch] = (m, w, counts > 0)
        self._parts: dict[str, list[np.ndarray]] = {"extension": [], "compression": []}

    @property
    def centres(self) -> np.ndarray:
        return 0.5 * (self.edges[1:] + self.edges[:-1])

    @property
    def weights(self):
        """The binning (masks and weights per branch): what a chunk needs to bin its own loops."""
        return self._weights

    def update(self, res, first: int = 0) -> None:
        """Add the designs of one simulated chunk; ``first`` is its first design's batch index."""
        self.add(bin_loops(res, self._weights), first)

    def add(self, binned: Mapping[str, np.ndarray], first: int = 0) -> None:
        """Add binned loops ``{branch: (k, bins)}`` of designs ``first .. first + k``."""
        k = next(iter(binned.values())).shape[0]
        take = slice(None) if self.rows is None else self.rows[first:first + k]
        if self.rows is not None and not take.any():
            return
        for branch in self._parts:
            self._parts[branch].append(np.asarray(binned[branch])[take])

    def binned(self, branch: str) -> np.ndarray:
        parts = self._parts[branch]
        return np.vstack(parts) if parts else np.empty((0, self.bins))

    @property
    def designs(self) -> int:
        return self.binned("extension").shape[0]

    @property
    def failed(self) -> int:
        return int(np.isnan(self.binned("extension")).all(axis=1).sum())

    def quantiles(self, qs: Sequence[float]) -> pd.DataFrame:
        """Long table: branch, x [m], and one column ``q<percent>`` [N] per quantile."""
        import warnings

        frames = []
        for branch in ("extension", "compression"):
            b = self.binned(branch)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN bins (none in a sinusoid)
                q = np.nanquantile(b, list(qs), axis=0) if len(b) else np.full((len(qs), self.bins), np.nan)
            cols = {"branch": branch, "x_m": self.centres}
            cols.update({f"q{100 * p:g}": q[k] for k, p in enumerate(qs)})
            frames.append(pd.DataFrame(cols))
        return pd.concat(frames, ignore_index=True)

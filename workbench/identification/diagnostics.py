"""Where a fit's error sits: the few samples that carry most of the squared error.

Used to explain a poor fit in words: a model that misses a transient (e.g. the quasi-static
model at the cushion onset, where the oil's compressibility makes the measured force lag) puts
most of its squared error into a small fraction of the samples, at a narrow range of
displacement.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from workbench.errors import InputError

__all__ = ["ErrorConcentration", "error_concentration", "recovery_table"]


@dataclass(frozen=True)
class ErrorConcentration:
    """The smallest set of samples that carries ``share`` of the squared error.

    Attributes
    ----------
    share : float
        Share of the total squared error the set carries [-].
    sample_fraction : float
        Fraction of the samples in the set [-].
    x_low, x_high : float
        Range of the displacement over the set [m].
    """

    share: float
    sample_fraction: float
    x_low: float
    x_high: float


def error_concentration(x, error, share: float = 0.5) -> ErrorConcentration:
    """The fewest samples whose squared errors add up to ``share`` of the total, and their x range.

    Parameters
    ----------
    x : array_like, shape (m,)
        Displacement at the samples [m].
    error : array_like, shape (m,)
        Model minus measured force at the samples [N].
    share : float
        Share of the total squared error to account for, in (0, 1].

    Returns
    -------
    ErrorConcentration
    """
    x = np.asarray(x, dtype=float)
    e2 = np.asarray(error, dtype=float) ** 2
    if x.shape != e2.shape or x.ndim != 1 or x.size == 0:
        raise InputError(f"x and error must be 1-D arrays of one non-zero length, got {x.shape} and {e2.shape}")
    if not (0.0 < share <= 1.0):
        raise InputError(f"`0 < share <= 1` must hold, got {share!r}")
    if not np.all(np.isfinite(e2)):
        raise InputError("the errors must be finite numbers")
    order = np.argsort(-e2, kind="stable")
    total = float(e2.sum())
    if total == 0.0:
        return ErrorConcentration(share, 0.0, np.nan, np.nan)
    k = int(np.searchsorted(np.cumsum(e2[order]), share * total)) + 1
    chosen = x[order[:k]]
    return ErrorConcentration(share, k / x.size, float(chosen.min()), float(chosen.max()))


def recovery_table(estimates: pd.DataFrame, truth: dict) -> pd.DataFrame:
    """Estimates against known true values (synthetic data): error and whether the interval holds it.

    Parameters
    ----------
    estimates : pandas.DataFrame
        :attr:`CalibrationResult.estimates` (columns parameter, estimate, std_error, ci_low,
        ci_high, status).
    truth : mapping name -> float
        True values (SI units) of some of the estimated parameters.

    Returns
    -------
    pandas.DataFrame
        Per parameter: true, estimate, ci_low, ci_high, error_percent [%], error_in_std_errors
        [-] (NaN if unidentified), true_inside_interval (None if unidentified), status.
    """
    e = estimates.set_index("parameter")
    rows = []
    for k, v in truth.items():
        r = e.loc[k]
        identified = r["status"] == "identified"
        inside = bool(r["ci_low"] <= v <= r["ci_high"]) if identified else None
        rows.append({"parameter": k, "true": v, "estimate": r["estimate"], "ci_low": r["ci_low"],
                     "ci_high": r["ci_high"], "error_percent": 100 * (r["estimate"] / v - 1),
                     "error_in_std_errors": (r["estimate"] - v) / r["std_error"] if identified else np.nan,
                     "true_inside_interval": inside, "status": r["status"]})
    return pd.DataFrame(rows)

"""Contact-force figures of an operating run, the EN 50318 way, plus the normal-band share.

The force is low-pass filtered at 20 Hz (zero-phase Butterworth,
:func:`workbench.catenary.postprocess.lowpass_filter`, the same filter as the FE catenary's
post-processing) and assessed over a window of the run. Figures per design: mean ``Fm``,
standard deviation ``sigma``, statistical maximum and minimum ``Fm +/- 3 sigma``, actual
maximum and minimum (filtered), loss of contact (share of time with a zero *raw* force), and the
share of time the filtered force stays inside a normal band.

The normal band: the paper's Fig. 11 shades a "normal contact zone" from its ref. [21], which is
not in hand. Default here: ``F_nominal (1 -/+ 0.3)``, around the nominal mean force (static +
aerodynamic uplift, which is the mean contact force of a steady run), the half-width matching the
TSI Energy limit ``sigma_max = 0.3 Fm`` (marked unverified in the shared reference).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from workbench.catenary.postprocess import lowpass_filter, share_in_band
from workbench.errors import InputError

DEFAULT_BAND = 0.3      # half-width of the normal band, relative to the nominal mean force
DEFAULT_CUTOFF = 20.0   # [Hz] EN 50318 low-pass


def contact_force_figures(force, sample_rate_Hz: float, window, *, nominal_N: float,
                          band: float = DEFAULT_BAND, cutoff_Hz: float = DEFAULT_CUTOFF,
                          filtered=None) -> pd.DataFrame:
    """Contact-force figures per design over a window of samples.

    Parameters
    ----------
    force : array (n_designs, n_samples) [N], raw contact force
    sample_rate_Hz : [Hz]
    window : boolean mask (n_samples,) of the assessed samples
    nominal_N : [N] nominal mean force (centre of the normal band)
    band : half-width of the normal band relative to ``nominal_N``
    cutoff_Hz : low-pass cut-off [Hz]
    filtered : the filtered force if already computed (same shape as ``force``)

    Returns
    -------
    DataFrame, one row per design: ``mean_N``, ``std_N``, ``statistical_max_N``,
    ``statistical_min_N``, ``actual_max_N``, ``actual_min_N``, ``loss_of_contact_percent``,
    ``in_band_percent``, ``band_low_N``, ``band_high_N``.
    """
    force = np.atleast_2d(np.asarray(force, dtype=float))
    window = np.asarray(window, dtype=bool)
    if window.shape != force.shape[1:]:
        raise InputError(f"window mask must have {force.shape[1]} samples, got shape {window.shape}")
    if window.sum() < 2:
        raise InputError("the assessment window holds fewer than 2 samples")
    if not 0 < band < 1:
        raise InputError(f"normal-band half-width must be in (0, 1) of the nominal force, got {band!r}")
    if filtered is None:
        filtered = lowpass_filter(force, sample_rate_Hz, cutoff_Hz, axis=1)
    f = filtered[:, window]
    mean, std = f.mean(axis=1), f.std(axis=1)
    lo, hi = nominal_N * (1.0 - band), nominal_N * (1.0 + band)
    return pd.DataFrame({
        "mean_N": mean, "std_N": std, "statistical_max_N": mean + 3 * std, "statistical_min_N": mean - 3 * std,
        "actual_max_N": f.max(axis=1), "actual_min_N": f.min(axis=1),
        "loss_of_contact_percent": 100.0 * np.mean(force[:, window] <= 0.0, axis=1),
        "in_band_percent": 100.0 * share_in_band(f, lo, hi, axis=1),
        "band_low_N": lo, "band_high_N": hi,
    })

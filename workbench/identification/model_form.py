"""Does the model fit? Residual checks, intervals that survive correlated residuals.

A calibration's Jacobian interval (``s^2 (J^T J)^-1``) assumes the residuals are independent noise.
When the model form is not the truth, part of each residual is a smooth, systematic model error
that repeats along the loop: the residuals are correlated in time and the interval is optimistic.
This module tells the two apart and gives intervals that do not assume independence:

- :func:`residual_diagnostics`, per test: the residual RMS against the noise the record shows
  (:func:`workbench.identification.convex.noise_level`, from second differences, which does not
  depend on the model); the lag-1 autocorrelation ``r1`` and Durbin-Watson ``DW ~ 2 (1 - r1)``
  (one-sided: ``r1 sqrt(n)`` is standard normal for independent residuals); the Wald-Wolfowitz
  runs test on the residual signs (too few runs = clustered signs); and a **loop-bin test**: the
  mean residual in each 1/20 of the stroke, per Fig. 8 section (extension a-b, b-c, c-d by the
  inlet holes; compression d-e-a), ``sum n_b m_b^2 / s^2 ~ chi^2(bins)`` for independent
  residuals. The loop-bin means also say *where* the systematic part lives (the section with
  the largest share of ``n_b m_b^2 - s^2``) and how large it is (``structured_rms_N``). A test
  is *structured* if any of the three p-values is below ``alpha / (3 n_tests)`` (Bonferroni:
  the family-wise false-alarm rate on independent residuals is at most ``alpha``);
- :func:`hac_covariance`: the Newey-West sandwich ``(J^T J)^-1 S (J^T J)^-1`` with
  ``S = sum_k [G0 + sum_l w_l (Gl + Gl^T)]`` over the tests k, Bartlett weights
  ``w_l = 1 - l/(L+1)`` and the usual lag ``L = floor(4 (n_k/100)^(2/9))`` (Newey & West 1994),
  with the small-sample factor ``n/(n-p)``;
- :func:`refit_bootstrap`: residual bootstrap refits, the residuals of each test resampled in
  circular moving blocks of a stated length (one sample: independent resampling), so that a
  block keeps the correlation of the residuals within it.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy import stats

__all__ = ["LOOP_BINS", "hac_covariance", "hac_lags", "loop_sections", "refit_bootstrap",
           "residual_diagnostics", "SECTIONS"]

#: Bins per stroke of the loop-bin test (per direction, over the test's displacement range).
LOOP_BINS = 20
#: The paper's Fig. 8 sections, in loop order.
SECTIONS = ("a-b", "b-c", "c-d", "d-e-a")


def loop_sections(x, v, first_hole: float, last_hole: float) -> np.ndarray:
    """Fig. 8 section of each sample: extension a-b before the first inlet hole, b-c while the
    holes are being covered, c-d past the last one; compression (v < 0) d-e-a."""
    x, v = np.asarray(x, dtype=float), np.asarray(v, dtype=float)
    ext = np.where(x < first_hole, "a-b", np.where(x < last_hole, "b-c", "c-d"))
    return np.where(v < 0, "d-e-a", ext)


def _lag1(e: np.ndarray) -> float:
    d = e - e.mean()
    den = float(d @ d)
    return float(d[1:] @ d[:-1]) / den if den > 0 else 0.0


def _runs_p(e: np.ndarray) -> tuple[int, float]:
    """Number of sign runs and the one-sided p-value of so few runs (Wald-Wolfowitz)."""
    s = e > 0
    n1, n2 = int(s.sum()), int((~s).sum())
    n = n1 + n2
    runs = 1 + int(np.count_nonzero(s[1:] != s[:-1]))
    if n1 == 0 or n2 == 0:
        return runs, 0.0 if n > 10 else 1.0
    mu = 2.0 * n1 * n2 / n + 1.0
    var = (mu - 1.0) * (mu - 2.0) / (n - 1.0)
    return runs, float(stats.norm.cdf((runs - mu) / np.sqrt(var))) if var > 0 else 1.0


def _loop_bins(x, e, section) -> pd.DataFrame:
    edges = np.linspace(x.min(), x.max(), LOOP_BINS + 1)
    k = np.clip(np.digitize(x, edges) - 1, 0, LOOP_BINS - 1)
    g = pd.DataFrame({"section": section, "bin": k, "e": e}).groupby(["section", "bin"])["e"]
    return pd.DataFrame({"n": g.size(), "mean": g.mean()}).reset_index()


def residual_diagnostics(fitted: pd.DataFrame, noise: dict, first_hole: float, last_hole: float,
                         alpha: float = 0.01) -> pd.DataFrame:
    """Per test: is the residual noise, or a model error that repeats along the loop?

    Parameters
    ----------
    fitted : pandas.DataFrame
        :attr:`CalibrationResult.fitted` (test_id, x_m, v_m_s, residual_N, in time order per test).
    noise : mapping test_id -> float
        Noise standard deviation of each record [N] (e.g. ``noise_level`` of its force).
    first_hole, last_hole : float
        Positions of the first and last inlet holes [m] (the Fig. 8 section bounds).
    alpha : float
        Family-wise false-alarm rate of the ``structured`` flag on independent residuals.

    Returns
    -------
    pandas.DataFrame
        test_id, samples, rms_N, noise_N, rms_over_noise, lag1_autocorrelation, durbin_watson,
        p_lag1, runs, p_runs, loop_bin_chi2, loop_bins, p_loop_bins, structured_rms_N,
        structured_over_noise, section (where the systematic part lives), section_share,
        structured (bool).
    """
    ids = list(dict.fromkeys(fitted["test_id"]))
    level = alpha / (3 * max(len(ids), 1))
    rows = []
    for tid in ids:
        g = fitted[fitted["test_id"] == tid]
        e = g["residual_N"].to_numpy()
        x = g["x_m"].to_numpy()
        n = e.size
        s2 = float(np.mean(e**2))
        r1 = _lag1(e)
        runs, p_runs = _runs_p(e)
        bins = _loop_bins(x, e, loop_sections(x, g["v_m_s"].to_numpy(), first_hole, last_hole))
        chi2 = float(np.sum(bins["n"] * bins["mean"] ** 2) / s2) if s2 > 0 else 0.0
        excess = (bins["n"] * bins["mean"] ** 2 - s2).clip(lower=0.0)
        by_section = excess.groupby(bins["section"]).sum()
        total = float(by_section.sum())
        structured_rms = float(np.sqrt(max(chi2 - len(bins), 0.0) * s2 / n))
        p_bins = float(stats.chi2.sf(chi2, len(bins)))
        p_lag1 = float(stats.norm.sf(r1 * np.sqrt(n)))
        sigma = float(noise[tid])
        rows.append({
            "test_id": tid, "samples": n, "rms_N": np.sqrt(s2), "noise_N": sigma,
            "rms_over_noise": np.sqrt(s2) / sigma if sigma > 0 else np.inf,
            "lag1_autocorrelation": r1, "durbin_watson": float(np.sum(np.diff(e) ** 2) / (n * s2)) if s2 > 0 else 2.0,
            "p_lag1": p_lag1, "runs": runs, "p_runs": p_runs, "loop_bin_chi2": chi2, "loop_bins": len(bins),
            "p_loop_bins": p_bins, "structured_rms_N": structured_rms,
            "structured_over_noise": structured_rms / sigma if sigma > 0 else np.inf,
            "section": str(by_section.idxmax()) if total > 0 else "",
            "section_share": float(by_section.max() / total) if total > 0 else np.nan,
            "structured": bool(min(p_lag1, p_runs, p_bins) < level),
        })
    return pd.DataFrame(rows)


def hac_lags(n: int) -> int:
    """Newey-West lag for ``n`` samples, ``floor(4 (n/100)^(2/9))``."""
    return int(np.floor(4.0 * (n / 100.0) ** (2.0 / 9.0)))


def hac_covariance(J: np.ndarray, r: np.ndarray, groups: np.ndarray) -> np.ndarray:
    """Newey-West (HAC) covariance of least-squares estimates, lags within each group only.

    Parameters
    ----------
    J : ndarray, shape (N, p)
        Jacobian of the weighted residuals with respect to the parameters.
    r : ndarray, shape (N,)
        Weighted residuals at the optimum, in time order within each group.
    groups : ndarray of int, shape (N,)
        Test of each sample (no lag term crosses tests: they are separate records).

    Returns
    -------
    ndarray, shape (p, p)
    """
    n, p = J.shape
    norms = np.linalg.norm(J, axis=0)
    Jn = J / np.where(norms > 0, norms, 1.0)
    a = np.linalg.pinv(Jn.T @ Jn)  # the free parameters are not collinear (held before): pinv = inv
    s = np.zeros((p, p))
    for k in np.unique(groups):
        g = Jn[groups == k] * r[groups == k][:, None]
        s += g.T @ g
        lags = hac_lags(g.shape[0])
        for lag in range(1, lags + 1):
            gl = g[lag:].T @ g[:-lag]
            s += (1.0 - lag / (lags + 1.0)) * (gl + gl.T)
    cov = a @ s @ a * n / max(n - p, 1)
    return cov / np.outer(norms, norms)


def refit_bootstrap(fitter, free, problem, n_boot: int, seed, max_nfev, block_samples) -> np.ndarray:
    """Residual bootstrap refits from the estimate: each test's residuals resampled in circular
    moving blocks of ``block_samples[k]`` samples (1: independently). Returns (n_boot, p) SI."""
    rng = np.random.default_rng(seed)
    F_hat = fitter.simulate([], np.zeros((1, 0)))[0][0]
    resid = problem.measured - F_hat
    measured = problem.measured
    values = dict(fitter.values)
    out = np.empty((n_boot, len(free)))
    groups = [np.flatnonzero(problem.test_index == k) for k in range(len(problem.tests))]
    try:
        for b in range(n_boot):
            fake = F_hat.copy()
            for g, block in zip(groups, block_samples):
                if block <= 1:
                    fake[g] += rng.choice(resid[g], size=g.size, replace=True)
                    continue
                starts = rng.integers(0, g.size, size=-(-g.size // block))
                idx = ((starts[:, None] + np.arange(block)[None, :]) % g.size).ravel()[:g.size]
                fake[g] += resid[g][idx]
            problem.measured = fake
            fitter.values = dict(values)
            fitter.reset_cache()
            fitter.fit(free, max_nfev)
            out[b] = [fitter.values[n] for n in free]
    finally:
        problem.measured = measured
        fitter.values = values
        fitter.reset_cache()
    return out

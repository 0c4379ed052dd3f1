"""Sensitivity and uncertainty methods: Sobol' and Morris through SALib, and the statistics of
the propagated samples.

The study runner (:mod:`workbench.studies.sensitivity`) only orchestrates: it builds a model
function ``X (DataFrame of parameter values) -> Y (DataFrame of outputs)`` and hands it to
:func:`run_sobol` or :func:`run_morris` here, which sample the unit hypercube, map it through
the parameter distributions (:mod:`workbench.sensitivity.distributions`), evaluate and analyse.
The Ishigami test runs through these same functions.
"""

from __future__ import annotations

import dataclasses
import math
import os
import time
import warnings
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pandas as pd

from workbench.errors import InputError
from workbench.sensitivity.distributions import Distribution, map_unit_samples

DEFAULT_SEED = 12345

class SensitivityWarning(UserWarning):
    """Odd but valid results: wide intervals, negative indices, dropped samples."""

# =============================================================================================
# SALib seams
# =============================================================================================
def salib_problem(names: Sequence[str]) -> dict:
    """The SALib problem: every variable on the unit interval (distributions map it afterwards)."""
    return {"num_vars": len(names), "names": list(names), "bounds": [[0.0, 1.0]] * len(names)}


def sobol_block_size(d: int, second_order: bool) -> int:
    """Rows per base sample in Saltelli's design: ``A, AB_1..AB_d, [BA_1..BA_d], B``."""
    return 2 * d + 2 if second_order else d + 2


def sobol_row_kind(n_rows: int, d: int, second_order: bool) -> np.ndarray:
    """Per row of a SALib Sobol design: 'A', 'AB', 'BA' or 'B' (the layout of sample.sobol)."""
    block = sobol_block_size(d, second_order)
    if n_rows % block:
        raise InputError(f"{n_rows} rows is not a whole number of Sobol blocks of {block}")
    one = ["A"] + ["AB"] * d + (["BA"] * d if second_order else []) + ["B"]
    return np.tile(np.array(one), n_rows // block)


@dataclasses.dataclass
class SobolResult:
    """Everything :func:`run_sobol` produced. Tables are long-form DataFrames."""

    names: list[str]
    N: int
    second_order: bool
    seed: int
    analysis_seed: int
    unit_samples: np.ndarray
    samples: pd.DataFrame
    outputs: pd.DataFrame
    indices: pd.DataFrame
    second: pd.DataFrame | None
    convergence: pd.DataFrame | None
    dropped: pd.DataFrame
    warnings: list[str]
    elapsed_evaluation_s: float

    @property
    def row_kind(self) -> np.ndarray:
        return sobol_row_kind(len(self.samples), len(self.names), self.second_order)

    def independent_rows(self) -> np.ndarray:
        """Mask of the ``A`` and ``B`` rows: ``2N`` draws from the joint input distribution."""
        k = self.row_kind
        return (k == "A") | (k == "B")


def _is_constant(y: np.ndarray) -> bool:
    return float(np.ptp(y)) <= 1e-12 * max(1.0, float(np.max(np.abs(y))))


def _sobol_indices(y: np.ndarray, names, second_order, num_resamples, conf_level, seed):
    """One SALib analysis of complete blocks ``y``; returns (S dict, note)."""
    from SALib.analyze import sobol as sobol_analyze

    d = len(names)
    if _is_constant(y):
        zeros = np.zeros(d)
        out = {"S1": zeros, "S1_conf": zeros, "ST": zeros, "ST_conf": zeros}
        if second_order:
            out["S2"] = np.where(np.triu(np.ones((d, d)), 1) > 0, 0.0, np.nan)
            out["S2_conf"] = out["S2"].copy()
        return out, "constant over the samples: every index is zero"
    # numpy's floating-point state, not the warnings filters: errstate is per thread (outputs run on
    # threads, analyze_sobol), a warnings filter is one for the whole process
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        S = sobol_analyze.analyze(salib_problem(names), y, calc_second_order=second_order,
                                  num_resamples=num_resamples, conf_level=conf_level, seed=seed)
    return {k: np.asarray(S[k], dtype=float) for k in S if k in ("S1", "S1_conf", "ST", "ST_conf", "S2", "S2_conf")}, ""


def negative_beyond_interval(S: dict, names: Sequence[str], wide_interval: float) -> list[str]:
    """Parameters with an index below zero by more than its bootstrap half-width plus a tenth of
    the precision the study asks for (``wide_interval``): estimator noise that could change a
    conclusion. An index of -0.002 +- 0.0018 in a study meant to give +-0.2 could not."""
    slack = 0.1 * wide_interval
    return [n for j, n in enumerate(names)
            if S["S1"][j] + S["S1_conf"][j] < -slack or S["ST"][j] + S["ST_conf"][j] < -slack]


def _analyze_output(col, y, names, second_order, num_resamples, conf_level, seed, convergence, wide_interval):
    """One output's indices, S2 pairs, convergence rows, dropped count and notes (``y``: (N, block))."""
    d = len(names)
    N, block = y.shape
    rows, rows2, conv, notes = [], [], [], []
    complete = np.isfinite(y).all(axis=1)
    n_ok = int(complete.sum())
    dropped = {"output": col, "base_samples": N, "dropped": N - n_ok, "used": n_ok}
    if N - n_ok:
        notes.append(f"{col}: {N - n_ok} of {N} base samples had a missing value (solver not converged or "
                     "metric undefined) and were dropped from its Sobol analysis")
    if n_ok < 8:
        notes.append(f"{col}: only {n_ok} complete base samples; no indices computed")
        return rows, rows2, conv, dropped, notes
    S, note = _sobol_indices(y[complete].ravel(), names, second_order, num_resamples, conf_level, seed)
    if note:
        notes.append(f"{col}: {note}")
    order = np.argsort(-S["ST"], kind="stable")
    rank = np.empty(d, int)
    rank[order] = np.arange(1, d + 1)
    for j, name in enumerate(names):
        rows.append({"output": col, "parameter": name, "S1": S["S1"][j], "S1_conf": S["S1_conf"][j],
                     "ST": S["ST"][j], "ST_conf": S["ST_conf"][j], "rank": int(rank[j])})
    if second_order:
        for j in range(d):
            for k in range(j + 1, d):
                rows2.append({"output": col, "parameter_1": names[j], "parameter_2": names[k],
                              "S2": S["S2"][j, k], "S2_conf": S["S2_conf"][j, k]})
    # warnings on the final estimate
    wide = max(float(np.max(S["S1_conf"])), float(np.max(S["ST_conf"])))
    if wide > wide_interval:
        notes.append(f"{col}: confidence intervals still wide (largest half-width {wide:.3f} > "
                     f"{wide_interval:g}); increase N")
    neg = negative_beyond_interval(S, names, wide_interval)
    if neg:
        notes.append(f"{col}: indices negative beyond their interval for {', '.join(neg)} (estimator noise); "
                     "increase N")
    if convergence:
        ks = [2 ** j for j in range(max(3, int(math.log2(N)) - 6), int(math.log2(N)) + 1) if 2 ** j <= N]
        if N not in ks:
            ks.append(N)
        for nk in ks:
            sub = complete[:nk]
            if sub.sum() < 8:
                continue
            if nk == N:
                Sk = S  # the full analysis (same estimators, same bootstrap draws)
            else:
                yk = y[:nk][sub]
                if second_order:  # keep A, AB_j, B: a first-order design (S2 is not tracked)
                    yk = yk[:, list(range(d + 1)) + [block - 1]]
                Sk, _ = _sobol_indices(yk.ravel(), names, second_order=False,
                                       num_resamples=num_resamples, conf_level=conf_level, seed=seed)
            for j, name in enumerate(names):
                conv.append({"output": col, "N": nk, "used": int(sub.sum()), "parameter": name,
                             "S1": Sk["S1"][j], "S1_conf": Sk["S1_conf"][j], "ST": Sk["ST"][j],
                             "ST_conf": Sk["ST_conf"][j]})
    return rows, rows2, conv, dropped, notes


def analyze_sobol(outputs: pd.DataFrame, names: Sequence[str], *, second_order: bool = False,
                  num_resamples: int = 100, conf_level: float = 0.95, seed: int = DEFAULT_SEED + 1,
                  convergence: bool = True, wide_interval: float = 0.1):
    """Sobol indices of each output column from a Saltelli design's outputs (rows in SALib order).

    Blocks with a missing (non-finite) value of an output are dropped for that output, with a
    warning. Returns ``(indices, second, convergence, dropped, warnings)``: long tables of S1/ST
    (+conf, rank), S2 pairs (or None), indices on the nested first ``2^k`` base samples (or
    None), and per output the number of blocks dropped.
    """
    if seed is None or seed <= 0:
        raise InputError(f"analysis seed must be a positive integer (SALib treats 0 as 'no seed'), got {seed!r}")
    names = list(names)
    d = len(names)
    block = sobol_block_size(d, second_order)
    n_rows = len(outputs)
    if n_rows % block:
        raise InputError(f"{n_rows} output rows is not a whole number of Sobol blocks of {block} "
                         f"(d={d}, second_order={second_order})")
    N = n_rows // block
    columns = list(outputs.columns)

    def one(col):
        return _analyze_output(col, outputs[col].to_numpy(dtype=float).reshape(N, block), names, second_order,
                               num_resamples, conf_level, seed, convergence, wide_interval)

    # outputs on threads: SALib's bootstrap is numpy on (N, resamples) arrays, which drops the GIL
    # (measured 1.3-1.5x on 2 cores for 8 outputs); each output's draws are seeded, so the same indices
    with ThreadPoolExecutor(max_workers=min(len(columns), os.cpu_count() or 1) or 1) as pool:
        parts = list(pool.map(one, columns))
    rows = [r for part in parts for r in part[0]]
    rows2 = [r for part in parts for r in part[1]]
    conv = [r for part in parts for r in part[2]]
    dropped = [part[3] for part in parts]
    notes = [n for part in parts for n in part[4]]
    indices = pd.DataFrame(rows, columns=["output", "parameter", "S1", "S1_conf", "ST", "ST_conf", "rank"])
    second = pd.DataFrame(rows2, columns=["output", "parameter_1", "parameter_2", "S2", "S2_conf"]) \
        if second_order else None
    conv_df = pd.DataFrame(conv, columns=["output", "N", "used", "parameter", "S1", "S1_conf", "ST", "ST_conf"]) \
        if convergence else None
    return indices, second, conv_df, pd.DataFrame(dropped), notes


ModelFn = Callable[[pd.DataFrame], pd.DataFrame]


def sobol_samples(names: Sequence[str], distributions: Sequence[Distribution], N: int, *,
                  second_order: bool = False, seed: int = DEFAULT_SEED) -> tuple[np.ndarray, pd.DataFrame]:
    """Saltelli's design on the unit hypercube (``SALib.sample.sobol``, scrambled, seeded) and the
    same rows mapped through each distribution's inverse CDF: ``(unit (rows, d), DataFrame)``."""
    from SALib.sample import sobol as sobol_sample

    if N < 1 or N & (N - 1):
        raise InputError(f"N must be a power of two, got {N!r}")
    if seed is None or seed <= 0:
        raise InputError(f"seed must be a positive integer (SALib treats 0 as 'no seed'), got {seed!r}")
    u = sobol_sample.sample(salib_problem(names), N, calc_second_order=second_order, scramble=True, seed=seed)
    values = map_unit_samples(u, distributions)
    return u, pd.DataFrame(values, columns=list(names))


def run_sobol(names: Sequence[str], distributions: Sequence[Distribution], model_fn: ModelFn, *, N: int,
              second_order: bool = False, seed: int = DEFAULT_SEED, analysis_seed: int | None = None,
              num_resamples: int = 100, conf_level: float = 0.95, convergence: bool = True,
              wide_interval: float = 0.1) -> SobolResult:
    """Sample, evaluate ``model_fn`` once on all rows, analyse: the Sobol pipeline.

    ``model_fn(samples)`` receives a DataFrame (rows x parameter names, values in SI after the
    inverse CDFs) and returns a DataFrame of outputs with the same rows (NaN allowed).
    """
    names = list(names)
    if len(names) != len(distributions):
        raise InputError(f"{len(names)} names but {len(distributions)} distributions")
    analysis_seed = analysis_seed if analysis_seed is not None else seed + 1
    u, X = sobol_samples(names, distributions, N, second_order=second_order, seed=seed)
    t0 = time.perf_counter()
    Y = model_fn(X)
    elapsed = time.perf_counter() - t0
    if not isinstance(Y, pd.DataFrame):
        Y = pd.DataFrame(np.asarray(Y, dtype=float).reshape(len(X), -1))
    if len(Y) != len(X):
        raise InputError(f"model_fn returned {len(Y)} rows for {len(X)} samples")
    Y = Y.reset_index(drop=True)
    indices, second, conv, dropped, notes = analyze_sobol(
        Y, names, second_order=second_order, num_resamples=num_resamples, conf_level=conf_level,
        seed=analysis_seed, convergence=convergence, wide_interval=wide_interval)
    for n in notes:
        warnings.warn(n, SensitivityWarning, stacklevel=2)
    return SobolResult(names, N, second_order, seed, analysis_seed, u, X, Y, indices, second, conv, dropped,
                       notes, elapsed)


@dataclasses.dataclass
class MorrisResult:
    names: list[str]
    trajectories: int
    levels: int
    seed: int
    analysis_seed: int
    unit_samples: np.ndarray
    samples: pd.DataFrame
    outputs: pd.DataFrame
    indices: pd.DataFrame
    dropped: pd.DataFrame
    warnings: list[str]
    elapsed_evaluation_s: float


#: Probability range a Morris grid spans for a distribution with unbounded support (normal):
#: its levels 0 and 1 map to the 0.5 % and 99.5 % quantiles (+-2.58 sigma), not to +-inf.
MORRIS_UNBOUNDED_RANGE = (0.005, 0.995)


def morris_levels_to_unit(u: np.ndarray, distributions: Sequence[Distribution]) -> np.ndarray:
    """Morris grid levels (columns of ``u`` in [0, 1]) -> probabilities for the inverse CDFs.

    Bounded distributions use the grid as it is (the classic Morris design over the whole range);
    unbounded ones (normal) are screened between the quantiles :data:`MORRIS_UNBOUNDED_RANGE`.
    """
    from workbench.sensitivity.distributions import Normal

    u = np.array(u, dtype=float)
    lo, hi = MORRIS_UNBOUNDED_RANGE
    for j, d in enumerate(distributions):
        if isinstance(d, Normal):
            u[:, j] = lo + (hi - lo) * u[:, j]
    return u


def run_morris(names: Sequence[str], distributions: Sequence[Distribution], model_fn: ModelFn, *,
               trajectories: int = 20, levels: int = 4, seed: int = DEFAULT_SEED, analysis_seed: int | None = None,
               num_resamples: int = 100, conf_level: float = 0.95) -> MorrisResult:
    """Morris screening: ``trajectories`` x (d + 1) evaluations; mu*, mu, sigma per output."""
    from SALib.analyze import morris as morris_analyze
    from SALib.sample import morris as morris_sample

    names = list(names)
    if seed is None or seed <= 0:
        raise InputError(f"seed must be a positive integer (SALib treats 0 as 'no seed'), got {seed!r}")
    analysis_seed = analysis_seed if analysis_seed is not None else seed + 1
    d = len(names)
    problem = salib_problem(names)
    u = morris_sample.sample(problem, trajectories, num_levels=levels, seed=seed)
    X = pd.DataFrame(map_unit_samples(morris_levels_to_unit(u, distributions), distributions), columns=names)
    t0 = time.perf_counter()
    Y = model_fn(X).reset_index(drop=True)
    elapsed = time.perf_counter() - t0
    rows, dropped, notes = [], [], []
    for col in Y.columns:
        y = Y[col].to_numpy(dtype=float).reshape(trajectories, d + 1)
        ok = np.isfinite(y).all(axis=1)
        dropped.append({"output": col, "trajectories": trajectories, "dropped": int((~ok).sum()),
                        "used": int(ok.sum())})
        if (~ok).any():
            notes.append(f"{col}: {int((~ok).sum())} of {trajectories} trajectories had a missing value and were "
                         "dropped from its Morris analysis")
        if ok.sum() < 2:
            notes.append(f"{col}: fewer than 2 complete trajectories; no Morris measures")
            continue
        uu = u.reshape(trajectories, d + 1, d)[ok].reshape(-1, d)
        yy = y[ok].ravel()
        std = float(np.std(yy))
        if _is_constant(yy):
            S = {"mu": np.zeros(d), "mu_star": np.zeros(d), "sigma": np.zeros(d), "mu_star_conf": np.zeros(d)}
            notes.append(f"{col}: constant over the samples")
        else:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                S = morris_analyze.analyze(problem, uu, yy, num_resamples=num_resamples, conf_level=conf_level,
                                           num_levels=levels, seed=analysis_seed)
        mu_star = np.asarray(S["mu_star"], dtype=float)
        order = np.argsort(-mu_star, kind="stable")
        rank = np.empty(d, int)
        rank[order] = np.arange(1, d + 1)
        for j, name in enumerate(names):
            rows.append({"output": col, "parameter": name, "mu_star": mu_star[j],
                         "mu_star_conf": float(S["mu_star_conf"][j]), "mu": float(S["mu"][j]),
                         "sigma": float(S["sigma"][j]),
                         "mu_star_over_std": mu_star[j] / std if std > 0 else 0.0, "rank": int(rank[j])})
    for n in notes:
        warnings.warn(n, SensitivityWarning, stacklevel=2)
    cols = ["output", "parameter", "mu_star", "mu_star_conf", "mu", "sigma", "mu_star_over_std", "rank"]
    return MorrisResult(names, trajectories, levels, seed, analysis_seed, u, X, Y, pd.DataFrame(rows, columns=cols),
                        pd.DataFrame(dropped), notes, elapsed)


# =============================================================================================
# Uncertainty statistics
# =============================================================================================
def wilson_interval(k: int, n: int, conf_level: float = 0.95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion ``k/n`` (scipy's ``binomtest(...).proportion_ci``;
    exactly 0 / 1 at k = 0 / n); NaN for n = 0."""
    from scipy import stats

    if n == 0:
        return (math.nan, math.nan)
    ci = stats.binomtest(int(k), int(n)).proportion_ci(confidence_level=conf_level, method="wilson")
    return float(ci.low), float(ci.high)


def display_unit(unit: str, output: str = "") -> tuple[str, float]:
    """(display unit, factor from SI) of an output's SI ``unit``: the reports' one display policy
    (:func:`workbench.reports.display.display_quantity`: mm, MPa, and a force in kN or N by what it
    is, ``output`` being ``metric@excitation``), so a quantity reads the same in every report."""
    from workbench.reports.display import display_quantity

    q = None if unit == "1" else display_quantity(unit, output)
    return (unit, 1.0) if q is None else (q.unit, q.factor)


def parameter_display(unit: str, name: str) -> tuple[str, float]:
    if name == "eps0":
        return "%", 1e2
    return display_unit(unit)


def uncertainty_summary(values: pd.DataFrame, units: dict[str, str], nominal: dict[str, float],
                        quantiles: Sequence[float]) -> pd.DataFrame:
    """Per output (display units): valid/missing counts, nominal, mean, std, quantiles, min, max."""
    rows = []
    for col in values.columns:
        y = values[col].to_numpy(dtype=float)
        ok = np.isfinite(y)
        unit, f = display_unit(units[col], col)
        yv = y[ok] * f
        row = {"output": col, "unit": unit, "valid": int(ok.sum()), "missing": int((~ok).sum()),
               "nominal": nominal.get(col, math.nan) * f}
        if ok.any():
            row.update({"mean": float(yv.mean()), "std": float(yv.std(ddof=1)) if yv.size > 1 else math.nan})
            row["cov"] = row["std"] / abs(row["mean"]) if row["mean"] else math.nan
            for p, q in zip(quantiles, np.quantile(yv, quantiles)):
                row[f"q{100 * p:g}"] = float(q)
            row.update({"min": float(yv.min()), "max": float(yv.max())})
        rows.append(row)
    return pd.DataFrame(rows)


def exceedance_counts(values: pd.DataFrame, columns: Sequence[str],
                      threshold: float = 0.0) -> dict[str, tuple[int, int]]:
    """Per column: ``(samples above threshold, samples with a value)`` (missing values excluded).

    Used for outputs that are zero when a design meets a criterion, such as the RMS force outside a
    target envelope (``envelope_violation`` [N]): the count is the samples that break it."""
    out = {}
    for col in columns:
        y = values[col].to_numpy(dtype=float)
        ok = np.isfinite(y)
        out[col] = (int((y[ok] > threshold).sum()), int(ok.sum()))
    return out


@dataclasses.dataclass
class ResolvedLimit:
    output: str
    low: float | None  # SI
    high: float | None  # SI
    unit: str | None
    key_path: str


def limit_table(values: pd.DataFrame, limits: Sequence[ResolvedLimit], units: dict[str, str],
                conf_level: float = 0.95) -> pd.DataFrame:
    """Probability that each limited output breaks its limit (missing values excluded)."""
    rows = []
    for lim in limits:
        y = values[lim.output].to_numpy(dtype=float)
        ok = np.isfinite(y)
        y = y[ok]
        broken = np.zeros(y.shape, bool)
        if lim.high is not None:
            broken |= y > lim.high
        if lim.low is not None:
            broken |= y < lim.low
        k, n = int(broken.sum()), int(ok.sum())
        lo, hi = wilson_interval(k, n, conf_level)
        unit, f = display_unit(units[lim.output], lim.output)
        rows.append({"output": lim.output, "unit": unit,
                     "min": math.nan if lim.low is None else lim.low * f,
                     "max": math.nan if lim.high is None else lim.high * f,
                     "valid": n, "missing": int((~ok).sum()), "broken": k,
                     "probability": k / n if n else math.nan, "ci_low": lo, "ci_high": hi})
    return pd.DataFrame(rows)



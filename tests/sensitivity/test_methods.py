"""The SALib seams: Sobol' and Morris on the Ishigami function, the design layout, failures, seeds."""

import warnings

import numpy as np
import pandas as pd
import pytest

from workbench.errors import InputError
from workbench.sensitivity.distributions import Uniform
from workbench.sensitivity.methods import (
    SensitivityWarning,
    analyze_sobol,
    run_morris,
    run_sobol,
    sobol_block_size,
    sobol_row_kind,
    sobol_samples,
    wilson_interval,
)

A, B = 7.0, 0.1
NAMES = ["x1", "x2", "x3"]
DISTS = [Uniform(-np.pi, np.pi)] * 3


def ishigami(X: pd.DataFrame) -> pd.DataFrame:
    x1, x2, x3 = (X[c].to_numpy() for c in NAMES)
    return pd.DataFrame({"ishigami": np.sin(x1) + A * np.sin(x2) ** 2 + B * x3 ** 4 * np.sin(x1)})


def ishigami_indices(a=A, b=B):
    """Analytic first and total indices of the Ishigami function (Saltelli et al. 2008, sec. 4.4)."""
    v1 = 0.5 * (1 + b * np.pi ** 4 / 5) ** 2
    v2 = a ** 2 / 8
    v13 = b ** 2 * np.pi ** 8 * (1 / 18 - 1 / 50)
    v = v1 + v2 + v13
    return np.array([v1, v2, 0.0]) / v, np.array([v1 + v13, v2, v13]) / v


def test_analytic_ishigami_indices_are_the_published_ones():
    s1, st = ishigami_indices()
    np.testing.assert_allclose(s1, [0.3139, 0.4424, 0.0], atol=5e-5)
    np.testing.assert_allclose(st, [0.5576, 0.4424, 0.2437], atol=5e-5)


@pytest.fixture(scope="module")
def ishigami_sobol():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SensitivityWarning)
        return run_sobol(NAMES, DISTS, ishigami, N=2 ** 13, seed=12345, num_resamples=200, convergence=True)


def test_sobol_pipeline_reproduces_the_ishigami_indices_within_their_intervals(ishigami_sobol):
    s1, st = ishigami_indices()
    idx = ishigami_sobol.indices.set_index("parameter")
    for j, name in enumerate(NAMES):
        row = idx.loc[name]
        # the analytic value lies within the 95 % bootstrap interval of the estimate
        assert abs(row["S1"] - s1[j]) <= row["S1_conf"], (name, row["S1"], s1[j], row["S1_conf"])
        assert abs(row["ST"] - st[j]) <= row["ST_conf"], (name, row["ST"], st[j], row["ST_conf"])
        # and at N = 8192 the scrambled Sobol' estimate is much closer than that (QMC): 0.01
        assert abs(row["S1"] - s1[j]) < 0.01 and abs(row["ST"] - st[j]) < 0.01
    assert list(idx.sort_values("rank").index) == ["x1", "x2", "x3"]


def test_convergence_table_uses_nested_prefixes_and_intervals_shrink(ishigami_sobol):
    conv = ishigami_sobol.convergence
    ns = sorted(conv["N"].unique())
    assert ns == [2 ** k for k in range(7, 14)]
    st_x3 = conv[conv["parameter"] == "x3"].set_index("N")
    assert st_x3.loc[ns[-1], "ST_conf"] < 0.5 * st_x3.loc[ns[0], "ST_conf"]
    # the final level is the full analysis
    final = conv[conv["N"] == ns[-1]].set_index("parameter")["ST"]
    np.testing.assert_allclose(final.to_numpy(), ishigami_sobol.indices.set_index("parameter")["ST"].to_numpy())


def test_sobol_prefixes_are_themselves_sobol_designs():
    """Why the convergence study needs no extra evaluations: the first 2^k blocks of a design with
    N base samples are exactly the design with 2^k base samples (same seed)."""
    block = sobol_block_size(3, False)
    u_small, _ = sobol_samples(NAMES, DISTS, 16, seed=7)
    u_big, _ = sobol_samples(NAMES, DISTS, 64, seed=7)
    np.testing.assert_array_equal(u_big[:16 * block], u_small)


def test_row_kinds_follow_salibs_layout():
    u, X = sobol_samples(NAMES, DISTS, 8, second_order=True, seed=3)
    kind = sobol_row_kind(len(u), 3, True)
    assert list(kind[:8]) == ["A", "AB", "AB", "AB", "BA", "BA", "BA", "B"]
    a, b = u[kind == "A"], u[kind == "B"]
    ab = u[kind == "AB"].reshape(8, 3, 3)
    for j in range(3):  # AB_j is A with column j taken from B
        expect = a.copy()
        expect[:, j] = b[:, j]
        np.testing.assert_array_equal(ab[:, j], expect)


def test_second_order_indices_of_ishigami():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SensitivityWarning)
        res = run_sobol(NAMES, DISTS, ishigami, N=2 ** 12, second_order=True, seed=5, convergence=False)
    s2 = res.second.set_index(["parameter_1", "parameter_2"])
    s1, st = ishigami_indices()
    # only x1 and x3 interact: S13 = ST3 = 0.2437; the other pairs are zero
    assert abs(s2.loc[("x1", "x3"), "S2"] - st[2]) <= max(s2.loc[("x1", "x3"), "S2_conf"], 0.02)
    for pair in (("x1", "x2"), ("x2", "x3")):
        assert abs(s2.loc[pair, "S2"]) <= max(s2.loc[pair, "S2_conf"], 0.02)


def test_same_seed_same_numbers_other_seed_other_numbers():
    a = run_sobol(NAMES, DISTS, ishigami, N=64, seed=11, convergence=False)
    b = run_sobol(NAMES, DISTS, ishigami, N=64, seed=11, convergence=False)
    c = run_sobol(NAMES, DISTS, ishigami, N=64, seed=12, convergence=False)
    pd.testing.assert_frame_equal(a.indices, b.indices, check_exact=True)
    assert not np.allclose(a.indices["S1"], c.indices["S1"])
    assert a.analysis_seed == 12  # default: sampling seed + 1, passed explicitly to SALib


@pytest.mark.parametrize("seed", [0, -3])
def test_seed_zero_is_refused(seed):
    # SALib's analyze treats seed 0 as "no seed" (non-reproducible intervals): refuse it
    with pytest.raises(InputError, match="positive"):
        run_sobol(NAMES, DISTS, ishigami, N=16, seed=seed)


def test_missing_values_drop_whole_blocks_with_a_warning():
    def flaky(X):
        y = ishigami(X)
        y.loc[X["x1"] > 2.9, "ishigami"] = np.nan  # a "solver failure" in a corner of the space
        return y

    with pytest.warns(SensitivityWarning, match="base samples had a missing value"):
        res = run_sobol(NAMES, DISTS, flaky, N=256, seed=9, convergence=False)
    d = res.dropped.set_index("output").loc["ishigami"]
    y = res.outputs["ishigami"].to_numpy().reshape(256, -1)
    assert d["dropped"] == int((~np.isfinite(y)).any(axis=1).sum()) > 0
    assert d["used"] == 256 - d["dropped"]
    assert np.isfinite(res.indices[["S1", "ST", "S1_conf", "ST_conf"]].to_numpy()).all()


def test_constant_output_gives_zero_indices_and_says_so():
    _, X = sobol_samples(NAMES, DISTS, 16, seed=1)
    Y = pd.DataFrame({"flat": np.ones(len(X))})
    idx, _, _, _, notes = analyze_sobol(Y, NAMES, seed=2, convergence=False)
    assert (idx[["S1", "ST"]] == 0).all().all() and any("constant" in n for n in notes)


def test_wide_intervals_and_negative_indices_are_warned():
    _, X = sobol_samples(NAMES, DISTS, 8, seed=1)
    idx, _, _, _, notes = analyze_sobol(ishigami(X), NAMES, seed=2, convergence=False, wide_interval=0.05)
    assert any("still wide" in n for n in notes)


def test_a_negative_index_is_warned_only_beyond_what_the_study_could_resolve():
    from workbench.sensitivity.methods import negative_beyond_interval

    S = {"S1": np.array([-0.0019, -0.05, 0.3]), "S1_conf": np.array([0.0018, 0.01, 0.05]),
         "ST": np.array([0.0001, 0.02, 0.4]), "ST_conf": np.array([0.00003, 0.01, 0.05])}
    # -0.0001 beyond its interval is far below a +-0.2 study's precision; -0.04 is not
    assert negative_beyond_interval(S, ["a", "b", "c"], 0.2) == ["b"]
    assert negative_beyond_interval(S, ["a", "b", "c"], 0.0) == ["a", "b"]


def test_morris_ranks_the_ishigami_inputs():
    # the classic 4-level design over the whole range: mu* ranks x1 > x2 > x3 (Campolongo et al. 2007)
    res = run_morris(NAMES, DISTS, ishigami, trajectories=100, levels=4, seed=4)
    idx = res.indices.set_index("parameter")
    assert list(idx.sort_values("rank").index) == ["x1", "x2", "x3"]
    assert (idx["mu_star"] > 0).all()
    # x3 acts only through its interaction with x1: its effects change sign, mu ~ 0, sigma large
    assert abs(idx.loc["x3", "mu"]) < 0.2 * idx.loc["x3", "sigma"]


def test_morris_screens_a_normal_between_finite_quantiles():
    from workbench.sensitivity.distributions import Normal
    from workbench.sensitivity.methods import MORRIS_UNBOUNDED_RANGE

    res = run_morris(["a", "b"], [Normal(0.0, 1.0), Uniform(0, 1)], lambda X: X[["a"]] * 2.0, trajectories=10, seed=2)
    a = res.samples["a"]
    from scipy import stats

    assert a.min() >= stats.norm.ppf(MORRIS_UNBOUNDED_RANGE[0]) - 1e-9
    assert np.isfinite(a).all() and a.max() <= stats.norm.ppf(MORRIS_UNBOUNDED_RANGE[1]) + 1e-9
    assert res.samples["b"].min() >= 0 and res.samples["b"].max() <= 1


def test_wilson_interval():
    lo, hi = wilson_interval(0, 100)
    assert lo == 0 and 0.03 < hi < 0.04
    lo, hi = wilson_interval(50, 100)
    assert lo < 0.5 < hi and hi - lo == pytest.approx(0.192, abs=0.005)

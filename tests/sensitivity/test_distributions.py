"""Parameter distributions: inverse CDFs against scipy, supports, the study-file form and its errors."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import ValidationError
from scipy import stats

from workbench.errors import InputError
from workbench.sensitivity.distributions import (
    U_CLIP,
    Discrete,
    LogUniform,
    Normal,
    ParameterSpec,
    TruncNormal,
    Uniform,
    map_unit_samples,
)

U = np.linspace(0.0, 1.0, 101)


def test_uniform_and_loguniform_map_the_unit_interval_onto_their_bounds():
    d = Uniform(2.0, 5.0)
    np.testing.assert_allclose(d.ppf(U), 2.0 + 3.0 * np.clip(U, U_CLIP, 1 - U_CLIP), rtol=0, atol=1e-12)
    lg = LogUniform(1e-4, 1e-2)
    np.testing.assert_allclose(np.log10(lg.ppf([0.0, 0.5, 1.0])), [-4, -3, -2], atol=1e-7)
    assert lg.mean == pytest.approx((1e-2 - 1e-4) / np.log(100))


def test_normal_matches_scipy_and_is_clipped_at_six_sigma():
    d = Normal(0.6e-3, 0.02e-3 / 3)
    u = np.array([0.05, 0.5, 0.95])
    np.testing.assert_allclose(d.ppf(u), stats.norm.ppf(u, 0.6e-3, 0.02e-3 / 3), rtol=1e-12)
    lo, hi = d.support  # u clipped to [1e-9, 1 - 1e-9]: +-6.0 sigma, never inf
    assert np.isfinite([lo, hi]).all() and (hi - 0.6e-3) / d.std == pytest.approx(stats.norm.ppf(1 - U_CLIP))


def test_truncated_normal_stays_within_its_bounds_and_matches_scipy():
    d = TruncNormal(0.5e-3, 0.0075e-3, 0.485e-3, 0.515e-3)
    x = d.ppf(U)
    assert x.min() >= 0.485e-3 and x.max() <= 0.515e-3 and np.all(np.diff(x) >= 0)
    ref = stats.truncnorm(-2, 2, loc=0.5e-3, scale=0.0075e-3)
    np.testing.assert_allclose(d.ppf([0.1, 0.5, 0.9]), ref.ppf([0.1, 0.5, 0.9]), rtol=1e-12)


def test_discrete_set_reproduces_its_probabilities():
    d = Discrete((0.5e-3, 0.55e-3, 0.6e-3), weights=(1, 2, 1))
    u = (np.arange(100000) + 0.5) / 100000  # a fine uniform grid: the share of each value is its weight
    x = d.ppf(u)
    shares = [np.mean(x == v) for v in d.values]
    np.testing.assert_allclose(shares, [0.25, 0.5, 0.25], atol=1e-4)
    assert d.support == (0.5e-3, 0.6e-3)


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(0, 1), min_size=2, max_size=30))
def test_every_inverse_cdf_is_monotone(us):
    u = np.sort(np.array(us))
    for d in (Uniform(-1, 3), LogUniform(0.1, 10), Normal(1, 2), TruncNormal(0, 1, -0.5, 2),
              Discrete((1.0, 2.0, 4.0))):
        x = d.ppf(u)
        assert np.all(np.diff(x) >= 0), d


@pytest.mark.parametrize("make, match", [
    (lambda: Uniform(2, 1), "low < high"),
    (lambda: LogUniform(0, 1), "0 < low < high"),
    (lambda: Normal(1, 0), "std > 0"),
    (lambda: TruncNormal(0, 1, 10, 11), "almost none"),
    (lambda: Discrete((2.0, 1.0)), "strictly increasing"),
    (lambda: Discrete((1.0, 2.0), weights=(1, -1)), "non-negative"),
])
def test_bad_distributions_say_what_is_wrong(make, match):
    with pytest.raises(InputError, match=match):
        make()


def test_unit_samples_outside_the_unit_interval_are_refused():
    with pytest.raises(InputError, match=r"\[0, 1\]"):
        Uniform(0, 1).ppf([0.5, 1.5])
    with pytest.raises(InputError, match="shape"):
        map_unit_samples(np.zeros((4, 3)), [Uniform(0, 1)])


# --- the study-file form ----------------------------------------------------------------------
def test_spec_resolves_units_tolerances_and_the_reference_nominal():
    d = ParameterSpec(distribution="normal", tolerance=0.02, unit="mm").to_distribution(0.6e-3)
    assert isinstance(d, Normal) and d.mean == 0.6e-3 and d.std == pytest.approx(0.02e-3 / 3)
    d = ParameterSpec(distribution="uniform", relative_tolerance=0.1).to_distribution(0.72)
    assert (d.low, d.high) == pytest.approx((0.648, 0.792))
    d = ParameterSpec(distribution="truncnormal", tolerance=0.015, sigmas=2, unit="mm").to_distribution(0.5e-3)
    assert isinstance(d, TruncNormal) and (d.low, d.high) == pytest.approx((0.485e-3, 0.515e-3))
    assert d.std == pytest.approx(0.0075e-3)
    d = ParameterSpec(distribution="loguniform", bounds=(0.01, 1.0), unit="%").to_distribution()
    assert (d.low, d.high) == pytest.approx((1e-4, 1e-2))
    assert isinstance(ParameterSpec(bounds=(20, 70)).to_distribution(), Uniform)  # bounds alone: uniform
    assert isinstance(ParameterSpec(values=(1.0, 1.1, 1.2), unit="mm").to_distribution(), Discrete)
    d = ParameterSpec(distribution="normal", nominal=0.65, tolerance=0.03, unit="mm").to_distribution(0.6e-3)
    assert d.mean == pytest.approx(0.65e-3)  # an explicit nominal wins over the reference value


@pytest.mark.parametrize("spec, match", [
    ({"bounds": (70, 20)}, r"bounds\[0\] < bounds\[1\]"),
    ({"tolerance": 0.1}, "say which `distribution`"),
    ({"distribution": "normal"}, "needs `std` or a `tolerance`"),
    ({"distribution": "normal", "values": (1, 2)}, "do not apply to a normal"),
    ({"distribution": "uniform", "bounds": (0, 1), "tolerance": 0.1}, "not both"),
    ({"distribution": "loguniform", "bounds": (-1, 1)}, "must be > 0"),
    ({"values": (1.0, 1.0, 2.0)}, "strictly increasing"),
    ({"bounds": (0, 1), "unit": "furlong"}, "unknown unit 'furlong'"),
    ({"distribution": "normal", "tolerance": -0.1}, "tolerance > 0"),
    ({"distribution": "normal", "tolerance": 0.1, "relative_tolerance": 0.1}, "not both"),
])
def test_inconsistent_specs_are_refused_with_the_reason(spec, match):
    with pytest.raises(ValidationError, match=match):
        ParameterSpec(**spec)


def test_unknown_spec_keys_are_refused():
    with pytest.raises(ValidationError, match="tolerence"):
        ParameterSpec(distribution="normal", tolerence=0.1)

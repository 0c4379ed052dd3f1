"""The sequential sign-off decision (:func:`workbench.optimization.tolerances.sequential_yield`):
copies doubled until the Wilson interval lies on one side of the target, with a cap."""

import numpy as np
import pytest

from workbench.optimization.tolerances import NOT_SIGNED, SIGNED, UNDECIDED, sequential_yield
from workbench.sensitivity.methods import wilson_interval


def _bernoulli(true_yield, seed=0, cap=1 << 14):
    """pass flags of drawings with the given true yields: a fixed stream per drawing, so that the
    first M of 2M copies are the same copies (as the scrambled Sobol' points of one seed)."""
    rng = np.random.default_rng(seed)
    flags = rng.random((len(true_yield), cap)) < np.asarray(true_yield)[:, None]
    calls = []

    def passed_of(idx, M):
        calls.append((tuple(int(i) for i in idx), M))
        return flags[np.asarray(idx), :M]

    return passed_of, calls


def test_clear_cases_are_decided_on_the_first_copies_and_a_borderline_one_gets_more():
    passed_of, calls = _bernoulli([1.0, 0.5, 0.955])  # 128 of 128 passing: Wilson 97.1-100 %
    out = sequential_yield(passed_of, 3, start=128, cap=4096, target=0.95)
    assert list(out["decision"][:2]) == [SIGNED, NOT_SIGNED]
    assert list(out["samples"][:2]) == [128, 128]
    assert out["samples"][2] > 128  # 128 copies cannot tell 95.5 % from 95 %
    assert calls[0] == ((0, 1, 2), 128) and all(idx == (2,) for idx, _ in calls[1:])  # only the open one doubles
    for k in range(3):  # each interval is the Wilson interval of what it counted
        lo, hi = wilson_interval(int(out["passed"][k]), int(out["samples"][k]), 0.95)
        assert (out["yield_low"][k], out["yield_high"][k]) == pytest.approx((lo, hi))
        assert out["yield"][k] == pytest.approx(out["passed"][k] / out["samples"][k])
    assert out["first_yield"][2] == pytest.approx(passed_of([2], 128).mean())


@pytest.mark.parametrize("true_yield", [0.90, 0.99])
def test_a_decision_lies_on_one_side_of_the_target(true_yield):
    passed_of, _ = _bernoulli([true_yield] * 20, seed=3)
    out = sequential_yield(passed_of, 20, start=32, cap=8192, target=0.95)
    decided = out["decision"] != UNDECIDED
    assert decided.all()
    signed = out["decision"] == SIGNED
    assert (out["yield_low"][signed] >= 0.95).all() and (out["yield_high"][~signed] < 0.95).all()
    assert signed.all() == (true_yield > 0.95) and signed.any() == (true_yield > 0.95)


def test_at_the_cap_an_open_interval_is_undecided_and_not_signed():
    passed_of, calls = _bernoulli([0.95], seed=1)
    out = sequential_yield(passed_of, 1, start=32, cap=256, target=0.95)
    assert out["decision"][0] == UNDECIDED
    assert out["samples"][0] == 256 and max(M for _, M in calls) == 256  # never past the cap
    assert out["yield_low"][0] < 0.95 <= out["yield_high"][0]


def _config(edit):
    from pathlib import Path

    from workbench.studies.base import read_yaml, validate
    from workbench.studies.optimize import Config

    path = Path(__file__).resolve().parents[2] / "studies" / "j6h36_redesign.yaml"
    data = read_yaml(path)
    edit(data)
    return validate(Config, data, path)


def test_the_shipped_study_states_its_caps():
    cfg = _config(lambda d: None)
    assert cfg.tolerances.max_proposal_samples >= cfg.tolerances.proposal_samples
    assert cfg.search.local.enabled and cfg.search.local.max_rounds >= 1


@pytest.mark.parametrize("edit, key", [
    (lambda d: d["tolerances"].update(max_proposal_samples=256), "max_proposal_samples"),
    (lambda d: d["search"]["local"].update(copies=30), "copies"),
    (lambda d: d["search"]["local"].update(tail=1.5), "tail"),
])
def test_a_bad_cap_names_its_key(edit, key):
    from workbench.errors import StudyFileError

    with pytest.raises(StudyFileError, match=key):
        _config(edit)

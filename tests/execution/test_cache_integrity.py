"""Cache entries check themselves: a damaged or foreign entry is recomputed with a warning naming it."""

import os
import warnings

import numpy as np
import pytest

from workbench.execution import EvaluationCache, digest, run_chunks


def square_chunk(payload):
    x = np.asarray(payload["x"], dtype=float)
    return {"y": x**2}


PAYLOADS = [{"x": np.arange(k, k + 5)} for k in range(0, 20, 5)]
KEYS = [digest(p["x"]) for p in PAYLOADS]
EXPECTED = [square_chunk(p)["y"] for p in PAYLOADS]


def _run(cache):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        out = run_chunks(square_chunk, PAYLOADS, KEYS, cache=cache)
    return out, [str(w.message) for w in caught]


def truncate(data: bytes) -> bytes:
    return data[: len(data) // 2]


def empty(data: bytes) -> bytes:
    return b""


def flip_a_bit(data: bytes) -> bytes:
    b = bytearray(data)
    b[len(b) // 3] ^= 0x10
    return bytes(b)


@pytest.mark.parametrize("damage", [truncate, empty, flip_a_bit])
def test_a_damaged_entry_is_recomputed_with_a_warning_naming_it(tmp_path, damage):
    cache = EvaluationCache(tmp_path / "c")
    _run(cache)
    victim = cache.directory / f"{KEYS[1]}.npz"
    victim.write_bytes(damage(victim.read_bytes()))
    out, messages = _run(cache)
    for got, want in zip(out, EXPECTED):
        np.testing.assert_array_equal(got["y"], want)
    assert len(messages) == 1 and str(victim) in messages[0] and "recomputing" in messages[0]
    out, messages = _run(cache)  # rewritten: found intact next time
    assert messages == [] and cache.hits == 3 + 4


def test_another_chunks_valid_entry_under_this_name_is_not_used(tmp_path):
    cache = EvaluationCache(tmp_path / "c")
    _run(cache)
    os.replace(cache.directory / f"{KEYS[2]}.npz", cache.directory / f"{KEYS[1]}.npz")
    out, messages = _run(cache)
    for got, want in zip(out, EXPECTED):
        np.testing.assert_array_equal(got["y"], want)
    assert len(messages) == 1 and KEYS[1] in messages[0] and "another chunk" in messages[0]


def test_cache_entries_get_the_users_umask(tmp_path):
    old = os.umask(0o022)
    try:
        cache = EvaluationCache(tmp_path / "c")
        _run(cache)
    finally:
        os.umask(old)
    modes = {p.stat().st_mode & 0o777 for p in cache.directory.glob("*.npz")}
    assert modes == {0o644}


def test_entries_of_an_older_version_are_recomputed_with_one_warning(tmp_path):
    cache = EvaluationCache(tmp_path / "c")
    for key in KEYS:  # the format before entries held their key
        np.savez(cache.directory / f"{key}.npz", y=np.zeros(5))
    out, messages = _run(cache)
    for got, want in zip(out, EXPECTED):
        np.testing.assert_array_equal(got["y"], want)
    assert len(messages) == 1 and "older version" in messages[0] and "recomputed" in messages[0]

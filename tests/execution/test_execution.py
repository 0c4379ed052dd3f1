"""Executors and the evaluation cache: same results everywhere, resume without recomputation."""

import numpy as np
import pytest

from workbench.errors import InputError
from workbench.execution import EvaluationCache, digest, make_executor, run_chunks


def square_chunk(payload):
    x = np.asarray(payload["x"], dtype=float)
    return {"y": x**2, "n": np.array(len(x))}


PAYLOADS = [{"x": np.arange(k, k + 5)} for k in range(0, 20, 5)]
KEYS = [digest(p["x"]) for p in PAYLOADS]


def test_local_and_process_executors_agree():
    a = run_chunks(square_chunk, PAYLOADS, KEYS)
    b = run_chunks(square_chunk, PAYLOADS, KEYS, executor=make_executor("processes:2"))
    for ra, rb in zip(a, b):
        np.testing.assert_array_equal(ra["y"], rb["y"])


def test_cache_skips_finished_chunks(tmp_path):
    cache = EvaluationCache(tmp_path / "cache")
    calls = []

    def counting(p):
        calls.append(1)
        return square_chunk(p)

    first = run_chunks(counting, PAYLOADS, KEYS, cache=cache)
    assert len(calls) == 4 and len(cache) == 4
    again = run_chunks(counting, PAYLOADS, KEYS, cache=cache)
    assert len(calls) == 4  # nothing recomputed
    for ra, rb in zip(first, again):
        np.testing.assert_array_equal(ra["y"], rb["y"])


def test_a_damaged_cache_file_is_recomputed(tmp_path):
    cache = EvaluationCache(tmp_path)
    run_chunks(square_chunk, PAYLOADS, KEYS, cache=cache)
    (tmp_path / f"{KEYS[1]}.npz").write_bytes(b"half a file")
    out = run_chunks(square_chunk, PAYLOADS, KEYS, cache=cache)
    np.testing.assert_array_equal(out[1]["y"], np.arange(5, 10) ** 2)


def test_digest_is_stable_and_sensitive():
    assert digest(np.arange(3.0), "a") == digest(np.arange(3.0), "a")
    assert digest(np.arange(3.0)) != digest(np.arange(3.0) + 1e-16 * 0 + np.array([0, 0, 1e-12]))
    assert digest({"b": 1, "a": 2}) == digest({"a": 2, "b": 1})


def test_bad_executor_spec():
    with pytest.raises(InputError, match="executor must be"):
        make_executor("cluster-please")
    with pytest.raises(InputError, match="integer"):
        make_executor("processes:two")


@pytest.mark.slow
def test_dask_local_cluster_gives_the_same_results():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        ex = make_executor(cluster.scheduler_address.replace("tcp://", "dask://"))
        try:
            out = run_chunks(square_chunk, PAYLOADS, KEYS, executor=ex)
        finally:
            ex.close()
    ref = run_chunks(square_chunk, PAYLOADS, KEYS)
    for a, b in zip(out, ref):
        np.testing.assert_array_equal(a["y"], b["y"])


def _warns_and_returns(x):
    import warnings

    warnings.warn(f"speed {x} km/h is above 70 % of the wave speed", UserWarning, stacklevel=1)
    return 2 * x


def test_a_worker_process_s_warnings_are_given_again_in_the_parent():
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    from workbench.processes import call_recording_warnings, reissue_warnings

    with ProcessPoolExecutor(max_workers=1, mp_context=mp.get_context("fork")) as pool:
        result, caught = pool.submit(call_recording_warnings, _warns_and_returns, 350).result()
    assert result == 700 and caught == [("speed 350 km/h is above 70 % of the wave speed", UserWarning)]
    with pytest.warns(UserWarning, match="speed 350 km/h"):
        reissue_warnings(caught)

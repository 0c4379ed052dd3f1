"""Benchmark of the damper evaluator (issue: speed targets), run with ``python benchmarks/bench_damper.py``.

In one run, on one machine:
1. the dynamic F-x cycle (2,000 samples) for 1, 100 and 10,000 designs with ``simulate``;
2. the same model integrated design by design with ``scipy.integrate.solve_ivp`` (LSODA), the
   baseline a user would otherwise write (a few designs, extrapolated per design);
3. the same implicit scheme vectorised with numpy over designs (a Python loop over time), to
   show what the numba kernel buys;
4. 100,000 designs through ``map_chunks`` in a child process: peak memory, and results independent
   of the chunk size.
Targets: >= 5e6 design-steps/s at 10,000 designs; >= 1,000x the per-design baseline;
100,000 designs under 2 GB peak.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time

import numpy as np

from workbench.damper import make_batch, reference_design, simulate
from workbench.damper.reference_ivp import simulate_ivp
from workbench.excitation import sinusoid

EXC = dict(amplitude=24.619e-3, frequency=0.64, samples_per_cycle=2000)


def batch(n: int):
    rng = np.random.default_rng(1)
    return make_batch(reference_design(), {"d0": rng.uniform(0.5e-3, 0.7e-3, n), "T": rng.uniform(20, 70, n)})


def best_of(fn, repeat=3):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def numpy_vectorised(designs, ex):
    """Backward-Euler in S, Newton on u = sqrt(P) vectorised over designs with numpy (no numba)."""
    from workbench.damper import model, oil

    c = model.design_constants(designs)
    col = {k: c[:, i] for i, k in enumerate(model.CONSTANTS)}
    k_ext = model.extension_orifice_coefficient(designs, ex.x)
    u = np.zeros(len(designs))
    P = np.zeros((len(designs), ex.samples))
    S = lambda p: oil.storage_integral(p + col["P0"], col["eps0"], col["P0"], col["beta_e0"])  # noqa: E731
    s_old = S(0.0)
    for j in range(1, ex.samples):
        dt = ex.t[j] - ex.t[j - 1]
        ext = ex.v[j] >= 0
        vol = col["A_ann"] * (col["travel"] / 2 - ex.x[j])
        vol = vol + (0 if ext else col["A_bore"] * (col["travel"] / 2 + ex.x[j]))
        disp = (col["A_ann"] if ext else col["A_rod"]) * abs(ex.v[j])
        for _ in range(12):
            Pn = u * u
            pa = Pn + col["P0"]
            rho = oil.density(pa, col["T"], col["rho0"], col["eps0"], col["P0"], col["beta_e0"], col["alpha_T"],
                              col["T0"])
            mu = oil.viscosity(pa, col["T"], col["mu0"], col["eps0"], col["P0"], col["alpha_p"], col["lambda_T"],
                               col["T0"])
            s2r = np.sqrt(2 / rho)
            leak = col["leak_ext"] if ext else col["leak_cmp"]
            k = k_ext[:, j] if ext else col["K0"] + col["valve_coef"] * col["lift_gain"] * Pn
            r = dt * (k * s2r * u + leak * Pn / mu - disp) + vol * (S(Pn) - s_old)
            kappa = oil.storage_coefficient(pa, col["eps0"], col["P0"], col["beta_e0"])
            dr = dt * (k * s2r + 2 * leak * u / mu) + vol * kappa * 2 * u
            u = np.maximum(u - r / dr, 0.0)
        P[:, j] = u * u
        s_old = S(P[:, j])
    return P


def memory_child(n: int, chunk: int) -> dict:
    code = f"""
import json, resource, time, numpy as np
from workbench.damper import make_batch, reference_design, map_chunks, metrics
from workbench.excitation import sinusoid
# separate streams, so the first designs are the same whatever n
d0 = np.random.default_rng(2).uniform(0.5e-3, 0.7e-3, {n})
T = np.random.default_rng(3).uniform(20, 70, {n})
b = make_batch(reference_design(), {{"d0": d0, "T": T}})
ex = sinusoid(amplitude=24.619e-3, frequency=0.64, samples_per_cycle=2000)
t0 = time.perf_counter()
out = map_chunks(b, ex, lambda r: metrics.evaluate(r, ["peak_extension_force", "energy_per_cycle"]), chunk_size={chunk})
dt = time.perf_counter() - t0
print(json.dumps({{"seconds": dt, "peak_rss_MB": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                   "peak_force": out["peak_extension_force"].tolist()[:50], "n_ok": int(np.isfinite(out["peak_extension_force"]).sum())}}))
"""
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main():
    ex = sinusoid(**EXC)
    steps = ex.samples - 1
    simulate(batch(2), ex)  # compile (cached on disk after the first run)
    print(f"dynamic F-x cycle, {ex.samples} samples, {ex.label}")
    rates = {}
    for n in (1, 100, 10_000):
        b = batch(n)
        t = best_of(lambda: simulate(b, ex, "dynamic"), repeat=3 if n < 10_000 else 2)
        rates[n] = n * steps / t
        print(f"  simulate      {n:>6} designs: {t:8.3f} s  {rates[n]:12.3e} design-steps/s")
    b3 = batch(3)
    t_ivp = [best_of(lambda i=i: simulate_ivp(b3[i], ex), repeat=1) for i in range(3)]
    per_design = float(np.mean(t_ivp))
    ivp_rate = steps / per_design
    print(f"  solve_ivp LSODA, per design: {per_design:8.3f} s  {ivp_rate:12.3e} design-steps/s (mean of 3)")
    b1k = batch(1000)
    t_np = best_of(lambda: numpy_vectorised(b1k, ex), repeat=1)
    t_nb = best_of(lambda: simulate(b1k, ex), repeat=2)
    print(f"  numpy-vectorised scheme, 1000 designs: {t_np:.3f} s; numba simulate: {t_nb:.3f} s -> numba gain {t_np / t_nb:.1f}x")
    ratio = rates[10_000] / ivp_rate
    print(f"ratio at 10,000 designs against the per-design solve_ivp baseline: {ratio:,.0f}x (target >= 1,000x)")
    print(f"design-steps per second at 10,000 designs: {rates[10_000]:.3e} (target >= 5e6)")
    a = memory_child(100_000, 4096)
    c = memory_child(2_000, 512)
    same = a["peak_force"][:50] == c["peak_force"][:50]
    print(f"100,000 designs in chunks of 4096: {a['seconds']:.1f} s, peak RSS {a['peak_rss_MB']:.0f} MB (target < 2048 MB), "
          f"{a['n_ok']} converged; first 50 results identical with chunks of 512: {same}")


if __name__ == "__main__":
    main()

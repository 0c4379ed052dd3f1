"""Benchmark of the damper evaluator, run with ``python benchmarks/bench_damper.py``.

In one run, on one machine (wall and CPU seconds; the load average is printed, the machine is shared):
0. the machine's vector speed: numpy's float64 ``exp`` elements per second on one thread over 1e7
   elements (best of 5); the throughputs are also given per exp element (design-steps per element),
   which divides out most of the machine's speed and load;
1. throughput of ``simulate`` for the three models: ``dynamic`` (two chambers, the default),
   ``dynamic_single_pressure`` (the paper's form) and ``quasi_static``, each with its vector kernel
   (the default) and the scalar one it is checked against, at 1, 100 and 10,000 designs x one
   2,000-sample cycle, with the first call of each size (fresh output memory) beside the best of three;
2. a profile at 10,000 designs: time per phase, Newton residual evaluations per step (mean, max)
   and transcendental calls per evaluation;
3. two per-design baselines: the package's ``simulate_ivp`` (LSODA on the package's numpy
   functions) and a lean one: ``solve_ivp(method="LSODA", rtol=1e-8)`` with a plain-float Python
   right-hand side of the same single-pressure ODE (what a user would write); the ratio is taken
   against the lean one;
4. the same implicit scheme vectorised with numpy over designs (a Python loop over time);
5. 100,000 designs through ``map_chunks`` in a child process: peak memory, results independent of
   the chunk size.
Targets: >= 0.03 design-steps per exp element for the default model at 10,000 designs (best of
three); the single-pressure and quasi-static models' vector/scalar gain at least the default's, in
the same run; 100,000 designs under 2 GB peak.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

from workbench.damper import geometry, leakage, make_batch, model, reference_design, simulate
from workbench.damper.reference_ivp import simulate_ivp
from workbench.excitation import sinusoid

EXC = dict(amplitude=24.619e-3, frequency=0.64, samples_per_cycle=2000)
MODELS = ("dynamic", "dynamic_single_pressure", "quasi_static")
# the rows of the throughput table: (label, solver, simulate's keywords)
RUNS = tuple(row for m in MODELS for row in ((m, m, {}), (f"{m}, scalar kernel", m, {"kernel": "scalar"})))
# transcendental calls per residual evaluation, counted in the kernels' source:
# two chambers (chambers._system): per chamber exp x2 (eqs. 5, 6), log x2 (S), sqrt x1 (sqrt(2/rho));
# three smoothed orifices (d0, rod path, shim valve) sqrt(sqrt()) each; an accepted last step
# costs the two chambers' S only (log x4).
# single pressure (solvers._residual): exp x2 (eqs. 5, 6), log x2 (S, dynamic only), sqrt x1; the
# dynamic one evaluates S once more per step for the BDF2 history (the scalar kernel; the lanes kernel takes it
# to first order from the last evaluation).
TRANSCENDENTALS = {"dynamic": "4 exp + 4 log + 8 sqrt per evaluation (+ 4 log per accepted last step)",
                   "dynamic_single_pressure": "2 exp + 2 log + 1 sqrt per evaluation (+ 2 log per step, scalar kernel)",
                   "quasi_static": "2 exp + 1 sqrt per evaluation (no storage, no log)"}


def batch(n: int):
    rng = np.random.default_rng(1)
    return make_batch(reference_design(), {"d0": rng.uniform(0.5e-3, 0.7e-3, n), "T": rng.uniform(20, 70, n)})


def timed(fn, repeat=3, keep=True):
    """(best wall seconds, CPU seconds of that run, result). ``keep=False`` drops each result
    before the next run, as a study drops a chunk's histories once reduced (the simulation's
    released output buffers are then reused, simulate._empty); the result returned is None."""
    best = (math.inf, math.inf, None)
    for _ in range(repeat):
        w0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        w, c = time.perf_counter() - w0, time.process_time() - c0
        if not keep:
            out = None
        if w < best[0]:
            best = (w, c, out)
        del out
    return best


# --- the lean per-design baseline ----------------------------------------------------------------
def lean_lsoda(design, amplitude: float, frequency: float, t_eval: np.ndarray):
    """Single-pressure ODE of one design by LSODA with a plain-float right-hand side (step law,
    physical network), the baseline of issue 16. Returns (force (samples,), seconds)."""
    p = {k: float(v[0]) for k, v in design.params.items()}
    holes = [(float(a), 0.5 * float(d)) for a, d in zip(design.inlet_positions[0], design.inlet_diameters[0])
             if np.isfinite(a)]
    a_out = float(design.outlet_area[0])
    a0 = math.pi / 4 * p["d0"] ** 2
    cd1 = p["Cd1"]
    a_ann, a_rod, a_bore = (float(geometry.annulus_area(p["D"], p["d"])), float(geometry.rod_area(p["d"])),
                            float(geometry.bore_area(p["D"])))
    half = 0.5 * (p["H"] - p["H_p"])
    leak_e = float(leakage.extension_leak_conductance(p["D"], p["d"], p["delta1"], p["L"], p["delta2"], p["l_r"],
                                                      p["delta3"], p["R1"], p["R2"]))
    leak_c = float(leakage.compression_leak_conductance(p["d"], p["delta2"], p["l_r"], p["delta3"], p["R1"], p["R2"]))
    k0 = cd1 * a0
    vc = p["Cd2"] * 2 * math.pi * p["r_s"]
    lg = p["Ce"] * p["Cw"] / (p["E"] * float(design.sum_h3[0]))
    wmax = p["valve_max_lift"]
    P0, eps0, be0, ap = p["P0"], p["eps0"], p["beta_e0"], p["alpha_p"]
    rho_t = p["rho0"] * math.exp(-p["alpha_T"] * (p["T"] - p["T0"]))
    mu_t = p["mu0"] * math.exp(-p["lambda_T"] * (p["T"] - p["T0"]))
    w = 2 * math.pi * frequency

    def rhs(t, y):
        P = y[0] if y[0] > 0.0 else 0.0
        x = -amplitude * math.cos(w * t)
        v = amplitude * w * math.sin(w * t)
        pa = P + P0
        air = eps0 * P0 / pa
        beta = (1 + eps0 * be0 * P0 / (pa * pa)) / (1 + air) / be0
        rho = rho_t / (1 + air) * math.exp(beta * (pa - P0))
        mu = mu_t * (1 + 1.5 * air) * math.exp(ap * (pa - P0))
        kappa = beta + eps0 * P0 / (pa * (pa + eps0 * P0))
        root = math.sqrt(2 * P / rho)
        if v >= 0.0:
            a_in = sum(math.pi * r * r for pos, r in holes if x < pos)
            k = cd1 * (a0 + a_in * a_out / math.sqrt(a_in * a_in + a_out * a_out + 1e-300))
            q = k * root + leak_e * P / mu
            disp = a_ann * v
            vol = a_ann * (half - x)
        else:
            q = (k0 + vc * min(lg * P, wmax)) * root + leak_c * P / mu
            disp = -a_rod * v
            vol = a_ann * (half - x) + a_bore * (half + x)
        rate = (disp - q) / (vol * kappa)
        return [rate if P > 0.0 or rate > 0.0 else 0.0]

    t0 = time.perf_counter()
    sol = solve_ivp(rhs, (t_eval[0], t_eval[-1]), [0.0], method="LSODA", rtol=1e-8, atol=1.0, t_eval=t_eval)
    seconds = time.perf_counter() - t0
    P = np.maximum(sol.y[0], 0.0)
    v = amplitude * w * np.sin(w * t_eval)
    F = np.where(v >= 0, a_ann, -a_rod) * P + p["f_c"] * np.sign(v)
    return F, seconds


def numpy_vectorised(designs, ex):
    """Backward-Euler in S, Newton on u = sqrt(P) vectorised over designs with numpy (no numba)."""
    from workbench.damper import oil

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
force = out["peak_extension_force"]
# VmHWM: this process's own peak; ru_maxrss keeps the parent's peak across fork and exec
hwm = [int(line.split()[1]) for line in open("/proc/self/status") if line.startswith("VmHWM")]
peak = hwm[0] / 1024 if hwm else resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(json.dumps({{"seconds": dt, "peak_rss_MB": peak,
                   "peak_force": force.tolist()[:50], "n_ok": int(np.isfinite(force).sum())}}))
"""
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return json.loads(proc.stdout.strip().splitlines()[-1])


def profile(b, ex) -> None:
    """Time per phase at len(b) designs, Newton statistics, and the rate of one core."""
    import numba

    from workbench.damper import chambers, solvers

    steps = len(b) * (ex.samples - 1)
    t_const, _, consts = timed(lambda: model.design_constants(b), 2)
    fsign = np.tanh(ex.v / 1e-3)
    t_kern, c_kern, r = timed(lambda: chambers.pressure_history(ex.t, ex.x, ex.v, fsign, b, consts), 2)
    t_sc, c_sc, r_sc = timed(lambda: chambers.pressure_history(ex.t, ex.x, ex.v, fsign, b, consts, kernel="scalar"), 2)
    t_sim, c_sim, _ = timed(lambda: simulate(b, ex, "dynamic"), 3)
    print(f"  profile, dynamic (two chambers), {len(b)} designs: simulate {t_sim:.3f} s (CPU {c_sim:.2f} s); "
          f"its parts: constants {t_const:.3f} s, the one compiled pass (network, Newton, force) {t_kern:.3f} s "
          f"(CPU {c_kern:.2f} s); the scalar kernel's pass {t_sc:.3f} s (CPU {c_sc:.2f} s)")
    print(f"    scalar kernel: residual evaluations per step mean {r_sc['iterations_total'].sum() / steps:.3f}, "
          f"max {r_sc['iterations_max'].max()}")
    print(f"    residual evaluations per step: mean {r['iterations_total'].sum() / steps:.3f}, "
          f"max {r['iterations_max'].max()}; {TRANSCENDENTALS['dynamic']}")
    t_k, _, k_ext = timed(lambda: model.extension_orifice_coefficient(b, ex.x), 2)
    for name, dyn in (("dynamic_single_pressure", True), ("quasi_static", False)):
        sign = fsign if dyn else np.sign(ex.v)
        t_fused, c_fused, rf = timed(lambda d=dyn, s=sign: solvers.history(ex.t, ex.x, ex.v, s, b, consts,
                                                                           dynamic=d), 2)
        t_fs, c_fs, rs = timed(lambda d=dyn, s=sign: solvers.history(ex.t, ex.x, ex.v, s, b, consts, dynamic=d,
                                                                     kernel="scalar"), 2)
        print(f"  profile, {name}: the lanes kernel's pass {t_fused:.3f} s (CPU {c_fused:.2f} s), the scalar "
              f"kernel's {t_fs:.3f} s (CPU {c_fs:.2f} s); scalar residual evaluations per step: mean "
              f"{rs['iterations_total'].sum() / steps:.3f}, max {rs['iterations_max'].max()}")
        # the structure before issue 16, kept for comparison: network, kernel and force in three passes
        t_kern1, c_kern1, (P, _, _) = timed(lambda d=dyn: solvers.pressure_history(ex.t, ex.x, ex.v, k_ext, consts,
                                                                                    dynamic=d), 2)
        t_force, _, _ = timed(lambda P=P, d=dyn: model.force(b, ex.v, P, 1e-3 if d else None), 2)
        print(f"    {name}: three passes as before (scalar): "
              f"network {t_k:.3f} + kernel {t_kern1:.3f} (CPU {c_kern1:.2f}) + force (numpy) {t_force:.3f} s; "
              f"lanes kernel's residual evaluations per step: mean {rf['iterations_total'].sum() / steps:.3f}, "
              f"max {rf['iterations_max'].max()}; {TRANSCENDENTALS[name]}")
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    cpu = {}
    try:
        for label, name, kw in RUNS:
            # best of three on reused output memory (keep=False): the kernel, not first-touch page faults
            t1, cpu[label], _ = timed(lambda n=name, kw=kw: simulate(b, ex, n, **kw), 3, keep=False)
            print(f"  one core ({label}): {t1:.3f} s, {steps / t1:.3e} design-steps/s per core, "
                  f"{1e9 * t1 / steps:.1f} ns per design-step")
    finally:
        numba.set_num_threads(threads)
    # CPU seconds on one thread: what the other processes on the shared machine move least
    gains = {m: cpu[f"{m}, scalar kernel"] / cpu[m] for m in MODELS}
    print("  one core, vector kernel against the scalar one (CPU seconds): "
          + ", ".join(f"{m} {g:.2f}x" for m, g in gains.items()))


def exp_rate(n: int = 10_000_000, repeat: int = 5) -> float:
    """numpy float64 exp elements per second, one thread (numpy's ufuncs run on one), best of ``repeat``."""
    x = np.random.default_rng(0).uniform(-5.0, 5.0, n)
    out = np.empty_like(x)
    return n / timed(lambda: np.exp(x, out=out), repeat=repeat)[0]


def main():
    ex = sinusoid(**EXC)
    steps = ex.samples - 1
    for _, m, kw in RUNS:
        simulate(batch(2), ex, m, **kw)  # compile (cached on disk after the first run)
    print(f"one F-x cycle, {ex.samples} samples, {ex.label}; {os.cpu_count()} cores, load average "
          f"{os.getloadavg()[0]:.1f} at start")
    e0 = exp_rate()
    print(f"numpy float64 exp, one thread, 1e7 elements: {e0:.3e} elements/s ({1e9 / e0:.2f} ns per element)")
    rates = {}
    for label, m, kw in RUNS:
        for n in (1, 100, 10_000):
            b = batch(n)
            first = time.perf_counter()
            simulate(b, ex, m, **kw)  # the first call of this size: outputs on fresh memory
            first = time.perf_counter() - first
            t, c, _ = timed(lambda b=b, m=m, kw=kw: simulate(b, ex, m, **kw), repeat=3, keep=False)
            rates[label, n] = n * steps / t
            cold = (f"; first call {first:.3f} s = {n * steps / first:.3e} = {n * steps / first / e0:.4f} per exp "
                    "element (fresh memory)" if n >= 10_000 else "")
            print(f"  {label:38s} {n:>6} designs: {t:8.3f} s (CPU {c:7.2f} s) {rates[label, n]:12.3e} design-steps/s "
                  f"= {rates[label, n] / e0:.4f} per exp element{cold}")
    e1 = exp_rate()
    print(f"numpy float64 exp again after the table: {e1:.3e} elements/s (the load moved by "
          f"{abs(e1 / e0 - 1):.0%})")
    # what the studies run (evaluation.evaluate_outputs): force and the higher pressure only
    b = batch(10_000)
    t, c, _ = timed(lambda: simulate(b, ex, "dynamic", keep_chambers=False, last_cycle_only=True), repeat=3,
                    keep=False)
    rates["metrics_only", 10_000] = 10_000 * steps / t
    print(f"  {'dynamic, metrics-only':38s} {10_000:>6} designs: {t:8.3f} s (CPU {c:7.2f} s) "
          f"{rates['metrics_only', 10_000]:12.3e} design-steps/s (keep_chambers=False: what the studies run)")
    profile(batch(10_000), ex)
    b3 = batch(3)
    t_ivp = [timed(lambda i=i: simulate_ivp(b3[i], ex), repeat=1)[0] for i in range(3)]
    pkg = float(np.mean(t_ivp))
    lean = [lean_lsoda(b3[i], EXC["amplitude"], EXC["frequency"], ex.t) for i in range(3)]
    lean_s = float(np.mean([s for _, s in lean]))
    F_pkg = simulate_ivp(b3[0], ex)[1]
    agree = abs(lean[0][0].max() / F_pkg.max() - 1)
    print(f"  per design: package simulate_ivp (LSODA) {pkg:.3f} s; lean plain-float LSODA {lean_s:.3f} s "
          f"(mean of 3; its peak within {agree:.1e} of the package's)")
    b1k = batch(1000)
    t_np = timed(lambda: numpy_vectorised(b1k, ex), repeat=1)[0]
    t_nb = timed(lambda: simulate(b1k, ex, "dynamic_single_pressure"), repeat=2)[0]
    print(f"  numpy-vectorised single-pressure scheme, 1000 designs: {t_np:.3f} s; numba: {t_nb:.3f} s "
          f"-> numba gain {t_np / t_nb:.1f}x")
    e = max(e0, e1)
    for m in MODELS:
        print(f"{m}: {rates[m, 10_000]:.3e} design-steps/s at 10,000 designs ({rates[m, 10_000] / e:.4f} per exp "
              "element of the faster exp measurement); "
              f"{rates[m, 10_000] * lean_s / steps:,.0f}x the lean LSODA baseline, "
              f"{rates[m, 10_000] * pkg / steps:,.0f}x the package simulate_ivp")
    r = rates["metrics_only", 10_000]
    print(f"dynamic, metrics-only: {r:.3e} design-steps/s at 10,000 designs; {r * lean_s / steps:,.0f}x the lean "
          f"LSODA baseline")
    r_vec, r_sc = rates["dynamic", 10_000], rates["dynamic, scalar kernel", 10_000]
    print(f"default model, vector kernel against the scalar one in this run: {r_vec / r_sc:.2f}x "
          f"({r_vec / e:.4f} against {r_sc / e:.4f} design-steps per exp element); target >= 0.03: "
          f"{'met' if r_vec / e >= 0.03 else 'not met'}")
    for m in MODELS[1:]:
        r_v, r_s = rates[m, 10_000], rates[f"{m}, scalar kernel", 10_000]
        print(f"{m}, vector kernel against the scalar one in this run: {r_v / r_s:.2f}x ({r_v / e:.4f} against "
              f"{r_s / e:.4f} design-steps per exp element) beside the default model's {r_vec / r_sc:.2f}x; "
              f"target >= the default's gain: {'met' if r_v / r_s >= r_vec / r_sc else 'not met'}")
    a = memory_child(100_000, 4096)
    c = memory_child(2_000, 512)
    same = a["peak_force"][:50] == c["peak_force"][:50]
    print(f"100,000 designs in chunks of 4096 (map_chunks, default model): {a['seconds']:.1f} s, peak RSS "
          f"{a['peak_rss_MB']:.0f} MB (target < 2048 MB), {a['n_ok']} converged; "
          f"first 50 results identical with chunks of 512: {same}")
    print(f"load average at the end: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()

"""Benchmark of the pantograph's raising and lowering, run with ``python benchmarks/bench_pantograph.py``.

In one run, on one machine, the three engines: the Python stepper (``engine="python"``: a Python
loop over time steps, numpy over designs), the per-design compiled kernel (``engine="per_design"``:
one numba pass per design, the designs in parallel; the default until the lanes kernel) and the
lanes kernel (``engine="compiled"``, the default: eight designs in the vector unit's lanes, the
groups in parallel), for the J6H36-02-00 damper with d0 varied (0.5-0.7 mm), default options
(``lowering_metrics`` / ``raising_metrics``: 1 ms step, stop once every figure is final):

- one lowering (the valve plate's lowering throttle) and one raising;
- 1,024 lowerings and 256 raisings (the Python stepper on 1,024 lowerings is timed once: ~10 s);
- both compiled engines' quick-exhaust lowering (the Sobol' lowering study's case) at 1,024.

Wall seconds, best of ``REPEAT`` after one warm-up run (compilation, or loading the numba cache);
CPU seconds of the lanes kernel's best run, and the load average before and after (the machine is
shared). The largest relative difference of the lanes kernel's figures from the per-design kernel's
and from the stepper's is printed for every row. Targets (this machine, two
cores): one lowering <= 10 ms, one raising <= 20 ms, 1,024 lowerings <= 1 s, 256 raisings <= 1 s.
"""

from __future__ import annotations

import math
import os
import time

import numpy as np

from workbench.damper import make_batch, reference_design
from workbench.pantograph import lowering_metrics, raising_metrics

REPEAT = 3
TARGETS_S = {("lowering", 1): 0.010, ("raising", 1): 0.020, ("lowering", 1024): 1.0, ("raising", 256): 1.0}


def designs(n: int):
    rng = np.random.default_rng(7)
    d0 = np.array([0.6e-3]) if n == 1 else rng.uniform(0.5e-3, 0.7e-3, n)
    return make_batch(reference_design(), {"d0": d0})


def timed(fn, repeat):
    fn()  # warm-up: compilation or the numba cache
    best = (math.inf, math.inf, None)
    for _ in range(repeat):
        w0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        w, c = time.perf_counter() - w0, time.process_time() - c0
        if w < best[0]:
            best = (w, c, out)
    return best


def max_relative_difference(a, b) -> float:
    cols = [c for c in a.columns if a[c].dtype.kind == "f" and c not in ("end_time_s", "dt_s")]
    x, y = a[cols].to_numpy(), b[cols].to_numpy()
    both = np.isfinite(x) & np.isfinite(y)
    rel = np.abs(x - y)[both] / np.maximum(np.abs(y[both]), 1e-9)
    return float(rel.max()) if rel.size else 0.0


def main():
    print(f"pantograph raising/lowering: Python stepper, per-design kernel, lanes kernel; {os.cpu_count()} CPUs, "
          f"load average {os.getloadavg()[0]:.2f}")
    fns = {"lowering": lowering_metrics, "raising": raising_metrics}
    print(f"{'run':<26}{'designs':>8}{'python s':>10}{'per-design s':>14}{'lanes s':>9}{'per run ms':>12}"
          f"{'vs per-design':>15}{'target s':>10}{'met':>5}{'rel diff pd':>13}{'rel diff py':>13}")
    for (mode, n), target in TARGETS_S.items():
        ds = designs(n)
        py_repeat = 1 if n > 1 else REPEAT
        wp, _, mp = timed(lambda: fns[mode](ds, engine="python"), py_repeat)
        wd, _, md = timed(lambda: fns[mode](ds, engine="per_design"), REPEAT)
        wc, cc, mc = timed(lambda: fns[mode](ds), REPEAT)
        print(f"{mode:<26}{n:>8}{wp:>10.3f}{wd:>14.4f}{wc:>9.4f}{1e3 * wc / n:>12.3f}{wd / wc:>14.1f}x"
              f"{target:>10.3f}{'yes' if wc <= target else 'NO':>5}{max_relative_difference(mc, md):>13.1e}"
              f"{max_relative_difference(mc, mp):>13.1e}   (CPU {cc:.3f} s)")
    ds = designs(1024)
    options = {"exhaust": "quick_exhaust", "t_end": 4.0}
    wd, _, md = timed(lambda: lowering_metrics(ds, engine="per_design", **options), REPEAT)
    wc, cc, mc = timed(lambda: lowering_metrics(ds, **options), REPEAT)
    print(f"{'lowering, quick exhaust':<26}{1024:>8}{'-':>10}{wd:>14.4f}{wc:>9.4f}{1e3 * wc / 1024:>12.3f}"
          f"{wd / wc:>14.1f}x{'':>10}{'':>5}{max_relative_difference(mc, md):>13.1e}{'-':>13}"
          f"   (CPU {cc:.3f} s; {int((~mc.converged).sum())} flagged)")
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()

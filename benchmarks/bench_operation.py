"""Speed of the pantograph in operation: the stiffness catenary's compiled kernel against its numpy
loop (the reference), and the FE passage with the damper as the lower-frame element.

Run::

    .venv/bin/python benchmarks/bench_operation.py            # 1 and 64 designs, 300 km/h
    .venv/bin/python benchmarks/bench_operation.py --designs 256 --repeat 3

Prints, in one run: the wall time of a stiffness-catenary run (12 spans, ~9,400 steps of 1 ms) with
the compiled kernel and with the numpy loop, one design and a batch (d0 varied), their ratio and the
largest difference of the contact force between them; then one FE passage (EN 50318 catenary) with
the two-chamber damper and with the linear damper. Times are wall clock, best of ``--repeat``; the
load average is printed at the start.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from workbench.damper import linear_damper, make_batch, reference_design
from workbench.pantograph import load_parameters, simulate_operation


def _best(fn, repeat: int):
    best, out = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--designs", type=int, default=64, help="designs of the batch (default 64)")
    ap.add_argument("--speed", type=float, default=300.0, help="train speed [km/h] (default 300)")
    ap.add_argument("--repeat", type=int, default=2, help="runs per case, the best is shown (default 2)")
    args = ap.parse_args(argv)
    print("load average {:.2f} {:.2f} {:.2f} on {} cores".format(*os.getloadavg(), os.cpu_count()))
    params = load_parameters()
    simulate_operation(reference_design(), params, speed_kmh=args.speed, n_spans=2, skip_spans=1)  # compile
    rng = np.random.default_rng(3)
    for n in (1, args.designs):
        designs = make_batch(reference_design(), {"d0": rng.uniform(0.5e-3, 0.7e-3, n)})
        fast_s, fast = _best(lambda: simulate_operation(designs, params, speed_kmh=args.speed), args.repeat)
        # the numpy loop on a few designs only (it takes seconds per design); per design
        m = min(n, 4)
        slow_s, slow = _best(lambda: simulate_operation(designs[:m], params, speed_kmh=args.speed,
                                                        engine="python"), 1)
        diff = np.abs(fast.contact_force[:m] - slow.contact_force).max()
        print(f"stiffness catenary, {n:4d} designs: compiled {fast_s:7.3f} s ({1e3 * fast_s / n:8.2f} ms/design); "
              f"numpy loop {1e3 * slow_s / m:8.1f} ms/design on {m} -> {slow_s / m * n / fast_s:,.0f}x; "
              f"largest contact-force difference {diff:.1e} N, {fast.contact_force.shape[1] - 1} steps")
    for label, damper in (("two-chamber damper", reference_design()), ("linear damper", linear_damper())):
        fe_s, _ = _best(lambda: simulate_operation(damper, params, speed_kmh=args.speed, catenary="finite_element"),
                        args.repeat)
        print(f"FE passage (EN 50318 catenary, {args.speed:g} km/h), {label}: {fe_s:6.2f} s")
    print("load average at the end {:.2f}".format(os.getloadavg()[0]))


if __name__ == "__main__":
    main()

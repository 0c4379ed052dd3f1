"""Speed of the FE catenary: the compiled passage against the numpy stepper, and batched variants.

Run::

    .venv/bin/python benchmarks/bench_catenary.py            # EN 50318 case, both engines, 4 variants
    .venv/bin/python benchmarks/bench_catenary.py --repeat 3 --variants 8

Prints, for the EN 50318 reference case (ten 60 m spans, 300 km/h, ~7.2 s simulated, 0.25 m
elements, 1 ms step): the build and factorisation times; the wall time of the passage with the
numpy stepper (``engine="python"``, the reference) and with the compiled one (``"compiled"``, the
default; after a first call that loads or compiles the kernels), best of ``--repeat``, their ratio
and the largest difference of the contact force between them. Then N pantograph variants
(lower-frame damping from 30 to 150 N s/m) run (a) as one batch against one catenary — one
factorisation, all variants side by side — and (b) as N separate builds and runs, with the times
of each and a check that both give the same contact forces. Times are wall clock: note the load
average printed at the start.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from workbench.catenary import Catenary, LumpedPantograph, contact_statistics, reference_pantograph, simulate_passage


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--variants", type=int, default=4, help="number of pantograph variants (default 4)")
    ap.add_argument("--speed", type=float, default=300.0, help="train speed [km/h] (default 300)")
    ap.add_argument("--element-size", type=float, default=0.25, help="element size [m] (default 0.25)")
    ap.add_argument("--time-step", type=float, default=1e-3, help="time step [s] (default 1e-3)")
    ap.add_argument("--repeat", type=int, default=1, help="passages per engine, the best is shown (default 1)")
    args = ap.parse_args(argv)

    print("load average {:.2f} {:.2f} {:.2f} on {} cores".format(*os.getloadavg(), os.cpu_count()))
    t0 = time.perf_counter()
    cat = Catenary.from_parameters("en50318", element_size_m=args.element_size)
    t_build = time.perf_counter() - t0
    panto = reference_pantograph("en50318", args.speed)
    simulate_passage(cat, panto, args.speed, time_step_s=args.time_step, end_m=10.0)  # load/compile the kernels
    runs, walls = {}, {}
    for engine in ("python", "compiled"):
        walls[engine] = np.inf
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            runs[engine] = simulate_passage(cat, panto, args.speed, time_step_s=args.time_step, engine=engine)
            walls[engine] = min(walls[engine], time.perf_counter() - t0)
    res = runs["compiled"]
    sim = res.simulated_time_s
    st = contact_statistics(res).iloc[0]
    ref = contact_statistics(runs["python"]).iloc[0]
    print(f"EN 50318, {cat.parameters.n_spans} spans x {cat.parameters.span_length_m:g} m, {args.speed:g} km/h, "
          f"{cat.n_dof} free DOFs, element {args.element_size} m, dt {args.time_step * 1e3:g} ms, "
          f"{res.time_s.size} steps")
    print(f"  build (mesh, static design, matrices): {t_build:.2f} s; "
          f"factorisation: {res.factorisation_time_s * 1e3:.1f} ms")
    for engine in ("python", "compiled"):
        print(f"  passage, {engine:8s} engine: wall {walls[engine]:.2f} s (best of {args.repeat}), "
              f"{1e3 * walls[engine] / res.time_s.size:.3f} ms per step, wall/simulated = {walls[engine] / sim:.2f}")
    diff = float(np.max(np.abs(res.contact_force_N - runs["python"].contact_force_N)))
    print(f"  compiled is {walls['python'] / walls['compiled']:.1f}x faster; largest difference in contact force "
          f"{diff:.2e} N; sigma {st['std_N']:.4f} N (compiled) vs {ref['std_N']:.4f} N (python)")
    print(f"  Fm = {st['mean_N']:.1f} N, sigma = {st['std_N']:.1f} N, "
          f"max uplift at a support {st['max_support_uplift_mm']:.1f} mm")

    n = args.variants
    dampings = np.linspace(30.0, 150.0, n)
    F0 = float(panto.total_uplift_N[0])
    variants = [LumpedPantograph.chain([7.2, 15.0], [4200.0, 50.0], [10.0, c], F0, names=[f"c2={c:.0f}"])
                for c in dampings]

    t0 = time.perf_counter()
    batch_cat = Catenary.from_parameters("en50318", element_size_m=args.element_size)
    batched = simulate_passage(batch_cat, LumpedPantograph.stack(variants), args.speed, time_step_s=args.time_step)
    t_batch = time.perf_counter() - t0

    t0 = time.perf_counter()
    separate = []
    for v in variants:
        c = Catenary.from_parameters("en50318", element_size_m=args.element_size)  # a new build and factorisation each
        separate.append(simulate_passage(c, v, args.speed, time_step_s=args.time_step))
    t_sep = time.perf_counter() - t0
    diff = max(np.max(np.abs(batched.contact_force_N[:, i] - r.contact_force_N[:, 0])) for i, r in enumerate(separate))
    print(f"{n} pantograph variants (lower-frame damping {dampings[0]:.0f}-{dampings[-1]:.0f} N s/m):")
    print(f"  one batch, one factorisation:   {t_batch:.2f} s ({t_batch / n:.2f} s per variant)")
    print(f"  {n} separate builds and runs:     {t_sep:.2f} s ({t_sep / n:.2f} s per variant)")
    print(f"  speed-up {t_sep / t_batch:.2f}x; largest difference in contact force {diff:.2e} N")
    stats = contact_statistics(batched)[["variant", "mean_N", "std_N", "statistical_min_N", "max_support_uplift_mm"]]
    print(stats.round(2).to_string(index=False))


if __name__ == "__main__":
    main()

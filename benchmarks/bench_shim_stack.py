"""Benchmark: the vectorised damper evaluator on a tapered / crossover shim stack as built against
the equal-radius stack, run with ``python benchmarks/bench_shim_stack.py [designs]``.

Same batch size, same excitation, same spread of the bleed orifice and temperature; the valve is
the PD-28's equal-radius stack (eq. 17, pd28_damper.yaml) in one batch and its crossover stack as
built (pd28_crossover.yaml, the kernels interpolate its lift table) in the other, with the
crossover's diameter spread over a few stock sizes. The lift tables are built before the timing
(once per distinct stack; their cost is printed separately, per stack). The two simulations are
timed alternately, best of ``REPEATS`` each, so that the machine's load (it is shared) hits both
alike. Target: the stack batch within 10 % of the equal-radius batch.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import numpy as np

from workbench.damper import load_design, make_batch, simulate
from workbench.damper.stack_batch import TABLES
from workbench.excitation import sinusoid

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "studies" / "examples" / "own_damper"
EXC = dict(amplitude=0.018, velocity_amplitude=0.3, samples_per_cycle=2000, cycles=1)
REPEATS = 3
STOCK = (5e-3, 6e-3, 7e-3, 8e-3)  # crossover diameters [m]


def batches(n: int):
    rng = np.random.default_rng(1)
    spread = {"d0": rng.uniform(0.5e-3, 0.7e-3, n), "T": rng.uniform(20, 70, n)}
    equal = make_batch(load_design(EXAMPLE / "pd28_damper.yaml"), spread)
    solves = TABLES.solves
    t0 = time.perf_counter()
    stack = make_batch(load_design(EXAMPLE / "pd28_crossover.yaml"),
                       {**spread, "crossover.diameter": rng.choice(STOCK, n)})
    build = time.perf_counter() - t0
    return equal, stack, build, TABLES.solves - solves


def sobol_tables(m: int = 1024) -> None:
    """Tables for ``m`` samples that each have their own crossover diameter: direct solves (timed on 8,
    scaled) against the interpolated grid (17 solves, then an interpolation and a knot choice each)."""
    from workbench.damper.stack_batch import grid_tables_for, stack_of
    from workbench.shim.variation import LiftTables, vary_stack

    base = load_design(EXAMPLE / "pd28_crossover.yaml")
    stack = stack_of(base)
    D = np.random.default_rng(2).uniform(5e-3, 8e-3, m)
    stacks = [vary_stack(stack, {"crossover.diameter": d}) for d in D]
    t = time.perf_counter()
    LiftTables(8).tables(stacks[:8])
    direct = (time.perf_counter() - t) / 8
    t = time.perf_counter()
    grid = grid_tables_for(base, ["crossover.diameter"], [(5e-3, 8e-3)], m)
    t_grid = time.perf_counter() - t
    t = time.perf_counter()
    grid.tables(stacks)
    t_look = time.perf_counter() - t
    print(f"Sobol batch of {m} distinct stacks: direct {direct:.2f} s per stack -> {direct * m:.0f} s; grid "
          f"{grid.solves} solves {t_grid:.1f} s + {t_look:.2f} s for the {m} interpolated tables")


def main(n: int = 10_000) -> None:
    print(f"load average {os.getloadavg()}; {n} designs x {EXC['samples_per_cycle']} samples, dynamic solver")
    equal, stack, build, solves = batches(n)
    print(f"lift tables: {solves} distinct stacks solved in {build:.2f} s "
          f"({build / max(solves, 1):.2f} s per stack, batch assembly included)")
    ex = sinusoid(**EXC)
    simulate(equal[:8], ex), simulate(stack[:8], ex)  # compile / warm up both
    times = {"equal-radius (eq. 17)": [], "crossover stack (lift table)": []}
    for _ in range(REPEATS):  # alternate, so that the load hits both alike
        for label, ds in (("equal-radius (eq. 17)", equal), ("crossover stack (lift table)", stack)):
            t = time.perf_counter()
            res = simulate(ds, ex)
            times[label].append(time.perf_counter() - t)
            assert res.converged.all(), label
    best = {k: min(v) for k, v in times.items()}
    for k, v in best.items():
        print(f"{k:32s} best {v:.3f} s  ({n * EXC['samples_per_cycle'] / v / 1e6:.2f} M design-steps/s); "
              f"all {', '.join(f'{x:.3f}' for x in times[k])}")
    ratio = best["crossover stack (lift table)"] / best["equal-radius (eq. 17)"]
    print(f"stack / equal-radius: {ratio:.3f} (target <= 1.10)")
    sobol_tables()


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 10_000)

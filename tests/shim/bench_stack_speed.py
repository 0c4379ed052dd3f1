"""Speed of the vectorised evaluator: J6H36 with eq. (17) against a tapered stack's lift table, same run.

Run: ``PYTHONPATH=. python tests/shim/bench_stack_speed.py [n_designs] [solver]`` (default 2048,
"dynamic"). Prints the best of three wall times of each batch and their ratio. Not collected by
pytest (a timing on a shared machine is no test).
"""

from __future__ import annotations

import dataclasses
import sys
import time

import numpy as np

from workbench.damper.design import make_batch, reference_design
from workbench.damper.model import VALVE_LIFT_TABLE
from workbench.damper.simulate import simulate
from workbench.damper.valve import LIFT_KNOTS
from workbench.excitation import sinusoid
from workbench.shim.contact import lift_table
from workbench.shim.stack import shim_stack


def batches(n):
    """n J6H36 designs (Cd2 spread +-20 %) without and with a tapered stack's table (stop included)."""
    d = reference_design()
    rng = np.random.default_rng(1)
    base = make_batch(d, {"Cd2": d.params["Cd2"][0] * rng.uniform(0.8, 1.2, n)})
    stack = shim_stack([8e-3, 7e-3, 6e-3], [0.5e-3] * 3, 2.6e-3, stop_radius=6.5e-3, stop_gap=0.3e-3)
    t = lift_table(stack, n_knots=LIFT_KNOTS, p_max=100e6)
    tab = np.full((n, LIFT_KNOTS, 2), np.inf)
    tab[:, :, 1] = 0.0
    tab[:, :t.pressure.size, 0] = t.pressure
    tab[:, :t.pressure.size, 1] = t.slope
    return base, dataclasses.replace(base, params={**base.params, VALVE_LIFT_TABLE: tab}), t.pressure.size


def main(n=2048, solver="dynamic"):
    ex = sinusoid(amplitude=0.024619, frequency=0.64, cycles=2, samples_per_cycle=2000)
    base, tapered, knots = batches(n)
    for b in (base, tapered):
        simulate(b[:2], ex, solver)  # load the compiled kernels
    times = {"equal-radius": [], "tapered": []}
    for _ in range(3):
        for name, b in (("equal-radius", base), ("tapered", tapered)):
            t0 = time.perf_counter()
            r = simulate(b, ex, solver, keep_chambers=False)
            times[name].append(time.perf_counter() - t0)
            assert r.converged.all()
    best = {k: min(v) for k, v in times.items()}
    print(f"{n} designs x {ex.samples} samples, {solver}: "
          + ", ".join(f"{k} {v:.3f} s" for k, v in best.items())
          + f"; tapered/equal = {best['tapered'] / best['equal-radius']:.3f} ({knots} knots)")


if __name__ == "__main__":
    main(*(int(sys.argv[1]),) if len(sys.argv) > 1 else (), *sys.argv[2:3])

"""Benchmark of the design explorer's server side, run with ``python benchmarks/bench_explorer.py``.

What one control change costs before the page can redraw, against the floor in the same run:

- floor: one dynamic :func:`workbench.damper.simulate` of the design (2,000 samples), the model
  call the loop cannot do without;
- the loop step the page sends first (:func:`workbench.explorer.model.loop`: the drawing turned
  into a design with its plausibility checks, the dynamic loop, its Fig. 8 points);
- each later step (quasi-static loop, F-v sweep, recorded lowering) and the sign-off figures.

Wall milliseconds, best of ``REPEAT`` after one warm-up, with the load average (the machine is
shared). Target: the loop step <= 100 ms on this machine, which leaves the browser (the browser
test, ``tests/explorer/test_explorer_browser.py``, measures the whole change -> redrawn loop) half of
the 200 ms an update may take.
"""

from __future__ import annotations

import dataclasses
import os
import time

from workbench.damper import reference_design, simulate
from workbench.explorer import model

REPEAT = 7
TARGET_LOOP_MS = 100.0


def best_ms(fn) -> float:
    fn()
    times = []
    for _ in range(REPEAT):
        t = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t) * 1e3)
    return min(times)


def main() -> None:
    ref = reference_design()
    drawing = dataclasses.replace(model.drawing_of(ref), d0_mm=0.75)
    ex = drawing.excitation()
    design = model.design_of(ref, drawing)
    lp = model.loop(design, ex)
    rows = [("floor: simulate, dynamic, 1 design", best_ms(lambda: simulate(design, ex, "dynamic"))),
            ("loop step: drawing -> design -> loop + Fig. 8 points",
             best_ms(lambda: model.loop(model.design_of(ref, drawing), drawing.excitation())))]
    got: dict = {}
    for k, step in enumerate(model.STEPS):
        before = dict(got)
        rows.append((f"later step {k + 1}: {step.__name__}", best_ms(lambda step=step: step(lp, dict(before)))))
        step(lp, got)
    rows.append(("sign-off figures", best_ms(lambda: model.finish(lp, got))))
    load = os.getloadavg()[0]
    print(f"explorer update, best of {REPEAT} [ms] (load average {load:.1f} on {os.cpu_count()} cores)")
    for what, ms in rows:
        print(f"  {what:<55} {ms:8.1f}")
    loop_ms, floor_ms = rows[1][1], rows[0][1]
    verdict = "meets" if loop_ms <= TARGET_LOOP_MS else "misses"
    print(f"loop step {loop_ms:.1f} ms = {loop_ms / floor_ms:.2f} x the floor; "
          f"{verdict} the {TARGET_LOOP_MS:g} ms target")


if __name__ == "__main__":
    main()

"""Benchmark: 2,000 trials of the redesign search on the force-loop objectives.

Run:  /work/venv/bin/python benchmarks/bench_optimize.py [--trials 2000] [--batch 50] [--sampler nsga2]
      [--tolerance-samples 64]

The J6H36 redesign space (d0, 3-8 inlet holes in a free layout with per-hole gaps and drill sizes,
2-6 shims from stock), two force-loop objectives (the worst-case envelope violation over a robust
set of four oil conditions, and the worst-case peak extension force), the geometric, pressure,
shim-stress and compression-force constraints; NSGA-II (population 50), batches of 50 trials:
each batch is one dynamic simulation of 50 x 4 designs at 250 samples per cycle. The study lives
in a journal file (as a real search), so the storage share is included. Prints the wall time
and the shares of the sampler, the evaluation and the storage. Target: under 2 minutes on the
2-core machine, most of it in the sampler rather than the evaluation. Not a test.

With ``--tolerance-samples M`` the yield over the study file's manufacturing tolerances is a
constraint (``min_yield: 0.95``): each batch is then one simulation of 50 x M x 4 manufactured
copies (plus the 50 x 4 drawings). Target (issue 15): 2,000 trials at M = 64 within 3 minutes.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=2000)
    ap.add_argument("--batch", type=int, default=50)
    ap.add_argument("--sampler", default="nsga2", choices=["nsga2", "tpe", "random"])
    ap.add_argument("--tolerance-samples", type=int, default=0, help="yield constraint with M copies per trial")
    args = ap.parse_args(argv)

    from workbench.studies.base import read_yaml, validate
    from workbench.studies.optimize import Config, Problem

    data = read_yaml(ROOT / "studies" / "j6h36_redesign.yaml")
    with tempfile.TemporaryDirectory() as tmp:
        for env in data["envelopes"]:
            env["csv"] = str(ROOT / "studies" / env["csv"])
        data["objectives"] = [{"output": "envelope_violation", "robust": "worst"},
                              {"output": "peak_extension_force", "excitation": "v010", "robust": "worst"}]
        data["constraints"]["limits"] = [lim for lim in data["constraints"]["limits"]
                                         if lim["output"] not in ("touchdown_velocity",)]
        if args.tolerance_samples:
            data["tolerances"].update(samples=args.tolerance_samples, min_yield=0.95)
        else:
            data.pop("tolerances", None)
        data["search"].update(trials=args.trials, batch_size=args.batch, sampler=args.sampler,
                              storage=str(Path(tmp) / "bench.journal"))
        config = validate(Config, data, ROOT / "studies" / "j6h36_redesign.yaml")
        problem = Problem(config, ROOT / "studies" / "j6h36_redesign.yaml")
        problem.outcome(problem.space.random_points(4, 0))  # compile the kernels outside the timing
        search = problem.search(seed=config.seed)
        t0 = time.perf_counter()
        stats = search.run(args.trials, args.batch)
        wall = time.perf_counter() - t0
        feasible = [t for t in search.persistent.get_trials(deepcopy=False)
                    if t.values is not None and all(c <= 0 for c in t.constraints.values())]
        best = min((t.values[0] for t in feasible), default=float("nan"))
    sh = stats.shares()
    print(f"{stats.trials} trials in {stats.batches} batches of {args.batch}, sampler {args.sampler}: "
          f"{wall:.1f} s wall ({stats.trials / wall:.0f} trials/s)")
    print(f"  sampler (ask, suggest, tell)  {stats.sampler_s:7.1f} s  {100 * sh['sampler']:5.1f} %")
    print(f"  evaluation (vectorised sim.)  {stats.evaluation_s:7.1f} s  {100 * sh['evaluation']:5.1f} %")
    print(f"  storage (journal file)        {stats.storage_s:7.1f} s  {100 * sh['storage']:5.1f} %")
    print(f"  designs simulated per trial: {len(problem.evaluator.conditions)} (robust set), "
          f"{problem.config.search.samples_per_cycle} samples per cycle")
    print(f"  best feasible worst-case envelope violation: {best:.1f} N ({len(feasible)} feasible trials)")
    if args.tolerance_samples:
        print(f"  tolerance copies per trial: {args.tolerance_samples} (yield constraint >= 0.95)")
    target = 180 if args.tolerance_samples else 120
    print(f"  target: < {target} s wall:", "met" if wall < target else "NOT met")
    return 0


if __name__ == "__main__":
    sys.exit(main())

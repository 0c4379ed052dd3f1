"""Benchmark of a full Sobol' study (issue 6), run with ``python benchmarks/bench_sensitivity.py``.

The default study ``studies/j6h36_sobol.yaml`` with 16 of its parameters (Cd2 fixed) and N = 1024
base samples, first and total order: 1024 x (16 + 2) = 18,432 designs, each simulated at the
study's three excitations (dynamic solver), on the force-loop outputs; analysis (bootstrap
intervals, convergence over the nested prefixes), uncertainty propagation, F-x band and the whole
report included. Target: end to end within 5 s on the 2-core machine (was 10 s).

Beside it, the estimated time of the same study evaluated design by design: a handful of
single-design ``simulate`` calls and of ``scipy.integrate.solve_ivp`` (LSODA) runs per excitation,
extrapolated to 18,432 designs.

Options: ``--N 512`` (base samples), ``--keep DIR`` (keep the report there).
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import time
import warnings
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
STUDY = ROOT / "studies" / "j6h36_sobol.yaml"


def study_file(tmp: Path, N: int) -> tuple[Path, dict]:
    data = yaml.safe_load(STUDY.read_text(encoding="utf-8"))
    data["name"] = "bench_sensitivity"
    data["parameters"].pop("Cd2")  # 16 parameters
    data["method"]["N"] = N
    path = tmp / "bench_sensitivity.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path, data


def per_design_estimate(data: dict, designs: int, repeat: int = 3) -> dict:
    """Seconds per design for one-at-a-time evaluation, per excitation, and the extrapolation."""
    import numpy as np

    from workbench.damper import make_batch, metrics, simulate
    from workbench.damper.reference_ivp import simulate_ivp
    from workbench.studies.schema import DesignSpec, ExcitationSpec

    base = DesignSpec(**data["design"]).build(STUDY)
    rng = np.random.default_rng(5)
    batch = make_batch(base, {"d0": 0.6e-3 + rng.uniform(-2e-5, 2e-5, repeat), "T": rng.uniform(20, 70, repeat)})
    single, ivp = 0.0, 0.0
    for spec in data["excitations"].values():
        ex = ExcitationSpec(**spec).build()
        simulate(batch[0], ex, data["solver"])  # compiled already; warm the caches
        t0 = time.perf_counter()
        for i in range(repeat):
            metrics.evaluate(simulate(batch[i], ex, data["solver"]), ["peak_extension_force", "energy_per_cycle"])
        single += (time.perf_counter() - t0) / repeat
        t0 = time.perf_counter()
        for i in range(repeat):
            simulate_ivp(batch[i], ex)
        ivp += (time.perf_counter() - t0) / repeat
    return {"single_simulate_s": single, "solve_ivp_s": ivp,
            "single_simulate_total_s": single * designs, "solve_ivp_total_s": ivp * designs}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--N", type=int, default=1024)
    ap.add_argument("--keep", default=None, help="keep the report in this folder")
    args = ap.parse_args(argv)

    from workbench.damper import reference_design, simulate
    from workbench.excitation import sinusoid
    from workbench.studies import run_study

    simulate(reference_design(), sinusoid(amplitude=24.619e-3, frequency=0.64, samples_per_cycle=200))  # compile
    tmp = Path(tempfile.mkdtemp(prefix="bench_sensitivity-"))
    try:
        path, data = study_file(tmp, args.N)
        d = len(data["parameters"])
        designs = args.N * (d + 2)
        out = Path(args.keep) if args.keep else tmp / "report"
        print(f"Sobol' study: {d} parameters, N = {args.N}, first and total order -> {designs} designs x "
              f"{len(data['excitations'])} excitations ({data['solver']} solver), outputs "
              f"{', '.join(map(str, data['outputs']))}")
        t0 = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            run_study(path, out, {"progress": sys.stderr.isatty()})
        total = time.perf_counter() - t0
        text = (out / "report.md").read_text(encoding="utf-8")
        evaluation = float(text.split("Evaluation took ")[1].split(" s")[0])
        est = per_design_estimate(data, designs)
        print(f"  end to end (sampling, evaluation, analysis, report): {total:7.1f} s   (target <= 5 s)")
        print(f"    of which evaluation of the {designs} designs:        {evaluation:7.1f} s "
              f"({designs * len(data['excitations']) / evaluation:,.0f} design-cycles/s)")
        print(f"    analysis, uncertainty, figures and report:         {total - evaluation:7.1f} s")
        print(f"  design by design, estimated from {3} designs per excitation:")
        print(f"    single-design simulate calls: {est['single_simulate_s'] * 1e3:8.1f} ms/design -> "
              f"{est['single_simulate_total_s']:9.0f} s ({est['single_simulate_total_s'] / total:,.0f}x)")
        print(f"    scipy solve_ivp (LSODA):      {est['solve_ivp_s'] * 1e3:8.1f} ms/design -> "
              f"{est['solve_ivp_total_s']:9.0f} s = {est['solve_ivp_total_s'] / 3600:.1f} h "
              f"({est['solve_ivp_total_s'] / total:,.0f}x)")
        print(f"  {'PASS' if total <= 5 else 'FAIL'}: {total:.1f} s end to end")
        if args.keep:
            print(f"  report kept in {out}/")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()

"""Make ``pd28_bench_synthetic.csv``: SYNTHETIC bench tests of the PD-28 example damper.

Not measured data: the force comes from the workbench's own two-chamber dynamic model of the damper
in ``pd28_damper.yaml`` (Cw from plate theory, as the example's studies use it) with a friction and
an orifice discharge coefficient that differ from the file's, sampled at 500 Hz, plus Gaussian noise
of 1 % of each test's peak |force|. The calibration study ``calibrate.yaml`` is not told these
values; its ``known_truth`` only compares them in the report.

Run from the repository root::

    python studies/examples/own_damper/make_bench.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from workbench.damper import load_design, make_batch
from workbench.identification import synthetic_bench_tests, write_bench_csv
from workbench.shim import resolve_cw

HERE = Path(__file__).parent
OUT = HERE / "pd28_bench_synthetic.csv"

F_C = 55.0  # Coulomb friction [N] (the file's 40 N)
CD1 = 0.66  # discharge coefficient of the orifices [-] (the file's 0.70)
VELOCITY_AMPLITUDES = (0.05, 0.10)  # [m/s]
AMPLITUDES = (18.0e-3, 9.0e-3)  # [m]: a long stroke over the whole hole row, a short one
CYCLES = 2
SAMPLE_RATE = 500.0  # [Hz]
NOISE = 0.01  # noise sd / peak |F| of the test
SEED = 20261225


def design_with_plate_cw():
    """The example damper with Cw from plate theory (eq. 17), as ``Cw: plate`` in its studies."""
    design = load_design(HERE / "pd28_damper.yaml")
    p = {k: float(design.params[k][0]) for k in ("r0", "r1", "r2", "r_s", "E", "nu")}
    cw, source = resolve_cw("plate", p["r0"], p["r1"], p["r2"], p["r_s"], design.shim_thicknesses[0], p["E"], p["nu"])
    return make_batch(design, {"Cw": float(np.asarray(cw).ravel()[0])}, n=1, provenance={"Cw": source})


def main() -> Path:
    design = design_with_plate_cw()
    truth = {"f_c": F_C, "Cd1": CD1}
    tests = synthetic_bench_tests(truth, design=design, velocity_amplitudes=VELOCITY_AMPLITUDES,
                                  amplitude=AMPLITUDES, cycles=CYCLES, sample_rate_Hz=SAMPLE_RATE,
                                  noise_fraction=NOISE, seed=SEED)
    comments = [
        "SYNTHETIC bench data, not measured: made by make_bench.py (beside this file) from the workbench's",
        "dynamic damper model of pd28_damper.yaml (Cw from plate theory) except the values below.",
        f"true values: f_c = {F_C:g} N, Cd1 = {CD1:g}",
        f"excitation: x = -a cos(2 pi f t), {CYCLES} cycles per test starting at x = -a, sampled at"
        f" {SAMPLE_RATE:g} Hz; amplitudes {', '.join(f'{a * 1e3:g} mm' for a in AMPLITUDES)} at"
        f" {', '.join(f'{v:g} m/s' for v in VELOCITY_AMPLITUDES)}",
        f"noise: Gaussian on the force, sd = {NOISE:.0%} of each test's noise-free peak |F|; seed {SEED}",
        "columns: test_id, t_s [s], x_m [m, extension positive], F_N [N, tension positive]",
    ]
    write_bench_csv(tests, OUT, comments)
    return OUT


if __name__ == "__main__":
    print(f"wrote {main()}")

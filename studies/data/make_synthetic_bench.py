"""Make ``j6h36_bench_synthetic.csv``: SYNTHETIC bench tests of the J6H36-02-00 damper.

Not measured data. The force comes from the workbench's own dynamic model (compressible oil,
implicit BDF2 on a 20 us grid, five times finer than the calibration's default) with parameters
that differ from the reference set, sampled like a bench at 500 Hz, plus Gaussian noise of 1 %
of each test's peak |force| (seeded). The calibration study ``studies/j6h36_calibrate.yaml`` is
not told these values; its ``known_truth`` only compares them in the report.

Run from the repository root::

    python studies/data/make_synthetic_bench.py

The output is deterministic for a given numpy/workbench version.
"""

from __future__ import annotations

from pathlib import Path

from workbench.damper import reference_design
from workbench.identification import synthetic_bench_tests, write_bench_csv

OUT = Path(__file__).with_name("j6h36_bench_synthetic.csv")

F_C = 80.0  # Coulomb friction [N] (reference 50 N)
CD1 = 0.68  # discharge coefficient of the orifices [-] (reference 0.72)
VALVE_GAIN_FACTOR = 1.3  # valve gain G = Ce*Cw over the reference's (Cd2 stays 0.61)
VELOCITY_AMPLITUDES = (0.05, 0.10, 0.20)  # [m/s]
AMPLITUDE = 24.619e-3  # [m], the paper's bench amplitude
CYCLES = 2
SAMPLE_RATE = 500.0  # [Hz]
NOISE = 0.01  # noise sd / peak |F| of the test
SEED = 20240603


def main() -> Path:
    ref = reference_design()
    g_ref = float(ref.params["Ce"][0] * ref.params["Cw"][0])
    truth = {"f_c": F_C, "Cd1": CD1, "valve_gain": VALVE_GAIN_FACTOR * g_ref}
    tests = synthetic_bench_tests(truth, design=ref, velocity_amplitudes=VELOCITY_AMPLITUDES,
                                  amplitude=AMPLITUDE, cycles=CYCLES, sample_rate_Hz=SAMPLE_RATE,
                                  noise_fraction=NOISE, seed=SEED)
    sigmas = ", ".join(f"{t.test_id}: {NOISE * t.peak_force:.0f} N" for t in tests)
    comments = [
        "SYNTHETIC bench data, not measured: made by studies/data/make_synthetic_bench.py from the",
        "workbench's dynamic damper model (J6H36-02-00 reference set except the values below).",
        f"true values: f_c = {F_C:g} N, Cd1 = {CD1:g}, valve gain G = Ce*Cw = {VALVE_GAIN_FACTOR:g} x reference"
        f" = {truth['valve_gain']:.6g} m^4 (Ce = {truth['valve_gain'] / float(ref.params['Cw'][0]):.6g},"
        f" Cw = {float(ref.params['Cw'][0]):.6g} m^4), Cd2 = {float(ref.params['Cd2'][0]):g} (reference)",
        f"excitation: x = -a cos(2 pi f t), a = {AMPLITUDE * 1e3:g} mm, velocity amplitudes "
        f"{', '.join(f'{v:g}' for v in VELOCITY_AMPLITUDES)} m/s, {CYCLES} cycles each from full compression,"
        f" sampled at {SAMPLE_RATE:g} Hz",
        f"noise: Gaussian on the force, sd = {NOISE:.0%} of each test's noise-free peak |F| (about {sigmas}),"
        f" seed {SEED}",
        "columns: test_id, t_s [s], x_m [m, extension positive], F_N [N, tension positive]",
    ]
    write_bench_csv(tests, OUT, comments)
    return OUT


if __name__ == "__main__":
    print(f"wrote {main()}")

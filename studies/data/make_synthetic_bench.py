"""Make ``j6h36_bench_synthetic.csv``: SYNTHETIC bench tests of the J6H36-02-00 damper.

Not measured data. The force comes from the workbench's own dynamic model (two-chamber, compressible
oil, implicit steps on a 20 us grid, five times finer than the calibration's default) with
parameters that differ from the reference set, sampled like a bench at 500 Hz, plus Gaussian noise
of 1 % of each test's peak |force|: a load cell whose range is set to the test, read with 1 % noise.
The calibration study ``studies/j6h36_calibrate.yaml`` is not told these values; its
``known_truth`` only compares them in the report.

The test programme stays inside the damper's rating (25 MPa assumed, 20.5 kN on the annulus): one
full-stroke test at the paper's bench amplitude at 0.05 m/s (the paper's 0.1 m/s drives the chamber
to ~38 MPa, past the rating), which covers the whole orifice network and the cushion, and two
short-stroke tests (+-12 mm, the rod holes' range; the last hole closes at 11.8 mm) at 0.1 and
0.2 m/s, the velocities of a pantograph raising, where the compression plateau (330-570 N) stands
well clear of the noise. Every test's largest chamber pressure is written in the header.

Run from the repository root::

    python studies/data/make_synthetic_bench.py

The output is deterministic for a given numpy/workbench version.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from workbench.damper import reference_design, simulate
from workbench.excitation import sampled
from workbench.identification import apply_parameters, synthetic_bench_tests, write_bench_csv

OUT = Path(__file__).with_name("j6h36_bench_synthetic.csv")

F_C = 80.0  # Coulomb friction [N] (reference 50 N)
CD1 = 0.68  # discharge coefficient of the orifices [-] (reference 0.72)
VALVE_GAIN_FACTOR = 1.3  # valve gain G = Ce*Cw over the reference's (Cd2 stays 0.61)
VELOCITY_AMPLITUDES = (0.05, 0.10, 0.20)  # [m/s]
AMPLITUDES = (24.619e-3, 12.0e-3, 12.0e-3)  # [m]: the paper's bench amplitude, then short strokes
CYCLES = 2
SAMPLE_RATE = 500.0  # [Hz]
NOISE = 0.01  # noise sd / peak |F| of the test
SEED = 20240603


def _peak_pressure(design, amplitude: float, velocity_amplitude: float) -> float:
    """Largest chamber gauge pressure [Pa] of a noise-free test, on the generator's 20 us grid."""
    w = velocity_amplitude / amplitude
    t = np.arange(int(CYCLES * 2 * np.pi / w / 2e-5) + 1) * 2e-5
    res = simulate(design, sampled(t, -amplitude * np.cos(w * t), amplitude * w * np.sin(w * t)), "dynamic")
    return float(max(res.pressure_extension.max(), res.pressure_compression.max()))


def main() -> Path:
    ref = reference_design()
    g_ref = float(ref.params["Ce"][0] * ref.params["Cw"][0])
    truth = {"f_c": F_C, "Cd1": CD1, "valve_gain": VALVE_GAIN_FACTOR * g_ref}
    tests = synthetic_bench_tests(truth, design=ref, velocity_amplitudes=VELOCITY_AMPLITUDES,
                                  amplitude=AMPLITUDES, cycles=CYCLES, sample_rate_Hz=SAMPLE_RATE,
                                  noise_fraction=NOISE, seed=SEED)
    true_design = apply_parameters(ref, list(truth), np.array([list(truth.values())]))
    rated = float(ref.params["rated_pressure"][0])
    peaks = [_peak_pressure(true_design, a, v) for a, v in zip(AMPLITUDES, VELOCITY_AMPLITUDES)]
    sigmas = ", ".join(f"{t.test_id}: {NOISE * t.peak_force:.0f} N" for t in tests)
    programme = [
        f"  {t.test_id}: a = {a * 1e3:g} mm, {v:g} m/s ({v / (2 * np.pi * a):.3g} Hz),"
        f" peak {t.peak_force / 1e3:.1f} kN, largest chamber pressure {p / 1e6:.1f} MPa"
        for t, a, v, p in zip(tests, AMPLITUDES, VELOCITY_AMPLITUDES, peaks)]
    comments = [
        "SYNTHETIC bench data, not measured: made by studies/data/make_synthetic_bench.py from the",
        "workbench's dynamic damper model (J6H36-02-00 reference set except the values below).",
        f"true values: f_c = {F_C:g} N, Cd1 = {CD1:g}, valve gain G = Ce*Cw = {VALVE_GAIN_FACTOR:g} x reference"
        f" = {truth['valve_gain']:.6g} m^4",
        f"  (Ce = {truth['valve_gain'] / float(ref.params['Cw'][0]):.6g},"
        f" Cw = {float(ref.params['Cw'][0]):.6g} m^4), Cd2 = {float(ref.params['Cd2'][0]):g} (reference)",
        f"excitation: x = -a cos(2 pi f t), {CYCLES} cycles per test starting at x = -a, sampled at"
        f" {SAMPLE_RATE:g} Hz:",
        *programme,
        f"inside the rating: every chamber pressure below the assumed {rated / 1e6:g} MPa rated pressure"
        f" (largest {max(peaks) / rated:.0%} of it)",
        f"noise: Gaussian on the force, sd = {NOISE:.0%} of each test's noise-free peak |F| (a load cell ranged",
        f"  to the test): {sigmas}; seed {SEED}",
        "columns: test_id, t_s [s], x_m [m, extension positive], F_N [N, tension positive]",
    ]
    if max(peaks) > rated:
        raise SystemExit("a test exceeds the rated pressure:\n" + "\n".join(programme))
    write_bench_csv(tests, OUT, comments)
    return OUT


if __name__ == "__main__":
    print(f"wrote {main()}")

"""Make the example rig files ``run01.csv``, ``run02.csv`` and the SI file of the same tests, ``si/bench_si.csv``.

SYNTHETIC data, not measured: the workbench's two-chamber dynamic model of the J6H36-02-00 damper with
f_c = 65 N and Cd1 = 0.70 (reference 50 N and 0.72), two +-12 mm sinusoids (one cycle) at 0.1 and 0.2 m/s,
sampled at 500 Hz, Gaussian noise of 1 % of each test's peak |force| (seed 4).

Each test is written the way a damper test rig exports it: one file per test, a block of metadata lines
above the header (rig, specimen, test, date, operator, temperature, amplitude, frequency), ``;`` as
separator and ``,`` as decimal mark, time in s, displacement in mm (extension positive) and force in kN
with **compression positive** (the rig's load-cell convention; the workbench's is tension positive, and
the study says so: ``sign: {force: compression positive}``). The SI file holds the same numbers in the
workbench's own layout (test_id, t_s, x_m, F_N, tension positive); both are written to the last digit
(the shortest decimal of each float), so that the two read to the same tests (to a unit in the last place).

Run from the repository root::

    python studies/examples/rig_files/make_rig_files.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from workbench.identification import synthetic_bench_tests, write_bench_csv

HERE = Path(__file__).parent
TRUTH = {"f_c": 65.0, "Cd1": 0.70}
VELOCITY_AMPLITUDES = (0.1, 0.2)  # [m/s]
AMPLITUDE = 12e-3  # [m]
SAMPLE_RATE = 500.0  # [Hz]
NOISE = 0.01  # noise sd / peak |F| of the test
SEED = 4
RUNS = ("run01", "run02")


def _cell(value: float) -> str:
    """The shortest decimal that reads back to the same float (Python's repr), with a decimal comma."""
    return repr(float(value)).replace(".", ",")


def rig_text(test, run: str, velocity_amplitude: float) -> str:
    """One test as the rig writes it (metadata, ';', decimal comma, s / mm / kN, compression positive)."""
    f = velocity_amplitude / (2 * np.pi * AMPLITUDE)
    meta = [("Test rig", "HDP-200 servo-hydraulic damper bench"), ("Specimen", "J6H36-02-00 s/n 0031"),
            ("Test", f"{run}: sinusoid, {velocity_amplitude:g} m/s peak (SYNTHETIC data)"),
            ("Date", "2026-03-14"), ("Operator", "R. Lindqvist"), ("Temperature", "45 °C"),
            ("Amplitude", f"{_cell(AMPLITUDE * 1e3)} mm"), ("Frequency", f"{_cell(f)} Hz"),
            ("Force sign", "compression positive")]
    lines = [f"{k};{v}" for k, v in meta] + ["", "Time [s];Disp [mm];Force [kN]"]
    lines += [f"{_cell(t)};{_cell(x * 1e3)};{_cell(-F / 1e3)}" for t, x, F in zip(test.t, test.x, test.force)]
    return "\n".join(lines) + "\n"


def main() -> None:
    tests = synthetic_bench_tests(TRUTH, velocity_amplitudes=VELOCITY_AMPLITUDES, amplitude=AMPLITUDE, cycles=1,
                                  sample_rate_Hz=SAMPLE_RATE, noise_fraction=NOISE, seed=SEED)
    for test, run, va in zip(tests, RUNS, VELOCITY_AMPLITUDES):
        (HERE / f"{run}.csv").write_text(rig_text(test, run, va), encoding="utf-8")
    # the SI file: the numbers the rig files hold, read back to SI (mm -> m, kN -> N, sign) exactly as written
    si = [type(t)(run, t.t, t.x, None, t.force, t.lines, t.time_source, t.source) for t, run in zip(tests, RUNS)]
    (HERE / "si").mkdir(exist_ok=True)
    write_bench_csv(si, HERE / "si" / "bench_si.csv",
                    ["SYNTHETIC bench tests (make_rig_files.py): the tests of run01.csv and run02.csv in SI units",
                     f"model: dynamic, f_c = {TRUTH['f_c']:g} N, Cd1 = {TRUTH['Cd1']:g}; noise sd = {NOISE:.1%} "
                     f"of each test's peak |F|, seed {SEED}"], float_format="%.17g")


if __name__ == "__main__":
    main()

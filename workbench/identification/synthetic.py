"""Synthetic bench tests: the damper model with known parameters, sampled like a bench, plus noise.

Used to check that a calibration recovers parameters it is not told, and to make the shipped
example file ``studies/data/j6h36_bench_synthetic.csv`` (``studies/data/make_synthetic_bench.py``).
The force comes from the dynamic model integrated on a grid much finer than the samples
(``max_step``, default 20 us, five times finer than the calibration's default), so that the
calibration does not see its own discretisation; Gaussian noise of ``noise_fraction`` times
each test's peak |force| is added (seeded).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from workbench.damper import DamperDesigns, reference_design, simulate
from workbench.errors import InputError
from workbench.excitation import sampled
from workbench.identification.bench import BenchTest
from workbench.identification.parameters import apply_parameters

__all__ = ["synthetic_bench_tests", "tests_frame", "write_bench_csv", "NOMINAL_AMPLITUDE"]

#: The paper's bench amplitude [m] (Fig. 8).
NOMINAL_AMPLITUDE = 24.619e-3


def synthetic_bench_tests(truth: dict, *, design: DamperDesigns | None = None,
                          velocity_amplitudes=(0.05, 0.1, 0.2), amplitude=NOMINAL_AMPLITUDE,
                          cycles: int = 2, sample_rate_Hz: float = 500.0, noise_fraction: float = 0.01,
                          seed: int = 0, max_step: float = 2e-5, solver: str = "dynamic") -> list[BenchTest]:
    """Bench tests made by the model: sinusoids ``x = -a cos(2 pi f t)`` from full compression.

    Parameters
    ----------
    truth : dict name -> value
        The parameters to set (SI; names as :func:`workbench.identification.apply_parameters`,
        e.g. ``{"f_c": 80.0, "Cd1": 0.68, "valve_gain": 1.3 * G_ref}``).
    design : DamperDesigns, optional
        Base design (default the J6H36-02-00 reference).
    velocity_amplitudes : sequence of float
        One test per velocity amplitude ``2 pi f a`` [m/s].
    amplitude : float or sequence of float
        Displacement amplitude a [m]: one for every test, or one per velocity amplitude.
    cycles : int
        Cycles per test.
    sample_rate_Hz : float
        Bench sample rate [Hz].
    noise_fraction : float
        Standard deviation of the force noise over the test's peak |force| [-].
    seed : int
        Seed of the noise.
    max_step : float
        Time step of the simulation that makes the data [s].
    solver : str
        The model form that makes the data (:func:`workbench.damper.simulate`): the two-chamber
        ``"dynamic"`` model by default, or ``"dynamic_single_pressure"`` (the paper's one-pressure
        form) to make data a two-chamber fit does not match exactly.

    Returns
    -------
    list of BenchTest
        ``test_id`` ``"v0.050"`` etc.; the time is "measured".
    """
    if noise_fraction < 0:
        raise InputError(f"`noise_fraction >= 0` must hold, got {noise_fraction=}")
    base = reference_design() if design is None else design
    names = list(truth)
    true_design = apply_parameters(base, names, np.array([[float(truth[n]) for n in names]]))
    amplitudes = np.broadcast_to(np.asarray(amplitude, dtype=float), (len(velocity_amplitudes),))
    rng = np.random.default_rng(seed)
    tests = []
    for va, amplitude in zip(velocity_amplitudes, amplitudes):
        amplitude = float(amplitude)
        f = float(va) / (2.0 * np.pi * amplitude)
        w = 2.0 * np.pi * f
        n = int(np.floor(cycles / f * sample_rate_Hz)) + 1
        t = np.arange(n) / sample_rate_Hz
        k = max(1, int(np.ceil(1.0 / sample_rate_Hz / max_step)))
        t_fine = np.arange((n - 1) * k + 1) / (sample_rate_Hz * k)
        ex = sampled(t_fine, -amplitude * np.cos(w * t_fine), amplitude * w * np.sin(w * t_fine))
        res = simulate(true_design, ex, solver)
        if not res.converged[0]:
            raise InputError(f"the model did not converge for the synthetic test at {va} m/s")
        F = res.force[0, ::k]
        sigma = noise_fraction * np.max(np.abs(F))
        F_noisy = F + rng.normal(0.0, sigma, size=F.shape) if sigma > 0 else F
        tests.append(BenchTest(f"v{float(va):.3f}", t, -amplitude * np.cos(w * t), None, F_noisy,
                               np.zeros(n, dtype=int), "measured", "synthetic"))
    return tests


def tests_frame(tests: list[BenchTest]) -> pd.DataFrame:
    """The tests as one long table in the bench-file layout (test_id, t_s, x_m, F_N)."""
    return pd.concat([pd.DataFrame({"test_id": t.test_id, "t_s": t.t, "x_m": t.x, "F_N": t.force})
                      for t in tests], ignore_index=True)


def write_bench_csv(tests: list[BenchTest], path, comments=(), float_format: str = "%.10g") -> None:
    """Write tests in the bench-file layout, with ``#`` comment lines first (numbers in ``float_format``)."""
    df = tests_frame(tests)
    lines = [f"# {c}" if c else "#" for c in comments]
    body = df.to_csv(index=False, lineterminator="\n", float_format=float_format)
    with open(path, "w", encoding="utf-8", newline="") as fh:
        fh.write("\n".join(lines) + ("\n" if lines else "") + body)

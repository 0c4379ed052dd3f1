"""Damper excitations: sinusoids, velocity sweeps (the paper's Fig. 9) and sampled x(t).

Convention (design note): ``x`` grows as the damper extends; a sinusoid starts at full
compression ``x = -a`` and extends first, as the paper's Fig. 8 is drawn (a -> b -> c -> d).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from workbench.errors import InputError

BRANCHES = ("extension", "compression")


@dataclasses.dataclass(frozen=True)
class Excitation:
    """Displacement ``x`` [m] and velocity ``v`` [m/s] at times ``t`` [s], shared by every design."""

    t: np.ndarray
    x: np.ndarray
    v: np.ndarray
    label: str = "sampled"
    amplitude: float | None = None
    frequency: float | None = None
    cycles: int | None = None

    @property
    def velocity_amplitude(self) -> float:
        return float(np.max(np.abs(self.v)))

    @property
    def samples(self) -> int:
        return self.t.shape[0]

    def last_cycle(self) -> np.ndarray:
        """Boolean mask of the samples in the last full cycle (all samples if not periodic)."""
        if self.frequency is None or not self.cycles or self.cycles <= 1:
            return np.ones(self.samples, dtype=bool)
        period = 1.0 / self.frequency
        return self.t >= self.t[-1] - period - 1e-12

    def branch(self, which: str, *, last_cycle: bool = True) -> np.ndarray:
        """Boolean mask (samples,) of one stroke: ``"extension"`` (``v > 0``) or
        ``"compression"`` (``v < 0``), over the last cycle unless ``last_cycle=False``.

        Samples with ``|v|`` below ``1e-9`` of the velocity amplitude belong to neither stroke:
        ``sin(2 pi k)`` is not exactly zero in floating point, so a reversal sample would otherwise
        fall on either side by rounding. This is the one definition every metric, report and
        study uses.
        """
        if which not in BRANCHES:
            raise InputError(f"branch must be one of {BRANCHES}, got {which!r}")
        eps = 1e-9 * self.velocity_amplitude
        mask = (self.v > eps) if which == "extension" else (self.v < -eps)
        return mask & self.last_cycle() if last_cycle else mask


def sinusoid(*, amplitude: float, frequency: float | None = None, velocity_amplitude: float | None = None,
             cycles: int = 1, samples_per_cycle: int = 2000) -> Excitation:
    """``x = -a cos(2 pi f t)``, ``v = 2 pi f a sin(2 pi f t)`` [m, m/s].

    Give the amplitude ``a`` [m] and either the frequency ``f`` [Hz] or the velocity amplitude
    ``2 pi f a`` [m/s]. The paper's nominal bench case: ``a = 24.619 mm``, ``f = 0.64 Hz``
    (0.1 m/s).
    """
    if not amplitude or amplitude <= 0 or not np.isfinite(amplitude):
        raise InputError(f"sinusoid amplitude must be > 0 m, got {amplitude!r}")
    if (frequency is None) == (velocity_amplitude is None):
        raise InputError("sinusoid needs exactly one of frequency [Hz] or velocity_amplitude [m/s]")
    if frequency is None:
        if velocity_amplitude <= 0:
            raise InputError(f"velocity_amplitude must be > 0 m/s, got {velocity_amplitude!r}")
        frequency = velocity_amplitude / (2 * np.pi * amplitude)
    if frequency <= 0 or not np.isfinite(frequency):
        raise InputError(f"sinusoid frequency must be > 0 Hz, got {frequency!r}")
    if int(cycles) < 1 or int(samples_per_cycle) < 8:
        raise InputError(f"need cycles >= 1 and samples_per_cycle >= 8, got {cycles!r}, {samples_per_cycle!r}")
    n = int(cycles) * int(samples_per_cycle) + 1
    t = np.linspace(0.0, cycles / frequency, n)
    w = 2 * np.pi * frequency
    return Excitation(t=t, x=-amplitude * np.cos(w * t), v=amplitude * w * np.sin(w * t),
                      label=f"sinusoid a={amplitude * 1e3:.3f} mm, f={frequency:.4g} Hz",
                      amplitude=float(amplitude), frequency=float(frequency), cycles=int(cycles))


def velocity_sweep(*, amplitude: float, velocity_amplitudes, cycles: int = 1,
                   samples_per_cycle: int = 2000) -> list[Excitation]:
    """Sinusoids of one amplitude at several velocity amplitudes (the paper's Fig. 9)."""
    return [sinusoid(amplitude=amplitude, velocity_amplitude=float(va), cycles=cycles,
                     samples_per_cycle=samples_per_cycle) for va in velocity_amplitudes]


def sampled(t, x, v=None) -> Excitation:
    """Any sampled displacement history; ``v`` by central differences if not given."""
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    if t.ndim != 1 or t.shape != x.shape or t.size < 3:
        raise InputError(f"t and x must be 1-D arrays of the same length >= 3, got {t.shape} and {x.shape}")
    if not np.all(np.diff(t) > 0):
        raise InputError("sample times t must be strictly increasing")
    v = np.gradient(x, t) if v is None else np.asarray(v, dtype=float)
    if v.shape != t.shape:
        raise InputError(f"v must have the shape of t {t.shape}, got {v.shape}")
    return Excitation(t=t, x=x, v=v)

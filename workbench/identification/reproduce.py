"""Two guards of a calibration: data the model cannot reproduce stop it with one clear error, and a
long calibration (a large bench file) shows its progress.

:func:`check_reproduced` compares each test's fitted residual RMS with the record's own noise
(:func:`~workbench.identification.convex.noise_level`: second differences, no model): beyond
:data:`CANNOT_REPRODUCE` times it no parameter value brings the model to the data, and estimates with
intervals would describe nothing.
"""

from __future__ import annotations

import sys

import numpy as np

from workbench.errors import InputError

#: fitted residual RMS over the record's noise beyond which the data are not of the model (a misfit of
#: a model form stays within a few times the noise: 2.3 for the single-pressure form on two-chamber data)
CANNOT_REPRODUCE = 10.0
#: bench samples from which a calibration shows a progress bar (about a minute of fitting and more)
PROGRESS_SAMPLES = 100_000


class CannotReproduceError(InputError):
    """The fitted model stays far outside the records' noise: these data are not of this model."""


def check_reproduced(tests, tests_df, fitter, names, initial, first_pass: bool, solver: str) -> None:
    """Raise :class:`CannotReproduceError` if a test's fitted residual RMS exceeds
    :data:`CANNOT_REPRODUCE` times its noise (:func:`~workbench.identification.convex.noise_level`, from
    the record alone): no value of the parameters brings the model to the data, and the estimates
    would describe nothing. The message gives the residual, what was tried and what ended on a bound."""
    from workbench.identification.convex import noise_level

    rms = tests_df.set_index("test_id")["rms_fitted_N"]
    ratio = []
    for t in tests:
        noise = max(noise_level(t.force), 1e-6 * max(t.peak_force, 1e-9))
        ratio.append((float(rms[t.test_id]) / noise, t.test_id, float(rms[t.test_id]), noise))
    worst = max(ratio)
    if worst[0] <= CANNOT_REPRODUCE:
        return
    at_bound = []
    for n in names:
        p, v = fitter.params[n], fitter.values[n]
        for side, b in (("lower", p.lower), ("upper", p.upper)):
            if np.isfinite(b) and abs(v - b) <= 1e-6 * max(abs(b), abs(p.scale)):
                at_bound.append(f"{n} = {v:.4g} on its {side} bound")
    start = ", ".join(f"{n} = {initial[n]:.4g}" for n in names)
    tried = ("the convex first pass (cvxpy, CLARABEL), then " if first_pass else "") + \
        f"least-squares refinement of {', '.join(names)} on the {solver} model from {start} " \
        f"({fitter.nfev} evaluations)"
    bound = f"; {'; '.join(at_bound)}" if at_bound else ""
    raise CannotReproduceError(
        f"the model cannot reproduce these data: after the fit the residual RMS of test {worst[1]!r} is "
        f"{worst[2]:.4g} N, {worst[0]:.3g} times its noise ({worst[3]:.3g} N, estimated from the record); tried "
        f"{tried}{bound}. Check that the data are of this damper (the design file, the units and sign convention "
        "of the force and displacement) or calibrate other parameters")


def progress_bar(tests, stage: str):
    """A tqdm bar on stderr counting simulated samples, shown when the tests hold at least
    :data:`PROGRESS_SAMPLES` samples (a silent minute otherwise); its postfix names the stage."""
    from tqdm import tqdm

    n = sum(int(np.size(t.t)) for t in tests)
    bar = tqdm(desc=f"calibration ({n:,} bench samples)", unit=" simulated samples", unit_scale=True,
               file=sys.stderr, disable=n < PROGRESS_SAMPLES, mininterval=1.0, dynamic_ncols=True)
    bar.set_postfix_str(stage, refresh=False)
    return bar

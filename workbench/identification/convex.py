"""Convex first pass of the calibration: the quasi-static model, reparametrised to be linear.

Two stages, each a constrained linear least-squares problem solved with cvxpy and the Clarabel
interior-point solver (``prob.solve(solver=cp.CLARABEL)``); neither needs a starting guess
(only the corrections below start from the initial f_c).

**Stage 1, extension** (``v > 0``; samples with ``v >= 10 %`` of the test's peak velocity, so that
the friction sign is settled). Quasi-statically ``F = A_ann P + f_c`` (eq. 1) and
``A_ann v = Cd1 A_eff(x) sqrt(2 P / rho) + Q_leak + Q_store`` (eqs. 3, 8, 10, 12-13), ``A_eff(x)``
being the geometric effective area of d0 and the rod path at the measured displacement (the
design's shielding law and network). Solving the flow balance for ``P`` gives

    F = f_c + theta_1 * phi,    theta_1 = 1 / Cd1^2,
    phi = A_ann (rho / 2) ((A_ann v - Q_leak - Q_store) / A_eff(x))^2,

linear in ``(f_c, theta_1)``. ``rho``, ``Q_leak`` and the storage flow ``Q_store = V kappa dP/dt``
(eq. 8, the oil's compressibility) are **known corrections** evaluated at the pressure from the
measured force, ``P^ = (F - f_c) / A_ann``, with ``f_c`` from the previous solve (starting from
its initial value), ``dP^/dt`` from a quadratic Savitzky-Golay filter over ~20 ms: a fixed-point
iteration of convex problems (it settles in 2-3 solves). Samples where the estimated storage
flow exceeds 30 % of ``A_ann v`` are screened out (the steep rise as the holes close, where the
estimate of ``dP/dt`` is least reliable). Bounds: ``1/Cd_hi^2 <= theta_1 <= 1/Cd_lo^2`` (i.e.
``0 < Cd1 <= 1``) and the bounds of ``f_c`` (``f_c >= 0``).

**Stage 2, compression** (``v < 0``; samples with ``|v| >= 50 %`` of the peak: the valve plateau).
With the pressure taken from the measured force, ``P^ = (|F| - f_c) / A_rod`` (eq. 2, ``f_c`` from
stage 1), the flow balance of eqs. (14), (17), (18)

    A_rod |v| - Q_leak(P^) = Cd1 [A0 sqrt(2 P^/rho)] + K [2 pi r_s P^ sqrt(2 P^/rho) / (E sum h^3)],
    K = Cd2 * G,   G = Ce * Cw (the valve gain),

is linear in ``(Cd1, K)`` given ``P^``: only the product ``Cd2 G`` enters. ``Cd1`` is taken from
stage 1 when the data have extension strokes (else fitted here). The compression force is small
(a few hundred N), often comparable with the noise, and ``P^`` enters as ``P^1.5``: so that the
errors in the regressors do not bias ``K`` (attenuation), the forces are first averaged in
equal-count bins of ``|v|`` per test, each bin big enough that the noise of its mean is <= 2 % of
it (the noise estimated from the record's second differences, :func:`noise_level`), and each bin
is weighted by the inverse of its flow error (``d(flow)/dP * sigma_P``, an effective-variance
weight fixed before the solve). ``K`` is bounded by the bounds of the parameter that carries it
(``valve_gain``, or ``Cd2`` if only it is requested); if both are requested, Cd2 is held at its
initial value here and ``G = K / Cd2``.

The quasi-static model ignores the oil's compressibility, so on data from a real (or dynamic)
damper these estimates are biased where the pressure lags the motion (the cushion); they are the
start of the dynamic refinement (:mod:`workbench.identification.calibration`), not the answer.
A lift stop of the valve (``valve_max_lift``) is ignored here.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import cvxpy as cp
import numpy as np
import pandas as pd
from scipy.signal import savgol_filter

from workbench.damper import DamperDesigns, geometry, leakage, model, oil, orifices
from workbench.identification.bench import split_points
from workbench.identification.parameters import VALVE_GAIN, CalibrationParameter, parameter_value

__all__ = ["ConvexPass", "convex_first_pass", "storage_flow", "storage_fraction", "noise_level",
           "EXTENSION_VELOCITY_FRACTION",
           "COMPRESSION_VELOCITY_FRACTION", "STORAGE_FRACTION_MAX"]

#: Extension samples used in stage 1: v >= this fraction of the test's peak velocity.
EXTENSION_VELOCITY_FRACTION = 0.10
#: Compression samples used in stage 2: |v| >= this fraction of the test's peak velocity.
COMPRESSION_VELOCITY_FRACTION = 0.50
#: Samples per |v| bin in stage 2 (at least), and the most bins per test.
_BIN_SAMPLES, _MAX_BINS, _BIN_NOISE = 10, 25, 0.02
_FIXED_POINT_ITERATIONS = 4
#: Samples whose estimated storage flow exceeds this fraction of A|v| are screened out.
STORAGE_FRACTION_MAX = 0.30
_SMOOTHING_WINDOW_S = 0.02
SOLVER = cp.CLARABEL
#: Clarabel's options: one thread. On a large enough KKT system its sparse LDL (faer) starts a
#: thread pool whose idle threads spin in sched_yield for the rest of the run (measured on 2 cores
#: with the convex seed's former dense formulation: a small redesign 64-80 s wall with 20-29 s of
#: system time; 37 s and 1.5 s on one thread). These problems are small: threads gain nothing.
CLARABEL_OPTIONS = {"max_threads": 1}


def solver_options(name: str) -> dict:
    """The keyword arguments of ``Problem.solve`` for solver ``name`` (cvxpy's upper-case name)."""
    return dict(CLARABEL_OPTIONS) if name.upper() == "CLARABEL" else {}


@dataclass
class ConvexPass:
    """Result of the convex first pass.

    Attributes
    ----------
    values : dict name -> float
        Estimates of the requested parameters (those the pass cannot reach keep their initial
        values; ``estimated`` says which were estimated).
    estimated : dict name -> bool
    stages : pandas.DataFrame
        One row per convex solve: stage, iteration, samples, unknowns, solver, status, RMS.
    notes : list of str
    """

    values: dict
    estimated: dict
    stages: pd.DataFrame
    notes: list = field(default_factory=list)


def _solve(prob: cp.Problem) -> str:
    prob.solve(solver=SOLVER, **solver_options(SOLVER))
    return prob.status


def _extension_regressor(design: DamperDesigns, x, v, p_hat, storage=0.0):
    p = design.params
    rho, mu = model.oil_state(design, p_hat[None, :])
    a_in = model.inlet_area(design, x)
    a0 = orifices.circle_area(p["d0"])[:, None]
    a_eff = orifices.extension_effective_area(a_in, design.outlet_area[:, None], a0,
                                              design.flow_network == "literal")
    a_ann = geometry.annulus_area(p["D"], p["d"])[0]
    leak = leakage.extension_leak_conductance(p["D"], p["d"], p["delta1"], p["L"], p["delta2"],
                                              p["l_r"], p["delta3"], p["R1"], p["R2"])[0]
    q = np.maximum(a_ann * v - leak * p_hat / mu[0] - storage, 0.0)
    return a_ann * rho[0] / 2.0 * (q / a_eff[0]) ** 2


def _compression_regressors(design: DamperDesigns, v_abs, p_hat):
    p = design.params
    rho, mu = model.oil_state(design, p_hat[None, :])
    rho, mu = rho[0], mu[0]
    a_rod = geometry.rod_area(p["d"])[0]
    leak = leakage.compression_leak_conductance(p["d"], p["delta2"], p["l_r"], p["delta3"],
                                                p["R1"], p["R2"])[0]
    root = np.sqrt(2.0 * p_hat / rho)
    y = a_rod * v_abs - leak * p_hat / mu
    a = orifices.circle_area(p["d0"][0]) * root
    b = 2.0 * np.pi * p["r_s"][0] / (p["E"][0] * design.sum_h3[0]) * p_hat * root
    return y, a, b


def noise_level(force) -> float:
    """Robust estimate of the white noise in a smooth force record [N].

    ``1.4826 MAD(second differences) / sqrt(6)``: the second difference of white noise of
    standard deviation sigma has standard deviation ``sqrt(6) sigma``, while that of a smooth
    signal sampled densely is small.
    """
    f = np.asarray(force, dtype=float)
    if f.size < 5:
        return float(np.std(f)) if f.size > 1 else 0.0
    d2 = f[2:] - 2.0 * f[1:-1] + f[:-2]
    return float(1.4826 * np.median(np.abs(d2 - np.median(d2))) / np.sqrt(6.0))


def _bin(v_abs, force_abs, sigma):
    """Equal-count bins of |v|: mean |v|, mean |F| and count per bin.

    Bins hold at least 10 samples, and enough that the noise of a bin's mean force is at most
    2 % of it (``n >= (sigma / (0.02 mean|F|))^2``), up to a single bin.
    """
    n = v_abs.size
    level = max(float(np.mean(force_abs)), 1e-12)
    per_bin = max(_BIN_SAMPLES, int(np.ceil((sigma / (_BIN_NOISE * level)) ** 2)))
    nb = int(max(1, min(_MAX_BINS, n // per_bin)))
    order = np.argsort(v_abs)
    groups = np.array_split(order, nb)
    return (np.array([v_abs[g].mean() for g in groups]), np.array([force_abs[g].mean() for g in groups]),
            np.array([g.size for g in groups]))


def storage_fraction(design: DamperDesigns, test, v, friction) -> np.ndarray:
    """Estimated ``|V kappa dP/dt| / (A |v|)`` at each sample of a test [-] (screening)."""
    flow, displaced = storage_flow(design, test, v, friction)
    return np.abs(flow) / np.maximum(displaced, 1e-300)


def storage_flow(design: DamperDesigns, test, v, friction):
    """Estimated storage flow ``V kappa dP/dt`` [m^3/s] and displaced flow ``A |v|`` per sample.

    ``P^`` from the measured force (eqs. 1-2 with the friction ``friction`` [N]), smoothed and
    differentiated by a quadratic Savitzky-Golay filter over ~20 ms within each contiguous
    segment; ``V`` the pressurised volume (design note, eq. 9) and ``kappa`` eq. (8).
    """
    p = design.params
    a_ann = float(geometry.annulus_area(p["D"], p["d"])[0])
    a_rod = float(geometry.rod_area(p["d"])[0])
    ext = v >= 0.0
    p_hat = np.maximum(np.where(ext, (test.force - friction) / a_ann, (-test.force - friction) / a_rod), 0.0)
    dp = np.zeros_like(p_hat)
    bounds = np.concatenate([[0], split_points(test.t), [test.samples]])
    for lo, hi in zip(bounds[:-1], bounds[1:]):
        n = hi - lo
        if n < 5:
            continue
        dt = float(np.median(np.diff(test.t[lo:hi])))
        win = max(5, 2 * int(round(_SMOOTHING_WINDOW_S / dt / 2.0)) + 1)
        win = min(win, n if n % 2 else n - 1)
        if win < 3:
            continue
        dp[lo:hi] = savgol_filter(p_hat[lo:hi], win, min(2, win - 1), deriv=1, delta=dt)
    volume = model.pressurised_volume(design, test.x, v)[0]
    kappa = oil.storage_coefficient(p_hat + p["P0"][0], p["eps0"][0], p["P0"][0], p["beta_e0"][0])
    displaced = np.where(ext, a_ann, a_rod) * np.abs(v)
    return volume * kappa * dp, displaced


@dataclass
class _PassState:
    """What the two stages share: the requested parameters, the current values, the records."""

    design: DamperDesigns
    spec: dict
    values: dict
    estimated: dict
    notes: list = field(default_factory=list)
    rows: list = field(default_factory=list)

    def current(self, name):
        return self.values[name] if name in self.values else parameter_value(self.design, name)


def convex_first_pass(design: DamperDesigns, tests, velocities, parameters: list[CalibrationParameter],
                      weights=None, *, storage_correction: bool = True) -> ConvexPass:
    """Estimate f_c, Cd1 and the valve gain (or Cd2) by the two convex stages above.

    Parameters
    ----------
    design : DamperDesigns
        Starting design (batch of one) with every parameter not being fitted.
    tests : list of BenchTest
    velocities : list of ndarray
        Velocity at each test's samples [m/s] (measured or from the spline).
    parameters : list of CalibrationParameter
        The requested parameters; only ``f_c``, ``Cd1``, ``Cd2``, ``valve_gain`` are estimated
        here, the others keep their initial values.
    weights : list of float, optional
        Per-test weight of the force residuals [1/N] (default ``1 / peak |F|``).
    storage_correction : bool
        Correct stage 1 for the storage flow and screen the samples where it is large (default,
        for data from a real or dynamic damper); ``False``: the plain quasi-static
        reparametrisation, exact on quasi-static data (whose force jumps where a hole closes
        would make a storage estimate from dP/dt wrong).

    Returns
    -------
    ConvexPass
    """
    state = _PassState(design, {p.name: p for p in parameters}, {p.name: p.initial for p in parameters},
                       {p.name: False for p in parameters})
    weights = [1.0 / max(t.peak_force, 1e-9) for t in tests] if weights is None else list(weights)
    stage1_done = _extension_stage(state, tests, velocities, weights, storage_correction)
    _compression_stage(state, tests, velocities, fit_cd1_here="Cd1" in state.spec and not stage1_done)
    return ConvexPass(state.values, state.estimated, pd.DataFrame(state.rows), state.notes)


def _extension_samples(state: _PassState, tests, velocities, weights, storage_correction):
    """Stage-1 samples (x, v, F, weight, storage flow), concatenated over the tests."""
    design = state.design
    if storage_correction:
        storage = [storage_flow(design, test, v, state.current("f_c")) for test, v in zip(tests, velocities)]
    else:
        storage = [(np.zeros(test.samples), np.ones(test.samples)) for test in tests]
    quasi = [np.abs(q) <= STORAGE_FRACTION_MAX * d for q, d in storage]
    ext = []
    for test, v, w, q, (sq, _) in zip(tests, velocities, weights, quasi, storage):
        vmax = np.max(np.abs(v))
        m = (v >= EXTENSION_VELOCITY_FRACTION * vmax) & q
        if m.sum() > 0:
            ext.append((test.x[m], v[m], test.force[m], np.full(m.sum(), w), sq[m]))
    if not ext:
        return None
    return tuple(np.concatenate([e[k] for e in ext]) for k in range(5))


def _extension_stage(state: _PassState, tests, velocities, weights, storage_correction) -> bool:
    """Stage 1, ``F = f_c + theta1 phi`` on the extension samples; True if it was solved."""
    spec, values, design = state.spec, state.values, state.design
    fit_fc, fit_cd1 = "f_c" in spec, "Cd1" in spec
    if not (fit_fc or fit_cd1):
        return False
    samples = _extension_samples(state, tests, velocities, weights, storage_correction)
    if samples is None:
        state.notes.append("no extension samples: stage 1 skipped; f_c and Cd1 keep their starting values "
                           "in the first pass")
        return False
    x, v, F, w, sq = samples
    a_ann = float(geometry.annulus_area(design.params["D"], design.params["d"])[0])
    scale = 1.0 / np.sqrt(np.mean((w * F) ** 2))  # residuals O(1)
    done = False
    for it in range(_FIXED_POINT_ITERATIONS):
        fc_prev = state.current("f_c")
        p_hat = np.maximum(F - fc_prev, 0.0) / a_ann
        phi = _extension_regressor(design, x, v, p_hat, sq)
        th = cp.Variable(name="theta1") if fit_cd1 else None
        fc = cp.Variable(name="f_c") if fit_fc else None
        th_e = th if fit_cd1 else 1.0 / state.current("Cd1") ** 2
        fc_e = fc if fit_fc else state.current("f_c")
        resid = cp.multiply(w * scale, F - fc_e - cp.multiply(phi, th_e) if fit_cd1
                            else F - fc_e - phi * th_e)
        cons = []
        if fit_cd1:
            lo, hi = spec["Cd1"].lower, spec["Cd1"].upper
            cons += [th >= 1.0 / hi**2, th <= 1.0 / lo**2]
        if fit_fc:
            cons += [fc >= spec["f_c"].lower]
            if np.isfinite(spec["f_c"].upper):
                cons += [fc <= spec["f_c"].upper]
        prob = cp.Problem(cp.Minimize(cp.sum_squares(resid) / F.size), cons)
        status = _solve(prob)
        if status not in ("optimal", "optimal_inaccurate"):
            state.notes.append(f"stage 1 (extension) solve {it + 1}: solver status {status!r}; "
                               "starting values kept")
            break
        if fit_cd1:
            values["Cd1"] = float(1.0 / np.sqrt(th.value))
            state.estimated["Cd1"] = True
        if fit_fc:
            values["f_c"] = float(fc.value)
            state.estimated["f_c"] = True
        state.rows.append({"stage": "1 extension", "iteration": it + 1, "samples": int(F.size),
                           "unknowns": ", ".join(n for n, f in (("f_c", fit_fc), ("theta1=1/Cd1^2", fit_cd1)) if f),
                           "solver": SOLVER, "status": status, "weighted_rms": float(np.sqrt(prob.value)) / scale,
                           "f_c_N": state.current("f_c"), "Cd1": state.current("Cd1")})
        done = True
        if abs(state.current("f_c") - fc_prev) <= 1e-6 * max(1.0, abs(fc_prev)):
            break
    return done


def _compression_bins(state: _PassState, tests, velocities):
    """Per test: |v| bins [m/s], pressure from the binned force [Pa], its noise [Pa]."""
    p_d = state.design.params
    a_rod = float(geometry.rod_area(p_d["d"])[0])
    fc_now = state.current("f_c")
    bins = []
    for test, v in zip(tests, velocities):
        vmax = np.max(np.abs(v))
        m = v <= -COMPRESSION_VELOCITY_FRACTION * vmax
        if m.sum() >= 3:
            f_abs = -test.force[m]
            sigma = noise_level(f_abs)
            vb, fb, nb = _bin(np.abs(v[m]), f_abs, sigma)
            pb = (fb - fc_now) / a_rod
            keep = pb > 0.0
            if keep.any():
                bins.append((vb[keep], pb[keep], sigma / (a_rod * np.sqrt(nb[keep]))))
    return bins


def _compression_stage(state: _PassState, tests, velocities, *, fit_cd1_here: bool) -> None:
    """Stage 2, the compression flow balance linear in (Cd1, K = Cd2 G), on |v|-bins."""
    spec, values = state.spec, state.values
    fit_k = VALVE_GAIN in spec or "Cd2" in spec
    cmp_bins = _compression_bins(state, tests, velocities)
    if not (cmp_bins and (fit_k or fit_cd1_here)):
        if fit_k:
            state.notes.append("no compression samples: stage 2 skipped; the valve gain (Cd2*G) keeps its "
                               "starting value in the first pass")
        return
    cd2_0, g_0 = state.current("Cd2"), state.current(VALVE_GAIN)
    y_all, a_all, b_all, w_all = [], [], [], []
    for vb, pb, sig_p in cmp_bins:
        y, a, b = _compression_regressors(state.design, vb, pb)
        # effective variance: the error of P^ carried through the (fixed-weight) model
        slope = state.current("Cd1") * a / (2.0 * pb) + cd2_0 * g_0 * 1.5 * b / pb
        y_all.append(y)
        a_all.append(a)
        b_all.append(b)
        w_all.append(1.0 / np.maximum(slope * sig_p, 1e-6 * np.abs(y)))
    y, a, b, w = (np.concatenate(z) for z in (y_all, a_all, b_all, w_all))
    w = w / np.sqrt(np.mean(w**2 * y**2))  # residuals O(1)
    k_ref = cd2_0 * g_0
    kap = cp.Variable(name="K_over_Kref") if fit_k else None
    cd1 = cp.Variable(name="Cd1") if fit_cd1_here else None
    k_e = kap * k_ref if fit_k else k_ref
    cd1_e = cd1 if fit_cd1_here else state.current("Cd1")
    resid = cp.multiply(w, y - cd1_e * a - cp.multiply(b, k_e)) if fit_k else \
        cp.multiply(w, y - cp.multiply(a, cd1_e) - b * k_e)
    cons = []
    carrier = VALVE_GAIN if VALVE_GAIN in spec else "Cd2"
    if fit_k:
        lo, hi = spec[carrier].lower, spec[carrier].upper
        other = cd2_0 if carrier == VALVE_GAIN else g_0
        cons += [kap >= max(lo * other, 1e-9 * k_ref) / k_ref]
        if np.isfinite(hi):
            cons += [kap <= hi * other / k_ref]
    if fit_cd1_here:
        cons += [cd1 >= spec["Cd1"].lower, cd1 <= spec["Cd1"].upper]
    prob = cp.Problem(cp.Minimize(cp.sum_squares(resid) / y.size), cons)
    status = _solve(prob)
    if status in ("optimal", "optimal_inaccurate"):
        if fit_k:
            k = float(kap.value) * k_ref
            if carrier == VALVE_GAIN:
                values[VALVE_GAIN] = k / cd2_0
                state.estimated[VALVE_GAIN] = True
                if "Cd2" in spec:
                    state.notes.append("stage 2 gives only K = Cd2*G; Cd2 held at its starting value "
                                       f"{cd2_0:.4g} in the first pass")
            else:
                values["Cd2"] = k / g_0
                state.estimated["Cd2"] = True
        if fit_cd1_here:
            values["Cd1"] = float(cd1.value)
            state.estimated["Cd1"] = True
    else:
        state.notes.append(f"stage 2 (compression) solver status {status!r}; starting values kept")
    state.rows.append({"stage": "2 compression", "iteration": 1, "samples": int(y.size),
                       "unknowns": ", ".join(n for n, f in (("K=Cd2*G", fit_k), ("Cd1", fit_cd1_here)) if f),
                       "solver": SOLVER, "status": status,
                       "weighted_rms": float(np.sqrt(prob.value)) if prob.value is not None else np.nan,
                       "f_c_N": state.current("f_c"), "Cd1": state.current("Cd1")})

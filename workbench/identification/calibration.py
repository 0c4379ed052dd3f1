"""Calibration of the damper model against bench tests: convex first pass, dynamic refinement.

:func:`calibrate` identifies named parameters (at least ``f_c``, ``Cd1``, ``Cd2`` and the valve
gain ``valve_gain = Ce*Cw``; any scalar design parameter) from one or several bench tests:

1. **convex first pass** (:mod:`workbench.identification.convex`): the quasi-static model,
   reparametrised so that the parameters enter linearly (``F = f_c + phi / Cd1^2`` in
   extension; the compression flow balance linear in ``Cd1`` and ``Cd2*G`` given the pressure
   from the measured force), solved with cvxpy/Clarabel under the bounds. Its values and the
   starting values are then both simulated with the refinement's model (one batch of two
   designs) and the refinement starts from the one with the lower weighted sum of squares: the
   quasi-static model itself can fit far worse than the starting values in the dynamic model
   (it has no oil compressibility, so its force jumps where a hole closes), while its parameter
   values are usually the better start;
2. **structural identifiability** at the start: the Jacobian of the simulated force with
   respect to the (scaled) parameters, columns normalised. A column that is zero (the
   parameter does not act on these samples, e.g. the valve gain on extension-only data) or a
   set of columns that are collinear (smallest singular value below ``collinearity_tol`` of the
   largest, e.g. ``Cd2`` and ``valve_gain``, which enter only as their product) marks
   parameters **unidentifiable**: they are held at their starting values and not fitted. Of
   a collinear group, the parameter with the largest weight in the null direction is held; on
   a tie (within 5 %) the one listed first;
3. **refinement on the full dynamic model** with :func:`scipy.optimize.least_squares` (``trf``,
   bounds): residual = simulated minus measured force at the measured samples, each test
   weighted by ``1 / sigma_test``. The Jacobian is by forward differences, all perturbed
   parameter sets simulated as **one batch of designs** per segment. With
   ``weighting="per_test"`` the ``sigma_test`` are re-estimated from the residual RMS of each
   test and the fit repeated until no weight changes by more than 10 % (at most 3 times;
   feasible weighted least squares; with one test the weights do not matter);
4. **confidence intervals** from the Jacobian at the optimum, ``cov = s^2 (J^T J)^-1`` with
   ``s^2 = sum(r^2)/(N - p)`` (weighted), two-sided Student-t at ``confidence``; beside it the
   Newey-West (HAC) sandwich interval, and optionally a residual bootstrap (resampling each
   test's residuals, in blocks of ``bootstrap_block_s``, refitting;
   :mod:`workbench.identification.model_form`). A parameter whose relative
   half-width exceeds ``max_relative_ci`` is **practically unidentifiable**: it is held at its
   starting value and the others are refitted (one at a time, the worst first).

The Jacobian intervals assume independent residuals; on real bench data, whose residuals are
correlated in time (model error), they are optimistic: the HAC and block-bootstrap intervals
allow for that correlation, :mod:`workbench.identification.comparison` checks the model form.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from scipy import optimize, stats

from workbench.damper import DamperDesigns, simulate
from workbench.errors import InputError
from workbench.identification.bench import BenchTest, segments
from workbench.identification.convex import ConvexPass, convex_first_pass
from workbench.identification.model_form import hac_covariance, refit_bootstrap
from workbench.identification.parameters import (
    CalibrationParameter,
    apply_parameters,
    calibration_parameters,
)
from workbench.identification.reproduce import check_reproduced, progress_bar

__all__ = ["CalibrationResult", "calibrate", "WEIGHTINGS"]

WEIGHTINGS = ("per_test", "uniform")
_FD_STEP = 1e-5  # relative forward-difference step (least-squares iterations)
_FD_STEP_CENTRAL = 1e-2  # relative central-difference step (identifiability, intervals)
_TIE = 0.05
_REWEIGHTINGS = 3  # at most this many refits with re-estimated per-test weights
_WEIGHT_CHANGE = 0.10  # ... stopping when no weight changes by more than this fraction
_FAILED_RESIDUAL = 1e6  # weighted residual of a parameter set whose simulation did not converge


@dataclass
class CalibrationResult:
    """What :func:`calibrate` found.

    Attributes
    ----------
    estimates : pandas.DataFrame
        One row per requested parameter: name, unit, initial, first_pass, estimate, std_error,
        ci_low, ci_high, relative_ci (half-width / |estimate|), status ("identified" or
        "unidentifiable"), reason; hac_std_error, hac_ci_low, hac_ci_high (Newey-West);
        bootstrap columns if requested.
    values : dict name -> float
        Final value of each requested parameter (estimate, or the held starting value).
    identified : list of str
    correlation : pandas.DataFrame
        Correlation of the identified parameters' estimates.
    covariance : ndarray
        Covariance of the identified parameters (SI units), in the order of ``identified``.
    tests : pandas.DataFrame
        Per test: samples, peak force [N], RMS of the residuals [N] with the starting values,
        with the first-pass values in the quasi-static model and in the refinement's model,
        and with the fitted values, the mean residual [N], and ``residual_scale_sigma_N``, the
        sigma_test [N] the test's residuals are divided by in the fit (1 / weight).
    fitted : pandas.DataFrame
        Per used sample: test_id, t_s, x_m, v_m_s, measured, initial (starting values, dynamic),
        first pass (quasi-static with the convex estimates), fitted force and residual [N].
    convex : ConvexPass
    identifiability : pandas.DataFrame
        Singular values of the column-normalised weighted Jacobian at the start and the end.
    messages : list of str
        What was flagged and why, in order.
    design : DamperDesigns
        The calibrated design (batch of one).
    optimizer : dict
        Settings and counters of the refinement (solver, evaluations, status, time).
    start_choice : dict
        Where the refinement started: ``start`` ("first pass" or "starting values") and the
        weighted sums of squared residuals of both sets in the refinement's model at the
        starting weights (``cost_initial``, ``cost_first_pass``; NaN without a first pass).
    jacobian : ndarray, shape (N, len(identified))
        Jacobian of the weighted residuals at the optimum with respect to the identified
        parameters (SI units); ``weighted_residuals`` (N,) are the residuals it goes with.
    """

    estimates: pd.DataFrame
    values: dict
    identified: list
    correlation: pd.DataFrame
    covariance: np.ndarray
    tests: pd.DataFrame
    fitted: pd.DataFrame
    convex: ConvexPass
    identifiability: pd.DataFrame
    messages: list
    design: DamperDesigns
    optimizer: dict = field(default_factory=dict)
    start_choice: dict = field(default_factory=dict)
    jacobian: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    weighted_residuals: np.ndarray = field(default_factory=lambda: np.zeros(0))


class _Problem:
    """Residuals of the dynamic model on the bench samples, for any batch of parameter sets."""

    def __init__(self, design, tests, parameters, max_step, solver, skip_initial_s):
        self.design = design
        self.tests = tests
        self.solver = solver
        self.names = [p.name for p in parameters]
        self.slots = []  # (segment, residual positions, sample positions on the refined grid)
        self.test_of = []
        measured, velocities, t_used, x_used, v_used, test_used = [], [], [], [], [], []
        offset = 0
        for k, test in enumerate(tests):
            segs = segments(test, max_step=max_step)
            v = np.gradient(test.x, test.t) if test.v is None else test.v.copy()
            for seg in segs:
                v[seg.data_index] = seg.v
            velocities.append(v)
            t0 = test.t[0]
            for seg in segs:
                keep = test.t[seg.data_index] - t0 >= skip_initial_s
                if not keep.any():
                    continue
                idx = seg.data_index[keep]
                pos = np.arange(offset, offset + idx.size)
                offset += idx.size
                self.slots.append((seg, pos, seg.sample_index[keep]))
                measured.append(test.force[idx])
                t_used.append(test.t[idx])
                x_used.append(test.x[idx])
                v_used.append(v[idx])
                test_used.append(np.full(idx.size, k))
        if offset == 0:
            raise InputError(f"no samples left to fit after skip_initial_s = {skip_initial_s!r} s")
        self.velocities = velocities
        self.measured = np.concatenate(measured)
        self.t = np.concatenate(t_used)
        self.x = np.concatenate(x_used)
        self.v = np.concatenate(v_used)
        self.test_index = np.concatenate(test_used)
        self.n = offset
        self.simulations = 0
        self.bar = None  # a progress bar (tqdm) counting simulated samples, or None

    def forces(self, names, values, solver=None, design=None) -> tuple[np.ndarray, np.ndarray]:
        """Simulated force (n_sets, N) at the used samples, and a converged flag (n_sets,)."""
        values = np.atleast_2d(values)
        base = self.design if design is None else design
        designs = apply_parameters(base, names, values) if names else \
            apply_parameters(base, ["f_c"], np.repeat([[float(base.params["f_c"][0])]], len(values), 0))
        out = np.empty((values.shape[0], self.n))
        ok = np.ones(values.shape[0], dtype=bool)
        for seg, pos, sample_index in self.slots:
            res = simulate(designs, seg.excitation, solver or self.solver)
            out[:, pos] = res.force[:, sample_index]
            ok &= res.converged
            self.simulations += values.shape[0]
            if self.bar is not None:
                self.bar.update(values.shape[0] * pos.size)
        return out, ok


def _student(confidence, dof):
    return float(stats.t.ppf(0.5 + confidence / 2.0, max(dof, 1)))


def _normalised_svd(J):
    norms = np.linalg.norm(J, axis=0)
    safe = np.where(norms > 0, norms, 1.0)
    _, s, vt = np.linalg.svd(J / safe, full_matrices=False)
    return norms, s, vt


def _covariance(J, s2):
    """``s2 (J^T J)^-1`` through the SVD of the column-normalised J, nothing truncated.

    (A pseudo-inverse with the usual cut-off would silently drop a nearly null direction and
    report a finite, meaningless interval for collinear parameters.)
    """
    norms, s, vt = _normalised_svd(J)
    with np.errstate(divide="ignore"):
        inv = np.where(s > 0, 1.0 / s**2, np.inf)
    core = (vt.T * inv) @ vt
    core = np.where(np.isfinite(core), core, np.inf)
    return s2 * core / np.outer(norms, norms)


class _Fitter:
    def __init__(self, problem: _Problem, params: list[CalibrationParameter], values: dict):
        self.problem = problem
        self.params = {p.name: p for p in params}
        self.values = dict(values)  # current value of every requested parameter
        self.weights = np.ones(problem.n)
        self.nfev = 0
        self.njev = 0
        self._cache = {}

    # scaled coordinates ------------------------------------------------------------------
    def theta(self, names):
        return np.array([self.values[n] / self.params[n].scale for n in names])

    def bounds(self, names):
        lo = np.array([self.params[n].lower / self.params[n].scale for n in names])
        hi = np.array([self.params[n].upper / self.params[n].scale for n in names])
        return lo, hi

    def _full(self, names, thetas):
        """Rows of SI values of every requested parameter for scaled ``thetas`` of ``names``."""
        all_names = list(self.params)
        base = np.array([self.values[n] for n in all_names])
        rows = np.repeat(base[None, :], thetas.shape[0], axis=0)
        for j, n in enumerate(names):
            rows[:, all_names.index(n)] = thetas[:, j] * self.params[n].scale
        return all_names, rows

    def simulate(self, names, thetas):
        all_names, rows = self._full(names, np.atleast_2d(thetas))
        return self.problem.forces(all_names, rows)

    def residual_sets(self, names, thetas):
        F, ok = self.simulate(names, thetas)
        r = (F - self.problem.measured) * self.weights
        r[~ok] = _FAILED_RESIDUAL
        return r

    def reset_cache(self):
        self._cache = {}

    # least-squares callbacks -------------------------------------------------------------
    def fun(self, names):
        def f(theta):
            key = theta.tobytes()
            if key not in self._cache:
                self._cache = {key: self.residual_sets(names, theta[None, :])[0]}
            self.nfev += 1
            return self._cache[key]
        return f

    def jac_at(self, names, theta, central=False):
        """Jacobian of the weighted residuals in scaled parameters, and the residuals.

        Forward differences (one batch of p + 1 designs, relative step 1e-5), stepping inwards at
        an upper bound; ``central=True``: central differences (2p + 1 designs, relative step
        1e-2: truncation ~1e-4 relative, solver noise ~1e-8), one-sided where a step would leave
        the bounds. Parameters that enter only as a product get the same relative perturbation,
        so the same truncation error, and columns parallel to ~1e-8: what the identifiability
        check needs.
        """
        lo, hi = self.bounds(names)
        p = len(names)
        # relative steps: two parameters that enter only as a product get the same relative
        # perturbation, hence columns that differ only by the solver's tolerance (~1e-10 / h)
        h = (_FD_STEP_CENTRAL if central else _FD_STEP) * np.maximum(np.abs(theta), 1e-2)
        if central:
            up, down = theta + h <= hi, theta - h >= lo
            both = up & down
            sets = np.repeat(theta[None, :], 2 * p + 1, axis=0)
            # a step that would leave the bounds is not taken (its row stays at theta): outside
            # them a parameter has no meaning (a negative valve gain is no design at all)
            sets[1:p + 1] += np.diag(np.where(up, h, 0.0))
            sets[p + 1:] -= np.diag(np.where(down, h, 0.0))
            r = self.residual_sets(names, sets)
            fwd = (r[1:p + 1] - r[0]) / h[:, None]
            bwd = (r[0] - r[p + 1:]) / h[:, None]
            J = np.where(both[:, None], 0.5 * (fwd + bwd), np.where(up[:, None], fwd, bwd))
        else:
            h = np.where(theta + h > hi, -h, h)
            sets = np.repeat(theta[None, :], p + 1, axis=0)
            sets[1:] += np.diag(h)
            r = self.residual_sets(names, sets)
            J = (r[1:] - r[0]) / h[:, None]
        self._cache = {theta.tobytes(): r[0]}
        return J.T, r[0]

    def jac(self, names):
        def j(theta):
            self.njev += 1
            return self.jac_at(names, theta)[0]
        return j

    def fit(self, names, max_nfev):
        if not names:
            return None
        lo, hi = self.bounds(names)
        th0 = self.theta(names)
        span = np.where(np.isfinite(hi - lo), hi - lo, np.maximum(1.0, np.abs(th0)))
        th0 = np.clip(th0, lo + 1e-9 * span, hi - 1e-9 * span)
        sol = optimize.least_squares(self.fun(names), th0, jac=self.jac(names), bounds=(lo, hi),
                                     method="trf", x_scale=1.0, ftol=1e-10, xtol=1e-10, gtol=1e-10,
                                     max_nfev=max_nfev)
        for n, th in zip(names, sol.x):
            self.values[n] = float(th * self.params[n].scale)
        return sol


def _hold_collinear(names, J, tol, messages, held, stage):
    """Hold zero-effect and collinear parameters; returns the names that stay free."""
    names = list(names)
    norms = np.linalg.norm(J, axis=0)
    biggest = norms.max() if norms.size else 0.0
    for j in range(len(names) - 1, -1, -1):
        if biggest == 0.0 or norms[j] <= 1e-12 * biggest:
            n = names[j]
            held[n] = ("the simulated force at these samples does not depend on it "
                       "(zero Jacobian column)")
            messages.append(f"{n}: unidentifiable ({stage}): {held[n]}; held at its starting value")
    keep = [j for j, n in enumerate(names) if n not in held]
    names = [names[j] for j in keep]
    J = J[:, keep]
    while len(names) > 1:
        _, s, vt = _normalised_svd(J)
        if s[-1] >= tol * s[0]:
            break
        null = np.abs(vt[-1])
        top = null.max()
        group = [names[j] for j in np.flatnonzero(null >= 0.2 * top)]
        ties = [j for j in range(len(names)) if null[j] >= (1.0 - _TIE) * top]
        j = min(ties)  # the one listed first
        n = names[j]
        others = [g for g in group if g != n]
        held[n] = (f"collinear with {', '.join(others)} (smallest singular value of the "
                   f"normalised Jacobian {s[-1] / s[0]:.2e} of the largest < {tol:g}): the data "
                   f"determine only a combination of them")
        messages.append(f"{n}: unidentifiable ({stage}): {held[n]}; held at its starting value")
        keep = [k for k in range(len(names)) if k != j]
        names = [names[k] for k in keep]
        J = J[:, keep]
    return names


def _check_options(tests, weighting, confidence, max_relative_ci):
    if weighting not in WEIGHTINGS:
        raise InputError(f"weighting must be one of {WEIGHTINGS}, got {weighting!r}")
    if not (0.0 < confidence < 1.0):
        raise InputError(f"`0 < confidence < 1` must hold, got {confidence=}")
    if not (max_relative_ci > 0.0):
        raise InputError(f"`max_relative_ci > 0` must hold, got {max_relative_ci=}")
    if not tests:
        raise InputError("no bench tests to calibrate against")


def _weighted_costs(problem: _Problem, weights: np.ndarray, names, rows) -> tuple[np.ndarray, np.ndarray]:
    """Weighted sum of squared residuals of each parameter set in ``rows`` (one batch), and the
    simulated forces (n_sets, N) [N]; a set whose simulation did not converge costs ``inf``."""
    F, ok = problem.forces(names, rows)
    cost = np.sum(((F - problem.measured) * weights) ** 2, axis=1)
    return np.where(ok, cost, np.inf), F


def _choose_start(problem: _Problem, params, weights, convex: ConvexPass, first_pass: bool, messages):
    """The refinement's starting point: the better of the starting values and the first pass.

    Both sets are simulated with the refinement's own model (one batch of two designs) and
    compared by the weighted sum of squared residuals at the starting weights; the first pass
    wins ties. Returns the start values, the choice record, and the simulated force of the
    starting values and of the first-pass values (NaN without a first pass) [N], shape (N,).
    """
    names = [p.name for p in params]
    initial = {p.name: p.initial for p in params}
    clipped = {p.name: float(np.clip(convex.values[p.name], p.lower, p.upper)) for p in params}
    rows = np.array([[initial[n] for n in names], [clipped[n] for n in names]])
    if not first_pass:
        cost, F = _weighted_costs(problem, weights, names, rows[:1])
        return dict(initial), {"start": "starting values", "cost_initial": float(cost[0]),
                               "cost_first_pass": np.nan}, F[0], np.full(problem.n, np.nan)
    cost, F = _weighted_costs(problem, weights, names, rows)
    use_first = bool(cost[1] <= cost[0])
    choice = {"start": "first pass" if use_first else "starting values",
              "cost_initial": float(cost[0]), "cost_first_pass": float(cost[1])}
    if not use_first:
        messages.append(f"first pass: its values fit worse than the starting values in the {problem.solver} "
                        f"model (weighted sum of squares {cost[1]:.4g} against {cost[0]:.4g}); the "
                        "refinement starts from the starting values")
    return (clipped if use_first else dict(initial)), choice, F[0], F[1]


def _refine(fitter: _Fitter, problem: _Problem, names, initial, *, weighting, confidence,
            max_relative_ci, collinearity_tol, max_nfev, messages):
    """Steps 2-4 of the method: hold the structurally unidentifiable parameters, fit, re-weight,
    and hold the practically unidentifiable ones (worst first) until every interval is narrow.

    Returns (free names, held {name: reason}, least-squares solutions, singular values at the
    start, last (names, Jacobian, residuals))."""
    held: dict[str, str] = {}
    J0, _ = fitter.jac_at(names, fitter.theta(names), central=True)
    _, s_start, _ = _normalised_svd(J0)
    free = _hold_collinear(names, J0, collinearity_tol, messages, held, "at the start")
    for n in held:
        fitter.values[n] = initial[n]
    sols = []
    final_jacobian = ([], None, None)
    while True:
        sols += _fit_and_reweight(fitter, problem, free, weighting, max_nfev)
        if not free:
            break
        J, r = fitter.jac_at(free, fitter.theta(free), central=True)
        final_jacobian = (list(free), J, r)
        again = _hold_collinear(free, J, collinearity_tol, messages, held, "at the optimum")
        if len(again) < len(free):
            for n in held:
                fitter.values[n] = initial[n]
            free = again
            continue
        worst, rel = _widest_interval(fitter, problem, free, J, r, confidence)
        if rel > max_relative_ci:
            n = free[worst]
            held[n] = (f"{confidence:.0%} interval half-width {rel:.0%} of the estimate "
                       f"exceeds max_relative_ci = {max_relative_ci:.0%}")
            messages.append(f"{n}: unidentifiable (practically): {held[n]}; held at its starting "
                            "value and the rest refitted")
            fitter.values[n] = initial[n]
            free = [f for f in free if f != n]
            continue
        break
    return free, held, sols, s_start, final_jacobian


def _fit_and_reweight(fitter: _Fitter, problem: _Problem, free, weighting, max_nfev) -> list:
    """One fit; with per-test weighting, re-estimate the weights and refit until they settle."""
    sols = []
    sol = fitter.fit(free, max_nfev)
    if sol is not None:
        sols.append(sol)
    if weighting != "per_test":
        return sols
    n_tests = len(problem.tests)
    for _ in range(_REWEIGHTINGS):
        F, _ = fitter.simulate([], np.zeros((1, 0)))
        r = F[0] - problem.measured
        sig = np.array([np.sqrt(np.mean(r[problem.test_index == k] ** 2)) for k in range(n_tests)])
        sig = np.maximum(sig, 1e-9 * max(t.peak_force for t in problem.tests))
        new_weights = 1.0 / sig[problem.test_index]
        change = float(np.max(np.abs(new_weights / fitter.weights - 1.0)))
        fitter.weights = new_weights
        if change <= _WEIGHT_CHANGE:
            break  # the weights have settled: the last fit stands (the scale is irrelevant)
        sol = fitter.fit(free, max_nfev)
        if sol is not None:
            sols.append(sol)
    return sols


def _widest_interval(fitter: _Fitter, problem: _Problem, free, J, r, confidence) -> tuple[int, float]:
    """Index and relative half-width of the widest interval of the free parameters."""
    dof = problem.n - len(free)
    s2 = float(r @ r) / max(dof, 1)
    cov_theta = _covariance(J, s2)
    scales = np.array([fitter.params[n].scale for n in free])
    std = np.sqrt(np.diag(cov_theta)) * scales
    est = np.array([fitter.values[n] for n in free])
    rel = _student(confidence, dof) * std / np.maximum(np.abs(est), 1e-300)
    worst = int(np.argmax(rel))
    return worst, float(rel[worst])


def _final_statistics(fitter: _Fitter, problem: _Problem, free, final_jacobian):
    """Covariance and HAC covariance [SI], residual variance, degrees of freedom, end singular
    values, and the weighted Jacobian [SI] and residuals."""
    if not free:
        r = fitter.residual_sets([], np.zeros((1, 0)))[0]
        return (np.zeros((0, 0)), np.zeros((0, 0)), float(r @ r) / max(problem.n, 1), problem.n, np.array([]),
                np.zeros((problem.n, 0)), r)
    names_j, J, r = final_jacobian
    if names_j != free:  # pragma: no cover - the loop always ends on the final free set
        J, r = fitter.jac_at(free, fitter.theta(free), central=True)
    dof = problem.n - len(free)
    s2 = float(r @ r) / max(dof, 1)
    scales = np.array([fitter.params[n].scale for n in free])
    cov = _covariance(J, s2) * np.outer(scales, scales)
    _, s_end, _ = _normalised_svd(J)
    J_si = J / scales
    return cov, hac_covariance(J_si, r, problem.test_index), s2, dof, s_end, J_si, r


def _estimates_table(params, convex: ConvexPass, values, free, held, cov, hac, tq, boot, confidence):
    std = np.sqrt(np.diag(cov)) if free else np.array([])
    hac_std = np.sqrt(np.diag(hac)) if free else np.array([])
    rows = []
    for p in params:
        row = {"parameter": p.name, "unit": p.unit, "initial": p.initial,
               "first_pass": convex.values[p.name] if convex.estimated.get(p.name) else np.nan,
               "estimate": values[p.name]}
        if p.name in free:
            j = free.index(p.name)
            row.update(std_error=std[j], ci_low=values[p.name] - tq * std[j],
                       ci_high=values[p.name] + tq * std[j],
                       relative_ci=tq * std[j] / abs(values[p.name]),
                       status="identified", reason="", hac_std_error=hac_std[j],
                       hac_ci_low=values[p.name] - tq * hac_std[j], hac_ci_high=values[p.name] + tq * hac_std[j])
            if boot is not None:
                q = np.quantile(boot[:, j], [0.5 - confidence / 2, 0.5 + confidence / 2])
                row.update(bootstrap_ci_low=q[0], bootstrap_ci_high=q[1],
                           bootstrap_std=float(np.std(boot[:, j], ddof=1)))
        else:
            row.update(std_error=np.nan, ci_low=np.nan, ci_high=np.nan, relative_ci=np.nan,
                       status="unidentifiable", reason=held.get(p.name, ""), hac_std_error=np.nan,
                       hac_ci_low=np.nan, hac_ci_high=np.nan)
            if boot is not None:
                row.update(bootstrap_ci_low=np.nan, bootstrap_ci_high=np.nan, bootstrap_std=np.nan)
        rows.append(row)
    return pd.DataFrame(rows)


def _rms(a) -> float:
    return float(np.sqrt(np.mean(a**2)))


def _series_and_tests(fitter: _Fitter, problem: _Problem, names, convex: ConvexPass, F_init, F_first):
    """Per-sample series and per-test summary (forces and RMS in N)."""
    tests = problem.tests
    F_fit = fitter.simulate([], np.zeros((1, 0)))[0][0]
    F_qs = problem.forces(names, np.array([[convex.values[n] for n in names]]), solver="quasi_static")[0][0]
    fitted = pd.DataFrame({
        "test_id": [tests[k].test_id for k in problem.test_index], "t_s": problem.t, "x_m": problem.x,
        "v_m_s": problem.v, "force_measured_N": problem.measured, "force_initial_N": F_init,
        "force_first_pass_N": F_qs, "force_fitted_N": F_fit, "residual_N": F_fit - problem.measured,
    })
    trows = []
    for k, test in enumerate(tests):
        m = problem.test_index == k
        meas = problem.measured[m]
        res = F_fit[m] - meas
        trows.append({"test_id": test.test_id, "samples_fitted": int(m.sum()),
                      "velocity_amplitude_m_s": test.velocity_amplitude,
                      "peak_force_N": test.peak_force, "time_source": test.time_source,
                      "rms_initial_N": _rms(F_init[m] - meas),
                      "rms_first_pass_quasi_static_N": _rms(F_qs[m] - meas),
                      f"rms_first_pass_{problem.solver}_N": _rms(F_first[m] - meas),
                      "rms_fitted_N": _rms(res),
                      "mean_residual_N": float(np.mean(res)),
                      "residual_scale_sigma_N": float(1.0 / fitter.weights[m][0])})
    return fitted, pd.DataFrame(trows)


def calibrate(design: DamperDesigns, tests: list[BenchTest], parameters, *, max_step: float = 1e-4,
              solver: str = "dynamic", weighting: str = "per_test", confidence: float = 0.95,
              max_relative_ci: float = 0.5, collinearity_tol: float = 1e-6,
              skip_initial_s: float = 0.0, bootstrap: int = 0, seed: int | None = None,
              max_nfev: int = 50, first_pass: bool = True, bootstrap_block_s: float = 0.0) -> CalibrationResult:
    """Identify ``parameters`` of ``design`` from bench ``tests`` (method in the module docstring).

    Parameters
    ----------
    design : DamperDesigns
        Starting design (batch of one): every parameter not calibrated keeps its value.
    tests : list of BenchTest
        The bench records (:func:`workbench.identification.read_bench_csv`).
    parameters : list of names, mapping name -> {initial, lower, upper}, or list of
        CalibrationParameter
        What to identify (:func:`workbench.identification.calibration_parameters`).
    max_step : float
        Largest time step of the dynamic simulation [s] (samples are refined to it).
    solver : {"dynamic", "quasi_static"}
        Model of the refinement (the design note's dynamic model by default).
    weighting : {"per_test", "uniform"}
        ``"per_test"``: each test weighted by 1/sigma_test, re-estimated from its residual RMS
        (start: 1 % of its peak force); ``"uniform"``: every sample weight 1 (the tests with
        the largest forces dominate).
    confidence : float
        Level of the intervals (two-sided), e.g. 0.95.
    max_relative_ci : float
        Interval half-width / |estimate| above which a parameter is unidentifiable.
    collinearity_tol : float
        Smallest-to-largest singular value of the column-normalised Jacobian below which the
        columns count as collinear.
    skip_initial_s : float
        Samples in the first ``skip_initial_s`` seconds of each test are simulated but not fitted
        (the model starts from P = 0) [s].
    bootstrap : int
        Number of residual-bootstrap refits (0: Jacobian intervals only).
    seed : int, optional
        Seed of the bootstrap.
    max_nfev : int
        Evaluation budget of each least-squares refinement.
    first_pass : bool
        Run the convex first pass (else start from the initial values).
    bootstrap_block_s : float
        Length of the bootstrap's resampled blocks of residuals [s] (0: one sample each).

    Returns
    -------
    CalibrationResult
    """
    _check_options(tests, weighting, confidence, max_relative_ci)
    started = time.perf_counter()
    if parameters and isinstance(next(iter(parameters)), CalibrationParameter):
        params = list(parameters)
    else:
        params = calibration_parameters(design, parameters)
    with progress_bar(tests, "splines of the records") as bar:
        return _calibrate(design, tests, params, bar, max_step=max_step, solver=solver, weighting=weighting,
                          confidence=confidence, max_relative_ci=max_relative_ci,
                          collinearity_tol=collinearity_tol, skip_initial_s=skip_initial_s, bootstrap=bootstrap,
                          seed=seed, max_nfev=max_nfev, first_pass=first_pass,
                          bootstrap_block_s=bootstrap_block_s, started=started)


def _calibrate(design, tests, params, bar, *, max_step, solver, weighting, confidence, max_relative_ci,
               collinearity_tol, skip_initial_s, bootstrap, seed, max_nfev, first_pass, bootstrap_block_s,
               started) -> CalibrationResult:
    """:func:`calibrate` after its checks, with its progress ``bar`` (:func:`~.reproduce.progress_bar`)."""
    problem = _Problem(design, tests, params, max_step, solver, skip_initial_s)
    problem.bar = bar
    names = [p.name for p in params]
    initial = {p.name: p.initial for p in params}
    messages: list[str] = []

    # 1. convex first pass, and the better of it and the starting values ---------------------
    weights0 = [1.0 / max(t.peak_force, 1e-9) for t in tests]
    bar.set_postfix_str("convex first pass")
    if first_pass:
        convex = convex_first_pass(design, tests, problem.velocities, params, weights0)
        messages += [f"first pass: {n}" for n in convex.notes]
    else:
        convex = ConvexPass(dict(initial), {n: False for n in names}, pd.DataFrame(), ["not run"])
    if weighting == "per_test":
        weights = np.asarray(weights0)[problem.test_index] * 100.0  # ~1/(1 % of peak) to start
    else:
        weights = np.ones(problem.n)
    start, choice, F_init, F_first = _choose_start(problem, params, weights, convex, first_pass, messages)
    fitter = _Fitter(problem, params, start)
    fitter.weights = weights

    # 2-4. identifiability, refinement, re-weighting, intervals -----------------------------
    bar.set_postfix_str("refinement (least squares)")
    free, held, sols, s_start, final_jacobian = _refine(
        fitter, problem, names, initial, weighting=weighting, confidence=confidence,
        max_relative_ci=max_relative_ci, collinearity_tol=collinearity_tol, max_nfev=max_nfev,
        messages=messages)
    cov, hac, s2, dof, s_end, J_si, r_w = _final_statistics(fitter, problem, free, final_jacobian)
    blocks = [max(1, int(round(bootstrap_block_s / float(np.median(np.diff(t.t)))))) for t in tests]
    bar.set_postfix_str(f"bootstrap ({bootstrap} refits)" if bootstrap and free else "intervals")
    boot = refit_bootstrap(fitter, free, problem, bootstrap, seed, max_nfev, blocks) if bootstrap and free else None
    estimates = _estimates_table(params, convex, fitter.values, free, held, cov, hac, _student(confidence, dof),
                                 boot, confidence)
    if free:
        d = np.sqrt(np.diag(cov))
        corr = pd.DataFrame(cov / np.outer(d, d), index=free, columns=free)
    else:
        corr = pd.DataFrame()
    fitted, tests_df = _series_and_tests(fitter, problem, names, convex, F_init, F_first)
    check_reproduced(tests, tests_df, fitter, names, initial, first_pass, solver)
    ident = pd.DataFrame({
        "where": ["start"] * len(s_start) + ["optimum"] * len(s_end),
        "index": list(range(1, len(s_start) + 1)) + list(range(1, len(s_end) + 1)),
        "singular_value_relative": list(s_start / s_start[0]) + (list(s_end / s_end[0]) if len(s_end) else []),
        "parameters": [", ".join(names)] * len(s_start) + [", ".join(free)] * len(s_end),
    })
    final_design = apply_parameters(design, names, np.array([[fitter.values[n] for n in names]]))
    last = sols[-1] if sols else None
    optimizer = {
        "first_pass_solver": "CLARABEL (through cvxpy)" if first_pass else "none",
        "refinement": f"scipy.optimize.least_squares(method='trf'), {solver} model, "
                      f"forward-difference Jacobian by batch simulation, max_step {max_step:g} s",
        "function_evaluations": fitter.nfev, "jacobian_evaluations": fitter.njev,
        "simulated_designs": problem.simulations, "status": None if last is None else int(last.status),
        "message": "" if last is None else str(last.message), "residual_variance": s2,
        "samples": problem.n, "degrees_of_freedom": dof, "seconds": time.perf_counter() - started,
        "bootstrap": int(bootstrap) if free else 0, "bootstrap_block_samples": blocks,
        "solver": solver, "max_step": max_step,
    }
    return CalibrationResult(estimates, dict(fitter.values), list(free), corr, cov, tests_df,
                             fitted, convex, ident, messages, final_design, optimizer, choice, J_si, r_w)


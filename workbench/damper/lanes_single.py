"""The single-pressure histories (the paper's dynamic form, with the storage term, and the quasi-static
one) with designs in the vector unit's lanes: ``LANES`` designs advance through each time step together.

The physics and the step are those of :mod:`workbench.damper.solvers` (the scalar kernel, kept as the
reference): the same residual (``solvers._laws`` over ``oil._laws`` with the polynomial exp and log of
:mod:`workbench.damper.vmath` instead of the math library's, which LLVM cannot vectorise), the same
Newton guess, BDF2 history and bracketed Newton on ``u = sqrt(P)``. What differs is the control flow:
the lanes iterate in lockstep, each lane the scalar iteration written as selects (the bracket's
update, the bisection and doubling where Newton leaves the bracket, the test of ``u = 0``, the two
ends of the iteration); a lane that has finished keeps its result while the others go on. A lane not
finished after ``_LOCKSTEP_ITER`` evaluations is solved again from its guess by the scalar solver. On
every path the lockstep takes the two kernels do the same arithmetic (up to the last bits of exp, log
and the fused multiply-adds) but one: the BDF2 history's S at the step's result is taken to first order
from the last point evaluated (``S + kappa dP``, as the two-chamber kernels take it), where the scalar
kernel evaluates it again (two logs per step).

Whether a sample extends or compresses the damper is a property of the excitation, the same for
every lane: the residual's branch on it is uniform. The quasi-static kernel is the dynamic one with
the storage term a compile-time zero (no logs, no history).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from workbench.damper import chambers, oil, orifices, solvers, valve, vmath
from workbench.damper.lanes import LANES
from workbench.damper.model import IDX, LIFT_P, LIFT_S

_LOCKSTEP_ITER = 8  # evaluations in lockstep before a lane goes to the scalar solver
_TOL = solvers._TOL
_FASTMATH = vmath.FASTMATH | {"arcp"}  # as lanes.py: a / b may become a * (1 / b)

_A_ANN, _A_ROD, _A_BORE, _TRAVEL = IDX["A_ann"], IDX["A_rod"], IDX["A_bore"], IDX["travel"]
_P0, _EPS0, _BE0, _LG, _WMAX, _FRIC = IDX["P0"], IDX["eps0"], IDX["beta_e0"], IDX["lift_gain"], IDX["max_lift"], \
    IDX["f_c"]

# rows of the lanes' state array (state: 0 iterating, 1 done); the per-design statistics are rows too
# (float counts, exact below 2^53), so that the per-sample bookkeeping is vector code as well
(_Z_U1, _Z_U2, _Z_U3, _Z_U4, _Z_S1, _Z_S2, _Z_U, _Z_LO, _Z_HI, _Z_ZT, _Z_STATE, _Z_EVALS, _Z_KEXT, _Z_DISP, _Z_VOL,
 _Z_HIST, _Z_GUESS, _Z_RES, _Z_K_OPEN, _Z_K_COV, _Z_SPAN_LO, _Z_SPAN_HI, _Z_FORCE, _Z_IT_ALL, _Z_IT_TOP,
 _Z_OK, _Z_S_NEW) = range(27)
_ROWS = 27

_viscosity, _dlnmu, _beta, _density, _kappa, _storage = oil._laws(
    vmath.exp, vmath.log, numba.njit(inline="always", error_model="numpy"))
_residual = solvers._laws(_viscosity, _dlnmu, _density, _kappa, _storage)


@numba.njit(inline="always", error_model="numpy")
def _newton_iteration(z, c, k, ext, a0, dt, dynamic):
    """One iteration of lane k of solvers._solve_step, as selects: a lane that is no longer iterating
    keeps its values."""
    u = z[_Z_U, k]
    r, dr, S, kappa = _residual(u, c, ext, z[_Z_KEXT, k], z[_Z_DISP, k], z[_Z_VOL, k] if dynamic else 0.0, a0,
                                z[_Z_HIST, k], dt)
    zero = u == 0.0
    at_zero = zero & (r >= 0.0)  # no pressure can build: P = 0
    zt = (z[_Z_ZT, k] != 0.0) | zero
    neg = r < 0.0
    lo = u if neg else z[_Z_LO, k]
    hi = z[_Z_HI, k] if neg else u
    un = u - r / dr if dr > 0.0 else -1.0
    newton = (lo < un) & (un < hi)
    bounded = hi < math.inf
    alt = 0.0 if ((un <= lo) & (lo == 0.0) & (not zt)) else (0.5 * (lo + hi) if bounded else 2.0 * u + 1.0)
    un = un if newton else alt
    du = abs(un - u)
    scale = un if un > 1.0 else 1.0
    conv = (du <= _TOL * scale) | (bounded & (hi - lo <= _TOL * (hi if hi > 1.0 else 1.0)))
    quad = newton & (5.0 * du * du <= _TOL * scale * scale) & (
        (valve.table_lift(u * u, c, LIFT_P, LIFT_S)[0] <= c[_WMAX])
        == (valve.table_lift(un * un, c, LIFT_P, LIFT_S)[0] <= c[_WMAX])) & (
        valve.table_segment(u * u, c, LIFT_P) == valve.table_segment(un * un, c, LIFT_P))
    live = z[_Z_STATE, k] == 0.0
    finish = live & (at_zero | conv | quad)
    res = 0.0 if at_zero else un
    z[_Z_RES, k] = res if finish else z[_Z_RES, k]
    if dynamic:  # S at the result to first order from the point evaluated (dS/dP = kappa; the step is
        # quadratically small: the error kappa' dP^2 / 2 is below 1e-16 of S), instead of two more logs
        z[_Z_S_NEW, k] = S + kappa * (res * res - u * u) if finish else z[_Z_S_NEW, k]
    z[_Z_EVALS, k] += 1.0 if live else 0.0
    z[_Z_STATE, k] = 1.0 if finish else z[_Z_STATE, k]
    on = live & (not finish)
    z[_Z_U, k] = un if on else u
    z[_Z_LO, k] = lo if on else z[_Z_LO, k]
    z[_Z_HI, k] = hi if on else z[_Z_HI, k]
    z[_Z_ZT, k] = (1.0 if zt else 0.0) if on else z[_Z_ZT, k]


@numba.njit(inline="always", error_model="numpy")
def _start(z, c, k, i, p_initial, positions, diameters, outlet_area, d0_area, cd1, partial, literal, dynamic):
    """Lane k (design i) at the first sample; returns the holes' span (lo, hi)."""
    u0 = math.sqrt(p_initial[i])
    z[_Z_U1, k] = z[_Z_U2, k] = z[_Z_U3, k] = z[_Z_U4, k] = u0
    if dynamic:
        z[_Z_S1, k] = z[_Z_S2, k] = oil.storage_integral(p_initial[i] + c[_P0], c[_EPS0], c[_P0], c[_BE0])
    # outside the holes' span the extension network is a constant of the design: computed once
    lo, hi = orifices._hole_span(positions[i], diameters[i])
    z[_Z_K_OPEN, k] = solvers._extension_coefficient(lo - 1.0, positions[i], diameters[i], partial, cd1[i],
                                                     outlet_area[i], d0_area[i], literal)
    z[_Z_K_COV, k] = solvers._extension_coefficient(hi + 1.0, positions[i], diameters[i], partial, cd1[i],
                                                    outlet_area[i], d0_area[i], literal)
    return lo, hi


@numba.njit(inline="always", error_model="numpy")
def _predict(z, C, k, j, ext, xj, vj, co, bdf, dynamic):
    """Lane k at the start of sample j: displaced flow, volume, BDF2 history, the Newton guess (as
    solvers._history_fused) and a fresh bracket."""
    half = 0.5 * C[_TRAVEL, k]
    if ext:
        z[_Z_DISP, k] = C[_A_ANN, k] * vj
        z[_Z_VOL, k] = C[_A_ANN, k] * (half - xj)
    else:
        z[_Z_DISP, k] = C[_A_ROD, k] * (-vj)
        z[_Z_VOL, k] = C[_A_ANN, k] * (half - xj) + C[_A_BORE, k] * (half + xj)
    z[_Z_HIST, k] = bdf[j, 1] * z[_Z_S1, k] - bdf[j, 2] * z[_Z_S2, k] if dynamic else 0.0
    guess = co[j, 0] * z[_Z_U1, k] + co[j, 1] * z[_Z_U2, k] + co[j, 2] * z[_Z_U3, k] + co[j, 3] * z[_Z_U4, k]
    z[_Z_GUESS, k] = guess
    z[_Z_U, k] = guess if guess > 0.0 else 0.0
    z[_Z_LO, k] = 0.0
    z[_Z_HI, k] = math.inf
    z[_Z_ZT, k] = 0.0
    z[_Z_STATE, k] = 0.0
    z[_Z_EVALS, k] = 0.0


@numba.njit(inline="always", error_model="numpy")
def _extension(z, g, L, used, xj, positions, diameters, outlet_area, d0_area, cd1, partial, literal):
    """The extension network's Cd1 A_eff of every lane at xj: outside the holes' span a constant of the
    design (a vector select), inside it evaluated lane by lane."""
    inside = 0
    for k in range(L):  # vectorised
        z[_Z_KEXT, k] = z[_Z_K_OPEN, k] if xj < z[_Z_SPAN_LO, k] else z[_Z_K_COV, k]
        inside += (xj >= z[_Z_SPAN_LO, k]) & (xj <= z[_Z_SPAN_HI, k])
    if inside > 0:
        for k in range(L):
            if (xj >= z[_Z_SPAN_LO, k]) & (xj <= z[_Z_SPAN_HI, k]):
                i = g * L + min(k, used - 1)
                z[_Z_KEXT, k] = solvers._extension_coefficient(xj, positions[i], diameters[i], partial, cd1[i],
                                                               outlet_area[i], d0_area[i], literal)


@numba.njit(inline="always", error_model="numpy")
def _finish(z, c, k, ext, fs, dynamic):
    """Lane k after its step: the force (eqs. 1-2), the guess's history, the statistics, S for BDF2."""
    u = z[_Z_RES, k]
    z[_Z_U4, k] = z[_Z_U3, k]
    z[_Z_U3, k] = z[_Z_U2, k]
    z[_Z_U2, k] = z[_Z_U1, k]
    z[_Z_U1, k] = u
    force = (c[_A_ANN] if ext else -c[_A_ROD]) * (u * u) + c[_FRIC] * fs
    z[_Z_FORCE, k] = force
    z[_Z_IT_ALL, k] += z[_Z_EVALS, k]
    z[_Z_IT_TOP, k] = z[_Z_EVALS, k] if z[_Z_EVALS, k] > z[_Z_IT_TOP, k] else z[_Z_IT_TOP, k]
    z[_Z_OK, k] = z[_Z_OK, k] if math.isfinite(force) else 0.0  # never a silent NaN
    if dynamic:
        z[_Z_S2, k] = z[_Z_S1, k]
        z[_Z_S1, k] = z[_Z_S_NEW, k]


@numba.njit(inline="always", error_model="numpy")
def _group(g, L, t, x, v, friction_sign, positions, diameters, outlet_area, d0_area, cd1, partial, literal, consts,
           p_initial, j0, P, F, it_max, it_sum, ok, co, bdf, dynamic):
    """Designs g L ... g L + L - 1 (a last partial group repeats its last design, not stored) through
    every sample, as solvers._history_fused does one design."""
    n, nk = consts.shape
    m = t.shape[0]
    used = min(L, n - g * L)  # lane k holds design g L + min(k, used - 1)
    C = np.empty((nk, LANES))  # the constants, lane-contiguous: C[:, k] is lane k's row
    for k in range(L):
        for q in range(nk):
            C[q, k] = consts[g * L + min(k, used - 1), q]
    z = np.zeros((_ROWS, LANES))
    for k in range(L):
        i = g * L + min(k, used - 1)
        z[_Z_OK, k] = 1.0
        z[_Z_SPAN_LO, k], z[_Z_SPAN_HI, k] = _start(z, C[:, k], k, i, p_initial, positions, diameters, outlet_area,
                                                    d0_area, cd1, partial, literal, dynamic)
        if dynamic and j0 == 0 and k < used:
            P[i, 0] = p_initial[i]
            F[i, 0] = (C[_A_ANN, k] if v[0] >= 0.0 else -C[_A_ROD, k]) * p_initial[i] + C[_FRIC, k] * friction_sign[0]
    for j in range(1 if dynamic else 0, m):
        ext = v[j] >= 0.0  # the same for every lane
        xj = x[j]
        dt = t[j] - t[j - 1] if dynamic else 1.0
        a0 = bdf[j, 0] if dynamic else 1.0
        if ext:
            _extension(z, g, L, used, xj, positions, diameters, outlet_area, d0_area, cd1, partial, literal)
        for k in range(L):  # vectorised
            _predict(z, C, k, j, ext, xj, v[j], co, bdf, dynamic)
        for _ in range(_LOCKSTEP_ITER):
            for k in range(L):  # vectorised: the transcendental functions inline, the branches selects
                _newton_iteration(z, C[:, k], k, ext, a0, dt, dynamic)
            busy = 0
            for k in range(L):
                busy += z[_Z_STATE, k] == 0.0
            if busy == 0:
                break
        for k in range(L):  # the lanes that left the lockstep
            if z[_Z_STATE, k] != 1.0:
                u, more, conv = solvers._solve_step(z[_Z_GUESS, k], C[:, k], ext, z[_Z_KEXT, k], z[_Z_DISP, k],
                                                    z[_Z_VOL, k] if dynamic else 0.0, a0, z[_Z_HIST, k], dt)
                z[_Z_RES, k] = u
                if dynamic:
                    z[_Z_S_NEW, k] = _storage(u * u + C[_P0, k], C[_EPS0, k], C[_P0, k], C[_BE0, k])
                z[_Z_EVALS, k] += more
                z[_Z_OK, k] = z[_Z_OK, k] if conv else 0.0
        fs = friction_sign[j]
        for k in range(L):  # vectorised
            _finish(z, C[:, k], k, ext, fs, dynamic)
        if j >= j0:
            for k in range(used):
                P[g * L + k, j - j0] = z[_Z_RES, k] * z[_Z_RES, k]
                F[g * L + k, j - j0] = z[_Z_FORCE, k]
    for k in range(used):
        i = g * L + k
        it_max[i] = int(z[_Z_IT_TOP, k])
        it_sum[i] = int(z[_Z_IT_ALL, k])
        ok[i] = z[_Z_OK, k] != 0.0


@numba.njit(cache=True, parallel=True, fastmath=_FASTMATH, error_model="numpy")
def _history_dynamic(t, x, v, friction_sign, positions, diameters, outlet_area, d0_area, cd1, partial, literal,
                     consts, p_initial, j0, P, F, it_max, it_sum, ok, lanes):
    """As :func:`workbench.damper.solvers._history_fused` with ``dynamic=True`` (the other arguments the
    same), ``lanes`` designs at a time (an argument, not the constant: see lanes._history)."""
    n = consts.shape[0]
    co = solvers._guess_coefficients(t, True)
    bdf = chambers._step_coefficients(t)  # a0, 1 + w, w^2 / (1 + w) of solvers._bdf2
    L = min(LANES, lanes)
    for g in numba.prange((n + L - 1) // L):
        _group(g, L, t, x, v, friction_sign, positions, diameters, outlet_area, d0_area, cd1, partial, literal,
               consts, p_initial, j0, P, F, it_max, it_sum, ok, co, bdf, True)


@numba.njit(cache=True, parallel=True, fastmath=_FASTMATH, error_model="numpy")
def _history_quasi_static(t, x, v, friction_sign, positions, diameters, outlet_area, d0_area, cd1, partial, literal,
                          consts, p_initial, j0, P, F, it_max, it_sum, ok, lanes):
    """As :func:`_history_dynamic` for ``dynamic=False``: no storage term."""
    n = consts.shape[0]
    co = solvers._guess_coefficients(t, False)
    bdf = np.zeros((0, 3))
    L = min(LANES, lanes)
    for g in numba.prange((n + L - 1) // L):
        _group(g, L, t, x, v, friction_sign, positions, diameters, outlet_area, d0_area, cd1, partial, literal,
               consts, p_initial, j0, P, F, it_max, it_sum, ok, co, bdf, False)

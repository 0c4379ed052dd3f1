"""The two-chamber history kernel with designs in the vector unit's lanes: ``LANES`` designs advance
through each time step together, so that one vector instruction does the work of ``LANES`` scalar ones.

The physics and the step are those of :mod:`workbench.damper.chambers` (the scalar kernel, kept as
the reference): the same residual and Jacobian (``chambers._laws`` with the polynomial exp and log
of :mod:`workbench.damper.vmath` instead of the math library's, which LLVM cannot vectorise), the
same predictor, floor active set, convergence test and accepted last step. What differs is the
control flow. The lanes iterate Newton in lockstep, each with the full Newton step (the scalar
kernel's line search at ``lambda = 1``); a lane that has converged keeps its result while the others
go on (a select, not a branch). A lane whose full step does not lower the merit (where the scalar
kernel would halve the step), or that has not converged after ``_LOCKSTEP_ITER`` evaluations, is
solved again from its predictor by the scalar step (Newton with line search, Gauss-Seidel behind it):
on the paths the lockstep takes the two kernels do the same arithmetic, elsewhere the scalar's.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from workbench.damper import chambers, orifices, valve, vmath
from workbench.damper.model import IDX, LIFT_P, LIFT_S

LANES = 8  # float64 lanes of an AVX-512 register (two AVX2 registers)
_LOCKSTEP_ITER = 8  # evaluations in lockstep before a lane goes to the scalar step

_A_ANN, _A_BORE, _TRAVEL, _P0 = IDX["A_ann"], IDX["A_bore"], IDX["travel"], IDX["P0"]
_CC, _FC, _RP, _LG, _WMAX = IDX["check_crack"], IDX["foot_crack"], IDX["relief_pressure"], IDX["lift_gain"], \
    IDX["max_lift"]
_FLOOR, _PT, _FRIC = IDX["p_floor"], IDX["p_transition"], IDX["f_c"]
_TOL = chambers._TOL
# vmath's flags and reciprocals: a / b may become a * (1 / b), so that the four valve hinges' divisions by
# p_transition and the Newton step's two by det become one each (divisions bound the kernel)
_FASTMATH = vmath.FASTMATH | {"arcp"}

# rows of the lanes' state array in _history (state: 0 iterating, 1 done, 2 to the scalar step)
(_Z_PE, _Z_PC, _Z_PE2, _Z_PC2, _Z_PE3, _Z_PC3, _Z_PE4, _Z_PC4, _Z_SE1, _Z_SC1, _Z_SE2, _Z_SC2, _Z_GE, _Z_GC, _Z_CUR_E,
 _Z_CUR_C, _Z_HE, _Z_HC, _Z_M0, _Z_EVALS, _Z_KROD, _Z_K_OPEN, _Z_K_COV, _Z_STATE) = range(24)
_ROWS = 24

_oil, _storage, _system = chambers._laws(vmath.exp, vmath.log, vmath.log1p)
# the scalar kernel's S (the math library's logs), inlined as the start of a lane always had it (the
# scalar kernel calls its own): the same bits
_scalar_storage = chambers._laws(math.exp, math.log, math.log1p)[1]


@numba.njit(inline="always", error_model="numpy")
def _crosses(z, dz, lo, hi):
    """chambers._crosses without branches."""
    w = z + dz
    return ((w if w > z else z) >= lo) & ((w if w < z else z) <= hi)


@numba.njit(inline="always", error_model="numpy")
def _step_error(pe, pc, de, dc, c):
    """chambers._step_error without branches: the same estimate, inf where that one returns inf."""
    pt = c[_PT]
    bad = (_crosses(pc - pe - c[_CC], dc - de, 0.0, pt) | _crosses(-pc - c[_FC], -dc, 0.0, pt)
           | _crosses(pe - c[_RP], de, 0.0, pt) | _crosses(pc - c[_RP], dc, 0.0, pt)
           | valve.lift_bend_crossed(pc, dc, c, LIFT_P, LIFT_S, c[_WMAX]))
    # the three orifice drops, written out (a loop over a tuple indexes it at run time: not vectorised)
    ae, ad, ac = abs(pe), abs(pe - pc), abs(pc)
    bad = bad | ((ae < abs(de)) & (ae > pt)) | ((ad < abs(de - dc)) & (ad > pt)) | ((ac < abs(dc)) & (ac > pt))
    # the five quotients over one common denominator: one division (the divisions bound the kernel)
    b1 = 2.0 * (ae if ae > pt else pt)
    b2 = 2.0 * (ad if ad > pt else pt)
    b3 = 2.0 * (ac if ac > pt else pt)
    b4 = pe + c[_P0]
    b5 = pc + c[_P0]
    d2 = (de - dc) * (de - dc)
    b12 = b1 * b2
    b45 = b4 * b5
    err = ((de * de * b2 + d2 * b1) * b3 * b45 + dc * dc * b12 * b45 + (de * de * b5 + dc * dc * b4) * b12 * b3) / (
        b12 * b3 * b45)
    return math.inf if bad else err


@numba.njit(inline="always", error_model="numpy")
def _predict(z, C, k, co, j):
    """Lane k at the start of step j: the BDF2 history terms, the cubic predictor (the Newton start),
    the pressure history shifted (as chambers._history)."""
    z[_Z_HE, k] = co[j, 1] * z[_Z_SE1, k] - co[j, 2] * z[_Z_SE2, k]
    z[_Z_HC, k] = co[j, 1] * z[_Z_SC1, k] - co[j, 2] * z[_Z_SC2, k]
    ge = co[j, 3] * z[_Z_PE, k] + co[j, 4] * z[_Z_PE2, k] + co[j, 5] * z[_Z_PE3, k] + co[j, 6] * z[_Z_PE4, k]
    gc = co[j, 3] * z[_Z_PC, k] + co[j, 4] * z[_Z_PC2, k] + co[j, 5] * z[_Z_PC3, k] + co[j, 6] * z[_Z_PC4, k]
    z[_Z_GE, k] = ge
    z[_Z_GC, k] = gc
    z[_Z_PE4, k] = z[_Z_PE3, k]
    z[_Z_PC4, k] = z[_Z_PC3, k]
    z[_Z_PE3, k] = z[_Z_PE2, k]
    z[_Z_PC3, k] = z[_Z_PC2, k]
    z[_Z_PE2, k] = z[_Z_PE, k]
    z[_Z_PC2, k] = z[_Z_PC, k]
    fl = C[_FLOOR, k]
    z[_Z_CUR_E, k] = ge if ge > fl else fl
    z[_Z_CUR_C, k] = gc if gc > fl else fl
    z[_Z_M0, k] = math.inf
    z[_Z_EVALS, k] = 0.0
    z[_Z_STATE, k] = 0.0


@numba.njit(inline="always", error_model="numpy")
def _newton_iteration(z, c, k, xj, vj, a0, dt):
    """One Newton iteration of lane k (chambers._newton's, full step), as selects: a lane that is no
    longer iterating (state 1 or 2) keeps its values."""
    ae = z[_Z_CUR_E, k]
    ac = z[_Z_CUR_C, k]
    half = 0.5 * c[_TRAVEL]
    re, rc, jee, jec, jce, jcc, se, sc, ke, kc = _system(ae, ac, c, z[_Z_KROD, k], vj, c[_A_ANN] * (half - xj),
                                                         c[_A_BORE] * (half + xj), a0, z[_Z_HE, k], z[_Z_HC, k], dt)
    floor = c[_FLOOR]
    # the merit as chambers._merit: a chamber on the floor with r >= 0 satisfies its condition
    re0 = 0.0 if (ae <= floor) & (re > 0.0) else re
    rc0 = 0.0 if (ac <= floor) & (rc > 0.0) else rc
    mer = re0 * re0 + rc0 * rc0
    worse = not ((mer < z[_Z_M0, k]) | (mer == 0.0))  # where chambers._newton would halve the step
    fe = (ae <= floor) & (re >= 0.0)  # held at the cavitation floor
    fc = (ac <= floor) & (rc >= 0.0)
    det = jee * jcc - jec * jce
    de = 0.0 if fe else (-re / jee if fc else (-re * jcc + rc * jec) / det)
    dc = 0.0 if fc else (-rc / jcc if fe else (-rc * jee + re * jce) / det)
    size = abs(ae) + abs(ac) + c[_P0]
    conv = (fe & fc) | (abs(de) + abs(dc) <= _TOL * size)
    ne = ae + de
    nc = ac + dc
    accept = (ne > floor) & (nc > floor) & (_step_error(ae, ac, de, dc, c) <= _TOL * size)
    live = z[_Z_STATE, k] == 0.0
    finish = live & (not worse) & (conv | accept)
    # a finished lane's result: the point itself (converged) or the accepted last step, S to first order
    z[_Z_PE, k] = (ae if conv else ne) if finish else z[_Z_PE, k]
    z[_Z_PC, k] = (ac if conv else nc) if finish else z[_Z_PC, k]
    se1 = se if conv else se + ke * de
    sc1 = sc if conv else sc + kc * dc
    z[_Z_SE2, k] = z[_Z_SE1, k] if finish else z[_Z_SE2, k]
    z[_Z_SC2, k] = z[_Z_SC1, k] if finish else z[_Z_SC2, k]
    z[_Z_SE1, k] = se1 if finish else z[_Z_SE1, k]
    z[_Z_SC1, k] = sc1 if finish else z[_Z_SC1, k]
    z[_Z_EVALS, k] += 1.0 if live else 0.0
    z[_Z_STATE, k] = (1.0 if finish else (2.0 if worse else 0.0)) if live else z[_Z_STATE, k]
    on = live & (not finish) & (not worse)
    ne = ne if ne > floor else floor
    nc = nc if nc > floor else floor
    z[_Z_CUR_E, k] = ne if on else ae
    z[_Z_CUR_C, k] = nc if on else ac
    z[_Z_M0, k] = mer if live else z[_Z_M0, k]


@numba.njit(inline="always", error_model="numpy")
def _scalar_step(z, c, k, xj, vj, a0, dt):
    """Lane k's step by the scalar kernel's solver from its predictor; returns the solver's flag."""
    half = 0.5 * c[_TRAVEL]
    a, b, se, sc, more, conv = chambers._solve_step(z[_Z_GE, k], z[_Z_GC, k], c, z[_Z_KROD, k], vj,
                                                    c[_A_ANN] * (half - xj), c[_A_BORE] * (half + xj), a0,
                                                    z[_Z_HE, k], z[_Z_HC, k], dt)
    z[_Z_PE, k] = a
    z[_Z_PC, k] = b
    z[_Z_SE2, k] = z[_Z_SE1, k]
    z[_Z_SC2, k] = z[_Z_SC1, k]
    z[_Z_SE1, k] = se
    z[_Z_SC1, k] = sc
    z[_Z_EVALS, k] += more
    return conv


@numba.njit(inline="always", error_model="numpy")
def _start(z, c, k, i, pe_initial, pc_initial, positions, diameters, outlet_area, d0_area, cd1, partial, literal):
    """Lane k (design i) at the first sample; returns the holes' span (lo, hi)."""
    z[_Z_PE, k] = max(pe_initial[i], c[_FLOOR])
    z[_Z_PC, k] = max(pc_initial[i], c[_FLOOR])
    z[_Z_SE1, k] = z[_Z_SE2, k] = _scalar_storage(z[_Z_PE, k] + c[_P0], c)
    z[_Z_SC1, k] = z[_Z_SC2, k] = _scalar_storage(z[_Z_PC, k] + c[_P0], c)
    z[_Z_PE2, k] = z[_Z_PE3, k] = z[_Z_PE4, k] = z[_Z_PE, k]
    z[_Z_PC2, k] = z[_Z_PC3, k] = z[_Z_PC4, k] = z[_Z_PC, k]
    lo, hi = orifices._hole_span(positions[i], diameters[i])
    z[_Z_K_OPEN, k] = chambers._rod_coefficient(lo - 1.0, positions[i], diameters[i], partial, cd1[i],
                                                outlet_area[i], d0_area[i], literal, c)
    z[_Z_K_COV, k] = chambers._rod_coefficient(hi + 1.0, positions[i], diameters[i], partial, cd1[i],
                                               outlet_area[i], d0_area[i], literal, c)
    return lo, hi


@numba.njit(cache=True, parallel=True, fastmath=_FASTMATH, error_model="numpy")
def _history(t, x, v, friction_sign, positions, diameters, outlet_area, d0_area, cd1, partial, literal, consts,
             pe_initial, pc_initial, keep_chambers, j0, P, F, Pe, Pc, it_max, it_sum, on_floor, ok, lanes):
    """As :func:`workbench.damper.chambers._history` (same arguments), ``lanes`` designs at a time.

    The lane loops run to ``L = min(LANES, lanes)`` with ``lanes`` (``LANES``) an argument: LLVM knows
    that the trip count is at most LANES but not its value. With the constant trip count it unrolls the
    loops instead of vectorising them, and with no bound the kernel was no faster than the scalar one
    (both measured). Every group runs all its lanes (a last partial group repeats its last design, not
    stored): each design then takes the same instructions whatever its place, so the results do not
    depend on the chunk size to the last bit.
    """
    n = consts.shape[0]
    co = chambers._step_coefficients(t)
    L = min(LANES, lanes)
    # the group index as int64: the parallel loop's own is unsigned, which would compile _group a second time
    for g in numba.prange((n + L - 1) // L):
        _group(np.int64(g), L, co, t, x, v, friction_sign, positions, diameters, outlet_area, d0_area, cd1, partial,
               literal, consts, pe_initial, pc_initial, keep_chambers, j0, P, F, Pe, Pc, it_max, it_sum, on_floor, ok)


@numba.njit(cache=True, fastmath=_FASTMATH, error_model="numpy")
def _group(g, L, co, t, x, v, friction_sign, positions, diameters, outlet_area, d0_area, cd1, partial, literal, consts,
           pe_initial, pc_initial, keep_chambers, j0, P, F, Pe, Pc, it_max, it_sum, on_floor, ok):
    """Group ``g`` of :func:`_history` (designs ``g L`` to ``g L + L - 1``): the body of its parallel loop,
    compiled as a function of its own (the parallel pass then handles a one-line loop: it no longer
    analyses and fuses the inlined solver, which took most of the kernel's compile time)."""
    n, nk = consts.shape
    m = t.shape[0]
    used = min(L, n - g * L)  # lane k holds design g L + min(k, used - 1)
    C = np.empty((nk, LANES))  # the constants, lane-contiguous: C[:, k] is lane k's row
    for k in range(L):
        for q in range(nk):
            C[q, k] = consts[g * L + min(k, used - 1), q]
    # the lanes' state, one row per variable (rows of one array: LLVM sees that they do not overlap,
    # where separate arrays would need more run-time alias checks than it makes)
    z = np.zeros((_ROWS, LANES))
    lo = np.empty(LANES)
    hi = np.empty(LANES)
    it_top = np.zeros(LANES, np.int64)
    it_all = np.zeros(LANES, np.int64)
    floors = np.zeros(LANES, np.int64)
    conv_all = np.ones(LANES, np.bool_)
    for k in range(L):
        i = g * L + min(k, used - 1)
        lo[k], hi[k] = _start(z, C[:, k], k, i, pe_initial, pc_initial, positions, diameters, outlet_area,
                              d0_area, cd1, partial, literal)
    for j in range(m):
        xj = x[j]
        if j > 0:
            dt = t[j] - t[j - 1]
            for k in range(L):  # the rod path: a design constant outside the holes' span
                i = g * L + min(k, used - 1)
                z[_Z_KROD, k] = (z[_Z_K_OPEN, k] if xj < lo[k] else z[_Z_K_COV, k] if xj > hi[k] else
                                 chambers._rod_coefficient(xj, positions[i], diameters[i], partial, cd1[i],
                                                           outlet_area[i], d0_area[i], literal, C[:, k]))
            for k in range(L):  # vectorised
                _predict(z, C, k, co, j)
            for _ in range(_LOCKSTEP_ITER):
                for k in range(L):  # vectorised: the transcendental functions inline, the branches selects
                    _newton_iteration(z, C[:, k], k, xj, v[j], co[j, 0], dt)
                busy = 0
                for k in range(L):
                    busy += z[_Z_STATE, k] == 0.0
                if busy == 0:
                    break
            for k in range(L):  # the lanes that left the lockstep
                if z[_Z_STATE, k] != 1.0:
                    conv_all[k] &= _scalar_step(z, C[:, k], k, xj, v[j], co[j, 0], dt)
        for k in range(L):
            i = g * L + min(k, used - 1)
            c = C[:, k]
            pe = z[_Z_PE, k]
            pc = z[_Z_PC, k]
            force = c[_A_ANN] * pe - c[_A_BORE] * pc + c[_FRIC] * friction_sign[j]
            if j >= j0 and k < used:
                P[i, j - j0] = max(pe, pc)
                F[i, j - j0] = force
                if keep_chambers:
                    Pe[i, j - j0] = pe
                    Pc[i, j - j0] = pc
            if j > 0:
                it = int(z[_Z_EVALS, k])
                it_all[k] += it
                it_top[k] = max(it_top[k], it)
                floors[k] += (pe <= c[_FLOOR]) | (pc <= c[_FLOOR])
                conv_all[k] &= math.isfinite(force)  # never a silent NaN
    for k in range(used):
        i = g * L + k
        it_max[i] = it_top[k]
        it_sum[i] = it_all[k]
        on_floor[i] = floors[k]
        ok[i] = conv_all[k]

"""Raising and lowering with the designs in the vector unit's lanes: the default engine of
:func:`workbench.pantograph.raise_lower.simulate`.

The model, the scheme, the events and the figures are those of :mod:`workbench.pantograph.compiled`
(one design per thread, kept as the reference); what differs is the control flow. ``LANES`` designs
(8 float64 lanes of an AVX-512 register) step through time together, so that one vector instruction
does the work of eight scalar ones:

- each step's fixed-point passes run until every lane has settled; a lane that has settled commits
  its own pass as the per-design kernel does and keeps it while the others go on (a select);
- the frame's kinematics without branches or math-library calls
  (:func:`~workbench.pantograph.frame.kinematics_lanes`: vmath's sin and cos);
- the bellows' safeguarded Newton in lockstep (:func:`~workbench.pantograph.pneumatic.bellows_newton_iteration`,
  the throttle law's branches as selects; ``x^n`` as ``exp(n ln x)`` of :mod:`workbench.damper.vmath`);
- the two-chamber damper's backward-Euler step in lockstep (:func:`workbench.damper.coupled.step_lanes`),
  a lane that leaves the lockstep solved by the scalar step;
- the rod path's coefficient inside the holes' span (``rod_coefficient``: its circular-segment law
  calls the math library's acos; measured ~1/5 of a lowering's time), the midpoint derivatives of a
  step that does not move, the events and the recording stay scalar loops over the lanes;
- a group runs until every lane is finished, a finished lane frozen (its figures and energy sums at
  its own end). A last partial group leaves its spare lanes frozen from the start; fewer designs
  than ``LANES`` make one group of that many lanes (the vector loops' remainder code runs them).

Results agree with the per-design kernel to the round-off of the polynomial functions (the tests
compare both and the Python stepper).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from workbench.damper import coupled, vmath
from workbench.damper.coupled import rod_coefficient, rod_span
from workbench.pantograph import compiled
from workbench.pantograph.frame import kinematics_lanes
from workbench.pantograph.pneumatic import BELLOWS_ITERATIONS, bellows_newton_iteration

LANES = coupled.LANES
_FASTMATH = coupled.LANES_FASTMATH

# rows of a group's state array (one array: LLVM sees that its rows do not overlap). The first block
# lasts across steps; the rest are a step's or a pass's values.
(_TH, _PM, _PPREV, _W, _X, _Z0, _M0, _V0, _PB, _VB0, _PE, _PC, _PE_OLD, _PC_OLD, _PB_OLD, _VZ, _AZP,
 _WD, _WB, _WBUF, _WC, _DW, _XMIN, _XMAX, _CONV, _RUN, _DONE, _PASSES, _LO, _HI, _KOPEN, _KCOV, _LINC,
 _P1, _TH1, _CHG, _W1, _FCON, _FBUF, _PB1, _PIM, _AIROK, _OKD, _PE1, _PC1, _FD, _COMMIT, _LIVE,
 _Z1, _M1, _V1, _X1, _DH, _DV, _DZ, _DX, _VD, _FS, _KROD, _P0N, _WT, _FCT, _FBT, _BP, _BLO, _BHI, _BG, _BV1N,
 _BDONE, _FIN, _ZN, _MN, _VN, _XN, _VZ1, _AZ, _FCEND, _GAP0, _GAP1) = range(79)
_ROWS = 79


@numba.njit(inline="always", fastmath=_FASTMATH, error_model="numpy")
def _pow(x, y):
    """x^y for x > 0, vmath's exp and log (vectorisable)."""
    return vmath.exp(y * vmath.log(x))


@numba.njit(inline="always", fastmath=_FASTMATH, error_model="numpy")
def _tanh(x):
    """tanh x from vmath's exp: ``sign(x) (1 - e^(-2|x|)) / (1 + e^(-2|x|))`` (absolute error ~1e-16)."""
    e = vmath.exp(-2.0 * abs(x))
    t = (1.0 - e) / (1.0 + e)
    return -t if x < 0.0 else t


@numba.njit(inline="always", error_model="numpy")
def _start(S, L, used, g, kind, lin_C, positions, diameters, partial, cd1, outlet_area, d0_area, literal, consts,
           g0, th_start, w_start, pb_start, Vb_start):
    """Every lane at the start; lanes past ``used`` (a partial last group) frozen."""
    for k in range(L):
        i = g * L + min(k, used - 1)
        for r in range(_ROWS):
            S[r, k] = 0.0
        if kind == compiled.TWO_CHAMBER:
            S[_LO, k], S[_HI, k], S[_KOPEN, k], S[_KCOV, k] = rod_span(positions[i], diameters[i], partial, cd1[i],
                                                                    outlet_area[i], d0_area[i], literal, consts[i])
        S[_LINC, k] = lin_C[i]
        S[_TH, k], S[_W, k] = th_start, w_start
        S[_Z0, k], S[_M0, k], S[_V0, k], S[_X, k] = g0[0], g0[2], g0[4], g0[6]
        S[_PB, k] = S[_PB_OLD, k] = pb_start
        S[_VB0, k] = Vb_start
        S[_XMIN, k] = S[_XMAX, k] = g0[6]
        S[_CONV, k] = S[_OKD, k] = 1.0  # (a linear damper never sets its step's flag)
        S[_RUN, k] = 1.0 if k < used else 0.0


@numba.njit(inline="always", fastmath=_FASTMATH, error_model="numpy")
def _prelude(S, L, dt, n_air):
    """A step's predictor, the first pass's Newton guesses (extrapolated from the last two steps),
    and the bellows' ``p0 V0^n`` (a constant of the step's passes)."""
    for k in range(L):
        S[_PE1, k] = 2.0 * S[_PE, k] - S[_PE_OLD, k]
        S[_PC1, k] = 2.0 * S[_PC, k] - S[_PC_OLD, k]
        S[_PB1, k] = 2.0 * S[_PB, k] - S[_PB_OLD, k]
        S[_PE_OLD, k] = S[_PE, k]
        S[_PC_OLD, k] = S[_PC, k]
        S[_PB_OLD, k] = S[_PB, k]
        p1 = 2.0 * S[_PM, k] - S[_PPREV, k]
        S[_P1, k] = p1
        S[_TH1, k] = S[_TH, k] + dt * 0.5 * (S[_PM, k] + p1) / S[_M0, k]
        S[_CHG, k] = 0.0
        S[_COMMIT, k] = 0.0
        S[_LIVE, k] = S[_RUN, k]
        S[_P0N, k] = S[_PB, k] * _pow(S[_VB0, k], n_air)


@numba.njit(inline="always", fastmath=_FASTMATH, error_model="numpy")
def _geometry(S, L, it, last, fc, sin_a, cos_a, tol_abs, commit_rel, dt, v_eps):
    """A pass's commit decision (the pass after the one that moved theta by less than the
    tolerance, or the last allowed), the kinematics at the pass's theta, the damper's velocity and
    the step's secants. Returns the live lanes whose step does not move theta (midpoint derivatives)."""
    small = 0
    for k in range(L):  # vectorised
        settled = (it >= 1) & (S[_CHG, k] <= tol_abs + commit_rel * abs(S[_TH1, k] - S[_TH, k]))
        S[_COMMIT, k] = 1.0 if (S[_COMMIT, k] > 0.0) | settled | last else 0.0
        z1, _, M1, _, V1, _, x1, _ = kinematics_lanes(S[_TH1, k], fc, sin_a, cos_a)
        S[_Z1, k], S[_M1, k], S[_V1, k], S[_X1, k] = z1, M1, V1, x1
        vd = (x1 - S[_X, k]) / dt
        S[_VD, k] = vd
        S[_FS, k] = _tanh(vd / v_eps)
        S[_DH, k], S[_DV, k], S[_DZ, k], S[_DX, k] = compiled.secants(
            S[_TH, k], S[_PM, k], S[_TH1, k], S[_P1, k], S[_Z0, k], S[_M0, k], S[_V0, k], z1, M1, V1, S[_X, k], x1)
        small += (S[_LIVE, k] > 0.0) & (abs(S[_TH1, k] - S[_TH, k]) < 1e-13)
    return small


@numba.njit(inline="always", fastmath=_FASTMATH, error_model="numpy")
def _midpoints(S, L, fc, sin_a, cos_a):
    """The live lanes whose step does not move theta: derivatives at the midpoint (scalar loop)."""
    for k in range(L):
        if S[_LIVE, k] > 0.0 and abs(S[_TH1, k] - S[_TH, k]) < 1e-13:
            r = kinematics_lanes(0.5 * (S[_TH, k] + S[_TH1, k]), fc, sin_a, cos_a)
            S[_DH, k], S[_DV, k], S[_DZ, k], S[_DX, k] = compiled.midpoint_derivatives(S[_PM, k], S[_P1, k], r)


@numba.njit(inline="always", fastmath=_FASTMATH, error_model="numpy")
def _damper(S, L, C, work, kind, bidirectional, positions, diameters, partial, cd1, outlet_area, d0_area, literal,
            g, used, dt):
    """The damper's force at the pass's (x, v) for the live lanes; returns the lanes solved by the
    scalar step (two chambers)."""
    if kind != compiled.TWO_CHAMBER:
        for k in range(L):  # vectorised
            vd = S[_VD, k]
            f = S[_LINC, k] * vd if (bidirectional | (vd > 0.0)) else 0.0
            S[_FD, k] = f if S[_LIVE, k] > 0.0 else S[_FD, k]
        return 0
    for k in range(L):  # the rod path: a constant of the design outside the holes' span
        if S[_LIVE, k] > 0.0:
            x1 = S[_X1, k]
            if x1 < S[_LO, k]:
                S[_KROD, k] = S[_KOPEN, k]
            elif x1 > S[_HI, k]:
                S[_KROD, k] = S[_KCOV, k]
            else:
                i = g * L + min(k, used - 1)
                S[_KROD, k] = rod_coefficient(x1, positions[i], diameters[i], partial, cd1[i], outlet_area[i],
                                              d0_area[i], literal, C[:, k])
    return coupled.step_lanes(work, C, L, S[_PE], S[_PC], S[_PE1], S[_PC1], S[_X1], S[_VD], S[_FS], S[_KROD], dt,
                              S[_LIVE], S[_FD], S[_OKD])


@numba.njit(inline="always", fastmath=_FASTMATH, error_model="numpy")
def _bellows_setup(S, L, pc, air, port, C_port, dt):
    """Contact and buffer forces over the pass, and the bellows' step set up (bracket, start)."""
    F_s, k_s, k_c, c_c, k_b, c_b, z_wire, d_ramp = pc[0], pc[1], pc[2], pc[3], pc[4], pc[5], pc[6], pc[7]
    p_set, V_dead = pc[9], pc[10]
    n_air, gas = air[0], dt * air[0] * air[1] * air[2]
    for k in range(L):  # vectorised
        z0, z1 = S[_Z0, k], S[_Z1, k]
        S[_WT, k], S[_FCT, k], S[_FBT, k] = compiled.contact_forces(S[_W, k], 0.5 * (z0 + z1), (z1 - z0) / dt, z_wire,
                                                                    k_s, k_c, c_c, k_b, c_b, d_ramp, dt)
        Vb0 = S[_VB0, k]
        Vb1 = V_dead + (S[_V1, k] + F_s * z1) / p_set
        V1n = _pow(Vb1, n_air)
        S[_BV1N, k] = V1n
        S[_BG, k] = gas * _pow(0.5 * (Vb0 + Vb1), n_air - 1.0)
        closed = S[_P0N, k] / V1n
        hi = 2.0 * (closed if closed > port else port) + 1.0
        guess = S[_PB1, k]
        guess = guess if guess > 0.0 else 0.0
        S[_BP, k] = (guess if guess < hi else hi) if C_port > 0.0 else closed
        S[_BLO, k] = 0.0
        S[_BHI, k] = hi
        S[_BDONE, k] = 0.0 if (S[_LIVE, k] > 0.0) & (C_port > 0.0) else 1.0


@numba.njit(inline="always", fastmath=_FASTMATH, error_model="numpy")
def _bellows(S, L, air, port, C_port):
    """The bellows' Newton in lockstep until every live lane has converged (or the iterations run out)."""
    for _ in range(BELLOWS_ITERATIONS):
        for k in range(L):  # vectorised: the throttle law's branches are selects
            p1, lo, hi, done = bellows_newton_iteration(S[_BP, k], S[_BLO, k], S[_BHI, k], S[_PB, k], S[_P0N, k],
                                                        S[_BV1N, k], S[_BG, k], port, C_port, air)
            on = S[_BDONE, k] == 0.0
            S[_BP, k] = p1 if on else S[_BP, k]
            S[_BLO, k] = lo if on else S[_BLO, k]
            S[_BHI, k] = hi if on else S[_BHI, k]
            S[_BDONE, k] = 1.0 if (done | (not on)) else 0.0
        busy = 0
        for k in range(L):
            busy += S[_BDONE, k] == 0.0
        if busy == 0:
            return
    for k in range(L):  # out of iterations: flagged, as bellows_pressure_from
        S[_BDONE, k] = -1.0 if S[_BDONE, k] == 0.0 else S[_BDONE, k]


@numba.njit(inline="always", fastmath=_FASTMATH, error_model="numpy")
def _update(S, L, pc, dt):
    """The pass's new (p1, theta1) for the live lanes; a lane that committed this pass leaves the
    step's passes. Returns the lanes still iterating."""
    F_s, p_atm, p_set = pc[0], pc[8], pc[9]
    busy = 0
    for k in range(L):  # vectorised
        live = S[_LIVE, k] > 0.0
        pb = S[_BP, k]
        pim = (0.5 * (S[_PB, k] + pb) - p_atm) / p_set
        pn, tn = compiled.momentum_update(S[_TH, k], S[_PM, k], S[_M0, k], S[_M1, k], S[_DH, k], S[_DV, k], S[_DZ, k],
                                          S[_DX, k], pim, S[_FD, k], S[_FBT, k], S[_FCT, k], F_s, dt)
        S[_CHG, k] = abs(tn - S[_TH1, k]) if live else S[_CHG, k]
        S[_P1, k] = pn if live else S[_P1, k]
        S[_TH1, k] = tn if live else S[_TH1, k]
        S[_W1, k] = S[_WT, k] if live else S[_W1, k]
        S[_FCON, k] = S[_FCT, k] if live else S[_FCON, k]
        S[_FBUF, k] = S[_FBT, k] if live else S[_FBUF, k]
        S[_PB1, k] = pb if live else S[_PB1, k]
        S[_PIM, k] = pim if live else S[_PIM, k]
        S[_AIROK, k] = (1.0 if (S[_BDONE, k] > 0.0) & (pb > 0.0) else 0.0) if live else S[_AIROK, k]
        S[_PASSES, k] += 1.0 if live else 0.0
        on = live & (S[_COMMIT, k] == 0.0)
        S[_LIVE, k] = 1.0 if on else 0.0
        busy += on
    return busy


@numba.njit(inline="always", fastmath=_FASTMATH, error_model="numpy")
def _close_step(S, L, fc, sin_a, cos_a, pc, tol, dt):
    """The step's end for the running lanes: convergence, kinematics, energy sums, the head's
    speed and acceleration, the contact force and the gaps (for the events)."""
    F_s, k_s, c_c, z_wire = pc[0], pc[1], pc[3], pc[6]
    for k in range(L):  # vectorised
        run = S[_RUN, k] > 0.0
        th, th1 = S[_TH, k], S[_TH1, k]
        lim = tol[0] + tol[1] * abs(th1 - th)
        ok = (S[_OKD, k] > 0.0) & (S[_AIROK, k] > 0.0) & (S[_CHG, k] <= (lim if lim > tol[2] else tol[2]))
        S[_CONV, k] = (S[_CONV, k] if ok else 0.0) if run else S[_CONV, k]
        z1, dz1, M1, _, V1, _, x1, _ = kinematics_lanes(th1, fc, sin_a, cos_a)
        dz_step = z1 - S[_Z0, k]
        w0, w1 = S[_W, k], S[_W1, k]
        S[_WD, k] += -S[_FD, k] * (x1 - S[_X, k]) if run else 0.0
        S[_WB, k] += S[_PIM, k] * ((V1 - S[_V0, k]) + F_s * dz_step) if run else 0.0
        S[_WBUF, k] += S[_FBUF, k] * dz_step if run else 0.0
        S[_WC, k] += -S[_FCON, k] * dz_step if run else 0.0
        S[_DW, k] += c_c * (w1 - w0) ** 2 / dt if run else 0.0
        vz1 = dz1 * S[_P1, k] / M1
        S[_VZ1, k] = vz1
        S[_AZ, k] = (vz1 - S[_VZ, k]) / dt
        gap = z1 - z_wire - w1
        S[_FCEND, k] = k_s * (gap if gap > 0.0 else 0.0)
        S[_GAP0, k] = z_wire + w0 - S[_Z0, k]
        S[_GAP1, k] = -gap
        S[_ZN, k], S[_MN, k], S[_VN, k], S[_XN, k] = z1, M1, V1, x1


@numba.njit(inline="always", fastmath=_FASTMATH, error_model="numpy")
def _shift(S, L, pc):
    """The running lanes' state moves on to the step's end."""
    F_s, p_set, V_dead = pc[0], pc[9], pc[10]
    for k in range(L):  # vectorised
        run = S[_RUN, k] > 0.0
        # (written out: a loop over a tuple of rows would be indexed at run time, not vectorised)
        S[_PPREV, k] = S[_PM, k] if run else S[_PPREV, k]
        S[_PM, k] = S[_P1, k] if run else S[_PM, k]
        S[_TH, k] = S[_TH1, k] if run else S[_TH, k]
        S[_W, k] = S[_W1, k] if run else S[_W, k]
        S[_VZ, k] = S[_VZ1, k] if run else S[_VZ, k]
        S[_AZP, k] = S[_AZ, k] if run else S[_AZP, k]
        S[_PB, k] = S[_PB1, k] if run else S[_PB, k]
        S[_PE, k] = S[_PE1, k] if run else S[_PE, k]
        S[_PC, k] = S[_PC1, k] if run else S[_PC, k]
        S[_M0, k] = S[_MN, k] if run else S[_M0, k]
        S[_V0, k] = S[_VN, k] if run else S[_V0, k]
        S[_Z0, k] = S[_ZN, k] if run else S[_Z0, k]
        S[_X, k] = S[_XN, k] if run else S[_X, k]
        x = S[_X, k]
        S[_XMIN, k] = (x if x < S[_XMIN, k] else S[_XMIN, k]) if run else S[_XMIN, k]
        S[_XMAX, k] = (x if x > S[_XMAX, k] else S[_XMAX, k]) if run else S[_XMAX, k]
        S[_VB0, k] = V_dead + (S[_V0, k] + F_s * S[_Z0, k]) / p_set


@numba.njit(inline="always", error_model="numpy")
def _events(S, used, g, L, events, t0, dt, cmd, raising, eo):
    """The per-design kernel's events for the running lanes (scalar loop; before the shift)."""
    for k in range(used):
        if S[_RUN, k] > 0.0:
            ev = events[g * L + k]
            if raising:
                fin = compiled._raising_events(ev, t0, dt, cmd, S[_Z0, k], S[_ZN, k], S[_GAP0, k], S[_GAP1, k],
                                               S[_VZ, k], S[_VZ1, k], S[_FCEND, k], eo)
            else:
                fin = compiled._lowering_events(ev, t0, dt, cmd, S[_Z0, k], S[_ZN, k], S[_GAP0, k], S[_GAP1, k],
                                                S[_VZ, k], S[_VZ1, k], S[_AZ, k], S[_AZP, k], S[_FCEND, k], eo)
            S[_FIN, k] = 1.0 if fin else 0.0


@numba.njit(inline="always", error_model="numpy")
def _finish(S, used, g, L, hist, step, every, recording, stop_early, p_atm, p_set):
    """Recording, and the lanes that stop at this step (a failed step, or figures final); returns
    the lanes still running (scalar loop; after the shift)."""
    running = 0
    for k in range(used):
        if S[_RUN, k] > 0.0:
            i = g * L + k
            if recording and step % every == 0:
                compiled._record(hist, i, step // every, S[_Z0, k], S[_VZ, k], S[_AZP, k], S[_FCEND, k], S[_X, k],
                                 S[_FD, k], S[_W, k], S[_PB, k], p_atm, p_set)
            if not (math.isfinite(S[_TH, k]) and math.isfinite(S[_PM, k]) and math.isfinite(S[_PB, k])):
                S[_CONV, k] = 0.0  # beyond the frame's reach or a failed step: flagged, not carried on
                S[_RUN, k] = 0.0
                S[_DONE, k] = step
            elif stop_early and S[_FIN, k] > 0.0:
                S[_RUN, k] = 0.0
                S[_DONE, k] = step
            else:
                running += 1
    return running


@numba.njit(cache=True, parallel=True, fastmath=_FASTMATH, error_model="numpy")
def run_lanes(kind, lin_C, bidirectional, positions, diameters, partial, cd1, outlet_area, d0_area, literal, consts,
              fc, pc, air, ports, opts, eo, tol, events, state, hist, lanes):
    """:func:`workbench.pantograph.compiled.run_designs` (same arguments and outputs), ``lanes``
    designs at a time (``LANES``; an argument so that LLVM vectorises the loops over the lanes
    instead of unrolling them, as in :mod:`workbench.damper.lanes`)."""
    n, nk = consts.shape
    th_start, w_start, dt, cmd = opts[0], opts[1], opts[2], opts[3]
    iters, steps, stop_early, raising = int(opts[4]), int(opts[5]), opts[6] > 0.5, opts[7] > 0.5
    every, v_eps = int(opts[8]), opts[9]
    F_s, k_s, z_wire, p_atm, p_set, V_dead = pc[0], pc[1], pc[6], pc[8], pc[9], pc[10]
    recording = hist.shape[2] > 0
    sin_a, cos_a = math.sin(fc[14]), math.cos(fc[14])
    g0 = kinematics_lanes(th_start, fc, sin_a, cos_a)
    Vb_start = V_dead + (g0[4] + F_s * g0[0]) / p_set
    L = min(LANES, lanes)
    for g in numba.prange((n + L - 1) // L):
        used = min(L, n - g * L)
        C = np.empty((nk, LANES))  # the damper constants, lane-contiguous
        for k in range(L):
            for q in range(nk):
                C[q, k] = consts[g * L + min(k, used - 1), q]
        S = np.empty((_ROWS, LANES))
        work = coupled.lanes_workspace()
        _start(S, L, used, g, kind, lin_C, positions, diameters, partial, cd1, outlet_area, d0_area, literal, consts,
               g0, th_start, w_start, ports[0], Vb_start)
        for k in range(used):
            i = g * L + k
            ev = events[i]
            ev[:] = 0.0
            for e in (compiled._T_CONTACT, compiled._V_CONTACT, compiled._T_OUT, compiled._T_LO, compiled._T_HI,
                      compiled._T_RELEASE, compiled._T_CLEAR, compiled._T_HOUSED, compiled._V_TOUCH):
                ev[e] = math.nan
            ev[compiled._FC_PREV] = k_s * max(g0[0] - z_wire - w_start, 0.0)
            if recording:
                compiled._record(hist, i, 0, g0[0], 0.0, 0.0, ev[compiled._FC_PREV], g0[6], 0.0, w_start, ports[0],
                                 p_atm, p_set)
        for step in range(1, steps + 1):
            t0 = (step - 1) * dt
            after_cmd = t0 + 0.5 * dt > cmd
            port, C_port = (ports[2], ports[3]) if after_cmd else (ports[0], ports[1])
            _prelude(S, L, dt, air[0])
            if kind == compiled.TWO_CHAMBER:
                coupled.start_step_lanes(work, C, L, S[_PE], S[_PC])
            for it in range(iters):
                if _geometry(S, L, it, it == iters - 1, fc, sin_a, cos_a, tol[0], tol[1], dt, v_eps) > 0:
                    _midpoints(S, L, fc, sin_a, cos_a)
                _damper(S, L, C, work, kind, bidirectional, positions, diameters, partial, cd1, outlet_area, d0_area,
                        literal, g, used, dt)
                _bellows_setup(S, L, pc, air, port, C_port, dt)
                if C_port > 0.0:
                    _bellows(S, L, air, port, C_port)
                if _update(S, L, pc, dt) == 0:
                    break
            _close_step(S, L, fc, sin_a, cos_a, pc, tol, dt)
            _events(S, used, g, L, events, t0, dt, cmd, raising, eo)
            _shift(S, L, pc)
            if _finish(S, used, g, L, hist, step, every, recording, stop_early, p_atm, p_set) == 0:
                break
        for k in range(used):
            i = g * L + k
            done_step = int(S[_DONE, k]) if S[_RUN, k] == 0.0 else steps
            if recording:
                hist[:, i, done_step // every + 1:] = math.nan
            x_min, x_max, z, w = S[_XMIN, k], S[_XMAX, k], S[_Z0, k], S[_W, k]
            st = state[i]
            for q, val in enumerate((S[_TH, k], S[_PM, k], S[_M0, k], S[_V0, k], z, w, S[_PB, k], S[_WD, k],
                                     S[_WB, k], S[_WBUF, k], S[_WC, k], S[_DW, k], x_min, x_max, S[_CONV, k],
                                     done_step * dt, S[_PASSES, k], float(done_step),
                                     k_s * max(z - z_wire - w, 0.0))):
                st[q] = val

"""Operation on the stiffness catenary in one compiled pass per design: the default engine of
:func:`workbench.pantograph.operation.simulate_operation` for that catenary.

The same model and scheme as the Python loop of :mod:`workbench.pantograph.operation` (its module
docstring gives the equations, kept as the reference, ``engine="python"``): implicit midpoint rule
of the three-mass chain with one shared 3 x 3 matrix, the contact force at the step's midpoint, the
damper's force at the step's end from its backward-Euler chamber step
(:func:`workbench.damper.coupled.step_design`) or the linear damper, fixed-point passes per step.
One difference, as in :mod:`workbench.pantograph.compiled`: the passes of a step stop when *this*
design's change is below the tolerance (the Python loop waits for every design of the batch), so a
batch of one gives the Python loop's figures to round-off.
"""

from __future__ import annotations

import math

import numba

from workbench.damper.coupled import rod_coefficient, rod_span, step_design
from workbench.pantograph.compiled import TWO_CHAMBER  # the damper's kinds, as compiled.damper_arguments gives them

#: the fixed-point passes' tolerance on the velocity change [m/s]: absolute, and relative to |v|
TOL_ABS, TOL_REL = 1e-12, 1e-7


@numba.njit(cache=True, inline="always")
def _contact(y, vy, k, c_cat):
    """``F_c = max(0, k y + c y')`` while the head presses the wire (y > 0) [N]."""
    return max(0.0, k * y + c_cat * vy) if y > 0.0 else 0.0


@numba.njit(cache=True, parallel=True, error_model="numpy")
def run_designs(kind, lin_C, bidirectional, positions, diameters, partial, cd1, outlet_area, d0_area, literal, consts,
                Bm, Km, Ainv_T, q_static, forces, lever, k_mid, k_end, c_cat, dt, iterations, v_eps, Fc_hist, y1_hist,
                xd_hist, Fd_hist, converged):
    """Every step of every design (``prange``); ``forces``: (F_a [N] on the head, F_s [N] on the
    lower frame, the damper's working-point displacement x_w [m]). Writes the contact force, the
    head displacement, the damper's stroke and force per step (the last three only when their
    arrays have columns) and ``converged``."""
    n, steps = Fc_hist.shape[0], Fc_hist.shape[1] - 1
    recording = y1_hist.shape[1] > 0
    F_a, F_s, x_w = forces[0], forces[1], forces[2]
    y3_0 = q_static[2]
    for i in numba.prange(n):
        span = (0.0, 0.0, 0.0, 0.0)
        if kind == TWO_CHAMBER:
            span = rod_span(positions[i], diameters[i], partial, cd1[i], outlet_area[i], d0_area[i], literal, consts[i])
        q = q_static.copy()
        v = q_static * 0.0
        v_prev = v.copy()
        v1 = v.copy()
        v1_new = v.copy()
        q1 = v.copy()
        g = v.copy()
        x = x_w
        pe, pc = 0.0, 0.0  # the damper's chamber pressures [Pa gauge], committed
        pe1, pc1 = 0.0, 0.0
        ok_all = True
        Fd = 0.0
        for j in range(steps):
            for a in range(3):
                v1[a] = 2.0 * v[a] - v_prev[a]
            commit = False
            change = 0.0
            for it in range(iterations):
                size = max(abs(v1[0]), abs(v1[1]), abs(v1[2]))
                if it == iterations - 1 or (it >= 1 and change <= TOL_ABS + TOL_REL * size):
                    commit = True
                for a in range(3):
                    q1[a] = q[a] + 0.5 * dt * (v[a] + v1[a])
                x1 = x_w - lever * (q1[2] - y3_0)
                vd = (x1 - x) / dt
                if kind == TWO_CHAMBER:
                    if x1 < span[0]:
                        k_rod = span[2]
                    elif x1 > span[1]:
                        k_rod = span[3]
                    else:
                        k_rod = rod_coefficient(x1, positions[i], diameters[i], partial, cd1[i], outlet_area[i],
                                                d0_area[i], literal, consts[i])
                    pe1, pc1, Fd, ok_d = step_design(pe, pc, pe1, pc1, x1, vd, math.tanh(vd / v_eps), k_rod,
                                                     consts[i], dt)
                    if commit:
                        pe, pc = pe1, pc1
                        ok_all = ok_all and ok_d
                else:
                    Fd = lin_C[i] * vd if (bidirectional or vd > 0.0) else 0.0
                Fc = _contact(0.5 * (q[0] + q1[0]), 0.5 * (v[0] + v1[0]), k_mid[j], c_cat)
                g[0] = F_a - Fc
                g[1] = 0.0
                g[2] = F_s + lever * Fd
                for a in range(3):  # B v - K q + f, the midpoint rule's right-hand side
                    for b in range(3):
                        g[a] += Bm[a, b] * v[b] - Km[a, b] * q[b]
                change = 0.0
                for a in range(3):
                    s = 0.0
                    for b in range(3):
                        s += g[b] * Ainv_T[b, a]
                    v1_new[a] = s
                    change = max(change, abs(s - v1[a]))
                for a in range(3):
                    v1[a] = v1_new[a]
                if commit:
                    break
            size = max(abs(v1[0]), abs(v1[1]), abs(v1[2]))
            ok_all = ok_all and change <= 10.0 * (TOL_ABS + TOL_REL * size)
            for a in range(3):
                q1[a] = q[a] + 0.5 * dt * (v[a] + v1[a])
                v_prev[a] = v[a]
                v[a] = v1[a]
                q[a] = q1[a]
            x = x_w - lever * (q[2] - y3_0)
            Fc_hist[i, j + 1] = _contact(q[0], v[0], k_end[j], c_cat)
            if recording:
                y1_hist[i, j + 1] = q[0]
                xd_hist[i, j + 1] = x
                Fd_hist[i, j + 1] = Fd
        converged[i] = ok_all and math.isfinite(q[0]) and math.isfinite(q[1]) and math.isfinite(q[2])

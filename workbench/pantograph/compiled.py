"""Raising and lowering in one compiled pass per design (``engine="per_design"`` of
:func:`workbench.pantograph.raise_lower.simulate`): the reference of the default engine,
:mod:`workbench.pantograph.lanes`, which runs eight designs at once in the vector unit's lanes with
this module's events, pass arithmetic and contact law.

The same model, the same scheme and the same figures as the Python stepper of
:mod:`workbench.pantograph.raise_lower` (its module docstring gives the equations): the frame's
discrete-gradient step with its fixed-point passes, the bellows' implicit mass balance through
the port's throttle (:func:`~workbench.pantograph.pneumatic.bellows_pressure_step`), the buffer, the
wire, and the two-chamber damper's backward-Euler step
(:func:`workbench.damper.coupled.step_design`) or the linear damper, advanced through time by one
numba kernel that runs the designs in parallel (``prange``), as the damper's own kernels do.

Two differences from the Python stepper, both per design where the stepper decides for the batch:

- the fixed-point passes of a step stop when *this* design's change is below the tolerance (the
  stepper waits for every design of the batch); the committed pass is ~1e-5 of the step's change off
  either way;
- a metrics-only run stops for each design once its own figures are final (settled
  ``settle_hold_time``, or ``TOUCHDOWN_HOLD`` after touchdown); the stepper runs the whole batch until
  the last design is. ``final_contact_force_N`` and the energy totals are those at the design's own
  end (``end_time_s``).

The events are the stepper's (:class:`~workbench.pantograph.raise_lower` ``_Events``) written for
one design; the figures are computed from them by the same function.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from workbench.damper import model, orifices
from workbench.damper.coupled import rod_coefficient, rod_span, step_design
from workbench.damper.design import DamperDesigns
from workbench.pantograph.frame import kinematics_scalar
from workbench.pantograph.pneumatic import bellows_pressure_from

#: kinds of damper the kernel steps
TWO_CHAMBER, LINEAR = 0, 1
#: event figures per design, in the kernel's output order (attributes of the stepper's events)
EVENT_FIELDS = ("t_contact", "v_contact", "t_last_out", "t_lo", "t_hi", "impact", "peak_force", "rebound",
                "t_release", "t_clear", "t_housed", "v_touch", "peak_brake", "peak_touch", "peak_speed",
                "ever_contact", "housed")
#: final state and energy sums per design, in the kernel's output order
STATE_FIELDS = ("theta", "p", "M", "V", "z", "w", "pb", "W_damper", "W_bellows", "W_buffer", "W_contact", "D_wire",
                "x_min", "x_max", "converged", "end_time", "passes", "steps", "Fc_end")
#: recorded histories, in the kernel's output order (the stepper's ``_HISTORY``)
HISTORY_FIELDS = ("z", "vz", "az", "contact_force", "damper_x", "damper_force", "wire", "bellows", "bellows_pressure")



def damper_arguments(designs) -> tuple:
    """The damper's part of a compiled pantograph kernel's arguments: ``(kind, lin_C, bidirectional,
    positions, diameters, partial, cd1, outlet_area, d0_area, literal, consts)`` for a batch of
    two-chamber designs (:class:`~workbench.damper.design.DamperDesigns`) or of linear dampers."""
    n = len(designs)
    f = lambda a: np.require(a, float, ("C", "W"))  # noqa: E731  writable: read-only compiles again
    if isinstance(designs, DamperDesigns):
        return (TWO_CHAMBER, np.zeros(n), False, f(designs.inlet_positions), f(designs.inlet_diameters),
                designs.shielding == "partial", f(designs.params["Cd1"]), f(designs.outlet_area),
                f(orifices.circle_area(designs.params["d0"])), designs.flow_network == "literal",
                f(model.design_constants(designs)))
    return (LINEAR, f(designs.C), bool(designs.bidirectional), np.zeros((n, 1)), np.zeros((n, 1)), False,
            np.zeros(n), np.zeros(n), np.zeros(n), False, np.zeros((n, len(model.CONSTANTS))))

@numba.njit(cache=True, inline="always")
def _crossing(t0, dt, a0, a1, level):
    """Time of the crossing of ``level`` between ``a0`` (at t0) and ``a1`` (at t0 + dt), linear."""
    d = a1 - a0
    u = (level - a0) / (d if d != 0.0 else 1.0)
    if u < 0.0:
        u = 0.0
    elif u > 1.0:
        u = 1.0
    return t0 + dt * u


@numba.njit(cache=True, inline="always")
def _wire(w, zm, z_wire, K, k_c, c_c, dt):
    """Wire uplift at the step's end: midpoint rule of ``c w' + k_c w = K (z_m - z_w - w)``."""
    rhs = c_c * w / dt - 0.5 * (k_c + K) * w + K * (zm - z_wire)
    return rhs / (c_c / dt + 0.5 * (k_c + K))


@numba.njit(cache=True, inline="always")
def contact_forces(w0, zm, vzm, z_wire, k_s, k_c, c_c, k_b, c_b, d_ramp, dt):
    """Over one step of the head at mid-step height ``zm`` [m] and speed ``vzm`` [m/s]: the wire's
    uplift at the step's end [m], the contact force [N] and the buffer force [N] (every engine).
    Branch-free (selects), so that loops over designs in vector lanes vectorise with it."""
    wi = _wire(w0, zm, z_wire, k_s, k_c, c_c, dt)  # in contact, unless that separates
    dm = zm - z_wire - 0.5 * (w0 + wi)
    apart = dm <= 0.0
    wi = _wire(w0, zm, z_wire, 0.0, k_c, c_c, dt) if apart else wi
    dm = 0.0 if apart else dm
    # damping ramps up over the first d_ramp of penetration: no force jump at contact
    depth = -zm / d_ramp
    f_buf = -k_b * zm - c_b * (depth if depth < 1.0 else 1.0) * vzm
    f_buf = f_buf if (zm < 0.0) & (f_buf > 0.0) else 0.0
    return wi, k_s * dm, f_buf


@numba.njit(cache=True, inline="always")
def secants(th0, p0, th1, p1, z0, M0, V0, z1, M1, V1, x0, x1):
    """The step's symmetric discrete gradient of H and the secants of V, z and x over theta
    (work = force x displacement); for ``|th1 - th0| >= 1e-13`` (:func:`midpoint_derivatives`
    below it)."""
    dth = th1 - th0
    pp = 0.25 * (p0 * p0 + p1 * p1)
    return (pp * (1.0 / M1 - 1.0 / M0) + (V1 - V0)) / dth, (V1 - V0) / dth, (z1 - z0) / dth, (x1 - x0) / dth


@numba.njit(cache=True, inline="always")
def midpoint_derivatives(p0, p1, r):
    """:func:`secants` as the step shrinks: the derivatives at the midpoint, ``r`` its kinematics."""
    pp = 0.25 * (p0 * p0 + p1 * p1)
    return -pp * r[3] / (r[2] * r[2]) + r[5], r[5], r[1], r[7]


@numba.njit(cache=True, inline="always")
def momentum_update(th0, p0, M0, M1, dH, dV, dz, dx, pim, Fd, f_buf, f_con, F_s, dt):
    """The pass's new (p1, theta1): the generalised force of the bellows (mid-step level ``pim``),
    the damper, the buffer and the contact over the step's secants, and the discrete gradient."""
    Q = pim * (dV + F_s * dz) - Fd * dx + (f_buf - f_con) * dz
    pn = p0 + dt * (Q - dH)
    return pn, th0 + dt * 0.5 * (p0 + pn) * 0.5 * (1.0 / M0 + 1.0 / M1)


@numba.njit(cache=True, inline="always")
def _pass(th0, p0, th1, p1, w0, x0, z0, M0, V0, g1, Fd, pb0, Vb0, pb_guess, port, C_port, air, pc, fc, dt):
    """One fixed-point pass of one design's step: the stepper's ``_pass_update`` for one design
    (the bellows' Newton from ``pb_guess``)."""
    F_s, k_s, k_c, c_c, k_b, c_b, z_wire, d_ramp = pc[0], pc[1], pc[2], pc[3], pc[4], pc[5], pc[6], pc[7]
    p_atm, p_set, V_dead = pc[8], pc[9], pc[10]
    z1, M1, V1, x1 = g1[0], g1[2], g1[4], g1[6]
    if abs(th1 - th0) < 1e-13:  # secants -> derivatives at the midpoint
        dH, dV, dz, dx = midpoint_derivatives(p0, p1, kinematics_scalar(0.5 * (th0 + th1), fc))
    else:
        dH, dV, dz, dx = secants(th0, p0, th1, p1, z0, M0, V0, z1, M1, V1, x0, x1)
    zm = 0.5 * (z0 + z1)
    vzm = (z1 - z0) / dt
    wi, f_con, f_buf = contact_forces(w0, zm, vzm, z_wire, k_s, k_c, c_c, k_b, c_b, d_ramp, dt)
    Vb1 = V_dead + (V1 + F_s * z1) / p_set
    pb, ok = bellows_pressure_from(pb0, Vb0, Vb1, dt, port, C_port, air, pb_guess)
    pim = (0.5 * (pb0 + pb) - p_atm) / p_set
    pn, tn = momentum_update(th0, p0, M0, M1, dH, dV, dz, dx, pim, Fd, f_buf, f_con, F_s, dt)
    return pn, tn, abs(tn - th1), wi, f_con, f_buf, pb, pim, ok and pb > 0.0


@numba.njit(cache=True, error_model="numpy")
def _advance(kind, lin_C, bidirectional, positions, diameters, partial, cd1, outlet_area, d0_area, literal, c, span,
             th, pmom, p_prev, w, x, z0, M0, V0, pb, Vb0, pe, pcc, guesses, port, C_port, air, pc, fc, dt, iters, v_eps,
             tol):
    """One time step of one design: predictor, then fixed-point passes until this design's change
    is below the tolerance; the damper's pressure from the committed pass. The first pass's
    Newton iterations start from ``guesses`` (P_e, P_c, bellows), the others from the previous
    pass's result (the roots are the same to the solvers' tolerance). Returns the new
    (p, theta), the last change, wire, contact and buffer forces, bellows pressure and mid-step
    level, the bellows' and the damper's convergence, the chamber pressures, the damper force and
    the number of passes."""
    tol_abs, commit_rel = tol[0], tol[1]
    p1 = 2.0 * pmom - p_prev
    th1 = th + dt * 0.5 * (pmom + p1) / M0
    commit = False
    change = 0.0
    w1, Fc, Fb, pb1, pim, air_ok = w, 0.0, 0.0, pb, 0.0, True
    pe1, pc1, Fd, ok_d = guesses[0], guesses[1], 0.0, True
    pb1 = guesses[2]
    passes = 0
    for it in range(iters):
        passes += 1
        settled = it >= 1 and change <= tol_abs + commit_rel * abs(th1 - th)
        commit = commit or settled or it == iters - 1
        g1 = kinematics_scalar(th1, fc)
        vd = (g1[6] - x) / dt  # the damper at the end of the step, velocity from the step's increment
        if kind == TWO_CHAMBER:
            x1 = g1[6]
            if x1 < span[0]:  # outside the holes' span the rod path is a constant of the design
                k_rod = span[2]
            elif x1 > span[1]:
                k_rod = span[3]
            else:
                k_rod = rod_coefficient(x1, positions, diameters, partial, cd1, outlet_area, d0_area, literal, c)
            pe1, pc1, Fd, ok_d = step_design(pe, pcc, pe1, pc1, x1, vd, math.tanh(vd / v_eps), k_rod, c, dt)
        else:
            Fd = lin_C * vd if (bidirectional or vd > 0.0) else 0.0
        p1, th1, change, w1, Fc, Fb, pb1, pim, air_ok = _pass(th, pmom, th1, p1, w, x, z0, M0, V0, g1, Fd, pb, Vb0,
                                                            pb1, port, C_port, air, pc, fc, dt)
        if commit:
            break
    return p1, th1, change, w1, Fc, Fb, pb1, pim, air_ok, ok_d, pe1, pc1, Fd, passes


# slots of a design's event row (EVENT_FIELDS order, then the previous contact force)
_T_CONTACT, _V_CONTACT, _T_OUT, _T_LO, _T_HI, _IMPACT, _PEAK_F, _REBOUND = 0, 1, 2, 3, 4, 5, 6, 7
_T_RELEASE, _T_CLEAR, _T_HOUSED, _V_TOUCH, _PEAK_BRAKE, _PEAK_TOUCH, _PEAK_SPEED = 8, 9, 10, 11, 12, 13, 14
_EVER, _HOUSED, _FC_PREV = 15, 16, 17


@numba.njit(cache=True)
def _raising_events(ev, t0, dt, cmd, z0, z1, gap0, gap1, vz0, vz1, Fc_end, eo):
    """The stepper's raising events for one design (``eo``: F_s, band, window, z_lo, z_hi,
    settle hold); returns whether its figures are final."""
    F_s, band, window, z_lo, z_hi, hold = eo[0], eo[1], eo[2], eo[3], eo[4], eo[5]
    t1, rel0 = t0 + dt, t0 - cmd
    after = t1 > cmd
    if after and math.isnan(ev[_T_LO]) and z1 >= z_lo:
        ev[_T_LO] = _crossing(rel0, dt, z0, z1, z_lo)
    if after and math.isnan(ev[_T_HI]) and z1 >= z_hi:
        ev[_T_HI] = _crossing(rel0, dt, z0, z1, z_hi)
    if after and ev[_EVER] == 0.0 and Fc_end > 0.0:
        tc = _crossing(rel0, dt, gap0, gap1, 0.0)
        ev[_T_CONTACT] = tc
        ev[_V_CONTACT] = vz0 + (tc - rel0) / dt * (vz1 - vz0)
        ev[_EVER] = 1.0
    if ev[_EVER] == 0.0:
        return False
    if t1 - cmd <= ev[_T_CONTACT] + window:
        ev[_IMPACT] = max(ev[_IMPACT], Fc_end)
    ev[_PEAK_F] = max(ev[_PEAK_F], Fc_end)
    if Fc_end <= 0.0:
        ev[_REBOUND] += dt
    if abs(Fc_end - F_s) > band * F_s:
        ev[_T_OUT] = t1 - cmd
    last = 0.0 if math.isnan(ev[_T_OUT]) else ev[_T_OUT]
    return t1 - cmd - last >= hold


@numba.njit(cache=True)
def _lowering_events(ev, t0, dt, cmd, z0, z1, gap0, gap1, vz0, vz1, az, az_prev, Fc_end, eo):
    """The stepper's lowering events for one design (``eo``: clearance, touchdown hold); returns
    whether its figures are final."""
    clear, hold = eo[6], eo[7]
    t1, rel0 = t0 + dt, t0 - cmd
    after = t1 > cmd
    if after and math.isnan(ev[_T_RELEASE]) and Fc_end <= 0.0:
        ev[_T_RELEASE] = _crossing(rel0, dt, ev[_FC_PREV], Fc_end, 0.0)
    ev[_FC_PREV] = Fc_end
    if after and math.isnan(ev[_T_CLEAR]) and gap1 >= clear:
        ev[_T_CLEAR] = _crossing(rel0, dt, gap0, gap1, clear)
    if after and ev[_HOUSED] == 0.0 and z1 <= 0.0:
        th = _crossing(rel0, dt, z0, z1, 0.0)
        ev[_T_HOUSED] = th
        # the speed at the crossing, from the acceleration before the buffer acted
        ev[_V_TOUCH] = -(vz0 + (th - rel0) * az_prev)
        ev[_HOUSED] = 1.0
    housed = ev[_HOUSED] > 0.0
    if after and not housed:
        ev[_PEAK_BRAKE] = max(ev[_PEAK_BRAKE], az)
    if housed:
        ev[_PEAK_TOUCH] = max(ev[_PEAK_TOUCH], az)
    ev[_PEAK_SPEED] = max(ev[_PEAK_SPEED], -vz1)
    return housed and t1 - cmd - ev[_T_HOUSED] >= hold


@numba.njit(cache=True)
def _record(hist, i, j, z, vz, az, Fc, x, Fd, w, pb, p_atm, p_set):
    for k, val in enumerate((z, vz, az, Fc, x, Fd, w, (pb - p_atm) / p_set, pb - p_atm)):
        hist[k, i, j] = val


@numba.njit(cache=True, parallel=True, error_model="numpy")
def run_designs(kind, lin_C, bidirectional, positions, diameters, partial, cd1, outlet_area, d0_area, literal, consts,
                fc, pc, air, ports, opts, eo, tol, events, state, hist):
    """Raise or lower every design through time, one design per thread.

    ``ports`` (4,): (port pressure [Pa abs], conductance) before and after the command; ``opts``:
    (theta0, w0, dt, command_time, iterations, steps, stop_early, raising, record_every,
    friction_velocity); ``eo``: the events' (F_s, settle band, impact window, z_lo, z_hi, settle
    hold, clearance, touchdown hold); ``tol``: (_TOL_ABS, _COMMIT_REL, _FLAG_ABS). Writes
    ``events`` (n, len(EVENT_FIELDS) + 1), ``state`` (n, len(STATE_FIELDS)) and, if it has samples,
    ``hist`` (len(HISTORY_FIELDS), n, samples).
    """
    n = consts.shape[0]
    th_start, w_start, dt, cmd = opts[0], opts[1], opts[2], opts[3]
    iters, steps, stop_early, raising = int(opts[4]), int(opts[5]), opts[6] > 0.5, opts[7] > 0.5
    every, v_eps = int(opts[8]), opts[9]
    F_s, k_s, c_c, z_wire = pc[0], pc[1], pc[3], pc[6]
    p_atm, p_set, V_dead = pc[8], pc[9], pc[10]
    recording = hist.shape[2] > 0
    for i in numba.prange(n):
        span = (0.0, 0.0, 0.0, 0.0)
        if kind == TWO_CHAMBER:
            span = rod_span(positions[i], diameters[i], partial, cd1[i], outlet_area[i], d0_area[i], literal, consts[i])
        g0 = kinematics_scalar(th_start, fc)
        th, w, pmom, p_prev = th_start, w_start, 0.0, 0.0
        z0, M0, V0, x = g0[0], g0[2], g0[4], g0[6]
        vz, az_prev, pb = 0.0, 0.0, ports[0]
        Vb0 = V_dead + (V0 + F_s * z0) / p_set
        pe, pcc = 0.0, 0.0  # the damper's chamber pressures [Pa gauge]
        pe_old, pc_old, pb_old = pe, pcc, pb  # a step before: the first pass's guesses extrapolate
        W_d, W_b, W_buf, W_c, D_w = 0.0, 0.0, 0.0, 0.0, 0.0
        x_min, x_max, conv = x, x, True
        ev = events[i]
        ev[:] = 0.0
        for k in (_T_CONTACT, _V_CONTACT, _T_OUT, _T_LO, _T_HI, _T_RELEASE, _T_CLEAR, _T_HOUSED, _V_TOUCH):
            ev[k] = math.nan
        ev[_FC_PREV] = k_s * max(z0 - z_wire - w, 0.0)
        if recording:
            _record(hist, i, 0, z0, 0.0, 0.0, ev[_FC_PREV], x, 0.0, w, pb, p_atm, p_set)
        passes, done_step = 0, steps
        for step in range(1, steps + 1):
            t0 = (step - 1) * dt
            after_cmd = t0 + 0.5 * dt > cmd
            port, C_port = (ports[2], ports[3]) if after_cmd else (ports[0], ports[1])
            guesses = (2.0 * pe - pe_old, 2.0 * pcc - pc_old, 2.0 * pb - pb_old)
            pe_old, pc_old, pb_old = pe, pcc, pb
            p1, th1, change, w1, Fc, Fb, pb1, pim, air_ok, ok_d, pe, pcc, Fd, k = _advance(
                kind, lin_C[i], bidirectional, positions[i], diameters[i], partial, cd1[i], outlet_area[i], d0_area[i],
                literal, consts[i], span, th, pmom, p_prev, w, x, z0, M0, V0, pb, Vb0, pe, pcc, guesses, port, C_port,
                air, pc, fc, dt, iters, v_eps, tol)
            passes += k
            conv = conv and ok_d and air_ok and change <= max(tol[2], tol[0] + tol[1] * abs(th1 - th))
            g1 = kinematics_scalar(th1, fc)
            z1, dz1, M1, V1, x1 = g1[0], g1[1], g1[2], g1[4], g1[6]
            dz_step = z1 - z0
            W_d += -Fd * (x1 - x)
            W_b += pim * ((V1 - V0) + F_s * dz_step)
            W_buf += Fb * dz_step
            W_c += -Fc * dz_step
            D_w += c_c * (w1 - w) ** 2 / dt
            vz1 = dz1 * p1 / M1
            az = (vz1 - vz) / dt
            Fc_end = k_s * max(z1 - z_wire - w1, 0.0)
            gap0, gap1 = z_wire + w - z0, z_wire + w1 - z1  # > 0 off the wire
            if raising:
                finished = _raising_events(ev, t0, dt, cmd, z0, z1, gap0, gap1, vz, vz1, Fc_end, eo)
            else:
                finished = _lowering_events(ev, t0, dt, cmd, z0, z1, gap0, gap1, vz, vz1, az, az_prev, Fc_end, eo)
            x_min, x_max = min(x_min, x1), max(x_max, x1)
            p_prev, pmom, th, w, vz, az_prev, pb = pmom, p1, th1, w1, vz1, az, pb1
            M0, V0, z0, x = M1, V1, z1, x1
            Vb0 = V_dead + (V0 + F_s * z0) / p_set
            if recording and step % every == 0:
                _record(hist, i, step // every, z0, vz1, az, Fc_end, x, Fd, w, pb, p_atm, p_set)
            if not (math.isfinite(th) and math.isfinite(pmom) and math.isfinite(pb)):
                conv = False  # beyond the frame's reach or a failed step: flagged, not carried on
                done_step = step
                break
            if stop_early and finished:
                done_step = step
                break
        if recording:
            hist[:, i, done_step // every + 1:] = math.nan
        st = state[i]
        for k, val in enumerate((th, pmom, M0, V0, z0, w, pb, W_d, W_b, W_buf, W_c, D_w, x_min, x_max,
                                 1.0 if conv else 0.0, done_step * dt, float(passes), float(done_step),
                                 k_s * max(z0 - z_wire - w, 0.0))):
            st[k] = val

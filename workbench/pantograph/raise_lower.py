"""Raising and lowering: the one-DOF frame with its damper, bellows, buffer and the contact wire.

Lagrange's equation on the lower-arm angle ``theta`` (:mod:`workbench.pantograph.frame`), with
the generalised momentum ``p = M(theta) theta'`` and the Hamiltonian
``H = p^2 / (2 M(theta)) + V(theta)``, driven by the generalised force
``Q = Q_bellows + Q_damper + Q_buffer + Q_contact``:

- bellows (air spring) through the cam on the lower-arm shaft
  (:mod:`workbench.pantograph.pneumatic`): its air mass changes with the flow through the valve
  plate's raising throttle (from the regulator at the set pressure) or through the exhaust (the
  lowering throttle, or the automatic dropping device's quick exhaust), and its pressure follows
  that mass and the bellows volume ``V_b(theta)`` (polytropic air). The torque at gauge pressure
  ``p_g`` is ``p_g dV_b/dtheta = pi (V'(theta) + F_s z'(theta))`` with ``pi = p_g / p_set``: at
  the set pressure (``pi = 1``) the frame presses the wire with ``F_s`` (70 N) at any height (the
  ideal constant-force cam). Before the command the bellows is vented (raising) or held at the set
  pressure (lowering);
- damper: its force ``F`` (positive in tension) acts against the extension ``x(theta)``:
  ``Q = -F dx/dtheta``; :class:`workbench.damper.coupled.DamperStepper` gives ``F`` for each
  design's own ``(x, v)`` (implicit step of the chamber pressure);
- housed-position buffer: one-sided, ``F_b = max(0, k_b d + c_b min(d/d_r, 1) d')`` upwards at
  the head for a penetration ``d = -z > 0`` below the housed position; the damping builds up over
  the first ``d_r`` (1 mm) so that the force starts from zero at contact (a Kelvin-Voigt contact
  jumps to ``c_b d'``, which a fixed-step iteration cannot settle);
- contact: the head (its suspension ``k_s`` is the contact compliance of the one-DOF frame)
  against the contact wire, a spring ``k_c`` in parallel with the wire's point impedance
  ``c_c = 2 sqrt(T rho)`` (massless: a tensioned string resists a sudden push as a dashpot);
  one-sided: ``F_c = k_s max(0, z - z_w - w)`` with ``c_c w' + k_c w = F_c``.

Time integration (fixed step, every design at once): a symmetric discrete-gradient scheme
(Gonzalez type) for the Hamiltonian part, second order, with the non-conservative forces
evaluated so that each one's work over a step is exactly ``force x displacement`` (damper:
its end-of-step force times the step's ``x`` increment; buffer, contact and bellows at the step's
midpoint: the air's work is its mid-step gauge pressure times the step's volume change). The
bellows pressure takes an implicit midpoint step of its mass balance inside every pass. The
discrete energy balance then holds to round-off and to the convergence of the step's
fixed-point iteration, which is what the energy test checks. The damper's pressure step
is backward Euler inside :class:`DamperStepper`; the iteration calls it with ``commit=False``
and commits on the last pass.

Three engines run this scheme: the default (``engine="compiled"``), :mod:`workbench.pantograph.lanes`,
one numba pass over time for eight designs at once in the vector unit's lanes, the groups in
parallel; :mod:`workbench.pantograph.compiled` (``engine="per_design"``), one pass per design, kept
as the lanes kernel's reference (they agree to round-off); and the Python stepper below (a Python
loop over time steps, numpy over designs, ``engine="python"``), the reference of both.
"""


from __future__ import annotations

import dataclasses
import functools
import math
import time

import numba
import numpy as np
import pandas as pd
from scipy.optimize import brentq

from workbench.damper.coupled import DamperStepper
from workbench.damper.design import DamperDesigns
from workbench.damper.linear import LinearDampers
from workbench.damper.simulate import DEFAULT_FRICTION_VELOCITY
from workbench.errors import InputError
from workbench.pantograph import compiled
from workbench.pantograph import lanes as lanes_kernel
from workbench.pantograph.events import TOUCHDOWN_HOLD, RunEvents
from workbench.pantograph.frame import Frame, FrameState, kinematics, kinematics_scalar
from workbench.pantograph.parameter_set import PantographParameters, as_parameters
from workbench.pantograph.pneumatic import EXHAUSTS, bellows_pressure_step, pneumatic_drive
from workbench.pantograph.threads import limited_numba_threads

MODES = ("raising", "lowering")
ENGINES = ("compiled", "per_design", "python")
DEFAULT_T_END = {"raising": 25.0, "lowering": 8.0}
DEFAULT_DT = 1.0e-3
# the settle hold (settle_hold_time) and the raising-speed span (raising_speed_span_low/high) are
# figure definitions of the installation file
# fixed-point passes per step: the damper's pressure is committed on the pass after the one that
# moved theta by less than _TOL_ABS + _COMMIT_REL of the step's own change (each pass contracts the
# error by dt c/M ~ 0.01-0.1 here, so the committed pass is ~1e-5 of the step off); a step whose
# last pass still moved theta by more than that, and by more than _FLAG_ABS, is flagged unconverged.
# _TOL_ABS (1e-9 rad, a few nanometres at the head) covers a frame at rest; _FLAG_ABS (1e-7 rad,
# ~0.3 micrometre at the head) the turnarounds where the damper's force law switches chamber at
# v = 0 with pressure left in it and the passes chatter at that amplitude.
_TOL_ABS, _COMMIT_REL, _FLAG_ABS = 1e-9, 1e-4, 1e-7
_HISTORY = ("z", "vz", "az", "contact_force", "damper_x", "damper_force", "wire", "bellows", "bellows_pressure")


@dataclasses.dataclass
class RaiseLowerResult:
    """One raising or lowering run of a batch of ``n`` dampers.

    ``metrics`` holds the per-design figures; the histories (``n`` x samples, every
    ``record_every`` steps) are present when recorded: ``t`` [s], head height ``z`` [m] above
    housed, head velocity ``vz`` [m/s] and acceleration ``az`` [m/s^2] (up positive), contact
    force ``contact_force`` [N], damper displacement ``damper_x`` [m] and force
    ``damper_force`` [N], wire uplift ``wire`` [m], bellows level ``bellows`` [-] (gauge pressure
    over the set pressure) and gauge pressure ``bellows_pressure`` [Pa].
    ``energy`` holds per-design totals [J] (see :func:`energy_balance`).
    """

    mode: str
    metrics: pd.DataFrame
    energy: dict
    converged: np.ndarray
    t: np.ndarray | None = None
    history: dict | None = None
    dt: float = DEFAULT_DT
    elapsed_s: float = 0.0
    passes_per_step: float = 0.0
    exhaust: str = "lowering_throttle"


def _stroke(designs, params: PantographParameters) -> np.ndarray:
    if isinstance(designs, DamperDesigns):
        return np.asarray(designs.params["s_a"], dtype=float)
    return np.full(len(designs), params.damper_stroke)


def initial_theta(frame: Frame, mode: str) -> tuple[float, float]:
    """Static starting angle [rad] and wire uplift [m]: housed on the buffers (raising) or pressing
    the wire with the static force at the working height (lowering)."""
    p = frame.params
    if mode == "raising":
        def residual(th):  # gravity torque = buffer force x dz/dtheta
            s = frame.state(th)
            return float(s.dV - p.buffer_stiffness * max(-float(s.z), 0.0) * s.dz)

        th = brentq(residual, frame.theta_housed - 0.04, frame.theta_housed, xtol=1e-15)
        return th, 0.0
    w = p.static_contact_force / p.catenary_stiffness
    z = p.working_height + w + p.static_contact_force / p.head_stiffness
    return float(frame.theta_at_height(z)), w


def _check_options(mode, dt, t_end, iterations, record_every, exhaust):
    if mode not in MODES:
        raise InputError(f"mode must be one of {MODES}, got {mode!r}")
    if not (dt > 0 and math.isfinite(dt)) or dt > 5e-3:
        raise InputError(f"time step dt must be in (0, 5e-3] s (stable with the stiff buffer), got {dt!r}")
    if not t_end > 0:
        raise InputError(f"t_end must be > 0 s, got {t_end!r}")
    if int(iterations) < 1:
        raise InputError(f"iterations must be >= 1, got {iterations!r}")
    if int(record_every) < 1:
        raise InputError(f"record_every must be >= 1, got {record_every!r}")
    if exhaust not in EXHAUSTS:
        raise InputError(f"exhaust must be one of {EXHAUSTS}, got {exhaust!r}")


def simulate(designs: DamperDesigns | LinearDampers, mode: str, params=None, *, dt: float = DEFAULT_DT,
             t_end: float | None = None, dynamic: bool = True, iterations: int = 8,
             command_time: float = 0.0, record: bool = False, record_every: int = 10,
             settle_band: float | None = None, impact_window: float | None = None,
             clearance: float | None = None, stop_early: bool | None = None,
             exhaust: str = "lowering_throttle", engine: str = "compiled",
             numba_threads: int | None = None) -> RaiseLowerResult:
    """Raise or lower the pantograph once for every damper design; per-design events by masks.

    Parameters
    ----------
    designs : DamperDesigns or LinearDampers (n designs)
    mode : "raising" (from housed, raise command at ``command_time``) or "lowering" (from the
        static contact at the working height, lower command at ``command_time``)
    params : PantographParameters, a mapping of overrides, or None (the representative set)
    dt : [s] fixed time step (<= 1 ms resolves the damper's compressibility lag)
    t_end : [s] simulated time (default 25 s raising, 8 s lowering)
    dynamic : keep the damper's oil-compressibility storage (else quasi-static damper)
    iterations : at most this many fixed-point passes per step (two suffice on most steps; the
        pass after the change in theta falls below 1e-4 of the step's own change is the last)
    record : keep histories (every ``record_every`` steps) for figures
    settle_band, impact_window, clearance : override the parameter set's figure definitions
    stop_early : stop once every design's figures are final (all settled ``settle_hold_time`` in
        band, or all housed ``TOUCHDOWN_HOLD`` ago); default: when not recording
    exhaust : lowering path, ``"lowering_throttle"`` (the valve plate's, a normal lowering) or
        ``"quick_exhaust"`` (the automatic dropping device's valve opened as well)
    engine : ``"compiled"`` (default: one numba pass over time for eight designs at once in the
        vector unit's lanes, :mod:`workbench.pantograph.lanes`), ``"per_design"`` (one numba pass
        per design, the designs in parallel, :mod:`workbench.pantograph.compiled`: the lanes
        kernel's reference) or ``"python"`` (the reference stepper: a Python loop over time steps,
        numpy over designs). The quasi-static damper (``dynamic=False``) is stepped by the Python
        stepper whatever the engine
    numba_threads : threads for the numba kernels during the run (restored after). Default: numba's
        setting for the compiled engines (the designs are shared out); 1 for the Python stepper (one
        step of its damper kernel is too small to share out, and thread hand-offs cost more than
        they gain)
    """
    if engine not in ENGINES:
        raise InputError(f"engine must be one of {ENGINES}, got {engine!r}")
    kernel = engine != "python" and dynamic
    if numba_threads is None and not kernel:
        numba_threads = 1
    run = functools.partial(_simulate_compiled, lanes=engine == "compiled") if kernel else _simulate
    with limited_numba_threads(numba_threads):
        return run(designs, mode, params, dt=dt, t_end=t_end, dynamic=dynamic, iterations=iterations,
                   command_time=command_time, record=record, record_every=record_every,
                   settle_band=settle_band, impact_window=impact_window, clearance=clearance,
                   stop_early=(not record) if stop_early is None else bool(stop_early), exhaust=exhaust)


def _simulate(designs, mode, params, *, dt, t_end, dynamic, iterations, command_time, record, record_every,
              settle_band, impact_window, clearance, stop_early, exhaust) -> RaiseLowerResult:
    p = as_parameters(params)
    t_end = DEFAULT_T_END.get(mode, 0.0) if t_end is None else float(t_end)
    _check_options(mode, dt, t_end, iterations, record_every, exhaust)
    start = time.perf_counter()

    frame = Frame(p)
    drive = pneumatic_drive(p)
    n = len(designs)
    stepper = DamperStepper(designs, dynamic=dynamic)
    stroke = _stroke(designs, p)
    F_s, k_s, k_c, c_c = p.static_contact_force, p.head_stiffness, p.catenary_stiffness, p.contact_wire_impedance
    k_b, z_wire = p.buffer_stiffness, p.working_height
    raising = mode == "raising"
    # the bellows' port before and after the command: (port pressure [Pa abs], conductance)
    vent = (drive.atmospheric_pressure, drive.exhaust_conductance(exhaust))
    feed = (drive.supply_pressure, drive.raising_conductance)
    ports = (vent, feed) if raising else (feed, vent)

    th0_scalar, w0_scalar = initial_theta(frame, mode)
    th = np.full(n, th0_scalar)
    w = np.full(n, w0_scalar)
    s0 = frame.state(th)
    pmom = np.zeros(n)
    x = s0.x.copy()
    vz = np.zeros(n)
    pb = np.full(n, ports[0][0])  # vented housed, or at the set pressure pressing the wire
    # energy bookkeeping (work done on the frame by each force, and the wire's dissipation)
    W_damper, W_bellows, W_buffer, W_contact, D_wire = (np.zeros(n) for _ in range(5))
    E0 = s0.V.copy()  # kinetic energy is zero at the start
    E_springs0 = 0.5 * k_c * w**2 + 0.5 * k_s * np.maximum(s0.z - z_wire - w, 0.0) ** 2

    converged = np.ones(n, dtype=bool)
    x_min, x_max = x.copy(), x.copy()
    events = RunEvents(mode, n, p, p.settle_band if settle_band is None else float(settle_band),
                     p.impact_window if impact_window is None else float(impact_window),
                     p.clearance_distance if clearance is None else float(clearance), command_time,
                     k_s * np.maximum(s0.z - z_wire - w, 0.0))

    steps = int(round(t_end / dt))
    rec = _Recorder(n, steps, record_every) if record else None
    if rec is not None:
        rec.put(0, 0.0, z=s0.z, vz=0.0, az=0.0, contact_force=events.Fc_prev, damper_x=x, damper_force=0.0, wire=w,
                bellows=(pb - drive.atmospheric_pressure) / drive.set_pressure,
                bellows_pressure=pb - drive.atmospheric_pressure)

    M0, V0, z0 = s0.M, s0.V, s0.z
    Vb0 = drive.volume(V0, z0, F_s)
    fc = frame.constants
    pc = np.array([F_s, k_s, k_c, c_c, k_b, p.buffer_damping, z_wire, p.buffer_damping_ramp,
                   drive.atmospheric_pressure, drive.set_pressure, drive.dead_volume])
    Fd = np.zeros(n)
    az_prev = np.zeros(n)
    p_prev = pmom.copy()
    change = np.zeros(n)
    passes = 0
    for step in range(1, steps + 1):
        t0 = (step - 1) * dt
        port, C_port = ports[1] if t0 + 0.5 * dt > command_time else ports[0]
        # predictor: extrapolated momentum, then theta from it
        p1 = 2.0 * pmom - p_prev
        th1 = th + dt * 0.5 * (pmom + p1) / M0
        commit = False
        for it in range(int(iterations)):
            # commit the damper's pressure on the pass that will be the last: once the previous
            # pass moved theta by less than the tolerance (or at the last allowed pass)
            settled = it >= 1 and bool(np.all(change <= _TOL_ABS + _COMMIT_REL * np.abs(th1 - th)))
            commit = commit or settled or it == int(iterations) - 1
            geo1 = kinematics(th1, fc)
            # damper at the end of the step, velocity from the step's increment
            Fd = stepper.force(geo1[6], (geo1[6] - x) / dt, dt, commit=commit)
            p1, th1, change, w1, Fc, Fb, pb1, pi_m, air_ok = _pass_update(
                th, pmom, th1, p1, w, x, z0, M0, V0, geo1, Fd, pb, Vb0, port, C_port, drive.air, pc, fc, dt)
            if commit:
                break
        passes += it + 1
        converged &= (change <= np.maximum(_FLAG_ABS, _TOL_ABS + _COMMIT_REL * np.abs(th1 - th))) & air_ok
        s1 = FrameState(th1, *kinematics(th1, fc))  # NaN beyond the frame's reach: flagged at the end
        dz_step = s1.z - z0
        W_damper += -Fd * (s1.x - x)
        W_bellows += pi_m * ((s1.V - V0) + F_s * dz_step)
        W_buffer += Fb * dz_step
        W_contact += -Fc * dz_step
        D_wire += c_c * (w1 - w) ** 2 / dt
        vz1 = s1.dz * p1 / s1.M
        az = (vz1 - vz) / dt
        Fc_end = k_s * np.maximum(s1.z - z_wire - w1, 0.0)
        events.update(t0, dt, z0, s1.z, w, w1, vz, vz1, az, az_prev, Fc_end)
        finished = stop_early and events.done(t0 + dt)
        x_min = np.minimum(x_min, s1.x)
        x_max = np.maximum(x_max, s1.x)
        p_prev, pmom, th, w, vz, az_prev, pb = pmom, p1, th1, w1, vz1, az, pb1
        M0, V0, z0, x = s1.M, s1.V, s1.z, s1.x
        Vb0 = drive.volume(V0, z0, F_s)
        if rec is not None:
            rec.put(step, t0 + dt, z=z0, vz=vz1, az=az, contact_force=Fc_end, damper_x=x, damper_force=Fd, wire=w,
                    bellows=(pb - drive.atmospheric_pressure) / drive.set_pressure,
                    bellows_pressure=pb - drive.atmospheric_pressure)
        if finished:
            t_end, steps = t0 + dt, step
            break

    finite = np.isfinite(th) & np.isfinite(pmom) & np.isfinite(pb)
    converged &= finite & stepper.converged
    E_springs = 0.5 * k_c * w**2 + 0.5 * k_s * np.maximum(z0 - z_wire - w, 0.0) ** 2
    energy = {
        "kinetic": 0.5 * pmom**2 / M0, "potential_lost": E0 - V0, "damper_dissipated": -W_damper,
        "bellows_work": W_bellows, "buffer_absorbed": -W_buffer, "contact_on_frame": W_contact,
        "wire_dissipated": D_wire, "contact_springs_change": E_springs - E_springs0,
        "buffer_stored": 0.5 * k_b * np.maximum(-z0, 0.0) ** 2,
    }
    metrics = events.metrics(t_end, k_s * np.maximum(z0 - z_wire - w, 0.0))
    metrics["damper_x_min_m"] = x_min
    metrics["damper_x_max_m"] = x_max
    metrics["stroke_ok"] = (x_min >= -0.5 * stroke) & (x_max <= 0.5 * stroke)
    metrics["converged"] = converged
    metrics["end_time_s"] = t_end
    out = RaiseLowerResult(mode=mode, metrics=metrics, energy=energy, converged=converged, dt=dt,
                           elapsed_s=time.perf_counter() - start, passes_per_step=passes / max(steps, 1),
                           exhaust=exhaust)
    if rec is not None:
        out.t, out.history = rec.result()
    return out


def _simulate_compiled(designs, mode, params, *, dt, t_end, dynamic, iterations, command_time, record,
                       record_every, settle_band, impact_window, clearance, stop_early, exhaust,
                       lanes: bool = True) -> RaiseLowerResult:
    """:func:`_simulate` in one compiled pass: the designs in vector lanes (:mod:`workbench.pantograph.lanes`)
    or one design per thread (:mod:`workbench.pantograph.compiled`)."""
    p = as_parameters(params)
    t_end = DEFAULT_T_END.get(mode, 0.0) if t_end is None else float(t_end)
    _check_options(mode, dt, t_end, iterations, record_every, exhaust)
    start = time.perf_counter()
    frame, drive, n = Frame(p), pneumatic_drive(p), len(designs)
    stroke = _stroke(designs, p)
    vent = (drive.atmospheric_pressure, drive.exhaust_conductance(exhaust))
    feed = (drive.supply_pressure, drive.raising_conductance)
    ports = np.array((vent + feed) if mode == "raising" else (feed + vent), dtype=float)
    th0, w0 = initial_theta(frame, mode)
    s0 = frame.state(th0)
    band = p.settle_band if settle_band is None else float(settle_band)
    window = p.impact_window if impact_window is None else float(impact_window)
    clear = p.clearance_distance if clearance is None else float(clearance)
    z_lo, z_hi = (f * p.working_height for f in (p.raising_speed_span_low, p.raising_speed_span_high))
    steps = int(round(t_end / dt))
    opts = np.array([th0, w0, dt, command_time, int(iterations), steps, float(stop_early), float(mode == "raising"),
                     int(record_every), DEFAULT_FRICTION_VELOCITY], dtype=float)
    eo = np.array([p.static_contact_force, band, window, z_lo, z_hi, p.settle_hold_time, clear, TOUCHDOWN_HOLD])
    pc = np.array([p.static_contact_force, p.head_stiffness, p.catenary_stiffness, p.contact_wire_impedance,
                   p.buffer_stiffness, p.buffer_damping, p.working_height, p.buffer_damping_ramp,
                   drive.atmospheric_pressure, drive.set_pressure, drive.dead_volume])
    kind, lin_C, bidirectional, *arrays = compiled.damper_arguments(designs)
    n_rec = len(range(0, steps + 1, int(record_every))) if record else 0
    events = np.empty((n, len(compiled.EVENT_FIELDS) + 1))
    state = np.empty((n, len(compiled.STATE_FIELDS)))
    hist = np.empty((len(compiled.HISTORY_FIELDS), n, n_rec))
    args = (kind, lin_C, bidirectional, *arrays, frame.constants, pc, drive.air, ports, opts, eo,
            np.array([_TOL_ABS, _COMMIT_REL, _FLAG_ABS]), events, state, hist)
    if lanes:  # fewer designs than lanes: one group of n lanes (the vector loops' remainder code)
        lanes_kernel.run_lanes(*args, max(1, min(lanes_kernel.LANES, n)))
    else:
        compiled.run_designs(*args)
    ev = RunEvents(mode, n, p, band, window, clear, command_time, np.zeros(n))
    for k, name in enumerate(compiled.EVENT_FIELDS):
        setattr(ev, name, events[:, k] > 0.5 if name in ("ever_contact", "housed") else events[:, k].copy())
    st = dict(zip(compiled.STATE_FIELDS, state.T))
    z, w = st["z"], st["w"]
    k_s, k_c, z_wire = p.head_stiffness, p.catenary_stiffness, p.working_height
    energy = {
        "kinetic": 0.5 * st["p"] ** 2 / st["M"], "potential_lost": float(s0.V) - st["V"],
        "damper_dissipated": -st["W_damper"], "bellows_work": st["W_bellows"], "buffer_absorbed": -st["W_buffer"],
        "contact_on_frame": st["W_contact"], "wire_dissipated": st["D_wire"],
        "contact_springs_change": (0.5 * k_c * w**2 + 0.5 * k_s * np.maximum(z - z_wire - w, 0.0) ** 2)
        - (0.5 * k_c * w0**2 + 0.5 * k_s * max(float(s0.z) - z_wire - w0, 0.0) ** 2),
        "buffer_stored": 0.5 * p.buffer_stiffness * np.maximum(-z, 0.0) ** 2,
    }
    converged = st["converged"] > 0.5
    metrics = ev.metrics(st["end_time"], st["Fc_end"])
    metrics["damper_x_min_m"], metrics["damper_x_max_m"] = st["x_min"], st["x_max"]
    metrics["stroke_ok"] = (st["x_min"] >= -0.5 * stroke) & (st["x_max"] <= 0.5 * stroke)
    metrics["converged"] = converged
    metrics["end_time_s"] = st["end_time"]
    out = RaiseLowerResult(mode=mode, metrics=metrics, energy=energy, converged=converged, dt=dt,
                           elapsed_s=time.perf_counter() - start,
                           passes_per_step=float(st["passes"].sum() / max(st["steps"].sum(), 1.0)), exhaust=exhaust)
    if record:
        last = int(st["steps"].max()) // int(record_every) + 1
        idx = np.arange(last) * int(record_every)
        out.t = np.where(idx > 0, (idx - 1) * dt + dt, 0.0)  # the stepper's step times, to the last bit
        out.history = {k: hist[j, :, :last] for j, k in enumerate(compiled.HISTORY_FIELDS)}
    return out


class _Recorder:
    """Histories every ``every`` steps, (n, samples) per quantity."""

    def __init__(self, n, steps, every):
        self.idx = list(range(0, steps + 1, int(every)))
        self.hist = {k: np.empty((n, len(self.idx))) for k in _HISTORY}
        self.t = np.empty(len(self.idx))
        self.i = 0

    def put(self, step, t, **values):
        if self.i < len(self.idx) and step == self.idx[self.i]:
            for k, v in values.items():
                self.hist[k][:, self.i] = v
            self.t[self.i] = t
            self.i += 1

    def result(self):
        return self.t[: self.i], {k: v[:, : self.i] for k, v in self.hist.items()}


@numba.njit(cache=True)
def _pass_update(th0, p0, th1, p1, w0, x0, z0, M0, V0, geo1, Fd, pb0, Vb0, port, C_port, air, pc, fc, dt):
    """One fixed-point pass of the step for every design: new (p1, theta1), |change of theta1|,
    the wire uplift, contact force and buffer force used, and the bellows pressure at the step's
    end [Pa abs], its mid-step level ``pi_m`` and whether its step converged (module docstring)."""
    F_s, k_s, k_c, c_c, k_b, c_b, z_wire, d_ramp = pc[0], pc[1], pc[2], pc[3], pc[4], pc[5], pc[6], pc[7]
    p_atm, p_set, V_dead = pc[8], pc[9], pc[10]
    n = th0.shape[0]
    p_new, th_new, change = np.empty(n), np.empty(n), np.empty(n)
    w1, Fc, Fb = np.empty(n), np.empty(n), np.empty(n)
    pb1, pi_m, ok = np.empty(n), np.empty(n), np.empty(n, dtype=np.bool_)
    for i in range(n):
        z1, M1, V1, x1 = geo1[0, i], geo1[2, i], geo1[4, i], geo1[6, i]
        dth = th1[i] - th0[i]
        pp = 0.25 * (p0[i] * p0[i] + p1[i] * p1[i])
        if abs(dth) < 1e-13:  # secants -> derivatives at the midpoint
            r = kinematics_scalar(0.5 * (th0[i] + th1[i]), fc)
            dH = -pp * r[3] / (r[2] * r[2]) + r[5]
            dV, dz, dx = r[5], r[1], r[7]
        else:  # symmetric discrete gradient of H, and secants (work = force x displacement)
            dH = (pp * (1.0 / M1 - 1.0 / M0[i]) + (V1 - V0[i])) / dth
            dV, dz, dx = (V1 - V0[i]) / dth, (z1 - z0[i]) / dth, (x1 - x0[i]) / dth
        zm = 0.5 * (z0[i] + z1)
        vzm = (z1 - z0[i]) / dt
        wi, f_con, f_buf = compiled.contact_forces(w0[i], zm, vzm, z_wire, k_s, k_c, c_c, k_b, c_b, d_ramp, dt)
        # the bellows: its volume at the step's end through the cam, its pressure by the mass balance
        Vb1 = V_dead + (V1 + F_s * z1) / p_set
        pb, ok_i = bellows_pressure_step(pb0[i], Vb0[i], Vb1, dt, port, C_port, air)
        pim = (0.5 * (pb0[i] + pb) - p_atm) / p_set
        Q = pim * (dV + F_s * dz) - Fd[i] * dx + (f_buf - f_con) * dz
        pn = p0[i] + dt * (Q - dH)
        tn = th0[i] + dt * 0.5 * (p0[i] + pn) * 0.5 * (1.0 / M0[i] + 1.0 / M1)
        change[i] = abs(tn - th1[i])
        p_new[i], th_new[i], w1[i], Fc[i], Fb[i] = pn, tn, wi, f_con, f_buf
        pb1[i], pi_m[i], ok[i] = pb, pim, ok_i and pb > 0.0
    return p_new, th_new, change, w1, Fc, Fb, pb1, pi_m, ok


def energy_balance(result: RaiseLowerResult) -> dict:
    """Per-design energy accounts [J] and the residual of the balance.

    ``potential_lost + bellows_work = kinetic + damper_dissipated + buffer_absorbed + contact``
    where ``contact = -contact_on_frame`` is the work the frame did on the contact (its springs'
    change plus the wire's dissipation, checked by ``contact_residual``) and ``buffer_absorbed``
    is what the buffer stored (``buffer_stored``) and dissipated; ``bellows_work`` is the air's
    work on the frame, its gauge pressure times the bellows' volume change. Returns the terms and
    ``residual`` (left minus right).
    """
    e = result.energy
    left = e["potential_lost"] + e["bellows_work"]
    right = e["kinetic"] + e["damper_dissipated"] + e["buffer_absorbed"] - e["contact_on_frame"]
    return {**e, "residual": left - right,
            "contact_residual": -e["contact_on_frame"] - e["contact_springs_change"] - e["wire_dissipated"]}


def raising_metrics(designs: DamperDesigns | LinearDampers, params=None, **options) -> pd.DataFrame:
    """Raising figures per design (one row each), times from the raise command:
    ``time_to_contact_s``; ``contact_speed_m_s`` (head speed at first contact, up);
    ``impact_force_N`` (peak contact force within ``impact_window`` of first contact);
    ``settle_time_s`` (until the contact force stays within ``settle_band`` of the static force;
    NaN if not settled ``settle_hold_time`` before the end); ``final_contact_force_N``;
    ``raising_speed_m_s`` (mean head speed between 25 % and 75 % of the working height: the
    steady rise the throttle allows); ``peak_contact_force_N`` and ``overshoot_percent`` (its excess
    over the static force, any time after contact); ``rebound_time_s`` (time off the wire after first
    contact: the head bouncing); damper stroke range, ``stroke_ok`` and
    ``converged``. Options as :func:`simulate`."""
    options.pop("record", None)
    return _metrics_retrying(designs, "raising", params, options)


def lowering_metrics(designs: DamperDesigns | LinearDampers, params=None, **options) -> pd.DataFrame:
    """Lowering figures per design (one row each), times from the lower command:
    ``lowering_time_s`` (to the housed position, first contact with the rubber stops),
    ``clear_time_s`` (until the head is ``clearance`` below the wire), ``touchdown_velocity_m_s``
    (downward speed at touchdown), ``peak_deceleration_m_s2`` (largest upward head acceleration
    before touchdown: the damper's braking), ``touchdown_deceleration_m_s2`` (on the stops),
    ``peak_speed_m_s``, ``release_time_s`` (the contact force reaches zero),
    ``touchdown_to_peak_speed`` (touchdown over peak speed: near 0 when the damper's cushion brings
    the head nearly to rest before the stops, the paper's Fig. 12 c-d), damper stroke range,
    ``stroke_ok`` and ``converged``. Options as :func:`simulate` (``exhaust`` picks the valve
    plate's lowering throttle or the automatic dropping device's quick exhaust)."""
    options.pop("record", None)
    return _metrics_retrying(designs, "lowering", params, options)


#: a design flagged unconverged is run again with the step halved, at most this many times
STEP_RETRIES = 2


def _metrics_retrying(designs, mode: str, params, options: dict) -> pd.DataFrame:
    """The figures of :func:`simulate`, with the designs its fixed-point check flags run again at
    half the step (up to :data:`STEP_RETRIES` times; the step each row used is ``dt_s``).

    At 1 ms the passes can chatter at a turnaround of the quick exhaust's hard fall (1.4 % of the
    ``j6h36_sobol_lowering`` designs); at 0.5 ms they converge, and the figures of the flagged runs
    differ from the converged ones by ~1e-4 s (measured): a finer step, not a
    different answer. A design still flagged at the finest step stays flagged."""
    res = simulate(designs, mode, params, **options)
    table = res.metrics.copy()
    table["dt_s"] = res.dt
    dt = res.dt
    for _ in range(STEP_RETRIES):
        bad = np.flatnonzero(~table["converged"].to_numpy(dtype=bool))
        if not len(bad):
            break
        dt *= 0.5
        again = simulate(designs[bad], mode, params, **{**options, "dt": dt}).metrics
        for col in again.columns:
            table[col] = table[col].astype(np.result_type(table[col].dtype, again[col].dtype))
            table.iloc[bad, table.columns.get_loc(col)] = again[col].to_numpy()
        table.iloc[bad, table.columns.get_loc("dt_s")] = dt
    return table

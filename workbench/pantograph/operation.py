"""Operation: the DSA380 three-mass pantograph, with the damper as its lower-frame damping, against
a catenary. Vectorised over damper designs.

Pantograph (head ``y1``, upper frame ``y2``, lower frame ``y3``; up positive, zero with every
spring at rest and the head at the unloaded contact-wire height)::

    m1 y1'' = -k1 (y1 - y2) - c1 (y1' - y2') - F_c + F_aero(v)
    m2 y2'' =  k1 (y1 - y2) + c1 (y1' - y2') - k2 (y2 - y3) - c2 (y2' - y3')
    m3 y3'' =  k2 (y2 - y3) + c2 (y2' - y3') - k3 y3 + F_s + r F_d(x, x')

The published lower-frame damping (70 N s/m) is replaced by the damper through the lever ratio
``r = -dx/dz_head`` at the working height (:mod:`workbench.pantograph.frame`): upward motion
compresses the damper, ``x = x_w - r (y3 - y3_0)``, and the damper's force ``F_d`` (positive in
tension, full nonlinear law, :class:`~workbench.damper.coupled.DamperStepper`) pushes the lower
frame up by ``r F_d`` when it extends. ``C r^2`` is its linear equivalent (172 kN s/m through
1/51.5 is 65 N s/m). The static uplift ``F_s`` acts on the lower frame (the bellows drive the
frame), the aerodynamic uplift ``F_aero = 0.00095 v^2 + 0.0017 v - 0.2`` (v in km/h) on the head
(the collector head and its horns make most of it) — both DSA380 figures.

Catenary, ``model``:

- ``"stiffness"``: the contact-point stiffness along the line,
  ``k(s) = k0 [1 + a cos(2 pi s/L) + b cos(2 pi (s - s_d)/L_d)]`` (span and dropper periodicity;
  the parameter file gives k0, a, b, L, L_d, s_d and their derivation from the EN 50318
  catenary) and, as an option, a dashpot ``c`` (default 0: the classic stiffness model),
  ``F_c = max(0, k(s) y1 + c y1')`` while ``y1 > 0``: a massless wire that follows the head.
- ``"finite_element"``: :func:`workbench.catenary.simulate_passage` on a parameter set of
  :mod:`workbench.catenary` (default EN 50318). The damper enters through its lower-frame
  damping callback with its full force law: the stroke ``x = x_w + integral x' dt`` (trapezoidal,
  as the Newmark step) from the working-point displacement ``x_w``, and the chamber pressure with
  the oil's compressibility, advanced once per settled step (``end_step``) by the backward-Euler
  pressure step of :class:`~workbench.damper.coupled.DamperStepper`.

Integration (stiffness model): implicit midpoint rule for the linear chain (one 3 x 3 matrix,
shared by the batch), contact force at the step's midpoint, damper force at the step's end
(backward-Euler pressure step), a few fixed-point passes per step; fixed step.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np
import pandas as pd

from workbench.catenary import Catenary, LumpedPantograph, simulate_passage
from workbench.catenary.postprocess import lowpass_filter
from workbench.damper.coupled import DamperStepper
from workbench.damper.design import DamperDesigns
from workbench.damper.linear import LinearDampers
from workbench.damper.simulate import DEFAULT_FRICTION_VELOCITY
from workbench.errors import InputError, unknown_name_message
from workbench.pantograph import compiled, operation_kernel
from workbench.pantograph.frame import Frame
from workbench.pantograph.metrics import DEFAULT_BAND, DEFAULT_CUTOFF, contact_force_figures
from workbench.pantograph.parameter_set import PantographParameters, as_parameters
from workbench.pantograph.raise_lower import initial_theta
from workbench.pantograph.threads import limited_numba_threads

CATENARY_MODELS = ("stiffness", "finite_element")


def aerodynamic_uplift(speed_kmh, params: PantographParameters | None = None):
    """Aerodynamic uplift [N] at ``speed_kmh`` [km/h] (DSA380: 0.00095 v^2 + 0.0017 v - 0.2)."""
    p = as_parameters(params)
    v = np.asarray(speed_kmh, dtype=float)
    return p.aero_c2 * v**2 + p.aero_c1 * v + p.aero_c0


def catenary_stiffness(s, params: PantographParameters | None = None):
    """Contact-point stiffness [N/m] at abscissa ``s`` [m] (span and dropper periodicity)."""
    p = as_parameters(params)
    s = np.asarray(s, dtype=float)
    in_span = np.mod(s, p.span_length)
    return p.catenary_stiffness * (1.0 + p.catenary_span_variation * np.cos(2 * np.pi * in_span / p.span_length)
                                   + p.catenary_dropper_variation
                                   * np.cos(2 * np.pi * (in_span - p.dropper_phase) / p.dropper_spacing))


@dataclasses.dataclass(frozen=True)
class WorkingPoint:
    """The damper at the working height: frame angle [rad], damper displacement x_w [m] and
    lever ``r = -dx/dz_head`` [-] (> 0)."""

    theta: float
    damper_x: float
    lever: float


def working_point(params: PantographParameters | None = None) -> WorkingPoint:
    """The frame pressing the wire with the static force at the working height."""
    frame = Frame(as_parameters(params))
    th, _ = initial_theta(frame, "lowering")
    st = frame.state(th)
    return WorkingPoint(theta=float(th), damper_x=float(st.x), lever=float(-st.lever_ratio))


def three_mass_matrices(params: PantographParameters | None = None):
    """M, C, K (3 x 3) of the chain without the lower-frame damping, head first."""
    p = as_parameters(params)
    m = np.array([p.op_head_mass, p.op_upper_frame_mass, p.op_lower_frame_mass])
    k = np.array([p.head_stiffness, p.op_upper_frame_stiffness, p.op_lower_frame_stiffness])
    c = np.array([p.op_head_damping, p.op_upper_frame_damping, 0.0])

    def chain(values):
        A = np.diag(values.astype(float))
        for i in range(2):
            A[i + 1, i + 1] += values[i]
            A[i, i + 1] -= values[i]
            A[i + 1, i] -= values[i]
        return A

    return np.diag(m), chain(c), chain(k)


@dataclasses.dataclass
class OperationResult:
    """An operating run of ``n`` dampers. Arrays (n, samples) unless noted.

    ``figures``: one row per design (:func:`~workbench.pantograph.metrics.contact_force_figures`);
    ``window``: the assessed samples (samples,); ``t`` [s] and ``position_m`` [m] (samples,).
    """

    model: str
    speed_kmh: float
    t: np.ndarray
    position_m: np.ndarray
    contact_force: np.ndarray
    contact_force_filtered: np.ndarray
    head_displacement: np.ndarray
    window: np.ndarray
    figures: pd.DataFrame
    nominal_force_N: float
    working_point: WorkingPoint
    converged: np.ndarray
    damper_x: np.ndarray | None = None
    damper_force: np.ndarray | None = None
    elapsed_s: float = 0.0
    extra: dict = dataclasses.field(default_factory=dict)


def simulate_operation(designs: DamperDesigns | LinearDampers, params=None, *, speed_kmh: float = 300.0,
                       catenary: str | dict = "stiffness", dt: float = 1e-3, n_spans: int = 12,
                       skip_spans: int = 4, dynamic: bool = True, iterations: int = 6,
                       catenary_damping: float = 0.0, band: float = DEFAULT_BAND,
                       cutoff_Hz: float = DEFAULT_CUTOFF, record: bool = True,
                       numba_threads: int | None = 1, engine: str = "compiled") -> OperationResult:
    """Run the three-mass pantograph with each damper along a catenary at constant speed.

    Parameters
    ----------
    designs : DamperDesigns or LinearDampers (n designs)
    params : PantographParameters, mapping of overrides, or None
    speed_kmh : train speed [km/h]
    catenary : ``"stiffness"`` / ``"finite_element"``, or a mapping ``{"model": ..., ...}``;
        finite-element options: ``parameter_set`` (default ``"en50318"``), ``element_size_m``
        (0.25), ``contact_stiffness_N_per_m`` (50e3), ``central_spans`` (2)
    dt : time step [s]
    n_spans, skip_spans : stiffness model: spans run, and spans left out of the assessment (the
        start-up transient)
    dynamic : damper with oil compressibility (both catenary models)
    iterations : at most this many fixed-point passes per step
    catenary_damping : stiffness model: dashpot at the contact point [N s/m]
    band, cutoff_Hz : normal band (relative half-width) and low-pass cut-off [Hz]
    record : keep head displacement and damper histories (the contact force is always kept)
    engine : stiffness model: ``"compiled"`` (default; one compiled pass per design for the
        two-chamber and the linear damper, :mod:`workbench.pantograph.operation_kernel`) or
        ``"python"`` (the numpy loop over time, its reference; every damper model)
    """
    p = as_parameters(params)
    options = {"model": catenary} if isinstance(catenary, str) else dict(catenary)
    model = options.pop("model", "stiffness")
    if model not in CATENARY_MODELS:
        raise InputError(unknown_name_message("catenary model", str(model), CATENARY_MODELS))
    if not speed_kmh > 0:
        raise InputError(f"speed_kmh must be > 0, got {speed_kmh!r}")
    if engine not in ("compiled", "python"):
        raise InputError(f"engine must be 'compiled' or 'python', got {engine!r}")
    with limited_numba_threads(numba_threads):
        if model == "finite_element":
            return _simulate_fe(designs, p, speed_kmh, dt, band, cutoff_Hz, options, dynamic)
        if options:
            raise InputError(f"the stiffness catenary takes no options {sorted(options)}; "
                             "set catenary stiffness values through the pantograph parameters")
        return _simulate_stiffness(designs, p, speed_kmh, dt, n_spans, skip_spans, dynamic, iterations,
                                   catenary_damping, band, cutoff_Hz, record, engine)


def _simulate_stiffness(designs, p, speed_kmh, dt, n_spans, skip_spans, dynamic, iterations, c_cat, band,
                        cutoff_Hz, record, engine) -> OperationResult:
    start = time.perf_counter()
    if not (0 < dt <= 2e-3):
        raise InputError(f"time step dt must be in (0, 2e-3] s, got {dt!r}")
    if not (int(n_spans) >= 2 and 0 <= int(skip_spans) < int(n_spans)):
        raise InputError(f"need n_spans >= 2 and 0 <= skip_spans < n_spans, got {n_spans=}, {skip_spans=}")
    if c_cat < 0:
        raise InputError(f"catenary_damping must be >= 0 N s/m, got {c_cat!r}")
    n = len(designs)
    wp = working_point(p)
    r = wp.lever
    v_train = speed_kmh / 3.6
    F_s = p.static_contact_force
    F_a = float(aerodynamic_uplift(speed_kmh, p))
    M, C, K = three_mass_matrices(p)
    A = M / dt + 0.5 * C + 0.25 * dt * K
    B = M / dt - 0.5 * C - 0.25 * dt * K
    Ainv_T = np.linalg.inv(A).T

    # static start with the head pressing the wire at s = 0
    K0 = K.copy()
    K0[0, 0] += float(catenary_stiffness(0.0, p))
    q_static = np.linalg.solve(K0, np.array([F_a, 0.0, F_s]))
    length = n_spans * p.span_length
    steps = int(math.floor(length / (v_train * dt)))
    t = dt * np.arange(steps + 1)
    s = v_train * t
    k_mid = catenary_stiffness(v_train * (t[:-1] + 0.5 * dt), p)
    k_end = catenary_stiffness(s[1:], p)
    Fc_hist = np.empty((n, steps + 1))
    Fc_hist[:, 0] = catenary_stiffness(0.0, p) * q_static[0]
    width = steps + 1 if record else 0
    y1_hist, xd_hist, Fd_hist = np.empty((n, width)), np.empty((n, width)), np.empty((n, width))
    if record:
        y1_hist[:, 0], xd_hist[:, 0], Fd_hist[:, 0] = q_static[0], wp.damper_x, 0.0
    chain = (B, K, Ainv_T, q_static, F_a, F_s, r, wp.damper_x)
    if engine == "compiled" and (isinstance(designs, LinearDampers) or dynamic):
        converged = _stiffness_compiled(designs, chain, k_mid, k_end, c_cat, dt, iterations, Fc_hist, y1_hist,
                                        xd_hist, Fd_hist)
    else:
        converged = _stiffness_python(designs, chain, k_mid, k_end, c_cat, dt, iterations, dynamic, Fc_hist, y1_hist,
                                      xd_hist, Fd_hist)
    if not record:
        y1_hist = xd_hist = Fd_hist = None
    window = s >= skip_spans * p.span_length
    nominal = F_s + F_a
    filtered = lowpass_filter(Fc_hist, 1.0 / dt, cutoff_Hz, axis=1)
    figures = contact_force_figures(Fc_hist, 1.0 / dt, window, nominal_N=nominal, band=band,
                                    cutoff_Hz=cutoff_Hz, filtered=filtered)
    figures["converged"] = converged
    return OperationResult(model="stiffness", speed_kmh=float(speed_kmh), t=t, position_m=s, contact_force=Fc_hist,
                           contact_force_filtered=filtered, head_displacement=y1_hist, window=window,
                           figures=figures, nominal_force_N=nominal, working_point=wp, converged=converged,
                           damper_x=xd_hist, damper_force=Fd_hist, elapsed_s=time.perf_counter() - start)


def _stiffness_compiled(designs, chain, k_mid, k_end, c_cat, dt, iterations, Fc_hist, y1_hist, xd_hist,
                        Fd_hist) -> np.ndarray:
    """The stiffness-catenary steps in the compiled kernel (:mod:`.operation_kernel`); returns
    ``converged`` (n,)."""
    B, K, Ainv_T, q_static, F_a, F_s, r, x_w = chain
    f = lambda a: np.require(a, float, ("C", "W"))  # noqa: E731  writable: read-only compiles again
    converged = np.ones(len(designs), dtype=bool)
    operation_kernel.run_designs(*compiled.damper_arguments(designs), f(B), f(K), f(Ainv_T), f(q_static),
                                 np.array([F_a, F_s, x_w]), float(r), f(k_mid), f(k_end), float(c_cat), float(dt),
                                 int(iterations), DEFAULT_FRICTION_VELOCITY, Fc_hist, y1_hist, xd_hist, Fd_hist,
                                 converged)
    return converged


def _stiffness_python(designs, chain, k_mid, k_end, c_cat, dt, iterations, dynamic, Fc_hist, y1_hist, xd_hist,
                      Fd_hist) -> np.ndarray:
    """The stiffness-catenary steps in numpy over the designs (the reference of the compiled
    kernel; every damper model); returns ``converged`` (n,)."""
    B, K, Ainv_T, q_static, F_a, F_s, r, x_w = chain
    n, steps = Fc_hist.shape[0], Fc_hist.shape[1] - 1
    record = y1_hist.shape[1] > 0
    q = np.tile(q_static, (n, 1))
    v = np.zeros((n, 3))
    v_prev = v.copy()
    y3_0 = q_static[2]
    x = np.full(n, x_w)
    stepper = DamperStepper(designs, dynamic=dynamic)
    converged = np.ones(n, dtype=bool)
    change = np.zeros(n)
    f = np.zeros((n, 3))
    f[:, 0], f[:, 2] = F_a, F_s
    for j in range(steps):
        v1 = 2.0 * v - v_prev
        commit = False
        for it in range(int(iterations)):
            if it == int(iterations) - 1 or (it >= 1 and bool(np.all(change <= 1e-12 + 1e-7 * np.abs(v1).max(axis=1)))):
                commit = True
            q1 = q + 0.5 * dt * (v + v1)
            x1 = x_w - r * (q1[:, 2] - y3_0)
            Fd = stepper.force(x1, (x1 - x) / dt, dt, commit=commit)
            y1m = 0.5 * (q[:, 0] + q1[:, 0])
            vy1m = 0.5 * (v[:, 0] + v1[:, 0])
            Fc = np.where(y1m > 0.0, np.maximum(0.0, k_mid[j] * y1m + c_cat * vy1m), 0.0)
            f[:, 0] = F_a - Fc
            f[:, 2] = F_s + r * Fd
            v1_new = (v @ B.T - q @ K.T + f) @ Ainv_T
            change = np.abs(v1_new - v1).max(axis=1)
            v1 = v1_new
            if commit:
                break
        converged &= change <= 10 * (1e-12 + 1e-7 * np.abs(v1).max(axis=1))
        q1 = q + 0.5 * dt * (v + v1)
        v_prev, v, q = v, v1, q1
        x = x_w - r * (q[:, 2] - y3_0)
        y1, vy1 = q[:, 0], v[:, 0]  # the contact force at the step's end (the midpoint value drove the step)
        Fc_hist[:, j + 1] = np.where(y1 > 0.0, np.maximum(0.0, k_end[j] * y1 + c_cat * vy1), 0.0)
        if record:
            y1_hist[:, j + 1], xd_hist[:, j + 1], Fd_hist[:, j + 1] = q[:, 0], x, Fd
    return converged & stepper.converged & np.isfinite(q).all(axis=1)


_FE_OPTIONS = ("parameter_set", "element_size_m", "contact_stiffness_N_per_m", "central_spans")


class _FEDamper:
    """The damper as the FE passage's lower-frame element, with its state.

    Interface sign convention: the force on the lower frame is ``-F``; the damper pushes it up by
    ``r F_d`` with ``F_d(x, x' = -r v_up)`` (upward frame motion compresses the damper), so
    ``F = -r F_d``. Calls within a step evaluate without committing; :meth:`end_step` advances the
    stroke and the chamber pressure once the step has settled.
    """

    def __init__(self, stepper: DamperStepper, x0: np.ndarray, lever: float, dt: float):
        self.stepper, self.x, self.r, self.dt = stepper, x0.copy(), lever, dt
        self.xdot = np.zeros_like(x0)

    def _state(self, v_up):
        xdot = -self.r * np.asarray(v_up, dtype=float)
        return self.x + 0.5 * self.dt * (self.xdot + xdot), xdot

    def __call__(self, v_up):
        x, xdot = self._state(v_up)
        return -self.r * self.stepper.force(x, xdot, self.dt, commit=False)

    def end_step(self, v_up) -> None:
        x, xdot = self._state(v_up)
        self.stepper.force(x, xdot, self.dt, commit=True)
        self.x, self.xdot = x, xdot


def _simulate_fe(designs, p, speed_kmh, dt, band, cutoff_Hz, options, dynamic=True) -> OperationResult:
    start = time.perf_counter()
    unknown = set(options) - set(_FE_OPTIONS)
    if unknown:
        raise InputError(unknown_name_message("finite-element catenary option", sorted(unknown)[0], _FE_OPTIONS))
    cat = _fe_catenary(options.get("parameter_set", "en50318"), float(options.get("element_size_m", 0.25)))
    wp = working_point(p)
    r = wp.lever
    F_a = float(aerodynamic_uplift(speed_kmh, p))
    masses = np.diag(three_mass_matrices(p)[0])
    n = len(designs)
    stepper = DamperStepper(designs, dynamic=dynamic)
    lower_frame_damping = _FEDamper(stepper, np.full(n, wp.damper_x), r, dt)
    panto = LumpedPantograph(
        masses_kg=np.tile(masses, (n, 1)),
        stiffnesses_N_per_m=np.tile([p.head_stiffness, p.op_upper_frame_stiffness, p.op_lower_frame_stiffness], (n, 1)),
        dampings_N_s_per_m=np.tile([p.op_head_damping, p.op_upper_frame_damping, 0.0], (n, 1)),
        uplift_forces_N=np.tile([F_a, 0.0, p.static_contact_force], (n, 1)),
        lower_frame_damping_force=lower_frame_damping,
    )
    kwargs = {"time_step_s": dt, "filter_cutoff_Hz": cutoff_Hz}
    for key in ("contact_stiffness_N_per_m", "central_spans"):
        if key in options:
            kwargs[key] = options[key]
    res = simulate_passage(cat, panto, speed_kmh, **kwargs)
    x0, x1 = res.analysis_window_m
    window = (res.position_m >= x0) & (res.position_m <= x1)
    force = res.contact_force_N.T
    filtered = res.contact_force_filtered_N.T
    nominal = p.static_contact_force + F_a
    figures = contact_force_figures(force, 1.0 / res.time_step_s, window, nominal_N=nominal, band=band,
                                    cutoff_Hz=cutoff_Hz, filtered=filtered)
    sup = (res.support_positions_m >= x0 - 1e-9) & (res.support_positions_m <= x1 + 1e-9)
    figures["max_support_uplift_mm"] = 1e3 * res.support_uplift_m[:, sup, :].max(axis=(0, 1))
    figures["converged"] = stepper.converged.copy()
    # the damper's stroke from the lower frame's displacement: x = x_w - r (y3 - y3(0)), the same
    # trapezoid as the damper element's own (Newmark average acceleration integrates y3 so)
    y3 = res.pantograph_displacement_m[:, :, 2].T
    damper_x = wp.damper_x - r * (y3 - y3[:, :1])
    return OperationResult(model="finite_element", speed_kmh=float(speed_kmh), t=res.time_s, position_m=res.position_m,
                           contact_force=force, contact_force_filtered=filtered,
                           head_displacement=res.head_displacement_m.T, window=window, figures=figures,
                           nominal_force_N=nominal, working_point=wp, converged=stepper.converged.copy(),
                           damper_x=damper_x, elapsed_s=time.perf_counter() - start,
                           extra={"catenary": cat.parameters.name, "wall_time_s": res.wall_time_s})


_CATENARY_CACHE: dict = {}


def _fe_catenary(parameter_set: str, element_size_m: float):
    """One FE catenary per (parameter set, element size) per process: its factorisation is cached on it."""
    key = (str(parameter_set), element_size_m)
    if key not in _CATENARY_CACHE:
        _CATENARY_CACHE[key] = Catenary.from_parameters(parameter_set, element_size_m=element_size_m)
    return _CATENARY_CACHE[key]

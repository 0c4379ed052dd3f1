"""Time integration of a pantograph passage: implicit Newmark, one factorisation, penalty contact.

Equations
---------
Catenary (dynamic displacements ``u`` from the designed static state, free DOFs)::

    M u'' + C u' + K u = b(x(t)) F + D tau                                  (1)

with ``C = alpha M + beta K`` (Rayleigh), ``b(x)`` the Hermite interpolation vector of the contact
wire at the contact point ``x(t) = x0 + v t``, ``F`` the contact force and ``tau`` the slack
corrections of the droppers (below). Pantograph (each variant, see
:mod:`workbench.catenary.pantograph`)::

    M_p y'' + C_p y' + K_p y = f_uplift - e_1 F - e_n f_d(y_n')              (2)

Contact: one-sided penalty [1, section 3], ``F = k_c max(0, y_1 - z_s(x) - b(x).u)`` with ``z_s`` the
static contact-wire height (relative to the design height) and ``k_c`` = 50 kN/m by default, the
value of the 2015 benchmark and common practice [2]. Loss of contact (``F = 0``) is a result.

Droppers go slack in compression: the linear dropper springs are in ``K``; when a dropper's
linear tension ``T0 + k (u_m - u_c)`` would be negative, a correction tension ``tau`` equal to its
opposite is applied to its two ends (``D`` column: +1 at the contact-wire DOF, −1 at the messenger
DOF), so that the dropper carries nothing.

Integration: Newmark average acceleration (gamma = 1/2, beta = 1/4; unconditionally stable, no
numerical damping) [3, ch. 9], the same scheme for catenary and pantograph. The effective matrix
``K_eff = K + 4/dt^2 M + 2/dt C`` is factorised **once** per (catenary, time step) — banded
Cholesky by default (the DOFs are numbered node by node: bandwidth 5), or
:func:`scipy.sparse.linalg.splu` — and cached on the catenary. Every step:

1. one solve gives the predictor ``u* = K_eff^-1 r_n`` (contact and slack forces zero), one column
   per pantograph variant;
2. ``phi = K_eff^-1 b(x_{n+1})`` comes from columns of ``K_eff^-1`` at the contact wire's DOFs,
   computed once by probing and kept on a short window (the response of ``K_eff`` to a point
   force decays by ~20 per node at 1 ms; see :meth:`NewmarkSolver.contact_influence`); the
   contact-point compliance is ``g = b.phi``;
3. the few unknowns — contact force, slack corrections of the droppers, a nonlinear lower-frame
   damper force — are solved exactly: the pantograph's Newmark equations are linear in ``F``,
   the catenary's contact-point displacement is ``b.u* + g F + q.tau``; an active set on the
   contact and the slack droppers (vectorised over variants, with the dropper compliances
   ``G = K_eff^-1 D``, ``H = D^T G`` computed once), inside a fixed-point iteration on the damper;
4. ``u = u* + phi F + G tau``, then the Newmark velocity and acceleration updates.

Pantograph variants are the columns of the right-hand side: any number of designs run against
the same catenary in one pass, sharing the factorisation, ``phi`` and ``G``.

The steps run compiled by default (:mod:`workbench.catenary.kernels`: the same four stages, each
one pass without temporaries; the predictor's products are ``M (a0 u + a2 v + a) + C (a1 u + v)``
on bands, the same sum as above regrouped); ``engine="python"`` runs the numpy stepper of
:mod:`workbench.catenary.steppers`, the reference the kernels are tested against (they agree to
round-off: ~1e-9 N in the contact force over a passage).

References
----------
.. [1] EN 50318:2002, *Validation of simulation of the dynamic interaction between pantograph
   and overhead contact line*.
.. [2] Bruni S. et al., "The results of the pantograph–catenary interaction benchmark", Vehicle
   System Dynamics 53(3) (2015) 412–435.
.. [3] Hughes T. J. R., *The Finite Element Method: Linear Static and Dynamic Finite Element
   Analysis*, Dover 2000.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field
from functools import partial

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from workbench.catenary.model import Catenary
from workbench.catenary.pantograph import LumpedPantograph
from workbench.catenary.postprocess import central_span_window, lowpass_filter
from workbench.catenary.solver import Factorisation, NewmarkSolver, get_solver
from workbench.catenary.steppers import compiled_band, compiled_steps, python_steps
from workbench.errors import InputError

__all__ = [
    "DEFAULT_CONTACT_STIFFNESS_N_PER_M",
    "DEFAULT_DAMPER_TOLERANCE_N",
    "DEFAULT_TIME_STEP_S",
    "ENGINES",
    "Factorisation",
    "NewmarkSolver",
    "PassageResult",
    "simulate_passage",
    "free_vibration",
]

#: Penalty contact stiffness [N/m] (2015 benchmark value; standard practice).
DEFAULT_CONTACT_STIFFNESS_N_PER_M = 50e3
#: Default time step [s]; see the convergence test in tests/catenary/test_convergence.py.
DEFAULT_TIME_STEP_S = 1e-3
#: Convergence of the lower-frame damper force within a step [N]: 1 mN, 1e-5 of a 100 N contact
#: force. Measured on the pantograph_compare operation runs (J6H36-02-00 and linear damper, 300
#: km/h): 1.8 instead of 2.3 damper evaluations per step, every contact-force figure within 3e-6
#: (relative) of the 1e-6 N tolerance used before.
DEFAULT_DAMPER_TOLERANCE_N = 1e-3
#: Passage engines: the numba kernels (default) and the numpy stepper they are checked against.
ENGINES = ("compiled", "python")


@dataclass
class PassageResult:
    """A pantograph passage along a catenary (arrays have a trailing variant axis).

    Attributes
    ----------
    time_s : numpy.ndarray, (nt,)
        Time from the start [s].
    position_m : numpy.ndarray, (nt,)
        Contact-point abscissa [m].
    contact_force_N, contact_force_filtered_N : numpy.ndarray, (nt, V)
        Contact force, raw and low-pass filtered [N].
    pantograph_displacement_m : numpy.ndarray, (nt, V, n_masses)
        Displacement of every pantograph mass, head first [m]; the head's is its height relative
        to the designed contact-wire height.
    contact_wire_uplift_m : numpy.ndarray, (nt, V)
        Dynamic uplift of the contact wire at the contact point [m].
    support_positions_m : numpy.ndarray, (ns,)
        Support abscissae, anchors included [m].
    support_uplift_m : numpy.ndarray, (nt, ns, V)
        Dynamic uplift of the contact wire at each support [m] (zero at the anchors).
    slack_droppers : numpy.ndarray, (nt, V)
        Number of slack droppers.
    analysis_window_m : (float, float)
        Central spans assessed by :func:`~workbench.catenary.postprocess.contact_statistics`.
    """

    time_s: np.ndarray
    position_m: np.ndarray
    contact_force_N: np.ndarray
    contact_force_filtered_N: np.ndarray
    pantograph_displacement_m: np.ndarray
    contact_wire_uplift_m: np.ndarray
    support_positions_m: np.ndarray
    support_uplift_m: np.ndarray
    slack_droppers: np.ndarray
    analysis_window_m: tuple
    speed_kmh: float
    time_step_s: float
    element_size_m: float
    contact_stiffness_N_per_m: float
    variant_names: tuple
    catenary_name: str
    filter: dict = field(default_factory=dict)
    wall_time_s: float = float("nan")
    factorisation_time_s: float = float("nan")

    @property
    def n_variants(self) -> int:
        return self.contact_force_N.shape[1]

    @property
    def head_displacement_m(self) -> np.ndarray:
        """Head height relative to the designed contact-wire height [m], (nt, V)."""
        return self.pantograph_displacement_m[:, :, 0]

    @property
    def simulated_time_s(self) -> float:
        return float(self.time_s[-1] - self.time_s[0])


def _static_start(catenary: Catenary, pantograph: LumpedPantograph, x0: float, z0: float, kc: float,
                  slack: bool = False):
    """Static equilibrium of catenary + pantograph with the head at ``x0``.

    With ``slack``, droppers shortened past their static stretch are removed (their stiffness from
    ``K``, their pre-tension from the loads) and the set is iterated until it settles.

    Returns
    -------
    y : (V, n) pantograph displacements; F : (V,) contact forces; u : (n_dof, V) catenary
    displacements.
    """
    if catenary._static_lu is None:
        catenary._static_lu = spla.splu(catenary.K)
    dofs, N = catenary.contact_interpolation([x0])
    b = np.zeros(catenary.n_dof)
    np.add.at(b, dofs[0], N[0])
    _, _, Kp = pantograph.matrices()
    V, n = pantograph.masses_kg.shape
    dc, dm = catenary.dropper_contact_dofs, catenary.dropper_messenger_dofs
    T0, kd = catenary.static.dropper_tension_N, catenary.dropper_stiffness_N_per_m
    y_all, F_all, u_all = np.zeros((V, n)), np.zeros(V), np.zeros((catenary.n_dof, V))
    for v in range(V):
        loose = np.zeros(T0.size, dtype=bool)
        for _ in range(50):
            if loose.any():
                m = int(loose.sum())
                D = sp.csc_matrix((np.r_[np.ones(m), -np.ones(m)],
                                   (np.r_[dc[loose], dm[loose]], np.r_[np.arange(m), np.arange(m)])),
                                  shape=(catenary.n_dof, m))
                lu = spla.splu((catenary.K - D @ sp.diags(kd[loose]) @ D.T).tocsc())
                u_T = lu.solve(-(D @ T0[loose]))  # a slack dropper no longer holds its pre-tension
            else:
                lu, u_T = catenary._static_lu, np.zeros(catenary.n_dof)
            phi_s = lu.solve(b)
            g_s = float(b @ phi_s)
            # pantograph statics K_p y + e_1 F = f_up with contact F = kc (y_1 - z0 - w), w = g_s F + b.u_T
            A = np.zeros((n + 1, n + 1))
            A[:n, :n] = Kp[v]
            A[0, n] = 1.0
            A[n, 0] = -kc
            A[n, n] = 1.0 + kc * g_s
            rhs = np.r_[pantograph.uplift_forces_N[v], -kc * (z0 + b @ u_T)]
            sol = np.linalg.solve(A, rhs)
            y, F = sol[:n], sol[n]
            if F < 0:  # not touching: the pantograph rests on its own springs
                if abs(np.linalg.det(Kp[v])) < 1e-300:
                    raise InputError("a pantograph with no ground stiffness and no contact has no static position")
                y, F = np.linalg.solve(Kp[v], pantograph.uplift_forces_N[v]), 0.0
            u = u_T + phi_s * F
            new = (u[dm] - u[dc]) < -T0 / kd if slack else loose
            if np.array_equal(new, loose):
                break
            loose = new
        y_all[v], F_all[v], u_all[:, v] = y, F, u
    return y_all, F_all, u_all


def _check_passage(catenary: Catenary, speed_kmh, contact_stiffness_N_per_m, start_m, end_m) -> float:
    """Refuse a non-physical passage, warn above the EN 50119 speed limit; returns ``end_m`` [m]."""
    if not speed_kmh > 0:
        raise InputError(f"`speed_kmh` must be > 0, got {speed_kmh!r}")
    if not contact_stiffness_N_per_m > 0:
        raise InputError(f"`contact_stiffness_N_per_m` must be > 0, got {contact_stiffness_N_per_m!r}")
    wave = catenary.parameters.contact_wire.wave_speed_m_per_s
    if speed_kmh / 3.6 > 0.7 * wave:
        warnings.warn(
            f"speed {speed_kmh} km/h is above 70 % of the contact wire's wave speed ({3.6 * wave:.0f} km/h): "
            "outside the EN 50119 limit, expect a poor contact",
            stacklevel=3,
        )
    end_m = catenary.length_m if end_m is None else float(end_m)
    if not (0.0 <= start_m < end_m <= catenary.length_m + 1e-9):
        raise InputError(f"need 0 <= start_m < end_m <= {catenary.length_m} m, got ({start_m=}, {end_m=})")
    return end_m


def simulate_passage(
    catenary: Catenary,
    pantograph: LumpedPantograph,
    speed_kmh: float,
    *,
    time_step_s: float = DEFAULT_TIME_STEP_S,
    contact_stiffness_N_per_m: float = DEFAULT_CONTACT_STIFFNESS_N_PER_M,
    start_m: float = 0.0,
    end_m: float | None = None,
    dropper_slack: bool | None = None,
    central_spans: int = 2,
    filter_cutoff_Hz: float = 20.0,
    filter_order: int = 4,
    damper_tolerance_N: float = DEFAULT_DAMPER_TOLERANCE_N,
    max_damper_iterations: int = 50,
    factorisation: str = "banded",
    engine: str = "compiled",
) -> PassageResult:
    """Run pantograph variants along a catenary at constant speed.

    Parameters
    ----------
    catenary : Catenary
        The line (its factorisation for ``time_step_s`` is cached on it and shared).
    pantograph : LumpedPantograph
        One design or a batch (all run side by side, each against its own copy of the line).
    speed_kmh : float
        Train speed [km/h]; a warning is given above 70 % of the contact wire's wave speed
        (EN 50119 limit).
    time_step_s : float, optional
        Time step [s] (default 1 ms).
    contact_stiffness_N_per_m : float, optional
        Penalty stiffness ``k_c`` [N/m] (default 50 kN/m).
    start_m, end_m : float, optional
        Contact-point abscissae at the start and end of the run [m] (default: the whole line).
        The run starts from the static equilibrium with the head at ``start_m`` (slack droppers
        included).
    dropper_slack : bool, optional
        Droppers slack in compression (default: the catenary parameters' ``dropper_slack``).
    central_spans : int, optional
        Number of central spans assessed (default 2).
    filter_cutoff_Hz, filter_order : float, int, optional
        Low-pass filter of the contact force (default 20 Hz, order 4, zero phase).
    damper_tolerance_N, max_damper_iterations : float, int, optional
        Iteration on a nonlinear lower-frame damper's force at the end of each step (secant
        steps on ``damper(v(f)) - f``) [N], [-]; default 1 mN (see
        :data:`DEFAULT_DAMPER_TOLERANCE_N`) and 50 iterations.
    factorisation : {"banded", "splu"}, optional
        How the effective matrix is factorised (once); see :class:`Factorisation`.
    engine : {"compiled", "python"}, optional
        ``"compiled"`` (default): the steps run in the numba kernels of
        :mod:`workbench.catenary.kernels` (the whole passage in one call when there is no damper
        callable; otherwise a Python loop over steps calling the compiled pieces and the damper);
        ``"python"``: the numpy stepper, the reference the kernels are tested against. The
        compiled engine needs the banded factorisation and the windowed contact influence; with
        ``factorisation="splu"`` or a time step too long for the windows the Python stepper runs.

    Returns
    -------
    PassageResult
    """
    t_wall = time.perf_counter()
    if engine not in ENGINES:
        raise InputError(f"unknown passage engine {engine!r}; valid: {', '.join(repr(e) for e in ENGINES)}")
    end_m = _check_passage(catenary, speed_kmh, contact_stiffness_N_per_m, start_m, end_m)
    p = catenary.parameters
    v = speed_kmh / 3.6
    slack = p.dropper_slack if dropper_slack is None else bool(dropper_slack)
    solver = get_solver(catenary, time_step_s, factorisation)
    dt, a0, a1 = solver.dt, solver.a0, solver.a1
    kc = float(contact_stiffness_N_per_m)

    nt = int(np.floor((end_m - start_m) / (v * dt) + 1e-9)) + 1
    t = dt * np.arange(nt)
    x = np.minimum(start_m + v * t, catenary.length_m)
    dofs_all, N_all = catenary.contact_interpolation(x)
    zs_all = catenary.contact_wire_static_height(x) - p.contact_wire_height_m

    # pantograph matrices and its Newmark effective inverse
    V, n = pantograph.masses_kg.shape
    Mp, Cp, Kp = pantograph.matrices()
    Pinv = np.linalg.inv(Kp + a0 * Mp + a1 * Cp)
    psi = Pinv[:, :, 0].copy()  # displacement per unit contact force on the head: y = y* - psi F
    f_up = pantograph.uplift_forces_N
    damper = pantograph.lower_frame_damping_force

    # initial static state
    y, F, u0 = _static_start(catenary, pantograph, float(x[0]), float(zs_all[0]), kc, slack)
    ndof = catenary.n_dof
    X = np.zeros((3 * ndof, V))  # stacked state [u; v; a]
    u = X[:ndof]
    u[:] = u0
    yd = np.zeros((V, n))
    ydd = np.zeros((V, n))
    f_nl = np.zeros(V) if damper is None else np.asarray(damper(np.zeros(V)), dtype=float).reshape(V)
    if damper is not None and np.any(np.abs(f_nl) > 1e-9):
        warnings.warn("lower_frame_damping_force(0) is not zero: the static start ignores it", stacklevel=2)
        f_nl = np.zeros(V)

    dc, dm = catenary.dropper_contact_dofs, catenary.dropper_messenger_dofs
    T0 = catenary.static.dropper_tension_N
    kd = catenary.dropper_stiffness_N_per_m

    # records
    sup_dofs = catenary.support_contact_dofs
    sup_mask = sup_dofs >= 0
    sup_idx = np.where(sup_mask, sup_dofs, 0)
    rec_F = np.empty((nt, V))
    rec_y = np.empty((nt, V, n))
    rec_w = np.empty((nt, V))
    rec_sup = np.empty((nt, sup_dofs.size, V))
    rec_slack = np.zeros((nt, V), dtype=np.int32)
    rec_F[0] = F
    rec_y[0] = y
    rec_w[0] = N_all[0] @ u[dofs_all[0]]
    rec_sup[0] = u[sup_idx] * sup_mask[:, None]
    if slack:
        rec_slack[0] = np.sum((u[dm] - u[dc]) < -(T0 / kd)[:, None], axis=0)

    influence = solver.contact_influence()
    band = compiled_band(solver, influence) if engine == "compiled" else None
    steps = python_steps if band is None else partial(compiled_steps, band=band)
    n_unconverged, n_damper_unconverged = steps(
        solver, X, influence, dofs_all, N_all, zs_all, y, yd, ydd, f_nl, (Mp, Cp, Pinv, psi, f_up), kc, slack,
        damper, damper_tolerance_N, max_damper_iterations, (sup_idx, sup_mask),
        (rec_F, rec_y, rec_w, rec_sup, rec_slack))
    if n_unconverged:
        warnings.warn(f"{n_unconverged} steps where the contact/slack active set did not settle", stacklevel=2)
    if n_damper_unconverged:
        warnings.warn(
            f"{n_damper_unconverged} steps where the lower-frame damper force did not converge to "
            f"{damper_tolerance_N} N in {max_damper_iterations} iterations",
            stacklevel=2,
        )

    filtered = lowpass_filter(rec_F, 1.0 / dt, filter_cutoff_Hz, filter_order, axis=0)
    return PassageResult(
        time_s=t,
        position_m=x,
        contact_force_N=rec_F,
        contact_force_filtered_N=filtered,
        pantograph_displacement_m=rec_y,
        contact_wire_uplift_m=rec_w,
        support_positions_m=catenary.support_positions_m.copy(),
        support_uplift_m=rec_sup,
        slack_droppers=rec_slack,
        analysis_window_m=central_span_window(catenary.support_positions_m, central_spans),
        speed_kmh=float(speed_kmh),
        time_step_s=dt,
        element_size_m=float(catenary.element_lengths_m.max()),
        contact_stiffness_N_per_m=kc,
        variant_names=pantograph.names,
        catenary_name=p.name,
        filter={"cutoff_Hz": float(filter_cutoff_Hz), "order": int(filter_order),
                "type": "Butterworth, sosfiltfilt (zero phase)"},
        wall_time_s=time.perf_counter() - t_wall,
        factorisation_time_s=solver.factorisation_time_s,
    )


def free_vibration(catenary: Catenary, initial_displacement, *, time_step_s: float, n_steps: int, damping: bool = True):
    """Free vibration of the catenary alone (linear droppers) from a displaced state at rest.

    A check of the integrator: without damping, Newmark average acceleration conserves the
    energy of a linear system exactly; with Rayleigh damping the energy never grows.

    Parameters
    ----------
    catenary : Catenary
    initial_displacement : array_like, (n_dof,)
        Dynamic displacement at ``t = 0`` [m], velocity zero.
    time_step_s : float
        Time step [s].
    n_steps : int
        Number of steps.
    damping : bool
        Include the Rayleigh damping.

    Returns
    -------
    dict
        ``time_s`` (n_steps+1,), ``kinetic_J``, ``potential_J``, ``total_J``.
    """
    solver = NewmarkSolver(catenary, time_step_s, damping=damping)
    M, K, C = catenary.M, catenary.K, solver.C
    a0, a1, a2, dt = solver.a0, solver.a1, solver.a2, solver.dt
    u = np.asarray(initial_displacement, dtype=float).copy()
    vel = np.zeros_like(u)
    acc = spla.spsolve(M.tocsc(), -(K @ u))
    kin, pot = [0.0], [0.5 * float(u @ (K @ u))]
    for _ in range(int(n_steps)):
        r = M @ (a0 * u + a2 * vel + acc) + C @ (a1 * u + vel)
        u_new = solver.lu.solve(r)
        acc_new = a0 * (u_new - u) - a2 * vel - acc
        vel = vel + 0.5 * dt * (acc + acc_new)
        acc, u = acc_new, u_new
        kin.append(0.5 * float(vel @ (M @ vel)))
        pot.append(0.5 * float(u @ (K @ u)))
    kin, pot = np.array(kin), np.array(pot)
    return {"time_s": dt * np.arange(kin.size), "kinetic_J": kin, "potential_J": pot, "total_J": kin + pot}

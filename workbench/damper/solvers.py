"""Pressure solvers, vectorised over designs: quasi-static and dynamic (implicit), eqs. (3)-(18).

Continuity (eqs. 3-4, 8, 11) read as a rate (design note):
``A |v| = Q_work(P, x) + Q_leak(P) + V(x) kappa(P) dP/dt``.

- quasi-static: drop the storage term, solve ``A|v| = Q_work + Q_leak`` for ``P >= 0``;
- dynamic: implicit BDF2 (variable step, backward Euler on the first step) applied to the storage
  written as ``V dS/dt`` with ``S = int kappa dP`` (closed form, :func:`oil.storage_integral`),
  which keeps each step's residual strictly increasing in P: a unique root, found per design by a
  bracketed Newton iteration on ``u = sqrt(P)`` (smooth where ``sqrt(P)`` is not). ``P`` stays
  ``>= 0``: when the displaced flow cannot hold any pressure the chamber refills from the
  reservoir at P = 0 (cavitation is out of scope).

The kernel is compiled with numba (``parallel=True`` over designs); every design gets its own
convergence flag, never a silent NaN. :func:`history` runs by default the same step with designs in
the vector unit's lanes (:mod:`workbench.damper.lanes_single`); the kernels here are its reference.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from workbench.damper import oil, orifices, valve
from workbench.damper.model import IDX, LIFT_P, LIFT_S

_NEWTON_MAX_ITER = 80
_TOL = 1e-10  # relative tolerance on u = sqrt(P), i.e. ~2e-10 on P

# constant-table columns, bound as compile-time integers
_A_ANN, _A_ROD, _A_BORE, _TRAVEL = IDX["A_ann"], IDX["A_rod"], IDX["A_bore"], IDX["travel"]
_K0, _VC, _LG, _WMAX = IDX["K0"], IDX["valve_coef"], IDX["lift_gain"], IDX["max_lift"]
_LEXT, _LCMP = IDX["leak_ext"], IDX["leak_cmp"]
_P0, _EPS0, _BE0, _MU0, _RHO0 = IDX["P0"], IDX["eps0"], IDX["beta_e0"], IDX["mu0"], IDX["rho0"]
_AP, _LAM, _AT, _T, _T0 = IDX["alpha_p"], IDX["lambda_T"], IDX["alpha_T"], IDX["T"], IDX["T0"]
_FRIC = IDX["f_c"]


def _laws(viscosity, viscosity_log_derivative, density, storage_coefficient, storage_integral):
    """The step residual with the given oil laws (:func:`workbench.damper.oil._laws`): the module's
    for the scalar kernel (the reference), the polynomial exp and log's for the vector one
    (:mod:`workbench.damper.lanes_single`)."""
    @numba.njit(inline="always", error_model="numpy")
    def residual(u, c, ext, k_ext, displaced, volume, a0, hist, dt):
        """Step residual r(u) and dr/du (the pressure dependence of rho and mu included, with
        d ln(rho)/dP taken as kappa: beta's own slope is negligible), so Newton converges quadratically;
        and S (0 without the storage term) and kappa at u."""
        P = u * u
        pa = P + c[_P0]
        rho = density(pa, c[_T], c[_RHO0], c[_EPS0], c[_P0], c[_BE0], c[_AT], c[_T0])
        mu = viscosity(pa, c[_T], c[_MU0], c[_EPS0], c[_P0], c[_AP], c[_LAM], c[_T0])
        kappa = storage_coefficient(pa, c[_EPS0], c[_P0], c[_BE0])
        dlnmu = viscosity_log_derivative(pa, c[_EPS0], c[_P0], c[_AP])
        s2r = math.sqrt(2.0 / rho)
        orifice_slope = s2r * (1.0 - kappa * P)        # d(s2r u)/du
        leak = c[_LEXT] if ext else c[_LCMP]
        q_leak = leak * P / mu                          # eq. (10)
        dq_leak = 2.0 * leak * u / mu * (1.0 - P * dlnmu)
        if ext:
            q = k_ext * s2r * u                         # eqs. (12)-(13)
            dq = k_ext * orifice_slope
        else:
            lift, slope = valve.table_lift(P, c, LIFT_P, LIFT_S)  # eq. (17) or the stack's table
            dlift = 2.0 * slope * u
            if lift > c[_WMAX]:
                lift = c[_WMAX]
                dlift = 0.0
            k = c[_K0] + c[_VC] * lift                  # eqs. (14), (18)
            q = k * s2r * u
            dq = k * orifice_slope + c[_VC] * dlift * s2r * u
        r = dt * (q + q_leak - displaced)
        dr = dt * (dq + dq_leak)
        S = 0.0
        if volume > 0.0:
            S = storage_integral(pa, c[_EPS0], c[_P0], c[_BE0])
            r += volume * (a0 * S - hist)
            dr += volume * a0 * kappa * 2.0 * u
        return r, dr, S, kappa

    return residual


_residual = _laws(oil.viscosity, oil.viscosity_log_derivative, oil.density, oil.storage_coefficient,
                  oil.storage_integral)


@numba.njit(cache=True, error_model="numpy")
def _solve_step(u_guess, c, ext, k_ext, displaced, volume, a0, hist, dt):
    """Root u >= 0 of the monotone step residual; returns (u, residual evaluations, converged).

    Bracketed Newton from the guess. ``u = 0`` (no pressure can build: the chamber refills from
    the reservoir) is tested only when Newton heads below zero. A step with
    ``|du| <= _TOL max(u, 1)`` ends the iteration; so does a Newton step whose second-order error
    ``~ 5 du^2 / u`` (the residual's relative curvature in u is below 5/u: the valve's u^3, the
    leak's u^2 and the storage S(u^2)) is below that tolerance, without evaluating again.
    """
    lo = 0.0
    hi = math.inf
    u = u_guess if u_guess > 0.0 else 0.0
    zero_tested = False
    for it in range(1, _NEWTON_MAX_ITER + 1):
        r, dr, _, _ = _residual(u, c, ext, k_ext, displaced, volume, a0, hist, dt)
        if u == 0.0:
            if r >= 0.0:
                return 0.0, it, True  # no pressure can build: P = 0 (refilled from the reservoir)
            zero_tested = True
        if r < 0.0:
            lo = u
        else:
            hi = u
        u_new = u - r / dr if dr > 0.0 else -1.0
        newton = lo < u_new < hi
        if not newton:
            if u_new <= lo and lo == 0.0 and not zero_tested:
                u_new = 0.0
            elif hi < math.inf:
                u_new = 0.5 * (lo + hi)
            else:
                u_new = 2.0 * u + 1.0
        du = abs(u_new - u)
        scale = max(u_new, 1.0)
        if du <= _TOL * scale or (hi < math.inf and hi - lo <= _TOL * max(hi, 1.0)):
            return u_new, it, True
        if newton and 5.0 * du * du <= _TOL * scale * scale and (
                (valve.table_lift(u * u, c, LIFT_P, LIFT_S)[0] <= c[_WMAX])
                == (valve.table_lift(u_new * u_new, c, LIFT_P, LIFT_S)[0] <= c[_WMAX])
                and valve.table_segment(u * u, c, LIFT_P) == valve.table_segment(u_new * u_new, c, LIFT_P)):
            return u_new, it, True  # quadratically small last step (not across the lift stop or a table knot)
        u = u_new
    return u, _NEWTON_MAX_ITER, False


@numba.njit(cache=True, inline="always")
def _bdf2(t, j, s1, s2):
    """Step ``j`` of the variable-step BDF2 rule ``a0 S_n - (1+w) S_{n-1} + w^2/(1+w) S_{n-2}``
    (backward Euler on the first step): ``(dt [s], a0 [-], hist)`` with ``hist`` the known part in
    the units of ``S``."""
    dt = t[j] - t[j - 1]
    if j >= 2:
        w = dt / (t[j - 1] - t[j - 2])
        return dt, (1.0 + 2.0 * w) / (1.0 + w), (1.0 + w) * s1 - w * w / (1.0 + w) * s2
    return dt, 1.0, s1


@numba.njit(cache=True, parallel=True)
def _pressure_history(t, x, v, k_ext, consts, dynamic, p_initial):
    """Integrate P over the samples for every design. Shapes: t, x, v (m,); k_ext (n, m)."""
    n, m = k_ext.shape
    P = np.empty((n, m))
    iters = np.zeros(n, dtype=np.int64)
    ok = np.ones(n, dtype=np.bool_)
    for i in numba.prange(n):
        c = consts[i]
        P[i, 0] = p_initial[i]
        s1 = 0.0
        s2 = 0.0
        if dynamic:
            s1 = oil.storage_integral(P[i, 0] + c[_P0], c[_EPS0], c[_P0], c[_BE0])
        u = math.sqrt(P[i, 0])
        u_older = u
        for j in range(1 if dynamic else 0, m):
            ext = v[j] >= 0.0
            xj = x[j]
            if ext:
                displaced = c[_A_ANN] * v[j]
                volume = c[_A_ANN] * (0.5 * c[_TRAVEL] - xj)
            else:
                displaced = c[_A_ROD] * (-v[j])
                volume = c[_A_ANN] * (0.5 * c[_TRAVEL] - xj) + c[_A_BORE] * (0.5 * c[_TRAVEL] + xj)
            if dynamic:
                dt, a0, hist = _bdf2(t, j, s1, s2)
            else:
                dt = 1.0
                volume = 0.0
                a0 = 1.0
                hist = 0.0
            guess = 2.0 * u - u_older if j >= 2 else u  # linear extrapolation saves Newton steps
            u_older = u
            u, it, conv = _solve_step(guess, c, ext, k_ext[i, j], displaced, volume, a0, hist, dt)
            P[i, j] = u * u
            iters[i] = max(iters[i], it)
            if not conv:
                ok[i] = False
            if dynamic:
                s2 = s1
                s1 = oil.storage_integral(P[i, j] + c[_P0], c[_EPS0], c[_P0], c[_BE0])
    return P, iters, ok


@numba.njit(cache=True, parallel=True)
def _pressure_step(p_prev, x, v, k_ext, consts, dt):
    """One backward-Euler step for every design (coupled simulations). Shapes (n,)."""
    n = p_prev.shape[0]
    P = np.empty(n)
    ok = np.ones(n, dtype=np.bool_)
    for i in numba.prange(n):
        c = consts[i]
        ext = v[i] >= 0.0
        if ext:
            displaced = c[_A_ANN] * v[i]
            volume = c[_A_ANN] * (0.5 * c[_TRAVEL] - x[i])
        else:
            displaced = c[_A_ROD] * (-v[i])
            volume = c[_A_ANN] * (0.5 * c[_TRAVEL] - x[i]) + c[_A_BORE] * (0.5 * c[_TRAVEL] + x[i])
        if dt <= 0.0:
            volume = 0.0
        hist = oil.storage_integral(p_prev[i] + c[_P0], c[_EPS0], c[_P0], c[_BE0])
        u, it, conv = _solve_step(math.sqrt(p_prev[i]), c, ext, k_ext[i], displaced, volume, 1.0, hist,
                                  dt if dt > 0.0 else 1.0)
        P[i] = u * u
        ok[i] = conv
    return P, ok


def pressure_history(t, x, v, k_ext, consts, *, dynamic: bool, p_initial=None):
    """Chamber pressure (n, m) [Pa gauge], max Newton iterations (n,) and convergence flags (n,).

    Parameters
    ----------
    t : array_like, shape (m,)
        Sample times, increasing [s].
    x : array_like, shape (m,)
        Piston displacement from mid-stroke, positive in extension [m].
    v : array_like, shape (m,)
        Piston velocity, positive in extension [m/s].
    k_ext : array_like, shape (n, m)
        Extension network coefficient ``Cd1 A_eff(x)`` [m^2]
        (:func:`workbench.damper.model.extension_orifice_coefficient`).
    consts : array_like, shape (n, len(model.CONSTANTS))
        Per-design constants [SI, per column] (:func:`workbench.damper.model.design_constants`).
    dynamic : bool
        Keep the storage term (implicit BDF2) or solve quasi-statically [-].
    p_initial : array_like, shape (n,), optional
        Initial pressure [Pa gauge]; default 0 (dynamic only).

    Returns
    -------
    P : numpy.ndarray, shape (n, m)
        Chamber pressure [Pa gauge].
    iterations : numpy.ndarray, shape (n,)
        Largest Newton iteration count of each design [-].
    converged : numpy.ndarray, shape (n,)
        Convergence flag of each design [-].

    Notes
    -----
    Continuity of eqs. (3)-(4), (8), (11) as a rate (module docstring), with the flows of
    eqs. (10), (12)-(18).
    """
    n = k_ext.shape[0]
    p0 = np.zeros(n) if p_initial is None else np.ascontiguousarray(p_initial, dtype=float)
    return _pressure_history(np.ascontiguousarray(t, float), np.ascontiguousarray(x, float),
                             np.ascontiguousarray(v, float), np.ascontiguousarray(k_ext, float),
                             np.ascontiguousarray(consts, float), bool(dynamic), p0)


def pressure_step(p_prev, x, v, k_ext, consts, dt: float):
    """One implicit (backward Euler) step of every design; ``dt = 0`` gives the quasi-static P.

    Parameters
    ----------
    p_prev : array_like, shape (n,)
        Pressure at the start of the step [Pa gauge].
    x : array_like, shape (n,)
        Piston displacement of each design at the end of the step, positive in extension [m].
    v : array_like, shape (n,)
        Piston velocity of each design, positive in extension [m/s].
    k_ext : array_like, shape (n,)
        Extension network coefficient ``Cd1 A_eff(x)`` [m^2].
    consts : array_like, shape (n, len(model.CONSTANTS))
        Per-design constants [SI, per column] (:func:`workbench.damper.model.design_constants`).
    dt : float
        Step length [s]; 0 or less drops the storage term (quasi-static).

    Returns
    -------
    P : numpy.ndarray, shape (n,)
        Pressure at the end of the step [Pa gauge].
    converged : numpy.ndarray, shape (n,)
        Convergence flag of each design [-].

    Notes
    -----
    Continuity of eqs. (3)-(4), (8), (11) as a rate (module docstring), backward Euler on ``V dS/dt``.
    """
    return _pressure_step(np.ascontiguousarray(p_prev, float), np.ascontiguousarray(x, float),
                          np.ascontiguousarray(v, float), np.ascontiguousarray(k_ext, float),
                          np.ascontiguousarray(consts, float), float(dt))


@numba.njit(cache=True, inline="always")
def _extension_coefficient(x, pos, dia, partial, cd1, outlet_area, d0_area, literal):
    """Cd1 A_eff [m^2] of the extension network at displacement x, eqs. (12)-(13)."""
    return cd1 * orifices.extension_effective_area(orifices._inlet_area_at(x, pos, dia, partial), outlet_area,
                                                   d0_area, literal)


@numba.njit(cache=True, error_model="numpy")
def _guess_coefficients(t, dynamic):
    """Weights (m, 4) of the last four samples' u in the Newton guess at each sample: Lagrange
    extrapolation (cubic once four samples are known), shared by every design."""
    m = t.shape[0]
    co = np.zeros((m, 4))
    for j in range(2, m):
        k = min(j - 1, 4) if dynamic else min(j, 4)
        for a in range(k):
            w_a = 1.0
            for b in range(k):
                if b != a:
                    w_a *= (t[j] - t[j - 1 - b]) / (t[j - 1 - a] - t[j - 1 - b])
            co[j, a] = w_a
    if m > 1:
        co[1, 0] = 1.0
    return co


@numba.njit(cache=True, parallel=True, error_model="numpy")
def _history_fused(t, x, v, friction_sign, positions, diameters, outlet_area, d0_area, cd1, partial, literal, consts,
                   dynamic, p_initial, j0, P, F, it_max, it_sum, ok):
    """The single-pressure history and force of every design in one compiled pass.

    As :func:`_pressure_history`, with the extension network ``Cd1 A_eff(x)`` (eqs. 12-13)
    evaluated per sample, the force of eqs. (1)-(2) written beside P (``friction_sign`` (m,) is
    the sign factor of f_c: tanh(v / v_eps) or sign(v)), the outputs written in place, and a
    cubic extrapolation of u = sqrt(P) from the last four samples as the Newton guess (the
    pressure history is smooth between reversals and hole coverings).
    """
    n = consts.shape[0]
    m = t.shape[0]
    co = _guess_coefficients(t, dynamic)
    for i in numba.prange(n):
        c = consts[i]
        pos = positions[i]
        dia = diameters[i]
        # outside the holes' span the extension network is a constant of the design: computed once
        lo, hi = orifices._hole_span(pos, dia)
        k_open = _extension_coefficient(lo - 1.0, pos, dia, partial, cd1[i], outlet_area[i], d0_area[i], literal)
        k_covered = _extension_coefficient(hi + 1.0, pos, dia, partial, cd1[i], outlet_area[i], d0_area[i], literal)
        u1 = math.sqrt(p_initial[i])
        u2 = u1
        u3 = u1
        u4 = u1
        s1 = 0.0
        s2 = 0.0
        if dynamic:
            s1 = oil.storage_integral(p_initial[i] + c[_P0], c[_EPS0], c[_P0], c[_BE0])
            s2 = s1
            if j0 == 0:
                P[i, 0] = p_initial[i]
                F[i, 0] = (c[_A_ANN] if v[0] >= 0.0 else -c[_A_ROD]) * p_initial[i] + c[_FRIC] * friction_sign[0]
        top = 0
        total = 0
        conv_all = True
        for j in range(1 if dynamic else 0, m):
            ext = v[j] >= 0.0
            xj = x[j]
            k_ext = 0.0
            if ext:
                displaced = c[_A_ANN] * v[j]
                volume = c[_A_ANN] * (0.5 * c[_TRAVEL] - xj)
                if xj < lo:
                    k_ext = k_open
                elif xj > hi:
                    k_ext = k_covered
                else:
                    k_ext = _extension_coefficient(xj, pos, dia, partial, cd1[i], outlet_area[i], d0_area[i], literal)
            else:
                displaced = c[_A_ROD] * (-v[j])
                volume = c[_A_ANN] * (0.5 * c[_TRAVEL] - xj) + c[_A_BORE] * (0.5 * c[_TRAVEL] + xj)
            if dynamic:
                dt, a0, hist = _bdf2(t, j, s1, s2)
            else:
                dt = 1.0
                volume = 0.0
                a0 = 1.0
                hist = 0.0
            guess = co[j, 0] * u1 + co[j, 1] * u2 + co[j, 2] * u3 + co[j, 3] * u4
            u, it, conv = _solve_step(guess, c, ext, k_ext, displaced, volume, a0, hist, dt)
            u4 = u3
            u3 = u2
            u2 = u1
            u1 = u
            p = u * u
            force = (c[_A_ANN] if ext else -c[_A_ROD]) * p + c[_FRIC] * friction_sign[j]
            if j >= j0:
                P[i, j - j0] = p
                F[i, j - j0] = force
            total += it
            if it > top:
                top = it
            conv_all = conv_all and conv and math.isfinite(force)
            if dynamic:
                s2 = s1
                s1 = oil.storage_integral(p + c[_P0], c[_EPS0], c[_P0], c[_BE0])
        it_max[i] = top
        it_sum[i] = total
        ok[i] = conv_all


def history(t, x, v, friction_sign, designs, consts=None, *, dynamic: bool, p_initial=None, store_from: int = 0,
            out=None, kernel: str = "lanes"):
    """Single-pressure pressure and force histories of a batch in one compiled pass.

    Parameters
    ----------
    t : array_like, shape (samples,)
        Sample times, increasing, shared by every design [s].
    x : array_like, shape (samples,)
        Piston displacement from mid-stroke, positive in extension [m].
    v : array_like, shape (samples,)
        Piston velocity, positive in extension [m/s].
    friction_sign : array_like, shape (samples,)
        The sign factor that multiplies f_c: tanh(v / v_eps) or sign(v) [-].
    designs : DamperDesigns
        Batch of n designs [SI].
    consts : array_like, shape (n, len(model.CONSTANTS)), optional
        Per-design constants [SI, per column]; default :func:`workbench.damper.model.design_constants`.
    dynamic : bool
        Keep the storage term (BDF2) or solve quasi-statically [-].
    p_initial : array_like, shape (n,), optional
        Initial pressure [Pa gauge]; default 0 (dynamic only).
    store_from : int
        First sample stored [-]; the histories have m - store_from samples.
    out : dict, optional
        Preallocated C-contiguous ``P`` [Pa gauge], ``F`` [N], each (n, m - store_from), to write into.
    kernel : {"lanes", "scalar"}
        The vector kernel (:mod:`workbench.damper.lanes_single`) or the scalar one, its reference [-].

    Returns
    -------
    dict
        ``P`` [Pa gauge], ``F`` [N, tension positive], each (n, m - store_from); ``iterations_max``,
        ``iterations_total`` (residual evaluations), (n,) ints [-]; ``converged``, (n,) bools.

    Notes
    -----
    Continuity of eqs. (3)-(4), (8), (11), extension network eqs. (12)-(13), force eqs. (1)-(2).
    """
    from workbench.damper import lanes, lanes_single, model

    n, m = len(designs), np.shape(t)[0]
    f = lambda a: np.require(a, float, ("C", "W"))  # noqa: E731  writable: read-only compiles again
    consts = model.design_constants(designs) if consts is None else f(consts)
    out = dict(out or {})
    for k in ("P", "F"):
        if out.get(k) is None:
            out[k] = np.empty((n, m - store_from))
    res = {"iterations_max": np.empty(n, np.int64), "iterations_total": np.empty(n, np.int64),
           "converged": np.empty(n, np.bool_)}
    p0 = np.zeros(n) if p_initial is None else f(p_initial)
    args = (f(t), f(x), f(v), f(friction_sign), f(designs.inlet_positions), f(designs.inlet_diameters),
            f(designs.outlet_area), f(orifices.circle_area(designs.params["d0"])), f(designs.params["Cd1"]),
            designs.shielding == "partial", designs.flow_network == "literal", consts)
    outs = (int(store_from), out["P"], out["F"], res["iterations_max"], res["iterations_total"], res["converged"])
    if kernel == "lanes":
        kern = lanes_single._history_dynamic if dynamic else lanes_single._history_quasi_static
        kern(*args, p0, *outs, lanes.LANES)
    else:
        _history_fused(*args, bool(dynamic), p0, *outs)
    res.update(P=out["P"], F=out["F"])
    return res

"""Shim-stack mechanics: annular Kirchhoff plates in frictionless unilateral contact.

Each shim of a :class:`~workbench.shim.stack.ShimStack` is an annular plate clamped at the clamp
radius ``r0`` and free at its own outer radius (eqs. 15-16, solved exactly by
:mod:`workbench.shim.plate`). The face shim carries the valve pressure (uniform over ``r0..r_s``
by default, the reference field of Cw; eq. 17's Ce scales it). Shims touch where they overlap:

* contact between two shims that are neighbours at radius r (no shim of the stack between them
  reaches r) is a pressure ``q >= 0`` pushing the rear one back and the front one forward; the
  gap between them at rest is the thickness of the shorter shims between them in the stack
  (zero for neighbours in the list, a crossover's thickness beyond the crossover);
* the seat land at the face shim's outer radius holds the face shim at ``w >= h_pre`` (preload
  height, 0 without one) with a ring force ``>= 0``; the valve opening is ``w(r_s) - h_pre``;
* the backing washer (lift stop) out to its radius holds the rearmost shim present at each radius
  at ``w <= gap + thickness of the shorter shims behind it``.

Discretisation: the radii from r0 to the largest shim are cut at every shim edge and the washer's
edge, and each piece into cells clustered towards its ends (cosine spacing), where ring-like contact
forces sit. The unknowns are the cell forces (uniform pressure on the cell times its area); the
gaps are measured as area means of the deflection over the cell, the displacement that does work
with the cell force, so the compliance matrix ``M`` is symmetric (Maxwell-Betti) and positive
semi-definite. The contact conditions ``F >= 0, g = q + M F >= 0, F g = 0`` are the optimality
conditions of the convex quadratic programme ``min 1/2 F^T M F + q^T F, F >= 0``; it is solved as
a non-negative least-squares problem (Cholesky factor of the Jacobi-scaled M, Lawson-Hanson active
set: finite termination, [1] ch. 23), and the complementarity is checked afterwards to round-off.
Between the pressures at which a contact opens or closes the solution is linear in the pressure, so
the lift curve is piecewise linear with its knees there.

Assumptions (and where they stop holding)
-----------------------------------------
* Small deflection, linear Kirchhoff plates: the lift must stay well below the shim thickness;
  beyond ``w ~ h/2`` membrane stretching stiffens a real shim and this model overestimates the lift.
  Thin plates: the Mindlin shear correction (``shear=True``) is ~1 % for the paper's shims.
* No friction between shims (free sliding, the assumption of eq. 17); a real stack rubbing under
  clamp load is somewhat stiffer and hysteretic.
* Every shim is rigidly clamped (w = w' = 0) at the clamp radius; no clamp compliance.
* Axisymmetric: the seat is a rigid ring at the face shim's outer radius, the backing washer a rigid
  flat face; the pressure acts on the face shim only (no oil between the shims).
* Contact pressure is uniform on each cell; a ring load at a shim's edge is resolved by the
  cosine-clustered cells (convergence in the tests: < 0.3 % between 24 and 48 cells per piece).
* Without initial gaps (a plain taper, no preload, no stop) the contact conditions are homogeneous
  in the pressure, so the lift is exactly linear in it: the contact region does not spread with
  the load in linear theory. Knees come from gaps: a crossover, a preload, the stop.

References
----------
.. [1] C. L. Lawson, R. J. Hanson, *Solving Least Squares Problems*, Prentice-Hall, 1974, ch. 23.
.. [2] K. L. Johnson, *Contact Mechanics*, Cambridge University Press, 1985, sec. 5.9 (plates in
   contact: the variational form of unilateral contact).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.optimize

from workbench.errors import InputError
from workbench.shim.plate import deflection_coefficient, shim_stack_deflection
from workbench.shim.pressure import PressureProfile, uniform_pressure
from workbench.shim.stack import ShimStack

__all__ = ["StackResponse", "stack_response", "StackLiftTable", "lift_table", "stop_pressure",
           "cracking_pressure", "kernel_lift_table", "table_from_samples", "DEFAULT_CELLS"]

#: Cells per radial piece (between two shim edges). 24 put the lift within 0.3 % of the converged
#: value for the stacks of the tests (checked there by halving and doubling).
DEFAULT_CELLS = 24
_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(4)
_SEAT_WIDTH = 1e-4  # seat land width as a fraction of the face shim's radius (a ring load)
_SAMPLES = 41  # sample radii per shim for deflection profiles and stresses
_REG = 1e-12  # relative Tikhonov term on the scaled M (a stop cell and the seat ring are nearly parallel)


@dataclass(frozen=True)
class _Model:
    """The assembled contact problem of one stack (per unit force and per unit pressure)."""

    M: np.ndarray  # (n_var, n_var) [m/N] compliance between the contact forces
    e: np.ndarray  # (n_var,) [m/Pa] gap change per unit valve pressure
    g0: np.ndarray  # (n_var,) [m] gap at rest (seat: -h_pre)
    kind: np.ndarray  # (n_var,) 0 contact, 1 seat, 2 stop
    pair: np.ndarray  # (n_var, 2) front and rear shim (-1: rigid seat / stop)
    radius: np.ndarray  # (n_var,) cell mid radius [m]
    sample_radii: list  # per shim (n_s,) [m]
    w_ext: list  # per shim (n_s,) [m/Pa] deflection under unit valve pressure
    w_var: list  # per shim (n_s, n_var) [m/N]
    m_ext: list  # per shim (2, n_s) [N m/m per Pa] radial and tangential moments
    m_var: list  # per shim (2, n_s, n_var)
    outer_index: int  # sample index of r_s on the face shim


@dataclass(frozen=True)
class StackResponse:
    """The stack under a list of valve pressures (SI units); leading axis: pressures.

    Attributes
    ----------
    pressure : ndarray, (n_p,)
        Valve pressure on the face shim [Pa] (the equivalent uniform pressure: Ce times the chamber
        pressure in the damper).
    lift : ndarray, (n_p,)
        Valve opening at the face shim's outer radius ``w(r_s) - h_pre`` [m] (eq. 18's w).
    effective_cw : ndarray, (n_p,)
        Secant deflection coefficient ``lift E_face sum(h_i^3) / P`` [m^4]: eq. (17)'s Cw that gives
        this lift with the stack's ``sum h^3`` (NaN at P = 0).
    stiffness : ndarray, (n_p,)
        Tangent stack stiffness ``dP/d(lift)`` [Pa/m] (one-sided, from the contact state at P).
    deflection : list of ndarray, per shim (n_p, n_s)
        Deflection of each shim at its sample radii [m].
    sample_radii : list of ndarray, per shim (n_s,)
    max_bending_stress : ndarray, (n_p, n_shims)
        Largest ``6 max(|M_r|, |M_t|) / h^2`` of each shim [Pa].
    seat_force, stop_force : ndarray, (n_p,)
        Seat ring force on the face shim and total force on the backing washer [N].
    contact_force : ndarray, (n_p, n_shims - 1)
        Total contact force between shim k and the shims behind it [N].
    """

    pressure: np.ndarray
    lift: np.ndarray
    effective_cw: np.ndarray
    stiffness: np.ndarray
    deflection: list
    sample_radii: list
    max_bending_stress: np.ndarray
    seat_force: np.ndarray
    stop_force: np.ndarray
    contact_force: np.ndarray


def _cells(stack: ShimStack, n_cells: int) -> np.ndarray:
    """Cell edges from r0 to the largest shim: every shim edge and the washer edge, cosine-clustered."""
    r0 = stack.clamp_radius
    cuts = set(stack.outer_radii.tolist())
    if stack.stop_radius is not None and stack.stop_radius < stack.valve_radius:
        cuts.add(stack.stop_radius)
    cuts = np.array(sorted({r0, *cuts}))
    t = 0.5 * (1.0 - np.cos(np.pi * np.linspace(0.0, 1.0, n_cells + 1)))
    edges = [cuts[0:1]] + [a + (b - a) * t[1:] for a, b in zip(cuts[:-1], cuts[1:], strict=True)]
    return np.concatenate(edges)


def _variables(stack: ShimStack, edges: np.ndarray):
    """Contact unknowns: (kind, front, rear, cell start, cell end, gap at rest)."""
    R, h = stack.outer_radii, stack.thicknesses
    slack = 1e-12 * stack.valve_radius
    out = []
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        column = [i for i in range(stack.n_shims) if R[i] >= b - slack]
        for i, j in zip(column[:-1], column[1:], strict=True):
            out.append((0, i, j, a, b, float(np.sum(h[i + 1:j]))))
        if stack.stop_radius is not None and b <= stack.stop_radius + slack:
            j = column[-1]
            out.append((2, j, -1, a, b, stack.stop_gap + float(np.sum(h[j + 1:]))))
    rs = stack.valve_radius
    out.append((1, -1, 0, rs * (1.0 - _SEAT_WIDTH), rs, -stack.preload_height))
    return out


def _shim_influence(stack, i, loads, profile, shear):
    """Deflection (cell means and samples) and moments of shim i per unit force on each load cell
    and per unit valve pressure (face shim only)."""
    r0, R = stack.clamp_radius, stack.outer_radii[i]
    starts = np.array([s for s, _ in loads])
    ends = np.array([e for _, e in loads])
    # 4-point Gauss radii of every load cell (the cells of this shim) for the area means
    mid, half = 0.5 * (starts + ends), 0.5 * (ends - starts)
    rq = mid[:, None] + half[:, None] * _GAUSS_X  # (n_l, 4)
    wq = half[:, None] * _GAUSS_W * rq  # r dr weights
    rsamp = r0 + (R - r0) * np.linspace(0.0, 1.0, _SAMPLES)
    radii = np.clip(np.concatenate([rq.ravel(), rsamp]), r0, R)
    props = dict(inner_radius=r0, outer_radius=R, thicknesses=[stack.thicknesses[i]],
                 youngs_modulus=stack.youngs_modulus[i], poisson_ratio=stack.poisson_ratio[i], radii=radii)

    def solve(prof):
        d = shim_stack_deflection(1.0, prof, **props)
        w = d.lift + d.shear_lift if shear else d.lift
        return w, np.stack([d.radial_moment, d.tangential_moment], axis=-2)

    area = np.pi * (ends**2 - starts**2)
    w, m = solve(uniform_pressure(starts, ends))  # (n_l, n_r), (n_l, 2, n_r)
    w, m = w / area[:, None], m / area[:, None, None]
    nq = rq.size

    def cell_mean(wr):  # (..., n_r) -> (..., n_l)
        wc = wr[..., :nq].reshape(wr.shape[:-1] + rq.shape)
        return np.sum(wc * wq, axis=-1) / np.sum(wq, axis=-1)

    cm = cell_mean(w)  # (n_l load, n_l cell)
    out = dict(C=0.5 * (cm + cm.T), w_s=w[:, nq:].T, m_s=np.moveaxis(m[:, :, nq:], 0, -1), r_s=rsamp)
    if profile is not None:
        we, me = solve(profile)
        out.update(e=cell_mean(we), we_s=we[nq:], me_s=me[:, nq:])
    else:
        out.update(e=np.zeros(len(loads)), we_s=np.zeros(_SAMPLES), me_s=np.zeros((2, _SAMPLES)))
    return out


@functools.lru_cache(maxsize=256)
def _assemble_cached(key, n_cells, shear, profile_key):
    stack, profile = _ASSEMBLY_ARGS[(key, profile_key)]
    return _assemble(stack, n_cells, shear, profile)


_ASSEMBLY_ARGS: dict = {}


def _assemble(stack: ShimStack, n_cells: int, shear: bool, profile) -> _Model:
    edges = _cells(stack, n_cells)
    var = _variables(stack, edges)
    n_var = len(var)
    M = np.zeros((n_var, n_var))
    e = np.zeros(n_var)
    w_var, w_ext, m_var, m_ext, radii = [], [], [], [], []
    for i in range(stack.n_shims):
        # the load cells of shim i: each variable acting on it, with its sign (+ pushes rearwards)
        idx = [k for k, v in enumerate(var) if i in (v[1], v[2])]
        sign = np.array([1.0 if var[k][2] == i else -1.0 for k in idx])
        loads = [(var[k][3], var[k][4]) for k in idx]
        inf = _shim_influence(stack, i, loads, profile if i == 0 else None, shear)
        # gap of variable k = g0 + w_rear - w_front  ->  sensitivity sign_k * w_i
        M[np.ix_(idx, idx)] += sign[:, None] * inf["C"] * sign[None, :]
        e[idx] += sign * inf["e"]
        wv = np.zeros((_SAMPLES, n_var))
        wv[:, idx] = inf["w_s"] * sign
        mv = np.zeros((2, _SAMPLES, n_var))
        mv[:, :, idx] = inf["m_s"] * sign
        w_var.append(wv)
        m_var.append(mv)
        w_ext.append(inf["we_s"])
        m_ext.append(inf["me_s"])
        radii.append(inf["r_s"])
    # a stop cell's gap shrinks as the shim moves rearwards: its sign above was -1 already
    # (front = the shim, rear = the rigid washer); the seat's gap grows with the face shim (+1)
    kind = np.array([v[0] for v in var])
    return _Model(M=0.5 * (M + M.T), e=e, g0=np.array([v[5] for v in var]), kind=kind,
                  pair=np.array([[v[1], v[2]] for v in var]), radius=np.array([0.5 * (v[3] + v[4]) for v in var]),
                  sample_radii=radii, w_ext=w_ext, w_var=w_var, m_ext=m_ext, m_var=m_var,
                  outer_index=_SAMPLES - 1)


def _model(stack, n_cells, shear, profile):
    if profile is None:
        pkey = None
    else:
        pkey = (profile.start.tobytes(), profile.end.tobytes(), profile.coefficients.tobytes())
    _ASSEMBLY_ARGS[(stack.key(), pkey)] = (stack, profile)
    return _assemble_cached(stack.key(), int(n_cells), bool(shear), pkey)


_FACTORS: dict = {}  # id(M) -> (M, L, d): the factor of a whole (cached) model matrix, reused
_LAST_SET: dict = {}  # the LU factor of the last contact set tried (consecutive pressures share it)


def _scaled_factor(Ms, whole):
    """Cholesky factor L of the Jacobi-scaled, slightly regularised ``Ms`` and the scaling d;
    cached when ``Ms`` is the whole matrix ``whole`` of a model (one factor per stack)."""
    hit = _FACTORS.get(id(whole)) if whole is not None else None
    if hit is not None and hit[0] is whole:
        return hit[1], hit[2]
    d = np.sqrt(np.diag(Ms))
    A = Ms / d[:, None] / d[None, :] + _REG * np.eye(d.size)
    L = scipy.linalg.cholesky(A, lower=True)
    if whole is not None:
        if len(_FACTORS) > 64:
            _FACTORS.clear()
        _FACTORS[id(whole)] = (whole, L, d)
    return L, d


def _solve_lcp(M, q, active=None, guess=None):
    """``F >= 0`` with ``g = q + M F >= 0`` and ``F g = 0`` (module docstring); ``active`` masks
    the unknowns taking part (the others are held at zero). ``guess``: a solution at a nearby load,
    whose contact set is tried first (one linear solve; kept if it is complementary, else the
    active-set NNLS runs): along a lift curve the contact set changes only at the knees."""
    F = np.zeros_like(q)
    idx = np.arange(q.size) if active is None else np.flatnonzero(active)
    if idx.size == 0:
        return F
    Ms, qs = M[np.ix_(idx, idx)], q[idx]
    if np.all(qs >= 0.0):
        return F  # no gap closed without force: F = 0 is the solution (unique for M positive definite)
    if guess is not None and np.any(guess[idx] > 0.0):
        S = guess[idx] > 0.0
        Fs = np.zeros(idx.size)
        key = (id(M), idx.tobytes(), S.tobytes())
        if _LAST_SET.get("key") != key or _LAST_SET.get("M") is not M:  # one LU per contact set
            _LAST_SET.update(key=key, M=M, lu=scipy.linalg.lu_factor(Ms[np.ix_(S, S)], check_finite=False))
        Fs[S] = scipy.linalg.lu_solve(_LAST_SET["lu"], -qs[S], check_finite=False)
        g = qs + Ms @ Fs
        # the contact matrices are ill-conditioned (fine cells at the edges): forces carry ~1e-5 noise
        if (Fs.min() >= -1e-5 * Fs.max() and g[~S].min(initial=0.0) >= -1e-9 * np.max(np.abs(qs))):
            F[idx] = np.maximum(Fs, 0.0)  # round-off below zero on contacts that just carry nothing
            return F
    L, d = _scaled_factor(Ms, M if active is None else None)
    b = -scipy.linalg.solve_triangular(L, qs / d, lower=True)
    y, _ = scipy.optimize.nnls(L.T, b, maxiter=50 * idx.size)
    F[idx] = y / d
    g = q + M @ F
    scale = np.max(np.abs(q)) + 1e-300
    if np.any(g[idx] < -1e-7 * scale) or abs(F[idx] @ g[idx]) > 1e-7 * scale * np.sum(F[idx]) + 1e-300:
        raise RuntimeError("shim-stack contact: complementarity not reached (ill-conditioned stack)")
    return F


def _face_profile(stack, profile):
    if profile is None:
        return uniform_pressure(stack.clamp_radius, stack.valve_radius)
    if not isinstance(profile, PressureProfile) or profile.batch_shape != ():
        raise InputError("`profile` must be one PressureProfile on the face shim (no design axes)")
    return profile


def _preload_height(stack, model):
    """The seat height [m] that a preload force makes (the seat ring held at the force, P = 0)."""
    if stack.preload_force is None:
        return stack.preload_height
    seat = int(np.flatnonzero(model.kind == 1)[0])
    F0 = np.zeros(model.e.size)
    F0[seat] = stack.preload_force
    # the other contacts respond to the ring force as a load: q = g0 + M[:, seat] F
    q = np.where(model.kind == 1, 0.0, model.g0) + model.M[:, seat] * stack.preload_force
    act = model.kind != 1
    F = _solve_lcp(model.M, q, act)
    F[seat] = stack.preload_force
    return float(model.M[seat] @ F)  # the face shim's deflection at the seat: the height it sits at


def stack_response(stack: ShimStack, pressures, *, n_cells: int = DEFAULT_CELLS, shear: bool = False,
                   profile: PressureProfile | None = None) -> StackResponse:
    """Lift, stiffness, stresses and contact forces of an as-built stack at each valve pressure.

    Parameters
    ----------
    stack : ShimStack
        The stack (:func:`~workbench.shim.stack.shim_stack`).
    pressures : array_like, (n_p,)
        Valve pressures on the face shim [Pa], >= 0.
    n_cells : int
        Cells per radial piece (between two edges), >= 4.
    shear : bool
        Add the Mindlin shear deflection of each shim (:func:`~workbench.shim.plate.shim_stack_deflection`,
        [3] of that module) to its compliance; False is pure Kirchhoff, as eq. (17).
    profile : PressureProfile, optional
        Relative pressure field on the face shim; default uniform over ``r0..r_s``.

    Returns
    -------
    StackResponse

    Notes
    -----
    Eqs. (15)-(16) for each shim, frictionless unilateral contact between them (module docstring);
    for an equal-radius stack without preload or stop the contact problem has the closed-form
    solution of eq. (17) (every shim bends alike, stiffnesses add), which is used then.
    """
    P = np.atleast_1d(np.asarray(pressures, dtype=float))
    if P.ndim != 1 or not np.all(np.isfinite(P)) or np.any(P < 0.0):
        raise InputError(f"`pressures` must be a list of finite pressures >= 0 [Pa], got pressures={pressures!r}")
    if int(n_cells) < 4:
        raise InputError(f"`n_cells >= 4` must hold, got n_cells={n_cells!r}")
    prof = _face_profile(stack, profile)
    if stack.is_equal_radius and not shear and profile is None:
        return _equal_radius_response(stack, P)
    model = _model(stack, n_cells, shear, prof)
    h_pre = _preload_height(stack, model)
    g0 = np.where(model.kind == 1, -h_pre, model.g0)
    F = np.zeros((P.size, model.e.size))
    prev = None
    for k in np.argsort(P):  # increasing pressure: each solution is the next one's guess
        F[k] = prev = _solve_lcp(model.M, g0 + P[k] * model.e, guess=prev)
    w = [P[:, None] * we[None] + F @ wv.T for we, wv in zip(model.w_ext, model.w_var, strict=True)]
    lift = np.maximum(w[0][:, model.outer_index] - h_pre, 0.0)
    stress = np.empty((P.size, stack.n_shims))
    for i in range(stack.n_shims):
        m = P[:, None, None] * model.m_ext[i][None] + np.einsum("kv,msv->kms", F, model.m_var[i])
        stress[:, i] = 6.0 * np.max(np.abs(m), axis=(1, 2)) / stack.thicknesses[i] ** 2
    stiff = np.array([_tangent_stiffness(model, f) for f in F])
    contact = np.zeros((P.size, max(stack.n_shims - 1, 0)))
    for k in range(stack.n_shims - 1):
        contact[:, k] = F[:, (model.kind == 0) & (model.pair[:, 0] == k)].sum(axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        cw = np.where(P > 0.0, lift * stack.youngs_modulus[0] * stack.sum_h3 / P, np.nan)
    return StackResponse(pressure=P, lift=lift, effective_cw=cw, stiffness=stiff, deflection=w,
                         sample_radii=model.sample_radii, max_bending_stress=stress,
                         seat_force=F[:, model.kind == 1].sum(axis=1), stop_force=F[:, model.kind == 2].sum(axis=1),
                         contact_force=contact)


def _tangent_stiffness(model: _Model, F) -> float:
    """dP/d(lift) with the contacts that carry force at P held closed (the others open)."""
    act = F > 0.0
    de = model.e.copy()
    dF = np.zeros_like(F)
    if act.any():
        Ma = model.M[np.ix_(act, act)]
        dF[act] = -np.linalg.solve(Ma, de[act])
    dw = model.w_ext[0][model.outer_index] + model.w_var[0][model.outer_index] @ dF
    return float(1.0 / dw) if dw > 0.0 else np.inf


def _equal_radius_response(stack: ShimStack, P) -> StackResponse:
    """Eq. (17): free-sliding shims of one radius bend alike; ``w = Cw P / (E sum h^3)``."""
    r0, rs, E, nu = stack.clamp_radius, stack.valve_radius, stack.youngs_modulus[0], stack.poisson_ratio[0]
    cw = float(deflection_coefficient(r0, rs, nu))
    radii = r0 + (rs - r0) * np.linspace(0.0, 1.0, _SAMPLES)
    d = shim_stack_deflection(P[:, None], uniform_pressure(r0, rs), r0, rs, stack.thicknesses, E, nu,
                              radii=radii)
    lift = cw * P / (E * stack.sum_h3)
    n = stack.n_shims
    return StackResponse(pressure=P, lift=lift, effective_cw=np.where(P > 0.0, cw, np.nan),
                         stiffness=np.full(P.shape, E * stack.sum_h3 / cw), deflection=[d.lift[:, 0]] * n,
                         sample_radii=[radii] * n, max_bending_stress=d.max_bending_stress[:, 0],
                         seat_force=np.zeros(P.shape), stop_force=np.zeros(P.shape),
                         contact_force=np.full((P.size, n - 1), np.nan))


def stop_pressure(stack: ShimStack, *, n_cells: int = DEFAULT_CELLS, shear: bool = False,
                  p_max: float = 1e9) -> float:
    """Valve pressure [Pa] at which the stack first touches the backing washer (inf: no stop, or
    not below ``p_max``).

    The smallest stop gap of the contact solution without the washer is piecewise linear and
    decreasing in the pressure; its zero is found by Brent's method (scipy ``brentq``).
    """
    if stack.stop_radius is None:
        return np.inf
    model = _model(stack, n_cells, shear, _face_profile(stack, None))
    h_pre = _preload_height(stack, model)
    g0 = np.where(model.kind == 1, -h_pre, model.g0)
    free = model.kind != 2

    last = [None]

    def gap(p):
        F = last[0] = _solve_lcp(model.M, g0 + p * model.e, free, guess=last[0])
        g = g0 + p * model.e + model.M @ F
        return float(np.min(g[model.kind == 2]))

    if gap(p_max) > 0.0:
        return np.inf
    return float(scipy.optimize.brentq(gap, 0.0, p_max, xtol=1e-9 * p_max, rtol=1e-12))


@dataclass(frozen=True)
class StackLiftTable:
    """The lift curve of one stack at a few knots, for the damper kernels (SI units).

    ``lift(P) = sum_k slope[k] max(P - pressure[k], 0)``: piecewise linear through the knots,
    zero below the first knot (the cracking pressure of a preloaded stack, else 0) and continued
    with the last segment's slope beyond the last knot.

    Attributes
    ----------
    pressure : ndarray, (n_knots,)
        Knot pressures [Pa] (valve pressure on the face shim), increasing.
    slope : ndarray, (n_knots,)
        Slope increments [m/Pa] at the knots.
    lift : ndarray, (n_knots,)
        The stack's lift at the knots [m] (from the contact solver).
    """

    pressure: np.ndarray
    slope: np.ndarray
    lift: np.ndarray

    def __call__(self, P):
        P = np.asarray(P, dtype=float)
        return np.sum(self.slope * np.maximum(P[..., None] - self.pressure, 0.0), axis=-1)

    def padded(self, n_knots: int) -> np.ndarray:
        """The table as one row of a damper batch's ``valve_lift_table``: shape (n_knots, 2), columns
        knot pressure [Pa] and slope increment [m/Pa], unused knots at ``inf`` with slope 0."""
        k = self.pressure.size
        if k > int(n_knots):
            raise InputError(f"the lift table has {k} knots, more than the {n_knots} allowed")
        out = np.zeros((int(n_knots), 2))
        out[:, 0] = np.inf
        out[:k, 0], out[:k, 1] = self.pressure, self.slope
        return out


def kernel_lift_table(stack: ShimStack, n_knots: int, *, p_max: float = 100e6) -> np.ndarray | None:
    """The row a damper batch's ``valve_lift_table`` needs for ``stack`` (shape (n_knots, 2)), or None
    for an equal-radius stack without preload or stop: that one is eq. (17), and the design keeps its
    own Cw (with its provenance) and today's results exactly."""
    if stack.is_equal_radius:
        return None
    return lift_table(stack, n_knots=n_knots, p_max=p_max).padded(n_knots)


def lift_table(stack: ShimStack, *, n_knots: int = 8, p_max: float = 50e6, n_cells: int = DEFAULT_CELLS,
               shear: bool = False, n_samples: int = 64) -> StackLiftTable:
    """Tabulate the stack's lift curve with at most ``n_knots`` knots up to ``p_max`` (once per stack).

    The contact solution is piecewise linear in the pressure (module docstring), so the curve is
    sampled at ``n_samples`` pressures spread geometrically from ``p_max / 1e4`` to ``p_max``, plus
    zero, the cracking pressure (preload) and the pressure the stop is reached at; the knots are
    chosen from the samples greedily, each time the one the current table misses most (in lift),
    until ``n_knots`` are used. An equal-radius stack is one straight line (one knot, exact).

    Parameters
    ----------
    stack : ShimStack
    n_knots : int
        Largest number of knots (>= 2); :data:`workbench.damper.model.LIFT_KNOTS` is the kernels'.
    p_max : float
        Largest pressure sampled [Pa]; beyond it the last slope continues.
    n_cells, shear
        As :func:`stack_response`.
    n_samples : int
        Pressures sampled between ``p_max / 1e4`` and ``p_max``.

    Returns
    -------
    StackLiftTable
    """
    if int(n_knots) < 2:
        raise InputError(f"`n_knots >= 2` must hold, got n_knots={n_knots!r}")
    if not np.isfinite(p_max) or p_max <= 0.0:
        raise InputError(f"`p_max` must be positive [Pa], got p_max={p_max!r}")
    if stack.is_equal_radius and not shear:
        r = _equal_radius_response(stack, np.array([p_max]))
        return StackLiftTable(np.zeros(1), r.lift / p_max, np.zeros(1))
    crack = cracking_pressure(stack, n_cells=n_cells, shear=shear)
    p_stop = stop_pressure(stack, n_cells=n_cells, shear=shear)
    fixed = [crack] + ([p_stop] if crack < p_stop < p_max else [])
    grid = np.geomspace(p_max * 1e-4, p_max, int(n_samples))
    P = np.unique(np.concatenate([fixed, grid[grid > crack], [p_max]]))
    lift = stack_response(stack, P, n_cells=n_cells, shear=shear).lift
    lift[0] = 0.0 if crack > 0.0 else lift[0]
    return table_from_samples(P, lift, n_knots, fixed=fixed)


def table_from_samples(P, lift, n_knots: int, *, fixed=()) -> StackLiftTable:
    """The knots of a lift curve sampled at increasing pressures ``P`` [Pa] (``lift`` [m]): the first
    and last sample and those at the ``fixed`` pressures, then greedily the sample the current table
    misses most, until ``n_knots`` are used (:func:`lift_table`)."""
    P, lift = np.asarray(P, dtype=float), np.asarray(lift, dtype=float)
    chosen = {0, P.size - 1} | {int(np.searchsorted(P, f)) for f in fixed}
    while len(chosen) < min(int(n_knots), P.size):
        k = np.array(sorted(chosen))
        miss = np.abs(np.interp(P, P[k], lift[k]) - lift)
        worst = int(np.argmax(miss))
        if miss[worst] <= 1e-9 * np.max(lift):
            break
        chosen.add(worst)
    k = np.array(sorted(chosen))
    knots, lift = P[k], lift[k]
    slopes = np.diff(lift) / np.diff(knots)
    slope = np.concatenate([slopes[:1], np.diff(slopes), [0.0]])
    return StackLiftTable(knots, slope, lift)


def cracking_pressure(stack: ShimStack, *, n_cells: int = DEFAULT_CELLS, shear: bool = False) -> float:
    """Valve pressure [Pa] at which a preloaded face shim leaves its seat (0 without preload).

    The seat force of the contact solution falls linearly with the pressure until it is zero;
    its zero is found by Brent's method (scipy ``brentq``).
    """
    if not (stack.preload_height > 0.0 or stack.preload_force):
        return 0.0
    model = _model(stack, n_cells, shear, _face_profile(stack, None))
    seat = model.kind == 1
    g0 = np.where(seat, -_preload_height(stack, model), model.g0)

    last = [None]

    def seat_force(p):  # the seat force while seated, minus the seat gap once lifted: decreasing
        q = g0 + p * model.e
        F = last[0] = _solve_lcp(model.M, q, guess=last[0])
        f = float(F[seat].sum())
        return f if f > 0.0 else -float((q + model.M @ F)[seat].sum())

    if seat_force(1e9) > 0.0:
        return np.inf
    return float(scipy.optimize.brentq(seat_force, 0.0, 1e9, xtol=1e-6, rtol=1e-12))

"""The two-chamber dynamic model: annulus and bore chambers with their check valves (design note,
"Two chambers and their check valves"), compiled and vectorised over designs.

State: the gauge pressures ``P_e`` of the extension (annulus) chamber, volume
``V_ext = A_ann (l/2 - x)``, and ``P_c`` of the compression (bore) chamber,
``V_cmp = A_bore (l/2 + x)``. Continuity per chamber, eqs. (3)-(4), (8) with (5)-(7) per chamber::

    V_ext kappa_e dP_e/dt =  A_ann v  - q_d0 - q_rod + q_check - q_seal - q_leak,e - q_relief,e
    V_cmp kappa_c dP_c/dt = -A_bore v + q_rod - q_check + q_foot + q_seal - q_valve - q_leak,c - q_relief,c

Paths (each flow positive in the direction named):

- ``q_d0``: constant orifice d0, annulus -> reservoir (eqs. 12, 14);
- ``q_rod``: the rod path (inlets in series with the outlets, eqs. 12-13), annulus -> bore chamber,
  both ways, with the oil density of the annulus; its coefficient is the extension network's
  ``Cd1 A_eff(x)`` minus the d0 term, so that with the bore chamber at the reservoir's pressure the
  extension flow is exactly the single-pressure one (for the literal network as well);
- ``q_check``: piston check valve, bore chamber -> annulus above its cracking pressure;
- ``q_foot``: foot (refill) valve, reservoir -> bore chamber when ``P_c`` is below minus its cracking pressure;
- ``q_valve``: shim-stack valve, bore chamber -> reservoir, eqs. (17)-(18);
- leaks, eq. (10) split by path (:func:`workbench.damper.leakage.leak_path_conductances`): piston
  seal annulus -> bore chamber, rod guide and port annulus -> reservoir, port bore chamber -> reservoir;
- ``q_relief``: optional relief valve from each chamber to the reservoir (off: setting = inf).

Valves open linearly in the pressure above cracking (``q = g (dP - p_crack)``), smoothed C1 over
``p_transition``; the sharp-edged orifice law ``Cd A sqrt(2 dP / rho)`` is smoothed below
``|dP| ~ p_transition`` as ``Cd A sqrt(2/rho) dP / (dP^2 + p_t^2)^(1/4)`` (laminar transition;
relative change < 3e-5 above 100 p_t). Smooth laws keep the implicit step's Newton iteration
quadratic.

Force on the rod, tension positive: ``F = A_ann P_e - A_bore P_c + f_c tanh(v / v_eps)``, which is
eq. (1) with ``P_c = 0`` and eq. (2) with ``P_e = P_c``.

Cavitation floor: neither absolute pressure falls below ``vapour_pressure``. A chamber whose
continuity would pull it lower is held at the floor (a complementarity condition of the implicit
step); the missing volume is taken as released gas and vapour that recondenses at once when
inflow returns (the void volume is not tracked, so oil volume is not conserved while a chamber sits
on the floor: the samples are counted per design). At the floor that chamber pushes on the piston
with ``p_vap - P0`` gauge, i.e. it pulls with at most ``A (P0 - p_vap)``: about 100 N on the bore
side of the reference design, so the force there is bounded, never a numerical artefact.

Time stepping: variable-step BDF2 (backward Euler on the first step) on ``V dS/dt`` with
``S = int kappa dP`` per chamber (:func:`workbench.damper.oil.storage_integral`), as the
single-pressure kernel. Each step solves the 2x2 system by Newton with a backtracking line search
on the residual and the floor as an active set; ``dr/dP`` is an M-matrix (each chamber's residual
increases with its own pressure and decreases with the other's), so the root is unique.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from workbench.damper.model import IDX

_NEWTON_MAX_ITER = 60
_LINE_SEARCH = 12
_TOL = 1e-10  # relative step tolerance on (P_e, P_c), scaled by |P_e| + |P_c| + P0

_A_ANN, _A_BORE, _TRAVEL = IDX["A_ann"], IDX["A_bore"], IDX["travel"]
_K0, _VC, _LG, _WMAX = IDX["K0"], IDX["valve_coef"], IDX["lift_gain"], IDX["max_lift"]
_P0, _EPS0, _BE0, _AP = IDX["P0"], IDX["eps0"], IDX["beta_e0"], IDX["alpha_p"]
_RHO_T, _MU_T = IDX["rho_T"], IDX["mu_T"]
_LS, _LA, _LB = IDX["leak_seal"], IDX["leak_annulus"], IDX["leak_bore"]
_CC, _CG, _FC, _FG = IDX["check_crack"], IDX["check_gain"], IDX["foot_crack"], IDX["foot_gain"]
_RP, _RG, _FLOOR, _PT, _FRIC = (IDX["relief_pressure"], IDX["relief_gain"], IDX["p_floor"], IDX["p_transition"],
                                IDX["f_c"])

FLOW_NAMES = ("d0", "rod", "check", "foot", "valve", "leak_seal", "leak_annulus", "leak_bore",
              "relief_annulus", "relief_bore")


@numba.njit(cache=True, inline="always")
def _oil(pa, c):
    """Oil state at absolute pressure ``pa``: sqrt(2/rho), 1/mu, kappa, d ln(mu)/dP, S (eqs. 5-8).

    The same laws as :mod:`workbench.damper.oil`, fused so that beta (eq. 7) is computed once and
    the temperature factors come from the constant table.
    """
    P0 = c[_P0]
    cc = c[_EPS0] * P0
    air = cc / pa
    beta = (1.0 + c[_EPS0] * c[_BE0] * P0 / (pa * pa)) / (1.0 + air) / c[_BE0]        # eq. (7)
    rho = c[_RHO_T] / (1.0 + air) * math.exp(beta * (pa - P0))                          # eq. (6)
    inv_mu = 1.0 / (c[_MU_T] * (1.0 + 1.5 * air) * math.exp(c[_AP] * (pa - P0)))        # eq. (5)
    kappa = beta + cc / (pa * (pa + cc))                                                  # eq. (8)
    dlnmu = c[_AP] - 1.5 * cc / (pa * (pa + 1.5 * cc))
    S = (pa - P0) / c[_BE0] + 2.0 * math.log(pa / P0) - (2.0 + cc / c[_BE0]) * math.log((pa + cc) / P0)
    return math.sqrt(2.0 / rho), inv_mu, kappa, dlnmu, S


@numba.njit(cache=True, inline="always")
def _orifice(dp, pt):
    """Smoothed orifice shape ``dp / (dp^2 + pt^2)^(1/4)`` and its slope (times sqrt(2/rho) = flow/(Cd A))."""
    a = dp * dp + pt * pt
    r4 = math.sqrt(math.sqrt(a))
    return dp / r4, (0.5 * dp * dp + pt * pt) / (a * r4)


@numba.njit(cache=True, inline="always")
def _hinge(z, w):
    """C1 ramp ``max(z, 0)`` smoothed over ``0 < z < w``; value and slope."""
    if z <= 0.0:
        return 0.0, 0.0
    if z < w:
        return 0.5 * z * z / w, z / w
    return z - 0.5 * w, 1.0


@numba.njit(cache=True, inline="always")
def _system(pe, pc, c, k_rod, v, ve, vc, a0, he, hc, dt):
    """Step residuals (r_e, r_c) [m^3] and their Jacobian with respect to (P_e, P_c) [m^3/Pa].

    ``r = V (a0 S(P) - hist) - dt (net inflow)``; with ``dt = 1, V = 0`` it is the flow balance.
    """
    pt = c[_PT]
    s2e, ime, ke, dme, se = _oil(pe + c[_P0], c)
    s2c, imc, kc, dmc, sc = _oil(pc + c[_P0], c)
    # d sqrt(2/rho)/dP = -kappa/2 sqrt(2/rho) (d ln rho/dP ~ kappa, as in the single-pressure kernel)
    # d0, annulus -> reservoir
    f, df = _orifice(pe, pt)
    q0 = c[_K0] * s2e * f
    d0_e = c[_K0] * s2e * (df - 0.5 * ke * f)
    # rod path, annulus -> bore chamber
    f, df = _orifice(pe - pc, pt)
    qr = k_rod * s2e * f
    dr_e = k_rod * s2e * (df - 0.5 * ke * f)
    dr_c = -k_rod * s2e * df
    # piston check valve, bore chamber -> annulus
    h, dh = _hinge(pc - pe - c[_CC], pt)
    qk = c[_CG] * h
    dk = c[_CG] * dh                                 # d/dP_c; d/dP_e = -dk
    # foot valve, reservoir -> bore chamber
    h, dh = _hinge(-pc - c[_FC], pt)
    qf = c[_FG] * h
    df_c = -c[_FG] * dh
    # shim-stack valve, bore chamber -> reservoir, eqs. (17)-(18)
    pos = pc if pc > 0.0 else 0.0
    lift = c[_LG] * pos
    dlift = c[_LG] if pc > 0.0 else 0.0
    if lift > c[_WMAX]:
        lift = c[_WMAX]
        dlift = 0.0
    f, df = _orifice(pc, pt)
    qv = c[_VC] * lift * s2c * f
    dv_c = c[_VC] * (dlift * s2c * f + lift * s2c * (df - 0.5 * kc * f))
    # leaks, eq. (10): piston seal (annulus -> bore chamber, annulus viscosity), annulus and bore ports
    qs = c[_LS] * (pe - pc) * ime
    ds_e = c[_LS] * ime * (1.0 - (pe - pc) * dme)
    ds_c = -c[_LS] * ime
    qa = c[_LA] * pe * ime
    da_e = c[_LA] * ime * (1.0 - pe * dme)
    qb = c[_LB] * pc * imc
    db_c = c[_LB] * imc * (1.0 - pc * dmc)
    # relief valves to the reservoir (setting inf: closed)
    h, dh = _hinge(pe - c[_RP], pt)
    qre = c[_RG] * h
    dre = c[_RG] * dh
    h, dh = _hinge(pc - c[_RP], pt)
    qrc = c[_RG] * h
    drc = c[_RG] * dh
    net_e = c[_A_ANN] * v - q0 - qr + qk - qs - qa - qre
    net_c = -c[_A_BORE] * v + qr - qk + qf + qs - qv - qb - qrc
    re = ve * (a0 * se - he) - dt * net_e
    rc = vc * (a0 * sc - hc) - dt * net_c
    jee = ve * a0 * ke + dt * (d0_e + dr_e + dk + ds_e + da_e + dre)
    jec = dt * (dr_c - dk + ds_c)
    jce = dt * (-dr_e - dk - ds_e)
    jcc = vc * a0 * kc + dt * (-dr_c + dk - df_c - ds_c + dv_c + db_c + drc)
    return re, rc, jee, jec, jce, jcc, se, sc


@numba.njit(cache=True, inline="always")
def _merit(pe, pc, re, rc, floor):
    """Squared residual, where a chamber on the floor with r >= 0 satisfies its condition."""
    if pe <= floor and re > 0.0:
        re = 0.0
    if pc <= floor and rc > 0.0:
        rc = 0.0
    return re * re + rc * rc


@numba.njit(cache=True)
def _solve_step(pe, pc, c, k_rod, v, ve, vc, a0, he, hc, dt):
    """Newton with line search for (P_e, P_c) >= floor; returns (P_e, P_c, S_e, S_c, iterations, converged)."""
    floor = c[_FLOOR]
    pe = max(pe, floor)
    pc = max(pc, floor)
    re, rc, jee, jec, jce, jcc, se, sc = _system(pe, pc, c, k_rod, v, ve, vc, a0, he, hc, dt)
    m0 = _merit(pe, pc, re, rc, floor)
    scale = _TOL * c[_P0]
    for it in range(1, _NEWTON_MAX_ITER + 1):
        fe = pe <= floor and re >= 0.0   # held at the cavitation floor
        fc = pc <= floor and rc >= 0.0
        if fe and fc:
            return pe, pc, se, sc, it, True
        if fe:
            de = 0.0
            dc = -rc / jcc
        elif fc:
            de = -re / jee
            dc = 0.0
        else:
            det = jee * jcc - jec * jce
            de = (-re * jcc + rc * jec) / det
            dc = (-rc * jee + re * jce) / det
        tol = _TOL * (abs(pe) + abs(pc)) + scale
        if abs(de) + abs(dc) <= tol:  # converged: the full Newton step is below the tolerance
            return pe, pc, se, sc, it, True
        lam = 1.0
        for _ in range(_LINE_SEARCH):
            ne = max(pe + lam * de, floor)
            nc = max(pc + lam * dc, floor)
            re2, rc2, jee2, jec2, jce2, jcc2, se2, sc2 = _system(ne, nc, c, k_rod, v, ve, vc, a0, he, hc, dt)
            m2 = _merit(ne, nc, re2, rc2, floor)
            if m2 < m0 or m2 == 0.0:
                break
            lam *= 0.5
        pe, pc, re, rc, jee, jec, jce, jcc, se, sc, m0 = ne, nc, re2, rc2, jee2, jec2, jce2, jcc2, se2, sc2, m2
    return pe, pc, se, sc, _NEWTON_MAX_ITER, False


@numba.njit(cache=True, parallel=True)
def _history(t, x, v, friction_sign, k_ext, consts, pe_initial, pc_initial):
    """Integrate (P_e, P_c) over the samples of every design and the force on the rod.

    Shapes: t, x, v, friction_sign (m,); k_ext (n, m) the extension network's ``Cd1 A_eff(x)``.
    """
    n, m = k_ext.shape
    Pe = np.empty((n, m))
    Pc = np.empty((n, m))
    F = np.empty((n, m))
    it_max = np.zeros(n, dtype=np.int64)
    it_sum = np.zeros(n, dtype=np.int64)
    on_floor = np.zeros(n, dtype=np.int64)
    ok = np.ones(n, dtype=np.bool_)
    for i in numba.prange(n):
        c = consts[i]
        pe = max(pe_initial[i], c[_FLOOR])
        pc = max(pc_initial[i], c[_FLOOR])
        Pe[i, 0] = pe
        Pc[i, 0] = pc
        F[i, 0] = c[_A_ANN] * pe - c[_A_BORE] * pc + c[_FRIC] * friction_sign[0]
        _, _, _, _, se1 = _oil(pe + c[_P0], c)
        _, _, _, _, sc1 = _oil(pc + c[_P0], c)
        se2 = se1
        sc2 = sc1
        pe_old = pe
        pc_old = pc
        half = 0.5 * c[_TRAVEL]
        for j in range(1, m):
            dt = t[j] - t[j - 1]
            if j >= 2:  # variable-step BDF2: a0 S_n - (1+w) S_{n-1} + w^2/(1+w) S_{n-2}
                w = dt / (t[j - 1] - t[j - 2])
                a0 = (1.0 + 2.0 * w) / (1.0 + w)
                b2 = w * w / (1.0 + w)
                he = (1.0 + w) * se1 - b2 * se2
                hc = (1.0 + w) * sc1 - b2 * sc2
                ge = pe + w * (pe - pe_old)  # linear extrapolation of the last two steps
                gc = pc + w * (pc - pc_old)
            else:
                a0 = 1.0
                he = se1
                hc = sc1
                ge = pe
                gc = pc
            ve = c[_A_ANN] * (half - x[j])
            vc = c[_A_BORE] * (half + x[j])
            k_rod = k_ext[i, j] - c[_K0]
            if k_rod < 0.0:
                k_rod = 0.0
            pe_old = pe
            pc_old = pc
            pe, pc, se, sc, it, conv = _solve_step(ge, gc, c, k_rod, v[j], ve, vc, a0, he, hc, dt)
            Pe[i, j] = pe
            Pc[i, j] = pc
            F[i, j] = c[_A_ANN] * pe - c[_A_BORE] * pc + c[_FRIC] * friction_sign[j]
            it_sum[i] += it
            if it > it_max[i]:
                it_max[i] = it
            if pe <= c[_FLOOR] or pc <= c[_FLOOR]:
                on_floor[i] += 1
            if not conv:
                ok[i] = False
            se2 = se1
            sc2 = sc1
            se1 = se
            sc1 = sc
    return Pe, Pc, F, it_max, it_sum, on_floor, ok


def pressure_history(t, x, v, friction_sign, k_ext, consts, pe_initial=None, pc_initial=None):
    """Two-chamber histories of a batch.

    Parameters
    ----------
    t, x, v : arrays (samples,) [s, m, m/s], shared by every design
    friction_sign : array (samples,) [-], the regularised sign of v that multiplies f_c
    k_ext : array (designs, samples) [m^2], ``Cd1 A_eff(x)`` of the extension network, eqs. (12)-(13)
    consts : array (designs, len(model.CONSTANTS)), :func:`workbench.damper.model.design_constants`
    pe_initial, pc_initial : arrays (designs,) [Pa gauge], default 0

    Returns
    -------
    P_e, P_c, F : arrays (designs, samples) [Pa gauge, Pa gauge, N]
    iterations_max, iterations_total, floor_samples : int arrays (designs,)
    converged : bool array (designs,)
    """
    n = k_ext.shape[0]
    f = lambda a: np.ascontiguousarray(a, dtype=float)  # noqa: E731
    pe0 = np.zeros(n) if pe_initial is None else f(pe_initial)
    pc0 = np.zeros(n) if pc_initial is None else f(pc_initial)
    return _history(f(t), f(x), f(v), f(friction_sign), f(k_ext), f(consts), pe0, pc0)


@numba.njit(cache=True, parallel=True)
def _flows(v, k_ext, consts, Pe, Pc):
    n, m = Pe.shape
    out = np.empty((len(FLOW_NAMES), n, m))
    for i in numba.prange(n):
        c = consts[i]
        for j in range(m):
            pe = Pe[i, j]
            pc = Pc[i, j]
            pt = c[_PT]
            s2e, ime, _, _, _ = _oil(pe + c[_P0], c)
            s2c, imc, _, _, _ = _oil(pc + c[_P0], c)
            k_rod = max(k_ext[i, j] - c[_K0], 0.0)
            out[0, i, j] = c[_K0] * s2e * _orifice(pe, pt)[0]
            out[1, i, j] = k_rod * s2e * _orifice(pe - pc, pt)[0]
            out[2, i, j] = c[_CG] * _hinge(pc - pe - c[_CC], pt)[0]
            out[3, i, j] = c[_FG] * _hinge(-pc - c[_FC], pt)[0]
            lift = min(c[_LG] * max(pc, 0.0), c[_WMAX])
            out[4, i, j] = c[_VC] * lift * s2c * _orifice(pc, pt)[0]
            out[5, i, j] = c[_LS] * (pe - pc) * ime
            out[6, i, j] = c[_LA] * pe * ime
            out[7, i, j] = c[_LB] * pc * imc
            out[8, i, j] = c[_RG] * _hinge(pe - c[_RP], pt)[0]
            out[9, i, j] = c[_RG] * _hinge(pc - c[_RP], pt)[0]
    return out


def path_flows(v, k_ext, consts, Pe, Pc) -> dict[str, np.ndarray]:
    """Flow through every path [m^3/s], (designs, samples) each, at the chamber pressures (same laws
    as the kernel). Keys :data:`FLOW_NAMES`, each positive in the direction the module docstring names."""
    f = lambda a: np.ascontiguousarray(a, dtype=float)  # noqa: E731
    out = _flows(f(v), f(k_ext), f(consts), f(Pe), f(Pc))
    return {k: out[i] for i, k in enumerate(FLOW_NAMES)}

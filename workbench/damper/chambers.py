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
``|dP| ~ p_transition`` as ``Cd A sqrt(2/rho) dP (|dP| + 1.5 p_t) / (|dP| + p_t)^1.5`` (laminar
transition; relative change 0.375 (p_t/dP)^2, < 4e-5 above 100 p_t). Smooth laws keep the
implicit step's Newton iteration quadratic.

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

from workbench.damper import orifices, valve
from workbench.damper.model import IDX, LIFT_P, LIFT_S

_NEWTON_MAX_ITER = 60
_LINE_SEARCH = 12
_GS_SWEEPS = 400  # Gauss-Seidel sweeps of the fallback
_STALL = 1e-9  # a Newton step this small that no longer lowers the residual: rounding, converged
_TOL = 1e-12  # relative step tolerance on (P_e, P_c), scaled by |P_e| + |P_c| + P0; 1e-10 left
# ~1e-7 relative noise in the results, too much for the finite-difference Jacobians of identification

_A_ANN, _A_BORE, _TRAVEL = IDX["A_ann"], IDX["A_bore"], IDX["travel"]
_K0, _VC, _LG, _WMAX = IDX["K0"], IDX["valve_coef"], IDX["lift_gain"], IDX["max_lift"]
_P0, _EPS0, _BE0, _AP = IDX["P0"], IDX["eps0"], IDX["beta_e0"], IDX["alpha_p"]
_TWO_RHO_T, _IMU_T, _IBE0, _IP0 = IDX["two_over_rho_T"], IDX["inv_mu_T"], IDX["inv_beta_e0"], IDX["inv_P0"]
_LS, _LA, _LB = IDX["leak_seal"], IDX["leak_annulus"], IDX["leak_bore"]
_CC, _CG, _FC, _FG = IDX["check_crack"], IDX["check_gain"], IDX["foot_crack"], IDX["foot_gain"]
_RP, _RG, _FLOOR, _PT, _FRIC = (IDX["relief_pressure"], IDX["relief_gain"], IDX["p_floor"], IDX["p_transition"],
                                IDX["f_c"])

FLOW_NAMES = ("d0", "rod", "check", "foot", "valve", "leak_seal", "leak_annulus", "leak_bore",
              "relief_annulus", "relief_bore")


@numba.njit(cache=True, inline="always", error_model="numpy")
def _orifice(dp, pt):
    """Smoothed orifice shape ``g = dp (|dp| + 1.5 pt) / (|dp| + pt)^1.5`` and its slope.

    ``g -> sign(dp) sqrt(|dp|) (1 - 0.375 (pt/dp)^2)`` for ``|dp| >> pt`` (the 1.5 cancels the
    first-order term), linear through 0 with slope ``1.5 / sqrt(pt)``: flow = Cd A sqrt(2/rho) g.
    One sqrt and one division.
    """
    ad = abs(dp)
    a = ad + pt
    sq = math.sqrt(a)
    inv = 1.0 / (a * sq)
    return dp * (ad + 1.5 * pt) * inv, (0.5 * ad * ad + 1.25 * ad * pt + 1.5 * pt * pt) * inv * inv * sq


@numba.njit(cache=True, inline="always", error_model="numpy")
def _hinge(z, w):
    """C1 ramp ``max(z, 0)`` smoothed over ``0 < z < w``; value and slope."""
    if z <= 0.0:
        return 0.0, 0.0
    if z < w:
        return 0.5 * z * z / w, z / w
    return z - 0.5 * w, 1.0


def _laws(exp, log, log1p, inline="always"):
    """(oil, storage, system) with exp, log, log1p: the math library's for the scalar kernel (the reference,
    its laws called: inlined at six call sites they took most of its compile time), vmath's for the vector
    one (:mod:`workbench.damper.lanes`: its lane loops vectorise only with the laws inlined)."""
    @numba.njit(inline=inline, error_model="numpy")
    def oil(pa, c):
        """Oil state at absolute pressure ``pa``: sqrt(2/rho), 1/mu, kappa, d ln(mu)/dP, S (eqs. 5-8).

        The same laws as :mod:`workbench.damper.oil`, fused: beta (eq. 7) once, the temperature
        factors and reciprocals from the constant table, three divisions, two exp, two log, one sqrt.
        With ``air = eps0 P0 / P``: ``P + eps0 P0 = P (1 + air)``, which gives the partial fractions of
        kappa and d ln(mu)/dP without dividing again.
        """
        P0 = c[_P0]
        cc = c[_EPS0] * P0
        ipa = 1.0 / pa
        air = cc * ipa
        i1a = 1.0 / (1.0 + air)
        i15 = 1.0 / (1.0 + 1.5 * air)
        ibe = c[_IBE0]
        dp = pa - P0
        beta = (1.0 + cc * c[_BE0] * ipa * ipa) * i1a * ibe                        # eq. (7)
        s2r = math.sqrt(c[_TWO_RHO_T] * (1.0 + air) * exp(-beta * dp))       # sqrt(2/rho), eq. (6)
        inv_mu = c[_IMU_T] * i15 * exp(-c[_AP] * dp)                          # 1/mu, eq. (5)
        kappa = beta + air * ipa * i1a                                              # eq. (8)
        dlnmu = c[_AP] - 1.5 * air * ipa * i15
        # S of oil.storage_integral rearranged: 2 ln(P/P0) - 2 ln((P + c)/P0) = -2 ln(1 + air) does not
        # cancel (with little air the two logs of the printed form are equal to the last digits)
        S = dp * ibe - 2.0 * log1p(air) - cc * ibe * log((pa + cc) * c[_IP0])
        return s2r, inv_mu, kappa, dlnmu, S

    @numba.njit(inline=inline, error_model="numpy")
    def storage(pa, c):
        """S(P) alone (eq. 8 integrated, :func:`workbench.damper.oil.storage_integral`): two logs, no exp."""
        cc = c[_EPS0] * c[_P0]
        ibe = c[_IBE0]
        return (pa - c[_P0]) * ibe - 2.0 * log1p(cc / pa) - cc * ibe * log((pa + cc) * c[_IP0])

    @numba.njit(inline=inline, error_model="numpy")
    def system(pe, pc, c, k_rod, v, ve, vc, a0, he, hc, dt):
        """Step residuals (r_e, r_c) [m^3] and their Jacobian with respect to (P_e, P_c) [m^3/Pa].

        ``r = V (a0 S(P) - hist) - dt (net inflow)``; with ``dt = 1, V = 0`` it is the flow balance.
        """
        pt = c[_PT]
        s2e, ime, ke, dme, se = oil(pe + c[_P0], c)
        s2c, imc, kc, dmc, sc = oil(pc + c[_P0], c)
        # d sqrt(2/rho)/dP = -kappa/2 sqrt(2/rho) (d ln rho/dP ~ kappa, as in the single-pressure kernel)
        # d0, annulus -> reservoir
        f, df = _orifice(pe, pt)
        q0 = c[_K0] * s2e * f
        d0_e = c[_K0] * s2e * (df - 0.5 * ke * f)
        # rod path, annulus -> bore chamber (closed once the guide seat covers the last inlet)
        qr = 0.0
        dr_e = 0.0
        dr_c = 0.0
        if k_rod > 0.0:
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
        lift, dlift = valve.table_lift(pos, c, LIFT_P, LIFT_S)  # eq. (17) or the stack's table
        if lift > c[_WMAX]:
            lift = c[_WMAX]
            dlift = 0.0
        qv = 0.0
        dv_c = 0.0
        if lift > 0.0:  # shut at P_c <= 0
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
        return re, rc, jee, jec, jce, jcc, se, sc, ke, kc
    return oil, storage, system


_oil, _storage, _system = _laws(math.exp, math.log, math.log1p, inline="never")


@numba.njit(cache=True, inline="always", error_model="numpy")
def _merit(pe, pc, re, rc, floor):
    """Squared residual, where a chamber on the floor with r >= 0 satisfies its condition."""
    if pe <= floor and re > 0.0:
        re = 0.0
    if pc <= floor and rc > 0.0:
        rc = 0.0
    return re * re + rc * rc


@numba.njit(cache=True, inline="always", error_model="numpy")
def _crosses(z, dz, lo, hi):
    """Whether the step z -> z + dz touches the interval [lo, hi] where a law bends."""
    a = z if dz >= 0.0 else z + dz
    b = z + dz if dz >= 0.0 else z
    return b >= lo and a <= hi


@numba.njit(cache=True, inline="always", error_model="numpy")
def _step_error(pe, pc, de, dc, c):
    """Estimated error [Pa] left after the Newton step (de, dc): ``sum dz^2 / (2 d)`` over the
    laws' arguments z (an orifice's drop, an absolute pressure) whose curvature is ~ 1/(2 d), d the
    distance to where the law bends (at least p_transition); inf if the step crosses a valve's
    opening band or a lift stop (there the error is first order: evaluate again)."""
    pt = c[_PT]
    for z, dz, lo, hi in ((pc - pe - c[_CC], dc - de, 0.0, pt), (-pc - c[_FC], -dc, 0.0, pt),
                          (pe - c[_RP], de, 0.0, pt), (pc - c[_RP], dc, 0.0, pt)):
        if _crosses(z, dz, lo, hi):
            return math.inf
    if valve.lift_bend_crossed(pc, dc, c, LIFT_P, LIFT_S, c[_WMAX]):
        return math.inf  # across the lift stop or a knot of the stack's lift table (none for eq. 17)
    err = 0.0
    for z, dz in ((pe, de), (pe - pc, de - dc), (pc, dc)):
        az = abs(z)
        if az < abs(dz) and az > pt:
            return math.inf  # crosses an orifice's zero drop
        err += dz * dz / (2.0 * max(az, pt))
    # the air term of the oil laws and the first-order S of the accepted point: ~ dP^2 / P_abs each
    return err + de * de / (pe + c[_P0]) + dc * dc / (pc + c[_P0])


@numba.njit(cache=True, error_model="numpy")
def _solve_1d(which, pe, pc, c, k_rod, v, ve, vc, a0, he, hc, dt):
    """One chamber's pressure (which: 0 annulus, 1 bore) with the other held: its residual is
    increasing in its own pressure, so a bracketed Newton (bisection where Newton leaves the
    bracket) always converges; the floor where the root lies below it. Returns (P, evaluations)."""
    floor = c[_FLOOR]
    lo = floor
    hi = math.inf
    p = max(pe if which == 0 else pc, floor)
    for it in range(1, 201):
        if which == 0:
            r, _, d, _, _, _, _, _, _, _ = _system(p, pc, c, k_rod, v, ve, vc, a0, he, hc, dt)
        else:
            _, r, _, _, _, d, _, _, _, _ = _system(pe, p, c, k_rod, v, ve, vc, a0, he, hc, dt)
        if r >= 0.0:
            if p <= floor:
                return floor, it
            hi = p
        else:
            lo = p
        p_new = p - r / d if d > 0.0 else math.nan
        if not (lo < p_new < hi):
            p_new = 0.5 * (lo + hi) if hi < math.inf else p + max(abs(p), c[_P0])
        if abs(p_new - p) <= _TOL * (abs(p_new) + c[_P0]):
            return p_new, it
        p = p_new
    return p, 200


@numba.njit(cache=True, error_model="numpy")
def _gauss_seidel(pe, pc, c, k_rod, v, ve, vc, a0, he, hc, dt):
    """Fallback when Newton fails: nonlinear Gauss-Seidel over the two chambers, each a bracketed
    1-D solve. For the M-function of the step (each residual increasing in its own pressure,
    decreasing in the other's, diagonally dominant) the sweeps converge; slowly only when the
    chambers are tightly coupled, where Newton does not fail. Returns as :func:`_solve_step`."""
    floor = c[_FLOOR]
    pe = max(pe, floor)
    pc = max(pc, floor)
    evals = 0
    for _ in range(_GS_SWEEPS):
        ne, k1 = _solve_1d(0, pe, pc, c, k_rod, v, ve, vc, a0, he, hc, dt)
        nc, k2 = _solve_1d(1, ne, pc, c, k_rod, v, ve, vc, a0, he, hc, dt)
        evals += k1 + k2
        done = abs(ne - pe) + abs(nc - pc) <= 10.0 * _TOL * (abs(ne) + abs(nc) + c[_P0])
        pe = ne
        pc = nc
        if done:
            return pe, pc, _storage(pe + c[_P0], c), _storage(pc + c[_P0], c), evals, True
    return pe, pc, _storage(pe + c[_P0], c), _storage(pc + c[_P0], c), evals, False


@numba.njit(cache=True, error_model="numpy")
def _solve_step(pe, pc, c, k_rod, v, ve, vc, a0, he, hc, dt):
    """The step's (P_e, P_c) >= floor: Newton, and Gauss-Seidel where Newton does not converge."""
    ne, nc, se, sc, evals, ok = _newton(pe, pc, c, k_rod, v, ve, vc, a0, he, hc, dt)
    if ok:
        return ne, nc, se, sc, evals, ok
    ne, nc, se, sc, more, ok = _gauss_seidel(pe, pc, c, k_rod, v, ve, vc, a0, he, hc, dt)
    return ne, nc, se, sc, evals + more, ok


@numba.njit(cache=True, error_model="numpy")
def _newton(pe, pc, c, k_rod, v, ve, vc, a0, he, hc, dt):
    """Newton with line search for (P_e, P_c) >= floor.

    Returns (P_e, P_c, S_e, S_c, residual evaluations, converged). Converged when the Newton step
    is below ``_TOL`` (relative, scaled by |P_e| + |P_c| + P0); a smaller step whose estimated
    second-order error (:func:`_step_error`) is below the tolerance is taken without evaluating
    the system again (S there to first order).
    """
    floor = c[_FLOOR]
    pe = max(pe, floor)
    pc = max(pc, floor)
    re, rc, jee, jec, jce, jcc, se, sc, ke, kc = _system(pe, pc, c, k_rod, v, ve, vc, a0, he, hc, dt)
    m0 = _merit(pe, pc, re, rc, floor)
    evals = 1
    for _ in range(_NEWTON_MAX_ITER):
        fe = pe <= floor and re >= 0.0   # held at the cavitation floor
        fc = pc <= floor and rc >= 0.0
        if fe and fc:
            return pe, pc, se, sc, evals, True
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
        size = abs(pe) + abs(pc) + c[_P0]
        step = abs(de) + abs(dc)
        if step <= _TOL * size:  # converged: the full Newton step is below the tolerance
            return pe, pc, se, sc, evals, True
        # the last, quadratically small step: take it without evaluating again when the error it
        # leaves (second order, estimated from the laws' curvature) is below the tolerance
        ne = pe + de
        nc = pc + dc
        if ne > floor and nc > floor and _step_error(pe, pc, de, dc, c) <= _TOL * size:
            # S at the new point to first order (dS/dP = kappa): its error kappa' dP^2 / 2 is a pressure
            # error ~ dP^2 / P_abs, which the estimate counts (twice the orifice weight)
            return ne, nc, se + ke * de, sc + kc * dc, evals, True
        lam = 1.0
        for _ in range(_LINE_SEARCH):
            ne = max(pe + lam * de, floor)
            nc = max(pc + lam * dc, floor)
            re2, rc2, jee2, jec2, jce2, jcc2, se2, sc2, ke2, kc2 = _system(ne, nc, c, k_rod, v, ve, vc, a0, he, hc,
                                                                           dt)
            evals += 1
            m2 = _merit(ne, nc, re2, rc2, floor)
            if m2 < m0 or m2 == 0.0:
                break
            lam *= 0.5
        else:
            # no decrease along the Newton direction: the residual is at its rounding floor
            if step <= _STALL * size:
                return pe, pc, se, sc, evals, True
        pe, pc, re, rc, jee, jec, jce, jcc, se, sc, m0 = ne, nc, re2, rc2, jee2, jec2, jce2, jcc2, se2, sc2, m2
        ke = ke2
        kc = kc2
    return pe, pc, se, sc, evals, False


@numba.njit(cache=True, error_model="numpy")
def _step_coefficients(t):
    """Per-sample BDF2 weights (a0, (1+w), w^2/(1+w)) and the predictor's extrapolation weights of
    the last four pressures (cubic; sample 1: backward Euler and the last value, 2: linear, 3: quadratic),
    shared by every design."""
    m = t.shape[0]
    co = np.zeros((m, 7))
    for j in range(1, m):
        dt = t[j] - t[j - 1]
        if j == 1:
            co[j, 0] = 1.0
            co[j, 1] = 1.0
            co[j, 3] = 1.0
            continue
        w = dt / (t[j - 1] - t[j - 2])
        co[j, 0] = (1.0 + 2.0 * w) / (1.0 + w)
        co[j, 1] = 1.0 + w
        co[j, 2] = w * w / (1.0 + w)
        if j == 2:
            co[j, 3] = 1.0 + w
            co[j, 4] = -w
            continue
        # Lagrange extrapolation to t[j] through the last three (j = 3) or four samples
        k = 3 if j == 3 else 4
        for a in range(k):
            w_a = 1.0
            for b in range(k):
                if b != a:
                    w_a *= (t[j] - t[j - 1 - b]) / (t[j - 1 - a] - t[j - 1 - b])
            co[j, 3 + a] = w_a
    return co


@numba.njit(cache=True, inline="always", error_model="numpy")
def _rod_coefficient(x, pos, dia, partial, cd1, outlet_area, d0_area, literal, c):
    """Cd1 A [m^2] of the rod path (annulus -> bore chamber) at displacement x: the extension
    network of eqs. (12)-(13) less the d0 orifice, which is its own path; 0 once covered."""
    a_in = orifices._inlet_area_at(x, pos, dia, partial)
    k_rod = cd1 * orifices.extension_effective_area(a_in, outlet_area, d0_area, literal) - c[_K0]
    return k_rod if k_rod > 0.0 else 0.0


@numba.njit(cache=True, parallel=True, error_model="numpy")
def _history(t, x, v, friction_sign, positions, diameters, outlet_area, d0_area, cd1, partial, literal, consts,
             pe_initial, pc_initial, keep_chambers, j0, P, F, Pe, Pc, it_max, it_sum, on_floor, ok):
    """Integrate (P_e, P_c) over the samples of every design and the force on the rod, in one pass.

    Shapes: t, x, v, friction_sign (m,); positions, diameters (n, holes); outlet_area, d0_area,
    cd1 (n,). The extension network's ``Cd1 A_eff(x)`` (eqs. 12-13) is evaluated per sample here;
    P (max of the chambers) and F are written into (n, m - j0) outputs from sample ``j0`` on,
    P_e and P_c too if ``keep_chambers``.
    """
    n = consts.shape[0]
    m = t.shape[0]
    co = _step_coefficients(t)
    for i in numba.prange(n):
        c = consts[i]
        pe = max(pe_initial[i], c[_FLOOR])
        pc = max(pc_initial[i], c[_FLOOR])
        if j0 == 0:
            P[i, 0] = max(pe, pc)
            F[i, 0] = c[_A_ANN] * pe - c[_A_BORE] * pc + c[_FRIC] * friction_sign[0]
            if keep_chambers:
                Pe[i, 0] = pe
                Pc[i, 0] = pc
        se1 = _storage(pe + c[_P0], c)
        sc1 = _storage(pc + c[_P0], c)
        se2 = se1
        sc2 = sc1
        pe2 = pe
        pc2 = pc
        pe3 = pe
        pc3 = pc
        pe4 = pe
        pc4 = pc
        half = 0.5 * c[_TRAVEL]
        it_top = 0
        it_all = 0
        floors = 0
        conv_all = True
        pos = positions[i]
        dia = diameters[i]
        # outside the holes' span the rod path is a constant of the design: computed once
        lo, hi = orifices._hole_span(pos, dia)
        k_open = _rod_coefficient(lo - 1.0, pos, dia, partial, cd1[i], outlet_area[i], d0_area[i], literal, c)
        k_covered = _rod_coefficient(hi + 1.0, pos, dia, partial, cd1[i], outlet_area[i], d0_area[i], literal, c)
        for j in range(1, m):
            dt = t[j] - t[j - 1]
            a0 = co[j, 0]
            he = co[j, 1] * se1 - co[j, 2] * se2
            hc = co[j, 1] * sc1 - co[j, 2] * sc2
            ge = co[j, 3] * pe + co[j, 4] * pe2 + co[j, 5] * pe3 + co[j, 6] * pe4
            gc = co[j, 3] * pc + co[j, 4] * pc2 + co[j, 5] * pc3 + co[j, 6] * pc4
            ve = c[_A_ANN] * (half - x[j])
            vc = c[_A_BORE] * (half + x[j])
            if x[j] < lo:
                k_rod = k_open
            elif x[j] > hi:
                k_rod = k_covered
            else:
                k_rod = _rod_coefficient(x[j], pos, dia, partial, cd1[i], outlet_area[i], d0_area[i], literal, c)
            pe4 = pe3
            pc4 = pc3
            pe3 = pe2
            pc3 = pc2
            pe2 = pe
            pc2 = pc
            pe, pc, se, sc, it, conv = _solve_step(ge, gc, c, k_rod, v[j], ve, vc, a0, he, hc, dt)
            force = c[_A_ANN] * pe - c[_A_BORE] * pc + c[_FRIC] * friction_sign[j]
            if j >= j0:
                P[i, j - j0] = max(pe, pc)
                F[i, j - j0] = force
                if keep_chambers:
                    Pe[i, j - j0] = pe
                    Pc[i, j - j0] = pc
            it_all += it
            if it > it_top:
                it_top = it
            if pe <= c[_FLOOR] or pc <= c[_FLOOR]:
                floors += 1
            conv_all = conv_all and conv and math.isfinite(force)  # never a silent NaN
            se2 = se1
            sc2 = sc1
            se1 = se
            sc1 = sc
        it_max[i] = it_top
        it_sum[i] = it_all
        on_floor[i] = floors
        ok[i] = conv_all


def pressure_history(t, x, v, friction_sign, designs, consts=None, *, pe_initial=None, pc_initial=None,
                     keep_chambers: bool = True, store_from: int = 0, out=None, kernel: str = "lanes"):
    """Two-chamber histories of a batch, in one compiled pass per design.

    Parameters
    ----------
    t : array_like, shape (samples,)
        Sample times, increasing, shared by every design [s].
    x : array_like, shape (samples,)
        Piston displacement from mid-stroke, positive in extension [m].
    v : array_like, shape (samples,)
        Piston velocity, positive in extension [m/s].
    friction_sign : array_like, shape (samples,)
        The regularised sign of v that multiplies f_c [-].
    designs : DamperDesigns
        Batch of n designs [SI]: holes, network and shielding law.
    consts : array_like, shape (n, len(model.CONSTANTS)), optional
        Per-design constants [SI, per column]; default :func:`workbench.damper.model.design_constants`.
    pe_initial, pc_initial : array_like, shape (n,), optional
        Initial annulus and bore chamber pressures [Pa gauge]; default 0.
    keep_chambers : bool
        Store the P_e and P_c histories (else they come back as None) [-].
    store_from : int
        First sample stored [-]; the histories have m - store_from samples.
    out : dict, optional
        Preallocated C-contiguous outputs ``P`` [Pa gauge], ``F`` [N], ``Pe``, ``Pc`` [Pa gauge],
        each (n, m - store_from), written in place.
    kernel : {"lanes", "scalar"}
        The vector kernel (:mod:`workbench.damper.lanes`) or the scalar one, its reference [-].

    Returns
    -------
    dict
        ``P`` (the higher chamber pressure), ``Pe``, ``Pc`` [Pa gauge] and ``F`` [N, tension positive],
        each (n, m - store_from); ``iterations_max``, ``iterations_total`` (residual evaluations) and
        ``floor_samples`` (samples on the cavitation floor), (n,) ints [-]; ``converged``, (n,) bools.

    Notes
    -----
    Continuity per chamber, eqs. (3)-(4) and (8) with (5)-(7); force from eqs. (1)-(2); the paths as in
    the module docstring (design note, "Two chambers and their check valves").
    """
    from workbench.damper import lanes, model

    n, m = len(designs), np.shape(t)[0]
    f = lambda a: np.require(a, float, ("C", "W"))  # noqa: E731  writable: read-only compiles again
    consts = model.design_constants(designs) if consts is None else f(consts)
    pe0 = np.zeros(n) if pe_initial is None else f(pe_initial)
    pc0 = np.zeros(n) if pc_initial is None else f(pc_initial)
    out = dict(out or {})
    for k in ("P", "F") + (("Pe", "Pc") if keep_chambers else ()):
        if out.get(k) is None:
            out[k] = np.empty((n, m - store_from))
    dummy = np.empty((0, 0))
    res = {"iterations_max": np.empty(n, np.int64), "iterations_total": np.empty(n, np.int64),
           "floor_samples": np.empty(n, np.int64), "converged": np.empty(n, np.bool_)}
    kern = lanes._history if kernel == "lanes" else _history
    kern(f(t), f(x), f(v), f(friction_sign), f(designs.inlet_positions), f(designs.inlet_diameters),
         f(designs.outlet_area), f(orifices.circle_area(designs.params["d0"])), f(designs.params["Cd1"]),
         designs.shielding == "partial", designs.flow_network == "literal", consts, pe0, pc0,
         bool(keep_chambers), int(store_from), out["P"], out["F"], out.get("Pe", dummy) if keep_chambers else dummy,
         out.get("Pc", dummy) if keep_chambers else dummy, res["iterations_max"], res["iterations_total"],
         res["floor_samples"], res["converged"], *((lanes.LANES,) if kernel == "lanes" else ()))
    res.update(P=out["P"], F=out["F"], Pe=out.get("Pe") if keep_chambers else None,
               Pc=out.get("Pc") if keep_chambers else None)
    return res


@numba.njit(cache=True, error_model="numpy")
def _step_one(pe_prev, pc_prev, pe_guess, pc_guess, x, v, friction_sign, k_rod, c, dt):
    """One design's backward-Euler step to (x, v), Newton from the guesses: (P_e, P_c, F, ok)."""
    half = 0.5 * c[_TRAVEL]
    he = _storage(max(pe_prev, c[_FLOOR]) + c[_P0], c)
    hc = _storage(max(pc_prev, c[_FLOOR]) + c[_P0], c)
    a, b, _, _, _, conv = _solve_step(pe_guess, pc_guess, c, k_rod, v, c[_A_ANN] * (half - x), c[_A_BORE] * (half + x),
                                      1.0, he, hc, dt)
    F = c[_A_ANN] * a - c[_A_BORE] * b + c[_FRIC] * friction_sign
    return a, b, F, conv and math.isfinite(F)


@numba.njit(cache=True, error_model="numpy")
def _step_all(pe_prev, pc_prev, x, v, friction_sign, positions, diameters, outlet_area, d0_area, cd1, partial,
              literal, consts, dt, pe, pc, F, ok):
    """One backward-Euler step of every design to its own (x, v) (:func:`_step_one`), into pe, pc, F, ok (n,)."""
    for i in range(consts.shape[0]):
        k_rod = _rod_coefficient(x[i], positions[i], diameters[i], partial, cd1[i], outlet_area[i], d0_area[i],
                                 literal, consts[i])
        pe[i], pc[i], F[i], ok[i] = _step_one(pe_prev[i], pc_prev[i], pe_prev[i], pc_prev[i], x[i], v[i],
                                              friction_sign[i], k_rod, consts[i], dt)


def pressure_step(pe_prev, pc_prev, x, v, friction_sign, designs, consts, dt: float):
    """One implicit (backward Euler) step of both chambers of every design, for a host model that
    supplies each design's displacement and velocity (:class:`workbench.damper.coupled.DamperStepper`).

    Parameters
    ----------
    pe_prev, pc_prev : array_like, shape (n,)
        Annulus and bore chamber pressures at the start of the step [Pa gauge].
    x : array_like, shape (n,)
        Piston displacement of each design at the end of the step, positive in extension [m].
    v : array_like, shape (n,)
        Piston velocity of each design, positive in extension [m/s].
    friction_sign : array_like, shape (n,)
        The regularised sign of v that multiplies f_c [-].
    designs : DamperDesigns
        The batch [SI]: holes, network and shielding law.
    consts : array_like, shape (n, len(model.CONSTANTS))
        Per-design constants [SI, per column] (:func:`workbench.damper.model.design_constants`).
    dt : float
        Step length [s], > 0.

    Returns
    -------
    tuple of numpy.ndarray, shape (n,)
        ``P_e``, ``P_c`` [Pa gauge] at the end of the step, the force [N, tension positive] and the
        per-design convergence flag [-].

    Notes
    -----
    The two-chamber continuity of the module docstring, backward Euler on ``V dS/dt``.
    """
    f = lambda a: np.require(a, float, ("C", "W"))  # noqa: E731  writable: read-only compiles again
    n = len(designs)
    pe, pc, F, ok = np.empty(n), np.empty(n), np.empty(n), np.empty(n, np.bool_)
    _step_all(f(pe_prev), f(pc_prev), f(x), f(v), f(friction_sign), f(designs.inlet_positions),
              f(designs.inlet_diameters), f(designs.outlet_area), f(orifices.circle_area(designs.params["d0"])),
              f(designs.params["Cd1"]), designs.shielding == "partial", designs.flow_network == "literal", f(consts),
              float(dt), pe, pc, F, ok)
    return pe, pc, F, ok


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
            lift = min(valve.table_lift(max(pc, 0.0), c, LIFT_P, LIFT_S)[0], c[_WMAX])
            out[4, i, j] = c[_VC] * lift * s2c * _orifice(pc, pt)[0]
            out[5, i, j] = c[_LS] * (pe - pc) * ime
            out[6, i, j] = c[_LA] * pe * ime
            out[7, i, j] = c[_LB] * pc * imc
            out[8, i, j] = c[_RG] * _hinge(pe - c[_RP], pt)[0]
            out[9, i, j] = c[_RG] * _hinge(pc - c[_RP], pt)[0]
    return out


def path_flows(v, k_ext, consts, Pe, Pc) -> dict[str, np.ndarray]:
    """Flow through every path [m^3/s], (designs, samples) each, at the chamber pressures (same laws
    as the kernel). Keys :data:`FLOW_NAMES`, each positive in the direction the module docstring names.

    Parameters
    ----------
    v : array_like, shape (samples,)
        Piston velocity, positive in extension [m/s].
    k_ext : array_like, shape (designs, samples)
        Extension network coefficient ``Cd1 A_eff(x)`` [m^2]
        (:func:`workbench.damper.model.extension_orifice_coefficient`).
    consts : array_like, shape (designs, len(model.CONSTANTS))
        Per-design constants [SI, per column] (:func:`workbench.damper.model.design_constants`).
    Pe : array_like, shape (designs, samples)
        Annulus (extension) chamber pressure [Pa gauge].
    Pc : array_like, shape (designs, samples)
        Bore (compression) chamber pressure [Pa gauge].

    Returns
    -------
    dict of str to numpy.ndarray, shape (designs, samples)
        Volume flow of each path of :data:`FLOW_NAMES` [m^3/s].

    Notes
    -----
    Orifice laws eqs. (12)-(14), shim valve eqs. (17)-(18), leaks eq. (10) split by path; check,
    foot and relief valves from the design note.
    """
    f = lambda a: np.require(a, float, ("C", "W"))  # noqa: E731  writable: read-only compiles again
    out = _flows(f(v), f(k_ext), f(consts), f(Pe), f(Pc))
    return {k: out[i] for i, k in enumerate(FLOW_NAMES)}

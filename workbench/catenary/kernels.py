"""Compiled pieces of a passage step (numba): the same equations as the Python stepper, fused.

:func:`workbench.catenary.dynamics.simulate_passage` spends its time in a handful of full-length
vector passes per step (the predictor's matrix product, the banded solve, the Newmark update)
and in the small contact/slack solve; each is done here in one compiled pass, with no temporary
arrays. The equations and their order are those of the module docstring of
:mod:`workbench.catenary.dynamics` (Newmark average acceleration [Hughes, ch. 9], penalty
contact, slack droppers by an active set); only the floating-point summation order may differ
(round-off, ~1e-15 relative).

* :func:`predictor` — ``u* = K_eff^-1 (M (a0 u + a2 v + a) + C (a1 u + v))``: the two banded
  products and the banded Cholesky forward/back substitution (``K_eff = U^T U``, LAPACK
  ``dpbtrf`` upper storage) in two sweeps, with the constant offset of
  :class:`~workbench.catenary.solver.Factorisation` that keeps the far field out of the
  subnormal range;
* :func:`contact_solve` — for given lower-frame damper forces: the pantograph predictor, the
  contact force and the slack droppers' corrections (the active set of ``_slack_batch``, one
  variant at a time);
* :func:`finish_step` — the correction ``u = u* + phi F + G tau``, the Newmark updates of the
  catenary and the pantograph, the records;
* :func:`run_passage` — every step of a passage with no damper callable, in one call.
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = ["BANDWIDTH", "contact_solve", "finish_step", "predictor", "record", "run_passage", "window_phi"]


#: Half-bandwidth the compiled solve is written for (the node-by-node numbering gives 5 at most;
#: a narrower band is padded with zeros).
BANDWIDTH = 5


@numba.njit(cache=True)
def predictor(Mb, Cb, W, Z, Uf, Ub, dinv, offset, A_offset, out):
    """``out = K_eff^-1 (M w + C z)`` per variant ``v``, with ``w = W[v, 5:5 + n]`` (``a0 u + a2 v + a``)
    and ``z = Z[v, 5:5 + n]`` (``a1 u + v``) zero-padded by 5 on each side; ``M``, ``C`` as bands
    ``Mb[j, 5 + m] = M[j, j + m]`` (m = -5..5); ``K_eff = U^T U`` with ``Uf[j, 5 - m] = U[j - m, j]``
    and ``Ub[i, m] = U[i, i + m]`` (m = 1..5, zero outside the band), ``dinv = 1 / diag U``.

    The five-term recurrences are written out so that only the latest unknown is on the critical
    path of each row; the solve is for ``x + offset`` (see ``Factorisation``)."""
    V, n = out.shape
    for v in range(V):
        w = W[v]
        z = Z[v]
        o = out[v]
        # forward: r = M w + C z + K_eff offset, then U^T y = r
        y1 = y2 = y3 = y4 = y5 = 0.0
        for j in range(n):
            t1 = 0.0
            t2 = 0.0
            for m in range(2 * BANDWIDTH + 1):
                t1 += Mb[j, m] * w[j + m]
                t2 += Cb[j, m] * z[j + m]
            r = Uf[j]
            q = r[0] * y5 + r[1] * y4 + r[2] * y3 + r[3] * y2
            x = (((A_offset[j] + (t1 + t2)) - q) - r[4] * y1) * dinv[j]
            o[j] = x
            y5, y4, y3, y2, y1 = y4, y3, y2, y1, x
        # back: U x = y, LAPACK dtbsv's order (farthest term first)
        x1 = x2 = x3 = x4 = x5 = 0.0
        for i in range(n - 1, -1, -1):
            r = Ub[i]
            q = r[5] * x5 + r[4] * x4 + r[3] * x3 + r[2] * x2
            x = ((o[i] - q) - r[1] * x1) * dinv[i]
            o[i] = x - offset
            x5, x4, x3, x2, x1 = x4, x3, x2, x1, x


@numba.njit(cache=True)
def window_phi(phi_pad, d, Nk, rowmap, columns, B, ndof):
    """``phi = K_eff^-1 b`` from the probed columns into ``phi_pad`` (shifted by ``B``); returns ``(lo, hi)``."""
    lo_pad = d.min()
    hi_pad = d.max() + 2 * B + 1
    for i in range(lo_pad, hi_pad):
        phi_pad[i] = 0.0
    w = 2 * B + 1
    for i in range(4):
        if Nk[i] != 0.0:
            col = columns[rowmap[d[i]]]
            for m in range(w):
                phi_pad[d[i] + m] += Nk[i] * col[m]
    return max(lo_pad - B, 0), min(hi_pad - B, ndof)


@numba.njit(cache=True)
def _slack_one(dstar, q, delta0, cp, kc, T0, kd, H, contact, active, max_iter, tau):
    """The active-set solve of ``_slack_batch`` for one variant; writes ``tau``, returns (F, converged)."""
    nd = dstar.size
    idx = np.empty(nd, dtype=np.int64)
    T_lin = np.empty(nd)
    F = 0.0
    for _ in range(max_iter):
        a = 0
        for j in range(nd):
            if active[j]:
                idx[a] = j
                a += 1
        A = np.zeros((a + 1, a + 1))
        rhs = np.zeros(a + 1)
        A[0, 0] = cp if contact else 1.0
        rhs[0] = kc * delta0 if contact else 0.0
        for m in range(a):
            j = idx[m]
            if contact:
                A[0, m + 1] = kc * q[j]
                A[m + 1, 0] = -kd[j] * q[j]
            for m2 in range(a):
                A[m + 1, m2 + 1] = -kd[j] * H[j, idx[m2]]
            A[m + 1, m + 1] += 1.0
            rhs[m + 1] = -T0[j] + kd[j] * dstar[j]
        sol = np.linalg.solve(A, rhs)
        F = sol[0] if contact else 0.0
        for j in range(nd):
            tau[j] = 0.0
        for m in range(a):
            tau[idx[m]] = sol[m + 1]
        changed = False
        for j in range(nd):
            s = 0.0
            for m in range(a):
                s += H[j, idx[m]] * sol[m + 1]
            T_lin[j] = T0[j] - kd[j] * (dstar[j] + q[j] * F + s)
            new = T_lin[j] < 0.0
            if new != active[j]:
                changed = True
            active[j] = new
        if contact:
            new_contact = F > 0.0
        else:
            s = 0.0
            for m in range(a):
                s += q[idx[m]] * sol[m + 1]
            new_contact = delta0 - s > 0.0
        if not changed and new_contact == contact:
            # the sets that gave this solution (active was overwritten with identical values)
            return max(F, 0.0), True
        contact = new_contact
    return max(F, 0.0), False


@numba.njit(cache=True)
def contact_solve(us, phi, d, Nk, zs, y, yd, ydd, f_nl, Mp, Cp, Pinv, psi, f_up, a0, a1, a2, kc,
                  slack, dc, dm, T0, kd, H, max_iter, y_new, F, tau, active, n_active):
    """Contact forces and slack corrections for the damper forces ``f_nl`` (V,); returns the number
    of variants whose active set did not settle. Writes ``y_new`` (V, n), ``F`` (V,), ``tau`` (nd, V),
    ``active`` (nd, V) and ``n_active`` (V,)."""
    V, n = y.shape
    nd = dc.size
    g = 0.0
    for i in range(4):
        g += Nk[i] * phi[d[i]]
    rp = np.empty(n)
    s1 = np.empty(n)
    s2 = np.empty(n)
    ys = np.empty(n)
    dstar = np.empty(nd)
    q = np.empty(nd)
    if slack:
        for j in range(nd):
            q[j] = phi[dc[j]] - phi[dm[j]]
    unconverged = 0
    for v in range(V):
        ws = 0.0
        for i in range(4):
            ws += Nk[i] * us[v, d[i]]
        for i in range(n):
            s1[i] = a0 * y[v, i] + a2 * yd[v, i] + ydd[v, i]
            s2[i] = a1 * y[v, i] + yd[v, i]
        for i in range(n):
            r = 0.0
            for j in range(n):
                r += Mp[v, i, j] * s1[j]
            c = 0.0
            for j in range(n):
                c += Cp[v, i, j] * s2[j]
            rp[i] = r + c + f_up[v, i]
        rp[n - 1] -= f_nl[v]
        for i in range(n):
            s = 0.0
            for j in range(n):
                s += Pinv[v, i, j] * rp[j]
            ys[i] = s
        delta0 = ys[0] - zs - ws
        cp = 1.0 + kc * (psi[v, 0] + g)
        Fv = kc * max(delta0, 0.0) / cp
        for j in range(nd):
            tau[j, v] = 0.0
            active[j, v] = False
        n_active[v] = 0
        if slack:
            loose = False
            for j in range(nd):
                dstar[j] = us[v, dc[j]] - us[v, dm[j]]
                if T0[j] - kd[j] * (dstar[j] + q[j] * Fv) < 0.0:
                    active[j, v] = True
                    loose = True
            if loose:
                Fv, ok = _slack_one(dstar, q, delta0, cp, kc, T0, kd, H, Fv > 0.0, active[:, v], max_iter, tau[:, v])
                if not ok:
                    unconverged += 1
                na = 0
                for j in range(nd):
                    na += active[j, v]
                n_active[v] = na
        F[v] = Fv
        for i in range(n):
            y_new[v, i] = ys[i] - psi[v, i] * Fv
    return unconverged


@numba.njit(cache=True)
def finish_step(U, Vel, Acc, W, Z, us, phi, lo, hi, F, tau, n_active, GT, g_lo, g_hi, y, yd, ydd, y_new, a0, a1,
                a2, dt):
    """``u = u* + phi F + G tau``, then the Newmark updates of the catenary (``U, Vel, Acc`` (V, n),
    and the next predictor's ``W, Z``) and of the pantograph (``y, yd, ydd``), all in place."""
    V, n = us.shape
    nd = tau.shape[0]
    for v in range(V):
        u_s = us[v]
        Fv = F[v]
        for i in range(lo, hi):
            u_s[i] += phi[i] * Fv
        if n_active[v] > 0:
            for j in range(nd):
                t = tau[j, v]
                if t != 0.0:
                    row = GT[j]
                    for i in range(g_lo[j], g_hi[j]):
                        u_s[i] += row[i] * t
        # a_{n+1} = a0 delta - a2 v_n - a_n,  v_{n+1} = a1 delta - v_n, delta = u_{n+1} - u_n
        u_v, vel_v, acc_v, w_v, z_v = U[v], Vel[v], Acc[v], W[v], Z[v]
        for i in range(n):
            u = u_s[i]
            delta = u - u_v[i]
            acc = -acc_v[i] - a2 * vel_v[i] + a0 * delta
            vel = -vel_v[i] + a1 * delta
            acc_v[i] = acc
            vel_v[i] = vel
            u_v[i] = u
            w_v[BANDWIDTH + i] = a0 * u + a2 * vel + acc
            z_v[BANDWIDTH + i] = a1 * u + vel
    Vp, m = y.shape
    for v in range(Vp):
        for i in range(m):
            acc = a0 * (y_new[v, i] - y[v, i]) - a2 * yd[v, i] - ydd[v, i]
            yd[v, i] = yd[v, i] + (0.5 * dt) * (ydd[v, i] + acc)
            ydd[v, i] = acc
            y[v, i] = y_new[v, i]


@numba.njit(cache=True)
def record(U, Nk, d, sup_idx, sup_mask, k, F, y, n_active, rec_F, rec_y, rec_w, rec_sup, rec_slack):
    """Store step ``k``'s contact force, pantograph state, uplift at the contact point and supports."""
    V = F.size
    for v in range(V):
        rec_F[k, v] = F[v]
        for i in range(y.shape[1]):
            rec_y[k, v, i] = y[v, i]
        w = 0.0
        for i in range(4):
            w += Nk[i] * U[v, d[i]]
        rec_w[k, v] = w
        rec_slack[k, v] = n_active[v]
        for s in range(sup_idx.size):
            rec_sup[k, s, v] = U[v, sup_idx[s]] if sup_mask[s] else 0.0


@numba.njit(cache=True)
def run_passage(Mb, Cb, U, Vel, Acc, W, Z, Uf, Ub, dinv, offset, A_offset, phi_pad, dofs_all,
                N_all, zs_all, rowmap, columns, B, y, yd, ydd, Mp, Cp, Pinv, psi, f_up, a0, a1, a2, dt, kc, slack,
                dc, dm, T0, kd, H, GT, g_lo, g_hi, max_iter, sup_idx, sup_mask, rec_F, rec_y, rec_w, rec_sup,
                rec_slack):
    """Every step of a passage without a damper callable; returns the number of unsettled active sets."""
    V, n = U.shape
    nd = dc.size
    us = np.empty((V, n))
    phi = phi_pad[B : B + n]
    f_nl = np.zeros(V)
    y_new = np.empty_like(y)
    F = np.empty(V)
    tau = np.zeros((nd, V))
    active = np.zeros((nd, V), dtype=np.bool_)
    n_active = np.zeros(V, dtype=np.int64)
    unconverged = 0
    for k in range(dofs_all.shape[0] - 1):
        d = dofs_all[k + 1]
        Nk = N_all[k + 1]
        predictor(Mb, Cb, W, Z, Uf, Ub, dinv, offset, A_offset, us)
        lo, hi = window_phi(phi_pad, d, Nk, rowmap, columns, B, n)
        bad = contact_solve(us, phi, d, Nk, zs_all[k + 1], y, yd, ydd, f_nl, Mp, Cp, Pinv, psi, f_up, a0, a1, a2,
                            kc, slack, dc, dm, T0, kd, H, max_iter, y_new, F, tau, active, n_active)
        unconverged += bad > 0
        finish_step(U, Vel, Acc, W, Z, us, phi, lo, hi, F, tau, n_active, GT, g_lo, g_hi, y, yd, ydd, y_new, a0,
                    a1, a2, dt)
        record(U, Nk, d, sup_idx, sup_mask, k + 1, F, y, n_active, rec_F, rec_y, rec_w, rec_sup, rec_slack)
    return unconverged

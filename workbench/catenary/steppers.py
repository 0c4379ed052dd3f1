"""The step loops of a passage: the numpy stepper (the reference) and the compiled one.

Both advance the state set up by :func:`workbench.catenary.dynamics.simulate_passage` from step 1
to the last, in place, with the equations of that module's docstring, and fill the records;
:func:`compiled_steps` calls the numba kernels of :mod:`workbench.catenary.kernels` (the whole
passage in one call without a damper callable), :func:`python_steps` is the numpy loop the
kernels are checked against (and the fallback for a SuperLU factorisation or a long time step).
"""

from __future__ import annotations

import numpy as np

__all__ = ["BANDWIDTH", "compiled_band", "compiled_steps", "python_steps"]

#: Half-bandwidth of K_eff the compiled solve handles (kernels.BANDWIDTH, without importing numba here).
BANDWIDTH = 5



def secant_step(f, r, f_prev, r_prev):
    """One secant step per variant on r(f) = 0 from (f, r) and the previous (f_prev, r_prev); a
    fixed-point step f + r without a previous point or where the two residuals coincide."""
    step = r.copy()
    if r_prev is not None:
        dr = r - r_prev
        ok = np.abs(dr) > 1e-12 * (np.abs(r) + np.abs(r_prev))
        step[ok] = -r[ok] * (f[ok] - f_prev[ok]) / dr[ok]
    return f + step

def _slack_batch(dstar, q, delta0, cp, kc, T0, kd, H, contact, active, max_iter=30):
    """Contact forces and dropper slack corrections at one step, for a batch of variants.

    An active-set solution, vectorised over the variants. For variant ``v`` with slack set ``A``
    the unknowns are ``F`` and ``tau_A``; the equations (docstring of :mod:`workbench.catenary.dynamics`)::

        cp F + kc q_A . tau_A = kc delta0                                 (if in contact; else F = 0)
        tau_j - k_j (H_AA tau_A)_j - k_j q_j F = -T0_j + k_j dstar_j       (j in A: dropper slack)

    are padded to the largest set and solved together; the sets are updated (a dropper is slack
    where its linear tension ``T0 + k (u_m - u_c)`` is negative; contact where the gap closes)
    until none changes.

    Parameters
    ----------
    dstar : (nd, V) ``D^T u*``; q : (nd,) ``D^T phi``; delta0, cp : (V,); contact : (V,) bool;
    active : (nd, V) bool, the starting slack sets.

    Returns
    -------
    F : (V,); tau : (nd, V); active : (nd, V) bool; converged : bool
    """
    nd, V = dstar.shape
    cols = np.arange(V)
    for _ in range(max_iter):
        sizes = active.sum(axis=0)
        a = int(sizes.max())
        # indices of each variant's slack droppers, padded with dropper 0 (masked out)
        order = np.argsort(~active, axis=0, kind="stable")[:a].T  # (V, a)
        valid = np.arange(a)[None, :] < sizes[:, None]
        idx = np.where(valid, order, 0)
        kA = np.where(valid, kd[idx], 0.0)
        qA = q[idx]
        A = np.zeros((V, a + 1, a + 1))
        A[:, 0, 0] = np.where(contact, cp, 1.0)
        A[:, 0, 1:] = np.where(contact[:, None] & valid, kc * qA, 0.0)
        A[:, 1:, 0] = np.where(contact[:, None] & valid, -kA * qA, 0.0)
        A[:, 1:, 1:] = -kA[:, :, None] * H[idx[:, :, None], idx[:, None, :]] * valid[:, None, :]
        A[:, np.arange(1, a + 1), np.arange(1, a + 1)] += 1.0
        rhs = np.zeros((V, a + 1))
        rhs[:, 0] = np.where(contact, kc * delta0, 0.0)
        rhs[:, 1:] = np.where(valid, -T0[idx] + kA * dstar[idx, cols[:, None]], 0.0)
        sol = np.linalg.solve(A, rhs[..., None])[..., 0]
        F = np.where(contact, sol[:, 0], 0.0)
        tau = np.zeros((nd, V))
        tau[idx[valid], np.broadcast_to(cols[:, None], idx.shape)[valid]] = sol[:, 1:][valid]
        T_lin = T0[:, None] - kd[:, None] * (dstar + q[:, None] * F[None, :] + H @ tau)
        new_active = T_lin < 0.0
        new_contact = np.where(contact, F > 0.0, delta0 - q @ tau > 0.0)
        if np.array_equal(new_active, active) and np.array_equal(new_contact, contact):
            return np.maximum(F, 0.0), tau, active, True
        active, contact = new_active, new_contact
    return np.maximum(F, 0.0), tau, active, False


def _windowed_phi(phi_pad, d, Nk, rowmap, columns, B: int, ndof: int) -> tuple[int, int]:
    """``phi = K_eff^-1 b`` at a contact point from the probed columns, written into ``phi_pad``
    (phi on the reduced DOFs shifted by ``B``); returns the DOF range ``[lo, hi)`` where it is nonzero."""
    lo_pad, hi_pad = int(d.min()), int(d.max()) + 2 * B + 1
    phi_pad[lo_pad:hi_pad] = 0.0
    for i in range(4):
        if Nk[i] != 0.0:
            phi_pad[d[i] : d[i] + 2 * B + 1] += Nk[i] * columns[rowmap[d[i]]]
    return max(lo_pad - B, 0), min(hi_pad - B, ndof)


def python_steps(solver, X, influence, dofs_all, N_all, zs_all, y, yd, ydd, f_nl, panto, kc, slack, damper,
                  damper_tolerance_N, max_damper_iterations, supports, records):
    """Steps 1..nt-1 of a passage in numpy (the reference stepper); the state and records in place.
    Returns the counts of unsettled active sets and of unconverged damper iterations."""
    Mp, Cp, Pinv, psi, f_up = panto
    psi1 = psi[:, 0]
    V, n = y.shape
    c = solver.catenary
    ndof = c.n_dof
    u = X[:ndof]
    vel, acc = X[ndof : 2 * ndof], X[2 * ndof :]
    dt, a0, a1, a2 = solver.dt, solver.a0, solver.a1, solver.a2
    lu, P_mat = solver.lu, solver.predictor_matrix
    dc, dm = c.dropper_contact_dofs, c.dropper_messenger_dofs
    T0, kd = c.static.dropper_tension_N, c.dropper_stiffness_N_per_m
    if slack:
        G, H = solver.dropper_compliance()
        GT = np.ascontiguousarray(G.T)  # row j: the response to a unit slack tension of dropper j
    sup_idx, sup_mask = supports
    rec_F, rec_y, rec_w, rec_sup, rec_slack = records
    n_unconverged = 0
    n_damper_unconverged = 0
    if influence is not None:
        rowmap, columns, B = influence
        phi_pad = np.zeros(ndof + 2 * B)  # phi on reduced DOFs, shifted by B
        phi = phi_pad[B : B + ndof]
    else:
        Rb = np.zeros((ndof, 1))
    e_last = np.zeros(n)
    e_last[-1] = 1.0
    for k in range(dofs_all.shape[0] - 1):
        d = dofs_all[k + 1]
        Nk = N_all[k + 1]
        us = lu.solve(P_mat @ X)  # predictor: contact and slack forces zero
        # phi = K_eff^-1 b: from the windowed columns, or a solve
        if influence is not None:
            lo, hi = _windowed_phi(phi_pad, d, Nk, rowmap, columns, B, ndof)
        else:
            Rb[:] = 0.0
            np.add.at(Rb[:, 0], d, Nk)
            phi = lu.solve(Rb)[:, 0]
            lo, hi = 0, ndof
        g = float(Nk @ phi[d])
        ws = Nk @ us[d]
        rp = np.einsum("vij,vj->vi", Mp, a0 * y + a2 * yd + ydd) + np.einsum("vij,vj->vi", Cp, a1 * y + yd) + f_up
        cp = 1.0 + kc * (psi1 + g)
        if slack:
            dstar = us[dc] - us[dm]  # (nd, V): D^T u*
            q = phi[dc] - phi[dm]  # (nd,):   D^T phi
        f_prev = r_prev = None
        for _it in range(max_damper_iterations if damper is not None else 1):
            tau_cols = None
            ys = np.einsum("vij,vj->vi", Pinv, rp - f_nl[:, None] * e_last)
            delta0 = ys[:, 0] - zs_all[k + 1] - ws
            F = kc * np.maximum(delta0, 0.0) / cp
            if slack:
                T_lin = T0[:, None] - kd[:, None] * (dstar + q[:, None] * F[None, :])
                loose = T_lin < 0.0
                needs = np.flatnonzero(loose.any(axis=0))
                if needs.size:
                    Fs, tau, act, ok = _slack_batch(
                        dstar[:, needs], q, delta0[needs], cp[needs], kc, T0, kd, H, F[needs] > 0, loose[:, needs]
                    )
                    n_unconverged += not ok
                    F[needs] = Fs
                    tau_cols = (needs, tau, act)
            y_new = ys - psi * F[:, None]
            if damper is None:
                break
            # damper force at the end of the step: solve r(f) = damper(v(f)) - f = 0 per variant by
            # secant steps (a fixed-point step first); v(f) is affine in f unless contact or slack
            # change, so a linear law converges in two steps whatever its stiffness
            v_last = a1 * (y_new[:, -1] - y[:, -1]) - yd[:, -1]
            r = np.asarray(damper(v_last), dtype=float).reshape(V) - f_nl
            if np.max(np.abs(r)) <= damper_tolerance_N:
                break
            if _it == max_damper_iterations - 1:
                n_damper_unconverged += 1
                break
            f_nl, f_prev, r_prev = secant_step(f_nl, r, f_prev, r_prev), f_nl, r
        if damper is not None and hasattr(damper, "end_step"):
            # a damper with a state (chamber pressure, stroke) advances it once the step is settled
            damper.end_step(a1 * (y_new[:, -1] - y[:, -1]) - yd[:, -1])
        us[lo:hi] += phi[lo:hi, None] * F[None, :]
        if tau_cols is not None:
            needs, tau, act = tau_cols
            used = np.flatnonzero(act.any(axis=1))
            us[:, needs] += GT[used].T @ tau[used]
            rec_slack[k + 1, needs] = act.sum(axis=0)
        # Newmark (average acceleration) update with delta = u_{n+1} - u_n:
        # a_{n+1} = a0 delta - a2 v_n - a_n,  v_{n+1} = v_n + dt/2 (a_n + a_{n+1}) = a1 delta - v_n
        delta = us - u
        acc *= -1.0
        acc -= a2 * vel
        acc += a0 * delta
        vel *= -1.0
        vel += a1 * delta
        u[:] = us
        ydd_new = a0 * (y_new - y) - a2 * yd - ydd
        yd = yd + (0.5 * dt) * (ydd + ydd_new)
        ydd = ydd_new
        y = y_new
        rec_F[k + 1] = F
        rec_y[k + 1] = y
        rec_w[k + 1] = Nk @ u[d]
        rec_sup[k + 1] = u[sup_idx] * sup_mask[:, None]
    return n_unconverged, n_damper_unconverged


def compiled_band(solver, influence):
    """The banded factor for the compiled kernels, or ``None`` when they cannot run this passage
    (SuperLU factorisation, no contact-influence windows, a band wider than the kernels')."""
    if influence is None or solver.predictor_bands(BANDWIDTH) is None:
        return None
    return solver.lu.banded_upper_rows(BANDWIDTH)


def compiled_steps(solver, X, influence, dofs_all, N_all, zs_all, y, yd, ydd, f_nl, panto, kc, slack, damper,
                    damper_tolerance_N, max_damper_iterations, supports, records, *, band):
    """Steps 1..nt-1 of a passage in the compiled kernels (same equations and iterations as the
    Python loop of :func:`simulate_passage`; the catenary state is kept one row per variant);
    returns the counts of unsettled active sets and of unconverged damper iterations."""
    from workbench.catenary import kernels

    Mp, Cp, Pinv, psi, f_up = (np.ascontiguousarray(a) for a in panto)
    c = solver.catenary
    ndof, V = X.shape[0] // 3, X.shape[1]
    rowmap, columns, B = influence
    bands = solver.predictor_bands(BANDWIDTH)
    a0, a1, a2, dt = solver.a0, solver.a1, solver.a2, solver.dt
    U, Vel, Acc = (np.ascontiguousarray(X[i * ndof : (i + 1) * ndof].T) for i in range(3))
    W, Z = np.zeros((V, ndof + 2 * BANDWIDTH)), np.zeros((V, ndof + 2 * BANDWIDTH))  # zero-padded
    W[:, BANDWIDTH:-BANDWIDTH] = a0 * U + a2 * Vel + Acc
    Z[:, BANDWIDTH:-BANDWIDTH] = a1 * U + Vel
    dc = np.ascontiguousarray(c.dropper_contact_dofs, dtype=np.int64)
    dm = np.ascontiguousarray(c.dropper_messenger_dofs, dtype=np.int64)
    T0 = np.ascontiguousarray(c.static.dropper_tension_N, dtype=float)
    kd = np.ascontiguousarray(c.dropper_stiffness_N_per_m, dtype=float)
    nd = dc.size
    if slack:
        H = solver.dropper_compliance()[1]
        GT, g_lo, g_hi = solver.dropper_windows()
    else:
        H, GT = np.zeros((1, 1)), np.zeros((nd, 1))
        g_lo = g_hi = np.zeros(nd, dtype=np.int64)
    phi_pad = np.zeros(ndof + 2 * B)
    dofs_all = np.ascontiguousarray(dofs_all, dtype=np.int64)
    N_all = np.ascontiguousarray(N_all, dtype=float)
    zs_all = np.ascontiguousarray(zs_all, dtype=float)
    sup_idx, sup_mask = (np.ascontiguousarray(a) for a in supports)
    rec_F, rec_y, rec_w, rec_sup, rec_slack = records
    state = (U, Vel, Acc, W, Z)
    if damper is None:
        n_bad = kernels.run_passage(
            *bands, *state, *band, phi_pad, dofs_all, N_all, zs_all, rowmap, columns, B, y, yd, ydd, Mp, Cp, Pinv,
            psi, f_up, a0, a1, a2, dt, kc, slack, dc, dm, T0, kd, H, GT, g_lo, g_hi, 30, sup_idx, sup_mask, rec_F,
            rec_y, rec_w, rec_sup, rec_slack)
        return int(n_bad), 0
    # a damper callable (Python): the step loop stays here, every full-length pass is compiled
    n_bad = n_damper_bad = 0
    us = np.empty((V, ndof))
    phi = phi_pad[B : B + ndof]
    y_new, F = np.empty_like(y), np.empty(V)
    tau, active = np.zeros((nd, V)), np.zeros((nd, V), dtype=bool)
    n_active = np.zeros(V, dtype=np.int64)
    for k in range(dofs_all.shape[0] - 1):
        d, Nk = dofs_all[k + 1], N_all[k + 1]
        kernels.predictor(*bands, W, Z, *band, us)
        lo, hi = kernels.window_phi(phi_pad, d, Nk, rowmap, columns, B, ndof)
        f_prev = r_prev = None
        for it in range(max_damper_iterations):
            n_bad += kernels.contact_solve(
                us, phi, d, Nk, zs_all[k + 1], y, yd, ydd, f_nl, Mp, Cp, Pinv, psi, f_up, a0, a1, a2, kc, slack,
                dc, dm, T0, kd, H, 30, y_new, F, tau, active, n_active) > 0
            # secant steps on r(f) = damper(v(f)) - f, as in the Python stepper
            v_last = a1 * (y_new[:, -1] - y[:, -1]) - yd[:, -1]
            r = np.asarray(damper(v_last), dtype=float).reshape(V) - f_nl
            if np.max(np.abs(r)) <= damper_tolerance_N:
                break
            if it == max_damper_iterations - 1:
                n_damper_bad += 1
                break
            f_nl, f_prev, r_prev = secant_step(f_nl, r, f_prev, r_prev), f_nl, r
        if hasattr(damper, "end_step"):
            damper.end_step(a1 * (y_new[:, -1] - y[:, -1]) - yd[:, -1])
        kernels.finish_step(*state, us, phi, lo, hi, F, tau, n_active, GT, g_lo, g_hi, y, yd, ydd, y_new, a0, a1,
                            a2, dt)
        kernels.record(U, Nk, d, sup_idx, sup_mask, k + 1, F, y, n_active, rec_F, rec_y, rec_w, rec_sup, rec_slack)
    return n_bad, n_damper_bad

"""An axisymmetric finite-element model of a shim stack, written apart from :mod:`workbench.shim`.

Used by the tests only, to check :mod:`workbench.shim.contact` by a different method:

* each shim is an axisymmetric Kirchhoff plate discretised by Hermite-cubic elements in r
  (nodal unknowns w and dw/dr), with the strain energy
  ``U = pi int D [w''^2 + (w'/r)^2 + 2 nu w'' w'/r] r dr`` (Timoshenko & Woinowsky-Krieger,
  *Theory of Plates and Shells*, 1959, sec. 15, eq. (a) for the axisymmetric plate) and the load
  work ``2 pi int p w r dr``, integrated by 6-point Gauss-Legendre quadrature per element;
* every shim is clamped (w = w' = 0) at the clamp radius and free at its own outer radius;
* contact is imposed at the nodes (node-to-node, the shims share one radial mesh cut at every
  edge): between any two shims i < j present at a node the gap ``w_j - w_i + sum h_(i+1..j-1)``
  must be >= 0, the face shim's outer node stays at ``w >= h_pre`` (seat) and every shim at a
  node inside the backing washer at ``w <= gap + sum h_(behind)``;
* the minimum of the total potential energy under these linear inequality constraints (a convex
  QP in the nodal displacements, Kikuchi & Oden, *Contact Problems in Elasticity*, SIAM 1988,
  ch. 2) is solved by cvxpy with the Clarabel interior-point solver.

Nothing here calls the solver under test: the only shared inputs are the stack's numbers.
The mesh error is of order (element length)^2 in the contact ring loads; with the default 48
elements per segment the lifts of the tests change by < 0.05 % when the mesh is doubled.
"""

from __future__ import annotations

import cvxpy as cp
import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

_GX, _GW = np.polynomial.legendre.leggauss(6)


def _hermite(xi, L):
    """Hermite-cubic shape functions on [0, 1] and their first and second r-derivatives."""
    N = np.stack([1 - 3 * xi**2 + 2 * xi**3, L * (xi - 2 * xi**2 + xi**3), 3 * xi**2 - 2 * xi**3,
                  L * (-(xi**2) + xi**3)])
    dN = np.stack([-6 * xi + 6 * xi**2, L * (1 - 4 * xi + 3 * xi**2), 6 * xi - 6 * xi**2,
                   L * (-2 * xi + 3 * xi**2)]) / L
    d2N = np.stack([-6 + 12 * xi, L * (-4 + 6 * xi), 6 - 12 * xi, L * (-2 + 6 * xi)]) / L**2
    return N, dN, d2N


def _mesh(r0, radii, stop_radius, n_el):
    cuts = sorted({r0, *[float(r) for r in radii]}
                  | ({float(stop_radius)} if stop_radius is not None and stop_radius < max(radii) else set()))
    nodes = [np.array([cuts[0]])]
    for a, b in zip(cuts[:-1], cuts[1:], strict=True):
        nodes.append(np.linspace(a, b, n_el + 1)[1:])
    return np.concatenate(nodes)


def _shim_matrices(nodes, E, nu, h, pressure_end):
    """Stiffness K and unit-pressure load f of one shim on ``nodes`` (clamped DOFs included)."""
    D = E * h**3 / (12.0 * (1.0 - nu**2))
    n = 2 * nodes.size
    rows, cols, vals = [], [], []
    f = np.zeros(n)
    for e in range(nodes.size - 1):
        a, b = nodes[e], nodes[e + 1]
        L = b - a
        xi = 0.5 * (_GX + 1.0)
        w = 0.5 * _GW * L
        r = a + L * xi
        N, dN, d2N = _hermite(xi, L)
        Bk = d2N  # w''
        Bt = dN / r  # w'/r
        ke = 2.0 * np.pi * D * ((Bk * w * r) @ Bk.T + (Bt * w * r) @ Bt.T
                                + nu * ((Bk * w * r) @ Bt.T + (Bt * w * r) @ Bk.T))
        dofs = np.arange(2 * e, 2 * e + 4)
        rr, cc = np.meshgrid(dofs, dofs, indexing="ij")
        rows.append(rr.ravel())
        cols.append(cc.ravel())
        vals.append(ke.ravel())
        if b <= pressure_end * (1 + 1e-12):
            f[dofs] += 2.0 * np.pi * (N * w * r).sum(axis=1)
    K = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n))
    return K, f


def fe_stack_lift(outer_radii, thicknesses, clamp_radius, pressures, *, E=200e9, nu=0.3,
                  preload_height=0.0, stop_radius=None, stop_gap=None, n_el=48):
    """Lift ``w(r_s) - h_pre`` of the face shim [m] at each pressure [Pa] (uniform over r0..r_s).

    The stack is given face to clamp (index 0 = the face shim, which carries the pressure).
    """
    R = np.asarray(outer_radii, float)
    h = np.asarray(thicknesses, float)
    r0 = float(clamp_radius)
    nodes = _mesh(r0, R, stop_radius, n_el)
    n_s = R.size
    # per shim: its nodes are the global ones up to its outer radius
    counts = [int(np.sum(nodes <= Ri * (1 + 1e-12))) for Ri in R]
    blocks, loads, offset = [], [], [0]
    for i in range(n_s):
        K, f = _shim_matrices(nodes[:counts[i]], E, nu, h[i], R[0] if i == 0 else -np.inf)
        blocks.append(K[2:, 2:])  # clamp: w = w' = 0 at r0
        loads.append(f[2:] if i == 0 else np.zeros(K.shape[0] - 2))
        offset.append(offset[-1] + K.shape[0] - 2)
    Kg = sp.block_diag(blocks, format="csr")
    fg = np.concatenate(loads)

    def wdof(i, k):  # global index of w of shim i at node k (k >= 1)
        return offset[i] + 2 * (k - 1)

    A_rows, g0 = [], []  # constraints A u + g0 >= 0
    for k in range(1, nodes.size):
        present = [i for i in range(n_s) if k < counts[i]]
        for i, j in zip(present[:-1], present[1:], strict=True):  # neighbours at this node
            A_rows.append({wdof(j, k): 1.0, wdof(i, k): -1.0})
            g0.append(float(np.sum(h[i + 1:j])))
        if stop_radius is not None and nodes[k] <= stop_radius * (1 + 1e-12):
            j = present[-1]  # the rearmost shim present meets the washer
            A_rows.append({wdof(j, k): -1.0})
            g0.append(stop_gap + float(np.sum(h[j + 1:])))
    A_rows.append({wdof(0, counts[0] - 1): 1.0})  # the seat at the face shim's edge
    g0.append(-preload_height)
    A = sp.lil_matrix((len(A_rows), Kg.shape[0]))
    for m, row in enumerate(A_rows):
        for c, v in row.items():
            A[m, c] = v
    A = A.tocsr()
    g0 = np.array(g0)

    # The stiffness is condensed onto the constraints (a sparse LU of K): gaps
    # g = g0 + P A K^-1 f + A K^-1 A^T lam for nodal contact forces lam >= 0, and the contact
    # conditions are the optimality conditions of min 1/2 lam^T C lam + q^T lam, lam >= 0 (the
    # dual of the potential-energy QP), solved with Jacobi scaling by Clarabel.
    lu = spla.splu(Kg.tocsc())
    KiA = lu.solve(A.T.toarray())
    Kif = lu.solve(fg)
    C = A @ KiA
    C = 0.5 * (C + C.T)
    e = A @ Kif
    d = 1.0 / np.sqrt(np.diag(C))
    Cs = C * d[:, None] * d[None, :]
    lam = cp.Variable(C.shape[0], nonneg=True)
    q = cp.Parameter(C.shape[0])
    problem = cp.Problem(cp.Minimize(0.5 * cp.quad_form(lam, cp.psd_wrap(Cs)) + q @ lam))
    out = []
    for P in np.atleast_1d(pressures):
        qs = (g0 + P * e) * d
        scale = float(np.max(np.abs(qs)))
        q.value = qs / scale
        problem.solve(solver=cp.CLARABEL)
        if problem.status != "optimal":
            raise RuntimeError(f"FE contact QP: {problem.status}")
        forces = _polish(C, g0 + P * e, lam.value * scale * d)
        u = P * Kif + KiA @ forces
        out.append(u[wdof(0, counts[0] - 1)] - preload_height)
    return np.array(out)


def _polish(C, q, lam):
    """Exact solution on the interior-point solution's active set (contacts carrying force), kept
    if it is complementary (lam >= 0, gaps >= 0 to round-off), else the interior-point forces."""
    act = lam > 1e-6 * np.max(np.abs(lam), initial=0.0)
    exact = np.zeros_like(lam)
    if act.any():
        exact[act] = np.linalg.lstsq(C[np.ix_(act, act)], -q[act], rcond=None)[0]
    g = q + C @ exact
    tol = 1e-9 * np.max(np.abs(q))
    return exact if (exact.min(initial=0.0) >= -1e-9 * np.max(np.abs(exact), initial=1.0)
                     and g.min() >= -tol) else lam

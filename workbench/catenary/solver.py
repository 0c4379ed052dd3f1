"""The linear algebra of a passage: ``K_eff`` factorised once per (catenary, time step), solved many times.

:class:`Factorisation` (banded Cholesky or SuperLU) and :class:`NewmarkSolver` (the effective
matrix of Newmark average acceleration, its contact-influence columns and dropper compliances)
are used by :func:`workbench.catenary.dynamics.simulate_passage`; see that module's docstring for
the equations. Split from ``dynamics.py``, which re-exports these names.
"""

from __future__ import annotations

import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.linalg.lapack import dpbtrs as _dpbtrs

from workbench.catenary.model import Catenary
from workbench.errors import InputError

__all__ = ["Factorisation", "NewmarkSolver", "get_solver"]

#: Offset added to every solution (see :class:`Factorisation`) [m]; far below any physical value.
_OFFSET = 1e-100


class Factorisation:
    """A symmetric positive definite sparse matrix factorised once, solved many times.

    Parameters
    ----------
    matrix : scipy.sparse matrix
        Symmetric positive definite ``(n, n)``.
    method : {"banded", "splu"}
        ``"banded"``: LAPACK banded Cholesky (``dpbtrf``/``dpbtrs``), used by default because the
        catenary's DOFs are numbered node by node so the bandwidth is 5 and a banded solve costs
        about a quarter of a SuperLU solve; ``"splu"``: :func:`scipy.sparse.linalg.splu` (any
        sparsity pattern).

    Notes
    -----
    The response to a point force decays very fast along the line, through the *subnormal*
    floating-point range, where every arithmetic operation is some 50 times slower. Each solve
    therefore solves for ``x + c`` with the constant ``c = 1e-100`` (``A (x + c) = b + A c``) and
    subtracts ``c``: the far field becomes exact zeros or ~1e-116 instead of subnormals, and the
    physical values (> 1e-20) are untouched.
    """

    def __init__(self, matrix, method: str = "banded"):
        from scipy.linalg import cholesky_banded

        A = sp.csc_matrix(matrix)
        n = A.shape[0]
        self.method = method
        self.bandwidth = None
        t0 = time.perf_counter()
        if method == "banded":
            coo = sp.triu(A).tocoo()
            kd = int(np.max(coo.col - coo.row)) if coo.nnz else 0
            ab = np.zeros((kd + 1, n))
            ab[kd + coo.row - coo.col, coo.col] = coo.data
            self._cb = np.asfortranarray(cholesky_banded(ab, lower=False, check_finite=False))
            self.bandwidth = kd
        elif method == "splu":
            # symmetric positive definite: diagonal pivots and a symmetric ordering keep the fill low
            self._lu = spla.splu(A, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True})
        else:
            raise InputError(f"unknown factorisation method {method!r}; valid: 'banded', 'splu'")
        self.factorisation_time_s = time.perf_counter() - t0
        self._offset = np.full(n, _OFFSET)
        self._A_offset = A @ self._offset

    def solve(self, B: np.ndarray) -> np.ndarray:
        """``A^-1 B`` for ``B`` of shape ``(n,)`` or ``(n, k)``."""
        B = np.asarray(B, dtype=float)
        if B.ndim == 1:
            return self.solve(B[:, None])[:, 0]
        rhs = np.asfortranarray(B + self._A_offset[:, None])
        if self.method == "banded":
            x, info = _dpbtrs(self._cb, rhs, lower=0, overwrite_b=1)
            if info != 0:
                raise RuntimeError(f"LAPACK dpbtrs failed (info={info})")
        else:
            x = self._lu.solve(rhs)
        x -= self._offset[:, None]
        return x

    def banded_upper_rows(self, width: int):
        """The banded Cholesky factor ``A = U^T U`` for the compiled solve, padded to half-bandwidth
        ``width``: ``(Uf, Ub, dinv, offset, A_offset)`` with ``Uf[j, width - m] = U[j - m, j]`` and
        ``Ub[i, m] = U[i, i + m]`` (``m = 1..width``, zero outside the band), ``dinv = 1 / diag U``,
        the solution offset [m] and ``A`` times it (see the class notes); ``None`` if the band is
        wider or the method is not ``"banded"``."""
        if self.method != "banded" or self.bandwidth > width:
            return None
        cb, kd = self._cb, self.bandwidth  # cb[kd + i - j, j] = U[i, j]
        n = cb.shape[1]
        Uf = np.zeros((n, width + 1))
        Ub = np.zeros((n, width + 1))
        for m in range(1, kd + 1):
            Uf[m:, width - m] = cb[kd - m, m:]  # U[j - m, j]
            Ub[:-m, m] = cb[kd - m, m:]  # U[i, i + m]
        dinv = 1.0 / cb[kd]
        Uf[:, width] = cb[kd]
        return Uf, Ub, dinv, _OFFSET, np.ascontiguousarray(self._A_offset)


class NewmarkSolver:
    """The factorised Newmark effective matrix of a catenary for one time step.

    Parameters
    ----------
    catenary : Catenary
    time_step_s : float
        Time step ``dt`` [s].
    damping : bool, optional
        Include the catenary's Rayleigh damping (default True).
    method : {"banded", "splu"}, optional
        Factorisation (see :class:`Factorisation`).

    Attributes
    ----------
    lu : Factorisation
        Factorisation of ``K + 4/dt^2 M + 2/dt C``.
    factorisation_time_s : float
        Wall time of the factorisation [s].
    """

    def __init__(self, catenary: Catenary, time_step_s: float, *, damping: bool = True, method: str = "banded"):
        if not time_step_s > 0:
            raise InputError(f"`time_step_s` must be > 0, got {time_step_s!r}")
        self.catenary = catenary
        self.dt = float(time_step_s)
        self.a0 = 4.0 / self.dt**2
        self.a1 = 2.0 / self.dt
        self.a2 = 4.0 / self.dt
        self.C = catenary.C if damping else sp.csc_matrix(catenary.K.shape)
        K_eff = (catenary.K + self.a0 * catenary.M + self.a1 * self.C).tocsc()
        self.lu = Factorisation(K_eff, method)
        self.factorisation_time_s = self.lu.factorisation_time_s
        self._dropper = None
        self._influence = None
        M, C = catenary.M, self.C
        # r = M (a0 u + a2 v + a) + C (a1 u + v) as one product with the stacked state [u; v; a]
        self.predictor_matrix = sp.hstack([self.a0 * M + self.a1 * C, self.a2 * M + C, M]).tocsr()

    def contact_influence(self):
        """Columns of ``K_eff^-1`` at the contact wire's DOFs, each kept on a window (cached).

        The response of ``K_eff = K + 4/dt^2 M + 2/dt C`` to a point force decays by a factor of
        ~20 per node at dt = 1 ms (the mass term dominates), so each column is exact, to 1e-20 of
        its peak, on a window of ``2B + 1`` DOFs. All columns come from one solve with ``2B + 2``
        right-hand sides, each holding unit forces ``2B + 2`` DOFs apart ("probing"): their
        windows do not overlap. Returns ``None`` when the windows would not be short (a long
        time step); the dynamics then solve for ``K_eff^-1 b`` at every step instead.

        Returns
        -------
        (rowmap, columns, B) or None
            ``rowmap[j]``: row of reduced DOF ``j`` in ``columns`` (−1 if not a contact-wire
            DOF); ``columns[row]``: values on reduced DOFs ``j − B ... j + B``.
        """
        if self._influence is None:
            c = self.catenary
            n = c.n_dof
            J = self._contact_wire_dofs()
            mid = J[J.size // 2]
            E = np.zeros((n, 2))
            E[mid, 0] = 1.0
            E[mid + 1 if mid + 1 < n else mid, 1] = 1.0
            probe = np.abs(self.lu.solve(E))
            big = np.flatnonzero((probe > 1e-20 * probe.max(axis=0)).any(axis=1))
            B = int(max(mid - big.min(), big.max() - mid)) + 8
            if 2 * B + 2 > n // 4:
                self._influence = False
            else:
                P = 2 * B + 2
                E = np.zeros((n, P))
                E[J, J % P] = 1.0
                sol = np.zeros((n + 2 * B, P))
                sol[B : B + n] = self.lu.solve(E)
                columns = sol[J[:, None] + np.arange(2 * B + 1)[None, :], (J % P)[:, None]]
                rowmap = np.full(n, -1, dtype=int)
                rowmap[J] = np.arange(J.size)
                self._influence = (rowmap, np.ascontiguousarray(columns), B)
        return self._influence or None

    def _contact_wire_dofs(self):
        """Reduced DOFs of the contact wire (w and theta)."""
        full = np.flatnonzero(self.catenary.full_to_reduced >= 0)
        return np.flatnonzero((full % 4) < 2)  # node DOF layout: (cw w, cw theta, mw w, mw theta)

    def dropper_compliance(self):
        """``G = K_eff^-1 D`` (n_dof, n_droppers) and ``H = D^T G`` (computed once, cached)."""
        if self._dropper is None:
            c = self.catenary
            nd = c.dropper_contact_dofs.size
            D = np.zeros((c.n_dof, nd))
            D[c.dropper_contact_dofs, np.arange(nd)] = 1.0
            D[c.dropper_messenger_dofs, np.arange(nd)] = -1.0
            G = self.lu.solve(D)
            H = G[c.dropper_contact_dofs] - G[c.dropper_messenger_dofs]
            self._dropper = (np.ascontiguousarray(G), 0.5 * (H + H.T))
        return self._dropper

    def predictor_bands(self, width: int):
        """``M`` and ``C`` as bands for the compiled predictor ``M w + C z``: ``(Mb, Cb)``, each
        ``(n, 2 width + 1)`` with ``Mb[j, width + m] = M[j, j + m]``; ``None`` if a band is wider; cached."""
        if getattr(self, "_bands", None) is None:
            bands = []
            for A in (self.catenary.M, self.C):
                coo = sp.coo_matrix(A)
                off = coo.col - coo.row
                if coo.nnz and np.abs(off).max() > width:
                    return None
                b = np.zeros((A.shape[0], 2 * width + 1))
                np.add.at(b, (coo.row, width + off), coo.data)
                bands.append(b)
            self._bands = tuple(bands)
        return self._bands

    def dropper_windows(self):
        """``G^T`` (n_droppers, n_dof) and, per dropper, the DOF range ``[lo, hi)`` outside which
        its column is below 1e-20 of its peak (the response decays as fast as ``phi``'s; adding
        the rest would change ``u`` by less than that); cached."""
        if getattr(self, "_dropper_windows", None) is None:
            G = self.dropper_compliance()[0]
            GT = np.ascontiguousarray(G.T)
            big = np.abs(GT) > 1e-20 * np.abs(GT).max(axis=1, keepdims=True)
            lo = np.argmax(big, axis=1).astype(np.int64)
            hi = (GT.shape[1] - np.argmax(big[:, ::-1], axis=1)).astype(np.int64)
            self._dropper_windows = (GT, lo, hi)
        return self._dropper_windows


def get_solver(catenary: Catenary, time_step_s: float, method: str = "banded") -> NewmarkSolver:
    """The (cached) solver of a catenary for a time step: one factorisation per (catenary, dt)."""
    cache = catenary.__dict__.setdefault("_solvers", {})
    key = (float(time_step_s), method)
    if key not in cache:
        cache[key] = NewmarkSolver(catenary, key[0], method=method)
    return cache[key]

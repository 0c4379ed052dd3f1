"""Finite-element model of a simple catenary: geometry, assembly and static equilibrium.

The contact wire and the messenger wire are tensioned Euler–Bernoulli beams (2-node Hermite
elements, :mod:`workbench.catenary.elements`) on one mesh along the line, so that a dropper joins
two nodes at the same abscissa. The model is in the vertical plane: every node has a vertical
displacement and a rotation. Droppers are axial springs between the wires (slack in compression
as an option, handled in the time integration), messenger supports and steady arms are vertical
springs to the ground at the intermediate supports, and both wires are pinned at the first and
last supports (their anchors).

Static equilibrium (the state every dynamic run starts from, and about which the dynamic
displacements are measured) is *designed*, the way a catenary is installed [1, section 2.3]:

1. the contact wire, loaded by its weight and its clamps, is held at the designed height minus
   the designed pre-sag at every dropper (and at its anchors); the reactions there are the
   dropper tensions. By default the steady arms carry no static vertical force: a registration
   arm is hinged and positions the wire sideways; its vertical spring acts only on the dynamic
   displacement, and the wire hangs a few millimetres below the design height at a support
   (``steady_arms_hold_design_height=True`` holds it there instead, the arm carrying the force);
2. the messenger wire, loaded by its weight, its clamps and the dropper tensions, is held at the
   support height (contact-wire height + encumbrance) at every support; the reactions there are
   the support forces;
3. dropper length = messenger height − contact-wire height at each dropper.
Dropper masses depend on their lengths, so steps 1–3 are repeated until the lengths settle.
By construction this state is an exact equilibrium of the linear model under gravity, so the
dynamic equations carry no gravity and no pre-load, except the dropper tensions needed to know
when a dropper goes slack.

References
----------
.. [1] Kiessling F., Puschmann R., Schmieder A., Schneider E., *Contact Lines for Electric
   Railways*, 3rd ed., Publicis 2018.
.. [2] EN 50318:2002, *Railway applications – Current collection systems – Validation of
   simulation of the dynamic interaction between pantograph and overhead contact line*.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from workbench.catenary import elements
from workbench.catenary.parameter_sets import CatenaryParameters, ParameterSet, load_parameter_set
from workbench.errors import InputError

__all__ = ["Catenary", "StaticState"]

# DOF layout of the full model: node i has (contact w, contact theta, messenger w, messenger theta)
_CW_W, _CW_T, _MW_W, _MW_T = 0, 1, 2, 3
_DOFS_PER_NODE = 4


@dataclass(frozen=True)
class StaticState:
    """The designed static equilibrium under gravity.

    Attributes
    ----------
    contact_wire_height_m, contact_wire_slope : numpy.ndarray
        Contact-wire height [m] and slope [-] at every node.
    messenger_height_m, messenger_slope : numpy.ndarray
        Messenger-wire height [m] and slope [-] at every node.
    dropper_length_m : numpy.ndarray
        Length of every dropper [m].
    dropper_tension_N : numpy.ndarray
        Static tension of every dropper [N] (> 0).
    messenger_support_reaction_N : numpy.ndarray
        Upward force of every support on the messenger wire, anchors included [N].
    contact_wire_anchor_reaction_N : numpy.ndarray
        Upward force of the two anchors on the contact wire [N].
    steady_arm_reaction_N : numpy.ndarray
        Static upward force of each intermediate steady arm on the contact wire [N] (zero unless
        the steady arms hold the wire at its designed height).
    total_weight_N : float
        Weight of wires, droppers and clamps [N].
    """

    contact_wire_height_m: np.ndarray
    contact_wire_slope: np.ndarray
    messenger_height_m: np.ndarray
    messenger_slope: np.ndarray
    dropper_length_m: np.ndarray
    dropper_tension_N: np.ndarray
    messenger_support_reaction_N: np.ndarray
    contact_wire_anchor_reaction_N: np.ndarray
    steady_arm_reaction_N: np.ndarray
    total_weight_N: float


def _mesh(key_points: np.ndarray, element_size_m: float) -> np.ndarray:
    """Nodes: every key point, intervals between them split into equal elements <= the size."""
    nodes = [key_points[:1]]
    for a, b in zip(key_points[:-1], key_points[1:]):
        n = max(1, int(np.ceil((b - a) / element_size_m - 1e-9)))
        nodes.append(np.linspace(a, b, n + 1)[1:])
    return np.concatenate(nodes)


def _assemble(element_matrices: np.ndarray, element_dofs: np.ndarray, n: int) -> sp.csr_matrix:
    """Sum ``(ne, 4, 4)`` element matrices into an ``n x n`` sparse matrix."""
    rows = np.repeat(element_dofs, 4, axis=1).ravel()
    cols = np.tile(element_dofs, (1, 4)).ravel()
    return sp.csr_matrix((element_matrices.ravel(), (rows, cols)), shape=(n, n))


def _assemble_vector(element_vectors: np.ndarray, element_dofs: np.ndarray, n: int) -> np.ndarray:
    out = np.zeros(n)
    np.add.at(out, element_dofs.ravel(), element_vectors.ravel())
    return out


def _solve_prescribed(K: sp.csr_matrix, f: np.ndarray, fixed: np.ndarray, values: np.ndarray):
    """Solve ``K u = f + r`` with ``u[fixed] = values``; ``r`` (reactions) nonzero only there."""
    n = K.shape[0]
    free = np.ones(n, dtype=bool)
    free[fixed] = False
    u = np.zeros(n)
    u[fixed] = values
    Kc = K.tocsc()
    rhs = f[free] - Kc[free][:, fixed] @ values
    u[free] = spla.spsolve(Kc[free][:, free], rhs)
    reactions = K @ u - f
    return u, reactions[fixed]


class Catenary:
    """A meshed catenary with its designed static state and its (reduced) M, K, C matrices.

    Build it with :meth:`from_parameters`. The matrices act on the dynamic displacements (from
    the static state) of the free DOFs; the DOFs fixed at the anchors are removed.

    Attributes
    ----------
    parameters : CatenaryParameters
    element_size_m : float
        Largest element length asked for [m]; actual elements are as long or shorter.
    x_nodes_m : numpy.ndarray
        Node abscissae [m].
    support_positions_m, dropper_positions_m : numpy.ndarray
        Abscissae of the supports (anchors included) and of the droppers [m].
    support_nodes, dropper_nodes : numpy.ndarray
        Node index of each support and dropper.
    dropper_stiffness_N_per_m : numpy.ndarray
        Axial stiffness of each dropper [N/m].
    static : StaticState
    M, K, C : scipy.sparse.csc_matrix
        Mass [kg], stiffness [N/m] and Rayleigh damping [N s/m] on the free DOFs.
    n_dof : int
        Number of free DOFs.
    """

    def __init__(self, parameters: CatenaryParameters, element_size_m: float = 0.25):
        if not (element_size_m > 0 and element_size_m <= parameters.span_length_m):
            raise InputError(
                f"`element_size_m` must be in (0, span_length_m={parameters.span_length_m}] m, got {element_size_m!r}"
            )
        self.parameters = p = parameters
        self.element_size_m = float(element_size_m)
        span = p.span_length_m
        self.support_positions_m = span * np.arange(p.n_spans + 1)
        d_in_span = np.asarray(p.dropper_positions_m, dtype=float)
        self.dropper_positions_m = (span * np.arange(p.n_spans)[:, None] + d_in_span[None, :]).ravel()
        presag = np.tile(np.asarray(p.presag_at_droppers_m, dtype=float), p.n_spans)
        keys = np.unique(np.round(np.concatenate([self.support_positions_m, self.dropper_positions_m]), 9))
        self.x_nodes_m = x = _mesh(keys, self.element_size_m)
        self.n_nodes = n_nodes = x.size
        self.support_nodes = np.searchsorted(x, self.support_positions_m - 1e-9)
        self.dropper_nodes = np.searchsorted(x, self.dropper_positions_m - 1e-9)
        on_nodes = np.allclose(x[self.support_nodes], self.support_positions_m) and np.allclose(
            x[self.dropper_nodes], self.dropper_positions_m
        )
        if not on_nodes:
            raise AssertionError("mesh does not contain the supports and droppers")  # internal invariant
        self.element_lengths_m = lengths = np.diff(x)
        ne = lengths.size
        g = p.gravity_m_per_s2

        # --- per-wire matrices (DOFs w_i = 2i, theta_i = 2i+1) for the static design
        wire_dofs = 2 * np.arange(ne)[:, None] + np.arange(4)[None, :]  # (w_i, theta_i, w_i+1, theta_i+1)
        nw = 2 * n_nodes

        def wire_matrices(w):
            ke = (elements.bending_stiffness(w.bending_stiffness_N_m2, lengths)
                  + elements.geometric_stiffness(w.tension_N, lengths))
            me = elements.consistent_mass(w.mass_per_length_kg_per_m, lengths)
            fe = elements.uniform_load_vector(-w.mass_per_length_kg_per_m * g, lengths)
            return _assemble(ke, wire_dofs, nw), _assemble(me, wire_dofs, nw), _assemble_vector(fe, wire_dofs, nw)

        K_cw, M_cw, f_cw = wire_matrices(p.contact_wire)
        K_mw, M_mw, f_mw = wire_matrices(p.messenger_wire)

        # --- static design (iterate on the length-dependent dropper masses)
        h_cw = p.contact_wire_height_m
        h_mw = h_cw + p.encumbrance_m
        # contact wire held at the droppers, at its anchors and, if the steady arms hold it there, at the
        # intermediate supports; reactions come back in this order
        held_supports = self.support_nodes if p.steady_arms_hold_design_height else self.support_nodes[[0, -1]]
        cw_fixed = np.concatenate([2 * self.dropper_nodes, 2 * held_supports])
        cw_values = np.concatenate([h_cw - presag, np.full(held_supports.size, h_cw)])
        mw_fixed = 2 * self.support_nodes
        mw_values = np.full(mw_fixed.size, h_mw)
        nd = self.dropper_nodes.size
        dropper_length = np.full(nd, p.encumbrance_m)
        for _ in range(50):
            dropper_mass = p.dropper_mass_per_length_kg_per_m * dropper_length
            f_c = f_cw.copy()
            f_c[2 * self.dropper_nodes] -= (p.dropper_clamp_mass_contact_kg + 0.5 * dropper_mass) * g
            z_cw, r_cw = _solve_prescribed(K_cw, f_c, cw_fixed, cw_values)
            tension = r_cw[:nd]
            f_m = f_mw.copy()
            f_m[2 * self.dropper_nodes] -= (p.dropper_clamp_mass_messenger_kg + 0.5 * dropper_mass) * g + tension
            z_mw, r_mw = _solve_prescribed(K_mw, f_m, mw_fixed, mw_values)
            new_length = z_mw[2 * self.dropper_nodes] - z_cw[2 * self.dropper_nodes]
            converged = np.max(np.abs(new_length - dropper_length)) < 1e-10
            dropper_length = new_length
            if converged:
                break
        if np.any(tension <= 0):
            j = int(np.argmin(tension))
            raise InputError(
                f"static design gives a dropper in compression (dropper {j} at x={self.dropper_positions_m[j]} m, "
                f"tension {tension[j]:.3g} N): the pre-sag {presag[j]} m cannot be held by droppers"
            )
        if np.any(dropper_length <= 0):
            j = int(np.argmin(dropper_length))
            raise InputError(
                f"static design gives a dropper of length {dropper_length[j]:.3g} m "
                f"at x={self.dropper_positions_m[j]} m: "
                f"the encumbrance {p.encumbrance_m} m is too small for the messenger's sag"
            )
        total_weight = (
            (p.contact_wire.mass_per_length_kg_per_m + p.messenger_wire.mass_per_length_kg_per_m) * g * p.length_m
            + nd * (p.dropper_clamp_mass_contact_kg + p.dropper_clamp_mass_messenger_kg) * g
            + float(np.sum(p.dropper_mass_per_length_kg_per_m * dropper_length)) * g
        )
        self.static = StaticState(
            contact_wire_height_m=z_cw[0::2],
            contact_wire_slope=z_cw[1::2],
            messenger_height_m=z_mw[0::2],
            messenger_slope=z_mw[1::2],
            dropper_length_m=dropper_length,
            dropper_tension_N=tension,
            messenger_support_reaction_N=r_mw,
            contact_wire_anchor_reaction_N=r_cw[[nd, -1]],
            steady_arm_reaction_N=(r_cw[nd + 1 : -1] if p.steady_arms_hold_design_height
                                   else np.zeros(self.support_nodes.size - 2)),
            total_weight_N=total_weight,
        )
        if p.dropper_stiffness_N_per_m is not None:
            self.dropper_stiffness_N_per_m = np.full(nd, float(p.dropper_stiffness_N_per_m))
        else:
            self.dropper_stiffness_N_per_m = p.dropper_axial_rigidity_N / dropper_length

        # --- full dynamic model: interleave both wires' DOFs by node (small bandwidth)
        n_full = _DOFS_PER_NODE * n_nodes
        to_full_cw = np.empty(nw, dtype=int)
        to_full_cw[0::2] = _DOFS_PER_NODE * np.arange(n_nodes) + _CW_W
        to_full_cw[1::2] = _DOFS_PER_NODE * np.arange(n_nodes) + _CW_T
        to_full_mw = to_full_cw + (_MW_W - _CW_W)

        def embed(A, to_full):
            A = A.tocoo()
            return sp.coo_matrix((A.data, (to_full[A.row], to_full[A.col])), shape=(n_full, n_full))

        K = embed(K_cw, to_full_cw) + embed(K_mw, to_full_mw)
        M = embed(M_cw, to_full_cw) + embed(M_mw, to_full_mw)
        cw_w = _DOFS_PER_NODE * np.arange(n_nodes) + _CW_W
        mw_w = _DOFS_PER_NODE * np.arange(n_nodes) + _MW_W
        # droppers: spring k between messenger node and contact node
        dc, dm, kd = cw_w[self.dropper_nodes], mw_w[self.dropper_nodes], self.dropper_stiffness_N_per_m
        rows = np.concatenate([dc, dm, dc, dm])
        cols = np.concatenate([dc, dm, dm, dc])
        vals = np.concatenate([kd, kd, -kd, -kd])
        K = K + sp.coo_matrix((vals, (rows, cols)), shape=(n_full, n_full))
        inner = self.support_nodes[1:-1]
        diag_k = np.zeros(n_full)
        diag_k[mw_w[inner]] += p.messenger_support_stiffness_N_per_m
        diag_k[cw_w[inner]] += p.steady_arm_stiffness_N_per_m
        diag_m = np.zeros(n_full)
        diag_m[cw_w[inner]] += p.steady_arm_mass_kg
        dropper_mass = p.dropper_mass_per_length_kg_per_m * dropper_length
        diag_m[dc] += p.dropper_clamp_mass_contact_kg + 0.5 * dropper_mass
        diag_m[dm] += p.dropper_clamp_mass_messenger_kg + 0.5 * dropper_mass
        K = (K + sp.diags(diag_k)).tocsr()
        M = (M + sp.diags(diag_m)).tocsr()

        fixed = np.array([cw_w[0], cw_w[-1], mw_w[0], mw_w[-1]])
        free = np.ones(n_full, dtype=bool)
        free[fixed] = False
        self.full_to_reduced = np.full(n_full, -1, dtype=int)
        self.full_to_reduced[free] = np.arange(int(free.sum()))
        self.n_dof = int(free.sum())
        self.K = K[free][:, free].tocsc()
        self.M = M[free][:, free].tocsc()
        self.C = (p.rayleigh_alpha_per_s * self.M + p.rayleigh_beta_s * self.K).tocsc()
        # reduced DOF indices used by the dynamics
        self.contact_w_dofs = self.full_to_reduced[cw_w]  # -1 at the anchors
        self.messenger_w_dofs = self.full_to_reduced[mw_w]
        self.dropper_contact_dofs = self.full_to_reduced[dc]
        self.dropper_messenger_dofs = self.full_to_reduced[dm]
        self.support_contact_dofs = self.full_to_reduced[cw_w[self.support_nodes]]  # -1 at the anchors
        self._to_full_cw = to_full_cw
        self._static_lu = None

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_parameters(
        cls, parameters: CatenaryParameters | ParameterSet | str, *, element_size_m: float = 0.25, **overrides
    ) -> "Catenary":
        """Build a catenary from a parameter set.

        Parameters
        ----------
        parameters : CatenaryParameters, ParameterSet or str
            Typed parameters, a loaded set, or the name of a shipped set (``"en50318"``).
        element_size_m : float, optional
            Largest element length [m] (default 0.25 m).
        **overrides
            Catenary parameters to change (e.g. ``dropper_slack=False``); unknown names are refused.

        Returns
        -------
        Catenary
        """
        if isinstance(parameters, str):
            parameters = load_parameter_set(parameters)
        if isinstance(parameters, ParameterSet):
            parameters = parameters.catenary
        if overrides:
            parameters = parameters.replace(**overrides)
        return cls(parameters, element_size_m=element_size_m)

    # ------------------------------------------------------------------ geometry helpers
    @property
    def length_m(self) -> float:
        """Length of the modelled line [m]."""
        return float(self.x_nodes_m[-1])

    def locate(self, x_m):
        """Element and local coordinate of abscissae along the line.

        Parameters
        ----------
        x_m : array_like
            Abscissae in ``[0, length_m]`` [m].

        Returns
        -------
        element : numpy.ndarray of int
        xi : numpy.ndarray
            Local coordinate in the element [-].
        """
        x = np.atleast_1d(np.asarray(x_m, dtype=float))
        if np.any(x < -1e-9) or np.any(x > self.length_m + 1e-9):
            raise InputError(f"abscissa outside the line [0, {self.length_m}] m: got min {x.min()}, max {x.max()}")
        e = np.clip(np.searchsorted(self.x_nodes_m, x, side="right") - 1, 0, self.element_lengths_m.size - 1)
        xi = np.clip((x - self.x_nodes_m[e]) / self.element_lengths_m[e], 0.0, 1.0)
        return e, xi

    def contact_interpolation(self, x_m):
        """Reduced DOFs and Hermite weights giving the contact-wire displacement at ``x``.

        Parameters
        ----------
        x_m : array_like
            Abscissae [m], shape ``(n,)``.

        Returns
        -------
        dofs : numpy.ndarray of int, shape (n, 4)
            Reduced DOF indices of the element's ``(w1, theta1, w2, theta2)``; fixed DOFs point
            to index 0 with weight 0.
        weights : numpy.ndarray, shape (n, 4)
            Shape-function values: ``w(x) = sum(weights * u[dofs])`` [m].
        """
        e, xi = self.locate(x_m)
        N = elements.hermite_shape_functions(xi, self.element_lengths_m[e])
        full = np.stack(
            [
                _DOFS_PER_NODE * e + _CW_W,
                _DOFS_PER_NODE * e + _CW_T,
                _DOFS_PER_NODE * (e + 1) + _CW_W,
                _DOFS_PER_NODE * (e + 1) + _CW_T,
            ],
            axis=1,
        )
        red = self.full_to_reduced[full]
        N = np.where(red >= 0, N, 0.0)
        return np.where(red >= 0, red, 0), N

    def contact_wire_static_height(self, x_m) -> np.ndarray:
        """Static contact-wire height at ``x`` (Hermite interpolation of the static state) [m]."""
        e, xi = self.locate(x_m)
        N = elements.hermite_shape_functions(xi, self.element_lengths_m[e])
        s = self.static
        vals = np.stack(
            [s.contact_wire_height_m[e], s.contact_wire_slope[e],
             s.contact_wire_height_m[e + 1], s.contact_wire_slope[e + 1]],
            axis=1,
        )
        return np.sum(N * vals, axis=1)

    def static_elasticity(self, x_m) -> np.ndarray:
        """Static uplift of the contact wire per unit upward force at ``x`` [m/N].

        Parameters
        ----------
        x_m : array_like
            Abscissae [m].

        Returns
        -------
        numpy.ndarray
            Compliance ``w(x) / F`` with linear droppers [m/N].
        """
        if self._static_lu is None:
            self._static_lu = spla.splu(self.K)
        dofs, N = self.contact_interpolation(x_m)
        B = np.zeros((self.n_dof, dofs.shape[0]))
        np.add.at(B, (dofs, np.arange(dofs.shape[0])[:, None]), N)
        U = self._static_lu.solve(B)
        return np.sum(N * U[dofs, np.arange(dofs.shape[0])[:, None]], axis=1)

    def summary(self) -> dict:
        """Key figures of the model (for reports)."""
        p = self.parameters
        s = self.static
        mid = self.contact_wire_static_height(self.support_positions_m[:-1] + 0.5 * p.span_length_m)
        return {
            "spans": p.n_spans,
            "span_length_m": p.span_length_m,
            "nodes": self.n_nodes,
            "free_dofs": self.n_dof,
            "element_size_m": float(self.element_lengths_m.max()),
            "contact_wire_wave_speed_kmh": 3.6 * p.contact_wire.wave_speed_m_per_s,
            "messenger_sag_m": float(p.contact_wire_height_m + p.encumbrance_m - s.messenger_height_m.min()),
            "dropper_length_min_m": float(s.dropper_length_m.min()),
            "dropper_length_max_m": float(s.dropper_length_m.max()),
            "dropper_tension_min_N": float(s.dropper_tension_N.min()),
            "dropper_tension_max_N": float(s.dropper_tension_N.max()),
            "contact_wire_height_at_mid_span_m": float(np.median(mid)),
            "total_weight_N": s.total_weight_N,
        }

"""The damper as a force element inside another simulation (pantograph, catenary runs).

A :class:`DamperStepper` keeps the chamber pressures of every design and advances them one
implicit (backward Euler) step at a time for displacements and velocities that the host model
supplies, one per design. The same equations as :func:`workbench.damper.simulate`: two chambers
with their check valves (the default ``dynamic`` model) or the paper's single pressure; the host's
time step sets the accuracy of the compressibility lag (use ``dt <= 1 ms`` to resolve it, or
``dynamic=False`` for the quasi-static single-pressure force).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from workbench.damper import chambers, lanes, model, orifices, solvers, vmath
from workbench.damper.design import DamperDesigns
from workbench.damper.linear import LinearDampers
from workbench.damper.simulate import DEFAULT_FRICTION_VELOCITY

# For compiled host models (the pantograph's kernel, workbench.pantograph.compiled) that advance one
# design through time in a numba loop: the two-chamber step of one design, the same code as
# chambers.pressure_step's (the module docstring of workbench.damper.chambers gives the equations).

@numba.njit(cache=True, error_model="numpy")
def rod_span(positions, diameters, partial, cd1, outlet_area, d0_area, literal, c):
    """(lo, hi, k_open, k_covered): the rod path's ``Cd1 A`` [m^2] (eqs. 12-13 less d0) is
    ``k_open`` for x < lo [m] and ``k_covered`` for x > hi [m] (:func:`rod_coefficient` between):
    constants of a design a host computes once. Arguments as :func:`rod_coefficient`."""
    lo, hi = orifices._hole_span(positions, diameters)
    k_open = chambers._rod_coefficient(lo - 1.0, positions, diameters, partial, cd1, outlet_area, d0_area, literal, c)
    k_covered = chambers._rod_coefficient(hi + 1.0, positions, diameters, partial, cd1, outlet_area, d0_area, literal,
                                          c)
    return lo, hi, k_open, k_covered


@numba.njit(cache=True, error_model="numpy")
def rod_coefficient(x, positions, diameters, partial, cd1, outlet_area, d0_area, literal, c):
    """``Cd1 A`` [m^2] of one design's rod path at displacement ``x`` [m]: the holes ``positions``,
    ``diameters`` [m] (1-D), ``partial`` coverage law, ``cd1`` [-], ``outlet_area`` and ``d0_area``
    [m^2], ``literal`` network, ``c`` the design's constants row (model.design_constants)."""
    return chambers._rod_coefficient(x, positions, diameters, partial, cd1, outlet_area, d0_area, literal, c)


@numba.njit(cache=True, error_model="numpy")
def step_design(pe_prev, pc_prev, pe_guess, pc_guess, x, v, friction_sign, k_rod, c, dt):
    """One backward-Euler step of one design's two chambers from (pe_prev, pc_prev) [Pa gauge] to
    displacement ``x`` [m] and velocity ``v`` [m/s], the rod path ``k_rod`` [m^2] at x, the friction
    sign [-], constants ``c``, step ``dt`` [s]; Newton from the guesses [Pa gauge] (a host iterating
    on its step passes its last pass's pressures). Returns (P_e, P_c [Pa gauge], F [N], converged)."""
    return chambers._step_one(pe_prev, pc_prev, pe_guess, pc_guess, x, v, friction_sign, k_rod, c, dt)


# The same step for LANES designs at once, for compiled hosts that keep designs in the vector unit's
# lanes (workbench.pantograph.lanes): the Newton iteration in lockstep of workbench.damper.lanes (the
# laws with vmath's exp and log, branches as selects), a lane that leaves the lockstep solved again
# by step_design. Inline: the host's loops over the lanes vectorise with these in them.
LANES = lanes.LANES
#: fastmath flags of a host kernel that inlines the lane functions (those of workbench.damper.lanes)
LANES_FASTMATH = vmath.FASTMATH | {"arcp"}
_Z_HE, _Z_HC, _Z_CUR_E, _Z_CUR_C, _Z_KROD = lanes._Z_HE, lanes._Z_HC, lanes._Z_CUR_E, lanes._Z_CUR_C, lanes._Z_KROD
_Z_PE, _Z_PC, _Z_M0, _Z_EVALS, _Z_STATE = lanes._Z_PE, lanes._Z_PC, lanes._Z_M0, lanes._Z_EVALS, lanes._Z_STATE
_FLOOR, _P0, _A_ANN, _A_BORE, _FRIC = chambers._FLOOR, chambers._P0, chambers._A_ANN, chambers._A_BORE, chambers._FRIC


_Z_X, _Z_V = lanes._ROWS, lanes._ROWS + 1  # each lane's displacement and velocity, after lanes' own rows


@numba.njit(cache=True)
def lanes_workspace():
    """Scratch rows of :func:`step_lanes` for one group of ``LANES`` designs (one array: LLVM sees
    that its rows do not overlap)."""
    return np.zeros((lanes._ROWS + 2, LANES))


@numba.njit(inline="always", fastmath=LANES_FASTMATH, error_model="numpy")
def start_step_lanes(work, C, L, pe_prev, pc_prev):
    """The history terms of a step from (pe_prev, pc_prev) [Pa gauge] (LANES,), one per lane of the
    ``L`` lanes; ``C`` (constants, LANES) the lanes' constant rows as columns. Once per step: every
    :func:`step_lanes` of that step (a host's fixed-point passes) starts from them."""
    for k in range(L):
        c = C[:, k]
        fl = c[_FLOOR]
        work[_Z_HE, k] = lanes._storage((pe_prev[k] if pe_prev[k] > fl else fl) + c[_P0], c)
        work[_Z_HC, k] = lanes._storage((pc_prev[k] if pc_prev[k] > fl else fl) + c[_P0], c)


@numba.njit(inline="always", fastmath=LANES_FASTMATH, error_model="numpy")
def step_lanes(work, C, L, pe_prev, pc_prev, pe, pc, x, v, friction_sign, k_rod, dt, live, F, ok):
    """:func:`step_design` for the ``L`` lanes where ``live`` is True (the others keep their values):
    from (pe_prev, pc_prev) [Pa gauge] (whose :func:`start_step_lanes` is in ``work``) to ``x`` [m],
    ``v`` [m/s], the rod path ``k_rod`` [m^2], the friction sign [-], step ``dt`` [s]; Newton from
    (pe, pc) [Pa gauge], which the step's P_e and P_c replace; ``F`` [N] and ``ok`` written. Arrays
    (LANES,); ``C`` (constants, LANES). Returns the number of lanes solved by :func:`step_design`."""
    for k in range(L):
        c = C[:, k]
        fl = c[_FLOOR]
        work[_Z_CUR_E, k] = pe[k] if pe[k] > fl else fl
        work[_Z_CUR_C, k] = pc[k] if pc[k] > fl else fl
        work[_Z_KROD, k] = k_rod[k]
        work[_Z_M0, k] = math.inf
        work[_Z_EVALS, k] = 0.0
        work[_Z_STATE, k] = 0.0 if live[k] else 1.0
        work[_Z_X, k] = x[k]
        work[_Z_V, k] = v[k]
    for _ in range(lanes._LOCKSTEP_ITER):
        for k in range(L):  # vectorised: the laws inline, the branches selects
            lanes._newton_iteration(work, C[:, k], k, work[_Z_X, k], work[_Z_V, k], 1.0, dt)
        busy = 0
        for k in range(L):
            busy += work[_Z_STATE, k] == 0.0
        if busy == 0:
            break
    scalar = 0
    for k in range(L):
        if not live[k]:
            continue
        if work[_Z_STATE, k] == 1.0:
            c = C[:, k]
            a, b = work[_Z_PE, k], work[_Z_PC, k]
            f = c[_A_ANN] * a - c[_A_BORE] * b + c[_FRIC] * friction_sign[k]
            pe[k], pc[k], F[k], ok[k] = a, b, f, math.isfinite(f)
        else:  # left the lockstep: the scalar step with line search (and Gauss-Seidel behind it)
            pe[k], pc[k], F[k], ok[k] = step_design(pe_prev[k], pc_prev[k], pe[k], pc[k], x[k], v[k],
                                                    friction_sign[k], k_rod[k], C[:, k], dt)
            scalar += 1
    return scalar


class DamperStepper:
    """Advance the pressure of ``n`` dampers step by step; ``force`` is positive in tension.

    Parameters
    ----------
    designs : DamperDesigns or LinearDampers (n designs)
    dynamic : keep the oil-compressibility storage (True) or solve quasi-statically (False)
    friction_velocity : [m/s] tanh regularisation of the friction sign
    two_chambers : with ``dynamic``, the two-chamber model (the default of
        :func:`workbench.damper.simulate`); False: the paper's single pressure

    Attributes
    ----------
    pressure : [Pa gauge] the higher chamber pressure of each design (the single pressure)
    pressure_extension, pressure_compression : [Pa gauge] each chamber's (two chambers)
    """

    def __init__(self, designs: DamperDesigns | LinearDampers, *, dynamic: bool = True,
                 friction_velocity: float = DEFAULT_FRICTION_VELOCITY, two_chambers: bool = True):
        self.designs = designs
        self.dynamic = dynamic
        self.two_chambers = bool(two_chambers and dynamic)
        self.friction_velocity = friction_velocity
        self.n = len(designs)
        self.pressure = np.zeros(self.n)
        self.pressure_extension = np.zeros(self.n)
        self.pressure_compression = np.zeros(self.n)
        self.converged = np.ones(self.n, dtype=bool)
        if isinstance(designs, DamperDesigns):
            self._consts = model.design_constants(designs)
            self._d0_area = orifices.circle_area(designs.params["d0"])
            # the two-chamber step's per-design arrays, made once: a host calls force() every pass of
            # every step (tens of thousands of calls), where building them cost ~90 % of a call
            f = lambda a: np.require(a, float, ("C", "W"))  # noqa: E731  writable: read-only compiles again
            self._holes = (f(designs.inlet_positions), f(designs.inlet_diameters), f(designs.outlet_area),
                           f(self._d0_area), f(designs.params["Cd1"]), designs.shielding == "partial",
                           designs.flow_network == "literal", f(self._consts))

    def reset(self) -> None:
        self.pressure[:] = 0.0
        self.pressure_extension[:] = 0.0
        self.pressure_compression[:] = 0.0
        self.converged[:] = True

    def _per_design(self, a) -> np.ndarray:
        """``a`` as a contiguous float array of shape (n,) (a scalar is broadcast)."""
        if isinstance(a, np.ndarray) and a.shape == (self.n,) and a.dtype == np.float64 and a.flags.c_contiguous:
            return a
        return np.ascontiguousarray(np.broadcast_to(np.asarray(a, float), (self.n,)))

    def _k_ext(self, x: np.ndarray) -> np.ndarray:
        ds = self.designs
        k = orifices.extension_coefficients(np.zeros(1), ds.inlet_positions - x[:, None], ds.inlet_diameters,
                                            ds.outlet_area, self._d0_area, ds.params["Cd1"], ds.shielding,
                                            ds.flow_network)
        return k[:, 0]

    def force(self, x, v, dt: float, *, commit: bool = True) -> np.ndarray:
        """Force [N] of each design at the end of a step of length ``dt`` [s] to (x, v), shape (n,).

        ``commit=False`` evaluates without advancing the stored pressure (for iterations of an
        implicit host integrator).
        """
        x, v = self._per_design(x), self._per_design(v)
        if isinstance(self.designs, LinearDampers):
            return self.designs.force(v[:, None])[:, 0]
        if self.two_chambers:
            n = self.n
            pe, pc, F, ok = np.empty(n), np.empty(n), np.empty(n), np.empty(n, np.bool_)
            # chambers.pressure_step's kernel, on the arrays made once
            chambers._step_all(self.pressure_extension, self.pressure_compression, x, v,
                               np.tanh(v / self.friction_velocity), *self._holes, float(dt), pe, pc, F, ok)
            if commit:
                self.pressure_extension, self.pressure_compression = pe, pc
                self.pressure = np.maximum(pe, pc)
                self.converged &= ok
            return F
        # shifting the holes by -x and evaluating at 0 gives each design its own displacement
        k = self._k_ext(x)
        P, ok = solvers.pressure_step(self.pressure, x, v, k, self._consts, dt if self.dynamic else 0.0)
        if commit:
            self.pressure = P
            self.converged &= ok
        return model.force(self.designs, v[:, None], P[:, None], self.friction_velocity)[:, 0]

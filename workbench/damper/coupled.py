"""The damper as a force element inside another simulation (pantograph, catenary runs).

A :class:`DamperStepper` keeps the chamber pressures of every design and advances them one
implicit (backward Euler) step at a time for displacements and velocities that the host model
supplies, one per design. The same equations as :func:`workbench.damper.simulate`: two chambers
with their check valves (the default ``dynamic`` model) or the paper's single pressure; the host's
time step sets the accuracy of the compressibility lag (use ``dt <= 1 ms`` to resolve it, or
``dynamic=False`` for the quasi-static single-pressure force).
"""

from __future__ import annotations

import numba
import numpy as np

from workbench.damper import chambers, model, orifices, solvers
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
            f = lambda a: np.ascontiguousarray(a, dtype=float)  # noqa: E731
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

"""Lumped-mass pantographs for pantograph–catenary runs, batched over designs.

The interface (what the dynamics need from a pantograph)
--------------------------------------------------------
A pantograph is a **chain of point masses moving vertically**, index 0 the collector head (the
only mass touching the contact wire) and index ``n-1`` the lowest (lower frame), with:

* ``masses_kg[i]`` — mass ``i`` [kg];
* ``stiffnesses_N_per_m[i]`` and ``dampings_N_s_per_m[i]`` — a linear spring and a linear damper
  between mass ``i`` and mass ``i+1``; the last pair (``i = n-1``) joins the lowest mass to the
  ground (the car roof, which does not move);
* ``uplift_forces_N[i]`` — a constant upward force on mass ``i`` [N] (static uplift of the
  raising system plus, if wanted, the mean aerodynamic force at the run's speed); the weights of
  the masses are taken as already balanced (the uplift is net of them);
* ``lower_frame_damping_force`` — optional **nonlinear lower-frame damping element** in parallel
  with the last (lowest-mass-to-ground) spring and damper: a callable
  ``lower_frame_damping_force(velocity) -> force`` that takes the upward velocity of the lowest
  mass [m/s] as an array of shape ``(n_variants,)`` and returns, vectorised, the damping force
  [N] of shape ``(n_variants,)`` *with the sign convention of a linear damper* (``F = c v`` for a
  linear one): the force on the lowest mass is ``-F``. It is evaluated implicitly, at the end of
  each time step, by secant iterations on ``F(v(F_guess)) - F_guess`` from the previous step's
  force (a linear law of any stiffness converges in two; ``simulate_passage`` warns when a law
  does not converge within its tolerance). Examples: the conventional damper that acts only in
  extension — lowering the frame extends it — ``lambda v: c * np.minimum(v, 0.0)``; a hydraulic
  damper's force law ``damper_force(x_dot)`` mapped through the lever ratio
  ``r = dx_damper/dy_lowest`` at the working height: ``lambda v: r * damper_force(r * v)`` (the
  equivalent linear damping is then ``C r^2``). Set the last entry of ``dampings_N_s_per_m`` to
  zero when the callable replaces the linear lower-frame damper. A damper with a state (a
  hydraulic chamber pressure, its stroke) may also have a method ``end_step(velocity)``: it is
  called once per time step with the settled velocity, after the iterations, to advance the
  state; the calls of ``lower_frame_damping_force`` within the step must not change it.

Coordinates: ``y[i]`` is the upward displacement of mass ``i`` [m], zero for all masses when the
head is at the designed contact-wire height and every spring is at rest. The contact force acts
downwards on the head and upwards on the wire.

Every array has a leading **variant axis** (``n_variants`` designs run side by side against the
same catenary, sharing its factorisation); build single designs with :meth:`LumpedPantograph.chain`
and batches with :meth:`LumpedPantograph.stack`.

References
----------
.. [1] EN 50318:2002, reference two-mass pantograph, as held in two secondary sources (see the
   parameter file ``parameters/en50318.yaml``).
.. [2] Bruni S. et al., "The results of the pantograph–catenary interaction benchmark", Vehicle
   System Dynamics 53(3) (2015) 412–435.
.. [3] EN 50367:2012, mean contact-force curve for AC lines, ``Fm = 0.00097 v^2 + 70`` N.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from workbench.errors import InputError, unknown_name_message

__all__ = ["LumpedPantograph", "UPLIFT_LAWS", "en50367_ac_mean_force", "reference_pantograph"]


def en50367_ac_mean_force(speed_kmh):
    """EN 50367 mean contact force for AC lines (upper curve), ``0.00097 v^2 + 70`` [N].

    Parameters
    ----------
    speed_kmh : array_like
        Train speed [km/h].

    Returns
    -------
    numpy.ndarray or float
        Mean contact force [N] [3].
    """
    v = np.asarray(speed_kmh, dtype=float)
    return 0.00097 * v**2 + 70.0


#: Named uplift laws ``speed_kmh -> force [N]`` usable in parameter files.
UPLIFT_LAWS: dict[str, Callable] = {"en50367_ac_upper": en50367_ac_mean_force}


@dataclass(frozen=True, eq=False)
class LumpedPantograph:
    """A batch of lumped-mass chain pantographs (see the module docstring for the interface).

    Attributes
    ----------
    masses_kg, stiffnesses_N_per_m, dampings_N_s_per_m, uplift_forces_N : numpy.ndarray
        Shape ``(n_variants, n_masses)``, head first.
    lower_frame_damping_force : callable or None
        ``f(velocity (n_variants,)) -> force (n_variants,)`` [m/s -> N], force on the lowest mass
        is ``-f``.
    names : tuple of str
        One name per variant.
    """

    masses_kg: np.ndarray
    stiffnesses_N_per_m: np.ndarray
    dampings_N_s_per_m: np.ndarray
    uplift_forces_N: np.ndarray
    lower_frame_damping_force: Callable | None = None
    names: tuple = ()

    def __post_init__(self):
        arrays = {}
        for name in ("masses_kg", "stiffnesses_N_per_m", "dampings_N_s_per_m", "uplift_forces_N"):
            a = np.array(getattr(self, name), dtype=float)
            if a.ndim == 1:
                a = a[None, :]
            if a.ndim != 2:
                raise InputError(f"`{name}` must be (n_variants, n_masses), got shape {a.shape}")
            arrays[name] = a
        shape = np.broadcast_shapes(*(a.shape for a in arrays.values()))
        for name, a in arrays.items():
            a = np.broadcast_to(a, shape).copy()
            a.setflags(write=False)
            object.__setattr__(self, name, a)
        if np.any(self.masses_kg <= 0):
            raise InputError(f"`masses_kg` must be > 0, got {self.masses_kg.tolist()}")
        if np.any(self.stiffnesses_N_per_m[:, :-1] <= 0):
            raise InputError(
                f"`stiffnesses_N_per_m` between masses must be > 0, got {self.stiffnesses_N_per_m.tolist()}")
        if np.any(self.stiffnesses_N_per_m[:, -1] < 0) or np.any(self.dampings_N_s_per_m < 0):
            raise InputError(
                f"stiffnesses and dampings must be >= 0, got {self.stiffnesses_N_per_m.tolist()}, "
                f"{self.dampings_N_s_per_m.tolist()}"
            )
        names = tuple(self.names) if self.names else tuple(f"variant {i}" for i in range(shape[0]))
        if len(names) != shape[0]:
            raise InputError(f"`names` needs {shape[0]} entries, got {len(names)}: {names!r}")
        object.__setattr__(self, "names", names)
        if self.lower_frame_damping_force is not None and not callable(self.lower_frame_damping_force):
            raise InputError(f"`lower_frame_damping_force` must be callable, got {self.lower_frame_damping_force!r}")

    # ------------------------------------------------------------------ construction
    @classmethod
    def chain(
        cls,
        masses_kg,
        stiffnesses_N_per_m,
        dampings_N_s_per_m,
        uplift_force_N,
        *,
        uplift_on: str = "lowest",
        lower_frame_damping_force: Callable | None = None,
        names=None,
    ) -> "LumpedPantograph":
        """A chain pantograph (or a batch) with one constant uplift force.

        Parameters
        ----------
        masses_kg, stiffnesses_N_per_m, dampings_N_s_per_m : array_like
            ``(n_masses,)`` or ``(n_variants, n_masses)``, head first [kg], [N/m], [N s/m].
        uplift_force_N : float or array_like
            Upward force [N], scalar or ``(n_variants,)``.
        uplift_on : {"lowest", "head"}
            The mass the uplift acts on.
        lower_frame_damping_force : callable, optional
            Nonlinear lower-frame damping (see the module docstring).
        names : sequence of str, optional
            Variant names.
        """
        m = np.atleast_2d(np.asarray(masses_kg, dtype=float))
        k = np.atleast_2d(np.asarray(stiffnesses_N_per_m, dtype=float))
        c = np.atleast_2d(np.asarray(dampings_N_s_per_m, dtype=float))
        n = m.shape[1]
        if k.shape[-1] != n or c.shape[-1] != n:
            raise InputError(f"need one stiffness and one damping per mass: masses {m.shape}, "
                             f"stiffnesses {k.shape}, dampings {c.shape}")
        n_var = max(m.shape[0], k.shape[0], c.shape[0], np.size(uplift_force_N))
        F = np.broadcast_to(np.asarray(uplift_force_N, dtype=float).reshape(-1), (n_var,))
        f = np.zeros((n_var, n))
        if uplift_on == "lowest":
            f[:, -1] = F
        elif uplift_on == "head":
            f[:, 0] = F
        else:
            raise InputError(unknown_name_message("uplift position", str(uplift_on), ["lowest", "head"]))
        return cls(m, k, c, f, lower_frame_damping_force, tuple(names) if names is not None else ())

    @classmethod
    def stack(cls, pantographs) -> "LumpedPantograph":
        """Join pantographs with the same number of masses into one batch.

        A nonlinear lower-frame damping callable can only be kept if all share the same one.
        """
        pantographs = list(pantographs)
        if not pantographs:
            raise InputError("`stack` needs at least one pantograph")
        n = {p.n_masses for p in pantographs}
        if len(n) != 1:
            raise InputError(f"cannot stack pantographs with different numbers of masses: {sorted(n)}")
        cbs = {id(p.lower_frame_damping_force) for p in pantographs}
        if len(cbs) != 1:
            raise InputError("cannot stack pantographs with different `lower_frame_damping_force` callables; "
                             "use one vectorised callable")
        return cls(
            np.concatenate([p.masses_kg for p in pantographs]),
            np.concatenate([p.stiffnesses_N_per_m for p in pantographs]),
            np.concatenate([p.dampings_N_s_per_m for p in pantographs]),
            np.concatenate([p.uplift_forces_N for p in pantographs]),
            pantographs[0].lower_frame_damping_force,
            sum((p.names for p in pantographs), ()),
        )

    # ------------------------------------------------------------------ properties
    @property
    def n_variants(self) -> int:
        return self.masses_kg.shape[0]

    @property
    def n_masses(self) -> int:
        return self.masses_kg.shape[1]

    @property
    def total_uplift_N(self) -> np.ndarray:
        """Sum of the constant uplift forces of each variant [N]."""
        return self.uplift_forces_N.sum(axis=1)

    def matrices(self):
        """Mass, damping and stiffness matrices of the chain, each ``(n_variants, n, n)``.

        Returns
        -------
        M, C, K : numpy.ndarray
            [kg], [N s/m], [N/m]; linear dampers only (the nonlinear element is separate).
        """
        V, n = self.masses_kg.shape
        M = np.zeros((V, n, n))
        idx = np.arange(n)
        M[:, idx, idx] = self.masses_kg

        def chain_matrix(values):
            A = np.zeros((V, n, n))
            A[:, idx, idx] += values
            A[:, idx[1:], idx[1:]] += values[:, :-1]
            A[:, idx[:-1], idx[1:]] -= values[:, :-1]
            A[:, idx[1:], idx[:-1]] -= values[:, :-1]
            return A

        return M, chain_matrix(self.dampings_N_s_per_m), chain_matrix(self.stiffnesses_N_per_m)

    def variant(self, i: int) -> "LumpedPantograph":
        """One variant as a batch of one (a nonlinear callable is not sliced: it is dropped)."""
        return LumpedPantograph(
            self.masses_kg[i : i + 1],
            self.stiffnesses_N_per_m[i : i + 1],
            self.dampings_N_s_per_m[i : i + 1],
            self.uplift_forces_N[i : i + 1],
            None,
            (self.names[i],),
        )


def reference_pantograph(
    parameter_set, speed_kmh: float, *, uplift_force_N: float | None = None, name: str | None = None
) -> LumpedPantograph:
    """The reference pantograph of a parameter set, with its uplift at the run's speed.

    Parameters
    ----------
    parameter_set : workbench.catenary.parameter_sets.ParameterSet or str
        A loaded set or the name of a shipped one.
    speed_kmh : float
        Train speed [km/h] (for a speed-dependent uplift law).
    uplift_force_N : float, optional
        Overrides the set's uplift [N].
    name : str, optional
        Variant name (default: the set's name).

    Returns
    -------
    LumpedPantograph
        A batch of one.
    """
    from workbench.catenary.parameter_sets import load_parameter_set

    if isinstance(parameter_set, str):
        parameter_set = load_parameter_set(parameter_set)
    p = parameter_set.pantograph
    for key in ("masses_kg", "stiffnesses_N_per_m", "dampings_N_s_per_m", "uplift"):
        if key not in p:
            raise InputError(f"parameter set {parameter_set.name!r}: pantograph.{key} is missing")
    if uplift_force_N is None:
        law = p["uplift"]
        if isinstance(law, str):
            if law not in UPLIFT_LAWS:
                raise InputError(unknown_name_message("uplift law", law, UPLIFT_LAWS))
            uplift_force_N = float(UPLIFT_LAWS[law](speed_kmh))
        else:
            uplift_force_N = float(law)
    return LumpedPantograph.chain(
        p["masses_kg"],
        p["stiffnesses_N_per_m"],
        p["dampings_N_s_per_m"],
        uplift_force_N,
        uplift_on=p.get("uplift_on", "lowest"),
        names=[name or parameter_set.name],
    )

"""A shim stack as it is built: shims of their own diameters and thicknesses, clamp, preload, stop.

A tuner's compression valve is a list of shims from the face (the shim on the seat) to the clamp:
a face shim, often a taper of smaller shims behind it, sometimes a crossover (a small shim that
leaves a gap between its neighbours, so the stack is soft first and stiff once the gap closes),
all clamped at one radius; optionally the seat is dished or a ring lifts it (a preload), and a
backing washer behind the stack stops the lift. :class:`ShimStack` holds that description in SI
units and checks it; :func:`shim_stack_from_mapping` reads the design-file form

.. code-block:: yaml

    shim_stack:
      clamp_radius: 2.6 mm
      shims:            # face to clamp
        - {diameter: 16 mm, thickness: 0.2 mm}
        - {diameter: 10 mm, thickness: 0.1 mm}                 # a crossover
        - {diameter: 16 mm, thickness: 0.3 mm, E: 190 GPa, nu: 0.29}
        - {diameter: 14.0, thickness: 0.3, unit: mm}          # a bare number with a unit key
      preload: {height: 0.05 mm}                              # optional; or {force: 20 N}
      lift_stop: {radius: 7 mm, gap: 0.4 mm}                  # optional backing washer

The mechanics (shims as annular Kirchhoff plates in frictionless contact) are in
:mod:`workbench.shim.contact`, whose docstring states the assumptions and where they stop holding.
:func:`build_stack` takes the same description as already-parsed SI values (a design reader's
entry point).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from workbench.errors import InputError
from workbench.units import to_si

__all__ = ["ShimStack", "shim_stack", "build_stack", "shim_stack_from_mapping", "equal_radius_stack"]

#: Keys of one shim in the design-file form.
SHIM_KEYS = ("diameter", "thickness", "unit", "E", "nu", "provenance", "description")
#: Keys of the stack mapping.
STACK_KEYS = ("clamp_radius", "shims", "lift_stop", "preload", "provenance", "description")


@dataclass(frozen=True)
class ShimStack:
    """One shim stack, face to clamp (SI units).

    Attributes
    ----------
    outer_radii : ndarray, shape (n_shims,)
        Outer radius of each shim [m], the face shim first. The face shim's radius is the valve
        radius ``r_s`` of eq. (18).
    thicknesses : ndarray, shape (n_shims,)
        Shim thicknesses [m].
    youngs_modulus, poisson_ratio : ndarray, shape (n_shims,)
        Elastic constants of each shim [Pa], [-].
    clamp_radius : float
        Radius ``r0`` at which every shim is clamped [m] (eq. 15's inner edge).
    preload_height : float
        Height of the seat land above the clamp plane at the face shim's outer radius [m] (a dished
        seat or a ring); 0 without preload. Exclusive with ``preload_force``.
    preload_force : float or None
        Preload as the seat's force on the face shim at zero pressure [N]; converted to a height by
        the contact solver.
    stop_radius, stop_gap : float or None
        Backing washer (lift stop): a flat rigid face out to ``stop_radius`` [m], ``stop_gap`` [m]
        behind the back face of the clamp-side shim at rest. None: no stop.
    """

    outer_radii: np.ndarray
    thicknesses: np.ndarray
    youngs_modulus: np.ndarray
    poisson_ratio: np.ndarray
    clamp_radius: float
    preload_height: float = 0.0
    preload_force: float | None = None
    stop_radius: float | None = None
    stop_gap: float | None = None

    @property
    def n_shims(self) -> int:
        return int(self.outer_radii.shape[0])

    @property
    def valve_radius(self) -> float:
        """The face shim's outer radius [m]: ``r_s`` of eqs. (17)-(18)."""
        return float(self.outer_radii[0])

    @property
    def sum_h3(self) -> float:
        """``sum h_i^3`` [m^3] (eq. 17's stack stiffness factor)."""
        return float(np.sum(self.thicknesses**3))

    @property
    def is_equal_radius(self) -> bool:
        """Every shim of the face shim's radius and material, no preload, no stop: eq. (17) exactly."""
        return bool(np.all(self.outer_radii == self.outer_radii[0])
                    and np.all(self.youngs_modulus == self.youngs_modulus[0])
                    and np.all(self.poisson_ratio == self.poisson_ratio[0])
                    and self.preload_height == 0.0 and self.preload_force is None
                    and self.stop_radius is None)

    def key(self) -> tuple:
        """A hashable identity of the stack (equal stacks, equal keys): for tables built once."""
        return (tuple(self.outer_radii), tuple(self.thicknesses), tuple(self.youngs_modulus),
                tuple(self.poisson_ratio), self.clamp_radius, self.preload_height, self.preload_force,
                self.stop_radius, self.stop_gap)


def _positive(name, value):
    v = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(v)) or np.any(v <= 0.0):
        raise InputError(f"`{name}` must be positive and finite, got {name}={value!r}")
    return v


def shim_stack(outer_radii, thicknesses, clamp_radius, *, youngs_modulus=200e9, poisson_ratio=0.3,
               preload_height=None, preload_force=None, stop_radius=None, stop_gap=None) -> ShimStack:
    """Build and check a :class:`ShimStack` (SI units).

    Parameters
    ----------
    outer_radii : array_like, shape (n_shims,)
        Shim outer radii [m], face to clamp.
    thicknesses : array_like, shape (n_shims,)
        Shim thicknesses [m].
    clamp_radius : float
        Clamp radius r0 [m], smaller than every shim.
    youngs_modulus, poisson_ratio : float or array_like, shape (n_shims,)
        E [Pa] and nu [-], one for all shims or one per shim. Default: spring steel, 200 GPa and 0.3
        (Table 2 of the paper).
    preload_height : float, optional
        Seat land height above the clamp plane at the face shim's radius [m] (>= 0).
    preload_force : float, optional
        Seat force on the face shim at zero pressure [N] (>= 0); exclusive with ``preload_height``.
    stop_radius, stop_gap : float, optional
        Backing washer radius [m] (above the clamp radius) and its gap behind the stack [m] (> 0);
        both or neither.

    Returns
    -------
    ShimStack

    Raises
    ------
    InputError
        Naming the key, the value and what is allowed: a non-positive radius or thickness, a clamp
        not smaller than every shim, a shim behind the face larger than the face shim (which covers
        the seat), a negative preload or gap, both preload forms, half a lift stop.
    """
    R = _positive("outer_radii", np.atleast_1d(np.asarray(outer_radii, dtype=float)))
    h = _positive("thicknesses", np.atleast_1d(np.asarray(thicknesses, dtype=float)))
    if R.ndim != 1 or h.shape != R.shape:
        raise InputError(f"`outer_radii` and `thicknesses` must be lists of one length (face to clamp), "
                         f"got outer_radii={outer_radii!r}, thicknesses={thicknesses!r}")
    r0 = float(_positive("clamp_radius", clamp_radius))
    if np.any(R <= r0):
        k = int(np.argmax(R <= r0))
        raise InputError(f"the clamp must be smaller than every shim: `clamp_radius`={r0!r} m, but shim {k} "
                         f"has outer radius {R[k]!r} m (allowed: outer radius > clamp_radius)")
    if np.any(R[1:] > R[0]):
        k = 1 + int(np.argmax(R[1:] > R[0]))
        raise InputError(f"shim {k} (outer radius {R[k]!r} m) is larger than the face shim ({R[0]!r} m), "
                         "which covers the seat: shims behind the face must not be larger than it")
    E = np.broadcast_to(_positive("youngs_modulus", youngs_modulus), R.shape).astype(float)
    nu = np.broadcast_to(np.asarray(poisson_ratio, dtype=float), R.shape).astype(float)
    if not np.all(np.isfinite(nu)) or np.any(nu <= -1.0) or np.any(nu >= 0.5):
        raise InputError(f"`-1 < poisson_ratio < 0.5` must hold, got poisson_ratio={poisson_ratio!r}")
    if preload_height is not None and preload_force is not None:
        raise InputError("`preload` is a height or a force, not both: got "
                         f"height={preload_height!r}, force={preload_force!r}")
    height = 0.0
    if preload_height is not None:
        height = float(preload_height)
        if not np.isfinite(height) or height < 0.0:
            raise InputError(f"`preload.height` must be >= 0 [m], got height={preload_height!r}")
    force = None
    if preload_force is not None:
        force = float(preload_force)
        if not np.isfinite(force) or force < 0.0:
            raise InputError(f"`preload.force` must be >= 0 [N], got force={preload_force!r}")
    if (stop_radius is None) != (stop_gap is None):
        raise InputError("`lift_stop` needs both `radius` and `gap`, got "
                         f"radius={stop_radius!r}, gap={stop_gap!r}")
    if stop_radius is not None:
        stop_radius = float(stop_radius)
        stop_gap = float(stop_gap)
        if not np.isfinite(stop_radius) or stop_radius <= r0:
            raise InputError(f"`lift_stop.radius` must exceed the clamp radius {r0!r} m, got radius={stop_radius!r}")
        if not np.isfinite(stop_gap) or stop_gap <= 0.0:
            raise InputError(f"`lift_stop.gap` must be positive [m], got gap={stop_gap!r}")
    return ShimStack(R.copy(), h.copy(), E, nu, r0, height, force, stop_radius, stop_gap)


#: Keys of one shim for :func:`build_stack` (SI values, already parsed).
BUILD_SHIM_KEYS = ("outer_radius", "thickness", "inner_radius", "material")
#: Keys of a shim's ``material`` mapping.
MATERIAL_KEYS = ("youngs_modulus", "poisson_ratio")


def build_stack(shims, clamp_radius, preload=None, lift_stop=None, *, youngs_modulus=200e9,
                poisson_ratio=0.3) -> ShimStack:
    """A :class:`ShimStack` from already-parsed SI values (the design reader's entry point).

    Parameters
    ----------
    shims : list of mapping
        Face to clamp; each ``{"outer_radius": m, "thickness": m}`` with optional
        ``"inner_radius"`` [m] (the shim's bore, which must lie inside the clamp: the clamp holds
        every shim from its bore to ``clamp_radius``) and ``"material"``
        ``{"youngs_modulus": Pa, "poisson_ratio": -}``.
    clamp_radius : float
        Clamp radius r0 [m].
    preload : mapping, optional
        ``{"height": m}`` (seat dish or ring height at the face shim's radius) or ``{"force": N}``.
    lift_stop : mapping, optional
        ``{"radius": m, "gap": m}``: backing washer radius and its gap behind the stack.
    youngs_modulus, poisson_ratio : float
        Material of shims without their own [Pa], [-] (default spring steel, Table 2 of the paper).

    Returns
    -------
    ShimStack

    Raises
    ------
    InputError (a ValueError)
        With the shim's index, key and value: unknown keys, a shim behind the face wider than the
        face shim (which covers the seat), a clamp not smaller than every shim, a bore outside the
        clamp, and everything :func:`shim_stack` refuses.
    """
    if isinstance(shims, (str, bytes, Mapping)) or not isinstance(shims, Sequence) or len(shims) == 0:
        raise InputError(f"`shims` must be a non-empty list of shims, face to clamp, got shims={shims!r}")
    R, h, E, nu = [], [], [], []
    for k, s in enumerate(shims):
        _check_keys(s, BUILD_SHIM_KEYS, f"shims[{k}]")
        for need in ("outer_radius", "thickness"):
            if need not in s:
                raise InputError(f"`shims[{k}].{need}` is required [m], got shims[{k}]={dict(s)!r}")
        R.append(float(s["outer_radius"]))
        h.append(float(s["thickness"]))
        bore = s.get("inner_radius")
        if bore is not None and not (0.0 <= float(bore) < float(clamp_radius)):
            raise InputError(f"`shims[{k}].inner_radius`={bore!r} m must lie in 0 <= inner_radius < clamp_radius "
                             f"({clamp_radius!r} m): the clamp holds each shim from its bore outwards")
        mat = s.get("material") or {}
        _check_keys(mat, MATERIAL_KEYS, f"shims[{k}].material")
        E.append(float(mat.get("youngs_modulus", youngs_modulus)))
        nu.append(float(mat.get("poisson_ratio", poisson_ratio)))
    height = force = None
    if preload is not None:
        _check_keys(preload, ("height", "force"), "preload")
        if ("height" in preload) == ("force" in preload):
            raise InputError(f"`preload` takes one of `height` [m] or `force` [N], got preload={dict(preload)!r}")
        height, force = preload.get("height"), preload.get("force")
    stop_r = stop_g = None
    if lift_stop is not None:
        _check_keys(lift_stop, ("radius", "gap"), "lift_stop")
        stop_r, stop_g = lift_stop.get("radius"), lift_stop.get("gap")
    return shim_stack(R, h, clamp_radius, youngs_modulus=E, poisson_ratio=nu, preload_height=height,
                      preload_force=force, stop_radius=stop_r, stop_gap=stop_g)


def equal_radius_stack(thicknesses, clamp_radius, outer_radius, *, youngs_modulus=200e9,
                       poisson_ratio=0.3) -> ShimStack:
    """The stack of eq. (17): every shim of one outer radius, clamped at ``clamp_radius`` [m]."""
    h = np.atleast_1d(np.asarray(thicknesses, dtype=float))
    return shim_stack(np.full(h.shape, float(outer_radius)), h, clamp_radius,
                      youngs_modulus=youngs_modulus, poisson_ratio=poisson_ratio)


def _length(entry, name, unit, key):
    return to_si(entry[name], "m", unit=unit, key=f"{key}.{name}")


def _check_keys(mapping, allowed, key):
    if not isinstance(mapping, Mapping):
        raise InputError(f"`{key}` must be a mapping, got {mapping!r}")
    extra = sorted(set(mapping) - set(allowed))
    if extra:
        raise InputError(f"`{key}`: unknown key(s) {', '.join(map(repr, extra))}; allowed: {', '.join(allowed)}")


def shim_stack_from_mapping(mapping: Mapping, *, youngs_modulus=200e9, poisson_ratio=0.3,
                            key: str = "shim_stack") -> ShimStack:
    """Read the as-built stack of a design file (module docstring) into a :class:`ShimStack`.

    Parameters
    ----------
    mapping : mapping
        The ``shim_stack`` mapping with ``clamp_radius`` and ``shims`` (each ``diameter`` and
        ``thickness``, a ``unit`` for both, optional per-shim ``E`` [Pa] and ``nu`` [-]), and
        optionally ``lift_stop: {radius, gap, unit}`` and ``preload: {height, unit}`` or
        ``{force, unit}``. Values as :func:`workbench.units.to_si` reads them.
    youngs_modulus, poisson_ratio : float
        E [Pa] and nu [-] of shims that do not give their own (the design's E and nu).
    key : str
        Key path for error messages.

    Returns
    -------
    ShimStack

    Raises
    ------
    InputError
        Unknown keys, missing keys, values of the wrong dimension, and everything
        :func:`shim_stack` refuses.
    """
    _check_keys(mapping, STACK_KEYS, key)
    for need in ("clamp_radius", "shims"):
        if need not in mapping:
            raise InputError(f"`{key}.{need}` is required in the as-built stack form")
    r0 = to_si(mapping["clamp_radius"], "m", key=f"{key}.clamp_radius")
    shims = mapping["shims"]
    if isinstance(shims, (str, bytes, Mapping)) or not isinstance(shims, Sequence) or len(shims) == 0:
        raise InputError(f"`{key}.shims` must be a list of shims, face to clamp, got {shims!r}")
    R, h, E, nu = [], [], [], []
    for k, s in enumerate(shims):
        sk = f"{key}.shims[{k}]"
        _check_keys(s, SHIM_KEYS, sk)
        for need in ("diameter", "thickness"):
            if need not in s:
                raise InputError(f"`{sk}.{need}` is required")
        unit = s.get("unit")
        R.append(0.5 * _length(s, "diameter", unit, sk))
        h.append(_length(s, "thickness", unit, sk))
        E.append(to_si(s["E"], "Pa", key=f"{sk}.E") if "E" in s else float(youngs_modulus))
        nu.append(to_si(s["nu"], "1", key=f"{sk}.nu") if "nu" in s else float(poisson_ratio))
    stop_r = stop_g = None
    if mapping.get("lift_stop") is not None:
        st = mapping["lift_stop"]
        _check_keys(st, ("radius", "gap", "unit", "provenance"), f"{key}.lift_stop")
        for need in ("radius", "gap"):
            if need not in st:
                raise InputError(f"`{key}.lift_stop.{need}` is required")
        stop_r = _length(st, "radius", st.get("unit"), f"{key}.lift_stop")
        stop_g = _length(st, "gap", st.get("unit"), f"{key}.lift_stop")
    height = force = None
    if mapping.get("preload") is not None:
        pre = mapping["preload"]
        _check_keys(pre, ("height", "force", "unit", "provenance"), f"{key}.preload")
        if ("height" in pre) == ("force" in pre):
            raise InputError(f"`{key}.preload` takes one of `height` [m] or `force` [N], got {dict(pre)!r}")
        if "height" in pre:
            height = _length(pre, "height", pre.get("unit"), f"{key}.preload")
        else:
            force = to_si(pre["force"], "N", unit=pre.get("unit"), key=f"{key}.preload.force")
    return shim_stack(R, h, r0, youngs_modulus=E, poisson_ratio=nu, preload_height=height,
                      preload_force=force, stop_radius=stop_r, stop_gap=stop_g)

"""Annular shim and shim-stack bending: Kirchhoff plate theory, eqs. (15)-(17) of the paper.

The shim is an annular plate clamped at its inner radius ``r0`` and free at its outer radius
``rs``, loaded by an axisymmetric pressure ``p(r)`` on its face. Eq. (15) of the paper,
``[d2/dr2 + 1/r d/dr]^2 w = p / K_w`` with ``K_w = E h^3 / (12 (1 - nu^2))`` (eq. 16), is solved
exactly for any load that is polynomial on pieces of the annulus (uniform annuli, linear and
quadratic ramps, piecewise-linear tables).

Method
------
The free edge makes the radial shear statically determinate, ``Q(r) = G(r) / r`` with
``G(r) = int_r^rs p(s) s ds``. Integrating ``d/dr (laplacian w) = -Q / D`` three times with the
clamped-edge conditions ``w(r0) = w'(r0) = 0`` and choosing the one free constant so that the
radial moment vanishes at ``rs`` gives every quantity as a single integral of the load against
a closed-form kernel (the ring-load Green's function of the clamped-free annulus, i.e. the
homogeneous solution ``C1 + C2 ln r + C3 r^2 + C4 r^2 ln r`` plus the ring-load particular
integral, with the constants eliminated):

* ``H(r)  = int p(u) u ln(m/r0) du``,  ``m = min(r, u)``  (``= int_r0^r Q ds``)
* ``D A   = int p(u) u a(u) du``, ``a(u) = [(1+nu)/2 ln(u/r0) + (1-nu)(u^2-r0^2)/(4 rs^2)] / c1``,
  ``c1 = [(1+nu) rs^2 + (1-nu) r0^2] / (2 rs^2)``; ``A`` is the Laplacian of ``w`` at ``r0``
* ``J(r)  = int p(u) u [r^2/2 ln(m/r0) - (m^2 - r0^2)/4] du``
* ``D w'(r) = D A (r^2 - r0^2)/(2 r) - J(r)/r``
* ``D w(r)  = D A [(r^2 - r0^2)/4 - r0^2/2 ln(r/r0)]
  - int p(u) u [(r^2 + r0^2)/4 ln(m/r0) - (m^2 - r0^2)/4 (1 + ln(r/m))] du``
* ``M_r = H - D A + (1 - nu) D w'/r``,  ``M_t = nu H - nu D A - (1 - nu) D w'/r``

with ``M_r = -D (w'' + nu w'/r)``, ``M_t = -D (w'/r + nu w'')`` and ``w`` positive in the
direction of the pressure. On each load piece the kernels are smooth on either side of ``u = r``,
so the integrals are split there and evaluated by Gauss-Legendre quadrature in ``ln u``: after
that substitution the integrands are entire functions, and 24 nodes per sub-interval give
relative errors of order 1e-14 (checked against Roark's closed forms in the tests, to 1e-10).
The solution depends on ``D`` only through the factor ``1/D``, so a unit solution is scaled.

Shim stacks: free-sliding shims of equal radius bend together (same ``w``); their stiffnesses
add, ``D = E sum(h_i^3) / (12 (1 - nu^2))``, the assumption behind eq. (17), and shim ``i``
carries the share ``h_i^3 / sum(h^3)`` of the moments. A locked (bonded) stack bends as one plate
of thickness ``sum(h_i)``.

References
----------
.. [1] S. Timoshenko, S. Woinowsky-Krieger, *Theory of Plates and Shells*, 2nd ed., McGraw-Hill,
   1959, ch. 3 (symmetrical bending of circular plates, including plates with a central hole).
.. [2] W. C. Young, R. G. Budynas, *Roark's Formulas for Stress and Strain*, 7th ed., 2002,
   Table 11.2, cases 1L and 2L (annular plate, outer edge free, inner edge fixed).
.. [3] C. M. Wang, J. N. Reddy, K. H. Lee, *Shear Deformable Beams and Plates: Relationships with
   Classical Solutions*, Elsevier, 2000, ch. 5 (axisymmetric bending of Mindlin plates).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from workbench.errors import InputError, check_choice
from workbench.shim.pressure import (
    PressureProfile,
    horner,
    linear_ramp,
    quadratic_ramp,
    tabulated_pressure,
    uniform_pressure,
)
from workbench.shim.rigidity import (
    STACK_MODES,
    fibre_stress_factor,
    stack_flexural_rigidity,
)

__all__ = [
    "PressureProfile",
    "uniform_pressure",
    "linear_ramp",
    "quadratic_ramp",
    "tabulated_pressure",
    "ShimStackDeflection",
    "shim_stack_deflection",
    "outer_lift",
    "deflection_coefficient",
    "shear_correction_ratio",
]

#: Gauss-Legendre nodes per sub-interval (in ln r). 24 reach ~1e-14 for r0/rs down to 0.05.
GAUSS_ORDER = 24
_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(GAUSS_ORDER)

# Upper bound on the size of one quadrature work array (floats); larger problems are done in
# chunks of radii so that a batch of thousands of designs stays within memory.
_WORK_ELEMENTS = 2_000_000

# Relative slack when checking that load pieces lie on the plate (round-off in radii given in mm).
_RADIUS_SLACK = 1e-9


# ---------------------------------------------------------------------------------------------
# The plate solution
# ---------------------------------------------------------------------------------------------


def _unit_response(profile: PressureProfile, r0, rs, nu, radii, *, outer_only=False):
    """Integrals of the load against the kernels of the module docstring, for unit pressure.

    Returns a dict of arrays with shape batch + (n_r,) (``DA`` with shape batch): ``G``, ``H``,
    ``Dtheta``, ``Dw``, ``Mr``, ``Mt`` and ``DA``. With ``outer_only`` only ``Dw`` and ``H`` are
    computed (enough for the outer lift and the shear correction).
    """
    batch = np.broadcast_shapes(profile.batch_shape, np.shape(r0), np.shape(rs), np.shape(nu),
                                np.shape(radii)[:-1])
    n_r = np.shape(radii)[-1]
    n_pc = profile.start.shape[-1]
    r0 = np.broadcast_to(r0, batch)[..., None]
    rs = np.broadcast_to(rs, batch)[..., None]
    nu = np.broadcast_to(nu, batch)[..., None]
    radii = np.broadcast_to(radii, batch + (n_r,))
    s = np.broadcast_to(profile.start, batch + (n_pc,))
    e = np.broadcast_to(profile.end, batch + (n_pc,))
    coef = np.broadcast_to(profile.coefficients, batch + profile.coefficients.shape[-2:])

    # D*A, from M_r(rs) = 0 (no split: a(u) is smooth on the whole plate).
    c1 = ((1.0 + nu) * rs**2 + (1.0 - nu) * r0**2) / (2.0 * rs**2)  # [-], batch + (1,)
    u, wt = _log_gauss(s, e)  # batch + (n_pc, n_g)
    p = horner(coef[..., None, :], (u - s[..., None]) / (e - s)[..., None])
    r0_, rs_, nu_ = r0[..., None], rs[..., None], nu[..., None]
    a_u = ((1.0 + nu_) / 2.0 * np.log(u / r0_) + (1.0 - nu_) * (u**2 - r0_**2) / (4.0 * rs_**2))
    DA = np.sum(p * u * a_u * wt, axis=(-2, -1)) / c1[..., 0]  # [m^2] per unit pressure (D A in [N] once times P)

    out = {k: np.empty(batch + (n_r,)) for k in ("G", "H", "J", "K2")}
    # Work in chunks of radii: arrays are batch + (chunk, n_pc, n_g), twice (two halves).
    per_radius = max(1, int(np.prod(batch, dtype=np.int64)) * n_pc * GAUSS_ORDER)
    chunk = max(1, min(n_r, _WORK_ELEMENTS // per_radius))
    for i0 in range(0, n_r, chunk):
        sl = slice(i0, min(n_r, i0 + chunk))
        r = radii[..., sl, None]  # batch + (c, 1)
        ss, ee = s[..., None, :], e[..., None, :]  # batch + (1, n_pc)
        split = np.clip(r, ss, ee)  # the kernels kink at u = r
        acc = {k: 0.0 for k in out}
        for lo, hi in ((ss, split), (split, ee)):
            u, wt = _log_gauss(lo, hi)  # batch + (c, n_pc, n_g)
            xi = (u - ss[..., None]) / (ee - ss)[..., None]
            pu = horner(coef[..., None, :, None, :], xi) * u * wt  # p(u) u du
            rr = r[..., None]
            r0c = r0[..., None, None, :]
            m = np.minimum(rr, u)
            ln_m = np.log(m / r0c)
            acc["H"] = acc["H"] + np.sum(pu * ln_m, axis=(-2, -1))
            acc["K2"] = acc["K2"] + np.sum(
                pu * ((rr**2 + r0c**2) / 4.0 * ln_m
                      - (m**2 - r0c**2) / 4.0 * (1.0 + np.log(rr / m))), axis=(-2, -1))
            if not outer_only:
                acc["G"] = acc["G"] + np.sum(pu * (u > rr), axis=(-2, -1))
                acc["J"] = acc["J"] + np.sum(
                    pu * (rr**2 / 2.0 * ln_m - (m**2 - r0c**2) / 4.0), axis=(-2, -1))
        for k in out:
            out[k][..., sl] = acc[k]

    r = radii
    k1 = (r**2 - r0**2) / 4.0 - r0**2 / 2.0 * np.log(r / r0)
    res = {"DA": DA, "H": out["H"], "Dw": DA[..., None] * k1 - out["K2"]}
    if not outer_only:
        Dtheta = DA[..., None] * (r**2 - r0**2) / (2.0 * r) - out["J"] / r
        res.update(
            G=out["G"],
            Dtheta=Dtheta,
            Mr=out["H"] - DA[..., None] + (1.0 - nu) * Dtheta / r,
            Mt=nu * (out["H"] - DA[..., None]) - (1.0 - nu) * Dtheta / r,
        )
    return res


def _log_gauss(lo, hi):
    """Gauss-Legendre nodes u and weights (times the Jacobian du = u dt) on [lo, hi] in t = ln u.

    Zero-length intervals get zero weights. Shapes: lo, hi (...) -> (..., n_g).
    """
    tl, th = np.log(lo)[..., None], np.log(hi)[..., None]
    half = (th - tl) / 2.0
    t = (th + tl) / 2.0 + half * _GAUSS_X
    u = np.exp(t)
    return u, half * _GAUSS_W * u


def _validate_geometry(inner_radius, outer_radius, thicknesses, youngs_modulus, poisson_ratio):
    r0 = np.asarray(inner_radius, dtype=float)
    rs = np.asarray(outer_radius, dtype=float)
    h = np.asarray(thicknesses, dtype=float)
    E = np.asarray(youngs_modulus, dtype=float)
    nu = np.asarray(poisson_ratio, dtype=float)
    for name, val in (("inner_radius", r0), ("outer_radius", rs), ("youngs_modulus", E)):
        if not np.all(np.isfinite(val)) or np.any(val <= 0.0):
            raise InputError(f"`{name}` must be positive and finite, got {name}={val!r}")
    if np.any(rs <= r0):
        raise InputError(
            "`inner_radius < outer_radius` must hold, but got "
            f"(inner_radius={r0!r}, outer_radius={rs!r})"
        )
    if h.ndim == 0 or h.shape[-1] == 0:
        raise InputError(
            f"`thicknesses` must have a last axis over the shims, got thicknesses={h!r}"
        )
    # NaN pads absent shims in a batch of stacks with different shim counts.
    if np.any(np.isinf(h)) or np.any(h <= 0.0):
        raise InputError(
            f"shim `thicknesses` must be positive and finite [m], got thicknesses={h!r}"
        )
    if np.any(np.all(np.isnan(h), axis=-1)):
        raise InputError(
            f"every stack needs at least one shim (NaN = absent), got thicknesses={h!r}"
        )
    if not np.all(np.isfinite(nu)) or np.any(nu <= -1.0) or np.any(nu >= 0.5):
        raise InputError(f"`-1 < poisson_ratio < 0.5` must hold, got poisson_ratio={nu!r}")
    return r0, rs, h, E, nu


def _validate_profile(profile, r0, rs):
    if not isinstance(profile, PressureProfile):
        raise InputError(f"`profile` must be a PressureProfile, got {type(profile).__name__}")
    lo = np.min(profile.start, axis=-1)
    hi = np.max(profile.end, axis=-1)
    if np.any(lo < r0 * (1.0 - _RADIUS_SLACK)) or np.any(hi > rs * (1.0 + _RADIUS_SLACK)):
        raise InputError(
            "the pressure profile must lie on the shim face `inner_radius <= r <= outer_radius`, "
            f"but the load spans {lo!r}..{hi!r} m on a shim of "
            f"(inner_radius={r0!r}, outer_radius={rs!r})"
        )
    # Clip the round-off slack so that ln(u/r0) stays real.
    start = np.maximum(profile.start, np.asarray(r0)[..., None])
    end = np.minimum(profile.end, np.asarray(rs)[..., None])
    return PressureProfile(start, np.maximum(end, start), profile.coefficients)


@dataclass(frozen=True)
class ShimStackDeflection:
    """Lift and stresses of a shim stack under a pressure profile (SI units).

    Batch shape: the broadcast of the pressure levels and the design arrays.

    Attributes
    ----------
    radius : ndarray, batch + (n_r,)
        Sample radii [m].
    lift : ndarray, batch + (n_r,)
        Kirchhoff deflection w(r) [m], positive in the direction of the pressure, eq. (15).
    outer_lift : ndarray, batch
        w(rs) [m], the valve opening of eq. (18).
    lift_coefficient : ndarray, batch
        ``w(rs) E sum(h_i^3) / P`` [m^4]: ``Ce * Cw`` of eq. (17); equal to ``Cw`` when the
        profile is the uniform reference pressure (Ce = 1). Always with the sum of cubes of
        eq. (17), also for a locked stack.
    shear_lift : ndarray, batch + (n_r,)
        Extra Mindlin shear deflection ``int_r0^r Q/(kappa G sum h_i) ds`` [m] (not in ``lift``).
    radial_moment, tangential_moment : ndarray, batch + (n_r,)
        Stack bending moments M_r, M_t [N m/m].
    shear_force : ndarray, batch + (n_r,)
        Radial shear Q(r) [N/m].
    max_radial_stress, max_tangential_stress : ndarray, batch + (n_shims,)
        Largest ``|sigma_r|``, ``|sigma_t|`` in each shim over the sample radii [Pa].
    max_bending_stress : ndarray, batch + (n_shims,)
        The larger of the two [Pa].
    flexural_rigidity : ndarray, batch
        Stack stiffness D [N m].
    stack : str
        ``"free"`` or ``"locked"``.
    """

    radius: np.ndarray
    lift: np.ndarray
    outer_lift: np.ndarray
    lift_coefficient: np.ndarray
    shear_lift: np.ndarray
    radial_moment: np.ndarray
    tangential_moment: np.ndarray
    shear_force: np.ndarray
    max_radial_stress: np.ndarray
    max_tangential_stress: np.ndarray
    max_bending_stress: np.ndarray
    flexural_rigidity: np.ndarray
    stack: str


def _default_radii(r0, rs, n_radii):
    if int(n_radii) < 2:
        raise InputError(f"`n_radii >= 2` must hold, got n_radii={n_radii!r}")
    x = np.linspace(0.0, 1.0, int(n_radii))
    return r0[..., None] + (rs - r0)[..., None] * x


def _sample_radii(radii, r0b, rsb, n_radii):
    """The sample radii [m], shape (..., n_r): the default grid, or the given ones checked to lie
    on the plate (within round-off) and clipped to it."""
    if radii is None:
        return _default_radii(r0b, rsb, n_radii)
    radii = np.asarray(radii, dtype=float)
    if radii.ndim == 0:
        radii = radii[None]
    if (np.any(radii < r0b[..., None] * (1 - _RADIUS_SLACK))
            or np.any(radii > rsb[..., None] * (1 + _RADIUS_SLACK))):
        raise InputError(
            f"sample `radii` must lie in inner_radius..outer_radius, got radii={radii!r}"
        )
    return np.clip(radii, r0b[..., None], rsb[..., None])


def shim_stack_deflection(
    pressure,
    profile: PressureProfile,
    inner_radius,
    outer_radius,
    thicknesses,
    youngs_modulus,
    poisson_ratio,
    *,
    stack: str = "free",
    radii=None,
    n_radii: int = 101,
    shear_coefficient: float = 5.0 / 6.0,
) -> ShimStackDeflection:
    """Deflection, moments and stresses of an annular shim stack, clamped inside, free outside.

    Exact axisymmetric Kirchhoff solution of eqs. (15)-(16) for a piecewise-polynomial load
    (method in the module docstring), with the stack stiffness of eq. (17).

    Parameters
    ----------
    pressure : float or array_like
        Pressure level P [Pa] that scales ``profile``; broadcasts with the design arrays
        (e.g. shape (n_pressures, 1) against designs of shape (n_designs,)).
    profile : PressureProfile
        Relative pressure field on the face (:func:`uniform_pressure`, :func:`quadratic_ramp`,
        ..., or sums of them); must lie within ``inner_radius..outer_radius``.
    inner_radius : float or array_like
        Clamp radius r0 [m].
    outer_radius : float or array_like
        Shim outer radius rs [m].
    thicknesses : array_like, shape (..., n_shims)
        Shim thicknesses h_i [m]; the last axis runs over the shims of a stack. NaN marks an
        absent shim (padded batches); its stresses are NaN.
    youngs_modulus : float or array_like
        E [Pa].
    poisson_ratio : float or array_like
        nu [-].
    stack : {"free", "locked"}
        Free-sliding shims (eq. 17, default) or a locked stack of thickness ``sum(h_i)``.
    radii : array_like, optional
        Sample radii [m], shape (..., n_r), within ``r0..rs``. Default: ``n_radii`` points evenly
        from r0 to rs. The stress maxima are taken over these radii; the default includes r0,
        where the clamped-edge moment governs for a load of one sign.
    n_radii : int
        Number of default sample radii.
    shear_coefficient : float
        Shear correction factor kappa of the Mindlin correction [-] (5/6 for a rectangular
        section).

    Returns
    -------
    ShimStackDeflection

    Notes
    -----
    Mindlin correction: the free edge makes Q statically determinate and the clamped edge fixes
    the rotation, so the Mindlin rotation equals the Kirchhoff slope and
    ``w_Mindlin = w_Kirchhoff + int_r0^r Q / (kappa G h) ds`` exactly ([3], ch. 5) with
    ``G = E / (2 (1 + nu))``. In a free stack the shims share Q as h_i^3/sum(h^3); with equal
    shims each has the shear deflection of the stack with shear stiffness ``kappa G sum(h_i)``,
    which is used for both stack modes (shim shear stiffnesses act in parallel).

    References
    ----------
    See the module docstring ([1] ch. 3, [2] Table 11.2, [3] ch. 5).
    """
    check_choice("stack", stack, STACK_MODES)
    r0, rs, h, E, nu = _validate_geometry(inner_radius, outer_radius, thicknesses, youngs_modulus,
                                          poisson_ratio)
    P = np.asarray(pressure, dtype=float)
    if not np.all(np.isfinite(P)):
        raise InputError(f"`pressure` must be finite [Pa], got pressure={P!r}")
    if not np.isfinite(shear_coefficient) or shear_coefficient <= 0.0:
        raise InputError(f"`shear_coefficient` must be positive, got {shear_coefficient!r}")
    profile = _validate_profile(profile, r0, rs)
    geometry_batch = np.broadcast_shapes(profile.batch_shape, r0.shape, rs.shape, h.shape[:-1],
                                         E.shape, nu.shape)
    radii = _sample_radii(radii, np.broadcast_to(r0, geometry_batch), np.broadcast_to(rs, geometry_batch), n_radii)
    unit = _unit_response(profile, r0, rs, nu, radii)
    D = stack_flexural_rigidity(E, h, nu, stack)
    Pn = P[..., None]
    Dn = np.asarray(D)[..., None]
    lift = Pn * unit["Dw"] / Dn
    G_shear = E / (2.0 * (1.0 + nu))
    shear_stiffness = shear_coefficient * np.asarray(G_shear * np.nansum(h, axis=-1))  # [N/m]
    shear_lift = Pn * unit["H"] / shear_stiffness[..., None]
    Mr, Mt = Pn * unit["Mr"], Pn * unit["Mt"]
    fibre = fibre_stress_factor(h, stack)[..., None, :]  # batch + (1, n_shims)
    sig_r = np.max(np.abs(Mr)[..., :, None] * fibre, axis=-2)
    sig_t = np.max(np.abs(Mt)[..., :, None] * fibre, axis=-2)
    # Cw of eq. (17), from the unit solution (so that P = 0 is allowed).
    sum_h3 = np.nansum(h**3, axis=-1)
    w_outer_unit = _unit_response(profile, r0, rs, nu, rs[..., None], outer_only=True)["Dw"][..., 0]
    lift_coefficient = w_outer_unit / D * E * sum_h3
    batch = np.broadcast_shapes(P.shape, geometry_batch)
    bc = lambda x, extra=(): np.broadcast_to(x, batch + extra)  # noqa: E731
    n_r = radii.shape[-1]
    return ShimStackDeflection(
        radius=bc(radii, (n_r,)),
        lift=bc(lift, (n_r,)),
        outer_lift=bc(P * lift_coefficient / (E * sum_h3)),
        lift_coefficient=bc(lift_coefficient),
        shear_lift=bc(shear_lift, (n_r,)),
        radial_moment=bc(Mr, (n_r,)),
        tangential_moment=bc(Mt, (n_r,)),
        shear_force=bc(Pn * unit["G"] / radii, (n_r,)),
        max_radial_stress=bc(sig_r, (h.shape[-1],)),
        max_tangential_stress=bc(sig_t, (h.shape[-1],)),
        max_bending_stress=bc(np.maximum(sig_r, sig_t), (h.shape[-1],)),
        flexural_rigidity=bc(D),
        stack=stack,
    )


def outer_lift(pressure, profile, inner_radius, outer_radius, thicknesses, youngs_modulus,
               poisson_ratio, *, stack: str = "free"):
    """Lift w(rs) of the shim stack at its outer radius [m] (eqs. 15-17), nothing else.

    The cheap path for batches of designs (only the outer radius is evaluated). Parameters as
    :func:`shim_stack_deflection`.

    Returns
    -------
    ndarray
        w(rs) [m], shape: broadcast of ``pressure`` and the design arrays.
    """
    check_choice("stack", stack, STACK_MODES)
    r0, rs, h, E, nu = _validate_geometry(inner_radius, outer_radius, thicknesses, youngs_modulus,
                                          poisson_ratio)
    P = np.asarray(pressure, dtype=float)
    if not np.all(np.isfinite(P)):
        raise InputError(f"`pressure` must be finite [Pa], got pressure={P!r}")
    profile = _validate_profile(profile, r0, rs)
    Dw = _unit_response(profile, r0, rs, nu, rs[..., None], outer_only=True)["Dw"][..., 0]
    return P * Dw / stack_flexural_rigidity(E, h, nu, stack)


def deflection_coefficient(inner_radius, outer_radius, poisson_ratio, profile=None):
    """Deflection coefficient Cw of eq. (17) for a free-sliding stack [m^4].

    ``Cw = w(rs) E sum(h_i^3) / P`` under the uniform reference pressure. For free-sliding
    shims it depends only on the geometry and Poisson's ratio: ``Cw = 12 (1 - nu^2) D w(rs)/P``
    with ``D w(rs) / P`` from the unit solution.

    Parameters
    ----------
    inner_radius, outer_radius : float or array_like
        r0 and rs [m].
    poisson_ratio : float or array_like
        nu [-].
    profile : PressureProfile, optional
        The reference pressure; default uniform over the whole face r0..rs (the design note's
        choice; the paper does not say).

    Returns
    -------
    ndarray
        Cw [m^4]. For r0 = 2.6 mm, rs = 8 mm, nu = 0.3 and the whole face: 1.2410e-9 m^4
        (w(rs) = 9.928 um per MPa on five 0.5 mm shims, E = 200 GPa).
    """
    r0, rs, _, _, nu = _validate_geometry(inner_radius, outer_radius, [1.0], 1.0, poisson_ratio)
    if profile is None:
        profile = uniform_pressure(r0, rs)
    profile = _validate_profile(profile, r0, rs)
    Dw = _unit_response(profile, r0, rs, nu, rs[..., None], outer_only=True)["Dw"][..., 0]
    return 12.0 * (1.0 - nu**2) * Dw


def shear_correction_ratio(profile, inner_radius, outer_radius, thicknesses, youngs_modulus,
                           poisson_ratio, *, stack: str = "free",
                           shear_coefficient: float = 5.0 / 6.0):
    """Mindlin shear deflection over Kirchhoff lift at the outer radius, ``w_s(rs) / w(rs)`` [-].

    ``w_s(rs) = int_r0^rs Q(s) / (kappa G sum h_i) ds`` with ``G = E / (2 (1 + nu))`` (exact for
    the clamped-free annulus within Mindlin theory, [3] ch. 5; see
    :func:`shim_stack_deflection`). Independent of the pressure level.

    Parameters
    ----------
    profile : PressureProfile
        Relative pressure field.
    inner_radius, outer_radius, thicknesses, youngs_modulus, poisson_ratio
        As :func:`shim_stack_deflection`.
    stack : {"free", "locked"}
        Stack mode (the locked stack is stiffer in bending, so its ratio is larger).
    shear_coefficient : float
        kappa [-], default 5/6.

    Returns
    -------
    ndarray
        The ratio [-], design shape. For the paper's stack (5 x 0.5 mm, r0 = 2.6 mm, rs = 8 mm)
        under uniform pressure over the face: 0.01361 (1.36 %); 25 times that for a locked stack.
    """
    check_choice("stack", stack, STACK_MODES)
    r0, rs, h, E, nu = _validate_geometry(inner_radius, outer_radius, thicknesses, youngs_modulus,
                                          poisson_ratio)
    profile = _validate_profile(profile, r0, rs)
    unit = _unit_response(profile, r0, rs, nu, rs[..., None], outer_only=True)
    D = stack_flexural_rigidity(E, h, nu, stack)
    w_b = unit["Dw"][..., 0] / D
    w_s = unit["H"][..., 0] / (shear_coefficient * E / (2.0 * (1.0 + nu)) * np.nansum(h, axis=-1))
    return w_s / w_b

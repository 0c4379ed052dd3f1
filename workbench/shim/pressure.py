"""Axisymmetric pressure profiles on a shim face: polynomial pieces on annuli (SI units, [Pa] per
unit reference pressure or absolute).

A :class:`PressureProfile` is a sum of polynomial pieces ``p(r)`` on annuli ``start <= r <= end``
(in the local coordinate ``xi = (r - start) / (end - start)``); the Kirchhoff solver of
:mod:`workbench.shim.plate` integrates each piece exactly. Builders: :func:`uniform_pressure`,
:func:`linear_ramp`, :func:`quadratic_ramp` (the paper's decay, sec. 2.2.5.2),
:func:`tabulated_pressure` (piecewise linear through a table).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from workbench.errors import InputError, check_choice

__all__ = [
    "PressureProfile",
    "QUADRATIC_FLAT_AT",
    "horner",
    "uniform_pressure",
    "linear_ramp",
    "quadratic_ramp",
    "tabulated_pressure",
]


@dataclass(frozen=True)
class PressureProfile:
    """An axisymmetric pressure profile, polynomial on pieces of the annulus (per unit pressure).

    The pressure on the shim is ``pressure * profile(r)``: the profile is dimensionless, scaled
    by the pressure level given to the solver. A tabulated field already in pascals is used with
    ``pressure=1``. Profiles add (superposition) and scale by numbers or arrays.

    Attributes
    ----------
    start, end : ndarray, shape (..., n_pieces)
        Inner and outer radius of each piece [m]; leading axes are design axes.
    coefficients : ndarray, shape (..., n_pieces, n_coefficients)
        On a piece, ``profile(r) = sum_k c_k xi^k`` with ``xi = (r - start) / (end - start)``
        in [0, 1] (ascending powers) [-].
    """

    start: np.ndarray
    end: np.ndarray
    coefficients: np.ndarray

    @property
    def batch_shape(self) -> tuple[int, ...]:
        """Shape of the design axes of the profile."""
        return self.start.shape[:-1]

    def __add__(self, other: PressureProfile) -> PressureProfile:
        if not isinstance(other, PressureProfile):
            return NotImplemented
        batch = np.broadcast_shapes(self.batch_shape, other.batch_shape)
        n_coef = max(self.coefficients.shape[-1], other.coefficients.shape[-1])

        def spread(p: PressureProfile):
            n = p.start.shape[-1]
            coef = np.zeros(p.coefficients.shape[:-1] + (n_coef,))
            coef[..., : p.coefficients.shape[-1]] = p.coefficients
            return (
                np.broadcast_to(p.start, batch + (n,)),
                np.broadcast_to(p.end, batch + (n,)),
                np.broadcast_to(coef, batch + (n, n_coef)),
            )

        (s1, e1, c1), (s2, e2, c2) = spread(self), spread(other)
        return PressureProfile(
            np.concatenate([s1, s2], axis=-1),
            np.concatenate([e1, e2], axis=-1),
            np.concatenate([c1, c2], axis=-2),
        )

    def __mul__(self, factor) -> PressureProfile:
        factor = np.asarray(factor, dtype=float)
        if not np.all(np.isfinite(factor)):
            raise InputError(f"profile scale factor must be finite, got {factor!r}")
        coef = self.coefficients * factor[..., None, None]
        shape = coef.shape[:-1]
        return PressureProfile(np.broadcast_to(self.start, shape), np.broadcast_to(self.end, shape),
                               coef)

    __rmul__ = __mul__

    def __call__(self, radius) -> np.ndarray:
        """Relative pressure at ``radius`` [m] (pieces half-open ``[start, end)``; the outermost
        end point included). ``radius`` broadcasts against the design axes plus one trailing axis
        of sample points: shape (..., n_points)."""
        r = np.asarray(radius, dtype=float)[..., :, None]
        s, e = self.start[..., None, :], self.end[..., None, :]
        xi = (r - s) / np.where(e > s, e - s, 1.0)
        outermost = np.max(self.end, axis=-1)[..., None, None]
        inside = (r >= s) & ((r < e) | ((r == e) & (e == outermost)))
        values = horner(self.coefficients[..., None, :, :], xi)
        return np.sum(np.where(inside, values, 0.0), axis=-1)


def horner(coefficients, xi):
    """``sum_k c_k xi^k`` with ``coefficients`` (..., n_coef) broadcasting against ``xi`` (...)."""
    acc = np.zeros(np.broadcast_shapes(coefficients.shape[:-1], np.shape(xi)))
    for k in range(coefficients.shape[-1] - 1, -1, -1):
        acc = acc * xi + coefficients[..., k]
    return acc


def _piece(start, end, coefficients, what: str) -> PressureProfile:
    start = np.asarray(start, dtype=float)
    end = np.asarray(end, dtype=float)
    if not (np.all(np.isfinite(start)) and np.all(np.isfinite(end))):
        raise InputError(f"{what}: radii must be finite, got start={start!r}, end={end!r}")
    if np.any(start < 0.0) or np.any(end <= start):
        raise InputError(
            f"{what}: `0 <= start < end` must hold [m], got start={start!r}, end={end!r}"
        )
    start, end = np.broadcast_arrays(start, end)
    coef = np.asarray(coefficients, dtype=float)
    coef = np.broadcast_to(coef, start.shape + coef.shape)
    return PressureProfile(start[..., None].copy(), end[..., None].copy(),
                           coef[..., None, :].copy())


def uniform_pressure(start, end) -> PressureProfile:
    """Uniform unit pressure on the annulus ``start <= r <= end``.

    Parameters
    ----------
    start, end : float or array_like
        Inner and outer radius of the loaded annulus [m]; arrays are design axes.

    Returns
    -------
    PressureProfile
    """
    return _piece(start, end, [1.0], "uniform_pressure")


def linear_ramp(start, end, *, zero_at: str = "start") -> PressureProfile:
    """Pressure varying linearly from 0 to 1 across the annulus ``start <= r <= end``.

    Parameters
    ----------
    start, end : float or array_like
        Inner and outer radius of the ramp [m].
    zero_at : {"start", "end"}
        Which edge of the ramp has zero pressure; the other has the unit pressure.

    Returns
    -------
    PressureProfile
    """
    check_choice("zero_at", zero_at, ("start", "end"))
    coef = [0.0, 1.0] if zero_at == "start" else [1.0, -1.0]
    return _piece(start, end, coef, "linear_ramp")


#: Quadratic ramp shapes: where the parabola has its vertex (zero slope).
QUADRATIC_FLAT_AT = ("peak", "zero")


def quadratic_ramp(start, end, *, zero_at: str = "start", flat_at: str = "peak") -> PressureProfile:
    """Pressure varying quadratically from 0 to 1 across the annulus ``start <= r <= end``.

    Parameters
    ----------
    start, end : float or array_like
        Inner and outer radius of the ramp [m].
    zero_at : {"start", "end"}
        Which edge of the ramp has zero pressure; the other has the unit pressure.
    flat_at : {"peak", "zero"}
        Where the parabola has zero slope. With ``x`` the distance from the unit-pressure edge
        divided by the ramp width:

        * ``"peak"``: ``p = 1 - x^2`` -- joins a neighbouring uniform plateau with a continuous
          slope and falls fastest at the zero edge;
        * ``"zero"``: ``p = (1 - x)^2`` -- falls fastest next to the plateau and reaches zero
          tangentially. It carries half the load of ``"peak"`` (mean 1/3 against 2/3).

    Returns
    -------
    PressureProfile
    """
    check_choice("zero_at", zero_at, ("start", "end"))
    check_choice("flat_at", flat_at, QUADRATIC_FLAT_AT)
    # Coefficients in xi = (r - start)/(end - start); x = 1 - xi if zero_at == "start" else xi.
    coef = {
        ("start", "peak"): [0.0, 2.0, -1.0],  # 1 - (1 - xi)^2
        ("start", "zero"): [0.0, 0.0, 1.0],  # xi^2
        ("end", "peak"): [1.0, 0.0, -1.0],  # 1 - xi^2
        ("end", "zero"): [1.0, -2.0, 1.0],  # (1 - xi)^2
    }[(zero_at, flat_at)]
    return _piece(start, end, coef, "quadratic_ramp")


def tabulated_pressure(radius, values) -> PressureProfile:
    """A tabulated pressure profile, interpolated linearly between the points.

    Outside the table the pressure is zero. Linear interpolation is exact for piecewise-linear
    fields; for a curved field the lift converges as the square of the point spacing.

    Parameters
    ----------
    radius : array_like, shape (..., n_points)
        Strictly increasing radii [m], ``n_points >= 2``.
    values : array_like, shape (..., n_points)
        Relative pressure at the points [-] (or [Pa] when the solver is called with
        ``pressure=1``).

    Returns
    -------
    PressureProfile
    """
    r = np.asarray(radius, dtype=float)
    v = np.asarray(values, dtype=float)
    if r.ndim == 0 or r.shape[-1] < 2:
        raise InputError(f"tabulated_pressure: need at least 2 radii, got radius={r!r}")
    try:
        r, v = np.broadcast_arrays(r, v)
    except ValueError:
        raise InputError(
            f"tabulated_pressure: radius and values must have matching shapes, got "
            f"{np.shape(radius)} and {np.shape(values)}"
        ) from None
    if not (np.all(np.isfinite(r)) and np.all(np.isfinite(v))):
        raise InputError("tabulated_pressure: radii and values must be finite")
    steps = np.diff(r, axis=-1)
    if np.any(steps <= 0.0):
        k = int(np.argwhere(steps.reshape(-1, steps.shape[-1]) <= 0.0)[0, 1])
        raise InputError(
            "tabulated_pressure: radii must increase strictly, but "
            f"radius[{k}]={r[..., k].ravel()[0]!r} >= radius[{k + 1}]={r[..., k + 1].ravel()[0]!r}"
        )
    if np.any(r < 0.0):
        raise InputError(f"tabulated_pressure: radii must be >= 0 [m], got min {r.min()!r}")
    coef = np.stack([v[..., :-1], v[..., 1:] - v[..., :-1]], axis=-1)
    return PressureProfile(r[..., :-1].copy(), r[..., 1:].copy(), coef)



"""Frame geometry and kinematics of a single-arm pantograph, one degree of freedom.

The coordinate is the lower-arm angle ``theta`` [rad] above horizontal. Origin at the lower-arm
pivot on the base frame, x forward (towards the elbow), z up.

- Lower arm: pivot O to elbow ``A = L1 (cos theta, sin theta)``.
- Upper arm: elbow A to the head-suspension joint B. The coupling (guide) rod of a real
  single-arm pantograph is a four-bar linkage laid out so that B moves very nearly vertically;
  here that guidance is taken as exact: ``x_B`` is constant, so
  ``s = L1 cos theta - x_B = L2 cos phi`` and ``z_B = L1 sin theta + q`` with
  ``q = sqrt(L2^2 - s^2) = L2 sin phi`` (``phi`` the upper-arm angle above horizontal).
- Head: a point mass translating with B (the head-guidance rod keeps it level).
- Damper: between a base-frame point ``D`` and a crank on the lower-arm shaft,
  ``P = r_c (cos(theta + alpha), sin(theta + alpha))``; length ``l = |P - D|``; damper
  displacement ``x = l - l_mid`` grows as the damper extends (the pantograph lowers), the
  damper-model convention. The lever ratio ``dx/dz_head = (dl/dtheta) / (dz/dtheta)`` is
  negative (raising compresses the damper) and varies with height.

Lagrange's equation for the one coordinate,
``M(theta) theta'' + 1/2 M'(theta) theta'^2 + V'(theta) = Q``, with the generalised inertia
``M = m1 (c1^2 + L1^2/12) + mA L1^2 + m2 |dG2/dtheta|^2 + m2 L2^2/12 phi'^2 + m3 z_B'^2``
(slender-rod arms, ``c1`` the lower arm's centre of mass from the pivot, ``G2`` the upper arm's
centre of mass, ``mA`` a point mass at the elbow, ``m3`` the head) and the potential energy
``V = g (m1 c1 sin theta + mA L1 sin theta + m2 z_G2 + m3 z_B)``.
"""

from __future__ import annotations

import dataclasses
import math

import numba
import numpy as np
from scipy.optimize import brentq

from workbench.damper import vmath
from workbench.errors import InputError
from workbench.pantograph.parameter_set import PantographParameters, as_parameters


@dataclasses.dataclass(frozen=True)
class FrameState:
    """Kinematic quantities at angles ``theta`` (arrays of one shape)."""

    theta: np.ndarray
    z: np.ndarray        # head height above the housed position [m]
    dz: np.ndarray       # dz/dtheta [m/rad]
    M: np.ndarray        # generalised inertia [kg m^2]
    dM: np.ndarray       # dM/dtheta [kg m^2/rad]
    V: np.ndarray        # potential energy of gravity, from the housed position [J]
    dV: np.ndarray       # dV/dtheta [N m/rad]
    x: np.ndarray        # damper displacement from mid-stroke [m], + = extended
    dx: np.ndarray       # dx/dtheta [m/rad]

    @property
    def lever_ratio(self) -> np.ndarray:
        """dx_damper / dz_head [-] (negative: raising compresses the damper)."""
        return self.dx / self.dz

    @property
    def head_inertia(self) -> np.ndarray:
        """Generalised inertia referred to the head height, M / (dz/dtheta)^2 [kg]."""
        return self.M / self.dz**2

    @property
    def head_weight(self) -> np.ndarray:
        """Gravity referred to the head height, V' / (dz/dtheta) [N]."""
        return self.dV / self.dz


_CONSTANTS = ("L1", "L2", "x_B", "lam", "m1", "m2", "m3", "mA", "c1", "g", "zB_housed", "V_housed",
              "l_mid", "r_c", "alpha", "D_x", "D_z")


@numba.njit(inline="always")
def _kinematics_from(sin, cos, q, s, sin_a, cos_a, c):
    """(z, dz, M, dM, V, dV, x, dx) from the angle's ``sin``, ``cos``, the upper arm's vertical rise
    ``q`` = L2 sin(phi) and horizontal reach ``s`` = L2 cos(phi), and the crank angle's ``sin_a``,
    ``cos_a`` (theta + alpha): the frame's algebra, shared by both kinematics below (inlined, it
    takes its caller's floating-point flags)."""
    L1, L2, lam, m1, m2, m3, mA, c1, g = c[0], c[1], c[3], c[4], c[5], c[6], c[7], c[8], c[9]
    ds, d2s = -L1 * sin, -L1 * cos
    dq = -s * ds / q
    d2q = -(ds * ds + s * d2s + dq * dq) / q
    zB = L1 * sin + q
    dzB = L1 * cos + dq
    d2zB = -L1 * sin + d2q
    dphi = -ds / q                          # phi' (sin phi = q / L2)
    d2phi = (-d2s * q + ds * dq) / (q * q)
    g2x, g2z = (1.0 - lam) * (-L1 * sin), (1.0 - lam) * L1 * cos + lam * dzB      # dG2/dtheta
    h2x, h2z = (1.0 - lam) * (-L1 * cos), -(1.0 - lam) * L1 * sin + lam * d2zB    # d2G2/dtheta2
    I1, I2 = m1 * L1 * L1 / 12.0, m2 * L2 * L2 / 12.0                             # slender rods
    M = m1 * c1 * c1 + I1 + mA * L1 * L1 + m2 * (g2x * g2x + g2z * g2z) + I2 * dphi * dphi + m3 * dzB * dzB
    dM = 2.0 * (m2 * (g2x * h2x + g2z * h2z) + I2 * dphi * d2phi + m3 * dzB * d2zB)
    zG2 = (1.0 - lam) * L1 * sin + lam * zB
    V = g * ((m1 * c1 + mA * L1) * sin + m2 * zG2 + m3 * zB) - c[11]
    dV = g * ((m1 * c1 + mA * L1) * cos + m2 * g2z + m3 * dzB)
    # damper: base point D to the crank point P = r_c (cos(theta + alpha), sin(theta + alpha))
    ex = c[13] * cos_a - c[15]
    ez = c[13] * sin_a - c[16]
    length = math.sqrt(ex * ex + ez * ez)
    dlength = c[13] * (-sin_a * ex + cos_a * ez) / length
    return zB - c[10], dzB, M, dM, V, dV, length - c[12], dlength


@numba.njit(cache=True, inline="always")
def kinematics_scalar(th, c):
    """(z, dz, M, dM, V, dV, x, dx) at one angle; ``c`` the constants in ``_CONSTANTS`` order."""
    L1, L2, xB = c[0], c[1], c[2]
    sin, cos = math.sin(th), math.cos(th)
    s = L1 * cos - xB                       # horizontal reach of the upper arm, L2 cos(phi)
    q2 = L2 * L2 - s * s
    if q2 <= 0.0:
        nan = math.nan
        return nan, nan, nan, nan, nan, nan, nan, nan
    a = th + c[14]
    return _kinematics_from(sin, cos, math.sqrt(q2), s, math.sin(a), math.cos(a), c)


@numba.njit(inline="always", fastmath=vmath.FASTMATH, error_model="numpy")
def kinematics_lanes(th, c, sin_alpha, cos_alpha):
    """:func:`kinematics_scalar` without branches or math-library calls, for loops over designs that
    LLVM vectorises: sin and cos from :func:`workbench.damper.vmath.sincos`, those of the crank angle
    ``theta + alpha`` by the addition theorem (``sin_alpha``, ``cos_alpha`` of ``c[14]``), NaN beyond
    the upper arm's reach from the square root itself. Agrees with it to a few ulp."""
    L1, L2, xB = c[0], c[1], c[2]
    sin, cos = vmath.sincos(th)
    s = L1 * cos - xB
    q2 = L2 * L2 - s * s
    q = math.sqrt(q2 if q2 > 0.0 else math.nan)
    nan_or_zero = q - q  # NaN beyond the reach: carried into every output, as kinematics_scalar's
    sin_a = sin * cos_alpha + cos * sin_alpha
    cos_a = cos * cos_alpha - sin * sin_alpha
    z, dz, M, dM, V, dV, x, dx = _kinematics_from(sin, cos, q, s, sin_a, cos_a, c)
    return z, dz, M, dM, V, dV, x + nan_or_zero, dx + nan_or_zero


@numba.njit(cache=True)
def kinematics(theta, c):
    """:func:`kinematics_scalar` over an array of angles; returns 8 arrays of its shape."""
    n = theta.shape[0]
    out = np.empty((8, n))
    for i in range(n):
        r = kinematics_scalar(theta[i], c)
        for k in range(8):
            out[k, i] = r[k]
    return out


class Frame:
    """The frame geometry of one pantograph parameter set; functions of ``theta`` broadcast."""

    def __init__(self, params: PantographParameters | None = None):
        p = self.params = as_parameters(params)
        self.L1, self.L2 = p.lower_arm_length, p.upper_arm_length
        self.x_B = self.L1 * np.cos(p.housed_lower_arm_angle) - self.L2 * np.cos(p.housed_upper_arm_angle)
        if not -self.L2 < self.L1 - self.x_B:  # pragma: no cover - guarded by the angle checks
            raise InputError("frame geometry: the upper arm cannot reach the guidance line")
        self.theta_housed = th_h = p.housed_lower_arm_angle
        # datums: heights and potential energy from the housed position; the mid-stroke length
        # from the housed margin (the housed frame rests on its buffers, not on the damper)
        self._zB_housed = self._V_housed = self._l_mid = 0.0
        self.constants = self._constants()
        raw = self.state(th_h)  # with zero datums: z_B, V and the damper length themselves
        self._zB_housed, self._V_housed = float(raw.z), float(raw.V)
        self._l_mid = float(raw.x) - (p.damper_stroke / 2 - p.damper_housed_margin)
        self.constants = self._constants()
        self.theta_top = self.theta_at_height(p.max_extension_height)

    def _constants(self) -> np.ndarray:
        p = self.params
        vals = {"L1": self.L1, "L2": self.L2, "x_B": self.x_B, "lam": p.upper_arm_cg_ratio,
                "m1": p.lower_arm_mass, "m2": p.upper_arm_mass, "m3": p.head_mass, "mA": p.elbow_mass,
                "c1": p.lower_arm_cg_ratio * self.L1, "g": p.gravity, "zB_housed": self._zB_housed,
                "V_housed": self._V_housed, "l_mid": self._l_mid, "r_c": p.damper_crank_radius,
                "alpha": p.damper_crank_angle, "D_x": p.damper_base_x, "D_z": p.damper_base_z}
        return np.array([vals[k] for k in _CONSTANTS], dtype=float)

    def state(self, theta) -> FrameState:
        """All kinematic quantities at ``theta`` [rad] (analytic derivatives)."""
        th = np.asarray(theta, dtype=float)
        out = kinematics(np.ascontiguousarray(th.ravel()), self.constants)
        if np.isnan(out[0]).any():
            bad = th.ravel()[np.isnan(out[0])]
            raise InputError(f"frame angle beyond the reach of the upper arm: theta = {np.degrees(bad[0])!r} deg")
        z, dz, M, dM, V, dV, x, dx = (a.reshape(th.shape) for a in out)
        return FrameState(theta=th, z=z, dz=dz, M=M, dM=dM, V=V, dV=dV, x=x, dx=dx)

    def height(self, theta) -> np.ndarray:
        """Head height above the housed position [m]."""
        return self.state(theta).z

    def damper_x(self, theta) -> np.ndarray:
        """Damper displacement from mid-stroke [m] (+ = extended)."""
        return self.state(theta).x

    def lever_ratio(self, theta) -> np.ndarray:
        """dx_damper / dz_head [-] at ``theta``."""
        return self.state(theta).lever_ratio

    def theta_at_height(self, z) -> np.ndarray | float:
        """Lower-arm angle [rad] at head height ``z`` [m] above housed (z is monotone in theta)."""
        z = np.asarray(z, dtype=float)
        lo, hi = self.theta_housed - 0.05, np.pi / 2 - 1e-6  # a little below housed .. lower arm upright
        out = np.empty(z.shape)
        for i, zi in np.ndenumerate(z):  # scalar root finds: used for set-up, not in time loops
            z_lo, z_hi = float(self.height(lo)), float(self.height(hi))
            if not z_lo <= zi <= z_hi:
                raise InputError(f"head height {float(zi)!r} m is outside the frame's reach "
                                 f"({z_lo:.3f} .. {z_hi:.3f} m above housed)")
            out[i] = brentq(lambda t: float(self.height(t)) - zi, lo, hi, xtol=1e-14)
        return float(out) if out.ndim == 0 else out

    @property
    def mid_stroke_length(self) -> float:
        """Damper eye-to-eye length at mid-stroke [m] (set by the housed margin)."""
        return self._l_mid


def size_damper_crank(params: PantographParameters | None = None, *,
                      margin: float | None = None) -> tuple[float, float]:
    """Crank radius [m] and crank angle [rad] that make the damper stroke span the head travel.

    The crank is perpendicular to the damper line at mid-travel (most stroke per angle), and its
    radius is such that the damper moves ``damper_stroke - 2 margin`` between the housed position and
    the top of the range; ``margin`` [m] defaults to the installation's ``damper_housed_margin``.
    Used to document ``damper_crank_radius`` and ``damper_crank_angle``.
    """
    p = as_parameters(params)
    margin = p.damper_housed_margin if margin is None else float(margin)
    frame = Frame(p)
    th_h, th_t = frame.theta_housed, frame.theta_top
    th_mid = 0.5 * (th_h + th_t)

    def angle_for(r):
        a = np.pi / 2 - th_mid
        for _ in range(60):  # fixed point: the crank normal to the line from D to P
            px, pz = r * np.cos(th_mid + a), r * np.sin(th_mid + a)
            a = np.arctan2(pz - p.damper_base_z, px - p.damper_base_x) + np.pi / 2 - th_mid
        return a

    def span(r):
        f = Frame(p.replace(damper_crank_radius=r, damper_crank_angle=angle_for(r)))
        return float(f.damper_x(th_h) - f.damper_x(th_t)) - (p.damper_stroke - 2 * margin)

    reach = float(np.hypot(p.damper_base_x, p.damper_base_z))
    r = brentq(span, 1e-3 * reach, 0.5 * reach, xtol=1e-12)  # a crank shorter than half the damper
    return r, angle_for(r)

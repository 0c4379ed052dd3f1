"""The pneumatic drive: the air in the bellows, fed and vented through throttles of the valve plate.

The bellows (air spring) acts on the lower-arm shaft through a cam. Its air obeys a mass balance
and a polytropic law, and its volume follows the frame angle:

- **flow through a throttle** (ISO 6358-1, sonic conductance ``C`` [m^3/(s Pa)] and critical
  pressure ratio ``b``), from the higher pressure ``p_up`` to the lower ``p_dn``, ``r = p_dn/p_up``::

      m' = C p_up rho_0 sqrt(T_0/T_up)                          r <= b      (choked)
      m' = C p_up rho_0 sqrt(T_0/T_up) sqrt(1 - ((r - b)/(1 - b))^2)  b < r <= r_lam
      m' linear in (1 - r) down to zero at r = 1                 r > r_lam   (laminar)

  ``rho_0 = 1.185 kg/m^3`` and ``T_0 = 293.15 K`` are the standard's reference conditions; the
  laminar branch (ISO 6358-1:2013 treats ``r > 0.999`` as laminar) removes the infinite slope of
  the square root at ``r = 1``, which no implicit step could settle.
- **polytropic air** (Richer & Hurmuzlu 2000, their Eq. 18 with one exponent ``n`` for filling and
  venting): ``p' = (n / V) (R T m' - p V')``. Written for ``P = p V^n`` it reads
  ``P' = n R T V^(n-1) m'``, so a closed bellows keeps ``p V^n`` exactly, whatever the step.
- **bellows volume through the cam.** The cam of a single-arm pantograph is profiled so that the
  static contact force is the same at every height. Ideal, that fixes the bellows volume as a
  function of the frame angle: at the set gauge pressure ``p_set`` the virtual work of the air,
  ``p_set dV_b``, equals that of gravity and the static force, ``dV + F_s dz``, so
  ``V_b(theta) = V_0 + (V(theta) + F_s z(theta)) / p_set`` (``V`` and ``z`` from the housed
  position, :mod:`workbench.pantograph.frame`). The torque of the air at gauge pressure ``p_g`` is
  ``p_g dV_b/dtheta``; with the bellows' effective area ``A_e`` the cam's lever arm is
  ``dV_b/dtheta / A_e`` and the bellows stroke ``(V_b - V_0) / A_e``.

As the frame rises the bellows grows and its pressure sags unless the throttle keeps up: a
throttled supply holds the head to a slow, steady rise, and the exhaust throttle does the same
when lowering (the weight compresses the air it has to let out).

References
----------
ISO 6358-1:2013, Pneumatic fluid power -- Determination of flow-rate characteristics of
components using compressible fluids -- Part 1 (quoted from memory: check the laminar limit).
J. Richer, Y. Hurmuzlu, "A high performance pneumatic force actuator system: Part I -- nonlinear
mathematical model", ASME J. Dyn. Syst. Meas. Control 122 (2000) 416-425.
"""

from __future__ import annotations

import dataclasses
import math

import numba
import numpy as np

from workbench.errors import InputError
from workbench.pantograph.parameter_set import PantographParameters, as_parameters

LAMINAR_RATIO = 0.999   # ISO 6358-1:2013: above this pressure ratio the flow is laminar (linear in dp)
EXHAUSTS = ("lowering_throttle", "quick_exhaust")
BELLOWS_ITERATIONS = 80  # of the bellows' safeguarded Newton (it converges in a few)


@numba.njit(cache=True, inline="always", error_model="numpy")
def throttle_flow_slope(p_a, p_b, C, b, T, rho0, T0):
    """Mass flow [kg/s] through one throttle of conductance ``C > 0`` from ``p_a`` to ``p_b``
    [Pa abs] (negative: b to a) and its derivative with respect to ``p_b`` [kg/(s Pa)].

    Written without branches (the laws' pieces chosen by selects) so that loops over designs
    vectorise with it inlined. Slope: ``scale phi'(r) / p_up`` downstream of the flow's direction,
    ``-(scale / p_up) (phi - r phi')`` upstream, ``phi`` the law of the module docstring.
    """
    rev = p_b > p_a
    up = p_b if rev else p_a
    r = (p_a if rev else p_b) / up
    k = C * rho0 * math.sqrt(T0 / T)
    ib = 1.0 / (1.0 - b)
    u = (r - b) * ib
    u_lam = (LAMINAR_RATIO - b) * ib
    s_lam = math.sqrt(1.0 - u_lam * u_lam)
    choked = r <= b
    laminar = r > LAMINAR_RATIO
    root = math.sqrt(1.0 if choked | laminar else 1.0 - u * u)
    phi = 1.0 if choked else (s_lam * (1.0 - r) / (1.0 - LAMINAR_RATIO) if laminar else root)
    dphi = 0.0 if choked else (-s_lam / (1.0 - LAMINAR_RATIO) if laminar else -u * ib / root)
    m = k * up * phi
    return (-m if rev else m), (-k * (phi - r * dphi) if rev else k * dphi)


@numba.njit(cache=True, inline="always", error_model="numpy")
def throttle_flow_scalar(p_a, p_b, C, b, T, rho0, T0):
    """Mass flow [kg/s] through one throttle from ``p_a`` to ``p_b`` [Pa abs] (negative: b to a)."""
    if C <= 0.0 or p_a == p_b:
        return 0.0
    return throttle_flow_slope(p_a, p_b, C, b, T, rho0, T0)[0]


def throttle_mass_flow(p_from, p_to, conductance, critical_ratio, temperature=293.15, reference_density=1.185,
                       reference_temperature=293.15) -> np.ndarray:
    """Mass flow through a throttle, ISO 6358-1 (see the module docstring); broadcasts.

    Parameters
    ----------
    p_from, p_to : [Pa] absolute pressures on either side; the flow is positive from ``p_from`` to ``p_to``
    conductance : [m^3/(s Pa)] sonic conductance C (1 dm^3/(s bar) = 1e-8 m^3/(s Pa))
    critical_ratio : [-] critical pressure ratio b, in [0, 1)
    temperature : [K] upstream stagnation temperature
    reference_density, reference_temperature : [kg/m^3], [K] the standard's reference conditions

    Returns
    -------
    mass flow [kg/s]
    """
    if not 0.0 <= float(critical_ratio) < LAMINAR_RATIO:
        raise InputError(f"critical pressure ratio b must be in [0, {LAMINAR_RATIO}), got {critical_ratio!r}")
    a, bb, c = np.broadcast_arrays(np.asarray(p_from, float), np.asarray(p_to, float), np.asarray(conductance, float))
    out = np.empty(a.shape)
    for i in np.ndindex(a.shape):  # scalar kernel shared with the time loop: one law, one place
        out[i] = throttle_flow_scalar(a[i], bb[i], c[i], float(critical_ratio), float(temperature),
                                      float(reference_density), float(reference_temperature))
    return out


@numba.njit(cache=True, inline="always", error_model="numpy")
def bellows_newton_iteration(p1, lo, hi, p0, P0, V1n, g, p_port, C, a):
    """One iteration of :func:`bellows_pressure_from`'s safeguarded Newton from ``p1`` in the
    bracket ``(lo, hi)``: returns (next p1, lo, hi, converged). No branch (selects), so that hosts
    with designs in vector lanes iterate it in lockstep with the same arithmetic."""
    m1, dm = throttle_flow_slope(p_port, 0.5 * (p0 + p1), C, a[3], a[2], a[4], a[5])
    f = p1 * V1n - P0 - g * m1
    up = f > 0.0
    hi = p1 if up else hi
    lo = lo if up else p1
    df = V1n - 0.5 * g * dm  # the flow's analytic slope, at the mid-step pressure 0.5 (p0 + p1)
    step_ok = df > 0.0
    nxt = p1 - f / df if step_ok else 0.5 * (lo + hi)
    # converged before the bracket test: at the root the residual is round-off of either sign,
    # and a Newton step of a few ulp onto the bracket's end must not turn into a bisection
    done = step_ok & (abs(nxt - p1) <= 1e-12 * p1 + 1e-9)
    outside = not ((lo < nxt) & (nxt < hi))
    mid = 0.5 * (lo + hi)
    bisect = outside & (not done)
    done = done | (bisect & (abs(mid - p1) <= 1e-12 * p1 + 1e-9))
    return (mid if bisect else nxt), lo, hi, done


@numba.njit(cache=True)
def bellows_pressure_from(p0, V0, V1, dt, p_port, C, a, guess):
    """Bellows pressure [Pa abs] at the end of a step in which the volume goes ``V0 -> V1`` [m^3].

    Implicit midpoint rule of ``(p V^n)' = n R T V^(n-1) m'(p)`` with the flow through a throttle of
    conductance ``C`` to a port at ``p_port`` evaluated at the mid-step pressure. ``a`` holds
    ``(n, R, T, b, rho0, T0)``. The residual is strictly increasing in ``p1`` (more pressure, less
    inflow or more outflow), so a safeguarded Newton/bisection finds the one root. Returns
    ``(p1, ok)``. Newton starts from ``guess`` [Pa abs] (a host iterating on the step passes its
    last pass's pressure); :func:`bellows_pressure_step` from the closed bellows' ``p0 (V0/V1)^n``.
    """
    n, R, T = a[0], a[1], a[2]
    P0 = p0 * V0**n
    Vm = 0.5 * (V0 + V1)
    g = dt * n * R * T * Vm ** (n - 1.0)
    V1n = V1**n
    if C <= 0.0:
        return P0 / V1n, True
    lo, hi = 0.0, 2.0 * max(P0 / V1n, p_port) + 1.0
    p1 = min(max(guess, lo), hi)
    for _ in range(BELLOWS_ITERATIONS):
        p1, lo, hi, done = bellows_newton_iteration(p1, lo, hi, p0, P0, V1n, g, p_port, C, a)
        if done:
            return p1, True
    return p1, False


@numba.njit(cache=True, inline="always")
def bellows_pressure_step(p0, V0, V1, dt, p_port, C, a):
    """:func:`bellows_pressure_from` starting from the closed bellows' pressure ``p0 (V0/V1)^n``."""
    return bellows_pressure_from(p0, V0, V1, dt, p_port, C, a, p0 * (V0 / V1) ** a[0])


@dataclasses.dataclass(frozen=True)
class PneumaticDrive:
    """The drive's constants for one parameter set, SI; build with :func:`pneumatic_drive`.

    ``set_pressure`` is gauge [Pa]; pressures in the time loop are absolute.
    """

    atmospheric_pressure: float     # [Pa]
    set_pressure: float             # [Pa] gauge: the bellows pressure of the static contact force
    dead_volume: float              # [m^3] bellows and pipework in the housed position
    effective_area: float           # [m^2] of the bellows (fixes the cam lever and the stroke)
    raising_conductance: float      # [m^3/(s Pa)]
    lowering_conductance: float     # [m^3/(s Pa)]
    quick_exhaust_conductance: float  # [m^3/(s Pa)]
    air: np.ndarray                 # (n, R, T, b, rho0, T0) for the compiled step

    @property
    def supply_pressure(self) -> float:
        """Absolute pressure behind the raising throttle [Pa]: the regulator's set pressure."""
        return self.atmospheric_pressure + self.set_pressure

    def exhaust_conductance(self, exhaust: str) -> float:
        """Conductance [m^3/(s Pa)] of the lowering path: the valve plate's lowering throttle, or the
        automatic dropping device's quick-exhaust valve in parallel with it."""
        if exhaust not in EXHAUSTS:
            raise InputError(f"exhaust must be one of {EXHAUSTS}, got {exhaust!r}")
        if exhaust == "lowering_throttle":
            return self.lowering_conductance
        return self.lowering_conductance + self.quick_exhaust_conductance

    def volume(self, potential, height, static_force) -> np.ndarray:
        """Bellows volume [m^3] from the frame's potential energy [J] and head height [m] above
        housed, through the ideal constant-force cam: ``V_0 + (V + F_s z) / p_set``."""
        return self.dead_volume + (np.asarray(potential) + static_force * np.asarray(height)) / self.set_pressure


def pneumatic_drive(params: PantographParameters | None = None) -> PneumaticDrive:
    """The pneumatic drive of a pantograph parameter set."""
    p = as_parameters(params)
    if not 0.0 <= p.throttle_critical_ratio < LAMINAR_RATIO:
        raise InputError(f"pantograph parameter 'throttle_critical_ratio' must be in [0, {LAMINAR_RATIO}), "
                         f"got {p.throttle_critical_ratio!r}")
    if not 1.0 <= p.polytropic_exponent <= 1.4:
        raise InputError("pantograph parameter 'polytropic_exponent' must be in [1.0, 1.4] (isothermal .. "
                         f"adiabatic air), got {p.polytropic_exponent!r}")
    air = np.array([p.polytropic_exponent, p.air_gas_constant, p.air_temperature, p.throttle_critical_ratio,
                    p.air_reference_density, p.air_reference_temperature])
    return PneumaticDrive(atmospheric_pressure=p.atmospheric_pressure, set_pressure=p.bellows_set_pressure,
                          dead_volume=p.bellows_dead_volume, effective_area=p.bellows_effective_area,
                          raising_conductance=p.raising_throttle_conductance,
                          lowering_conductance=p.lowering_throttle_conductance,
                          quick_exhaust_conductance=p.quick_exhaust_conductance, air=air)


def bellows_geometry(frame, theta) -> dict[str, np.ndarray]:
    """Bellows volume [m^3], stroke [m] and cam lever arm [m] at frame angles ``theta`` [rad].

    ``frame`` is a :class:`~workbench.pantograph.frame.Frame`; the cam is the ideal constant-force
    one (module docstring), the lever arm ``dV_b/dtheta / A_e`` and the stroke ``(V_b - V_0) / A_e``.
    """
    drive = pneumatic_drive(frame.params)
    st = frame.state(theta)
    F_s = frame.params.static_contact_force
    vol = drive.volume(st.V, st.z, F_s)
    return {"volume_m3": vol, "stroke_m": (vol - drive.dead_volume) / drive.effective_area,
            "cam_lever_m": (st.dV + F_s * st.dz) / drive.set_pressure / drive.effective_area}


def air_spring_stiffness(frame, theta, level) -> np.ndarray:
    """Stiffness [N/m] of the closed bellows referred to the head, at angle ``theta`` [rad] and
    bellows level ``level`` [-] (gauge over set pressure).

    A closed bellows keeps ``p V^n``; a head displacement ``dz`` changes the volume by
    ``dV_b = (dV_b/dz) dz`` and the pressure by ``-n p dV_b / V_b``, so the force at the head,
    ``p_g dV_b/dz``, changes by ``-n p (dV_b/dz)^2 / V_b`` per metre (``p`` absolute). With the
    frame's inertia at the head this is the air spring on which the frame rises and falls.
    """
    drive = pneumatic_drive(frame.params)
    st = frame.state(theta)
    F_s = frame.params.static_contact_force
    dVdz = (st.head_weight + F_s) / drive.set_pressure
    p_abs = drive.atmospheric_pressure + np.asarray(level, dtype=float) * drive.set_pressure
    return drive.air[0] * p_abs * dVdz**2 / drive.volume(st.V, st.z, F_s)

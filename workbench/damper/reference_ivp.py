"""Design-by-design integration with ``scipy.integrate.solve_ivp``: the independent reference.

This is the baseline a user would otherwise write: the same ODE as the dynamic solver,
``dP/dt = (A|v| - Q_work(P, x) - Q_leak(P)) / (V(x) kappa(P))`` (eqs. 3-4, 8, 10-18), integrated
by a general-purpose stiff integrator for one design at a time. Used by the tests (agreement of
the vectorised solver) and by the benchmark (speed baseline); not for production runs.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from workbench.damper import model, oil
from workbench.damper.design import DamperDesigns
from workbench.excitation import Excitation


def pressure_rate(design: DamperDesigns, t: float, P: float, excitation: Excitation) -> float:
    """dP/dt [Pa/s] of a single design at time ``t``; x, v interpolated from the excitation.

    Parameters
    ----------
    design : DamperDesigns
        A batch of one design [SI].
    t : float
        Time [s].
    P : float
        Chamber pressure [Pa gauge]; negative values are taken as 0 (the reservoir's pressure).
    excitation : Excitation
        Displacement [m] and velocity [m/s] against time [s]; a sinusoid is evaluated exactly.

    Returns
    -------
    float
        dP/dt [Pa/s]; not negative at P <= 0 (P cannot fall below the reservoir's).

    Notes
    -----
    ``dP/dt = (A|v| - Q_work - Q_leak) / (V kappa)``: continuity of eqs. (3)-(4) and (8) with the
    flows of eqs. (10)-(18).
    """
    if excitation.frequency is not None:
        w = 2 * np.pi * excitation.frequency
        x = -excitation.amplitude * np.cos(w * t)
        v = excitation.amplitude * w * np.sin(w * t)
    else:
        x = np.interp(t, excitation.t, excitation.x)
        v = np.interp(t, excitation.t, excitation.v)
    Pc = max(P, 0.0)
    xa, va, Pa = np.array([x]), np.array([v]), np.array([[Pc]])
    q = model.flows(design, xa, va, Pa)
    volume = model.pressurised_volume(design, xa[None, :], va[None, :])[0, 0]
    p = design.params
    kappa = oil.storage_coefficient(Pc + p["P0"][0], p["eps0"][0], p["P0"][0], p["beta_e0"][0])
    rate = q["storage"][0, 0] / (volume * kappa)
    return max(rate, 0.0) if Pc <= 0.0 else rate  # P cannot fall below the reservoir's


def simulate_ivp(design: DamperDesigns, excitation: Excitation, *, method: str = "LSODA",
                 rtol: float = 1e-8, atol: float = 1.0, max_step: float | None = None):
    """Pressure and force histories (samples,) of ONE design, by ``solve_ivp``.

    Returns (pressure [Pa], force [N], solve_ivp result). ``atol`` is in Pa.

    Parameters
    ----------
    design : DamperDesigns
        A batch of one design [SI].
    excitation : Excitation
        Displacement [m] and velocity [m/s] at the sample times [s].
    method : str
        ``scipy.integrate.solve_ivp`` method [-].
    rtol : float
        Relative tolerance of the integrator [-].
    atol : float
        Absolute tolerance of the integrator [Pa].
    max_step : float, optional
        Largest step of the integrator [s]; default: the integrator's own.

    Returns
    -------
    P : numpy.ndarray, shape (samples,)
        Chamber pressure [Pa gauge].
    F : numpy.ndarray, shape (samples,)
        Damper force, positive in tension [N].
    sol : scipy.integrate OdeResult
        The integrator's result (status, number of evaluations).

    Raises
    ------
    ValueError
        When ``design`` holds more than one design.

    Notes
    -----
    The single-pressure ODE of eqs. (3)-(4), (8), (10)-(18); force from eqs. (1)-(2).
    """
    if len(design) != 1:
        raise ValueError("simulate_ivp integrates one design at a time")
    t = excitation.t
    kw = {} if max_step is None else {"max_step": max_step}
    sol = solve_ivp(lambda tt, y: [pressure_rate(design, tt, y[0], excitation)], (t[0], t[-1]), [0.0],
                    method=method, t_eval=t, rtol=rtol, atol=atol, **kw)
    P = np.maximum(sol.y[0], 0.0)
    F = model.force(design, excitation.v, P[None, :])[0]
    return P, F, sol

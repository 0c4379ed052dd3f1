"""Oil properties with entrained air, eqs. (5)-(8) of the paper.

All laws take the **absolute** pressure ``p_abs = P + P0`` [Pa] (design note: with gauge pressure
the air terms divide by zero at rest). Temperatures in degC; only ``T - T0`` enters.
``register_jitable`` keeps them plain numpy functions when called from Python and compiles them
into the time-stepping kernel when called from numba code: one source for both.
"""

from __future__ import annotations

import numpy as np
from numba.extending import register_jitable


def _laws(exp, log, compile):
    """The laws of eqs. (5)-(8) with the given ``exp`` and ``log``, each function wrapped by ``compile``:
    numpy's and ``register_jitable`` for the module's functions (plain numpy from Python, the math
    library's in compiled code), the polynomial ones of :mod:`workbench.damper.vmath` and an inlined
    ``njit`` for the vector kernels (:mod:`workbench.damper.lanes_single`): one source of the laws."""
    @compile
    def viscosity(p_abs, T, mu0, eps0, P0, alpha_p, lambda_T, T0):
        """Dynamic viscosity [Pa s], eq. (5): ``mu0 (1 + 1.5 eps0 P0/P) exp(alpha_p (P-P0) - lambda (T-T0))``.

        Parameters
        ----------
        p_abs : array_like
            Absolute pressure P = gauge + P0 [Pa] (absolute: the air terms divide by P).
        T : array_like
            Oil temperature [degC].
        mu0 : array_like
            Viscosity of the oil at P0 and T0 [Pa s].
        eps0 : array_like
            Volume fraction of entrained air at P0 [-].
        P0 : array_like
            Atmospheric (reference) absolute pressure [Pa].
        alpha_p : array_like
            Pressure-viscosity coefficient [1/Pa].
        lambda_T : array_like
            Temperature-viscosity coefficient [1/K] (only T - T0 enters).
        T0 : array_like
            Reference temperature of the oil data [degC].

        Returns
        -------
        array_like
            Dynamic viscosity mu [Pa s], broadcast shape of the inputs.

        Notes
        -----
        Eq. (5) of the paper.
        """
        return mu0 * (1.0 + 1.5 * eps0 * P0 / p_abs) * exp(alpha_p * (p_abs - P0) - lambda_T * (T - T0))


    @compile
    def viscosity_log_derivative(p_abs, eps0, P0, alpha_p):
        """d ln(mu)/dP [1/Pa] of eq. (5): ``alpha_p - 1.5 c / (P (P + 1.5 c))`` with ``c = eps0 P0``.

        Parameters
        ----------
        p_abs : array_like
            Absolute pressure P = gauge + P0 [Pa] (absolute: the air terms divide by P).
        eps0 : array_like
            Volume fraction of entrained air at P0 [-].
        P0 : array_like
            Atmospheric (reference) absolute pressure [Pa].
        alpha_p : array_like
            Pressure-viscosity coefficient [1/Pa].

        Returns
        -------
        array_like
            d ln(mu)/dP [1/Pa].

        Notes
        -----
        Derivative of eq. (5) with respect to the absolute pressure.
        """
        c = 1.5 * eps0 * P0
        return alpha_p - c / (p_abs * (p_abs + c))


    @compile
    def compressibility(p_abs, eps0, P0, beta_e0):
        """Oil compressibility beta [1/Pa], eq. (7); ``beta_e0`` is the bulk modulus of pure oil [Pa].

        Parameters
        ----------
        p_abs : array_like
            Absolute pressure P = gauge + P0 [Pa] (absolute: the air terms divide by P).
        eps0 : array_like
            Volume fraction of entrained air at P0 [-].
        P0 : array_like
            Atmospheric (reference) absolute pressure [Pa].
        beta_e0 : array_like
            Bulk modulus of the pure oil [Pa].

        Returns
        -------
        array_like
            Compressibility beta of the oil-air mixture [1/Pa].

        Notes
        -----
        Eq. (7) of the paper.
        """
        return (1.0 + eps0 * beta_e0 * P0 / (p_abs * p_abs)) / (1.0 + eps0 * P0 / p_abs) / beta_e0


    @compile
    def density(p_abs, T, rho0, eps0, P0, beta_e0, alpha_T, T0):
        """Density [kg/m^3], eq. (6), with beta from eq. (7) at the same pressure.

        Parameters
        ----------
        p_abs : array_like
            Absolute pressure P = gauge + P0 [Pa] (absolute: the air terms divide by P).
        T : array_like
            Oil temperature [degC].
        rho0 : array_like
            Density of the pure oil at P0 and T0 [kg/m^3].
        eps0 : array_like
            Volume fraction of entrained air at P0 [-].
        P0 : array_like
            Atmospheric (reference) absolute pressure [Pa].
        beta_e0 : array_like
            Bulk modulus of the pure oil [Pa].
        alpha_T : array_like
            Thermal expansion coefficient [1/K] (only T - T0 enters).
        T0 : array_like
            Reference temperature of the oil data [degC].

        Returns
        -------
        array_like
            Density rho of the oil-air mixture [kg/m^3].

        Notes
        -----
        Eq. (6) of the paper, beta from eq. (7).
        """
        beta = compressibility(p_abs, eps0, P0, beta_e0)
        return rho0 / (1.0 + eps0 * P0 / p_abs) * exp(beta * (p_abs - P0) - alpha_T * (T - T0))


    @compile
    def storage_coefficient(p_abs, eps0, P0, beta_e0):
        """kappa = (1/rho) d rho/dP [1/Pa]: the bracket of eq. (8) divided through by rho0/rho.

        ``kappa = beta + eps0 P0 / (P (P + eps0 P0))`` (beta from eq. 7, held constant in the
        derivative as the paper does). In partial fractions, with ``c = eps0 P0``,
        ``kappa = 1/beta_e0 + 2/P - (2 + c/beta_e0)/(P + c)``, which :func:`storage_integral` integrates.

        Parameters
        ----------
        p_abs : array_like
            Absolute pressure P = gauge + P0 [Pa] (absolute: the air terms divide by P).
        eps0 : array_like
            Volume fraction of entrained air at P0 [-].
        P0 : array_like
            Atmospheric (reference) absolute pressure [Pa].
        beta_e0 : array_like
            Bulk modulus of the pure oil [Pa].

        Returns
        -------
        array_like
            Storage coefficient kappa [1/Pa].

        Notes
        -----
        Eq. (8) of the paper (its pressure bracket), with eq. (7).
        """
        c = eps0 * P0
        return compressibility(p_abs, eps0, P0, beta_e0) + c / (p_abs * (p_abs + c))


    @compile
    def storage_integral(p_abs, eps0, P0, beta_e0):
        """S(P) = integral of kappa dP [-], closed form (see :func:`storage_coefficient`).

        The implicit step stores ``V dS`` instead of ``V kappa dP``: S is strictly increasing, so the
        step residual stays monotone in P and the per-design Newton solve has a unique root.

        Parameters
        ----------
        p_abs : array_like
            Absolute pressure P = gauge + P0 [Pa] (absolute: the air terms divide by P).
        eps0 : array_like
            Volume fraction of entrained air at P0 [-].
        P0 : array_like
            Atmospheric (reference) absolute pressure [Pa].
        beta_e0 : array_like
            Bulk modulus of the pure oil [Pa].

        Returns
        -------
        array_like
            S(P) - S(P0) [-] (zero at P = P0).

        Notes
        -----
        Closed-form integral of the storage coefficient of eq. (8).
        """
        c = eps0 * P0
        # logs of P/P0 rather than P: the same derivative, but S stays O(1) near P0 (less cancellation)
        return (p_abs - P0) / beta_e0 + 2.0 * log(p_abs / P0) - (2.0 + c / beta_e0) * log((p_abs + c) / P0)

    return viscosity, viscosity_log_derivative, compressibility, density, storage_coefficient, storage_integral


(viscosity, viscosity_log_derivative, compressibility, density, storage_coefficient,
 storage_integral) = _laws(np.exp, np.log, register_jitable)


@register_jitable
def eq8_bracket(p_abs, T, rho0, eps0, P0, beta_e0, alpha_T, T0):
    """The pressure bracket of eq. (8) as printed, times ``rho0/rho e^(...)`` (for a test of kappa).

    ``(rho0/rho) e^{beta(P-P0)-alpha_T(T-T0)} (beta P^2 + beta eps0 P0 P + eps0 P0)/(P + eps0 P0)^2``

    Parameters
    ----------
    p_abs : array_like
        Absolute pressure P = gauge + P0 [Pa] (absolute: the air terms divide by P).
    T : array_like
        Oil temperature [degC].
    rho0 : array_like
        Density of the pure oil at P0 and T0 [kg/m^3].
    eps0 : array_like
        Volume fraction of entrained air at P0 [-].
    P0 : array_like
        Atmospheric (reference) absolute pressure [Pa].
    beta_e0 : array_like
        Bulk modulus of the pure oil [Pa].
    alpha_T : array_like
        Thermal expansion coefficient [1/K] (only T - T0 enters).
    T0 : array_like
        Reference temperature of the oil data [degC].

    Returns
    -------
    array_like
        The bracket, equal to kappa [1/Pa].

    Notes
    -----
    Eq. (8) of the paper as printed.
    """
    beta = compressibility(p_abs, eps0, P0, beta_e0)
    rho = density(p_abs, T, rho0, eps0, P0, beta_e0, alpha_T, T0)
    c = eps0 * P0
    pre = rho0 / rho * np.exp(beta * (p_abs - P0) - alpha_T * (T - T0))
    return pre * (beta * p_abs**2 + beta * c * p_abs + c) / (p_abs + c) ** 2

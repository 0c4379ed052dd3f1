"""Oil laws (5)-(8): the storage coefficient is the bracket of eq. (8), and its closed-form integral."""

import numpy as np
import pytest

from workbench.damper import oil, reference_design

REF = {k: float(v[0]) for k, v in reference_design().params.items()}
P_ABS = np.geomspace(REF["P0"], 1e8, 60)


def test_storage_coefficient_is_the_bracket_of_eq8():
    # algebraic identity: the two forms must agree to rounding (1e-12 relative)
    a = oil.storage_coefficient(P_ABS, REF["eps0"], REF["P0"], REF["beta_e0"])
    b = oil.eq8_bracket(P_ABS, REF["T"], REF["rho0"], REF["eps0"], REF["P0"], REF["beta_e0"], REF["alpha_T"], REF["T0"])
    np.testing.assert_allclose(a, b, rtol=1e-12)


def test_storage_integral_differentiates_to_kappa():
    # central differences with h = 1e-4 P: truncation and rounding errors both ~1e-8 relative
    h = 1e-4 * P_ABS
    S = lambda p: oil.storage_integral(p, REF["eps0"], REF["P0"], REF["beta_e0"])  # noqa: E731
    numeric = (S(P_ABS + h) - S(P_ABS - h)) / (2 * h)
    exact = oil.storage_coefficient(P_ABS, REF["eps0"], REF["P0"], REF["beta_e0"])
    np.testing.assert_allclose(numeric, exact, rtol=1e-6)


def test_air_free_oil_has_the_bulk_modulus_of_pure_oil():
    kappa = oil.storage_coefficient(P_ABS, 0.0, REF["P0"], REF["beta_e0"])
    np.testing.assert_allclose(kappa, 1.0 / REF["beta_e0"], rtol=1e-14)


def test_entrained_air_softens_the_oil_most_at_low_pressure():
    kappa = oil.storage_coefficient(P_ABS, REF["eps0"], REF["P0"], REF["beta_e0"])
    assert np.all(np.diff(kappa) < 0)
    assert kappa[0] > 5 / REF["beta_e0"]  # air dominates near atmospheric pressure (0.05 % air)
    assert kappa[-1] == pytest.approx(1 / REF["beta_e0"], rel=0.01)


def test_reference_state_values():
    # at P = P0 and T = T0: mu = mu0 (1 + 1.5 eps0), rho = rho0 / (1 + eps0) (eqs. 5-6)
    r = REF
    mu = oil.viscosity(r["P0"], r["T0"], r["mu0"], r["eps0"], r["P0"], r["alpha_p"], r["lambda_T"], r["T0"])
    rho = oil.density(r["P0"], r["T0"], r["rho0"], r["eps0"], r["P0"], r["beta_e0"], r["alpha_T"], r["T0"])
    assert mu == pytest.approx(REF["mu0"] * (1 + 1.5 * REF["eps0"]), rel=1e-14)
    assert rho == pytest.approx(REF["rho0"] / (1 + REF["eps0"]), rel=1e-14)
    hot = oil.viscosity(REF["P0"], 45.0, REF["mu0"], REF["eps0"], REF["P0"], REF["alpha_p"], REF["lambda_T"], REF["T0"])
    assert hot == pytest.approx(mu * np.exp(-REF["lambda_T"] * 25.0), rel=1e-14)

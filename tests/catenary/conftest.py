"""Shared fixtures of the catenary tests: one EN 50318 catenary and its 300 km/h passage."""

from __future__ import annotations

import pytest

from workbench.catenary import Catenary, reference_pantograph, simulate_passage

#: Element size and time step the workbench states as converged (see test_catenary_convergence).
ELEMENT_SIZE_M = 0.25
TIME_STEP_S = 1e-3


@pytest.fixture(scope="session")
def stated_numerics():
    """(element size [m], time step [s]) the workbench states as converged."""
    return ELEMENT_SIZE_M, TIME_STEP_S


@pytest.fixture(scope="session")
def en50318():
    return Catenary.from_parameters("en50318", element_size_m=ELEMENT_SIZE_M)


@pytest.fixture(scope="session")
def en50318_run_300(en50318):
    """The reference passage at 300 km/h (ten spans, ~7.2 s simulated)."""
    return simulate_passage(en50318, reference_pantograph("en50318", 300.0), 300.0, time_step_s=TIME_STEP_S)

"""The compression valve with an as-built stack's lift table (valve.table_lift in the kernels).

Eq. (17) is the one-knot table, so the J6H36 design without a table, with an explicit one-knot
table and with a table whose extra knots do not bend the line give the same results; a tapered
stack's table runs in both kernels, which agree, and its flows follow the table.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from workbench.damper.design import make_batch, reference_design
from workbench.damper.model import VALVE_LIFT_TABLE, flows, lift_knots, oil_state
from workbench.damper.simulate import simulate
from workbench.damper.valve import LIFT_KNOTS
from workbench.excitation import sinusoid
from workbench.shim.contact import lift_table
from workbench.shim.stack import shim_stack

EX = sinusoid(amplitude=0.02, frequency=1.0, cycles=1, samples_per_cycle=400)


def _with_tables(design, rows):
    """``len(rows)`` copies of ``design``; row i carries the lift table ``(knots [Pa], slopes [m/Pa])``
    (None: no table, eq. 17)."""
    batch = make_batch(design, n=len(rows))
    tab = np.full((len(rows), LIFT_KNOTS, 2), np.nan)
    for i, row in enumerate(rows):
        if row is not None:
            p, s = row
            tab[i, :, 0], tab[i, :, 1] = np.inf, 0.0
            tab[i, :len(p), 0], tab[i, :len(p), 1] = p, s
    return dataclasses.replace(batch, params={**batch.params, VALVE_LIFT_TABLE: tab})


def _eq17_slope(d):
    p = d.params
    return float(p["Cw"][0] / (p["E"][0] * d.sum_h3[0]))  # per unit face pressure (Ce applied by the model)


def _tapered():
    return lift_table(shim_stack([8e-3, 7e-3, 6e-3], [0.5e-3, 0.5e-3, 0.5e-3], 2.6e-3,
                                 stop_radius=6.5e-3, stop_gap=0.3e-3), n_knots=LIFT_KNOTS, p_max=100e6)


@pytest.mark.parametrize("solver", ["dynamic", "dynamic_single_pressure"])
def test_equal_radius_table_gives_todays_results(solver):
    d = reference_design()
    s = _eq17_slope(d)
    batch = _with_tables(d, [None, ([0.0], [s]), ([0.0, 5e6, 20e6], [s, 0.0, 0.0])])
    kp, ks = lift_knots(batch)
    assert np.all(kp[:, 0] == 0.0) and np.all(ks[:, 0] == ks[0, 0])
    r = simulate(batch, EX, solver)
    ref = simulate(d, EX, solver)
    for k in range(3):
        np.testing.assert_allclose(r.force[k], ref.force[0], rtol=1e-9, atol=1e-9 * np.abs(ref.force).max())


def test_tapered_stack_table_in_both_kernels_and_the_flows():
    d = reference_design()
    t = _tapered()
    batch = _with_tables(d, [None, (t.pressure, t.slope)])
    lanes = simulate(batch, EX, "dynamic", keep_chambers=True)
    scalar = simulate(batch, EX, "dynamic", kernel="scalar", keep_chambers=True)
    assert lanes.converged.all() and scalar.converged.all()
    np.testing.assert_allclose(lanes.force, scalar.force, atol=1e-8 * np.abs(lanes.force).max())
    peak = -lanes.force.min(axis=1)  # peak compression force (tension positive)
    assert peak[1] != pytest.approx(peak[0], rel=1e-3)  # the stack changes the compression force
    # the flows' valve lift is the table at Ce P (eq. 18 with the tabulated lift)
    P = np.linspace(1e6, 60e6, 60)[None, :]
    one = batch[1]
    q = flows(one, np.zeros_like(P), -np.ones_like(P), P)["valve"]
    rho, _ = oil_state(one, P)
    p = one.params
    lift = q / (p["Cd2"][0] * 2.0 * np.pi * p["r_s"][0] * np.sqrt(2.0 * P / rho))
    ce = float(p["Ce"][0])
    np.testing.assert_allclose(lift[0], np.minimum(t(ce * P[0]), p["valve_max_lift"][0]), rtol=1e-12)

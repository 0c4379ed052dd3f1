"""Per-shim parameters of a stack as built: names, the encoded rows a batch carries, one lift table per
distinct stack, and the interpolated tables of a grid against direct contact solves."""

from __future__ import annotations

import numpy as np
import pytest

from workbench.errors import InputError
from workbench.shim import lift_table, shim_stack
from workbench.shim.contact import StackLiftTable
from workbench.shim.variation import (
    GridLiftTables,
    LiftTables,
    crossover_index,
    decode_stack,
    encode_stack,
    set_parameter,
    stack_parameter_names,
    stack_value,
    vary_stack,
)

CROSSOVER = shim_stack([6.5e-3, 3e-3, 6.5e-3], [0.25e-3, 0.1e-3, 0.4e-3], 2.2e-3)


def test_an_encoded_stack_decodes_to_the_same_stack_with_preload_force_stop_and_materials():
    stack = shim_stack([7e-3, 5e-3, 4e-3], [0.2e-3, 0.15e-3, 0.3e-3], 2.0e-3, youngs_modulus=[200e9, 190e9, 200e9],
                       poisson_ratio=0.29, preload_force=15.0, stop_radius=5e-3, stop_gap=0.3e-3)
    assert decode_stack(encode_stack(stack)).key() == stack.key()
    assert decode_stack(encode_stack(stack, n_shims=5)).key() == stack.key()  # NaN-padded to a wider batch
    plain = shim_stack([7e-3, 5e-3], [0.2e-3, 0.2e-3], 2.0e-3, preload_height=0.05e-3)
    assert decode_stack(encode_stack(plain)).key() == plain.key()


def test_the_names_follow_the_stack_and_an_unknown_one_lists_the_allowed():
    assert crossover_index(CROSSOVER) == 1
    names = stack_parameter_names(CROSSOVER)
    assert {"shim[0].diameter", "shim[2].thickness", "crossover.diameter", "preload.height"} <= set(names)
    assert "lift_stop.gap" not in names and "preload.force" not in names
    assert stack_value(CROSSOVER, "crossover.diameter") == pytest.approx(6e-3)
    assert stack_value(CROSSOVER, "shim[2].thickness") == pytest.approx(0.4e-3)
    with pytest.raises(InputError, match="lift_stop.gap.*crossover.diameter|shim-stack parameter"):
        set_parameter(encode_stack(CROSSOVER)[None], CROSSOVER, "lift_stop.gap", [1e-4])
    taper = shim_stack([7e-3, 5e-3, 4e-3], [0.2e-3] * 3, 2e-3)
    assert crossover_index(taper) is None and "crossover.diameter" not in stack_parameter_names(taper)


def test_varying_the_crossover_changes_its_shim_only():
    wider = vary_stack(CROSSOVER, {"crossover.diameter": 7e-3, "preload.height": 0.02e-3})
    np.testing.assert_array_equal(wider.outer_radii, [6.5e-3, 3.5e-3, 6.5e-3])
    np.testing.assert_array_equal(wider.thicknesses, CROSSOVER.thicknesses)
    assert wider.preload_height == pytest.approx(0.02e-3)


def test_lift_tables_are_built_once_per_distinct_stack_and_equal_a_direct_solve():
    cache = LiftTables(8)
    other = vary_stack(CROSSOVER, {"crossover.diameter": 7e-3})
    tables = cache.tables([CROSSOVER, other, CROSSOVER, other])
    assert cache.solves == 2
    np.testing.assert_array_equal(tables[0], lift_table(CROSSOVER, n_knots=8, p_max=100e6).padded(8))
    np.testing.assert_array_equal(tables[2], tables[0])
    assert not np.allclose(tables[1], tables[0])
    equal = shim_stack([6.5e-3, 6.5e-3], [0.3e-3, 0.3e-3], 2.2e-3)
    assert np.isnan(cache.table(equal)).all()  # eq. (17): the design keeps its own Cw


def test_interpolated_tables_stay_within_one_percent_of_the_lift_of_direct_solves():
    grid = GridLiftTables(CROSSOVER, ["crossover.diameter"], [5.5e-3], [7.5e-3], 8, nodes=5)
    assert grid.solves == 5
    P = np.linspace(0.0, 20e6, 400)  # chamber pressures of a damper up to its rating, on the face shim
    for D in (5.7e-3, 6.3e-3, 7.1e-3):  # between the nodes (5.5, 6.0, 6.5, 7.0, 7.5 mm)
        stack = vary_stack(CROSSOVER, {"crossover.diameter": D})
        exact = lift_table(stack, n_knots=8, p_max=100e6)(P)
        row = grid.tables([stack])[0]
        ok = np.isfinite(row[:, 0])
        approx = StackLiftTable(row[ok, 0], row[ok, 1], np.zeros(ok.sum()))(P)
        assert np.max(np.abs(approx - exact)) <= 0.01 * np.max(exact), D
        at = P > 0.5e6
        assert np.max(np.abs(approx[at] - exact[at]) / exact[at]) <= 0.05, D
    # at a node the curve is the solved one; only the knee (the crossover closing) falls between two
    # of the sampled pressures instead of on its own knot: a few tenths of a percent
    node = vary_stack(CROSSOVER, {"crossover.diameter": 6.5e-3})
    exact = lift_table(node, n_knots=8, p_max=100e6)(P)
    row = grid.tables([node])[0]
    ok = np.isfinite(row[:, 0])
    approx = StackLiftTable(row[ok, 0], row[ok, 1], np.zeros(ok.sum()))(P)
    assert np.max(np.abs(approx - exact)) <= 5e-3 * np.max(exact)

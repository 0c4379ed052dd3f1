"""Designs as data: the reference set, batches by name, provenance, and refusal of bad input."""

import numpy as np
import pytest

from workbench.damper import make_batch, parameter_table, reference_design
from workbench.errors import InputError


def test_reference_inlet_positions_follow_the_papers_pattern():
    # design note: x = 4.0, 5.4, 7.2, 8.6, 10.4, 11.8 mm for J6H36-02-00
    ref = reference_design()
    np.testing.assert_allclose(ref.inlet_positions[0] * 1e3, [4.0, 5.4, 7.2, 8.6, 10.4, 11.8], atol=1e-9)
    assert ref.n_inlets[0] == 6 and ref.n_shims[0] == 5
    np.testing.assert_allclose(ref.outlet_area, np.pi / 4 * (2 * 1.2**2 + 3 * 1.1**2) * 1e-6, rtol=1e-12)


def test_every_parameter_has_unit_and_provenance():
    table = parameter_table()
    assert table["provenance"].str.len().min() > 0
    assert set(table.loc[table["provenance"] == "Table 2", "name"]) >= {"D", "d", "d0", "Cd1", "Cd2", "s1", "h1"}
    assumed = table[table["provenance"].str.startswith("assumed")]
    assert {"alpha_p", "lambda_T", "beta_e0", "f_c", "H", "H_p", "Cw"} <= set(assumed["name"])
    assert (assumed["provenance"].str.len() > len("assumed: ")).all()  # each with its reason


def test_batch_overrides_by_name():
    ref = reference_design()
    b = make_batch(ref, {"d0": [0.5e-3, 0.6e-3, 0.7e-3], "s1": 22e-3, "h1": [0.4e-3, 0.5e-3, 0.6e-3], "d2": 1.3e-3})
    assert len(b) == 3
    np.testing.assert_allclose(b.d0, [0.5e-3, 0.6e-3, 0.7e-3])
    np.testing.assert_allclose(b.inlet_positions[:, 0], 3.0e-3)  # s_a/2 - s1
    np.testing.assert_allclose(b.shim_thicknesses[:, 0], [0.4e-3, 0.5e-3, 0.6e-3])
    np.testing.assert_allclose(b.outlet_diameters[:, :2], 1.3e-3)
    assert b.info["d0"].provenance == "user" and b.info["D"].provenance == "Table 2"


def test_variable_hole_and_shim_counts():
    ref = reference_design()
    pos = np.array([[0.0, 5e-3, np.nan], [1e-3, 2e-3, 3e-3]])
    b = make_batch(ref, {"inlet_positions": pos, "inlet_diameters": np.where(np.isfinite(pos), 1.0e-3, np.nan),
                         "shim_thicknesses": [[0.5e-3, 0.4e-3, np.nan], [0.3e-3, 0.3e-3, 0.3e-3]]})
    assert b.n_inlets.tolist() == [2, 3] and b.n_shims.tolist() == [2, 3]
    np.testing.assert_allclose(b.sum_h3, [0.5e-3**3 + 0.4e-3**3, 3 * 0.3e-3**3])
    assert b.pattern is None


def test_unknown_name_suggests_the_closest():
    with pytest.raises(InputError, match=r"'dd0'.*did you mean 'd0'"):
        make_batch(reference_design(), {"dd0": 1e-3})


@pytest.mark.parametrize("overrides, needle", [
    ({"d0": -1e-4}, r"'d0' must be > 0, got -0.0001"),
    ({"d0": 0.0}, r"'d0' must be > 0"),
    ({"d1": 0.0}, r"inlet_diameters.*must be > 0"),
    ({"s1": 60e-3}, r"inlet_positions.*outside the stroke"),
    ({"H": 0.06}, r"'H'.*travel.*at least the stroke"),
    ({"h3": 0.0}, r"shim_thicknesses.*must be > 0"),
    ({"h": -0.5e-3}, r"shim_thicknesses.*must be > 0"),
    ({"Cd1": 1.5}, r"'Cd1' must be in \(0, 1\]"),
    ({"eps0": 1.2}, r"'eps0'"),
    ({"d": 0.04}, r"'d'.*smaller than D"),
    ({"T": np.nan}, r"'T' must be a finite number"),
])
def test_non_physical_values_are_refused_with_name_and_value(overrides, needle):
    with pytest.raises(InputError, match=needle):
        make_batch(reference_design(), overrides)


def test_error_names_the_offending_design_in_a_batch():
    with pytest.raises(InputError, match=r"design 2 of 3"):
        make_batch(reference_design(), {"d0": [0.5e-3, 0.6e-3, -0.1e-3]})

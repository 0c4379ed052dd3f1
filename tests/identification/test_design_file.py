"""A design written as a parameter file reads back the same; where a fit's error sits."""

from __future__ import annotations

import numpy as np
import pytest

from workbench.damper import load_design, make_batch, reference_design
from workbench.errors import InputError
from workbench.identification import changes_from_base, error_concentration, parameter_file, parameter_file_text


def _roundtrip(tmp_path, design, **kw):
    path = tmp_path / "design.yaml"
    path.write_text(parameter_file_text(parameter_file(design, name="X", source="test", **kw), ["a header"]))
    return load_design(path)


def test_reference_design_reads_back_identically(tmp_path):
    ref = reference_design()
    back = _roundtrip(tmp_path, ref)
    for k, v in ref.params.items():
        np.testing.assert_array_equal(back.params[k], v, err_msg=k)
        assert back.info[k].provenance == ref.info[k].provenance
    for field in ("inlet_positions", "inlet_diameters", "outlet_diameters", "shim_thicknesses"):
        np.testing.assert_array_equal(getattr(back, field), getattr(ref, field), err_msg=field)
    assert back.name == "X" and back.pattern is not None


def test_overrides_and_provenance_are_written(tmp_path):
    """An override of a hole-pattern value moves the holes; a given provenance replaces the base's."""
    design = make_batch(reference_design(), {"f_c": 80.0, "s1": 0.022}, n=1)
    back = _roundtrip(tmp_path, design, provenance={"f_c": "calibrated"})
    assert back.params["f_c"][0] == 80.0 and back.info["f_c"].provenance == "calibrated"
    np.testing.assert_allclose(back.inlet_positions, design.inlet_positions, rtol=0, atol=1e-15)
    assert changes_from_base(back, reference_design())["f_c"] == (80.0, 50.0, "N")


def test_one_design_only():
    with pytest.raises(InputError, match="one design"):
        parameter_file(make_batch(reference_design(), {"f_c": [1.0, 2.0]}), name="X", source="s")


def test_error_concentration_finds_the_spike():
    """Half of the squared error of a record with one big spike sits in that one sample."""
    x = np.linspace(0.0, 1.0, 101)
    err = np.full(101, 1.0)
    err[40] = 100.0
    c = error_concentration(x, err)
    assert c.sample_fraction == pytest.approx(1 / 101) and c.x_low == c.x_high == pytest.approx(0.4)
    flat = error_concentration(x, np.ones(101))
    assert flat.sample_fraction == pytest.approx(51 / 101)
    with pytest.raises(InputError):
        error_concentration(x, np.ones(5))

"""Tests of the Ce identification (sec. 2.2.5.2, Table 1) and of resolve_ce / resolve_cw."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from workbench.errors import InputError
from workbench.shim.ce import (
    TABLE1_PRESSURES,
    ce_from_fields,
    paper_pressure_field,
    plate_ce,
    read_ce_table,
    reference_pressure_field,
    resolve_ce,
    resolve_cw,
    table_ce,
)
from workbench.shim.plate import outer_lift, tabulated_pressure, uniform_pressure

TABLE1 = Path(__file__).resolve().parents[1] / "data" / "table1_ce.csv"  # the paper's Table 1

R0, R1, R2, RS = 2.6e-3, 3.75e-3, 6.5e-3, 8.0e-3
H5 = np.full(5, 0.5e-3)
E, NU = 200e9, 0.3
GEOMETRY = (R0, R1, R2, RS, H5, E, NU)


@pytest.fixture
def table1():
    return TABLE1


def _write(tmp_path, text, name="t.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


# --- Table 1 --------------------------------------------------------------------------------------


def test_table1_gives_paper_ce(table1):
    """Mean of Table 1's ratios = 0.3153 (the paper's value is given to 4 decimals: 5e-5).

    Both readings round to 0.3153: recomputed fea/uniform ratios 0.315272, printed ce 0.31526.
    """
    est = table_ce(table1)
    assert est.value == pytest.approx(0.3153, abs=5e-5)
    assert est.printed_mean == pytest.approx(0.3153, abs=5e-5)
    assert est.value == pytest.approx(0.315272, abs=1e-6)
    assert est.printed_mean == pytest.approx(0.31526, abs=1e-9)
    assert est.minimum == pytest.approx(0.179 / 0.569, rel=1e-12)
    assert est.maximum == pytest.approx(0.090 / 0.285, rel=1e-12)
    assert 0.0 < est.std < 1e-3
    np.testing.assert_allclose(est.pressures, TABLE1_PRESSURES)


def test_read_table_converts_to_si(table1):
    df = read_ce_table(table1)
    assert list(df.columns) == ["pressure", "fea_lift", "uniform_lift", "ce", "ce_printed"]
    assert df["pressure"].iloc[1] == pytest.approx(1.0e6)
    assert df["uniform_lift"].iloc[1] == pytest.approx(0.569e-6)
    np.testing.assert_allclose(df["ce"], df["fea_lift"] / df["uniform_lift"])


def test_table_without_ce_column(tmp_path):
    path = _write(tmp_path, "# comment\npressure_MPa,fea_mm,uniform_mm\n1.0,0.2,0.5\n2.0,0.4,1.0\n")
    est = table_ce(path)
    assert est.value == pytest.approx(0.4, rel=1e-12)
    assert est.printed_mean is None


def test_table_errors_name_file_line_and_column(tmp_path):
    path = _write(tmp_path, "# c\npressure_MPa,fea_mm\n1.0,0.2\n")
    with pytest.raises(InputError, match=r"t\.csv.*missing column.*'uniform_mm'"):
        read_ce_table(path)
    path = _write(tmp_path, "# c\n# c\npressure_MPa,fea_mm,uniform_mm\n1.0,0.2,0.5\n2.0,-0.4,1.0\n")
    with pytest.raises(InputError, match=r"t\.csv.*line 5, column 'fea_mm'.*positive.*-0\.4"):
        read_ce_table(path)
    path = _write(tmp_path, "pressure_MPa,fea_mm,uniform_mm\n1.0,0.2,0\n")
    with pytest.raises(InputError, match=r"line 2, column 'uniform_mm'"):
        read_ce_table(path)
    path = _write(tmp_path, "pressure_MPa,fea_mm,uniform_mm\n1.0,abc,0.5\n")
    with pytest.raises(InputError, match=r"line 2, column 'fea_mm': not a number"):
        read_ce_table(path)
    path = _write(tmp_path, "pressure_MPa,fea_mm,uniform_mm\n")
    with pytest.raises(InputError, match="no data rows"):
        read_ce_table(path)
    with pytest.raises(InputError, match="no such file"):
        read_ce_table(tmp_path / "missing.csv")


def test_inconsistent_printed_ce_warns(tmp_path):
    path = _write(tmp_path, "pressure_MPa,fea_mm,uniform_mm,ce\n1.0,0.2,0.5,0.5\n")
    with pytest.warns(UserWarning, match="line 2: printed ce"):
        est = table_ce(path)
    assert est.value == pytest.approx(0.4)


# --- Plate-theory Ce ----------------------------------------------------------------------


def test_uniform_field_equal_to_reference_gives_one():
    """Same field as numerator and denominator: Ce = 1 exactly (identical arithmetic)."""
    ref = reference_pressure_field(R0, R1, R2, RS)
    est = ce_from_fields(ref, ref, TABLE1_PRESSURES, R0, RS, H5, E, NU)
    assert np.all(est.ratios == 1.0)
    assert est.value == 1.0
    # the same field given as a table: round-off only (1e-12)
    table = tabulated_pressure([R0, RS], [1.0, 1.0])
    est = ce_from_fields(table, ref, [1e6], R0, RS, H5, E, NU)
    assert est.value == pytest.approx(1.0, abs=1e-12)


@pytest.mark.parametrize("flat_at, expected", [("peak", 0.75432), ("zero", 0.54189)])
def test_plate_ce_of_paper_field(flat_at, expected):
    """Kirchhoff Ce of the paper's field against uniform P on r0..rs: 0.7543 (default) / 0.5419.

    Not the paper's 0.3153: Table 1's FEA lifts (0.179 um at 1 MPa) and its own uniform
    reference (0.569 um) are ~17x below Kirchhoff theory for the stated geometry (9.93 um), so
    the FEA had details the paper does not give; nothing is tuned to match. Values to 1e-5 as a
    regression check; Ce is independent of P (spread < 1e-14, linear plate).
    """
    est = plate_ce(*GEOMETRY, flat_at=flat_at)
    assert 0.0 < est.value < 1.0
    assert est.value == pytest.approx(expected, abs=1e-5)
    assert est.maximum - est.minimum < 1e-14
    assert est.std < 1e-14
    # the "peak" quadratic carries more load near the free edge than the "zero" one
    assert plate_ce(*GEOMETRY, flat_at="peak").value > plate_ce(*GEOMETRY, flat_at="zero").value


def test_plate_ce_plateau_reference_and_independence_of_stack_and_material():
    """Against uniform P on r1..r2 only, the real field loads more than the reference: Ce > 1.

    Ce is a ratio of lifts of one plate, so E, the thicknesses and the stack mode cancel
    (1e-12).
    """
    peak = plate_ce(*GEOMETRY, reference="plateau")
    zero = plate_ce(*GEOMETRY, flat_at="zero", reference="plateau")
    assert peak.value == pytest.approx(2.09602, abs=1e-5)
    assert zero.value == pytest.approx(1.50574, abs=1e-5)
    base = plate_ce(*GEOMETRY).value
    other = plate_ce(R0, R1, R2, RS, [0.3e-3, 0.7e-3], 70e9, NU)
    assert other.value == pytest.approx(base, rel=1e-12)
    assert plate_ce(*GEOMETRY, stack="locked").value == pytest.approx(base, rel=1e-12)


def test_plate_ce_agrees_with_a_fine_table_of_the_field():
    """Independent route: the field sampled at 0.5 um spacing in a table (2nd order: 1e-6)."""
    field = paper_pressure_field(R0, R1, R2, RS)
    r = np.unique(np.concatenate([np.linspace(R0, R1, 2301), np.linspace(R1, R2, 3),
                                  np.linspace(R2, RS, 3001)]))
    table = tabulated_pressure(r, field(r))
    ref = reference_pressure_field(R0, R1, R2, RS)
    ratio = outer_lift(1.0, table, R0, RS, H5, E, NU) / outer_lift(1.0, ref, R0, RS, H5, E, NU)
    assert ratio == pytest.approx(plate_ce(*GEOMETRY).value, rel=1e-6)


def test_plate_ce_vectorised_over_designs():
    r1 = np.array([3.5e-3, 3.75e-3, 4.0e-3])
    est = plate_ce(R0, r1, R2, RS, H5, E, NU)
    assert est.ratios.shape == (5, 3)
    assert est.value[1] == pytest.approx(plate_ce(*GEOMETRY).value, rel=1e-13)
    # a wider plateau (smaller r1) loads more: Ce rises
    assert est.value[0] > est.value[1] > est.value[2]


def test_paper_field_shape():
    field = paper_pressure_field(R0, R1, R2, RS)
    r = np.array([R0, R1, 5e-3, R2, RS])
    np.testing.assert_allclose(field(r), [0.0, 1.0, 1.0, 1.0, 0.0], atol=1e-15)
    with pytest.raises(InputError, match="r0 < r1 < r2 < rs"):
        paper_pressure_field(R0, R2, R1, RS)
    with pytest.raises(InputError, match="did you mean 'plateau'"):
        reference_pressure_field(R0, R1, R2, RS, reference="platea")


# --- resolve_ce / resolve_cw --------------------------------------------------------------


def test_resolve_ce_number_plate_and_table(table1):
    value, prov = resolve_ce(0.3153, *GEOMETRY)
    assert value == 0.3153 and "given" in prov
    value, prov = resolve_ce("plate", *GEOMETRY)
    assert value == pytest.approx(0.75432, abs=1e-5)
    assert "plate theory" in prov and "'whole_face'" in prov and "'peak'" in prov
    value, prov = resolve_ce("plate", *GEOMETRY, flat_at="zero", reference="plateau")
    assert value == pytest.approx(1.50574, abs=1e-5)
    value, prov = resolve_ce(str(table1), *GEOMETRY)
    assert value == pytest.approx(0.3153, abs=5e-5)
    assert str(table1) in prov
    value, _ = resolve_ce(table1, *GEOMETRY)  # a Path works too
    assert value == pytest.approx(0.3153, abs=5e-5)


def test_resolve_ce_errors(tmp_path):
    with pytest.raises(InputError, match="did you mean 'plate'"):
        resolve_ce("plat", *GEOMETRY)
    with pytest.raises(InputError, match="neither 'plate' nor an existing table file"):
        resolve_ce(str(tmp_path / "nope.csv"), *GEOMETRY)
    with pytest.raises(InputError, match="positive"):
        resolve_ce(-0.3, *GEOMETRY)
    with pytest.raises(InputError, match="expected a number"):
        resolve_ce(True, *GEOMETRY)
    with pytest.raises(InputError, match="expected a number"):
        resolve_ce(None, *GEOMETRY)


def test_resolve_cw(table1):
    """Cw: plate theory 1.2410e-9 m^4 (design note ~1.24e-9); Table 1's uniform column 7.116e-11.

    Their ratio, 17.4, is the mismatch between Table 1 and Kirchhoff theory discussed in ce.py.
    """
    cw_plate, prov = resolve_cw("plate", *GEOMETRY)
    assert cw_plate == pytest.approx(1.2410e-9, rel=1e-4)
    assert "whole_face" in prov
    cw_table, prov = resolve_cw(table1, *GEOMETRY)
    assert cw_table == pytest.approx(7.1163e-11, rel=1e-4)
    assert "uniform_mm" in prov
    assert cw_plate / cw_table == pytest.approx(17.44, abs=0.01)
    value, prov = resolve_cw(1.24e-9, *GEOMETRY)
    assert value == 1.24e-9 and "given" in prov
    # Ce * Cw from "plate" is the lift under the real field: eq. (17) closes
    ce, _ = resolve_ce("plate", *GEOMETRY)
    w_field = outer_lift(1e6, paper_pressure_field(R0, R1, R2, RS), R0, RS, H5, E, NU)
    assert ce * cw_plate * 1e6 / (E * np.sum(H5**3)) == pytest.approx(float(w_field), rel=1e-12)
    # with the plateau reference, Ce and Cw change but their product does not
    ce_p, _ = resolve_ce("plate", *GEOMETRY, reference="plateau")
    cw_p, _ = resolve_cw("plate", *GEOMETRY, reference="plateau")
    assert ce_p * cw_p == pytest.approx(ce * cw_plate, rel=1e-12)
    # uniform reference on r0..rs equals uniform_pressure(r0, rs)
    assert outer_lift(1.0, reference_pressure_field(R0, R1, R2, RS), R0, RS, H5, E, NU) == \
        outer_lift(1.0, uniform_pressure(R0, RS), R0, RS, H5, E, NU)

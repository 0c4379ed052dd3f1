"""Identification of the equivalent-pressure correction factor Ce, sec. 2.2.5.2 of the paper.

``Ce`` is the ratio of the shim-stack lift under the real, non-uniform pressure field to the lift
under the uniform reference pressure, averaged over a range of pressures (Table 1). Eq. (17)
then gives the lift as ``w(rs) = Ce Cw P / (E sum h_i^3)``.

Two sources of the two lifts:

* **plate theory** (:func:`plate_ce`): both fields solved with the Kirchhoff plate of
  :mod:`workbench.shim.plate`. The paper's field is uniform P on ``r1..r2`` and falls
  quadratically to zero on ``r0..r1`` (zero at r0) and on ``r2..rs`` (zero at rs). Two choices the
  paper leaves open are options:

  - which quadratic (``flat_at``): ``"peak"`` (default), ``p = P [1 - x^2]`` with x the distance
    from the plateau over the ramp width, i.e. ``P [1 - ((r1 - r)/(r1 - r0))^2]`` inside: the
    slope is continuous at the plateau; or ``"zero"``, ``p = P (1 - x)^2`` =
    ``P ((r - r0)/(r1 - r0))^2`` inside, which reaches zero tangentially;
  - the uniform reference annulus (``reference``): ``"whole_face"`` r0..rs (default, the design
    note's choice, the one behind Cw) or ``"plateau"`` r1..r2.

  The plate is linear, so this Ce does not depend on P: the average over pressures only
  confirms it (spread ~1e-16).
* **external FEA** (:func:`table_ce`): a table of FEA and uniform-pressure lifts per pressure,
  like the paper's Table 1 (``studies/data/table1_ce.csv``); its mean ratio is 0.3153.

Plate theory does not reproduce 0.3153, and is not tuned to. Table 1's absolute lifts are about
17 times smaller than Kirchhoff theory gives for the stated geometry (0.569 um per MPa "uniform"
against 9.93 um per MPa for uniform P over r0..rs on five free 0.5 mm shims), so the FEA model
(and its "theoretical" reference) had details the paper does not give -- clamp or seat
geometry, contact between shims or with a seat, a different loaded annulus or stack model. The
ratio identified by the paper's procedure is what the workbench reproduces; which number a study
uses is its choice (:func:`resolve_ce`), and the provenance string records it.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass
from os import PathLike
from pathlib import Path

import numpy as np

from workbench.errors import InputError, check_choice, closest_names
from workbench.shim.ce_table import CeTableError, mean_lift_per_pressure, read_ce_table
from workbench.shim.plate import outer_lift
from workbench.shim.pressure import QUADRATIC_FLAT_AT, PressureProfile, quadratic_ramp, uniform_pressure

__all__ = [
    "REFERENCE_FIELDS",
    "TABLE1_PRESSURES",
    "CeEstimate",
    "CeTableError",
    "mean_lift_per_pressure",
    "paper_pressure_field",
    "reference_pressure_field",
    "ce_from_fields",
    "plate_ce",
    "read_ce_table",
    "table_ce",
    "resolve_ce",
    "resolve_cw",
]

#: Annulus of the uniform reference pressure: r0..rs ("whole_face") or r1..r2 ("plateau").
REFERENCE_FIELDS = ("whole_face", "plateau")

#: The pressure levels of Table 1 [Pa].
TABLE1_PRESSURES = np.array([0.5e6, 1.0e6, 1.5e6, 2.0e6, 2.5e6])



@dataclass(frozen=True)
class CeEstimate:
    """Ce identified from lifts at several pressures.

    Attributes
    ----------
    value : float or ndarray
        Mean of the per-pressure ratios [-] (the paper's Ce).
    minimum, maximum, std : float or ndarray
        Spread of the ratios [-]; ``std`` is the sample standard deviation (ddof = 1; 0 for a
        single pressure).
    ratios : ndarray, shape (n_pressures, ...)
        Ratio real-field lift / uniform-reference lift at each pressure [-].
    pressures : ndarray, shape (n_pressures,)
        The pressure levels [Pa].
    source : str
        What the lifts came from.
    printed_mean : float or None
        For a table with a ``ce`` column: the mean of the printed (rounded) values.
    """

    value: float | np.ndarray
    minimum: float | np.ndarray
    maximum: float | np.ndarray
    std: float | np.ndarray
    ratios: np.ndarray
    pressures: np.ndarray
    source: str
    printed_mean: float | None = None


def _estimate(ratios, pressures, source, printed_mean=None) -> CeEstimate:
    ratios = np.asarray(ratios, dtype=float)
    n = ratios.shape[0]

    def scalar(x):
        return float(x) if np.ndim(x) == 0 else x

    std = np.std(ratios, axis=0, ddof=1) if n > 1 else np.zeros(ratios.shape[1:])
    return CeEstimate(
        value=scalar(np.mean(ratios, axis=0)),
        minimum=scalar(np.min(ratios, axis=0)),
        maximum=scalar(np.max(ratios, axis=0)),
        std=scalar(std),
        ratios=ratios,
        pressures=np.asarray(pressures, dtype=float),
        source=source,
        printed_mean=printed_mean,
    )


def _check_annuli(r0, r1, r2, rs):
    r0, r1, r2, rs = (np.asarray(x, dtype=float) for x in (r0, r1, r2, rs))
    if not (np.all(r0 > 0.0) and np.all(r0 < r1) and np.all(r1 < r2) and np.all(r2 < rs)):
        raise InputError(
            "`0 < r0 < r1 < r2 < rs` must hold [m], but got "
            f"(r0={r0!r}, r1={r1!r}, r2={r2!r}, rs={rs!r})"
        )
    return r0, r1, r2, rs


# ---------------------------------------------------------------------------------------------
# Pressure fields
# ---------------------------------------------------------------------------------------------


def paper_pressure_field(r0, r1, r2, rs, *, flat_at: str = "peak") -> PressureProfile:
    """The paper's pressure field on the compression shim (sec. 2.2.5.2, Fig. 6), per unit P.

    Uniform on ``r1 <= r <= r2``; quadratic decay to zero on ``r0..r1`` (zero at r0) and on
    ``r2..rs`` (zero at rs).

    Parameters
    ----------
    r0, r1, r2, rs : float or array_like
        Clamp radius, plateau inner and outer radii, shim outer radius [m]; arrays are designs.
    flat_at : {"peak", "zero"}
        Which quadratic (the paper says only "quadratic"). With x the distance from the plateau
        over the ramp width: ``"peak"`` (default) ``p = P (1 - x^2)``, slope continuous with the
        plateau; ``"zero"`` ``p = P (1 - x)^2``, zero slope at the zero-pressure edge.

    Returns
    -------
    PressureProfile
    """
    check_choice("flat_at", flat_at, QUADRATIC_FLAT_AT)
    r0, r1, r2, rs = _check_annuli(r0, r1, r2, rs)
    return (
        quadratic_ramp(r0, r1, zero_at="start", flat_at=flat_at)
        + uniform_pressure(r1, r2)
        + quadratic_ramp(r2, rs, zero_at="end", flat_at=flat_at)
    )


def reference_pressure_field(r0, r1, r2, rs, *, reference: str = "whole_face") -> PressureProfile:
    """The uniform reference pressure of Ce, per unit P.

    Parameters
    ----------
    r0, r1, r2, rs : float or array_like
        Radii as :func:`paper_pressure_field` [m].
    reference : {"whole_face", "plateau"}
        ``"whole_face"``: uniform over r0..rs (default; the annulus that defines Cw in this
        workbench). ``"plateau"``: uniform over r1..r2. The paper does not say which.

    Returns
    -------
    PressureProfile
    """
    check_choice("reference", reference, REFERENCE_FIELDS)
    r0, r1, r2, rs = _check_annuli(r0, r1, r2, rs)
    return uniform_pressure(r0, rs) if reference == "whole_face" else uniform_pressure(r1, r2)


# ---------------------------------------------------------------------------------------------
# Ce from plate theory
# ---------------------------------------------------------------------------------------------


def ce_from_fields(field: PressureProfile, reference: PressureProfile, pressures, inner_radius,
                   outer_radius, thicknesses, youngs_modulus, poisson_ratio, *,
                   stack: str = "free", source: str = "plate theory") -> CeEstimate:
    """Ce = lift under ``field`` / lift under ``reference``, at each pressure, then averaged.

    Both lifts are w(rs) from the Kirchhoff solution (:func:`workbench.shim.plate.outer_lift`).

    Parameters
    ----------
    field, reference : PressureProfile
        The real field and the uniform reference, per unit pressure.
    pressures : array_like, shape (n_pressures,)
        Pressure levels [Pa], non-zero.
    inner_radius, outer_radius : float or array_like
        r0, rs [m].
    thicknesses : array_like, shape (..., n_shims)
        Shim thicknesses [m] (NaN = absent shim in a padded batch).
    youngs_modulus : float or array_like
        E [Pa].
    poisson_ratio : float or array_like
        nu [-].
    stack : {"free", "locked"}
        Stack mode; Ce is the same for both (the stiffness cancels in the ratio).
    source : str
        Text for :attr:`CeEstimate.source`.

    Returns
    -------
    CeEstimate
        Ratios of shape (n_pressures, *design shape).
    """
    P = np.atleast_1d(np.asarray(pressures, dtype=float))
    if P.ndim != 1 or not np.all(np.isfinite(P)) or np.any(P == 0.0):
        raise InputError(
            f"`pressures` must be a 1-D array of finite non-zero values [Pa], got {P!r}"
        )
    # Pressures on a leading axis of their own, in front of the design axes.
    n_design_axes = max(np.ndim(inner_radius), np.ndim(outer_radius), np.ndim(youngs_modulus),
                        np.ndim(poisson_ratio), np.ndim(thicknesses) - 1,
                        len(field.batch_shape), len(reference.batch_shape))
    batch_extra = (1,) * n_design_axes
    Pb = P.reshape(P.shape + batch_extra)
    args = (inner_radius, outer_radius, thicknesses, youngs_modulus, poisson_ratio)
    w_field = outer_lift(Pb, field, *args, stack=stack)
    w_ref = outer_lift(Pb, reference, *args, stack=stack)
    return _estimate(w_field / w_ref, P, source)


def plate_ce(r0, r1, r2, rs, thicknesses, youngs_modulus, poisson_ratio, *, flat_at: str = "peak",
             reference: str = "whole_face", pressures=TABLE1_PRESSURES,
             stack: str = "free") -> CeEstimate:
    """Ce of the paper's field from Kirchhoff plate theory (the paper's procedure, sec. 2.2.5.2).

    Parameters
    ----------
    r0, r1, r2, rs : float or array_like
        Clamp radius, plateau radii, outer radius [m].
    thicknesses : array_like, shape (..., n_shims)
        Shim thicknesses [m] (NaN = absent shim in a padded batch).
    youngs_modulus : float or array_like
        E [Pa].
    poisson_ratio : float or array_like
        nu [-].
    flat_at : {"peak", "zero"}
        Shape of the quadratic decay (:func:`paper_pressure_field`); default ``"peak"``.
    reference : {"whole_face", "plateau"}
        Uniform reference annulus (:func:`reference_pressure_field`); default ``"whole_face"``.
    pressures : array_like
        Pressure levels [Pa]; default those of Table 1 (0.5..2.5 MPa).
    stack : {"free", "locked"}
        Stack mode.

    Returns
    -------
    CeEstimate

    Notes
    -----
    For the J6H36-02-00 shim (r0, r1, r2, rs = 2.6, 3.75, 6.5, 8 mm, nu = 0.3) this gives
    Ce = 0.7543 (default: ``flat_at="peak"``, whole-face reference), 0.5419 (``flat_at="zero"``,
    whole face), 2.0960 (``"peak"``, plateau reference) and 1.5057 (``"zero"``, plateau). None is
    the paper's 0.3153 from FEA: see the module docstring for why, and why nothing is tuned.
    Against the plateau reference Ce > 1, since the real field also loads the ramps outside it.
    """
    field = paper_pressure_field(r0, r1, r2, rs, flat_at=flat_at)
    ref = reference_pressure_field(r0, r1, r2, rs, reference=reference)
    source = (f"Kirchhoff plate theory: paper field (uniform on r1..r2, quadratic decay "
              f"flat_at={flat_at!r}) over uniform reference {reference!r}")
    return ce_from_fields(field, ref, pressures, r0, rs, thicknesses, youngs_modulus,
                          poisson_ratio, stack=stack, source=source)


# ---------------------------------------------------------------------------------------------
# Ce from an external FEA table (read by workbench.shim.ce_table)
# ---------------------------------------------------------------------------------------------


def table_ce(path, *, name: str | None = None) -> CeEstimate:
    """Ce from an external FEA table: mean of the recomputed ratios fea/uniform.

    Parameters
    ----------
    path : str or path-like
        CSV in the layout of :func:`read_ce_table`.
    name : str, optional
        How :attr:`CeEstimate.source` names the table (default the path as given); reports pass
        a path relative to the repository, never a machine path.

    Returns
    -------
    CeEstimate
        ``value`` is the mean of fea_mm/uniform_mm; ``printed_mean`` the mean of the printed
        ``ce`` column, if any. For the paper's Table 1 both round to 0.3153 (0.315272 and
        0.31526).
    """
    df = read_ce_table(path)
    printed = float(df["ce_printed"].mean()) if "ce_printed" in df else None
    return _estimate(df["ce"].to_numpy(), df["pressure"].to_numpy(),
                     f"table {str(path) if name is None else name!r} (mean of fea/uniform over {len(df)} pressures)",
                     printed_mean=printed)


# ---------------------------------------------------------------------------------------------
# Resolution of a study's choice
# ---------------------------------------------------------------------------------------------

_PLATE = "plate"


def _spec_kind(spec, what: str):
    """'number', 'plate' or 'path' for a Ce/Cw spec; raises InputError otherwise."""
    if isinstance(spec, bool):
        raise InputError(f"{what}: expected a number, 'plate' or a table path, got {spec!r}")
    numeric_array = isinstance(spec, np.ndarray) and spec.dtype.kind in "fiu"
    if isinstance(spec, numbers.Real) or numeric_array:
        value = np.asarray(spec, dtype=float)
        if not np.all(np.isfinite(value)) or np.any(value <= 0.0):
            raise InputError(f"{what}: a given value must be positive and finite, got {spec!r}")
        return "number"
    if isinstance(spec, str) and spec.strip().lower() == _PLATE:
        return "plate"
    if isinstance(spec, (str, PathLike)):
        if Path(spec).is_file():
            return "path"
        close = closest_names(spec, [_PLATE]) if isinstance(spec, str) else []
        hint = f"; did you mean {_PLATE!r}?" if close else ""
        raise InputError(
            f"{what}: {str(spec)!r} is neither 'plate' nor an existing table file{hint}"
        )
    raise InputError(f"{what}: expected a number, 'plate' or a table path, got {spec!r}")


def _as_value(x):
    return float(x) if np.ndim(x) == 0 else np.asarray(x)


def resolve_ce(spec, r0, r1, r2, rs, thicknesses, youngs_modulus, poisson_ratio, *,
               flat_at: str = "peak", reference: str = "whole_face", table_name: str | None = None):
    """Ce for eq. (17) from a study's choice, with where it came from.

    Parameters
    ----------
    spec : float, "plate", or path
        A number (used as given); ``"plate"``: :func:`plate_ce` for the paper's field on this
        geometry; or the path of a CSV table (:func:`table_ce`).
    r0, r1, r2, rs : float or array_like
        Clamp radius, plateau inner/outer radius, shim outer radius [m].
    thicknesses : array_like, shape (n_shims,) or (..., n_shims)
        Shim thicknesses [m] (NaN = absent shim in a padded batch).
    youngs_modulus : float or array_like
        E [Pa].
    poisson_ratio : float or array_like
        nu [-].
    flat_at, reference : str
        Options of :func:`plate_ce` (used with ``"plate"`` only).
    table_name : str, optional
        How the provenance names a table ``spec`` (default the path as given).

    Returns
    -------
    value : float or ndarray
        Ce [-] (an array if the geometry or the given value is an array).
    provenance : str
        Which source was used, with the options and the value.
    """
    kind = _spec_kind(spec, "Ce")
    if kind == "number":
        value = _as_value(spec)
        return value, f"Ce given as a number ({_fmt(value)})"
    if kind == "plate":
        est = plate_ce(r0, r1, r2, rs, thicknesses, youngs_modulus, poisson_ratio,
                       flat_at=flat_at, reference=reference)
        return _as_value(est.value), f"Ce = {_fmt(est.value)} from {est.source}"
    est = table_ce(spec, name=table_name)
    return est.value, (f"Ce = {est.value:.4f} from {est.source}; spread "
                       f"{est.minimum:.4f}..{est.maximum:.4f}")


def resolve_cw(spec, r0, r1, r2, rs, thicknesses, youngs_modulus, poisson_ratio, *,
               reference: str = "whole_face", stack: str = "free", table_name: str | None = None):
    """Cw for eq. (17) from a study's choice, with where it came from.

    Parameters
    ----------
    spec : float, "plate", or path
        A number [m^4] (used as given); ``"plate"``: ``w(rs) E sum(h_i^3) / P`` from the
        Kirchhoff solution under the uniform reference pressure; or the path of a CSV table
        (:func:`read_ce_table`), whose ``uniform_mm`` column gives ``Cw = mean(w E sum(h^3)/P)``.
    r0, r1, r2, rs : float or array_like
        Radii [m] as :func:`resolve_ce` (r1, r2 matter only for ``reference="plateau"``).
    thicknesses : array_like, shape (n_shims,) or (..., n_shims)
        Shim thicknesses [m] (NaN = absent shim in a padded batch).
    youngs_modulus : float or array_like
        E [Pa].
    poisson_ratio : float or array_like
        nu [-].
    reference : {"whole_face", "plateau"}
        Annulus of the uniform reference pressure (``"plate"`` only); keep it the same as the one
        Ce is identified against, so that Ce*Cw is the lift under the real field.
    stack : {"free", "locked"}
        Stack mode (``"plate"`` only). With free shims Cw depends on the radii and nu only.
    table_name : str, optional
        How the provenance names a table ``spec`` (default the path as given).

    Returns
    -------
    value : float or ndarray
        Cw [m^4]. For the J6H36-02-00 shim, ``"plate"`` gives 1.2410e-9 m^4; Table 1's uniform
        column gives 7.11e-11 m^4 (about 17 times less).
    provenance : str
        Which source was used.
    """
    kind = _spec_kind(spec, "Cw")
    if kind == "number":
        value = _as_value(spec)
        return value, f"Cw given as a number ({_fmt(value)} m^4)"
    h = np.asarray(thicknesses, dtype=float)
    sum_h3 = np.nansum(h**3, axis=-1)  # NaN = absent shim
    if kind == "plate":
        ref = reference_pressure_field(r0, r1, r2, rs, reference=reference)
        w = outer_lift(1.0, ref, r0, rs, h, youngs_modulus, poisson_ratio, stack=stack)
        value = _as_value(w * np.asarray(youngs_modulus) * sum_h3)
        return value, (f"Cw = {_fmt(value)} m^4 from Kirchhoff plate theory, clamped-free annulus, "
                       f"uniform reference {reference!r}, {stack} stack")
    df = read_ce_table(spec)
    # E sum(h^3) is the same on every row, so mean(w E sum(h^3)/P) = E sum(h^3) mean(w/P).
    mean_w_per_p = float(np.mean(df["uniform_lift"].to_numpy() / df["pressure"].to_numpy()))
    cw = mean_w_per_p * np.asarray(youngs_modulus, dtype=float) * sum_h3
    value = _as_value(cw)
    name = str(spec) if table_name is None else table_name
    return value, (f"Cw = {_fmt(value)} m^4 from the uniform_mm column of table {name!r} "
                   f"(mean of w E sum(h^3)/P over {len(df)} pressures)")


def _fmt(value) -> str:
    v = np.asarray(value)
    if v.ndim == 0:
        return f"{float(v):.6g}"
    return f"array of shape {v.shape}, {float(v.min()):.6g}..{float(v.max()):.6g}"

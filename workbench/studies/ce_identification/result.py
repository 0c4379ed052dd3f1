"""What a ``ce_identification`` study computes (numbers and tables; the report writes the words)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from workbench.damper import DamperDesigns
from workbench.studies.ce_identification.schema import Config


@dataclass(frozen=True)
class Result:
    """Cw, Ce and their effect on the damper for one shim stack.

    Attributes
    ----------
    config : Config
        The study file's settings.
    design : DamperDesigns
        The design (batch of one), with the provenance of its Ce and Cw.
    design_changes : dict name -> (value, base value, unit)
        Where the design differs from its base (SI units).
    geometry : tuple
        (r0, r1, r2, r_s [m], shim thicknesses [m] (array), E [Pa], nu [-]).
    table_path : Path
        The external Ce table read.
    geometry_table, cw, ce, table_input, absolute_lifts, stress, shear : pandas.DataFrame
        The report's tables, as written (display units in the column names: mm, um, MPa, GPa).
    cw_plate : dict reference -> float
        Cw from plate theory under the uniform reference ("whole_face", "plateau") [m^4].
    cw_lift_per_MPa_um : float
        Lift at r_s per MPa under the whole-face reference, from eq. (17) [um/MPa].
    ce_plate : dict (flat_at, reference) -> float
        Ce from plate theory [-].
    table_ce, table_ce_printed : float
        Ce of the table (mean fea/uniform) and the mean of its printed column (NaN if none) [-].
    table_lift_fea, table_lift_uniform : float
        The table's mean lift per unit pressure, FEA field and uniform [m/Pa].
    plate_lift_face, plate_lift_field : float
        Kirchhoff lift at r_s per unit pressure, uniform over r0..r_s and under the paper's field
        (first ``flat_at``) [m/Pa].
    radii : ndarray
        Radii of the lift profiles [m].
    profile_pressure : dict label -> ndarray
        Pressure fields p(r)/P at ``radii`` [-].
    profile_lift : dict label -> ndarray
        Lift w(r) at ``radii`` under ``config.profile_pressure_MPa`` [m].
    profile_outer_lift : dict label -> float
        w(r_s) at that pressure [m].
    slenderness : dict stack mode -> float
        Annulus width (r_s - r0) over the bending thickness: each shim's for a free stack, the
        whole stack's for a locked one [-].
    bending_thickness : dict stack mode -> float
        That thickness [m].
    damper : pandas.DataFrame
        Per damper case: Ce, Cw, G, plateau and peak forces [N], spread [%], peak chamber
        pressure [MPa], valve lift [um], shim stress [MPa], peak extension force [kN],
        converged, Ce and Cw sources.
    loops : dict label -> (x [m], v [m/s], force [N])
        The last cycle of each damper case.
    excitation_label : str
    velocity_amplitude : float
        [m/s]
    cycles : int
    stack_curve : pandas.DataFrame
        The compression stack as built (the study's ``shim_stack``, else the design's equal shims):
        lift [um], effective Cw [m^4], tangent stiffness [MPa/mm], seat and stop forces [N] and the
        stress in each shim [MPa] at each valve pressure [MPa].
    stack_summary : dict
        ``cracking_pressure``, ``stop_pressure`` [Pa] (inf: none), ``table`` (the damper kernels'
        lift table), ``equal_radius``, ``n_shims``.
    """

    config: Config
    design: DamperDesigns
    design_changes: dict
    geometry: tuple
    table_path: Path
    geometry_table: pd.DataFrame
    cw: pd.DataFrame
    ce: pd.DataFrame
    table_input: pd.DataFrame
    absolute_lifts: pd.DataFrame
    stress: pd.DataFrame
    shear: pd.DataFrame
    cw_plate: dict
    cw_lift_per_MPa_um: float
    ce_plate: dict
    table_ce: float
    table_ce_printed: float
    table_lift_fea: float
    table_lift_uniform: float
    plate_lift_face: float
    plate_lift_field: float
    radii: np.ndarray
    profile_pressure: dict
    profile_lift: dict
    profile_outer_lift: dict
    slenderness: dict
    bending_thickness: dict
    damper: pd.DataFrame
    loops: dict
    excitation_label: str
    velocity_amplitude: float
    cycles: int
    stack_curve: pd.DataFrame | None = None
    stack_summary: dict | None = None

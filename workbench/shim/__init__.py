"""Shim-stack valve plates: the Kirchhoff annular-plate solver (eqs. 15-17) and Ce identification.

:mod:`workbench.shim.plate` solves the clamped-free annular shim (stack) under any axisymmetric,
piecewise-polynomial pressure (:mod:`workbench.shim.pressure`); :mod:`workbench.shim.ce`
identifies the equivalent-pressure correction factor Ce (sec. 2.2.5.2) from plate theory or an
external FEA table, and resolves a study's choice of Ce and Cw (:func:`resolve_ce`,
:func:`resolve_cw`); :mod:`workbench.shim.stack` describes a stack as built (shims of their own
diameters, clamp, preload, lift stop) and :mod:`workbench.shim.contact` solves it (shims in
frictionless contact) and tabulates its lift curve for the damper kernels.
"""

from workbench.shim.ce import (
    REFERENCE_FIELDS,
    TABLE1_PRESSURES,
    CeEstimate,
    CeTableError,
    ce_from_fields,
    mean_lift_per_pressure,
    paper_pressure_field,
    plate_ce,
    read_ce_table,
    reference_pressure_field,
    resolve_ce,
    resolve_cw,
    table_ce,
)
from workbench.shim.contact import (
    StackLiftTable,
    StackResponse,
    cracking_pressure,
    kernel_lift_table,
    lift_table,
    stack_response,
    stop_pressure,
)
from workbench.shim.plate import (
    PressureProfile,
    ShimStackDeflection,
    deflection_coefficient,
    linear_ramp,
    outer_lift,
    quadratic_ramp,
    shear_correction_ratio,
    shim_stack_deflection,
    tabulated_pressure,
    uniform_pressure,
)
from workbench.shim.rigidity import STACK_MODES, bending_thickness, flexural_rigidity, stack_flexural_rigidity
from workbench.shim.stack import (
    ShimStack,
    build_stack,
    equal_radius_stack,
    shim_stack,
    shim_stack_from_mapping,
)

__all__ = [
    "ShimStack",
    "StackLiftTable",
    "StackResponse",
    "build_stack",
    "cracking_pressure",
    "equal_radius_stack",
    "kernel_lift_table",
    "lift_table",
    "shim_stack",
    "shim_stack_from_mapping",
    "stack_response",
    "stop_pressure",
    "REFERENCE_FIELDS",
    "STACK_MODES",
    "TABLE1_PRESSURES",
    "CeEstimate",
    "CeTableError",
    "PressureProfile",
    "ShimStackDeflection",
    "bending_thickness",
    "ce_from_fields",
    "deflection_coefficient",
    "flexural_rigidity",
    "linear_ramp",
    "mean_lift_per_pressure",
    "outer_lift",
    "paper_pressure_field",
    "plate_ce",
    "quadratic_ramp",
    "read_ce_table",
    "reference_pressure_field",
    "resolve_ce",
    "resolve_cw",
    "shear_correction_ratio",
    "shim_stack_deflection",
    "stack_flexural_rigidity",
    "table_ce",
    "tabulated_pressure",
    "uniform_pressure",
]

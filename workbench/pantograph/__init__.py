"""The pantograph around the damper: raising, lowering and operation, vectorised over dampers.

Public API::

    from workbench.damper import reference_design, linear_damper
    from workbench.pantograph import lowering_metrics, raising_metrics, load_parameters
    lowering_metrics(reference_design())   # one row per design: lowering_time_s, clear_time_s, ...
    raising_metrics(linear_damper())        # time_to_contact_s, impact_force_N, settle_time_s, ...

- :mod:`~workbench.pantograph.parameter_set`: the parameters as data (value, unit, provenance);
- :mod:`~workbench.pantograph.frame`: geometry, generalised inertia, damper stroke and lever ratio;
- :mod:`~workbench.pantograph.raise_lower`: the one-DOF Lagrange model and its events;
- :mod:`~workbench.pantograph.operation`: the three-mass model against a catenary;
- :mod:`~workbench.pantograph.metrics`: contact-force statistics.
"""

from workbench.pantograph.frame import Frame, FrameState, size_damper_crank
from workbench.pantograph.metrics import contact_force_figures
from workbench.pantograph.operation import (
    OperationResult,
    aerodynamic_uplift,
    catenary_stiffness,
    simulate_operation,
    working_point,
)
from workbench.pantograph.parameter_set import PantographParameters, load_parameters
from workbench.pantograph.raise_lower import (
    RaiseLowerResult,
    energy_balance,
    lowering_metrics,
    raising_metrics,
    simulate,
)

__all__ = [
    "Frame", "FrameState", "OperationResult", "PantographParameters", "RaiseLowerResult", "aerodynamic_uplift",
    "catenary_stiffness", "contact_force_figures", "energy_balance", "load_parameters", "lowering_metrics",
    "raising_metrics", "simulate", "simulate_operation", "size_damper_crank", "working_point",
]

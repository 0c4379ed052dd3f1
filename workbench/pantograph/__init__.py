"""The pantograph around the damper: raising, lowering and operation, vectorised over dampers.

Public API::

    from workbench.damper import reference_design, linear_damper
    from workbench.pantograph import lowering_metrics, raising_metrics, load_parameters
    lowering_metrics(reference_design())   # one row per design: lowering_time_s, touchdown_velocity_m_s, ...
    raising_metrics(linear_damper())        # time_to_contact_s, contact_speed_m_s, impact_force_N, ...

- :mod:`~workbench.pantograph.installation_schema`: the installation file's keys (unit, range, meaning);
- :mod:`~workbench.pantograph.installation`: read an installation file with all its problems, overrides;
- :mod:`~workbench.pantograph.parameter_set`: the parameters as data (value, unit, provenance);
- :mod:`~workbench.pantograph.frame`: geometry, generalised inertia, damper stroke and lever ratio;
- :mod:`~workbench.pantograph.pneumatic`: the bellows' air, its throttles and quick exhaust;
- :mod:`~workbench.pantograph.raise_lower`: the one-DOF Lagrange model and its events;
- :mod:`~workbench.pantograph.operation`: the three-mass model against a catenary;
- :mod:`~workbench.pantograph.metrics`: contact-force statistics.
"""

from workbench.pantograph.frame import Frame, FrameState, size_damper_crank
from workbench.pantograph.installation import load_installation, read_installation_file
from workbench.pantograph.installation_schema import installation_schema_markdown, installation_template_text
from workbench.pantograph.metrics import contact_force_figures
from workbench.pantograph.operation import (
    OperationResult,
    aerodynamic_uplift,
    catenary_stiffness,
    simulate_operation,
    working_point,
)
from workbench.pantograph.parameter_set import PantographParameters, load_parameters
from workbench.pantograph.pneumatic import (
    EXHAUSTS,
    PneumaticDrive,
    air_spring_stiffness,
    bellows_geometry,
    pneumatic_drive,
    throttle_mass_flow,
)
from workbench.pantograph.raise_lower import (
    RaiseLowerResult,
    energy_balance,
    lowering_metrics,
    raising_metrics,
    simulate,
)

__all__ = [
    "aerodynamic_uplift", "air_spring_stiffness", "bellows_geometry", "catenary_stiffness",
    "contact_force_figures", "energy_balance", "EXHAUSTS", "Frame", "FrameState", "installation_schema_markdown",
    "installation_template_text", "load_installation", "load_parameters", "read_installation_file",
    "lowering_metrics", "OperationResult", "PantographParameters", "pneumatic_drive", "PneumaticDrive",
    "RaiseLowerResult", "raising_metrics", "simulate", "simulate_operation", "size_damper_crank",
    "throttle_mass_flow", "working_point",
]

"""What a ``pantograph_compare`` run produces: numbers, arrays and tables of numbers (no prose)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from workbench.pantograph import OperationResult, RaiseLowerResult
from workbench.pantograph.parameter_set import PantographParameters
from workbench.studies.pantograph_compare.schema import Config


@dataclass(frozen=True)
class Result:
    """The runs and their tables. Units are in the column names (``_s``, ``_N``, ``_mm``, ...).

    Attributes
    ----------
    config : the validated study file
    params : the pantograph parameter set used (values SI, with units and provenance)
    raising : {damper: recorded raising run}
    lowering : {(damper, exhaust): recorded lowering run}
    operation : {damper: recorded run on the verdict catenary at ``config.operation.speed_km_h``}
    raising_table, lowering_table : one row per damper (per damper and exhaust) of the run figures
    energy_table : energy accounts [J] of every raising and lowering run, with the residual
    operation_table : contact-force figures at the headline speed on the verdict catenary
    speeds_table : the same per speed and damper (``speed_km_h``, ``damper``, ...)
    cross_table, cross_speeds_table : the same on ``config.operation.cross_check`` (None if not run)
    working_point_table : per speed and damper, the damper at the working height [mm]: ``x_w_mm``,
        the first inlet hole ``first_hole_mm`` and the gap to it, and the vibration band
        ``x_min_mm`` .. ``x_max_mm`` over the assessed spans of the verdict catenary
    claims : one row per claim: ``claim`` (1, 2, 3), ``verdict`` (reproduced / partly / not
        reproduced) and the numbers behind it (ratios, points)
    sensitivity : {"raising" / "lowering": one row per installation variant with the verdict}
    geometry : over the head travel: ``z_m``, ``damper_x_mm``, ``lever`` (|dz/dx|),
        ``bellows_volume_l``, ``bellows_stroke_mm``, ``cam_lever_mm``
    inlet_positions_m : the nonlinear damper's inlet-hole positions [m] (finite ones)
    mechanisms : numbers behind the verdicts, read from the runs [SI, names with units]
    requirement_s, clearance_m, settle_band : the figure definitions used [s], [m], [-]
    phase_times_s : wall time of each phase [s]
    design_speed_limit_km_h : the verdict catenary's design speed (70 % of its wave speed); claim 2
        is judged at the speeds up to it, ``speeds_table.within_design_range``
    support_uplift_ranges_mm : the parameter set's reference range of the support uplift per speed
    """

    config: Config
    params: PantographParameters
    raising: dict[str, RaiseLowerResult]
    lowering: dict[tuple[str, str], RaiseLowerResult]
    operation: dict[str, OperationResult]
    raising_table: pd.DataFrame
    lowering_table: pd.DataFrame
    energy_table: pd.DataFrame
    operation_table: pd.DataFrame
    speeds_table: pd.DataFrame
    working_point_table: pd.DataFrame
    claims: pd.DataFrame
    geometry: pd.DataFrame
    inlet_positions_m: np.ndarray
    mechanisms: dict[str, float]
    requirement_s: float
    clearance_m: float
    settle_band: float
    cross_table: pd.DataFrame | None = None
    cross_speeds_table: pd.DataFrame | None = None
    sensitivity: dict[str, pd.DataFrame] = field(default_factory=dict)
    phase_times_s: dict[str, float] = field(default_factory=dict)
    design_speed_limit_km_h: float = math.inf  # 70 % of the verdict catenary's wave speed (EN 50119)
    support_uplift_ranges_mm: dict = field(default_factory=dict)  # {speed: (low, high)}, EN 50318 reference
    nonlinear_name: str = ""  # the nonlinear damper design's name (its design file's `name:`)
    nonlinear_provenance: tuple = ()  # (name, provenance) of every value of the nonlinear damper's design

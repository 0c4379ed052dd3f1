"""What a characteristic study computes: simulated loops and their figures, in SI units."""

from __future__ import annotations

import dataclasses

import pandas as pd

from workbench.damper import DamperDesigns, SimulationResult
from workbench.excitation import Excitation


@dataclasses.dataclass(frozen=True)
class Result:
    """The characteristic of one design.

    ``dynamic`` / ``quasi_static`` / ``linear``: the nominal loops (:class:`SimulationResult`,
    force [N], pressure [Pa]); ``sweep``: the loops at each velocity amplitude (dynamic, and the
    linear damper's); ``sweep_figures``: one row per velocity amplitude [SI]; ``loop_figures``:
    catalogue metrics of the nominal loop, dynamic and quasi-static [SI, unit column];
    ``sections`` / ``sections_quasi_static``: Fig. 8 sections [m, N]; ``readings``: the four
    readings of eq. (12) (empty if not asked for)."""

    design: DamperDesigns
    excitation: Excitation
    dynamic: SimulationResult
    quasi_static: SimulationResult
    linear: SimulationResult
    linear_C_N_s_m: float
    linear_bidirectional: bool
    sweep: tuple[tuple[SimulationResult, SimulationResult], ...]
    sweep_figures: pd.DataFrame
    loop_figures: pd.DataFrame
    sections: pd.DataFrame
    sections_quasi_static: pd.DataFrame
    section_points: dict
    readings: pd.DataFrame
    design_label: str

"""What an ``en50318_validation`` study computes: numbers, arrays and tables, no prose."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from workbench.catenary import PassageResult

__all__ = ["CatenaryOutcome", "StaticGeometry", "Result"]


@dataclass(frozen=True)
class StaticGeometry:
    """The designed static state over the two central spans (for the geometry figure).

    Attributes
    ----------
    x_m : numpy.ndarray
        Node abscissae [m].
    contact_wire_height_m, messenger_height_m : numpy.ndarray
        Wire heights at the nodes [m].
    dropper_positions_m, dropper_contact_height_m, dropper_messenger_height_m : numpy.ndarray
        Droppers in the same stretch: abscissa and the heights of their two ends [m].
    elasticity_m_per_N : numpy.ndarray
        Static elasticity of the contact wire at the nodes [m/N].
    """

    x_m: np.ndarray
    contact_wire_height_m: np.ndarray
    messenger_height_m: np.ndarray
    dropper_positions_m: np.ndarray
    dropper_contact_height_m: np.ndarray
    dropper_messenger_height_m: np.ndarray
    elasticity_m_per_N: np.ndarray


@dataclass(frozen=True)
class CatenaryOutcome:
    """One catenary of the study: its adopted runs, and for a reference case its checks.

    Attributes
    ----------
    name, title : str
        Parameter-set name and title.
    n_spans, central_spans, n_dof : int
        Spans modelled, spans assessed, free DOFs [-].
    span_length_m : float
        [m].
    analysis_window_m : (float, float)
        Abscissae of the assessed spans [m].
    speeds_kmh : tuple of float
        [km/h].
    filter_cutoff_Hz : float
        Low-pass cut-off of the contact force [Hz].
    filter_order : int
        Butterworth order of one pass [-].
    uplift_law : str or float
        The parameter file's uplift: a law name or a constant force [N].
    uplift_force_N : dict
        Speed [km/h] -> uplift force of the adopted run [N].
    presag_mid_span_m : float
        Largest designed contact-wire pre-sag of a span [m].
    steady_arms_hold_design_height : bool
        Static design of the adopted model.
    support_dip_m : float
        Largest static depth of the contact wire below its design height at an intermediate
        support [m] (0 when the steady arms hold it).
    encumbrance_affects_dynamics : bool
        False when the droppers are massless with a given stiffness (the encumbrance then only
        sets dropper lengths).
    geometry : StaticGeometry
    model_summary, parameters : pandas.DataFrame
        The model's summary (quantity, value) and the parameter file's provenance table.
    passages : dict
        Speed [km/h] -> :class:`~workbench.catenary.PassageResult` of the adopted run (variant 0
        the adopted pantograph; batched uplift variants after it).
    statistics : pandas.DataFrame
        EN 50318 statistics of every variant of the adopted runs (``variant`` = ``adopted`` or the
        uplift case's name).
    acceptance : pandas.DataFrame or None
        Ranges: index = quantity, columns ``(speed, "low"/"high")``; None without ranges.
    validation : pandas.DataFrame or None
        Adopted model against the ranges: speed_kmh, quantity, unit, value, low, high, pass,
        deviation (signed distance outside the range, 0 inside).
    sensitivity : pandas.DataFrame or None
        One row per (case, speed): ``case`` (``adopted`` first), ``speed_kmh``,
        ``uplift_force_N`` and the statistics; ``inside`` / ``checked``: how many statistics lie
        inside their ranges.
    sensitivity_change : pandas.DataFrame or None
        The same rows: each statistic minus the adopted model's at that speed [N], [mm], [%].
    sensitivity_pass : pandas.DataFrame or None
        The same rows: each statistic inside its range (bool).
    sensitivity_not_run : tuple of str
        Cases named in the study file whose inputs equal the adopted ones (not run).
    convergence : pandas.DataFrame or None
        At the highest speed: the stated numerics, half the element size, half the time step
        (``run``, element_size_m, time_step_s, statistics, std_change_percent).
    """

    name: str
    title: str
    n_spans: int
    central_spans: int
    n_dof: int
    span_length_m: float
    analysis_window_m: tuple
    speeds_kmh: tuple
    filter_cutoff_Hz: float
    filter_order: int
    uplift_law: object
    uplift_force_N: dict
    presag_mid_span_m: float
    steady_arms_hold_design_height: bool
    support_dip_m: float
    encumbrance_affects_dynamics: bool
    geometry: StaticGeometry
    model_summary: pd.DataFrame
    parameters: pd.DataFrame
    passages: dict[float, PassageResult]
    statistics: pd.DataFrame
    acceptance: pd.DataFrame | None = None
    validation: pd.DataFrame | None = None
    sensitivity: pd.DataFrame | None = None
    sensitivity_change: pd.DataFrame | None = None
    sensitivity_pass: pd.DataFrame | None = None
    sensitivity_not_run: tuple = ()
    convergence: pd.DataFrame | None = None

    @property
    def is_reference(self) -> bool:
        """True when the set has acceptance ranges."""
        return self.acceptance is not None


@dataclass(frozen=True)
class Result:
    """The whole study.

    Attributes
    ----------
    catenaries : tuple of CatenaryOutcome
    runs : pandas.DataFrame
        One row per passage: catenary, case, speed_kmh, variants, steps, simulated_s, wall_s,
        free_dofs, element_size_m, time_step_s, contact_stiffness_N_per_m.
    statistics : pandas.DataFrame
        The adopted runs' statistics of every catenary.
    element_size_m, time_step_s, contact_stiffness_N_per_m : float
        Stated numerics [m], [s], [N/m].
    workers : int
        Processes that ran the passages.
    wall_time_s : float
        Wall time of all the passages [s].
    description : str
        The study file's description.
    """

    catenaries: tuple
    runs: pd.DataFrame
    statistics: pd.DataFrame
    element_size_m: float
    time_step_s: float
    contact_stiffness_N_per_m: float
    workers: int
    wall_time_s: float
    description: str = ""

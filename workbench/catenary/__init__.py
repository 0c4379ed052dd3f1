"""Finite-element catenary and pantograph passage, validated against EN 50318.

A small public API over four modules (and their helpers):

* :mod:`~workbench.catenary.model` — :class:`Catenary`: mesh, FE assembly (tensioned Hermite
  beams for the contact and messenger wires, droppers, supports, steady arms, clamp masses) and
  the designed static equilibrium (dropper lengths that put the contact wire at its designed
  height and pre-sag);
* :mod:`~workbench.catenary.pantograph` — :class:`LumpedPantograph`: lumped-mass chain
  pantographs, batched over designs, with an optional nonlinear lower-frame damping callable
  (the interface the damper plugs into is documented there);
* :mod:`~workbench.catenary.dynamics` — :func:`simulate_passage`: Newmark average
  acceleration, effective matrix factorised once per (catenary, time step), penalty contact and
  slack droppers solved exactly per step, many pantograph variants per pass (its linear algebra,
  :class:`~workbench.catenary.solver.NewmarkSolver`, in :mod:`~workbench.catenary.solver`; its step
  loops in :mod:`~workbench.catenary.steppers`: the compiled kernels of
  :mod:`~workbench.catenary.kernels` by default, the numpy stepper as their reference);
* :mod:`~workbench.catenary.postprocess` — 20 Hz zero-phase low-pass and the EN 50318
  statistics over the central spans (:func:`contact_statistics`).

Parameter sets are data (``parameters/en50318.yaml``, ``parameters/benchmark2015.yaml``), every
value with its source mark; load them with :func:`load_parameter_set`.

Example
-------
>>> from workbench.catenary import Catenary, reference_pantograph, simulate_passage, contact_statistics
>>> cat = Catenary.from_parameters("en50318", element_size_m=0.25)
>>> panto = reference_pantograph("en50318", speed_kmh=250)
>>> result = simulate_passage(cat, panto, 250, time_step_s=1e-3)  # doctest: +SKIP
>>> contact_statistics(result)  # doctest: +SKIP
"""

from workbench.catenary.dynamics import (
    DEFAULT_CONTACT_STIFFNESS_N_PER_M,
    DEFAULT_TIME_STEP_S,
    PassageResult,
    free_vibration,
    simulate_passage,
)
from workbench.catenary.model import Catenary, StaticState
from workbench.catenary.pantograph import UPLIFT_LAWS, LumpedPantograph, en50367_ac_mean_force, reference_pantograph
from workbench.catenary.parameter_sets import (
    CatenaryParameters,
    ParameterSet,
    WireParameters,
    load_parameter_set,
    parabolic_presag,
    parameter_set_names,
)
from workbench.catenary.postprocess import (
    FILTER_METHODS,
    STATISTICS,
    central_span_window,
    compare_with_ranges,
    contact_statistics,
    lowpass_filter,
    refiltered,
    share_in_band,
)

__all__ = [
    "FILTER_METHODS",
    "STATISTICS",
    "UPLIFT_LAWS",
    "Catenary",
    "CatenaryParameters",
    "DEFAULT_CONTACT_STIFFNESS_N_PER_M",
    "DEFAULT_TIME_STEP_S",
    "LumpedPantograph",
    "ParameterSet",
    "PassageResult",
    "StaticState",
    "WireParameters",
    "central_span_window",
    "compare_with_ranges",
    "contact_statistics",
    "en50367_ac_mean_force",
    "free_vibration",
    "load_parameter_set",
    "lowpass_filter",
    "parabolic_presag",
    "parameter_set_names",
    "reference_pantograph",
    "refiltered",
    "share_in_band",
    "simulate_passage",
]

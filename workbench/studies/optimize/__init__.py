"""Study kind ``optimize``: a redesign search over orifice layouts and shim stacks with optuna.

Study file (SI units in the key names and values)::

    kind: optimize
    design:      {base: J6H36-02-00 | <parameter file>, overrides: {...}}   # the baseline
    variables:   {d0: {low, high, step}, inlet_count: {low, high}, inlet_first, inlet_gap: {..., each: true},
                  inlet_diameter, shim_count, shim_thickness: {choices: [...], each: true}, ...}
    excitations: {name: {amplitude_m, velocity_amplitude_m_s | frequency_Hz, cycles, samples_per_cycle}}
    envelopes:   [{name, excitation, branch, csv | table | points}]          # target F-x envelopes
    robust:      {conditions: [{T: 45, eps0: 5e-4}, {T: 20}, ...]}          # the first is nominal
    objectives:  [{output, direction, excitation, envelopes, robust: nominal|worst|mean|quantile}]
    constraints: {ligament_min_m, ligament_rows, stroke_clearance_m, max_chamber_pressure_Pa: rated | <Pa> | null,
                  shim_stress_allowable_Pa, stop_pressure_min_Pa, limits: [{output, excitation, min, max, unit}]}
    shim_catalogue: {diameters: [5, 6, 7], thicknesses: [0.3, 0.35], unit: mm}   # stock shims
    search:      {sampler, trials, batch_size, population_size, solver, samples_per_cycle, cycles,
                  storage, study_name, convex_seed: {...}}
    proposals:   {count, candidates, violation_tolerance_N, importance: {...}, design_files: true}
    pantograph:  {compare, t_end, dt, params, options}

On a design with a shim stack as built (``shim_stack: {clamp_radius:, shims: [...]}``) the variables
may name single shims (``shim[2].diameter``, ``shim[2].thickness``, ``crossover.diameter``,
``crossover.thickness``, ``preload.height`` | ``preload.force``, ``lift_stop.gap``; the index is the
design file's ``shims[k]``, 0 the face shim); ``{catalogue: true}`` takes a diameter's or thickness's
choices from ``shim_catalogue`` (a point snaps to the nearest stock size). Each distinct stack gets
its lift table once (cached). ``shim_stress_allowable_Pa`` then bounds the largest shim stress of
the stack's contact solution at Ce times the largest compression-chamber pressure, and
``stop_pressure_min_Pa`` requires the stack to reach its lift stop at no chamber pressure below it
(constraint ``lift_stop``). Proposals keep the stack as built in their ``shim_stack``.

``run`` seeds the search with the convex start, runs it in batches (one vectorised simulation per
batch) on a journal-file optuna storage, checks the best candidates at the proposals' full
resolution, simplifies them back towards the baseline (every change a proposal keeps is needed
for a requirement), takes one proposal per family of drawings, signs each off at the full
resolution (yield, tolerance allocation, envelopes, limits; thresholds from a resolution check) and
writes the report, a sign-off table against the baseline and each proposal as a parameter file
``designs/P<k>.yaml``; ``worker`` joins the same storage (``workbench worker <study.yaml>
--trials N``).
"""

from __future__ import annotations

from workbench.studies.base import StudyContext
from workbench.studies.optimize import report
from workbench.studies.optimize.problem import Problem, check
from workbench.studies.optimize.result import Result
from workbench.studies.optimize.run import execute, worker
from workbench.studies.optimize.schema import Config


def run(config: Config, ctx: StudyContext):
    """Run the study and write its report; returns the Result (the registry's entry point)."""
    result = execute(config, ctx)
    report.write(result, ctx)
    return result


__all__ = ["Config", "Problem", "Result", "check", "execute", "run", "worker"]

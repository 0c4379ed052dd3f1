"""Sensitivity and uncertainty studies (``kind: sensitivity``) with SALib.

A study file names the parameters to vary (any name :func:`workbench.damper.make_batch`
accepts, each with a distribution, :mod:`workbench.sensitivity.distributions`), the outputs
(:mod:`workbench.evaluation`'s catalogue, at the excitations listed in the file) and the
method:

- **Sobol** (``SALib.sample.sobol`` / ``SALib.analyze.sobol``): first-order ``S1``, total ``ST``
  and optionally second-order ``S2`` indices with bootstrap confidence intervals; their
  convergence as the number of base samples doubles (computed on the nested first ``2^k`` base
  samples of the Sobol sequence: no extra evaluations); and, from the independent ``A`` and ``B``
  rows of the same design, the propagated uncertainty: quantiles and histograms of every output,
  the 5-95 % band of the F-x loops and the probability of breaking each limit.
- **Morris** screening (``SALib.sample.morris`` / ``SALib.analyze.morris``): ``mu*`` and
  ``sigma`` of the elementary effects, a cheap first pass over many parameters.

The two SALib seams :func:`workbench.sensitivity.methods.run_sobol` and ``run_morris`` take any
vectorised model ``model_fn(samples: DataFrame) -> DataFrame``; the study runner plugs the damper
in, the tests the Ishigami function. Same file and seed -> byte-identical CSV tables.

Numerical failures (a solve that did not converge gives NaN) are never passed to SALib: Sobol
estimators need complete blocks (each base sample ``i`` owns the rows ``A_i, AB_i^(j), [BA_i^(j)],
B_i``), so every block with a missing value of an output is dropped for that output (the
estimators stay unbiased; the effective ``N`` shrinks) with a warning and a count in the report;
Morris drops the trajectories with a missing value the same way.

Study-file schema (``kind: sensitivity``; SI units unless a ``unit`` key says otherwise)::

    kind: sensitivity
    name: ...                     # report folder reports/<name>/ (default: the file's stem)
    description: ...
    seed: 12345                   # > 0: Sobol'/Morris sampling; the analysis uses method.analysis_seed
    design:                       # the shared design section (workbench.studies.schema.DesignSpec)
      base: J6H36-02-00           # built-in set or a parameter file (relative to the study file)
      overrides: {T: 45.0}        # fixed values (not varied)
      flow_network: physical      # physical | literal (eq. 12 as printed)
      shielding: partial          # step (paper) | partial (progressive coverage)
      Ce: ..., Cw: ...            # number | "plate" | FEA table
    solver: dynamic               # dynamic | quasi_static
    chunk_size: 2048              # designs per simulate call (memory bound)
    excitations:                  # named sinusoids (workbench.studies.schema.ExcitationSpec)
      v010: {amplitude_m: 24.619e-3, velocity_amplitude_m_s: 0.1, cycles: 1, samples_per_cycle: 1000}
    nominal_excitation: v010      # for the F-x band and envelopes (default: the first)
    parameters:                   # any name make_batch accepts (design.names()), each a distribution
      d0:  {distribution: normal, tolerance: 0.02, sigmas: 3, unit: mm, provenance: "..."}
      h1:  {distribution: truncnormal, tolerance: 0.015, sigmas: 2, unit: mm}   # truncated at +-tol
      T:   {bounds: [20, 70], unit: degC}                                       # uniform
      eps0: {distribution: loguniform, bounds: [0.01, 1.0], unit: "%"}
      Cd1: {distribution: uniform, relative_tolerance: 0.10}                    # about the nominal
      d1:  {values: [1.0, 1.05, 1.1], weights: [1, 2, 1], unit: mm}             # discrete set
      crossover.diameter: {bounds: [5, 8], unit: mm}    # a shim of a stack as built (below)
    outputs:                      # catalogue names (evaluation.output_catalogue(), in the report)
      - peak_extension_force      # a loop metric alone: one column per excitation, metric@excitation
      - energy_per_cycle@v010     # at one excitation
      - {metric: compression_plateau, excitation: [v005, v010], name: ...}
      - envelope_violation        # against every envelope below, at its excitation
      - lowering_time             # pantograph outputs (workbench.pantograph.lowering_metrics)
    envelopes:                    # workbench.studies.schema.EnvelopeSpec: points, an SI table or a CSV file
      target: {branch: extension, x_unit: mm, force_unit: kN, excitation: v010,
               points: [[x, lower | null, upper | null], ...]}
    limits:                       # probability of breaking each (with a Wilson interval)
      - {output: peak_extension_force@v010, max: 38, unit: kN}
      - {output: cushion_onset_interpolated@v010, min: 10.6, max: 11.0, unit: mm}
    method:
      name: sobol                 # sobol | morris
      N: 512                      # sobol: base samples, a power of two >= 8 (designs: N (d + 2), or
                                  #   N (2d + 2) with second_order)
      second_order: false         # sobol only
      convergence: true           # sobol only: indices on the nested first 2^k base samples
      trajectories: 20            # morris only
      levels: 4                   # morris only
      bootstrap: 100              # resamples for the confidence intervals
      conf_level: 0.95
      analysis_seed: null         # default: seed + 1 (never 0: SALib reads 0 as "no seed")
      wide_interval: 0.1          # warn when a half-width exceeds it: the precision asked for
    uncertainty:                  # sobol only: from the 2N independent rows (A and B)
      enabled: true
      quantiles: [0.05, 0.25, 0.5, 0.75, 0.95]
      histogram_bins: 30
      band: {bins: 60, quantiles: [0.05, 0.95], max_designs: null}   # null: no F-x band
    pantograph: {t_end: 4.0}      # workbench.studies.schema.PantographSpec: t_end, dt, params, options
                                  # (params: installation values by name, file units: 76 = 76 deg)
    installation: null            # pantograph installation file, relative to this file (null: shipped)
    write_samples: false          # samples.csv with every design's parameters and outputs

Layout: :mod:`.schema` (the study file, its checks and the resolved :class:`~.schema.Plan`),
:mod:`.run` (``execute(config, ctx)`` -> a frozen :class:`~.result.Result`), :mod:`.report`
(``write(result, ctx)``: tables, report.md/.html) with the figures of :mod:`.figures`.

On a design whose shim stack is given as built (``shim_stack: {clamp_radius:, shims: [...]}``), the
parameters may name single shims, face to clamp with the index of the design file's ``shims[k]``
(0: the face shim): ``shim[k].diameter``, ``shim[k].thickness``, ``crossover.diameter``,
``crossover.thickness`` [m], ``preload.height`` [m] or ``preload.force`` [N], ``lift_stop.gap`` [m]
(:mod:`workbench.shim.variation`); ``h1``, ... are the same shims' thicknesses. Each sampled stack
needs its lift table from the contact solution (0.2-0.5 s per stack): when the samples would have
more distinct stacks than a grid of at most 64 solves over the varied stack parameters (at most
three of them, and nothing else that changes the stack), the tables are interpolated on that grid
(:class:`workbench.shim.variation.GridLiftTables`, within 1 % of the lift of direct solves in its
test); otherwise each distinct stack is solved once.
"""

from __future__ import annotations

from workbench.studies.sensitivity import report
from workbench.studies.sensitivity.result import Result
from workbench.studies.sensitivity.run import execute
from workbench.studies.sensitivity.schema import Config, Plan, build_plan, check

__all__ = ["Config", "Plan", "Result", "build_plan", "check", "execute", "run"]


def run(config: Config, ctx):
    """Run the study and write its report (the registry's entry point); returns the Result."""
    result = execute(config, ctx)
    report.write(result, ctx)
    return result

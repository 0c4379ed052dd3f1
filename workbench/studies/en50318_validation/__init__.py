"""Study kind ``en50318_validation``: the FE catenary against the EN 50318 reference case.

Runs the reference two-mass pantograph on the reference catenary at the reference speeds (250
and 300 km/h), compares every EN 50318 statistic with its acceptance range, and writes the
contact-force histories, the uplift at the supports and a report. The adopted inputs are those
of ``workbench/catenary/parameters/en50318.yaml`` (each [?] with its reasoning); every alternative
named under ``sensitivity`` is run one at a time beside them, and the report tabulates what each
moves. The 2015 benchmark catenary is run at 275 and 320 km/h and its figures reported (its
result bands are not in hand). A progress line per passage goes to stderr.

Study file::

    kind: en50318_validation
    catenaries:                       # default: both shipped sets at their own speeds
      - parameter_set: en50318        # a shipped catenary parameter set
        speeds_kmh: [250, 300]        # default: the set's speeds
        n_spans: 10                   # optional override
    element_size_m: 0.25              # [m]
    time_step_s: 0.001                # [s]
    contact_stiffness_N_per_m: 50000  # penalty contact stiffness [N/m]
    central_spans: 2                  # default: the set's analysis.central_spans
    sensitivity: [uplift_en50367, presag_55mm, ...]   # names in schema.CASES; default: all alternatives
    workers: 2                        # processes running independent passages
    convergence_check: true           # rerun at the highest speed with half the element size / time step

Layout: :mod:`.schema` (what the file may say), :mod:`.run` (passages -> :class:`.result.Result`),
:mod:`.report` (tables, figures, words from the result).
"""

from __future__ import annotations

from workbench.studies.en50318_validation.report import write
from workbench.studies.en50318_validation.result import Result
from workbench.studies.en50318_validation.run import execute
from workbench.studies.en50318_validation.schema import CASES, SENSITIVITY_CASES, Config, check

__all__ = ["CASES", "Config", "Result", "SENSITIVITY_CASES", "check", "execute", "run", "write"]


def run(config: Config, ctx):
    """Run the study and write its report (the registry's entry point); returns the Result."""
    result = execute(config, ctx)
    write(result, ctx)
    return result

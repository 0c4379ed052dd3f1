"""Study kind ``calibrate``: identify damper parameters from bench tests (force vs x and v).

Reads the bench data (the workbench's SI file, :func:`workbench.identification.read_bench_csv`, or files as
a test rig writes them, :func:`workbench.identification.rig_files.read_rig_data`), checks them against the
design (:func:`workbench.identification.plausibility.plausibility_problems`), runs
:func:`workbench.identification.calibrate` (convex first pass with cvxpy/Clarabel, then the
dynamic model with ``scipy.optimize.least_squares``, started from the better of the two), and
checks the model form (residual diagnostics, HAC and block-bootstrap intervals, leave-one-test-out
prediction, several forms ranked: :func:`workbench.identification.assess_model_forms`), and
writes the estimates with their signed intervals, what was found unidentifiable and why, the measured
and fitted F-x loops, residual plots, the calibrated design as a parameter file
(``designs/calibrated.yaml``) and a report. A ``known_truth`` section (for synthetic data) is only
compared with the estimates in the report; the calibration never sees it.

Study file::

    kind: calibrate
    name: j6h36_calibrate
    design: {base: J6H36-02-00, overrides: {...}}   # the starting design
    data:
      path: data/bench.csv        # test_id, t_s, x_m, F_N (or x_m, v_m_s, F_N); SI units
      sample_rate_Hz: 500         # only for a file without t_s (else time is rebuilt from x, v)
      skip_initial_s: 0.0         # simulated but not fitted at the start of each test
    # or, instead of `path`, files as a test rig writes them (studies/examples/rig_files/):
    #   files: "rig/run*.csv"     # a glob or a list; an entry may be {path:, test_id:, temperature:,
    #                             #   amplitude:, frequency:}; one test per file, or a test_id column
    #   columns: {time: "Time [s]", displacement: "Disp [mm]", force: "Force (kN)"}  # (velocity, temperature,
    #                             #   pressure, test_id); units from the brackets, or {header: Disp, unit: mm};
    #                             #   without columns, found by their names in each header
    #   sign: {extension: positive, force: tension positive}   # the rig's conventions, applied
    #   conditions: {temperature: 45 degC}                     # of every file (else from each file's metadata)
    #   delimiter: ";"  decimal: ","  header_row: 12  encoding: cp1252   # each detected unless stated
    parameters:                   # name: {initial, lower, upper} (SI), each defaulting from the design
      f_c: {}
      valve_gain: {}              # G = Ce*Cw [m^4]
    solver: [dynamic, dynamic_single_pressure]  # the default: the forms fitted, checked and ranked; or one
                                  # (dynamic, dynamic_single_pressure, quasi_static). Every estimate whose
                                  # interval the residual checks cannot support is marked in its row
    max_step_s: 1.0e-4            # simulation step between the samples [s]
    weighting: per_test           # or uniform
    confidence: 0.95
    identifiability: {max_relative_ci: 0.5, collinearity_tol: 1.0e-6}
    bootstrap: 0                  # residual-bootstrap refits (of the best-ranked form)
    bootstrap_block_s: 0.0        # resampled blocks of residuals [s] (0: single samples)
    max_evaluations: 50           # per least-squares refinement
    first_pass: true
    known_truth: {f_c: 80.0}      # report only
"""

from workbench.studies.calibrate import report
from workbench.studies.calibrate.result import Result
from workbench.studies.calibrate.run import execute
from workbench.studies.calibrate.schema import Config, check

__all__ = ["Config", "Result", "check", "execute", "run"]


def run(config: Config, ctx):
    """Run the study and write its report (the registry's entry point); returns the Result."""
    result = execute(config, ctx)
    report.write(result, ctx)
    return result

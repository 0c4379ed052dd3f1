"""Identification of damper parameters from bench tests (calibration of the damper model).

Public API::

    from workbench.identification import read_bench_csv, calibrate
    tests = read_bench_csv("studies/data/j6h36_bench_synthetic.csv")
    result = calibrate(reference_design(), tests, ["f_c", "Cd1", "valve_gain"])
    result.estimates  # estimate, interval, identified or not, per parameter

(The shim stack's Ce and Cw are identified in :mod:`workbench.shim`; the study kind
``ce_identification`` reports them.)

Modules: :mod:`~workbench.identification.bench` (bench files, segments),
:mod:`~workbench.identification.parameters` (what can be calibrated, the valve gain),
:mod:`~workbench.identification.convex` (convex first pass, cvxpy/Clarabel),
:mod:`~workbench.identification.calibration` (dynamic refinement, intervals, identifiability),
:mod:`~workbench.identification.synthetic` (synthetic bench data from the model),
:mod:`~workbench.identification.design_file` (a design written as a parameter file),
:mod:`~workbench.identification.diagnostics` (where a fit's error sits),
:mod:`~workbench.identification.model_form` (residual checks, HAC and block-bootstrap intervals),
:mod:`~workbench.identification.comparison` (model forms fitted, checked, ranked; signed intervals; the
intervals the checks cannot support marked),
:mod:`~workbench.identification.rig_files` (bench data as test rigs write them),
:mod:`~workbench.identification.plausibility` (bench data against the design).
"""

from workbench.identification.bench import (
    BenchTest,
    Segment,
    bench_test,
    header_comments,
    read_bench_csv,
    reconstruct_time,
    segments,
)
from workbench.identification.calibration import WEIGHTINGS, CalibrationResult, calibrate
from workbench.identification.comparison import (
    AIC_REJECT,
    HELDOUT_MARK,
    FormFit,
    ModelFormAssessment,
    assess_model_forms,
    interval_marks,
)
from workbench.identification.convex import (
    COMPRESSION_VELOCITY_FRACTION,
    EXTENSION_VELOCITY_FRACTION,
    STORAGE_FRACTION_MAX,
    ConvexPass,
    convex_first_pass,
    noise_level,
)
from workbench.identification.design_file import changes_from_base, parameter_file, parameter_file_text
from workbench.identification.diagnostics import ErrorConcentration, error_concentration, recovery_table
from workbench.identification.model_form import (
    SECTIONS,
    hac_covariance,
    loop_sections,
    residual_diagnostics,
)
from workbench.identification.parameters import (
    VALVE_GAIN,
    CalibrationParameter,
    apply_parameters,
    calibration_parameters,
    parameter_value,
)
from workbench.identification.reproduce import CANNOT_REPRODUCE, CannotReproduceError
from workbench.identification.synthetic import synthetic_bench_tests, tests_frame, write_bench_csv

__all__ = [
    "CANNOT_REPRODUCE",
    "CannotReproduceError",
    "AIC_REJECT",
    "HELDOUT_MARK",
    "interval_marks",
    "SECTIONS",
    "FormFit",
    "ModelFormAssessment",
    "assess_model_forms",
    "hac_covariance",
    "loop_sections",
    "noise_level",
    "residual_diagnostics",
    "COMPRESSION_VELOCITY_FRACTION",
    "EXTENSION_VELOCITY_FRACTION",
    "STORAGE_FRACTION_MAX",
    "VALVE_GAIN",
    "WEIGHTINGS",
    "BenchTest",
    "CalibrationParameter",
    "CalibrationResult",
    "ConvexPass",
    "ErrorConcentration",
    "Segment",
    "apply_parameters",
    "bench_test",
    "calibrate",
    "calibration_parameters",
    "changes_from_base",
    "convex_first_pass",
    "error_concentration",
    "header_comments",
    "parameter_file",
    "parameter_file_text",
    "parameter_value",
    "read_bench_csv",
    "reconstruct_time",
    "recovery_table",
    "segments",
    "synthetic_bench_tests",
    "tests_frame",
    "write_bench_csv",
]

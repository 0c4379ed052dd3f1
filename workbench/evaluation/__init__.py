"""The evaluation layer: named outputs of batches of damper designs, between the physics packages
and the studies.

Public API::

    from workbench.evaluation import OutputSpec, output_catalogue, evaluate_outputs
    outs = [OutputSpec("peak_extension_force", excitation="v010"),
            OutputSpec("envelope_violation", excitation="v010", envelope="target"),
            OutputSpec("lowering_time")]
    ev = evaluate_outputs(batch, outs, excitations={"v010": sinusoid(...)},
                          envelopes={"target": Envelope(...)}, solver="dynamic")
    ev.values       # DataFrame (designs x output columns), NaN where a solve failed
    ev.converged    # DataFrame (designs x evaluation passes) of bools
    ev.missing()    # per output: how many values are missing and why
"""

from workbench.evaluation.bands import LoopBand, bin_loops
from workbench.evaluation.catalogue import (
    LOOP,
    LOWERING,
    PANTOGRAPH_LOWERING,
    PANTOGRAPH_RAISING,
    RAISING,
    OutputKind,
    OutputSpec,
    catalogue_table,
    output_catalogue,
    pantograph_column,
    pantograph_function,
)
from workbench.evaluation.outputs import Evaluation, evaluate_outputs, work_units

__all__ = [
    "LOOP", "LOWERING", "PANTOGRAPH_LOWERING", "PANTOGRAPH_RAISING", "RAISING", "Evaluation", "LoopBand",
    "OutputKind", "OutputSpec", "bin_loops", "catalogue_table", "evaluate_outputs", "output_catalogue",
    "pantograph_column", "pantograph_function", "work_units",
]

"""The damper evaluator: the paper's full parametric model of the J6H36-02-00 damper, vectorised.

Public API::

    from workbench.damper import reference_design, make_batch, simulate, linear_damper
    from workbench.excitation import sinusoid
    ref = reference_design()
    batch = make_batch(ref, {"d0": np.linspace(0.5e-3, 0.7e-3, 100)})
    res = simulate(batch, sinusoid(amplitude=24.619e-3, frequency=0.64), solver="dynamic")
    res.force  # (100, 2001) [N]
"""

from workbench.damper.compilation import announce_compilation
from workbench.damper.design import (
    DamperDesigns,
    load_design,
    make_batch,
    parameter_table,
    pattern_positions,
    reference_design,
)
from workbench.damper.linear import PAPER_DAMPING, LinearDampers, linear_damper
from workbench.damper.simulate import SimulationResult, force_velocity_characteristic, map_chunks, simulate

announce_compilation()  # a cold kernel cache says so on stderr instead of a silent minute

__all__ = [
    "DamperDesigns", "LinearDampers", "force_velocity_characteristic", "PAPER_DAMPING", "SimulationResult",
    "linear_damper", "load_design",
    "make_batch", "map_chunks", "parameter_table", "pattern_positions", "reference_design", "simulate",
]

"""Redesign search: optuna proposes inlet-hole layouts, orifice sizes and shim stacks.

Public API::

    from workbench.optimization import DesignSpace, Variable, Values, Evaluator, Objective, Constraints
    space = DesignSpace(reference_design(), [Variable("d0", Values(low=0.4e-3, high=1e-3, step=5e-5)), ...])
    ev = Evaluator(space, [Objective("envelope_violation", robust="worst")], Constraints(), excitations=...,
                   envelopes=[TargetEnvelope("ext", "v010", envelope)])
    out = ev.evaluate(points)        # one vectorised pass for the whole batch

- :mod:`~workbench.optimization.space`: design variables -> batches of designs; geometry checks;
- :mod:`~workbench.optimization.objectives`: objectives, robust statistics, constraints;
- :mod:`~workbench.optimization.convex_seed`: the cvxpy start from the target envelope;
- :mod:`~workbench.optimization.search`: batched ask/evaluate/tell on a journal-file study;
- :mod:`~workbench.optimization.proposals`: ranking, Pareto set, change lists.

optuna and cvxpy are imported only where they are used.
"""

from workbench.optimization.objectives import (
    CONSTRAINT_TOLERANCE,
    BatchOutcome,
    Constraints,
    Evaluator,
    Objective,
    OutputLimit,
    TargetEnvelope,
    YieldSettings,
    expand_conditions,
)
from workbench.optimization.proposals import stack_designs
from workbench.optimization.space import (
    DesignSpace,
    Values,
    Variable,
    ligament_widths,
    stroke_clearances,
    working_point_clearances,
)
from workbench.optimization.tolerances import ToleranceSet, yield_estimate

__all__ = [
    "BatchOutcome", "CONSTRAINT_TOLERANCE", "Constraints", "DesignSpace", "Evaluator", "Objective", "OutputLimit",
    "TargetEnvelope", "ToleranceSet", "YieldSettings", "expand_conditions", "stack_designs", "yield_estimate",
    "Values", "Variable", "ligament_widths", "stroke_clearances", "working_point_clearances",
]

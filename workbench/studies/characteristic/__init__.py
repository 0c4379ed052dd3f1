"""Study kind ``characteristic``: the damper's F-x loop, its peak force against velocity amplitude
and the paper's Fig. 8-9, with the conventional linear damper beside it.

``schema`` (the study file) → ``run.execute`` (a :class:`Result`) → ``report.write``.
"""

from workbench.studies.characteristic.report import write
from workbench.studies.characteristic.result import Result
from workbench.studies.characteristic.run import execute
from workbench.studies.characteristic.schema import Config, check


def run(config: Config, context):
    """Run the study and write its report; returns the Result (the registry's entry point)."""
    result = execute(config, context)
    write(result, context)
    return result


__all__ = ["Config", "Result", "check", "execute", "run", "write"]

"""Design-optimisation and uncertainty-study workbench for pantograph hydraulic dampers.

Layers (see README): equation functions (``damper/``, ``shim/``, ``pantograph/``, ``catenary/``),
models that assemble them for a batch of designs, and study runners (``studies/``) that
orchestrate and write reports (``reports/``). Nothing below ``studies/`` reads YAML or plots.

From Python: ``workbench.run_study(path_or_config, out=None)`` and ``workbench.study_config(...)``
(:mod:`workbench.api`), imported on first use so that ``import workbench`` stays light.
"""

__version__ = "0.2.0"

__all__ = ["run_study", "study_config", "StudyResult"]


def __getattr__(name):
    # imported by name, not by an import statement: the package root sits below every layer
    # (workbench.execution reads __version__), the API at the top
    if name in __all__:
        import importlib

        return getattr(importlib.import_module("workbench.api"), name)
    raise AttributeError(f"module 'workbench' has no attribute {name!r}")

"""Design-optimisation and uncertainty-study workbench for pantograph hydraulic dampers.

Layers (see README): equation functions (``damper/``, ``shim/``, ``pantograph/``, ``catenary/``),
models that assemble them for a batch of designs, and study runners (``studies/``) that
orchestrate and write reports (``reports/``). Nothing below ``studies/`` reads YAML or plots.
"""

__version__ = "0.1.0"

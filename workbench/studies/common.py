"""Compatibility names for the shared study-file sections, now in :mod:`workbench.studies.schema`."""

from workbench.studies.schema import BUILTIN_DESIGNS, DesignSpec, ExcitationSpec, SinusoidSpec, check_stroke

__all__ = ["BUILTIN_DESIGNS", "DesignSpec", "ExcitationSpec", "SinusoidSpec", "check_stroke"]

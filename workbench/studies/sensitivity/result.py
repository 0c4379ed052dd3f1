"""The numbers a sensitivity study produced (:func:`~workbench.studies.sensitivity.run.execute`),
everything :mod:`~workbench.studies.sensitivity.report` writes from. No prose, no figures."""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd

from workbench.sensitivity.methods import MorrisResult, SobolResult
from workbench.studies.sensitivity.schema import Config, Plan


@dataclasses.dataclass(frozen=True)
class NominalLoop:
    """The nominal design's last cycle at the nominal excitation: displacement ``x_m`` [m],
    force ``force_N`` [N] (tension positive), velocity ``v_m_s`` [m/s]."""

    x_m: np.ndarray
    force_N: np.ndarray
    v_m_s: np.ndarray


@dataclasses.dataclass(frozen=True)
class Result:
    """A finished sensitivity study.

    Attributes
    ----------
    config, plan : the study file and its resolved form (SI units)
    analysis : SALib's results (:class:`SobolResult` or :class:`MorrisResult`): samples, outputs
        (SI units), indices, convergence, dropped blocks, warnings
    missing : per output: designs, not_converged, undefined, valid, and the base samples
        (trajectories) dropped from the analysis
    not_converged : {evaluation pass (excitation name or pantograph model): designs whose solve
        did not converge}
    nominal : {output column: value of the nominal design [SI]}
    design_changes : {parameter: (study value, base value) [SI]} where the study's design
        differs from its base parameter set (overrides, Ce, Cw)
    design_parameters : the base design's parameter table (name, value [SI], unit, provenance)
    uncertainty : per output, display units (``unit`` column): quantiles, mean, std of the
        independent Sobol rows (None for Morris or when disabled)
    envelope_exceedances : {envelope_violation column: (samples outside the envelope, samples
        with a value)} over the independent rows (empty for Morris or when disabled)
    limit_probabilities : per limit: samples outside it and the probability with its Wilson
        interval (None without limits)
    band : the F-x band at the nominal excitation: branch, ``x_m`` [m], one ``q<percent>`` [N]
        column per quantile and ``nominal`` [N] (None without a band)
    band_designs, band_failed : designs in the band and designs excluded from it (failed solves)
    nominal_loop : the nominal design's loop at the nominal excitation (None without a band)
    evaluation_s, elapsed_s : seconds spent evaluating the designs, and in the whole execution
    cache_chunks_reused, cache_chunks_looked_up : loop-evaluation chunks found in the evaluation
        cache, and chunks looked up there (0, 0 without a cache)
    salib_version : the SALib version that sampled and analysed
    """

    config: Config
    plan: Plan
    analysis: SobolResult | MorrisResult
    missing: pd.DataFrame
    not_converged: dict[str, int]
    nominal: dict[str, float]
    design_changes: dict[str, tuple[float, float]]
    design_parameters: pd.DataFrame
    uncertainty: pd.DataFrame | None
    envelope_exceedances: dict[str, tuple[int, int]]
    limit_probabilities: pd.DataFrame | None
    band: pd.DataFrame | None
    band_designs: int
    band_failed: int
    nominal_loop: NominalLoop | None
    evaluation_s: float
    elapsed_s: float
    cache_chunks_reused: int
    cache_chunks_looked_up: int
    salib_version: str
    #: how the lift tables of a stack as built were made ("" without per-shim parameters)
    stack_tables: str = ""

    @property
    def method(self) -> str:
        return self.config.method.name

    @property
    def designs(self) -> int:
        """Designs evaluated (rows of the SALib design)."""
        return len(self.analysis.samples)

    @property
    def independent_rows(self) -> int:
        """Rows drawn from the joint input distribution (Sobol' A and B rows; 0 for Morris)."""
        return int(self.analysis.independent_rows().sum()) if self.method == "sobol" else 0

    def independent_outputs(self) -> pd.DataFrame:
        """The outputs [SI] of the independent rows (Sobol' only)."""
        rows = self.analysis.independent_rows()
        return self.analysis.outputs[rows].reset_index(drop=True)

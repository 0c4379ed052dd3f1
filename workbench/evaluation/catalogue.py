"""The output catalogue: every named output a study may ask of a batch of designs.

Loop outputs come from :data:`workbench.damper.metrics.CATALOGUE` and need an excitation;
``envelope_violation`` also needs a target envelope; the pantograph outputs come from
:func:`workbench.pantograph.lowering_metrics` and :func:`workbench.pantograph.raising_metrics`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping

import pandas as pd

from workbench.damper import metrics as damper_metrics
from workbench.errors import InputError, unknown_name_message

LOOP = "damper F-x loop"
LOWERING = "pantograph lowering"
RAISING = "pantograph raising"

#: Pantograph outputs: catalogue name -> (column of lowering_metrics / raising_metrics, unit, definition)
PANTOGRAPH_LOWERING = {
    "lowering_time": ("lowering_time_s", "s", "Time from the lower command to the housed position (first buffer "
                      "contact) [s]."),
    "clear_time": ("clear_time_s", "s", "Time from the lower command until the head is the clearance distance "
                   "below the wire [s]."),
    "touchdown_velocity": ("touchdown_velocity_m_s", "m/s", "Downward speed of the head at touchdown on the "
                           "buffer [m/s]."),
    "peak_deceleration": ("peak_deceleration_m_s2", "m/s^2", "Largest upward head acceleration before touchdown: "
                          "the damper's braking [m/s^2]."),
    "touchdown_deceleration": ("touchdown_deceleration_m_s2", "m/s^2", "Largest deceleration on the buffer at "
                               "touchdown [m/s^2]."),
    "lowering_peak_speed": ("peak_speed_m_s", "m/s", "Largest head speed while lowering [m/s]."),
}
PANTOGRAPH_RAISING = {
    "time_to_contact": ("time_to_contact_s", "s", "Time from the raise command to first contact with the wire [s]."),
    "impact_force": ("impact_force_N", "N", "Peak contact force just after first contact [N]."),
    "settle_time": ("settle_time_s", "s", "Time from the raise command until the contact force stays near the "
                    "static force [s]."),
}


@dataclasses.dataclass(frozen=True)
class OutputKind:
    """A catalogue entry: an output that can be evaluated for a batch of designs."""

    name: str
    unit: str
    source: str
    needs: str
    description: str


def _loop_kinds() -> dict[str, OutputKind]:
    out = {}
    for m in damper_metrics.CATALOGUE.values():
        doc = " ".join(m.description.split("\n\n")[0].split())  # the first paragraph: a definition
        out[m.name] = OutputKind(m.name, m.unit, LOOP, "excitation", doc)
    doc = " ".join(damper_metrics.envelope_violation.__doc__.split("\n\n")[0].split())
    out["envelope_violation"] = OutputKind("envelope_violation", "N", LOOP, "excitation, envelope", doc)
    return out


def output_catalogue() -> dict[str, OutputKind]:
    """Every output name a study may ask for: {name: OutputKind}."""
    cat = _loop_kinds()
    for name, (_, unit, doc) in PANTOGRAPH_LOWERING.items():
        cat[name] = OutputKind(name, unit, LOWERING, "pantograph model", doc)
    for name, (_, unit, doc) in PANTOGRAPH_RAISING.items():
        cat[name] = OutputKind(name, unit, RAISING, "pantograph model", doc)
    return cat


def catalogue_table() -> pd.DataFrame:
    """The catalogue as a table (name, unit, source, needs, definition), for reports."""
    return pd.DataFrame([{"output": k.name, "unit": k.unit, "source": k.source, "needs": k.needs,
                          "definition": k.description} for k in output_catalogue().values()])


@dataclasses.dataclass(frozen=True)
class OutputSpec:
    """One requested output: a catalogue ``metric``, evaluated at ``excitation`` (loop outputs),
    against ``envelope`` (``envelope_violation``). ``name`` is its column (default
    ``metric@excitation`` for loop outputs, ``metric`` for pantograph outputs)."""

    metric: str
    excitation: str | None = None
    envelope: str | None = None
    name: str | None = None

    @property
    def kind(self) -> OutputKind:
        cat = output_catalogue()
        if self.metric not in cat:
            raise InputError(unknown_name_message("output", self.metric, cat))
        return cat[self.metric]

    @property
    def column(self) -> str:
        if self.name:
            return self.name
        if self.excitation is not None and self.kind.source == LOOP:
            return f"{self.metric}@{self.excitation}"
        return self.metric

    @property
    def unit(self) -> str:
        return self.kind.unit

    def check(self, excitations: Mapping[str, object] = (), envelopes: Mapping[str, object] = ()) -> None:
        """Raise :class:`InputError` if the output is unknown or lacks what it needs."""
        kind = self.kind
        if kind.source == LOOP:
            if self.excitation is None:
                raise InputError(f"output {self.metric!r} is a loop output and needs an excitation")
            if self.excitation not in excitations:
                raise InputError(unknown_name_message("excitation", self.excitation, excitations))
        elif self.excitation is not None:
            raise InputError(f"output {self.metric!r} comes from the {kind.source} and takes no excitation")
        if self.metric == "envelope_violation":
            if self.envelope is None:
                raise InputError("output 'envelope_violation' needs an envelope")
            if self.envelope not in envelopes:
                raise InputError(unknown_name_message("envelope", self.envelope, envelopes))
        elif self.envelope is not None:
            raise InputError(f"output {self.metric!r} takes no envelope (only 'envelope_violation' does)")


def pantograph_function(source: str = LOWERING) -> Callable:
    """``workbench.pantograph.lowering_metrics`` or ``raising_metrics`` (imported when first used:
    the pantograph model compiles its kernels on import)."""
    from workbench import pantograph

    return pantograph.lowering_metrics if source == LOWERING else pantograph.raising_metrics


def pantograph_column(spec_metric: str, source: str) -> str:
    """The column of ``lowering_metrics`` / ``raising_metrics`` behind a pantograph output."""
    return (PANTOGRAPH_LOWERING if source == LOWERING else PANTOGRAPH_RAISING)[spec_metric][0]

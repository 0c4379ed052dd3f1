"""Named outputs of a batch of damper designs: the evaluation layer shared by the studies.

Sensitivity, uncertainty and optimisation studies all ask the same thing: for ``n`` designs,
the value of a few named outputs (the peak extension force at 0.1 m/s, the lowering time of the
pantograph, ...). This module answers it without keeping time histories: designs are simulated
chunk by chunk (:func:`workbench.damper.map_chunks`) and each chunk is reduced to its outputs.

Public API::

    from workbench.studies.evaluation import OutputSpec, output_catalogue, evaluate_outputs
    outs = [OutputSpec("peak_extension_force", excitation="v010"),
            OutputSpec("envelope_violation", excitation="v010", envelope="target"),
            OutputSpec("lowering_time")]
    ev = evaluate_outputs(batch, outs, excitations={"v010": sinusoid(...)},
                          envelopes={"target": Envelope(...)}, solver="dynamic")
    ev.values       # DataFrame (designs x output columns), NaN where a solve failed
    ev.converged    # DataFrame (designs x evaluation passes) of bools
    ev.missing()    # per output: how many values are missing and why

The catalogue (:func:`output_catalogue`) lists every output name with its unit, where it comes
from and what it needs. Loop outputs come from :data:`workbench.damper.metrics.CATALOGUE` and
need an excitation; ``envelope_violation`` also needs a target envelope; the pantograph outputs
come from ``workbench.pantograph.lowering_metrics`` (imported lazily: if the pantograph model is
not available they raise :class:`PantographUnavailable`, naming what is missing).
"""

from __future__ import annotations

import dataclasses
import importlib
from collections.abc import Callable, Mapping, Sequence

import numpy as np
import pandas as pd

from workbench.damper import map_chunks, simulate
from workbench.damper import metrics as damper_metrics
from workbench.damper.design import DamperDesigns
from workbench.errors import InputError, unknown_name_message
from workbench.excitation import Excitation
from workbench.execution import EvaluationCache, designs_digest, digest, run_chunks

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


class PantographUnavailable(InputError):
    """A pantograph output was asked for but ``workbench.pantograph`` does not provide it (yet)."""


@dataclasses.dataclass(frozen=True)
class OutputKind:
    """A catalogue entry: an output that can be evaluated for a batch of designs."""

    name: str
    unit: str
    source: str
    needs: str
    description: str


def cushion_onset_interpolated(res) -> np.ndarray:
    """Displacement where the extension force has risen 5 % of the way from the a-b level to its
    peak, interpolated linearly between the two samples that bracket the crossing [m].

    The same definition as :func:`workbench.damper.metrics.cushion_onset`, which reports the
    first sample past the crossing and so moves in steps of the sample spacing (about 0.08 mm at
    2000 samples per cycle): too coarse for hole-position tolerances of +-0.05 mm.
    """
    last = res.excitation.last_cycle()
    m = last & (res.excitation.v > 0)
    low = np.nan_to_num(damper_metrics.open_holes_force(res), nan=0.0)
    level = low + 0.05 * (damper_metrics.peak_extension_force(res) - low)
    f = res.force[:, m]
    x = res.excitation.x[m]
    hit = f >= level[:, None]
    j = np.argmax(hit, axis=1)
    rows = np.arange(f.shape[0])
    j0 = np.maximum(j - 1, 0)
    f0, f1 = f[rows, j0], f[rows, j]
    rise = f1 - f0
    frac = np.clip(np.divide(level - f0, rise, out=np.ones_like(rise), where=rise > 0), 0.0, 1.0)
    xi = np.where(j > 0, x[j0] + frac * (x[j] - x[j0]), x[j])
    return np.where(hit.any(axis=1), xi, np.nan)


#: Loop metrics defined here (not in the damper's catalogue): name -> (unit, function)
EXTRA_LOOP_METRICS = {"cushion_onset_interpolated": ("m", cushion_onset_interpolated)}


def _loop_kinds() -> dict[str, OutputKind]:
    out = {}
    for m in damper_metrics.CATALOGUE.values():
        out[m.name] = OutputKind(m.name, m.unit, LOOP, "excitation", " ".join(m.description.split()))
    for name, (unit, fn) in EXTRA_LOOP_METRICS.items():
        doc = " ".join(fn.__doc__.split("\n\n")[0].split())
        out[name] = OutputKind(name, unit, LOOP, "excitation", doc)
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
    """``workbench.pantograph.lowering_metrics`` (or ``raising_metrics``), imported lazily.

    Raises :class:`PantographUnavailable` naming what is missing when the pantograph model has not
    been installed in ``workbench/pantograph/`` yet.
    """
    attr = "lowering_metrics" if source == LOWERING else "raising_metrics"
    columns = ", ".join(c for c, _, _ in (PANTOGRAPH_LOWERING if source == LOWERING else PANTOGRAPH_RAISING).values())
    try:
        module = importlib.import_module("workbench.pantograph")
    except ImportError as exc:  # pragma: no cover - the package folder exists in the checkout
        raise PantographUnavailable(f"pantograph outputs need workbench.pantograph.{attr}(designs, ...), "
                                    f"but workbench.pantograph cannot be imported ({exc})") from None
    fn = getattr(module, attr, None)
    if fn is None:
        raise PantographUnavailable(
            f"pantograph outputs need workbench.pantograph.{attr}(designs, ...) returning per-design "
            f"columns {columns} and 'converged'; "
            f"workbench/pantograph/ does not provide {attr!r} yet (the pantograph model is not in this "
            "checkout). Remove the pantograph outputs or wait for the pantograph model.")
    return fn


def pantograph_available(source: str = LOWERING) -> bool:
    try:
        pantograph_function(source)
    except PantographUnavailable:
        return False
    return True


@dataclasses.dataclass
class Evaluation:
    """Outputs of a batch: ``values`` (designs x columns; NaN where missing) and ``converged``
    (designs x passes: one per excitation used, ``pantograph lowering`` / ``pantograph raising``
    for the pantograph outputs)."""

    values: pd.DataFrame
    converged: pd.DataFrame
    outputs: tuple[OutputSpec, ...]

    def pass_of(self, spec: OutputSpec) -> str:
        return spec.excitation if spec.kind.source == LOOP else spec.kind.source

    def output_converged(self, column: str) -> np.ndarray:
        """Per design: did the simulation behind ``column`` converge?"""
        spec = next(s for s in self.outputs if s.column == column)
        return self.converged[self.pass_of(spec)].to_numpy()

    def missing(self) -> pd.DataFrame:
        """Per output: designs evaluated, values missing because a solve did not converge, values
        missing because the metric is undefined for a converged design (e.g. no sample before the
        first hole)."""
        rows = []
        for s in self.outputs:
            v = self.values[s.column].to_numpy()
            ok = self.output_converged(s.column)
            rows.append({"output": s.column, "designs": len(v), "not_converged": int((~ok).sum()),
                         "undefined": int((ok & ~np.isfinite(v)).sum()), "valid": int(np.isfinite(v).sum())})
        return pd.DataFrame(rows)


def work_units(n: int, outputs: Sequence[OutputSpec]) -> int:
    """Design evaluations :func:`evaluate_outputs` will make (``n`` per excitation and pantograph
    pass): the total of its ``progress`` calls."""
    passes = {s.excitation if s.kind.source == LOOP else s.kind.source for s in outputs}
    return n * len(passes)


def evaluate_outputs(designs: DamperDesigns, outputs: Sequence[OutputSpec], *,
                     excitations: Mapping[str, Excitation] | None = None,
                     envelopes: Mapping[str, damper_metrics.Envelope] | None = None,
                     solver: str = "dynamic", chunk_size: int = 2048,
                     progress: Callable[[int], None] | None = None,
                     on_chunk: Callable[[str, object, int], None] | None = None,
                     pantograph_options: Mapping[str, object] | None = None,
                     bands: Mapping[str, LoopBand] | None = None, executor=None,
                     cache: EvaluationCache | None = None) -> Evaluation:
    """Evaluate named outputs for every design of a batch.

    Parameters
    ----------
    designs : a batch of ``n`` designs (:func:`workbench.damper.make_batch`)
    outputs : the outputs (:class:`OutputSpec`); their columns must be distinct
    excitations : {name: Excitation} the loop outputs refer to
    envelopes : {name: Envelope} the ``envelope_violation`` outputs refer to
    solver : "dynamic" or "quasi_static" (see :func:`workbench.damper.simulate`)
    chunk_size : designs simulated at once (bounds memory; results do not depend on it)
    progress : called with the number of designs finished after each chunk of each pass
    on_chunk : ``on_chunk(excitation_name, SimulationResult, first_design_index)`` after each
        simulated chunk, e.g. to accumulate F-x bands without keeping the histories
    pantograph_options : keyword arguments passed to ``lowering_metrics`` / ``raising_metrics``
        (e.g. ``params`` overrides, ``dt``, ``t_end``)
    bands : {excitation name: LoopBand} to fill with the F-x loops of that pass (computed inside
        each chunk, so it works with any executor and with the cache)
    executor : where the loop chunks run (:func:`workbench.execution.make_executor`; default local)
    cache : an :class:`~workbench.execution.EvaluationCache`: finished chunks are stored and not
        recomputed when the same evaluation runs again (a study resumed after being killed)

    Returns
    -------
    Evaluation: ``values`` (n x columns, SI units, NaN where the simulation did not converge or
    the metric is undefined) and ``converged`` (n x passes).
    """
    outputs = tuple(outputs)
    excitations = dict(excitations or {})
    envelopes = dict(envelopes or {})
    cols = [s.column for s in outputs]
    dup = sorted({c for c in cols if cols.count(c) > 1})
    if dup:
        raise InputError(f"output columns must be distinct, got duplicates {dup}")
    for s in outputs:
        s.check(excitations, envelopes)
    n = len(designs)
    values: dict[str, np.ndarray] = {}
    converged: dict[str, np.ndarray] = {}

    by_excitation: dict[str, list[OutputSpec]] = {}
    pantograph: dict[str, list[OutputSpec]] = {}
    for s in outputs:
        if s.kind.source == LOOP:
            by_excitation.setdefault(s.excitation, []).append(s)
        else:
            pantograph.setdefault(s.kind.source, []).append(s)
    # fail before any simulation if the pantograph model is missing
    pant_fns = {src: pantograph_function(src) for src in pantograph}

    for exc_name, specs in by_excitation.items():
        excitation = excitations[exc_name]
        names = tuple(sorted({s.metric for s in specs if s.metric != "envelope_violation"}))
        used_envelopes = {s.envelope: envelopes[s.envelope] for s in specs if s.metric == "envelope_violation"}
        band = (bands or {}).get(exc_name)
        if on_chunk is not None:
            if executor is not None or cache is not None:
                raise InputError("on_chunk needs the simulated histories in this process: it cannot be "
                                 "combined with an executor or a cache (use bands=)")
            offset = [0]

            def reduce(res, names=names, envs=used_envelopes, exc_name=exc_name, offset=offset):
                out = _loop_outputs(res, names, envs, None)
                on_chunk(exc_name, res, offset[0])
                offset[0] += res.n
                return out

            red = map_chunks(designs, excitation, reduce, solver, chunk_size=chunk_size, progress=progress)
        else:
            chunks = [designs[lo:lo + chunk_size] for lo in range(0, n, chunk_size)]
            weights = None if band is None else band.weights
            payloads = [(c, excitation, names, used_envelopes, solver, weights) for c in chunks]
            keys = [digest("loop-outputs", designs_digest(c), excitation.t, excitation.x, excitation.v, list(names),
                           {k: (e.x, e.lower, e.upper, e.branch) for k, e in used_envelopes.items()}, solver,
                           None if band is None else band.edges) for c in chunks]
            parts = run_chunks(_loop_chunk, payloads, keys, executor=executor, cache=cache,
                               progress=None if progress is None else (lambda i, chunks=chunks: progress(len(chunks[i]))))
            red = {k: np.concatenate([np.asarray(p[k]) for p in parts]) for k in parts[0]} if parts else {}
            if band is not None:
                band.add({b: red.pop(f"__band__{b}") for b in ("extension", "compression")}, 0)
        converged[exc_name] = red["__converged__"].astype(bool)
        for s in specs:
            key = f"__env__{s.envelope}" if s.metric == "envelope_violation" else s.metric
            values[s.column] = np.asarray(red[key], dtype=float)

    for src, specs in pantograph.items():
        fn = pant_fns[src]
        ok_parts, parts = [], {s.column: [] for s in specs}
        for lo in range(0, n, chunk_size):
            part = designs[lo:lo + chunk_size]
            table = fn(part, **dict(pantograph_options or {}))
            get = (lambda k: np.asarray(table[k], dtype=float)) if not isinstance(table, pd.DataFrame) \
                else (lambda k: table[k].to_numpy(dtype=float))
            ok = np.asarray(table["converged"], dtype=bool) if "converged" in table else np.ones(len(part), bool)
            ok_parts.append(ok)
            catalogue = PANTOGRAPH_LOWERING if src == LOWERING else PANTOGRAPH_RAISING
            for s in specs:
                column = catalogue[s.metric][0]
                if column not in table:
                    raise PantographUnavailable(f"workbench.pantograph returned no column {column!r} for output "
                                                f"{s.metric!r}; it returned {sorted(table.keys())}")
                parts[s.column].append(np.where(ok, get(column), np.nan))
            if progress is not None:
                progress(len(part))
        converged[src] = np.concatenate(ok_parts) if ok_parts else np.ones(0, bool)
        for s in specs:
            values[s.column] = np.concatenate(parts[s.column])

    frame = pd.DataFrame({c: values[c] for c in cols}, index=pd.RangeIndex(n, name="design"))
    conv = pd.DataFrame(converged, index=frame.index)
    return Evaluation(frame, conv, outputs)


def _loop_outputs(res, names, envelopes, band_weights) -> dict[str, np.ndarray]:
    """One simulated chunk reduced to its loop outputs (NaN where a design did not converge)."""
    out = {"__converged__": res.converged.copy()}
    out.update(damper_metrics.evaluate(res, [k for k in names if k not in EXTRA_LOOP_METRICS]))
    for name in names:
        if name in EXTRA_LOOP_METRICS:
            val = np.asarray(EXTRA_LOOP_METRICS[name][1](res), dtype=float)
            out[name] = np.where(res.converged, val, np.nan)
    for env_name, env in envelopes.items():
        v = damper_metrics.envelope_violation(res, env)
        out[f"__env__{env_name}"] = np.where(res.converged, v, np.nan)
    if band_weights is not None:
        for branch, binned in _bin_loops(res, band_weights).items():
            out[f"__band__{branch}"] = binned
    return out


def _loop_chunk(payload) -> dict[str, np.ndarray]:
    """Simulate one chunk of designs and reduce it (top level: picklable for processes and Dask)."""
    designs, excitation, names, envelopes, solver, band_weights = payload
    res = simulate(designs, excitation, solver, chunk_size=max(len(designs), 1))
    return _loop_outputs(res, names, envelopes, band_weights)


def _bin_loops(res, weights) -> dict[str, np.ndarray]:
    """Each design's force averaged in displacement bins on each branch: {branch: (n, bins)}."""
    out = {}
    ok = np.asarray(res.converged)
    for branch, (m, w, filled) in weights.items():
        binned = res.force[:, m] @ w
        binned[:, ~filled] = np.nan
        binned[~ok] = np.nan
        out[branch] = binned
    return out


# --- F-x bands ---------------------------------------------------------------------------------
class LoopBand:
    """Quantile band of the F-x loops of many designs at one excitation, in bounded memory.

    Each design's force on each branch (extension ``v > 0``, compression ``v < 0``, last cycle) is
    averaged within ``bins`` equal bins of displacement over ``[-a, a]``; only these ``(designs,
    bins)`` averages are kept (not the ``(designs, samples)`` histories), and quantiles across the
    designs are taken per bin at the end. ``rows`` selects which designs of the batch contribute
    (e.g. the independent sample rows of a Sobol design).
    """

    def __init__(self, excitation: Excitation, bins: int = 60, rows: np.ndarray | None = None):
        if bins < 2:
            raise InputError(f"a loop band needs at least 2 bins, got {bins!r}")
        self.excitation = excitation
        self.bins = int(bins)
        self.rows = None if rows is None else np.asarray(rows, dtype=bool)
        reach = float(np.max(np.abs(excitation.x)))
        self.edges = np.linspace(-reach, reach, self.bins + 1)
        last = excitation.last_cycle()
        self._weights = {}
        for branch, sel in (("extension", excitation.v > 0), ("compression", excitation.v < 0)):
            m = last & sel
            idx = np.clip(np.searchsorted(self.edges, excitation.x[m], side="right") - 1, 0, self.bins - 1)
            w = np.zeros((int(m.sum()), self.bins))
            w[np.arange(idx.size), idx] = 1.0
            counts = w.sum(axis=0)
            w = np.divide(w, counts, out=np.zeros_like(w), where=counts > 0)
            self._weights[branch] = (m, w, counts > 0)
        self._parts: dict[str, list[np.ndarray]] = {"extension": [], "compression": []}

    @property
    def centres(self) -> np.ndarray:
        return 0.5 * (self.edges[1:] + self.edges[:-1])

    @property
    def weights(self):
        """The binning (masks and weights per branch): what a chunk needs to bin its own loops."""
        return self._weights

    def update(self, res, first: int = 0) -> None:
        """Add the designs of one simulated chunk; ``first`` is its first design's batch index."""
        self.add(_bin_loops(res, self._weights), first)

    def add(self, binned: Mapping[str, np.ndarray], first: int = 0) -> None:
        """Add binned loops ``{branch: (k, bins)}`` of designs ``first .. first + k``."""
        k = next(iter(binned.values())).shape[0]
        take = slice(None) if self.rows is None else self.rows[first:first + k]
        if self.rows is not None and not take.any():
            return
        for branch in self._parts:
            self._parts[branch].append(np.asarray(binned[branch])[take])

    def binned(self, branch: str) -> np.ndarray:
        parts = self._parts[branch]
        return np.vstack(parts) if parts else np.empty((0, self.bins))

    @property
    def designs(self) -> int:
        return self.binned("extension").shape[0]

    @property
    def failed(self) -> int:
        return int(np.isnan(self.binned("extension")).all(axis=1).sum())

    def quantiles(self, qs: Sequence[float]) -> pd.DataFrame:
        """Long table: branch, x [m], and one column ``q<percent>`` [N] per quantile."""
        import warnings

        frames = []
        for branch in ("extension", "compression"):
            b = self.binned(branch)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN bins (none in a sinusoid)
                q = np.nanquantile(b, list(qs), axis=0) if len(b) else np.full((len(qs), self.bins), np.nan)
            cols = {"branch": branch, "x_m": self.centres}
            cols.update({f"q{100 * p:g}": q[k] for k, p in enumerate(qs)})
            frames.append(pd.DataFrame(cols))
        return pd.concat(frames, ignore_index=True)


__all__ = [
    "Evaluation", "LoopBand", "OutputKind", "OutputSpec", "PantographUnavailable", "catalogue_table",
    "evaluate_outputs", "output_catalogue", "pantograph_available", "pantograph_function", "work_units",
]

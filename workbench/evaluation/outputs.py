"""Named outputs of a batch of damper designs: what sensitivity, uncertainty and optimisation
studies all evaluate through.

For ``n`` designs, the value of a few named outputs (the peak extension force at 0.1 m/s, the
lowering time of the pantograph, ...), without keeping time histories: designs are simulated
chunk by chunk and each chunk is reduced to its outputs (through an executor and a resumable
cache, :mod:`workbench.execution`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping, Sequence

import numpy as np
import pandas as pd

from workbench.damper import map_chunks, simulate
from workbench.damper import metrics as damper_metrics
from workbench.damper.design import DamperDesigns
from workbench.errors import InputError
from workbench.evaluation.bands import LoopBand, bin_loops
from workbench.evaluation.catalogue import LOOP, OutputSpec, pantograph_column, pantograph_function
from workbench.excitation import Excitation
from workbench.execution import EvaluationCache, designs_digest, digest, run_chunks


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

            red = map_chunks(designs, excitation, reduce, solver, chunk_size=chunk_size, progress=progress,
                             **_metrics_only(names))
        else:
            chunks = [designs[lo:lo + chunk_size] for lo in range(0, n, chunk_size)]
            weights = None if band is None else band.weights
            payloads = [(c, excitation, names, used_envelopes, solver, weights) for c in chunks]
            keys = [digest("loop-outputs", designs_digest(c), excitation.t, excitation.x, excitation.v, list(names),
                           {k: (e.x, e.lower, e.upper, e.branch) for k, e in used_envelopes.items()}, solver,
                           None if band is None else band.edges) for c in chunks]
            step = None if progress is None else (lambda i, chunks=chunks: progress(len(chunks[i])))
            parts = run_chunks(_loop_chunk, payloads, keys, executor=executor, cache=cache, progress=step)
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
            for s in specs:
                column = pantograph_column(s.metric, src)
                if column not in table:
                    raise InputError(f"workbench.pantograph returned no column {column!r} for output "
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
    out.update(damper_metrics.evaluate(res, list(names)))
    for env_name, env in envelopes.items():
        v = damper_metrics.envelope_violation(res, env)
        out[f"__env__{env_name}"] = np.where(res.converged, v, np.nan)
    if band_weights is not None:
        for branch, binned in bin_loops(res, band_weights).items():
            out[f"__band__{branch}"] = binned
    return out


def _metrics_only(names) -> dict[str, bool]:
    """The lean simulation the outputs need: every metric, envelope and band reads the
    last cycle only, and only the per-chamber metrics need both chambers' histories."""
    chambers = {m.name for m in damper_metrics.CHAMBER_METRICS}
    return {"keep_chambers": any(n in chambers for n in names), "last_cycle_only": True}


def _loop_chunk(payload) -> dict[str, np.ndarray]:
    """Simulate one chunk of designs and reduce it (top level: picklable for processes and Dask)."""
    designs, excitation, names, envelopes, solver, band_weights = payload
    res = simulate(designs, excitation, solver, chunk_size=max(len(designs), 1), **_metrics_only(names))
    return _loop_outputs(res, names, envelopes, band_weights)

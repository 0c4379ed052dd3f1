"""Batched optuna search: ask a batch of trials, evaluate them in one vectorised pass, tell them.

Storage
-------
The study lives in a persistent optuna storage -- by default a journal file
(``optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(path))``), or any
storage URL optuna accepts -- so that a stopped search resumes, several workers can join it, and
optuna-dashboard can open it (``optuna-dashboard <path>``).

The samplers run on an in-memory mirror of that study. Each batch: pull the trials other workers
have added to the persistent study into the mirror, ``ask()`` the batch on the mirror, evaluate
it, ``tell()`` the mirror, then write the batch's finished trials to the persistent study (``Study.add_trial``, one
record per trial; on a journal file the batch's records go out in one write). The reason is
speed: the journal file backend appends and ``fsync``\\ s one log record per suggested parameter
(about 25 per trial here, 2 ms each: ~55 s per 2,000 trials on this machine). A run that is
stopped loses at most the batch in flight; no trial is left RUNNING in the persistent study.

Resume and concurrency: each batch reseeds the sampler from the study seed and the number of
trials in the storage (:func:`batch_seed`), so a resumed search draws what an uninterrupted one
would have drawn at that point, not its first batches again; the trial budget is shared by every
process on the storage (:class:`~workbench.optimization.storage.TrialClaims`). The journal file
repairs a torn last record (:class:`~workbench.optimization.storage.CheckedJournalBackend`).

Constraints use optuna 5's ``Trial.set_constraint(key, value)`` (feasible when ``<= 0``), which
TPE, NSGA-II and GP read from the trial (the ``constraints_func`` sampler argument is deprecated
in optuna 5.0).
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import math
import os
import sys
import time
import uuid
import warnings
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

import numpy as np

from workbench.errors import InputError
from workbench.files import check_writable_folder, locked_file

SAMPLERS = ("auto", "tpe", "nsga2", "gp", "random")
UID_ATTR = "uid"
ORIGIN_ATTR = "origin"


def sampler_kind(kind: str, n_objectives: int) -> str:
    """The sampler ``auto`` stands for: TPE for one objective, NSGA-II for several."""
    if kind not in SAMPLERS:
        raise InputError(f"sampler must be one of {SAMPLERS}, got {kind!r}")
    if kind == "auto":
        return "tpe" if n_objectives == 1 else "nsga2"
    return kind


def create_sampler(kind: str, *, seed: int, n_objectives: int, population_size: int = 50,
                   n_startup_trials: int | None = None, crossover: str = "uniform"):
    """A seeded optuna sampler: ``tpe`` (multivariate TPE), ``nsga2`` (NSGA-II with the
    ``crossover`` "uniform" or "sbx"), ``gp`` (Gaussian process; needs PyTorch) or ``random``;
    ``auto`` as :func:`sampler_kind`."""
    import optuna

    kind = sampler_kind(kind, n_objectives)
    if kind == "tpe":
        return optuna.samplers.TPESampler(seed=seed, multivariate=True, constant_liar=True,
                                          n_startup_trials=n_startup_trials or 20)
    if kind == "nsga2":
        from optuna.samplers.nsgaii import SBXCrossover, UniformCrossover

        with warnings.catch_warnings():  # optuna marks SBX experimental (since 3.0): its interface, not its maths
            warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
            operator = SBXCrossover() if crossover == "sbx" else UniformCrossover()
        return optuna.samplers.NSGAIISampler(seed=seed, population_size=population_size, crossover=operator)
    if kind == "gp":
        try:
            import torch  # noqa: F401
        except ImportError:
            raise InputError("sampler 'gp' (optuna.samplers.GPSampler) needs PyTorch, which is not installed; "
                             "use 'tpe' or 'nsga2', or install torch") from None
        return optuna.samplers.GPSampler(seed=seed, n_startup_trials=n_startup_trials or 10)
    return optuna.samplers.RandomSampler(seed=seed)


def open_storage(storage: str | Path):
    """An optuna storage from a journal-file path (any path without ``://``; a
    :class:`~workbench.optimization.storage.CheckedJournalBackend`) or a storage URL
    (``sqlite:///...``, ``postgresql://...``). The folder of a local file is checked first: one
    line naming it if it cannot be written."""
    import optuna
    from optuna.storages import JournalStorage

    from workbench.optimization.storage import CheckedJournalBackend, local_file

    text = str(storage)
    path = local_file(text)
    if path is not None:
        check_writable_folder(path.parent if str(path.parent) else Path("."), "search storage folder")
        if path.exists() and not os.access(path, os.R_OK | os.W_OK):
            raise InputError(f"search storage {path}: not readable and writable; fix its permissions")
    if "://" in text:
        if path is None:
            return optuna.storages.get_storage(text)
        # processes opening a new sqlite file at once would each create its tables: one at a time
        claims = path.with_name(f"{path.name}.claims")
        with locked_file(claims):
            try:
                return optuna.storages.get_storage(text)
            finally:
                with contextlib.suppress(OSError):
                    if claims.stat().st_size == 0:  # no process's claims in it: not left behind
                        claims.unlink()
    backend = CheckedJournalBackend(path)
    journal = JournalStorage(backend)
    journal.batch_backend = backend  # for BatchSearch: one write per batch
    # optuna 5.1 reads this after each create_new_trial, but sets it only once a record of this
    # process has been read back (not yet, while a batch is buffered); add_trial ignores the value
    replay = getattr(journal, "_replay_result", None)
    if replay is not None and not hasattr(replay, "_last_created_trial_id_by_this_process"):
        replay._last_created_trial_id_by_this_process = -1
    return journal


def reseed_sampler(sampler, seed: int) -> None:
    """Seed every random state of an optuna sampler (and of the samplers it holds) from
    ``seed``: optuna's own ``reseed_rng`` draws a fresh, unrepeatable seed."""
    from optuna.samplers import BaseSampler

    stack, seen, k = [sampler], set(), 0
    while stack:
        obj = stack.pop()
        if id(obj) in seen:
            continue
        seen.add(id(obj))
        for value in vars(obj).values():
            if isinstance(value, BaseSampler):
                stack.append(value)
            elif isinstance(getattr(value, "rng", None), np.random.RandomState):  # optuna's LazyRandomState
                value.rng.seed((seed + k) % 2**32)
                k += 1


def batch_seed(seed: int, position: int) -> int:
    """The sampler seed of a batch whose first trial is the study's ``position``-th (finished
    trials in the storage plus those other processes are running): a resumed search draws what
    an uninterrupted one would have drawn there, not its first batch again, and two processes
    never draw with the same seed."""
    return int.from_bytes(hashlib.sha256(f"{seed}:{position}".encode()).digest()[:4], "little")


@dataclasses.dataclass
class SearchStats:
    """Where the time of a search went [s]: the sampler (ask, suggest, tell), the vectorised
    evaluation, and the persistent storage (syncing and writing trials)."""

    trials: int = 0
    batches: int = 0
    sampler_s: float = 0.0
    evaluation_s: float = 0.0
    storage_s: float = 0.0
    wall_s: float = 0.0

    @property
    def other_s(self) -> float:
        return max(0.0, self.wall_s - self.sampler_s - self.evaluation_s - self.storage_s)

    def shares(self) -> dict[str, float]:
        w = self.wall_s or 1.0
        return {"sampler": self.sampler_s / w, "evaluation": self.evaluation_s / w,
                "storage": self.storage_s / w, "other": self.other_s / w}

    def as_dict(self) -> dict:
        return {**dataclasses.asdict(self), **{f"{k}_share": v for k, v in self.shares().items()}}


@dataclasses.dataclass
class Outcome:
    """What an evaluation gives for a batch of ``n`` points (see
    :class:`workbench.optimization.objectives.BatchOutcome`)."""

    objectives: np.ndarray          # (n, n_obj), NaN: failed
    constraints: np.ndarray         # (n, n_con), feasible <= 0
    constraint_names: Sequence[str]
    user_attrs: list[dict]          # per point


def _clean(value):
    if isinstance(value, (np.floating, float)):
        v = float(value)
        return v if math.isfinite(v) else None
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.bool_,)):
        return bool(value)
    return value


class BatchSearch:
    """An optuna study searched in batches (see the module docstring).

    Parameters
    ----------
    storage : a storage (``open_storage``) or path/URL
    study_name : the study's name inside the storage
    directions : "minimize"/"maximize" per objective
    metric_names : objective names (shown by optuna-dashboard)
    sampler : an optuna sampler (runs on the in-memory mirror)
    suggest : ``suggest(trial) -> point`` (e.g. :meth:`DesignSpace.suggest`)
    evaluate : ``evaluate(points) -> Outcome``
    seed : the sampler's seed; each batch reseeds it from ``seed`` and its position in the
        study (:func:`batch_seed`), so that a resumed search continues where it stopped
        instead of repeating its first batches. ``None``: the sampler runs on its own state.
    """

    def __init__(self, *, storage, study_name: str, directions: Sequence[str], metric_names: Sequence[str],
                 sampler, suggest: Callable, evaluate: Callable[[list[dict]], Outcome],
                 study_attrs: Mapping[str, object] | None = None, seed: int | None = None,
                 accept_other_model: bool = False):
        import optuna

        from workbench.optimization.storage import TrialClaims, local_file

        optuna.logging.set_verbosity(optuna.logging.WARNING)
        base, self._batch = None, contextlib.nullcontext
        if isinstance(storage, (str, Path)):
            base = local_file(str(storage))
            storage = open_storage(storage)
            if getattr(storage, "batch_backend", None) is not None:
                self._batch = storage.batch_backend.batch
        self.storage = storage
        self.claims = TrialClaims(base, study_name)
        self.seed = seed
        self.sampler = sampler
        self.directions = list(directions)
        self.metric_names = list(metric_names)
        with self.claims.exclusive():  # processes starting at once create the study once (sqlite races)
            self.persistent = optuna.create_study(storage=storage, study_name=study_name,
                                                  directions=self.directions, load_if_exists=True)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
                if list(self.persistent.metric_names or []) != self.metric_names:
                    self.persistent.set_metric_names(self.metric_names)
            for k, v in (study_attrs or {}).items():
                if self.persistent.user_attrs.get(k) != v:
                    self.persistent.set_user_attr(k, v)
            self.other_models = self._check_model(study_name, accept_other_model)
        self.mirror = optuna.create_study(sampler=sampler, directions=self.directions)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
            self.mirror.set_metric_names(self.metric_names)
        self._known: set[str] = set()
        self._suggest = suggest
        self._evaluate = evaluate
        self.stats = SearchStats()
        #: best value of each objective among the feasible trials this worker told (NaN: none yet)
        self.best_feasible = [math.nan] * len(self.directions)
        self.sync()

    def _check_model(self, study_name: str, accept: bool) -> list[str]:
        """Refuse to resume a journal whose trials another model made (:mod:`workbench.fingerprint`)
        unless ``accept``; returns the other models' fingerprints it holds (recorded in the journal)."""
        from workbench.errors import InputError
        from workbench.fingerprint import model_fingerprint

        mine = model_fingerprint()
        attrs = self.persistent.user_attrs
        seen = list(attrs.get("model_fingerprints", []))
        others = [f for f in seen if f != mine]
        n = len(self.persistent.get_trials(deepcopy=False))
        if others and n and not accept:
            raise InputError(
                f"search {study_name!r}: its journal holds {n} trials made by another model (fingerprint "
                f"{others[-1][:16]}, this one {mine[:16]}: the physics sources or the numerical libraries "
                "changed); resuming would mix two models in one Pareto set. Move or delete the journal to start "
                "the search again, or run with --accept-other-model to continue it knowingly (the report says so)")
        if others and n:
            warnings.warn(f"search {study_name!r}: continued with --accept-other-model: its journal holds trials of "
                          f"{len(others)} other model version(s) (fingerprint {others[-1][:16]}); the Pareto set "
                          "and the proposals mix them", stacklevel=3)
        if mine not in seen:
            self.persistent.set_user_attr("model_fingerprints", seen + [mine])
        return others

    # ------------------------------------------------------------------------------------------
    def sync(self) -> int:
        """Copy finished trials of the persistent study that the mirror lacks; returns how many."""
        import optuna
        from optuna.trial import TrialState

        t0 = time.perf_counter()
        added = []
        for tr in self.persistent.get_trials(deepcopy=False, states=(TrialState.COMPLETE, TrialState.FAIL)):
            uid = tr.user_attrs.get(UID_ATTR) or f"external-{tr.number}"
            if uid in self._known:
                continue
            self._known.add(uid)
            added.append(optuna.trial.create_trial(
                state=tr.state, values=tr.values if tr.state == TrialState.COMPLETE else None,
                params=tr.params, distributions=tr.distributions, user_attrs={**tr.user_attrs, UID_ATTR: uid},
                system_attrs=tr.system_attrs))
        if added:
            self.mirror.add_trials(added)
        self.stats.storage_s += time.perf_counter() - t0
        return len(added)

    def completed(self) -> int:
        """Finished (complete or failed) trials in the persistent study."""
        from optuna.trial import TrialState

        return len(self.persistent.get_trials(deepcopy=False, states=(TrialState.COMPLETE, TrialState.FAIL)))

    def has_origin(self, origin: str) -> bool:
        return any(t.user_attrs.get(ORIGIN_ATTR) == origin for t in self.persistent.get_trials(deepcopy=False))

    def enqueue(self, params: Mapping[str, float], origin: str, user_attrs: Mapping[str, object] | None = None) -> None:
        """Enqueue a point (e.g. the convex seed) as the next trial of this worker."""
        self.mirror.enqueue_trial(dict(params), user_attrs={ORIGIN_ATTR: origin, **dict(user_attrs or {})})

    def add_points(self, points: Sequence[Mapping[str, float]], origin: str,
                   attrs: Sequence[Mapping[str, object]] | None = None) -> None:
        """Evaluate given points as trials of the study, in one batch (e.g. the drawings a local
        stage found), each with the user attribute ``origin`` (and its ``attrs``); outside the
        trial budget."""
        if not points:
            return
        for k, p in enumerate(points):
            self.enqueue(p, origin, None if attrs is None else attrs[k])
        self.run(len(points), len(points))

    # ------------------------------------------------------------------------------------------
    def run(self, n_trials: int, batch_size: int, *, until_total: int | None = None,
            progress: Callable[[int, int], None] | None = None) -> SearchStats:
        """Run ``n_trials`` trials in batches of ``batch_size`` (fewer if the storage reaches
        ``until_total`` finished trials first, counting every process's trials: each batch claims
        its slots first, :class:`~workbench.optimization.storage.TrialClaims`);
        ``progress(done, n_trials)`` is called after each batch."""
        if batch_size < 1:
            raise InputError(f"batch_size must be >= 1, got {batch_size!r}")
        start = time.perf_counter()
        done, waiting = 0, False
        while done < n_trials:
            self.sync()
            size, others, position = self.claims.claim(min(batch_size, n_trials - done), until_total, self.completed)
            if size == 0:
                if until_total is None or self.completed() >= until_total or not others:
                    break
                if not waiting:  # the budget's last slots are held by other live processes
                    print(f"optimize: waiting for {others} trials other processes are running", file=sys.stderr,
                          flush=True)
                    waiting = True
                time.sleep(0.5)
                continue
            try:
                self._batch_run(size, position)
            finally:
                self.claims.release()
            done += size
            if progress is not None:
                progress(done, n_trials)
        self.stats.wall_s += time.perf_counter() - start
        return self.stats

    def _batch_run(self, size: int, position: int) -> None:
        from optuna.trial import TrialState

        t0 = time.perf_counter()
        if self.seed is not None:
            reseed_sampler(self.sampler, batch_seed(self.seed, position))
        trials, points = [], []
        for _ in range(size):
            tr = self.mirror.ask()
            points.append(self._suggest(tr))
            trials.append(tr)
        t1 = time.perf_counter()
        outcome = self._evaluate(points)
        t2 = time.perf_counter()
        finished = []
        for i, tr in enumerate(trials):
            uid = uuid.uuid4().hex
            self._known.add(uid)
            tr.set_user_attr(UID_ATTR, uid)
            for k, v in outcome.user_attrs[i].items():
                tr.set_user_attr(k, _clean(v))
            vals = outcome.objectives[i]
            if np.all(np.isfinite(vals)):
                for name, c in zip(outcome.constraint_names, outcome.constraints[i]):
                    tr.set_constraint(name, float(c))
                frozen = self.mirror.tell(tr, [float(v) for v in vals])
                if np.all(outcome.constraints[i] <= 0.0):
                    self._update_best(vals)
            else:
                frozen = self.mirror.tell(tr, state=TrialState.FAIL)
            finished.append(frozen)
        t3 = time.perf_counter()
        self._push(finished)
        t4 = time.perf_counter()
        self.stats.sampler_s += (t1 - t0) + (t3 - t2)
        self.stats.evaluation_s += t2 - t1
        self.stats.storage_s += t4 - t3
        self.stats.batches += 1
        self.stats.trials += size

    def _update_best(self, values) -> None:
        for j, (v, d) in enumerate(zip(values, self.directions)):
            b = self.best_feasible[j]
            if math.isnan(b) or (v < b if d == "minimize" else v > b):
                self.best_feasible[j] = float(v)

    def _push(self, frozen_trials) -> None:
        """Write a batch's trials; on a journal file in one write, so a killed run keeps the
        batch whole or not at all."""
        import optuna

        with self._batch():
            for ft in frozen_trials:
                self.persistent.add_trial(optuna.trial.create_trial(
                    state=ft.state, values=ft.values, params=ft.params, distributions=ft.distributions,
                    user_attrs=ft.user_attrs, system_attrs=ft.system_attrs))
        from workbench.processes import fault_point

        fault_point("after-trial", len(frozen_trials))  # WORKBENCH_FAULT=kill-after-trial:10 (tests)

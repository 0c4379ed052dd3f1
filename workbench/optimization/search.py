"""Batched optuna search: ask a batch of trials, evaluate them in one vectorised pass, tell them.

Storage
-------
The study lives in a persistent optuna storage -- by default a journal file
(``optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(path))``), or any
storage URL optuna accepts -- so that a stopped search resumes, several workers can join it, and
optuna-dashboard can open it (``optuna-dashboard <path>``).

The samplers run on an in-memory mirror of that study. Each batch: pull the trials other workers
have added to the persistent study into the mirror, ``ask()`` the batch on the mirror, evaluate
it, ``tell()`` the mirror, then write each finished trial to the persistent study in one
operation (``Study.add_trial``). The reason is speed: the journal file backend appends and
``fsync``\\ s one log record per suggested parameter (about 25 per trial here, 2 ms each: ~55 s per
2,000 trials on this machine), while a finished trial is one record. A run that is stopped loses
at most the batch in flight; no trial is left RUNNING in the persistent study.

Constraints use optuna 5's ``Trial.set_constraint(key, value)`` (feasible when ``<= 0``), which
TPE, NSGA-II and GP read from the trial (the ``constraints_func`` sampler argument is deprecated
in optuna 5.0).
"""

from __future__ import annotations

import dataclasses
import math
import time
import uuid
import warnings
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

import numpy as np

from workbench.errors import InputError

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
                   n_startup_trials: int | None = None):
    """A seeded optuna sampler: ``tpe`` (multivariate TPE), ``nsga2`` (NSGA-II), ``gp``
    (Gaussian process; needs PyTorch) or ``random``; ``auto`` as :func:`sampler_kind`."""
    import optuna

    kind = sampler_kind(kind, n_objectives)
    if kind == "tpe":
        return optuna.samplers.TPESampler(seed=seed, multivariate=True, constant_liar=True,
                                          n_startup_trials=n_startup_trials or 20)
    if kind == "nsga2":
        return optuna.samplers.NSGAIISampler(seed=seed, population_size=population_size)
    if kind == "gp":
        try:
            import torch  # noqa: F401
        except ImportError:
            raise InputError("sampler 'gp' (optuna.samplers.GPSampler) needs PyTorch, which is not installed; "
                             "use 'tpe' or 'nsga2', or install torch") from None
        return optuna.samplers.GPSampler(seed=seed, n_startup_trials=n_startup_trials or 10)
    return optuna.samplers.RandomSampler(seed=seed)


def open_storage(storage: str | Path):
    """An optuna storage from a journal-file path (any path without ``://``) or a storage URL
    (``sqlite:///...``, ``postgresql://...``, ``journal+file:///...`` is not needed: give the path)."""
    import optuna
    from optuna.storages import JournalStorage
    from optuna.storages.journal import JournalFileBackend

    text = str(storage)
    if "://" in text:
        return optuna.storages.get_storage(text)
    path = Path(text)
    path.parent.mkdir(parents=True, exist_ok=True)
    return JournalStorage(JournalFileBackend(str(path)))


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
    """

    def __init__(self, *, storage, study_name: str, directions: Sequence[str], metric_names: Sequence[str],
                 sampler, suggest: Callable, evaluate: Callable[[list[dict]], Outcome],
                 study_attrs: Mapping[str, object] | None = None):
        import optuna

        optuna.logging.set_verbosity(optuna.logging.WARNING)
        if isinstance(storage, (str, Path)):
            storage = open_storage(storage)
        self.storage = storage
        self.directions = list(directions)
        self.metric_names = list(metric_names)
        self.persistent = optuna.create_study(storage=storage, study_name=study_name, directions=self.directions,
                                              load_if_exists=True)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
            if list(self.persistent.metric_names or []) != self.metric_names:
                self.persistent.set_metric_names(self.metric_names)
        for k, v in (study_attrs or {}).items():
            if self.persistent.user_attrs.get(k) != v:
                self.persistent.set_user_attr(k, v)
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

    # ------------------------------------------------------------------------------------------
    def run(self, n_trials: int, batch_size: int, *, until_total: int | None = None,
            progress: Callable[[int, int], None] | None = None) -> SearchStats:
        """Run ``n_trials`` trials in batches of ``batch_size`` (fewer if the persistent study
        reaches ``until_total`` finished trials first, counting other workers' trials);
        ``progress(done, n_trials)`` is called after each batch."""
        from optuna.trial import TrialState

        if batch_size < 1:
            raise InputError(f"batch_size must be >= 1, got {batch_size!r}")
        start = time.perf_counter()
        done = 0
        while done < n_trials:
            self.sync()
            size = min(batch_size, n_trials - done)
            if until_total is not None:
                left = until_total - len(self._known)
                if left <= 0:
                    break
                size = min(size, left)
            t0 = time.perf_counter()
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
            done += size
            if progress is not None:
                progress(done, n_trials)
        self.stats.wall_s += time.perf_counter() - start
        return self.stats

    def _update_best(self, values) -> None:
        for j, (v, d) in enumerate(zip(values, self.directions)):
            b = self.best_feasible[j]
            if math.isnan(b) or (v < b if d == "minimize" else v > b):
                self.best_feasible[j] = float(v)

    def _push(self, frozen_trials) -> None:
        import optuna

        for ft in frozen_trials:
            self.persistent.add_trial(optuna.trial.create_trial(
                state=ft.state, values=ft.values, params=ft.params, distributions=ft.distributions,
                user_attrs=ft.user_attrs, system_attrs=ft.system_attrs))

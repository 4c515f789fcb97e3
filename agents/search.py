"""Black-box search of the walker's gait parameters with Optuna (CMA-ES, TPE, random).

Each trial runs the walker with one fixed parameter set (the ``gait`` action held for the whole
episode; with ``walker_fields``, walker settings too: `agents.search_space`) on the task's
episodes, seeds ``TRAINING_SEED_BASE + (0 .. episodes - 1)`` (apart from the evaluation seeds),
and scores it by its config's ``objective`` (`agents.trials`): the mean episode return, or the
mean forward speed with a fallen episode counting 0 cm/min (``followed_speed``: less what an
episode walked beyond the speed its body path planned). The study lives in an RDB
storage (an SQLite file in the run directory by default, or ``--storage URL`` shared by many
processes or machines), so a rerun continues it: completed trials are kept and never re-run; the
samplers are reseeded with the number of trials already stored so that they do not propose the
same points again.
"""

from __future__ import annotations

import contextlib
import datetime
import json
import os
import socket
import time
import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import optuna

import quadgait_env  # noqa: F401  (registers the ids)
from agents.config import TRAINING_SEED_BASE, SearchConfig
from agents.runs import RunDir
from agents.search_space import (
    config_bounds,
    robot_of,
    start_point,
    suggest_walker,
    walker_env_kwargs,
    walker_values,
    with_gait_overrides,
)
from agents.trials import EpisodePool, TrialResult, evaluate_params
from quadgait_env.errors import ConfigError
from quadgait_env.gait.params import from_normalized
from quadgait_env.presets import load_gait_presets

__all__ = [
    "GRACE_PERIOD_S",
    "HEARTBEAT_S",
    "TrialResult",
    "evaluate_params",
    "opened_storage",
    "prepare_study",
    "run_search",
    "study_name",
]


def study_name(config: SearchConfig) -> str:
    """The study's name in its storage (another robot than the ERS-210 is part of it)."""
    robot = robot_of(config)
    suffix = "" if robot == "ers210" else f"-{robot}"
    return f"{config.env_id}-{config.method}{suffix}"


#: A running trial sends a heartbeat this often (s); one silent for `GRACE_PERIOD_S` belongs to a
#: worker that died (``kill -9``, a lost machine): it is failed and its point tried again.
HEARTBEAT_S = 2
GRACE_PERIOD_S = 10
#: How many times a worker goes on after finding that another worker finished its trial first.
MAX_TOLD_ELSEWHERE = 10


def _storage(url: str, attempts: int = 8) -> optuna.storages.RDBStorage:
    """The RDB storage at ``url``, with heartbeats. Workers started together may race to create a
    new database's schema; the loser sees an integrity or locking error and connects again."""
    from sqlalchemy.exc import ArgumentError, IntegrityError, OperationalError

    engine: dict[str, Any] = {}
    if url.startswith("sqlite"):
        engine = {"connect_args": {"timeout": 120}}
    for attempt in range(attempts):
        try:
            with warnings.catch_warnings():  # heartbeats are "experimental" since Optuna 2.9
                warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
                return optuna.storages.RDBStorage(
                    url,
                    engine_kwargs=engine,
                    heartbeat_interval=HEARTBEAT_S,
                    grace_period=GRACE_PERIOD_S,
                    heartbeat_stale_trial_callback=optuna.storages.RetryHeartbeatStaleTrialCallback(
                        max_retry=3
                    ),
                )
        except ArgumentError:
            raise ConfigError(
                f"storage {url!r} is not a database URL; e.g. sqlite:///study.db or "
                "postgresql+psycopg://user:password@host:5432/database"
            ) from None
        except (IntegrityError, OperationalError) as exc:
            if attempt == attempts - 1:
                # (The URL as given, which may hold a password, stays with the user's shell.)
                reason = str(getattr(exc, "orig", exc)).strip().splitlines()[0]
                raise ConnectionError(
                    f"cannot open the study storage after {attempts} attempts: {reason}"
                ) from None
            time.sleep(0.2 * (attempt + 1))
    raise AssertionError("unreachable")


def _scoring(config: SearchConfig) -> dict[str, Any]:
    """What a trial's value depends on besides its point (kept with the study; the walker
    fields only where there are some, so that the studies made before them still continue)."""
    scoring = {
        "objective": config.objective,
        "preset": config.preset,
        "fields": list(config.fields),
        "episodes": config.episodes,
        "episode_steps": config.episode_steps,
        "env_kwargs": config.env_kwargs,
    }
    if config.walker_fields:
        scoring["walker_fields"] = list(config.walker_fields)
    if config.bounds:
        scoring["bounds"] = {k: list(v) for k, v in config.bounds.items()}
    return scoring


def _check_scoring(study: optuna.Study, config: SearchConfig) -> None:
    """Records how the study's trials are scored; refuses to continue it scored differently
    (the trials' values could not be compared)."""
    scoring = json.loads(json.dumps(_scoring(config)))
    stored = study.user_attrs.get("scoring")
    if stored is None and study.trials:
        # A worker that started at the same moment may have recorded it meanwhile.
        stored = study.user_attrs.get("scoring")
    if stored is None:
        if study.trials:
            raise ConfigError(
                f"study {study.study_name!r} has {len(study.trials)} trials but no record of how "
                "they were scored (an older quadgait made it); start a new study (another --out "
                "or --storage)"
            )
        study.set_user_attr("scoring", scoring)
        return
    changed = sorted(k for k in scoring.keys() | stored.keys() if scoring.get(k) != stored.get(k))
    if changed:
        diff = ", ".join(f"{k}: {stored.get(k)!r} -> {scoring.get(k)!r}" for k in changed)
        raise ConfigError(
            f"study {study.study_name!r} was scored differently ({diff}); continue it with its "
            "own settings or start a new one (another --out or --storage)"
        )


def _sampler(config: SearchConfig, x0: dict[str, float], seed: int) -> optuna.samplers.BaseSampler:
    if config.method == "cmaes":
        # x0 / sigma0 start CMA-ES at the hand-tuned preset; Optuna 5 deprecates them (to move
        # them to OptunaHub) but keeps them working until v6.
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", FutureWarning)
            return optuna.samplers.CmaEsSampler(
                x0=x0, sigma0=config.sigma0, seed=seed, popsize=config.population
            )
    if config.method == "tpe":
        return optuna.samplers.TPESampler(seed=seed)
    return optuna.samplers.RandomSampler(seed=seed)


@contextlib.contextmanager
def opened_storage(url: str) -> Iterator[optuna.storages.BaseStorage]:
    """The storage at ``url`` (as the workers open it), its pooled database connections closed
    on exit: a process that outlives a server (a throwaway one) leaves none to be collected."""
    store = _storage(url)
    try:
        yield store
    finally:
        engine = getattr(store, "engine", None)
        if engine is not None:
            engine.dispose()


def prepare_study(config: SearchConfig, storage: str | optuna.storages.BaseStorage) -> optuna.Study:
    """Creates (or opens) the study in ``storage`` (a URL or a storage): records how its trials
    are scored, refuses one scored differently, and enqueues the hand-tuned preset as the first
    point of a new study. A cluster prepares its study once, before its workers start, so the
    preset is queued once."""
    store = _storage(storage) if isinstance(storage, str) else storage
    study = optuna.create_study(
        study_name=study_name(config), storage=store, direction="maximize", load_if_exists=True
    )
    _check_scoring(study, config)
    if not study.trials:
        # The hand-tuned preset first: the search can only improve on it.
        study.enqueue_trial(start_point(config, choices=True))
    return study


_COUNTED = (optuna.trial.TrialState.COMPLETE, optuna.trial.TrialState.RUNNING)
#: The user attribute a worker's objective sets first, right after it records the trial's first
#: heartbeat: a running trial without it whose worker died never had a heartbeat either.
_STARTED = "started_by"


def _fail_stale_trials(study: optuna.Study) -> None:
    """Fails the trials of dead workers: those whose heartbeat stopped (Optuna's check), and
    those of a worker killed before its trial's first heartbeat (never marked as started by
    the objective, and older than the grace period)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        optuna.storages.fail_stale_trials(study)
    cutoff = datetime.datetime.now() - datetime.timedelta(seconds=GRACE_PERIOD_S)
    for t in study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.RUNNING,)):
        started = t.datetime_start
        if _STARTED not in t.user_attrs and started is not None and started < cutoff:
            with contextlib.suppress(ValueError, RuntimeError):  # another worker was first
                study.tell(t.number, state=optuna.trial.TrialState.FAIL)


def _within_budget(study: optuna.Study, trial: optuna.Trial, n_trials: int) -> bool:
    """Whether ``trial`` is one of the study's ``n_trials``: fewer than that many trials before
    it (by number) are complete or running. While running ones could still fail (and free a
    place), it waits for them; a dead worker's trial is failed by the heartbeat check."""
    while True:
        earlier = [
            t for t in study.get_trials(deepcopy=False, states=_COUNTED) if t.number < trial.number
        ]
        if len(earlier) < n_trials:
            return True
        if not any(t.state is optuna.trial.TrialState.RUNNING for t in earlier):
            return False
        time.sleep(0.5)
        _fail_stale_trials(study)


def _wait_for_running(study: optuna.Study, timeout_s: float = 3600.0) -> None:
    """Waits until no trial of the study runs (other workers finishing theirs), so that every
    worker reports the same best trial."""
    deadline = time.monotonic() + timeout_s
    running = (optuna.trial.TrialState.RUNNING,)
    while study.get_trials(deepcopy=False, states=running) and time.monotonic() < deadline:
        time.sleep(0.5)
        _fail_stale_trials(study)


def run_search(
    config: SearchConfig,
    out_dir: Path,
    storage: str | None = None,
    n_jobs: int = 1,
    seed: int = 0,
    processes: int = 1,
) -> optuna.Study:
    """Runs (or continues) the study up to ``config.n_trials`` completed trials, shared with any
    other worker on the same storage; writes ``best_params.json`` in ``out_dir``. With
    ``processes`` > 1 each trial's episodes are played side by side in that many processes
    (`EpisodePool`, at most one per episode): the same trials, sooner.

    Every worker gets its own sampler seed (``seed`` plus the trials already stored), the study
    never completes more than ``n_trials`` (a worker's surplus trial is pruned, not run), and a
    worker waits for the others' running trials before it reports the best.
    """
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    out_dir.mkdir(parents=True, exist_ok=True)
    run = RunDir(out_dir)
    url = storage or run.study_url
    robot = robot_of(config)
    presets = load_gait_presets(robot)
    if config.preset not in presets:
        raise ConfigError(
            f"no preset {config.preset!r} for robot {robot!r}; allowed: {sorted(presets)}"
        )
    base = with_gait_overrides(presets[config.preset].params, config)
    bounds, walker_bounds = config_bounds(config)
    store = _storage(url)
    done_before = len(prepare_study(config, store).trials)
    # A worker on a shared storage mixes its process id into its seed, so that two workers
    # started alike never propose the same points; a run on its own file stays reproducible.
    worker = os.getpid() if storage is not None else 0
    study = optuna.create_study(
        study_name=study_name(config),
        storage=store,
        sampler=_sampler(config, start_point(config), seed + done_before + 7919 * worker),
        direction="maximize",
        load_if_exists=True,
    )
    name = study.study_name
    # (Spawned before the first trial; closed when the search ends, however it ends.)
    episode_processes = min(processes, config.episodes)
    pool = EpisodePool(episode_processes) if episode_processes > 1 else None

    def objective(trial: optuna.Trial) -> float:
        # Its first heartbeat before the mark: Optuna's heartbeat thread may not have written
        # one yet, and a worker killed between the two would leave a marked trial that no
        # check could ever find dead (the resumed search would wait on it for good).
        store.record_heartbeat(trial._trial_id)
        trial.set_user_attr(_STARTED, f"{socket.gethostname()}:{os.getpid()}")
        x = [trial.suggest_float(f, -1.0, 1.0) for f in config.fields]
        walker = suggest_walker(trial, config.walker_fields, walker_bounds)
        if not _within_budget(study, trial, config.n_trials):
            raise optuna.TrialPruned("the study has its trials")
        params = from_normalized(x, base, config.fields, bounds)
        start = time.perf_counter()
        seeds = range(TRAINING_SEED_BASE, TRAINING_SEED_BASE + config.episodes)
        result = evaluate_params(
            params,
            config.env_id,
            config.fields,
            seeds,
            config.episode_steps,
            config.preset,
            walker_env_kwargs(config.env_kwargs, walker),
            pool=pool,
        )
        trial.set_user_attr("mean_return", result.mean_return)
        trial.set_user_attr("speed_cm_per_min", result.speed_cm_per_min)
        trial.set_user_attr("followed_speed_cm_per_min", result.followed_speed_cm_per_min)
        trial.set_user_attr("fall_rate", result.fall_rate)
        trial.set_user_attr("env_steps", result.env_steps)
        trial.set_user_attr("wall_s", time.perf_counter() - start)
        return result.score(config.objective)

    complete = optuna.trial.TrialState.COMPLETE
    try:
        for attempt in range(MAX_TOLD_ELSEWHERE + 1):
            if len(study.get_trials(states=(complete,))) >= config.n_trials:
                break
            try:
                study.optimize(
                    objective,
                    n_jobs=n_jobs,
                    callbacks=[optuna.study.MaxTrialsCallback(config.n_trials, states=(complete,))],
                )
                break
            except ValueError as exc:
                # Two workers on SQLite can pop the same waiting trial (the enqueued preset, a
                # retried one: optuna/optuna#4002); the one that tells it second finds it
                # finished. Its result is the other's: nothing is lost, the search goes on.
                if not str(exc).startswith("Cannot tell a") or attempt == MAX_TOLD_ELSEWHERE:
                    raise
    finally:
        if pool is not None:
            pool.close()
    _wait_for_running(study)
    best = study.best_trial
    params = from_normalized([best.params[f] for f in config.fields], base, config.fields, bounds)
    run.write_best_params(
        {
            "study": name,
            "trial": best.number,
            "objective": config.objective,
            "score": best.value,
            "speed_cm_per_min": best.user_attrs.get("speed_cm_per_min"),
            "fall_rate": best.user_attrs.get("fall_rate"),
            "normalized": {f: best.params[f] for f in config.fields},
            "params": params.to_dict(),
            "walker": walker_values(best.params, config.walker_fields, walker_bounds),
            "preset": config.preset,
            "robot": robot,
            "n_trials": len(study.get_trials(states=(complete,))),
        },
    )
    return study

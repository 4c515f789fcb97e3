"""Training runs: an SB3 agent or a black-box search, written into a `RunDir`.

`train` resolves a method's config for an env id (``configs/``), applies overrides and runs it:
an RL run checkpoints atomically and resumes from its last checkpoint (with ``eval_freq`` it
also keeps the best of periodic evaluations on training seeds); a search continues its study.
Both write ``config.json`` and ``result.json`` through the run directory.
"""

from __future__ import annotations

import json
import math
import sys
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from agents.config import TRAINING_SEED_BASE, RLConfig, SearchConfig, load_method_config
from agents.runs import RunDir
from quadgait_env.errors import ConfigError, QuadGaitError, check_choice
from quadgait_env.robots import ROBOTS

__all__ = ["TrainRequest", "check_env_id", "resolve_config", "train", "train_rl", "train_search"]


@dataclass(frozen=True)
class TrainRequest:
    """What ``train.py`` asks for.

    Attributes:
        method: an `agents.config.METHODS` name.
        env_id: the Gymnasium id.
        out: the run directory.
        config: a YAML config file (default ``configs/<algo>.yml`` or ``configs/search.yml``).
        variant: use the config entry ``<env-id>-<variant>`` (e.g. ``joints``).
        total_timesteps: RL: environment steps (overrides the config).
        n_trials: search: total trials of the study (overrides the config).
        seed: the run's seed.
        resume: RL: continue from the run's last checkpoint.
        storage: search: an Optuna RDB storage URL shared by many workers.
        n_jobs: search: parallel trials in this process.
        population: search: the CMA-ES population size (overrides the config).
        robot: the robot (sets the config's ``env_kwargs`` ``robot``; None: the config's).
        time_limit_s: RL: stop training after this much wall time, all runs of the command
            together (None: train all of ``total_timesteps``); the result then records the
            steps reached.
        processes: RL: processes that step the config's ``n_envs`` environments, this one
            included; search: processes that play each trial's episodes side by side (1: all
            here; the results are the same either way).
        eval_freq: RL: evaluate the deterministic policy every this many env steps (and
            before learning and at the end) on ``eval_episodes`` training seeds and keep the
            best (`agents.callbacks.BestPolicySelection`); the run's model is then the best
            one, and its evaluation steps count in its ``env_steps``. 0: no evaluations, the
            final model.
        eval_episodes: RL: episodes of each evaluation, seeds ``TRAINING_SEED_BASE + (0 ..
            eval_episodes - 1)`` (a search's trials play the same ones).
        eval_episode_steps: RL: the evaluation episodes' length (None: the training
            episodes', the config's ``max_episode_steps`` or the id's).
        start_at_origin: RL: a fresh policy acts 0 whatever it observes (its action layer
            zeroed, `agents.factory.start_at_origin`): on residual actions, the gait it is the
            residual of.
    """

    method: str
    env_id: str
    out: Path
    config: Path | None = None
    variant: str | None = None
    total_timesteps: int | None = None
    n_trials: int | None = None
    seed: int = 0
    resume: bool = False
    storage: str | None = None
    n_jobs: int = 1
    population: int | None = None
    robot: str | None = None
    time_limit_s: float | None = None
    processes: int = 1
    eval_freq: int = 0
    eval_episodes: int = 4
    eval_episode_steps: int | None = None
    start_at_origin: bool = False

    def __post_init__(self) -> None:
        if self.eval_freq < 0:
            raise ConfigError(f"eval_freq must be >= 0 (0: no evaluations), got {self.eval_freq}")
        if self.eval_episodes < 1:
            raise ConfigError(f"eval_episodes must be >= 1, got {self.eval_episodes}")
        if self.eval_episode_steps is not None and self.eval_episode_steps < 1:
            raise ConfigError(
                f"eval_episode_steps must be >= 1 (None: the training episodes' length), "
                f"got {self.eval_episode_steps}"
            )


def check_env_id(env_id: str) -> None:
    """Raises `QuadGaitError` unless ``env_id`` is a registered quadgait id."""
    import gymnasium as gym

    import quadgait_env

    if env_id not in quadgait_env.ENV_IDS:
        known = ", ".join(sorted(quadgait_env.ENV_IDS))
        raise QuadGaitError(f"unknown env id {env_id!r}; allowed: {known}")
    gym.spec(env_id)


def resolve_config(request: TrainRequest) -> RLConfig | SearchConfig:
    """The method's config for the request's env id (its variant entry, if named), with the
    request's overrides (budget, trials, population) applied."""
    check_env_id(request.env_id)
    key = f"{request.env_id}-{request.variant}" if request.variant else request.env_id
    config = replace(load_method_config(request.method, key, request.config), env_id=request.env_id)
    if request.robot is not None:
        check_choice("robot", request.robot, ROBOTS)
        config = replace(config, env_kwargs={**config.env_kwargs, "robot": request.robot})
    if isinstance(config, RLConfig):
        if request.total_timesteps is not None:
            config = replace(config, n_timesteps=request.total_timesteps)
        return config
    if request.n_trials is not None:
        config = replace(config, n_trials=request.n_trials)
    if request.population is not None:
        config = replace(config, population=request.population)
    return config


def train(request: TrainRequest) -> None:
    """Resolves the config and runs the training or search."""
    config = resolve_config(request)
    if isinstance(config, RLConfig):
        train_rl(config, request)
    else:
        train_search(config, request)


def train_rl(config: RLConfig, request: TrainRequest) -> None:
    """Trains (or resumes) an SB3 agent; writes the model, checkpoints and result."""
    from stable_baselines3.common.logger import configure

    from agents.callbacks import (
        BestPolicySelection,
        CheckpointCallback,
        InfoLoggerCallback,
        WallClockLimit,
        remove_stale_best,
    )
    from agents.factory import (
        atomic_save_model,
        load_model,
        make_model,
        make_vec_env,
        start_at_origin,
    )
    from quadgait_env.gait.params import TUNABLE_FIELDS

    run = RunDir(request.out)
    checkpoint, normalize = run.checkpoint_path, run.normalize_path
    resolved = {"method": request.method, "seed": request.seed, **config.to_dict()}
    evaluation = evaluation_settings(config, request)
    if evaluation is not None:
        resolved["evaluation"] = evaluation
    if request.start_at_origin:
        resolved["start_at_origin"] = True
    resume = _continues(run, resolved, request.resume)
    previous = run.result() if resume else {}
    spent = float(previous.get("wall_time_s", 0.0))
    if not resume:
        # A run started over keeps nothing of an earlier try's evaluations.
        run.evaluations_path.unlink(missing_ok=True)
        remove_stale_best(run)
    run.write_config(resolved)
    venv = make_vec_env(
        config,
        request.seed,
        normalize if resume else None,
        monitor_dir=run.monitor_dir,
        append_monitor=resume,
        processes=request.processes,
    )
    if resume:
        model = load_model(config.algo, checkpoint, venv)
        model.set_logger(configure(str(run.tensorboard_dir), ["tensorboard"]))
        print(f"continuing {run.path} from its checkpoint at {model.num_timesteps} steps")
    else:
        model = make_model(config, venv, request.seed, run.tensorboard_dir)
        if request.start_at_origin:
            start_at_origin(model)
    fields = tuple(config.env_kwargs.get("gait_fields", ())) or TUNABLE_FIELDS
    started = time.perf_counter()

    selector = None
    if evaluation is not None:
        selector = BestPolicySelection(
            run,
            config.env_id,
            config.env_kwargs,
            evaluation["every"],
            evaluation["seeds"],
            evaluation["episode_steps"],
        )

    def steps_of(trained: int) -> dict[str, int]:
        # The evaluations' episodes are env steps too: a run's cost is both.
        played = selector.env_steps if selector is not None else 0
        if not played:
            return {"env_steps": trained}
        return {"env_steps": trained + played, "train_env_steps": trained, "eval_env_steps": played}

    def partial(steps: int) -> None:
        # What a checkpoint holds, so that a killed run resumes its clock where it stopped.
        wall = spent + time.perf_counter() - started
        run.write_result({**steps_of(steps), "wall_time_s": wall, "partial": True})

    saver = CheckpointCallback(config.checkpoint_freq, checkpoint, normalize, partial)
    callbacks: list[Any] = [InfoLoggerCallback(fields), saver]
    if selector is not None:
        callbacks.append(selector)
    limit = None
    if request.time_limit_s is not None:
        limit = WallClockLimit(request.time_limit_s - spent)
        callbacks.append(limit)
    remaining = config.n_timesteps - int(model.num_timesteps)
    try:
        if remaining > 0 and (limit is None or limit.seconds > 0):
            model.learn(
                remaining,
                callback=callbacks,
                progress_bar=sys.stderr.isatty(),
                reset_num_timesteps=not resume,
                tb_log_name="run",
            )
    except KeyboardInterrupt:
        atomic_save_model(model, checkpoint, model.get_vec_normalize_env(), normalize)
        print(f"interrupted at {model.num_timesteps} steps; resume with --resume", file=sys.stderr)
        raise SystemExit(130) from None
    atomic_save_model(model, checkpoint, model.get_vec_normalize_env(), normalize)
    atomic_save_model(model, run.model_path, model.get_vec_normalize_env(), normalize)
    wall = spent + time.perf_counter() - started
    result: dict[str, Any] = {
        **steps_of(int(model.num_timesteps)),
        "wall_time_s": wall,
        "model": "model.zip",
    }
    if selector is not None and selector.best is not None:
        result["model"] = selector.best["model"]
        result["best_eval"] = {k: selector.best[k] for k in ("steps", "return_mean")}
    if limit is not None and (limit.stopped or limit.seconds <= 0):
        result["stopped_by_time_limit_s"] = request.time_limit_s
    run.write_result(result)
    print(f"trained {config.algo} for {model.num_timesteps} steps: {run.model_path}")


def evaluation_settings(config: RLConfig, request: TrainRequest) -> dict[str, Any] | None:
    """The periodic evaluations of an RL run (None when ``eval_freq`` is 0): every, seeds and
    episode length (``eval_episode_steps``, else the config's ``max_episode_steps``, else the
    id's)."""
    import gymnasium as gym

    if request.eval_freq == 0:
        return None
    length = (
        request.eval_episode_steps
        or config.env_kwargs.get("max_episode_steps")
        or gym.spec(config.env_id).max_episode_steps
    )
    if length is None:
        raise ConfigError(f"{config.env_id} has no episode length; give max_episode_steps")
    return {
        "every": request.eval_freq,
        "seeds": [TRAINING_SEED_BASE + i for i in range(request.eval_episodes)],
        "episode_steps": int(length),
    }


def _continues(run: RunDir, resolved: dict[str, Any], resume: bool) -> bool:
    """Whether an RL run continues from its checkpoint: rerunning the command that made it
    does (a ``kill -9`` loses at most one checkpoint interval); a different config is refused;
    a run killed before its first checkpoint starts again."""
    if not run.exists():
        if resume:
            raise QuadGaitError(f"--resume: no run in {run.path}")
        return False
    stored = run.config()
    now = json.loads(json.dumps(resolved, default=str))
    # The budget may grow (train longer); anything else would mix two experiments in one run.
    keys = (stored.keys() | now.keys()) - {"n_timesteps"}
    changed = sorted(k for k in keys if stored.get(k) != now.get(k))
    if changed:
        diff = ", ".join(f"{k}: {stored.get(k)!r} -> {now.get(k)!r}" for k in changed)
        raise QuadGaitError(
            f"{run.path} holds a run with other settings ({diff}); continue it with its own "
            "settings or choose another --out"
        )
    if run.checkpoint_path.exists():
        return True
    if resume:
        raise QuadGaitError(f"--resume: no checkpoint in {run.path}")
    return False


def train_search(config: SearchConfig, request: TrainRequest) -> None:
    """Runs (or continues) a black-box search; writes the best parameters and result."""
    from agents.search import run_search

    run = RunDir(request.out)
    run.write_config({"method": request.method, "seed": request.seed, **config.to_dict()})
    try:
        study = run_search(
            config,
            run.path,
            storage=request.storage,
            n_jobs=request.n_jobs,
            seed=request.seed,
            processes=request.processes,
        )
    except KeyboardInterrupt:
        print("interrupted; rerun the same command to continue the study", file=sys.stderr)
        raise SystemExit(130) from None
    complete = [t for t in study.trials if t.value is not None]
    steps, best_so_far, curve = 0, -math.inf, []
    for trial in sorted(complete, key=lambda t: t.number):
        steps += int(trial.user_attrs.get("env_steps", 0))
        best_so_far = max(best_so_far, float(trial.value or 0.0))
        curve.append((steps, best_so_far))
    wall = sum(float(t.user_attrs.get("wall_s", 0.0)) for t in complete)
    run.write_result(
        {"env_steps": steps, "wall_time_s": wall, "trials": len(complete), "curve": curve}
    )
    best = study.best_trial
    speed = best.user_attrs.get("speed_cm_per_min", float("nan"))
    print(
        f"{config.method}: {len(study.trials)} trials, best #{best.number} score {best.value:.3f}, "
        f"{speed:.0f} cm/min: {run.best_params_path}"
    )

"""A search trial's episodes: one parameter set held on the task's episodes, and its scores."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np
import numpy.typing as npt

import quadgait_env  # noqa: F401  (registers the ids)
from agents.config import SEARCH_OBJECTIVES
from agents.parallel import spawn_pool
from quadgait_env.errors import QuadGaitError, check_choice
from quadgait_env.gait.params import GaitParams, param_bounds, to_normalized

__all__ = ["EpisodePool", "TrialResult", "evaluate_params"]


@dataclass(frozen=True)
class TrialResult:
    """A parameter set's episodes: mean return, mean forward speed, falls, env steps.

    ``speed_cm_per_min`` averages every episode; ``standing_speed_cm_per_min`` counts an episode
    that fell as 0 cm/min (a dive forward scores nothing); ``followed_speed_cm_per_min`` also
    takes from each episode what it walked beyond the speed its body path planned (``2 p - v``
    above the plan ``p``: a gait that hops or slides faster than the walker plans is the
    simulation's, not the walker's, and a search must not climb towards it)."""

    mean_return: float
    speed_cm_per_min: float
    fall_rate: float
    env_steps: int
    standing_speed_cm_per_min: float
    followed_speed_cm_per_min: float

    def score(self, objective: str) -> float:
        """The value a search maximises (`agents.config.SEARCH_OBJECTIVES`)."""
        check_choice("search objective", objective, SEARCH_OBJECTIVES)
        if objective == "return":
            return self.mean_return
        if objective == "speed":
            return self.standing_speed_cm_per_min
        return self.followed_speed_cm_per_min


class EpisodePool:
    """Plays a trial's episodes side by side in ``processes`` worker processes (spawned once,
    kept for the whole search). Every episode is its seed's alone (`reset(seed)`), so a trial
    scores the same as when its episodes are played one after another in this process.

    Args:
        processes: worker processes (>= 2; 1 needs no pool).
    """

    def __init__(self, processes: int) -> None:
        if processes < 2:
            raise QuadGaitError(f"an episode pool needs >= 2 processes, got {processes}")
        self.processes = processes
        self._executor = spawn_pool(processes)

    def map(self, episodes: list[_Episode]) -> list[_Played]:
        """The episodes' outcomes, in their order."""
        return list(self._executor.map(_play_episode_job, episodes))

    def close(self) -> None:
        """Stops the workers."""
        self._executor.shutdown(wait=True, cancel_futures=True)

    def __enter__(self) -> EpisodePool:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


@dataclass(frozen=True)
class _Episode:
    """One episode of a held parameter set: what a worker needs to make the env and play."""

    env_id: str
    episode_steps: int
    kwargs: dict[str, Any]
    action: npt.NDArray[np.float32]
    seed: int


#: (return, forward speed cm/min, the body path's mean forward speed cm/min, fell, steps)
_Played = tuple[float, float, float, bool, int]

#: A worker's env, kept while the trials ask for the same one (the key: id, length, kwargs).
_worker_env: tuple[str, gym.Env] | None = None


def _play_episode_job(episode: _Episode) -> _Played:
    global _worker_env
    key = repr((episode.env_id, episode.episode_steps, sorted(episode.kwargs.items())))
    if _worker_env is None or _worker_env[0] != key:
        if _worker_env is not None:
            _worker_env[1].close()
        env = gym.make(episode.env_id, max_episode_steps=episode.episode_steps, **episode.kwargs)
        _worker_env = (key, env)
    return _play(_worker_env[1], episode.action, episode.seed)


def _play(env: gym.Env, action: npt.NDArray[np.float32], seed: int) -> _Played:
    env.reset(seed=seed)
    sim, walker = env.unwrapped.sim, env.unwrapped.walker  # type: ignore[attr-defined]
    start = sim.torso_position()
    total, t, done, down, plan, n = 0.0, 0.0, False, False, 0.0, 0
    while not done:
        _, reward, terminated, truncated, info = env.step(action)
        total += float(reward)
        n += 1
        t = info["t"]
        plan += float(walker.planned_velocity()[0]) if walker is not None else math.inf
        down = down or bool(info["fell"])
        done = terminated or truncated
    moved = sim.torso_position() - start
    speed = 6000.0 * float(moved[0]) / max(t, 1e-9)
    planned = 6000.0 * plan / max(n, 1)  # the body path's mean forward speed
    return total, speed, planned, down, n


def evaluate_params(
    params: GaitParams,
    env_id: str,
    fields: tuple[str, ...],
    seeds: range,
    episode_steps: int,
    preset: str = "crawl",
    env_kwargs: dict[str, Any] | None = None,
    pool: EpisodePool | None = None,
) -> TrialResult:
    """Runs the walker with ``params`` held on the episodes of ``seeds`` (in ``pool``'s
    processes side by side, else here, one after another: the same result)."""
    kwargs = {**(env_kwargs or {}), "action_mode": "gait", "gait_fields": fields, "preset": preset}
    kwargs["gait_action"] = "absolute"
    bounds = param_bounds(str(kwargs.get("robot", "ers210")))
    action = to_normalized(params, fields, bounds).astype(np.float32)
    if pool is not None and len(seeds) > 1:
        played = pool.map([_Episode(env_id, episode_steps, kwargs, action, s) for s in seeds])
    else:
        env = gym.make(env_id, max_episode_steps=episode_steps, **kwargs)
        played = [_play(env, action, seed) for seed in seeds]
        env.close()
    returns, speeds, planned, fell, steps = zip(*played, strict=True)
    standing = [0.0 if down else v for v, down in zip(speeds, fell, strict=True)]
    followed = [v if v <= p else 2.0 * p - v for v, p in zip(standing, planned, strict=True)]
    return TrialResult(
        float(np.mean(returns)),
        float(np.mean(speeds)),
        float(np.mean(fell)),
        int(sum(steps)),
        float(np.mean(standing)),
        float(np.mean(followed)),
    )

"""A search trial's episodes: one parameter set held on the task's episodes, and its scores."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np

import quadgait_env  # noqa: F401  (registers the ids)
from agents.config import SEARCH_OBJECTIVES
from quadgait_env.errors import check_choice
from quadgait_env.gait.params import GaitParams, param_bounds, to_normalized

__all__ = ["TrialResult", "evaluate_params"]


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


def evaluate_params(
    params: GaitParams,
    env_id: str,
    fields: tuple[str, ...],
    seeds: range,
    episode_steps: int,
    preset: str = "crawl",
    env_kwargs: dict[str, Any] | None = None,
) -> TrialResult:
    """Runs the walker with ``params`` held on the episodes of ``seeds``."""
    kwargs = {**(env_kwargs or {}), "action_mode": "gait", "gait_fields": fields, "preset": preset}
    kwargs["gait_action"] = "absolute"
    env = gym.make(env_id, max_episode_steps=episode_steps, **kwargs)
    bounds = param_bounds(str(kwargs.get("robot", "ers210")))
    action = to_normalized(params, fields, bounds).astype(np.float32)
    returns, speeds, planned, fell, steps = [], [], [], [], 0
    for seed in seeds:
        env.reset(seed=seed)
        sim, walker = env.unwrapped.sim, env.unwrapped.walker  # type: ignore[attr-defined]
        start = sim.torso_position()
        total, t, done, down, plan, n = 0.0, 0.0, False, False, 0.0, 0
        while not done:
            _, reward, terminated, truncated, info = env.step(action)
            total += float(reward)
            steps += 1
            n += 1
            t = info["t"]
            plan += float(walker.planned_velocity()[0]) if walker is not None else math.inf
            down = down or bool(info["fell"])
            done = terminated or truncated
        moved = sim.torso_position() - start
        returns.append(total)
        speeds.append(6000.0 * float(moved[0]) / max(t, 1e-9))
        planned.append(6000.0 * plan / max(n, 1))  # the body path's mean forward speed
        fell.append(down)
    env.close()
    standing = [0.0 if down else v for v, down in zip(speeds, fell, strict=True)]
    followed = [v if v <= p else 2.0 * p - v for v, p in zip(standing, planned, strict=True)]
    return TrialResult(
        float(np.mean(returns)),
        float(np.mean(speeds)),
        float(np.mean(fell)),
        steps,
        float(np.mean(standing)),
        float(np.mean(followed)),
    )

"""Reward terms as small functions of a `StepState`, weighted by the task's config.

Every term is returned in ``info`` as ``reward_<name>`` (already weighted); the reward is their
sum, in the order the task lists them.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from quadgait_env.errors import ConfigError

__all__ = ["RewardTerm", "StepState", "tracking", "weighted_terms"]

FloatArray = npt.NDArray[np.float64]


class StepState(NamedTuple):
    """What happened over one agent step (measured on the simulated robot; immutable, a named
    tuple: one is made at every agent step).

    Attributes:
        t: simulation time at the end of the step, s.
        dt: length of the step, s.
        velocity_b: (3,) mean trunk (vx, vy, ω) over the step, in the heading frame at its start.
        position_w: (2,) trunk (x, y) in the world at the end, m.
        yaw: trunk heading at the end, rad.
        upright: z of the trunk's z axis (1 upright).
        height: trunk height above the floor, m.
        power_w: mean mechanical power of the leg servos, sum of |τ q̇|, W.
        fell: the trunk tilted or dropped outside the documented bounds.
        action_rate: ``Σ (a_t − a_{t−1})²`` over the action's entries (0 on an episode's first
            step): how much the agent changed its action since the last step.
        cycle_s: the gait cycle in force at the end of the step, s (the walker's; the preset's
            in the ``joints`` mode): the window of the windowed tracking terms.
    """

    t: float
    dt: float
    velocity_b: FloatArray
    position_w: FloatArray
    yaw: float
    upright: float
    height: float
    power_w: float
    fell: bool
    action_rate: float = 0.0
    cycle_s: float = 1.2


#: A reward term: a function of the step's state (and the task's command) to an unweighted value.
RewardTerm = Callable[[StepState, FloatArray], float]


def tracking(error: float, sigma: float) -> float:
    """``exp(-(error / sigma)²)``: 1 on target, falling off over ``sigma``."""
    return math.exp(-((error / sigma) ** 2))


def weighted_terms(
    terms: Mapping[str, RewardTerm],
    weights: Mapping[str, float],
    state: StepState,
    command: FloatArray,
) -> dict[str, float]:
    """Each term times its weight, in the order of ``terms``."""
    return {name: weights[name] * fn(state, command) for name, fn in terms.items()}


def merge_weights(
    defaults: Mapping[str, float], overrides: Mapping[str, float], task: str
) -> dict[str, float]:
    """The task's default weights with ``overrides``; an unknown term is rejected by name."""
    unknown = sorted(set(overrides) - set(defaults))
    if unknown:
        raise ConfigError(
            f"unknown reward term(s) {unknown} for task {task!r}; allowed: {list(defaults)}"
        )
    return {**defaults, **{k: float(v) for k, v in overrides.items()}}

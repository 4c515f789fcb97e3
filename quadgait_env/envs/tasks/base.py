"""The task interface: what the robot is asked to do, as hooks that all receive the simulated
robot (dm_control's ``Task`` shape): commands, named observation entries, reward terms, progress,
success and extra ``info``.

A task's *command* is the body twist it asks for; in the ``gait`` action mode it drives the
walker's requests, in ``command`` / ``full`` mode the agent's velocity action is added to it as a
residual. Reward terms are small functions (or bound methods) of the step's `StepState` and the
command, weighted by the task's config; they pickle with the task.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from typing import Any

import numpy as np
import numpy.typing as npt

from quadgait_env.envs.config import CommandRanges, TaskName
from quadgait_env.envs.rewards import RewardTerm, StepState, merge_weights
from quadgait_env.envs.robot import RobotSim
from quadgait_env.robots import ERS210, EnvScales

__all__ = ["Task", "action_rate", "alive", "energy", "fall", "planar_pose"]

FloatArray = npt.NDArray[np.float64]


def energy(s: StepState, c: FloatArray) -> float:
    """Minus the mean mechanical power of the leg servos, W (`Task.energy` scales it to the
    robot)."""
    return -s.power_w


def action_rate(s: StepState, c: FloatArray) -> float:
    """Minus ``Σ (a_t − a_{t−1})²``: how much the agent changed its action."""
    return -s.action_rate


def alive(s: StepState, c: FloatArray) -> float:
    """1 while standing, 0 on the step of a fall."""
    return 0.0 if s.fell else 1.0


def fall(s: StepState, c: FloatArray) -> float:
    """-1 on the step of a fall."""
    return -1.0 if s.fell else 0.0


class Task(ABC):
    """A task: commands, extra observations and reward terms.

    Args:
        ranges: the command ranges.
        reward_weights: overrides of `default_weights`, by term name.
        max_velocity: (3,) the walker's velocity limits, for full-speed commands.
        scales: the robot's scales (`RobotDescription.env`; default the ERS-210's): the energy
            term is the leg power over ``power_scale_w``, speeds and distances in the reward
            terms are over ``speed_scale``.
    """

    name: TaskName
    #: Names and sizes of the task's observation entries, in order.
    obs_entries: tuple[tuple[str, int], ...] = ()

    def __init__(
        self,
        ranges: CommandRanges,
        reward_weights: Mapping[str, float],
        max_velocity: FloatArray,
        scales: EnvScales | None = None,
    ) -> None:
        self.ranges = ranges
        self.max_velocity = np.asarray(max_velocity, dtype=np.float64)
        self.scales = scales or ERS210.env
        # Every task ends with the action-rate term, weight 0 unless ``reward_weights`` sets one.
        defaults = {**self.default_weights(), "action_rate": 0.0}
        self.weights = merge_weights(defaults, reward_weights, self.name.value)
        self.terms: dict[str, RewardTerm] = {**self.reward_terms(), "action_rate": action_rate}

    def energy(self, s: StepState, c: FloatArray) -> float:
        """Minus the mean mechanical power of the leg servos over the robot's power scale
        (``scales.power_scale_w``; watts on the ERS-210)."""
        return -s.power_w / self.scales.power_scale_w

    @staticmethod
    @abstractmethod
    def default_weights() -> dict[str, float]:
        """Reward weights by term name, in the order the terms are summed."""

    @abstractmethod
    def reward_terms(self) -> dict[str, RewardTerm]:
        """The unweighted reward terms, in the order of `default_weights`."""

    def prepare(self, sim: RobotSim) -> None:  # noqa: B027 (optional hook, empty by default)
        """Checks once, at construction, that the scene has what the task needs."""

    @abstractmethod
    def reset(self, sim: RobotSim, rng: np.random.Generator) -> None:
        """A new episode from the robot's start pose; all randomness from ``rng``."""

    @abstractmethod
    def command(self, sim: RobotSim, t: float) -> FloatArray:
        """(3,) the body twist the task asks for at episode time ``t``."""

    def observation(self, sim: RobotSim, t: float) -> dict[str, FloatArray]:
        """The task's observation entries by name (`obs_entries`)."""
        return {}

    def update(self, sim: RobotSim, state: StepState) -> None:  # noqa: B027 (optional hook)
        """Advances the task after a step (waypoints reached...), before its terms are read."""

    def success(self, sim: RobotSim) -> bool:
        """True when the task is accomplished and the episode ends."""
        return False

    def info(self, sim: RobotSim, t: float) -> dict[str, Any]:
        """Task-specific entries of the step's ``info``."""
        return {}


def planar_pose(sim: RobotSim) -> tuple[FloatArray, float]:
    """The trunk's world (x, y), m, and heading, rad."""
    return sim.torso_position()[:2], sim.torso_yaw()

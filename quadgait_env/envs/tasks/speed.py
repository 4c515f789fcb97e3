"""`SpeedTask` (``QuadGait-Speed-v0``): walk forward as fast as possible without falling (the
seed's headline figure). The command is full speed ahead."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from quadgait_env.envs.config import TaskName
from quadgait_env.envs.rewards import RewardTerm, StepState
from quadgait_env.envs.robot import RobotSim
from quadgait_env.envs.tasks.base import Task, alive, fall

__all__ = ["SpeedTask"]

FloatArray = npt.NDArray[np.float64]


def turn(s: StepState, c: FloatArray) -> float:
    """Minus the mean turning rate, rad/s."""
    return -abs(float(s.velocity_b[2]))


class SpeedTask(Task):
    """Walk forward as fast as possible without falling."""

    name = TaskName.SPEED

    @staticmethod
    def default_weights() -> dict[str, float]:
        # The lateral term sees the crawl's own sway (±5 cm/s at the cycle frequency) as well as
        # drift: weighted lightly, it steers away from crab-walking without banning the sway.
        return {
            "forward": 20.0,
            "lateral": 2.0,
            "turn": 0.5,
            "energy": 0.02,
            "alive": 0.2,
            # Large enough that a dive forward (fast for a few seconds, then down) never pays
            # within the agents' horizon (γ = 0.995: about 200 steps).
            "fall": 100.0,
        }

    def reward_terms(self) -> dict[str, RewardTerm]:
        return {
            "forward": self.forward,
            "lateral": self.lateral,
            "turn": turn,
            "energy": self.energy,
            "alive": alive,
            "fall": fall,
        }

    def forward(self, s: StepState, c: FloatArray) -> float:
        """The mean forward speed over the step, m/s (over the robot's ``speed_scale``)."""
        return float(s.velocity_b[0]) / self.scales.speed_scale

    def lateral(self, s: StepState, c: FloatArray) -> float:
        """Minus the mean sideways speed, m/s (over the robot's ``speed_scale``)."""
        return -abs(float(s.velocity_b[1])) / self.scales.speed_scale

    def reset(self, sim: RobotSim, rng: np.random.Generator) -> None:
        pass

    def command(self, sim: RobotSim, t: float) -> FloatArray:
        return np.array([self.max_velocity[0], 0.0, 0.0])

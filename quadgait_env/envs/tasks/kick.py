"""`KickTask` (``QuadGait-Kick-v0``): walk to a ball and kick it toward a goal direction, with walk
requests and kick requests (the motion state machine's channel)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt

from quadgait_env.envs.config import CommandRanges, TaskName
from quadgait_env.envs.rewards import RewardTerm, StepState
from quadgait_env.envs.robot import RobotSim
from quadgait_env.envs.tasks.base import Task, alive, fall, planar_pose
from quadgait_env.errors import ConfigError
from quadgait_env.frames import to_body
from quadgait_env.gait.motion import BALL_SPOTS, MotionState
from quadgait_env.robots import EnvScales

__all__ = ["KickTask"]

FloatArray = npt.NDArray[np.float64]


class KickTask(Task):
    """Walk to the ball and kick it toward the goal direction.

    Each episode puts the ball 0.3 to 0.6 m ahead, within ±30° of the robot's heading, and draws
    a goal direction within ±90° of the heading. The task's command is a pure-pursuit twist
    toward the dive kick's approach point (the ball's spot of `BALL_SPOTS` behind the ball along
    the goal direction): a residual ``command`` action adds to it. Success: the ball has moved
    ``goal_distance_m`` along the goal direction, within ``goal_cone_deg`` of it.
    """

    name = TaskName.KICK
    obs_entries = (("ball_b", 2), ("ball_velocity_b", 2), ("goal_b", 2), ("command", 3))
    goal_distance_m = 0.3
    goal_cone_deg = 30.0
    pursuit_gain = 1.5

    def __init__(
        self,
        ranges: CommandRanges,
        reward_weights: dict[str, float],
        max_velocity: FloatArray,
        scales: EnvScales | None = None,
    ) -> None:
        super().__init__(ranges, reward_weights, max_velocity, scales)
        self.ball0 = np.zeros(2)
        self._ball_now = np.zeros(2)
        self.goal = np.array([1.0, 0.0])
        self._along = 0.0
        self._gain = 0.0
        self._approach = 0.0
        self._distance = 0.0

    @staticmethod
    def default_weights() -> dict[str, float]:
        return {
            "ball_progress": 20.0,
            "approach": 2.0,
            "goal": 10.0,
            "energy": 0.02,
            "alive": 0.0,
            "fall": 5.0,
        }

    def reward_terms(self) -> dict[str, RewardTerm]:
        return {
            "ball_progress": self.ball_progress,
            "approach": self.approach,
            "goal": self.goal_reached,
            "energy": self.energy,
            "alive": alive,
            "fall": fall,
        }

    def ball_progress(self, s: StepState, c: FloatArray) -> float:
        """Speed of the ball along the goal direction over the step, m/s."""
        return self._gain

    def approach(self, s: StepState, c: FloatArray) -> float:
        """Speed of approach to the kick's approach point, m/s."""
        return self._approach

    def goal_reached(self, s: StepState, c: FloatArray) -> float:
        """1 once the ball has gone far enough in the goal's cone."""
        return 1.0 if self._scored(self._ball_now) else 0.0

    def prepare(self, sim: RobotSim) -> None:
        if not sim.has_ball:
            raise ConfigError("the kick task needs a scene with the ball (MjcfOptions(ball=True))")

    def reset(self, sim: RobotSim, rng: np.random.Generator) -> None:
        position_w, yaw = planar_pose(sim)
        distance = float(rng.uniform(0.3, 0.6))
        bearing = yaw + float(rng.uniform(-math.pi / 6, math.pi / 6))
        ball = position_w + distance * np.array([math.cos(bearing), math.sin(bearing)])
        sim.place_ball(ball)
        goal = yaw + float(rng.uniform(-math.pi / 2, math.pi / 2))
        self.ball0 = ball.copy()
        self.goal = np.array([math.cos(goal), math.sin(goal)])
        self._ball_now = ball.copy()
        self._along = 0.0
        self._gain = 0.0
        self._approach = 0.0
        self._distance = float(np.linalg.norm(self._approach_point(ball) - position_w))

    def _approach_point(self, ball_w: FloatArray) -> FloatArray:
        spot = BALL_SPOTS[MotionState.DIVE_KICK][0]
        return ball_w - spot * self.goal

    def approach_point(self, sim: RobotSim) -> FloatArray:
        """(2,) where the trunk should stand for a dive kick toward the goal, world, m."""
        return self._approach_point(sim.ball_position()[:2])

    def ball_moved(self, sim: RobotSim) -> tuple[float, float]:
        """(distance along the goal direction, angle off it in degrees) of the ball's travel."""
        return self._moved(sim.ball_position()[:2])

    def _moved(self, ball_w: FloatArray) -> tuple[float, float]:
        d = ball_w - self.ball0
        along = float(d @ self.goal)
        across = float(d[0] * self.goal[1] - d[1] * self.goal[0])
        return along, math.degrees(math.atan2(abs(across), along)) if along > 0 else 180.0

    def command(self, sim: RobotSim, t: float) -> FloatArray:
        position_w, yaw = planar_pose(sim)
        target = to_body(self.approach_point(sim) - position_w, yaw)
        distance = float(np.hypot(*target))
        if distance < 0.02:
            return np.zeros(3)
        bearing = math.atan2(target[1], target[0])
        goal_b = to_body(self.goal, yaw)
        # Near the point, turn to face the goal; far from it, head for the point.
        heading_error = bearing if distance > 0.08 else math.atan2(goal_b[1], goal_b[0])
        omega = float(
            np.clip(
                self.pursuit_gain * heading_error,
                -self.ranges.omega_radps,
                self.ranges.omega_radps,
            )
        )
        scale = min(1.0, distance / 0.15)
        vx = self.ranges.vx_mps * scale * max(0.0, math.cos(bearing))
        vy = self.ranges.vy_mps * scale * math.sin(bearing) if distance <= 0.08 else 0.0
        return np.array([vx, vy, omega])

    def observation(self, sim: RobotSim, t: float) -> dict[str, FloatArray]:
        position_w, yaw = planar_pose(sim)
        return {
            "ball_b": to_body(sim.ball_position()[:2] - position_w, yaw),
            "ball_velocity_b": to_body(sim.ball_velocity()[:2], yaw),
            "goal_b": to_body(self.goal, yaw),
            "command": self.command(sim, t),
        }

    def update(self, sim: RobotSim, state: StepState) -> None:
        ball = sim.ball_position()[:2]
        self._ball_now = ball
        along, _ = self._moved(ball)
        self._gain = (along - self._along) / state.dt
        self._along = along
        distance = float(np.linalg.norm(self._approach_point(ball) - state.position_w[:2]))
        self._approach = (self._distance - distance) / state.dt
        self._distance = distance

    def _scored(self, ball_w: FloatArray) -> bool:
        along, angle = self._moved(ball_w)
        return along >= self.goal_distance_m and angle <= self.goal_cone_deg

    def success(self, sim: RobotSim) -> bool:
        return self._scored(sim.ball_position()[:2])

    def info(self, sim: RobotSim, t: float) -> dict[str, Any]:
        along, angle = self.ball_moved(sim)
        return {"ball_moved_m": along, "ball_angle_deg": angle}

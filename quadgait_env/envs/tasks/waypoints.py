"""`WaypointsTask` (``QuadGait-Waypoints-v0``): reach a sequence of random waypoints; the command
is a pure-pursuit arc toward the next one."""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from quadgait_env.envs.config import TaskName
from quadgait_env.envs.rewards import RewardTerm, StepState
from quadgait_env.envs.robot import RobotSim
from quadgait_env.envs.tasks.base import Task, alive, fall, planar_pose
from quadgait_env.frames import to_body

__all__ = ["WaypointsTask"]

FloatArray = npt.NDArray[np.float64]


class WaypointsTask(Task):
    """Reach a sequence of random waypoints; the agent requests the arcs."""

    name = TaskName.WAYPOINTS
    obs_entries = (("waypoint_b", 2), ("command", 3))
    n_waypoints = 5
    #: Pure-pursuit gain from bearing (rad) to turning rate (rad/s per rad).
    pursuit_gain = 1.5

    @staticmethod
    def default_weights() -> dict[str, float]:
        return {
            "progress": 10.0,
            "reached": 2.0,
            "energy": 0.02,
            "alive": 0.0,
            "fall": 5.0,
        }

    def reward_terms(self) -> dict[str, RewardTerm]:
        return {
            "progress": self.progress,
            "reached": self.reached,
            "energy": self.energy,
            "alive": alive,
            "fall": fall,
        }

    def progress(self, s: StepState, c: FloatArray) -> float:
        """Speed of approach to the current waypoint over the step, m/s (over the robot's
        ``speed_scale``)."""
        return self._progress / self.scales.speed_scale

    def reached(self, s: StepState, c: FloatArray) -> float:
        """1 on the step a waypoint is reached."""
        return self._reached_now

    def reset(self, sim: RobotSim, rng: np.random.Generator) -> None:
        position_w, yaw = planar_pose(sim)
        points = []
        p, heading = position_w.copy(), yaw
        for _ in range(self.n_waypoints):
            heading += float(rng.uniform(-math.pi / 2, math.pi / 2))
            dist = float(rng.uniform(*self.ranges.waypoint_distance_m))
            p = p + dist * np.array([math.cos(heading), math.sin(heading)])
            points.append(p)
        self.waypoints = np.array(points)
        self.index = 0
        self._distance = self._to_target(position_w)
        self._progress = 0.0
        self._reached_now = 0.0

    def _to_target(self, position_w: FloatArray) -> float:
        if self.index >= len(self.waypoints):
            return 0.0
        return float(np.linalg.norm(self.waypoints[self.index] - position_w[:2]))

    def waypoint_b(self, sim: RobotSim) -> FloatArray:
        """(2,) the current waypoint in the trunk's heading frame, m (zero when all are done)."""
        if self.index >= len(self.waypoints):
            return np.zeros(2)
        position_w, yaw = planar_pose(sim)
        return to_body(self.waypoints[self.index] - position_w, yaw)

    def command(self, sim: RobotSim, t: float) -> FloatArray:
        bx, by = self.waypoint_b(sim)
        if bx == 0.0 and by == 0.0:
            return np.zeros(3)
        bearing = math.atan2(by, bx)
        vx = self.ranges.vx_mps * max(0.0, math.cos(bearing))
        omega = float(
            np.clip(self.pursuit_gain * bearing, -self.ranges.omega_radps, self.ranges.omega_radps)
        )
        return np.array([vx, 0.0, omega])

    def observation(self, sim: RobotSim, t: float) -> dict[str, FloatArray]:
        return {"waypoint_b": self.waypoint_b(sim), "command": self.command(sim, t)}

    def update(self, sim: RobotSim, state: StepState) -> None:
        distance = self._to_target(state.position_w)
        self._progress = (self._distance - distance) / state.dt
        self._reached_now = 0.0
        if self.index < len(self.waypoints) and distance < self.ranges.waypoint_radius_m:
            self.index += 1
            self._reached_now = 1.0
            distance = self._to_target(state.position_w)
        self._distance = distance

    def success(self, sim: RobotSim) -> bool:
        return self.index >= len(self.waypoints)

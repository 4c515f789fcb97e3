"""The tasks: what the robot is asked to do, their commands, observations and reward terms.

- `SpeedTask` (``QuadGait-Speed-v0``): walk forward as fast as possible without falling.
- `TrackTask` (``QuadGait-Track-v0``): follow a program of body-twist commands that change at
  random instants: straight, sideways, arcs, turns in place, slow and zero commands.
- `WaypointsTask` (``QuadGait-Waypoints-v0``): reach a sequence of random waypoints.
- `KickTask` (``QuadGait-Kick-v0``): walk to a ball and kick it toward a goal direction, with
  walk requests and kick requests (the motion state machine's channel).

A task's *command* is the body twist it asks for; in the ``gait`` action mode it drives the
walker's requests, in ``command`` / ``full`` mode the agent's velocity action is added to it as a
residual (Speed: full speed ahead; Waypoints: a pure-pursuit arc toward the next waypoint).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from quadgait_env.envs.config import CommandRanges, TaskName
from quadgait_env.envs.rewards import RewardTerm, StepState, merge_weights, tracking
from quadgait_env.envs.robot import RobotSim
from quadgait_env.errors import ConfigError
from quadgait_env.gait.motion import MotionState
from quadgait_env.gait.motion_library import BALL_SPOTS

__all__ = ["TASKS", "KickTask", "SpeedTask", "Task", "TrackTask", "WaypointsTask", "make_task"]

FloatArray = npt.NDArray[np.float64]


def _forward(s: StepState, c: FloatArray) -> float:
    return float(s.velocity_b[0])


def _lateral(s: StepState, c: FloatArray) -> float:
    return -abs(float(s.velocity_b[1]))


def _turn(s: StepState, c: FloatArray) -> float:
    return -abs(float(s.velocity_b[2]))


def _energy(s: StepState, c: FloatArray) -> float:
    return -s.power_w


def _action_rate(s: StepState, c: FloatArray) -> float:
    return -s.action_rate


def _alive(s: StepState, c: FloatArray) -> float:
    return 0.0 if s.fell else 1.0


def _fall(s: StepState, c: FloatArray) -> float:
    return -1.0 if s.fell else 0.0


class Task(ABC):
    """A task: commands, extra observations and reward terms.

    Args:
        ranges: the command ranges.
        reward_weights: overrides of `default_weights`, by term name.
        max_velocity: (3,) the walker's velocity limits, for full-speed commands.
    """

    name: TaskName
    #: Names and sizes of the task's observation entries, in order.
    obs_entries: tuple[tuple[str, int], ...] = ()

    def __init__(
        self, ranges: CommandRanges, reward_weights: dict[str, float], max_velocity: FloatArray
    ) -> None:
        self.ranges = ranges
        self.max_velocity = np.asarray(max_velocity, dtype=np.float64)
        # Every task ends with the action-rate term, weight 0 unless ``reward_weights`` sets one.
        defaults = {**self.default_weights(), "action_rate": 0.0}
        self.weights = merge_weights(defaults, reward_weights, self.name.value)
        self.terms = {**self.reward_terms(), "action_rate": _action_rate}

    @staticmethod
    @abstractmethod
    def default_weights() -> dict[str, float]:
        """Reward weights by term name, in the order the terms are summed."""

    @abstractmethod
    def reward_terms(self) -> dict[str, RewardTerm]:
        """The unweighted reward terms, in the order of `default_weights`."""

    @abstractmethod
    def reset(self, rng: np.random.Generator, position_w: FloatArray, yaw: float) -> None:
        """A new episode from the robot's start pose; all randomness from ``rng``."""

    @abstractmethod
    def command(self, t: float, position_w: FloatArray, yaw: float) -> FloatArray:
        """(3,) the body twist the task asks for now."""

    def observation(self, t: float, position_w: FloatArray, yaw: float) -> FloatArray:
        """The task's observation entries, concatenated (`obs_entries`)."""
        return np.zeros(0)

    def bind(self, sim: RobotSim) -> None:  # noqa: B027 (optional hook, empty by default)
        """Gives the task the simulated scene it reads (the kick task's ball)."""

    def update(self, state: StepState) -> None:  # noqa: B027 (optional hook, empty by default)
        """Advances the task after a step (waypoints reached...), before its terms are read."""

    def success(self) -> bool:
        """True when the task is accomplished and the episode ends."""
        return False


class SpeedTask(Task):
    """Walk forward as fast as possible without falling (the seed's headline figure)."""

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
            "forward": _forward,
            "lateral": _lateral,
            "turn": _turn,
            "energy": _energy,
            "alive": _alive,
            "fall": _fall,
        }

    def reset(self, rng: np.random.Generator, position_w: FloatArray, yaw: float) -> None:
        pass

    def command(self, t: float, position_w: FloatArray, yaw: float) -> FloatArray:
        return np.array([self.max_velocity[0], 0.0, 0.0])


@dataclass(frozen=True)
class Command:
    """One command of a program: from ``t`` on, ask for ``twist`` (a ``kind`` of command)."""

    t: float
    twist: tuple[float, float, float]
    kind: str


#: Kinds of command a tracking program draws, each once per block of six, in random order.
COMMAND_KINDS = (
    ("straight", 1),
    ("sideways", 1),
    ("arc", 1),
    ("turn", 1),
    ("slow", 1),
    ("zero", 1),
)


def draw_command(
    rng: np.random.Generator, ranges: CommandRanges, kind: str
) -> tuple[float, float, float]:
    """A random body twist of the given kind within ``ranges``."""
    sign = float(rng.choice([-1.0, 1.0]))
    if kind == "straight":
        return (
            float(rng.uniform(0.4, 1.0)) * ranges.vx_mps * (1.0 if rng.random() < 0.8 else -1.0),
            0.0,
            0.0,
        )
    if kind == "sideways":
        return (0.0, sign * float(rng.uniform(0.4, 1.0)) * ranges.vy_mps, 0.0)
    if kind == "arc":
        return (
            float(rng.uniform(0.4, 1.0)) * ranges.vx_mps,
            0.0,
            sign * float(rng.uniform(0.3, 0.8)) * ranges.omega_radps,
        )
    if kind == "turn":
        return (0.0, 0.0, sign * float(rng.uniform(0.4, 1.0)) * ranges.omega_radps)
    if kind == "slow":
        angle = float(rng.uniform(-math.pi, math.pi))
        speed = float(rng.uniform(0.3, 1.0)) * ranges.slow_mps
        return (speed * math.cos(angle), 0.5 * speed * math.sin(angle), 0.0)
    return (0.0, 0.0, 0.0)


class TrackTask(Task):
    """Follow a program of body-twist commands that change at random instants."""

    name = TaskName.TRACK
    obs_entries = (("command", 3),)
    #: Spread of the tracking rewards: m/s for the linear and rad/s for the angular error.
    sigma_lin = 0.02
    sigma_ang = 0.15

    @staticmethod
    def default_weights() -> dict[str, float]:
        return {
            "track_lin": 1.0,
            "track_ang": 0.5,
            "energy": 0.02,
            "alive": 0.0,
            "fall": 5.0,
        }

    def reward_terms(self) -> dict[str, RewardTerm]:
        def track_lin(s: StepState, c: FloatArray) -> float:
            return tracking(
                math.hypot(s.velocity_b[0] - c[0], s.velocity_b[1] - c[1]), self.sigma_lin
            )

        def track_ang(s: StepState, c: FloatArray) -> float:
            return tracking(float(s.velocity_b[2] - c[2]), self.sigma_ang)

        return {
            "track_lin": track_lin,
            "track_ang": track_ang,
            "energy": _energy,
            "alive": _alive,
            "fall": _fall,
        }

    def reset(
        self, rng: np.random.Generator, position_w: FloatArray, yaw: float, horizon_s: float = 600.0
    ) -> None:
        kinds = [k for k, _ in COMMAND_KINDS]
        program: list[Command] = []
        t = 0.0
        block: list[str] = []
        while t < horizon_s:
            # Every kind once per block, in random order: each episode sees them all early on.
            if not block:
                block = [str(k) for k in rng.permutation(kinds)]
            kind = block.pop()
            program.append(Command(t, draw_command(rng, self.ranges, kind), kind))
            t += float(rng.uniform(*self.ranges.hold_s))
        self.program = program
        self._starts = [c.t for c in program]

    def current(self, t: float) -> Command:
        """The command in force at time ``t`` (from the episode's start)."""
        i = int(np.searchsorted(self._starts, t, side="right")) - 1
        return self.program[max(i, 0)]

    def command(self, t: float, position_w: FloatArray, yaw: float) -> FloatArray:
        return np.array(self.current(t).twist)

    def observation(self, t: float, position_w: FloatArray, yaw: float) -> FloatArray:
        return self.command(t, position_w, yaw)


def _heading_frame(vector_w: FloatArray, yaw: float) -> FloatArray:
    """A world-frame (x, y) vector in the heading frame of ``yaw``."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([c * vector_w[0] + s * vector_w[1], -s * vector_w[0] + c * vector_w[1]])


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
        def progress(s: StepState, c: FloatArray) -> float:
            return self._progress

        def reached(s: StepState, c: FloatArray) -> float:
            return self._reached_now

        return {
            "progress": progress,
            "reached": reached,
            "energy": _energy,
            "alive": _alive,
            "fall": _fall,
        }

    def reset(self, rng: np.random.Generator, position_w: FloatArray, yaw: float) -> None:
        points = []
        p, heading = np.asarray(position_w, dtype=np.float64)[:2].copy(), yaw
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

    def waypoint_b(self, position_w: FloatArray, yaw: float) -> FloatArray:
        """(2,) the current waypoint in the trunk's heading frame, m (zero when all are done)."""
        if self.index >= len(self.waypoints):
            return np.zeros(2)
        return _heading_frame(self.waypoints[self.index] - position_w[:2], yaw)

    def command(self, t: float, position_w: FloatArray, yaw: float) -> FloatArray:
        bx, by = self.waypoint_b(position_w, yaw)
        if bx == 0.0 and by == 0.0:
            return np.zeros(3)
        bearing = math.atan2(by, bx)
        vx = self.ranges.vx_mps * max(0.0, math.cos(bearing))
        omega = float(
            np.clip(self.pursuit_gain * bearing, -self.ranges.omega_radps, self.ranges.omega_radps)
        )
        return np.array([vx, 0.0, omega])

    def observation(self, t: float, position_w: FloatArray, yaw: float) -> FloatArray:
        return np.concatenate([self.waypoint_b(position_w, yaw), self.command(t, position_w, yaw)])

    def update(self, state: StepState) -> None:
        distance = self._to_target(state.position_w)
        self._progress = (self._distance - distance) / state.dt
        self._reached_now = 0.0
        if self.index < len(self.waypoints) and distance < self.ranges.waypoint_radius_m:
            self.index += 1
            self._reached_now = 1.0
            distance = self._to_target(state.position_w)
        self._distance = distance

    def success(self) -> bool:
        return self.index >= len(self.waypoints)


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
        self, ranges: CommandRanges, reward_weights: dict[str, float], max_velocity: FloatArray
    ) -> None:
        super().__init__(ranges, reward_weights, max_velocity)
        self._sim: RobotSim | None = None
        self.ball0 = np.zeros(2)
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
        def ball_progress(s: StepState, c: FloatArray) -> float:
            return self._gain

        def approach(s: StepState, c: FloatArray) -> float:
            return self._approach

        def goal(s: StepState, c: FloatArray) -> float:
            return 1.0 if self.success() else 0.0

        return {
            "ball_progress": ball_progress,
            "approach": approach,
            "goal": goal,
            "energy": _energy,
            "alive": _alive,
            "fall": _fall,
        }

    def bind(self, sim: RobotSim) -> None:
        if not sim.has_ball:
            raise ConfigError("the kick task needs a scene with the ball (MjcfOptions(ball=True))")
        self._sim = sim

    def _ball(self) -> FloatArray:
        assert self._sim is not None, "KickTask.bind(sim) first"
        return self._sim.ball_position()[:2]

    def reset(self, rng: np.random.Generator, position_w: FloatArray, yaw: float) -> None:
        assert self._sim is not None, "KickTask.bind(sim) first"
        distance = float(rng.uniform(0.3, 0.6))
        bearing = yaw + float(rng.uniform(-math.pi / 6, math.pi / 6))
        ball = np.asarray(position_w[:2]) + distance * np.array(
            [math.cos(bearing), math.sin(bearing)]
        )
        self._sim.place_ball(ball)
        goal = yaw + float(rng.uniform(-math.pi / 2, math.pi / 2))
        self.ball0 = ball.copy()
        self.goal = np.array([math.cos(goal), math.sin(goal)])
        self._along = 0.0
        self._gain = 0.0
        self._approach = 0.0
        self._distance = float(np.linalg.norm(self.approach_point() - position_w[:2]))

    def approach_point(self) -> FloatArray:
        """(2,) where the trunk should stand for a dive kick toward the goal, world, m."""
        spot = BALL_SPOTS[MotionState.DIVE_KICK][0]
        return self._ball() - spot * self.goal

    def ball_moved(self) -> tuple[float, float]:
        """(distance along the goal direction, angle off it in degrees) of the ball's travel."""
        d = self._ball() - self.ball0
        along = float(d @ self.goal)
        across = float(d[0] * self.goal[1] - d[1] * self.goal[0])
        return along, math.degrees(math.atan2(abs(across), along)) if along > 0 else 180.0

    def command(self, t: float, position_w: FloatArray, yaw: float) -> FloatArray:
        target = _heading_frame(self.approach_point() - position_w[:2], yaw)
        distance = float(np.hypot(*target))
        if distance < 0.02:
            return np.zeros(3)
        bearing = math.atan2(target[1], target[0])
        goal_b = _heading_frame(self.goal, yaw)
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

    def observation(self, t: float, position_w: FloatArray, yaw: float) -> FloatArray:
        assert self._sim is not None
        ball_b = _heading_frame(self._ball() - position_w[:2], yaw)
        velocity_b = _heading_frame(self._sim.ball_velocity()[:2], yaw)
        return np.concatenate(
            [ball_b, velocity_b, _heading_frame(self.goal, yaw), self.command(t, position_w, yaw)]
        )

    def update(self, state: StepState) -> None:
        along, _ = self.ball_moved()
        self._gain = (along - self._along) / state.dt
        self._along = along
        distance = float(np.linalg.norm(self.approach_point() - state.position_w[:2]))
        self._approach = (self._distance - distance) / state.dt
        self._distance = distance

    def success(self) -> bool:
        if self._sim is None:
            return False
        along, angle = self.ball_moved()
        return along >= self.goal_distance_m and angle <= self.goal_cone_deg


TASKS: dict[TaskName, type[Task]] = {
    TaskName.SPEED: SpeedTask,
    TaskName.TRACK: TrackTask,
    TaskName.WAYPOINTS: WaypointsTask,
    TaskName.KICK: KickTask,
}


def make_task(
    name: TaskName,
    ranges: CommandRanges,
    reward_weights: dict[str, float],
    max_velocity: FloatArray,
) -> Task:
    """The task called ``name``."""
    return TASKS[name](ranges, reward_weights, max_velocity)

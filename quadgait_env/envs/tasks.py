"""The tasks: what the robot is asked to do, their commands, observations and reward terms.

- `SpeedTask` (``QuadGait-Speed-v0``): walk forward as fast as possible without falling.
- `TrackTask` (``QuadGait-Track-v0``): follow a program of body-twist commands that change at
  random instants: straight, sideways, arcs, turns in place, slow and zero commands.
- `WaypointsTask` (``QuadGait-Waypoints-v0``): reach a sequence of random waypoints.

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

__all__ = ["TASKS", "SpeedTask", "Task", "TrackTask", "WaypointsTask", "make_task"]

FloatArray = npt.NDArray[np.float64]


def _forward(s: StepState, c: FloatArray) -> float:
    return float(s.velocity_b[0])


def _lateral(s: StepState, c: FloatArray) -> float:
    return -abs(float(s.velocity_b[1]))


def _turn(s: StepState, c: FloatArray) -> float:
    return -abs(float(s.velocity_b[2]))


def _energy(s: StepState, c: FloatArray) -> float:
    return -s.power_w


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
        self.weights = merge_weights(self.default_weights(), reward_weights, self.name.value)
        self.terms = self.reward_terms()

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
        return {"track_lin": 1.0, "track_ang": 0.5, "energy": 0.02, "alive": 0.0, "fall": 5.0}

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


class WaypointsTask(Task):
    """Reach a sequence of random waypoints; the agent requests the arcs."""

    name = TaskName.WAYPOINTS
    obs_entries = (("waypoint_b", 2), ("command", 3))
    n_waypoints = 5
    #: Pure-pursuit gain from bearing (rad) to turning rate (rad/s per rad).
    pursuit_gain = 1.5

    @staticmethod
    def default_weights() -> dict[str, float]:
        return {"progress": 10.0, "reached": 2.0, "energy": 0.02, "alive": 0.0, "fall": 5.0}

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
        dx, dy = self.waypoints[self.index] - position_w[:2]
        c, s = math.cos(yaw), math.sin(yaw)
        return np.array([c * dx + s * dy, -s * dx + c * dy])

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


TASKS: dict[TaskName, type[Task]] = {
    TaskName.SPEED: SpeedTask,
    TaskName.TRACK: TrackTask,
    TaskName.WAYPOINTS: WaypointsTask,
}


def make_task(
    name: TaskName,
    ranges: CommandRanges,
    reward_weights: dict[str, float],
    max_velocity: FloatArray,
) -> Task:
    """The task called ``name``."""
    return TASKS[name](ranges, reward_weights, max_velocity)

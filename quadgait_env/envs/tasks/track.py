"""`TrackTask` (``QuadGait-Track-v0``): follow a program of body-twist commands that change at
random instants: straight, fast (up to the trot's limit), sideways, arcs, turns in place, slow
and zero commands.

Tracking is scored over a window of one gait cycle (the cycle time in force: a sway or a stride
is periodic in it, whatever the gait): the error is that of the mean trunk twist over the window
against the mean command, i.e. of the integrated command path, so a crawl's in-cycle sway is not
counted as error while drifting off the commanded path is. The per-step terms (``track_lin``,
``track_ang``: the instantaneous error) remain, with weight 0 by default, and the reports keep
the per-step RMSE.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from quadgait_env.envs.commands import TRACK_COMMAND_KINDS, CommandRanges
from quadgait_env.envs.config import TaskName
from quadgait_env.envs.rewards import RewardTerm, StepState, tracking
from quadgait_env.envs.robot import RobotSim
from quadgait_env.envs.tasks.base import Task, alive, fall

__all__ = ["COMMAND_KINDS", "Command", "TrackTask", "draw_command"]

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Command:
    """One command of a program: from ``t`` on, ask for ``twist`` (a ``kind`` of command)."""

    t: float
    twist: tuple[float, float, float]
    kind: str


#: Kinds of command a tracking program draws (those of ``command_ranges.kinds``), each once per
#: block, in random order; (kind, weight) pairs, all weights 1.
COMMAND_KINDS = tuple((kind, 1) for kind in TRACK_COMMAND_KINDS)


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
    if kind == "fast":
        return (float(rng.uniform(0.6, 1.0)) * ranges.fast_mps, 0.0, 0.0)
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
    #: Spread of the tracking rewards: m/s for the linear (the robot's ``track_sigma_mps``;
    #: the ERS-210's here) and rad/s for the angular error.
    sigma_lin = 0.02
    sigma_ang = 0.15
    #: Length of the command program drawn at each reset, s.
    horizon_s = 600.0

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.sigma_lin = self.scales.track_sigma_mps
        self._clear_window()

    @staticmethod
    def default_weights() -> dict[str, float]:
        # Energy at 0.1 per watt (ERS-210; per power scale on other robots): the crawl's 0.6 W
        # against the trot's 1.9 W is worth 0.13 per step, so that a gait's cost competes with
        # its tracking (at 0.02 it barely counted).
        return {
            "track_lin_window": 1.0,
            "track_ang_window": 0.5,
            "track_lin": 0.0,
            "track_ang": 0.0,
            "energy": 0.1,
            "alive": 0.0,
            "fall": 5.0,
        }

    def reward_terms(self) -> dict[str, RewardTerm]:
        return {
            "track_lin_window": self.track_lin_window,
            "track_ang_window": self.track_ang_window,
            "track_lin": self.track_lin,
            "track_ang": self.track_ang,
            "energy": self.energy,
            "alive": alive,
            "fall": fall,
        }

    def _clear_window(self) -> None:
        self._window: deque[tuple[float, float, float, float]] = deque()
        self._window_sum = [0.0, 0.0, 0.0, 0.0]  # Σ dt, Σ dt·(v − c) per component

    def update(self, sim: RobotSim, state: StepState) -> None:
        """Adds the step's twist error to the tracking window and drops what fell out of it (the
        window is the gait cycle in force, ``state.cycle_s``)."""
        c = self.current(state.t - state.dt).twist
        v = state.velocity_b
        entry = (
            state.dt,
            state.dt * (v[0] - c[0]),
            state.dt * (v[1] - c[1]),
            state.dt * (v[2] - c[2]),
        )
        window, total = self._window, self._window_sum
        window.append(entry)
        for k in range(4):
            total[k] += entry[k]
        while total[0] - window[0][0] >= state.cycle_s - 1e-9:
            old = window.popleft()
            for k in range(4):
                total[k] -= old[k]

    def window_error(self) -> tuple[float, float, float]:
        """The mean twist error (vx, vy, ω) over the tracking window (0 before the first step)."""
        dt, ex, ey, ew = self._window_sum
        if dt <= 0.0:
            return (0.0, 0.0, 0.0)
        return (ex / dt, ey / dt, ew / dt)

    def track_lin_window(self, s: StepState, c: FloatArray) -> float:
        """Gaussian score (`sigma_lin`) of the mean linear velocity error over the window."""
        ex, ey, _ = self.window_error()
        return tracking(math.hypot(ex, ey), self.sigma_lin)

    def track_ang_window(self, s: StepState, c: FloatArray) -> float:
        """Gaussian score (`sigma_ang`) of the mean turning-rate error over the window."""
        return tracking(self.window_error()[2], self.sigma_ang)

    def track_lin(self, s: StepState, c: FloatArray) -> float:
        """Gaussian score of the linear velocity error (`sigma_lin`)."""
        return tracking(math.hypot(s.velocity_b[0] - c[0], s.velocity_b[1] - c[1]), self.sigma_lin)

    def track_ang(self, s: StepState, c: FloatArray) -> float:
        """Gaussian score of the turning-rate error (`sigma_ang`)."""
        return tracking(float(s.velocity_b[2] - c[2]), self.sigma_ang)

    def reset(self, sim: RobotSim, rng: np.random.Generator) -> None:
        kinds = list(self.ranges.kinds)  # in `COMMAND_KINDS`' order (`CommandRanges`)
        held = self.ranges.held_twist
        program: list[Command] = [] if held is None else [Command(0.0, held, "held")]
        t = 0.0
        block: list[str] = []
        while held is None and t < self.horizon_s:
            # Every kind once per block, in random order: each episode sees them all early on.
            if not block:
                block = [str(k) for k in rng.permutation(kinds)]
            kind = block.pop()
            program.append(Command(t, draw_command(rng, self.ranges, kind), kind))
            t += float(rng.uniform(*self.ranges.hold_s))
        self.program = program
        self._starts = [c.t for c in program]
        self._clear_window()

    def current(self, t: float) -> Command:
        """The command in force at time ``t`` (from the episode's start)."""
        i = int(np.searchsorted(self._starts, t, side="right")) - 1
        return self.program[max(i, 0)]

    def command(self, sim: RobotSim, t: float) -> FloatArray:
        return np.array(self.current(t).twist)

    def observation(self, sim: RobotSim, t: float) -> dict[str, FloatArray]:
        return {"command": self.command(sim, t)}

    def info(self, sim: RobotSim, t: float) -> dict[str, Any]:
        return {"command_kind": self.current(t).kind, "window_error": self.window_error()}

"""The tasks, one module each: what the robot is asked to do.

- `SpeedTask` (``QuadGait-Speed-v0``): walk forward as fast as possible without falling.
- `TrackTask` (``QuadGait-Track-v0``): follow a program of body-twist commands.
- `WaypointsTask` (``QuadGait-Waypoints-v0``): reach a sequence of random waypoints.
- `KickTask` (``QuadGait-Kick-v0``): walk to a ball and kick it toward a goal direction.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import numpy.typing as npt

from quadgait_env.envs.config import CommandRanges, TaskName
from quadgait_env.envs.tasks.base import Task
from quadgait_env.envs.tasks.kick import KickTask
from quadgait_env.envs.tasks.speed import SpeedTask
from quadgait_env.envs.tasks.track import COMMAND_KINDS, Command, TrackTask, draw_command
from quadgait_env.envs.tasks.waypoints import WaypointsTask
from quadgait_env.robots import EnvScales

__all__ = [
    "COMMAND_KINDS",
    "TASKS",
    "Command",
    "KickTask",
    "SpeedTask",
    "Task",
    "TrackTask",
    "WaypointsTask",
    "draw_command",
    "make_task",
]

TASKS: dict[TaskName, type[Task]] = {
    TaskName.SPEED: SpeedTask,
    TaskName.TRACK: TrackTask,
    TaskName.WAYPOINTS: WaypointsTask,
    TaskName.KICK: KickTask,
}


def make_task(
    name: TaskName,
    ranges: CommandRanges,
    reward_weights: Mapping[str, float],
    max_velocity: npt.NDArray[np.float64],
    scales: EnvScales | None = None,
) -> Task:
    """The task called ``name`` (``scales``: the robot's, default the ERS-210's)."""
    return TASKS[name](ranges, dict(reward_weights), max_velocity, scales)

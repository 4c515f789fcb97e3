"""The MuJoCo / Gymnasium side: the simulated robot, the walker driving it, the environments.

Importing this package picks a headless OpenGL backend for MuJoCo's renderer when none is set
and there is no display (`quadgait_env.gl`), before MuJoCo is loaded.
"""

from __future__ import annotations

from quadgait_env.gl import select_gl_backend

select_gl_backend()

from quadgait_env.envs.actions import ActionLayout, DecodedAction  # noqa: E402
from quadgait_env.envs.config import ActionMode, CommandRanges, EnvConfig, TaskName  # noqa: E402
from quadgait_env.envs.controllers import (  # noqa: E402
    Controller,
    JointsController,
    MotionController,
    WalkerController,
)
from quadgait_env.envs.env import QuadGaitEnv  # noqa: E402
from quadgait_env.envs.robot import RobotSim, SimOptions  # noqa: E402
from quadgait_env.envs.runner import ControlLoop, MotionSim, WalkerSim, WalkerSimOptions  # noqa: E402

__all__ = [
    "ActionLayout",
    "ActionMode",
    "CommandRanges",
    "ControlLoop",
    "Controller",
    "DecodedAction",
    "EnvConfig",
    "JointsController",
    "MotionController",
    "MotionSim",
    "QuadGaitEnv",
    "RobotSim",
    "SimOptions",
    "TaskName",
    "WalkerController",
    "WalkerSim",
    "WalkerSimOptions",
]

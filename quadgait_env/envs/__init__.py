"""The MuJoCo side: the simulated robot and the walker driving it."""

from __future__ import annotations

from quadgait_env.envs.robot import RobotSim, SimOptions
from quadgait_env.envs.runner import WalkerSim, WalkerSimOptions

__all__ = ["RobotSim", "SimOptions", "WalkerSim", "WalkerSimOptions"]

"""quadgait: the Bruce-Lenser-Veloso parametric walk engine driving a MuJoCo quadruped.

Importing this package is cheap and pulls in no MuJoCo, Gymnasium or torch: the walk engine
lives in `quadgait_env.gait` (pure NumPy) and the robot descriptions in `quadgait_env.robots`.
"""

from __future__ import annotations

from quadgait_env.constants import JOINT_NAMES, LEGS
from quadgait_env.errors import ConfigError, QuadGaitError

__all__ = ["JOINT_NAMES", "LEGS", "ConfigError", "QuadGaitError", "__version__"]

__version__ = "0.1.0"

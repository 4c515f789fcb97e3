"""quadgait: the Bruce-Lenser-Veloso parametric walk engine driving a MuJoCo quadruped.

``import quadgait_env`` registers the Gymnasium ids of `ENV_IDS` (``QuadGait-Speed-v0``,
``-Track-v0``, ``-Waypoints-v0``, ``-Kick-v0``, ``-Rough-v0``; at once if Gymnasium is loaded,
else when it is), without loading MuJoCo, Gymnasium or torch itself: the walk engine
(`quadgait_env.gait`) stays pure NumPy.
"""

from __future__ import annotations

from quadgait_env.constants import JOINT_NAMES, LEGS
from quadgait_env.errors import ConfigError, QuadGaitError
from quadgait_env.registration import ENV_IDS, install_registration

__all__ = ["ENV_IDS", "JOINT_NAMES", "LEGS", "ConfigError", "QuadGaitError", "__version__"]

__version__ = "0.1.0"

install_registration()

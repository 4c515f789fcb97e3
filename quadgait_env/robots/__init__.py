"""Robot descriptions: one source of truth per robot for geometry, limits and masses.

Pure Python and NumPy: the walk engine (`quadgait_env.gait`) reads the geometry from here and the
MuJoCo model is generated from the same description.
"""

from __future__ import annotations

from quadgait_env.errors import check_choice
from quadgait_env.robots.ers210 import ERS210, RobotDescription

__all__ = ["ERS210", "ROBOTS", "RobotDescription", "get_robot"]

ROBOTS: dict[str, RobotDescription] = {ERS210.name: ERS210}


def get_robot(name: str) -> RobotDescription:
    """Returns the description of robot ``name``; raises `ConfigError` listing the known ones."""
    check_choice("robot", name, ROBOTS)
    return ROBOTS[name]

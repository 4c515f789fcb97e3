"""Robot descriptions: one source of truth per robot for geometry, limits, masses and scales.

Pure Python and NumPy: the walk engine (`quadgait_env.gait`) reads the geometry from here and the
MuJoCo model is generated from the same description.
"""

from __future__ import annotations

from quadgait_env.errors import check_choice
from quadgait_env.robots.description import EnvScales, RobotDescription, ServoModel
from quadgait_env.robots.ers210 import ERS210
from quadgait_env.robots.go1 import GO1

__all__ = ["ERS210", "GO1", "ROBOTS", "EnvScales", "RobotDescription", "ServoModel", "get_robot"]

#: The known robots by name.
ROBOTS: dict[str, RobotDescription] = {ERS210.name: ERS210, GO1.name: GO1}


def get_robot(name: str) -> RobotDescription:
    """Returns the description of robot ``name``; raises `ConfigError` listing the known ones."""
    check_choice("robot", name, ROBOTS)
    return ROBOTS[name]

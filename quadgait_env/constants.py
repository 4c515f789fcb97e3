"""Names shared by every layer: leg order, joint order, MuJoCo names.

One leg order everywhere: ``LF, RF, LH, RH`` (left-front, right-front, left-hind, right-hind);
per leg the joints in chain order ``rotator, elevator, knee``.
"""

from __future__ import annotations

from typing import Final

from quadgait_env.errors import check_choice

__all__ = [
    "GRAVITY",
    "JOINT_NAMES",
    "LEGS",
    "LEG_JOINTS",
    "NECK_JOINTS",
    "N_LEGS",
    "N_LEG_JOINTS",
    "leg_index",
]

#: Standard gravity, m/s² (the MuJoCo models' and the G-sensor's scale).
GRAVITY: Final = 9.81
LEGS: Final[tuple[str, str, str, str]] = ("LF", "RF", "LH", "RH")
LEG_JOINTS: Final[tuple[str, str, str]] = ("rotator", "elevator", "knee")
NECK_JOINTS: Final[tuple[str, str, str]] = ("neck_tilt", "neck_pan", "neck_roll")
N_LEGS: Final = len(LEGS)
N_LEG_JOINTS: Final = N_LEGS * len(LEG_JOINTS)
#: The 12 leg joint (and actuator) names in the order of every joint vector.
JOINT_NAMES: Final[tuple[str, ...]] = tuple(f"{leg}_{j}" for leg in LEGS for j in LEG_JOINTS)


def leg_index(name: str) -> int:
    """Index of a leg in `LEGS`; raises `ConfigError` naming the allowed legs otherwise."""
    check_choice("leg", name, LEGS)
    return LEGS.index(name)

"""The robots' kicks and get-ups as `KeyframeMotion`s, built from the tables under `robots/`.

A table's rows are played from the pose the robot is in; each motion then returns to the stand
pose (`RETURN_S`) and holds it (a get-up `GETUP_HOLD_S`, a kick `KICK_HOLD_S`). The right-hand
motions are the left-hand ones mirrored, so the robot's two sides behave alike.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Final

from quadgait_env.errors import ConfigError
from quadgait_env.gait.motion.graph import MotionState
from quadgait_env.gait.motion.keyframes import Keyframe, KeyframeMotion, mirrored
from quadgait_env.robots import ers210_motions
from quadgait_env.robots.ers210_motions import KeyframeTable

__all__ = [
    "BALL_SPOTS",
    "GETUP_HOLD_S",
    "KICK_DIRECTIONS_DEG",
    "KICK_HOLD_S",
    "RETURN_S",
    "default_motions",
]

#: The return to the stand pose at the end of a motion, and the holds there, s.
RETURN_S: Final = 0.4
GETUP_HOLD_S: Final = 0.1
KICK_HOLD_S: Final = 0.3

#: Where each kick expects the ball (ERS-210): its centre in the trunk's heading frame,
#: relative to the trunk origin of the robot standing, m.
BALL_SPOTS: Final[Mapping[MotionState, tuple[float, float]]] = {
    MotionState(name): spot for name, spot in ers210_motions.BALL_SPOTS.items()
}
#: The direction each kick sends the ball, degrees from the robot's heading (left positive).
KICK_DIRECTIONS_DEG: Final[Mapping[MotionState, float]] = {
    MotionState(name): angle for name, angle in ers210_motions.KICK_DIRECTIONS_DEG.items()
}

#: Robots that have keyframe motions (kicks, get-ups).
ROBOTS_WITH_MOTIONS: Final = ("ers210",)


def _motion(
    table: KeyframeTable, hold_s: float, max_tilt_deg: float = 0.0, ends_fallen: bool = False
) -> KeyframeMotion:
    frames = [Keyframe.degrees(d, legs, neck) for d, legs, neck in table]
    frames += [Keyframe(RETURN_S), Keyframe(hold_s)]
    return KeyframeMotion(tuple(frames), max_tilt_deg=max_tilt_deg, ends_fallen=ends_fallen)


def default_motions(robot: str = "ers210") -> dict[MotionState, KeyframeMotion]:
    """The kicks and get-ups of ``robot`` (only ``"ers210"`` has them)."""
    if robot not in ROBOTS_WITH_MOTIONS:
        raise ConfigError(
            f"no keyframe motions for robot {robot!r}; allowed: {list(ROBOTS_WITH_MOTIONS)}"
        )
    t = ers210_motions
    getup_left = _motion(t.GETUP_LEFT, GETUP_HOLD_S, max_tilt_deg=180.0)
    head_left = _motion(t.HEAD_KICK_LEFT, KICK_HOLD_S, max_tilt_deg=60.0)
    return {
        MotionState.GETUP_LEFT: getup_left,
        MotionState.GETUP_RIGHT: mirrored(getup_left),
        MotionState.GETUP_FRONT: _motion(t.GETUP_FRONT, GETUP_HOLD_S, max_tilt_deg=180.0),
        MotionState.GETUP_BACK: _motion(t.GETUP_BACK, GETUP_HOLD_S, max_tilt_deg=180.0),
        MotionState.HEAD_KICK_LEFT: head_left,
        MotionState.HEAD_KICK_RIGHT: mirrored(head_left),
        MotionState.DIVE_KICK: _motion(t.DIVE_KICK, KICK_HOLD_S, max_tilt_deg=80.0),
    }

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
    "MOTION_TABLES",
    "RETURN_S",
    "default_motions",
    "motion_of",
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


#: Each tabled motion: its table in `quadgait_env.robots.ers210_motions`, its hold at the stand
#: pose, the trunk tilt it may reach on purpose, and the state its mirror image plays. (The head
#: kick's lean and its swing read up to 66° on the G-sensor, 56° at the median, over 48 kicks in
#: a row from a walk: at 60° the detector called one kick in five a fall. The table tuned on
#: 2026-12-22, searched to stay 5° inside this allowance, reads up to 64° over 30 in a row.)
MOTION_TABLES: Final[Mapping[MotionState, tuple[str, float, float, MotionState | None]]] = {
    MotionState.GETUP_LEFT: ("GETUP_LEFT", GETUP_HOLD_S, 180.0, MotionState.GETUP_RIGHT),
    MotionState.GETUP_FRONT: ("GETUP_FRONT", GETUP_HOLD_S, 180.0, None),
    MotionState.GETUP_BACK: ("GETUP_BACK", GETUP_HOLD_S, 180.0, None),
    MotionState.HEAD_KICK_LEFT: ("HEAD_KICK_LEFT", KICK_HOLD_S, 75.0, MotionState.HEAD_KICK_RIGHT),
    MotionState.DIVE_KICK: ("DIVE_KICK", KICK_HOLD_S, 80.0, None),
}


def motion_of(state: MotionState, table: KeyframeTable) -> dict[MotionState, KeyframeMotion]:
    """The engine's motion of a tabled ``state`` (`MOTION_TABLES`) played from ``table``, with
    its mirror image where it has one: what `default_motions` holds for the shipped tables, and
    what a keyframe search (``benchmarks/tune_motions.py``) tries."""
    if state not in MOTION_TABLES:
        raise ConfigError(
            f"{state.value!r} is not a tabled motion; allowed: {[s.value for s in MOTION_TABLES]}"
        )
    _, hold_s, max_tilt_deg, mirror = MOTION_TABLES[state]
    frames = [Keyframe.degrees(d, legs, neck) for d, legs, neck in table]
    frames += [Keyframe(RETURN_S), Keyframe(hold_s)]
    motion = KeyframeMotion(tuple(frames), max_tilt_deg=max_tilt_deg)
    return {state: motion} if mirror is None else {state: motion, mirror: mirrored(motion)}


def default_motions(robot: str = "ers210") -> dict[MotionState, KeyframeMotion]:
    """The kicks and get-ups of ``robot`` (only ``"ers210"`` has them)."""
    if robot not in ROBOTS_WITH_MOTIONS:
        raise ConfigError(
            f"no keyframe motions for robot {robot!r}; allowed: {list(ROBOTS_WITH_MOTIONS)}"
        )
    motions: dict[MotionState, KeyframeMotion] = {}
    for state, (name, *_) in MOTION_TABLES.items():
        motions.update(motion_of(state, getattr(ers210_motions, name)))
    return motions

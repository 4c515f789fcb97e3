"""The seed's motion state system (§2.4): graph, keyframe motions, fall detector, engine.

- `graph`: the states, the graph's edges and shortest-route routing.
- `keyframes`: procedural keyframe motions and their minimum-jerk player.
- `fall_detector`: the G-sensor fall detector.
- `library`: the robots' kicks and get-ups, built from the tables under `robots/`.
- `stop`: walk → stand as the seed stops.
- `engine`: `MotionEngine`, one handler per state family.
"""

from __future__ import annotations

from quadgait_env.gait.motion.engine import MotionEngine
from quadgait_env.gait.motion.fall_detector import FallDetector, FallDetectorConfig
from quadgait_env.gait.motion.graph import (
    MOTION_GRAPH,
    REQUESTABLE_STATES,
    FallSide,
    MotionState,
    shortest_route,
    states_reachable_from,
)
from quadgait_env.gait.motion.keyframes import (
    Keyframe,
    KeyframeMotion,
    KeyframePlayer,
    mirror_keyframe,
)
from quadgait_env.gait.motion.library import (
    BALL_SPOTS,
    KICK_DIRECTIONS_DEG,
    ROBOTS_WITH_MOTIONS,
    default_motions,
)
from quadgait_env.gait.motion.stop import StopPhase, StopSequence
from quadgait_env.gait.motion.types import MotionConfig, MotionCounters, MotionOutput

__all__ = [
    "BALL_SPOTS",
    "KICK_DIRECTIONS_DEG",
    "MOTION_GRAPH",
    "REQUESTABLE_STATES",
    "ROBOTS_WITH_MOTIONS",
    "FallDetector",
    "FallDetectorConfig",
    "FallSide",
    "Keyframe",
    "KeyframeMotion",
    "KeyframePlayer",
    "MotionConfig",
    "MotionCounters",
    "MotionEngine",
    "MotionOutput",
    "MotionState",
    "StopPhase",
    "StopSequence",
    "default_motions",
    "mirror_keyframe",
    "shortest_route",
    "states_reachable_from",
]

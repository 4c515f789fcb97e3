"""The motion engine's settings, counters and per-tick output."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from quadgait_env.errors import ConfigError, as_vector, check_in_range
from quadgait_env.gait.motion.fall_detector import FallDetectorConfig
from quadgait_env.gait.motion.graph import MotionState, as_state
from quadgait_env.gait.motion.keyframes import KeyframeMotion
from quadgait_env.gait.walker import WalkerOutput

__all__ = ["MotionConfig", "MotionCounters", "MotionOutput"]

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class MotionConfig:
    """Settings of the motion engine (the servo speed is the robot's: `servo_speed_max`).

    Attributes:
        motions: the keyframe motion of each procedural state (kicks and get-ups).
        detector: the fall detector's settings.
        stand_neck_rad: (3,) neck tilt, pan, roll while standing and walking.
        stand_blend_s: the blend from the walker's last targets (or a fall's) to the stand pose
            (none after a kick or a get-up, which end on it).
        fallen_settle_s: a fallen robot waits until it has been at rest this long (the side it
            lies on known), servos holding, before its get-up starts...
        fallen_wait_max_s: ... but no longer than this after the fall. A robot shoved hard
            still rolls for a second or more (at 0.6 s the robot was not yet at rest in 107
            of 113 get-ups of 100 standard pushes); a get-up started on a rolling robot
            mostly fails and must be played again (100 shoves of 4–7 body weights,
            `benchmarks/motion_figures.py --push hard`: walking within 5 s 39 % at 0.6 s,
            45 % at 1.2 s, 58 % at 1.5 s and at 1.8 s; the standard pushes 94–95 % at each).
        stop_timeout_cycles: walk → stand waits at most this many cycles for the feet to come
            back to the neutral stance.
        detect_falls: False turns the G-sensor's fall handling off.
    """

    motions: Mapping[MotionState, KeyframeMotion] = field(default_factory=dict)
    detector: FallDetectorConfig = field(default_factory=FallDetectorConfig)
    stand_neck_rad: tuple[float, float, float] = (0.0, 0.0, 0.0)
    stand_blend_s: float = 0.2
    fallen_settle_s: float = 0.1
    fallen_wait_max_s: float = 1.5
    stop_timeout_cycles: float = 3.0
    detect_falls: bool = True

    def __post_init__(self) -> None:
        check_in_range("stand_blend_s", self.stand_blend_s, 1e-3, 10.0)
        check_in_range("fallen_settle_s", self.fallen_settle_s, 0.0, 10.0)
        check_in_range("fallen_wait_max_s", self.fallen_wait_max_s, 0.0, 30.0)
        check_in_range("stop_timeout_cycles", self.stop_timeout_cycles, 0.5, 100.0)
        as_vector("stand_neck_rad", self.stand_neck_rad, 3)
        for state, motion in self.motions.items():
            as_state(state)
            if not isinstance(motion, KeyframeMotion):
                raise ConfigError(
                    f"motion of {state!r} must be a KeyframeMotion, got {type(motion).__name__}"
                )


class MotionCounters(NamedTuple):
    """Running totals since `MotionEngine.reset`.

    Attributes:
        switches: state changes.
        falls: falls detected.
        recoveries: get-ups that ended standing.
        getup_retries: get-ups that ended still fallen (the engine tries again).
        kicks: kick motions completed.
        rate_limited: joint-ticks whose target change the engine limited to the servo speed.
    """

    switches: int = 0
    falls: int = 0
    recoveries: int = 0
    getup_retries: int = 0
    kicks: int = 0
    rate_limited: int = 0


class MotionOutput(NamedTuple):
    """What one tick of the motion engine produces.

    Attributes:
        t: time, s.
        state: the current state.
        joint_targets: (12,) leg joint targets, rad (LF, RF, LH, RH).
        neck_targets: (3,) neck tilt, pan, roll, rad.
        walker: the walker's output this tick (None outside walk and turn).
        fallen: the fall detector's verdict.
        tilt_deg: the filtered trunk tilt, degrees.
        counters: running totals.
    """

    t: float
    state: MotionState
    joint_targets: FloatArray
    neck_targets: FloatArray
    walker: WalkerOutput | None
    fallen: bool
    tilt_deg: float
    counters: MotionCounters

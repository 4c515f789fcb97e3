"""Procedural keyframe motions (the seed's kicks and get-ups) and their player.

A motion is a sequence of poses joined by minimum-jerk interpolation, played from the pose the
robot is in when it starts, so entering it never makes the targets jump.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from quadgait_env.constants import N_LEG_JOINTS
from quadgait_env.errors import ConfigError, as_vector, check_in_range

__all__ = ["Keyframe", "KeyframeMotion", "KeyframePlayer", "mirror_keyframe", "mirrored"]

FloatArray = npt.NDArray[np.float64]

_DEG = math.pi / 180.0


@dataclass(frozen=True)
class Keyframe:
    """One pose of a procedural motion, reached ``duration_s`` after the previous one.

    Attributes:
        duration_s: time from the previous pose (or from the pose at the motion's start).
        legs: (12,) leg joint targets, rad, `JOINT_NAMES` order; None: the stand pose.
        neck: (3,) neck tilt, pan, roll, rad; None: the stand pose's neck.
    """

    duration_s: float
    legs: FloatArray | None = None
    neck: FloatArray | None = None

    def __post_init__(self) -> None:
        check_in_range("keyframe duration_s", self.duration_s, 1e-3, 30.0)
        if self.legs is not None:
            object.__setattr__(self, "legs", as_vector("keyframe legs", self.legs, N_LEG_JOINTS))
        if self.neck is not None:
            object.__setattr__(self, "neck", as_vector("keyframe neck", self.neck, 3))

    @classmethod
    def degrees(
        cls,
        duration_s: float,
        legs: npt.ArrayLike | None = None,
        neck: npt.ArrayLike | None = None,
    ) -> Keyframe:
        """A keyframe from angles in degrees (legs as a (4, 3) table or 12 numbers)."""
        return cls(
            duration_s,
            None if legs is None else np.asarray(legs, dtype=np.float64).reshape(-1) * _DEG,
            None if neck is None else np.asarray(neck, dtype=np.float64).reshape(-1) * _DEG,
        )


@dataclass(frozen=True)
class KeyframeMotion:
    """A procedural motion: keyframes joined by minimum-jerk interpolation.

    Attributes:
        keyframes: the poses in order; the last one should be the stand pose (``legs=None``)
            for a motion that ends standing.
        max_tilt_deg: the trunk tilt the motion itself may reach: the fall detector does not
            fire below it while the motion runs (a dive kick tilts the trunk on purpose).
        ends_fallen: a get-up that hands over to another (the back's rolls the robot onto a
            side): ending fallen is its plan, not a failed attempt.
    """

    keyframes: tuple[Keyframe, ...]
    max_tilt_deg: float = 0.0
    ends_fallen: bool = False

    def __post_init__(self) -> None:
        if not self.keyframes:
            raise ConfigError("a keyframe motion needs at least one keyframe")
        check_in_range("max_tilt_deg", self.max_tilt_deg, 0.0, 180.0)

    @property
    def duration_s(self) -> float:
        """The whole motion's length, s."""
        return sum(k.duration_s for k in self.keyframes)


class KeyframePlayer:
    """Plays a `KeyframeMotion` from the pose the robot is in when it starts.

    Each segment moves from one pose to the next along ``s(u) = 10u³ − 15u⁴ + 6u⁵`` (zero
    velocity and acceleration at both ends, so the motion is C² and starts from rest at the
    current targets: entering it never jumps).
    """

    def __init__(
        self,
        motion: KeyframeMotion,
        t0: float,
        legs0: FloatArray,
        neck0: FloatArray,
        stand_legs: FloatArray,
        stand_neck: FloatArray,
    ) -> None:
        self.motion = motion
        self.t0 = float(t0)
        poses = [np.concatenate([legs0, neck0])]
        times = [self.t0]
        for k in motion.keyframes:
            legs = stand_legs if k.legs is None else k.legs
            neck = stand_neck if k.neck is None else k.neck
            poses.append(np.concatenate([legs, neck]))
            times.append(times[-1] + k.duration_s)
        self._poses = poses
        self._times = times

    @property
    def end_time(self) -> float:
        """When the last keyframe is reached, s."""
        return self._times[-1]

    def done(self, t: float) -> bool:
        """True once the last keyframe is reached."""
        return t >= self._times[-1] - 1e-9

    def __call__(self, t: float) -> FloatArray:
        """(15,) targets at ``t``: 12 leg joints, then the neck."""
        times = self._times
        if t >= times[-1]:
            return self._poses[-1].copy()
        if t <= times[0]:
            return self._poses[0].copy()
        i = int(np.searchsorted(times, t, side="right")) - 1
        u = (t - times[i]) / (times[i + 1] - times[i])
        s = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)
        a, b = self._poses[i], self._poses[i + 1]
        out: FloatArray = a + (b - a) * s
        return out


def mirror_keyframe(frame: Keyframe) -> Keyframe:
    """The same keyframe for the robot's other side: legs LF<->RF, LH<->RH; pan, roll negated."""
    legs = None
    if frame.legs is not None:
        legs = frame.legs.reshape(4, 3)[[1, 0, 3, 2]].reshape(-1).copy()
    neck = None
    if frame.neck is not None:
        neck = frame.neck * np.array([1.0, -1.0, -1.0])
    return Keyframe(frame.duration_s, legs, neck)


def mirrored(motion: KeyframeMotion) -> KeyframeMotion:
    """The whole motion for the robot's other side (`mirror_keyframe` of every keyframe)."""
    return KeyframeMotion(
        tuple(mirror_keyframe(k) for k in motion.keyframes),
        max_tilt_deg=motion.max_tilt_deg,
        ends_fallen=motion.ends_fallen,
    )

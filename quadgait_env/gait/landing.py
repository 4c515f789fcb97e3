"""Landing where the servos put the foot (`WalkerConfig.land_at_servos`).

The seed keeps a stance foot fixed in the odometry frame at its planned foothold. When the
servo-rate limit held a swing back (a gait change or request re-targeted it too late for the
servos to follow, or a gait planned past its servos), the commanded foot reaches the ground
short of that foothold, and the stance's joint targets then pull it the rest of the way along
the ground: the commanded stance foot is off the planned no-slip foot by what the swing could
not cover, and the foot is dragged.

With the option on, a foot that has just landed keeps the horizontal position where its
commanded joints have put it (forward kinematics of this tick's rate-limited targets, through
the planned trunk pose, sway, height and pitch) and stays there for its stance: the no-slip
guarantee then holds for the commanded joints, and what the servos could not cover becomes a
foothold error instead of a drag. The planned height of the foothold (the ground) is kept: a
foot still a little above it comes down through the first stance ticks, it does not stand in
the air. A foot the servos did follow lands on its planned foothold (to rounding), and one whose
foothold lay out of the leg's reach lands where the clamped IK put it.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from quadgait_env.constants import N_LEGS
from quadgait_env.gait._kernel import OUT
from quadgait_env.gait.kinematics import LegKinematics
from quadgait_env.gait.legs import Legs

__all__ = ["land_at_servos"]


def land_at_servos(
    kin: LegKinematics, legs: Legs, out: npt.NDArray[np.float64], lift: float, pitch: float
) -> None:
    """Moves the feet of the legs that have just landed (`Legs.landed`; `Legs.feet_w`, in
    place) to the horizontal position of the commanded foot, and rewrites their body- and
    odometry-frame feet in the tick's output buffer ``out`` (`_kernel.OUT`), whose joint targets
    (rate-limited), planned pose and sway offset this tick's kernel has filled. ``lift`` is the
    paw radius less the body height and ``pitch`` the trunk pitch: with the pose and offset,
    the frames of `_kernel.tick_kernel`, whose odometry → body map this inverts."""
    commanded = kin.forward(out[OUT["joint_targets"]].reshape(N_LEGS, 3))
    x, y, th = out[OUT["body_pose"]].tolist()
    ox, oy = out[OUT["trunk_offset_b"]].tolist()
    feet_b = out[OUT["feet_b"]].reshape(N_LEGS, 3)
    out_w = out[OUT["feet_w"]].reshape(N_LEGS, 3)
    c, s = math.cos(th), math.sin(th)
    cp, sp = math.cos(pitch), math.sin(pitch)
    for i in legs.landed:
        bx, by, bz = commanded[i].tolist()
        # Body (pitched) frame -> level heading frame -> odometry frame.
        u, v = cp * bx + sp * bz + ox, by + oy
        fx, fy, fz = x + c * u - s * v, y + s * u + c * v, float(legs.feet_w[i, 2])
        legs.feet_w[i, :2] = fx, fy
        out_w[i] = fx, fy, fz
        # The body-frame foot as the kernel maps it (its height the planned one).
        dx, dy = fx - x, fy - y
        lx, lz = c * dx + s * dy - ox, fz + lift
        feet_b[i] = cp * lx - sp * lz, -s * dx + c * dy - oy, sp * lx + cp * lz

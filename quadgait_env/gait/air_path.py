"""The seed's two-segment Hermite air path (§2.2), planned once at lift-off.

The apex sits above the (x, y) midpoint of lift-off and target, raised by the step height; its
velocity is the average velocity needed over the whole air path. (x, y) is C¹ across the apex and
starts and ends with the foot's velocity on the ground; z is *not* continuous in velocity at the
ends: it leaves the ground with a constant pickup velocity and sets down with a constant set-down
velocity, for quick breaking and restoring of contact.

The path is planned in the odometry frame, where a foot on the ground does not move, so its
(x, y) end velocities are zero and the foot lands without slip.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from quadgait_env.errors import QuadGaitError
from quadgait_env.gait.spline import PolySegment, cubic_hermite

__all__ = ["AirPath", "plan_air_path"]

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class AirPath:
    """A planned air path; evaluate it at the swing fraction ``u`` in [0, 1].

    Attributes:
        first, second: the two Hermite segments (time from lift-off, s).
        duration_s: planned air time.
        start_w, apex_w, target_w: (3,) lift-off, apex and target positions, odometry frame.
    """

    first: PolySegment
    second: PolySegment
    duration_s: float
    start_w: FloatArray
    apex_w: FloatArray
    target_w: FloatArray

    def __call__(self, u: float, nu: int = 0) -> FloatArray:
        """Position (``nu=0``) or velocity per second of planned time (1) at fraction ``u``."""
        tau = min(max(u, 0.0), 1.0) * self.duration_s
        seg = self.first if tau <= self.first.t1 else self.second
        return seg(tau, nu)


def plan_air_path(
    start_w: npt.ArrayLike,
    target_w: npt.ArrayLike,
    duration_s: float,
    step_height_m: float,
    lift_velocity_mps: float,
    touchdown_velocity_mps: float,
    start_velocity_w: npt.ArrayLike = (0.0, 0.0),
    end_velocity_w: npt.ArrayLike = (0.0, 0.0),
) -> AirPath:
    """Plans the two-segment air path from ``start_w`` to ``target_w`` (odometry frame, m).

    Args:
        start_w: (3,) lift-off position.
        target_w: (3,) target position.
        duration_s: planned air time (> 0).
        step_height_m: apex height above the mean of the end heights.
        lift_velocity_mps: constant upward z velocity at pickup.
        touchdown_velocity_mps: constant downward z velocity at set-down.
        start_velocity_w: (2,) (x, y) velocity at lift-off (0 for a foot on the ground).
        end_velocity_w: (2,) (x, y) velocity at set-down (0: no slip at touchdown).
    """
    p0 = np.asarray(start_w, dtype=np.float64).reshape(3)
    p1 = np.asarray(target_w, dtype=np.float64).reshape(3)
    if not (np.isfinite(p0).all() and np.isfinite(p1).all()):
        raise QuadGaitError("air path ends must be finite")
    if not np.isfinite(duration_s) or duration_s <= 0.0:
        raise QuadGaitError(f"air path duration must be > 0 s, got {duration_s!r}")
    apex = (p0 + p1) / 2.0
    apex[2] += step_height_m
    v_apex = (p1 - p0) / duration_s
    v0 = np.zeros(3)
    v0[:2] = start_velocity_w
    v0[2] = lift_velocity_mps
    v1 = np.zeros(3)
    v1[:2] = end_velocity_w
    v1[2] = -touchdown_velocity_mps
    half = duration_s / 2.0
    first = cubic_hermite(0.0, half, p0, apex, v0, v_apex)
    second = cubic_hermite(half, half, apex, p1, v_apex, v1)
    return AirPath(first, second, float(duration_s), p0, apex, p1)

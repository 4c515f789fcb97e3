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

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from quadgait_env.errors import QuadGaitError
from quadgait_env.gait.spline import PolySegment, cubic_hermite_fast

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
        return np.array(self.values(u, nu))

    def values(self, u: float, nu: int = 0) -> list[float]:
        """Like calling the path, as a list of floats (the walker's per-tick query)."""
        tau = (0.0 if u < 0.0 else 1.0 if u > 1.0 else u) * self.duration_s
        seg = self.first if tau <= self.first.t1 else self.second
        return seg.values(tau, nu)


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
    p0, p1 = _floats(start_w, 3), _floats(target_w, 3)
    if not all(map(math.isfinite, (*p0, *p1))):
        raise QuadGaitError("air path ends must be finite")
    if not math.isfinite(duration_s) or duration_s <= 0.0:
        raise QuadGaitError(f"air path duration must be > 0 s, got {duration_s!r}")
    apex = [(a + b) / 2.0 for a, b in zip(p0, p1, strict=True)]
    apex[2] += step_height_m
    v_apex = [(b - a) / duration_s for a, b in zip(p0, p1, strict=True)]
    sx, sy = _floats(start_velocity_w, 2)
    ex, ey = _floats(end_velocity_w, 2)
    half = duration_s / 2.0
    first = cubic_hermite_fast(0.0, half, p0, apex, [sx, sy, lift_velocity_mps], v_apex)
    second = cubic_hermite_fast(half, half, apex, p1, v_apex, [ex, ey, -touchdown_velocity_mps])
    return AirPath(first, second, float(duration_s), np.array(p0), np.array(apex), np.array(p1))


def _floats(value: npt.ArrayLike, n: int) -> list[float]:
    """``value`` as ``n`` plain floats. Planned at every lift-off: a flat NumPy vector or a
    sequence of numbers takes the short way, anything else goes through NumPy."""
    if isinstance(value, np.ndarray) and value.shape == (n,):
        return value.astype(np.float64, copy=False).tolist()  # type: ignore[no-any-return]
    if isinstance(value, list | tuple) and len(value) == n:
        try:
            return [float(v) for v in value]
        except (TypeError, ValueError):
            pass
    return [float(v) for v in np.asarray(value, dtype=np.float64).reshape(n)]

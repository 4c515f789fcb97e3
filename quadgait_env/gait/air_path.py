"""The seed's two-segment Hermite air path (§2.2), planned once at lift-off.

The apex sits above the (x, y) midpoint of lift-off and target, raised by the step height; its
velocity is the average velocity needed over the whole air path. (x, y) is C¹ across the apex and
starts and ends with the foot's velocity on the ground; z is *not* continuous in velocity at the
ends: it leaves the ground with a constant pickup velocity and sets down with a constant set-down
velocity, for quick breaking and restoring of contact.

The path is planned in the odometry frame, where a foot on the ground does not move, so its
(x, y) end velocities are zero and the foot lands without slip.

**The held profile** (``ramp`` given: `WalkerConfig.air_path` ``"held"``, `GaitParams.air_ramp`)
keeps the two halves, the apex and z, and changes how (x, y) gets there: each half accelerates
from the foot's velocity on the ground over its first ``ramp`` fraction (a cubic that joins the
held speed with zero acceleration), then holds the speed ``V`` through the apex, and the second
half mirrors it. The seed's cubic half reaches the apex at the mean speed ``v̄ = d / T_air``
after overshooting to ``4/3 v̄`` (at two thirds of the half); a cubic ramp from rest covers
``2/3`` of what the held speed would over its span, so a half of duration ``H`` covers
``V H (1 - r/3)`` and ``V = v̄ / (1 - r/3)``: 1.11 ``v̄`` at ``r = 0.3``, toward ``v̄`` as the
ramp shortens. For a stride walked at body speed ``v`` with duty factor β (``v̄ = v / (1 - β)``),
the peak foot speed relative to the body is ``v (c / (1 - β) - 1)`` with ``c = 4/3`` for the
seed's halves and ``c = 1 / (1 - r/3)`` for held ones (`peak_speed_factor`); the gait speed limit
uses it. With foot velocities ``u0, u1`` on the ground at lift-off and touchdown (zero for a foot
that does not slip) the held speed is ``(v̄ - r (u0 + u1) / 6) / (1 - r/3)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from quadgait_env.errors import QuadGaitError
from quadgait_env.gait.spline import PolySegment, cubic_hermite_fast

__all__ = ["AirPath", "peak_speed_factor", "plan_air_path"]

#: The held profile's ramp fraction: (least, most) of each half spent accelerating.
RAMP_RANGE = (0.05, 1.0)

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class AirPath:
    """A planned air path; evaluate it at the swing fraction ``u`` in [0, 1].

    Attributes:
        first, second: the seed's two Hermite halves, lift-off to apex and apex to target (time
            from lift-off, s): the path itself, or with the held profile the z it keeps.
        duration_s: planned air time.
        start_w, apex_w, target_w: (3,) lift-off, apex and target positions, odometry frame.
        pieces: the cubic segments in time order (the two halves for the seed's profile; ramp,
            hold, hold, ramp for the held one).
        lifted_s: how long the foot had been in the air when this path starts, s (0 for a path
            planned at lift-off; a mid-air re-plan's time since the lift-off).
    """

    first: PolySegment
    second: PolySegment
    duration_s: float
    start_w: FloatArray
    apex_w: FloatArray
    target_w: FloatArray
    pieces: tuple[PolySegment, ...] = ()
    lifted_s: float = 0.0

    @property
    def segments(self) -> tuple[PolySegment, ...]:
        """The segments `values` evaluates, in time order: ``pieces``, else the two halves."""
        return self.pieces or (self.first, self.second)

    def __call__(self, u: float, nu: int = 0) -> FloatArray:
        """Position (``nu=0``) or velocity per second of planned time (1) at fraction ``u``."""
        return np.array(self.values(u, nu))

    def values(self, u: float, nu: int = 0) -> list[float]:
        """Like calling the path, as a list of floats (the walker's per-tick query)."""
        tau = (0.0 if u < 0.0 else 1.0 if u > 1.0 else u) * self.duration_s
        if not self.pieces:
            seg = self.first if tau <= self.first.t1 else self.second
            return seg.values(tau, nu)
        for seg in self.pieces[:-1]:
            if tau <= seg.t1:
                return seg.values(tau, nu)
        return self.pieces[-1].values(tau, nu)


def peak_speed_factor(ramp: float | None = None) -> float:
    """``c`` of the peak foot speed ``c · v̄`` over the ground in the air (``v̄`` the mean): 4/3
    for the seed's halves (``ramp`` None), ``1 / (1 - ramp / 3)`` for the held profile."""
    return 4.0 / 3.0 if ramp is None else 1.0 / (1.0 - ramp / 3.0)


def plan_air_path(
    start_w: npt.ArrayLike,
    target_w: npt.ArrayLike,
    duration_s: float,
    step_height_m: float,
    lift_velocity_mps: float,
    touchdown_velocity_mps: float,
    start_velocity_w: npt.ArrayLike = (0.0, 0.0),
    end_velocity_w: npt.ArrayLike = (0.0, 0.0),
    ramp: float | None = None,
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
        ramp: None for the seed's cubic halves; a fraction in `RAMP_RANGE` for the held
            profile (the share of each half spent accelerating).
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
    start_v, end_v = [sx, sy, lift_velocity_mps], [ex, ey, -touchdown_velocity_mps]
    first = cubic_hermite_fast(0.0, half, p0, apex, start_v, v_apex)
    second = cubic_hermite_fast(half, half, apex, p1, v_apex, end_v)
    ends = np.array(p0), np.array(apex), np.array(p1)
    if ramp is None:
        return AirPath(first, second, float(duration_s), *ends)
    low, high = RAMP_RANGE
    if not (isinstance(ramp, int | float) and low <= ramp <= high):
        raise QuadGaitError(f"air path ramp must be in [{low}, {high}], got {ramp!r}")
    # (x, y) held at V through the apex; z stays the seed's cubic (`first`, `second`), cut at
    # the ramps' ends (a cubic on a sub-interval is the Hermite of its values and slopes there).
    r, k = float(ramp), 1.0 - ramp / 3.0
    held = [
        (v - r * (a + b) / 6.0) / k for v, a, b in zip(v_apex[:2], (sx, sy), (ex, ey), strict=True)
    ]
    ramp_s = r * half
    t_a, t_b = ramp_s, duration_s - ramp_s
    # The ramps' ends: where the held line through the apex is at their inner times.
    at_a = [apex[j] - held[j] * (half - t_a) for j in range(2)]
    at_b = [apex[j] + held[j] * (t_b - half) for j in range(2)]
    z_a, dz_a = first.values(t_a)[2], first.values(t_a, 1)[2]
    z_b, dz_b = second.values(t_b)[2], second.values(t_b, 1)[2]
    v_top = [*held, v_apex[2]]
    up = [*at_a, z_a], [*held, dz_a]
    down = [*at_b, z_b], [*held, dz_b]
    pieces = [cubic_hermite_fast(0.0, t_a, p0, up[0], start_v, up[1])]
    if t_a < half:  # a ramp over the whole half holds nothing
        pieces.append(cubic_hermite_fast(t_a, half - t_a, up[0], apex, up[1], v_top))
        pieces.append(cubic_hermite_fast(half, t_b - half, apex, down[0], v_top, down[1]))
    pieces.append(cubic_hermite_fast(t_b, duration_s - t_b, down[0], p1, down[1], end_v))
    return AirPath(first, second, float(duration_s), *ends, pieces=tuple(pieces))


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

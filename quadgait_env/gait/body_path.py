"""The body path B(t) = [x, y, θ] in the odometry frame, stitched at every request (seed §2.1).

A request is planned from the path's *current* state: the new segment starts at the current
time with the current position and velocity (and acceleration, for the quintic order), so the
path is C¹ (C²) at every stitch, however often requests come (every tick is allowed). After its
transition segment the path continues on the exact arc of the requested body twist, so it can be
evaluated at any future time: foot placement uses it as its predictor.

A velocity request ``(vx, vy, ω)`` is given in the body frame at the time of the request. Its
transition segment ramps the odometry-frame velocity linearly from the current velocity to the
target (the cubic's end positions are chosen so that its velocity has no overshoot), over the
shortest time the acceleration limits allow.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np
import numpy.typing as npt

from quadgait_env.errors import ConfigError, QuadGaitError, as_vector, check_finite, check_number
from quadgait_env.frames import to_body_xy, to_world_xy, wrap_angle
from quadgait_env.gait.spline import PolySegment, cubic_hermite, cubic_hermite_fast, quintic_hermite

__all__ = [
    "BodyPath",
    "BodyPathLimits",
    "BodyState",
    "PathOrder",
    "StitchReport",
    "arc_state",
]

FloatArray = npt.NDArray[np.float64]


class PathOrder(StrEnum):
    """Continuity of the body path at a stitch."""

    CUBIC = "cubic"  # C¹: the seed's Hermite cubic
    QUINTIC = "quintic"  # C²: the "higher order smoothness" the seed names as future work


@dataclass(frozen=True)
class BodyPathLimits:
    """Limits the body path enforces on requests.

    Attributes:
        max_velocity: ``(vx, vy, ω)`` maxima of a velocity request, m/s and rad/s (> 0).
        max_acceleration: ``(ax, ay, α)`` used to size a transition segment, m/s² and rad/s².
        min_duration_s: the shortest transition segment, s.
        order: `PathOrder.CUBIC` (C¹, the seed) or `PathOrder.QUINTIC` (C²).
    """

    max_velocity: tuple[float, float, float] = (0.35, 0.25, 2.0)
    max_acceleration: tuple[float, float, float] = (0.6, 0.6, 6.0)
    min_duration_s: float = 0.12
    order: PathOrder = PathOrder.CUBIC

    def __post_init__(self) -> None:
        for name in ("max_velocity", "max_acceleration"):
            value = getattr(self, name)
            if len(value) != 3:
                raise ConfigError(f"{name} must have 3 entries (vx, vy, ω), got {value!r}")
            check_finite(name, value)
            if min(value) <= 0.0:
                raise ConfigError(f"{name} entries must be > 0, got {value!r}")
        check_finite("min_duration_s", self.min_duration_s)
        if self.min_duration_s <= 0.0:
            raise ConfigError(f"min_duration_s must be > 0 s, got {self.min_duration_s!r}")
        try:
            object.__setattr__(self, "order", PathOrder(self.order))
        except ValueError:
            allowed = ", ".join(repr(o.value) for o in PathOrder)
            raise ConfigError(f"unknown path order {self.order!r}; allowed: {allowed}") from None


@dataclass(frozen=True)
class BodyState:
    """The body path at one time: odometry-frame pose, velocity and acceleration, each (3,)."""

    t: float
    pose: FloatArray
    velocity: FloatArray
    acceleration: FloatArray

    @property
    def velocity_b(self) -> FloatArray:
        """(3,) ``(vx, vy, ω)`` in the body frame."""
        c, s = math.cos(self.pose[2]), math.sin(self.pose[2])
        vx, vy, w = self.velocity
        return np.array([*to_body_xy(vx, vy, c, s), w])


@dataclass(frozen=True)
class StitchReport:
    """What a request did: the stitch time, the accepted body twist and whether it was clamped."""

    t: float
    velocity_b: FloatArray
    clamped: bool
    duration_s: float


def arc_state(pose: FloatArray, twist_b: FloatArray, tau: float, nu: int = 0) -> FloatArray:
    """Exact motion under a constant body twist ``(vx, vy, ω)`` for ``tau`` seconds.

    Args:
        pose: (3,) start pose ``(x, y, θ)`` in the odometry frame.
        twist_b: (3,) body-frame twist.
        tau: elapsed time, s.
        nu: 0 pose, 1 odometry-frame velocity, 2 acceleration.

    Returns:
        (3,) the requested quantity at ``tau``.
    """
    vx, vy, w = twist_b
    theta = pose[2] + w * tau
    if nu == 0:
        half = 0.5 * w * tau
        mid = pose[2] + half
        # tau * sin(half) / half, with its series near zero.
        k = tau * (math.sin(half) / half if abs(half) > 1e-6 else 1.0 - half * half / 6.0)
        dx, dy = to_world_xy(vx, vy, math.cos(mid), math.sin(mid))
        return np.array([pose[0] + k * dx, pose[1] + k * dy, theta])
    c, s = math.cos(theta), math.sin(theta)
    if nu == 1:
        return np.array([*to_world_xy(vx, vy, c, s), w])
    return np.array([-w * (s * vx + c * vy), w * (c * vx - s * vy), 0.0])


@dataclass
class _Tail:
    t0: float
    pose: FloatArray
    twist_b: FloatArray


@dataclass
class BodyPath:
    """The stitched body path.

    Args:
        limits: request limits and the path's order.

    The path always answers ``evaluate(t, nu)`` for any ``t`` at or after its last stitch.
    """

    limits: BodyPathLimits = field(default_factory=BodyPathLimits)
    stitch_count: int = field(init=False, default=0)
    clamp_count: int = field(init=False, default=0)
    last_stitch_t: float = field(init=False, default=0.0)

    def __post_init__(self) -> None:
        self._max_v = np.array(self.limits.max_velocity)
        self._max_v_list = self._max_v.tolist()
        self._max_a = np.array(self.limits.max_acceleration)
        self.reset()

    def reset(self, t: float = 0.0, pose: npt.ArrayLike = (0.0, 0.0, 0.0)) -> None:
        """Standing still at ``pose`` from time ``t``; counters cleared."""
        check_number("t", t)
        p = as_vector("pose", pose, 3, "(x, y, theta)")
        self._segment: PolySegment | None = None
        self._tail = _Tail(float(t), p.copy(), np.zeros(3))
        self.stitch_count = 0
        self.clamp_count = 0
        self.last_stitch_t = float(t)

    @property
    def segment(self) -> PolySegment | None:
        """The current transition segment, or None once it is over or never planned."""
        return self._segment

    def tail_state(self) -> tuple[float, ...]:
        """The arc the path follows after its transition segment: (its start time, its start
        pose (x, y, θ), its body twist (vx, vy, ω)), as the steady tick's plan holds it."""
        tail = self._tail
        return (tail.t0, *tail.pose.tolist(), *tail.twist_b.tolist())

    @property
    def target_twist_b(self) -> FloatArray:
        """(3,) the body twist the path settles on after its transition segment."""
        return self._tail.twist_b.copy()

    def evaluate(self, t: float, nu: int = 0) -> FloatArray:
        """Pose (``nu=0``), odometry-frame velocity (1) or acceleration (2) at time ``t``; (3,)."""
        if isinstance(nu, bool) or not isinstance(nu, int | np.integer) or not 0 <= nu <= 2:
            raise QuadGaitError(f"derivative order nu must be 0, 1 or 2, got {nu!r}")
        if t < self.last_stitch_t - 1e-12:
            raise QuadGaitError(
                f"the body path starts at its last stitch t={self.last_stitch_t:.6f} s; "
                f"cannot evaluate it at the earlier t={t:.6f} s"
            )
        seg = self._segment
        if seg is not None and t <= seg.t1:
            return seg(t, nu)
        return arc_state(self._tail.pose, self._tail.twist_b, t - self._tail.t0, nu)

    def pose_velocity(self, t: float) -> tuple[float, float, float, float, float, float]:
        """``(x, y, θ, ẋ, ẏ, θ̇)`` at time ``t`` as floats: the walker's per-tick query."""
        seg = self._segment
        if seg is not None and seg.t0 <= t <= seg.t1:
            x, y, th = seg.values(t, 0)
            vx, vy, w = seg.values(t, 1)
            return x, y, th, vx, vy, w
        tail = self._tail
        if t < tail.t0 - 1e-12:
            self.evaluate(t)  # raises the error for a time before the last stitch
        tau = t - tail.t0
        bx, by, bw = tail.twist_b.tolist()
        px, py, pth = tail.pose.tolist()
        half = 0.5 * bw * tau
        k = tau * (math.sin(half) / half if abs(half) > 1e-6 else 1.0 - half * half / 6.0)
        dx, dy = to_world_xy(bx, by, math.cos(pth + half), math.sin(pth + half))
        th = pth + bw * tau
        vx, vy = to_world_xy(bx, by, math.cos(th), math.sin(th))
        return px + k * dx, py + k * dy, th, vx, vy, bw

    def state(self, t: float) -> BodyState:
        """Pose, velocity and acceleration at time ``t``."""
        return BodyState(t, self.evaluate(t, 0), self.evaluate(t, 1), self.evaluate(t, 2))

    def clamp_velocity(self, velocity_b: npt.ArrayLike) -> tuple[FloatArray, bool]:
        """Scales a body twist into ``limits.max_velocity``; returns it and whether it changed.

        The whole twist is scaled by one factor, so a clamped request keeps its arc (the
        ratio of ω to the linear velocity) and its direction.
        """
        v = as_vector("velocity", velocity_b, 3, "(vx, vy, omega)")
        excess = max(abs(a) / b for a, b in zip(v.tolist(), self._max_v_list, strict=True))
        if excess <= 1.0:
            return v, False
        return v / excess, True

    def request_velocity(self, t: float, velocity_b: npt.ArrayLike) -> StitchReport:
        """Stitches a body-twist request ``(vx, vy, ω)`` (body frame, m/s, rad/s) at time ``t``.

        The twist is scaled into ``limits.max_velocity`` (reported, never turned into a jump).
        Raises `QuadGaitError` on NaN / inf or a time before the last stitch, leaving the path
        unchanged.
        """
        check_finite("t", t)
        target, clamped = self.clamp_velocity(velocity_b)
        if self.limits.order is PathOrder.QUINTIC:
            duration = self._stitch_quintic(t, target)
        else:
            duration = self._stitch_cubic(t, target)
        if clamped:
            self.clamp_count += 1
        return StitchReport(t, target, clamped, duration)

    def _ramp_duration(
        self, heading: float, velocity: tuple[float, float, float], target: FloatArray
    ) -> float:
        """The shortest ramp from ``velocity`` (odometry frame) to the body twist ``target``."""
        vx, vy, w = velocity
        bx, by = to_body_xy(vx, vy, math.cos(heading), math.sin(heading))
        ax, ay, aw = self.limits.max_acceleration
        tx, ty, tw = target.tolist()
        slowest = max(abs(tx - bx) / ax, abs(ty - by) / ay, abs(tw - w) / aw)
        return float(max(self.limits.min_duration_s, slowest))

    def _stitch_cubic(self, t: float, target: FloatArray) -> float:
        # Plain floats: a stitch may come every tick, so this is on the per-tick path too.
        x, y, th, vx, vy, w = self.pose_velocity(t)
        T = self._ramp_duration(th, (vx, vy, w), target)
        tx, ty, tw = target.tolist()
        # θ̇ ramps linearly; the end positions make the whole velocity ramp linear: no overshoot.
        th1 = th + T * (w + tw) / 2.0
        v1 = [*to_world_xy(tx, ty, math.cos(th1), math.sin(th1)), tw]
        p1 = [x + T * (vx + v1[0]) / 2.0, y + T * (vy + v1[1]) / 2.0, th1]
        seg = cubic_hermite_fast(t, T, [x, y, th], p1, [vx, vy, w], v1)
        self._commit(t, seg, np.array(p1), target)
        return T

    def _stitch_quintic(self, t: float, target: FloatArray) -> float:
        now = self.state(t)
        p0, v0, a0 = now.pose, now.velocity, now.acceleration
        T = self._ramp_duration(float(p0[2]), (float(v0[0]), float(v0[1]), float(v0[2])), target)
        # θ̇ follows a cubic Hermite from (ω0, α0) to (ω, 0): no overshoot.
        theta1 = p0[2] + T * (v0[2] + target[2]) / 2.0 + T**2 * a0[2] / 12.0
        end_pose = np.array([0.0, 0.0, theta1])
        v1 = arc_state(end_pose, target, 0.0, 1)
        a1 = arc_state(end_pose, target, 0.0, 2)
        p1 = p0 + T * (v0 + v1) / 2.0 + T**2 * (a0 - a1) / 12.0
        p1[2] = theta1
        self._commit(t, quintic_hermite(t, T, p0, p1, v0, v1, a0, a1), p1, target)
        return T

    def request_pose(
        self,
        t: float,
        pose: npt.ArrayLike,
        duration_s: float,
        end_velocity_b: npt.ArrayLike = (0.0, 0.0, 0.0),
    ) -> StitchReport:
        """Stitches a path to an odometry-frame ``pose`` reached ``duration_s`` after ``t``.

        The heading target is taken modulo 2π, nearest to the current heading. If the segment's
        mean speed would exceed the velocity limits, its duration is stretched (reported as a
        clamp). The path then continues with ``end_velocity_b`` (clamped like a velocity request).
        """
        check_number("t", t)
        check_number("duration_s", duration_s)
        if duration_s <= 0.0:
            raise QuadGaitError(f"duration_s must be > 0 s, got {duration_s!r}")
        target = as_vector("pose", pose, 3, "(x, y, theta)")
        end_twist, clamped = self.clamp_velocity(end_velocity_b)
        now = self.state(t)
        p0, v0, a0 = now.pose, now.velocity, now.acceleration
        p1 = target.copy()
        p1[2] = p0[2] + wrap_angle(target[2] - p0[2])
        delta = np.abs(p1 - p0)
        bx, by = to_body_xy(p1[0] - p0[0], p1[1] - p0[1], math.cos(p0[2]), math.sin(p0[2]))
        delta_b = np.array([abs(bx), abs(by), delta[2]])
        # A rest-to-rest cubic peaks at 1.5 times its mean speed.
        needed = float(np.max(1.5 * delta_b / self._max_v))
        duration = max(duration_s, self.limits.min_duration_s)
        if needed > duration:
            duration, clamped = needed, True
        v1 = arc_state(p1, end_twist, 0.0, 1)
        a1 = arc_state(p1, end_twist, 0.0, 2)
        self._install(t, duration, p0, p1, v0, v1, a0, a1, end_twist)
        if clamped:
            self.clamp_count += 1
        return StitchReport(t, end_twist, clamped, duration)

    def _install(
        self,
        t: float,
        duration: float,
        p0: FloatArray,
        p1: FloatArray,
        v0: FloatArray,
        v1: FloatArray,
        a0: FloatArray,
        a1: FloatArray,
        twist_b: FloatArray,
    ) -> None:
        if self.limits.order is PathOrder.QUINTIC:
            seg = quintic_hermite(t, duration, p0, p1, v0, v1, a0, a1)
        else:
            seg = cubic_hermite(t, duration, p0, p1, v0, v1)
        self._commit(t, seg, p1, twist_b)

    def _commit(
        self, t: float, seg: PolySegment, end_pose: FloatArray, twist_b: FloatArray
    ) -> None:
        self._segment = seg
        self._tail = _Tail(
            seg.t1, np.array(end_pose, dtype=np.float64), np.array(twist_b, dtype=np.float64)
        )
        self.stitch_count += 1
        self.last_stitch_t = float(t)

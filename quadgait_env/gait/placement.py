"""Foot placement from the future body path (seed §2.2), and spread with turning rate (§2.3).

At lift-off the body path is evaluated at ``t1`` (touchdown) and ``t2`` (when the foot should
pass its neutral point, about mid-stance). A foot on the ground does not move in the odometry
frame, so a foot that is at neutral relative to the body at ``t2`` must land at
``B(t2) ⊕ neutral``: that is the target. The prediction is only approximate, since later
requests re-stitch the path.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from quadgait_env.frames import to_body_xy, to_world_xy
from quadgait_env.gait.body_path import BodyPath

__all__ = ["Placement", "place_between", "place_foot", "spread_factor"]

FloatArray = npt.NDArray[np.float64]


def spread_factor(turn_spread: float, omega: float, omega_max: float) -> float:
    """Lateral stance scale ``1 + turn_spread · min(1, |ω| / ω_max)`` (seed: up to +20 %);
    ``omega_max`` is the fastest turn the gait accepts (a gait that accepts none, standing,
    spreads fully for any turn)."""
    if omega == 0.0:
        return 1.0
    if omega_max <= 0.0:
        return 1.0 + turn_spread
    return 1.0 + turn_spread * min(1.0, abs(omega) / omega_max)


@dataclass(frozen=True)
class Placement:
    """An air target (3,) in the odometry frame (z = 0, the ground), the foot's body-frame (x, y)
    position at touchdown (2,), and whether the reach limit moved it."""

    target_w: FloatArray
    at_touchdown_b: FloatArray
    clamped: bool


def place_foot(
    path: BodyPath,
    t1: float,
    t2: float,
    neutral_b: npt.ArrayLike,
    max_reach_m: float = math.inf,
) -> Placement:
    """Air target so that the foot passes ``neutral_b`` at ``t2``.

    Args:
        path: the body path, the predictor.
        t1: predicted touchdown time, s.
        t2: predicted time of passing neutral (>= t1), s.
        neutral_b: (2,) the neutral point in the body frame (spread already applied).
        max_reach_m: the farthest the foot may land from its neutral point, measured in the body
            frame at ``t1``; a target beyond is pulled back toward neutral.
    """
    if isinstance(neutral_b, tuple) and len(neutral_b) == 2:  # the walker's, at every lift-off
        nx, ny = float(neutral_b[0]), float(neutral_b[1])
    else:
        nx, ny = (float(v) for v in np.asarray(neutral_b, dtype=np.float64).reshape(2))
    return place_between(path.pose_velocity(t2), path.pose_velocity(t1), nx, ny, max_reach_m)


def place_between(
    at_t2: tuple[float, ...], at_t1: tuple[float, ...], nx: float, ny: float, max_reach_m: float
) -> Placement:
    """`place_foot` from the body path's poses ``(x, y, θ, ...)`` at ``t2`` and ``t1`` (the
    swing planner has them already) and the neutral point ``(nx, ny)``."""
    x2, y2, th2 = at_t2[:3]
    dx, dy = to_world_xy(nx, ny, math.cos(th2), math.sin(th2))
    tx, ty = x2 + dx, y2 + dy
    x1, y1, th1 = at_t1[:3]
    c1, s1 = math.cos(th1), math.sin(th1)
    bx, by = to_body_xy(tx - x1, ty - y1, c1, s1)
    ox, oy = bx - nx, by - ny
    dist = math.hypot(ox, oy)
    clamped = dist > max_reach_m
    if clamped:
        k = max_reach_m / dist
        bx, by = nx + ox * k, ny + oy * k
        dx, dy = to_world_xy(bx, by, c1, s1)
        tx, ty = x1 + dx, y1 + dy
    return Placement(np.array([tx, ty, 0.0]), np.array([bx, by]), clamped)

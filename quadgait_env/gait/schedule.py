"""The seed's schedule of β and cycle time by the request (§2.3).

"Depending on the speed requested and the amount of curvature in the path, values for the cycle
time varied from 1200 ms at the fastest walk up to 1500 ms at the slowest walk. β varied from
0.75 (one leg was always in the air) to 1 (all feet on the ground while stopped)."

The walk's speed is the request's fraction ``f`` of the fastest twist the gait walks in its
direction at the fastest cycle (so a turn, a curved path, counts by its turning rate as much as
a straight walk by its speed); the cycle time goes linearly from the slowest (``f`` → 0) to the
fastest (``f`` = 1); β is the gait's while walking and 1 for a zero request, so a stopped robot
stands on all four feet instead of marching in place, and without the trunk's sway (it shifts
the weight off a leg about to lift, and none lifts).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from quadgait_env.gait.params import GaitParams
from quadgait_env.gait.speed_limit import GaitSpeedLimit
from quadgait_env.gait.walker_types import WalkerConfig

__all__ = ["SCHEDULES", "gait_in_force", "scheduled_params", "walk_fraction"]

#: Walker schedules: ``fixed`` (the gait's own β and cycle time) or ``seed``.
SCHEDULES = ("fixed", "seed")

#: Requests slower than this fraction of the fastest count as stopped.
_STOPPED = 1e-6


def walk_fraction(
    twist: npt.ArrayLike, base: GaitParams, limit: GaitSpeedLimit, config: WalkerConfig
) -> float:
    """The request's fraction of the fastest twist ``base`` walks in its direction at the
    schedule's fastest cycle, in [0, 1]."""
    v = np.abs(np.asarray(twist, dtype=np.float64).reshape(3))
    reach = float(np.max(v / np.array(config.path.max_velocity)))
    if reach < _STOPPED:
        return 0.0
    fastest = base.replace(cycle_time_s=config.schedule_cycle_time_s[0])
    direction = np.asarray(twist, dtype=np.float64).reshape(3) / reach  # at the path's limit
    walkable = limit.scale(direction, fastest)
    return 1.0 if walkable <= 0.0 else min(1.0, reach / walkable)


def scheduled_params(
    twist: npt.ArrayLike, base: GaitParams, limit: GaitSpeedLimit, config: WalkerConfig
) -> GaitParams:
    """``base`` with the β and cycle time the seed's schedule gives for the request ``twist``
    (``config.schedule`` ``"fixed"``: ``base`` itself)."""
    if config.schedule == "fixed":
        return base
    fraction = walk_fraction(twist, base, limit, config)
    fastest, slowest = config.schedule_cycle_time_s
    if fraction <= 0.0:
        return base.replace(beta=1.0, cycle_time_s=slowest, sway_m=0.0)
    return base.replace(cycle_time_s=slowest - (slowest - fastest) * fraction)


def gait_in_force(
    twist: npt.ArrayLike, base: GaitParams, limit: GaitSpeedLimit, config: WalkerConfig
) -> GaitParams:
    """The gait a walker walks for the request ``twist``: ``base`` with the seed's schedule
    (`scheduled_params`) and, planning within the servos, the sway they afford
    (`GaitSpeedLimit.within_servos`)."""
    return limit.within_servos(scheduled_params(twist, base, limit, config))

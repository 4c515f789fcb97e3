"""A gait change held back until the body path has slowed to what the new gait walks.

A gait change is smooth by construction (`Walker.set_params`: β, cycle time and the trunk's
pose interpolated, the request re-planned C¹ to the new gait's speed), but the body path cannot
slow at once: changed while the trunk walks faster than the new gait's speed limit
(`gait.speed_limit`), the new gait's legs must walk that speed until the path has slowed, and a
slow gait's feet then fall behind their placements (a slow trot taken at the end of a fast
command at 0.25 m/s tipped the ERS-210 within a second, `benchmarks/track_library.py`).

With `WalkerConfig.slow_down_before_change` such a change waits: the walker re-plans its request
at the new gait's speed, the gait in force walks the body path down to it (it walks every twist
below its own limit), and the change is made after the first tick at which the planned twist is
one the new gait walks (as a `Walker.set_params` between ticks), with its walker settings if it
brought any. A change to a gait that walks
the planned twist, or back to the gait in force, is made at once, as without the setting.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from quadgait_env.gait.kinematics import LegKinematics
from quadgait_env.gait.params import GaitParams
from quadgait_env.gait.schedule import gait_in_force
from quadgait_env.gait.speed_limit import GaitSpeedLimit
from quadgait_env.gait.walker_types import WalkerConfig

__all__ = ["WALKS_TOLERANCE", "GaitChange", "PendingGait"]

FloatArray = npt.NDArray[np.float64]

#: A twist is walkable when the gait's speed factor for it (`GaitSpeedLimit.scale`) is at least
#: 1 less this (a request scaled onto the limit computes to 1 within rounding).
WALKS_TOLERANCE = 1e-9


class PendingGait:
    """A gait change (``params`` on the walker settings ``config``) waiting for the body path.

    Args:
        kinematics, leg_constants: the walker's legs and their packed constants.
        params: the gait parameters asked for (before the walker's schedule).
        config: the walker settings it walks with (the walker's own, or a gait's `GAIT_SETTINGS`
            over them).
    """

    def __init__(
        self,
        kinematics: LegKinematics,
        leg_constants: FloatArray,
        params: GaitParams,
        config: WalkerConfig,
    ) -> None:
        self.params, self.config = params, config
        self._limit = GaitSpeedLimit(kinematics, config, leg_constants)
        self._limit.update(params)

    def asks(self, params: GaitParams, config: WalkerConfig) -> bool:
        """True when ``params`` on ``config`` is this change."""
        return params == self.params and config == self.config

    def scale(self, twist: npt.ArrayLike, request: npt.ArrayLike) -> float:
        """The factor (<= 1) by which ``twist`` must shrink for this gait, as in force for the
        request ``request`` (the walker's schedule), to walk it."""
        timed = gait_in_force(request, self.params, self._limit, self.config)
        return self._limit.scale(twist, timed)

    def walks(self, twist: npt.ArrayLike, request: npt.ArrayLike) -> bool:
        """True when this gait walks ``twist`` (body frame) as it is."""
        return self.scale(twist, request) >= 1.0 - WALKS_TOLERANCE


class GaitChange:
    """The speed limits a walker's gait changes walk under: the gait in force's; while a change
    is interpolated, with ``speed_up_after_change``, the gait's before it (`prior`, until
    `end`); with ``slow_down_before_change``, a change held back (`pending`).

    Args:
        limit: the walker's speed limit (of the gait in force, on its settings in force).
        kinematics, leg_constants: the walker's legs and their packed constants.
    """

    def __init__(
        self, limit: GaitSpeedLimit, kinematics: LegKinematics, leg_constants: FloatArray
    ) -> None:
        self._limit, self._kin, self._consts = limit, kinematics, leg_constants
        self.prior: GaitParams | None = None
        self.end = 0.0
        self.pending: PendingGait | None = None

    def reset(self) -> None:
        """No change in progress."""
        self.prior, self.pending = None, None

    def interpolated(self, prior: GaitParams, end: float) -> None:
        """A change from the gait ``prior`` is interpolated until ``end`` (s)."""
        self.prior, self.end = prior, end

    def through(self, t: float) -> bool:
        """True at the first time ``t`` at or after the interpolated change's end."""
        if self.prior is not None and t >= self.end:
            self.prior = None
            return True
        return False

    def scale(self, twist: npt.ArrayLike, params: GaitParams, request: npt.ArrayLike) -> float:
        """The factor (<= 1) by which ``twist`` must shrink for the gait in force (``params``),
        the one before it and a change held back to walk it (``request``: the walker's)."""
        scale = self._limit.scale(twist, params)
        if self.prior is not None:
            scale = min(scale, self._limit.scale(twist, self.prior))
        if self.pending is not None:
            scale = min(scale, self.pending.scale(twist, request))
        return scale

    def hold(
        self,
        params: GaitParams,
        config: WalkerConfig,
        in_force: tuple[GaitParams, WalkerConfig],
        planned: FloatArray,
        request: FloatArray,
    ) -> bool:
        """Whether the change to ``params`` on ``config`` waits (it is then `pending`) or is no
        change (back to the gait ``in_force``: a change held back is dropped); False: make it
        now. ``planned``: the body path's twist now; ``request``: the walker's."""
        if (params, config) == in_force:
            self.pending = None
            return True
        pending = self.pending
        if pending is None or not pending.asks(params, config):
            pending = PendingGait(self._kin, self._consts, params, config)
        self.pending = None if pending.walks(planned, request) else pending
        return self.pending is not None

    def ready(self, planned: FloatArray, request: FloatArray) -> PendingGait | None:
        """The change held back, once the gait walks the planned twist ``planned`` (it is no
        longer pending then); None while it waits or when none is."""
        pending = self.pending
        if pending is None or not pending.walks(planned, request):
            return None
        self.pending = None
        return pending

"""`ActionLayout`: the action vector's entries, sizes and decoding (the mirror of
`ObservationLayout`). The only place that maps an agent's ``[-1, 1]`` action to what the
controllers take.

| mode | entries, in order |
|---|---|
| ``gait`` | the ``gait_fields`` |
| ``command`` | (vx, vy, ω) residual on the task's command |
| ``full`` | the gait fields, then the (vx, vy, ω) residual |
| ``joints`` | 12 leg joint offsets from the neutral stance |

With ``motion_requests`` one more entry comes last: the motion state, binned into
`MOTION_REQUESTS`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from quadgait_env.constants import N_LEG_JOINTS
from quadgait_env.envs.config import ActionMode, EnvConfig
from quadgait_env.errors import QuadGaitError
from quadgait_env.gait.motion import MotionState
from quadgait_env.gait.params import GaitParams, from_normalized, param_bounds, to_normalized

__all__ = ["MOTION_REQUESTS", "ActionLayout", "DecodedAction"]

FloatArray = npt.NDArray[np.float64]

#: The motion-request channel's states: the entry in [-1, 1] is cut into this many equal bins,
#: in this order (0 falls in the walk bin).
MOTION_REQUESTS: tuple[MotionState, ...] = (
    MotionState.HEAD_KICK_LEFT,
    MotionState.HEAD_KICK_RIGHT,
    MotionState.DIVE_KICK,
    MotionState.WALK,
    MotionState.TURN,
    MotionState.STAND,
)


@dataclass(frozen=True)
class DecodedAction:
    """One action in the controllers' terms (each part None where the action has none).

    Attributes:
        gait: new gait parameters (None: the gait part is absent or unchanged since the last
            step).
        gait_norm: the gait parameters normalised like the observation entry ``gait_params``.
        twist_residual: (3,) (vx, vy, ω) to add to the task's command, m/s and rad/s.
        joint_offsets: (12,) leg joint offsets from the neutral stance, rad.
        motion: the motion state requested.
        rate: ``Σ (a_t − a_{t−1})²``, 0 on an episode's first step.
    """

    gait: GaitParams | None = None
    gait_norm: FloatArray | None = None
    twist_residual: FloatArray | None = None
    joint_offsets: FloatArray | None = None
    motion: MotionState | None = None
    rate: float = 0.0


class ActionLayout:
    """Names, sizes and slices of the action entries, and their decoding.

    Args:
        config: the env's settings (action mode, gait fields, residual or absolute gait action,
            joint offset, motion requests; the robot, whose parameter bounds ±1 spans).
        base_params: the preset's gait parameters (the origin of residual gait actions).
        max_velocity: (3,) the twist a command residual of ±1 adds, m/s and rad/s.
    """

    def __init__(
        self, config: EnvConfig, base_params: GaitParams, max_velocity: FloatArray
    ) -> None:
        self.config = config
        self.base_params = base_params
        #: The robot's gait-parameter bounds (`param_bounds`): what ±1 of a gait entry spans.
        self.bounds = param_bounds(config.robot)
        self.max_velocity = np.asarray(max_velocity, dtype=np.float64)
        mode, k = config.action_mode, len(config.gait_fields)
        entries: list[tuple[str, int]] = []
        if mode in (ActionMode.GAIT, ActionMode.FULL):
            entries.append(("gait", k))
        if mode in (ActionMode.COMMAND, ActionMode.FULL):
            entries.append(("command", 3))
        if mode is ActionMode.JOINTS:
            entries.append(("joints", N_LEG_JOINTS))
        if config.motion_requests:
            entries.append(("motion", 1))
        self.entries = entries
        self.slices: dict[str, slice] = {}
        start = 0
        for name, size in entries:
            self.slices[name] = slice(start, start + size)
            start += size
        self.size = start
        #: The preset's gait parameters, normalised (a residual gait action of 0).
        self.gait_origin = to_normalized(base_params, config.gait_fields, self.bounds)
        self.reset()

    def reset(self) -> None:
        """A new episode: no previous action."""
        self._last: FloatArray | None = None
        self._last_gait: FloatArray | None = None

    def check(self, action: npt.ArrayLike) -> FloatArray:
        """The action as float64, clipped to [-1, 1]; a wrong shape or NaN / inf raises."""
        try:
            a = np.asarray(action, dtype=np.float64)
        except (TypeError, ValueError):
            raise QuadGaitError(
                f"action must be numeric with shape ({self.size},), got {action!r}"
            ) from None
        if a.shape != (self.size,):
            raise QuadGaitError(
                f"action must have shape ({self.size},) for action_mode "
                f"{self.config.action_mode.value!r}, got {a.shape}"
            )
        if not np.isfinite(a).all():
            raise QuadGaitError(f"action must be finite, got {a.tolist()}")
        return np.clip(a, -1.0, 1.0)

    def decode(self, a: FloatArray) -> DecodedAction:
        """The controllers' view of a checked action (`check`)."""
        cfg = self.config
        rate = 0.0 if self._last is None else float(np.sum((a - self._last) ** 2))
        self._last = a.copy()
        gait = gait_norm = residual = offsets = motion = None
        if "gait" in self.slices:
            x = a[self.slices["gait"]]
            if self._last_gait is None or not np.array_equal(x, self._last_gait):
                self._last_gait = x.copy()
                y = x + self.gait_origin if cfg.gait_action == "residual" else x
                gait = from_normalized(
                    np.clip(y, -1.0, 1.0), self.base_params, cfg.gait_fields, self.bounds
                )
                gait_norm = to_normalized(gait, cfg.gait_fields, self.bounds)
        if "command" in self.slices:
            residual = a[self.slices["command"]] * self.max_velocity
        if "joints" in self.slices:
            offsets = a[self.slices["joints"]] * cfg.joint_offset_rad
        if "motion" in self.slices:
            bins = len(MOTION_REQUESTS)
            value = float(a[self.slices["motion"]][0])
            motion = MOTION_REQUESTS[min(int((value + 1.0) * 0.5 * bins), bins - 1)]
        return DecodedAction(gait, gait_norm, residual, offsets, motion, rate)

"""`ActionLayout`: the action vector's entries, sizes and decoding (the mirror of
`ObservationLayout`). The only place that maps an agent's ``[-1, 1]`` action to what the
controllers take.

| mode | entries, in order |
|---|---|
| ``gait`` | the ``gait_fields`` (then the gait pattern, with ``pattern_action``) |
| ``command`` | (vx, vy, ω) residual on the task's command |
| ``full`` | the gait fields (and pattern), then the (vx, vy, ω) residual |
| ``joints`` | 12 leg joint offsets from the neutral stance |

With ``pattern_action`` the gait pattern is one more continuous entry: -1 the crawl, +1 the
trot (`PATTERN_ENDS`), each leg's lift-off phase moving linearly between them the shorter way
round the cycle (`blend_pattern`; the walker moves its phase offsets there over a cycle); as a
residual (``gait_action="residual"``) ±1 spans the whole line, from the preset's pattern. With
``motion_requests`` one more entry comes last: the motion state, binned into `MOTION_REQUESTS`.
With a ``gait_library`` the gait entry is one number instead, binned like the motion requests
into one bin per library gait (`choice_bin`): the agent chooses whole gaits, and the walker
changes gait only when the chosen bin changes.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
import numpy.typing as npt

from quadgait_env.constants import N_LEG_JOINTS
from quadgait_env.envs.config import ActionMode, EnvConfig
from quadgait_env.errors import ConfigError, QuadGaitError
from quadgait_env.gait.clock import phase_step
from quadgait_env.gait.motion import MotionState
from quadgait_env.gait.params import (
    GAIT_PATTERNS,
    GaitParams,
    denormalize,
    normalize,
    param_bounds,
    to_normalized,
)
from quadgait_env.gait.walker_types import WalkerConfig

__all__ = [
    "MOTION_REQUESTS",
    "PATTERN_ENDS",
    "ActionLayout",
    "DecodedAction",
    "blend_pattern",
    "choice_bin",
    "pattern_position",
]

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


#: The gait patterns at -1 and +1 of the pattern entry (`GAIT_PATTERNS` names).
PATTERN_ENDS = ("crawl", "trot")


def _pattern_steps() -> tuple[tuple[float, ...], tuple[float, ...]]:
    start, end = (GAIT_PATTERNS[name] for name in PATTERN_ENDS)
    return start, tuple(phase_step(a, b) for a, b in zip(start, end, strict=True))


def blend_pattern(y: float) -> tuple[float, float, float, float]:
    """The phase offsets at position ``y`` in [-1, 1] between the `PATTERN_ENDS`."""
    start, step = _pattern_steps()
    w = 0.5 * (min(1.0, max(-1.0, y)) + 1.0)
    a, b, c, d = ((o + w * s) % 1.0 for o, s in zip(start, step, strict=True))
    return (a, b, c, d)


def pattern_position(offsets: Sequence[float]) -> float | None:
    """The position in [-1, 1] whose `blend_pattern` is ``offsets`` (within 1e-9), or None
    when ``offsets`` is no blend of the `PATTERN_ENDS`."""
    start, step = _pattern_steps()
    moved = [phase_step(a, o) for o, a in zip(offsets, start, strict=True)]
    w = sum(m * s for m, s in zip(moved, step, strict=True)) / sum(s * s for s in step)
    y = 2.0 * min(1.0, max(0.0, w)) - 1.0
    blended = blend_pattern(y)
    if max(abs(phase_step(o, b)) for b, o in zip(blended, offsets, strict=True)) > 1e-9:
        return None
    return y


def choice_bin(value: float, n: int) -> int:
    """The bin of ``value`` in [-1, 1] cut into ``n`` equal bins, 0 the lowest (the motion
    requests' and the gait library's entries)."""
    return min(int((value + 1.0) * 0.5 * n), n - 1)


@dataclass(frozen=True)
class DecodedAction:
    """One action in the controllers' terms (each part None where the action has none).

    Attributes:
        gait: new gait parameters (None: the gait part is absent or unchanged since the last
            step).
        gait_norm: the gait parameters normalised like the observation entry ``gait_params``
            (then the pattern position, with ``pattern_action``).
        twist_residual: (3,) (vx, vy, ω) to add to the task's command, m/s and rad/s.
        joint_offsets: (12,) leg joint offsets from the neutral stance, rad.
        motion: the motion state requested.
        rate: ``Σ (a_t − a_{t−1})²``, 0 on an episode's first step.
        walker: the walker settings that come with ``gait`` (a library gait's; None: the
            walker keeps its own).
    """

    gait: GaitParams | None = None
    gait_norm: FloatArray | None = None
    twist_residual: FloatArray | None = None
    joint_offsets: FloatArray | None = None
    motion: MotionState | None = None
    rate: float = 0.0
    walker: WalkerConfig | None = None


class ActionLayout:
    """Names, sizes and slices of the action entries, and their decoding.

    Args:
        config: the env's settings (action mode, gait fields, residual or absolute gait action,
            joint offset, motion requests; the robot, whose parameter bounds ±1 spans).
        base_params: the preset's gait parameters (the origin of residual gait actions).
        max_velocity: (3,) the twist a command residual of ±1 adds, m/s and rad/s.
        library: the gaits of ``config.gait_library``
            (`quadgait_env.envs.library.resolve_gait_library`), in order.
        library_settings: each library gait's walker settings
            (`quadgait_env.envs.library.resolve_library_settings`); empty: none carries any.
    """

    def __init__(
        self,
        config: EnvConfig,
        base_params: GaitParams,
        max_velocity: FloatArray,
        library: Sequence[GaitParams] = (),
        library_settings: Sequence[WalkerConfig] = (),
    ) -> None:
        if len(library) != len(config.gait_library):
            raise ConfigError(
                f"the layout needs the {len(config.gait_library)} gaits of gait_library "
                f"resolved (envs.library.resolve_gait_library), got {len(library)}"
            )
        if library_settings and len(library_settings) != len(library):
            raise ConfigError(
                f"library_settings needs one WalkerConfig per library gait ({len(library)}), "
                f"got {len(library_settings)}"
            )
        self.library_settings = tuple(library_settings)
        self.config = config
        self.base_params = base_params
        #: The robot's gait-parameter bounds (`param_bounds`): what ±1 of a gait entry spans.
        self.bounds = param_bounds(config.robot)
        self._field_bounds = [self.bounds[name] for name in config.gait_fields]
        self.max_velocity = np.asarray(max_velocity, dtype=np.float64)
        mode, k = config.action_mode, len(config.gait_fields)
        entries: list[tuple[str, int]] = []
        if mode in (ActionMode.GAIT, ActionMode.FULL):
            entries.append(("gait", 1 if library else k + int(config.pattern_action)))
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
        #: The preset's gait parameters, normalised (a residual gait action of 0), then the
        #: position of its pattern with ``pattern_action``.
        self.gait_origin = to_normalized(base_params, config.gait_fields, self.bounds)
        self._residual_scale = np.ones(len(self.gait_origin))
        if config.pattern_action:
            position = pattern_position(base_params.phase_offsets)
            if position is None:
                raise ConfigError(
                    f"pattern_action blends the {' and the '.join(PATTERN_ENDS)}; the preset "
                    f"{config.preset!r} walks another pattern {base_params.phase_offsets}"
                )
            self.gait_origin = np.append(self.gait_origin, position)
            # The pattern's residual spans the whole line: ±1 goes from end to end.
            self._residual_scale = np.append(self._residual_scale, 2.0)
        self._origin: list[float] = self.gait_origin.tolist()
        #: The library's gaits, and each one normalised like the ``gait_params`` observation.
        self.library = tuple(library)
        self._library_norm = [to_normalized(g, config.gait_fields, self.bounds) for g in library]
        self.reset()

    def reset(self) -> None:
        """A new episode: no previous action."""
        self._last: list[float] | None = None
        self._last_gait: list[float] | None = None
        self._last_choice: int | None = None
        # The last decoded action, and the same action held (no gait change, rate 0).
        self._decoded: DecodedAction | None = None
        self._held: DecodedAction | None = None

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
        values = a.tolist()  # (plain floats: cheaper than numpy's calls on a few entries)
        if not all(map(math.isfinite, values)):
            raise QuadGaitError(f"action must be finite, got {values}")
        if not values or (min(values) >= -1.0 and max(values) <= 1.0):
            return a.copy() if a is action else a  # (within the box: the clip would copy it)
        return a.clip(-1.0, 1.0)

    def decode(self, a: FloatArray) -> DecodedAction:
        """The controllers' view of a checked action (`check`)."""
        cfg, last = self.config, self._last
        entries = a.tolist()
        if last is None or entries == last:  # (equal entries: the sum is 0.0)
            rate = 0.0
        else:
            rate = float(np.add.reduce((a - np.array(last)) ** 2))  # (np.sum's, no wrapper)
        if rate == 0.0 and self._decoded is not None:  # the action held: decoded as before,
            if self._held is None:  # with no gait change
                self._held = replace(
                    self._decoded, gait=None, gait_norm=None, rate=0.0, walker=None
                )
            return self._held
        self._last, self._held = entries, None
        gait = gait_norm = residual = offsets = motion = settings = None
        if "gait" in self.slices and self.library:
            choice = choice_bin(float(a[self.slices["gait"]][0]), len(self.library))
            if choice != self._last_choice:
                self._last_choice = choice
                gait, gait_norm = self.library[choice], self._library_norm[choice].copy()
                if self.library_settings:
                    settings = self.library_settings[choice]
        elif "gait" in self.slices:
            x, gait_entries = a[self.slices["gait"]], entries[self.slices["gait"]]
            if self._last_gait is None or gait_entries != self._last_gait:
                self._last_gait = gait_entries
                k = len(cfg.gait_fields)
                if cfg.gait_action == "residual":
                    x = x * self._residual_scale + self.gait_origin
                y = [min(1.0, max(-1.0, v)) for v in x.tolist()]
                # Fields at the origin keep the base value exactly (no normalisation round trip).
                # `from_normalized` and `to_normalized`'s maps on the layout's own fields, without
                # their checks (every agent step; the entries are clipped and finite already).
                origin, names, bounds = self._origin, cfg.gait_fields, self._field_bounds
                changes = {
                    names[i]: denormalize(y[i], *bounds[i]) for i in range(k) if y[i] != origin[i]
                }
                gait = self.base_params.replace(**changes)
                values = gait.__dict__
                gait_norm = np.array(
                    [normalize(values[name], *b) for name, b in zip(names, bounds, strict=True)]
                )
                if cfg.pattern_action:
                    gait = gait.replace(phase_offsets=blend_pattern(y[k]))
                    gait_norm = np.append(gait_norm, y[k])
        if "command" in self.slices:
            residual = a[self.slices["command"]] * self.max_velocity
        if "joints" in self.slices:
            offsets = a[self.slices["joints"]] * cfg.joint_offset_rad
        if "motion" in self.slices:
            bins = len(MOTION_REQUESTS)
            motion = MOTION_REQUESTS[choice_bin(float(a[self.slices["motion"]][0]), bins)]
        self._decoded = DecodedAction(gait, gait_norm, residual, offsets, motion, rate, settings)
        return self._decoded

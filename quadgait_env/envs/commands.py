"""`CommandRanges`: what a task's commands may ask (body twists, their hold, the kinds of a
tracking program, waypoints), per robot."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from quadgait_env.errors import ConfigError, as_pair, check_choice, check_in_range
from quadgait_env.robots import get_robot
from quadgait_env.schema import from_mapping

__all__ = ["TRACK_COMMAND_KINDS", "CommandRanges"]

#: The kinds of command a tracking program draws (`quadgait_env.envs.tasks.track`), in the
#: order its blocks shuffle them.
TRACK_COMMAND_KINDS = ("straight", "fast", "sideways", "arc", "turn", "slow", "zero")


@dataclass(frozen=True)
class CommandRanges:
    """Ranges of the commands a task draws (body frame). The defaults are the ERS-210's; every
    robot has its own (`EnvScales.command_ranges`; `from_value` puts overrides over them).

    Attributes:
        vx_mps, vy_mps, omega_radps: largest |command| of each component.
        slow_mps: largest |linear command| of a "slow" command (a few cm/s).
        fast_mps: largest forward speed of a "fast" command (about the hand-tuned trot's
            limit: commands the crawl cannot walk).
        hold_s: (shortest, longest) time a command holds before the next one.
        kinds: the kinds of command a tracking program draws (`TRACK_COMMAND_KINDS`, default
            all of them): a subset gives a program of those only (one band of commands, to
            tune or learn a gait for it; the order given does not matter).
        held_twist: (vx, vy, ω): a tracking program of this one command, held for the whole
            episode (kind ``"held"``; ``kinds`` is then unused); None (default): drawn commands.
        waypoint_distance_m: (nearest, farthest) distance of a waypoint from the previous one.
        waypoint_radius_m: a waypoint is reached within this distance.
    """

    vx_mps: float = 0.05
    vy_mps: float = 0.025
    omega_radps: float = 0.4
    slow_mps: float = 0.02
    fast_mps: float = 0.10
    hold_s: tuple[float, float] = (1.5, 4.0)
    kinds: tuple[str, ...] = TRACK_COMMAND_KINDS
    held_twist: tuple[float, float, float] | None = None
    waypoint_distance_m: tuple[float, float] = (0.15, 0.35)
    waypoint_radius_m: float = 0.05

    def __post_init__(self) -> None:
        names = ("vx_mps", "vy_mps", "omega_radps", "slow_mps", "fast_mps", "waypoint_radius_m")
        for name in names:
            check_in_range(f"command_ranges.{name}", getattr(self, name), 0.0, 10.0)
        for name in ("hold_s", "waypoint_distance_m"):
            lo_hi = as_pair(f"command_ranges.{name}", getattr(self, name))
            if not 0.0 < lo_hi[0] <= lo_hi[1]:
                raise ConfigError(
                    f"command_ranges.{name} must satisfy 0 < low <= high, got {lo_hi!r}"
                )
            object.__setattr__(self, name, lo_hi)
        kinds: Any = self.kinds
        if isinstance(kinds, str) or not isinstance(kinds, tuple | list) or not kinds:
            raise ConfigError(
                f"command_ranges.kinds must be a non-empty list of command kinds, got {kinds!r}; "
                f"allowed kinds: {', '.join(TRACK_COMMAND_KINDS)}"
            )
        for kind in kinds:
            check_choice("command_ranges.kinds entry", kind, TRACK_COMMAND_KINDS)
        if len(set(kinds)) != len(kinds):
            raise ConfigError(f"command_ranges.kinds lists a kind twice: {list(kinds)!r}")
        # The canonical order, so that a program depends on the set of kinds only.
        object.__setattr__(self, "kinds", tuple(k for k in TRACK_COMMAND_KINDS if k in kinds))
        if self.held_twist is not None:
            twist: Any = self.held_twist
            if isinstance(twist, str) or not isinstance(twist, tuple | list) or len(twist) != 3:
                raise ConfigError(
                    f"command_ranges.held_twist must be (vx, vy, omega) or None, got {twist!r}"
                )
            for label, value in zip(("vx", "vy", "omega"), twist, strict=True):
                check_in_range(f"command_ranges.held_twist {label}", value, -10.0, 10.0)
            object.__setattr__(self, "held_twist", tuple(float(v) for v in twist))

    @classmethod
    def from_value(
        cls, value: CommandRanges | Mapping[str, Any] | None, robot: str = "ers210"
    ) -> CommandRanges:
        """From an instance, a mapping of field overrides over ``robot``'s ranges (unknown keys
        rejected), or None (``robot``'s ranges)."""
        if isinstance(value, CommandRanges):
            return value
        if value is not None and not isinstance(value, Mapping):
            raise ConfigError(f"command_ranges must be a mapping or None, got {value!r}")
        defaults = get_robot(robot).env.command_ranges
        return from_mapping(cls, {**defaults, **(value or {})}, "command_ranges key")

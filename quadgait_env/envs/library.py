"""The gait library: whole gaits a ``gait_library`` action chooses from (`EnvConfig`): their
check when the config is made, and their resolution into `GaitParams` when the env is."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from quadgait_env.errors import ConfigError
from quadgait_env.gait.params import GaitParams, check_params
from quadgait_env.robots import RobotDescription

__all__ = ["check_gait_library", "resolve_gait_library"]


def check_gait_library(
    library: Any, action_mode: str, pattern_action: bool
) -> tuple[str | Mapping[str, Any], ...]:
    """``library`` as a tuple, each gait a preset name or a valid gait-parameter mapping; at
    least two gaits, with a gait action (``action_mode`` ``"gait"`` or ``"full"``) and no
    ``pattern_action``, or none at all."""
    if isinstance(library, (str, Mapping)) or not isinstance(library, (list, tuple)):
        raise ConfigError(
            "gait_library must be a list of gaits (preset names or gait-parameter mappings), "
            f"got {library!r}"
        )
    if not library:
        return ()
    if len(library) < 2:
        raise ConfigError(f"gait_library needs at least two gaits to choose from, got {library!r}")
    if action_mode not in ("gait", "full"):
        raise ConfigError(
            "gait_library needs a gait action (action_mode 'gait' or 'full'), got "
            f"action_mode {action_mode!r}"
        )
    if pattern_action:
        raise ConfigError(
            "gait_library and pattern_action exclude each other: each library gait has its own "
            "pattern"
        )
    for k, gait in enumerate(library):
        if isinstance(gait, str):
            continue
        if not isinstance(gait, Mapping):
            raise ConfigError(
                f"gait_library[{k}] must be a preset name or a mapping of gait parameters, "
                f"got {gait!r}"
            )
        try:
            GaitParams.from_dict(gait)
        except ConfigError as exc:
            raise ConfigError(f"gait_library[{k}]: {exc}") from None
    return tuple(library)


def resolve_gait_library(
    library: tuple[str | Mapping[str, Any], ...],
    base_params: GaitParams,
    presets: Mapping[str, Any],
    robot: RobotDescription,
) -> tuple[GaitParams, ...]:
    """The gaits of a checked ``library``, each within ``robot``'s bounds (`check_params`): a
    preset's parameters by name (``presets``: the robot's), a mapping over ``base_params`` (the
    env's gait)."""
    out = []
    for k, entry in enumerate(library):
        try:
            if isinstance(entry, str):
                if entry not in presets:
                    raise ConfigError(
                        f"no preset {entry!r} for robot {robot.name!r}; allowed: {sorted(presets)}"
                    )
                gait = presets[entry].params
            else:
                base = base_params.to_dict()
                if "pattern" in entry:
                    del base["phase_offsets"]
                gait = GaitParams.from_dict({**base, **entry})
            check_params(gait, robot)
        except ConfigError as exc:
            raise ConfigError(f"gait_library[{k}]: {exc}") from None
        out.append(gait)
    return tuple(out)

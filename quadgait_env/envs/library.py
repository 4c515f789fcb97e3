"""The gait library: whole gaits a ``gait_library`` action chooses from (`EnvConfig`): their
check when the config is made, and their resolution into `GaitParams` (and, for entries that
carry a gait's walker settings, `WalkerConfig`) when the env is."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from quadgait_env.errors import ConfigError
from quadgait_env.gait.params import GaitParams, check_params
from quadgait_env.gait.walker_types import GAIT_SETTINGS, WalkerConfig
from quadgait_env.robots import RobotDescription

__all__ = ["check_gait_library", "resolve_gait_library", "resolve_library_settings"]

#: The key of a library mapping that holds the gait's walker settings (`GAIT_SETTINGS`).
WALKER_KEY = "walker"


def check_gait_library(
    library: Any, action_mode: str, pattern_action: bool, motions: bool = False
) -> tuple[str | Mapping[str, Any], ...]:
    """``library`` as a tuple, each gait a preset name or a valid gait-parameter mapping (its
    ``walker`` entry, if any, a mapping of `GAIT_SETTINGS`, not with the motion state machine:
    ``motions``); at least two gaits, with a gait action (``action_mode`` ``"gait"`` or
    ``"full"``) and no ``pattern_action``, or none at all."""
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
            GaitParams.from_dict({key: v for key, v in gait.items() if key != WALKER_KEY})
            if WALKER_KEY in gait:
                _check_settings(gait[WALKER_KEY], motions)
        except ConfigError as exc:
            raise ConfigError(f"gait_library[{k}]: {exc}") from None
    return tuple(library)


def _check_settings(settings: Any, motions: bool) -> None:
    """A library gait's ``walker`` entry: a mapping of `GAIT_SETTINGS` to valid values."""
    if motions:
        raise ConfigError(
            "a gait's walker settings need the walker controller: not with motion_requests or "
            "recover (the motion state machine keeps the env's walker settings)"
        )
    if not isinstance(settings, Mapping):
        raise ConfigError(f"walker must be a mapping of walker settings, got {settings!r}")
    unknown = sorted(set(settings) - set(GAIT_SETTINGS))
    if unknown:
        raise ConfigError(
            f"walker settings {unknown} cannot change with the gait; allowed: {list(GAIT_SETTINGS)}"
        )
    WalkerConfig().updated(settings)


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
                values = {key: v for key, v in entry.items() if key != WALKER_KEY}
                gait = GaitParams.from_dict({**base, **values})
            check_params(gait, robot)
        except ConfigError as exc:
            raise ConfigError(f"gait_library[{k}]: {exc}") from None
        out.append(gait)
    return tuple(out)


def resolve_library_settings(
    library: tuple[str | Mapping[str, Any], ...], config: WalkerConfig
) -> tuple[WalkerConfig, ...]:
    """Each gait's walker settings: the env's ``config`` with the gait's ``walker`` entry over
    it (a preset name's: ``config`` itself). Empty when no gait carries walker settings (the
    walker then keeps ``config`` whichever gait is chosen)."""
    if not any(isinstance(entry, Mapping) and WALKER_KEY in entry for entry in library):
        return ()
    return tuple(
        config.updated(entry[WALKER_KEY])
        if isinstance(entry, Mapping) and WALKER_KEY in entry
        else config
        for entry in library
    )

"""The hand-tuned gait presets of each robot: package data, read through `importlib.resources`.

``presets/<robot>.yaml`` maps preset names to ``{description, params, walker}``: `GaitParams`
fields over the robot's defaults (`GaitParams.for_robot`, within the robot's bounds) and
`WalkerConfig` fields over the robot's (`WalkerConfig.for_robot`), each read by the strict
loader (`quadgait_env.schema`), so an unknown key is an error naming it. Shipped inside the
package, so an installed wheel finds them.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from quadgait_env.errors import ConfigError
from quadgait_env.gait.params import GaitParams
from quadgait_env.gait.walker_types import WalkerConfig
from quadgait_env.robots import get_robot
from quadgait_env.schema import check_keys, load_yaml, parse_yaml

__all__ = ["GaitPreset", "load_gait_presets", "preset_names"]

_PRESET_KEYS = ("description", "params", "walker")


@dataclass(frozen=True)
class GaitPreset:
    """A named, hand-tuned walker set-up: gait parameters and engine settings."""

    name: str
    params: GaitParams
    walker: WalkerConfig = field(default_factory=WalkerConfig)  # the ERS-210's
    description: str = ""


def _package_text(robot: str) -> tuple[str, str]:
    files = resources.files(__name__)
    shipped = sorted(p.name[: -len(".yaml")] for p in files.iterdir() if p.name.endswith(".yaml"))
    if robot not in shipped:
        raise ConfigError(f"no gait presets for robot {robot!r}; allowed: {shipped}")
    return files.joinpath(f"{robot}.yaml").read_text(encoding="utf-8"), f"presets/{robot}.yaml"


def load_gait_presets(
    robot: str = "ers210", path: str | Path | None = None
) -> dict[str, GaitPreset]:
    """The presets of ``robot`` (the package's ``presets/<robot>.yaml``), or of the file
    ``path`` for ``robot``: ``{name: GaitPreset}`` in file order."""
    get_robot(robot)
    if path is None:
        text, source = _package_text(robot)
        data = parse_yaml(text, source)
    else:
        source = str(path)
        data = load_yaml(path)
    if not isinstance(data, Mapping) or not data:
        raise ConfigError(f"{source} must map preset names to settings")
    presets = {}
    for name, entry in data.items():
        if not isinstance(entry, Mapping):
            raise ConfigError(
                f"{source}: preset {name!r} must be a mapping with keys {_PRESET_KEYS}"
            )
        try:
            check_keys("key", entry, _PRESET_KEYS)
            params = GaitParams.for_robot(robot, **(entry.get("params") or {}))
            walker = WalkerConfig.for_robot(robot, entry.get("walker") or {})
        except ConfigError as exc:
            raise ConfigError(f"{source}: preset {name!r}: {exc}") from None
        presets[str(name)] = GaitPreset(
            str(name), params, walker, str(entry.get("description", ""))
        )
    return presets


def preset_names(robot: str = "ers210") -> list[str]:
    """The names of ``robot``'s presets, in file order."""
    return list(load_gait_presets(robot))

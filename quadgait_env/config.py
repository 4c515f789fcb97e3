"""Configuration files: a strict YAML loader and the hand-tuned gait presets.

YAML only overrides the typed defaults of the frozen dataclasses (`GaitParams`,
`WalkerConfig`); unknown keys are rejected by name, numbers written as strings (YAML reads
``1e-3`` as a string) are coerced, and nothing is ever evaluated.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from quadgait_env.errors import ConfigError
from quadgait_env.gait.params import GaitParams
from quadgait_env.gait.walker import WalkerConfig

__all__ = ["CONFIG_DIR", "GaitPreset", "load_gait_presets", "load_yaml"]

#: The repository's ``configs/`` folder.
CONFIG_DIR = Path(__file__).resolve().parents[1] / "configs"


def load_yaml(path: str | Path) -> Any:
    """Parses a YAML file safely; a missing file or bad YAML raises `ConfigError` naming it."""
    p = Path(path)
    try:
        with p.open(encoding="utf-8") as f:
            return yaml.safe_load(f)
    except FileNotFoundError:
        raise ConfigError(f"config file not found: {p}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{p} is not valid YAML: {exc}") from None


@dataclass(frozen=True)
class GaitPreset:
    """A named, hand-tuned walker set-up: gait parameters and engine settings."""

    name: str
    params: GaitParams
    walker: WalkerConfig = field(default_factory=WalkerConfig)
    description: str = ""


_PRESET_KEYS = ("description", "params", "walker")


def load_gait_presets(path: str | Path | None = None) -> dict[str, GaitPreset]:
    """Reads gait presets (default ``configs/gaits.yaml``): ``{name: {params, walker}}``."""
    source = Path(path) if path is not None else CONFIG_DIR / "gaits.yaml"
    data = load_yaml(source)
    if not isinstance(data, Mapping) or not data:
        raise ConfigError(f"{source} must map preset names to settings")
    presets = {}
    for name, entry in data.items():
        if not isinstance(entry, Mapping):
            raise ConfigError(
                f"{source}: preset {name!r} must be a mapping with keys {_PRESET_KEYS}"
            )
        unknown = sorted(set(entry) - set(_PRESET_KEYS))
        if unknown:
            allowed = list(_PRESET_KEYS)
            raise ConfigError(
                f"{source}: preset {name!r}: unknown key(s) {unknown}; allowed: {allowed}"
            )
        try:
            params = GaitParams.from_dict(entry.get("params") or {})
            walker = WalkerConfig.from_dict(entry.get("walker") or {})
        except ConfigError as exc:
            raise ConfigError(f"{source}: preset {name!r}: {exc}") from None
        presets[str(name)] = GaitPreset(
            str(name), params, walker, str(entry.get("description", ""))
        )
    return presets

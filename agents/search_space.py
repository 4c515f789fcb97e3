"""The walker settings a search varies beside the gait parameters (`SearchConfig.walker_fields`).

A numeric setting (`WALKER_SEARCH_BOUNDS`: the swing margin, the lift's servo share...) is a
trial parameter ``walker.<name>`` in [-1, 1], mapped linearly onto its bounds (narrowed by the
search config's ``bounds``, as the gait fields' `param_bounds` are: `search_bounds`) like a
gait field, so that CMA-ES searches it with the gait in one normalised space; a choice
(`WALKER_SEARCH_CHOICES`: the air path's shape, mid-swing re-targeting, landing at the servos)
is a categorical trial parameter (CMA-ES leaves those to Optuna's independent sampler). A
trial's values go over the study's ``env_kwargs["walker_overrides"]``; the search starts from
the preset's own settings.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Protocol

import numpy as np
import optuna

from quadgait_env.errors import ConfigError, check_choice, check_finite
from quadgait_env.gait.params import PARAM_BOUNDS, GaitParams, param_bounds, to_normalized
from quadgait_env.gait.walker_types import (
    WALKER_SEARCH_BOUNDS,
    WALKER_SEARCH_CHOICES,
    WalkerConfig,
)
from quadgait_env.presets import load_gait_presets

__all__ = [
    "PREFIX",
    "Bounds",
    "Searched",
    "check_walker_fields",
    "config_bounds",
    "robot_of",
    "search_bounds",
    "start_point",
    "suggest_walker",
    "walker_env_kwargs",
    "walker_values",
    "walker_x0",
    "with_gait_overrides",
]


class Searched(Protocol):
    """What these helpers read of an `agents.config.SearchConfig` (which validates its fields
    with this module, so that it cannot be imported here)."""

    @property
    def fields(self) -> tuple[str, ...]: ...
    @property
    def walker_fields(self) -> tuple[str, ...]: ...
    @property
    def bounds(self) -> dict[str, tuple[float, float]]: ...
    @property
    def env_kwargs(self) -> dict[str, Any]: ...
    @property
    def preset(self) -> str: ...


#: Trial parameters of walker settings are named ``walker.<setting>`` (apart from gait fields).
PREFIX = "walker."
SEARCHABLE = (*WALKER_SEARCH_BOUNDS, *WALKER_SEARCH_CHOICES)
Bounds = Mapping[str, tuple[float, float]]


def check_walker_fields(names: Sequence[str]) -> tuple[str, ...]:
    """``names`` as a tuple, each a searchable walker setting (else `ConfigError`)."""
    if isinstance(names, str) or not isinstance(names, tuple | list):
        raise ConfigError(f"walker_fields must be a list of setting names, got {names!r}")
    for name in names:
        check_choice("search walker field", name, SEARCHABLE)
    return tuple(names)


def search_bounds(
    bounds: Mapping[str, Any], fields: Sequence[str], walker_fields: Sequence[str], robot: str
) -> tuple[dict[str, tuple[float, float]], dict[str, tuple[float, float]]]:
    """The (gait, walker) bounds a search maps its [-1, 1] parameters onto: ``robot``'s
    `param_bounds` and `WALKER_SEARCH_BOUNDS`, narrowed by ``bounds`` (a config's
    ``{field: [low, high]}``, each field one that is searched and inside its physical bounds);
    else `ConfigError` naming the field."""
    gait, walker = dict(param_bounds(robot)), dict(WALKER_SEARCH_BOUNDS)
    for name, value in bounds.items():
        table = gait if name in fields else walker if name in walker_fields else None
        if table is None or name not in table:
            numeric = [*fields, *(f for f in walker_fields if f in WALKER_SEARCH_BOUNDS)]
            raise ConfigError(f"bounds of {name!r}: not a searched number; allowed: {numeric}")
        if not isinstance(value, Sequence) or isinstance(value, str) or len(value) != 2:
            raise ConfigError(f"bounds of {name!r} must be [low, high], got {value!r}")
        check_finite(f"bounds of {name!r}", value)
        low, high = (float(v) for v in value)
        outer = table[name]
        if not outer[0] <= low < high <= outer[1]:
            raise ConfigError(
                f"bounds of {name!r} must satisfy {outer[0]} <= low < high <= {outer[1]}, "
                f"got {list(value)!r}"
            )
        table[name] = (low, high)
    return gait, walker


def _to_unit(value: float, bounds: tuple[float, float]) -> float:
    low, high = bounds
    return max(-1.0, min(1.0, 2.0 * (float(value) - low) / (high - low) - 1.0))


def _from_unit(x: float, bounds: tuple[float, float]) -> float:
    low, high = bounds
    return low + 0.5 * (max(-1.0, min(1.0, float(x))) + 1.0) * (high - low)


def walker_x0(
    walker: WalkerConfig, names: Sequence[str], bounds: Bounds = WALKER_SEARCH_BOUNDS
) -> dict[str, Any]:
    """The trial parameters of ``walker``'s own settings (the search's start; a number outside
    ``bounds`` at the nearest bound). A setting that is off (``lift_servo_share`` None: the
    lift not counted) starts at its upper bound, the nearest to off."""
    out: dict[str, Any] = {}
    for name in names:
        value = getattr(walker, name)
        if name in WALKER_SEARCH_CHOICES:
            out[PREFIX + name] = value
        else:
            value = bounds[name][1] if value is None else value
            out[PREFIX + name] = _to_unit(value, bounds[name])
    return out


def suggest_walker(
    trial: optuna.Trial, names: Sequence[str], bounds: Bounds = WALKER_SEARCH_BOUNDS
) -> dict[str, Any]:
    """The trial's walker settings (absolute values), suggested by its sampler."""
    out: dict[str, Any] = {}
    for name in names:
        if name in WALKER_SEARCH_CHOICES:
            out[PREFIX + name] = trial.suggest_categorical(
                PREFIX + name, list(WALKER_SEARCH_CHOICES[name])
            )
        else:
            out[PREFIX + name] = trial.suggest_float(PREFIX + name, -1.0, 1.0)
    return walker_values(out, names, bounds)


def walker_values(
    trial_params: Mapping[str, Any], names: Sequence[str], bounds: Bounds = WALKER_SEARCH_BOUNDS
) -> dict[str, Any]:
    """The walker settings (absolute values) of a trial's parameters."""
    out: dict[str, Any] = {}
    for name in names:
        value = trial_params[PREFIX + name]
        out[name] = value if name in WALKER_SEARCH_CHOICES else _from_unit(value, bounds[name])
    return out


def walker_env_kwargs(env_kwargs: Mapping[str, Any], values: Mapping[str, Any]) -> dict[str, Any]:
    """``env_kwargs`` with ``values`` over its ``walker_overrides``."""
    if not values:
        return dict(env_kwargs)
    overrides = {**(env_kwargs.get("walker_overrides") or {}), **values}
    return {**env_kwargs, "walker_overrides": overrides}


def robot_of(config: Searched) -> str:
    """The robot a search walks (its ``env_kwargs``' ``robot``, default the ERS-210)."""
    return str(config.env_kwargs.get("robot", "ers210"))


def config_bounds(
    config: Searched,
) -> tuple[dict[str, tuple[float, float]], dict[str, tuple[float, float]]]:
    """The (gait, walker) bounds a search's [-1, 1] parameters map onto (`search_bounds`)."""
    return search_bounds(config.bounds, config.fields, config.walker_fields, robot_of(config))


def with_gait_overrides(params: GaitParams, config: Searched) -> GaitParams:
    """``params`` under the config's ``env_kwargs["gait_overrides"]``, checked as the env checks
    them: the gait a search's env starts in, CMA-ES's first point and every trial's unsearched
    fields, so that a search can go on from an earlier search's best gait given so."""
    overrides = dict(config.env_kwargs.get("gait_overrides") or {})
    for name, value in overrides.items():
        check_choice("gait_overrides field", name, PARAM_BOUNDS)
        check_finite(f"gait_overrides[{name!r}]", value)
    return params.replace(**overrides)


def start_point(config: Searched, choices: bool = False) -> dict[str, Any]:
    """The start's point (`with_gait_overrides`): its gait fields and the preset's walker settings
    (under the config's ``walker_overrides``) as trial parameters, clipped to [-1, 1]; the
    walker's choices only with ``choices`` (CMA-ES's start has numbers only)."""
    preset = load_gait_presets(robot_of(config))[config.preset]
    gait_bounds, walker_bounds = config_bounds(config)
    x0 = np.clip(
        to_normalized(with_gait_overrides(preset.params, config), config.fields, gait_bounds),
        -1.0,
        1.0,
    )
    walker = preset.walker.updated(config.env_kwargs.get("walker_overrides") or {})
    start = walker_x0(walker, config.walker_fields, walker_bounds)
    if not choices:
        start = {k: v for k, v in start.items() if isinstance(v, float)}
    return {**dict(zip(config.fields, x0.tolist(), strict=True)), **start}

"""The one strict loader: mappings (YAML, keyword arguments) onto frozen config dataclasses.

The dataclass is the schema (defaults, units, validation in ``__post_init__``); a mapping only
overrides it. Every config class of the package goes through `from_mapping`: an unknown key is
rejected by name with the allowed ones; a number written as a string (YAML 1.1 reads ``1e-3`` as
a string) is coerced by the type of the field's default; a list becomes a tuple where the default
is a tuple; a nested mapping fills a nested dataclass field. Nothing is ever evaluated.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any, TypeVar

import yaml

from quadgait_env.errors import ConfigError

__all__ = ["check_keys", "from_mapping", "load_yaml", "parse_yaml", "to_number"]

_T = TypeVar("_T")


def parse_yaml(text: str, source: str) -> Any:
    """Parses YAML text safely; bad YAML raises `ConfigError` naming ``source``."""
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ConfigError(f"{source} is not valid YAML: {exc}") from None


def load_yaml(path: str | Path) -> Any:
    """Parses a YAML file safely; a missing file or bad YAML raises `ConfigError` naming it."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(f"config file not found: {p}") from None
    return parse_yaml(text, str(p))


def check_keys(what: str, values: Mapping[str, Any], allowed: Iterable[str]) -> None:
    """Raises `ConfigError` naming the keys of ``values`` outside ``allowed`` (and listing those).

    Args:
        what: what the keys are, for the message (``"gait parameter"``).
        values: the mapping to check; anything else is rejected too.
        allowed: the keys it may have.
    """
    if not isinstance(values, Mapping):
        raise ConfigError(f"{what}s must be given as a mapping, got {type(values).__name__}")
    known = set(allowed)
    unknown = sorted(str(k) for k in set(values) - known)
    if unknown:
        raise ConfigError(f"unknown {what}(s) {unknown}; allowed: {sorted(known)}")


def to_number(name: str, value: Any, kind: type = float) -> Any:
    """``value`` as an int or float (strings like ``"1e6"`` accepted), else a `ConfigError`."""
    if isinstance(value, bool):
        raise ConfigError(f"{name} must be a number, got {value!r}")
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} must be a number, got {value!r}") from None
    if kind is int:
        if not math.isfinite(number) or number != int(number):
            raise ConfigError(f"{name} must be a whole number, got {value!r}")
        return int(number)
    return number


def _default(f: dataclasses.Field[Any]) -> Any:
    if f.default is not dataclasses.MISSING:
        return f.default
    if f.default_factory is not dataclasses.MISSING:
        return f.default_factory()
    return dataclasses.MISSING


def from_mapping(cls: type[_T], values: Mapping[str, Any], what: str) -> _T:
    """An instance of the dataclass ``cls`` from a mapping of field overrides.

    Args:
        cls: a (frozen) dataclass; its ``__post_init__`` validates the values.
        values: field names to values.
        what: what a key is, for messages (``"walker setting"``).

    Raises:
        ConfigError: an unknown key, a non-numeric string for a numeric field, or whatever the
            dataclass itself rejects.
    """
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}  # type: ignore[arg-type]
    check_keys(what, values, fields)
    data: dict[str, Any] = {}
    for name, value in values.items():
        default = _default(fields[name])
        if dataclasses.is_dataclass(default) and isinstance(value, Mapping):
            value = from_mapping(type(default), value, f"{name} setting")
        elif isinstance(default, float | int) and not isinstance(default, bool):
            if isinstance(value, str):
                value = to_number(name, value, type(default))
        elif isinstance(default, tuple) and isinstance(value, list):
            value = tuple(value)
        data[name] = value
    return cls(**data)

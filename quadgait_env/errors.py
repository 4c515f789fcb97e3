"""One exception hierarchy for the whole package.

Every message names what was wrong, the value received and what is allowed, so a user can fix
the call without reading the source.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from numbers import Real
from typing import Any

import numpy as np
import numpy.typing as npt

__all__ = [
    "ConfigError",
    "QuadGaitError",
    "as_pair",
    "as_vector",
    "check_choice",
    "check_finite",
    "check_in_range",
    "check_number",
    "is_number",
]


class QuadGaitError(ValueError):
    """Base class of every error raised on bad input by quadgait."""


class ConfigError(QuadGaitError):
    """A parameter, configuration key or keyword argument is invalid."""


def check_finite(name: str, value: Any) -> None:
    """Raises `QuadGaitError` unless ``value`` (a number or a sequence of numbers) is finite.

    Args:
        name: the field's name, used in the message.
        value: a scalar or an iterable of scalars.
    """
    values = value if isinstance(value, Iterable) else (value,)
    for v in values:
        try:
            ok = math.isfinite(float(v))
        except (TypeError, ValueError):
            raise QuadGaitError(f"{name} must be a finite number, got {value!r}") from None
        if not ok:
            raise QuadGaitError(f"{name} must be finite, got {value!r}")


def is_number(value: Any) -> bool:
    """True for one real number (int, float or NumPy's; a bool, a string or a list is not one)."""
    return isinstance(value, Real) and not isinstance(value, bool)


def check_number(name: str, value: Any) -> None:
    """Raises `QuadGaitError` unless ``value`` is one finite number (`is_number`)."""
    if not is_number(value):
        raise QuadGaitError(f"{name} must be a finite number, got {value!r}")
    check_finite(name, value)


def check_in_range(name: str, value: float, low: float, high: float) -> None:
    """Raises `ConfigError` unless ``value`` is one number with ``low <= value <= high`` (and
    finite, `is_number`)."""
    if not is_number(value):
        raise ConfigError(f"{name} must be a number in [{low}, {high}], got {value!r}")
    check_finite(name, value)
    if not low <= value <= high:
        raise ConfigError(f"{name} must be in [{low}, {high}], got {value!r}")


def as_pair(name: str, value: Any) -> tuple[float, float]:
    """``value`` as two finite floats ``(first, second)``, or a `ConfigError` naming ``name``
    (a range's bounds are checked against each other by the caller)."""
    if (
        isinstance(value, str)
        or not isinstance(value, tuple | list | np.ndarray)
        or len(value) != 2
        or not all(is_number(v) for v in value)
    ):
        raise ConfigError(f"{name} must be two numbers (low, high), got {value!r}")
    low, high = float(value[0]), float(value[1])
    if not (math.isfinite(low) and math.isfinite(high)):
        raise ConfigError(f"{name} must be finite, got {value!r}")
    return low, high


def check_choice(name: str, value: object, choices: Iterable[object]) -> None:
    """Raises `ConfigError` unless ``value`` is one of ``choices`` (listed in the message)."""
    options = list(choices)
    if value not in options:
        listed = ", ".join(repr(c) for c in options)
        raise ConfigError(f"unknown {name} {value!r}; allowed: {listed}")


def as_vector(name: str, value: Any, size: int, labels: str = "") -> npt.NDArray[np.float64]:
    """``value`` as a finite float vector of ``size`` entries, or a `QuadGaitError` saying why.

    Args:
        name: the argument's name, for the message.
        value: anything array-like.
        size: the required number of entries.
        labels: how the entries are called, e.g. ``"(vx, vy, omega)"``.
    """
    try:
        arr = np.asarray(value, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        problem = f"must be {size} numbers, got {value!r}"
    else:
        if arr.shape != (size,):
            problem = f"must have {size} entries, got {arr.shape[0]}: {value!r}"
        elif not all(map(math.isfinite, arr.tolist())):  # (plain floats: a few entries)
            problem = f"must be finite, got {arr.tolist()}"
        else:
            return arr
    # (The message is built only here: this check runs on every request of the walker.)
    raise QuadGaitError(f"{name} {labels}".rstrip() + f" {problem}") from None

"""`GaitParams`: the walker's parameters in SI units, their bounds, and the [-1, 1] mapping.

Every robot has its own bounds table (`RobotDescription.gait_bounds`, read through
`param_bounds`; `PARAM_BOUNDS` is the ERS-210's): the ranges a gait action or a search spans
and the robot's walker accepts (`check_params`). A `GaitParams` itself is checked against the
hull of every known robot's bounds, so that its numbers are plausible for some robot.
`to_normalized` / `from_normalized` are the only places that map agent actions to physical
values and back.

Which parameters change how (seed §2.3): β, cycle time and the phase offsets are *interpolated*
linearly by the walker's clock (no phase jump), body height, pitch and sway C¹ (no body jump, no
step in the trunk's velocity: `clock.SmoothRamp`); the step height,
the pickup / set-down velocities, the neutral stance and the spread are *replaced* and take
effect at the next lift-off, because a foot on the ground cannot move (no slip).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Final

import numpy as np
import numpy.typing as npt

from quadgait_env.constants import LEGS
from quadgait_env.errors import ConfigError, QuadGaitError, check_choice, check_finite
from quadgait_env.robots import ROBOTS, RobotDescription, get_robot
from quadgait_env.robots.ers210 import ERS210_GAIT_BOUNDS
from quadgait_env.schema import check_keys, from_mapping

__all__ = [
    "GAIT_PATTERNS",
    "PARAM_BOUNDS",
    "TUNABLE_FIELDS",
    "Bounds",
    "GaitParams",
    "check_params",
    "denormalize",
    "from_normalized",
    "normalize",
    "param_bounds",
    "to_normalized",
]

FloatArray = npt.NDArray[np.float64]

#: Lift-off phase of each leg (fraction of the cycle), leg order LF, RF, LH, RH.
GAIT_PATTERNS: Final[Mapping[str, tuple[float, float, float, float]]] = {
    # The seed's crawl: LF, RH, RF, LH, a quarter cycle apart.
    "crawl": (0.0, 0.5, 0.75, 0.25),
    "trot": (0.0, 0.5, 0.5, 0.0),
    "pace": (0.0, 0.5, 0.0, 0.5),
    "bound": (0.0, 0.0, 0.5, 0.5),
}

#: ``{parameter: (low, high)}``, SI units.
Bounds = Mapping[str, tuple[float, float]]

#: The ERS-210's bounds (low, high) of every scalar parameter, SI units (`param_bounds`).
PARAM_BOUNDS: Final[Bounds] = ERS210_GAIT_BOUNDS

#: What any `GaitParams` must satisfy: the hull of every known robot's bounds.
_LIMITS: Final[Bounds] = {
    name: (
        min(r.gait_bounds[name][0] for r in ROBOTS.values()),
        max(r.gait_bounds[name][1] for r in ROBOTS.values()),
    )
    for name in PARAM_BOUNDS
}


def param_bounds(robot: str | RobotDescription = "ers210") -> Bounds:
    """The gait-parameter bounds of ``robot`` (`RobotDescription.gait_bounds`)."""
    return (get_robot(robot) if isinstance(robot, str) else robot).gait_bounds


#: The parameters an agent tunes by default, in action order.
TUNABLE_FIELDS: Final[tuple[str, ...]] = (
    "beta",
    "cycle_time_s",
    "step_height_m",
    "spread_m",
    "body_height_m",
    "body_pitch_rad",
)

_UNITS: Final[Mapping[str, str]] = {
    "cycle_time_s": " s",
    "step_height_m": " m",
    "spread_m": " m",
    "body_height_m": " m",
    "body_pitch_rad": " rad",
    "sway_m": " m",
    "lift_velocity_mps": " m/s",
    "touchdown_velocity_mps": " m/s",
}


@dataclass(frozen=True)
class GaitParams:
    """Parameters of the walk engine, SI units; bounds in `PARAM_BOUNDS`.

    Attributes:
        beta: duty factor β, the fraction of the cycle each foot is down; 0.75 crawl, 0.5 trot,
            1 standing.
        cycle_time_s: duration of one walk cycle.
        step_height_m: air-path apex above the lift-off / target height.
        spread_m: lateral offset added to every neutral point (outward positive).
        turn_spread: fractional widening of the stance at the fastest turn (seed: 0.2); scales
            linearly with |ω| / max ω.
        body_height_m: shoulder-axis height above the ground.
        body_pitch_rad: trunk pitch, nose down positive.
        neutral_front_x_m, neutral_hind_x_m: fore/aft neutral foot positions (body frame).
        neutral_front_y_m, neutral_hind_y_m: lateral neutral foot positions (left legs; mirrored).
        sway_m: amplitude of the trunk's shift toward the support polygon, away from the leg in
            the air (the crawl's centre-of-mass shift; cancels out for the trot).
        lift_velocity_mps, touchdown_velocity_mps: constant z speeds at pickup and set-down.
        neutral_phase: fraction of the stance at which the foot passes neutral (time t2).
        air_ramp: with the held air path (`WalkerConfig.air_path` ``"held"``), the fraction of
            each half of the swing spent accelerating to (or from) the held foot speed
            (`gait.air_path`); unused by the seed's air path.
        phase_offsets: lift-off phase of each leg (LF, RF, LH, RH) in [0, 1).
    """

    beta: float = 0.75
    cycle_time_s: float = 1.2
    step_height_m: float = 0.012
    spread_m: float = 0.0
    turn_spread: float = 0.2
    body_height_m: float = 0.115
    body_pitch_rad: float = 0.0
    neutral_front_x_m: float = 0.065
    neutral_hind_x_m: float = -0.055
    neutral_front_y_m: float = 0.075
    neutral_hind_y_m: float = 0.075
    sway_m: float = 0.012
    lift_velocity_mps: float = 0.05
    touchdown_velocity_mps: float = 0.05
    neutral_phase: float = 0.5
    air_ramp: float = 0.3
    phase_offsets: tuple[float, float, float, float] = GAIT_PATTERNS["crawl"]

    def __post_init__(self) -> None:
        # Runs for every agent step of the gait action mode: kept to plain comparisons, a float
        # within its (finite) limits passing with one test (NaN fails every comparison).
        values = self.__dict__
        for name, (low, high) in _LIMITS.items():
            value = values[name]
            if type(value) is float and low <= value <= high:
                continue
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ConfigError(f"{name} must be a number, got {value!r}")
            if not math.isfinite(value):
                raise ConfigError(f"{name} must be finite, got {value!r}")
            if not low <= value <= high:
                unit = _UNITS.get(name, "")
                raise ConfigError(f"{name} must be in [{low}, {high}]{unit}, got {value!r}")
            if type(value) is not float:
                object.__setattr__(self, name, float(value))
        given = self.phase_offsets
        if (
            type(given) is tuple
            and len(given) == len(LEGS)
            and all(type(o) is float and 0.0 <= o < 1.0 for o in given)
        ):
            return
        if isinstance(given, str) or not isinstance(given, Sequence | np.ndarray):
            raise ConfigError(f"phase_offsets must be one number per leg {LEGS}, got {given!r}")
        offsets = tuple(given)
        if len(offsets) != len(LEGS):
            raise ConfigError(f"phase_offsets must have one entry per leg {LEGS}, got {offsets!r}")
        check_finite("phase_offsets", offsets)
        if any(not 0.0 <= o < 1.0 for o in offsets):
            raise ConfigError(f"phase_offsets must each be in [0, 1), got {offsets!r}")
        object.__setattr__(self, "phase_offsets", tuple(float(o) for o in offsets))

    @classmethod
    def for_pattern(cls, pattern: str, **changes: Any) -> GaitParams:
        """Parameters with the phase offsets of a named gait pattern (`GAIT_PATTERNS`)."""
        check_choice("gait pattern", pattern, GAIT_PATTERNS)
        return cls(phase_offsets=GAIT_PATTERNS[pattern], **changes)

    @classmethod
    def for_robot(cls, robot: str | RobotDescription, **changes: Any) -> GaitParams:
        """The default stance and crawl of ``robot`` (`RobotDescription.gait_defaults`; the
        class defaults are the ERS-210's) with ``changes``; ``pattern`` may name the phase
        offsets."""
        r = get_robot(robot) if isinstance(robot, str) else robot
        params = cls.from_dict({**r.gait_defaults, **changes})
        check_params(params, r)
        return params

    @classmethod
    def from_dict(cls, values: Mapping[str, Any]) -> GaitParams:
        """Strict constructor from a mapping: unknown keys are rejected by name.

        ``pattern: crawl`` (a `GAIT_PATTERNS` name) may stand in for ``phase_offsets``.
        """
        if not isinstance(values, Mapping):
            raise ConfigError(f"gait parameters must be a mapping, got {type(values).__name__}")
        data = dict(values)
        pattern = data.pop("pattern", None)
        check_keys("gait parameter", data, [*(f.name for f in dataclasses.fields(cls)), "pattern"])
        if pattern is not None:
            if "phase_offsets" in data:
                raise ConfigError("give either 'pattern' or 'phase_offsets', not both")
            check_choice("gait pattern", pattern, GAIT_PATTERNS)
            data["phase_offsets"] = GAIT_PATTERNS[pattern]
        return from_mapping(cls, data, "gait parameter")

    def to_dict(self) -> dict[str, Any]:
        """Plain mapping (phase offsets as a list), the inverse of `from_dict`."""
        out = dataclasses.asdict(self)
        out["phase_offsets"] = list(self.phase_offsets)
        return out

    def replace(self, **changes: Any) -> GaitParams:
        """A copy with ``changes`` applied (validated)."""
        if not changes.keys() <= _FIELD_NAMES:
            unknown = sorted(set(changes) - _FIELD_NAMES)
            raise ConfigError(f"unknown gait parameter(s) {unknown}")
        # The fields' own values and the changes through __init__ (and so __post_init__): what
        # dataclasses.replace does, without its per-field introspection (every gait action).
        return type(self)(**{**self.__dict__, **changes})

    @property
    def pattern(self) -> str | None:
        """Name of the gait pattern whose phase offsets these are, or None."""
        for name, offsets in GAIT_PATTERNS.items():
            if all(math.isclose(a, b) for a, b in zip(offsets, self.phase_offsets, strict=True)):
                return name
        return None

    def neutral_b(self) -> FloatArray:
        """(4, 2) m, neutral (x, y) foot positions in the body frame with ``spread_m``, no turn."""
        return np.array(self.neutral_rows())

    def neutral_rows(self) -> list[tuple[float, float]]:
        """`neutral_b` as (x, y) float pairs, leg order LF, RF, LH, RH."""
        fx, hx, spread = self.neutral_front_x_m, self.neutral_hind_x_m, self.spread_m
        fy, hy = self.neutral_front_y_m + spread, self.neutral_hind_y_m + spread
        return [(fx, fy), (fx, -fy), (hx, hy), (hx, -hy)]


#: Every `GaitParams` field (all are init fields).
_FIELD_NAMES: Final[frozenset[str]] = frozenset(f.name for f in dataclasses.fields(GaitParams))


def check_params(params: object, robot: RobotDescription | None = None) -> None:
    """Raises `ConfigError` unless ``params`` is a `GaitParams` (within ``robot``'s bounds,
    `param_bounds`, when one is given)."""
    if not isinstance(params, GaitParams):
        raise ConfigError(f"params must be a GaitParams, got {type(params).__name__}")
    if robot is None:
        return
    for name, (low, high) in robot.gait_bounds.items():
        value = getattr(params, name)
        if not low <= value <= high:
            unit = _UNITS.get(name, "")
            raise ConfigError(
                f"{name} must be in [{low}, {high}]{unit} on robot {robot.name!r}, got {value!r}"
            )


def _check_fields(fields: Sequence[str]) -> None:
    if not PARAM_BOUNDS.keys() >= set(fields):
        for name in fields:
            check_choice("tunable parameter", name, PARAM_BOUNDS)


def to_normalized(
    params: GaitParams, fields: Sequence[str] = TUNABLE_FIELDS, bounds: Bounds = PARAM_BOUNDS
) -> FloatArray:
    """The ``fields`` of ``params`` mapped linearly from their ``bounds`` (default the
    ERS-210's; `param_bounds` gives a robot's) onto [-1, 1].

    Returns:
        (len(fields),) float64 array.
    """
    _check_fields(fields)
    out = np.empty(len(fields))
    for i, name in enumerate(fields):
        out[i] = normalize(getattr(params, name), *bounds[name])
    return out


def from_normalized(
    action: npt.ArrayLike,
    base: GaitParams | None = None,
    fields: Sequence[str] = TUNABLE_FIELDS,
    bounds: Bounds = PARAM_BOUNDS,
) -> GaitParams:
    """Parameters whose ``fields`` take the values of a normalised vector in [-1, 1].

    Entries outside [-1, 1] are clipped; -1 and +1 give exactly the lower and upper ``bounds``
    (default the ERS-210's; `param_bounds` gives a robot's). Fields not listed keep the values
    of ``base`` (default `GaitParams()`).

    Raises:
        QuadGaitError: on a wrong shape or a NaN / inf entry.
    """
    _check_fields(fields)
    a = np.asarray(action, dtype=np.float64)
    if a.shape != (len(fields),):
        raise QuadGaitError(
            f"normalised parameter vector must have shape ({len(fields)},) "
            f"for {tuple(fields)}, got {a.shape}"
        )
    values = a.tolist()
    if not all(map(math.isfinite, values)):
        raise QuadGaitError(f"normalised parameter vector must be finite, got {values}")
    changes = {}
    for name, x in zip(fields, (min(1.0, max(-1.0, v)) for v in values), strict=True):
        changes[name] = denormalize(x, *bounds[name])
    return (base or GaitParams()).replace(**changes)


def normalize(value: float, low: float, high: float) -> float:
    """``value`` mapped linearly from ``[low, high]`` onto [-1, 1] (`to_normalized`'s map)."""
    return (2.0 * value - low - high) / (high - low)


def denormalize(x: float, low: float, high: float) -> float:
    """``x`` in [-1, 1] mapped linearly onto ``[low, high]`` (`from_normalized`'s map): a convex
    combination, so that ±1 land exactly on the bounds."""
    return min(high, max(low, ((1.0 - x) * low + (1.0 + x) * high) / 2.0))

"""The walk engine of Bruce, Lenser and Veloso (RoboCup-2000), in pure NumPy.

Nothing here imports MuJoCo, Gymnasium or torch: the engine can drive a simulated robot, a real
one, or a unit test alike.
"""

from __future__ import annotations

from quadgait_env.frames import wrap_angle
from quadgait_env.gait.air_path import AirPath, plan_air_path
from quadgait_env.gait.body_path import (
    BodyPath,
    BodyPathLimits,
    BodyState,
    PathOrder,
    StitchReport,
    arc_state,
)
from quadgait_env.gait.clock import GaitClock, Ramp, SmoothRamp
from quadgait_env.gait.kinematics import IKResult, LegKinematics
from quadgait_env.gait.legs import Legs, LegsSnapshot, LegState
from quadgait_env.gait.params import (
    GAIT_PATTERNS,
    PARAM_BOUNDS,
    TUNABLE_FIELDS,
    GaitParams,
    from_normalized,
    to_normalized,
)
from quadgait_env.gait.placement import Placement, place_foot, spread_factor
from quadgait_env.gait.program import (
    Event,
    EventKind,
    ProgramPlayer,
    random_transition_program,
    scripted_tour,
)
from quadgait_env.gait.speed_limit import GaitSpeedLimit
from quadgait_env.gait.spline import (
    HERMITE_CUBIC,
    HERMITE_QUINTIC,
    PolySegment,
    cubic_hermite,
    quintic_hermite,
)
from quadgait_env.gait.walker import StitchEvent, Walker, WalkerConfig, WalkerCounters, WalkerOutput
from quadgait_env.gait.walker_types import GAIT_SETTINGS

__all__ = [
    "GAIT_PATTERNS",
    "GAIT_SETTINGS",
    "HERMITE_CUBIC",
    "HERMITE_QUINTIC",
    "PARAM_BOUNDS",
    "TUNABLE_FIELDS",
    "AirPath",
    "BodyPath",
    "BodyPathLimits",
    "BodyState",
    "Event",
    "EventKind",
    "GaitClock",
    "GaitParams",
    "GaitSpeedLimit",
    "IKResult",
    "LegKinematics",
    "LegState",
    "Legs",
    "LegsSnapshot",
    "PathOrder",
    "Placement",
    "PolySegment",
    "ProgramPlayer",
    "Ramp",
    "SmoothRamp",
    "StitchEvent",
    "StitchReport",
    "Walker",
    "WalkerConfig",
    "WalkerCounters",
    "WalkerOutput",
    "arc_state",
    "cubic_hermite",
    "from_normalized",
    "place_foot",
    "plan_air_path",
    "quintic_hermite",
    "random_transition_program",
    "scripted_tour",
    "spread_factor",
    "to_normalized",
    "wrap_angle",
]

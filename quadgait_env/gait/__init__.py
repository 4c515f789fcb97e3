"""The walk engine of Bruce, Lenser and Veloso (RoboCup-2000), in pure NumPy.

Nothing here imports MuJoCo, Gymnasium or torch: the engine can drive a simulated robot, a real
one, or a unit test alike.
"""

from __future__ import annotations

from quadgait_env.gait.body_path import (
    BodyPath,
    BodyPathLimits,
    BodyState,
    PathOrder,
    StitchReport,
    arc_state,
    wrap_angle,
)
from quadgait_env.gait.kinematics import IKResult, LegKinematics
from quadgait_env.gait.params import (
    GAIT_PATTERNS,
    PARAM_BOUNDS,
    TUNABLE_FIELDS,
    GaitParams,
    from_normalized,
    to_normalized,
)
from quadgait_env.gait.spline import (
    HERMITE_CUBIC,
    HERMITE_QUINTIC,
    PolySegment,
    cubic_hermite,
    quintic_hermite,
)

__all__ = [
    "GAIT_PATTERNS",
    "HERMITE_CUBIC",
    "HERMITE_QUINTIC",
    "PARAM_BOUNDS",
    "TUNABLE_FIELDS",
    "BodyPath",
    "BodyPathLimits",
    "BodyState",
    "GaitParams",
    "IKResult",
    "LegKinematics",
    "PathOrder",
    "PolySegment",
    "StitchReport",
    "arc_state",
    "cubic_hermite",
    "from_normalized",
    "quintic_hermite",
    "to_normalized",
    "wrap_angle",
]

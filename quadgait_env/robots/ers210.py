"""The ERS-210-like robot: one geometry shared by the closed-form kinematics and the MJCF.

Numbers from ``shared/spec/robot-facts.md`` (CMPack / Tekkotsu ERS-210 values), converted to SI.
Body frame: x forward, y left, z up; origin midway between the front and hind shoulder axes, at
shoulder height.

Every leg is described in the *canonical* (left-front) form of the CMPack forward model,

    p = D (S' + Ry(-r) Rx(e) (U' + Ry(-k) L')),    D = diag(mirror_x, mirror_y, 1),

where ``r, e, k`` are the rotator, elevator and knee angles. With ``D`` the hind legs get the
``Ry(+k)``, ``Ry(+r)`` of the spec and the right legs mirror y (elevator positive = leg out on
every leg), so one solver serves all four legs.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from quadgait_env.constants import LEGS
from quadgait_env.errors import check_in_range

__all__ = ["ERS210", "RobotDescription"]

FloatArray = npt.NDArray[np.float64]

_MM = 1e-3
_DEG = math.pi / 180.0


def _legs_array(front: tuple[float, float, float], hind: tuple[float, float, float]) -> FloatArray:
    rows = [front if leg.endswith("F") else hind for leg in LEGS]
    return np.array(rows, dtype=np.float64) * _MM


@dataclass(frozen=True)
class RobotDescription:
    """Geometry, limits and masses of a quadruped with three-joint legs.

    Attributes:
        name: robot id.
        shoulder_c: (4, 3) m, body origin to shoulder, canonical (left-front) form.
        upper_c: (4, 3) m, shoulder to knee at zero angles, canonical form.
        lower_c: (4, 3) m, knee to paw centre at zero angles, canonical form.
        mirror: (4, 3) the diagonal of ``D`` per leg.
        joint_lower: (3,) rad, rotator / elevator / knee lower limits.
        joint_upper: (3,) rad, upper limits.
        knee_ik_lower: (4,) rad, the lowest knee angle the IK may choose (front / hind).
        joint_speed_max: (3,) rad/s, servo speed limits per joint kind.
        neck_lower, neck_upper, neck_speed_max: (3,) tilt / pan / roll limits.
        paw_radius: m.
        masses: kg per link kind.
        servo_speed_scale: the servos' speed limits as a multiple of ``joint_speed_max`` and
            ``neck_speed_max`` (1.0: the recommended maxima). The one setting of the servo speed:
            the walker's and the motion engine's rate limits and the simulated servos all read
            `servo_speed_max` (`with_servo_speed_scale` makes a faster or slower robot).
    """

    name: str
    shoulder_c: FloatArray
    upper_c: FloatArray
    lower_c: FloatArray
    mirror: FloatArray
    joint_lower: FloatArray
    joint_upper: FloatArray
    knee_ik_lower: FloatArray
    joint_speed_max: FloatArray
    neck_lower: FloatArray
    neck_upper: FloatArray
    neck_speed_max: FloatArray
    paw_radius: float
    masses: dict[str, float] = field(default_factory=dict)
    servo_speed_scale: float = 1.0

    def __post_init__(self) -> None:
        check_in_range("servo_speed_scale", self.servo_speed_scale, 1e-3, 10.0)

    def with_servo_speed_scale(self, scale: float) -> RobotDescription:
        """The same robot with servos ``scale`` times the recommended maximum speeds."""
        return dataclasses.replace(self, servo_speed_scale=float(scale))

    @property
    def servo_speed_max(self) -> FloatArray:
        """(15,) rad/s, the servo speed limits in force: the 12 leg joints (`JOINT_NAMES`), then
        the neck (`NECK_JOINTS`), times ``servo_speed_scale``."""
        speeds = np.concatenate([self.leg_joint_speed_max, self.neck_speed_max])
        return np.asarray(speeds * self.servo_speed_scale)

    def servo_step_max(self, dt: float) -> FloatArray:
        """(15,) rad, the most a servo target may change in ``dt`` seconds: the one servo rate
        limit, applied by the walker, the motion engine and (as the actuators' control range)
        the simulated servos."""
        return np.asarray(self.servo_speed_max * dt)

    @property
    def shoulder_b(self) -> FloatArray:
        """(4, 3) m, shoulder positions in the body frame (mirrored)."""
        return self.shoulder_c * self.mirror

    @property
    def upper_b(self) -> FloatArray:
        """(4, 3) m, shoulder-to-knee vectors at zero angles in the body frame."""
        return self.upper_c * self.mirror

    @property
    def lower_b(self) -> FloatArray:
        """(4, 3) m, knee-to-paw vectors at zero angles in the body frame."""
        return self.lower_c * self.mirror

    @property
    def leg_joint_lower(self) -> FloatArray:
        """(12,) rad, joint lower limits in `JOINT_NAMES` order."""
        return np.tile(self.joint_lower, len(LEGS))

    @property
    def leg_joint_upper(self) -> FloatArray:
        """(12,) rad, joint upper limits in `JOINT_NAMES` order."""
        return np.tile(self.joint_upper, len(LEGS))

    @property
    def leg_joint_speed_max(self) -> FloatArray:
        """(12,) rad/s, servo speed limits in `JOINT_NAMES` order."""
        return np.tile(self.joint_speed_max, len(LEGS))

    @property
    def total_mass(self) -> float:
        """kg, the sum of all link masses."""
        legs = sum(self.masses[k] for k in ("shoulder", "upper_leg", "lower_leg", "paw"))
        rest = sum(
            v
            for k, v in self.masses.items()
            if k not in ("shoulder", "upper_leg", "lower_leg", "paw")
        )
        return rest + len(LEGS) * legs


def _mirror() -> FloatArray:
    rows = [(1.0 if leg[1] == "F" else -1.0, 1.0 if leg[0] == "L" else -1.0, 1.0) for leg in LEGS]
    return np.array(rows, dtype=np.float64)


#: The ERS-210-like reference robot.
ERS210 = RobotDescription(
    name="ers210",
    shoulder_c=_legs_array((59.50, 59.20, 0.0), (59.50, 59.20, 0.0)),
    # Hind vectors in canonical form are the spec's hind vectors with x mirrored.
    upper_c=_legs_array((12.80, 0.50, -64.00), (12.80, 0.50, -64.00)),
    lower_c=_legs_array((-18.88, 0.0, -66.00), (-29.36, 0.0, -70.88)),
    mirror=_mirror(),
    joint_lower=np.array([-117.0, -11.0, -27.0]) * _DEG,
    joint_upper=np.array([117.0, 89.0, 147.0]) * _DEG,
    knee_ik_lower=np.array([15.0 if leg.endswith("F") else 13.3 for leg in LEGS]) * _DEG,
    joint_speed_max=np.array([2.81, 2.50, 2.84]),
    neck_lower=np.array([-82.0, -89.6, -29.0]) * _DEG,
    neck_upper=np.array([43.0, 89.6, 29.0]) * _DEG,
    neck_speed_max=np.array([2.11, 3.01, 3.01]),
    paw_radius=13.96 * _MM,
    masses={
        "body": 0.613,
        "neck": 0.015,
        "head_base": 0.010,
        "head": 0.19,
        "tail": 0.006,
        "shoulder": 0.05,
        "upper_leg": 0.073,
        "lower_leg": 0.073,
        "paw": 0.0,
    },
)

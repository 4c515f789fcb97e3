"""`RobotDescription`: geometry, limits, masses, servos and scales of a quadruped with three-joint
legs, one record per robot (`quadgait_env.robots.ers210`, `quadgait_env.robots.go1`).

Body frame: x forward, y left, z up; origin midway between the front and hind hip (shoulder)
axes, at their height. Leg order ``LF, RF, LH, RH``; per leg the joints ``rotator`` (hip
flexion: swings the leg fore / aft, positive forward), ``elevator`` (hip abduction, positive =
leg out on every leg) and ``knee``, whatever their order along the chain.

Every leg is described in a *canonical* (left) form and mirrored by ``D = diag(mirror)``. Two
chain orders (``topology``) are known:

- ``"pitch_roll_knee"`` (the AIBO): ``p = D (S + Ry(-r) Rx(e) (U + Ry(-k) L))``.
- ``"roll_pitch_knee"`` (Go1, A1, most research quadrupeds): abduction first, then a planar
  two-link leg offset sideways by the hip: ``p = D (S + Rx(e) (H + Ry(-r) (U + Ry(-k) L)))``
  with ``H = (0, h, 0)``.

``S`` is ``shoulder_c``, ``H`` ``hip_offset_c``, ``U`` ``upper_c`` and ``L`` ``lower_c``. The
closed-form kinematics (`quadgait_env.gait.kinematics`) and the MJCF
(`quadgait_env.robots.mjcf`) are generated from the same record, so they cannot disagree.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Final

import numpy as np
import numpy.typing as npt

from quadgait_env.constants import LEGS
from quadgait_env.errors import ConfigError, check_choice, check_in_range

__all__ = ["TOPOLOGIES", "EnvScales", "RobotDescription", "ServoModel", "legs_rows", "mirror_rows"]

FloatArray = npt.NDArray[np.float64]

#: The known chain orders of a leg (see the module docstring).
TOPOLOGIES: Final = ("pitch_roll_knee", "roll_pitch_knee")


@dataclass(frozen=True)
class ServoModel:
    """The position servos of the legs (MuJoCo integrated-velocity actuators, see
    `quadgait_env.robots.mjcf`) and the passive joint terms.

    Attributes:
        kp: stiffness, N·m/rad.
        kv: damping of the servo, N·m·s/rad.
        torque_max: (3,) torque limit per joint kind (rotator, elevator, knee), N·m.
        damping: passive joint damping, N·m·s/rad.
        armature: reflected rotor inertia, kg·m².
        frictionloss: dry joint friction, N·m.
    """

    kp: float
    kv: float
    torque_max: tuple[float, float, float]
    damping: float
    armature: float
    frictionloss: float = 0.0


@dataclass(frozen=True)
class EnvScales:
    """What the environments scale by the robot's size.

    Attributes:
        command_ranges: the tasks' command ranges (fields of
            `quadgait_env.envs.config.CommandRanges`).
        fall_height_m: (low, high) the trunk origin's height band above the floor outside
            which the robot counts as fallen, m.
        power_scale_w: the energy reward term is the leg power over this, W (1 for the
            ERS-210: its terms are in watts).
        camera_distance_m: the render camera's distance from the trunk, m.
        track_sigma_mps: the velocity error over which the tracking reward falls off, m/s.
        program_twist: (vx, vy, ω) the largest random request of the walker's transition
            programs (`quadgait_env.gait.program`), m/s and rad/s.
        speed_scale: the reward terms in m/s or m (the speed task's forward and lateral terms,
            the waypoints' progress) are divided by this (1 for the ERS-210), so that one set of
            weights serves every robot.
        terrain_size_m: the half-width of the terrain's height field, m (the robot walks an
            episode on it).
    """

    command_ranges: Mapping[str, Any]
    fall_height_m: tuple[float, float]
    power_scale_w: float
    camera_distance_m: float
    track_sigma_mps: float
    program_twist: tuple[float, float, float]
    speed_scale: float = 1.0
    terrain_size_m: float = 3.0


@dataclass(frozen=True)
class RobotDescription:
    """Geometry, limits, masses and servos of a quadruped with three-joint legs.

    Attributes:
        name: robot id.
        shoulder_c: (4, 3) m, body origin to the first joint of the leg, canonical form.
        upper_c: (4, 3) m, the flexion joint (rotator) to the knee at zero angles, canonical.
        lower_c: (4, 3) m, knee to paw centre at zero angles, canonical form.
        mirror: (4, 3) the diagonal of ``D`` per leg.
        joint_lower: (3,) rad, rotator / elevator / knee lower limits.
        joint_upper: (3,) rad, upper limits.
        knee_ik_lower: (4,) rad, the lowest knee angle the IK may choose.
        joint_speed_max: (3,) rad/s, servo speed limits per joint kind.
        neck_lower, neck_upper, neck_speed_max: (n,) limits of the neck joints (none: (0,)).
        paw_radius: m.
        masses: kg per link kind (``body``, ``shoulder``, ``upper_leg``, ``lower_leg``, ``paw``
            and any others on the trunk).
        servo: the leg servos.
        topology: the chain order (`TOPOLOGIES`).
        hip_offset_c: (4, 3) m, ``H`` of the ``roll_pitch_knee`` form (abduction to flexion
            axis, lateral only); zeros for ``pitch_roll_knee``.
        neck_joints: the names of the neck joints (none on robots without a neck).
        trunk_half_size: (3,) m, the trunk box's half sizes (the collision and visual box).
        trunk_inertia: (3,) kg·m², the trunk's principal inertia.
        home_height_m: trunk height of the home (standing) pose, m.
        paw_friction: the paws' sliding friction.
        gait_bounds: ``{gait parameter: (low, high)}``, SI units: the ranges a gait action or a
            search spans and the walker accepts (`quadgait_env.gait.params`).
        gait_defaults: gait parameters of the robot's default stance and crawl (the fields that
            differ from `GaitParams`'s, which are the ERS-210's).
        walker_defaults: `WalkerConfig` fields that scale with the robot (the body path's
            velocity and acceleration limits, the reach of a placement).
        env: what the environments scale by the robot (`EnvScales`).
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
    masses: dict[str, float]
    servo: ServoModel
    env: EnvScales
    gait_bounds: Mapping[str, tuple[float, float]]
    topology: str = "pitch_roll_knee"
    hip_offset_c: FloatArray = field(default_factory=lambda: np.zeros((len(LEGS), 3)))
    neck_joints: tuple[str, ...] = ()
    trunk_half_size: tuple[float, float, float] = (0.088, 0.045, 0.034)
    trunk_inertia: tuple[float, float, float] = (6.0e-4, 1.5e-3, 1.7e-3)
    home_height_m: float = 0.12
    paw_friction: float = 1.0
    gait_defaults: Mapping[str, Any] = field(default_factory=dict)
    walker_defaults: Mapping[str, Any] = field(default_factory=dict)
    servo_speed_scale: float = 1.0

    def __post_init__(self) -> None:
        check_in_range("servo_speed_scale", self.servo_speed_scale, 1e-3, 10.0)
        check_choice("leg topology", self.topology, TOPOLOGIES)
        n_neck = len(self.neck_joints)
        for name in ("neck_lower", "neck_upper", "neck_speed_max"):
            if np.shape(getattr(self, name)) != (n_neck,):
                raise ConfigError(f"{self.name}: {name} must have one entry per neck joint")
        offset = np.asarray(self.hip_offset_c)
        if offset.shape != (len(LEGS), 3) or (
            self.topology == "roll_pitch_knee" and np.any(offset[:, [0, 2]] != 0.0)
        ):
            raise ConfigError(
                f"{self.name}: hip_offset_c must be (4, 3) and lateral only (x = z = 0)"
            )
        if self.topology == "pitch_roll_knee" and np.any(offset != 0.0):
            raise ConfigError(f"{self.name}: a pitch_roll_knee leg has no hip offset")

    def with_servo_speed_scale(self, scale: float) -> RobotDescription:
        """The same robot with servos ``scale`` times the recommended maximum speeds."""
        return dataclasses.replace(self, servo_speed_scale=float(scale))

    @property
    def n_servos(self) -> int:
        """The number of servos: 12 leg joints, then the neck's."""
        return 3 * len(LEGS) + len(self.neck_joints)

    @property
    def servo_speed_max(self) -> FloatArray:
        """(`n_servos`,) rad/s, the servo speed limits in force: the 12 leg joints
        (`JOINT_NAMES`), then the neck (``neck_joints``), times ``servo_speed_scale``."""
        speeds = np.concatenate([self.leg_joint_speed_max, self.neck_speed_max])
        return np.asarray(speeds * self.servo_speed_scale)

    def servo_step_max(self, dt: float) -> FloatArray:
        """(`n_servos`,) rad, the most a servo target may change in ``dt`` seconds: the one
        servo rate limit, applied by the walker, the motion engine and (as the actuators'
        control range) the simulated servos."""
        return np.asarray(self.servo_speed_max * dt)

    @property
    def shoulder_b(self) -> FloatArray:
        """(4, 3) m, first-joint (shoulder / hip) positions in the body frame (mirrored)."""
        return self.shoulder_c * self.mirror

    @property
    def hip_offset_b(self) -> FloatArray:
        """(4, 3) m, the hip offsets ``H`` in the body frame (zeros for the AIBO's legs)."""
        return np.asarray(self.hip_offset_c * self.mirror)

    @property
    def upper_b(self) -> FloatArray:
        """(4, 3) m, flexion-joint-to-knee vectors at zero angles in the body frame."""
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
    def body_length_m(self) -> float:
        """m, front to hind hip axis: the length speeds are divided by to compare robots."""
        x = self.shoulder_b[:, 0]
        return float(np.max(x) - np.min(x))

    @property
    def total_mass(self) -> float:
        """kg, the sum of all link masses."""
        leg_parts = ("shoulder", "upper_leg", "lower_leg", "paw")
        legs = sum(self.masses.get(k, 0.0) for k in leg_parts)
        rest = sum(v for k, v in self.masses.items() if k not in leg_parts)
        return rest + len(LEGS) * legs


def legs_rows(front: tuple[float, ...], hind: tuple[float, ...], scale: float) -> FloatArray:
    """(4, len) rows per leg in `LEGS` order: ``front`` for the front legs, ``hind`` for the
    hind ones, times ``scale``."""
    rows = [front if leg.endswith("F") else hind for leg in LEGS]
    return np.array(rows, dtype=np.float64) * scale


def mirror_rows(hind_x: float) -> FloatArray:
    """(4, 3) the mirror diagonal per leg: y mirrored on the right legs, x by ``hind_x`` on the
    hind legs (-1: the hind legs are the front ones mirrored fore / aft, as on the AIBO; +1:
    all legs bend the same way, as on the Go1)."""
    rows = [(1.0 if leg[1] == "F" else hind_x, 1.0 if leg[0] == "L" else -1.0, 1.0) for leg in LEGS]
    return np.array(rows, dtype=np.float64)

"""The ERS-210-like robot: one geometry shared by the closed-form kinematics and the MJCF.

Numbers from ``shared/spec/robot-facts.md`` (CMPack / Tekkotsu ERS-210 values), converted to SI.
Its legs are ``pitch_roll_knee`` (`quadgait_env.robots.description`): in the canonical
(left-front) form of the CMPack forward model,

    p = D (S' + Ry(-r) Rx(e) (U' + Ry(-k) L')),    D = diag(mirror_x, mirror_y, 1),

where ``r, e, k`` are the rotator, elevator and knee angles. With ``D`` the hind legs get the
``Ry(+k)``, ``Ry(+r)`` of the spec and the right legs mirror y (elevator positive = leg out on
every leg), so one solver serves all four legs.
"""

from __future__ import annotations

import math
from typing import Final

import numpy as np

from quadgait_env.constants import LEGS, NECK_JOINTS
from quadgait_env.robots.description import (
    EnvScales,
    RobotDescription,
    ServoModel,
    legs_rows,
    mirror_rows,
)

__all__ = ["ERS210", "ERS210_GAIT_BOUNDS", "RobotDescription"]

_MM = 1e-3
_DEG = math.pi / 180.0

#: Physical bounds (low, high) of every scalar gait parameter on the ERS-210, SI units.
ERS210_GAIT_BOUNDS: Final = {
    "beta": (0.5, 1.0),
    "cycle_time_s": (0.3, 2.5),
    "step_height_m": (0.0, 0.06),
    "spread_m": (-0.02, 0.03),
    "turn_spread": (0.0, 0.4),
    "body_height_m": (0.07, 0.14),
    "body_pitch_rad": (-0.35, 0.35),
    "neutral_front_x_m": (0.02, 0.15),
    "neutral_hind_x_m": (-0.15, -0.02),
    "neutral_front_y_m": (0.04, 0.11),
    "neutral_hind_y_m": (0.04, 0.11),
    "sway_m": (0.0, 0.03),
    "lift_velocity_mps": (0.0, 0.6),
    "touchdown_velocity_mps": (0.0, 0.6),
    "neutral_phase": (0.2, 0.8),
    "air_ramp": (0.05, 1.0),
}

#: The ERS-210-like reference robot.
ERS210 = RobotDescription(
    name="ers210",
    shoulder_c=legs_rows((59.50, 59.20, 0.0), (59.50, 59.20, 0.0), _MM),
    # Hind vectors in canonical form are the spec's hind vectors with x mirrored.
    upper_c=legs_rows((12.80, 0.50, -64.00), (12.80, 0.50, -64.00), _MM),
    lower_c=legs_rows((-18.88, 0.0, -66.00), (-29.36, 0.0, -70.88), _MM),
    mirror=mirror_rows(hind_x=-1.0),
    joint_lower=np.array([-117.0, -11.0, -27.0]) * _DEG,
    joint_upper=np.array([117.0, 89.0, 147.0]) * _DEG,
    knee_ik_lower=np.array([15.0 if leg.endswith("F") else 13.3 for leg in LEGS]) * _DEG,
    joint_speed_max=np.array([2.81, 2.50, 2.84]),
    neck_joints=NECK_JOINTS,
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
    # AIBO-like servos: stiff enough to hold the stance, weak enough to be knocked over.
    servo=ServoModel(kp=8.0, kv=0.1, torque_max=(1.8, 1.8, 1.8), damping=0.02, armature=0.002),
    env=EnvScales(
        command_ranges={},  # the defaults of CommandRanges are the ERS-210's
        fall_height_m=(0.05, 0.30),
        power_scale_w=1.0,
        camera_distance_m=0.75,
        program_twist=(0.07, 0.04, 0.6),
        track_sigma_mps=0.02,
    ),
    gait_bounds=ERS210_GAIT_BOUNDS,
    trunk_half_size=(0.088, 0.045, 0.034),
    trunk_inertia=(6.0e-4, 1.5e-3, 1.7e-3),
    home_height_m=0.12,
)

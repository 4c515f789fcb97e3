"""A Go1-scale robot: the published geometry of the Unitree Go1 (``shared/spec/robot-facts.md``,
section "Go1-scale"), built from primitives (no meshes).

Its legs are ``roll_pitch_knee`` (`quadgait_env.robots.description`): hip abduction about x
first, then a planar two-link leg (hip flexion and knee about y) offset 8 cm outward:

    p = D (S + Rx(e) (H + Ry(-r) (U + Ry(-k) L))),    D = diag(1, mirror_y, 1).

All four knees bend backward (no fore / aft mirror). The public joint names are the walk engine's:
``{leg}_rotator`` is the hip flexion ("thigh"), ``{leg}_elevator`` the abduction ("hip") and
``{leg}_knee`` the knee ("calf"), in the engine's sign convention: rotator positive swings the
leg forward and knee positive bends it, so both are the negated Unitree angles (Unitree's home
pose thigh 0.9, calf -1.8 rad is rotator -0.9, knee 1.8 here); elevator positive moves the
foot outward on every leg (Unitree's abduction on the left legs, negated on the right ones).
"""

from __future__ import annotations

from typing import Final

import numpy as np

from quadgait_env.constants import LEGS
from quadgait_env.robots.description import (
    EnvScales,
    RobotDescription,
    ServoModel,
    legs_rows,
    mirror_rows,
)

__all__ = ["GO1", "GO1_GAIT_BOUNDS", "GO1_HOME_Q"]

#: Bounds (low, high) of every scalar gait parameter on the Go1-scale robot, SI units.
GO1_GAIT_BOUNDS: Final = {
    "beta": (0.5, 1.0),
    "cycle_time_s": (0.2, 2.0),
    "step_height_m": (0.0, 0.15),
    "spread_m": (-0.05, 0.08),
    "turn_spread": (0.0, 0.4),
    "body_height_m": (0.18, 0.34),
    "body_pitch_rad": (-0.35, 0.35),
    "neutral_front_x_m": (0.08, 0.32),
    "neutral_hind_x_m": (-0.32, -0.08),
    "neutral_front_y_m": (0.08, 0.22),
    "neutral_hind_y_m": (0.08, 0.22),
    "sway_m": (0.0, 0.06),
    "lift_velocity_mps": (0.0, 1.5),
    "touchdown_velocity_mps": (0.0, 1.5),
    "neutral_phase": (0.2, 0.8),
    "air_ramp": (0.05, 1.0),
}

#: (3,) the home pose of each leg, rotator / elevator / knee, rad (Unitree's 0.9 / 0 / -1.8).
GO1_HOME_Q: Final = (-0.9, 0.0, 1.8)

#: The Go1-scale robot.
GO1 = RobotDescription(
    name="go1",
    topology="roll_pitch_knee",
    shoulder_c=legs_rows((0.1881, 0.04675, 0.0), (-0.1881, 0.04675, 0.0), 1.0),
    hip_offset_c=legs_rows((0.0, 0.08, 0.0), (0.0, 0.08, 0.0), 1.0),
    upper_c=legs_rows((0.0, 0.0, -0.213), (0.0, 0.0, -0.213), 1.0),
    lower_c=legs_rows((0.0, 0.0, -0.213), (0.0, 0.0, -0.213), 1.0),
    mirror=mirror_rows(hind_x=1.0),
    joint_lower=np.array([-4.501, -0.863, 0.888]),
    joint_upper=np.array([0.686, 0.863, 2.818]),
    knee_ik_lower=np.full(len(LEGS), 0.888),
    joint_speed_max=np.array([30.0, 30.0, 30.0]),
    neck_lower=np.zeros(0),
    neck_upper=np.zeros(0),
    neck_speed_max=np.zeros(0),
    paw_radius=0.023,
    masses={"body": 5.204, "shoulder": 0.68, "upper_leg": 1.009, "lower_leg": 0.196, "paw": 0.0},
    # Unitree's torque limits; the armature, friction loss and joint damping of the published
    # description. The stiffness is not the menagerie model's kp 100 (made for torque-level
    # policies): a position servo without gravity feed-forward, as the walker's servos are,
    # needs the AIBO's stiffness relative to weight and leg length (m g L / kp: 0.26 rad on the
    # ERS-210 at 8 N·m/rad, 0.27 here at 200, 0.53 at 100). At kp 100 the stance legs sag
    # 17 mm, every touchdown lands short and the crawl turns in place 17 % and the trot 29 %
    # slower than planned (benchmarks/walk_figures.py --robot go1 at 200: within 10 %).
    servo=ServoModel(
        kp=200.0,
        kv=1.0,
        torque_max=(23.7, 23.7, 35.55),
        damping=1.0,
        armature=0.01,
        frictionloss=0.2,
    ),
    env=EnvScales(
        command_ranges={
            "vx_mps": 1.0,
            "vy_mps": 0.4,
            "omega_radps": 1.2,
            "slow_mps": 0.3,
            "fast_mps": 1.5,
            "waypoint_distance_m": (0.8, 2.0),
            "waypoint_radius_m": 0.25,
        },
        fall_height_m=(0.12, 0.6),
        power_scale_w=50.0,
        camera_distance_m=1.8,
        program_twist=(0.35, 0.15, 1.0),
        speed_scale=5.0,
        terrain_size_m=12.0,
        track_sigma_mps=0.25,
    ),
    gait_bounds=GO1_GAIT_BOUNDS,
    # The published principal inertia, smallest about the trunk's long (x) axis.
    trunk_half_size=(0.19, 0.047, 0.057),
    trunk_inertia=(0.0168, 0.0630, 0.0717),
    home_height_m=0.27,
    paw_friction=0.6,
    # The crawl of presets/go1.yaml (benchmarks/tune_program_preset.py): the walker's default.
    gait_defaults={
        "beta": 0.75,
        "cycle_time_s": 0.603,
        "step_height_m": 0.051,
        "body_height_m": 0.269,
        "neutral_front_x_m": 0.218,
        "neutral_hind_x_m": -0.203,
        "neutral_front_y_m": 0.147,
        "neutral_hind_y_m": 0.143,
        "sway_m": 0.016,
        "lift_velocity_mps": 0.224,
        "touchdown_velocity_mps": 0.096,
    },
    walker_defaults={
        # Accelerations an open-loop trot follows without pitching over (3 m/s² tips it); turns
        # up to 2 rad/s (MuJoCo Playground's Go1 joystick commands 1.2).
        "path": {"max_velocity": (2.5, 1.0, 2.0), "max_acceleration": (1.5, 1.5, 4.5)},
        "max_reach_m": 0.22,
        # The 2.3 cm ball paws roll with the calf: without this the crawl over-turns an arc by
        # 15 % (WalkerConfig.ball_foot_rolling).
        "ball_foot_rolling": True,
        # The Go1's trots keep their start (half a cycle, 0.23-0.25 s, before the first step):
        # stepping at 0.15 s felled a β 0.55 trot of its preset's cycle in 6 of 20 full-speed
        # starts against 1, and its slower trots fall at full speed however they start
        # (`benchmarks/trot_starts.py --robot go1`).
        "first_step_s": 0.25,
    },
)

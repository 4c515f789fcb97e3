"""MJCF of a robot description: the MuJoCo model is generated from the same geometry as the IK.

Pure string generation (no MuJoCo import), so the model and the closed-form kinematics can never
disagree: `tests/test_robot.py` checks MuJoCo's paw positions against `LegKinematics.forward`.

Names follow DESIGN.md's public contract: trunk body ``torso`` with the free joint, leg joints
and actuators ``{leg}_rotator / _elevator / _knee``, paw geoms ``{leg}_paw``, neck joints
``neck_tilt / neck_pan / neck_roll`` (the AIBO's; robots without a neck have none), sensors
``accelerometer`` (the seed's G-sensor), ``gyro``, ``velocimeter`` and paw switches
``{leg}_paw_touch``. The leg's bodies nest in its chain order (`RobotDescription.topology`):
the AIBO's rotator, elevator, knee; the Go1's elevator (abduction), rotator (flexion), knee.
The servos (gains, torque limits, passive joint terms) are the robot's (`ServoModel`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from quadgait_env.constants import JOINT_NAMES, LEGS
from quadgait_env.robots.description import RobotDescription

__all__ = ["MjcfOptions", "build_mjcf"]

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class MjcfOptions:
    """Simulation settings baked into the MJCF.

    Attributes:
        timestep_s: physics step.
        paw_friction: sliding friction of the paws (None: the robot's, `paw_friction`).
        floor_friction: sliding friction of the floor.
        ball: add a 4 cm-radius, 40 g ball (the AIBO league's) in front of the robot.
        terrain_cells: with a number of cells, the floor is a square height field of that many
            cells a side (heights set at run time, `quadgait_env.envs.terrain`) instead of a
            plane; 0: the flat plane.
        terrain_size_m: the height field's half-width, m.
        terrain_height_m: its highest point above the ground plane, m.
    """

    timestep_s: float = 0.002
    paw_friction: float | None = None
    floor_friction: float = 1.0
    ball: bool = False
    terrain_cells: int = 0
    terrain_size_m: float = 3.0
    terrain_height_m: float = 0.05


def _v(x: npt.ArrayLike) -> str:
    return " ".join(f"{float(c):.6g}" for c in np.asarray(x).reshape(-1))


def _capsule_inertial(mass: float, vec: FloatArray, radius: float) -> str:
    """An explicit inertial for a slender link along ``vec`` (rod about its midpoint)."""
    length = float(np.linalg.norm(vec))
    axial = 0.5 * mass * radius**2
    transverse = mass * (3 * radius**2 + length**2) / 12.0
    # Principal axes of a rod are not aligned with the parent frame; use fullinertia.
    u = vec / max(length, 1e-9)
    inertia = transverse * np.eye(3) + (axial - transverse) * np.outer(u, u)
    full = (
        inertia[0, 0],
        inertia[1, 1],
        inertia[2, 2],
        inertia[0, 1],
        inertia[0, 2],
        inertia[1, 2],
    )
    return f'<inertial pos="{_v(vec / 2)}" mass="{mass}" fullinertia="{_v(full)}"/>'


def _lower_leg(robot: RobotDescription, i: int, leg: str, radius: float, shown: float) -> str:
    """The knee joint and the lower leg with its paw (both chain orders end alike): a capsule of
    ``radius`` over the first ``shown`` of the knee-to-paw vector, then the paw ball."""
    m = robot.mirror[i]
    U, L = robot.upper_b[i], robot.lower_b[i]
    lo, hi = robot.joint_lower[2], robot.joint_upper[2]
    r_paw = robot.paw_radius
    return f"""<body name="{leg}_lower_leg" pos="{_v(U)}">
          <joint name="{leg}_knee" axis="{_v((0.0, -m[0], 0.0))}" range="{lo:.10g} {hi:.10g}"/>
          {_capsule_inertial(robot.masses["lower_leg"], L, radius)}
          <geom class="limb" type="capsule" fromto="0 0 0 {_v(L * shown)}" size="{radius:.6g}"/>
          <geom name="{leg}_paw" class="paw" type="sphere" pos="{_v(L)}" size="{r_paw:.10g}"/>
          <site name="{leg}_paw_site" pos="{_v(L)}" size="{r_paw * 1.15:.10g}" type="sphere"
                rgba="0 0 0 0"/>
        </body>"""


def _leg_pitch_first(robot: RobotDescription, i: int, leg: str) -> str:
    m = robot.mirror[i]
    S, U = robot.shoulder_b[i], robot.upper_b[i]
    pitch_axis = _v((0.0, -m[0], 0.0))
    roll_axis = _v((m[1], 0.0, 0.0))
    lo, hi = robot.joint_lower, robot.joint_upper
    masses = robot.masses
    return f"""
    <body name="{leg}_shoulder" pos="{_v(S)}">
      <joint name="{leg}_rotator" axis="{pitch_axis}" range="{lo[0]:.10g} {hi[0]:.10g}"/>
      <inertial pos="0 0 0" mass="{masses["shoulder"]}" diaginertia="1.2e-5 1.2e-5 1.2e-5"/>
      <geom class="visual" type="sphere" size="0.016" rgba="0.25 0.25 0.28 1"/>
      <body name="{leg}_upper_leg">
        <joint name="{leg}_elevator" axis="{roll_axis}" range="{lo[1]:.10g} {hi[1]:.10g}"/>
        {_capsule_inertial(masses["upper_leg"], U, 0.013)}
        <geom class="limb" type="capsule" fromto="0 0 0 {_v(U)}" size="0.013"/>
        {_lower_leg(robot, i, leg, 0.011, 0.8)}
      </body>
    </body>"""


def _leg_roll_first(robot: RobotDescription, i: int, leg: str) -> str:
    """A ``roll_pitch_knee`` leg: abduction at the hip, the flexion axis offset sideways by ``H``,
    a planar thigh and calf."""
    m = robot.mirror[i]
    S, H, U = robot.shoulder_b[i], robot.hip_offset_b[i], robot.upper_b[i]
    pitch_axis = _v((0.0, -m[0], 0.0))
    roll_axis = _v((m[1], 0.0, 0.0))
    lo, hi = robot.joint_lower, robot.joint_upper
    masses = robot.masses
    r_thigh = 0.2 * float(np.linalg.norm(H))
    hip_r = 0.5 * float(np.linalg.norm(H))
    return f"""
    <body name="{leg}_shoulder" pos="{_v(S)}">
      <joint name="{leg}_elevator" axis="{roll_axis}" range="{lo[1]:.10g} {hi[1]:.10g}"/>
      {_capsule_inertial(masses["shoulder"], H, hip_r)}
      <geom class="visual" type="cylinder" fromto="-{hip_r:.6g} 0 0 {hip_r:.6g} 0 0"
            size="{hip_r:.6g}" rgba="0.2 0.2 0.22 1"/>
      <body name="{leg}_upper_leg" pos="{_v(H)}">
        <joint name="{leg}_rotator" axis="{pitch_axis}" range="{lo[0]:.10g} {hi[0]:.10g}"/>
        {_capsule_inertial(masses["upper_leg"], U, r_thigh)}
        <geom class="limb" type="capsule" fromto="0 0 0 {_v(U)}" size="{r_thigh:.6g}"/>
        {_lower_leg(robot, i, leg, 0.6 * robot.paw_radius, 0.85)}
      </body>
    </body>"""


def _trunk(robot: RobotDescription) -> str:
    """The trunk's inertial, geoms and IMU: the AIBO's with its neck, head and tail; any other
    robot's a box of its ``trunk_half_size``."""
    masses = robot.masses
    if robot.neck_joints:
        nlo, nhi = robot.neck_lower, robot.neck_upper
        return f"""
      <inertial pos="0 0 0.01" mass="{masses["body"] + masses["tail"]}"
                diaginertia="{_v(robot.trunk_inertia)}"/>
      <geom name="torso" type="box" pos="0 0 0.012" size="{_v(robot.trunk_half_size)}" mass="0"
            rgba="0.9 0.9 0.92 1"/>
      <geom name="tail" class="visual" type="capsule" fromto="-0.088 0 0.03 -0.12 0 0.05"
            size="0.005" rgba="0.3 0.3 0.3 1"/>
      <site name="imu" pos="0 0 0.01" size="0.005"/>
      <body name="neck" pos="0.075 0 0.045">
        <joint name="neck_tilt" axis="0 -1 0" range="{nlo[0]:.10g} {nhi[0]:.10g}"/>
        <inertial pos="0 0 0.02" mass="{masses["neck"]}" diaginertia="2e-6 2e-6 1e-6"/>
        <geom class="visual" type="capsule" fromto="0 0 0 0 0 0.04" size="0.01"
              rgba="0.3 0.3 0.3 1"/>
        <body name="head_base" pos="0 0 0.04">
          <joint name="neck_pan" axis="0 0 1" range="{nlo[1]:.10g} {nhi[1]:.10g}"/>
          <inertial pos="0 0 0" mass="{masses["head_base"]}" diaginertia="1e-6 1e-6 1e-6"/>
          <body name="head" pos="0 0 0">
            <joint name="neck_roll" axis="1 0 0" range="{nlo[2]:.10g} {nhi[2]:.10g}"/>
            <inertial pos="0.03 0 0.01" mass="{masses["head"]}" diaginertia="1.5e-4 1.8e-4 1.5e-4"/>
            <geom name="head" type="box" pos="0.03 0 0.01" size="0.04 0.03 0.032" mass="0"
                  rgba="0.9 0.9 0.92 1"/>
            <geom name="muzzle" type="box" pos="0.075 0 -0.005" size="0.012 0.02 0.015" mass="0"
                  rgba="0.2 0.2 0.22 1"/>
          </body>
        </body>
      </body>"""
    hx, hy, hz = robot.trunk_half_size
    return f"""
      <inertial pos="0 0 0" mass="{masses["body"]}" diaginertia="{_v(robot.trunk_inertia)}"/>
      <geom name="torso" type="box" size="{_v(robot.trunk_half_size)}" mass="0"
            rgba="0.85 0.85 0.88 1"/>
      <geom name="nose" class="visual" type="box" pos="{hx:.6g} 0 {0.3 * hz:.6g}"
            size="0.01 {0.6 * hy:.6g} {0.4 * hz:.6g}" rgba="0.2 0.2 0.22 1"/>
      <site name="imu" pos="0 0 0" size="0.01"/>"""


def build_mjcf(robot: RobotDescription, options: MjcfOptions | None = None) -> str:
    """The MJCF text of ``robot`` standing on a floor.

    Args:
        robot: the robot description.
        options: simulation settings (defaults: 2 ms step, AIBO-like servos).

    Returns:
        An MJCF document; load it with ``mujoco.MjModel.from_xml_string``.
    """
    o = options or MjcfOptions()
    leg = _leg_roll_first if robot.topology == "roll_pitch_knee" else _leg_pitch_first
    legs = "".join(leg(robot, i, name) for i, name in enumerate(LEGS))
    servo = robot.servo
    paw_friction = robot.paw_friction if o.paw_friction is None else o.paw_friction
    # Integrated-velocity servos: the control is the target's velocity, limited to the servo
    # speed, integrated by MuJoCo into the position target (the actuator's activation) that a
    # PD servo tracks. The rate limit of the targets thus runs inside mj_step.
    # The speed limits are the robot's (`RobotDescription.servo_speed_max`, its speed scale).
    speeds = robot.servo_speed_max.tolist()
    names = [*JOINT_NAMES, *robot.neck_joints]
    torques = [*(servo.torque_max * len(LEGS)), *(max(servo.torque_max),) * len(robot.neck_joints)]
    actuators = "\n".join(
        f'    <intvelocity name="{n}" joint="{n}" class="servo" ctrlrange="{-v:.10g} {v:.10g}" '
        f'forcerange="{-f:.10g} {f:.10g}"/>'
        for n, v, f in zip(names, speeds, torques, strict=True)
    )
    touch = "\n".join(f'    <touch name="{leg}_paw_touch" site="{leg}_paw_site"/>' for leg in LEGS)
    ball = (
        """
    <body name="ball" pos="0.25 0 0.04">
      <freejoint name="ball"/>
      <geom name="ball" type="sphere" size="0.04" mass="0.04" rgba="1 0.45 0.1 1"
            contype="1" conaffinity="3" friction="0.6 0.005 0.0005" solref="0.01 0.6"/>
    </body>"""
        if o.ball
        else ""
    )
    cam = robot.env.camera_distance_m / 0.75
    floor_friction = f'friction="{o.floor_friction} 0.005 0.0001"'
    hfield, floor = (
        "",
        (
            f'<geom name="floor" type="plane" size="0 0 0.05" material="grid" contype="1" '
            f'conaffinity="2" {floor_friction}/>'
        ),
    )
    if o.terrain_cells > 0:
        n, r, h = o.terrain_cells + 1, o.terrain_size_m, o.terrain_height_m
        hfield = f'\n    <hfield name="terrain" nrow="{n}" ncol="{n}" size="{r} {r} {h} 0.05"/>'
        floor = (
            f'<geom name="floor" type="hfield" hfield="terrain" material="grid" contype="1" '
            f'conaffinity="2" {floor_friction}/>'
        )
    return f"""<mujoco model="{robot.name}">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{o.timestep_s}" integrator="implicitfast" cone="elliptic" impratio="10"/>
  <size memory="2M"/>
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="0"/>
  </visual>
  <default>
    <joint damping="{servo.damping}" armature="{servo.armature}"
           frictionloss="{servo.frictionloss}"/>
    <geom contype="2" conaffinity="1" condim="3" friction="{paw_friction} 0.005 0.0001"
          solref="0.004 1" solimp="0.95 0.99 0.001"/>
    <default class="servo">
      <intvelocity kp="{servo.kp}" kv="{servo.kv}" inheritrange="1"/>
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" mass="0"/>
    </default>
    <default class="limb">
      <geom mass="0" rgba="0.85 0.85 0.88 1"/>
    </default>
    <default class="paw">
      <geom mass="0" rgba="0.15 0.15 0.15 1" priority="1"/>
    </default>
  </default>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.35 0.55 0.35" rgb2="0.3 0.5 0.3"
             width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="8 8" texuniform="true" reflectance="0"/>{hfield}
  </asset>
  <worldbody>
    <light name="sun" pos="0 0 3" dir="0 0 -1" directional="true" castshadow="false"/>
    {floor}
    <body name="torso" pos="0 0 {robot.home_height_m:.6g}">
      <freejoint name="root"/>
      <camera name="track" mode="trackcom" pos="{_v(np.array([0.25, -0.55, 0.3]) * cam)}"
              xyaxes="0.91 0.41 0 -0.15 0.33 0.93"/>{_trunk(robot)}{legs}
    </body>{ball}
  </worldbody>
  <actuator>
{actuators}
  </actuator>
  <sensor>
    <accelerometer name="accelerometer" site="imu"/>
    <gyro name="gyro" site="imu"/>
    <velocimeter name="velocimeter" site="imu"/>
{touch}
  </sensor>
</mujoco>
"""

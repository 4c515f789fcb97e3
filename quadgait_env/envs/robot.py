"""The simulated robot: MuJoCo model and data with named accessors and rate-limited servos.

The servos are position servos whose targets move toward the commanded angles no faster than
the robot's servo speed limits (`RobotDescription.servo_speed_max`), so the simulated
robot can move no faster than the real one could. In the model they are MuJoCo integrated-
velocity actuators: `RobotSim.step` sets each one's target velocity so that it reaches the
commanded angle at the end of the steps (clamped by MuJoCo to the speed limit), and the
integration and the servo run inside ``mj_step``.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import ClassVar

import mujoco
import numpy as np
import numpy.typing as npt

from quadgait_env.constants import JOINT_NAMES, LEGS, N_LEG_JOINTS
from quadgait_env.envs import _servo_kernel
from quadgait_env.errors import QuadGaitError, as_vector
from quadgait_env.frames import to_body
from quadgait_env.robots import RobotDescription, get_robot
from quadgait_env.robots.mjcf import MjcfOptions, build_mjcf

__all__ = ["RobotSim", "SimOptions", "interpreted_steps"]

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]

#: Row-wise dot products by `np.dot`'s own loop (numpy >= 2; before, np.dot row by row).
_row_dots = getattr(np, "vecdot", None)

#: Paw switch threshold, N: a touch sensor reading above it counts as contact.
CONTACT_FORCE_N = 0.05


@dataclass(frozen=True)
class SimOptions:
    """Simulation settings (the servo speed limits are the robot's: `servo_speed_max`).

    Attributes:
        mjcf: settings baked into the model (physics step, servo gains, friction, ball).
    """

    mjcf: MjcfOptions = field(default_factory=MjcfOptions)


#: What `RobotSim._views` sets (dropped from a pickle, rebuilt on loading).
_VIEWS = (
    "_ctrl",
    "_act",
    "_leg_force",
    "_leg_velocity",
    "_sensordata",
    "_accel",
    "_gyro",
    "_qpos",
    "_addresses",
)


def _slice_or(indices: npt.NDArray[np.int_]) -> slice | npt.NDArray[np.int_]:
    """``indices`` as a slice where they are consecutive and increasing (a view, not a copy)."""
    start = int(indices[0])
    if np.array_equal(indices, np.arange(start, start + len(indices))):
        return slice(start, start + len(indices))
    return indices


@contextlib.contextmanager
def interpreted_steps() -> Iterator[None]:
    """Every planned tick stepped through the ``mujoco`` package while inside (`step_each`'s
    Python loop): the baseline the benchmarks time the compiled ticks against, the same physics
    to the bit."""
    before = RobotSim.compiled
    RobotSim.compiled = False
    try:
        yield
    finally:
        RobotSim.compiled = before


class RobotSim:
    """A MuJoCo robot with the walk engine's names.

    Args:
        robot: robot name or description.
        options: simulation settings.
    """

    #: False: `step_each` loops in Python (the baseline the benchmarks time it against).
    compiled: ClassVar[bool] = _servo_kernel.AVAILABLE

    def __init__(
        self, robot: str | RobotDescription = "ers210", options: SimOptions | None = None
    ) -> None:
        self.robot = get_robot(robot) if isinstance(robot, str) else robot
        self.options = options or SimOptions()
        self.model = mujoco.MjModel.from_xml_string(build_mjcf(self.robot, self.options.mjcf))
        self.data = mujoco.MjData(self.model)
        m = self.model
        self.dt = float(m.opt.timestep)
        self._torso = m.body("torso").id
        self._root_qpos = int(m.jnt_qposadr[m.joint("root").id])
        self._leg_qpos = np.array([m.jnt_qposadr[m.joint(n).id] for n in JOINT_NAMES])
        self._leg_dof = np.array([m.jnt_dofadr[m.joint(n).id] for n in JOINT_NAMES])
        neck = self.robot.neck_joints
        self._neck_qpos = np.array([m.jnt_qposadr[m.joint(n).id] for n in neck], dtype=int)
        self._leg_ctrl = np.array([m.actuator(n).id for n in JOINT_NAMES])
        self._neck_ctrl = np.array([m.actuator(n).id for n in neck], dtype=int)
        self._paw_geoms = np.array([m.geom(f"{leg}_paw").id for leg in LEGS])
        self._sensor = {
            name: slice(
                int(m.sensor_adr[m.sensor(name).id]),
                int(m.sensor_adr[m.sensor(name).id] + m.sensor_dim[m.sensor(name).id]),
            )
            for name in (
                "accelerometer",
                "gyro",
                "velocimeter",
                *(f"{leg}_paw_touch" for leg in LEGS),
            )
        }
        self._touch_adr = np.array([self._sensor[f"{leg}_paw_touch"].start for leg in LEGS])
        self._touch_index, self._leg_index = _slice_or(self._touch_adr), _slice_or(self._leg_qpos)
        self._ctrl_ids = np.concatenate([self._leg_ctrl, self._neck_ctrl])
        self._act_ids = np.array([m.actuator_actadr[i] for i in self._ctrl_ids])
        n = len(self._ctrl_ids)
        # The generated model numbers actuators and activations 0..n-1: slices, not fancy indexing.
        assert np.array_equal(self._ctrl_ids, np.arange(n)) and np.array_equal(
            self._act_ids, np.arange(n)
        )
        self._target = np.zeros(n)
        self._vel6 = np.zeros(6)
        self._arena_cap = _servo_kernel.ARENA_HEADROOM * m.narena
        self._views()
        #: True when the scene has the ball (``MjcfOptions(ball=True)``).
        self.has_ball = self.options.mjcf.ball
        if self.has_ball:
            ball = m.joint("ball")
            self._ball_qpos = int(m.jnt_qposadr[ball.id])
            self._ball_dof = int(m.jnt_dofadr[ball.id])

    def _views(self) -> None:
        """Views into the data's arrays that every control tick reads or writes (MjData hands
        out a new array object at each attribute access); rebuilt after a copy or pickle, whose
        arrays would no longer view the new data."""
        d, k = self.data, len(self._target)
        self._ctrl, self._act = d.ctrl[:k], d.act[:k]
        self._leg_force = d.actuator_force[:N_LEG_JOINTS]
        self._leg_velocity = d.actuator_velocity[:N_LEG_JOINTS]
        self._sensordata = d.sensordata
        self._accel = d.sensordata[self._sensor["accelerometer"]]
        self._gyro = d.sensordata[self._sensor["gyro"]]
        self._qpos = d.qpos
        self._addresses = (self.model._address, d._address)

    def __getstate__(self) -> dict[str, object]:
        state = dict(self.__dict__)
        for name in _VIEWS:
            del state[name]
        return state

    def __setstate__(self, state: dict[str, object]) -> None:
        self.__dict__.update(state)
        self._views()

    # ------------------------------------------------------------- reset / step
    def reset(
        self,
        leg_q: npt.ArrayLike,
        height_m: float,
        pose: npt.ArrayLike = (0.0, 0.0, 0.0),
        pitch_rad: float = 0.0,
    ) -> None:
        """Places the robot with leg angles ``leg_q`` (12,), trunk at ``height_m``, planar
        ``pose`` (x, y, yaw) and ``pitch_rad`` (nose down), at rest; servo targets = angles."""
        q = np.asarray(leg_q, dtype=np.float64).reshape(-1)
        if q.shape != (N_LEG_JOINTS,):
            raise QuadGaitError(f"leg_q must have {N_LEG_JOINTS} entries, got shape {q.shape}")
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        x, y, yaw = np.asarray(pose, dtype=np.float64)
        quat = np.zeros(4)
        # Yaw about the world z axis, then pitch about the body's y axis.
        qz = np.array([math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])
        qy = np.array([math.cos(pitch_rad / 2), 0.0, math.sin(pitch_rad / 2), 0.0])
        mujoco.mju_mulQuat(quat, qz, qy)
        d.qpos[self._root_qpos : self._root_qpos + 3] = (x, y, height_m)
        d.qpos[self._root_qpos + 3 : self._root_qpos + 7] = quat
        d.qpos[self._leg_qpos] = q
        d.qpos[self._neck_qpos] = 0.0
        self._target[:N_LEG_JOINTS] = q
        self._target[N_LEG_JOINTS:] = 0.0
        d.act[: len(self._target)] = self._target
        d.ctrl[:] = 0.0
        mujoco.mj_forward(m, d)

    def set_targets(self, leg_q: FloatArray, neck_q: FloatArray | None = None) -> None:
        """New servo targets (12,) (and the neck's, on a robot with one); reached at no more than
        the servo speed."""
        self._target[:N_LEG_JOINTS] = leg_q
        if neck_q is not None:
            self._target[N_LEG_JOINTS:] = neck_q

    def step(self, n: int = 1, on_substep: Callable[[RobotSim], None] | None = None) -> None:
        """``n`` physics steps; each servo target moves toward its goal so as to reach it at the
        end of the ``n`` steps, no faster than the servo's speed limit (MuJoCo clamps the
        target velocity to the actuator's control range). ``on_substep`` (a measurement) is
        called after each physics step; the physics is the same with or without it."""
        d = self.data
        np.divide(np.subtract(self._target, self._act, out=self._ctrl), n * self.dt, out=self._ctrl)
        if on_substep is None:
            mujoco.mj_step(self.model, d, n)
            return
        for _ in range(n):
            mujoco.mj_step(self.model, d)
            on_substep(self)

    def step_each(
        self,
        targets: FloatArray,
        n: int,
        on_substep: Callable[[RobotSim], None] | None = None,
    ) -> list[float]:
        """For each row of the leg ``targets`` (k, 12): `set_targets` (the neck's kept), `step`
        ``n`` physics steps (``on_substep`` after each), `leg_power`; returns the k leg powers.
        One compiled call (`_servo_kernel.servo_ticks`, the same physics and powers to the bit)
        while MuJoCo's library is reachable, `compiled` is set, the data's arena use leaves
        headroom and nothing measures each physics step; otherwise that loop in Python."""
        if not len(targets):
            return []
        compiled = RobotSim.compiled and _servo_kernel.AVAILABLE  # (set by hand: not without)
        if on_substep is not None or not (compiled and self.data.maxuse_arena < self._arena_cap):
            powers = []
            for row in targets:
                self.set_targets(row)
                self.step(n, on_substep)
                powers.append(self.leg_power())
            return powers
        out = np.empty((2, len(targets), N_LEG_JOINTS))
        model, data = self._addresses
        _servo_kernel.servo_ticks(
            model,
            data,
            np.ascontiguousarray(targets, dtype=np.float64),
            self._target,
            self._act,
            self._ctrl,
            n,
            n * self.dt,
            self._leg_force,
            self._leg_velocity,
            out,
        )
        if _row_dots is not None:
            return _row_dots(out[0], out[1]).tolist()
        return [float(np.dot(force, velocity)) for force, velocity in zip(*out, strict=True)]

    def push_trunk(self, force_w: tuple[float, float, float]) -> None:
        """Applies a constant force (world frame, N) at the trunk's centre of mass from now on;
        ``(0, 0, 0)`` ends the push."""
        applied = self.data.xfrc_applied
        applied[self._torso, :3] = force_w
        applied[self._torso, 3:] = 0.0

    def place_ball(self, xy: npt.ArrayLike) -> None:
        """Puts the ball at rest on the floor at world ``(x, y)``."""
        if not self.has_ball:
            raise QuadGaitError("this scene has no ball; build it with MjcfOptions(ball=True)")
        x, y = as_vector("ball position", xy, 2, "(x, y)")
        d = self.data
        a, v = self._ball_qpos, self._ball_dof
        d.qpos[a : a + 7] = (x, y, float(self.model.geom("ball").size[0]), 1.0, 0.0, 0.0, 0.0)
        d.qvel[v : v + 6] = 0.0
        mujoco.mj_forward(self.model, d)

    def ball_position(self) -> FloatArray:
        """(3,) the ball's centre in the world, m."""
        if not self.has_ball:
            raise QuadGaitError("this scene has no ball; build it with MjcfOptions(ball=True)")
        return self.data.qpos[self._ball_qpos : self._ball_qpos + 3].copy()

    def ball_velocity(self) -> FloatArray:
        """(3,) the ball's linear velocity in the world, m/s."""
        if not self.has_ball:
            raise QuadGaitError("this scene has no ball; build it with MjcfOptions(ball=True)")
        return self.data.qvel[self._ball_dof : self._ball_dof + 3].copy()

    # --------------------------------------------------------------- accessors
    @property
    def time(self) -> float:
        """Simulation time, s."""
        return float(self.data.time)

    def torso_position(self) -> FloatArray:
        """(3,) trunk origin in the world, m."""
        return self.data.xpos[self._torso].copy()

    def torso_rotation(self) -> FloatArray:
        """(3, 3) trunk orientation, body to world."""
        return self.data.xmat[self._torso].reshape(3, 3).copy()

    def torso_yaw(self) -> float:
        """Heading of the trunk's x axis in the ground plane, rad."""
        R = self.data.xmat[self._torso]
        return math.atan2(R[3], R[0])

    def torso_upright(self) -> float:
        """z component of the trunk's z axis (1 upright, 0 on its side, -1 upside down)."""
        return float(self.data.xmat[self._torso][8])

    def torso_velocity_b(self) -> FloatArray:
        """(6,) trunk (vx, vy, vz, wx, wy, wz) in the trunk frame, m/s and rad/s."""
        mujoco.mj_objectVelocity(
            self.model, self.data, mujoco.mjtObj.mjOBJ_BODY, self._torso, self._vel6, 1
        )
        return np.concatenate([self._vel6[3:], self._vel6[:3]])

    def planar_velocity_b(self) -> FloatArray:
        """(3,) measured (vx, vy, ω) in the heading frame (trunk yaw only), m/s and rad/s."""
        mujoco.mj_objectVelocity(
            self.model, self.data, mujoco.mjtObj.mjOBJ_BODY, self._torso, self._vel6, 0
        )
        return to_body((self._vel6[3], self._vel6[4], self._vel6[2]), self.torso_yaw())

    def sensor(self, name: str) -> FloatArray:
        """Reading of a named sensor (``accelerometer``, ``gyro``, ``velocimeter``, ...)."""
        if name not in self._sensor:
            raise QuadGaitError(f"unknown sensor {name!r}; allowed: {sorted(self._sensor)}")
        return self._sensordata[self._sensor[name]].copy()

    def accelerometer(self) -> FloatArray:
        """(3,) the G-sensor: specific force in the trunk frame, m/s² (about +9.81 z upright)."""
        return self._accel.copy()

    def gyro(self) -> FloatArray:
        """(3,) trunk angular velocity in the trunk frame, rad/s (a simulation extra)."""
        return self._gyro.copy()

    def paw_contacts(self) -> BoolArray:
        """(4,) paw switches, leg order LF, RF, LH, RH."""
        return self._sensordata[self._touch_index] > CONTACT_FORCE_N

    def paw_positions(self) -> FloatArray:
        """(4, 3) paw-sphere centres in the world, m."""
        return self.data.geom_xpos[self._paw_geoms].copy()

    def paw_contact_velocities(self) -> FloatArray:
        """(4, 3) velocity of the material point at the bottom of each paw sphere, m/s.

        That point is the contact point on flat ground: its tangential part is sliding; the
        rolling of the ball paw does not move it.
        """
        out = np.empty((len(LEGS), 3))
        r = self.robot.paw_radius
        for i, gid in enumerate(self._paw_geoms):
            mujoco.mj_objectVelocity(
                self.model, self.data, mujoco.mjtObj.mjOBJ_GEOM, gid, self._vel6, 0
            )
            w, v = self._vel6[:3], self._vel6[3:]
            # v + w x (-r z)
            out[i, 0] = v[0] - w[1] * r
            out[i, 1] = v[1] + w[0] * r
            out[i, 2] = v[2]
        return out

    def joint_angles(self) -> FloatArray:
        """(12,) leg joint angles, `JOINT_NAMES` order, rad."""
        return self._qpos[self._leg_index].copy()

    def joint_velocities(self) -> FloatArray:
        """(12,) leg joint velocities, rad/s."""
        return self.data.qvel[self._leg_dof].copy()

    def leg_power(self) -> float:
        """Mechanical power of the leg servos now, the sum of |τ q̇| over the 12 joints, W."""
        return float(np.dot(np.abs(self._leg_force), np.abs(self._leg_velocity)))

    def servo_targets(self) -> FloatArray:
        """(12,) the rate-limited leg servo targets now applied, rad."""
        return self.data.act[:N_LEG_JOINTS].copy()

    def actuator_forces(self) -> FloatArray:
        """(12,) leg servo torques, N·m."""
        return self.data.actuator_force[self._leg_ctrl].copy()

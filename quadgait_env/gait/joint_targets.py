"""The joint targets of one walker tick: the feet in the body frame, closed-form IK, the servos.

The walker's per-tick hot path. The numbers go through one compiled kernel
(`gait._kernel.tick_kernel`: the feet expressed in the trunk frame of the body path, its height,
pitch and sway, the IK of each leg, each joint's change limited to what its servo moves in the
tick, the paw rolled when the ball-foot rolling is on) into one buffer of which each field of
the `WalkerOutput` is a view (a fresh buffer per tick: outputs never alias). A foot landing
where the rate limit held its swing back may keep where its servos reached (`gait.landing`).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import numpy.typing as npt

from quadgait_env.constants import N_LEGS
from quadgait_env.errors import QuadGaitError
from quadgait_env.gait._kernel import OUT, OUT_SIZE, tick_kernel
from quadgait_env.gait.kinematics import LegKinematics
from quadgait_env.gait.landing import land_at_servos
from quadgait_env.gait.legs import Legs
from quadgait_env.gait.walker_types import WalkerCounters, WalkerOutput

__all__ = ["JointTargets"]

FloatArray = npt.NDArray[np.float64]

_Q, _POSE, _VEL = OUT["joint_targets"], OUT["body_pose"], OUT["body_velocity"]
_FEET_B, _FEET_W = OUT["feet_b"], OUT["feet_w"]
_SHIFT, _PHASE = OUT["trunk_offset_b"], OUT["leg_phase"]


class JointTargets:
    """The joint targets of a robot's legs, tick by tick, with the last tick's as the start of
    the rate limit.

    Args:
        kinematics: the robot's legs (`LegKinematics.robot`: its servo speeds and paw radius).
        leg_constants: `_kernel.pack_leg_constants` of ``kinematics``.
    """

    def __init__(self, kinematics: LegKinematics, leg_constants: FloatArray) -> None:
        self._kin, self._consts = kinematics, leg_constants
        self._robot = kinematics.robot
        self._step_dt, self._step_max = 0.0, self._robot.servo_step_max(0.0)[: 3 * N_LEGS]
        self.reset(False)

    def reset(self, ball_foot_rolling: bool) -> None:
        """No targets yet (the next ones are not rate limited); the counters at 0."""
        self._q = np.zeros(3 * N_LEGS)
        self._has_q = False
        #: Ticks' legs whose IK was clamped, and joints held back by the servo-rate limit.
        self.clamped_ik = self.rate_limited = 0
        # The ball-foot rolling's paw radius, 0 when off (the tick kernel rolls when > 0).
        self._roll_radius = self._robot.paw_radius if ball_foot_rolling else 0.0

    def output(
        self,
        t: float,
        legs: Legs,
        pose_velocity: tuple[float, float, float, float, float, float],
        shift: tuple[float, float],
        height: float,
        pitch: float,
        psi: list[float],
        dt: float | None,
        land_at_servos_on: bool,
        counters: Callable[[], WalkerCounters],
    ) -> WalkerOutput:
        """The tick's output at time ``t``: the feet ``legs`` plan, the body path's pose and
        velocity ``pose_velocity``, the trunk's ``shift`` (sway, body frame), ``height`` and
        ``pitch``, the leg phases ``psi``; ``dt``: the tick (None: a reset, not rate limited).
        ``land_at_servos_on``: `WalkerConfig.land_at_servos`; ``counters``: the walker's,
        read once this tick's clamped IK and rate-limited joints are counted."""
        lift = self._robot.paw_radius - height
        prev_q, step_max, limit, roll_radius = self.kernel_state(dt)
        buf = np.empty(OUT_SIZE)
        clamped, limited, finite = tick_kernel(
            legs.feet_w,
            pose_velocity,
            shift[0],
            shift[1],
            lift,
            pitch,
            (psi[0], psi[1], psi[2], psi[3]),
            self._consts,
            prev_q,
            step_max,
            limit,
            buf,
            roll_radius,
            legs.down_before,
            legs.down_now,
        )
        if finite and legs.landed and limit and land_at_servos_on:
            land_at_servos(self._kin, legs, buf, lift, pitch)
        return self.finish(t, buf, (clamped, limited, finite), legs, height, pitch, counters)

    def kernel_state(self, dt: float | None) -> tuple[FloatArray, FloatArray, bool, float]:
        """What the tick kernel takes for a tick of ``dt`` (None: a reset): the last targets
        (updated in place), each joint's largest step, whether to limit the rate, and the
        ball-foot rolling's paw radius (0: off)."""
        if dt is not None and dt != self._step_dt:
            self._step_dt, self._step_max = dt, self._robot.servo_step_max(dt)[: 3 * N_LEGS]
        return self._q, self._step_max, dt is not None and self._has_q, self._roll_radius

    def finish(
        self,
        t: float,
        buf: FloatArray,
        kernel: tuple[int, int, bool],
        legs: Legs,
        height: float,
        pitch: float,
        counters: Callable[[], WalkerCounters],
    ) -> WalkerOutput:
        """The `WalkerOutput` of a tick whose kernel filled ``buf`` and returned ``kernel``
        (clamped legs, rate-limited joints, all finite); raises on non-finite targets."""
        clamped, limited, finite = kernel
        if not finite:
            raise QuadGaitError(f"non-finite joint targets at t={t:.4f} s: {buf[_Q].tolist()}")
        self._has_q = True
        self.clamped_ik += clamped
        self.rate_limited += limited
        return WalkerOutput(
            t,
            buf[_Q],
            buf[_POSE],
            buf[_VEL],
            buf[_FEET_B].reshape(N_LEGS, 3),
            buf[_FEET_W].reshape(N_LEGS, 3),
            legs.down,
            buf[_PHASE],
            buf[_SHIFT],
            height,
            pitch,
            counters(),
        )

"""The gait speed limit: how fast the current gait can walk a body twist, from the servo speeds.

Each foot's stance velocity relative to the body is ``-(v + ω × n_i)`` at its neutral point
``n_i``. The air path must undo a stance of ``β T`` in ``(1 - β) T``; with the seed's
two-segment Hermite path (feet at rest relative to the ground at both ends, apex velocity the
mean velocity) its peak relative speed is ``|u| (4 / (3 (1 - β)) - 1)``, which must stay within
``swing_speed_margin`` of what the servos allow in that direction at the neutral stance; and
half a stance must stay within ``max_reach_m`` of neutral. The joint rates per unit foot velocity
come from the analytic leg Jacobian at the neutral stance (`LegKinematics.jacobian`), in the
trunk frame of the gait's body height and pitch, divided by the servo speed limits in force
(`RobotDescription.servo_speed_max`). Where a neutral point is out of reach (a trunk pitched or
lowered so far that the IK clamps), the rates are those of the clamped IK, by central
differences (the projection onto the workspace has no simple closed-form derivative). Both are
compiled (`gait._kernel.stance_rates_kernel`): a gait action may change the stance every step.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from quadgait_env.constants import N_LEGS
from quadgait_env.gait._kernel import pack_leg_constants, stance_rates_kernel
from quadgait_env.gait.kinematics import LegKinematics
from quadgait_env.gait.params import GaitParams
from quadgait_env.gait.walker_types import WalkerConfig

__all__ = ["GaitSpeedLimit"]

FloatArray = npt.NDArray[np.float64]


class GaitSpeedLimit:
    """The stance model of one robot, refreshed when the neutral stance or trunk pose changes.

    Args:
        kinematics: the robot's legs.
        config: the walker's settings (its swing speed margin, reach and least swing).
        leg_constants: `pack_leg_constants` of ``kinematics`` (computed here if not given).
    """

    def __init__(
        self,
        kinematics: LegKinematics,
        config: WalkerConfig,
        leg_constants: npt.NDArray[np.float64] | None = None,
    ) -> None:
        self._kin = kinematics
        self._config = config
        self._consts = pack_leg_constants(kinematics) if leg_constants is None else leg_constants
        self._speed_max = kinematics.robot.servo_speed_max[: 3 * N_LEGS]
        self._key: tuple[tuple[float, ...], float, float] | None = None
        #: The neutral (x, y) of each leg, body frame, m (no spread with turning).
        self.neutral: list[tuple[float, float]] = []
        # Per leg, the joint rates (over each servo's limit) per m/s of foot velocity along the
        # trunk-level x and y axes.
        self._rates_x: list[tuple[float, ...]] = []
        self._rates_y: list[tuple[float, ...]] = []

    def update(self, params: GaitParams) -> None:
        """Re-derives the joint rates at the neutral stance of ``params`` if it changed."""
        neutral_b = params.neutral_b()
        key = (tuple(neutral_b.reshape(-1).tolist()), params.body_height_m, params.body_pitch_rad)
        if key == self._key:
            return
        self._key = key
        self.neutral = [(float(a), float(b)) for a, b in neutral_b]
        # The feet at neutral on the ground, in the trunk frame (the tick's transform of height
        # and pitch): level (x, y, paw radius - height) pitched nose down by the body pitch.
        cp, sp = math.cos(params.body_pitch_rad), math.sin(params.body_pitch_rad)
        lz = self._kin.robot.paw_radius - params.body_height_m
        feet_b = np.empty((N_LEGS, 3))
        feet_b[:, 0] = cp * neutral_b[:, 0] - sp * lz
        feet_b[:, 1] = neutral_b[:, 1]
        feet_b[:, 2] = sp * neutral_b[:, 0] + cp * lz
        # A foot velocity along the level x axis is (cos p, 0, sin p) in the trunk frame.
        directions = np.array([[cp, 0.0], [0.0, 1.0], [sp, 0.0]])
        rates = np.empty((N_LEGS, 3, 2))
        stance_rates_kernel(feet_b, directions, self._consts, rates)
        rates /= self._speed_max.reshape(N_LEGS, 3, 1)
        self._rates_x = [tuple(rates[i, :, 0].tolist()) for i in range(N_LEGS)]
        self._rates_y = [tuple(rates[i, :, 1].tolist()) for i in range(N_LEGS)]

    def scale(
        self,
        twist: npt.ArrayLike,
        params: GaitParams,
    ) -> float:
        """The factor (<= 1) by which a body twist must shrink for the gait to walk it.

        Scaling the whole twist keeps the requested arc. β near 1 (standing) gives 0: a robot
        whose feet do not lift cannot move. Call `update` with ``params`` first.
        """
        vx, vy, w = (float(v) for v in np.asarray(twist, dtype=np.float64).reshape(3))
        if vx == 0.0 and vy == 0.0 and w == 0.0:
            return 1.0
        cfg = self._config
        swing = 1.0 - params.beta
        if swing < cfg.min_swing_fraction:
            return 0.0
        peak = 4.0 / (3.0 * swing) - 1.0
        stance_s = params.beta * params.cycle_time_s
        scale = 1.0
        for (nx, ny), rates_x, rates_y in zip(
            self.neutral, self._rates_x, self._rates_y, strict=True
        ):
            ux, uy = vx - w * ny, vy + w * nx
            speed = math.hypot(ux, uy)
            if speed < 1e-12:
                continue
            dx, dy = ux / speed, uy / speed
            # Joint rates per m/s of foot speed in this direction, over each servo's limit.
            load = max(abs(a * dx + b * dy) for a, b in zip(rates_x, rates_y, strict=True))
            if load > 1e-9:  # zero only where the neutral point is out of reach
                scale = min(scale, cfg.swing_speed_margin / (load * speed * peak))
            scale = min(scale, 2.0 * cfg.max_reach_m / (speed * stance_s))
        return scale

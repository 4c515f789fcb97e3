"""The gait speed limit: how fast the current gait can walk a body twist, from the servo speeds.

Each foot's stance velocity relative to the body is ``-(v + ω × n_i)`` at its neutral point
``n_i``. The air path must undo a stance of ``β T`` in ``(1 - β) T``; with the seed's
two-segment Hermite path (feet at rest relative to the ground at both ends, apex velocity the
mean velocity) its peak relative speed is ``|u| (4 / (3 (1 - β)) - 1)``, with the held profile
``|u| (1 / ((1 - r/3) (1 - β)) - 1)`` for a ramp fraction ``r`` (`air_path.peak_speed_factor`:
its foot holds ``1 / (1 - r/3)`` times the mean speed over the ground), which must stay within
``swing_speed_margin`` of what the servos allow in that direction at the neutral stance; and
half a stance must stay within ``max_reach_m`` of neutral. The joint rates per unit foot velocity
come from the analytic leg Jacobian at the neutral stance (`LegKinematics.jacobian`), in the
trunk frame of the gait's body height and pitch, divided by the servo speed limits in force
(`RobotDescription.servo_speed_max`). Where a neutral point is out of reach (a trunk pitched or
lowered so far that the IK clamps), the rates are those of the clamped IK, by central
differences (the projection onto the workspace has no simple closed-form derivative). The rates
and the factor are compiled (`gait._stance_kernel`): a gait action may change the stance every
step.

The seed widens the stance in fast turns (§2.3, `placement.spread_factor`), by ``turn_spread``
at the fastest turn the gait accepts, so a turn's lateral lever arms here are the spread ones:
``ω*`` is the fastest turn in place with the stance widened by the whole ``turn_spread``, and a
twist turning at ``ω`` is limited with the stance widened by ``turn_spread · min(1, |ω| / ω*)``
at the requested ``ω`` (at least the spread it will walk with once scaled: never optimistic).
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from quadgait_env.constants import N_LEGS
from quadgait_env.errors import as_vector
from quadgait_env.gait._kernel import pack_leg_constants
from quadgait_env.gait._stance_kernel import (
    neutral_rates_kernel,
    speed_scale_kernel,
    sway_load_kernel,
)
from quadgait_env.gait.air_path import peak_speed_factor
from quadgait_env.gait.kinematics import LegKinematics
from quadgait_env.gait.params import GaitParams
from quadgait_env.gait.placement import spread_factor
from quadgait_env.gait.sway import unit_neutrals
from quadgait_env.gait.walker_types import WalkerConfig

__all__ = ["SWAY_SERVO_SHARE", "GaitSpeedLimit"]

FloatArray = npt.NDArray[np.float64]

#: Planning within the servos: the sway's amplitude is scaled down so that its motion takes at
#: most this share of what the lift leaves of each servo's margin (the rest is the horizontal
#: speed limit's), at the neutral stance and at the stance widened by the whole turn spread.
SWAY_SERVO_SHARE = 0.5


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
        # (leg, joint): each servo's speed limit.
        self._speed_max = np.ascontiguousarray(
            kinematics.robot.servo_speed_max[: 3 * N_LEGS].reshape(N_LEGS, 3)
        )
        self._key: tuple[tuple[tuple[float, float], ...], float, float] | None = None
        #: The neutral (x, y) of each leg, body frame, m (no spread with turning).
        self.neutral: list[tuple[float, float]] = []
        self._neutral = np.zeros((N_LEGS, 2))  # the same, as the kernels' array
        # (leg, joint, direction): the joint rates (over each servo's limit) per m/s of foot
        # velocity along the trunk-level x and y axes and the vertical.
        self._rates = np.zeros((N_LEGS, 3, 3))
        # The largest vertical rate over the legs and joints.
        self._lift_load = 0.0
        # `_lifted` by (air time, step height, pickup and set-down speeds).
        self._lift: dict[tuple[float, float, float, float], tuple[float, float]] = {}
        # `fastest_turn` by the gait fields it depends on (β, cycle time, turn spread, air ramp,
        # the lift's, the sway's), for the stance of `_key`.
        self._fastest_turn: dict[tuple[float, ...], float] = {}
        # Planning within the servos (`WalkerConfig.lift_servo_share` set): the rates at the
        # stance widened by a turn's spread, by spread factor, and the sway's share of each
        # servo by (spread factor, sway fields); no sway share otherwise.
        self._within = config.lift_servo_share is not None
        self._spread_rates: dict[float, FloatArray] = {}
        self._sway: dict[tuple[float, ...], FloatArray] = {}
        self._sway_factor: dict[tuple[float, ...], float] = {}
        self._no_sway = np.zeros((N_LEGS, 3))

    def max_velocity(self, params: GaitParams) -> FloatArray:
        """(3,) the largest ``(vx, vy, ω)`` the gait ``params`` walks, each on its own, within
        the body path's limits, m/s and rad/s (call `update` with ``params`` first)."""
        limits = np.array(self._config.path.max_velocity)
        scales = [self.scale(np.eye(3)[i] * limits[i], params) for i in range(3)]
        return np.asarray(limits * np.array(scales))

    def set_config(self, config: WalkerConfig, params: GaitParams) -> None:
        """The walker's settings from now (`WalkerConfig.check_switch`: the swing margin or the
        air path changed), everything re-derived for the gait ``params``."""
        self._config, self._key = config, None
        self.update(params)

    def update(self, params: GaitParams) -> None:
        """Re-derives the joint rates at the neutral stance of ``params`` if it changed."""
        neutral = params.neutral_rows()
        key = (tuple(neutral), params.body_height_m, params.body_pitch_rad)
        if key == self._key:
            return
        self._key = key
        self._fastest_turn.clear()
        self._spread_rates.clear()
        self._sway.clear()
        self._sway_factor.clear()
        self.neutral = neutral
        # The feet at neutral on the ground, in the trunk frame (the tick's transform of height
        # and pitch): level (x, y, paw radius - height) pitched nose down by the body pitch.
        self._neutral[:] = neutral
        self._lift_load = neutral_rates_kernel(
            self._neutral,
            params.body_pitch_rad,
            self._kin.robot.paw_radius - params.body_height_m,
            self._consts,
            self._speed_max,
            self._rates,
        )
        self._lift.clear()

    def lift(self, params: GaitParams, air_s: float | None = None) -> tuple[float, float]:
        """``(k, share)``: the factor on the step height and the pickup / set-down speeds that
        keeps the air path's vertical motion within `WalkerConfig.lift_servo_share` of the
        servos at the neutral stance (1 where it already is, or where the setting is off), and
        the share of the most loaded servo the lift then takes (0 when off). ``air_s``: the air
        time (default the gait's ``(1 - β) T``). Call `update` with ``params`` first."""
        k, peak = self._lifted(params, air_s)
        return k, self._lift_load * peak

    def _lifted(self, params: GaitParams, air_s: float | None = None) -> tuple[float, float]:
        """``(k, peak)``: `lift`'s factor and the vertical foot speed's peak with it, m/s (0 when
        the setting is off)."""
        share = self._config.lift_servo_share
        if share is None:
            return 1.0, 0.0
        if air_s is None:
            air_s = (1.0 - params.beta) * params.cycle_time_s
        key = (air_s, params.step_height_m, params.lift_velocity_mps, params.touchdown_velocity_mps)
        cached = self._lift.get(key)
        if cached is None:
            peak = _lift_speed_peak(air_s, *key[1:]) if air_s > 0.0 else 0.0
            need = self._lift_load * peak
            k = 1.0 if need <= share else share / need
            if len(self._lift) > 64:
                self._lift.clear()
            cached = self._lift[key] = (k, k * peak)
        return cached

    def within_servos(self, params: GaitParams) -> GaitParams:
        """``params`` with the sway the servos afford when the walker plans within them
        (`WalkerConfig.lift_servo_share` set): its amplitude scaled so that the sway takes at
        most `SWAY_SERVO_SHARE` of what the lift leaves of each servo's margin, at the neutral
        stance and at the stance widened by the whole turn spread; ``params`` itself otherwise.
        Call `update` with ``params`` first."""
        if not self._within or params.sway_m == 0.0:
            return params
        key = _gait_key(params)
        k = self._sway_factor.get(key)
        if k is None:
            k = 1.0
            for spread in {1.0, 1.0 + params.turn_spread}:
                rates, sway = self._servo_loads(params, spread)
                left = self._left_by_lift(params, rates)
                for budget, load in zip(left.ravel().tolist(), sway.ravel().tolist(), strict=True):
                    if load > 0.0:
                        k = min(k, max(0.0, SWAY_SERVO_SHARE * budget / load))
            if len(self._sway_factor) > 64:
                self._sway_factor.clear()
            self._sway_factor[key] = k
        return params if k >= 1.0 else params.replace(sway_m=k * params.sway_m)

    def retarget_speed(self, params: GaitParams, i: int, dx: float, dy: float) -> float:
        """Planning within the servos: how fast, m/s, leg ``i``'s air target may move along the
        unit direction ``(dx, dy)`` when a request re-targets a swing, so that the extra motion
        (a cubic from rest to rest peaks at 1.5 times its mean speed) takes at most half of what
        the lift and the sway leave of each of its servos' margin; inf when not planning within
        the servos. Call `update` with ``params`` first."""
        if not self._within:
            return math.inf
        rates, sway = self._servo_loads(params, 1.0)
        left = (self._left_by_lift(params, rates) - sway)[i].tolist()
        speed = math.inf
        for j in range(3):
            rate = abs(rates[i, j, 0] * dx + rates[i, j, 1] * dy)
            if rate > 1e-9:
                speed = min(speed, max(0.0, 0.5 * left[j]) / (1.5 * rate))
        return speed

    def _left_by_lift(self, params: GaitParams, rates: FloatArray) -> FloatArray:
        """(4, 3) what the (scaled) lift leaves of each servo's margin, with the joint rates
        ``rates`` (`speed_scale_kernel`'s ``margin - |rate_z| · lift_peak``)."""
        left: FloatArray = (
            self._config.swing_speed_margin - np.abs(rates[:, :, 2]) * self._lifted(params)[1]
        )
        return left

    def fastest_turn(self, params: GaitParams) -> float:
        """``ω*``, rad/s: the fastest turn in place the gait walks (within the body path's limit),
        its stance widened by the whole ``turn_spread``; 0 for a gait whose feet do not lift.
        Call `update` with ``params`` first."""
        key = _gait_key(params)
        cached = self._fastest_turn.get(key)
        if cached is None:
            limit = self._config.path.max_velocity[2]
            cached = limit * self._scale(0.0, 0.0, limit, params, 1.0 + params.turn_spread)
            if len(self._fastest_turn) > 64:  # a gait action may change β every step
                self._fastest_turn.clear()
            self._fastest_turn[key] = cached
        return cached

    def scale(
        self,
        twist: npt.ArrayLike,
        params: GaitParams,
    ) -> float:
        """The factor (<= 1) by which a body twist must shrink for the gait to walk it.

        Scaling the whole twist keeps the requested arc. β near 1 (standing) gives 0: a robot
        whose feet do not lift cannot move. Call `update` with ``params`` first.
        """
        try:  # (plain floats first: this runs at every gait change; the check only on failure)
            vx, vy, w = np.asarray(twist, dtype=np.float64).reshape(3).tolist()
        except (TypeError, ValueError):
            vx = vy = w = math.nan
        if not (math.isfinite(vx) and math.isfinite(vy) and math.isfinite(w)):
            as_vector("twist", twist, 3, "(vx, vy, omega)")  # raises, naming what is wrong
        if vx == 0.0 and vy == 0.0 and w == 0.0:
            return 1.0
        spread = 1.0
        if w != 0.0 and params.turn_spread != 0.0:
            spread = spread_factor(params.turn_spread, w, self.fastest_turn(params))
        return self._scale(vx, vy, w, params, spread)

    def _scale(self, vx: float, vy: float, w: float, params: GaitParams, spread: float) -> float:
        """`scale` with the neutral points' lateral lever arm for the turn widened by ``spread``;
        with the lift planned within the servos each servo's horizontal load gets what the
        (scaled) lift leaves of the margin."""
        cfg = self._config
        swing = 1.0 - params.beta
        if swing < cfg.min_swing_fraction:
            return 0.0
        ramp = params.air_ramp if cfg.air_path == "held" else None
        legs: list[float] = []
        for nx, ny in self.neutral:
            ux, uy = vx - w * ny * spread, vy + w * nx
            legs += (ux, uy, math.hypot(ux, uy))
        rates, sway = self._rates, self._no_sway
        if self._within:
            rates, sway = self._servo_loads(params, spread)
        return float(
            speed_scale_kernel(
                rates,
                tuple(legs),
                cfg.swing_speed_margin,
                self._lifted(params)[1],  # 0 when the lift is the gait's
                peak_speed_factor(ramp) / swing - 1.0,
                cfg.max_reach_m,
                params.beta * params.cycle_time_s,
                sway,
            )
        )

    def _servo_loads(self, params: GaitParams, spread: float) -> tuple[FloatArray, FloatArray]:
        """Planning within the servos: the joint rates at the stance widened by ``spread`` (the
        feet of a fast turn stand wider, where the elevators work harder), and each servo's
        share taken by the sway (`_stance_kernel.sway_load_kernel`), which moves stance and air
        feet alike relative to the trunk."""
        rates = self._rates if spread == 1.0 else self._spread_rates.get(spread)
        if rates is None:
            rates = np.zeros((N_LEGS, 3, 3))
            wide = self._neutral.copy()
            wide[:, 1] *= spread
            neutral_rates_kernel(
                wide,
                params.body_pitch_rad,
                self._kin.robot.paw_radius - params.body_height_m,
                self._consts,
                self._speed_max,
                rates,
            )
            if len(self._spread_rates) > 64:
                self._spread_rates.clear()
            self._spread_rates[spread] = rates
        key = (spread, params.sway_m, params.beta, params.cycle_time_s, *params.phase_offsets)
        sway = self._sway.get(key)
        if sway is None:
            sway = np.zeros((N_LEGS, 3))
            if params.sway_m != 0.0:
                dirs = np.array(unit_neutrals(params))
                offsets = np.array(params.phase_offsets, dtype=np.float64)
                sway_load_kernel(
                    rates, params.sway_m, params.beta, params.cycle_time_s, offsets, dirs, sway
                )
            if len(self._sway) > 64:
                self._sway.clear()
            self._sway[key] = sway
        return rates, sway


def _gait_key(params: GaitParams) -> tuple[float, ...]:
    """The gait fields that the fastest turn and the sway the servos afford depend on, for one
    stance (β, cycle time, turn spread, air ramp, the lift's and the sway's)."""
    return (
        params.beta,
        params.cycle_time_s,
        params.turn_spread,
        params.air_ramp,
        params.step_height_m,
        params.lift_velocity_mps,
        params.touchdown_velocity_mps,
        params.sway_m,
        *params.phase_offsets,
    )


def _lift_speed_peak(air_s: float, height: float, lift: float, touchdown: float) -> float:
    """The largest vertical foot speed of the seed's z profile (`air_path`): a cubic Hermite up
    to ``height`` over the first half of ``air_s`` from ``lift`` m/s to rest, and down from rest
    to ``-touchdown`` m/s over the second. Each half's speed is a quadratic in its time: its
    largest magnitude is at an end or at its vertex."""
    half = air_s / 2.0
    peak = 0.0
    for p0, p1, m0, m1 in ((0.0, height, lift, 0.0), (height, 0.0, 0.0, -touchdown)):
        # z'(s) H = 6 (p1 - p0)(s - s²) + m0 H (1 - 4 s + 3 s²) + m1 H (3 s² - 2 s)
        d, a0, a1 = 6.0 * (p1 - p0) / half, m0, m1
        # z'(s) = c2 s² + c1 s + c0
        c2, c1, c0 = -d + 3.0 * a0 + 3.0 * a1, d - 4.0 * a0 - 2.0 * a1, a0
        candidates = [0.0, 1.0]
        if c2 != 0.0 and 0.0 < -c1 / (2.0 * c2) < 1.0:
            candidates.append(-c1 / (2.0 * c2))
        peak = max(peak, *(abs((c2 * t + c1) * t + c0) for t in candidates))
    return peak

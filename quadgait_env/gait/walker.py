"""The `Walker` facade: the seed's walk engine as one object driven tick by tick.

    walker = Walker("ers210", GaitParams())
    walker.request(velocity=(0.1, 0.0, 0.3))   # stitched into the body path now
    out = walker.tick(0.008)                   # -> out.joint_targets (12,), LF RF LH RH

Per tick: advance the clock (β, cycle time, phase offsets interpolated); evaluate the body path;
run each leg's down/air state machine (plan an air path at lift-off, with its target from the
future body path and the spread of the turning rate); express the feet in the body frame
(height, pitch, sway); closed-form IK; and limit each joint target's change to the servo speed.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np
import numpy.typing as npt

from quadgait_env.constants import N_LEGS
from quadgait_env.errors import ConfigError, QuadGaitError, check_in_range
from quadgait_env.gait._kernel import OUT_SIZE, tick_kernel
from quadgait_env.gait.air_path import plan_air_path
from quadgait_env.gait.body_path import BodyPath, BodyPathLimits, StitchReport
from quadgait_env.gait.clock import GaitClock, Ramp
from quadgait_env.gait.kinematics import LegKinematics
from quadgait_env.gait.legs import Legs
from quadgait_env.gait.params import GaitParams
from quadgait_env.gait.placement import place_foot, spread_factor
from quadgait_env.robots import RobotDescription, get_robot

__all__ = ["Walker", "WalkerConfig", "WalkerCounters", "WalkerOutput"]

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]

_TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class WalkerConfig:
    """Settings of the walk engine that are not gait parameters.

    Attributes:
        path: limits and order of the body path.
        param_transition_s: duration of the linear interpolation of β, cycle time, body height,
            pitch and sway after `Walker.set_params`.
        pattern_transition_cycles: a change of phase offsets (gait pattern) is interpolated over
            this many cycles (>= 1 keeps every leg's phase moving forward).
        servo_speed_scale: joint targets change per tick by at most this times the robot's servo
            speed limits (1.0 = the recommended maxima).
        max_reach_m: the farthest a placement may put a foot from its neutral point (body frame
            at touchdown).
        min_swing_fraction: when ``1 - β`` is below this, legs stay down (β = 1 is standing).
        swing_speed_margin: the gait speed limit (`Walker.gait_speed_scale`) keeps the air
            path's peak foot speed at this fraction of what the servos allow at the neutral
            stance (the rest is headroom for the lift and for poses away from neutral).
    """

    path: BodyPathLimits = field(default_factory=BodyPathLimits)
    param_transition_s: float = 0.4
    pattern_transition_cycles: float = 1.0
    servo_speed_scale: float = 1.0
    max_reach_m: float = 0.065
    min_swing_fraction: float = 0.02
    swing_speed_margin: float = 0.8

    def __post_init__(self) -> None:
        check_in_range("param_transition_s", self.param_transition_s, 0.0, 10.0)
        check_in_range("pattern_transition_cycles", self.pattern_transition_cycles, 0.0, 10.0)
        check_in_range("servo_speed_scale", self.servo_speed_scale, 1e-3, 10.0)
        check_in_range("max_reach_m", self.max_reach_m, 1e-3, 1.0)
        check_in_range("min_swing_fraction", self.min_swing_fraction, 0.0, 0.5)
        check_in_range("swing_speed_margin", self.swing_speed_margin, 0.05, 5.0)

    @classmethod
    def from_dict(cls, values: Mapping[str, Any]) -> WalkerConfig:
        """Strict constructor from a mapping: unknown keys are rejected by name; ``path`` may be
        a mapping of `BodyPathLimits` fields."""
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(values) - known)
        if unknown:
            raise ConfigError(f"unknown walker setting(s) {unknown}; allowed: {sorted(known)}")
        data = dict(values)
        if isinstance(data.get("path"), Mapping):
            path_known = {f.name for f in dataclasses.fields(BodyPathLimits)}
            bad = sorted(set(data["path"]) - path_known)
            if bad:
                raise ConfigError(
                    f"unknown body path setting(s) {bad}; allowed: {sorted(path_known)}"
                )
            fields: dict[str, Any] = {
                k: tuple(v) if isinstance(v, list) else v for k, v in data["path"].items()
            }
            data["path"] = BodyPathLimits(**fields)
        for name, value in data.items():
            if name != "path" and isinstance(value, str):
                try:
                    data[name] = float(value)
                except ValueError:
                    raise ConfigError(f"{name} must be a number, got {value!r}") from None
        return cls(**data)


class WalkerCounters(NamedTuple):
    """Running totals since `Walker.reset`.

    Attributes:
        stitches: requests stitched into the body path.
        clamped_requests: requests clamped to the velocity limits.
        clamped_ik: leg-ticks whose IK target was outside the workspace or limits.
        rate_limited: joint-ticks whose target change was limited to the servo speed.
        clamped_placements: air targets pulled back by the reach limit.
        lift_offs, touch_downs: leg events.
    """

    stitches: int = 0
    clamped_requests: int = 0
    clamped_ik: int = 0
    rate_limited: int = 0
    clamped_placements: int = 0
    lift_offs: int = 0
    touch_downs: int = 0


class WalkerOutput(NamedTuple):
    """What one tick produces (immutable; arrays are fresh copies).

    Attributes:
        t: time, s.
        joint_targets: (12,) rad, leg order LF, RF, LH, RH; rotator, elevator, knee.
        body_pose: (3,) planned (x, y, θ), odometry frame.
        body_velocity: (3,) planned (ẋ, ẏ, θ̇), odometry frame.
        feet_b: (4, 3) paw-centre targets in the body frame, m.
        feet_w: (4, 3) paw contact points in the odometry frame (z = 0 on the ground), m.
        down: (4,) True for legs on the ground.
        leg_phase: (4,) each leg's phase in its cycle, [0, 1) (air first, then stance).
        trunk_offset_b: (2,) the trunk's shift from the body path toward the support polygon
            (body frame, m): the trunk is at ``body_pose ⊕ trunk_offset_b``.
        body_height: shoulder-axis height above the ground now, m.
        body_pitch: trunk pitch now, rad (nose down positive).
        counters: running totals.
    """

    t: float
    joint_targets: FloatArray
    body_pose: FloatArray
    body_velocity: FloatArray
    feet_b: FloatArray
    feet_w: FloatArray
    down: BoolArray
    leg_phase: FloatArray
    trunk_offset_b: FloatArray
    body_height: float
    body_pitch: float
    counters: WalkerCounters


class Walker:
    """The walk engine of Bruce, Lenser and Veloso for one robot.

    Args:
        robot: a robot name (``"ers210"``) or description.
        params: initial gait parameters (default `GaitParams()`: the seed's crawl).
        config: engine settings.
    """

    def __init__(
        self,
        robot: str | RobotDescription = "ers210",
        params: GaitParams | None = None,
        config: WalkerConfig | None = None,
    ) -> None:
        self.robot = get_robot(robot) if isinstance(robot, str) else robot
        self.kinematics = LegKinematics(self.robot)
        self.config = config or WalkerConfig()
        if not isinstance(self.config, WalkerConfig):
            raise ConfigError(f"config must be a WalkerConfig, got {type(self.config).__name__}")
        self._path = BodyPath(self.config.path)
        self._legs = Legs()
        self._omega_max = self.config.path.max_velocity[2]
        self._leg_constants = self.kinematics.leg_constants
        self._leg_speed_max = self.robot.leg_joint_speed_max
        # The stance model of `gait_speed_scale`, recomputed when the stance changes.
        self._stance_neutral: list[tuple[float, float]] = []
        self._stance_pose: tuple[float, float] | None = None
        self._stance_rates: list[list[tuple[float, ...]]] = []
        self._step_dt, self._step_max = 0.0, self.robot.leg_joint_speed_max.copy()
        self.reset(params or GaitParams())

    # ---------------------------------------------------------------- state
    def reset(
        self,
        params: GaitParams | None = None,
        pose: npt.ArrayLike = (0.0, 0.0, 0.0),
        t: float = 0.0,
    ) -> WalkerOutput:
        """Standing still on the neutral stance at ``pose``; returns the standing output."""
        if params is not None:
            self._check_params(params)
            self.params = params
        p = self.params
        self._path.reset(t, pose)
        self._t = float(t)
        self._clock = GaitClock(p.beta, p.cycle_time_s, p.phase_offsets, t)
        self._height = Ramp(p.body_height_m, t)
        self._pitch = Ramp(p.body_pitch_rad, t)
        self._sway = Ramp(p.sway_m, t)
        self._neutral_dirs = self._unit_neutrals(p)
        self._requested: FloatArray | None = None
        self._update_stance_model()
        x, y, th = self._path.evaluate(t)
        c, s = math.cos(th), math.sin(th)
        n = p.neutral_b()
        feet_w = np.zeros((N_LEGS, 3))
        feet_w[:, 0] = x + c * n[:, 0] - s * n[:, 1]
        feet_w[:, 1] = y + s * n[:, 0] + c * n[:, 1]
        psi = self._clock.leg_phases()
        self._legs.reset(feet_w, [math.floor(v) for v in psi])
        self._clamped_ik = 0
        self._rate_limited = 0
        self._clamped_placements = 0
        self._q = np.zeros(12)
        self._has_q = False
        return self._output(psi)

    @property
    def t(self) -> float:
        """The walker's time, s."""
        return self._t

    @property
    def last(self) -> WalkerOutput:
        """The output of the last tick (or of the reset)."""
        return self._last

    @property
    def body_path(self) -> BodyPath:
        """The stitched body path (read it; change it through `request`)."""
        return self._path

    @property
    def clock(self) -> GaitClock:
        """The gait clock."""
        return self._clock

    @property
    def legs(self) -> Legs:
        """The legs' state machines."""
        return self._legs

    @property
    def counters(self) -> WalkerCounters:
        """Running totals since the last reset."""
        return WalkerCounters(
            stitches=self._path.stitch_count,
            clamped_requests=self._path.clamp_count,
            clamped_ik=self._clamped_ik,
            rate_limited=self._rate_limited,
            clamped_placements=self._clamped_placements,
            lift_offs=self._legs.lift_offs,
            touch_downs=self._legs.touch_downs,
        )

    # -------------------------------------------------------------- commands
    def request(
        self,
        velocity: npt.ArrayLike | None = None,
        *,
        pose: npt.ArrayLike | None = None,
        duration_s: float | None = None,
        end_velocity: npt.ArrayLike = (0.0, 0.0, 0.0),
    ) -> StitchReport:
        """Stitches a request into the body path now.

        Args:
            velocity: ``(vx, vy, ω)`` in the current body frame, m/s and rad/s; or
            pose: an odometry-frame ``(x, y, θ)`` to reach ``duration_s`` from now, continuing
                with ``end_velocity`` (body frame).

        Returns:
            The stitch report (accepted twist, whether it was clamped, transition duration).

        Raises:
            QuadGaitError: NaN / inf, wrong shapes, or both or neither of velocity and pose;
                the walker's state is then unchanged.
        """
        if (velocity is None) == (pose is None):
            raise QuadGaitError(
                "request takes exactly one of velocity=(vx, vy, omega) or pose=(x, y, theta)"
            )
        if velocity is not None:
            return self._request_twist(velocity)
        if duration_s is None:
            raise QuadGaitError("a pose request needs duration_s, the time to reach it")
        self._requested = None
        return self._path.request_pose(self._t, pose, duration_s, end_velocity)  # type: ignore[arg-type]

    def _request_twist(
        self, velocity: npt.ArrayLike, scale: float | None = None, replan: bool = False
    ) -> StitchReport:
        """Stitches a twist scaled to the gait; ``replan``: the walker re-plans an earlier
        request for a new gait (a stitch, but not a new clamped request)."""
        twist, clamped = self._path.clamp_velocity(velocity)
        if scale is None:
            scale = self.gait_speed_scale(twist)
        count = self._path.clamp_count
        report = self._path.request_velocity(self._t, twist * scale)
        self._requested = twist
        if clamped or scale < 1.0:
            report = dataclasses.replace(report, clamped=True)
        self._path.clamp_count = count + (report.clamped and not replan)
        return report

    def gait_speed_scale(self, twist: npt.ArrayLike) -> float:
        """The factor (<= 1) by which a body twist must shrink for the current gait to walk it.

        Each foot's stance velocity relative to the body is ``-(v + ω × n_i)`` at its neutral
        point ``n_i``. The air path must undo a stance of ``β T`` in ``(1 - β) T``; with the
        seed's two-segment Hermite path its peak relative speed is ``|u| (4 / (3 (1 - β)) - 1)``,
        which must stay within ``swing_speed_margin`` of what the servos allow in that direction
        at the neutral stance; and half a stance must stay within ``max_reach_m``. Scaling the
        whole twist keeps the requested arc. β near 1 (standing) gives 0: a robot whose feet do
        not lift cannot move.
        """
        vx, vy, w = (float(v) for v in np.asarray(twist, dtype=np.float64).reshape(3))
        if vx == 0.0 and vy == 0.0 and w == 0.0:
            return 1.0
        p, cfg = self.params, self.config
        swing = 1.0 - p.beta
        if swing < cfg.min_swing_fraction:
            return 0.0
        peak = 4.0 / (3.0 * swing) - 1.0
        stance_s = p.beta * p.cycle_time_s
        scale = 1.0
        for (nx, ny), rates_x, rates_y in zip(
            self._stance_neutral, *self._stance_rates, strict=True
        ):
            ux, uy = vx - w * ny, vy + w * nx
            speed = math.hypot(ux, uy)
            if speed < 1e-12:
                continue
            dx, dy = ux / speed, uy / speed
            # Joint rates per m/s of foot speed in this direction, over each servo's limit.
            load = max(abs(a * dx + b * dy) for a, b in zip(rates_x, rates_y, strict=True))
            if load > 1e-9:  # zero only where the neutral point is out of reach (the IK clamps)
                scale = min(scale, cfg.swing_speed_margin / (load * speed * peak))
            scale = min(scale, 2.0 * cfg.max_reach_m / (speed * stance_s))
        return scale

    def _update_stance_model(self) -> None:
        """Joint rates per unit foot velocity at the neutral stance, for `gait_speed_scale`.

        The columns of the inverse leg Jacobians for body-level x and y, by central differences
        of the per-tick kernel's IK (the same transform of height and pitch as a tick).
        """
        p = self.params
        feet = np.zeros((N_LEGS, 3))
        feet[:, :2] = p.neutral_b()
        neutral = [(float(a), float(b)) for a, b in feet[:, :2]]
        if (
            neutral == self._stance_neutral
            and (p.body_height_m, p.body_pitch_rad) == self._stance_pose
        ):
            return
        lift = self.robot.paw_radius - p.body_height_m
        buf, prev, zeros = np.empty(OUT_SIZE), np.zeros(12), np.zeros(12)
        h = 1e-6
        columns = []
        for axis in (0, 1):
            q_pm = []
            for sign in (1.0, -1.0):
                moved = feet.copy()
                moved[:, axis] += sign * h
                tick_kernel(moved, (0.0,) * 6, 0.0, 0.0, lift, p.body_pitch_rad, (0.0,) * 4,
                            self._leg_constants, prev, zeros, False, buf)  # fmt: skip
                q_pm.append(buf[:12].copy())
            rates = (q_pm[0] - q_pm[1]) / (2.0 * h) / self._leg_speed_max
            columns.append(
                [tuple(float(v) for v in rates[3 * i : 3 * i + 3]) for i in range(N_LEGS)]
            )
        self._stance_rates = columns
        self._stance_neutral = neutral
        self._stance_pose = (p.body_height_m, p.body_pitch_rad)

    def max_velocity(self) -> FloatArray:
        """(3,) the largest ``(vx, vy, ω)`` the current gait walks, each on its own, m/s, rad/s."""
        limits = np.array(self.config.path.max_velocity)
        return np.array(
            [limits[i] * self.gait_speed_scale(np.eye(3)[i] * limits[i]) for i in range(3)]
        )

    def set_params(self, params: GaitParams) -> None:
        """New gait parameters from now.

        β, cycle time, body height, pitch and sway are interpolated linearly over
        ``config.param_transition_s``; phase offsets over ``config.pattern_transition_cycles``
        cycles; the rest replace at once and take effect at each leg's next lift-off.
        """
        self._check_params(params)
        if params == self.params:
            return
        cfg = self.config
        t = self._t
        span = cfg.param_transition_s
        cycles = cfg.pattern_transition_cycles * max(params.cycle_time_s, self._clock.cycle_time(t))
        self._clock.set_timing(params.beta, params.cycle_time_s, params.phase_offsets, span, cycles)
        self._height.retarget(t, params.body_height_m, span)
        self._pitch.retarget(t, params.body_pitch_rad, span)
        self._sway.retarget(t, params.sway_m, span)
        self._neutral_dirs = self._unit_neutrals(params)
        self.params = params
        self._update_stance_model()
        if self._requested is not None:
            # The new gait may walk the last request faster or slower: re-plan toward it.
            scale = self.gait_speed_scale(self._requested)
            target = (self._requested * scale).tolist()
            now = self._path.target_twist_b.tolist()
            if any(abs(a - b) > 1e-12 for a, b in zip(target, now, strict=True)):
                self._request_twist(self._requested, scale, replan=True)

    @staticmethod
    def _unit_neutrals(params: GaitParams) -> list[tuple[float, float]]:
        out = []
        for x, y in params.neutral_b().tolist():
            norm = math.hypot(x, y)
            out.append((x / norm, y / norm))
        return out

    @staticmethod
    def _check_params(params: GaitParams) -> None:
        if not isinstance(params, GaitParams):
            raise ConfigError(f"params must be a GaitParams, got {type(params).__name__}")

    # ------------------------------------------------------------------ tick
    def tick(self, dt: float) -> WalkerOutput:
        """Advances the walker by ``dt`` seconds and returns the joint targets and plan."""
        if not (isinstance(dt, (float, int)) and math.isfinite(dt) and dt > 0.0):
            raise QuadGaitError(f"dt must be a finite number of seconds > 0, got {dt!r}")
        t = self._t + dt
        self._t = t
        clock = self._clock
        clock.advance(t)
        swing = 1.0 - clock.beta(t)
        psi = clock.leg_phases()
        legs = self._legs
        for i in range(N_LEGS):
            if legs.is_down[i]:
                cycle = math.floor(psi[i])
                if cycle > legs.cycle[i]:
                    legs.cycle[i] = cycle
                    if swing >= self.config.min_swing_fraction:
                        self._lift_off(i, psi[i] - cycle)
                continue
            # The air path runs on the time planned at lift-off: a β or cycle-time change in
            # mid-air never rushes a foot; it reshapes the stance and the next swings.
            u = legs.swing_fraction(i, t)
            if u >= 1.0:
                legs.touch_down(i)
                # A cycle boundary crossed in the air is not a second lift-off.
                legs.cycle[i] = max(legs.cycle[i], math.floor(psi[i]))
            else:
                legs.fly(i, u)
        return self._output(psi, dt)

    def _lift_off(self, i: int, frac: float) -> None:
        """Plans leg ``i``'s air path; ``frac`` is how far into its cycle it already is."""
        clock, p, t = self._clock, self.params, self._t
        beta_now = clock.beta(t)
        # Touchdown when the leg phase reaches 1 - β; β is evaluated where it will be then.
        dt1 = clock.time_to_cycles(1.0 - beta_now - frac)
        beta1 = clock.beta(t + dt1)
        dt1 = max(clock.time_to_cycles(1.0 - beta1 - frac), 1e-3)
        dt2 = clock.time_to_cycles(1.0 - beta1 + beta1 * p.neutral_phase - frac)
        t1, t2 = t + dt1, t + max(dt2, dt1)
        nx, ny = self._stance_neutral[i]
        omega = self._path.pose_velocity(t2)[5]
        neutral = (nx, ny * spread_factor(p.turn_spread, omega, self._omega_max))
        placement = place_foot(self._path, t1, t2, neutral, self.config.max_reach_m)
        if placement.clamped:
            self._clamped_placements += 1
        path = plan_air_path(
            self._legs.feet_w[i],
            placement.target_w,
            dt1,
            p.step_height_m,
            p.lift_velocity_mps,
            p.touchdown_velocity_mps,
        )
        self._legs.lift_off(i, path, t)

    def _output(self, psi: list[float], dt: float | None = None) -> WalkerOutput:
        # The per-tick hot path: the numbers go through one compiled kernel, into one buffer of
        # which each output field is a view (a fresh buffer per tick: outputs never alias).
        t = self._t
        pose_velocity = self._path.pose_velocity(t)
        shift_x, shift_y = self._support_shift(t, psi)
        height = self._height(t)
        pitch = self._pitch(t)
        limit = dt is not None and self._has_q
        if dt is not None and dt != self._step_dt:
            self._step_dt = dt
            self._step_max = self._leg_speed_max * (self.config.servo_speed_scale * dt)
        buf = np.empty(OUT_SIZE)
        clamped, limited, finite = tick_kernel(
            self._legs.feet_w,
            pose_velocity,
            shift_x,
            shift_y,
            self.robot.paw_radius - height,
            pitch,
            (psi[0], psi[1], psi[2], psi[3]),
            self._leg_constants,
            self._q,
            self._step_max,
            limit,
            buf,
        )
        if not finite:
            raise QuadGaitError(f"non-finite joint targets at t={t:.4f} s: {buf[:12].tolist()}")
        self._has_q = True
        self._clamped_ik += clamped
        self._rate_limited += limited
        self._last = WalkerOutput(
            t,
            buf[:12],
            buf[12:15],
            buf[15:18],
            buf[18:30].reshape(N_LEGS, 3),
            buf[36:48].reshape(N_LEGS, 3),
            np.array(self._legs.is_down),
            buf[32:36],
            buf[30:32],
            height,
            pitch,
            self.counters,
        )
        return self._last

    def _support_shift(self, t: float, psi: list[float]) -> tuple[float, float]:
        """Body-frame (x, y) shift of the trunk toward the support polygon, m.

        Each leg pushes the trunk away from its neutral point with a smooth bump centred on the
        middle of its swing (leg phases ``psi``), so the centre of mass moves into the triangle
        of the feet that stay down; for symmetric gaits (trot) the bumps of the paired legs
        cancel.
        """
        amp = self._sway(t)
        if amp == 0.0:
            return 0.0, 0.0
        centre = (1.0 - self._clock.beta(t)) / 2.0
        cos = math.cos
        sx = sy = 0.0
        for (nx, ny), phase in zip(self._neutral_dirs, psi, strict=True):
            bump = 0.5 + 0.5 * cos(_TWO_PI * (phase - centre))
            bump *= bump
            sx -= bump * nx
            sy -= bump * ny
        return amp * sx, amp * sy

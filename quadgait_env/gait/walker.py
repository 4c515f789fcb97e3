"""The `Walker` facade: the seed's walk engine as one object driven tick by tick.

    walker = Walker("ers210", GaitParams())
    walker.request(velocity=(0.1, 0.0, 0.3))   # stitched into the body path now
    out = walker.tick(0.008)                   # -> out.joint_targets (12,), LF RF LH RH

Per tick: advance the clock (β, cycle time, phase offsets interpolated); evaluate the body path;
let each leg's down/air state machine run (an air path planned at lift-off, its target from the
future body path and the spread of the turning rate); express the feet in the body frame
(height, pitch, sway); closed-form IK; and limit each joint target's change to the servo speed.
A tick in which no leg lifts off or lands runs compiled as a whole (`gait.steady_tick`).
The body path, clock and legs are the walker's own: callers ask the walker
(`planned_velocity`, `cycle_time_now`, `all_down`, `target_twist`, `on_stitch`).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import numpy.typing as npt

from quadgait_env.errors import ConfigError, QuadGaitError
from quadgait_env.frames import to_body_xy
from quadgait_env.gait._kernel import pack_leg_constants
from quadgait_env.gait.air_path import AirPath
from quadgait_env.gait.body_path import BodyPath, StitchReport
from quadgait_env.gait.change import GaitChange
from quadgait_env.gait.clock import GaitClock, SmoothRamp
from quadgait_env.gait.joint_targets import JointTargets
from quadgait_env.gait.kinematics import LegKinematics
from quadgait_env.gait.legs import Legs, LegsSnapshot, neutral_feet_w, start_cycles, start_phase
from quadgait_env.gait.params import GaitParams, check_params
from quadgait_env.gait.schedule import gait_in_force
from quadgait_env.gait.speed_limit import GaitSpeedLimit
from quadgait_env.gait.steady_tick import SteadyPlan
from quadgait_env.gait.sway import Sway
from quadgait_env.gait.swing import SwingPlanner
from quadgait_env.gait.walker_types import StitchEvent, WalkerConfig, WalkerCounters, WalkerOutput
from quadgait_env.robots import RobotDescription, get_robot

__all__ = ["StitchEvent", "Walker", "WalkerConfig", "WalkerCounters", "WalkerOutput"]

FloatArray = npt.NDArray[np.float64]


class Walker:
    """The walk engine of Bruce, Lenser and Veloso for one robot.

    Args:
        robot: a robot name (``"ers210"``) or description (its `servo_speed_max` is the rate
            limit of the joint targets).
        params: initial gait parameters, within the robot's bounds (`param_bounds`); default
            `GaitParams.for_robot`: the seed's crawl on the robot's neutral stance.
        config: engine settings (default `WalkerConfig.for_robot`).
    """

    def __init__(
        self,
        robot: str | RobotDescription = "ers210",
        params: GaitParams | None = None,
        config: WalkerConfig | None = None,
    ) -> None:
        self.robot = get_robot(robot) if isinstance(robot, str) else robot
        self.kinematics = LegKinematics(self.robot)
        self.config = config or WalkerConfig.for_robot(self.robot)
        if not isinstance(self.config, WalkerConfig):
            raise ConfigError(f"config must be a WalkerConfig, got {type(self.config).__name__}")
        #: Called with a `StitchEvent` for every request stitched into the body path (None: off).
        self.on_stitch: Callable[[StitchEvent], None] | None = None
        self._path = BodyPath(self.config.path)
        self._legs = Legs()
        self._leg_constants = pack_leg_constants(self.kinematics)
        self._speed_limit = GaitSpeedLimit(self.kinematics, self.config, self._leg_constants)
        self._swings = SwingPlanner(self._path, self._speed_limit, self.config, self._legs)
        self._changes = GaitChange(self._speed_limit, self.kinematics, self._leg_constants)
        self._targets = JointTargets(self.kinematics, self._leg_constants)
        self._steady = SteadyPlan(self.robot.paw_radius, self._leg_constants)
        #: The gait parameters as set; `params` are those in force (the schedule's β and cycle).
        self._base = params or GaitParams.for_robot(self.robot)
        self.reset(self._base)

    # ---------------------------------------------------------------- state
    def reset(
        self,
        params: GaitParams | None = None,
        pose: npt.ArrayLike = (0.0, 0.0, 0.0),
        t: float = 0.0,
    ) -> WalkerOutput:
        """Standing still on the neutral stance at ``pose``; returns the standing output."""
        if params is not None:
            check_params(params, self.robot)
            self._base = params
        self._steady.invalidate()
        self._speed_limit.update(self._base)
        # With the seed's schedule a robot with no request stands on all four feet (β = 1).
        self.params = p = gait_in_force(np.zeros(3), self._base, self._speed_limit, self.config)
        self._path.reset(t, pose)
        self._t = float(t)
        cfg, air = self.config, 1.0 - p.beta  # a leg due in the air lifts at once (lift_at_reset)
        air = air if cfg.lift_at_reset and air >= cfg.min_swing_fraction else 0.0
        phase = start_phase(p.phase_offsets, air, p.cycle_time_s, cfg.first_step_s)
        self._clock = GaitClock(p.beta, p.cycle_time_s, p.phase_offsets, t, phase)
        self._height = SmoothRamp(p.body_height_m, t)
        self._pitch = SmoothRamp(p.body_pitch_rad, t)
        self._sway = Sway(p, t)
        self._requested: FloatArray | None = None
        self._changes.reset()
        psi = self._clock.leg_phases()
        feet_w = neutral_feet_w(self._path.evaluate(t).tolist(), p.neutral_rows())
        self._legs.reset(feet_w, start_cycles(psi, air))
        self._stitches = self._clamped_requests = 0
        self._swings.clamped_placements = self._swings.replanned = 0
        self._targets.reset(cfg.ball_foot_rolling)
        return self._output(psi)

    @property
    def t(self) -> float:
        """The walker's time, s."""
        return self._t

    @property
    def base_params(self) -> GaitParams:
        """The gait parameters as set (`reset`, `set_params`); `params` are those in force,
        which the seed's schedule (``config.schedule``) retimes by the request."""
        return self._base

    @property
    def pending_params(self) -> GaitParams | None:
        """A change held back until the body path has slowed (``slow_down_before_change``)."""
        return None if self._changes.pending is None else self._changes.pending.params

    @property
    def last(self) -> WalkerOutput:
        """The output of the last tick (or of the reset)."""
        return self._last

    @property
    def counters(self) -> WalkerCounters:
        """Running totals since the last reset."""
        return WalkerCounters(
            stitches=self._stitches,
            clamped_requests=self._clamped_requests,
            clamped_ik=self._targets.clamped_ik,
            rate_limited=self._targets.rate_limited,
            clamped_placements=self._swings.clamped_placements,
            lift_offs=self._legs.lift_offs,
            touch_downs=self._legs.touch_downs,
            replanned_swings=self._swings.replanned,
        )

    def planned_velocity(self) -> FloatArray:
        """(3,) the body path's planned (vx, vy, ω) now, in the body frame, m/s and rad/s."""
        _, _, th, vx, vy, w = self._path.pose_velocity(self._t)
        return np.array([*to_body_xy(vx, vy, math.cos(th), math.sin(th)), w])

    def planned_state(self, nu: int = 0) -> FloatArray:
        """(3,) the body path now: pose (``nu=0``), odometry-frame velocity (1) or acceleration."""
        return self._path.evaluate(self._t, nu)

    def target_twist(self) -> FloatArray:
        """(3,) the body twist the path settles on after its current transition (body frame)."""
        return self._path.target_twist_b

    def cycle_time_now(self) -> float:
        """The cycle time in force now (its interpolation after `set_params` included), s."""
        return self._clock.cycle_time(self._t)

    def all_down(self) -> bool:
        """True when every foot is on the ground."""
        return self._legs.all_down()

    def legs_snapshot(self) -> LegsSnapshot:
        """A frozen copy of the legs' state machines (states, feet, air paths)."""
        return self._legs.snapshot()

    def touchdown_target(self, i: int) -> FloatArray:
        """(3,) m, odometry frame: where leg ``i``'s foot would be placed touching down now, on
        the body path as it is (a measure of how far a landed foot is from its placement)."""
        return self._swings.touchdown_target(self._clock, self.params, self._t, i)

    # -------------------------------------------------------------- commands
    def request(
        self,
        velocity: npt.ArrayLike | None = None,
        *,
        pose: npt.ArrayLike | None = None,
        duration_s: float | None = None,
        end_velocity: npt.ArrayLike = (0.0, 0.0, 0.0),
    ) -> StitchReport:
        """Stitches a request into the body path now; returns its `StitchReport`.

        Args:
            velocity: ``(vx, vy, ω)`` in the current body frame, m/s and rad/s; or
            pose: an odometry-frame ``(x, y, θ)`` to reach ``duration_s`` from now, continuing
                with ``end_velocity`` (body frame).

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
        path = self._path
        report = self._stitched(
            lambda: path.request_pose(self._t, pose, duration_s, end_velocity),  # type: ignore[arg-type]
            replan=False,
        )
        self._clamped_requests += report.clamped
        return report

    def _request_twist(
        self, velocity: npt.ArrayLike, scale: float | None = None, replan: bool = False
    ) -> StitchReport:
        """Stitches a twist scaled to the gait; ``replan``: the walker re-plans an earlier
        request for a new gait (a stitch, but not a new clamped request)."""
        twist, clamped = self._path.clamp_velocity(velocity)
        if not replan and self.config.schedule != "fixed":
            timed = gait_in_force(twist, self._base, self._speed_limit, self.config)
            if timed != self.params:  # (with retarget_swing the stitch below re-plans swings)
                self._retime(timed, not self.config.retarget_swing)
        if scale is None:
            scale = self.gait_speed_scale(twist)
        scaled = twist * scale
        report = self._stitched(lambda: self._path.request_velocity(self._t, scaled), replan)
        self._requested = twist
        if clamped or scale < 1.0 or report.clamped:
            report = StitchReport(report.t, report.velocity_b, True, report.duration_s)
            if not replan:
                self._clamped_requests += 1
        return report

    def _stitched(self, stitch: Callable[[], StitchReport], replan: bool) -> StitchReport:
        """Runs a body-path request, counts the stitch and reports it to `on_stitch`."""
        self._steady.invalidate()
        listener = self.on_stitch
        before = self._path.evaluate(self._t, 1) if listener is not None else None
        report = stitch()
        self._stitches += 1
        if self.config.retarget_swing:
            self._swings.replan(self._clock, self.params, self._t, True, request=not replan)
        if listener is not None and before is not None:
            after = self._path.evaluate(self._t, 1)
            listener(StitchEvent(self._t, self._path.evaluate(self._t), before, after, replan))
        return report

    def gait_speed_scale(self, twist: npt.ArrayLike) -> float:
        """The factor (<= 1) by which a body twist must shrink for the current gait to walk it
        (`quadgait_env.gait.speed_limit`); during a change with ``speed_up_after_change``, the
        slower of the gait's and the one before it (at the new gait's neutral stance); with a
        change held back (``slow_down_before_change``), the slower of the gait's and its."""
        return self._changes.scale(twist, self.params, twist)  # (a twist is its own request)

    def max_velocity(self) -> FloatArray:
        """(3,) the largest ``(vx, vy, ω)`` the current gait walks, each on its own, m/s, rad/s
        (with the seed's schedule: at its fastest cycle)."""
        cfg, params = self.config, self.params
        if cfg.schedule != "fixed":
            params = self._base.replace(cycle_time_s=cfg.schedule_cycle_time_s[0])
        return self._speed_limit.max_velocity(params)

    def set_params(self, params: GaitParams, settings: WalkerConfig | None = None) -> None:
        """New gait parameters from now (with ``settings``: the gait's walker settings too, as
        `set_settings` changes them).

        β and cycle time are interpolated linearly over ``config.param_transition_s``, body
        height, pitch and sway C¹ over it (`clock.SmoothRamp`; the sway's own β and phase
        offsets too, `sway.Sway`); phase offsets over ``config.pattern_transition_cycles``
        cycles; the rest replace at once and take effect at each leg's next lift-off. With
        ``config.slow_down_before_change`` a change to a gait that cannot walk the planned
        twist waits until the body path has slowed to it (`gait.change`, `pending_params`).
        """
        check_params(params, self.robot)
        self._steady.invalidate()
        config = self.config if settings is None else settings
        if config is not self.config and config != self.config:
            self.config.check_switch(config)  # (the walker unchanged when it raises)
        if self.config.slow_down_before_change:
            now, planned = (self._base, self.config), self.planned_velocity()
            if self._changes.hold(params, config, now, planned, self._request_now()):
                self._follow_gait()  # (at the slower speed of the change held back, or back)
                return
        self._change(params, config)

    def _request_now(self) -> FloatArray:
        """The twist last requested (zero before any, and after a pose request)."""
        return np.zeros(3) if self._requested is None else self._requested

    def _change(self, params: GaitParams, config: WalkerConfig) -> None:
        """The gait change of `set_params`, made now."""
        if config is not self.config:
            self.set_settings(config)
        self._base = params
        self._speed_limit.update(params)
        timed = gait_in_force(self._request_now(), params, self._speed_limit, config)
        if timed == self.params:
            return
        retarget = self.config.retarget_swing  # (then swings re-plan once, after the path)
        self._retime(timed, not retarget)
        if not self._follow_gait() and retarget:
            self._swings.replan(self._clock, timed, self._t, True)

    def set_settings(self, config: WalkerConfig) -> None:
        """A gait's walker settings (`GAIT_SETTINGS`; other changes raise `ConfigError`) from now:
        the speed limit at once, re-planning the request; the air path at each leg's next plan."""
        if config != self.config:  # (the check only for a change: it runs at every env reset)
            self.config.check_switch(config)
            self.config = config
            self._speed_limit.set_config(config, self._base)
            self._swings.set_config(config)
            self._follow_gait()

    def _follow_gait(self) -> bool:
        """Re-plans the last request if the gait now walks it faster or slower (True: it did)."""
        if self._requested is None:
            return False
        scale = self.gait_speed_scale(self._requested)
        target = (self._requested * scale).tolist()
        now = self._path.target_twist_b.tolist()
        if any(abs(a - b) > 1e-12 for a, b in zip(target, now, strict=True)):
            self._request_twist(self._requested, scale, replan=True)
            return True
        return False

    def _retime(self, params: GaitParams, replan_swings: bool = True) -> None:
        """Gait parameters in force from now, interpolated (`set_params`), no body-path re-plan;
        ``replan_swings``: re-time (and with retarget_swing re-plan) the swings now."""
        self._steady.invalidate()
        cfg = self.config
        t = self._t
        span = cfg.param_transition_s
        cycles = cfg.pattern_transition_cycles * max(params.cycle_time_s, self._clock.cycle_time(t))
        if cfg.speed_up_after_change:
            patterned = params.phase_offsets != self.params.phase_offsets
            self._changes.interpolated(self.params, t + max(span, cycles if patterned else 0.0))
        self._clock.set_timing(params.beta, params.cycle_time_s, params.phase_offsets, span, cycles)
        self._height.retarget(t, params.body_height_m, span)
        self._pitch.retarget(t, params.body_pitch_rad, span)
        self._sway.retarget(t, params, span, cycles)
        self.params = params
        if replan_swings:
            self._swings.replan(self._clock, params, t, cfg.retarget_swing)

    # ------------------------------------------------------------------ tick
    def tick(self, dt: float) -> WalkerOutput:
        """Advances the walker by ``dt`` seconds and returns the joint targets and plan."""
        if len(self.steady_ticks(dt, 1)):
            return self._last
        self._t = t = self._t + dt
        changes = self._changes
        if changes.through(t):  # (speed_up_after_change: the new gait's speed from now)
            self._follow_gait()
        clock = self._clock
        clock.advance(t)
        psi = clock.leg_phases()
        may_lift = 1.0 - clock.beta(t) >= self.config.min_swing_fraction
        self._legs.step(t, psi, may_lift, self._plan_swing)
        out = self._output(psi, dt)
        if changes.pending is not None:  # (slow_down_before_change: made after the tick, as
            ready = changes.ready(self.planned_velocity(), self._request_now())  # set_params)
            if ready is not None:
                self._change(ready.params, ready.config)
        return out

    def steady_ticks(self, dt: float, n: int) -> FloatArray:
        """Up to ``n`` ticks of ``dt`` compiled (`gait.steady_tick`), stopping before one with an
        event (`tick`'s): the (k, 12) joint targets of the k ticks run; `last` the k-th's output."""
        parts = (self._clock, self._sway, self._height, self._pitch, self._path, self._legs)
        self._t, self._last, targets = self._steady.run(
            parts, self._changes, (self._t, dt, n), self._targets, self.last, lambda: self.counters
        )
        return targets

    def _plan_swing(self, i: int, frac: float) -> AirPath:
        """Leg ``i``'s air path at lift-off; ``frac`` is how far into its cycle it already is."""
        return self._swings.plan(self._clock, self.params, self._t, i, frac)

    def _output(self, psi: list[float], dt: float | None = None) -> WalkerOutput:
        t = self._t
        self._last = self._targets.output(
            t,
            self._legs,
            self._path.pose_velocity(t),
            self._sway(t, self._clock.phase),
            self._height(t),
            self._pitch(t),
            psi,
            dt,
            self.config.land_at_servos,
            lambda: self.counters,
        )
        return self._last

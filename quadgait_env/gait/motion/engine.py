"""The seed's motion state system (§2.4): the engine that moves the robot along the motion graph.

    engine = MotionEngine(Walker())
    engine.request("walk", velocity=(0.05, 0.0, 0.0))
    out = engine.tick(0.008, accelerometer=(0.0, 0.0, 9.81))   # -> out.joint_targets, neck

Each tick: the G-sensor feeds the fall detector (a fall jumps straight to the fallen side's
state); the state's family handler moves along the graph as far as the state allows; the state
produces its targets (the walker, a keyframe player, or a hold); the servo rate limit is applied.

Every switch keeps the joint targets continuous: a keyframe motion starts from the targets of
the tick before; walking starts from the stand pose, which is the walker's own neutral stance;
and the engine limits each target's change per tick to the servo speed
(`RobotDescription.servo_step_max`), so no switch can ask for a jump the servos could not follow.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import numpy.typing as npt

from quadgait_env.constants import N_LEG_JOINTS
from quadgait_env.errors import ConfigError, QuadGaitError, as_vector
from quadgait_env.gait.motion.fall_detector import FallDetector
from quadgait_env.gait.motion.graph import (
    FALLEN_STATE,
    GETUP_STATE,
    GETUP_STATES,
    KICK_STATES,
    REQUESTABLE_STATES,
    WALKER_STATES,
    MotionState,
    as_state,
    shortest_route,
)
from quadgait_env.gait.motion.keyframes import Keyframe, KeyframeMotion, KeyframePlayer
from quadgait_env.gait.motion.library import default_motions
from quadgait_env.gait.motion.stop import StopSequence
from quadgait_env.gait.motion.types import MotionConfig, MotionCounters, MotionOutput
from quadgait_env.gait.params import GaitParams, check_params
from quadgait_env.gait.walker import Walker, WalkerOutput

__all__ = ["MotionEngine"]

FloatArray = npt.NDArray[np.float64]

S = MotionState
_FALLEN_STATES = tuple(FALLEN_STATE.values())


class MotionEngine:
    """The motion state machine around a `Walker`.

    Args:
        walker: the walk engine of the walk and turn states.
        config: engine settings; its ``motions`` default to `default_motions` for the
            walker's robot.
    """

    def __init__(self, walker: Walker, config: MotionConfig | None = None) -> None:
        if not isinstance(walker, Walker):
            raise ConfigError(f"walker must be a Walker, got {type(walker).__name__}")
        self.walker = walker
        cfg = config or MotionConfig()
        if not isinstance(cfg, MotionConfig):
            raise ConfigError(f"config must be a MotionConfig, got {type(cfg).__name__}")
        motions = {**default_motions(walker.robot.name), **dict(cfg.motions)}
        missing = [s.value for s in (*KICK_STATES, *GETUP_STATES) if s not in motions]
        if missing:
            raise ConfigError(f"no keyframe motion for state(s) {missing}")
        self.config = cfg
        self.motions: dict[MotionState, KeyframeMotion] = motions
        self.detector = FallDetector(cfg.detector)
        d = cfg.detector
        self._upright_wait_s = d.upright_hold_s + 3.0 * d.filter_tau_s + 0.1
        self._params = walker.params
        robot = walker.robot
        self._lower = np.concatenate([robot.leg_joint_lower, robot.neck_lower])
        self._upper = np.concatenate([robot.leg_joint_upper, robot.neck_upper])
        self._step_dt, self._step_max = 0.0, robot.servo_step_max(0.0)
        #: One handler per state family: moves along the graph; True if it switched.
        self._handlers: dict[MotionState, Callable[[MotionState, float], bool]] = {
            **dict.fromkeys(_FALLEN_STATES, self._while_fallen),
            **dict.fromkeys(KICK_STATES, self._while_kicking),
            **dict.fromkeys(GETUP_STATES, self._while_getting_up),
            **dict.fromkeys(WALKER_STATES, self._while_walking),
            S.STAND: self._while_standing,
        }
        self.reset()

    # ---------------------------------------------------------------- state
    def reset(self, params: GaitParams | None = None) -> MotionOutput:
        """Standing on the walker's neutral stance, target stand, detector upright, at time 0
        (as `Walker.reset`: an episode replays the same whatever ran before it)."""
        if params is not None:
            check_params(params)
            self._params = params
        self.walker.reset(self._params, t=0.0)
        self._stand_legs = self._stand_pose(self._params)
        self._stand_neck = np.array(self.config.stand_neck_rad, dtype=np.float64)
        self._q = np.concatenate([self._stand_legs, self._stand_neck])
        self._t = self.walker.t
        self.state = S.STAND
        self.target = S.STAND
        self._twist = np.zeros(3)
        self._player: KeyframePlayer | None = None
        self._stop: StopSequence | None = None
        self._walker_out: WalkerOutput | None = None
        self._fall_t = self._t
        self._counts = dict.fromkeys(MotionCounters._fields, 0)
        self.detector.reset()
        #: ``(time, state)`` of every switch since the reset.
        self.history: list[tuple[float, MotionState]] = [(self._t, S.STAND)]
        return self._output()

    def _stand_pose(self, params: GaitParams) -> FloatArray:
        """The stand pose: the walker's neutral stance without the crawl's sway."""
        w = self.walker
        out = w.reset(params.replace(sway_m=0.0), t=w.t)
        pose: FloatArray = out.joint_targets.copy()
        w.reset(params, t=w.t)
        return pose

    @property
    def t(self) -> float:
        """The engine's time, s."""
        return self._t

    @property
    def params(self) -> GaitParams:
        """The gait parameters of the walk and turn states."""
        return self._params

    @property
    def twist(self) -> FloatArray:
        """The requested (vx, vy, ω) of the walk / turn states."""
        return self._twist.copy()

    @property
    def stand_pose(self) -> FloatArray:
        """(15,) the stand pose's leg and neck targets, rad."""
        return np.concatenate([self._stand_legs, self._stand_neck])

    @property
    def counters(self) -> MotionCounters:
        """Running totals since the last reset."""
        return MotionCounters(**self._counts)

    @property
    def route(self) -> tuple[MotionState, ...]:
        """The states still to pass through to reach the target."""
        if self.state in _FALLEN_STATES or self.state in GETUP_STATES:
            return (*shortest_route(self.state, S.STAND), *shortest_route(S.STAND, self.target))
        return shortest_route(self.state, self.target)

    # ------------------------------------------------------------- commands
    def request(
        self, state: MotionState | str, velocity: npt.ArrayLike | None = None
    ) -> tuple[MotionState, ...]:
        """Asks for a target state; returns the route the engine will take to it.

        Args:
            state: one of `REQUESTABLE_STATES`.
            velocity: ``(vx, vy, ω)`` for walk (m/s, rad/s); for turn only ω is used. None
                keeps the last one.

        Raises:
            ConfigError: a state that cannot be requested (fallen and get-up states are
                entered by the fall detector only), or a bad velocity.
        """
        target = as_state(state)
        if target not in REQUESTABLE_STATES:
            raise ConfigError(
                f"motion state {target.value!r} cannot be requested; allowed: "
                f"{[s.value for s in REQUESTABLE_STATES]}"
            )
        if velocity is not None:
            self._twist = as_vector("velocity", velocity, 3, "(vx, vy, omega)")
        self.target = target
        if self.state in WALKER_STATES and target in WALKER_STATES:
            self._stitch()
        return self.route

    def set_params(self, params: GaitParams) -> None:
        """New gait parameters for the walk and turn states (applied now if walking)."""
        check_params(params)
        self._params = params
        if self.state in WALKER_STATES and self._stop is None:
            self.walker.set_params(params)

    def _walk_twist(self, state: MotionState) -> FloatArray:
        if state is S.TURN:
            return np.array([0.0, 0.0, self._twist[2]])
        return self._twist.copy()

    def _stitch(self) -> None:
        twist = self._walk_twist(self.target)
        if self.target is not self.state:
            self._switch(self.target)
        self._stop = None
        if self.walker.params != self._params:
            self.walker.set_params(self._params)
        self.walker.request(velocity=twist)

    # ------------------------------------------------------------------ tick
    def tick(self, dt: float, accelerometer: npt.ArrayLike | None = None) -> MotionOutput:
        """Advances by ``dt`` seconds; ``accelerometer`` (trunk frame, m/s²) feeds the fall
        detector (None: no reading this tick)."""
        if not (isinstance(dt, (float, int)) and math.isfinite(dt) and dt > 0.0):
            raise QuadGaitError(f"dt must be a finite number of seconds > 0, got {dt!r}")
        self._t += dt
        if accelerometer is not None and self.config.detect_falls:
            motion = self.motions.get(self.state)
            allowed = motion.max_tilt_deg if motion is not None else 0.0
            was = self.detector.fallen
            fallen = self.detector.update(accelerometer, dt, allowed)
            if fallen and not was and self.state not in GETUP_STATES:
                self._fall()
        for _ in range(4):  # a few instantaneous switches may chain in one tick
            if not self._handlers[self.state](self.state, self._t):
                break
        self._apply_rate_limit(self._targets(dt), dt)
        return self._output()

    def _apply_rate_limit(self, q_new: FloatArray, dt: float) -> None:
        if dt != self._step_dt:
            self._step_dt, self._step_max = dt, self.walker.robot.servo_step_max(dt)
        step = self._step_max
        change = q_new - self._q
        # (The walker limits its own targets to the same step: equal to the step is not over.)
        self._counts["rate_limited"] += int(np.count_nonzero(np.abs(change) > step * (1 + 1e-9)))
        self._q = np.clip(self._q + np.clip(change, -step, step), self._lower, self._upper)

    def _fall(self) -> None:
        side = self.detector.side
        assert side is not None
        self._counts["falls"] += 1
        self._fall_t = self._t
        self._switch(FALLEN_STATE[side])

    # ------------------------------------------------- one handler per family
    def _while_fallen(self, state: MotionState, t: float) -> bool:
        detector, cfg = self.detector, self.config
        side = detector.side
        if side is None:  # it came to rest upright after all
            self._switch(S.STAND)
            return True
        if FALLEN_STATE[side] is not state:  # still rolling: the side it lies on changed
            self._relabel(FALLEN_STATE[side])
        waited = t - self._fall_t
        if detector.still_s < cfg.fallen_settle_s and waited < cfg.fallen_wait_max_s:
            return False
        self._switch(GETUP_STATE[FALLEN_STATE[side]])
        return True

    def _while_kicking(self, state: MotionState, t: float) -> bool:
        assert self._player is not None
        if not self._player.done(t):
            return False
        self._counts["kicks"] += 1
        if self.target is state:
            self.target = S.STAND  # a kick is one shot: request it again for another
        self._switch(S.STAND)
        return True

    def _while_getting_up(self, state: MotionState, t: float) -> bool:
        assert self._player is not None
        if not self._player.done(t):
            return False
        detector = self.detector
        if detector.fallen and self.config.detect_falls:
            motion = self.motions[state]
            waited = t - self._player.end_time
            upright = detector.tilt_deg < detector.config.fall_tilt_deg
            if upright and not motion.ends_fallen and waited < self._upright_wait_s:
                return False  # upright again; the detector's hysteresis has yet to clear
            if not motion.ends_fallen:
                self._counts["getup_retries"] += 1
            side = detector.side
            assert side is not None
            self._fall_t = t
            self._switch(FALLEN_STATE[side])
            return True
        self._counts["recoveries"] += 1
        self._switch(S.STAND)
        return True

    def _while_standing(self, state: MotionState, t: float) -> bool:
        if state == self.target:
            return False
        # Leave only from the stand pose itself (the servo targets there, not on the way).
        blended = self._player is None or self._player.done(t)
        if not (blended and np.abs(self._q - self.stand_pose).max() < 1e-9):
            return False
        nxt = shortest_route(state, self.target)[0]
        if nxt in WALKER_STATES:
            self._start_walking(nxt)
        else:
            self._switch(nxt)
        return True

    def _while_walking(self, state: MotionState, t: float) -> bool:
        if state == self.target:
            return False
        if shortest_route(state, self.target)[0] in WALKER_STATES:
            self._stitch()
            return True
        if self._stop is None:
            self._stop = StopSequence(self.walker, self._params, t, self.config.stop_timeout_cycles)
            return False
        if not self._stop.step(t):
            return False
        self._stop = None
        self._switch(S.STAND)
        return True

    def _start_walking(self, state: MotionState) -> None:
        w = self.walker
        # The walker starts on the stand pose (no sway), then ramps in the gait's sway.
        w.reset(self._params.replace(sway_m=0.0), t=self._t)
        w.set_params(self._params)
        self._switch(state)
        self._stop = None
        w.request(velocity=self._walk_twist(state))

    def _relabel(self, state: MotionState) -> None:
        """A fallen state's side corrected while the robot still rolls (no new switch)."""
        self.state = state
        self.history[-1] = (self.history[-1][0], state)

    def _switch(self, state: MotionState) -> None:
        self._counts["switches"] += 1
        self.state = state
        self.history.append((self._t, state))
        self._walker_out = None
        motion = self.motions.get(state)
        # Standing blends to the stand pose, unless the targets are on it already (a kick or a
        # get-up that ended there: no blend left to play).
        if motion is None and state is S.STAND and np.abs(self._q - self.stand_pose).max() > 1e-9:
            motion = KeyframeMotion((Keyframe(self.config.stand_blend_s),))
        # Walking has no player; a fallen robot holds the targets of the moment (the servos
        # stiffen where the fall left them).
        self._player = (
            None
            if motion is None
            else KeyframePlayer(
                motion,
                self._t,
                self._q[:N_LEG_JOINTS].copy(),
                self._q[N_LEG_JOINTS:].copy(),
                self._stand_legs,
                self._stand_neck,
            )
        )

    def _targets(self, dt: float) -> FloatArray:
        if self.state in WALKER_STATES:
            out = self.walker.tick(dt)
            self._walker_out = out
            return np.concatenate([out.joint_targets, self._stand_neck])
        if self._player is not None:
            return self._player(self._t)
        return self._q.copy()

    def _output(self) -> MotionOutput:
        q = self._q
        return MotionOutput(
            self._t,
            self.state,
            q[:N_LEG_JOINTS].copy(),
            q[N_LEG_JOINTS:].copy(),
            self._walker_out,
            self.detector.fallen,
            self.detector.tilt_deg,
            self.counters,
        )

"""The seed's motion state system (§2.4): the robot's family of motions as a graph.

    engine = MotionEngine(Walker())
    engine.request("walk", velocity=(0.05, 0.0, 0.0))
    out = engine.tick(0.008, accelerometer=(0.0, 0.0, 9.81))   # -> out.joint_targets, neck

States: stand, walk and turn (the walker), head kicks left / right and the dive kick
(procedural keyframe motions), fallen on each side and the matching get-ups. The action
selection asks for a *target* state; the engine moves toward it only along the graph's edges,
by the shortest route (walk → head kick goes through stand). The one exception, as in the
seed, is a fall: the G-sensor (accelerometer) says which side the robot lies on and the engine
jumps straight to that side's fallen state, then its get-up, then stand, then back toward the
target that was requested before the fall.

Every switch keeps the joint targets continuous: a keyframe motion starts from the targets of
the tick before; walking starts from the stand pose, which is the walker's own neutral stance;
and the engine limits each target's change per tick to the servo speed, so no switch can ask
for a jump the servos could not follow in one tick.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from quadgait_env.constants import N_LEG_JOINTS
from quadgait_env.errors import ConfigError, QuadGaitError, as_vector, check_in_range
from quadgait_env.gait.params import GaitParams
from quadgait_env.gait.walker import Walker, WalkerOutput

__all__ = [
    "MOTION_GRAPH",
    "REQUESTABLE_STATES",
    "FallDetector",
    "FallDetectorConfig",
    "FallSide",
    "Keyframe",
    "KeyframeMotion",
    "KeyframePlayer",
    "MotionConfig",
    "MotionCounters",
    "MotionEngine",
    "MotionOutput",
    "MotionState",
    "shortest_route",
    "states_reachable_from",
]

FloatArray = npt.NDArray[np.float64]

_DEG = math.pi / 180.0


class MotionState(StrEnum):
    """The states of the motion graph."""

    STAND = "stand"
    WALK = "walk"
    TURN = "turn"
    HEAD_KICK_LEFT = "head_kick_left"
    HEAD_KICK_RIGHT = "head_kick_right"
    DIVE_KICK = "dive_kick"
    FALLEN_FRONT = "fallen_front"
    FALLEN_BACK = "fallen_back"
    FALLEN_LEFT = "fallen_left"
    FALLEN_RIGHT = "fallen_right"
    GETUP_FRONT = "getup_front"
    GETUP_BACK = "getup_back"
    GETUP_LEFT = "getup_left"
    GETUP_RIGHT = "getup_right"


class FallSide(StrEnum):
    """The side a fallen robot lies on, as the G-sensor tells it."""

    FRONT = "front"  # nose down
    BACK = "back"  # on its back (or sitting up on its tail)
    LEFT = "left"
    RIGHT = "right"


S = MotionState

#: The graph's edges: the states each state may go to next. A fall is the only way into a
#: fallen state (from any state), detected, not requested.
MOTION_GRAPH: Mapping[MotionState, tuple[MotionState, ...]] = {
    S.STAND: (S.WALK, S.TURN, S.HEAD_KICK_LEFT, S.HEAD_KICK_RIGHT, S.DIVE_KICK),
    S.WALK: (S.STAND, S.TURN),
    S.TURN: (S.STAND, S.WALK),
    S.HEAD_KICK_LEFT: (S.STAND,),
    S.HEAD_KICK_RIGHT: (S.STAND,),
    S.DIVE_KICK: (S.STAND,),
    S.FALLEN_FRONT: (S.GETUP_FRONT,),
    S.FALLEN_BACK: (S.GETUP_BACK,),
    S.FALLEN_LEFT: (S.GETUP_LEFT,),
    S.FALLEN_RIGHT: (S.GETUP_RIGHT,),
    S.GETUP_FRONT: (S.STAND,),
    S.GETUP_BACK: (S.STAND,),
    S.GETUP_LEFT: (S.STAND,),
    S.GETUP_RIGHT: (S.STAND,),
}

#: The states an action selection may ask for.
REQUESTABLE_STATES: tuple[MotionState, ...] = (
    S.STAND,
    S.WALK,
    S.TURN,
    S.HEAD_KICK_LEFT,
    S.HEAD_KICK_RIGHT,
    S.DIVE_KICK,
)

_FALLEN = {
    FallSide.FRONT: S.FALLEN_FRONT,
    FallSide.BACK: S.FALLEN_BACK,
    FallSide.LEFT: S.FALLEN_LEFT,
    FallSide.RIGHT: S.FALLEN_RIGHT,
}
_GETUP = {
    S.FALLEN_FRONT: S.GETUP_FRONT,
    S.FALLEN_BACK: S.GETUP_BACK,
    S.FALLEN_LEFT: S.GETUP_LEFT,
    S.FALLEN_RIGHT: S.GETUP_RIGHT,
}
_WALKER_STATES = (S.WALK, S.TURN)


def shortest_route(
    start: MotionState | str,
    goal: MotionState | str,
    graph: Mapping[MotionState, Sequence[MotionState]] = MOTION_GRAPH,
) -> tuple[MotionState, ...]:
    """The states after ``start`` on a shortest path to ``goal`` along the graph's edges.

    Returns ``()`` when ``start`` is ``goal``.

    Raises:
        ConfigError: an unknown state, or ``goal`` not reachable from ``start``.
    """
    a, b = _as_state(start), _as_state(goal)
    if a == b:
        return ()
    previous = _breadth_first(a, graph)
    if b not in previous:
        raise ConfigError(f"motion state {b.value!r} cannot be reached from {a.value!r}")
    route = [b]
    while previous[route[-1]] != a:
        route.append(previous[route[-1]])
    return tuple(reversed(route))


def states_reachable_from(
    state: MotionState | str,
    graph: Mapping[MotionState, Sequence[MotionState]] = MOTION_GRAPH,
) -> list[MotionState]:
    """Every state reachable from ``state`` along the graph's edges (itself excluded), in
    `MotionState` order."""
    start = _as_state(state)
    reachable = set(_breadth_first(start, graph)) - {start}
    return sorted(reachable, key=list(MotionState).index)


def _breadth_first(
    start: MotionState, graph: Mapping[MotionState, Sequence[MotionState]]
) -> dict[MotionState, MotionState]:
    """Each state reachable from ``start`` mapped to its predecessor on a shortest path."""
    previous: dict[MotionState, MotionState] = {}
    queue = deque([start])
    while queue:
        node = queue.popleft()
        for nxt in graph.get(node, ()):
            if nxt not in previous and nxt != start:
                previous[nxt] = node
                queue.append(nxt)
    return previous


def _as_state(value: MotionState | str) -> MotionState:
    try:
        return MotionState(value)
    except ValueError:
        raise ConfigError(
            f"unknown motion state {value!r}; allowed: {[s.value for s in MotionState]}"
        ) from None


# ------------------------------------------------------------------ keyframe motions
@dataclass(frozen=True)
class Keyframe:
    """One pose of a procedural motion, reached ``duration_s`` after the previous one.

    Attributes:
        duration_s: time from the previous pose (or from the pose at the motion's start).
        legs: (12,) leg joint targets, rad, `JOINT_NAMES` order; None: the stand pose.
        neck: (3,) neck tilt, pan, roll, rad; None: the stand pose's neck.
    """

    duration_s: float
    legs: FloatArray | None = None
    neck: FloatArray | None = None

    def __post_init__(self) -> None:
        check_in_range("keyframe duration_s", self.duration_s, 1e-3, 30.0)
        if self.legs is not None:
            object.__setattr__(self, "legs", as_vector("keyframe legs", self.legs, N_LEG_JOINTS))
        if self.neck is not None:
            object.__setattr__(self, "neck", as_vector("keyframe neck", self.neck, 3))

    @classmethod
    def degrees(
        cls,
        duration_s: float,
        legs: npt.ArrayLike | None = None,
        neck: npt.ArrayLike | None = None,
    ) -> Keyframe:
        """A keyframe from angles in degrees (legs as a (4, 3) table or 12 numbers)."""
        return cls(
            duration_s,
            None if legs is None else np.asarray(legs, dtype=np.float64).reshape(-1) * _DEG,
            None if neck is None else np.asarray(neck, dtype=np.float64).reshape(-1) * _DEG,
        )


@dataclass(frozen=True)
class KeyframeMotion:
    """A procedural motion: keyframes joined by minimum-jerk interpolation.

    Attributes:
        keyframes: the poses in order; the last one should be the stand pose (``legs=None``)
            for a motion that ends standing.
        max_tilt_deg: the trunk tilt the motion itself may reach: the fall detector does not
            fire below it while the motion runs (a dive kick tilts the trunk on purpose).
        ends_fallen: a get-up that hands over to another (the back's rolls the robot onto a
            side): ending fallen is its plan, not a failed attempt.
    """

    keyframes: tuple[Keyframe, ...]
    max_tilt_deg: float = 0.0
    ends_fallen: bool = False

    def __post_init__(self) -> None:
        if not self.keyframes:
            raise ConfigError("a keyframe motion needs at least one keyframe")
        check_in_range("max_tilt_deg", self.max_tilt_deg, 0.0, 180.0)

    @property
    def duration_s(self) -> float:
        """The whole motion's length, s."""
        return sum(k.duration_s for k in self.keyframes)


class KeyframePlayer:
    """Plays a `KeyframeMotion` from the pose the robot is in when it starts.

    Each segment moves from one pose to the next along ``s(u) = 10u³ − 15u⁴ + 6u⁵`` (zero
    velocity and acceleration at both ends, so the motion is C² and starts from rest at the
    current targets: entering it never jumps).
    """

    def __init__(
        self,
        motion: KeyframeMotion,
        t0: float,
        legs0: FloatArray,
        neck0: FloatArray,
        stand_legs: FloatArray,
        stand_neck: FloatArray,
    ) -> None:
        self.motion = motion
        self.t0 = float(t0)
        poses = [np.concatenate([legs0, neck0])]
        times = [self.t0]
        for k in motion.keyframes:
            legs = stand_legs if k.legs is None else k.legs
            neck = stand_neck if k.neck is None else k.neck
            poses.append(np.concatenate([legs, neck]))
            times.append(times[-1] + k.duration_s)
        self._poses = poses
        self._times = times

    @property
    def end_time(self) -> float:
        """When the last keyframe is reached, s."""
        return self._times[-1]

    def done(self, t: float) -> bool:
        """True once the last keyframe is reached."""
        return t >= self._times[-1] - 1e-9

    def __call__(self, t: float) -> FloatArray:
        """(15,) targets at ``t``: 12 leg joints, then the neck."""
        times = self._times
        if t >= times[-1]:
            return self._poses[-1].copy()
        if t <= times[0]:
            return self._poses[0].copy()
        i = int(np.searchsorted(times, t, side="right")) - 1
        u = (t - times[i]) / (times[i + 1] - times[i])
        s = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)
        a, b = self._poses[i], self._poses[i + 1]
        out: FloatArray = a + (b - a) * s
        return out


# ------------------------------------------------------------------ fall detection
@dataclass(frozen=True)
class FallDetectorConfig:
    """Settings of the G-sensor fall detector.

    The accelerometer's specific force is low-pass filtered (time constant ``filter_tau_s``)
    and its direction compared with the trunk's z axis: upright it reads +g along z. A fall is
    declared once the tilt stays above ``fall_tilt_deg`` for ``fall_hold_s``; it is over once
    the tilt stays below ``upright_tilt_deg`` for ``upright_hold_s`` (hysteresis: the kick's
    and the hard step's short tilts and shocks never add up to a fall).

    Attributes:
        filter_tau_s: accelerometer low-pass time constant, s.
        fall_tilt_deg: tilt that starts a fall, degrees.
        fall_hold_s: how long the tilt must stay above it, s.
        upright_tilt_deg: tilt under which the robot counts as upright again, degrees.
        upright_hold_s: how long it must stay under it, s.
        min_specific_force: readings weaker than this (m/s², free fall or a sensor fault) do
            not update the filter.
        rest_rate_radps: the up direction turning slower than this counts as at rest.
    """

    filter_tau_s: float = 0.04
    fall_tilt_deg: float = 50.0
    fall_hold_s: float = 0.06
    upright_tilt_deg: float = 25.0
    upright_hold_s: float = 0.2
    min_specific_force: float = 2.0
    rest_rate_radps: float = 0.3

    def __post_init__(self) -> None:
        check_in_range("filter_tau_s", self.filter_tau_s, 0.0, 5.0)
        check_in_range("rest_rate_radps", self.rest_rate_radps, 0.0, 100.0)
        check_in_range("fall_tilt_deg", self.fall_tilt_deg, 1.0, 179.0)
        check_in_range("fall_hold_s", self.fall_hold_s, 0.0, 5.0)
        check_in_range("upright_tilt_deg", self.upright_tilt_deg, 0.0, self.fall_tilt_deg)
        check_in_range("upright_hold_s", self.upright_hold_s, 0.0, 5.0)
        check_in_range("min_specific_force", self.min_specific_force, 0.0, 50.0)


class FallDetector:
    """Falls from the G-sensor: the gravity direction in the trunk frame, with hysteresis.

    Args:
        config: thresholds and filter.
    """

    def __init__(self, config: FallDetectorConfig | None = None) -> None:
        self.config = config or FallDetectorConfig()
        self.reset()

    def reset(self) -> None:
        """Upright, at rest."""
        self._up = np.array([0.0, 0.0, 1.0])
        self._still = 0.0
        self._over = 0.0
        self._under = 0.0
        #: True while a fall is declared.
        self.fallen = False
        #: The side the robot lies on (while fallen), else None.
        self.side: FallSide | None = None

    @property
    def up_b(self) -> FloatArray:
        """(3,) the filtered up direction in the trunk frame (unit)."""
        return self._up.copy()

    @property
    def still_s(self) -> float:
        """How long the filtered up direction has hardly moved (the robot at rest), s."""
        return self._still

    @property
    def tilt_deg(self) -> float:
        """Angle between the trunk's z axis and up, degrees (0 upright, 180 on its back)."""
        return math.degrees(math.acos(max(-1.0, min(1.0, float(self._up[2])))))

    def classify(self) -> FallSide:
        """The side the filtered up direction says the robot lies on."""
        ux, uy, uz = (float(v) for v in self._up)
        # Up along -x: nose down (front); +x: sitting on the tail, or -z: on the back (back);
        # up along -y: the left side is down (left); +y: right.
        scores = {
            FallSide.FRONT: -ux,
            FallSide.BACK: max(ux, -uz),
            FallSide.LEFT: -uy,
            FallSide.RIGHT: uy,
        }
        return max(scores, key=lambda k: scores[k])

    def update(
        self, accelerometer: npt.ArrayLike, dt: float, allowed_tilt_deg: float = 0.0
    ) -> bool:
        """Feeds one reading (trunk frame, m/s²); returns `fallen`.

        ``allowed_tilt_deg``: a tilt the current motion makes on purpose; a fall then needs the
        larger of it and ``fall_tilt_deg``.
        """
        cfg = self.config
        a = np.asarray(accelerometer, dtype=np.float64).reshape(-1)
        if a.shape != (3,) or not np.isfinite(a).all():
            raise QuadGaitError(f"accelerometer must be 3 finite numbers, got {a.tolist()}")
        norm = float(np.linalg.norm(a))
        if norm >= cfg.min_specific_force:
            alpha = 1.0 if cfg.filter_tau_s == 0.0 else 1.0 - math.exp(-dt / cfg.filter_tau_s)
            up = self._up + alpha * (a / norm - self._up)
            up /= max(float(np.linalg.norm(up)), 1e-12)
            rate = float(np.linalg.norm(up - self._up)) / dt
            self._still = self._still + dt if rate < cfg.rest_rate_radps else 0.0
            self._up = up
        tilt = self.tilt_deg
        threshold = max(cfg.fall_tilt_deg, allowed_tilt_deg)
        if not self.fallen:
            self._over = self._over + dt if tilt > threshold else 0.0
            if self._over >= cfg.fall_hold_s - 1e-12:
                self.fallen = True
                self._under = 0.0
        else:
            self._under = self._under + dt if tilt < cfg.upright_tilt_deg else 0.0
            if self._under >= cfg.upright_hold_s - 1e-12:
                self.fallen = False
                self._over = 0.0
        self.side = self.classify() if self.fallen else None
        return self.fallen


# ------------------------------------------------------------------ the engine
@dataclass(frozen=True)
class MotionConfig:
    """Settings of the motion engine.

    Attributes:
        motions: the keyframe motion of each procedural state (kicks and get-ups).
        detector: the fall detector's settings.
        stand_neck_rad: (3,) neck tilt, pan, roll while standing and walking.
        stand_blend_s: the blend from the walker's last targets to the stand pose.
        fallen_settle_s: a fallen robot waits until it has been at rest this long (the side it
            lies on known), servos holding, before its get-up starts...
        fallen_wait_max_s: ... but no longer than this after the fall.
        stop_timeout_cycles: walk → stand waits at most this many cycles for the feet to come
            back to the neutral stance.
        servo_speed_scale: joint targets change per tick by at most this times the servo
            speed limits.
        detect_falls: False turns the G-sensor's fall handling off.
    """

    motions: Mapping[MotionState, KeyframeMotion] = field(default_factory=dict)
    detector: FallDetectorConfig = field(default_factory=FallDetectorConfig)
    stand_neck_rad: tuple[float, float, float] = (0.0, 0.0, 0.0)
    stand_blend_s: float = 0.2
    fallen_settle_s: float = 0.1
    fallen_wait_max_s: float = 0.6
    stop_timeout_cycles: float = 3.0
    servo_speed_scale: float = 1.0
    detect_falls: bool = True

    def __post_init__(self) -> None:
        check_in_range("stand_blend_s", self.stand_blend_s, 1e-3, 10.0)
        check_in_range("fallen_settle_s", self.fallen_settle_s, 0.0, 10.0)
        check_in_range("fallen_wait_max_s", self.fallen_wait_max_s, 0.0, 30.0)
        check_in_range("stop_timeout_cycles", self.stop_timeout_cycles, 0.5, 100.0)
        check_in_range("servo_speed_scale", self.servo_speed_scale, 1e-3, 10.0)
        as_vector("stand_neck_rad", self.stand_neck_rad, 3)
        for state, motion in self.motions.items():
            _as_state(state)
            if not isinstance(motion, KeyframeMotion):
                raise ConfigError(
                    f"motion of {state!r} must be a KeyframeMotion, got {type(motion).__name__}"
                )


class MotionCounters(NamedTuple):
    """Running totals since `MotionEngine.reset`.

    Attributes:
        switches: state changes.
        falls: falls detected.
        recoveries: get-ups that ended standing.
        getup_retries: get-ups that ended still fallen (the engine tries again).
        kicks: kick motions completed.
        rate_limited: joint-ticks whose target change the engine limited to the servo speed.
    """

    switches: int = 0
    falls: int = 0
    recoveries: int = 0
    getup_retries: int = 0
    kicks: int = 0
    rate_limited: int = 0


class MotionOutput(NamedTuple):
    """What one tick of the motion engine produces.

    Attributes:
        t: time, s.
        state: the current state.
        joint_targets: (12,) leg joint targets, rad (LF, RF, LH, RH).
        neck_targets: (3,) neck tilt, pan, roll, rad.
        walker: the walker's output this tick (None outside walk and turn).
        fallen: the fall detector's verdict.
        tilt_deg: the filtered trunk tilt, degrees.
        counters: running totals.
    """

    t: float
    state: MotionState
    joint_targets: FloatArray
    neck_targets: FloatArray
    walker: WalkerOutput | None
    fallen: bool
    tilt_deg: float
    counters: MotionCounters


_KICKS = (S.HEAD_KICK_LEFT, S.HEAD_KICK_RIGHT, S.DIVE_KICK)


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
        from quadgait_env.gait.motion_library import default_motions

        motions = {**default_motions(walker.robot.name), **dict(cfg.motions)}
        missing = [s.value for s in (*_KICKS, *_GETUP.values()) if s not in motions]
        if missing:
            raise ConfigError(f"no keyframe motion for state(s) {missing}")
        self.config = cfg
        self.motions: dict[MotionState, KeyframeMotion] = motions
        self.detector = FallDetector(cfg.detector)
        d = cfg.detector
        self._upright_wait_s = d.upright_hold_s + 3.0 * d.filter_tau_s + 0.1
        self._params = walker.params
        self._speed = np.concatenate(
            [walker.robot.leg_joint_speed_max, walker.robot.neck_speed_max]
        )
        self._lower = np.concatenate([walker.robot.leg_joint_lower, walker.robot.neck_lower])
        self._upper = np.concatenate([walker.robot.leg_joint_upper, walker.robot.neck_upper])
        self.reset()

    # ---------------------------------------------------------------- state
    def reset(self, params: GaitParams | None = None) -> MotionOutput:
        """Standing on the walker's neutral stance, target stand, detector upright."""
        if params is not None:
            self.walker._check_params(params)
            self._params = params
        self._stand_legs = self._stand_pose(self._params)
        self._stand_neck = np.array(self.config.stand_neck_rad, dtype=np.float64)
        self._q = np.concatenate([self._stand_legs, self._stand_neck])
        self._t = self.walker.t
        self.state = S.STAND
        self.target = S.STAND
        self._twist = np.zeros(3)
        self._player: KeyframePlayer | None = None
        self._state_t0 = self._t
        self._stopping = False
        self._stop_t0 = 0.0
        self._stop_touchdowns = 0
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
    def counters(self) -> MotionCounters:
        """Running totals since the last reset."""
        return MotionCounters(**self._counts)

    @property
    def route(self) -> tuple[MotionState, ...]:
        """The states still to pass through to reach the target."""
        if self.state in _FALLEN.values() or self.state in _GETUP.values():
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
        target = _as_state(state)
        if target not in REQUESTABLE_STATES:
            raise ConfigError(
                f"motion state {target.value!r} cannot be requested; allowed: "
                f"{[s.value for s in REQUESTABLE_STATES]}"
            )
        if velocity is not None:
            self._twist = as_vector("velocity", velocity, 3, "(vx, vy, omega)")
        self.target = target
        if self.state in _WALKER_STATES and target in _WALKER_STATES:
            self._stitch()
        return self.route

    def set_params(self, params: GaitParams) -> None:
        """New gait parameters for the walk and turn states (applied now if walking)."""
        self.walker._check_params(params)
        self._params = params
        if self.state in _WALKER_STATES and not self._stopping:
            self.walker.set_params(params)

    def _walk_twist(self, state: MotionState) -> FloatArray:
        if state is S.TURN:
            return np.array([0.0, 0.0, self._twist[2]])
        return self._twist.copy()

    def _stitch(self) -> None:
        twist = self._walk_twist(self.target)
        if self.target is not self.state:
            self._switch(self.target)
        self._stopping = False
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
            if fallen and not was and self.state not in _GETUP.values():
                self._fall()
        self._advance()
        q_new = self._targets(dt)
        step = self._speed * (self.config.servo_speed_scale * dt)
        change = q_new - self._q
        delta = np.clip(change, -step, step)
        # (The walker limits its own targets to the same speed: equal to the step is not over.)
        self._counts["rate_limited"] += int(np.count_nonzero(np.abs(change) > step * (1 + 1e-9)))
        self._q = np.clip(self._q + delta, self._lower, self._upper)
        return self._output()

    def _fall(self) -> None:
        side = self.detector.side
        assert side is not None
        self._counts["falls"] += 1
        self._fall_t = self._t
        self._switch(_FALLEN[side])

    def _advance(self) -> None:
        """Moves along the graph as far as the current state allows this tick."""
        for _ in range(4):  # a few instantaneous switches may chain in one tick
            if not self._step_graph():
                return

    def _step_graph(self) -> bool:
        state, t = self.state, self._t
        if state in _FALLEN.values():
            detector, cfg = self.detector, self.config
            side = detector.side
            if side is None:  # it came to rest upright after all
                self._switch(S.STAND)
                return True
            if _FALLEN[side] is not state:  # still rolling: the side it lies on changed
                self._relabel(_FALLEN[side])
            waited = t - self._fall_t
            if detector.still_s < cfg.fallen_settle_s and waited < cfg.fallen_wait_max_s:
                return False
            self._switch(_GETUP[_FALLEN[side]])
            return True
        if state in _KICKS:
            assert self._player is not None
            if not self._player.done(t):
                return False
            self._counts["kicks"] += 1
            if self.target is state:
                self.target = S.STAND  # a kick is one shot: request it again for another
            self._switch(S.STAND)
            return True
        if state in _GETUP.values():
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
                self._switch(_FALLEN[side])
                return True
            self._counts["recoveries"] += 1
            self._switch(S.STAND)
            return True
        if state == self.target:
            return False
        nxt = shortest_route(state, self.target)[0]
        if state is S.STAND:
            # Leave only from the stand pose itself (the servo targets there, not on the way).
            stand = np.concatenate([self._stand_legs, self._stand_neck])
            blended = self._player is None or self._player.done(t)
            if not (blended and np.abs(self._q - stand).max() < 1e-9):
                return False
            if nxt in _WALKER_STATES:
                self._start_walking(nxt)
            else:
                self._switch(nxt)
            return True
        if state in _WALKER_STATES:
            if nxt in _WALKER_STATES:
                self._stitch()
                return True
            return self._stop_walking()
        return False

    def _start_walking(self, state: MotionState) -> None:
        w = self.walker
        # The walker starts on the stand pose (no sway), then ramps in the gait's sway.
        w.reset(self._params.replace(sway_m=0.0), t=self._t)
        w.set_params(self._params)
        self._switch(state)
        self._stopping = False
        w.request(velocity=self._walk_twist(state))

    def _stop_walking(self) -> bool:
        """Walk → stand as the seed stops: zero twist and no sway; once every foot has stepped
        back onto its neutral point, β goes to 1 (feet stay down); then stand."""
        w = self.walker
        if not self._stopping:
            self._stopping = True
            self._stop_t0 = self._t
            w.request(velocity=(0.0, 0.0, 0.0))
            w.set_params(self._params.replace(sway_m=0.0))
            self._stop_touchdowns = -1
            return False
        cycle = w.clock.cycle_time(w.t)
        timeout = self._t - self._stop_t0 > self.config.stop_timeout_cycles * cycle
        if self._stop_touchdowns < 0:
            speed = float(np.abs(w.body_path.state(w.t).velocity_b).max())
            if speed < 1e-4 or timeout:
                self._stop_touchdowns = w.counters.touch_downs
            return False
        if w.params.beta < 1.0:
            if w.counters.touch_downs - self._stop_touchdowns >= 4 or timeout:
                w.set_params(self._params.replace(sway_m=0.0, beta=1.0))
            return False
        if all(w.legs.is_down):
            self._stopping = False
            self._switch(S.STAND)
            return True
        return False

    def _relabel(self, state: MotionState) -> None:
        """A fallen state's side corrected while the robot still rolls (no new switch)."""
        self.state = state
        self.history[-1] = (self.history[-1][0], state)

    def _switch(self, state: MotionState) -> None:
        self._counts["switches"] += 1
        self.state = state
        self._state_t0 = self._t
        self.history.append((self._t, state))
        self._walker_out = None
        motion = self.motions.get(state)
        if motion is None and state is S.STAND:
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
        state = self.state
        if state in _WALKER_STATES:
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

"""The walker's settings, counters, per-tick output and stitch records."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass, field, fields
from typing import Any, NamedTuple

import numpy as np
import numpy.typing as npt

from quadgait_env.errors import ConfigError, as_pair, check_choice, check_in_range
from quadgait_env.gait.body_path import BodyPathLimits
from quadgait_env.robots import RobotDescription, get_robot
from quadgait_env.schema import check_keys, from_mapping

__all__ = [
    "AIR_PATHS",
    "GAIT_SETTINGS",
    "WALKER_SEARCH_BOUNDS",
    "WALKER_SEARCH_CHOICES",
    "StitchEvent",
    "WalkerConfig",
    "WalkerCounters",
    "WalkerOutput",
]

#: Air-path profiles (`WalkerConfig.air_path`).
AIR_PATHS = ("seed", "held")

#: The walker settings that belong to a gait (beside its parameters, as a preset's ``walker``)
#: and that a walking walker may change (`Walker.set_settings`): its speed limit's swing margin
#: (in force at once) and its air paths' profile and re-planning (from each leg's next lift-off
#: or re-plan). A gait library's entries carry them (`EnvConfig.gait_library`).
GAIT_SETTINGS = ("swing_speed_margin", "air_path", "retarget_swing", "retarget_until")

#: The walker settings a parameter search may vary beside the gait parameters
#: (`agents.config.SearchConfig.walker_fields`): (low, high) of the numeric ones, within what
#: `WalkerConfig` accepts and wide enough for any robot (the margin and the share are fractions
#: of the servos' speed) ...
WALKER_SEARCH_BOUNDS: dict[str, tuple[float, float]] = {
    "swing_speed_margin": (0.4, 1.6),
    "lift_servo_share": (0.05, 0.95),
    "retarget_until": (0.0, 1.0),
    "param_transition_s": (0.05, 1.5),
}
#: ... and the choices of the others.
WALKER_SEARCH_CHOICES: dict[str, tuple[Any, ...]] = {
    "air_path": AIR_PATHS,
    "retarget_swing": (False, True),
    "land_at_servos": (False, True),
}

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]


@dataclass(frozen=True)
class WalkerConfig:
    """Settings of the walk engine that are not gait parameters.

    Attributes:
        path: limits and order of the body path.
        param_transition_s: duration of the interpolation of β and cycle time (linear) and of
            body height, pitch and sway (C¹) after `Walker.set_params`.
        pattern_transition_cycles: a change of phase offsets (gait pattern) is interpolated over
            this many cycles (>= 1 keeps every leg's phase moving forward).
        max_reach_m: the farthest a placement may put a foot from its neutral point (body frame
            at touchdown).
        min_swing_fraction: when ``1 - β`` is below this, legs stay down (β = 1 is standing).
        schedule: ``"fixed"`` (default): β and cycle time are the gait parameters' own;
            ``"seed"``: the seed's schedule (§2.3, `quadgait_env.gait.schedule`) sets them by
            the request: the cycle time from ``schedule_cycle_time_s[1]`` for the slowest walk
            to ``schedule_cycle_time_s[0]`` for the fastest, β the gait's while walking and 1
            when stopped.
        schedule_cycle_time_s: (fastest, slowest) cycle time of the seed's schedule, s.
        ball_foot_rolling: keep each stance paw's *contact point* still instead of its centre:
            the planned centre moves as a ball of the paw's radius rolls with the calf's
            planned rotation (`_kernel.rolling_kernel`, inside the tick kernel), so that the
            ground, not the servos, decides where a rolling paw is. Off by default (the seed's
            and the ERS-210's: a 1.4 cm paw); on for the Go1's 2.3 cm paws, whose rolling
            otherwise moves the trunk by up to a tenth of a stride.
        swing_speed_margin: the gait speed limit (`Walker.gait_speed_scale`) keeps the air
            path's peak foot speed at this fraction of what the servos allow at the neutral
            stance (the rest is headroom for the lift and for poses away from neutral).
        air_path: ``"seed"`` (default): the seed's two cubic Hermite halves; ``"held"``: the
            same halves, apex and z with the horizontal foot speed held through the apex after
            a short ramp (`GaitParams.air_ramp`), a lower peak for the same stride
            (`gait.air_path`; the gait speed limit uses each profile's own peak).
        lift_servo_share: None (default): the air path lifts the foot as the gait asks and the
            gait speed limit counts its horizontal speed only; a fraction in [0.05, 0.95]: the
            walker plans within the servos (`gait.speed_limit`): the step height and the
            pickup / set-down speeds are scaled down so that the vertical motion alone takes at
            most this share of the servos' speed at the neutral stance, the sway's amplitude so
            that it takes at most half of what the lift leaves (`SWAY_SERVO_SHARE`), and the
            horizontal speed limit gets the rest of ``swing_speed_margin``, with the rates of
            the stance widened by a turn's spread; a request's re-target of a swing moves only
            as far as the servos follow in the time left.
        retarget_swing: re-plan each swing (up to ``retarget_until`` of it, default the whole)
            at every gait change and request: to the landing time and target the clock and body
            path give now, C¹ from where the foot is (`gait.swing`). On by default: under random
            and bang-bang requests for a simulated hour (`benchmarks/adversarial.py`) the crawl
            and the trot fell in 25 and 22 of about 130 episodes without it, in none with it;
            straight walks are the same either way. Off: a swing keeps the plan of its
            lift-off, re-timed only where it would land after its next lift-off.
        speed_up_after_change: while a gait change is interpolated (``param_transition_s``,
            or the pattern's cycles), walk requests no faster than the gait before it allowed
            (the slower of the two gaits' speed limits), and re-plan to the new gait's speed
            once the change is through: the legs walk the new gait before the body path asks
            its speed of them (a crawl switched to a trot on a fast request otherwise speeds
            up while its legs still crawl). Off by default: the path re-plans to the new
            gait's speed at once.
        slow_down_before_change: a gait change (`Walker.set_params`, with the gait's walker
            settings) to a gait that cannot walk the planned twist waits until the body path
            has slowed to what it walks: the request re-planned at its speed at once, the gait
            in force walking the path down to it (`gait.change`; `Walker.pending_params`).
            Without it, the new gait's legs walk the faster path until it has slowed (a slow
            trot taken at the end of a 0.25 m/s command tipped the ERS-210 within a second).
            Off by default: it is for deliberate switches; a gait changed at random every agent
            step has its slow gaits held back and replaced, and walks the fast ones
            (`benchmarks/adversarial.py`).
        lift_at_reset: at a reset (standing on the neutral stance) a leg whose phase lies in the
            first half of its air window is due in the air: when it is the only one it lifts
            off at the first tick, three feet staying down (the seed's crawl starts with LF at
            phase 0; a trot's diagonal pair, due together, waits for its next cycle either
            way: `legs.start_cycles`). Off: every leg waits for its next cycle, and such a
            leg stands through its missed swing and a whole stance, twice its usual reach
            behind neutral at a fast start (`crawl_fast` at full speed fell in 3 of 200 starts
            so, in none of 400 with it).
        land_at_servos: a foot that lands where the servo-rate limit held its swing back
            keeps the horizontal position its commanded joints reached, not the planned
            foothold (`gait.landing`): the stance foot of the commanded joints is then the
            no-slip foot. Off by default.
        first_step_s: with ``lift_at_reset``, at a reset whose legs due in the air wait for
            their next cycle (a trot's diagonal pair), the clock starts late enough in its
            cycle that the other legs lift off at most this long after the start
            (`legs.start_phase`; >= 0.01 s).
            Before it a trot stood on all four feet for half its cycle while the trunk sped
            up, and every ERS-210 trot of β 0.5-0.6 and a cycle of 0.8-1.3 s fell in 20 of 20
            starts at full speed; stepping within 0.2 s, none of 20 but those of 1.3 s at β
            up to 0.55 (`benchmarks/trot_starts.py`; 0.15 s also walks the β 0.55 one, 0.25 s
            fells the β 0.5 ones). The ERS-210's 0.2 s is half the cycle of its `trot` and
            `trot_fast` presets, which start as before (`record_trot_first` 24 ms sooner); the
            Go1's 0.25 s (`RobotDescription.walker_defaults`) keeps its trots' starts.
    """

    path: BodyPathLimits = field(default_factory=BodyPathLimits)
    param_transition_s: float = 0.4
    pattern_transition_cycles: float = 1.0
    max_reach_m: float = 0.065
    min_swing_fraction: float = 0.02
    swing_speed_margin: float = 0.8
    schedule: str = "fixed"
    schedule_cycle_time_s: tuple[float, float] = (1.2, 1.5)
    ball_foot_rolling: bool = False
    air_path: str = "seed"
    lift_servo_share: float | None = None
    retarget_swing: bool = True
    retarget_until: float = 1.0
    speed_up_after_change: bool = False
    slow_down_before_change: bool = False
    lift_at_reset: bool = True
    land_at_servos: bool = False
    first_step_s: float = 0.2

    def __post_init__(self) -> None:
        if not isinstance(self.path, BodyPathLimits):
            raise ConfigError(
                "path must be a mapping of body path limits (max_velocity, max_acceleration, "
                f"min_duration_s, order), got {self.path!r}"
            )
        check_in_range("param_transition_s", self.param_transition_s, 0.0, 10.0)
        check_in_range("pattern_transition_cycles", self.pattern_transition_cycles, 0.0, 10.0)
        check_in_range("max_reach_m", self.max_reach_m, 1e-3, 1.0)
        check_in_range("min_swing_fraction", self.min_swing_fraction, 0.0, 0.5)
        check_in_range("swing_speed_margin", self.swing_speed_margin, 0.05, 5.0)
        check_choice("walker schedule", self.schedule, ("fixed", "seed"))
        check_choice("air path", self.air_path, AIR_PATHS)
        for name in (
            "retarget_swing",
            "lift_at_reset",
            "land_at_servos",
            "speed_up_after_change",
            "slow_down_before_change",
            "ball_foot_rolling",
        ):
            if not isinstance(getattr(self, name), bool):
                raise ConfigError(f"{name} must be True or False, got {getattr(self, name)!r}")
        check_in_range("retarget_until", self.retarget_until, 0.0, 1.0)
        check_in_range("first_step_s", self.first_step_s, 0.01, 10.0)
        if self.lift_servo_share is not None:
            check_in_range("lift_servo_share", self.lift_servo_share, 0.05, 0.95)
        fastest, slowest = as_pair("schedule_cycle_time_s", self.schedule_cycle_time_s)
        check_in_range("schedule_cycle_time_s (fastest)", fastest, 0.3, 2.5)
        check_in_range("schedule_cycle_time_s (slowest)", slowest, fastest, 2.5)
        object.__setattr__(self, "schedule_cycle_time_s", (fastest, slowest))

    @classmethod
    def for_robot(
        cls, robot: str | RobotDescription, values: Mapping[str, Any] | None = None
    ) -> WalkerConfig:
        """The settings scaled to ``robot`` (`RobotDescription.walker_defaults`; the class
        defaults are the ERS-210's) with ``values`` over them (``path`` merged key by key)."""
        r = get_robot(robot) if isinstance(robot, str) else robot
        merged: dict[str, Any] = dict(r.walker_defaults)
        for key, value in (values or {}).items():
            base = merged.get(key)
            if key == "path" and isinstance(value, Mapping) and isinstance(base, Mapping):
                merged[key] = {**base, **value}
            else:
                merged[key] = value
        return cls.from_dict(merged)

    def check_switch(self, other: WalkerConfig) -> None:
        """Raises `ConfigError` unless ``other`` differs from these settings in `GAIT_SETTINGS`
        only (what a walker may change while walking), naming the fields that differ."""
        if not isinstance(other, WalkerConfig):
            raise ConfigError(f"walker settings must be a WalkerConfig, got {other!r}")
        fixed = [
            f.name
            for f in fields(self)
            if f.name not in GAIT_SETTINGS and getattr(self, f.name) != getattr(other, f.name)
        ]
        if fixed:
            raise ConfigError(
                f"a walking walker changes only its gait settings {list(GAIT_SETTINGS)}; "
                f"these differ too: {fixed}"
            )

    def updated(self, values: Mapping[str, Any]) -> WalkerConfig:
        """These settings with ``values`` over them (``path`` merged key by key), validated as
        `from_dict` validates."""
        check_keys("walker setting", values, [f.name for f in fields(self)])
        merged: dict[str, Any] = {f.name: getattr(self, f.name) for f in fields(self)}
        for key, value in values.items():
            if key == "path" and isinstance(value, Mapping):
                value = {**asdict(self.path), **value}
            merged[key] = value
        return WalkerConfig.from_dict(merged)

    @classmethod
    def from_dict(cls, values: Mapping[str, Any]) -> WalkerConfig:
        """Strict constructor from a mapping (`quadgait_env.schema.from_mapping`): unknown keys
        are rejected by name; ``path`` may be a mapping of `BodyPathLimits` fields."""
        return from_mapping(cls, values, "walker setting")


class WalkerCounters(NamedTuple):
    """Running totals since `Walker.reset`.

    Attributes:
        stitches: requests stitched into the body path.
        clamped_requests: requests clamped to the velocity limits.
        clamped_ik: leg-ticks whose IK target was outside the workspace or limits.
        rate_limited: joint-ticks whose target change was limited to the servo speed.
        clamped_placements: air targets pulled back by the reach limit.
        lift_offs, touch_downs: leg events.
        replanned_swings: swings re-planned mid-air (`gait.swing`).
    """

    stitches: int = 0
    clamped_requests: int = 0
    clamped_ik: int = 0
    rate_limited: int = 0
    clamped_placements: int = 0
    lift_offs: int = 0
    touch_downs: int = 0
    replanned_swings: int = 0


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


class StitchEvent(NamedTuple):
    """One request stitched into the body path (what `Walker.on_stitch` receives).

    Attributes:
        t: the stitch time, s.
        pose: (3,) the planned (x, y, θ) there, odometry frame.
        velocity_before: (3,) the planned odometry-frame velocity just before the stitch.
        velocity_after: (3,) ... and just after it (equal, the body path being C¹).
        replan: True when the walker re-planned an earlier request for a new gait.
    """

    t: float
    pose: FloatArray
    velocity_before: FloatArray
    velocity_after: FloatArray
    replan: bool

    @property
    def velocity_jump(self) -> float:
        """The largest change of a planned velocity component at the stitch (0 for C¹)."""
        return float(np.max(np.abs(self.velocity_after - self.velocity_before)))

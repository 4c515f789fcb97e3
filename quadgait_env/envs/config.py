"""Environment settings: the typed schema of every ``gym.make`` keyword argument.

Kept apart from the RL hyperparameters (those live in ``configs/`` with the agents). Every field
validates itself; an unknown keyword is rejected by name with the list of allowed ones.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

from quadgait_env.constants import GRAVITY
from quadgait_env.envs.commands import TRACK_COMMAND_KINDS, CommandRanges
from quadgait_env.envs.library import check_gait_library
from quadgait_env.envs.observations import ENTRY_BOUNDS
from quadgait_env.errors import ConfigError, check_choice, check_finite, check_in_range, is_number
from quadgait_env.gait.motion import ROBOTS_WITH_MOTIONS
from quadgait_env.gait.params import PARAM_BOUNDS, TUNABLE_FIELDS
from quadgait_env.gait.walker_types import WalkerConfig
from quadgait_env.robots import ROBOTS, get_robot
from quadgait_env.schema import check_keys

#: The fields `EnvConfig.walker_overrides` may set.
WALKER_SETTINGS = tuple(f.name for f in dataclasses.fields(WalkerConfig))

__all__ = ["TRACK_COMMAND_KINDS", "ActionMode", "CommandRanges", "EnvConfig", "TaskName"]


class ActionMode(StrEnum):
    """What the agent's action sets."""

    GAIT = "gait"  # the walker's gait parameters; the task's command drives the requests
    COMMAND = "command"  # body-twist requests (vx, vy, ω), stitched every step
    FULL = "full"  # both
    JOINTS = (
        "joints"  # the 12 leg joint targets directly (offsets from the neutral pose), no walker
    )


class TaskName(StrEnum):
    """The registered tasks."""

    SPEED = "speed"
    TRACK = "track"
    WAYPOINTS = "waypoints"
    KICK = "kick"


def _check_range(name: str, value: object, low: float, high: float) -> tuple[float, float] | None:
    """``value`` as a (low, high) range inside [``low``, ``high``], or None; else `ConfigError`."""
    if value is None:
        return None
    if not isinstance(value, tuple | list) or len(value) != 2:
        raise ConfigError(f"{name} must be (low, high) or None, got {value!r}")
    a, b = value
    check_in_range(f"{name} low", a, low, high)
    check_in_range(f"{name} high", b, low, high)
    if a > b:
        raise ConfigError(f"{name} must have low <= high, got {value!r}")
    return (float(a), float(b))


@dataclass(frozen=True)
class EnvConfig:
    """Settings of a `QuadGaitEnv`.

    Attributes:
        task: which task (`TaskName`).
        action_mode: what the action sets (`ActionMode`).
        robot: robot description name (`quadgait_env.robots.ROBOTS`: ``"ers210"``, ``"go1"``);
            the presets, parameter bounds, command ranges, fall band, reward scales and camera
            are the robot's. Motions (kicks, get-ups: the kick task, ``motion_requests``,
            ``recover``) exist only for the robots in `ROBOTS_WITH_MOTIONS`.
        preset: the hand-tuned walker set-up (`quadgait_env.presets`) that actions modulate.
        gait_overrides: gait parameters over the preset's (``{field: value}``, SI units; e.g. a
            search's best): the gait a residual action of 0 walks. The terrain's default
            height stays the preset's.
        walker_overrides: walker settings over the preset's (`WalkerConfig` fields, e.g.
            ``{"air_path": "held"}``; ``path`` merged key by key).
        servo_speed_scale: the robot's servo speed limits as a multiple of the recommended
            maxima (`RobotDescription.servo_speed_scale`: the walker, the motion engine and the
            simulated servos all move within them).
        agent_step_ticks: control ticks per agent step (1 tick = ``control_dt_s``; default 4 =
            32 ms, the AIBO's output buffer and sensor period: ~37 decisions per crawl cycle,
            many more than the seed's four transitions per cycle).
        decision: ``"fixed"`` (default): an agent step lasts ``agent_step_ticks``; ``"cycle"``:
            one gait cycle in force when the step starts (half a cycle for gaits that move their
            legs in pairs: trot, pace, bound), run as sub-steps of about ``agent_step_ticks``
            whose rewards are summed (a gait parameter acts over a cycle, so that is where a
            policy choosing gaits gets its signal).
        control_dt_s: the control tick, the walker's period (the AIBO's 8 ms motion frame).
        physics_dt_s: the physics step; ``control_dt_s`` must be a whole multiple of it.
        gait_fields: the gait parameters a ``gait`` / ``full`` action sets, in action order.
        gait_action: ``"residual"`` (default): a gait action is an offset from the preset in the
            normalised space (0 = the hand-tuned walker, ±1 = the whole width of the bounds,
            clipped to them), so a fresh policy starts from a gait that walks; ``"absolute"``:
            the action is the normalised parameter itself (black-box search uses this).
        pattern_action: add the gait pattern to a ``gait`` / ``full`` action: one continuous
            entry after the gait fields, -1 the crawl and +1 the trot, the lift-off phases
            blended between (`quadgait_env.envs.actions.blend_pattern`); the preset must walk
            one of those patterns or a blend.
        gait_library: instead of the gait fields, a ``gait`` / ``full`` action chooses one of
            these whole gaits: its gait entry is one number, binned over [-1, 1] into one bin
            per gait in order (like ``motion_requests``), and the walker changes to the chosen
            gait when the bin changes (smoothly, its pattern over a cycle). Each gait is a
            preset's name (its gait parameters; the walker settings stay the env preset's) or
            a mapping of gait parameters over the env's gait (``gait_overrides`` on the preset;
            ``pattern`` may name the phase offsets), e.g. a search's best ``params``; its
            ``walker`` entry, a mapping of the settings that belong to a gait
            (`quadgait_env.gait.GAIT_SETTINGS`: swing margin, air path, swing re-planning),
            over the env's walker settings while that gait is chosen (not with the motion
            state machine). At least
            two; not with ``pattern_action`` (each gait has its pattern). The ``gait_params``
            observation is then the chosen gait's ``gait_fields``, normalised. Empty (default):
            the gait fields are the action.
        joint_offset_rad: a ``joints`` action of ±1 moves a joint this far from neutral.
        reward_weights: overrides of the task's reward weights, by term name.
        command_ranges: overrides of the task's command ranges (over the robot's; `CommandRanges`'
            fields, e.g. ``{"hold_s": [5, 10]}``, or ``{"kinds": ["fast"]}`` for a Track program
            of fast commands only).
        obs_noise_std: standard deviation of Gaussian noise on the sensor observations.
        privileged_obs: include the measured trunk velocity (a simulation-only signal).
        observation_entries: the observation entries to keep (`quadgait_env.envs.observations`'
            names, kept in the table's order), e.g. ``["command", "gait_params"]`` for a gait
            policy that should act on the context only, not on the in-cycle sensor signals;
            None (default): every entry of the mode and task.
        settle_s: seconds of physics after a reset, standing, before the first step.
        reset_noise_rad: each leg joint of the starting stance is offset by a uniform draw in
            ±this (from the seeded generator), so that seeds give different episodes.
        motion_requests: add a discrete motion-request channel to the action: its last entry,
            binned into `MOTION_REQUESTS` (walk at 0); the motion state machine (kicks, turn in
            place, stand) then runs the walker. Default for the kick task.
        recover: keep an episode running through a fall: the motion state machine detects it
            from the G-sensor and gets the robot up (the fall term is charged once per fall)
            instead of terminating the episode. Default for the kick task.
        terrain: the ground (`quadgait_env.envs.terrain.TERRAINS`): ``"flat"`` (default),
            ``"rough"`` (bumps redrawn from each episode's seed), ``"slope"``, ``"steps"``.
        terrain_height_m: the bumps' highest point, the slope's top, each stair's rise, m
            (None: a third of the preset's step height, what the walker lifts its feet by; at
            most half the robot's highest body height).
        terrain_height_range: (low, high): instead of ``terrain_height_m``, the height scale
            drawn at each reset from the episode's seed (a low of 0 allows nearly flat
            episodes): the ground is then a context of the episode, read with ``terrain_obs``.
        terrain_obs: add the observation entries ``terrain_heights``, the ground's height under
            each paw and ahead of it (`quadgait_env.envs.terrain.terrain_samples`), and
            ``terrain_scan``, around the trunk (`quadgait_env.envs.terrain.terrain_scan`), and
            ``terrain_seen``, the largest absolute ``terrain_heights`` sample so far in the
            episode (the ground's memory: how rough it has been, for a memoryless policy).
        slope_grade: rise over run of the ``"slope"`` ground.
        friction_range: (low, high) paw and floor friction drawn at each reset (None: the
            model's 1.0).
        payload_kg_range: (low, high) mass added to the trunk at each reset, kg ...
        payload_mass_fraction_range: ... or as fractions of the robot's total mass (one set of
            kwargs for every robot; not both).
        servo_speed_scale_range: (low, high) the simulated servos' speed as a multiple of the
            robot's, drawn at each reset (the walker plans with the nominal speed).
        trunk_mass_scale_range: (low, high) the trunk's own mass and inertia as a multiple of
            the model's, drawn at each reset (``[0.9, 1.1]``: ±10 %), before any payload.
        push_interval_s: a push every this many seconds (None: no pushes) ...
        push_force_n: ... of this horizontal force on the trunk, in a random direction, for one
            agent step ...
        push_force_body_weights: ... or of this many times the robot's weight (not both).
        width, height: rendered frame size, pixels.
    """

    task: TaskName = TaskName.SPEED
    action_mode: ActionMode = ActionMode.GAIT
    robot: str = "ers210"
    preset: str = "crawl"
    gait_overrides: Mapping[str, float] = field(default_factory=dict)
    walker_overrides: Mapping[str, Any] = field(default_factory=dict)
    servo_speed_scale: float = 1.0
    agent_step_ticks: int = 4
    decision: str = "fixed"
    control_dt_s: float = 0.008
    physics_dt_s: float = 0.002
    gait_fields: tuple[str, ...] = TUNABLE_FIELDS
    gait_action: str = "residual"
    pattern_action: bool = False
    gait_library: tuple[str | Mapping[str, Any], ...] = ()
    joint_offset_rad: float = 0.6
    reward_weights: Mapping[str, float] = field(default_factory=dict)
    command_ranges: CommandRanges | Mapping[str, Any] | None = None
    obs_noise_std: float = 0.0
    privileged_obs: bool = True
    observation_entries: tuple[str, ...] | None = None
    settle_s: float = 0.3
    reset_noise_rad: float = 0.02
    motion_requests: bool | None = None
    recover: bool | None = None
    terrain: str = "flat"
    terrain_height_m: float | None = None
    terrain_height_range: tuple[float, float] | None = None
    terrain_obs: bool = False
    slope_grade: float = 0.05
    friction_range: tuple[float, float] | None = None
    payload_kg_range: tuple[float, float] | None = None
    payload_mass_fraction_range: tuple[float, float] | None = None
    servo_speed_scale_range: tuple[float, float] | None = None
    trunk_mass_scale_range: tuple[float, float] | None = None
    push_interval_s: float | None = None
    push_force_n: float = 0.0
    push_force_body_weights: float = 0.0
    width: int = 480
    height: int = 480

    def __post_init__(self) -> None:
        check_choice("robot", self.robot, ROBOTS)
        for name, enum in (("task", TaskName), ("action_mode", ActionMode)):
            value = getattr(self, name)
            check_choice(name, value, [e.value for e in enum])
            object.__setattr__(self, name, enum(value))
        if isinstance(self.agent_step_ticks, bool) or not isinstance(self.agent_step_ticks, int):
            raise ConfigError(
                f"agent_step_ticks must be a whole number of ticks, got {self.agent_step_ticks!r}"
            )
        check_in_range("agent_step_ticks", self.agent_step_ticks, 1, 1000)
        check_choice("decision", self.decision, ("fixed", "cycle"))
        check_in_range("control_dt_s", self.control_dt_s, 1e-4, 0.1)
        check_in_range("physics_dt_s", self.physics_dt_s, 1e-4, 0.02)
        ratio = self.control_dt_s / self.physics_dt_s
        if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
            raise ConfigError(
                f"control_dt_s ({self.control_dt_s}) must be a whole multiple of "
                f"physics_dt_s ({self.physics_dt_s})"
            )
        given: Any = self.gait_fields
        if isinstance(given, str) or not isinstance(given, tuple | list) or not given:
            raise ConfigError(
                f"gait_fields must be a non-empty list of gait parameter names, got {given!r}; "
                f"allowed names: {', '.join(PARAM_BOUNDS)}"
            )
        fields = tuple(given)
        for name in fields:
            check_choice("gait field", name, PARAM_BOUNDS)
        if len(set(fields)) != len(fields):
            raise ConfigError(f"gait_fields has duplicates: {fields}")
        object.__setattr__(self, "gait_fields", fields)
        check_choice("gait_action", self.gait_action, ("residual", "absolute"))
        if not isinstance(self.pattern_action, bool):
            raise ConfigError(f"pattern_action must be True or False, got {self.pattern_action!r}")
        if self.pattern_action and self.action_mode not in (ActionMode.GAIT, ActionMode.FULL):
            raise ConfigError(
                "pattern_action needs a gait action (action_mode 'gait' or 'full'), got "
                f"action_mode {self.action_mode.value!r}"
            )
        library = check_gait_library(
            self.gait_library, self.action_mode.value, self.pattern_action, self.uses_motions
        )
        object.__setattr__(self, "gait_library", library)
        check_in_range("joint_offset_rad", self.joint_offset_rad, 0.0, 3.0)
        check_in_range("servo_speed_scale", self.servo_speed_scale, 1e-3, 10.0)
        check_in_range("obs_noise_std", self.obs_noise_std, 0.0, 10.0)
        check_in_range("settle_s", self.settle_s, 0.0, 10.0)
        check_in_range("reset_noise_rad", self.reset_noise_rad, 0.0, 0.5)
        for name in ("width", "height"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or not 16 <= value <= 4096:
                raise ConfigError(
                    f"{name} must be a whole number of pixels in [16, 4096], got {value!r}"
                )
        if not isinstance(self.reward_weights, Mapping):
            raise ConfigError(
                f"reward_weights must map term names to weights, got {self.reward_weights!r}"
            )
        weights: Mapping[str, Any] = self.reward_weights
        for name, weight in weights.items():
            if not is_number(weight):
                raise ConfigError(f"reward_weights[{name!r}] must be a number, got {weight!r}")
            check_finite(f"reward_weights[{name!r}]", weight)
        if not isinstance(self.gait_overrides, Mapping):
            raise ConfigError(
                f"gait_overrides must map gait parameters to values, got {self.gait_overrides!r}"
            )
        for name, value in self.gait_overrides.items():
            check_choice("gait_overrides field", name, PARAM_BOUNDS)
            check_finite(f"gait_overrides[{name!r}]", value)
        check_keys("walker_overrides field", self.walker_overrides, WALKER_SETTINGS)
        ranges = CommandRanges.from_value(self.command_ranges, self.robot)
        object.__setattr__(self, "command_ranges", ranges)
        if not isinstance(self.privileged_obs, bool):
            raise ConfigError(f"privileged_obs must be True or False, got {self.privileged_obs!r}")
        if self.observation_entries is not None:
            names: Any = self.observation_entries
            if (
                isinstance(names, str)
                or not isinstance(names, tuple | list)
                or not names
                or len(set(names)) != len(names)
            ):
                raise ConfigError(
                    f"observation_entries must be distinct entry names or None, got {names!r}"
                )
            for name in names:
                check_choice("observation entry", name, ENTRY_BOUNDS)
            object.__setattr__(self, "observation_entries", tuple(names))
        check_choice("terrain", self.terrain, ("flat", "rough", "slope", "steps"))
        highest = 0.5 * get_robot(self.robot).gait_bounds["body_height_m"][1]
        if self.terrain_height_m is not None:
            check_in_range("terrain_height_m", self.terrain_height_m, 0.0, highest)
        if self.terrain_height_range is not None:
            drawn = _check_range("terrain_height_range", self.terrain_height_range, 0.0, highest)
            object.__setattr__(self, "terrain_height_range", drawn)
            if self.terrain == "flat" or self.terrain_height_m is not None:
                raise ConfigError(
                    "terrain_height_range needs a terrain other than 'flat' and no "
                    f"terrain_height_m, got terrain {self.terrain!r}, terrain_height_m "
                    f"{self.terrain_height_m!r}"
                )
        if not isinstance(self.terrain_obs, bool):
            raise ConfigError(f"terrain_obs must be True or False, got {self.terrain_obs!r}")
        check_in_range("slope_grade", self.slope_grade, 1e-3, 0.5)
        for name, low, high in (
            ("friction_range", 0.0, 5.0),
            ("payload_kg_range", 0.0, 50.0),
            ("payload_mass_fraction_range", 0.0, 1.0),
            ("servo_speed_scale_range", 1e-3, 10.0),
            ("trunk_mass_scale_range", 0.3, 3.0),
        ):
            object.__setattr__(self, name, _check_range(name, getattr(self, name), low, high))
        if self.push_interval_s is not None:
            check_in_range("push_interval_s", self.push_interval_s, 0.05, 1e4)
        check_in_range("push_force_n", self.push_force_n, 0.0, 1e4)
        check_in_range("push_force_body_weights", self.push_force_body_weights, 0.0, 20.0)
        for absolute, relative, given in (
            ("payload_kg_range", "payload_mass_fraction_range", self.payload_kg_range),
            ("push_force_n", "push_force_body_weights", self.push_force_n or None),
        ):
            if given is not None and getattr(self, relative):
                raise ConfigError(
                    f"give {absolute} (absolute) or {relative} (relative to the robot), not both"
                )
        kick = self.task is TaskName.KICK
        for name in ("motion_requests", "recover"):
            value = getattr(self, name)
            if value is None:
                object.__setattr__(self, name, kick)
            elif not isinstance(value, bool):
                raise ConfigError(f"{name} must be True or False, got {value!r}")
        if self.uses_motions and self.robot not in ROBOTS_WITH_MOTIONS:
            raise ConfigError(
                f"robot {self.robot!r} has no keyframe motions (kicks, get-ups), so the kick "
                f"task, motion_requests and recover need one of {list(ROBOTS_WITH_MOTIONS)}"
            )
        if self.action_mode is ActionMode.JOINTS and (self.motion_requests or self.recover):
            raise ConfigError(
                "motion_requests and recover need the walker's motion state machine; the "
                "'joints' action mode has none"
            )

    @property
    def agent_dt_s(self) -> float:
        """Length of one agent step, s."""
        return self.agent_step_ticks * self.control_dt_s

    @property
    def randomization_ranges(self) -> tuple[tuple[float, float] | None, ...]:
        """The ranges drawn at each reset, in `draw_randomization`'s order (None: not drawn)."""
        return (
            self.friction_range,
            self.payload_range_kg,
            self.servo_speed_scale_range,
            self.trunk_mass_scale_range,
        )

    @property
    def payload_range_kg(self) -> tuple[float, float] | None:
        """The payload range in kg: ``payload_kg_range``, or the fractions of the robot's mass."""
        fractions = self.payload_mass_fraction_range
        if fractions is None:
            return self.payload_kg_range
        mass = get_robot(self.robot).total_mass
        return (fractions[0] * mass, fractions[1] * mass)

    @property
    def push_newtons(self) -> float:
        """The push force in N: ``push_force_n``, or the body weights times the robot's weight."""
        if self.push_force_body_weights:
            return self.push_force_body_weights * get_robot(self.robot).total_mass * GRAVITY
        return self.push_force_n

    @property
    def uses_motions(self) -> bool:
        """True when the motion state machine runs the walker (requests, kicks, get-ups)."""
        return bool(self.motion_requests or self.recover)

    @property
    def uses_walker(self) -> bool:
        """False for the end-to-end ``joints`` baseline."""
        return self.action_mode is not ActionMode.JOINTS

    @classmethod
    def from_kwargs(cls, **kwargs: Any) -> EnvConfig:
        """From ``gym.make`` keyword arguments: an unknown one is rejected with the allowed list."""
        check_keys("keyword argument", kwargs, [f.name for f in dataclasses.fields(cls)])
        return cls(**kwargs)

"""`QuadGaitEnv`: the seed's walk engine as the low-level controller of a Gymnasium environment.

The env loop only, shaped like Gymnasium's Ant: check → decode → controller → tick loop →
measure → reward → observe. The simulated robot (`RobotSim`), the action layout
(`actions.py`), the controller (`controllers.py`: joints, walker or motion state machine), the
tick loop (`runner.ControlLoop`), the task (`tasks/`), observations and reward terms live apart.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np
import numpy.typing as npt
from gymnasium import spaces

from quadgait_env.constants import GRAVITY
from quadgait_env.envs.actions import MOTION_REQUESTS, ActionLayout
from quadgait_env.envs.config import ActionMode, CommandRanges, EnvConfig, TaskName
from quadgait_env.envs.controllers import (
    Controller,
    JointsController,
    MotionController,
    WalkerController,
)
from quadgait_env.envs.library import resolve_gait_library, resolve_library_settings
from quadgait_env.envs.observations import ObservationLayout
from quadgait_env.envs.randomization import (
    Nominal,
    Randomization,
    apply_randomization,
    draw_randomization,
)
from quadgait_env.envs.rewards import StepState, weighted_terms
from quadgait_env.envs.robot import RobotSim, SimOptions
from quadgait_env.envs.runner import ControlLoop
from quadgait_env.envs.tasks import Task, make_task
from quadgait_env.envs.terrain import Ground
from quadgait_env.errors import ConfigError, check_choice
from quadgait_env.frames import to_body_xy, wrap_angle
from quadgait_env.gait.motion import MotionEngine
from quadgait_env.gait.params import check_params
from quadgait_env.gait.walker import Walker
from quadgait_env.gl import check_window_display
from quadgait_env.presets import load_gait_presets
from quadgait_env.robots import ERS210, get_robot
from quadgait_env.robots.mjcf import MjcfOptions

__all__ = ["FALL_HEIGHT_M", "FALL_UPRIGHT", "MOTION_REQUESTS", "QuadGaitEnv"]

FloatArray = npt.NDArray[np.float64]

#: The episode ends on a fall: the trunk's z axis tilted past 60° (its z component below this)...
FALL_UPRIGHT = 0.5
#: ... or the trunk origin outside this band of heights above the floor, m (the ERS-210's;
#: every robot has its own, `EnvScales.fall_height_m`).
FALL_HEIGHT_M = ERS210.env.fall_height_m

_RENDER_CAMERA = {"type": 1, "elevation": -20.0, "azimuth": 135.0}
_SENSORS = (("accelerometer", 3), ("gyro", 3), ("joint_angles", 12), ("paw_contacts", 4))


class QuadGaitEnv(gym.Env[npt.NDArray[np.float32], npt.NDArray[np.float32]]):
    """A quadruped in MuJoCo (the ERS-210-like robot, or ``robot="go1"``) whose low-level
    controller is the seed's walker.

    Each agent step runs ``agent_step_ticks`` control ticks of 8 ms; each tick the controller
    (the walker, the motion state machine, or the joints baseline) writes the servo targets,
    then the physics runs its substeps.

    Action (``Box(-1, 1, float32)``; entries outside [-1, 1] are clipped, NaN / inf or a wrong
    shape raise `QuadGaitError`; the layout is `quadgait_env.envs.actions`):

    | mode | size | entries |
    |---|---|---|
    | ``gait`` | k | the ``gait_fields`` (default β, cycle time, step height, spread, body |
    |  |  | height, pitch) as offsets from the preset, normalised so that ±1 spans each |
    |  |  | field's `PARAM_BOUNDS` (``gait_action="absolute"``: the normalised values) |
    | ``command`` | 3 | (vx, vy, ω) residual on the task's command, ±1 = ± the walker's |
    |  |  | velocity limits, stitched every step |
    | ``full`` | k + 3 | the gait fields, then the request |
    | ``joints`` | 12 | leg joint targets as offsets from the neutral stance, |
    |  |  | ±1 = ± ``joint_offset_rad`` (no walker) |

    With ``motion_requests`` one more entry comes last: the motion state to go to, the value
    binned into `MOTION_REQUESTS` (kicks, walk, turn in place, stand; 0 = walk). The motion
    state machine routes the request along its graph. With ``recover`` a fall does not end the
    episode: the state machine detects it from the G-sensor and gets the robot up.

    Observation: see `quadgait_env.envs.observations` for the index table; the instance's
    ``observation_structure`` maps each entry to its indices.

    Reward: the task's named terms (``info["reward_<name>"]``, weighted; they sum exactly to the
    reward). Termination: a fall (`FALL_UPRIGHT`, `FALL_HEIGHT_M`; not with ``recover``) or the
    task accomplished; truncation: the registered ``max_episode_steps``.

    Attributes:
        model, data: the MuJoCo model and data (as Gymnasium's ``MujocoEnv`` names them).
        walker: the `Walker` (None in the ``joints`` mode, which has none).
        motion: the `MotionEngine` (with ``motion_requests`` / ``recover``), else None.
        on_substep: called with the `RobotSim` after every physics step (a measurement such as
            foot slip); None: off.

    Args:
        task: ``"speed"``, ``"track"``, ``"waypoints"`` or ``"kick"``.
        render_mode: None, ``"rgb_array"`` (headless: EGL, else OSMesa) or ``"human"``.
        **kwargs: the fields of `EnvConfig` (action_mode, agent_step_ticks, physics_dt_s,
            reward_weights, command_ranges, obs_noise_std, ...); an unknown one raises.
    """

    metadata: dict[str, Any] = {  # noqa: RUF012 (Gymnasium's attribute; set per instance)
        "render_modes": ["human", "rgb_array"],
        "render_fps": 31.25,
    }

    def __init__(self, task: str = "speed", render_mode: str | None = None, **kwargs: Any) -> None:
        self.config = cfg = EnvConfig.from_kwargs(task=task, **kwargs)
        if render_mode is not None:
            check_choice("render_mode", render_mode, self.metadata["render_modes"])
        if render_mode == "human":
            check_window_display()
        self.render_mode = render_mode
        robot = get_robot(cfg.robot).with_servo_speed_scale(cfg.servo_speed_scale)
        #: The robot's scales (fall band, reward scales, camera, terrain size).
        self.scales = robot.env
        presets = load_gait_presets(cfg.robot)
        check_choice("preset", cfg.preset, presets)
        preset = presets[cfg.preset]
        self.base_params = preset.params.replace(**dict(cfg.gait_overrides))
        check_params(self.base_params, robot)
        #: The floor: its kind, height scale (by default a third of the preset's step height)
        #: and this episode's height map.
        height = preset.params.step_height_m / 3.0
        if cfg.terrain_height_m is not None:
            height = cfg.terrain_height_m
        self.ground = Ground(
            cfg.terrain, robot, cfg.slope_grade, cfg.terrain_height_range or height
        )
        mjcf = MjcfOptions(
            timestep_s=cfg.physics_dt_s,
            ball=cfg.task is TaskName.KICK,
            **self.ground.mjcf_fields(),
        )
        self.sim = RobotSim(robot, SimOptions(mjcf=mjcf))
        self._nominal = Nominal.of(self.sim)
        #: This episode's draw of the randomised properties.
        self.randomization = Randomization()
        self.model, self.data = self.sim.model, self.sim.data
        walker_config = preset.walker.updated(cfg.walker_overrides)
        max_velocity = np.array(walker_config.path.max_velocity)
        library = resolve_gait_library(cfg.gait_library, self.base_params, presets, robot)
        settings = resolve_library_settings(cfg.gait_library, walker_config)
        self.actions = ActionLayout(cfg, self.base_params, max_velocity, library, settings)
        walker = Walker(robot, self.base_params, walker_config)
        self.walker: Walker | None = walker if cfg.uses_walker else None
        self.motion: MotionEngine | None = MotionEngine(walker) if cfg.uses_motions else None
        self.controller = self._controller(walker)
        self.loop: ControlLoop[Any] = ControlLoop(
            self.sim, self.controller, cfg.control_dt_s, cfg.settle_s
        )
        ranges = cfg.command_ranges
        assert isinstance(ranges, CommandRanges), "EnvConfig resolves the command ranges"
        self.task: Task = make_task(cfg.task, ranges, cfg.reward_weights, max_velocity, robot.env)
        self.task.prepare(self.sim)
        entries = [*_SENSORS, *self.controller.obs_entries, *self.task.obs_entries]
        if cfg.privileged_obs:
            entries.append(("trunk_velocity", 3))
        if cfg.terrain_obs:
            entries += [("terrain_heights", 8), ("terrain_scan", 8), ("terrain_seen", 1)]
        self.layout = ObservationLayout(entries, cfg.observation_entries)
        #: ``{entry: [indices]}``: the observation's index table.
        self.observation_structure = self.layout.structure()
        self.action_space = spaces.Box(-1.0, 1.0, (self.actions.size,), np.float32)
        self.observation_space = spaces.Box(
            self.layout.low.astype(np.float32),
            self.layout.high.astype(np.float32),
            dtype=np.float32,
        )
        self.metadata = {**self.metadata, "render_fps": 1.0 / cfg.agent_dt_s}
        self._renderer: Any = None
        self.on_substep: Callable[[RobotSim], None] | None = None
        self._episode_t = 0.0
        self._t0 = 0.0
        self._last_velocity = np.zeros(3)
        self._last_power = 0.0
        self._was_fallen = False
        self._next_push_t = math.inf
        self._terrain_seen = 0.0  # the largest |terrain sample| of the episode so far, m
        self._reward_keys = {name: f"reward_{name}" for name in self.task.terms}

    def _controller(self, walker: Walker) -> Controller:
        cfg = self.config
        gait_norm = self.actions.gait_origin
        gait_entry = cfg.action_mode in (ActionMode.GAIT, ActionMode.FULL)
        if self.motion is not None:
            return MotionController(self.motion, gait_norm, gait_entry)
        if self.walker is not None:
            return WalkerController(walker, gait_norm, gait_entry)
        stance = walker.reset().joint_targets.copy()
        robot = self.sim.robot
        return JointsController(
            stance, robot.leg_joint_lower, robot.leg_joint_upper, self.base_params.cycle_time_s
        )

    # ------------------------------------------------------------------- reset
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[npt.NDArray[np.float32], dict[str, Any]]:
        """A new episode: the robot standing on the preset's neutral stance, at rest."""
        super().reset(seed=seed)
        if options:
            raise ConfigError(f"reset takes no options, got {sorted(options)}")
        cfg = self.config
        noise = self.np_random.uniform(-cfg.reset_noise_rad, cfg.reset_noise_rad, 12)
        self.actions.reset()
        self._randomize()
        self.loop.reset_to_stance(self.base_params, noise)
        self._episode_t = 0.0
        self._t0 = self.sim.time
        self._last_velocity = np.zeros(3)
        self._last_power = 0.0
        self._was_fallen, self._terrain_seen = False, 0.0
        self.task.reset(self.sim, self.np_random)
        command = self.task.command(self.sim, 0.0)
        if self.config.action_mode is ActionMode.GAIT:
            self.controller.start(command)
        return self._observe(), self._info(command, None, {})

    # -------------------------------------------------------------------- step
    def step(
        self, action: npt.ArrayLike
    ) -> tuple[npt.NDArray[np.float32], float, bool, bool, dict[str, Any]]:
        """One agent step (with ``decision="cycle"`` one gait cycle, its reward summed over
        its sub-steps); out-of-range action entries are clipped to [-1, 1]."""
        cfg, sim, task = self.config, self.sim, self.task
        decoded = self.actions.decode(self.actions.check(action))
        command = task.command(sim, self._episode_t)
        self.controller.apply(decoded, command)
        terms: dict[str, float] = {}
        for k, ticks in enumerate(self._tick_plan()):
            if k > 0:  # the same action, the task's command of the moment
                command = task.command(sim, self._episode_t)
                self.controller.apply(dataclasses.replace(decoded, gait=None, walker=None), command)
            state = self._run(ticks, decoded.rate if k == 0 else 0.0)
            for name, value in weighted_terms(task.terms, task.weights, state, command).items():
                terms[name] = terms.get(name, 0.0) + value
            terminated = (state.fell and not cfg.recover) or task.success(sim)
            if terminated:
                break
        reward = 0.0
        for value in terms.values():
            reward += value
        info = self._info(command, state, terms)
        return self._observe(), float(reward), bool(terminated), False, info

    def _randomize(self) -> None:
        """This episode's ground and randomised properties, from its seed (nothing is drawn for
        what the config leaves off, so those episodes stay as they were)."""
        cfg, rng = self.config, self.np_random
        self.ground.redraw(self.model, rng)
        ranges = cfg.randomization_ranges
        if any(r is not None for r in ranges):
            self.randomization = draw_randomization(rng, *ranges)
            apply_randomization(self.sim, self._nominal, self.randomization)
        self._next_push_t = cfg.push_interval_s if cfg.push_interval_s is not None else math.inf

    def _tick_plan(self) -> list[int]:
        """Control ticks of each sub-step of this agent step: ``agent_step_ticks`` once, or
        (``decision="cycle"``) the gait cycle in force (half of it for a gait that moves its
        legs in pairs) cut into sub-steps of about ``agent_step_ticks``."""
        cfg = self.config
        if cfg.decision == "fixed":
            return [cfg.agent_step_ticks]
        walker = self.walker
        cycle = walker.cycle_time_now() if walker is not None else self.base_params.cycle_time_s
        params = walker.params if walker is not None else self.base_params
        if len({round(o, 6) for o in params.phase_offsets}) <= 2:
            cycle /= 2.0
        total = max(1, round(cycle / cfg.control_dt_s))
        parts = max(1, round(total / cfg.agent_step_ticks))
        return [total // parts + (1 if k < total % parts else 0) for k in range(parts)]

    def _run(self, ticks: int, action_rate: float) -> StepState:
        """Runs ``ticks`` control ticks; measures them and advances the task."""
        sim, cfg = self.sim, self.config
        start_w, start_yaw = sim.torso_position()[:2], sim.torso_yaw()
        pushed = self._episode_t >= self._next_push_t
        if pushed:
            angle = float(self.np_random.uniform(0.0, 2.0 * math.pi))
            force = cfg.push_newtons
            sim.push_trunk((force * math.cos(angle), force * math.sin(angle), 0.0))
            self._next_push_t += cfg.push_interval_s or math.inf
        power = self.loop.run_ticks(ticks, self.on_substep)
        if pushed:
            sim.push_trunk((0.0, 0.0, 0.0))
        dt = ticks * self.config.control_dt_s
        self._episode_t += dt
        state = self._measure(start_w, start_yaw, power, action_rate, dt)
        self.task.update(sim, state)
        return state

    def _measure(
        self, start_w: FloatArray, start_yaw: float, power: float, action_rate: float, dt: float
    ) -> StepState:
        sim = self.sim
        pos, yaw = sim.torso_position(), sim.torso_yaw()
        (x, y, z), (x0, y0) = pos.tolist(), start_w.tolist()
        vx, vy = to_body_xy((x - x0) / dt, (y - y0) / dt, math.cos(start_yaw), math.sin(start_yaw))
        velocity = np.array([vx, vy, wrap_angle(yaw - start_yaw) / dt])
        upright = sim.torso_upright()
        low, high = self.scales.fall_height_m
        fell = upright < FALL_UPRIGHT or not low < z < high
        if self.config.recover:
            # Recovering episodes run on: a fall counts once, on the step it happens.
            fell, self._was_fallen = fell and not self._was_fallen, fell
        self._last_velocity, self._last_power = velocity, power
        walker, t = self.walker, sim.time - self._t0
        cycle = walker.cycle_time_now() if walker is not None else self.base_params.cycle_time_s
        return StepState(
            t, dt, velocity, pos[:2], yaw, upright, z, power, bool(fell), action_rate, cycle
        )

    # ------------------------------------------------------------- observation
    def _observe(self) -> npt.NDArray[np.float32]:
        cfg, sim, t = self.config, self.sim, self._episode_t
        values: dict[str, FloatArray] = {
            "accelerometer": sim.accelerometer() / GRAVITY,
            "gyro": sim.gyro(),
            "joint_angles": sim.joint_angles(),
            "paw_contacts": sim.paw_contacts().astype(np.float64),
            **self.controller.observation(t),
            **self.task.observation(sim, t),
        }
        if cfg.privileged_obs:
            values["trunk_velocity"] = self._last_velocity
        if cfg.terrain_obs:
            trunk, heading = sim.torso_position()[:2], sim.torso_yaw()
            heights = self.ground.samples(sim.paw_positions()[:, :2], trunk, heading)
            self._terrain_seen = max(self._terrain_seen, float(np.max(np.abs(heights))))
            values["terrain_heights"], values["terrain_scan"] = (
                heights,
                self.ground.scan(trunk, heading),
            )
            values["terrain_seen"] = np.array([self._terrain_seen])
        obs = self.layout.assemble(values)
        if cfg.obs_noise_std > 0.0:
            s = self.layout.sensor_slice
            obs[s] += self.np_random.normal(0.0, cfg.obs_noise_std, s.stop - s.start)
        np.minimum(np.maximum(obs, self.layout.low, out=obs), self.layout.high, out=obs)  # (clip)
        return obs.astype(np.float32)

    def _info(
        self, command: FloatArray, state: StepState | None, terms: dict[str, float]
    ) -> dict[str, Any]:
        keys = self._reward_keys
        info: dict[str, Any] = {keys[name]: value for name, value in terms.items()}
        info["t"] = self._episode_t
        info["command"] = np.array(command, dtype=np.float64)
        info["trunk_velocity"] = self._last_velocity.copy()
        info["power_w"] = self._last_power
        info["fell"] = bool(state.fell) if state is not None else False
        info["success"] = self.task.success(self.sim)
        info.update(self.task.info(self.sim, self._episode_t))
        info.update(self.controller.info())
        return info

    # ------------------------------------------------------------------ render
    def render(self) -> npt.NDArray[np.uint8] | None:
        """A frame (``rgb_array``) or the viewer (``human``); None without a render mode."""
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode to gym.make")
            return None
        if self._renderer is None:
            from gymnasium.envs.mujoco.mujoco_rendering import MujocoRenderer

            distance, body = self.scales.camera_distance_m, self.model.body("torso").id
            camera = {**_RENDER_CAMERA, "distance": distance, "trackbodyid": body}
            self._renderer = MujocoRenderer(
                self.model, self.data, camera, self.config.width, self.config.height, camera_id=-1
            )
        frame = self._renderer.render(self.render_mode)
        return None if frame is None else np.asarray(frame, dtype=np.uint8)

    def close(self) -> None:
        """Releases the renderer."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

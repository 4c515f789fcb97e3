"""`QuadGaitEnv`: the seed's walk engine as the low-level controller of a Gymnasium environment.

The env loop only: the simulated robot (`RobotSim`), the walker (`Walker`), the task
(`tasks.py`), observations (`observations.py`) and reward terms (`rewards.py`) live apart.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np
import numpy.typing as npt
from gymnasium import spaces

from quadgait_env.config import load_gait_presets
from quadgait_env.envs.config import ActionMode, EnvConfig, TaskName
from quadgait_env.envs.observations import ObservationLayout
from quadgait_env.envs.rewards import StepState, weighted_terms
from quadgait_env.envs.robot import RobotSim, SimOptions
from quadgait_env.envs.tasks import KickTask, Task, TrackTask, make_task
from quadgait_env.errors import ConfigError, QuadGaitError, check_choice
from quadgait_env.gait.body_path import wrap_angle
from quadgait_env.gait.motion import MotionEngine, MotionState
from quadgait_env.gait.params import from_normalized, to_normalized
from quadgait_env.gait.walker import Walker
from quadgait_env.robots.mjcf import MjcfOptions

__all__ = ["FALL_HEIGHT_M", "FALL_UPRIGHT", "MOTION_REQUESTS", "QuadGaitEnv"]

#: The motion-request channel's states: the entry in [-1, 1] is cut into this many equal bins,
#: in this order (0 falls in the walk bin).
MOTION_REQUESTS: tuple[MotionState, ...] = (
    MotionState.HEAD_KICK_LEFT,
    MotionState.HEAD_KICK_RIGHT,
    MotionState.DIVE_KICK,
    MotionState.WALK,
    MotionState.TURN,
    MotionState.STAND,
)
_MOTION_STATES = list(MotionState)

FloatArray = npt.NDArray[np.float64]

#: The episode ends on a fall: the trunk's z axis tilted past 60° (its z component below this)...
FALL_UPRIGHT = 0.5
#: ... or the trunk origin outside this band of heights above the floor, m.
FALL_HEIGHT_M = (0.05, 0.30)

_RENDER_CAMERA = {"type": 1, "distance": 0.75, "elevation": -20.0, "azimuth": 135.0}


class QuadGaitEnv(gym.Env[npt.NDArray[np.float32], npt.NDArray[np.float32]]):
    """An ERS-210-like quadruped in MuJoCo whose low-level controller is the seed's walker.

    Each agent step runs ``agent_step_ticks`` control ticks of 8 ms; each tick the walker plans
    and writes the servo targets, then the physics runs its substeps.

    Action (``Box(-1, 1, float32)``; entries outside [-1, 1] are clipped, NaN / inf or a wrong
    shape raise `QuadGaitError`):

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
        self.render_mode = render_mode
        presets = load_gait_presets()
        check_choice("preset", cfg.preset, presets)
        preset = presets[cfg.preset]
        self.base_params = preset.params
        ball = cfg.task is TaskName.KICK
        self.sim = RobotSim(
            cfg.robot, SimOptions(mjcf=MjcfOptions(timestep_s=cfg.physics_dt_s, ball=ball))
        )
        stand = Walker(cfg.robot, preset.params, preset.walker)
        #: The motion state machine around the walker (with ``motion_requests`` / ``recover``).
        self.motion: MotionEngine | None = MotionEngine(stand) if cfg.uses_motions else None
        if self.motion is not None:
            self._q_stand = self.motion.reset(preset.params).joint_targets.copy()
        else:
            self._q_stand = stand.reset().joint_targets.copy()
        #: The walker (None in the ``joints`` mode, which has none).
        self.walker: Walker | None = stand if cfg.uses_walker else None
        self._max_velocity = np.array(preset.walker.path.max_velocity)
        self.task: Task = make_task(
            cfg.task, cfg.command_ranges, dict(cfg.reward_weights), self._max_velocity
        )
        self.task.bind(self.sim)
        self.n_substeps = round(cfg.control_dt_s / cfg.physics_dt_s)
        self.layout = ObservationLayout(self._entries())
        #: ``{entry: [indices]}``: the observation's index table.
        self.observation_structure = self.layout.structure()
        k = len(cfg.gait_fields)
        n_action = {
            ActionMode.GAIT: k,
            ActionMode.COMMAND: 3,
            ActionMode.FULL: k + 3,
            ActionMode.JOINTS: 12,
        }[cfg.action_mode] + int(bool(cfg.motion_requests))
        self.action_space = spaces.Box(-1.0, 1.0, (n_action,), np.float32)
        self.observation_space = spaces.Box(
            self.layout.low.astype(np.float32),
            self.layout.high.astype(np.float32),
            dtype=np.float32,
        )
        self.metadata = {**self.metadata, "render_fps": 1.0 / cfg.agent_dt_s}
        self._renderer: Any = None
        #: Called after every physics step (for measurements such as foot slip); None: off.
        self.on_substep: Callable[[RobotSim], None] | None = None
        self._gait_origin = to_normalized(self.base_params, cfg.gait_fields)
        #: The walker's gait parameters, normalised: updated when an action changes them.
        self._gait_norm = self._gait_origin.copy()
        self._lower = self.sim.robot.leg_joint_lower
        self._upper = self.sim.robot.leg_joint_upper
        self._episode_t = 0.0
        self._requested: FloatArray | None = None
        self._last_gait_action: FloatArray | None = None
        self._last_action: FloatArray | None = None
        self._last_velocity = np.zeros(3)
        self._last_power = 0.0
        self._t0 = 0.0
        self._target_state = MotionState.WALK
        self._was_fallen = False

    # ------------------------------------------------------------------ layout
    def _entries(self) -> list[tuple[str, int]]:
        cfg = self.config
        entries = [("accelerometer", 3), ("gyro", 3), ("joint_angles", 12), ("paw_contacts", 4)]
        if cfg.uses_walker:
            entries += [("leg_phase", 8)]
            if cfg.action_mode in (ActionMode.GAIT, ActionMode.FULL):
                entries += [("gait_params", len(cfg.gait_fields))]
            entries += [("planned_velocity", 3)]
            if cfg.uses_motions:
                entries += [("motion_state", len(_MOTION_STATES))]
        else:
            entries += [("clock", 2)]
        entries += list(self.task.obs_entries)
        if cfg.privileged_obs:
            entries += [("trunk_velocity", 3)]
        return entries

    # ------------------------------------------------------------------- reset
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[npt.NDArray[np.float32], dict[str, Any]]:
        """A new episode: the robot standing on the preset's neutral stance, at rest."""
        super().reset(seed=seed)
        if options:
            raise ConfigError(f"reset takes no options, got {sorted(options)}")
        p = self.base_params
        if self.motion is not None:
            self.motion.reset(p)
            self.motion.request(MotionState.WALK, (0.0, 0.0, 0.0))
        elif self.walker is not None:
            self.walker.reset(p)
        self._gait_norm = self._gait_origin.copy()
        noise = self.config.reset_noise_rad
        start = self._q_stand + self.np_random.uniform(-noise, noise, self._q_stand.shape)
        self.sim.reset(
            np.clip(start, self._lower, self._upper),
            p.body_height_m,
            (0.0, 0.0, 0.0),
            p.body_pitch_rad,
        )
        # The servos then bring the legs to the walker's stance while the robot settles.
        self.sim.set_targets(self._q_stand)
        self.sim.step(round(self.config.settle_s / self.sim.dt))
        self._episode_t = 0.0
        self._t0 = self.sim.time
        self._requested = None
        self._last_gait_action = None
        self._last_action = None
        self._last_velocity = np.zeros(3)
        self._last_power = 0.0
        self._target_state = MotionState.WALK
        self._was_fallen = False
        position, yaw = self.sim.torso_position()[:2], self.sim.torso_yaw()
        self.task.reset(self.np_random, position, yaw)
        command = self.task.command(0.0, position, yaw)
        if self.walker is not None and self.config.action_mode is ActionMode.GAIT:
            self._request(command)
        obs = self._observe(command, position, yaw)
        return obs, self._info(command, None, {})

    # -------------------------------------------------------------------- step
    def step(
        self, action: npt.ArrayLike
    ) -> tuple[npt.NDArray[np.float32], float, bool, bool, dict[str, Any]]:
        """One agent step; out-of-range action entries are clipped to [-1, 1]."""
        a = self._check_action(action)
        change = 0.0 if self._last_action is None else float(np.sum((a - self._last_action) ** 2))
        self._last_action = a.copy()
        cfg, sim, walker = self.config, self.sim, self.walker
        start_pos, start_yaw = sim.torso_position()[:2], sim.torso_yaw()
        command = self.task.command(self._episode_t, start_pos, start_yaw)
        mode = cfg.action_mode
        k = len(cfg.gait_fields)
        if cfg.motion_requests:
            bins = len(MOTION_REQUESTS)
            self._target_state = MOTION_REQUESTS[min(int((a[-1] + 1.0) * 0.5 * bins), bins - 1)]
            a = a[:-1]
        if walker is not None:
            last = self._last_gait_action
            if mode in (ActionMode.GAIT, ActionMode.FULL) and (
                last is None or not np.array_equal(a[:k], last)
            ):
                x = a[:k] + self._gait_origin if cfg.gait_action == "residual" else a[:k]
                params = from_normalized(np.clip(x, -1.0, 1.0), self.base_params, cfg.gait_fields)
                if self.motion is not None:
                    self.motion.set_params(params)
                else:
                    walker.set_params(params)
                self._last_gait_action = a[:k].copy()
                self._gait_norm = to_normalized(params, cfg.gait_fields)
            if mode in (ActionMode.COMMAND, ActionMode.FULL):
                self._request(command + a[-3:] * self._max_velocity, force=True)
            else:
                self._request(command)
        else:
            sim.set_targets(
                np.clip(self._q_stand + a * cfg.joint_offset_rad, self._lower, self._upper)
            )
        power = 0.0
        motion = self.motion
        for _ in range(cfg.agent_step_ticks):
            if motion is not None:
                out = motion.tick(cfg.control_dt_s, sim.accelerometer())
                sim.set_targets(out.joint_targets, out.neck_targets)
            elif walker is not None:
                sim.set_targets(walker.tick(cfg.control_dt_s).joint_targets)
            sim.step(self.n_substeps, self.on_substep)
            power += sim.leg_power()
        self._episode_t += cfg.agent_dt_s
        state = self._measure(start_pos, start_yaw, power / cfg.agent_step_ticks, change)
        self.task.update(state)
        terms = weighted_terms(self.task.terms, self.task.weights, state, command)
        reward = 0.0
        for value in terms.values():
            reward += value
        terminated = (state.fell and not cfg.recover) or self.task.success()
        position, yaw = state.position_w, state.yaw
        next_command = self.task.command(self._episode_t, position, yaw)
        obs = self._observe(next_command, position, yaw)
        return obs, float(reward), bool(terminated), False, self._info(command, state, terms)

    def _check_action(self, action: npt.ArrayLike) -> FloatArray:
        try:
            a = np.asarray(action, dtype=np.float64)
        except (TypeError, ValueError):
            raise QuadGaitError(
                f"action must be numeric with shape {self.action_space.shape}, got {action!r}"
            ) from None
        if a.shape != self.action_space.shape:
            raise QuadGaitError(
                f"action must have shape {self.action_space.shape} for action_mode "
                f"{self.config.action_mode.value!r}, got {a.shape}"
            )
        if not np.isfinite(a).all():
            raise QuadGaitError(f"action must be finite, got {a.tolist()}")
        return np.clip(a, -1.0, 1.0)

    def _request(self, twist: FloatArray, force: bool = False) -> None:
        assert self.walker is not None
        if self.motion is not None:
            motion = self.motion
            if (
                force
                or self._target_state is not motion.target
                or self._requested is None
                or not np.array_equal(twist, self._requested)
            ):
                motion.request(self._target_state, twist)
                self._requested = np.array(twist, dtype=np.float64)
            return
        if force or self._requested is None or not np.array_equal(twist, self._requested):
            self.walker.request(velocity=twist)
            self._requested = np.array(twist, dtype=np.float64)

    def _measure(
        self, start_pos: FloatArray, start_yaw: float, power: float, action_rate: float = 0.0
    ) -> StepState:
        sim, dt = self.sim, self.config.agent_dt_s
        pos = sim.torso_position()
        yaw = sim.torso_yaw()
        c, s = math.cos(start_yaw), math.sin(start_yaw)
        dx, dy = (pos[:2] - start_pos) / dt
        velocity = np.array([c * dx + s * dy, -s * dx + c * dy, wrap_angle(yaw - start_yaw) / dt])
        upright = sim.torso_upright()
        fell = upright < FALL_UPRIGHT or not FALL_HEIGHT_M[0] < pos[2] < FALL_HEIGHT_M[1]
        if self.config.recover:
            # Recovering episodes run on: a fall counts once, on the step it happens.
            fell, self._was_fallen = fell and not self._was_fallen, fell
        self._last_velocity = velocity
        self._last_power = power
        return StepState(
            sim.time - self._t0,
            dt,
            velocity,
            pos[:2].copy(),
            yaw,
            upright,
            float(pos[2]),
            power,
            bool(fell),
            action_rate,
        )

    # ------------------------------------------------------------- observation
    def _observe(
        self, command: FloatArray, position: FloatArray, yaw: float
    ) -> npt.NDArray[np.float32]:
        cfg, sim, walker = self.config, self.sim, self.walker
        values: dict[str, FloatArray] = {
            "accelerometer": sim.accelerometer() / 9.81,
            "gyro": sim.gyro(),
            "joint_angles": sim.joint_angles(),
            "paw_contacts": sim.paw_contacts().astype(np.float64),
        }
        if self.motion is not None:
            one_hot = np.zeros(len(_MOTION_STATES))
            one_hot[_MOTION_STATES.index(self.motion.state)] = 1.0
            values["motion_state"] = one_hot
        if walker is not None:
            phase = 2.0 * np.pi * walker.last.leg_phase
            values["leg_phase"] = np.stack([np.sin(phase), np.cos(phase)], axis=1).reshape(-1)
            if "gait_params" in self.layout.slices:
                values["gait_params"] = self._gait_norm
            values["planned_velocity"] = walker.body_path.state(walker.t).velocity_b
        else:
            angle = 2.0 * np.pi * self._episode_t / self.base_params.cycle_time_s
            values["clock"] = np.array([math.sin(angle), math.cos(angle)])
        task_obs = self.task.observation(self._episode_t, position, yaw)
        start = 0
        for name, size in self.task.obs_entries:
            values[name] = task_obs[start : start + size]
            start += size
        if cfg.privileged_obs:
            values["trunk_velocity"] = self._last_velocity
        obs = self.layout.assemble(values)
        if cfg.obs_noise_std > 0.0:
            s = self.layout.sensor_slice
            obs[s] += self.np_random.normal(0.0, cfg.obs_noise_std, s.stop - s.start)
        np.clip(obs, self.layout.low, self.layout.high, out=obs)
        return obs.astype(np.float32)

    def _info(
        self, command: FloatArray, state: StepState | None, terms: dict[str, float]
    ) -> dict[str, Any]:
        info: dict[str, Any] = {f"reward_{name}": value for name, value in terms.items()}
        info["t"] = self._episode_t
        info["command"] = np.array(command, dtype=np.float64)
        info["trunk_velocity"] = self._last_velocity.copy()
        info["power_w"] = self._last_power
        info["fell"] = bool(state.fell) if state is not None else False
        info["success"] = self.task.success()
        if isinstance(self.task, TrackTask):
            info["command_kind"] = self.task.current(self._episode_t).kind
        if self.walker is not None:
            info.update(self.walker.counters._asdict())
            info["gait_params"] = self._gait_norm.copy()
        if self.motion is not None:
            m = self.motion
            info["motion_state"] = m.state.value
            info["motion_target"] = m.target.value
            info["fall_detected"] = m.detector.fallen
            counters = m.counters
            info["falls"] = counters.falls
            info["recoveries"] = counters.recoveries
            info["kicks"] = counters.kicks
        elif self.walker is not None:
            info["motion_state"] = MotionState.WALK.value
        if isinstance(self.task, KickTask):
            along, angle = self.task.ball_moved()
            info["ball_moved_m"] = along
            info["ball_angle_deg"] = angle
        return info

    # ------------------------------------------------------------------ render
    def render(self) -> npt.NDArray[np.uint8] | None:
        """A frame (``rgb_array``) or the viewer (``human``); None without a render mode."""
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode to gym.make")
            return None
        if self._renderer is None:
            from gymnasium.envs.mujoco.mujoco_rendering import MujocoRenderer

            camera = {**_RENDER_CAMERA, "trackbodyid": self.sim.model.body("torso").id}
            self._renderer = MujocoRenderer(
                self.sim.model,
                self.sim.data,
                camera,
                self.config.width,
                self.config.height,
                camera_id=-1,
            )
        frame = self._renderer.render(self.render_mode)
        return None if frame is None else np.asarray(frame, dtype=np.uint8)

    def close(self) -> None:
        """Releases the renderer."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

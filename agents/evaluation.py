"""Evaluation of policies (trained runs and baselines) on the same tasks, seeds and commands.

A `Policy` maps observations to actions: a gait parameter set held for the whole episode (the
hand-tuned presets of `quadgait_env.presets` and black-box search results) or an SB3 model with
its VecNormalize statistics. `run_episode` rolls one out and measures the metrics of the report.
"""

from __future__ import annotations

import math
import pickle
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import numpy.typing as npt

import quadgait_env  # noqa: F401  (registers the ids)
from agents.config import SEARCH_METHODS
from agents.factory import load_model
from agents.runs import RunDir
from agents.search_space import walker_env_kwargs
from quadgait_env.constants import GRAVITY
from quadgait_env.envs.metrics import FootSlipMeter
from quadgait_env.errors import QuadGaitError
from quadgait_env.gait.params import TUNABLE_FIELDS, GaitParams, param_bounds, to_normalized
from quadgait_env.gait.walker import StitchEvent
from quadgait_env.presets import load_gait_presets

__all__ = [
    "METRICS",
    "EpisodeLog",
    "Policy",
    "aggregate",
    "load_run",
    "preset_policy",
    "run_episode",
]

FloatArray = npt.NDArray[np.float64]

#: The report's metric names (fixed, so that other tools can read them).
METRICS = (
    "episode_return",
    "speed_cm_per_min",
    "body_lengths_per_s",
    "fall_rate",
    "tracking_rmse_vx",
    "tracking_rmse_vy",
    "tracking_rmse_omega",
    "tracking_rmse_vx_slow",
    "tracking_rmse_vy_slow",
    "tracking_rmse_omega_slow",
    "tracking_rmse_vx_zero",
    "tracking_rmse_vy_zero",
    "tracking_rmse_omega_zero",
    "tracking_rmse_vx_normal",
    "tracking_rmse_vy_normal",
    "tracking_rmse_omega_normal",
    "tracking_rmse_vx_window",
    "tracking_rmse_vy_window",
    "tracking_rmse_omega_window",
    "cost_of_transport",
    "max_planned_velocity_jump",
    "foot_slip_mm_per_stance",
    "joint_jerk_rms",
    "ik_clamp_rate",
    "transitions_per_cycle",
    "env_steps",
    "wall_time_s",
)


@dataclass
class Policy:
    """Something that acts in an environment.

    Attributes:
        name: label in the report.
        kind: ``preset``, ``search`` or the RL algorithm.
        env_kwargs: the ``gym.make`` keywords it was made for (action mode...).
        act: observation -> action.
        env_steps: environment steps its training used (0 for a hand-tuned preset).
        wall_time_s: wall time its training took.
        curve: (steps, score) learning curve points.
    """

    name: str
    kind: str
    env_kwargs: dict[str, Any]
    act: Callable[[npt.NDArray[np.float32]], npt.NDArray[np.float32]]
    env_steps: int = 0
    wall_time_s: float = 0.0
    curve: list[tuple[float, float]] = field(default_factory=list)

    def make_env(self, env_id: str, max_steps: int, **kwargs: Any) -> gym.Env:
        """An env of ``env_id`` as this policy acts in it; the evaluation sets the episode
        length, whatever the run trained with."""
        made = {k: v for k, v in self.env_kwargs.items() if k != "max_episode_steps"}
        return gym.make(env_id, max_episode_steps=max_steps, **made, **kwargs)


def _held(
    params: GaitParams, fields: tuple[str, ...], robot: str = "ers210"
) -> Callable[[Any], npt.NDArray[np.float32]]:
    action = to_normalized(params, fields, param_bounds(robot)).astype(np.float32)
    return lambda obs: action


def preset_policy(preset: str, env_kwargs: dict[str, Any] | None = None) -> Policy:
    """The hand-tuned walker: a preset of `quadgait_env.presets` (of the ``env_kwargs``'
    robot) held for the whole episode."""
    robot = str((env_kwargs or {}).get("robot", "ers210"))
    presets = load_gait_presets(robot)
    if preset not in presets:
        raise QuadGaitError(
            f"unknown preset {preset!r} for robot {robot!r}; allowed: {sorted(presets)}"
        )
    kwargs = {
        **(env_kwargs or {}),
        "action_mode": "gait",
        "preset": preset,
        "gait_action": "absolute",
    }
    return Policy(
        f"hand-tuned {preset}",
        "preset",
        kwargs,
        _held(presets[preset].params, TUNABLE_FIELDS, robot),
    )


def load_run(run_dir: Path) -> Policy:
    """The policy a ``scripts/train.py`` run directory holds (`RunDir`)."""
    run = RunDir(run_dir)
    config, result = run.config(), run.result()
    method = config.get("method")
    if method in SEARCH_METHODS:
        best = run.best_params()
        fields = tuple(config["fields"])
        params = GaitParams.from_dict(best["params"])
        kwargs = {
            **walker_env_kwargs(config.get("env_kwargs", {}), best.get("walker") or {}),
            "action_mode": "gait",
            "preset": config["preset"],
            "gait_fields": fields,
            "gait_action": "absolute",
        }
        curve = [(float(s), float(v)) for s, v in result.get("curve", [])]
        return Policy(
            f"{method} ({run_dir.name})",
            str(method),
            kwargs,
            _held(params, fields, str(kwargs.get("robot", "ers210"))),
            int(result.get("env_steps", 0)),
            float(result.get("wall_time_s", 0.0)),
            curve,
        )
    if "algo" not in config:
        raise QuadGaitError(f"{run.config_path} names neither a search method nor an algorithm")
    return _load_rl(run, config, result)


def _load_rl(run: RunDir, config: dict[str, Any], result: dict[str, Any]) -> Policy:
    path, normalize_path = run.trained_model()
    model = load_model(str(config["algo"]), path)
    normalizer = None
    if normalize_path is not None:
        try:
            with normalize_path.open("rb") as f:
                normalizer = pickle.load(f)
        except Exception as exc:  # a truncated or foreign pickle
            raise QuadGaitError(
                f"{normalize_path} cannot be loaded ({type(exc).__name__}: {exc})"
            ) from None
        normalizer.training = False

    def act(obs: npt.NDArray[np.float32]) -> npt.NDArray[np.float32]:
        x = normalizer.normalize_obs(obs) if normalizer is not None else obs
        action, _ = model.predict(x, deterministic=True)
        return np.asarray(action, dtype=np.float32)

    return Policy(
        f"{config['algo']} ({run.path.name})",
        config["algo"],
        dict(config.get("env_kwargs", {})),
        act,
        int(result.get("env_steps", 0)),
        float(result.get("wall_time_s", 0.0)),
        _monitor_curve(run.monitor_dir),
    )


def _monitor_curve(folder: Path) -> list[tuple[float, float]]:
    """(cumulative env steps, episode return) from SB3 monitor files."""
    rows: list[tuple[float, float, float]] = []
    for path in sorted(folder.glob("*.monitor.csv")):
        for line in path.read_text().splitlines()[2:]:
            r, length, t = (float(v) for v in line.split(",")[:3])
            rows.append((t, r, length))
    rows.sort()
    steps, curve = 0.0, []
    for _, r, length in rows:
        steps += length
        curve.append((steps, r))
    return curve


@dataclass
class EpisodeLog:
    """Per-step traces of one episode, for the plots."""

    t: list[float] = field(default_factory=list)
    command: list[FloatArray] = field(default_factory=list)
    velocity: list[FloatArray] = field(default_factory=list)
    kind: list[str] = field(default_factory=list)
    #: The reward of each step.
    reward: list[float] = field(default_factory=list)
    position: list[FloatArray] = field(default_factory=list)
    planned: list[FloatArray] = field(default_factory=list)
    stitch_positions: list[FloatArray] = field(default_factory=list)
    contacts: list[npt.NDArray[np.bool_]] = field(default_factory=list)
    gait_params: list[FloatArray] = field(default_factory=list)
    gait_fields: tuple[str, ...] = ()
    #: Track and Rough: the mean twist error over the last gait cycle (`TrackTask.window_error`).
    window_error: list[FloatArray] = field(default_factory=list)


def run_episode(
    policy: Policy,
    env_id: str,
    seed: int,
    max_steps: int,
    on_frame: Callable[[Any], None] | None = None,
) -> tuple[dict[str, float], EpisodeLog]:
    """Rolls out one episode; returns its metrics and traces. ``on_frame`` gets the
    unwrapped env after the reset and after every step, to render a video of the episode as it
    is played."""
    env = policy.make_env(env_id, max_steps)
    u: Any = env.unwrapped
    meter = FootSlipMeter()
    u.on_substep = meter
    jumps: list[float] = []
    walker = u.walker
    log = EpisodeLog(gait_fields=tuple(u.config.gait_fields))
    if walker is not None:

        def on_stitch(event: StitchEvent) -> None:
            jumps.append(event.velocity_jump)
            log.stitch_positions.append(event.pose[:2].copy())

        walker.on_stitch = on_stitch
    obs, info = env.reset(seed=seed)
    if on_frame is not None:
        on_frame(u)
    start = u.sim.torso_position()[:2].copy()
    heading = u.sim.torso_yaw()
    mass = float(u.sim.model.body_subtreemass[u.sim.model.body("torso").id])
    powers, angles, path_length, prev = [], [], 0.0, start.copy()
    fell, done, steps, total = False, False, 0, 0.0
    while not done:
        obs, reward, terminated, truncated, info = env.step(policy.act(obs))
        steps += 1
        total += float(reward)
        fell |= bool(info["fell"])
        done = terminated or truncated
        pos = u.sim.torso_position()[:2].copy()
        path_length += float(np.linalg.norm(pos - prev))
        prev = pos
        powers.append(float(info["power_w"]))
        angles.append(u.sim.joint_angles())
        log.t.append(float(info["t"]))
        log.command.append(np.asarray(info["command"], dtype=np.float64))
        log.velocity.append(np.asarray(info["trunk_velocity"], dtype=np.float64))
        log.kind.append(str(info.get("command_kind", "normal")))
        log.reward.append(float(reward))
        if "window_error" in info:
            log.window_error.append(np.asarray(info["window_error"], dtype=np.float64))
        log.position.append(pos)
        log.contacts.append(u.sim.paw_contacts())
        if walker is not None:
            log.planned.append(walker.last.body_pose[:2].copy())
            if "gait_params" in info:
                log.gait_params.append(np.asarray(info["gait_params"], dtype=np.float64))
        if on_frame is not None:
            on_frame(u)
    t_end = max(log.t[-1], 1e-9)
    c, s = math.cos(heading), math.sin(heading)
    dx, dy = log.position[-1] - start
    forward = c * dx + s * dy
    metrics: dict[str, float] = {
        "episode_return": total,
        "speed_cm_per_min": 6000.0 * forward / t_end,
        "body_lengths_per_s": forward / t_end / u.sim.robot.body_length_m,
        "fall_rate": float(fell),
        "foot_slip_mm_per_stance": meter.mean_slip_mm(),
        "max_planned_velocity_jump": max(jumps)
        if jumps
        else (0.0 if walker is not None else math.nan),
        "env_steps": float(policy.env_steps),
        "wall_time_s": policy.wall_time_s,
    }
    speed = path_length / t_end
    metrics["cost_of_transport"] = (
        float(np.mean(powers)) / (mass * GRAVITY * speed) if speed > 1e-3 else math.nan
    )
    metrics.update(_tracking(log))
    q = np.array(angles)
    dt = u.config.agent_dt_s
    jerk = np.diff(q, n=3, axis=0) / dt**3 if len(q) > 3 else np.zeros((0, 12))
    metrics["joint_jerk_rms"] = float(np.sqrt(np.mean(jerk**2))) if jerk.size else math.nan
    if walker is not None:
        counters = walker.counters
        ticks = steps * u.config.agent_step_ticks
        metrics["ik_clamp_rate"] = counters.clamped_ik / (4.0 * ticks)
        metrics["transitions_per_cycle"] = counters.stitches / (t_end / walker.params.cycle_time_s)
    else:
        metrics["ik_clamp_rate"] = math.nan
        metrics["transitions_per_cycle"] = math.nan
    env.close()
    return metrics, log


def _tracking(log: EpisodeLog) -> dict[str, float]:
    err = np.array(log.velocity) - np.array(log.command)
    kinds = np.array([k if k in ("slow", "zero") else "normal" for k in log.kind])
    out: dict[str, float] = {}
    for suffix, mask in (
        ("", np.ones(len(kinds), dtype=bool)),
        *((f"_{k}", kinds == k) for k in ("slow", "zero", "normal")),
    ):
        for i, comp in enumerate(("vx", "vy", "omega")):
            out[f"tracking_rmse_{comp}{suffix}"] = (
                float(np.sqrt(np.mean(err[mask, i] ** 2))) if mask.any() else math.nan
            )
    window = np.array(log.window_error).reshape(-1, 3)
    for i, comp in enumerate(("vx", "vy", "omega")):
        out[f"tracking_rmse_{comp}_window"] = (
            float(np.sqrt(np.mean(window[:, i] ** 2))) if len(window) else math.nan
        )
    return out


#: Two-sided 95 % Student t quantiles by degrees of freedom (1 .. 30); beyond, the normal 1.96.
_T95 = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042)  # fmt: skip


def aggregate(values: list[float]) -> dict[str, Any]:
    """Mean and 95 % confidence half-width (Student t) over seeds, NaNs left out."""
    finite = [v for v in values if math.isfinite(v)]
    n = len(finite)
    if n == 0:
        return {"mean": None, "ci95": None, "n": 0, "values": values}
    mean = float(np.mean(finite))
    half = 0.0
    if n > 1:
        t = _T95[n - 2] if n - 1 <= len(_T95) else 1.96
        half = float(t * np.std(finite, ddof=1) / math.sqrt(n))
    return {"mean": mean, "ci95": half, "n": n, "values": values}

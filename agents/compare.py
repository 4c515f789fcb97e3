"""Evaluate training runs and the hand-tuned baselines on the same task, seeds and commands, and
write the report (``report.json`` with fixed metric names, ``report.md``, plots, videos)."""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym

import quadgait_env
from agents.evaluation import METRICS, Policy, aggregate, load_run, preset_policy, run_episode
from agents.report import write_plots, write_report
from agents.runs import RunDir
from quadgait_env.errors import QuadGaitError

__all__ = ["EvaluationRequest", "evaluate", "resolve_env_id", "resolve_robot"]

#: The id evaluated when neither the request nor a run names one.
DEFAULT_ENV_ID = "QuadGait-Speed-v0"


@dataclass(frozen=True)
class EvaluationRequest:
    """What ``evaluate.py`` asks for.

    Attributes:
        runs: run directories of ``train.py``.
        presets: hand-tuned presets to compare against.
        out: where the report goes.
        env_id: the task (None: the first run's, else `DEFAULT_ENV_ID`).
        seeds: evaluation episodes, seeds 0 .. N-1.
        episode_steps: agent steps per episode (None: the id's limit).
        video: write an mp4 of each policy's first episode.
        robot: the robot whose presets are evaluated (None: the first run's, else the
            ERS-210).
    """

    runs: tuple[Path, ...]
    presets: tuple[str, ...]
    out: Path
    env_id: str | None = None
    seeds: int = 5
    episode_steps: int | None = None
    video: bool = True
    robot: str | None = None


def resolve_robot(request: EvaluationRequest) -> str:
    """The robot of the presets: the request's, else the first run's, else the ERS-210."""
    if request.robot is not None:
        return request.robot
    if request.runs:
        kwargs = RunDir(request.runs[0]).config().get("env_kwargs") or {}
        return str(kwargs.get("robot", "ers210"))
    return "ers210"


def resolve_env_id(request: EvaluationRequest) -> str:
    """The id to evaluate on; `QuadGaitError` for an unknown one."""
    env_id = request.env_id
    if env_id is None:
        env_id = DEFAULT_ENV_ID
        if request.runs:
            env_id = str(RunDir(request.runs[0]).config().get("env_id", env_id))
    if env_id not in quadgait_env.ENV_IDS:
        raise QuadGaitError(f"unknown env id {env_id!r}; allowed: {sorted(quadgait_env.ENV_IDS)}")
    return env_id


def evaluate(request: EvaluationRequest) -> Path:
    """Evaluates every preset and run; returns the path of ``report.md``.

    Raises:
        QuadGaitError: an unknown env id or preset, or a run directory that cannot be read
            (before anything is evaluated).
    """
    policies = [load_run(run) for run in request.runs]
    env_id = resolve_env_id(request)
    robot = resolve_robot(request)
    policies = [preset_policy(p, {"robot": robot}) for p in request.presets] + policies
    steps = request.episode_steps or int(gym.spec(env_id).max_episode_steps or 625)
    request.out.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    report: dict[str, Any] = {
        "env_id": env_id,
        "robot": robot,
        "seeds": list(range(request.seeds)),
        "episode_steps": steps,
        "policies": {},
    }
    logs, curves, videos = {}, {}, []
    for policy in policies:
        per_seed: dict[str, list[float]] = {m: [] for m in METRICS}
        for seed in range(request.seeds):
            metrics, log = run_episode(policy, env_id, seed, steps)
            if request.video and seed == 0:
                name = "".join(ch if ch.isalnum() else "_" for ch in policy.name).strip("_")
                write_video(request.out / f"{name}.mp4", env_id, policy, seed, steps)
                videos.append(f"{name}.mp4")
            for m in METRICS:
                per_seed[m].append(float(metrics.get(m, float("nan"))))
            if seed == 0:
                logs[policy.name] = log
        curves[policy.name] = policy.curve
        report["policies"][policy.name] = {
            "kind": policy.kind,
            "env_kwargs": policy.env_kwargs,
            "metrics": {m: aggregate(v) for m, v in per_seed.items()},
        }
        speed = report["policies"][policy.name]["metrics"]["speed_cm_per_min"]["mean"]
        print(f"{policy.name:<32} speed {speed:7.0f} cm/min over {request.seeds} seeds")
    report["episode_s"] = steps * 0.032
    report["plots"] = write_plots(request.out, logs, curves)
    report["videos"] = videos
    report["wall_time_s"] = time.perf_counter() - started
    _, md_path = write_report(request.out, report)
    return md_path


def write_video(path: Path, env_id: str, policy: Policy, seed: int, steps: int) -> None:
    """Replays the seed's episode (deterministic) rendering each step into an mp4."""
    from quadgait_env.viz.video import VideoWriter

    env = policy.make_env(env_id, steps)
    u: Any = env.unwrapped
    obs, _ = env.reset(seed=seed)
    with VideoWriter(u.model, path, fps=u.metadata["render_fps"], size=(480, 360)) as video:
        video.add(u.data)
        done = False
        while not done:
            obs, _, terminated, truncated, _ = env.step(policy.act(obs))
            video.add(u.data)
            done = terminated or truncated
    env.close()

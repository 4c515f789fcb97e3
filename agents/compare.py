"""Evaluate training runs and the hand-tuned baselines on the same task, seeds and commands, and
write the report (``report.json`` with fixed metric names, ``report.md``, plots, videos)."""

from __future__ import annotations

import time
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym

import quadgait_env
from agents.evaluation import (
    METRICS,
    EpisodeLog,
    Policy,
    aggregate,
    load_run,
    preset_policy,
    run_episode,
)
from agents.parallel import map_in_processes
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
        processes: processes that evaluate the policies side by side (1: this one).
    """

    runs: tuple[Path, ...]
    presets: tuple[str, ...]
    out: Path
    env_id: str | None = None
    seeds: int = 5
    episode_steps: int | None = None
    video: bool = True
    robot: str | None = None
    processes: int = 1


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

    With ``request.processes`` > 1 the policies are evaluated in that many processes, each
    rebuilding its policies from their presets and run directories; every episode is seeded,
    so the report is the same as from one process.

    Raises:
        QuadGaitError: an unknown env id or preset, or a run directory that cannot be read
            (before anything is evaluated).
    """
    if request.processes < 1:
        raise QuadGaitError(f"processes must be >= 1, got {request.processes}")
    env_id = resolve_env_id(request)
    robot = resolve_robot(request)
    sources = [_Source(None, p, robot) for p in request.presets] + [
        _Source(run, None, robot) for run in request.runs
    ]
    policies = [source.build() for source in sources]  # every error before any episode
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
    jobs = [
        _Job(source, env_id, request.seeds, steps, _video_path(request, policy))
        for source, policy in zip(sources, policies, strict=True)
    ]
    if request.processes > 1 and len(jobs) > 1:  # each worker rebuilds its policies
        in_workers = map_in_processes(_play_job, jobs, request.processes)
        played = _report_each(in_workers, policies, report)
    else:  # the policies built above
        played = _report_each(
            (_play(policy, job) for policy, job in zip(policies, jobs, strict=True)),
            policies,
            report,
        )
    logs = {policy.name: log for policy, (_, log) in zip(policies, played, strict=True)}
    curves = {policy.name: policy.curve for policy in policies}
    report["episode_s"] = steps * 0.032
    report["plots"] = write_plots(request.out, logs, curves)
    report["videos"] = [job.video.name for job in jobs if job.video is not None]
    report["wall_time_s"] = time.perf_counter() - started
    _, md_path = write_report(request.out, report)
    return md_path


@dataclass(frozen=True)
class _Source:
    """Where a policy comes from: a run directory or a preset of a robot (a worker process
    rebuilds it from this)."""

    run: Path | None
    preset: str | None
    robot: str

    def build(self) -> Policy:
        if self.run is not None:
            return load_run(self.run)
        assert self.preset is not None
        return preset_policy(self.preset, {"robot": self.robot})


@dataclass(frozen=True)
class _Job:
    """One policy's episodes: seeds 0 .. seeds-1, seed 0's recorded into ``video``."""

    source: _Source
    env_id: str
    seeds: int
    steps: int
    video: Path | None


Played = tuple[dict[str, list[float]], EpisodeLog]


def _video_path(request: EvaluationRequest, policy: Policy) -> Path | None:
    if not request.video:
        return None
    name = "".join(ch if ch.isalnum() else "_" for ch in policy.name).strip("_")
    return request.out / f"{name}.mp4"


def _play(policy: Policy, job: _Job) -> Played:
    """The job's episodes; returns each metric per seed and seed 0's traces."""
    per_seed: dict[str, list[float]] = {m: [] for m in METRICS}
    first: EpisodeLog | None = None
    for seed in range(job.seeds):
        if job.video is not None and seed == 0:
            with EpisodeVideo(job.video) as video:
                metrics, log = run_episode(policy, job.env_id, seed, job.steps, video.add)
        else:
            metrics, log = run_episode(policy, job.env_id, seed, job.steps)
        for m in METRICS:
            per_seed[m].append(float(metrics.get(m, float("nan"))))
        if seed == 0:
            first = log
    assert first is not None
    return per_seed, first


def _play_job(job: _Job) -> Played:
    """A worker process's entry: rebuilds the policy, then plays its episodes."""
    return _play(job.source.build(), job)


def _report_each(
    results: Iterable[Played], policies: list[Policy], report: dict[str, Any]
) -> list[Played]:
    """Enters each policy's metrics into the report as its episodes finish, in order."""
    played = []
    for policy, (per_seed, log) in zip(policies, results, strict=True):
        report["policies"][policy.name] = {
            "kind": policy.kind,
            "env_kwargs": policy.env_kwargs,
            "metrics": {m: aggregate(v) for m, v in per_seed.items()},
        }
        speed = report["policies"][policy.name]["metrics"]["speed_cm_per_min"]["mean"]
        seeds = len(per_seed["speed_cm_per_min"])
        print(f"{policy.name:<32} speed {speed:7.0f} cm/min over {seeds} seeds", flush=True)
        played.append((per_seed, log))
    return played


class EpisodeVideo:
    """An mp4 of one evaluation episode, rendered as `run_episode` plays it (its ``on_frame``):
    the writer opens on the first frame, with that env's model and frame rate; the file is
    moved into place only when the episode ends without an error."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self._writer: Any = None

    def add(self, env: Any) -> None:
        """Renders the (unwrapped) env's current state as the next frame."""
        if self._writer is None:
            from quadgait_env.viz.video import VideoWriter

            fps = env.metadata["render_fps"]
            self._writer = VideoWriter(env.sim.model, self.path, fps=fps, size=(480, 360))
        self._writer.add(env.sim.data)

    def __enter__(self) -> EpisodeVideo:
        return self

    def __exit__(self, exc_type: Any, exc: Any, tb: Any) -> None:
        if self._writer is not None:
            self._writer.__exit__(exc_type, exc, tb)

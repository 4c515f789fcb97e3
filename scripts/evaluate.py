"""Evaluate training runs and the baselines on the same task, seeds and command programs.

    python scripts/evaluate.py --runs runs/cma runs/ppo --out runs/report

Baselines: the hand-tuned walker (``--presets``, by default every set-up of ``configs/gaits.yaml``:
the crawl the searches start from and the faster or steadier hand-tuned trots) and any run given
in ``--runs`` (an end-to-end PPO on raw joint targets is trained with
``scripts/train.py --method ppo --variant joints``). Writes ``report.json`` (fixed metric names),
``report.md`` (mean ± 95 % interval over seeds), plots and an mp4 per policy. Bad arguments exit
with code 2.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from quadgait_env.errors import QuadGaitError
from quadgait_env.viz.video import ensure_gl_backend


@dataclass(frozen=True)
class Args:
    runs: list[Path]
    presets: list[str]
    env_id: str | None
    seeds: int
    episode_steps: int | None
    out: Path
    video: bool


def parse(argv: list[str] | None = None) -> Args:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument(
        "--runs", type=Path, nargs="*", default=[], help="run directories of scripts/train.py"
    )
    parser.add_argument(
        "--presets",
        nargs="*",
        help="hand-tuned presets to compare against (default: all of configs/gaits.yaml)",
    )
    parser.add_argument("--env-id", help="task (default: the first run's, else QuadGait-Speed-v0)")
    parser.add_argument("--seeds", type=int, default=5, help="evaluation episodes, seeds 0 .. N-1")
    parser.add_argument(
        "--episode-steps", type=int, help="agent steps per episode (default: the id's limit)"
    )
    parser.add_argument("--out", type=Path, default=Path("runs/report"))
    parser.add_argument("--no-video", action="store_true")
    ns = parser.parse_args(argv)
    if ns.seeds < 1:
        parser.error(f"--seeds must be >= 1, got {ns.seeds}")
    if ns.episode_steps is not None and ns.episode_steps < 4:
        parser.error(f"--episode-steps must be >= 4, got {ns.episode_steps}")
    if ns.presets is None:
        from quadgait_env.config import load_gait_presets

        ns.presets = list(load_gait_presets())
    if not ns.runs and not ns.presets:
        parser.error("nothing to evaluate: give --runs and/or --presets")
    return Args(
        list(ns.runs),
        list(ns.presets),
        ns.env_id,
        ns.seeds,
        ns.episode_steps,
        ns.out,
        not ns.no_video,
    )


def main(argv: list[str] | None = None) -> int:
    args = parse(argv)
    if args.video:
        ensure_gl_backend()
    import gymnasium as gym

    import quadgait_env
    from agents.evaluation import METRICS, aggregate, load_run, preset_policy, run_episode
    from agents.report import write_plots, write_report
    from quadgait_env.viz.video import VideoWriter

    try:
        policies = [load_run(run) for run in args.runs]
        env_id = args.env_id
        if env_id is None:
            env_id = "QuadGait-Speed-v0"
            if args.runs:
                env_id = json.loads((args.runs[0] / "config.json").read_text()).get(
                    "env_id", env_id
                )
        if env_id not in quadgait_env.ENV_IDS:
            raise QuadGaitError(
                f"unknown env id {env_id!r}; allowed: {sorted(quadgait_env.ENV_IDS)}"
            )
        policies = [preset_policy(p) for p in args.presets] + policies
        steps = args.episode_steps or int(gym.spec(env_id).max_episode_steps or 625)
    except (QuadGaitError, OSError, json.JSONDecodeError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    args.out.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    report: dict = {
        "env_id": env_id,
        "seeds": list(range(args.seeds)),
        "episode_steps": steps,
        "policies": {},
    }
    logs, curves, videos = {}, {}, []
    for policy in policies:
        per_seed: dict[str, list[float]] = {m: [] for m in METRICS}
        for seed in range(args.seeds):
            metrics, log = run_episode(policy, env_id, seed, steps)
            if args.video and seed == 0:
                name = (
                    "".join(ch if ch.isalnum() else "_" for ch in policy.name).strip("_") + ".mp4"
                )
                _write_video(args.out / name, env_id, policy, seed, steps, VideoWriter)
                videos.append(name)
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
        print(f"{policy.name:<32} speed {speed:7.0f} cm/min over {args.seeds} seeds")
    report["episode_s"] = steps * 0.032
    report["plots"] = write_plots(args.out, logs, curves)
    report["videos"] = videos
    report["wall_time_s"] = time.perf_counter() - started
    json_path, md_path = write_report(args.out, report)
    print(f"report: {md_path} ({json_path})")
    return 0


def _write_video(path: Path, env_id: str, policy, seed: int, steps: int, writer_cls) -> None:  # type: ignore[no-untyped-def]
    """Replays the seed's episode (deterministic) rendering each step into an mp4."""
    import gymnasium as gym

    env = gym.make(env_id, max_episode_steps=steps, **policy.env_kwargs)
    u = env.unwrapped
    obs, _ = env.reset(seed=seed)
    with writer_cls(u.sim.model, path, fps=u.metadata["render_fps"], size=(480, 360)) as video:
        video.add(u.sim.data)
        done = False
        while not done:
            obs, _, terminated, truncated, _ = env.step(policy.act(obs))
            video.add(u.sim.data)
            done = terminated or truncated
    env.close()


if __name__ == "__main__":
    sys.exit(main())

"""Robust, not lucky: every preset at full speed on many seeds, with friction and mass drawn.

    python benchmarks/robustness.py [--robot ers210 | go1] [--presets a,b] [--runs DIR ...]
        [--seeds 30] [--seed-base 200] [--seconds 20] [--friction 0.6 1.2]
        [--mass-scale 0.9 1.1] [--processes 1] [--smoke] [--out FILE]

Each preset of the robot's presets file walks ``QuadGait-Speed-v0`` (the request full speed
ahead, which the walker clamps to the gait's ``max_velocity()``) with its gait held, for
``--seconds`` on each of ``--seeds`` episode seeds from ``--seed-base`` (apart from the search's
training seeds), each episode drawing its paw and floor friction from ``--friction`` and its
trunk mass (and inertia) scale from ``--mass-scale`` (`EnvConfig.friction_range`,
``trunk_mass_scale_range``). Per preset: the falls, the forward speed (mean, 95 % interval,
slowest episode; a fallen episode's distance over its time), the share of physics steps with
two or more paws off the ground (MuJoCo's contacts: a crawl plans one foot in the air at a time)
and the draws of the fallen episodes. ``--runs``: the best gaits of these search runs
(``scripts/train.py --method cmaes|tpe|random`` directories) walk on their run's preset and
walker (the searched walker settings included), labelled by directory name; with ``--runs`` the
presets walk only where ``--presets`` names them.
``--processes N`` plays the episodes in N processes: the same file, sooner.
Writes ``FILE`` (default ``runs/benchmarks/robustness.json``).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

import quadgait_env  # noqa: F401  (registers the ids)
from agents.evaluation import aggregate
from agents.parallel import map_in_processes
from agents.runs import RunDir
from agents.search_space import walker_env_kwargs
from quadgait_env.envs.config import EnvConfig
from quadgait_env.errors import QuadGaitError
from quadgait_env.io import write_json_atomic
from quadgait_env.presets import load_gait_presets


def episode(
    preset: str, robot: str, seed: int, steps: int, env_kwargs: dict[str, Any]
) -> dict[str, Any]:
    """One episode of ``preset`` held at full speed: speed, fall, the time of the walker's
    first lift-off (None: no foot lifted) and the episode's draws."""
    env = gym.make(
        "QuadGait-Speed-v0", robot=robot, preset=preset, max_episode_steps=steps, **env_kwargs
    )
    u: Any = env.unwrapped
    env.reset(seed=seed)
    start = u.sim.torso_position().copy()
    action = np.zeros(env.action_space.shape, dtype=np.float32)  # the preset's own gait
    fell, t, done, first_lift = False, 0.0, False, None
    ticks = [0, 0]  # physics steps, those with two or more paws in the air

    def count(sim: Any) -> None:
        ticks[0] += 1
        ticks[1] += int(np.count_nonzero(~sim.paw_contacts()) >= 2)

    u.on_substep = count
    while not done:
        _, _, terminated, truncated, info = env.step(action)
        fell = fell or bool(info["fell"])
        t = float(info["t"])
        if first_lift is None and u.walker.counters.lift_offs > 0:
            first_lift = t
        done = terminated or truncated
    moved = u.sim.torso_position() - start
    draw = u.randomization
    env.close()
    return {
        "seed": seed,
        "fell": fell,
        "seconds": t,
        "first_lift_off_s": first_lift,
        "speed_cm_per_min": 6000.0 * float(moved[0]) / max(t, 1e-9),
        "two_in_air": ticks[1] / max(ticks[0], 1),
        "friction": draw.friction,
        "trunk_mass_scale": draw.trunk_mass_scale,
    }


def _episode_job(job: tuple[str, str, int, int, dict[str, Any]]) -> dict[str, Any]:
    """`episode` of one (preset, robot, seed, steps, env keywords), as a worker process runs it."""
    return episode(*job)


def run_gait(run_dir: Path, robot: str = "ers210") -> tuple[str, dict[str, Any]]:
    """A search run's best gait as ``(preset, env keywords)`` that walk it held on ``robot``:
    its searched fields as ``gait_overrides`` of its preset, its searched walker settings over
    its walker overrides (the run's own draws, if any, give way to this benchmark's)."""
    run = RunDir(run_dir)
    config = run.config()
    if "fields" not in config or "preset" not in config:
        raise QuadGaitError(f"{run_dir} is not a search run (its config.json has no fields)")
    walks = (config.get("env_kwargs") or {}).get("robot", "ers210")
    if walks != robot:
        raise QuadGaitError(f"{run_dir} walks robot {walks!r}; give --robot {walks}")
    best = run.best_params()
    kwargs = walker_env_kwargs(config.get("env_kwargs") or {}, best.get("walker") or {})
    benchmark_set = ("friction_range", "trunk_mass_scale_range", "max_episode_steps", "robot")
    kwargs = {k: v for k, v in kwargs.items() if k not in benchmark_set}
    kwargs["gait_overrides"] = {
        **(kwargs.get("gait_overrides") or {}),
        **{name: float(best["params"][name]) for name in config["fields"]},
    }
    return str(config["preset"]), kwargs


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--robot", default="ers210")
    parser.add_argument("--presets", default=None, help="comma-separated (default: all)")
    parser.add_argument(
        "--runs", type=Path, nargs="*", default=[], help="search run directories (best gaits)"
    )
    parser.add_argument("--seeds", type=int, default=30)
    parser.add_argument("--seed-base", type=int, default=200)
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--friction", type=float, nargs=2, default=(0.6, 1.2))
    parser.add_argument("--mass-scale", type=float, nargs=2, default=(0.9, 1.1))
    parser.add_argument(
        "--processes", type=int, default=1, help="processes playing the episodes (the same file)"
    )
    parser.add_argument("--smoke", action="store_true", help="seconds: 2 presets, 2 short runs")
    parser.add_argument("--out", type=Path, default=Path("runs/benchmarks/robustness.json"))
    args = parser.parse_args()
    presets = list(load_gait_presets(args.robot))
    if args.presets:
        wanted = [p.strip() for p in args.presets.split(",") if p.strip()]
        unknown = sorted(set(wanted) - set(presets))
        if unknown:
            parser.error(f"unknown preset(s) {unknown} for {args.robot}; allowed: {presets}")
        presets = wanted
    if args.runs and not args.presets:
        presets = []  # the runs alone, unless presets are named too
    if args.smoke:
        presets, args.seeds, args.seconds = presets[:2], 2, 1.0
    if args.seeds < 2 or args.seconds <= 0.0:
        parser.error(f"--seeds must be >= 2 and --seconds > 0, got {args.seeds}, {args.seconds}")
    if args.processes < 1:
        parser.error(f"--processes must be >= 1, got {args.processes}")
    env_kwargs = {
        "friction_range": list(args.friction),
        "trunk_mass_scale_range": list(args.mass_scale),
    }
    steps = max(1, round(args.seconds / EnvConfig(robot=args.robot).agent_dt_s))
    seeds = list(range(args.seed_base, args.seed_base + args.seeds))
    results: dict[str, Any] = {
        "robot": args.robot,
        "seeds": seeds,
        "seconds": args.seconds,
        **env_kwargs,
        "presets": {},
    }
    walked = [(name, name, {}) for name in presets]
    for run_dir in args.runs:
        try:
            preset, kwargs = run_gait(run_dir, args.robot)
        except QuadGaitError as exc:
            parser.error(str(exc))
        walked.append((run_dir.name, preset, kwargs))
    jobs = [
        (preset, args.robot, s, steps, {**extra, **env_kwargs})
        for _, preset, extra in walked
        for s in seeds
    ]
    played = map_in_processes(_episode_job, jobs, args.processes)  # in order, as they finish
    for name, _, _ in walked:
        runs = [next(played) for _ in seeds]
        speed = aggregate([r["speed_cm_per_min"] for r in runs])
        fallen = [r for r in runs if r["fell"]]
        air = aggregate([r["two_in_air"] for r in runs])
        results["presets"][name] = {
            "falls": len(fallen),
            "episodes": len(runs),
            "speed_cm_per_min": speed["mean"],
            "speed_cm_per_min_ci95": speed["ci95"],
            "slowest_cm_per_min": min(r["speed_cm_per_min"] for r in runs),
            "two_in_air": air["mean"],
            "fallen": fallen,
        }
        print(
            f"{name:<14} falls {len(fallen):2d}/{len(runs)}  "
            f"{speed['mean']:7.1f} ± {speed['ci95']:5.1f} cm/min "
            f"(slowest {results['presets'][name]['slowest_cm_per_min']:.0f}), "
            f"two or more paws up {100 * air['mean']:.0f} % of the time",
            flush=True,
        )
        write_json_atomic(args.out, results)
    print(f"written {args.out}")


if __name__ == "__main__":
    main()

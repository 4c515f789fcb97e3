"""Learning efficiency: PPO on the walker's gait parameters vs PPO on raw joint targets.

    python benchmarks/learning_efficiency.py [--targets 500 700 900 1100] [--gait-budget N]
        [--joints-budget N] [--search-trials N] [--gait-preset trot] [--robot go1]

Both learn QuadGait-Speed-v0 (configs/ppo.yml: ``QuadGait-Speed-v0`` with the ``gait`` action,
``QuadGait-Speed-v0-joints`` with the ``joints`` action, no walker). Every ``--chunk`` steps the
deterministic policy is evaluated on ``--seeds`` 10 s episodes; for each target speed, the first
evaluation that walks at least that fast without a fall records its environment steps and wall
time. A learner stops at its budget or once it has reached every target. For reference a third
learner sets the same gait parameters by black-box search (CMA-ES, configs/search.yml): each
time its best trial improves, that parameter set is evaluated the same way, at the environment
steps of all its trials so far. The table printed at the end gives, per target, each learner's
steps and the ratio joints / gait. Run it outside CI (minutes, by budget). ``--robot`` runs all
three on another robot (give ``--targets`` in its scale).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

import quadgait_env  # noqa: F401
from agents.config import RLConfig, SearchConfig, load_method_config
from agents.factory import make_model, make_vec_env
from agents.search import evaluate_params, run_search
from quadgait_env.gait.params import from_normalized, param_bounds
from quadgait_env.io import write_json_atomic
from quadgait_env.presets import load_gait_presets

LEARNERS = ("gait", "joints", "search")


def evaluate(
    model: Any, venv: Any, config: RLConfig, seeds: int, steps: int
) -> tuple[float, float]:
    """Mean forward speed (cm/min) and fall rate of the deterministic policy."""
    env = gym.make(config.env_id, max_episode_steps=steps, **config.env_kwargs)
    speeds, falls = [], 0
    for seed in range(seeds):
        obs, _ = env.reset(seed=1000 + seed)
        start = env.unwrapped.sim.torso_position()[0]  # type: ignore[attr-defined]
        done, t, fell = False, 0.0, False
        while not done:
            x = venv.normalize_obs(obs) if hasattr(venv, "normalize_obs") else obs
            action, _ = model.predict(x, deterministic=True)
            obs, _, terminated, truncated, info = env.step(action)
            t, fell = info["t"], fell or info["fell"]
            done = terminated or truncated
        speeds.append(6000.0 * (env.unwrapped.sim.torso_position()[0] - start) / max(t, 1e-9))  # type: ignore[attr-defined]
        falls += fell
    return float(np.mean(speeds)), falls / seeds


def learn_until(
    config: RLConfig, targets: list[float], budget: int, chunk: int, seeds: int, steps: int
) -> dict[str, Any]:
    """Trains in chunks up to ``budget`` steps; the first evaluation reaching each target."""
    venv = make_vec_env(config, seed=0)
    model = make_model(config, venv, seed=0, tensorboard_log=None)
    history: list[dict[str, Any]] = []
    reached: dict[str, Any] = {}
    wall = 0.0
    while model.num_timesteps < budget:
        start = time.perf_counter()
        model.learn(chunk, reset_num_timesteps=False)
        wall += time.perf_counter() - start
        venv.training = False
        speed, fall_rate = evaluate(model, venv, config, seeds, steps)
        venv.training = True
        history.append(
            {
                "env_steps": int(model.num_timesteps),
                "wall_s": wall,
                "speed_cm_per_min": speed,
                "fall_rate": fall_rate,
            }
        )
        mode = config.env_kwargs.get("action_mode")
        print(f"  {mode}: {model.num_timesteps:8d} steps {wall:6.0f} s", end="")
        print(f"  {speed:6.0f} cm/min  falls {fall_rate:.2f}", flush=True)
        for target in targets:
            if f"{target:g}" not in reached and speed >= target and fall_rate == 0.0:
                reached[f"{target:g}"] = history[-1]
        if len(reached) == len(targets):
            break
    return {"reached": reached, "history": history, "budget": budget}


def search_until(
    config: SearchConfig, targets: list[float], seeds: int, steps: int
) -> dict[str, Any]:
    """Runs the search; evaluates each new best parameter set as `learn_until` does a policy."""
    with tempfile.TemporaryDirectory() as folder:
        study = run_search(config, Path(folder))
        trials = sorted(study.trials, key=lambda t: t.number)
    robot = str(config.env_kwargs.get("robot", "ers210"))
    base, bounds = load_gait_presets(robot)[config.preset].params, param_bounds(robot)
    history: list[dict[str, Any]] = []
    reached: dict[str, Any] = {}
    env_steps, wall, best = 0, 0.0, -np.inf
    for trial in trials:
        if trial.value is None:
            continue
        env_steps += int(trial.user_attrs["env_steps"])
        wall += float(trial.user_attrs["wall_s"])
        if trial.value <= best:
            continue
        best = trial.value
        x = [trial.params[f] for f in config.fields]
        params = from_normalized(x, base, config.fields, bounds)
        result = evaluate_params(
            params,
            config.env_id,
            config.fields,
            range(1000, 1000 + seeds),
            steps,
            config.preset,
            config.env_kwargs,
        )
        history.append(
            {
                "env_steps": env_steps,
                "wall_s": wall,
                "trial": trial.number,
                "speed_cm_per_min": result.speed_cm_per_min,
                "fall_rate": result.fall_rate,
            }
        )
        print(f"  search: {env_steps:8d} steps {wall:6.0f} s  trial {trial.number:3d}", end="")
        print(f"  {result.speed_cm_per_min:6.0f} cm/min  falls {result.fall_rate:.2f}", flush=True)
        for target in targets:
            key = f"{target:g}"
            if key not in reached and result.speed_cm_per_min >= target and not result.fall_rate:
                reached[key] = history[-1]
    return {"reached": reached, "history": history, "budget": env_steps}


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument(
        "--targets",
        type=float,
        nargs="+",
        default=[500.0, 700.0, 900.0, 1100.0],
        help="forward speeds to reach, cm/min",
    )
    parser.add_argument("--gait-budget", type=int, default=204_800)
    parser.add_argument("--joints-budget", type=int, default=204_800)
    parser.add_argument(
        "--search-trials", type=int, default=None, help="CMA-ES trials (default: the config's)"
    )
    parser.add_argument(
        "--gait-preset",
        default=None,
        help="hand-tuned set-up the gait PPO starts from (default: the config's, the crawl)",
    )
    parser.add_argument("--chunk", type=int, default=4_096)
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--episode-steps", type=int, default=312)
    parser.add_argument("--robot", default="ers210", help="robot name (ers210, go1)")
    parser.add_argument("--out", type=Path, default=None, help="default runs/benchmarks/...")
    parser.add_argument(
        "--smoke", action="store_true", help="seconds: one target, tiny budgets (tests)"
    )
    args = parser.parse_args()
    if args.smoke:
        args.targets, args.gait_budget, args.joints_budget = [100.0], 512, 512
        args.chunk, args.seeds, args.episode_steps, args.search_trials = 512, 1, 20, 2
    if any(t <= 0.0 for t in args.targets) or min(args.gait_budget, args.joints_budget) < 1:
        parser.error("--targets must be > 0 cm/min and the budgets >= 1 step")
    suffix = "" if args.robot == "ers210" else f"_{args.robot}"
    args.out = args.out or Path(f"runs/benchmarks/learning_efficiency{suffix}.json")
    presets = load_gait_presets(args.robot)
    if args.gait_preset is not None and args.gait_preset not in presets:
        parser.error(f"--gait-preset must be one of {sorted(presets)}, got {args.gait_preset!r}")
    if args.search_trials is not None and args.search_trials < 1:
        parser.error("--search-trials must be >= 1")
    results: dict[str, Any] = {"robot": args.robot, "targets_cm_per_min": args.targets}
    on_robot = {"robot": args.robot}
    for name, key, budget in (
        ("gait", "QuadGait-Speed-v0", args.gait_budget),
        ("joints", "QuadGait-Speed-v0-joints", args.joints_budget),
    ):
        config = load_method_config("ppo", key)
        assert isinstance(config, RLConfig)
        config = replace(
            config, env_id="QuadGait-Speed-v0", env_kwargs={**config.env_kwargs, **on_robot}
        )
        if name == "gait" and args.gait_preset is not None:
            config = replace(config, env_kwargs={**config.env_kwargs, "preset": args.gait_preset})
        print(f"PPO on {name}", flush=True)
        results[name] = learn_until(
            config, args.targets, budget, args.chunk, args.seeds, args.episode_steps
        )
    search = load_method_config("cmaes", "QuadGait-Speed-v0")
    assert isinstance(search, SearchConfig)
    search = replace(search, env_kwargs={**search.env_kwargs, **on_robot})
    if args.search_trials is not None:
        search = replace(search, n_trials=args.search_trials)
    print(f"CMA-ES on gait parameters from {search.preset!r}", flush=True)
    results["search"] = search_until(search, args.targets, args.seeds, args.episode_steps)
    print("target cm/min | gait PPO steps (wall s) | joints PPO steps (wall s) | ", end="")
    print("CMA-ES steps (wall s) | joints / gait")
    ratios: dict[str, float | None] = {}
    for target in args.targets:
        key = f"{target:g}"
        cells = []
        for name in LEARNERS:
            hit = results[name]["reached"].get(key)
            budget = results[name]["budget"]
            cells.append(
                f"{hit['env_steps']} ({hit['wall_s']:.0f})" if hit else f"> {budget} (not reached)"
            )
        gait, joints = (results[n]["reached"].get(key) for n in ("gait", "joints"))
        ratios[key] = joints["env_steps"] / gait["env_steps"] if gait and joints else None
        ratio = f"{ratios[key]:.2f}x" if ratios[key] is not None else "-"
        print(f"{target:13.0f} | {' | '.join(cells)} | {ratio}")
    results["steps_ratio"] = ratios
    write_json_atomic(args.out, results)
    print(f"written {args.out}")


if __name__ == "__main__":
    main()

"""Learning efficiency: PPO on the walker's gait parameters vs PPO on raw joint targets.

    python benchmarks/learning_efficiency.py [--targets 400 500 600 700] [--gait-budget N]
        [--joints-budget N]

Both learn QuadGait-Speed-v0 (configs/ppo.yml: ``QuadGait-Speed-v0`` with the ``gait`` action,
``QuadGait-Speed-v0-joints`` with the ``joints`` action, no walker). Every ``--chunk`` steps the
deterministic policy is evaluated on ``--seeds`` 10 s episodes; for each target speed, the first
evaluation that walks at least that fast without a fall records its environment steps and wall
time. A learner stops at its budget or once it has reached every target. The table printed at
the end gives, per target, both learners' steps and their ratio (joints / gait). Run it outside
CI (minutes to an hour, by budget).
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

import quadgait_env  # noqa: F401
from agents.config import RLConfig, load_method_config
from agents.factory import make_model, make_vec_env
from quadgait_env.io import write_json_atomic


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


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument(
        "--targets",
        type=float,
        nargs="+",
        default=[400.0, 500.0, 600.0, 700.0],
        help="forward speeds to reach, cm/min",
    )
    parser.add_argument("--gait-budget", type=int, default=61_440)
    parser.add_argument("--joints-budget", type=int, default=307_200)
    parser.add_argument("--chunk", type=int, default=4_096)
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--episode-steps", type=int, default=312)
    parser.add_argument(
        "--out", type=Path, default=Path("runs/benchmarks/learning_efficiency.json")
    )
    args = parser.parse_args()
    if any(t <= 0.0 for t in args.targets) or min(args.gait_budget, args.joints_budget) < 1:
        parser.error("--targets must be > 0 cm/min and the budgets >= 1 step")
    results: dict[str, Any] = {"targets_cm_per_min": args.targets}
    for name, key, budget in (
        ("gait", "QuadGait-Speed-v0", args.gait_budget),
        ("joints", "QuadGait-Speed-v0-joints", args.joints_budget),
    ):
        config = load_method_config("ppo", key)
        assert isinstance(config, RLConfig)
        config = replace(config, env_id="QuadGait-Speed-v0")
        print(f"PPO on {name}", flush=True)
        results[name] = learn_until(
            config, args.targets, budget, args.chunk, args.seeds, args.episode_steps
        )
    print("target cm/min | gait steps (wall s) | joints steps (wall s) | joints / gait")
    ratios: dict[str, float | None] = {}
    for target in args.targets:
        key = f"{target:g}"
        cells = []
        for name in ("gait", "joints"):
            hit = results[name]["reached"].get(key)
            budget = results[name]["budget"]
            cells.append(
                f"{hit['env_steps']} ({hit['wall_s']:.0f})" if hit else f"> {budget} (not reached)"
            )
        gait, joints = (results[n]["reached"].get(key) for n in ("gait", "joints"))
        ratios[key] = joints["env_steps"] / gait["env_steps"] if gait and joints else None
        ratio = f"{ratios[key]:.2f}x" if ratios[key] is not None else "-"
        print(f"{target:13.0f} | {cells[0]} | {cells[1]} | {ratio}")
    results["steps_ratio"] = ratios
    write_json_atomic(args.out, results)
    print(f"written {args.out}")


if __name__ == "__main__":
    main()

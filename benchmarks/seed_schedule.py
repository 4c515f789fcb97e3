"""The seed's schedule against the fixed crawl on held commands (QuadGait-Track-v0).

    python benchmarks/seed_schedule.py [--smoke] [--out runs/benchmarks/seed_schedule.json]

For each of a zero, a slow (1.5 cm/s) and a fast (5 cm/s) forward command held for the whole
episode: the mean leg power, the mean forward speed, the lift-offs and the cycle time and β in
force, for the hand-tuned ``crawl`` (β 0.75, cycle 1.2 s always) and ``crawl_seed`` (the seed's
§2.3 schedule: β 1 when stopped, the cycle longer for slower walks).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

import quadgait_env  # noqa: F401  (registers the ids)
from quadgait_env.envs.tasks.track import Command
from quadgait_env.io import write_json_atomic

COMMANDS = {"zero": (0.0, 0.0, 0.0), "slow": (0.015, 0.0, 0.0), "fast": (0.05, 0.0, 0.0)}


def held_command(preset: str, twist: tuple[float, float, float], steps: int) -> dict[str, Any]:
    """One episode of ``preset`` on a command held from the start (the first 2 s not scored)."""
    env = gym.make("QuadGait-Track-v0", preset=preset, max_episode_steps=steps + 1)
    u: Any = env.unwrapped
    env.reset(seed=0)
    u.task.program = [Command(0.0, twist, "held")]
    u.task._starts = [0.0]
    action = np.zeros(env.action_space.shape, dtype=np.float32)
    powers, speeds = [], []
    info: dict[str, Any] = {}
    for i in range(steps):
        _, _, _, _, info = env.step(action)
        if i * u.config.agent_dt_s >= 2.0:
            powers.append(info["power_w"])
            speeds.append(info["trunk_velocity"][0])
    env.close()
    return {
        "power_w": float(np.mean(powers)),
        "speed_mps": float(np.mean(speeds)),
        "lift_offs": int(info["lift_offs"]),
        "cycle_time_s": float(u.walker.cycle_time_now()),
        "beta": float(u.walker.params.beta),
    }


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--smoke", action="store_true", help="seconds: short episodes (tests)")
    parser.add_argument("--out", type=Path, default=Path("runs/benchmarks/seed_schedule.json"))
    args = parser.parse_args()
    steps = 90 if args.smoke else 400
    results: dict[str, Any] = {}
    for preset in ("crawl", "crawl_seed"):
        results[preset] = {}
        for label, twist in COMMANDS.items():
            r = held_command(preset, twist, steps)
            results[preset][label] = r
            print(
                f"{preset:<11} {label:<5} power {r['power_w']:.2f} W, vx {r['speed_mps']:.3f} m/s,"
                f" lift-offs {r['lift_offs']}, cycle {r['cycle_time_s']:.2f} s, β {r['beta']}"
            )
    write_json_atomic(args.out, results)
    print(f"written {args.out}")


if __name__ == "__main__":
    main()

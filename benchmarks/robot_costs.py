"""What a robot costs the walker and the env: every robot side by side in one process.

    python benchmarks/robot_costs.py [--rounds N] [--ticks N] [--steps N] [--smoke] [--out FILE]

One machine's timings drift by tens of percent over minutes, so robots are compared in
alternating rounds (a round per robot and configuration, in turn), and each figure is the median
over the rounds, with the median ratio to the ERS-210's in the same rounds.

**Walker tick** (``--ticks`` ticks a round). The walker runs open loop (no physics: it reads no
sensors) on a held arc request, the same fraction of each robot's transition-program twist, with
the rate limit on as in a simulation. Gaits measured:

- ``crawl`` and ``trot``: each robot's own preset. The cost of a tick depends on the gait as well
  as on the robot: each lift-off plans an air path (a placement from the future body path), so a
  gait that steps more often costs more per tick (the Go1's crawl has a 0.6 s cycle, the
  ERS-210's 1.2 s).
- ``crawl@ers210``: each robot's crawl with the ERS-210 crawl's cycle time, β and neutral phase,
  so that both plan the same number of air paths per second: what is left is the robot's own
  cost (its kinematics and, on the Go1, the ball-foot rolling).

**Env overhead** (``--steps`` agent steps a round): the time per agent step of
``QuadGait-Speed-v0`` (each robot's crawl) apart from the physics, measured inside the same env
steps (`env_throughput.step_split`; resets excluded), with the gait action held and with random
gait actions.
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics
import sys
import time
from pathlib import Path
from typing import Any

import gymnasium as gym

import quadgait_env  # noqa: F401  (registers the ids)
from quadgait_env.gait.walker import Walker
from quadgait_env.io import write_json_atomic
from quadgait_env.presets import GaitPreset, load_gait_presets
from quadgait_env.robots import ROBOTS, get_robot

sys.path.insert(0, str(Path(__file__).resolve().parent))
from env_throughput import step_split

#: The ERS-210 crawl's timing fields, copied onto every robot's crawl for ``crawl@ers210``.
TIMING_FIELDS = ("cycle_time_s", "beta", "neutral_phase")
#: The held request, as a fraction of the robot's transition-program twist (vx, vy, ω).
REQUEST_FRACTION = (0.5, 0.0, 0.5)


def gaits(robot: str) -> dict[str, GaitPreset]:
    """The gaits measured on ``robot``, by name."""
    own = load_gait_presets(robot)
    timing = load_gait_presets("ers210")["crawl"].params
    same = dataclasses.replace(
        own["crawl"].params, **{f: getattr(timing, f) for f in TIMING_FIELDS}
    )
    return {
        "crawl": own["crawl"],
        "trot": own["trot"],
        "crawl@ers210": dataclasses.replace(own["crawl"], params=same),
    }


def walker_for(robot: str, preset: GaitPreset) -> Walker:
    """A walker of ``preset`` on ``robot``, warmed up on its held request."""
    description = get_robot(robot)
    walker = Walker(description, preset.params, preset.walker)
    twist = description.env.program_twist
    walker.request(velocity=tuple(f * v for f, v in zip(REQUEST_FRACTION, twist, strict=True)))
    for _ in range(200):  # past the start and the compile
        walker.tick(0.008)
    return walker


def round_us(walker: Walker, ticks: int) -> float:
    """Mean µs per tick over ``ticks`` ticks."""
    start = time.perf_counter()
    for _ in range(ticks):
        walker.tick(0.008)
    return 1e6 * (time.perf_counter() - start) / ticks


def medians(
    samples: dict[tuple[str, str], list[float]], robots: list[str], names: list[str]
) -> dict[str, dict[str, dict[str, float]]]:
    """``{robot: {name: {median, min, ratio_to_ers210_median}}}`` of per-round samples."""
    out: dict[str, dict[str, dict[str, float]]] = {}
    for robot in robots:
        out[robot] = {}
        for name in names:
            mine, ers = samples[(robot, name)], samples[("ers210", name)]
            out[robot][name] = {
                "us_median": statistics.median(mine),
                "us_min": min(mine),
                "ratio_to_ers210_median": statistics.median(
                    a / b for a, b in zip(mine, ers, strict=True)
                ),
            }
    return out


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--rounds", type=int, default=30, help="rounds per robot and gait")
    parser.add_argument("--ticks", type=int, default=2000, help="walker ticks per round")
    parser.add_argument("--steps", type=int, default=400, help="env agent steps per round")
    parser.add_argument("--smoke", action="store_true", help="seconds: 2 short rounds")
    parser.add_argument("--out", type=Path, default=Path("runs/benchmarks/robot_costs.json"))
    args = parser.parse_args()
    rounds, ticks, steps = (2, 100, 20) if args.smoke else (args.rounds, args.ticks, args.steps)
    if min(rounds, ticks, steps) < 1:
        parser.error(f"--rounds, --ticks and --steps must be >= 1, got {rounds}, {ticks}, {steps}")
    robots = sorted(ROBOTS, key=lambda r: r != "ers210")  # the ERS-210 first
    gait_names = list(gaits("ers210"))
    walkers = {(r, g): walker_for(r, p) for r in robots for g, p in gaits(r).items()}
    envs = {r: gym.make("QuadGait-Speed-v0", robot=r) for r in robots}
    policies = ["hold", "random"]
    ticks_us: dict[tuple[str, str], list[float]] = {key: [] for key in walkers}
    env_us: dict[tuple[str, str], list[float]] = {(r, p): [] for r in robots for p in policies}
    wall = time.perf_counter()
    for _ in range(rounds):
        for key, walker in walkers.items():
            ticks_us[key].append(round_us(walker, ticks))
        for robot, env in envs.items():
            for policy in policies:
                env_us[(robot, policy)].append(step_split(env, steps, policy)[1])
    results: dict[str, Any] = {
        "rounds": rounds,
        "ticks_per_round": ticks,
        "steps_per_round": steps,
        "walker_tick": medians(ticks_us, robots, gait_names),
        "env_overhead": medians(env_us, robots, policies),
    }
    for robot in robots:
        for gait in gait_names:
            walker, e = walkers[(robot, gait)], results["walker_tick"][robot][gait]
            e["lift_offs_per_s"] = walker.counters.lift_offs / walker.t
            print(
                f"tick {robot:<7} {gait:<13} {e['us_median']:5.1f} us (min {e['us_min']:.1f})"
                f"  x{e['ratio_to_ers210_median']:.2f} of the ERS-210's,"
                f" {e['lift_offs_per_s']:.1f} lift-offs/s"
            )
    for robot in robots:
        for policy in policies:
            e = results["env_overhead"][robot][policy]
            print(
                f"env overhead {robot:<7} {policy:<7} {e['us_median']:5.0f} us per agent step"
                f" apart from the physics  x{e['ratio_to_ers210_median']:.2f} of the ERS-210's"
            )
    for env in envs.values():
        env.close()
    results["wall_s"] = time.perf_counter() - wall
    write_json_atomic(args.out, results, default=float)
    print(f"written {args.out} ({results['wall_s']:.0f} s)")


if __name__ == "__main__":
    main()

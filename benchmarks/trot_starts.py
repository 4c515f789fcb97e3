"""Starts from standing: trots of every cycle time set off at full speed, with and without the
walker's first step brought forward (`WalkerConfig.first_step_s`).

    python benchmarks/trot_starts.py [--robot ers210 | go1] [--betas 0.55 0.6]
        [--cycles 0.4 0.6 0.8 1.0 1.3] [--seeds 20] [--seed-base 300] [--seconds 3]
        [--first-steps 10 0.2] [--friction 0.6 1.2] [--smoke] [--out FILE]

Each trot (the robot's ``trot`` preset with β and cycle time set) starts standing on
``QuadGait-Speed-v0`` (the request full speed ahead, clamped to the gait's ``max_velocity()``)
and walks ``--seconds``, on ``--seeds`` episode seeds, each drawing its paw and floor friction
from ``--friction`` (`robustness.py`'s 0.6–1.2 around the ERS-210's 1.0; the Go1's paws are
0.6, and its trot at full speed falls on a floor of 0.8 and more, start or not) and its trunk
mass scale from 0.9–1.1, once per walker
``first_step_s`` of ``--first-steps`` (default 10 s and the robot's own: 0.2 s for the ERS-210,
0.25 s for the Go1): 10 s is the walker before the setting (a trot's diagonal pair due in the
air at the start waits for its next cycle and the other pair lifts off half a cycle in,
whatever the cycle). Per case: the falls, the time of the first
lift-off (the latest over the starts, at the agent step's resolution) and the forward speed
(a fallen start's distance over its time). Writes ``FILE`` (default
``runs/benchmarks/trot_starts.json``).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from robustness import episode  # the benchmark beside this one

import quadgait_env  # noqa: F401  (registers the ids)
from agents.evaluation import aggregate
from quadgait_env.envs.config import EnvConfig
from quadgait_env.gait.walker_types import WalkerConfig
from quadgait_env.io import write_json_atomic

#: Trunk mass scale drawn per episode (`robustness.py`'s).
MASS_SCALE = [0.9, 1.1]


def start(
    robot: str,
    beta: float,
    cycle_s: float,
    first_step_s: float,
    seed: int,
    steps: int,
    friction: list[float],
) -> dict[str, Any]:
    """One start (`robustness.episode`): whether it fell, when the first foot lifted off and
    the forward speed."""
    kwargs = {
        "gait_overrides": {"beta": beta, "cycle_time_s": cycle_s},
        "walker_overrides": {"first_step_s": first_step_s},
        "friction_range": friction,
        "trunk_mass_scale_range": MASS_SCALE,
    }
    return episode("trot", robot, seed, steps, kwargs)


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--robot", default="ers210")
    parser.add_argument("--betas", type=float, nargs="+", default=[0.55, 0.6])
    parser.add_argument("--cycles", type=float, nargs="+", default=[0.4, 0.6, 0.8, 1.0, 1.3])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--seed-base", type=int, default=300)
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--first-steps", type=float, nargs="+", default=None)
    parser.add_argument("--friction", type=float, nargs=2, default=[0.6, 1.2])
    parser.add_argument("--smoke", action="store_true", help="seconds: one trot, 2 short starts")
    parser.add_argument("--out", type=Path, default=Path("runs/benchmarks/trot_starts.json"))
    args = parser.parse_args()
    if args.first_steps is None:
        args.first_steps = [10.0, WalkerConfig.for_robot(args.robot).first_step_s]
    if args.smoke:
        args.betas, args.cycles, args.seeds, args.seconds = args.betas[:1], [0.8], 2, 0.5
    if args.seeds < 1 or args.seconds <= 0.0:
        parser.error(f"--seeds must be >= 1 and --seconds > 0, got {args.seeds}, {args.seconds}")
    steps = max(1, round(args.seconds / EnvConfig(robot=args.robot).agent_dt_s))
    seeds = list(range(args.seed_base, args.seed_base + args.seeds))
    results: dict[str, Any] = {
        "robot": args.robot,
        "seeds": seeds,
        "seconds": args.seconds,
        "friction_range": args.friction,
        "trunk_mass_scale_range": MASS_SCALE,
        "cases": [],
    }
    for beta in args.betas:
        for cycle in args.cycles:
            for first in args.first_steps:
                runs = [
                    start(args.robot, beta, cycle, first, s, steps, args.friction) for s in seeds
                ]
                lifts = [r["first_lift_off_s"] for r in runs if r["first_lift_off_s"] is not None]
                speed = aggregate([r["speed_cm_per_min"] for r in runs])
                case = {
                    "beta": beta,
                    "cycle_time_s": cycle,
                    "first_step_s": first,
                    "falls": sum(r["fell"] for r in runs),
                    "starts": len(runs),
                    "first_lift_off_s": max(lifts) if lifts else None,
                    "speed_cm_per_min": speed["mean"],
                    "speed_cm_per_min_ci95": speed["ci95"],
                }
                results["cases"].append(case)
                lift = "-" if not lifts else f"{max(lifts):.2f} s"
                print(
                    f"β {beta:.2f} cycle {cycle:.2f} s first_step_s {first:5.2f}: falls "
                    f"{case['falls']:2d}/{len(runs)}, first lift-off {lift}, "
                    f"{speed['mean']:6.1f} ± {speed['ci95']:.1f} cm/min",
                    flush=True,
                )
                write_json_atomic(args.out, results)
    print(f"written {args.out}")


if __name__ == "__main__":
    main()

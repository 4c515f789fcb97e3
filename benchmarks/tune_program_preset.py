"""Random search for a preset that survives the walker's transition program (the script that
produced the Go1-scale crawl in ``quadgait_env/presets/go1.yaml``; about 25 minutes).

    python benchmarks/tune_program_preset.py [--robot go1] [--preset crawl] [--smoke]
        [--out runs/benchmarks/tune_program_preset_go1.json]

The score of a parameter set is the time it walks the scripted tour and 60 s of random
transitions (`quadgait_env.gait.program`: requests at random instants, a request at every tick
for a second, β and cycle-time changes, crawl -> trot -> crawl) before the trunk tips past 60°,
summed over program seeds; a fall ends a candidate's seeds early.

1. Wide: ``--wide`` uniform draws over the ranges of `WIDE` on seeds 0 and 1.
2. Narrow: ``--narrow`` draws within `NARROW_WIDTH` of the per-field median of the stage-1 sets
   that survived both, on seeds 0 to 3.
3. Held out: the best ``--finalists`` of stage 2, rounded to 3 decimals (as a preset file holds
   them), on seeds 4 to 13; the one with the most survivals wins, ties going to the one that
   turns most accurately (the largest relative error of the measured turning rate over
   `TURNS`, the requests of ``walk_figures.py``'s turning figure), then to the longest total.

Why a search and not CMA-ES on the speed: an open-loop crawl on a robot whose legs weigh 60 %
of it tips onto the corner of the swinging leg unless stance, cycle and sway are right, and
survival time is a flat, all-or-nothing score that a random search covers well.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

import numpy as np

from quadgait_env.envs.runner import WalkerSim, WalkerSimOptions
from quadgait_env.gait.program import ProgramPlayer, walker_program
from quadgait_env.io import write_json_atomic
from quadgait_env.presets import GaitPreset, load_gait_presets
from quadgait_env.robots import get_robot

#: Stage 1's ranges (the Go1-scale robot's).
WIDE: dict[str, tuple[float, float]] = {
    "body_height_m": (0.22, 0.31),
    "neutral_front_y_m": (0.12, 0.17),
    "neutral_hind_y_m": (0.12, 0.17),
    "neutral_front_x_m": (0.15, 0.23),
    "neutral_hind_x_m": (-0.23, -0.15),
    "sway_m": (0.0, 0.035),
    "cycle_time_s": (0.6, 1.0),
    "step_height_m": (0.03, 0.07),
    "lift_velocity_mps": (0.05, 0.4),
    "touchdown_velocity_mps": (0.05, 0.4),
}
#: Stage 2's half-widths around the stage-1 median.
NARROW_WIDTH: dict[str, float] = {
    "body_height_m": 0.03,
    "neutral_front_y_m": 0.02,
    "neutral_hind_y_m": 0.02,
    "neutral_front_x_m": 0.03,
    "neutral_hind_x_m": 0.03,
    "sway_m": 0.01,
    "cycle_time_s": 0.1,
    "step_height_m": 0.015,
    "lift_velocity_mps": 0.1,
    "touchdown_velocity_mps": 0.1,
}
#: The program: a 20 s scripted tour, then this many seconds of random transitions.
TOUR_S, PROGRAM_S = 20.0, 60.0
#: The turning requests of the tie-break, as fractions of the robot's program twist: in place
#: both ways at the program's largest ω, and an arc (``walk_figures.py``'s, scaled).
TURNS: tuple[tuple[float, float, float], ...] = (
    (0.0, 0.0, 1.0),
    (0.0, 0.0, -1.0),
    (5 / 7, 0.0, 5 / 12),
)


def turning_error(robot: str, preset: GaitPreset, seconds: float = 8.0) -> float:
    """The largest relative error of the measured turning rate over `TURNS` (3 s to settle)."""
    worst = 0.0
    for fx, fy, fw in TURNS:
        ws = WalkerSim(preset.params, WalkerSimOptions(walker=preset.walker), robot=robot)
        tx, ty, tw = ws.sim.robot.env.program_twist
        accepted = float(ws.walker.request(velocity=(fx * tx, fy * ty, fw * tw)).velocity_b[2])
        ws.run(3.0)
        measured = ws.turn_rate(seconds)
        worst = max(worst, abs(measured - accepted) / abs(accepted))
    return worst


def survival_s(robot: str, preset: GaitPreset, seed: int, program_s: float = PROGRAM_S) -> float:
    """Seconds of the program walked before a fall (the whole program: no fall)."""
    ws = WalkerSim(preset.params, WalkerSimOptions(walker=preset.walker), robot=robot)
    walker = ws.walker
    t0 = walker.t
    tour, program = walker_program(walker, np.random.default_rng(seed), program_s, TOUR_S)
    player = ProgramPlayer(tour + program)
    end = TOUR_S + program_s + 1.0
    while walker.t < t0 + end:
        player(walker)
        ws.tick()
        if ws.sim.torso_upright() < 0.5:
            return walker.t - t0
    return end


def score(
    robot: str, base: GaitPreset, changes: dict[str, float], seeds: range, program_s: float
) -> list[float]:
    preset = GaitPreset(base.name, base.params.replace(**changes), base.walker, base.description)
    out = []
    full = TOUR_S + program_s + 1.0
    for seed in seeds:
        out.append(survival_s(robot, preset, seed, program_s))
        if out[-1] < full:
            break
    return out


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--robot", default="go1")
    parser.add_argument("--preset", default="crawl")
    parser.add_argument("--wide", type=int, default=40)
    parser.add_argument("--narrow", type=int, default=30)
    parser.add_argument("--finalists", type=int, default=3)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--smoke", action="store_true", help="seconds: 2 + 2 draws, short runs")
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args()
    get_robot(args.robot)
    out = args.out or Path(f"runs/benchmarks/tune_program_preset_{args.robot}.json")
    if args.smoke:
        args.wide, args.narrow, args.finalists = 2, 2, 1
    program_s = 4.0 if args.smoke else PROGRAM_S
    full = TOUR_S + program_s + 1.0
    base = load_gait_presets(args.robot)[args.preset]
    rng = np.random.default_rng(args.seed)
    wall = time.perf_counter()
    wide: list[dict[str, Any]] = []
    for _ in range(args.wide):
        ch = {n: float(rng.uniform(*b)) for n, b in WIDE.items()}
        wide.append({"changes": ch, "survival_s": score(args.robot, base, ch, range(2), program_s)})
    survivors = [
        r["changes"] for r in wide if min(r["survival_s"]) >= full and len(r["survival_s"]) == 2
    ]
    pool = survivors or [r["changes"] for r in wide]
    centre = {n: float(np.median([c[n] for c in pool])) for n in WIDE}
    narrow: list[dict[str, Any]] = []
    for _ in range(args.narrow):
        ch = {n: centre[n] + NARROW_WIDTH[n] * float(rng.uniform(-1.0, 1.0)) for n in WIDE}
        ch["sway_m"] = max(ch["sway_m"], 0.0)
        narrow.append(
            {"changes": ch, "survival_s": score(args.robot, base, ch, range(4), program_s)}
        )
    narrow.sort(key=lambda r: -float(np.sum(r["survival_s"])))
    finals: list[dict[str, Any]] = []
    for r in narrow[: args.finalists]:
        ch = {n: round(v, 3) for n, v in r["changes"].items()}
        preset = GaitPreset(base.name, base.params.replace(**ch), base.walker)
        held = [survival_s(args.robot, preset, s, program_s) for s in range(4, 14)]
        survived = sum(h >= full for h in held)
        turn = turning_error(args.robot, preset, 1.0 if args.smoke else 8.0)
        finals.append(
            {
                "changes": ch,
                "held_out_survival_s": held,
                "survived": survived,
                "turning_error": turn,
            }
        )
        print(f"finalist {ch}: {survived}/10 held-out programs, turning error {100 * turn:.1f} %")
    finals.sort(
        key=lambda r: (-r["survived"], r["turning_error"], -float(np.sum(r["held_out_survival_s"])))
    )
    results = {
        "robot": args.robot,
        "preset": args.preset,
        "stage1_centre": centre,
        "stage1_survivors": len(survivors),
        "wide": wide,
        "narrow": narrow,
        "finalists": finals,
        "best": finals[0]["changes"],
        "wall_s": time.perf_counter() - wall,
    }
    write_json_atomic(out, results, default=float)
    print(f"best {finals[0]['changes']} ({finals[0]['survived']}/10 held out); written {out}")


if __name__ == "__main__":
    main()

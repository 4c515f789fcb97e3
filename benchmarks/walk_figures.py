"""The walker issue's figures, measured in MuJoCo (about half a minute; ``--smoke`` in CI).

    python benchmarks/walk_figures.py [--robot ers210 | go1] [--quick | --smoke]
        [--walker-overrides JSON] [--out FILE]

1. Straight-line speed of each hand-tuned preset (``quadgait_env/presets/<robot>.yaml``; 20 s
   after a 2 s start at the preset's fastest request; cm/min and body lengths per second, fall,
   foot slip).
2. The transition program (scripted tour + 60 s of random transitions) over several seeds: falls,
   transitions, the largest jump of the planned body velocity at a stitch, foot slip.
3. Turning in place and on an arc: measured ω against the accepted request at steady state.
4. The stance spread at each preset's fastest accepted turn in place (the seed's spread: +20 %
   there): at the placements, each stance foot's lateral offset in the planned body frame as it
   passes its neutral point over the neutral point's; and in MuJoCo, the mean |y| of the paws in
   contact over that of the robot standing.
5. The walker's ``tick`` cost against the physics of one control period (four 2 ms steps),
   measured side by side in one run.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from pathlib import Path
from typing import Any

import numpy as np

from quadgait_env.envs.metrics import FootSlipMeter
from quadgait_env.envs.runner import WalkerSim, WalkerSimOptions
from quadgait_env.frames import to_body
from quadgait_env.gait.program import ProgramPlayer, walker_program
from quadgait_env.gait.steady_tick import interpreted_ticks
from quadgait_env.io import write_json_atomic
from quadgait_env.presets import GaitPreset, load_gait_presets
from quadgait_env.robots import RobotDescription, get_robot

#: The robot of this run (``--robot``).
ROBOT: RobotDescription = get_robot("ers210")


def _sim(preset: GaitPreset) -> WalkerSim:
    return WalkerSim(preset.params, WalkerSimOptions(walker=preset.walker), robot=ROBOT)


def _scaled(twist: tuple[float, float, float]) -> tuple[float, float, float]:
    """An ERS-210 request scaled to the robot (by its transition programs' twist)."""
    ers = get_robot("ers210").env.program_twist
    mine = ROBOT.env.program_twist
    vx, vy, w = (t * (m / e) for t, m, e in zip(twist, mine, ers, strict=True))
    return (vx, vy, w)


def straight_speed(preset: GaitPreset, seconds: float = 20.0) -> dict[str, float | bool]:
    ws = _sim(preset)
    # Far past every limit: the body path and the gait speed limit clamp it to the fastest walk.
    report = ws.walker.request(velocity=(10.0, 0.0, 0.0))
    ws.run(2.0)
    start = ws.sim.torso_position()
    meter, upright = FootSlipMeter(), 1.0
    for _ in range(round(seconds / ws.control_dt)):
        ws.tick(meter)
        upright = min(upright, ws.sim.torso_upright())
    moved = ws.sim.torso_position() - start
    return {
        "planned_cm_per_min": 6000 * float(report.velocity_b[0]),
        "speed_cm_per_min": 6000 * float(moved[0]) / seconds,
        "speed_mps": float(moved[0]) / seconds,
        "body_lengths_per_s": float(moved[0]) / seconds / ROBOT.body_length_m,
        "lateral_drift_cm_per_min": 6000 * float(moved[1]) / seconds,
        "fell": upright < 0.5,
        "foot_slip_mm_per_stance": meter.mean_slip_mm(),
    }


def transition_program(
    preset: GaitPreset, seed: int, program_s: float = 60.0
) -> dict[str, float | int | bool]:
    ws = _sim(preset)
    walker = ws.walker
    t0 = walker.t
    tour, program = walker_program(walker, np.random.default_rng(seed), program_s)
    player = ProgramPlayer(tour + program)
    meter, upright, jumps = FootSlipMeter(), 1.0, [0.0]
    walker.on_stitch = lambda event: jumps.append(event.velocity_jump)
    while walker.t < t0 + 20.0 + program_s + 1.0:
        player(walker)
        ws.tick(meter)
        upright = min(upright, ws.sim.torso_upright())
    return {
        "seed": seed,
        "transitions": len(program),
        "stitches": ws.last.counters.stitches,
        "fell": upright < 0.5,
        "max_planned_velocity_jump": max(jumps),
        "foot_slip_mm_per_stance": meter.mean_slip_mm(),
        "stances": len(meter.stances),
    }


def turning(
    preset: GaitPreset, twist: tuple[float, float, float], seconds: float = 8.0
) -> dict[str, float]:
    ws = _sim(preset)
    accepted = ws.walker.request(velocity=twist).velocity_b
    ws.run(3.0)
    measured = ws.turn_rate(seconds)
    return {
        "requested_omega": float(twist[2]),
        "accepted_omega": float(accepted[2]),
        "measured_omega": measured,
        "relative_error": abs(measured - float(accepted[2])) / abs(float(accepted[2])),
    }


def spread(preset: GaitPreset, seconds: float = 6.0) -> dict[str, float]:
    """The stance width turning in place at the gait's fastest accepted turn, over the width
    standing: the mean |y| of the paws in contact, in the trunk's heading frame (seed §2.3:
    "the maximum spread was 20 %, occurring during fast turning")."""

    def width(ws: WalkerSim, ticks: int) -> float:
        samples = []
        for _ in range(ticks):
            ws.tick()
            yaw = ws.sim.torso_yaw()
            trunk = ws.sim.torso_position()
            for paw, down in zip(ws.sim.paw_positions(), ws.sim.paw_contacts(), strict=True):
                if down:
                    samples.append(abs(float(to_body(paw[:2] - trunk[:2], yaw)[1])))
        return float(np.mean(samples))

    standing = _sim(preset)
    still = width(standing, round(1.0 / standing.control_dt))
    ws = _sim(preset)
    fastest = float(ws.walker.max_velocity()[2])
    ws.walker.request(velocity=(0.0, 0.0, fastest))
    ws.run(3.0)
    placed = _placement_spread(ws, seconds)
    turning = width(ws, round(seconds / ws.control_dt))
    return {
        "fastest_turn_radps": fastest,
        "turn_spread": preset.params.turn_spread,
        "placement_spread_factor": float(np.mean(placed)),
        "placement_spread_min": float(np.min(placed)),
        "placement_spread_max": float(np.max(placed)),
        "width_standing_m": still,
        "width_turning_m": turning,
        "spread_factor": turning / still,
    }


def _placement_spread(ws: WalkerSim, seconds: float) -> list[float]:
    """Each stance foot's |y| in the planned body frame as its leg passes the neutral point of
    its stance, over the neutral point's |y| (the placement's spread)."""
    params = ws.walker.params
    neutral_y = np.abs(params.neutral_b()[:, 1])
    at = 1.0 - params.beta + params.beta * params.neutral_phase
    before = ws.last.leg_phase.copy()
    factors = []
    for _ in range(round(seconds / ws.control_dt)):
        out = ws.tick()
        for i in range(len(neutral_y)):
            if out.down[i] and before[i] < at <= out.leg_phase[i]:
                foot = to_body(out.feet_w[i, :2] - out.body_pose[:2], float(out.body_pose[2]))
                factors.append(abs(float(foot[1])) / neutral_y[i])
        before = out.leg_phase.copy()
    return factors


def tick_cost(preset: GaitPreset, ticks: int = 3000) -> dict[str, float]:
    """The walker's tick against the physics of a control period, µs, and the same with every
    tick interpreted (`interpreted_ticks`, right after, on the same walk)."""
    out = _tick_cost(preset, ticks)
    with interpreted_ticks():
        slow = _tick_cost(preset, ticks)
    return {**out, **{f"interpreted_{key}": value for key, value in slow.items()}}


def _tick_cost(preset: GaitPreset, ticks: int) -> dict[str, float]:
    ws = _sim(preset)
    walker, sim = ws.walker, ws.sim
    walker.request(velocity=_scaled((0.05, 0.0, 0.3)))
    t_walker = t_physics = 0.0
    for k in range(ticks):
        a = time.perf_counter()
        out = walker.tick(ws.control_dt)
        b = time.perf_counter()
        sim.set_targets(out.joint_targets)
        c = time.perf_counter()
        sim.step(ws.n_substeps)  # mj_step x 4 and the servos' target velocities (one vector op)
        e = time.perf_counter()
        if k >= 100:  # warm-up
            t_walker += b - a
            t_physics += e - c
    n = ticks - 100
    return {
        "walker_tick_us": 1e6 * t_walker / n,
        "physics_period_us": 1e6 * t_physics / n,
        "ratio": t_walker / t_physics,
    }


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--quick", action="store_true", help="fewer seeds and shorter runs")
    parser.add_argument(
        "--smoke", action="store_true", help="seconds: one preset, one seed, short runs (tests)"
    )
    parser.add_argument("--robot", default="ers210", help="robot name (ers210, go1)")
    parser.add_argument(
        "--seed-base",
        type=int,
        default=0,
        help="first program seed (100 for the Go1: its crawl was tuned on seeds 0 to 13)",
    )
    parser.add_argument(
        "--walker-overrides",
        type=json.loads,
        default={},
        help="walker settings over every preset's (JSON, e.g. '{\"retarget_swing\": true}')",
    )
    parser.add_argument("--out", type=Path, default=None, help="default runs/benchmarks/...")
    args = parser.parse_args()
    global ROBOT
    ROBOT = get_robot(args.robot)
    suffix = "" if args.robot == "ers210" else f"_{args.robot}"
    out = args.out or Path(f"runs/benchmarks/walk_figures{suffix}.json")
    presets = {
        name: dataclasses.replace(p, walker=p.walker.updated(args.walker_overrides))
        for name, p in load_gait_presets(args.robot).items()
    }
    results: dict[str, Any] = {"robot": args.robot, "body_length_m": ROBOT.body_length_m}
    results["walker_overrides"] = args.walker_overrides
    n_seeds = 1 if args.smoke else 2 if args.quick else 10
    seeds = range(args.seed_base, args.seed_base + n_seeds)
    seconds, program_s, ticks = (1.0, 2.0, 200) if args.smoke else (20.0, 60.0, 3000)
    wall = time.perf_counter()

    chosen = {"crawl": presets["crawl"]} if args.smoke else presets
    straight = {name: straight_speed(p, seconds) for name, p in chosen.items()}
    results["straight"] = straight
    for name, r in straight.items():
        planned, speed = r["planned_cm_per_min"], r["speed_cm_per_min"]
        slip = r["foot_slip_mm_per_stance"]
        print(
            f"straight {name:<11} {speed:7.0f} cm/min = {r['body_lengths_per_s']:.2f} body"
            f" lengths/s (planned {planned:.0f}), fell={r['fell']}, slip {slip:.2f} mm/stance"
        )

    programs = [transition_program(presets["crawl"], s, program_s) for s in seeds]
    results["program"] = programs
    for r in programs:
        jump, slip = r["max_planned_velocity_jump"], r["foot_slip_mm_per_stance"]
        print(
            f"program seed {r['seed']}: {r['transitions']} transitions, fell={r['fell']},"
            f" max |dv| at a stitch {jump:.1e}, slip {slip:.2f} mm"
        )

    turn_s = 2.0 if args.smoke else 8.0
    turns = {
        "in_place_left": turning(presets["crawl"], (0.0, 0.0, 1.0), turn_s),
        "in_place_right": turning(presets["crawl"], (0.0, 0.0, -1.0), turn_s),
        "arc": turning(presets["crawl"], _scaled((0.05, 0.0, 0.25)), turn_s),
    }
    results["turning"] = turns
    for name, r in turns.items():
        accepted, measured, err = (
            r["accepted_omega"],
            r["measured_omega"],
            100 * r["relative_error"],
        )
        print(
            f"turn {name:<15} accepted {accepted:.3f}, measured {measured:.3f} rad/s ({err:.1f} %)"
        )

    spreads = {name: spread(p, 2.0 if args.smoke else 6.0) for name, p in chosen.items()}
    results["spread"] = spreads
    for name, r in spreads.items():
        print(
            f"spread {name:<11} at {r['fastest_turn_radps']:.3f} rad/s: placements x"
            f"{r['placement_spread_factor']:.3f} ({r['placement_spread_min']:.3f}-"
            f"{r['placement_spread_max']:.3f}), paws in contact x{r['spread_factor']:.3f} "
            f"(turn_spread {r['turn_spread']:.2f})"
        )

    tc = tick_cost(presets["crawl"], ticks)
    results["tick_cost"] = tc
    tick_us, physics_us = tc["walker_tick_us"], tc["physics_period_us"]
    print(
        f"walker tick {tick_us:.1f} us vs physics of a control period {physics_us:.1f} us:"
        f" {100 * tc['ratio']:.0f} % (every tick interpreted {tc['interpreted_walker_tick_us']:.1f}"
        f" us: {100 * tc['interpreted_ratio']:.0f} %)"
    )
    results["wall_s"] = time.perf_counter() - wall
    write_json_atomic(out, results, default=float)
    print(f"written {out} ({results['wall_s']:.0f} s)")


if __name__ == "__main__":
    main()

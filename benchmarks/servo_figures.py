"""The walker at its servos: how often the rate limit acts, how far the commanded stance feet are
from the planned no-slip feet, and what the air-path profile changes (about two minutes;
``--smoke`` in CI).

    python benchmarks/servo_figures.py [--robot ers210 | go1] [--smoke] [--out FILE]

For each walker set-up of `VARIANTS`: the air-path profile (`WalkerConfig.air_path`: the seed's
cubic halves, the held profile), with the lift as the gait asks or planned within half the
servos' speed (`WalkerConfig.lift_servo_share` 0.5), the swings re-planned at every change
(`retarget_swing`), and a foot held back by the servos landing where they put it
(`land_at_servos`):

1. ``program``: the walker alone (its commanded joints are the servo targets; no physics needed)
   over the transition program of `walk_figures` (from the crawl: scripted tour, then random
   transitions to the trot and others): the share of joint-ticks the servo-rate limit clipped,
   the stance feet of the commanded joints (forward kinematics) against the planned feet (p99
   and max over down-leg ticks), and the largest change of the commanded trunk velocity in a
   tick beside the planned body path's.
2. ``presets``, for every preset: the fastest straight walk in MuJoCo (20 s after a 2 s start,
   as `walk_figures`): accepted and walked speed, fall, foot slip, and the rate-limited share
   of the walker walking it. And ``lift_load``: the air path's vertical motion alone (step
   height, lift and set-down speeds, no forward speed) at the neutral stance, its peak joint
   rate over the servo limit. Above 1 the servos cannot lift the foot as planned at any speed.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import walk_figures

from quadgait_env.gait import Walker
from quadgait_env.gait.air_path import plan_air_path
from quadgait_env.gait.kinematics import LegKinematics
from quadgait_env.gait.program import ProgramPlayer, walker_program
from quadgait_env.io import write_json_atomic
from quadgait_env.presets import GaitPreset, load_gait_presets
from quadgait_env.robots import RobotDescription, get_robot

#: Walker tick, s (the AIBO's 8 ms servo period).
DT = 0.008


#: The walker set-ups compared: walker settings over each preset's, by name.
#: (Each names ``retarget_swing``, the walker's default since it measured safer, so that the
#: rows stay the same set-ups whatever the default.)
VARIANTS: dict[str, dict[str, Any]] = {
    "seed": {"retarget_swing": False},
    "held": {"air_path": "held", "retarget_swing": False},
    "seed_lift_0.5": {"lift_servo_share": 0.5, "retarget_swing": False},
    "held_lift_0.5": {"air_path": "held", "lift_servo_share": 0.5, "retarget_swing": False},
    "retarget": {"retarget_swing": True},
    "retarget_lift_0.5": {"retarget_swing": True, "lift_servo_share": 0.5},
    "retarget_land": {"retarget_swing": True, "land_at_servos": True},
    "retarget_lift_0.5_land": {
        "retarget_swing": True,
        "lift_servo_share": 0.5,
        "land_at_servos": True,
    },
}


def _variant(preset: GaitPreset, name: str) -> GaitPreset:
    return dataclasses.replace(preset, walker=preset.walker.updated(VARIANTS[name]))


def program(
    preset: GaitPreset, robot: RobotDescription, seed: int, program_s: float
) -> dict[str, float]:
    walker = Walker(robot, preset.params, preset.walker)
    kin = LegKinematics(robot)
    tour, events = walker_program(walker, np.random.default_rng(seed), program_s)
    player = ProgramPlayer(tour + events)
    end = walker.t + 20.0 + program_s + 1.0
    errors: list[float] = []
    ticks, limited0 = 0, walker.counters.rate_limited
    trunk: list[np.ndarray] = []
    planned: list[np.ndarray] = []
    footholds: list[float] = []
    down = walker.last.down.copy()
    while walker.t < end:
        player(walker)
        out = walker.tick(DT)
        ticks += 1
        footholds.extend(_foothold_errors(walker, down, out))
        down = out.down.copy()
        feet = kin.forward(out.joint_targets.reshape(4, 3))
        gap = np.linalg.norm(feet - out.feet_b, axis=1)
        errors.extend(gap[out.down].tolist())
        # The commanded trunk: the body path shifted by the sway (body frame offset).
        x, y, th = out.body_pose.tolist()
        ox, oy = out.trunk_offset_b.tolist()
        c, s = np.cos(th), np.sin(th)
        trunk.append(np.array([x + c * ox - s * oy, y + s * ox + c * oy]))
        planned.append(out.body_velocity[:2].copy())
    e = np.array(errors) * 1e3
    trunk_v = np.diff(np.array(trunk), axis=0) / DT
    return {
        "seed": seed,
        "ticks": ticks,
        "rate_limited_share": (walker.counters.rate_limited - limited0) / (12 * ticks),
        "stance_foot_error_p99_mm": float(np.percentile(e, 99)),
        "stance_foot_error_max_mm": float(np.max(e)),
        "stance_foot_error_mean_mm": float(np.mean(e)),
        "foothold_error_mean_mm": 1e3 * float(np.mean(footholds)),
        "foothold_error_max_mm": 1e3 * float(np.max(footholds)),
        "planned_velocity_change_max_mps": float(
            np.max(np.linalg.norm(np.diff(np.array(planned), axis=0), axis=1))
        ),
        "trunk_velocity_change_max_mps": float(
            np.max(np.linalg.norm(np.diff(trunk_v, axis=0), axis=1))
        ),
    }


def _foothold_errors(walker: Walker, before: np.ndarray, out: Any) -> list[float]:
    """For each foot that has just landed: how far from where the walker would place it now,
    with the body path as it is at touchdown (`Walker.touchdown_target`: the placement of a
    swing planned with every request it has seen)."""
    return [
        float(np.hypot(*(out.feet_w[i, :2] - walker.touchdown_target(int(i))[:2])))
        for i in np.flatnonzero(out.down & ~before)
    ]


def straight(preset: GaitPreset, robot: RobotDescription, seconds: float) -> dict[str, Any]:
    """`walk_figures.straight_speed`; a walk that fell before any stance ended has no slip
    (None, not NaN, in the file)."""
    walk_figures.ROBOT = robot
    walk: dict[str, Any] = dict(walk_figures.straight_speed(preset, seconds))
    if math.isnan(walk["foot_slip_mm_per_stance"]):
        walk["foot_slip_mm_per_stance"] = None
    return walk


def lift_load(preset: GaitPreset, robot: RobotDescription) -> float:
    """The vertical motion's peak joint rate over the servo limit, at the neutral stance."""
    p = preset.params
    kin = LegKinematics(robot)
    limit = robot.servo_speed_max[:12].reshape(4, 3)
    air_s = (1.0 - p.beta) * p.cycle_time_s
    path = plan_air_path(
        (0.0, 0.0, 0.0),
        (0.0, 0.0, 0.0),
        air_s,
        p.step_height_m,
        p.lift_velocity_mps,
        p.touchdown_velocity_mps,
    )
    feet = np.zeros((4, 3))
    feet[:, :2] = p.neutral_b()
    worst = 0.0
    for u in np.linspace(0.0, 1.0, 201):
        z, dz = path.values(u)[2], path.values(u, 1)[2]
        feet[:, 2] = robot.paw_radius - p.body_height_m + z
        jac = kin.jacobian(kin.inverse(feet).q)
        for i in range(4):
            rates = np.linalg.solve(jac[i], np.array([0.0, 0.0, dz]))
            worst = max(worst, float(np.max(np.abs(rates) / limit[i])))
    return worst


def straight_load(preset: GaitPreset, robot: RobotDescription, seconds: float) -> float:
    """The rate-limited share of joint-ticks walking straight at the gait's fastest (walker)."""
    walker = Walker(robot, preset.params, preset.walker)
    walker.request(velocity=(10.0, 0.0, 0.0))
    for _ in range(round(2.0 / DT)):
        walker.tick(DT)
    before, ticks = walker.counters.rate_limited, round(seconds / DT)
    for _ in range(ticks):
        walker.tick(DT)
    return (walker.counters.rate_limited - before) / (12 * ticks)


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--smoke", action="store_true", help="one preset, short runs (tests)")
    parser.add_argument("--robot", default="ers210", help="robot name (ers210, go1)")
    parser.add_argument("--seeds", type=int, default=3, help="transition programs per preset")
    parser.add_argument("--out", type=Path, default=None, help="default runs/benchmarks/...")
    args = parser.parse_args()
    robot = get_robot(args.robot)
    suffix = "" if args.robot == "ers210" else f"_{args.robot}"
    out = args.out or Path(f"runs/benchmarks/servo_figures{suffix}.json")
    presets = load_gait_presets(args.robot)
    chosen = {"crawl": presets["crawl"]} if args.smoke else presets
    seeds = range(1 if args.smoke else args.seeds)
    program_s, seconds = (2.0, 1.0) if args.smoke else (60.0, 20.0)
    wall = time.perf_counter()
    results: dict[str, Any] = {"robot": args.robot, "program": {}, "presets": {}}
    # The transition program starts from the crawl (as `walk_figures`) and visits the others.
    for variant in VARIANTS:
        runs = [program(_variant(presets["crawl"], variant), robot, s, program_s) for s in seeds]
        summary = results["program"][variant] = {
            "runs": runs,
            "rate_limited_share": float(np.mean([r["rate_limited_share"] for r in runs])),
            "stance_foot_error_p99_mm": max(r["stance_foot_error_p99_mm"] for r in runs),
            "stance_foot_error_max_mm": max(r["stance_foot_error_max_mm"] for r in runs),
            "planned_velocity_change_max_mps": max(
                r["planned_velocity_change_max_mps"] for r in runs
            ),
            "trunk_velocity_change_max_mps": max(r["trunk_velocity_change_max_mps"] for r in runs),
            "foothold_error_mean_mm": float(np.mean([r["foothold_error_mean_mm"] for r in runs])),
            "foothold_error_max_mm": max(r["foothold_error_max_mm"] for r in runs),
        }
        print(
            f"program {variant:<17}: rate-limited {100 * summary['rate_limited_share']:.1f} % of"
            f" joint-ticks; stance feet p99 {summary['stance_foot_error_p99_mm']:.1f} mm, max"
            f" {summary['stance_foot_error_max_mm']:.1f} mm; velocity change per tick: trunk"
            f" {summary['trunk_velocity_change_max_mps']:.4f}, body path"
            f" {summary['planned_velocity_change_max_mps']:.4f} m/s; footholds off the placement"
            f" at touchdown {summary['foothold_error_mean_mm']:.1f} mm mean,"
            f" {summary['foothold_error_max_mm']:.1f} max"
        )
    for name, base in chosen.items():
        entry: dict[str, Any] = {"lift_load": lift_load(base, robot)}
        for variant in VARIANTS:
            preset = _variant(base, variant)
            walk = entry[variant] = straight(preset, robot, seconds)
            walk["rate_limited_share"] = straight_load(preset, robot, seconds)
            slip = walk["foot_slip_mm_per_stance"]
            print(
                f"{name:<11} {variant:<17} straight {walk['speed_cm_per_min']:.0f} cm/min"
                f" (planned {walk['planned_cm_per_min']:.0f}), fell={walk['fell']}, slip"
                f" {'none' if slip is None else f'{slip:.2f}'} mm, rate-limited"
                f" {100 * walk['rate_limited_share']:.1f} % of joint-ticks"
            )
        print(
            f"{name:<11} lift alone: peak joint rate x{entry['lift_load']:.2f} of the servo limit"
        )
        results["presets"][name] = entry
    results["wall_s"] = time.perf_counter() - wall
    write_json_atomic(out, results)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()

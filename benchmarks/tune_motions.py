"""The search that tunes the ERS-210's keyframe motions: CMA-ES over one motion's keyframe table.

    python benchmarks/tune_motions.py --motion getup_back|getup_front|getup_left|head_kick_left|
        dive_kick [--pushes standard|hard] [--trials 150] [--episodes 16] [--sigma 0.15]
        [--start shipped|stand] [--seed 0] [--smoke] [--out FILE]

The table (`quadgait_env.robots.ers210_motions`) is a few rows of (duration, 12 leg angles,
neck tilt, pan, roll). CMA-ES searches it in a scaled space (durations over 0.25 s, angles over
45°) from the shipped table (``--start shipped``) or from the stand pose held (``stand``), the
start being trial 0; each candidate is clipped to the joint limits and to durations of
0.05-1.5 s and played by the motion engine (`library.motion_of`, mirrored where the motion has a
mirror image) in MuJoCo. Every candidate meets the same episodes (common random numbers), so
scores compare exactly:

- a get-up: knock-overs of ``benchmarks/motion_figures.py`` (``--pushes standard``: 25-50 N for
  0.1 s; ``hard``: 4-7 × body weight for 0.25 s, upward, any direction), the robot standing or
  walking; score = the share walking again within 5 s of the detection, minus 0.02 per second of
  mean recovery (time to walk again, 5 s for a failure). Every get-up takes part in every
  recovery, so a search of one table is scored on the whole recovery.
- a kick: the ball at the kick's spot ± 1 cm, the kick requested, from a stand (even episodes)
  or from a walk and then once more, kicks in a row (odd ones: ``motion_figures.kick_trial``'s
  ``from_walk``; a kick whose lean is near what the fall detector allows it passes from a stand
  and is read as a fall in a row); score = the mean distance the ball travels along the kick's
  direction, m, minus 0.5 m per rad of mean deviation, minus 1 per episode with a fall
  detected or with the detector's tilt within `TILT_MARGIN_DEG` of the kick's allowance.

It writes the best table (rows in the shipped format, rounded as shipped), the shipped table's
score under the same episodes, and the search's curve. ``--evaluate FILE`` scores a result
file's best table against the shipped one on other episodes (``--seed``, ``--episodes``): the
held-out check before a table is shipped. ``--smoke``: 3 trials of 2 episodes.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

sys.path.insert(0, str(Path(__file__).resolve().parent))
from motion_figures import kick_trial, knock_over  # a sibling benchmark

from quadgait_env.envs.robot import SimOptions
from quadgait_env.envs.runner import MotionSim, WalkerSimOptions
from quadgait_env.gait.motion import MotionConfig, MotionState
from quadgait_env.gait.motion.library import MOTION_TABLES, motion_of
from quadgait_env.io import write_json_atomic
from quadgait_env.robots import ERS210, ers210_motions
from quadgait_env.robots.ers210_motions import KeyframeTable
from quadgait_env.robots.mjcf import MjcfOptions

FloatArray = npt.NDArray[np.float64]

#: Searchable motions by command-line name.
MOTIONS = {s.value: s for s in MOTION_TABLES}
GETUPS = (MotionState.GETUP_LEFT, MotionState.GETUP_FRONT, MotionState.GETUP_BACK)
#: The search space's scales: a unit step is this many seconds or degrees.
DURATION_SCALE_S, ANGLE_SCALE_DEG = 0.25, 45.0
DURATION_RANGE_S = (0.05, 1.5)
#: A kick episode counts as a fall in the score once the fall detector's tilt comes within this
#: many degrees of what the kick may lean on purpose (`library.MOTION_TABLES`): a kick that
#: leans to the allowance passes some episodes and is read as a fall in others.
TILT_MARGIN_DEG = 5.0
ROW = 1 + 12 + 3  # duration, legs, neck


def encode(table: KeyframeTable) -> FloatArray:
    """The table as one vector in the search's units (seconds and degrees, unscaled)."""
    return np.array(
        [v for d, legs, neck in table for v in (d, *np.ravel(legs), *neck)], dtype=np.float64
    )


def decode(x: FloatArray) -> KeyframeTable:
    """A vector back to a table, clipped to the joint limits and the duration range, rounded
    as the shipped tables are (ms, 0.1°)."""
    lower = np.degrees(np.concatenate([ERS210.leg_joint_lower, ERS210.neck_lower]))
    upper = np.degrees(np.concatenate([ERS210.leg_joint_upper, ERS210.neck_upper]))
    rows = []
    for r in np.asarray(x, dtype=np.float64).reshape(-1, ROW):
        d = round(float(np.clip(r[0], *DURATION_RANGE_S)), 3)
        q = np.round(np.clip(r[1:], lower, upper), 1)
        legs = tuple((float(q[3 * i]), float(q[3 * i + 1]), float(q[3 * i + 2])) for i in range(4))
        neck = (float(q[12]), float(q[13]), float(q[14]))
        rows.append((d, legs, neck))
    return tuple(rows)


def stand_table(rows: int) -> KeyframeTable:
    """``rows`` keyframes of the motion engine's stand pose, 0.3 s each: a start that knows
    nothing of the motion."""
    stand = np.degrees(MotionSim().engine.stand_pose)
    return decode(np.tile([0.3, *stand], rows))


class Scorer:
    """Scores tables of one motion on fixed episodes (seeds ``seed, 0 .. n - 1``)."""

    def __init__(self, state: MotionState, episodes: int, pushes: str, seed: int) -> None:
        self.state, self.episodes, self.pushes, self.seed = state, episodes, pushes, seed
        self.kick = state not in GETUPS
        self.allowed_tilt_deg = MOTION_TABLES[state][2]
        self.options = WalkerSimOptions(sim=SimOptions(mjcf=MjcfOptions(ball=self.kick)))

    def __call__(self, table: KeyframeTable) -> tuple[float, dict[str, Any]]:
        motions = motion_of(self.state, table)
        ms = MotionSim(options=self.options, motion=MotionConfig(motions=motions))
        rngs = [np.random.default_rng([self.seed, k]) for k in range(self.episodes)]
        if self.kick:
            rows = [
                kick_trial(ms, self.state, rng, from_walk=k % 2 == 1) for k, rng in enumerate(rngs)
            ]
            along = float(np.mean([r["distance_m"] for r in rows]))
            off = float(np.mean([math.radians(r["off_direction_deg"]) for r in rows]))
            falls = float(np.mean([r["falls_detected"] > 0 for r in rows]))
            near = self.allowed_tilt_deg - TILT_MARGIN_DEG
            risky = float(
                np.mean([r["falls_detected"] > 0 or r["max_tilt_deg"] > near for r in rows])
            )
            score = along - 0.5 * off - risky
            detail = {
                "distance_m": along,
                "off_rad": off,
                "fall_rate": falls,
                "near_fall_rate": risky,
            }
        else:
            trials = [knock_over(ms, rng, push=self.pushes) for rng in rngs]
            walked = [bool(t["recovered_in_time"]) for t in trials]
            times = [t["recovery_s"] if ok else 5.0 for t, ok in zip(trials, walked, strict=True)]
            score = float(np.mean(walked)) - 0.02 * float(np.mean(times))
            detail = {
                "walking_within_5_s": float(np.mean(walked)),
                "mean_recovery_s": np.mean(times),
            }
        return score, detail


def evaluate_result(args: argparse.Namespace, score: Scorer, shipped: KeyframeTable) -> None:
    """``--evaluate``: the result file's best table against the shipped one, on this run's
    episodes; writes ``{"shipped", "tuned"}`` (score, detail) to ``--out``."""
    found = json.loads(args.evaluate.read_text())
    best = decode(np.array([[d, *np.ravel(legs), *neck] for d, legs, neck in found["best_table"]]))
    results: dict[str, Any] = {"evaluated": str(args.evaluate), "seed": args.seed}
    results["episodes"] = args.episodes
    for name, table in (("shipped", shipped), ("tuned", best)):
        value, detail = score(table)
        results[name] = {"score": value, **detail}
        print(f"{name}: score {value:.3f} {detail}", flush=True)
    out = args.out or Path(f"runs/benchmarks/tune_motions_{args.motion}_heldout.json")
    write_json_atomic(out, results, default=float)
    print(f"written {out}")


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--motion", choices=sorted(MOTIONS), default="getup_back")
    parser.add_argument("--pushes", choices=("standard", "hard"), default="hard")
    parser.add_argument("--trials", type=int, default=150, help="candidates evaluated")
    parser.add_argument("--episodes", type=int, default=16, help="episodes per candidate")
    parser.add_argument("--sigma", type=float, default=0.15, help="CMA-ES step, scaled units")
    parser.add_argument("--start", choices=("shipped", "stand"), default="shipped")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--evaluate", type=Path, default=None, help="a result file: score its best table held out"
    )
    parser.add_argument("--smoke", action="store_true", help="seconds: 3 trials of 2 episodes")
    parser.add_argument("--out", type=Path, default=None, help="default runs/benchmarks/...")
    args = parser.parse_args()
    if args.smoke:
        args.trials, args.episodes = 3, 2
    if args.trials < 1 or args.episodes < 1 or not 0.0 < args.sigma < 5.0:
        parser.error("--trials and --episodes must be >= 1 and --sigma in (0, 5)")
    from cmaes import CMA  # type: ignore[import-untyped]

    state = MOTIONS[args.motion]
    shipped: KeyframeTable = getattr(ers210_motions, MOTION_TABLES[state][0])
    start = shipped if args.start == "shipped" else stand_table(len(shipped))
    scale = np.tile([DURATION_SCALE_S, *[ANGLE_SCALE_DEG] * 15], len(start))
    origin = encode(start)
    score = Scorer(state, args.episodes, args.pushes, args.seed)
    wall = time.perf_counter()
    if args.evaluate is not None:
        evaluate_result(args, score, shipped)
        return
    shipped_score, shipped_detail = score(shipped)
    print(f"shipped {args.motion}: score {shipped_score:.3f} {shipped_detail}", flush=True)
    best_table, best_score, best_detail = start, *score(start)
    curve = [(0, best_score)]
    optimizer = CMA(
        mean=np.zeros(len(origin)), sigma=args.sigma, seed=args.seed, population_size=None
    )
    done = 1
    while done < args.trials:
        told = []
        for _ in range(optimizer.population_size):
            z = optimizer.ask()
            table = decode(origin + z * scale)
            value, detail = score(table)
            told.append((z, -value))
            done += 1
            if value > best_score:
                best_table, best_score, best_detail = table, value, detail
            curve.append((done - 1, best_score))
            if done >= args.trials:
                break
        if len(told) == optimizer.population_size:
            optimizer.tell(told)
        print(f"trial {done}: best {best_score:.3f} {best_detail}", flush=True)
    out = args.out or Path(f"runs/benchmarks/tune_motions_{args.motion}.json")
    results = {
        "motion": args.motion,
        "pushes": args.pushes if state in GETUPS else None,
        "episodes": args.episodes,
        "trials": done,
        "start": args.start,
        "shipped_score": shipped_score,
        "shipped_detail": shipped_detail,
        "best_score": best_score,
        "best_detail": best_detail,
        "best_table": best_table,
        "curve": curve,
        "wall_s": time.perf_counter() - wall,
    }
    write_json_atomic(out, results, default=float)
    print(f"written {out}: best {best_score:.3f} against the shipped {shipped_score:.3f}")


if __name__ == "__main__":
    main()

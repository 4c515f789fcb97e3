"""The premise of contextual gait learning, measured: the best fixed gait of each context band.

    python benchmarks/premise.py [--robot ers210 | go1] [--seeds 5] [--seed-base 100]
        [--tuned-trials 80] [--processes 1] [--smoke] [--out FILE]

Every hand-tuned preset, and a gait tuned for each band by CMA-ES (``cmaes_<band>``, with
``--tuned-trials`` > 0), walks QuadGait-Track-v0 with its gait held (no learning) in each band:
a command held for the whole episode (zero, slow, fast, turning in place, an arc), and a mid
command on a changed robot or ground (low or high paw friction, a payload, rough ground). Per
band and preset: the mean return per second with its 95 % interval over seeds, the tracking
error of the mean velocity over the last 8 s, and the leg power. A band's best gait is the one
with the highest return; it is *distinct* when its interval lies above the runner-up's. Two
bands' best gaits form a *reversal* when each beats the other, beyond both intervals, in its own
band (the crawl on a zero command, the trot on a fast one): then no fixed gait is best in both.
If one gait is best in every band, a fixed gait suffices and the task is not contextual.

A band's tuned gait is searched (``train.py --method cmaes``: `TUNED_FIELDS` from the band's
best preset with a fixed schedule, `TUNED_EPISODES` episodes of the band a trial, on the
training seeds) on the band itself: its command held (``command_ranges.held_twist``) with its
robot or ground. Every gait is scored on the held-out seeds from ``--seed-base``, and every
tuned gait walks every band, so ``tuned_reversals`` says whether the gaits tuned for two bands
each beat the other in its own (the runs live beside the result file, ``<out>_runs/<band>``,
and continue where they stopped). ``--processes N`` plays the evaluations, and each search
trial's episodes, in N processes: the same file, sooner.

The bands are the ERS-210's; on another robot (``--robot``) the commands scale component-wise
with its transition programs' twist (`EnvScales.program_twist`), the payload with its mass and
the bumps with its body length.
"""

from __future__ import annotations

import argparse
import math
from functools import partial
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import yaml
from contextual_gait import search  # the benchmark beside this one

import quadgait_env  # noqa: F401  (registers the ids)
from agents.evaluation import aggregate
from agents.parallel import map_in_processes
from agents.runs import RunDir
from quadgait_env.envs.config import EnvConfig
from quadgait_env.gait.params import TUNABLE_FIELDS
from quadgait_env.io import write_json_atomic
from quadgait_env.presets import load_gait_presets, preset_names
from quadgait_env.robots import ERS210, get_robot

#: band -> (held command (vx, vy, ω), extra env keywords).
BANDS: dict[str, tuple[tuple[float, float, float], dict[str, Any]]] = {
    "zero": ((0.0, 0.0, 0.0), {}),
    "slow": ((0.015, 0.0, 0.0), {}),
    "mid": ((0.04, 0.0, 0.0), {}),
    "fast": ((0.10, 0.0, 0.0), {}),
    "turn": ((0.0, 0.0, 0.4), {}),
    "arc": ((0.03, 0.0, 0.2), {}),
    "low_friction": ((0.04, 0.0, 0.0), {"friction_range": [0.4, 0.4]}),
    "high_friction": ((0.04, 0.0, 0.0), {"friction_range": [1.2, 1.2]}),
    "payload": ((0.04, 0.0, 0.0), {"payload_kg_range": [0.3, 0.3]}),
    "rough": ((0.04, 0.0, 0.0), {"terrain": "rough", "terrain_height_m": 0.01}),
}


#: The gait fields a band's search tunes (an agent's default ones, as constant_cmaes's).
TUNED_FIELDS = list(TUNABLE_FIELDS)
#: Episodes a tuned gait's trial plays.
TUNED_EPISODES = 2


def scaled_band(band: str, robot: str) -> tuple[tuple[float, float, float], dict[str, Any]]:
    """The band's command and env keywords on ``robot`` (the ERS-210's as they are)."""
    twist, kwargs = BANDS[band]
    if robot == ERS210.name:
        return twist, kwargs
    r = get_robot(robot)
    vx, vy, w = (
        t * m / e
        for t, m, e in zip(twist, r.env.program_twist, ERS210.env.program_twist, strict=True)
    )
    out = dict(kwargs)
    if "payload_kg_range" in out:
        out["payload_kg_range"] = [
            v * r.total_mass / ERS210.total_mass for v in out["payload_kg_range"]
        ]
    if "terrain_height_m" in out:
        out["terrain_height_m"] = out["terrain_height_m"] * r.body_length_m / ERS210.body_length_m
    return (vx, vy, w), out


def episode(
    preset: str,
    band: str,
    seed: int,
    seconds: float,
    robot: str = "ers210",
    gait: dict[str, float] | None = None,
) -> dict[str, float]:
    """One episode of ``preset`` (with the parameters ``gait`` over it) holding the band's
    command."""
    twist, kwargs = scaled_band(band, robot)
    steps = round(seconds / EnvConfig(robot=robot).agent_dt_s)
    env = gym.make(
        "QuadGait-Track-v0",
        robot=robot,
        preset=preset,
        gait_overrides=gait or {},
        command_ranges={"held_twist": list(twist)},
        max_episode_steps=steps,
        **kwargs,
    )
    env.reset(seed=seed)
    action = np.zeros(env.action_space.shape, dtype=np.float32)
    total, velocities, powers, fell, done = 0.0, [], [], False, False
    while not done:
        _, reward, terminated, truncated, info = env.step(action)
        total += float(reward)
        if info["t"] > seconds - 8.0:
            velocities.append(info["trunk_velocity"])
            powers.append(info["power_w"])
        fell = fell or bool(info["fell"])
        done = terminated or truncated
    env.close()
    mean = np.mean(velocities, axis=0) if velocities else np.full(3, np.nan)
    error = mean - np.array(twist)
    return {
        "return_per_s": total / seconds,
        "tracking_error": float(math.hypot(error[0], error[1]) + 0.1 * abs(error[2])),
        "power_w": float(np.mean(powers)) if powers else math.nan,
        "fell": float(fell),
    }


def tune_band(
    band: str,
    preset: str,
    trials: int,
    steps: int,
    run_dir: Path,
    robot: str,
    processes: int = 1,
) -> dict[str, float]:
    """The gait CMA-ES tunes for ``band`` from ``preset`` in ``trials`` trials of
    `TUNED_EPISODES` episodes of ``steps`` steps (`contextual_gait.search`, each trial's
    episodes in ``processes`` processes): its `TUNED_FIELDS`, SI units."""
    twist, kwargs = scaled_band(band, robot)
    entry = {
        "episode_steps": steps,
        "objective": "return",
        "sigma0": 0.3,
        "fields": TUNED_FIELDS,
        "env_kwargs": {**kwargs, "robot": robot, "command_ranges": {"held_twist": list(twist)}},
    }
    config = run_dir.parent / f"{run_dir.name}.search.yml"
    config.parent.mkdir(parents=True, exist_ok=True)
    config.write_text(yaml.safe_dump({"QuadGait-Track-v0": entry}, sort_keys=False))
    budget = trials * TUNED_EPISODES * steps
    search(config, "QuadGait-Track-v0", preset, budget, run_dir, TUNED_EPISODES, processes)
    params = RunDir(run_dir).best_params()["params"]
    return {name: float(params[name]) for name in TUNED_FIELDS}


def _beats(rows: dict[str, Any], a: str, b: str) -> bool:
    """``a``'s return lies above ``b``'s, beyond both 95 % intervals."""
    ra, rb = rows[a]["return_per_s"], rows[b]["return_per_s"]
    return bool(ra["mean"] - ra["ci95"] > rb["mean"] + rb["ci95"])


def reversals(bands: dict[str, Any]) -> list[dict[str, Any]]:
    """Pairs of band-best gaits of which each beats the other in some band of its own."""
    out = []
    bests = sorted({b["best"] for b in bands.values()})
    for i, a in enumerate(bests):
        for b in bests[i + 1 :]:
            first = [
                n
                for n, band in bands.items()
                if band["best"] == a and _beats(band["presets"], a, b)
            ]
            second = [
                n
                for n, band in bands.items()
                if band["best"] == b and _beats(band["presets"], b, a)
            ]
            if first and second:
                out.append({"gaits": [a, b], "first_wins_in": first, "second_wins_in": second})
    return out


def tuned_reversals(bands: dict[str, Any], tuned: list[str]) -> list[dict[str, Any]]:
    """Pairs of tuned gaits of which each beats the other, beyond both intervals, in the band
    it was tuned for."""
    out = []
    for i, a in enumerate(tuned):
        for b in tuned[i + 1 :]:
            band_a, band_b = a.removeprefix("cmaes_"), b.removeprefix("cmaes_")
            rows_a, rows_b = bands[band_a]["presets"], bands[band_b]["presets"]
            if _beats(rows_a, a, b) and _beats(rows_b, b, a):
                gain_a = rows_a[a]["return_per_s"]["mean"] - rows_a[b]["return_per_s"]["mean"]
                gain_b = rows_b[b]["return_per_s"]["mean"] - rows_b[a]["return_per_s"]["mean"]
                out.append({"gaits": [a, b], "gains_per_s": [gain_a, gain_b]})
    return out


def evaluate(
    preset: str, gait: dict[str, float] | None, band: str, args: argparse.Namespace
) -> dict[str, Any]:
    """A gait's figures in ``band`` over ``args.seeds`` seeds: each one's mean and interval."""
    runs = [
        episode(preset, band, seed, args.seconds, args.robot, gait)
        for seed in range(args.seed_base, args.seed_base + args.seeds)
    ]
    return {key: aggregate([r[key] for r in runs]) for key in runs[0]}


def _evaluate_job(job: tuple[str, dict[str, float] | None, str], args: argparse.Namespace) -> Any:
    """`evaluate` of one (preset, gait, band), as a worker process runs it."""
    return evaluate(*job, args)


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument(
        "--seed-base", type=int, default=100, help="first evaluation seed (held out)"
    )
    parser.add_argument("--seconds", type=float, default=12.0, help="episode length, s")
    parser.add_argument(
        "--tuned-trials",
        type=int,
        default=80,
        help="CMA-ES trials of each band's tuned gait (0: the presets only)",
    )
    parser.add_argument(
        "--processes",
        type=int,
        default=1,
        help="processes playing the evaluations and each trial's episodes (the same results)",
    )
    parser.add_argument("--smoke", action="store_true", help="seconds: 2 bands, 2 presets")
    parser.add_argument("--robot", default="ers210", help="robot name (ers210, go1)")
    parser.add_argument("--out", type=Path, default=None, help="default runs/benchmarks/...")
    args = parser.parse_args()
    suffix = "" if args.robot == "ers210" else f"_{args.robot}"
    args.out = args.out or Path(f"runs/benchmarks/premise{suffix}.json")
    presets = preset_names(args.robot)
    bands = list(BANDS)
    if args.smoke:
        presets, bands, args.seeds, args.seconds = presets[:2], bands[:2], 2, 9.0
        args.tuned_trials = min(args.tuned_trials, 2)
    if args.seeds < 2 or args.seconds < 9.0 or args.tuned_trials < 0 or args.processes < 1:
        parser.error(
            "--seeds must be >= 2, --seconds >= 9, --tuned-trials >= 0 and --processes >= 1"
        )
    play = partial(_evaluate_job, args=args)
    results: dict[str, Any] = {
        "robot": args.robot,
        "seeds": args.seeds,
        "seed_base": args.seed_base,
        "seconds": args.seconds,
        "bands": {},
    }
    steps = round(args.seconds / EnvConfig(robot=args.robot).agent_dt_s)
    rows: dict[str, dict[str, Any]] = {band: {} for band in bands}
    jobs = [(preset, None, band) for band in bands for preset in presets]
    played = map_in_processes(play, jobs, args.processes)
    for (preset, _, band), row in zip(jobs, played, strict=True):
        rows[band][preset] = row
    results["tuned"] = {}
    if args.tuned_trials:
        fixed = {
            n for n, p in load_gait_presets(args.robot).items() if p.walker.schedule == "fixed"
        }
        for band in bands:
            start = max(
                (p for p in presets if p in fixed),
                key=lambda p: rows[band][p]["return_per_s"]["mean"],
            )
            run_dir = args.out.parent / f"{args.out.stem}_runs" / band
            gait = tune_band(
                band, start, args.tuned_trials, steps, run_dir, args.robot, args.processes
            )
            results["tuned"][f"cmaes_{band}"] = {"band": band, "preset": start, "params": gait}
            print(f"tuned for {band} from {start}: {gait}", flush=True)
        tuned_jobs = [
            (name, (tuned["preset"], tuned["params"], band))
            for name, tuned in results["tuned"].items()
            for band in bands
        ]
        played = map_in_processes(play, [job for _, job in tuned_jobs], args.processes)
        for (name, (_, _, band)), row in zip(tuned_jobs, played, strict=True):
            rows[band][name] = row
    for band in bands:
        ranked = sorted(rows[band], key=lambda p: rows[band][p]["return_per_s"]["mean"])[::-1]
        best, second = rows[band][ranked[0]]["return_per_s"], rows[band][ranked[1]]["return_per_s"]
        distinct = best["mean"] - best["ci95"] > second["mean"] + second["ci95"]
        results["bands"][band] = {"presets": rows[band], "best": ranked[0], "distinct": distinct}
        summary = ", ".join(
            f"{p} {rows[band][p]['return_per_s']['mean']:.2f}"
            f"±{rows[band][p]['return_per_s']['ci95']:.2f}"
            for p in ranked
        )
        print(f"{band:<14} best {ranked[0]:<11} (distinct: {distinct}): {summary}", flush=True)
    bests = {b["best"] for b in results["bands"].values() if b["distinct"]}
    results["distinct_best_gaits"] = sorted(bests)
    print(f"distinct best gaits over the bands: {sorted(bests)}")
    results["reversals"] = reversals(results["bands"])
    results["tuned_reversals"] = tuned_reversals(results["bands"], list(results["tuned"]))
    for r in results["tuned_reversals"]:
        print(f"tuned reversal: {r['gaits'][0]} and {r['gaits'][1]} each win their own band")
    for r in results["reversals"]:
        a, b = r["gaits"]
        first, second = r["first_wins_in"], r["second_wins_in"]
        print(f"reversal: {a} beats {b} in {first}, {b} beats {a} in {second}")
    write_json_atomic(args.out, results, default=lambda v: None if v != v else v)
    print(f"written {args.out}")


if __name__ == "__main__":
    main()

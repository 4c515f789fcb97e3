"""Adversarial requests: random command actions every agent step, a quarter of them bang-bang
extremes, for a simulated hour per gait; does the walker ever fall? (about a minute per gait;
``--smoke`` in CI.)

    python benchmarks/adversarial.py [--presets crawl trot] [--minutes 60]
        [--walker-overrides JSON] [--smoke] [--out FILE]

`QuadGait-Track-v0` in ``command`` mode on each preset: every 32 ms the action is a (vx, vy, ω)
residual on Track's command, uniform in [-1, 1] (± the body path's largest twist) or, with
probability 1/4, a random corner of that box. Track's own episodes (30 s, commands held 1.5–4 s)
run back to back from seed 0 until the simulated time is spent. Reported per preset: episodes,
falls (Track's fall band), the simulated time to each fall and the share of joint-ticks the
servo-rate limit clipped. The seed's promise is that any request sequence is safe: 0 falls.

``--gait-scale S`` adds the gait to the adversary (``action_mode="full"``): the residual gait
action (Track's six gait fields around the preset) is uniform in [-S, S], a quarter of the
steps a corner ±S, drawn at every step like the requests, or with ``--hold-gait`` once per
episode and held (a random fixed gait instead of a changing one). The walker should take any
gait change at any moment: a fall here that the held gaits of the same range do not have is a
transition the walker does not make safely.

    python benchmarks/adversarial.py --minutes 10 --gait-scale 0.3 [--hold-gait]
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

import quadgait_env  # noqa: F401  (registers the ids)
from quadgait_env.io import write_json_atomic

#: The share of actions that are bang-bang corners.
BANG_BANG = 0.25


def _draw(rng: np.random.Generator, size: int, scale: float) -> np.ndarray:
    """Uniform in [-scale, scale], or with probability `BANG_BANG` a random corner."""
    if rng.random() < BANG_BANG:
        return scale * rng.choice([-1.0, 1.0], size=size)
    return scale * rng.uniform(-1.0, 1.0, size=size)


def adversarial(
    preset: str,
    minutes: float,
    seed: int = 0,
    walker: dict[str, Any] | None = None,
    gait_scale: float | None = None,
    hold_gait: bool = False,
) -> dict[str, Any]:
    mode = "command" if gait_scale is None else "full"
    env = gym.make(
        "QuadGait-Track-v0", action_mode=mode, preset=preset, walker_overrides=walker or {}
    )
    n_gait = int(env.action_space.shape[0]) - 3  # type: ignore[index]
    rng = np.random.default_rng(seed)
    budget_s, spent_s, episodes = 60.0 * minutes, 0.0, 0
    falls: list[dict[str, float]] = []
    limited = ticks = 0
    while spent_s < budget_s:
        env.reset(seed=seed + episodes)
        episodes += 1
        done, t = False, 0.0
        gait = np.zeros(n_gait) if gait_scale is None else _draw(rng, n_gait, gait_scale)
        while not done:
            if gait_scale is not None and not hold_gait:
                gait = _draw(rng, n_gait, gait_scale)
            action = np.concatenate([gait, _draw(rng, 3, 1.0)])
            _, _, terminated, truncated, info = env.step(action.astype(np.float32))
            t = float(info["t"])
            done = terminated or truncated or spent_s + t >= budget_s
            if info["fell"]:
                falls.append({"episode_seed": seed + episodes - 1, "t_s": t})
                done = True
        walker = env.unwrapped.walker  # type: ignore[attr-defined]
        limited += walker.counters.rate_limited
        ticks += round(t / env.unwrapped.config.control_dt_s)  # type: ignore[attr-defined]
        spent_s += t
    env.close()
    return {
        "preset": preset,
        "simulated_s": spent_s,
        "episodes": episodes,
        "falls": len(falls),
        "fall_events": falls,
        "rate_limited_share": limited / max(12 * ticks, 1),
    }


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--presets", nargs="+", default=["crawl", "trot"])
    parser.add_argument("--minutes", type=float, default=60.0, help="simulated time per preset")
    parser.add_argument(
        "--walker-overrides",
        type=json.loads,
        default={},
        help="walker settings over the presets' (JSON, e.g. '{\"lift_servo_share\": 0.5}')",
    )
    parser.add_argument(
        "--gait-scale",
        type=float,
        default=None,
        help="also random gait actions (full mode), uniform in ± this share of each field's range",
    )
    parser.add_argument(
        "--hold-gait", action="store_true", help="with --gait-scale: one gait per episode, held"
    )
    parser.add_argument("--smoke", action="store_true", help="seconds: one preset, 10 s")
    parser.add_argument("--out", type=Path, default=Path("runs/benchmarks/adversarial.json"))
    args = parser.parse_args()
    if args.gait_scale is not None and not 0.0 < args.gait_scale <= 1.0:
        parser.error(f"--gait-scale must be in (0, 1], got {args.gait_scale}")
    if args.hold_gait and args.gait_scale is None:
        parser.error("--hold-gait needs --gait-scale")
    presets, minutes = (["crawl"], 10.0 / 60.0) if args.smoke else (args.presets, args.minutes)
    wall = time.perf_counter()
    results: dict[str, Any] = {
        "minutes": minutes,
        "bang_bang_share": BANG_BANG,
        "walker_overrides": args.walker_overrides,
        "gait_scale": args.gait_scale,
        "hold_gait": args.hold_gait,
        "presets": {},
    }
    for name in presets:
        r = results["presets"][name] = adversarial(
            name, minutes, walker=args.walker_overrides, gait_scale=args.gait_scale,
            hold_gait=args.hold_gait,
        )  # fmt: skip
        print(
            f"{name:<11} {r['simulated_s'] / 60:.1f} simulated min, {r['episodes']} episodes:"
            f" {r['falls']} falls; rate-limited {100 * r['rate_limited_share']:.1f} % of"
            " joint-ticks"
        )
    results["wall_s"] = time.perf_counter() - wall
    write_json_atomic(args.out, results)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()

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
servo-rate limit clipped, and the mean β of the gait in force (which a walker that holds changes
back, ``slow_down_before_change``, shifts). The seed's promise is that any request sequence is
safe: 0 falls.

``--gait-scale S`` adds the gait to the adversary (``action_mode="full"``): the residual gait
action (Track's six gait fields around the preset) is uniform in [-S, S], a quarter of the
steps a corner ±S, drawn at every step like the requests, or with ``--hold-gait`` once per
episode and held (a random fixed gait instead of a changing one). The walker should take any
gait change at any moment: a fall here that the held gaits of the same range do not have is a
transition the walker does not make safely.

    python benchmarks/adversarial.py --minutes 10 --gait-scale 0.3 [--hold-gait]

``--gait JSON`` holds one given gait instead, residuals by field (e.g. '{"step_height_m": 1}':
the largest step height, every other field at the preset's).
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
    gait: dict[str, float] | None = None,
) -> dict[str, Any]:
    mode = "command" if gait_scale is None and gait is None else "full"
    env = gym.make(
        "QuadGait-Track-v0", action_mode=mode, preset=preset, walker_overrides=walker or {}
    )
    n_gait = int(env.action_space.shape[0]) - 3  # type: ignore[index]
    fields = list(env.unwrapped.config.gait_fields)  # type: ignore[attr-defined]
    given = np.zeros(n_gait)
    for name, value in (gait or {}).items():
        number = isinstance(value, int | float) and not isinstance(value, bool)
        if name not in fields or not number or not -1.0 <= float(value) <= 1.0:
            raise ValueError(f"--gait: {name}={value!r}; allowed: {fields}, each in [-1, 1]")
        given[fields.index(name)] = float(value)
    rng = np.random.default_rng(seed)
    budget_s, spent_s, episodes = 60.0 * minutes, 0.0, 0
    falls: list[dict[str, float]] = []
    limited = ticks = 0
    betas: list[float] = []
    walker = env.unwrapped.walker  # type: ignore[attr-defined]
    while spent_s < budget_s:
        env.reset(seed=seed + episodes)
        episodes += 1
        done, t = False, 0.0
        held = gait_scale is None or hold_gait
        step_gait = given if gait_scale is None else _draw(rng, n_gait, gait_scale)
        while not done:
            if not held:
                step_gait = _draw(rng, n_gait, gait_scale)  # type: ignore[arg-type]
            action = np.concatenate([step_gait, _draw(rng, 3, 1.0)])
            _, _, terminated, truncated, info = env.step(action.astype(np.float32))
            betas.append(walker.params.beta)
            t = float(info["t"])
            done = terminated or truncated or spent_s + t >= budget_s
            if info["fell"]:
                falls.append({"episode_seed": seed + episodes - 1, "t_s": t})
                done = True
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
        "beta_in_force_mean": float(np.mean(betas)),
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
    parser.add_argument(
        "--gait",
        type=json.loads,
        default=None,
        help="a held gait, residuals by field (JSON, e.g. '{\"step_height_m\": 1}')",
    )
    parser.add_argument("--smoke", action="store_true", help="seconds: one preset, 10 s")
    parser.add_argument("--out", type=Path, default=Path("runs/benchmarks/adversarial.json"))
    args = parser.parse_args()
    if args.gait_scale is not None and not 0.0 < args.gait_scale <= 1.0:
        parser.error(f"--gait-scale must be in (0, 1], got {args.gait_scale}")
    if args.hold_gait and args.gait_scale is None:
        parser.error("--hold-gait needs --gait-scale")
    if args.gait is not None and (args.gait_scale is not None or not isinstance(args.gait, dict)):
        parser.error("--gait takes a JSON object of residuals by field, without --gait-scale")
    presets, minutes = (["crawl"], 10.0 / 60.0) if args.smoke else (args.presets, args.minutes)
    wall = time.perf_counter()
    results: dict[str, Any] = {
        "minutes": minutes,
        "bang_bang_share": BANG_BANG,
        "walker_overrides": args.walker_overrides,
        "gait_scale": args.gait_scale,
        "hold_gait": args.hold_gait,
        "gait": args.gait,
        "presets": {},
    }
    for name in presets:
        try:
            r = results["presets"][name] = adversarial(
                name, minutes, walker=args.walker_overrides, gait_scale=args.gait_scale,
                hold_gait=args.hold_gait, gait=args.gait,
            )  # fmt: skip
        except ValueError as exc:
            parser.error(str(exc))
        print(
            f"{name:<11} {r['simulated_s'] / 60:.1f} simulated min, {r['episodes']} episodes:"
            f" {r['falls']} falls; rate-limited {100 * r['rate_limited_share']:.1f} % of"
            f" joint-ticks; β in force {r['beta_in_force_mean']:.3f} on average"
        )
    results["wall_s"] = time.perf_counter() - wall
    write_json_atomic(args.out, results)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()

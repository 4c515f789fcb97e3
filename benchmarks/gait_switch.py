"""Does switching gaits pay on a whole command program? The scripted switch against fixed gaits.

    python benchmarks/gait_switch.py [--seeds 10] [--seed-base 100] [--smoke] [--out FILE]

The premise table (`benchmarks/premise.py`) holds one command per episode; this measures whole
``QuadGait-Track-v0`` programs, where a gait change costs its transition. Per program and walker
set-up: the fixed gaits (``crawl_fast``, ``crawl``, ``trot``, each held) and the scripted
switch (`contextual_gait.scripted_switch`: stand on a zero command, trot beyond the crawl's
reach, crawl otherwise; here with the ``crawl`` and ``trot`` gaits) over the same seeds and 30 s
episodes: the mean return with its 95 % interval, the falls, the mean reward per step of each
command kind (and of each reward term by kind: where a gait loses), and the switch's paired
difference to the best fixed gait (the same programs).

Programs: ``track`` (Track's own: fast commands to 0.10 m/s, commands held 1.5-4 s) and
``widened`` (fast commands to the trot's limit, 0.12 m/s, held 3-8 s: a few strides of the
slowest gait). Walker set-ups (over the presets' own, for every policy): ``default``;
``speed_up_after_change`` (the body path keeps the old gait's speed until a gait change is
through); the same with the pattern changed over half a cycle (``fast_pattern``).

``contexts``: the fixed gaits (and ``trot_fast``) on Track's own program in harder contexts
(`CONTEXTS`: 2 cm bumps, paw and floor friction 0.25-0.35), whether one fixed gait stays best
and any falls.
"""

from __future__ import annotations

import argparse
import collections
from pathlib import Path
from typing import Any

import numpy as np
from contextual_gait import scripted_switch  # the benchmark beside this one

from agents.evaluation import Policy, aggregate, preset_policy
from quadgait_env.io import write_json_atomic

PROGRAMS: dict[str, dict[str, Any]] = {
    "track": {},
    "widened": {"fast_mps": 0.12, "hold_s": [3.0, 8.0]},
}
WALKERS: dict[str, dict[str, Any]] = {
    "default": {},
    "speed_up_after_change": {"speed_up_after_change": True},
    "fast_pattern": {"speed_up_after_change": True, "pattern_transition_cycles": 0.5},
}
FIXED = ("crawl_fast", "crawl", "trot")
#: Harder contexts for the fixed gaits on Track's own program (env keywords).
CONTEXTS: dict[str, dict[str, Any]] = {
    "bumps_2cm": {"terrain": "rough", "terrain_height_m": 0.02},
    "friction_0.3": {"friction_range": [0.25, 0.35]},
}
#: The switch's gaits: the robust crawl and trot (each walker set-up's margin is crawl_fast's).
GAITS = {
    "stand": ("crawl", {"beta": 1.0, "sway_m": 0.0, "cycle_time_s": 1.5}),
    "crawl": ("crawl", {}),
    "trot": ("trot", {}),
}


def episode(policy: Policy, seed: int, steps: int) -> dict[str, Any]:
    """One episode: its return, fall and reward per step of each command kind."""
    env = policy.make_env("QuadGait-Track-v0", steps)
    obs, _ = env.reset(seed=seed)
    kinds: dict[str, list[float]] = collections.defaultdict(list)
    terms: dict[str, dict[str, list[float]]] = collections.defaultdict(
        lambda: collections.defaultdict(list)
    )
    total, fell, done = 0.0, False, False
    while not done:
        obs, reward, terminated, truncated, info = env.step(policy.act(obs))
        total += float(reward)
        kind = str(info["command_kind"])
        kinds[kind].append(float(reward))
        for key, value in info.items():
            if key.startswith("reward_"):
                terms[kind][key.removeprefix("reward_")].append(float(value))
        fell = fell or bool(terminated)
        done = terminated or truncated
    env.close()
    return {
        "return": total,
        "fell": fell,
        "kinds": {k: float(np.mean(v)) for k, v in kinds.items()},
        "terms": {k: {t: float(np.mean(v)) for t, v in by.items()} for k, by in terms.items()},
    }


def measure(policy: Policy, seeds: list[int], steps: int) -> dict[str, Any]:
    runs = [episode(policy, s, steps) for s in seeds]
    returns = aggregate([r["return"] for r in runs])
    kinds = sorted({k for r in runs for k in r["kinds"]})
    return {
        "return_mean": returns["mean"],
        "return_ci95": returns["ci95"],
        "returns": returns["values"],
        "falls": sum(r["fell"] for r in runs),
        "reward_per_step": {
            k: float(np.mean([r["kinds"][k] for r in runs if k in r["kinds"]])) for k in kinds
        },
        # Each reward term's mean per step (weighted, as summed into the reward), by kind.
        "terms_per_step": {
            k: {
                t: float(np.mean([r["terms"][k][t] for r in runs if k in r["terms"]]))
                for t in next(r["terms"][k] for r in runs if k in r["terms"])
            }
            for k in kinds
        },
    }


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--seed-base", type=int, default=100)
    parser.add_argument("--smoke", action="store_true", help="seconds: 2 seeds, 2 s episodes")
    parser.add_argument("--out", type=Path, default=Path("runs/benchmarks/gait_switch.json"))
    args = parser.parse_args()
    steps = 938  # Track's 30 s
    if args.smoke:
        args.seeds, steps = 2, 60
    if args.seeds < 2:
        parser.error(f"--seeds must be >= 2, got {args.seeds}")
    seeds = list(range(args.seed_base, args.seed_base + args.seeds))
    results: dict[str, Any] = {"seeds": seeds, "episode_steps": steps, "programs": {}}
    for program, ranges in PROGRAMS.items():
        results["programs"][program] = {"command_ranges": ranges, "walkers": {}}
        for walker, overrides in WALKERS.items():
            kwargs = {"command_ranges": ranges, "walker_overrides": overrides}
            rows: dict[str, Any] = {}
            for name in FIXED:
                policy = preset_policy(name)
                policy.env_kwargs = {**policy.env_kwargs, **kwargs}
                rows[name] = measure(policy, seeds, steps)
            rows["switch"] = measure(
                scripted_switch("QuadGait-Track-v0", GAITS, kwargs), seeds, steps
            )
            best = max(FIXED, key=lambda n: rows[n]["return_mean"])
            diff = aggregate(
                [
                    a - b
                    for a, b in zip(rows["switch"]["returns"], rows[best]["returns"], strict=True)
                ]
            )
            results["programs"][program]["walkers"][walker] = {
                "policies": rows,
                "best_fixed": best,
                "switch_minus_best_fixed": diff["mean"],
                "switch_minus_best_fixed_ci95": diff["ci95"],
            }
            print(
                f"{program:<8} {walker:<22} "
                + "  ".join(
                    f"{n} {r['return_mean']:.0f}±{r['return_ci95']:.0f}"
                    + (f" ({r['falls']} falls)" if r["falls"] else "")
                    for n, r in rows.items()
                )
                + f"  switch-{best} {diff['mean']:+.0f}±{diff['ci95']:.0f}",
                flush=True,
            )
            write_json_atomic(args.out, results)
    results["contexts"] = {}
    for context, kwargs in CONTEXTS.items():
        rows = {}
        for name in (*FIXED, "trot_fast"):
            policy = preset_policy(name)
            policy.env_kwargs = {**policy.env_kwargs, **kwargs}
            rows[name] = measure(policy, seeds, steps)
        best = max(rows, key=lambda n: rows[n]["return_mean"])
        results["contexts"][context] = {"env_kwargs": kwargs, "policies": rows, "best": best}
        print(
            f"{context:<12} best {best}: "
            + "  ".join(
                f"{n} {r['return_mean']:.0f}±{r['return_ci95']:.0f} ({r['falls']} falls)"
                for n, r in rows.items()
            ),
            flush=True,
        )
        write_json_atomic(args.out, results)
    print(f"written {args.out}")


if __name__ == "__main__":
    main()

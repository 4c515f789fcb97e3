"""Is the ground a context? Fixed gaits tuned for flat, rough and mixed ground, and a switch that
reads the ground, on Rough with the bumps' height drawn per episode.

    python benchmarks/terrain_context.py [--trials 80] [--seeds 30] [--seed-base 100]
        [--top 0.012] [--smoke] [--out FILE]

The task: ``QuadGait-Rough-v0`` (Track's program, friction, payload, servo speed and pushes
drawn per episode) with ``terrain_height_range=(0, top)``: each episode's bumps reach a height
drawn from its seed, from flat to ``top`` (the presets' step height), which a policy reads with
``terrain_obs``. The gaits, each a CMA-ES search of ``--trials`` trials of
`contextual_gait.SEARCH_EPISODES` episodes (`contextual_gait.search`: `premise.TUNED_FIELDS`), as
`GAITS` says: ``flat_gait`` on flat ground (Track, from the trot), ``rough_gait`` on the
roughest (bumps to ``top``, from crawl_fast) and ``mixed_gait`` on the task itself (from
crawl_fast: the best fixed gait for it, the baseline). The policies, all on one env set-up (the
crawl_fast walker, absolute gait actions and the pattern action: a gait is its six fields and
its pattern): each gait held, and ``terrain_switch``, the flat gait until the
``terrain_heights`` samples show a bump of `SWITCH_BUMP_M` or more, then the mixed gait for the
rest of the episode (it reads the observation, not the drawn height: the baseline with a
flat-ground specialist). Per policy: the mean return with its 95 % interval and falls over the
held-out seeds, the same on the episodes below and above half of ``top``, and each policy's
paired difference to ``mixed_gait`` (the same episodes). The runs live beside the result file
(``<out>_runs/<gait>``) and continue where they stopped.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import numpy.typing as npt
import yaml
from contextual_gait import SEARCH_EPISODES, search  # the benchmarks beside this one
from premise import TUNED_FIELDS

from agents.config import CONFIG_DIR
from agents.evaluation import Policy, aggregate, run_episode
from quadgait_env.envs.actions import pattern_position
from quadgait_env.gait.params import GaitParams, param_bounds, to_normalized
from quadgait_env.io import write_json_atomic

ENV_ID = "QuadGait-Rough-v0"
#: gait -> (env id searched, start preset, ground: "flat", "top" or "range").
GAITS = {
    "flat_gait": ("QuadGait-Track-v0", "trot", "flat"),
    "rough_gait": (ENV_ID, "crawl_fast", "top"),
    "mixed_gait": (ENV_ID, "crawl_fast", "range"),
}
#: The switch takes the rough gait once a terrain sample is this high or low, m.
SWITCH_BUMP_M = 0.003
#: The env set-up every policy acts in.
ENV_KWARGS: dict[str, Any] = {
    "action_mode": "gait",
    "preset": "crawl_fast",
    "gait_action": "absolute",
    "gait_fields": TUNED_FIELDS,
    "pattern_action": True,
    "terrain_obs": True,
}


def ground_kwargs(ground: str, top: float) -> dict[str, Any]:
    """The env keywords of a search's ground."""
    if ground == "flat":
        return {}
    if ground == "top":
        return {"terrain_height_m": top}
    return {"terrain_height_range": [0.0, top]}


def tune(name: str, trials: int, steps: int, episodes: int, top: float, folder: Path) -> Path:
    """Runs (or continues) the search of gait ``name``; its best parameters' file."""
    env_id, preset, ground = GAITS[name]
    entry = dict(yaml.safe_load((CONFIG_DIR / "search.yml").read_text())["QuadGait-Track-v0"])
    entry.update(fields=TUNED_FIELDS, episode_steps=steps, env_kwargs=ground_kwargs(ground, top))
    config = folder / f"{name}.config.yml"
    config.parent.mkdir(parents=True, exist_ok=True)
    config.write_text(yaml.safe_dump({env_id: entry}, sort_keys=False))
    run = folder / name
    search(config, env_id, preset, trials * episodes * steps, run, episodes)
    return run / "best_params.json"


def gait_action(params: dict[str, Any]) -> npt.NDArray[np.float32]:
    """A gait's absolute action in `ENV_KWARGS`' set-up: its fields, then its pattern."""
    gait = GaitParams.from_dict(params)
    position = pattern_position(gait.phase_offsets)
    if position is None:
        raise ValueError(f"the gait's pattern {gait.phase_offsets} is no crawl-trot blend")
    normalized = to_normalized(gait, TUNED_FIELDS, param_bounds("ers210"))
    return np.append(normalized, position).astype(np.float32)


def switch_act(
    flat: npt.NDArray[np.float32], bumpy: npt.NDArray[np.float32], index: list[int]
) -> Callable[[npt.NDArray[np.float32]], npt.NDArray[np.float32]]:
    """A fresh terrain switch (one per episode: it latches): action ``flat`` until a terrain
    sample (observation entries ``index``) reaches `SWITCH_BUMP_M`, ``bumpy`` from then on."""
    seen = [False]

    def act(obs: npt.NDArray[np.float32]) -> npt.NDArray[np.float32]:
        seen[0] = seen[0] or float(np.max(np.abs(obs[index]))) >= SWITCH_BUMP_M
        return bumpy if seen[0] else flat

    return act


def episodes(
    make: Callable[[], Policy], seeds: list[int], heights: list[float], steps: int, top: float
) -> dict[str, Any]:
    """A policy's figures over ``seeds`` (a fresh one per episode, whose bumps reach
    ``heights``), and by drawn height."""
    returns, falls = [], []
    for seed in seeds:
        metrics, _ = run_episode(make(), ENV_ID, seed, steps)
        returns.append(metrics["episode_return"])
        falls.append(metrics["fall_rate"])
    r, h = np.array(returns), np.array(heights)
    low, high = r[h < top / 2.0], r[h >= top / 2.0]
    return {
        "return": aggregate(returns),
        "falls": int(np.sum(falls)),
        "return_low_bumps": aggregate(low.tolist()) if len(low) > 1 else None,
        "return_high_bumps": aggregate(high.tolist()) if len(high) > 1 else None,
        "returns": returns,
        "heights_m": heights,
    }


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--trials", type=int, default=80, help="CMA-ES trials of each gait")
    parser.add_argument("--seeds", type=int, default=30, help="held-out evaluation episodes")
    parser.add_argument("--seed-base", type=int, default=100, help="first held-out seed")
    parser.add_argument("--top", type=float, default=0.012, help="the highest bumps, m")
    parser.add_argument("--smoke", action="store_true", help="seconds: 2 trials, 2 seeds")
    parser.add_argument("--out", type=Path, default=Path("runs/benchmarks/terrain_context.json"))
    args = parser.parse_args()
    steps, trial_episodes = 938, SEARCH_EPISODES
    if args.smoke:
        args.trials, args.seeds, steps, trial_episodes = 2, 2, 60, 1
    if args.trials < 2 or args.seeds < 2 or not 0.0 < args.top <= 0.05:
        parser.error("--trials and --seeds must be >= 2 and --top in (0, 0.05] m")
    folder = args.out.parent / f"{args.out.stem}_runs"
    actions, found = {}, {}
    for name in GAITS:
        path = tune(name, args.trials, steps, trial_episodes, args.top, folder)
        found[name] = json.loads(path.read_text())
        actions[name] = gait_action(found[name]["params"])
        print(f"{name}: {found[name]['score']:.1f} on its training episodes", flush=True)
    kwargs = {**ENV_KWARGS, "terrain_height_range": [0.0, args.top]}
    seeds = list(range(args.seed_base, args.seed_base + args.seeds))
    probe: Any = gym.make(ENV_ID, **kwargs).unwrapped
    index = list(probe.observation_structure["terrain_heights"])
    heights = []  # each episode's bump height: the env draws it at the seed's reset
    for seed in seeds:
        probe.reset(seed=seed)
        heights.append(probe.ground.height_m)
    probe.close()

    def held(action: npt.NDArray[np.float32]) -> Callable[[], Policy]:
        return lambda: Policy("held", "search", kwargs, lambda obs: action)

    makers = {name: held(action) for name, action in actions.items()}
    makers["terrain_switch"] = lambda: Policy(
        "terrain switch", "scripted", kwargs,
        switch_act(actions["flat_gait"], actions["mixed_gait"], index),
    )  # fmt: skip
    results: dict[str, Any] = {
        "env_id": ENV_ID,
        "top_m": args.top,
        "seeds": seeds,
        "switch_bump_m": SWITCH_BUMP_M,
        "gaits": {n: {"params": f["params"], "score": f["score"]} for n, f in found.items()},
        "policies": {},
    }
    for name, make in makers.items():
        entry = episodes(make, seeds, heights, steps, args.top)
        results["policies"][name] = entry
        r = entry["return"]
        print(f"{name:<15} {r['mean']:8.1f} ± {r['ci95']:.1f}, falls {entry['falls']}", flush=True)
    base = np.array(results["policies"]["mixed_gait"]["returns"])
    for name, entry in results["policies"].items():
        difference = np.array(entry["returns"]) - base
        entry["paired_vs_mixed_gait"] = {
            **aggregate(difference.tolist()),
            "wins": int(np.sum(difference > 0)),
        }
        d = entry["paired_vs_mixed_gait"]
        print(f"{name} - mixed_gait: {d['mean']:+.1f} ± {d['ci95']:.1f} ({d['wins']} better)")
    write_json_atomic(args.out, results)
    print(f"written {args.out}")


if __name__ == "__main__":
    main()

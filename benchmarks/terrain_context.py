"""Is the ground a context? Fixed gaits tuned for flat, rough and mixed ground, and a switch that
reads the ground, on Rough with the bumps' height drawn per episode.

    python benchmarks/terrain_context.py [--trials 80] [--seeds 30] [--seed-base 100]
        [--top 0.012] [--select-seed-base 500000] [--train-seed 0] [--smoke] [--out FILE]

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
flat-ground specialist). Learned on top of the gaits: ``learned_switch``, that switch with its
threshold learned from experience (`learn_threshold`: the flat and the mixed gait held on
`SELECT_EPISODES` training episodes each, every threshold of `SELECT_THRESHOLDS_M` scored on
their logs); ``ppo_library``, PPO choosing among the three gaits at every step (the env's
``gait_library`` action, `PPO_CONFIG`) on the command and the ground, with the same training
budget; ``ars_library``, sb3-contrib's ARS choosing between the flat and the mixed gait with a
linear policy of the ground's memory (``terrain_seen``, `ARS_CONFIG`), the same budget; and the
fixed gait to beat, ``mixed_gait_full``: the mixed ground's search given what the
learned switch had (the flat gait's search's trials and the switch's episodes on top). For
reference, as `contextual_gait` has them: ``seed_schedule`` (the paper's schedule, preset
``crawl_seed``) and ``ppo_joints`` (PPO on raw joint targets, `JOINTS_BUDGET` env steps, the
best of its evaluations). Per policy: the mean return with its 95 % interval and falls over the
held-out seeds, the same on the episodes below and above half of ``top``, the tracking RMSE
per step and over a cycle and the cost of transport (`POLICY_FIGURES`, mean and interval), its
cost in env steps (the searches of the gaits it walks and its own training), and each policy's
paired difference to ``mixed_gait`` (the same episodes). The runs live beside the result file
(``<out>_runs/<gait>``) and continue where they stopped.
"""

from __future__ import annotations

import argparse
import json
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import numpy.typing as npt
import yaml
from contextual_gait import (  # the benchmarks beside this one
    FIGURES,
    SEARCH_EPISODES,
    learning_steps,
    paired_gain,
    search,
)
from premise import TUNED_FIELDS

from agents.config import CONFIG_DIR
from agents.evaluation import Policy, aggregate, load_run, preset_policy, run_episode
from agents.training import TrainRequest, train
from quadgait_env.envs.actions import choice_bin, pattern_position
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
#: The learned switch: the terrain switch with its bump threshold learned from experience, from
#: `SELECT_EPISODES` training episodes of the flat and the mixed gait each (seeds from
#: `SELECT_SEED_BASE`, apart from the held-out ones and from the searches').
SELECT_EPISODES = 40
SELECT_SEED_BASE = 500_000
#: The thresholds it chooses from, m (the last: never switch).
SELECT_THRESHOLDS_M = (*np.round(np.arange(0.0005, 0.0201, 0.0005), 4).tolist(), math.inf)
#: The mixed ground's search given the learned switch's whole budget: the fixed gait to beat.
FULL_RUN = "mixed_gait_full"
#: PPO choosing the library gait at every step (``gait_library``: flat, mixed, rough; a fresh
#: policy acts 0, the mixed gait), on the command and the ground, with the learned switch's
#: budget on top of the three searches;
#: the best of its evaluations on the searches' training episodes (every `EVAL_FREQ` steps).
PPO_CONFIG: dict[str, Any] = {
    "policy": "MlpPolicy",
    "n_envs": 2,
    "normalize": True,
    "n_steps": 1024,
    "batch_size": 256,
    "n_epochs": 10,
    "learning_rate": 3.0e-4,
    "gamma": 0.98,
    "gae_lambda": 0.95,
    # gSDE: the exploration noise held for 32 steps (1 s), so that it tries a gait for a while
    # instead of changing gait every step; its σ reaches the neighbouring gaits' bins.
    "use_sde": True,
    "sde_sample_freq": 32,
    "policy_kwargs": "dict(net_arch=[64, 64], activation_fn=nn.Tanh, log_std_init=-1.0)",
}
#: Env steps between the SB3 learners' evaluations (PPO's and ARS's).
EVAL_FREQ = 25_000
#: ARS (sb3-contrib's, each direction's two candidates on one episode: `PairedARS`) choosing
#: the library gait with a linear policy of the ground's memory, ``terrain_seen`` (the
#: highest bump seen so far; standardised, as ARS V2 does): bias and weight, the same budget.
#: Its fresh policy acts 0, on the border of the two bins (0 is the mixed gait's): a
#: direction's two candidates are mirror images, one walking the flat gait until a bump height
#: that the perturbation sets and the mixed gait from there, the other the reverse, on one
#: episode; each update plays four episodes (16 in the budget). With a step of 0.1 instead of
#: 0.3 it learned a switch from one training seed of two (the other stayed at its start).
ARS_CONFIG: dict[str, Any] = {
    "policy": "LinearPolicy",
    "n_envs": 1,
    "normalize": True,
    "n_delta": 2,
    "n_top": 2,
    "delta_std": 0.3,
    "learning_rate": 0.3,
    "policy_kwargs": "dict(with_bias=True)",
}
#: The SB3 learners over the library action: algorithm -> (config, the observation entries it
#: sees, its library in bin order). PPO's library has the mixed gait in the middle, where a
#: fresh policy acts; ARS's is the learned switch's two gaits (0 is the mixed gait's bin), so
#: that it and the learned switch differ in how they learn, not in what they choose.
LEARNERS: dict[str, tuple[dict[str, Any], tuple[str, ...], tuple[str, ...]]] = {
    "ppo": (
        PPO_CONFIG,
        ("command", "terrain_heights", "terrain_scan"),
        ("flat_gait", "mixed_gait", "rough_gait"),
    ),
    "ars": (ARS_CONFIG, ("terrain_seen",), ("flat_gait", "mixed_gait")),
}
#: What each policy reports besides its return and falls (`contextual_gait.FIGURES`'): the
#: tracking RMSE per step and over a cycle, and the cost of transport.
POLICY_FIGURES = tuple(
    name for name in FIGURES if name.startswith("tracking_rmse") or name == "cost_of_transport"
)
#: The end-to-end baseline's budget: PPO on raw joint targets (`train_joints`), the issue's
#: 300 000 env steps per learner.
JOINTS_BUDGET = 300_000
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


def tune(
    name: str,
    trials: int,
    steps: int,
    episodes: int,
    top: float,
    folder: Path,
    run_name: str | None = None,
) -> Path:
    """Runs (or continues) the search of gait ``name`` (in ``folder/run_name``, default its
    name); its best parameters' file."""
    env_id, preset, ground = GAITS[name]
    entry = dict(yaml.safe_load((CONFIG_DIR / "search.yml").read_text())["QuadGait-Track-v0"])
    entry.update(fields=TUNED_FIELDS, episode_steps=steps, env_kwargs=ground_kwargs(ground, top))
    run_name = run_name or name
    config = folder / f"{run_name}.config.yml"
    config.parent.mkdir(parents=True, exist_ok=True)
    config.write_text(yaml.safe_dump({env_id: entry}, sort_keys=False))
    run = folder / run_name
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
    flat: npt.NDArray[np.float32],
    bumpy: npt.NDArray[np.float32],
    index: list[int],
    threshold_m: float = SWITCH_BUMP_M,
) -> Callable[[npt.NDArray[np.float32]], npt.NDArray[np.float32]]:
    """A fresh terrain switch (one per episode: it latches): action ``flat`` until a terrain
    sample (observation entries ``index``) reaches ``threshold_m``, ``bumpy`` from then on."""
    seen = [False]

    def act(obs: npt.NDArray[np.float32]) -> npt.NDArray[np.float32]:
        seen[0] = seen[0] or float(np.max(np.abs(obs[index]))) >= threshold_m
        return bumpy if seen[0] else flat

    return act


def logged_episode(
    action: npt.NDArray[np.float32], index: list[int], kwargs: dict[str, Any], seed: int, steps: int
) -> tuple[list[float], list[float]]:
    """One episode of a held gait, played as the evaluation plays them (`run_episode`): each
    step's reward and the highest terrain sample seen by then (observation entries ``index``,
    the observation the step acted on)."""
    highest: list[float] = []

    def act(obs: npt.NDArray[np.float32]) -> npt.NDArray[np.float32]:
        seen = float(np.max(np.abs(obs[index])))
        highest.append(max(highest[-1], seen) if highest else seen)
        return action

    _, log = run_episode(Policy("logged", "search", kwargs, act), ENV_ID, seed, steps)
    return log.reward, highest


def switched_return(
    flat: tuple[list[float], list[float]], bumpy: list[float], threshold_m: float
) -> float:
    """The return of the switch at ``threshold_m`` on one episode, estimated from the two held
    gaits' logs of it (the same seed: the same ground and commands): the flat gait's rewards
    until its highest sample reaches the threshold, the bumpy gait's from that step on (a flat
    episode that ended before, by a fall, counts as it ended)."""
    rewards, highest = flat
    at = next((t for t, h in enumerate(highest) if h >= threshold_m), None)
    if at is None:
        return sum(rewards)
    return sum(rewards[:at]) + sum(bumpy[at:])


def learn_threshold(
    flat: npt.NDArray[np.float32],
    bumpy: npt.NDArray[np.float32],
    index: list[int],
    kwargs: dict[str, Any],
    seeds: list[int],
    steps: int,
) -> dict[str, Any]:
    """The switch's threshold from experience: both gaits held on each training episode, every
    threshold of `SELECT_THRESHOLDS_M` scored on their logs (`switched_return`), the best
    mean return's taken. Returns it, each threshold's estimate and the env steps played."""
    logs = [
        (
            logged_episode(flat, index, kwargs, seed, steps),
            logged_episode(bumpy, index, kwargs, seed, steps)[0],
        )
        for seed in seeds
    ]
    estimates = {
        threshold: float(np.mean([switched_return(f, b, threshold) for f, b in logs]))
        for threshold in SELECT_THRESHOLDS_M
    }
    best = max(estimates, key=lambda threshold: estimates[threshold])
    played = sum(len(f[0]) + len(b) for f, b in logs)
    return {
        "threshold_m": best,
        "estimated_return": estimates[best],
        # (threshold, estimated return); a threshold of null: never switch.
        "estimates": [[t if math.isfinite(t) else None, e] for t, e in estimates.items()],
        "env_steps": played,
    }


def train_library(
    algo: str,
    found: dict[str, dict[str, Any]],
    kwargs: dict[str, Any],
    budget: int,
    steps: int,
    eval_episodes: int,
    run_dir: Path,
    smoke: bool,
    seed: int = 0,
) -> Policy:
    """``algo`` (a `LEARNERS` entry) over the library action of its gaits (their searches'
    results in ``found``) within ``budget`` env steps, its evaluations included (or continued
    where it stopped); the best evaluated policy (training seed ``seed``)."""
    env_kwargs = {
        key: value
        for key, value in kwargs.items()
        if key not in ("gait_action", "pattern_action", "gait_fields")
    }
    config, observed, library = LEARNERS[algo]
    gaits = [found[name]["params"] for name in library]
    env_kwargs.update(gait_library=gaits, observation_entries=list(observed))
    every = 200 if smoke else EVAL_FREQ
    learn = learning_steps(budget, every, eval_episodes * steps)
    entry = {**config, "n_timesteps": learn, "env_kwargs": env_kwargs}
    if smoke and algo == "ppo":
        entry.update(n_steps=64, batch_size=64)
    path = run_dir.parent / f"{run_dir.name}.{algo}.yml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump({f"{ENV_ID}-library": entry}, sort_keys=False))
    request = TrainRequest(
        algo, ENV_ID, run_dir, config=path, variant="library",
        total_timesteps=learn, eval_freq=every, eval_episodes=eval_episodes,
        eval_episode_steps=steps, start_at_origin=True, seed=seed,
    )  # fmt: skip
    train(request)  # continues a run that stopped; a finished one stays as it is
    return load_run(run_dir)


def train_joints(
    top: float, budget: int, steps: int, eval_episodes: int, run_dir: Path, smoke: bool,
    seed: int = 0,
) -> Policy:  # fmt: skip
    """The end-to-end baseline, PPO on raw joint targets (the package's ``joints`` entry for
    Rough) on this task's ground, within ``budget`` env steps, its evaluations included (or
    continued where it stopped); its best evaluated policy."""
    data = yaml.safe_load((CONFIG_DIR / "ppo.yml").read_text())
    entry = dict(data[f"{ENV_ID}-joints"])
    entry["env_kwargs"] = {
        **(entry.get("env_kwargs") or {}),
        "terrain_height_range": [0.0, top],
        **({"max_episode_steps": steps} if smoke else {}),
    }
    if smoke:
        entry.update(n_steps=64, batch_size=64)
    every = 200 if smoke else EVAL_FREQ
    learn = learning_steps(budget, every, eval_episodes * steps)
    entry["n_timesteps"] = learn
    path = run_dir.parent / f"{run_dir.name}.ppo.yml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump({f"{ENV_ID}-joints": entry}, sort_keys=False))
    request = TrainRequest(
        "ppo", ENV_ID, run_dir, config=path, variant="joints", total_timesteps=learn,
        eval_freq=every, eval_episodes=eval_episodes, eval_episode_steps=steps, seed=seed,
    )  # fmt: skip
    train(request)
    return load_run(run_dir)


def switch_points(policy: Policy, library: tuple[str, ...]) -> list[dict[str, Any]]:
    """Where a policy of ``terrain_seen`` alone changes gait: its action probed from 0 to 20 mm
    (the learned switch's thresholds' range) 0.05 mm apart, each change of bin as the
    ``terrain_seen`` at which it happens and the gait it goes to (the first entry: the gait
    at 0)."""
    points: list[dict[str, Any]] = []
    for seen in np.round(np.arange(0.0, 0.02001, 0.00005), 5).tolist():
        action = policy.act(np.array([seen], dtype=np.float32))
        gait = library[choice_bin(float(action[0]), len(library))]
        if not points or points[-1]["gait"] != gait:
            points.append({"terrain_seen_m": seen, "gait": gait})
    return points


def episodes(
    make: Callable[[], Policy], seeds: list[int], heights: list[float], steps: int, top: float
) -> dict[str, Any]:
    """A policy's figures over ``seeds`` (a fresh one per episode, whose bumps reach
    ``heights``), and by drawn height."""
    runs = [run_episode(make(), ENV_ID, seed, steps)[0] for seed in seeds]
    returns = [m["episode_return"] for m in runs]
    r, h = np.array(returns), np.array(heights)
    low, high = r[h < top / 2.0], r[h >= top / 2.0]
    return {
        "return": aggregate(returns),
        "falls": int(sum(m["fall_rate"] for m in runs)),
        "return_low_bumps": aggregate(low.tolist()) if len(low) > 1 else None,
        "return_high_bumps": aggregate(high.tolist()) if len(high) > 1 else None,
        # Tracking (per step and over a cycle) and the cost of transport: mean, 95 % interval.
        **{name: _mean_ci([m[name] for m in runs]) for name in POLICY_FIGURES},
        "returns": returns,
        "heights_m": heights,
    }


def _mean_ci(values: list[float]) -> dict[str, float]:
    figures = aggregate(values)
    return {"mean": figures["mean"], "ci95": figures["ci95"]}


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--trials", type=int, default=80, help="CMA-ES trials of each gait")
    parser.add_argument("--seeds", type=int, default=30, help="held-out evaluation episodes")
    parser.add_argument("--seed-base", type=int, default=100, help="first held-out seed")
    parser.add_argument("--top", type=float, default=0.012, help="the highest bumps, m")
    parser.add_argument("--smoke", action="store_true", help="seconds: 2 trials, 2 seeds")
    parser.add_argument(
        "--select-seed-base",
        type=int,
        default=SELECT_SEED_BASE,
        help="first training seed of the learned switch (another draw of its episodes)",
    )
    parser.add_argument(
        "--train-seed", type=int, default=0, help="the SB3 learners' seed (another training run)"
    )
    parser.add_argument("--out", type=Path, default=Path("runs/benchmarks/terrain_context.json"))
    args = parser.parse_args()
    steps, trial_episodes, select_episodes = 938, SEARCH_EPISODES, SELECT_EPISODES
    if args.smoke:
        args.trials, args.seeds, steps, trial_episodes, select_episodes = 2, 2, 60, 1, 3
    if args.trials < 2 or args.seeds < 2 or not 0.0 < args.top <= 0.05 or args.train_seed < 0:
        parser.error(
            "--trials and --seeds must be >= 2, --top in (0, 0.05] m and --train-seed >= 0"
        )
    held_out = range(args.seed_base, args.seed_base + args.seeds)
    training = range(args.select_seed_base, args.select_seed_base + select_episodes)
    if args.select_seed_base < 0 or set(held_out) & set(training):
        parser.error(
            "--select-seed-base: the learned switch's training seeds must be >= 0 and apart "
            "from the held-out ones"
        )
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
    # The paper's schedule, hand-designed, on the same ground (its own walker and actions).
    makers["seed_schedule"] = lambda: preset_policy(
        "crawl_seed", {"terrain_height_range": [0.0, args.top]}
    )
    makers["terrain_switch"] = lambda: Policy(
        "terrain switch", "scripted", kwargs,
        switch_act(actions["flat_gait"], actions["mixed_gait"], index),
    )  # fmt: skip
    first = args.select_seed_base
    train_seeds = list(range(first, first + select_episodes))
    learned = learn_threshold(
        actions["flat_gait"], actions["mixed_gait"], index, kwargs, train_seeds, steps
    )
    threshold = learned["threshold_m"]
    print(
        f"learned_switch: threshold {threshold * 1000:.1f} mm from {learned['env_steps']} env "
        f"steps (estimated return {learned['estimated_return']:.1f})",
        flush=True,
    )
    makers["learned_switch"] = lambda: Policy(
        "learned switch", "learned", kwargs,
        switch_act(actions["flat_gait"], actions["mixed_gait"], index, threshold),
    )  # fmt: skip
    # The best fixed gait given what the learned switch had: the mixed ground's search with
    # the flat gait's search's trials and the switch's training episodes on top (the same first
    # trials, from the same seed; its own run, named by its trials).
    full_trials = 2 * args.trials + math.ceil(learned["env_steps"] / (trial_episodes * steps))
    run_name = f"{FULL_RUN}_{full_trials}"
    path = tune("mixed_gait", full_trials, steps, trial_episodes, args.top, folder, run_name)
    found[FULL_RUN] = json.loads(path.read_text())
    makers[FULL_RUN] = held(gait_action(found[FULL_RUN]["params"]))
    print(f"{FULL_RUN}: {found[FULL_RUN]['score']:.1f} after {full_trials} trials", flush=True)
    suffix = f"_seed{args.train_seed}" if args.train_seed else ""  # another training run
    learners = {
        algo: train_library(
            algo,
            found,
            kwargs,
            learned["env_steps"],
            steps,
            trial_episodes,
            folder / f"{algo}_library{suffix}",
            args.smoke,
            args.train_seed,
        )
        for algo in LEARNERS
    }
    for algo, learner in learners.items():
        makers[f"{algo}_library"] = lambda learner=learner: learner
    joints = train_joints(
        args.top, JOINTS_BUDGET if not args.smoke else 400, steps, trial_episodes,
        folder / f"ppo_joints{suffix}", args.smoke, args.train_seed,
    )  # fmt: skip
    makers["ppo_joints"] = lambda: joints
    results: dict[str, Any] = {
        "env_id": ENV_ID,
        "top_m": args.top,
        "seeds": seeds,
        "switch_bump_m": SWITCH_BUMP_M,
        "train_seed": args.train_seed,
        "gaits": {n: {"params": f["params"], "score": f["score"]} for n, f in found.items()},
        "full_budget_trials": full_trials,
        "learned_switch": {
            "training_seeds": train_seeds,
            **learned,
            "threshold_m": threshold if math.isfinite(threshold) else None,  # null: never
        },
        **{
            f"{algo}_library": {"library": list(LEARNERS[algo][2]), "env_steps": learner.env_steps}
            for algo, learner in learners.items()
        },
        # Where the learned ARS policy changes gait: the threshold it learned.
        "ars_switch_points": switch_points(learners["ars"], LEARNERS["ars"][2]),
        "policies": {},
    }
    # What each policy's making cost, in env steps: the searches of the gaits it walks, and
    # the learned ones' own episodes (PPO's evaluations included).
    search_steps = args.trials * trial_episodes * steps
    costs = {name: search_steps for name in GAITS}
    costs.update(
        seed_schedule=0,
        terrain_switch=2 * search_steps,
        learned_switch=2 * search_steps + learned["env_steps"],
        **{
            f"{algo}_library": len(LEARNERS[algo][2]) * search_steps + learner.env_steps
            for algo, learner in learners.items()
        },
        ppo_joints=joints.env_steps,
    )
    costs[FULL_RUN] = full_trials * trial_episodes * steps
    for name, make in makers.items():
        entry = episodes(make, seeds, heights, steps, args.top)
        entry["env_steps"] = costs[name]
        results["policies"][name] = entry
        r = entry["return"]
        print(f"{name:<15} {r['mean']:8.1f} ± {r['ci95']:.1f}, falls {entry['falls']}", flush=True)
    base = results["policies"]["mixed_gait"]["returns"]
    for name, entry in results["policies"].items():
        entry["paired_vs_mixed_gait"] = paired_gain(entry["returns"], base)
        d = entry["paired_vs_mixed_gait"]
        print(f"{name} - mixed_gait: {d['mean']:+.1f} ± {d['ci95']:.1f} ({d['wins']} better)")
    write_json_atomic(args.out, results)
    print(f"written {args.out}")


if __name__ == "__main__":
    main()

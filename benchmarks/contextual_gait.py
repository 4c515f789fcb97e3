"""Learning that pays: gait-parameter policies against the best fixed gaits, same budget and seeds.

    python benchmarks/contextual_gait.py --task track|rough [--budget STEPS] [--seeds N]
        [--seed-base K] [--methods a,b,...] [--train-seed S] [--out DIR] [--smoke]

Every method gets the same environment-step budget (and a learner at most ``--time-limit-min``
minutes of training, the issue's 30: one stopped by it is evaluated where it stopped, its steps
reported) on the task (``QuadGait-Track-v0`` or
``QuadGait-Rough-v0``) and is evaluated on the same held-out seeds ``K .. K+N-1`` (training and
search episodes use seeds from 0), whole episodes of the id's length:

- ``constant_cmaes``: the best constant parameter set, CMA-ES on the task's return
  (``train.py --method cmaes``; trials of `SEARCH_EPISODES` whole episodes) from the best
  preset with a fixed schedule (``--fixed-preset``: another);
- ``seed_schedule``: the paper's schedule, hand-designed (preset ``crawl_seed``);
- ``hand_tuned_best``: the preset with the highest return on the training seeds 0..2;
- ``scripted_switch``: a hand-written contextual policy, the ceiling a learner should reach
  with the same gaits: standing (β 1, no sway) on a zero command, the trot_fast gait on a
  command beyond the crawl's reach, the crawl_fast gait otherwise (`SWITCH_*`);
- ``ppo_gait``, ``sac_gait``, ``tqc_gait``, ``ars_gait``: learned parameter policies (``train.py
  --method ppo|sac|tqc|ars --variant contextual``: residuals of β, cycle time, body height and
  the gait pattern, crawl to trot) on top of a CMA-ES gait found with half the budget (the same
  search as ``constant_cmaes``'s; they learn with the other half and are charged both), their
  fresh policies acting 0 (``start_at_origin``: exactly that gait); each is evaluated on the
  search's training episodes (whole ones, whatever it trains on) before learning and every
  `EVAL_FREQ` steps (charged to it too), and the best of those policies is the one evaluated
  here;
- ``ppo_joints``: PPO on raw joint targets (``--variant joints``), the end-to-end baseline
  (selected the same way);
- ``learner_origin`` (whenever a contextual learner runs): that origin gait as the learners
  start in it (their env, a residual of 0), what learning adds to.

With ``--flat-run`` (on rough) a flat-ground search's gait is evaluated too, as
``constant_cmaes_flat``: the fixed gait tuned on flat ground. It writes
``DIR/contextual_gait.json`` (``{"task", "budget", "methods": {name: {"return_mean",
"return_ci95", "tracking_rmse_vx", "tracking_rmse_vy", "tracking_rmse_omega", "fall_rate",
"cost_of_transport", "env_steps", "wall_time_s", "reward_per_step_by_kind", "steps_by_kind",
...}}, "best_learned", "paired"}``: the mean reward per step under each kind of command (where a
method makes and loses its return; the steps each kind held over all the seeds), for a learner
its learning curve (``evaluations``: the steps and training-episode return of each periodic
evaluation, from which the steps it took to reach a return are read), and the best
learned method's per-episode return differences against each fixed method on the same seeds) and
``DIR/schedule.png``: the gait the best learned policy walks (β, cycle time, step height,
pattern) over the commanded speed, beside the seed's schedule. Runs live in ``DIR/runs/<method>``
and continue where they stopped (rerun the same command after an interruption); ``--train-seed``
trains the learners again from another seed (the searches and held-out seeds stay). ``--smoke``
trains every method for a few hundred steps on short episodes (seconds; the test suite runs it).
"""

from __future__ import annotations

import argparse
import json
import math
import multiprocessing
import time
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import numpy.typing as npt
import yaml

import quadgait_env  # noqa: F401  (registers the ids)
from agents.config import CONFIG_DIR
from agents.evaluation import Policy, aggregate, load_run, preset_policy, run_episode
from agents.runs import RunDir
from agents.training import TrainRequest, train
from quadgait_env.envs.actions import pattern_position
from quadgait_env.io import write_json_atomic
from quadgait_env.presets import load_gait_presets

TASKS = {"track": "QuadGait-Track-v0", "rough": "QuadGait-Rough-v0"}
#: Learned methods: (algorithm, config variant).
LEARNERS = {
    "ppo_gait": ("ppo", "contextual"),
    "ars_gait": ("ars", "contextual"),
    "ppo_joints": ("ppo", "joints"),
    "sac_gait": ("sac", "contextual"),
    "tqc_gait": ("tqc", "contextual"),
}
METHODS = ("constant_cmaes", "seed_schedule", "hand_tuned_best", "scripted_switch", *LEARNERS)
#: The scripted switch: slower commands (m/s, rad/s) stand, faster linear ones trot.
SWITCH_STAND_MPS, SWITCH_STAND_RADPS, SWITCH_TROT_MPS = 0.004, 0.02, 0.065
#: ... the gait fields it sets (absolute), and its three gaits (presets, then overrides).
SWITCH_FIELDS = ("beta", "cycle_time_s", "step_height_m", "body_height_m", "sway_m")
SWITCH_GAITS = {
    "stand": ("crawl_fast", {"beta": 1.0, "sway_m": 0.0, "cycle_time_s": 1.5}),
    "crawl": ("crawl_fast", {}),
    "trot": ("trot_fast", {}),
}
#: Episodes a search trial plays (the config's 2 let through gaits that fall from one start in a
#: few: such a Track gait fell on 1 of 5 held-out seeds, a Rough one on 3 of 5).
SEARCH_EPISODES = 4
#: Env steps between a learner's evaluations on the search's training episodes (its best one is
#: the policy evaluated here, the one before learning included; their steps are charged to it).
EVAL_FREQ = 25_000
#: Training seeds of the hand-tuned presets' ranking.
RANKING_SEEDS = (0, 1, 2)
#: Per method, the figures of the result file, from the evaluation's metrics.
FIGURES = (
    "tracking_rmse_vx",
    "tracking_rmse_vy",
    "tracking_rmse_omega",
    "tracking_rmse_vx_window",
    "tracking_rmse_vy_window",
    "tracking_rmse_omega_window",
    "fall_rate",
    "cost_of_transport",
    "speed_cm_per_min",
    "foot_slip_mm_per_stance",
)


def write_configs(folder: Path, env_id: str, smoke: bool) -> dict[str, Path]:
    """This run's config files (the package's entries for ``env_id``; in ``--smoke`` cut to a
    few hundred steps), by algorithm (``search`` for CMA-ES): what the runs were trained with,
    kept beside them."""
    folder.mkdir(parents=True, exist_ok=True)
    wanted: dict[str, list[str]] = {"search": [env_id]}
    for algo, variant in LEARNERS.values():
        wanted.setdefault(algo, []).append(f"{env_id}-{variant}")
    paths = {}
    for algo, keys in wanted.items():
        data = yaml.safe_load((CONFIG_DIR / f"{algo}.yml").read_text())
        # The search's Rough entry is Track's: the same objective and episodes, rougher ground.
        entries = {k: dict(data[k] if k in data else data["QuadGait-Track-v0"]) for k in keys}
        if smoke:
            for entry in entries.values():
                small = {"n_steps": 64, "batch_size": 64, "learning_starts": 100, "n_delta": 2}
                entry.update({k: v for k, v in small.items() if k in entry})
                if "n_top" in entry:
                    entry["n_top"] = 1
                if algo == "search":
                    entry.update(episodes=1, episode_steps=40)
                else:
                    entry["env_kwargs"] = {
                        **(entry.get("env_kwargs") or {}),
                        "max_episode_steps": 40,
                    }
        paths[algo] = folder / f"{algo}.yml"
        paths[algo].write_text(yaml.safe_dump(entries, sort_keys=False))
    return paths


def start_learners_from(paths: dict[str, Path], env_id: str, preset: str, best: Path) -> None:
    """Sets every contextual learner's residual origin to a search's best parameters (the
    searched fields of ``best``, a ``best_params.json``) on its ``preset``."""
    found = json.loads(best.read_text())
    overrides = {k: float(found["params"][k]) for k in found["normalized"]}
    for algo in ("ppo", "sac", "tqc", "ars"):
        data = yaml.safe_load(paths[algo].read_text())
        entry = data[f"{env_id}-contextual"]
        entry["env_kwargs"] = {
            **(entry.get("env_kwargs") or {}),
            "preset": preset,
            "gait_overrides": overrides,
        }
        paths[algo].write_text(yaml.safe_dump(data, sort_keys=False))


def origin_policy(paths: dict[str, Path], env_id: str, steps: int) -> Policy:
    """The learners' residual origin as they start in it: their env (`start_learners_from`)
    with a residual of 0 held, the policy a fresh learner starts as (``start_at_origin``)."""
    algo = next(a for a, variant in LEARNERS.values() if variant == "contextual")
    entry = yaml.safe_load(paths[algo].read_text())[f"{env_id}-contextual"]
    kwargs = dict(entry["env_kwargs"])
    probe = gym.make(env_id, **kwargs)
    zero = np.zeros(probe.action_space.shape, dtype=np.float32)
    probe.close()
    return Policy("learner_origin", "search", kwargs, lambda obs: zero, steps)


def search(
    config: Path,
    env_id: str,
    preset: str,
    budget: int,
    run_dir: Path,
    episodes: int,
    processes: int = 1,
) -> None:
    """CMA-ES on the task's return from ``preset``, trials of ``episodes`` episodes (played in
    ``processes`` processes), as many as fit in ``budget``."""
    data = yaml.safe_load(config.read_text())
    entry = data[env_id]
    entry["preset"] = preset
    entry["episodes"] = episodes
    entry["n_trials"] = max(2, budget // (int(entry["episodes"]) * int(entry["episode_steps"])))
    path = run_dir.parent / f"{run_dir.name}.search.yml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    train(TrainRequest("cmaes", env_id, run_dir, config=path, processes=processes))


def learning_steps(remaining: int, every: int, episode_steps: int) -> int:
    """The most training steps that leave room, within ``remaining`` env steps, for the
    periodic evaluations (before learning, every ``every`` steps and at the end,
    ``episode_steps`` each): with k evaluations, at most ``(k - 1) every`` steps and what the k
    leave of ``remaining``; the best k."""
    best, k = 0, 1
    while remaining - k * episode_steps > 0:
        best = max(best, min(remaining - k * episode_steps, (k - 1) * every))
        k += 1
    return max(best, 100)


#: The policy the forked evaluation workers play (`evaluate` with processes > 1): set before the
#: workers fork, so that a policy need not pickle (its ``act`` is often a closure).
_EVALUATED: Policy | None = None


def _held_out_episode(env_id: str, seed: int, steps: int) -> tuple[dict[str, float], Any]:
    assert _EVALUATED is not None
    return run_episode(_EVALUATED, env_id, seed, steps)


def evaluate(
    policy: Policy, env_id: str, seeds: list[int], steps: int, processes: int = 1
) -> dict[str, Any]:
    """The policy's figures over ``seeds``: each metric's mean and 95 % interval. With
    ``processes`` > 1 the episodes run in that many forked workers (each episode alone in
    its env, from its seed: the figures are the same as in one process)."""
    global _EVALUATED
    if processes > 1 and len(seeds) > 1:
        _EVALUATED = policy
        try:
            context = multiprocessing.get_context("fork")
            with context.Pool(min(processes, len(seeds))) as pool:
                episodes = pool.starmap(_held_out_episode, [(env_id, s, steps) for s in seeds])
        finally:
            _EVALUATED = None
    else:
        episodes = [run_episode(policy, env_id, seed, steps) for seed in seeds]
    runs = [metrics for metrics, _ in episodes]
    returns = aggregate([r["episode_return"] for r in runs])
    # Where the return is made and lost: the mean reward per step under each kind of command.
    by_kind: dict[str, list[float]] = {}
    for _, log in episodes:
        for kind, reward in zip(log.kind, log.reward, strict=True):
            by_kind.setdefault(kind, []).append(reward)
    out: dict[str, Any] = {
        "return_mean": returns["mean"],
        "return_ci95": returns["ci95"],
        "returns": returns["values"],
        "reward_per_step_by_kind": {k: float(np.mean(v)) for k, v in sorted(by_kind.items())},
        "steps_by_kind": {k: len(v) for k, v in sorted(by_kind.items())},
    }
    for name in FIGURES:
        agg = aggregate([r[name] for r in runs])
        out[name], out[f"{name}_ci95"] = agg["mean"], agg["ci95"]
    return out


def scripted_switch(
    env_id: str,
    gaits: dict[str, tuple[str, dict[str, float]]] | None = None,
    env_kwargs: dict[str, Any] | None = None,
) -> Policy:
    """The hand-written contextual policy (``scripted_switch``) on the crawl_fast walker: its
    three gaits ``gaits`` (default `SWITCH_GAITS`: preset, then overrides) by the command;
    ``env_kwargs`` go to the env too (command ranges, walker overrides)."""
    from quadgait_env.gait.params import param_bounds, to_normalized

    kwargs: dict[str, Any] = {
        **(env_kwargs or {}),
        "action_mode": "gait",
        "preset": "crawl_fast",
        "gait_action": "absolute",
        "gait_fields": SWITCH_FIELDS,
        "pattern_action": True,
    }
    probe: Any = gym.make(env_id, **kwargs).unwrapped
    command = probe.observation_structure["command"]
    probe.close()
    presets, bounds = load_gait_presets("ers210"), param_bounds("ers210")
    actions = {}
    for name, (preset, changes) in (gaits or SWITCH_GAITS).items():
        params = presets[preset].params.replace(**changes)
        position = pattern_position(params.phase_offsets)
        assert position is not None
        actions[name] = np.append(to_normalized(params, SWITCH_FIELDS, bounds), position)

    def act(obs: npt.NDArray[np.float32]) -> npt.NDArray[np.float32]:
        vx, vy, w = (float(obs[i]) for i in command)
        speed = math.hypot(vx, vy)
        if speed < SWITCH_STAND_MPS and abs(w) < SWITCH_STAND_RADPS:
            return actions["stand"].astype(np.float32)
        return actions["trot" if speed > SWITCH_TROT_MPS else "crawl"].astype(np.float32)

    return Policy("scripted switch", "scripted", kwargs, act)


def rank_presets(env_id: str, steps: int) -> tuple[list[tuple[str, float]], int]:
    """Every preset's mean return on the training seeds, best first, and the env steps spent."""
    scores, spent = [], 0
    for name in load_gait_presets("ers210"):
        policy = preset_policy(name)
        runs = [run_episode(policy, env_id, seed, steps)[0] for seed in RANKING_SEEDS]
        spent += steps * len(RANKING_SEEDS)
        scores.append((name, float(np.mean([r["episode_return"] for r in runs]))))
    return sorted(scores, key=lambda s: -s[1]), spent


def schedule_trace(policy: Policy, env_id: str, seed: int, steps: int) -> dict[str, list[float]]:
    """What the walker walks under ``policy`` in one episode, step by step: the commanded
    speed, β, cycle time, step height and the pattern position (-1 crawl, +1 trot)."""
    env = policy.make_env(env_id, steps)
    u: Any = env.unwrapped
    obs, _ = env.reset(seed=seed)
    trace: dict[str, list[float]] = {k: [] for k in ("speed", "beta", "cycle", "height", "pattern")}
    done = False
    while not done and u.walker is not None:
        obs, _, terminated, truncated, info = env.step(policy.act(obs))
        done = terminated or truncated
        p = u.walker.params
        trace["speed"].append(float(np.hypot(*np.asarray(info["command"])[:2])))
        trace["beta"].append(p.beta)
        trace["cycle"].append(u.walker.cycle_time_now())
        trace["height"].append(p.step_height_m)
        position = pattern_position(p.phase_offsets)
        trace["pattern"].append(math.nan if position is None else position)
    env.close()
    return trace


def plot_schedules(path: Path, traces: dict[str, dict[str, list[float]]]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 4, figsize=(16, 3.6))
    labels = {
        "beta": "β",
        "cycle": "cycle time, s",
        "height": "step height, m",
        "pattern": "pattern (-1 crawl, +1 trot)",
    }
    for ax, (key, label) in zip(axes, labels.items(), strict=True):
        for name, trace in traces.items():
            ax.scatter(trace["speed"], trace[key], s=4, alpha=0.5, label=name)
        ax.set_xlabel("commanded speed, m/s")
        ax.set_ylabel(label)
        ax.ticklabel_format(axis="y", useOffset=False)
    axes[0].legend(markerscale=4)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--task", choices=sorted(TASKS), default="track")
    parser.add_argument("--budget", type=int, default=300_000, help="env steps per method")
    parser.add_argument("--seeds", type=int, default=5, help="held-out evaluation seeds")
    parser.add_argument("--seed-base", type=int, default=100, help="first held-out seed")
    parser.add_argument("--methods", default=",".join(METHODS), help="comma-separated subset")
    parser.add_argument(
        "--out",
        type=Path,
        default=None,
        help="the folder (default runs/contextual/<task>), or a .json file in it for the results",
    )
    parser.add_argument(
        "--time-limit-min", type=float, default=30.0, help="training minutes per learner at most"
    )
    parser.add_argument(
        "--flat-run",
        type=Path,
        default=None,
        help="rough: a flat-ground search run (track's runs/constant_cmaes) to evaluate here too, "
        "as constant_cmaes_flat",
    )
    parser.add_argument(
        "--fixed-preset",
        default=None,
        help="the preset the CMA-ES searches (constant_cmaes, the learners' origin) start from "
        "(default: the best-ranked preset with a fixed schedule)",
    )
    parser.add_argument(
        "--train-seed",
        type=int,
        default=0,
        help="the learners' training seed (their networks, exploration and training episodes; "
        "the searches and the held-out seeds stay the same): another seed measures the spread "
        "of a learner over its training runs",
    )
    parser.add_argument("--smoke", action="store_true", help="seconds: tiny budgets (tests)")
    args = parser.parse_args()
    methods = [m.strip() for m in args.methods.split(",") if m.strip()]
    unknown = sorted(set(methods) - set(METHODS))
    if unknown:
        parser.error(f"unknown method(s) {unknown}; allowed: {list(METHODS)}")
    if args.smoke:
        args.budget, args.seeds = 400, 2
    if args.budget < 100 or args.seeds < 2:
        parser.error(f"--budget must be >= 100 and --seeds >= 2, got {args.budget}, {args.seeds}")
    presets = load_gait_presets("ers210")
    fixed = sorted(n for n, p in presets.items() if p.walker.schedule == "fixed")
    if args.fixed_preset is not None and args.fixed_preset not in fixed:
        parser.error(
            f"--fixed-preset must be a preset with a fixed schedule, got {args.fixed_preset!r}; "
            f"allowed: {fixed}"
        )
    env_id = TASKS[args.task]
    out: Path = args.out or Path(f"runs/contextual/{args.task}")
    result_path = out if out.suffix == ".json" else out / "contextual_gait.json"
    out = result_path.parent
    steps = 40 if args.smoke else int(gym.spec(env_id).max_episode_steps or 938)
    seeds = list(range(args.seed_base, args.seed_base + args.seeds))
    configs = write_configs(out / "configs", env_id, args.smoke)
    results: dict[str, Any] = {
        "task": args.task,
        "env_id": env_id,
        "budget": args.budget,
        "train_seed": args.train_seed,
        "seeds": seeds,
        "episode_steps": steps,
        "methods": {},
    }
    policies: dict[str, Policy] = {}
    ranking, ranking_steps = rank_presets(env_id, steps)
    results["preset_ranking"] = ranking
    fixed_preset = args.fixed_preset or next(n for n, _ in ranking if n in fixed)
    results["fixed_preset"] = fixed_preset
    origin_steps = 0
    episodes = 1 if args.smoke else SEARCH_EPISODES
    if any(LEARNERS[m][1] == "contextual" for m in methods if m in LEARNERS):
        # The learners' residual origin: a CMA-ES gait on half the budget (theirs is the rest).
        origin = out / "runs" / "origin_cmaes"
        search(configs["search"], env_id, fixed_preset, args.budget // 2, origin, episodes)
        start_learners_from(configs, env_id, fixed_preset, origin / "best_params.json")
        origin_steps = load_run(origin).env_steps
        results["learner_origin"] = {
            "env_steps": origin_steps,
            "params": json.loads((origin / "best_params.json").read_text())["params"],
        }
        # What learning adds to it: the origin as the learners start in it, on the same seeds.
        start = origin_policy(configs, env_id, origin_steps)
        entry = evaluate(start, env_id, seeds, steps)
        entry.update(env_steps=origin_steps, wall_time_s=0.0, policy=start.name)
        results["methods"]["learner_origin"] = entry
        policies["learner_origin"] = start
    for method in methods:
        started = time.perf_counter()
        run_dir = out / "runs" / method
        if method == "scripted_switch":
            policy = scripted_switch(env_id)
        elif method == "seed_schedule":
            policy = preset_policy("crawl_seed")
        elif method == "hand_tuned_best":
            policy = preset_policy(ranking[0][0])
            policy.env_steps = ranking_steps
        elif method == "constant_cmaes":
            search(configs["search"], env_id, fixed_preset, args.budget, run_dir, episodes)
            policy = load_run(run_dir)
        else:
            algo, variant = LEARNERS[method]
            spent = origin_steps if variant == "contextual" else 0
            every = 200 if args.smoke else EVAL_FREQ
            request = TrainRequest(
                algo, env_id, run_dir, config=configs[algo], variant=variant, seed=args.train_seed,
                total_timesteps=learning_steps(args.budget - spent, every, episodes * steps),
                time_limit_s=60.0 * args.time_limit_min,
                eval_freq=every, eval_episodes=episodes, eval_episode_steps=steps,
                start_at_origin=variant == "contextual",
            )  # fmt: skip
            train(request)
            policy = load_run(run_dir)  # its best evaluation (their steps in env_steps)
            policy.env_steps += spent  # the search that found their origin
        entry = evaluate(policy, env_id, seeds, steps)
        entry["env_steps"] = policy.env_steps
        entry["wall_time_s"] = policy.wall_time_s or time.perf_counter() - started
        entry["policy"] = policy.name
        if method in LEARNERS:
            result = RunDir(run_dir).result()
            entry["stopped_by_time_limit"] = result.get("stopped_by_time_limit_s") is not None
            entry["selected"] = result.get("best_eval")
            entry["eval_env_steps"] = result.get("eval_env_steps", 0)
            # Its learning curve on its training episodes: steps and return of each evaluation.
            entry["evaluations"] = [
                [record["steps"], record["return_mean"]]
                for record in RunDir(run_dir).evaluations().get("evaluations", [])
            ]
        results["methods"][method] = entry
        policies[method] = policy
        print(
            f"{method:<16} return {entry['return_mean']:8.2f} ± {entry['return_ci95']:.2f}, "
            f"rmse vx {entry['tracking_rmse_vx']:.4f} vy {entry['tracking_rmse_vy']:.4f} "
            f"ω {entry['tracking_rmse_omega']:.3f} (over a cycle: "
            f"{entry['tracking_rmse_vx_window']:.4f} {entry['tracking_rmse_vy_window']:.4f} "
            f"{entry['tracking_rmse_omega_window']:.3f}), falls {entry['fall_rate']:.2f}, "
            f"{entry['env_steps']} steps, {entry['wall_time_s']:.0f} s",
            flush=True,
        )
        write_json_atomic(result_path, results, default=_json_default)
    if args.flat_run is not None:
        flat = load_run(args.flat_run)
        entry = evaluate(flat, env_id, seeds, steps)
        entry.update(env_steps=flat.env_steps, wall_time_s=flat.wall_time_s, policy=flat.name)
        results["methods"]["constant_cmaes_flat"] = entry
        print(
            f"constant_cmaes_flat return {entry['return_mean']:8.2f} ± {entry['return_ci95']:.2f}"
        )
        write_json_atomic(result_path, results, default=_json_default)
    learned = [m for m in methods if m in LEARNERS and m != "ppo_joints"]
    if learned:
        best = max(learned, key=lambda m: results["methods"][m]["return_mean"])
        results["best_learned"] = best
        traces = {best: schedule_trace(policies[best], env_id, seeds[0], steps)}
        if "seed_schedule" in policies:
            traces["seed_schedule"] = schedule_trace(
                policies["seed_schedule"], env_id, seeds[0], steps
            )
        plot_schedules(out / "schedule.png", traces)
        results["schedule_plot"] = "schedule.png"
        results["paired"] = paired(results["methods"], best)
        for name, diff in results["paired"].items():
            print(
                f"{best} - {name}: {diff['difference_mean']:+.1f} ± {diff['difference_ci95']:.1f} "
                f"per episode, better in {diff['wins']} of {diff['episodes']}"
            )
    write_json_atomic(result_path, results, default=_json_default)
    print(f"written {result_path}")


def paired_gain(returns: list[float], base: list[float]) -> dict[str, Any]:
    """``returns`` against ``base`` on the same episodes: the per-episode differences'
    `aggregate` (mean, 95 % interval, values) and the episodes ``returns`` wins."""
    diff = np.asarray(returns, dtype=np.float64) - np.asarray(base, dtype=np.float64)
    return {**aggregate(diff.tolist()), "wins": int((diff > 0).sum())}


def paired(entries: dict[str, dict[str, Any]], best: str) -> dict[str, dict[str, Any]]:
    """The best learned method against every fixed one on the same held-out episodes: the mean
    of the per-episode return differences, its 95 % interval and the episodes it wins."""
    mine = np.asarray(entries[best]["returns"], dtype=np.float64)
    out = {}
    for name, entry in entries.items():
        if name in LEARNERS:
            continue
        diff = mine - np.asarray(entry["returns"], dtype=np.float64)
        agg = aggregate(diff.tolist())
        out[name] = {
            "difference_mean": agg["mean"],
            "difference_ci95": agg["ci95"],
            "wins": int((diff > 0).sum()),
            "episodes": len(diff),
        }
    return out


def _json_default(value: Any) -> Any:
    if isinstance(value, float | np.floating):
        return None if not math.isfinite(value) else float(value)
    if isinstance(value, np.integer):
        return int(value)
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")


if __name__ == "__main__":
    main()

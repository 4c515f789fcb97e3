"""Learning that pays on a widened Track: a linear policy of the command, learned by ARS, choosing
between the best fixed gait and a fast-command specialist, against the fixed gaits given the
same budget (25 minutes with 2 processes on 50 held-out programs given ``--fixed-run`` and
``--specialist-run``, each missing run's search 5-10 minutes more; with ``--specialist-preset
record_trot`` 30-40 minutes from nothing; ``--smoke`` in CI).

    python benchmarks/track_library.py [--fixed-run DIR] [--specialist-run DIR]
        [--specialist-preset NAME [--specialist-steps N] [--specialist-trials N]]
        [--observe command planned_velocity] [--slow-down-before-change] [--eval-episodes 4]
        [--command-ranges JSON] [--trials 20] [--budget STEPS] [--train-seeds 0 1 2]
        [--seeds 20] [--seed-base 100] [--processes 2] [--smoke] [--out FILE]

`track_oracle` measured that on Track's program as it is no policy that picks its gait by the
command can beat the best fixed gait (the oracle switch over a specialist per kind gains 0.6 %),
and that Track widened to fast commands of 0.15-0.25 m/s (``--command-ranges``, default
``{"fast_mps": 0.25}``) is contextual: there a gait searched on fast commands alone gains
58 per episode on them. This benchmark learns on top of that, on the widened program:

1. ``fixed``: the best fixed gait of Track, CMA-ES from the trot on the default Track's return
   with `contextual_gait`'s constant_cmaes budget (300 000 env steps; ``--fixed-run`` reuses
   such a run). The widened task's own search from the trot ends in a slow crawl below it
   (`track_oracle`), so this is the fixed gait to start from.
2. ``specialist``: CMA-ES from the fixed gait on the widened program's fast commands alone
   (``--trials`` trials of `SEARCH_EPISODES` episodes, σ0 0.1: `track_oracle.search_specialist`;
   ``--specialist-run`` reuses one). Or, with ``--specialist-preset``, a preset's gait on its
   own walker settings (`quadgait_env.gait.GAIT_SETTINGS`: the library entry's ``walker``,
   in force while it is chosen), costing its search's steps (``--specialist-steps``; known
   for `PRESET_SEARCH_STEPS`): the trot's walker walks no gait fast, the record's does; with
   ``--specialist-trials`` tuned first to the fast commands alone on its walker (CMA-ES, its
   steps added to the cost).
3. ``ars_library_seed<k>``: `agents.paired_ars.PairedARS` with a linear policy of the command
   (``observation_entries: [command]``, standardised; `terrain_context.ARS_CONFIG`, its fresh
   policy acting 0 on the border of the two bins, so that a direction's two candidates are
   mirror images: one walks the specialist on the commands the direction favours, the other
   on the rest) over the two-gait library action
   (``gait_library``: the specialist, then the fixed gait; a fresh policy acts 0, the fixed
   gait's bin), ``--budget`` env steps each (default the specialist's search's, its
   evaluations included: ``--eval-episodes`` training programs each, default the searches'
   `SEARCH_EPISODES`, on which the best evaluated policy is kept),
   once per training seed of ``--train-seeds``: whether learning finds the switch is measured
   over training runs, not one draw. ``--observe`` names its observation entries (default the
   command; ``planned_velocity`` adds the walker's planned twist, which tells a policy that
   the trunk still moves fast when a fast command ends). With ``--slow-down-before-change``
   the library's walker holds a change to a gait that cannot walk the planned twist back
   until the trunk has slowed to it (`quadgait_env.gait.change`), for the learners and the
   switches alike (the fixed gaits never change gait: their searches are the same).
4. The fixed gaits to beat, given what one learner cost in all (the gaits' searches and its
   own budget), CMA-ES on the whole widened program, σ0 0.1: ``fixed_full`` from the fixed
   gait, ``specialist_full`` from the specialist on its walker settings.
5. References: ``command_switch``, the specialist while the command asks more than the fastest
   straight command (``command_ranges.vx_mps``: exactly the fast commands, the oracle of
   `track_oracle`'s ``library_oracle``); with ``planned_velocity`` observed,
   ``velocity_switch``, the specialist also while the planned forward speed is above the middle
   of the fastest straight and the slowest fast command; and ``specialist``, the specialist's
   gait throughout.

Each policy on ``--seeds`` held-out programs: `contextual_gait.evaluate`'s figures (return,
tracking RMSE per step and over a cycle, falls, cost of transport), its cost in env steps
(the searches of the gaits it walks and its own training) and its return paired with
``fixed``'s and ``fixed_full``'s on the same programs; for each learner the command speed at
which it switches gait (``switch_points``). Runs live beside the result file (``<out>_runs/``)
and continue where they stopped.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import numpy.typing as npt
import yaml
from contextual_gait import (
    SEARCH_EPISODES,
    evaluate,
    learning_steps,
    paired_gain,
    search,
    write_configs,
)
from terrain_context import ARS_CONFIG  # the benchmarks beside this one: ARS over a library
from track_oracle import (
    ENV_ID,
    FIXED_PRESET,
    check_command_ranges,
    search_gait,
    search_specialist,
    with_env,
)

import quadgait_env  # noqa: F401  (registers the ids)
from agents.evaluation import Policy, load_run
from agents.runs import RunDir
from agents.training import TrainRequest, train
from quadgait_env.envs.actions import choice_bin
from quadgait_env.gait import GAIT_SETTINGS
from quadgait_env.gait.params import param_bounds, to_normalized
from quadgait_env.io import write_json_atomic
from quadgait_env.presets import load_gait_presets

#: The widened program (`track_oracle`'s measured one): fast commands up to 0.25 m/s.
WIDENED = {"fast_mps": 0.25}
#: Env steps between the learner's evaluations.
EVAL_FREQ = 25_000
#: The library's gaits in bin order.
LIBRARY = ("specialist", "fixed")
#: The env steps of the searches that found the searched presets (`--specialist-preset`):
#: `record_trot`'s TPE (323 890) and CMA-ES (169 548) runs of `benchmarks/results/
#: record_300_report.json`.
PRESET_SEARCH_STEPS = {"record_trot": 323_890 + 169_548}
#: What a learner may observe (`--observe`).
OBSERVABLE = ("command", "planned_velocity")


def best_gait(run_dir: Path) -> tuple[dict[str, float], tuple[str, ...]]:
    """A search run's best parameters (of its searched fields) and those fields."""
    params, fields = search_gait(run_dir)
    return {f: float(params[f]) for f in fields}, fields


def preset_gait(name: str) -> dict[str, Any]:
    """A preset's library entry: its gait parameters and, as ``walker``, its walker's
    `GAIT_SETTINGS`."""
    preset = load_gait_presets("ers210")[name]
    walker = {key: getattr(preset.walker, key) for key in GAIT_SETTINGS}
    return {**preset.params.to_dict(), "walker": walker}


def library_kwargs(
    gaits: dict[str, dict[str, Any]], ranges: dict[str, Any], observe: list[str] | None = None,
    slow_down: bool = False,
) -> dict[str, Any]:  # fmt: skip
    """The env set-up of the library action (the trot's walker, `LIBRARY`'s gaits; a gait's
    ``walker`` entry in force while it is chosen) observing ``observe`` (default the
    command); ``slow_down``: the walker's ``slow_down_before_change`` on."""
    kwargs: dict[str, Any] = {
        "action_mode": "gait", "preset": FIXED_PRESET, "command_ranges": ranges,
        "gait_library": [gaits[name] for name in LIBRARY],
        "observation_entries": list(observe or ["command"]),
    }  # fmt: skip
    if slow_down:
        kwargs["walker_overrides"] = {"slow_down_before_change": True}
    return kwargs


def train_learner(
    gaits: dict[str, dict[str, Any]], ranges: dict[str, Any], budget: int, steps: int,
    eval_episodes: int, run_dir: Path, seed: int, smoke: bool, observe: list[str],
    slow_down: bool = False,
) -> Policy:  # fmt: skip
    """PairedARS over the library within ``budget`` env steps, its evaluations included (or
    continued where it stopped); the best evaluated policy."""
    every = 200 if smoke else EVAL_FREQ
    learn = learning_steps(budget, every, eval_episodes * steps)
    config = dict(ARS_CONFIG, n_delta=1, n_top=1) if smoke else ARS_CONFIG
    kwargs = library_kwargs(gaits, ranges, observe, slow_down)
    entry = {**config, "n_timesteps": learn, "env_kwargs": kwargs}
    if smoke:
        entry["env_kwargs"]["max_episode_steps"] = steps
    path = run_dir.parent / f"{run_dir.name}.ars.yml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump({f"{ENV_ID}-library": entry}, sort_keys=False))
    request = TrainRequest(
        "ars", ENV_ID, run_dir, config=path, variant="library", total_timesteps=learn,
        eval_freq=every, eval_episodes=eval_episodes, eval_episode_steps=steps,
        start_at_origin=True, seed=seed,
    )  # fmt: skip
    train(request)  # continues a run that stopped; a finished one stays as it is
    return load_run(run_dir)


def full_search(
    base: Path, preset: str, start: dict[str, Any], fields: tuple[str, ...],
    ranges: dict[str, Any], budget: int, run_dir: Path, episodes: int, processes: int,
) -> dict[str, float]:  # fmt: skip
    """CMA-ES on the whole widened program from ``preset`` with the gait ``start`` over it
    (its ``fields``), σ0 0.1, within ``budget`` env steps (or continued); its best gait."""
    env_kwargs: dict[str, Any] = {"command_ranges": ranges}
    if start:
        env_kwargs["gait_overrides"] = {f: float(start[f]) for f in fields}
    path = run_dir.parent / f"{run_dir.name}.search.yml"
    config = with_env(base, path, env_kwargs, fields=list(fields), sigma0=0.1)
    search(config, ENV_ID, preset, budget, run_dir, episodes, processes)
    return best_gait(run_dir)[0]


def absolute_policy(
    name: str, preset: str, gait: dict[str, float], fields: tuple[str, ...],
    ranges: dict[str, Any],
) -> Policy:  # fmt: skip
    """A fixed gait: the absolute gait action of ``gait`` (its ``fields``) on ``preset``."""
    kwargs = {
        "action_mode": "gait", "preset": preset, "gait_fields": fields,
        "gait_action": "absolute", "command_ranges": ranges,
    }  # fmt: skip
    base = load_gait_presets("ers210")[preset].params.replace(**gait)
    action = to_normalized(base, fields, param_bounds("ers210")).astype(np.float32)
    return Policy(name, "search", kwargs, lambda obs: action)


def switch_points(
    policy: Policy, top_mps: float, structure: dict[str, list[int]] | None = None
) -> list[dict[str, Any]]:
    """Where a learned policy changes gait along straight commands: its action probed from
    −``top_mps`` to ``top_mps`` forward, 1 mm/s apart, each change of bin as the forward
    command at which it happens and the gait it goes to (the first entry: the gait at
    −``top_mps``). ``structure``: the observation's index table (default: the command alone);
    a planned twist in it is the command's, as walked at steady speed."""
    structure = structure or {"command": [0, 1, 2]}
    size = 1 + max(i for indices in structure.values() for i in indices)
    points: list[dict[str, Any]] = []
    for vx in np.round(np.arange(-top_mps, top_mps + 1e-9, 0.001), 3).tolist():
        obs = np.zeros(size, dtype=np.float32)
        for name in ("command", "planned_velocity"):
            if name in structure:
                obs[structure[name][0]] = vx
        action = policy.act(obs)
        gait = LIBRARY[choice_bin(float(action[0]), len(LIBRARY))]
        if not points or points[-1]["gait"] != gait:
            points.append({"vx_mps": vx, "gait": gait})
    return points


def check_specialist(parser: argparse.ArgumentParser, args: argparse.Namespace) -> None:
    """The specialist's arguments, or the parser's error naming what is wrong."""
    name, steps = args.specialist_preset, args.specialist_steps
    if name is None:
        if steps is not None or args.specialist_trials:
            parser.error("--specialist-steps and --specialist-trials go with --specialist-preset")
        return
    if args.specialist_run is not None:
        parser.error("--specialist-run and --specialist-preset exclude each other")
    presets = load_gait_presets("ers210")
    if name not in presets:
        parser.error(f"--specialist-preset {name!r}: no such preset; allowed: {sorted(presets)}")
    if steps is None and name not in PRESET_SEARCH_STEPS:
        parser.error(f"--specialist-preset {name!r}: give its search's env steps with "
                     f"--specialist-steps (known: {sorted(PRESET_SEARCH_STEPS)})")  # fmt: skip
    if steps is not None and steps < 0:
        parser.error(f"--specialist-steps must be >= 0, got {steps}")
    if args.specialist_trials < 0:
        parser.error(f"--specialist-trials must be >= 0, got {args.specialist_trials}")


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--fixed-run", type=Path, default=None, help="the fixed gait's search")
    parser.add_argument("--specialist-run", type=Path, default=None, help="the fast specialist's")
    parser.add_argument(
        "--specialist-preset", default=None, help="a preset on its walker settings as the "
        f"specialist, no search (its search's steps: --specialist-steps; known: "
        f"{sorted(PRESET_SEARCH_STEPS)})",
    )  # fmt: skip
    parser.add_argument("--specialist-steps", type=int, default=None)
    parser.add_argument(
        "--specialist-trials", type=int, default=0, help="with --specialist-preset: CMA-ES "
        "trials that tune it to the fast commands first, on its walker (default 0: none)",
    )  # fmt: skip
    parser.add_argument(
        "--observe", nargs="+", default=["command"], choices=OBSERVABLE,
        help="the learner's observation entries",
    )  # fmt: skip
    parser.add_argument(
        "--slow-down-before-change", action="store_true", help="the library's walker holds a "
        "change to a gait that cannot walk the planned twist back until the trunk has slowed",
    )  # fmt: skip
    parser.add_argument("--fixed-budget", type=int, default=300_000, help="the fixed gait's steps")
    parser.add_argument("--trials", type=int, default=20, help="the specialist's search trials")
    parser.add_argument(
        "--budget", type=int, default=None, help="each learner's env steps (default: the "
        "specialist's search's)",
    )  # fmt: skip
    parser.add_argument("--train-seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument(
        "--eval-episodes", type=int, default=None, help="training programs of each "
        f"learner's evaluation, on which it keeps its best policy (default {SEARCH_EPISODES})",
    )  # fmt: skip
    parser.add_argument("--seeds", type=int, default=20, help="held-out whole programs")
    parser.add_argument("--seed-base", type=int, default=100)
    parser.add_argument(
        "--processes", type=int, default=2, help="for the searches' and evaluations' episodes"
    )
    parser.add_argument(
        "--command-ranges", type=json.loads, default=WIDENED,
        help=f"JSON: Track's command ranges over the defaults (default {json.dumps(WIDENED)})",
    )  # fmt: skip
    parser.add_argument("--smoke", action="store_true", help="seconds: tiny budgets (tests)")
    parser.add_argument("--out", type=Path, default=Path("runs/benchmarks/track_library.json"))
    args = parser.parse_args()
    if min(args.train_seeds) < 0 or len(set(args.train_seeds)) != len(args.train_seeds):
        parser.error(f"--train-seeds must be distinct and >= 0, got {args.train_seeds}")
    steps, episodes = int(gym.spec(ENV_ID).max_episode_steps or 938), SEARCH_EPISODES
    if args.smoke:
        args.fixed_budget, args.trials, args.seeds = 160, 2, 2
        args.train_seeds = args.train_seeds[:1]
        steps, episodes = 40, 1
    if args.eval_episodes is None:
        args.eval_episodes = 1 if args.smoke else SEARCH_EPISODES
    if min(args.trials, args.seeds, args.processes, args.eval_episodes) < 1 or args.seed_base < 0:
        parser.error(
            "--trials, --seeds, --processes and --eval-episodes must be >= 1, --seed-base >= 0"
        )
    evaluation = steps * args.eval_episodes
    if args.budget is not None and args.budget < 2 * evaluation:
        parser.error(f"--budget must leave room for two evaluations: >= {2 * evaluation}")
    check_specialist(parser, args)
    ranges: dict[str, Any] = args.command_ranges
    parsed = check_command_ranges(parser, ranges)
    if parsed.fast_mps * 0.6 <= parsed.vx_mps:
        parser.error("--command-ranges: fast commands (0.6-1.0 of fast_mps) must lie above vx_mps")
    folder = args.out.parent / f"{args.out.stem}_runs"
    configs = write_configs(folder / "configs", ENV_ID, args.smoke)
    fixed_run = args.fixed_run or folder / "fixed"
    if args.fixed_run is None:  # on the default Track: the widened task's own search is worse
        search(configs["search"], ENV_ID, FIXED_PRESET, args.fixed_budget, fixed_run, episodes,
               args.processes)  # fmt: skip
    fixed, fields = best_gait(fixed_run)
    if RunDir(fixed_run).config()["preset"] != FIXED_PRESET:
        parser.error(f"--fixed-run {fixed_run}: not a search from {FIXED_PRESET!r}")
    fixed_steps = int(RunDir(fixed_run).result().get("env_steps", 0)) or args.fixed_budget
    specialist: dict[str, Any]
    if args.specialist_preset is not None:
        # A preset on its own walker settings: its search's steps are what it cost.
        specialist_run: Path | None = None
        specialist = preset_gait(args.specialist_preset)
        specialist_steps = args.specialist_steps or PRESET_SEARCH_STEPS[args.specialist_preset]
        if args.smoke:  # (the search that found it is not re-run: a smoke budget to follow)
            specialist_steps = args.trials * episodes * steps
        if args.specialist_trials:  # tuned to the fast commands first, on its own walker
            specialist_run = search_specialist(
                configs["search"], "fast", specialist, fields, args.specialist_trials, steps,
                episodes, args.processes, folder, ranges, preset=args.specialist_preset,
            )  # fmt: skip
            specialist.update(best_gait(specialist_run)[0])
            specialist_steps += int(RunDir(specialist_run).result().get("env_steps", 0))
        specialist_cost = specialist_steps
        budget = args.budget or args.trials * episodes * steps
    else:
        specialist_run = args.specialist_run or search_specialist(
            configs["search"], "fast", fixed, fields, args.trials, steps, episodes,
            args.processes, folder, ranges,
        )  # fmt: skip
        specialist, specialist_fields = best_gait(specialist_run)
        if specialist_fields != fields:
            parser.error(f"--specialist-run {specialist_run}: searched {specialist_fields}, "
                         f"not the fixed gait's {fields}")  # fmt: skip
        specialist_steps = int(RunDir(specialist_run).result().get("env_steps", 0)) or (
            args.trials * episodes * steps
        )
        specialist_cost = fixed_steps + specialist_steps  # (its search starts at the fixed gait)
        budget = args.budget or specialist_steps
    gaits = {"fixed": fixed, "specialist": specialist}
    learners = {}
    for seed in args.train_seeds:
        name = f"ars_library_seed{seed}"
        learners[name] = train_learner(
            gaits, ranges, budget, steps, args.eval_episodes, folder / name, seed, args.smoke,
            args.observe, args.slow_down_before_change,
        )  # fmt: skip
    # What a learner cost in all: its gaits' searches and its own steps. The fixed gaits given
    # as much: the whole widened program's search from the fixed gait, and from the specialist
    # (on its walker settings), each with what the learner had beyond its start's search.
    learner_cost = fixed_steps + specialist_steps + budget
    full_budget = learner_cost - fixed_steps
    full = full_search(configs["search"], FIXED_PRESET, fixed, fields, ranges, full_budget,
                       folder / "fixed_full", episodes, args.processes)  # fmt: skip
    specialist_preset = args.specialist_preset or FIXED_PRESET
    on_specialist = specialist if specialist_run is not None else {}
    specialist_full = full_search(
        configs["search"], specialist_preset, on_specialist, fields, ranges,
        learner_cost - specialist_cost, folder / "specialist_full", episodes, args.processes,
    )  # fmt: skip
    kwargs = library_kwargs(gaits, ranges, args.observe, args.slow_down_before_change)
    structure = gym.make(ENV_ID, **kwargs).unwrapped.observation_structure
    bins = {name: np.array([-0.5 if name == LIBRARY[0] else 0.5], np.float32) for name in LIBRARY}
    command = structure["command"][0]  # the command's vx in the observation
    planned = structure.get("planned_velocity", [command])[0]  # the planned vx (or the command's)
    middle = 0.5 * (parsed.vx_mps + 0.6 * parsed.fast_mps)

    def by_command(obs: npt.NDArray[np.float32]) -> npt.NDArray[np.float32]:
        return bins["specialist"] if float(obs[command]) > parsed.vx_mps else bins["fixed"]

    def by_velocity(obs: npt.NDArray[np.float32]) -> npt.NDArray[np.float32]:
        fast = max(float(obs[command]), float(obs[planned])) > middle
        return bins["specialist"] if fast else bins["fixed"]

    policies: dict[str, tuple[Policy, int]] = {
        "fixed": (Policy("fixed", "search", kwargs, lambda obs: bins["fixed"]), fixed_steps),
        "specialist": (
            Policy("specialist", "search", kwargs, lambda obs: bins["specialist"]),
            specialist_cost,
        ),
        "fixed_full": (
            absolute_policy("fixed_full", FIXED_PRESET, full, fields, ranges),
            learner_cost,
        ),
        "specialist_full": (
            absolute_policy("specialist_full", specialist_preset, specialist_full, fields, ranges),
            learner_cost,
        ),
        "command_switch": (
            Policy("command_switch", "scripted", kwargs, by_command),
            fixed_steps + specialist_steps,
        ),
        **{
            name: (learner, fixed_steps + specialist_steps + learner.env_steps)
            for name, learner in learners.items()
        },
    }
    if "planned_velocity" in structure:
        policies["velocity_switch"] = (
            Policy("velocity_switch", "scripted", kwargs, by_velocity),
            fixed_steps + specialist_steps,
        )
    held_out = list(range(args.seed_base, args.seed_base + args.seeds))
    results: dict[str, Any] = {
        "env_id": ENV_ID,
        "command_ranges": ranges,
        "seeds": held_out,
        "fixed_run": str(fixed_run),
        "specialist_run": None if specialist_run is None else str(specialist_run),
        "specialist_preset": args.specialist_preset,
        "observe": args.observe,
        "slow_down_before_change": args.slow_down_before_change,
        "eval_episodes": args.eval_episodes,
        "gaits": {
            "fixed": fixed,
            "specialist": specialist,
            "fixed_full": full,
            "specialist_full": specialist_full,
        },
        "learner_budget": budget,
        "fixed_full_budget": full_budget,
        "learner_cost": learner_cost,
        "switch_points": {
            name: switch_points(p, parsed.fast_mps, structure) for name, p in learners.items()
        },
        "methods": {},
    }
    for name, (policy, cost) in policies.items():
        figures = evaluate(policy, ENV_ID, held_out, steps, args.processes)
        figures["env_steps"] = cost
        results["methods"][name] = figures
        print(f"{name:<20} {figures['return_mean']:8.1f} ± {figures['return_ci95']:.1f}, falls "
              f"{figures['fall_rate']:.2f}", flush=True)  # fmt: skip
    for name, figures in results["methods"].items():
        for other in ("fixed", "fixed_full", "specialist_full"):
            figures[f"paired_vs_{other}"] = paired_gain(
                figures["returns"], results["methods"][other]["returns"]
            )
        for other in ("fixed_full", "specialist_full"):
            d = figures[f"paired_vs_{other}"]
            print(f"{name} - {other}: {d['mean']:+.1f} ± {d['ci95']:.1f} ({d['wins']} better)")
    write_json_atomic(args.out, results)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()

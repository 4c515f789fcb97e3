"""Is Track contextual? The best fixed gait against a specialist per kind of command, and the
oracle switch between the specialists (about 20 minutes with 2 processes, 16 given
``--fixed-run``; ``--smoke`` in CI).

    python benchmarks/track_oracle.py [--fixed-run DIR] [--trials 20] [--seeds 20]
        [--kind-seeds 10] [--seed-base 100] [--processes 2] [--command-ranges JSON]
        [--also-run DIR ...] [--fast-preset NAME] [--smoke] [--out FILE]

A learned gait policy can only beat the best fixed gait of a task if some situation of the task
has a better gait than that one. This measures how much better, on `QuadGait-Track-v0`:

1. ``fixed``: the best fixed gait, CMA-ES on Track's return from the trot with the
   constant_cmaes budget of `contextual_gait` (300 000 env steps: its
   ``--fixed-preset trot`` search; ``--fixed-run`` reuses such a run directory);
2. a *specialist* for each kind of command Track draws (`TRACK_COMMAND_KINDS`): CMA-ES
   (``--trials`` trials of `SEARCH_EPISODES` whole episodes, σ0 0.1 from the fixed gait, the same
   fields) on Track's program of that kind alone (``command_ranges.kinds``);
3. on held-out seeds: each specialist against the fixed gait on its kind's own program
   (``kinds``: the return per step each makes there, paired per episode), and on the whole
   program the *oracle switch*, each kind's specialist while the program's command is of that
   kind (read from the task, not inferred: an upper bound for a policy that switches by the
   command), against the fixed gait, paired per episode (``oracle``).

If the oracle does not beat the fixed gait, no policy that picks a gait by the command can:
the task is not contextual enough for learning on top of the walker to pay. ``--command-ranges``
widens (or narrows) Track's commands for every search and episode, to measure a wider task the
same way; ``--also-run DIR`` plays another fixed gait's run (the same preset and fields, e.g.
the default Track's trot on a widened program) on the whole program against the fixed gait
(``also``); ``--fast-preset NAME`` adds the *library oracle*: a two-gait library action, the
fixed gait and NAME's gait (on the trot's walker settings) on fast commands only, against the
fixed gait alone in that env (``library_oracle``). Runs live beside the result file
(``<out>_runs/``) and continue where they stopped.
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
from contextual_gait import SEARCH_EPISODES, search, write_configs  # the benchmark beside

import quadgait_env  # noqa: F401  (registers the ids)
from agents.evaluation import aggregate
from agents.runs import RunDir
from quadgait_env.envs.commands import TRACK_COMMAND_KINDS, CommandRanges
from quadgait_env.errors import ConfigError
from quadgait_env.gait.params import GaitParams, param_bounds, to_normalized
from quadgait_env.io import write_json_atomic
from quadgait_env.presets import load_gait_presets

ENV_ID = "QuadGait-Track-v0"
#: The preset the fixed gait's search starts from (the strongest fixed gait found on Track).
FIXED_PRESET = "trot"


def search_gait(run_dir: Path) -> tuple[dict[str, float], tuple[str, ...]]:
    """A search run's best parameters and the fields it searched."""
    run = RunDir(run_dir)
    return run.best_params()["params"], tuple(run.config()["fields"])


def with_env(base: Path, path: Path, env_kwargs: dict[str, Any], **entry: Any) -> Path:
    """The search config ``base`` with ``env_kwargs`` over its Track entry's and ``entry``'s
    keys over the rest, written to ``path``."""
    data = yaml.safe_load(base.read_text())
    track = data[ENV_ID]
    track.update(entry, env_kwargs={**(track.get("env_kwargs") or {}), **env_kwargs})
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def check_command_ranges(parser: argparse.ArgumentParser, ranges: Any) -> CommandRanges:
    """``--command-ranges``' value as `CommandRanges` over the defaults (a JSON object without
    ``kinds``: the benchmark sets those), or the parser's error naming what is wrong."""
    if not isinstance(ranges, dict) or "kinds" in ranges:
        parser.error(f"--command-ranges must be a JSON object without kinds, got {ranges!r}")
    try:
        return CommandRanges.from_value(ranges)
    except ConfigError as exc:
        parser.error(f"--command-ranges: {exc}")


def search_specialist(
    base: Path, kind: str, start: dict[str, float], fields: tuple[str, ...], trials: int,
    steps: int, episodes: int, processes: int, folder: Path, ranges: dict[str, Any],
    preset: str = FIXED_PRESET,
) -> Path:  # fmt: skip
    """CMA-ES from ``start`` (its ``fields`` over ``preset``, on the preset's walker) on
    Track's program of ``kind`` alone (command ranges ``ranges`` otherwise); its run
    directory."""
    env_kwargs = {
        "command_ranges": {**ranges, "kinds": [kind]},
        "gait_overrides": {f: float(start[f]) for f in fields},
    }
    config = with_env(
        base, folder / f"{kind}.search.yml", env_kwargs, fields=list(fields), sigma0=0.1
    )
    run_dir = folder / kind
    search(config, ENV_ID, preset, trials * episodes * steps, run_dir, episodes, processes)
    return run_dir


def play(
    actions: dict[str, npt.NDArray[np.float32]], fields: tuple[str, ...], seed: int, steps: int,
    ranges: dict[str, Any], kinds: list[str] | None = None,
) -> dict[str, Any]:  # fmt: skip
    """One Track episode (command ranges ``ranges``) with the gait action of the command's kind
    (``actions``: kind -> absolute gait action; key ``"*"``: every kind) held while that kind
    lasts; on the program of ``kinds`` only, or the whole one. Its return and the reward per
    step of each kind."""
    kwargs: dict[str, Any] = {
        "action_mode": "gait", "preset": FIXED_PRESET, "gait_fields": fields,
        "gait_action": "absolute",
        "command_ranges": {**ranges, **({} if kinds is None else {"kinds": kinds})},
    }  # fmt: skip
    return _episode(gym.make(ENV_ID, max_episode_steps=steps, **kwargs), actions, seed)


def play_library(
    library: list[Any], fast: bool, seed: int, steps: int, ranges: dict[str, Any]
) -> dict[str, Any]:
    """One Track episode with a two-gait library action (`EnvConfig.gait_library`: the fixed
    gait, then another; the trot's walker settings): the second gait while the command is a
    fast one if ``fast``, else the first throughout."""
    env = gym.make(
        ENV_ID, max_episode_steps=steps, action_mode="gait", preset=FIXED_PRESET,
        gait_library=library, command_ranges=ranges,
    )  # fmt: skip
    actions = {"*": np.array([-0.5], dtype=np.float32)}  # the library's bins: first, second
    if fast:
        actions["fast"] = np.array([0.5], dtype=np.float32)
    return _episode(env, actions, seed)


def _episode(
    env: gym.Env, actions: dict[str, npt.NDArray[np.float32]], seed: int
) -> dict[str, Any]:
    """One episode of ``env`` from ``seed``, acting ``actions[kind]`` (else ``actions["*"]``)
    while the command in force is of that kind; its return, whether it fell and each kind's
    rewards. Closes ``env``."""
    _, info = env.reset(seed=seed)
    total, fell, done = 0.0, False, False
    by_kind: dict[str, list[float]] = {}
    while not done:
        kind = str(info["command_kind"])  # the command in force as the step starts
        gait = actions[kind] if kind in actions else actions["*"]
        _, reward, terminated, truncated, info = env.step(gait)
        total += float(reward)
        fell |= bool(info["fell"])
        by_kind.setdefault(kind, []).append(float(reward))
        done = terminated or truncated
    env.close()
    return {"return": total, "fell": fell, "by_kind": by_kind}


def compare(first: list[dict[str, Any]], second: list[dict[str, Any]]) -> dict[str, Any]:
    """``second`` against ``first`` on the same episodes: each one's return, the paired gain."""
    a = [e["return"] for e in first]
    b = [e["return"] for e in second]
    gain = aggregate([y - x for x, y in zip(a, b, strict=True)])
    return {
        "fixed": aggregate(a),
        "other": aggregate(b),
        "gain": gain,
        "better_in": int(sum(y > x for x, y in zip(a, b, strict=True))),
        "falls": [int(sum(e["fell"] for e in first)), int(sum(e["fell"] for e in second))],
    }


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--fixed-run", type=Path, default=None, help="a fixed gait's search run")
    parser.add_argument("--budget", type=int, default=300_000, help="the fixed gait's env steps")
    parser.add_argument("--trials", type=int, default=20, help="each specialist's search trials")
    parser.add_argument("--seeds", type=int, default=20, help="held-out whole programs")
    parser.add_argument("--kind-seeds", type=int, default=10, help="held-out programs per kind")
    parser.add_argument("--seed-base", type=int, default=100)
    parser.add_argument("--processes", type=int, default=2, help="for the searches' episodes")
    parser.add_argument(
        "--command-ranges",
        type=json.loads,
        default={},
        help="JSON: Track's command ranges over the defaults (a wider task, e.g. "
        "'{\"fast_mps\": 0.3}'), for every search and episode",
    )
    parser.add_argument(
        "--also-run",
        type=Path,
        action="append",
        default=[],
        help="another fixed gait's search run (same preset and fields), played on the whole "
        "program against the fixed gait too (e.g. the default Track's on a widened one)",
    )
    parser.add_argument(
        "--fast-preset",
        default=None,
        help="a preset whose gait (on the trot's walker settings) the library oracle walks on "
        "fast commands, the fixed gait elsewhere (e.g. record_trot on a widened Track)",
    )
    parser.add_argument("--smoke", action="store_true", help="seconds: tiny budgets (tests)")
    parser.add_argument("--out", type=Path, default=Path("runs/benchmarks/track_oracle.json"))
    args = parser.parse_args()
    steps, episodes = int(gym.spec(ENV_ID).max_episode_steps or 938), SEARCH_EPISODES
    if args.smoke:
        args.budget, args.trials, args.seeds, args.kind_seeds = 160, 2, 2, 2
        steps, episodes = 40, 1
    if min(args.trials, args.seeds, args.kind_seeds, args.processes) < 1 or args.seed_base < 0:
        parser.error("--trials, --seeds, --kind-seeds and --processes must be >= 1")
    ranges: dict[str, Any] = args.command_ranges
    check_command_ranges(parser, ranges)
    presets = sorted(load_gait_presets("ers210"))
    if args.fast_preset is not None and args.fast_preset not in presets:
        parser.error(f"--fast-preset: unknown preset {args.fast_preset!r}; allowed: {presets}")
    folder = args.out.parent / f"{args.out.stem}_runs"
    configs = write_configs(folder / "configs", ENV_ID, args.smoke)
    fixed_run = args.fixed_run or folder / "fixed"
    if args.fixed_run is None:
        config = configs["search"]
        if ranges:
            config = with_env(config, folder / "fixed.search.yml", {"command_ranges": ranges})
        search(config, ENV_ID, FIXED_PRESET, args.budget, fixed_run, episodes, args.processes)
    start, fields = search_gait(fixed_run)
    others = {str(run): search_gait(run) for run in args.also_run}
    for run, (_, other_fields) in others.items():
        if other_fields != fields or RunDir(Path(run)).config()["preset"] != FIXED_PRESET:
            parser.error(f"--also-run {run}: not a search of {fields} from {FIXED_PRESET!r}")
    bounds = param_bounds("ers210")
    base = GaitParams.from_dict(start)

    def action(params: dict[str, float]) -> npt.NDArray[np.float32]:
        gait = base.replace(**{f: float(params[f]) for f in fields})
        return to_normalized(gait, fields, bounds).astype(np.float32)

    fixed = {"*": action(start)}
    specialists: dict[str, npt.NDArray[np.float32]] = {}
    results: dict[str, Any] = {
        "fixed_run": str(fixed_run),
        "fixed_params": {f: start[f] for f in fields},
        "command_ranges": ranges,
        "trials": args.trials,
        "seeds": args.seeds,
        "kind_seeds": args.kind_seeds,
        "kinds": {},
    }
    held_out = range(args.seed_base, args.seed_base + args.seeds)
    for kind in TRACK_COMMAND_KINDS:
        run = search_specialist(
            configs["search"], kind, start, fields, args.trials, steps, episodes,
            args.processes, folder, ranges,
        )  # fmt: skip
        params, _ = search_gait(run)
        specialists[kind] = action(params)
        seeds = range(args.seed_base, args.seed_base + args.kind_seeds)
        alone = [play(fixed, fields, s, steps, ranges, [kind]) for s in seeds]
        tuned = [play({"*": specialists[kind]}, fields, s, steps, ranges, [kind]) for s in seeds]
        entry = compare(alone, tuned)
        entry["params"] = {f: params[f] for f in fields}
        results["kinds"][kind] = entry
        print(
            f"{kind:<9} fixed {entry['fixed']['mean']:7.1f}, specialist "
            f"{entry['other']['mean']:7.1f}: {entry['gain']['mean']:+.1f} ± "
            f"{entry['gain']['ci95']:.1f} per episode (better in {entry['better_in']} of "
            f"{len(seeds)})",
            flush=True,
        )
        write_json_atomic(args.out, results)
    whole_fixed = [play(fixed, fields, s, steps, ranges) for s in held_out]
    whole_oracle = [play(specialists, fields, s, steps, ranges) for s in held_out]
    oracle = results["oracle"] = compare(whole_fixed, whole_oracle)
    shares: dict[str, list[float]] = {}
    for episode_fixed, episode_oracle in zip(whole_fixed, whole_oracle, strict=True):
        for kind, rewards in episode_oracle["by_kind"].items():
            mine = episode_fixed["by_kind"].get(kind, [])
            shares.setdefault(kind, []).append(float(np.sum(rewards) - np.sum(mine)))
    oracle["gain_by_kind"] = {k: float(np.mean(v)) for k, v in shares.items()}
    results["also"] = {}
    for run, (params, _) in others.items():
        played = [play({"*": action(params)}, fields, s, steps, ranges) for s in held_out]
        entry = results["also"][run] = compare(whole_fixed, played)
        entry["params"] = {f: params[f] for f in fields}
        print(
            f"also {run}: {entry['other']['mean']:.1f} ± {entry['other']['ci95']:.1f}, paired "
            f"{entry['gain']['mean']:+.1f} ± {entry['gain']['ci95']:.1f} over the fixed gait"
        )
    print(
        f"whole program: fixed {oracle['fixed']['mean']:.1f} ± {oracle['fixed']['ci95']:.1f}, "
        f"oracle switch {oracle['other']['mean']:.1f} ± {oracle['other']['ci95']:.1f}: paired "
        f"{oracle['gain']['mean']:+.1f} ± {oracle['gain']['ci95']:.1f} (better in "
        f"{oracle['better_in']} of {args.seeds}; falls {oracle['falls']})"
    )
    if args.fast_preset is not None:
        library = [{f: float(start[f]) for f in fields}, args.fast_preset]
        alone = [play_library(library, False, s, steps, ranges) for s in held_out]
        switched = [play_library(library, True, s, steps, ranges) for s in held_out]
        entry = results["library_oracle"] = compare(alone, switched)
        entry["fast_preset"] = args.fast_preset
        entry["reward_per_step_by_kind"] = {
            name: {
                k: float(np.mean([r for e in played for r in e["by_kind"].get(k, [])]))
                for k in sorted({k for e in played for k in e["by_kind"]})
            }
            for name, played in (("fixed", alone), ("switch", switched))
        }
        print(
            f"library oracle ({args.fast_preset} on fast commands): "
            f"{entry['other']['mean']:.1f} ± {entry['other']['ci95']:.1f}, paired "
            f"{entry['gain']['mean']:+.1f} ± {entry['gain']['ci95']:.1f} over the fixed gait"
        )
    write_json_atomic(args.out, results)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()

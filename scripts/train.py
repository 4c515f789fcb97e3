"""Tune or learn the walker's parameters: SB3 agents or black-box search.

    python scripts/train.py --method cmaes --n-trials 20 --out runs/cma
    python scripts/train.py --method ppo --total-timesteps 20000 --out runs/ppo

A run directory holds the resolved config (``config.json``), the artefact (``model.zip`` with
``vecnormalize.pkl``, or ``best_params.json`` and the study), and logs (TensorBoard, monitor
files). Rerunning a search continues its study; ``--resume`` continues an RL run from its last
checkpoint. Ctrl-C leaves a resumable run. Bad arguments or configs exit with code 2.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from dataclasses import dataclass, replace
from pathlib import Path

from agents.config import METHODS, RLConfig, SearchConfig, load_method_config
from quadgait_env.errors import QuadGaitError
from quadgait_env.io import write_json_atomic


@dataclass(frozen=True)
class Args:
    config: Path | None
    env_id: str
    method: str
    variant: str | None
    total_timesteps: int | None
    n_trials: int | None
    seed: int
    out: Path
    resume: bool
    storage: str | None
    n_jobs: int


def parse(argv: list[str] | None = None) -> Args:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument(
        "--config", type=Path, help="YAML config (default configs/<algo>.yml or configs/search.yml)"
    )
    parser.add_argument("--env-id", default="QuadGait-Speed-v0")
    parser.add_argument("--method", choices=METHODS, required=True)
    parser.add_argument("--variant", help="use the config entry '<env-id>-<variant>' (e.g. joints)")
    parser.add_argument(
        "--total-timesteps", type=int, help="RL: environment steps (overrides the config)"
    )
    parser.add_argument(
        "--n-trials", type=int, help="search: total trials of the study (overrides the config)"
    )
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, help="run directory (default runs/<env-id>-<method>)")
    parser.add_argument(
        "--resume", action="store_true", help="RL: continue from the run's last checkpoint"
    )
    parser.add_argument("--storage", help="search: Optuna RDB storage URL shared by many workers")
    parser.add_argument(
        "--n-jobs", type=int, default=1, help="search: parallel trials in this process"
    )
    ns = parser.parse_args(argv)
    for name in ("total_timesteps", "n_trials"):
        value = getattr(ns, name)
        if value is not None and value < 1:
            parser.error(f"--{name.replace('_', '-')} must be >= 1, got {value}")
    if ns.n_jobs < 1:
        parser.error(f"--n-jobs must be >= 1, got {ns.n_jobs}")
    out = ns.out or Path("runs") / f"{ns.env_id}-{ns.method}"
    return Args(
        config=ns.config,
        env_id=ns.env_id,
        method=ns.method,
        variant=ns.variant,
        total_timesteps=ns.total_timesteps,
        n_trials=ns.n_trials,
        seed=ns.seed,
        out=out,
        resume=ns.resume,
        storage=ns.storage,
        n_jobs=ns.n_jobs,
    )


def write_json(path: Path, payload: object) -> None:
    """Atomically writes ``payload`` as JSON."""
    write_json_atomic(path, payload, default=str)


def check_env_id(env_id: str) -> None:
    import gymnasium as gym

    import quadgait_env

    if env_id not in quadgait_env.ENV_IDS:
        known = ", ".join(sorted(quadgait_env.ENV_IDS))
        raise QuadGaitError(f"unknown env id {env_id!r}; allowed: {known}")
    gym.spec(env_id)


def train_rl(config: RLConfig, args: Args) -> None:
    from stable_baselines3.common.logger import configure

    from agents.callbacks import CheckpointCallback, InfoLoggerCallback
    from agents.factory import atomic_save_model, load_model, make_model, make_vec_env
    from quadgait_env.gait.params import TUNABLE_FIELDS

    out = args.out
    checkpoint, normalize = out / "checkpoint.zip", out / "vecnormalize.pkl"
    if (out / "config.json").exists() and not args.resume:
        raise QuadGaitError(
            f"{out} holds a run already: pass --resume to continue it, or another --out"
        )
    if args.resume and not checkpoint.exists():
        raise QuadGaitError(f"--resume: no checkpoint in {out}")
    write_json(out / "config.json", {"method": args.method, "seed": args.seed, **config.to_dict()})
    venv = make_vec_env(
        config, args.seed, normalize if args.resume else None, monitor_dir=out / "monitor"
    )
    model = (
        load_model(config, checkpoint, venv)
        if args.resume
        else make_model(config, venv, args.seed, out / "tb")
    )
    if args.resume:
        model.set_logger(configure(str(out / "tb"), ["tensorboard"]))
    fields = tuple(config.env_kwargs.get("gait_fields", ())) or TUNABLE_FIELDS
    saver = CheckpointCallback(config.checkpoint_freq, checkpoint, normalize)
    remaining = config.n_timesteps - int(model.num_timesteps)
    previous = (
        json.loads((out / "result.json").read_text()) if (out / "result.json").exists() else {}
    )
    started = time.perf_counter()
    try:
        if remaining > 0:
            model.learn(
                remaining,
                callback=[InfoLoggerCallback(fields), saver],
                progress_bar=sys.stderr.isatty(),
                reset_num_timesteps=not args.resume,
                tb_log_name="run",
            )
    except KeyboardInterrupt:
        atomic_save_model(model, checkpoint, model.get_vec_normalize_env(), normalize)
        print(f"interrupted at {model.num_timesteps} steps; resume with --resume", file=sys.stderr)
        raise SystemExit(130) from None
    atomic_save_model(model, checkpoint, model.get_vec_normalize_env(), normalize)
    atomic_save_model(model, out / "model.zip", model.get_vec_normalize_env(), normalize)
    wall = float(previous.get("wall_time_s", 0.0)) + time.perf_counter() - started
    write_json(
        out / "result.json",
        {"env_steps": int(model.num_timesteps), "wall_time_s": wall, "model": "model.zip"},
    )
    print(f"trained {config.algo} for {model.num_timesteps} steps: {out / 'model.zip'}")


def train_search(config: SearchConfig, args: Args) -> None:
    from agents.search import run_search

    write_json(
        args.out / "config.json", {"method": args.method, "seed": args.seed, **config.to_dict()}
    )
    try:
        study = run_search(
            config, args.out, storage=args.storage, n_jobs=args.n_jobs, seed=args.seed
        )
    except KeyboardInterrupt:
        print("interrupted; rerun the same command to continue the study", file=sys.stderr)
        raise SystemExit(130) from None
    complete = [t for t in study.trials if t.value is not None]
    steps, best_so_far, curve = 0, -math.inf, []
    for trial in sorted(complete, key=lambda t: t.number):
        steps += int(trial.user_attrs.get("env_steps", 0))
        best_so_far = max(best_so_far, float(trial.value))
        curve.append((steps, best_so_far))
    wall = sum(float(t.user_attrs.get("wall_s", 0.0)) for t in complete)
    write_json(
        args.out / "result.json",
        {"env_steps": steps, "wall_time_s": wall, "trials": len(complete), "curve": curve},
    )
    best = study.best_trial
    speed = best.user_attrs.get("speed_cm_per_min", float("nan"))
    print(
        f"{config.method}: {len(study.trials)} trials, best #{best.number} score {best.value:.3f}, "
        f"{speed:.0f} cm/min: {args.out / 'best_params.json'}"
    )


def main(argv: list[str] | None = None) -> int:
    args = parse(argv)
    try:
        check_env_id(args.env_id)
        key = f"{args.env_id}-{args.variant}" if args.variant else args.env_id
        config = load_method_config(args.method, key, args.config)
        config = replace(config, env_id=args.env_id)
        if isinstance(config, RLConfig):
            if args.total_timesteps is not None:
                config = replace(config, n_timesteps=args.total_timesteps)
            train_rl(config, args)
        else:
            if args.n_trials is not None:
                config = replace(config, n_trials=args.n_trials)
            train_search(config, args)
    except QuadGaitError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())

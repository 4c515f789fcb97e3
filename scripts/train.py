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
import sys
from pathlib import Path

from agents.config import METHODS
from agents.training import TrainRequest, train
from quadgait_env.errors import QuadGaitError


def parse(argv: list[str] | None = None) -> TrainRequest:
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
    return TrainRequest(
        method=ns.method,
        env_id=ns.env_id,
        out=ns.out or Path("runs") / f"{ns.env_id}-{ns.method}",
        config=ns.config,
        variant=ns.variant,
        total_timesteps=ns.total_timesteps,
        n_trials=ns.n_trials,
        seed=ns.seed,
        resume=ns.resume,
        storage=ns.storage,
        n_jobs=ns.n_jobs,
    )


def main(argv: list[str] | None = None) -> int:
    request = parse(argv)
    try:
        train(request)
    except QuadGaitError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())

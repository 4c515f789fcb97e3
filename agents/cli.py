"""The command lines: ``quadgait-train`` and ``quadgait-evaluate`` (console scripts of the
installed package; ``scripts/train.py`` and ``scripts/evaluate.py`` call the same functions).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from agents.config import METHODS
from agents.training import TrainRequest, train
from quadgait_env.errors import ConfigError, QuadGaitError
from quadgait_env.viz.video import ensure_gl_backend

__all__ = ["evaluate_main", "parse_evaluate", "parse_train", "train_main"]

TRAIN_HELP = """Tune or learn the walker's parameters: SB3 agents or black-box search.

    quadgait-train --method cmaes --n-trials 20 --out runs/cma   (or scripts/train.py)
    quadgait-train --method ppo --total-timesteps 20000 --out runs/ppo

A run directory holds the resolved config (``config.json``), the artefact (``model.zip`` with
``vecnormalize.pkl``, or ``best_params.json`` and the study), and logs (TensorBoard, monitor
files). Rerunning a search continues its study; ``--resume`` continues an RL run from its last
checkpoint; with ``--eval-freq`` it keeps the best of periodic evaluations on training seeds
(``evaluations.json``), the model an evaluation then loads. Ctrl-C leaves a resumable run. Bad
arguments or configs exit with code 2.
"""

EVALUATE_HELP = """Evaluate training runs and the baselines on the same tasks, seeds and commands.

    quadgait-evaluate --runs runs/cma runs/ppo --out runs/report   (or scripts/evaluate.py)

Baselines: the hand-tuned walker (``--presets``, by default every preset of the robot:
the crawl the searches start from and the faster or steadier hand-tuned trots) and any run given
in ``--runs`` (an end-to-end PPO on raw joint targets is trained with
``scripts/train.py --method ppo --variant joints``). Writes ``report.json`` (fixed metric names),
``report.md`` (mean ± 95 % interval over seeds), plots and an mp4 per policy. Bad arguments exit
with code 2.
"""


def parse_train(argv: list[str] | None = None) -> TrainRequest:
    parser = argparse.ArgumentParser(
        description=TRAIN_HELP, formatter_class=argparse.RawDescriptionHelpFormatter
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
    parser.add_argument(
        "--population",
        type=int,
        help="search: CMA-ES population size (at least the number of workers on one study)",
    )
    parser.add_argument(
        "--robot", help="robot name (ers210, go1; default: the config's, else ers210)"
    )
    parser.add_argument(
        "--time-limit-min",
        type=float,
        help="RL: stop after this many minutes of training, reruns included (default: none)",
    )
    parser.add_argument(
        "--processes",
        type=int,
        default=1,
        help="RL: processes stepping the config's n_envs environments, this one included; "
        "search: processes playing each trial's episodes side by side "
        "(default 1; the same results, faster on several cores)",
    )
    parser.add_argument(
        "--eval-freq",
        type=int,
        default=0,
        help="RL: evaluate the deterministic policy every this many env steps (and before "
        "learning and at the end) on training seeds and keep the best as the run's model; "
        "the evaluations' steps count in the run's env steps (default 0: the final model)",
    )
    parser.add_argument(
        "--eval-episodes",
        type=int,
        default=4,
        help="RL: episodes of each evaluation (default 4, the seeds a search's trials play)",
    )
    parser.add_argument(
        "--eval-episode-steps",
        type=int,
        help="RL: the evaluation episodes' length (default: the training episodes')",
    )
    parser.add_argument(
        "--start-at-origin",
        action="store_true",
        help="RL: the fresh policy acts 0 whatever it observes (its action layer zeroed): on "
        "residual gait actions, the gait it starts from",
    )
    ns = parser.parse_args(argv)
    if ns.processes < 1:
        parser.error(f"--processes must be >= 1, got {ns.processes}")
    if ns.time_limit_min is not None and not ns.time_limit_min > 0:
        parser.error(f"--time-limit-min must be > 0, got {ns.time_limit_min}")
    for name in ("total_timesteps", "n_trials"):
        value = getattr(ns, name)
        if value is not None and value < 1:
            parser.error(f"--{name.replace('_', '-')} must be >= 1, got {value}")
    if ns.n_jobs < 1:
        parser.error(f"--n-jobs must be >= 1, got {ns.n_jobs}")
    suffix = f"-{ns.robot}" if ns.robot not in (None, "ers210") else ""
    try:
        return TrainRequest(
            method=ns.method,
            env_id=ns.env_id,
            out=ns.out or Path("runs") / f"{ns.env_id}-{ns.method}{suffix}",
            config=ns.config,
            variant=ns.variant,
            total_timesteps=ns.total_timesteps,
            n_trials=ns.n_trials,
            seed=ns.seed,
            resume=ns.resume,
            storage=ns.storage,
            n_jobs=ns.n_jobs,
            population=ns.population,
            robot=ns.robot,
            time_limit_s=None if ns.time_limit_min is None else 60.0 * ns.time_limit_min,
            processes=ns.processes,
            eval_freq=ns.eval_freq,
            eval_episodes=ns.eval_episodes,
            eval_episode_steps=ns.eval_episode_steps,
            start_at_origin=ns.start_at_origin,
        )
    except ConfigError as exc:  # (TrainRequest checks the evaluation settings)
        parser.error(str(exc))


def train_main(argv: list[str] | None = None) -> int:
    """``quadgait-train``: exit code 0, or 2 for bad arguments or configs."""
    request = parse_train(argv)
    try:
        train(request)
    except QuadGaitError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # a full disk, a lost mount: the files written so far are intact
        print(f"error: {exc}", file=sys.stderr)
        return 1
    return 0


def parse_evaluate(
    argv: list[str] | None = None,
) -> tuple[list[Path], list[str] | None, argparse.Namespace]:
    parser = argparse.ArgumentParser(
        description=EVALUATE_HELP, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument(
        "--runs", type=Path, nargs="*", default=[], help="run directories of scripts/train.py"
    )
    parser.add_argument(
        "--presets",
        nargs="*",
        help="hand-tuned presets to compare against (default: every preset of the robot)",
    )
    parser.add_argument("--env-id", help="task (default: the first run's, else QuadGait-Speed-v0)")
    parser.add_argument("--seeds", type=int, default=5, help="evaluation episodes, seeds 0 .. N-1")
    parser.add_argument(
        "--episode-steps", type=int, help="agent steps per episode (default: the id's limit)"
    )
    parser.add_argument("--out", type=Path, default=Path("runs/report"))
    parser.add_argument("--no-video", action="store_true")
    parser.add_argument(
        "--robot", help="robot of the presets (default: the first run's, else ers210)"
    )
    parser.add_argument(
        "--processes",
        type=int,
        default=1,
        help="processes that evaluate the policies side by side (default 1; the same report)",
    )
    ns = parser.parse_args(argv)
    if ns.processes < 1:
        parser.error(f"--processes must be >= 1, got {ns.processes}")
    if ns.seeds < 1:
        parser.error(f"--seeds must be >= 1, got {ns.seeds}")
    if ns.episode_steps is not None and ns.episode_steps < 4:
        parser.error(f"--episode-steps must be >= 4, got {ns.episode_steps}")
    if not ns.runs and ns.presets == []:
        parser.error("nothing to evaluate: give --runs and/or --presets")
    return list(ns.runs), ns.presets, ns


def evaluate_main(argv: list[str] | None = None) -> int:
    """``quadgait-evaluate``: exit code 0, or 2 for bad arguments or runs."""
    runs, presets, ns = parse_evaluate(argv)
    if not ns.no_video:
        ensure_gl_backend()
    from dataclasses import replace

    from agents.compare import EvaluationRequest, evaluate, resolve_robot
    from quadgait_env.presets import preset_names

    request = EvaluationRequest(
        runs=tuple(runs),
        presets=(),
        out=ns.out,
        env_id=ns.env_id,
        seeds=ns.seeds,
        episode_steps=ns.episode_steps,
        video=not ns.no_video,
        robot=ns.robot,
        processes=ns.processes,
    )
    try:
        robot = resolve_robot(request)
        chosen = preset_names(robot) if presets is None else presets
        md_path = evaluate(replace(request, presets=tuple(chosen), robot=robot))
    except QuadGaitError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    print(f"report: {md_path} ({md_path.with_suffix('.json')})")
    return 0

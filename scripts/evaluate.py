"""Evaluate training runs and the baselines on the same task, seeds and command programs.

    python scripts/evaluate.py --runs runs/cma runs/ppo --out runs/report

Baselines: the hand-tuned walker (``--presets``, by default every preset of the robot:
the crawl the searches start from and the faster or steadier hand-tuned trots) and any run given
in ``--runs`` (an end-to-end PPO on raw joint targets is trained with
``scripts/train.py --method ppo --variant joints``). Writes ``report.json`` (fixed metric names),
``report.md`` (mean ± 95 % interval over seeds), plots and an mp4 per policy. Bad arguments exit
with code 2.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from quadgait_env.errors import QuadGaitError
from quadgait_env.viz.video import ensure_gl_backend


def parse(argv: list[str] | None = None) -> tuple[list[Path], list[str] | None, argparse.Namespace]:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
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
    ns = parser.parse_args(argv)
    if ns.seeds < 1:
        parser.error(f"--seeds must be >= 1, got {ns.seeds}")
    if ns.episode_steps is not None and ns.episode_steps < 4:
        parser.error(f"--episode-steps must be >= 4, got {ns.episode_steps}")
    if not ns.runs and ns.presets == []:
        parser.error("nothing to evaluate: give --runs and/or --presets")
    return list(ns.runs), ns.presets, ns


def main(argv: list[str] | None = None) -> int:
    runs, presets, ns = parse(argv)
    if not ns.no_video:
        ensure_gl_backend()
    from agents.compare import EvaluationRequest, evaluate
    from quadgait_env.presets import preset_names

    request = EvaluationRequest(
        runs=tuple(runs),
        presets=tuple(preset_names() if presets is None else presets),
        out=ns.out,
        env_id=ns.env_id,
        seeds=ns.seeds,
        episode_steps=ns.episode_steps,
        video=not ns.no_video,
    )
    try:
        md_path = evaluate(request)
    except QuadGaitError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"report: {md_path} ({md_path.with_suffix('.json')})")
    return 0


if __name__ == "__main__":
    sys.exit(main())

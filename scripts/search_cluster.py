"""A black-box search of the walker's parameters on several worker processes sharing one
PostgreSQL study (`agents.cluster`): a throwaway server on loopback unless ``--storage`` names
a real one, stopped and removed at the end.

    python scripts/search_cluster.py --workers 2 --method cmaes --n-trials 40 --out runs/cluster
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from agents.cluster import run_cluster
from agents.config import SEARCH_METHODS
from agents.training import TrainRequest
from quadgait_env.errors import QuadGaitError


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--workers", type=int, default=2, help="worker processes")
    parser.add_argument("--method", choices=SEARCH_METHODS, default="cmaes")
    parser.add_argument("--env-id", default="QuadGait-Speed-v0")
    parser.add_argument("--config", type=Path, help="search config (default configs/search.yml)")
    parser.add_argument("--n-trials", type=int, help="total trials of the study")
    parser.add_argument("--population", type=int, help="CMA-ES population (>= workers)")
    parser.add_argument("--seed", type=int, default=0, help="worker k uses seed + k")
    parser.add_argument("--out", type=Path, default=Path("runs/cluster"))
    parser.add_argument("--storage", help="a running server's URL instead of a throwaway one")
    ns = parser.parse_args(argv)
    if ns.workers < 1:
        parser.error(f"--workers must be >= 1, got {ns.workers}")
    request = TrainRequest(
        method=ns.method,
        env_id=ns.env_id,
        out=ns.out,
        config=ns.config,
        n_trials=ns.n_trials,
        seed=ns.seed,
        population=ns.population,
    )
    try:
        outs = run_cluster(request, ns.workers, ns.storage)
    except QuadGaitError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    for out in outs:
        best = json.loads((out / "best_params.json").read_text())
        print(
            f"{out}: best trial #{best['trial']} of {best['n_trials']}, score {best['score']:.3f}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""A search shared by many worker processes on one PostgreSQL study.

`run_cluster` resolves the search's config, starts a throwaway PostgreSQL server on loopback
(`agents.postgres`) unless a storage URL is given, prepares the study once (the scoring record
and the hand-tuned preset as its first point), then runs ``workers`` ``quadgait-train``
processes on it, each with its own run directory and seed, and waits for them. Every worker
writes the same best parameters (each waits for the others' last trials).

Workers on many machines: start the study's server yourself and give every machine's
``quadgait-train`` the same ``--storage postgresql+psycopg://user@host/db``. On a shared
filesystem without a server, Optuna's journal storage works the same way
(``optuna.storages.JournalStorage``).
"""

from __future__ import annotations

import math
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

from agents.config import SearchConfig
from agents.postgres import ThrowawayPostgres
from agents.search import opened_storage, prepare_study
from agents.training import TrainRequest, resolve_config
from quadgait_env.errors import ConfigError, QuadGaitError

__all__ = ["cma_population", "run_cluster"]

_WORKER = "import sys; from agents.cli import train_main; sys.exit(train_main(sys.argv[1:]))"


def cma_population(n_fields: int, workers: int, configured: int | None = None) -> int:
    """The CMA-ES population: the configured one, else CMA-ES's own ``4 + ⌊3 ln n⌋``, and at
    least the number of workers (so that a generation keeps every worker busy)."""
    own = configured if configured is not None else 4 + math.floor(3 * math.log(n_fields))
    return max(own, workers)


def _search_config(request: TrainRequest) -> SearchConfig:
    config = resolve_config(request)
    if not isinstance(config, SearchConfig):
        raise ConfigError(f"a cluster runs a search (cmaes, tpe, random), not {request.method!r}")
    return config


def run_cluster(request: TrainRequest, workers: int, storage: str | None = None) -> list[Path]:
    """Runs the search of ``request`` on ``workers`` processes; returns their run directories.

    Raises:
        QuadGaitError: a bad config, no server binaries, or a worker that failed.
    """
    if workers < 1:
        raise ConfigError(f"workers must be >= 1, got {workers}")
    config = _search_config(request)
    population = config.population  # the request's, else the config's
    if config.method == "cmaes":
        population = cma_population(len(config.fields), workers, population)
    if storage is not None:
        return _run_workers(request, config, workers, storage, population)
    with ThrowawayPostgres() as server:
        return _run_workers(request, config, workers, server.url, population)


def _run_workers(
    request: TrainRequest,
    config: SearchConfig,
    workers: int,
    url: str,
    population: int | None,
) -> list[Path]:
    with opened_storage(url) as store:
        prepare_study(replace(config, population=population), store)
    outs = [request.out / f"worker_{k}" for k in range(workers)]
    processes = []
    for k, out in enumerate(outs):
        args = ["--method", request.method, "--env-id", request.env_id, "--out", str(out)]
        args += ["--storage", url, "--seed", str(request.seed + k), "--n-jobs", "1"]
        args += ["--n-trials", str(config.n_trials)]
        if request.config is not None:
            args += ["--config", str(request.config)]
        if population is not None:
            args += ["--population", str(population)]
        processes.append(subprocess.Popen([sys.executable, "-c", _WORKER, *args]))
    codes = [p.wait() for p in processes]
    failed = [k for k, code in enumerate(codes) if code != 0]
    if failed:
        raise QuadGaitError(f"search worker(s) {failed} failed with exit codes {codes}")
    return outs

"""A search on two worker processes sharing one study on a throwaway PostgreSQL server."""

from __future__ import annotations

import gc
import json
import warnings
from pathlib import Path

import optuna

from agents.cluster import cma_population, run_cluster
from agents.config import load_method_config
from agents.postgres import ThrowawayPostgres, find_server_binaries
from agents.search import opened_storage, study_name
from agents.training import TrainRequest

CONFIG = """QuadGait-Speed-v0:
  n_trials: 8
  episodes: 1
  episode_steps: 20
  preset: trot
  objective: speed
  sigma0: 0.1
"""


def test_the_server_binaries_are_installed() -> None:
    # The machine image ships PostgreSQL: a missing server is a failure here, not a skip.
    assert (find_server_binaries() / "initdb").exists()


def test_two_workers_share_one_study_without_repeating_a_point(tmp_path: Path) -> None:
    config_path = tmp_path / "search.yml"
    config_path.write_text(CONFIG)
    request = TrainRequest(
        method="cmaes", env_id="QuadGait-Speed-v0", out=tmp_path / "cluster", config=config_path
    )
    with ThrowawayPostgres() as server:
        outs = run_cluster(request, workers=2, storage=server.url)
        config = load_method_config("cmaes", "QuadGait-Speed-v0", config_path)
        # Closed before the server stops: no connection is left for a later test to collect.
        with opened_storage(server.url) as storage:
            study = optuna.load_study(study_name=study_name(config), storage=storage)
            trials = study.get_trials(states=(optuna.trial.TrialState.COMPLETE,))
    # Nothing of the server is left open in this process: a connection collected later would
    # warn inside whichever test happens to run then.
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        gc.collect()
    assert not [w for w in caught if "still open" in str(w.message)]
    assert len(trials) == 8
    points = {tuple(sorted(t.params.items())) for t in trials}
    assert len(points) == len(trials), "a parameter set was evaluated twice"
    bests = [json.loads((out / "best_params.json").read_text()) for out in outs]
    assert bests[0]["trial"] == bests[1]["trial"] and bests[0]["params"] == bests[1]["params"]
    assert bests[0]["n_trials"] == 8
    # Both workers ran trials, on a population that keeps both busy.
    population = cma_population(len(config.fields), 2)
    for out in outs:
        assert json.loads((out / "config.json").read_text())["population"] == population


def test_the_population_is_at_least_the_number_of_workers() -> None:
    assert cma_population(6, 2) == 9  # CMA-ES's own 4 + floor(3 ln 6)
    assert cma_population(6, 16) == 16
    assert cma_population(6, 2, configured=12) == 12

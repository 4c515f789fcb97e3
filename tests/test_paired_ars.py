"""ARS with common random numbers: both candidates of a direction play the same episode."""

from __future__ import annotations

from typing import Any

import pytest

import quadgait_env.envs.env as env_module
from agents.config import TRAINING_SEED_BASE, RLConfig, algorithm_class
from agents.factory import make_model, make_vec_env
from agents.paired_ars import PAIRED_SEED_BASE, PairedARS
from quadgait_env.errors import ConfigError

HYPER = {"n_delta": 2, "n_top": 1, "delta_std": 0.05, "learning_rate": 0.02}


def _config(n_envs: int = 1) -> RLConfig:
    kwargs = {"action_mode": "gait", "max_episode_steps": 20}
    return RLConfig("ars", "QuadGait-Speed-v0", 400, n_envs, env_kwargs=kwargs, hyperparams=HYPER)


def test_each_directions_two_candidates_play_one_episode_seed(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    seeds: list[Any] = []
    real = env_module.QuadGaitEnv.reset

    def spy(self: Any, *, seed: Any = None, options: Any = None) -> Any:
        seeds.append(seed)
        return real(self, seed=seed, options=options)

    monkeypatch.setattr(env_module.QuadGaitEnv, "reset", spy)
    assert algorithm_class("ars") is PairedARS
    venv = make_vec_env(_config(), 0)
    model = make_model(_config(), venv, 0, None)
    seeds.clear()
    model.learn(160)  # two updates of 2 directions x 2 candidates x 20 steps
    # The training env's first reset, then per candidate its episode's seed and the automatic
    # reset at its end (unseeded, never played).
    assert seeds[0] == TRAINING_SEED_BASE
    played = seeds[1::2]
    assert seeds[2::2] == [None] * len(played)
    first, second = PAIRED_SEED_BASE, PAIRED_SEED_BASE + 2
    assert played == [first, first + 1, first, first + 1, second, second + 1, second, second + 1]
    venv.close()


def test_the_paired_seeds_are_training_seeds_apart_from_the_envs_own() -> None:
    assert PAIRED_SEED_BASE == TRAINING_SEED_BASE + 10_000_000


def test_paired_ars_refuses_several_envs() -> None:
    venv = make_vec_env(_config(n_envs=2), 0)
    model = make_model(_config(n_envs=2), venv, 0, None)
    with pytest.raises(ConfigError, match="n_envs 1"):
        model.learn(80)
    venv.close()


def test_a_model_without_a_log_folder_writes_nothing_to_the_temp_directory(
    tmp_path: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    import tempfile

    monkeypatch.delenv("SB3_LOGDIR", raising=False)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    model = make_model(_config(), make_vec_env(_config(), 0), 0, None)
    model.learn(80)
    assert model.num_timesteps >= 80
    assert list(tmp_path.iterdir()) == []

"""`WorkerVecEnv`: the same steps as `DummyVecEnv`, environments split over processes."""

from __future__ import annotations

import functools
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import DummyVecEnv

from agents.vec_env import WorkerVecEnv
from quadgait_env.errors import ConfigError

#: Short episodes, so that a few steps cross an episode's end (the auto-reset).
ENV = functools.partial(gym.make, "quadgait_env:QuadGait-Speed-v0", max_episode_steps=7)


def _rollout(venv: object, steps: int) -> list[tuple[np.ndarray, np.ndarray, np.ndarray, list]]:
    venv.seed(11)  # type: ignore[attr-defined]
    rng = np.random.default_rng(0)
    out = [(venv.reset(), np.zeros(0), np.zeros(0), [])]  # type: ignore[attr-defined]
    shape = (venv.num_envs, *venv.action_space.shape)  # type: ignore[attr-defined]
    for _ in range(steps):
        obs, rewards, dones, infos = venv.step(rng.uniform(-1, 1, shape).astype(np.float32))  # type: ignore[attr-defined]
        out.append((obs, rewards, dones, infos))
    venv.close()  # type: ignore[attr-defined]
    return out


@pytest.mark.parametrize("spin_s", [None, 0.0])
def test_steps_match_dummy_vec_env_across_episode_ends(spin_s: float | None) -> None:
    dummy = _rollout(DummyVecEnv([ENV] * 3), 16)
    split = _rollout(WorkerVecEnv([ENV] * 3, n_processes=2, start_method="fork", spin_s=spin_s), 16)
    assert sum(bool(d.any()) for _, _, d, _ in split[1:]) >= 2  # episodes ended and restarted
    for (o1, r1, d1, i1), (o2, r2, d2, i2) in zip(dummy, split, strict=True):
        np.testing.assert_array_equal(o1, o2)
        np.testing.assert_array_equal(r1, r2)
        assert r1.dtype == r2.dtype and d1.dtype == d2.dtype
        np.testing.assert_array_equal(d1, d2)
        for a, b in zip(i1, i2, strict=True):
            assert a.keys() == b.keys()
            if "terminal_observation" in a:
                np.testing.assert_array_equal(a["terminal_observation"], b["terminal_observation"])
            assert a["TimeLimit.truncated"] == b["TimeLimit.truncated"]
            assert a["t"] == b["t"]


def test_attributes_and_methods_reach_each_environment_in_order() -> None:
    factories = [functools.partial(lambda f: Monitor(f()), ENV)] * 5
    venv = WorkerVecEnv(factories, n_processes=3, start_method="fork")
    try:
        assert [list(s) for s in venv.shares] == [[0, 1], [2], [3, 4]]
        venv.set_attr("tag", 7, indices=[1, 4])
        venv.set_attr("tag", 3, indices=[0, 2, 3])
        assert venv.get_attr("tag") == [3, 7, 3, 3, 7]
        assert venv.get_attr("tag", indices=[4, 0]) == [7, 3]
        assert venv.env_is_wrapped(Monitor) == [True] * 5
        assert venv.env_method("get_wrapper_attr", "tag", indices=[3, 1]) == [3, 7]
        assert venv.has_attr("tag") and not venv.has_attr("no_such_attribute")
        with pytest.raises(AttributeError):
            venv.get_attr("no_such_attribute")
        # Every worker answered before the error was raised: the pipes are still in step.
        obs = venv.reset()
        assert obs.shape == (5, *venv.observation_space.shape)
        venv.step(np.zeros((5, *venv.action_space.shape), np.float32))
    finally:
        venv.close()
    venv.close()  # a second close does nothing


def test_bad_process_counts_are_refused() -> None:
    with pytest.raises(ConfigError, match="n_processes"):
        WorkerVecEnv([ENV] * 2, n_processes=3)
    with pytest.raises(ConfigError, match="n_processes"):
        WorkerVecEnv([ENV], n_processes=0)
    with pytest.raises(ConfigError, match="at least one"):
        WorkerVecEnv([])
    for spin in (-0.1, 2.0, True, "1"):
        with pytest.raises(ConfigError, match="spin_s"):
            WorkerVecEnv([ENV] * 2, spin_s=spin)  # type: ignore[arg-type]


def test_ppo_trains_the_same_as_on_dummy_vec_env() -> None:
    """With the default start method (forkserver: the factories are pickled to the workers)."""
    from stable_baselines3 import PPO

    weights = []
    for venv in (DummyVecEnv([ENV] * 2), WorkerVecEnv([ENV] * 2, n_processes=2)):
        try:
            model = PPO("MlpPolicy", venv, n_steps=16, batch_size=16, n_epochs=1, seed=0)
            model.learn(32)
            assert model.num_timesteps == 32
            weights.append([p.detach().numpy().copy() for p in model.policy.parameters()])
        finally:
            venv.close()
    for a, b in zip(*weights, strict=True):
        np.testing.assert_array_equal(a, b)


PPO_CONFIG = """QuadGait-Speed-v0:
  n_timesteps: 256
  n_envs: 2
  policy: MlpPolicy
  normalize: true
  checkpoint_freq: 10000
  env_kwargs: {action_mode: gait}
  n_steps: 64
  batch_size: 64
  n_epochs: 1
  policy_kwargs: "dict(net_arch=[16], activation_fn=nn.Tanh)"
"""


def test_train_py_with_processes_trains_the_same_model(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from stable_baselines3 import PPO

    from agents.cli import parse_train
    from agents.training import TrainRequest, train

    made = []
    init = WorkerVecEnv.__init__

    def counted(self: WorkerVecEnv, *args: object, **kwargs: object) -> None:
        init(self, *args, **kwargs)  # type: ignore[arg-type]
        made.append(len(self.shares))

    monkeypatch.setattr(WorkerVecEnv, "__init__", counted)
    config = tmp_path / "ppo.yml"
    config.write_text(PPO_CONFIG)
    weights = []
    for processes in (1, 2):
        run = tmp_path / f"run{processes}"
        train(TrainRequest("ppo", "QuadGait-Speed-v0", run, config=config, processes=processes))
        model = PPO.load(run / "model.zip", device="cpu")
        assert model.num_timesteps == 256
        weights.append([p.detach().numpy().copy() for p in model.policy.parameters()])
    assert made == [2]  # the second run's environments, in two processes
    for a, b in zip(*weights, strict=True):
        np.testing.assert_array_equal(a, b)
    assert parse_train(["--method", "ppo", "--processes", "2"]).processes == 2
    with pytest.raises(SystemExit):
        parse_train(["--method", "ppo", "--processes", "0"])


def test_an_environments_error_is_raised_in_the_caller_and_the_pipes_stay_in_step() -> None:
    from quadgait_env.errors import QuadGaitError

    venv = WorkerVecEnv([ENV] * 3, n_processes=2, start_method="fork")
    try:
        venv.reset()
        shape = (3, *venv.action_space.shape)
        for bad in (0, 2):  # in the main process's share, then in the worker's
            actions = np.zeros(shape, np.float32)
            actions[bad, 0] = np.nan
            with pytest.raises(QuadGaitError, match="finite"):
                venv.step(actions)
        venv.reset()
        obs, rewards, dones, infos = venv.step(np.zeros(shape, np.float32))
        assert obs.shape == (3, *venv.observation_space.shape) and len(infos) == 3
        assert np.isfinite(rewards).all() and not dones.any()
    finally:
        venv.close()

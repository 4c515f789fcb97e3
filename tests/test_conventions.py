"""Gymnasium's and Minari's conventions: every env pickles, deep-copies, round-trips its spec
through JSON, and fails cleanly where it cannot render a window."""

from __future__ import annotations

import copy
import pickle

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.envs.registration import EnvSpec

import quadgait_env
from quadgait_env.errors import QuadGaitError

IDS = sorted(quadgait_env.ENV_IDS)


def _rollout(env: gym.Env, seed: int, steps: int = 5) -> np.ndarray:
    rng = np.random.default_rng(seed)
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for _ in range(steps):
        obs, *_ = env.step(rng.uniform(-1, 1, env.action_space.shape).astype(np.float32))
        out.append(obs)
    return np.array(out)


@pytest.mark.parametrize("env_id", IDS)
def test_every_env_pickles_and_deep_copies_to_the_same_episodes(env_id: str) -> None:
    env = gym.make(env_id)
    expected = _rollout(env, 3)
    env.reset(seed=1)
    env.step(env.action_space.sample())  # mid-episode state travels too
    for clone in (pickle.loads(pickle.dumps(env)), copy.deepcopy(env)):
        np.testing.assert_array_equal(_rollout(clone, 3), expected)
        clone.close()
    env.close()


@pytest.mark.parametrize("env_id", IDS)
def test_the_spec_round_trips_through_json(env_id: str) -> None:
    env = gym.make(env_id, reward_weights={"energy": 0.1}, agent_step_ticks=2)
    assert env.spec is not None
    spec = EnvSpec.from_json(env.spec.to_json())
    assert spec == env.spec
    again = spec.make()
    np.testing.assert_array_equal(_rollout(again, 2, 2), _rollout(env, 2, 2))
    env.close()
    again.close()


def test_human_rendering_without_a_display_is_a_clear_error(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with pytest.raises(QuadGaitError, match="MUJOCO_GL=egl"):
        gym.make("QuadGait-Speed-v0", render_mode="human")
    # Gymnasium's checker makes the env in every declared render mode: it raises, not aborts.
    from gymnasium.utils.env_checker import check_env

    with pytest.raises(QuadGaitError, match="render_mode"):
        check_env(gym.make("QuadGait-Speed-v0").unwrapped)


def test_human_rendering_with_a_headless_backend_names_the_fix(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setenv("DISPLAY", ":99")
    monkeypatch.setenv("MUJOCO_GL", "egl")
    with pytest.raises(QuadGaitError, match="unset MUJOCO_GL"):
        gym.make("QuadGait-Speed-v0", render_mode="human")

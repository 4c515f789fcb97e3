"""Best-policy selection of RL runs (``--eval-freq``): periodic evaluations on training seeds,
the best one as the run's model, its steps charged, a kill at any moment survived."""

from __future__ import annotations

import itertools
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from agents.cli import parse_train
from agents.config import TRAINING_SEED_BASE
from agents.evaluation import load_run, run_episode
from agents.runs import RunDir
from agents.training import TrainRequest, train
from quadgait_env.envs.commands import TRACK_COMMAND_KINDS
from quadgait_env.errors import ConfigError, QuadGaitError

ROOT = Path(__file__).resolve().parents[1]
ENV = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}

PPO = """QuadGait-Speed-v0:
  n_timesteps: {steps}
  n_envs: 1
  policy: MlpPolicy
  normalize: true
  checkpoint_freq: 256
  env_kwargs: {{action_mode: gait, max_episode_steps: 50}}
  n_steps: 128
  batch_size: 64
  n_epochs: 2
  learning_rate: 3.0e-3
  policy_kwargs: "dict(net_arch=[16], activation_fn=nn.Tanh)"
"""


def _config(tmp_path: Path, steps: int) -> Path:
    path = tmp_path / "ppo.yml"
    path.write_text(PPO.format(steps=steps))
    return path


def _trained(tmp_path: Path, steps: int, **selection: Any) -> Path:
    """A PPO run of ``steps`` on short Speed episodes with the ``selection`` settings."""
    run = tmp_path / "run"
    config = _config(tmp_path, steps)
    train(TrainRequest("ppo", "QuadGait-Speed-v0", run, config=config, **selection))
    return run


def _return(policy: Any, seed: int) -> float:
    return float(run_episode(policy, "QuadGait-Speed-v0", seed, 50)[0]["episode_return"])


def test_the_best_evaluation_is_the_runs_model_and_its_steps_are_charged(tmp_path: Path) -> None:
    run = _trained(tmp_path, 1024, eval_freq=256, eval_episodes=2)
    state = RunDir(run).evaluations()
    records = state["evaluations"]
    # Before learning, every 256 steps, at the end.
    assert [r["steps"] for r in records] == [0, 256, 512, 768, 1024]
    assert state["seeds"] == [TRAINING_SEED_BASE, TRAINING_SEED_BASE + 1]
    best = max(records, key=lambda r: r["return_mean"])
    assert state["best"]["steps"] == best["steps"]
    assert state["best"]["return_mean"] == best["return_mean"]
    # One complete pair of best files, named by the record; the older ones removed.
    assert sorted(p.name for p in run.glob("best-*")) == sorted(
        [state["best"]["model"], state["best"]["normalize"]]
    )
    result = RunDir(run).result()
    assert result["model"] == state["best"]["model"]
    played = sum(r["env_steps"] for r in records)
    assert played == state["env_steps"] == result["eval_env_steps"] == 5 * 2 * 50
    assert result["env_steps"] == result["train_env_steps"] + played
    assert result["train_env_steps"] == 1024
    # The run's policy is the selected one: evaluated on the same seeds it scores the record.
    policy = load_run(run)
    assert policy.env_steps == result["env_steps"]
    returns = [_return(policy, seed) for seed in state["seeds"]]
    assert float(np.mean(returns)) == pytest.approx(best["return_mean"], rel=1e-12)


def test_a_killed_run_goes_on_from_its_evaluations(tmp_path: Path) -> None:
    run = tmp_path / "run"
    command = [
        sys.executable, str(ROOT / "scripts" / "train.py"), "--method", "ppo",
        "--config", str(_config(tmp_path, 2048)), "--out", str(run),
        "--eval-freq", "256", "--eval-episodes", "1",
    ]  # fmt: skip
    process = subprocess.Popen(command, env=ENV, stdout=subprocess.DEVNULL)
    deadline = time.monotonic() + 120.0

    def evaluated() -> int:  # every write is atomic: the file is complete or absent
        return len(RunDir(run).evaluations().get("evaluations", []))

    while evaluated() < 3 or not (run / "checkpoint.zip").exists():
        assert process.poll() is None, "the run ended before it could be killed"
        assert time.monotonic() < deadline, "the run never got far enough to be killed"
        time.sleep(0.05)
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    before = RunDir(run).evaluations()["evaluations"]
    again = subprocess.run(command, env=ENV, capture_output=True, text=True, timeout=300)
    assert again.returncode == 0, again.stderr[-2000:]
    assert "continuing" in again.stdout
    state = RunDir(run).evaluations()
    records = state["evaluations"]
    # The killed part's evaluations are kept and not played again; the steps go on from them.
    assert records[: len(before)] == before
    steps = [r["steps"] for r in records]
    assert steps[0] == 0 and steps.count(0) == 1 and steps[-1] == 2048
    gaps = np.diff(steps[len(before) - 1 :])
    assert (gaps >= 256).all()
    result = RunDir(run).result()
    assert result["eval_env_steps"] == state["env_steps"] == sum(r["env_steps"] for r in records)
    assert result["model"] == state["best"]["model"] and (run / result["model"]).exists()
    assert len(list(run.glob("best-*.zip"))) == 1


def test_a_run_started_over_forgets_an_earlier_tries_evaluations(tmp_path: Path) -> None:
    run = _trained(tmp_path, 256, eval_freq=128, eval_episodes=1)
    # As after a kill before the first checkpoint: the run starts again from scratch.
    (run / "checkpoint.zip").unlink()
    stale = RunDir(run).evaluations()["best"]["model"]
    (run / stale).rename(run / "best-999999.zip")
    run = _trained(tmp_path, 256, eval_freq=128, eval_episodes=1)
    state = RunDir(run).evaluations()
    assert [r["steps"] for r in state["evaluations"]] == [0, 128, 256]
    assert not (run / "best-999999.zip").exists()


def test_a_missing_best_file_is_named(tmp_path: Path) -> None:
    run = _trained(tmp_path, 128, eval_freq=128, eval_episodes=1)
    best = RunDir(run).evaluations()["best"]["model"]
    (run / best).unlink()
    with pytest.raises(QuadGaitError, match=best):
        load_run(run)


def test_bad_evaluation_settings_are_refused() -> None:
    with pytest.raises(ConfigError, match="eval_freq must be >= 0"):
        TrainRequest("ppo", "QuadGait-Speed-v0", Path("x"), eval_freq=-1)
    with pytest.raises(ConfigError, match="eval_episodes must be >= 1"):
        TrainRequest("ppo", "QuadGait-Speed-v0", Path("x"), eval_freq=10, eval_episodes=0)
    for argv in (["--eval-freq", "-5"], ["--eval-episodes", "0"]):
        with pytest.raises(SystemExit) as exc:
            parse_train(["--method", "ppo", *argv])
        assert exc.value.code == 2
    assert parse_train(["--method", "ppo", "--eval-freq", "500"]).eval_freq == 500


def test_the_contextual_learners_budget_leaves_room_for_their_evaluations() -> None:
    sys.path.insert(0, str(ROOT / "benchmarks"))
    try:
        from contextual_gait import learning_steps
    finally:
        sys.path.remove(str(ROOT / "benchmarks"))
    for remaining, every, episode in (
        (155_534, 25_000, 3752),
        (10_000, 1_000, 300),
        (5_000, 200, 40),
    ):
        steps = learning_steps(remaining, every, episode)
        evaluations = 1 + -(-steps // every)
        # All that the evaluations leave: training and evaluations together are the budget.
        assert steps + evaluations * episode == remaining
    assert learning_steps(155_534, 25_000, 3752) == 129_270


@pytest.mark.parametrize("algo", ["ppo", "sac", "tqc", "td3", "ars"])
def test_a_policy_started_at_the_origin_acts_zero_on_any_observation(algo: str) -> None:
    from agents.config import RLConfig
    from agents.factory import make_model, make_vec_env, start_at_origin

    config = RLConfig(algo, "QuadGait-Speed-v0", 100, env_kwargs={"action_mode": "gait"})
    venv = make_vec_env(config, 0)
    model = make_model(config, venv, 0, None)
    rng = np.random.default_rng(0)
    obs = rng.normal(0.0, 3.0, (16, *venv.observation_space.shape)).astype(np.float32)
    start_at_origin(model)
    action, _ = model.predict(obs, deterministic=True)
    assert np.array_equal(action, np.zeros_like(action))
    venv.close()


def test_a_run_started_at_the_origin_first_scores_the_gait_it_is_the_residual_of(
    tmp_path: Path,
) -> None:
    from agents.evaluation import Policy

    run = _trained(tmp_path, 128, eval_freq=128, eval_episodes=2, start_at_origin=True)
    assert RunDir(run).config()["start_at_origin"] is True
    state = RunDir(run).evaluations()
    kwargs = RunDir(run).config()["env_kwargs"]
    zero = Policy("origin", "preset", kwargs, lambda obs: np.zeros(6, np.float32))
    returns = [_return(zero, seed) for seed in state["seeds"]]
    assert state["evaluations"][0]["return_mean"] == pytest.approx(np.mean(returns), rel=1e-12)


def test_evaluations_may_play_longer_episodes_than_training(tmp_path: Path) -> None:
    run = _trained(tmp_path, 128, eval_freq=128, eval_episodes=1, eval_episode_steps=80)
    state = RunDir(run).evaluations()
    assert state["episode_steps"] == 80
    assert [r["env_steps"] for r in state["evaluations"]] == [80, 80]
    with pytest.raises(ConfigError, match="eval_episode_steps must be >= 1"):
        TrainRequest("ppo", "QuadGait-Speed-v0", run, eval_freq=1, eval_episode_steps=0)


def test_the_paired_comparison_differences_the_same_episodes() -> None:
    sys.path.insert(0, str(ROOT / "benchmarks"))
    try:
        from contextual_gait import paired
    finally:
        sys.path.remove(str(ROOT / "benchmarks"))
    entries = {
        "ppo_gait": {"returns": [10.0, 12.0, 14.0]},
        "sac_gait": {"returns": [0.0, 0.0, 0.0]},
        "constant_cmaes": {"returns": [9.0, 13.0, 11.0]},
    }
    out = paired(entries, "ppo_gait")
    assert set(out) == {"constant_cmaes"}  # against the fixed methods only
    diff = out["constant_cmaes"]
    assert diff["difference_mean"] == pytest.approx(1.0)
    # Differences 1, -1, 3: sd 2, t(2) 4.303, so 4.303 * 2 / sqrt(3).
    assert diff["difference_ci95"] == pytest.approx(4.303 * 2.0 / np.sqrt(3.0), rel=1e-3)
    assert (diff["wins"], diff["episodes"]) == (2, 3)


def test_the_contextual_benchmark_refuses_a_fixed_preset_without_a_fixed_schedule() -> None:
    script = str(ROOT / "benchmarks" / "contextual_gait.py")
    done = subprocess.run(
        [sys.executable, script, "--fixed-preset", "crawl_seed"], capture_output=True, text=True
    )
    assert done.returncode == 2
    assert "--fixed-preset must be a preset with a fixed schedule, got 'crawl_seed'" in done.stderr
    assert "'trot'" in done.stderr  # the allowed ones are listed


def test_the_contextual_benchmark_splits_each_return_by_command_kind(tmp_path: Path) -> None:
    script = str(ROOT / "benchmarks" / "contextual_gait.py")
    out = tmp_path / "result.json"
    command = [sys.executable, script, "--smoke", "--methods", "seed_schedule,hand_tuned_best"]
    done = subprocess.run([*command, "--out", str(out)], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-3000:]
    result = json.loads(out.read_text())
    for entry in result["methods"].values():
        per_step, steps = entry["reward_per_step_by_kind"], entry["steps_by_kind"]
        assert set(per_step) == set(steps) and set(per_step) <= {*TRACK_COMMAND_KINDS}
        assert sum(steps.values()) == len(result["seeds"]) * result["episode_steps"]
        total = sum(per_step[k] * steps[k] for k in steps) / len(result["seeds"])
        assert total == pytest.approx(entry["return_mean"], rel=1e-9)


def test_the_contextual_benchmark_scores_the_learners_origin_as_they_start_in_it(
    tmp_path: Path,
) -> None:
    script = str(ROOT / "benchmarks" / "contextual_gait.py")
    out = tmp_path / "result.json"
    command = [sys.executable, script, "--smoke", "--methods", "ppo_gait", "--train-seed", "3"]
    done = subprocess.run([*command, "--out", str(out)], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-3000:]
    result = json.loads(out.read_text())
    assert result["train_seed"] == 3 == RunDir(tmp_path / "runs" / "ppo_gait").config()["seed"]
    assert RunDir(tmp_path / "runs" / "origin_cmaes").config()["seed"] == 0  # the search's own
    origin = result["methods"]["learner_origin"]
    assert origin["env_steps"] == result["learner_origin"]["env_steps"] > 0
    # The learner is charged the search that found its origin, and compared with it.
    assert result["methods"]["ppo_gait"]["env_steps"] > origin["env_steps"]
    diff = result["paired"]["learner_origin"]
    learned = np.array(result["methods"]["ppo_gait"]["returns"]) - np.array(origin["returns"])
    # Its learning curve: each periodic evaluation's steps and return, from its start.
    curve = result["methods"]["ppo_gait"]["evaluations"]
    records = RunDir(tmp_path / "runs" / "ppo_gait").evaluations()["evaluations"]
    assert curve == [[r["steps"], r["return_mean"]] for r in records] and curve[0][0] == 0
    assert len(curve) >= 2 and all(a[0] < b[0] for a, b in itertools.pairwise(curve))
    assert diff["difference_mean"] == pytest.approx(float(learned.mean()))

"""Faults: ``kill -9`` in the middle of a search or of PPO, truncated or foreign files in a run
directory, and a full disk; no completed work is lost, and every error names its file."""

from __future__ import annotations

import errno
import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import optuna
import pytest

from agents.runs import RunDir
from quadgait_env.errors import QuadGaitError
from quadgait_env.io import write_json_atomic

ROOT = Path(__file__).resolve().parents[1]
TRAIN = [sys.executable, str(ROOT / "scripts" / "train.py")]
ENV = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}

SEARCH = """QuadGait-Speed-v0:
  n_trials: 10
  episodes: 1
  episode_steps: 60
  preset: trot
  objective: speed
  sigma0: 0.1
"""

PPO = """QuadGait-Speed-v0:
  n_timesteps: 3072
  n_envs: 1
  policy: MlpPolicy
  normalize: true
  checkpoint_freq: 256
  env_kwargs: {action_mode: gait}
  n_steps: 128
  batch_size: 64
  n_epochs: 2
  policy_kwargs: "dict(net_arch=[16], activation_fn=nn.Tanh)"
"""


def _complete(run: Path) -> dict[int, float]:
    url = f"sqlite:///{run / 'study.db'}"
    try:
        (summary,) = optuna.get_all_study_summaries(url)
        study = optuna.load_study(study_name=summary.study_name, storage=url)
    except Exception:  # not created yet, or its schema half-written: nothing completed
        return {}
    done = study.get_trials(states=(optuna.trial.TrialState.COMPLETE,))
    return {t.number: float(t.value) for t in done if t.value is not None}


def _kill_when(
    process: subprocess.Popen[bytes], ready: Callable[[], bool], timeout_s: float = 120.0
) -> None:
    deadline = time.monotonic() + timeout_s
    while not ready():
        assert process.poll() is None, "the run ended before it could be killed"
        assert time.monotonic() < deadline, "the run never got far enough to be killed"
        time.sleep(0.05)
    os.kill(process.pid, signal.SIGKILL)
    process.wait()


def test_a_killed_search_continues_with_no_completed_trial_lost(tmp_path: Path) -> None:
    config = tmp_path / "search.yml"
    config.write_text(SEARCH)
    run = tmp_path / "run"
    command = [*TRAIN, "--method", "cmaes", "--config", str(config), "--out", str(run)]
    process = subprocess.Popen(command, env=ENV, stdout=subprocess.DEVNULL)
    _kill_when(process, lambda: len(_complete(run)) >= 3)
    before = _complete(run)
    assert 3 <= len(before) < 10
    again = subprocess.run(command, env=ENV, capture_output=True, text=True, timeout=300)
    assert again.returncode == 0, again.stderr[-2000:]
    after = _complete(run)
    assert len(after) == 10
    assert all(after.get(n) == value for n, value in before.items())
    assert json.loads((run / "best_params.json").read_text())["n_trials"] == 10


def test_killed_ppo_continues_from_its_checkpoint(tmp_path: Path) -> None:
    config = tmp_path / "ppo.yml"
    config.write_text(PPO)
    run = tmp_path / "run"
    command = [*TRAIN, "--method", "ppo", "--config", str(config), "--out", str(run)]
    process = subprocess.Popen(command, env=ENV, stdout=subprocess.DEVNULL)
    # Killed between checkpoints: after the second one is in place.
    _kill_when(process, lambda: _saved(run) >= 2)
    assert not (run / "model.zip").exists()
    again = subprocess.run(command, env=ENV, capture_output=True, text=True, timeout=300)
    assert again.returncode == 0, again.stderr[-2000:]
    resumed = [line for line in again.stdout.splitlines() if line.startswith("continuing")]
    assert resumed, again.stdout
    steps = int(resumed[0].split(" at ")[1].split()[0])
    assert 256 <= steps < 3072
    assert json.loads((run / "result.json").read_text())["env_steps"] == 3072
    # The episode log of the killed part is kept: the learning curve starts at the beginning.
    rows = sum(len(p.read_text().splitlines()) - 2 for p in (run / "monitor").glob("*.csv"))
    assert rows >= 3072 // 625


def test_a_time_limit_stops_training_and_counts_across_reruns(tmp_path: Path) -> None:
    from agents.training import TrainRequest, train

    config = tmp_path / "ppo.yml"
    config.write_text(PPO.replace("n_timesteps: 3072", "n_timesteps: 1000000"))
    run = tmp_path / "run"
    request = TrainRequest("ppo", "QuadGait-Speed-v0", run, config=config, time_limit_s=3.0)
    train(request)
    result = json.loads((run / "result.json").read_text())
    assert 0 < result["env_steps"] < 1_000_000
    assert result["stopped_by_time_limit_s"] == 3.0 and 3.0 <= result["wall_time_s"] < 30.0
    # The same command again: the time is spent, so no more steps.
    train(request)
    again = json.loads((run / "result.json").read_text())
    assert again["env_steps"] == result["env_steps"] and "stopped_by_time_limit_s" in again
    # A checkpoint records the steps and time so far, so that a killed run keeps its clock.
    assert (run / "checkpoint.zip").exists()


def _saved(run: Path) -> int:
    """Checkpoints written so far (each replaces the last: count by the log's saves)."""
    path = run / "checkpoint.zip"
    if not path.exists():
        return 0
    from stable_baselines3 import PPO

    try:
        return int(PPO.load(str(path), device="cpu").num_timesteps) // 256
    except Exception:
        return 0


def test_truncated_or_foreign_files_give_an_error_naming_them(tmp_path: Path) -> None:
    run = tmp_path / "run"
    run.mkdir()
    (run / "config.json").write_text('{"method": "ppo", "algo"')
    with pytest.raises(QuadGaitError, match=r"config\.json cannot be read"):
        RunDir(run).config()
    (run / "config.json").write_text("[1, 2]")
    with pytest.raises(QuadGaitError, match=r"config\.json must hold a JSON object"):
        RunDir(run).config()
    with pytest.raises(QuadGaitError, match=r"config\.json must hold a JSON object"):
        RunDir(str(run)).config()  # a string path reads the same files
    with pytest.raises(QuadGaitError, match=r"a run directory is a path or a string, got 3"):
        RunDir(3)  # type: ignore[arg-type]
    command = [*TRAIN, "--method", "ppo", "--out", str(run)]
    out = subprocess.run(command, env=ENV, capture_output=True, text=True, timeout=120)
    assert out.returncode == 2 and "config.json" in out.stderr
    from agents.factory import load_model

    (run / "checkpoint.zip").write_bytes(b"PK\x03\x04 truncated")
    with pytest.raises(QuadGaitError, match=r"checkpoint\.zip cannot be loaded as a ppo model"):
        load_model("ppo", run / "checkpoint.zip")
    command = [sys.executable, str(ROOT / "scripts" / "evaluate.py"), "--runs", str(run)]
    out = subprocess.run(command, env=ENV, capture_output=True, text=True, timeout=120)
    assert out.returncode == 2 and "config.json" in out.stderr


def test_a_full_disk_leaves_the_previous_files_intact(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    path = tmp_path / "result.json"
    write_json_atomic(path, {"env_steps": 100})

    def full(self: Path, *args: object, **kwargs: object) -> int:
        raise OSError(errno.ENOSPC, "No space left on device", str(self))

    monkeypatch.setattr(Path, "write_text", full)
    with pytest.raises(OSError, match="No space left"):
        write_json_atomic(path, {"env_steps": 200})
    monkeypatch.undo()
    assert json.loads(path.read_text()) == {"env_steps": 100}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["result.json"]  # no partial file


def test_a_full_disk_while_checkpointing_keeps_the_last_checkpoint(tmp_path: Path) -> None:
    from agents.factory import atomic_save_model

    class Model:
        def __init__(self, payload: bytes, fail: bool = False) -> None:
            self.payload, self.fail = payload, fail

        def save(self, path: str) -> None:
            Path(path).write_bytes(self.payload[:4])
            if self.fail:
                raise OSError(errno.ENOSPC, "No space left on device", path)
            Path(path).write_bytes(self.payload)

    path = tmp_path / "checkpoint.zip"
    atomic_save_model(Model(b"first checkpoint"), path)
    with pytest.raises(OSError, match="No space left"):
        atomic_save_model(Model(b"second checkpoint", fail=True), path)
    assert path.read_bytes() == b"first checkpoint"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["checkpoint.zip"]


@pytest.mark.filterwarnings("ignore:Heartbeat of storage:UserWarning")  # ask() in the test
def test_a_trial_killed_before_its_first_heartbeat_is_failed(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import agents.search as search

    study = optuna.create_study(storage=search._storage(f"sqlite:///{tmp_path / 's.db'}"))
    orphan = study.ask()  # created, then its worker died: no heartbeat, never started
    started = study.ask()
    started.set_user_attr("started_by", "elsewhere:1")
    monkeypatch.setattr(search, "GRACE_PERIOD_S", 0)
    time.sleep(0.01)
    search._fail_stale_trials(study)
    states = {t.number: t.state for t in study.trials}
    assert states[orphan.number] is optuna.trial.TrialState.FAIL
    assert states[started.number] is optuna.trial.TrialState.RUNNING  # its heartbeat decides


#: A worker that dies right after it marks its third trial as started, while Optuna's heartbeat
#: thread is held back (a loaded machine): the trial must still be found dead.
_DIES_AFTER_THE_MARK = """
import os, runpy, sys, threading, time
import optuna
from agents import search

record = optuna.storages.RDBStorage.record_heartbeat
def late_from_the_thread(self, trial_id):
    if threading.current_thread() is not threading.main_thread():
        time.sleep(5)
    record(self, trial_id)
optuna.storages.RDBStorage.record_heartbeat = late_from_the_thread

mark = optuna.Trial.set_user_attr
def dying(self, key, value):
    mark(self, key, value)
    if key == search._STARTED and self.number == 2:
        os._exit(9)
optuna.Trial.set_user_attr = dying

sys.argv = sys.argv[1:]
runpy.run_path(sys.argv[0], run_name="__main__")
"""


def test_a_worker_killed_right_after_marking_its_trial_does_not_stall_the_resumed_search(
    tmp_path: Path,
) -> None:
    config = tmp_path / "search.yml"
    config.write_text(SEARCH)
    run = tmp_path / "run"
    args = ["--method", "cmaes", "--config", str(config), "--out", str(run)]
    dead = subprocess.run(
        [sys.executable, "-c", _DIES_AFTER_THE_MARK, *TRAIN[1:], *args],
        env={**ENV, "PYTHONPATH": str(ROOT)},
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert dead.returncode == 9, dead.stderr[-2000:]
    assert len(_complete(run)) == 2
    again = subprocess.run([*TRAIN, *args], env=ENV, capture_output=True, text=True, timeout=120)
    assert again.returncode == 0, again.stderr[-2000:]
    assert len(_complete(run)) == 10

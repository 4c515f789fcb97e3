"""rl-baselines3-zoo reads ``configs/ppo.yml`` as it is and trains every id for a tiny budget."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

import quadgait_env

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("env_id", sorted(quadgait_env.ENV_IDS))
def test_rl_zoo3_trains_every_id_from_our_config(env_id: str, tmp_path: Path) -> None:
    command = [
        sys.executable, "-m", "rl_zoo3.train", "--algo", "ppo", "--env", env_id,
        "--gym-packages", "quadgait_env", "--conf-file", str(ROOT / "configs" / "ppo.yml"),
        "-n", "64", "--hyperparams", "n_envs:1", "n_steps:32", "batch_size:32",
        "-f", str(tmp_path), "--eval-freq", "-1", "--device", "cpu", "--verbose", "0",
        "--seed", "0",
    ]  # fmt: skip
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    out = subprocess.run(command, capture_output=True, text=True, env=env, cwd=tmp_path)
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-3000:]
    (model,) = (tmp_path / "ppo").glob(f"{env_id}_*/{env_id}.zip")
    assert model.stat().st_size > 0

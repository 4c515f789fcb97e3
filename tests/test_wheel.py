"""The built wheel works outside the repository: everything read at run time is package data."""

from __future__ import annotations

import os
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

_SCRIPT = """
import sys, gymnasium as gym, numpy as np, quadgait_env
from quadgait_env.presets import load_gait_presets
assert quadgait_env.__file__.startswith(sys.argv[1]), quadgait_env.__file__
assert "crawl" in load_gait_presets() and "trot_tuned" in load_gait_presets("go1")
for env_id in sorted(quadgait_env.ENV_IDS):
    env = gym.make(env_id)
    env.reset(seed=0)
    for _ in range(3):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    assert np.isfinite(obs).all() and np.isfinite(reward)
    env.close()
    print(env_id, "ok")
# The second robot (every id without the ERS-210's keyframe motions).
for env_id in sorted(i for i in quadgait_env.ENV_IDS if i != "QuadGait-Kick-v0"):
    env = gym.make(env_id, robot="go1")
    env.reset(seed=0)
    obs, reward, *_ = env.step(env.action_space.sample())
    assert np.isfinite(obs).all() and np.isfinite(reward)
    env.close()
print("go1 ok")
# The console scripts, as the installed metadata declares them, on package data alone.
from importlib.metadata import entry_points
scripts = {e.name: e for e in entry_points(group="console_scripts") if "quadgait" in e.name}
train = scripts["quadgait-train"].load()
assert train(["--method", "random", "--n-trials", "2", "--out", "run"]) == 0
evaluate = scripts["quadgait-evaluate"].load()
args = ["--runs", "run", "--presets", "crawl", "--seeds", "1", "--episode-steps", "20"]
assert evaluate([*args, "--no-video", "--out", "report"]) == 0
print("scripts ok")
"""


def test_the_wheel_installs_outside_the_repository_and_makes_every_id_and_runs_its_scripts(
    tmp_path: Path,
) -> None:
    wheels, site, work = tmp_path / "wheels", tmp_path / "site", tmp_path / "work"
    work.mkdir()
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "-q"]
    subprocess.run(
        [*pip, "wheel", "--no-deps", "--no-build-isolation", "-w", str(wheels), str(ROOT)],
        check=True,
        cwd=work,
        capture_output=True,
    )
    (wheel,) = wheels.glob("quadgait-*.whl")
    with zipfile.ZipFile(wheel) as archive:
        names = archive.namelist()
        metadata = archive.read(next(n for n in names if n.endswith(".dist-info/METADATA")))
    assert b"License-Expression: MIT" in metadata.splitlines()
    assert any(n.endswith(".dist-info/licenses/LICENSE") for n in names)
    subprocess.run([*pip, "install", "--no-deps", "--target", str(site), str(wheel)], check=True)
    # -S: no site-packages hooks, so the repository's editable install cannot answer the
    # import; the dependencies come from this interpreter's site-packages, after the wheel.
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(site), sysconfig.get_paths()["purelib"]]),
        "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl"),
    }
    out = subprocess.run(
        [sys.executable, "-S", "-c", _SCRIPT, str(site)],
        cwd=work,
        env=env,
        capture_output=True,
        text=True,
    )
    assert out.returncode == 0, out.stderr[-3000:]
    import quadgait_env

    lines = [line for line in out.stdout.splitlines() if line.endswith(" ok")]
    ids = [f"{i} ok" for i in sorted(quadgait_env.ENV_IDS)]
    assert lines == [*ids, "go1 ok", "scripts ok"]
    assert (work / "report" / "report.json").exists()

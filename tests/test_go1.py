"""The Go1-scale second robot: its model, walker and every env that runs without the motion
engine (its kinematics: `tests/test_kinematics.py`; MuJoCo against them: `tests/test_robot.py`)."""

from __future__ import annotations

import json
import subprocess
import sys
import warnings
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import quadgait_env
from quadgait_env.constants import JOINT_NAMES, LEGS
from quadgait_env.envs.config import EnvConfig
from quadgait_env.envs.metrics import FootSlipMeter
from quadgait_env.envs.robot import RobotSim
from quadgait_env.envs.runner import WalkerSim, WalkerSimOptions
from quadgait_env.errors import ConfigError
from quadgait_env.gait.program import ProgramPlayer, walker_program
from quadgait_env.presets import load_gait_presets
from quadgait_env.robots import GO1
from quadgait_env.robots.go1 import GO1_HOME_Q

#: The ids that run without the motion engine (the kick task needs the ERS-210's keyframes).
WALK_IDS = [i for i in quadgait_env.ENV_IDS if i != "QuadGait-Kick-v0"]


@pytest.fixture(scope="module")
def sim() -> RobotSim:
    return RobotSim("go1")


def test_contract_names_limits_torques_and_mass(sim: RobotSim) -> None:
    m = sim.model
    assert m.nu == 12 and m.nq == 7 + 12  # no neck
    for name in JOINT_NAMES:
        assert m.joint(name).id >= 0 and m.actuator(name).id >= 0
    for leg in LEGS:
        assert m.geom(f"{leg}_paw").size[0] == pytest.approx(0.023)
        assert m.sensor(f"{leg}_paw_touch").id >= 0
        # The chain order: abduction (elevator) at the hip, then flexion, then the knee.
        assert m.body(m.jnt_bodyid[m.joint(f"{leg}_elevator").id]).name == f"{leg}_shoulder"
        np.testing.assert_allclose(m.actuator(f"{leg}_knee").forcerange, [-35.55, 35.55])
        np.testing.assert_allclose(m.actuator(f"{leg}_rotator").forcerange, [-23.7, 23.7])
        np.testing.assert_allclose(m.actuator(f"{leg}_elevator").ctrlrange, [-30.0, 30.0])
    for name in ("accelerometer", "gyro", "velocimeter"):
        assert m.sensor(name).id >= 0
    np.testing.assert_allclose(m.jnt_range[m.joint("LF_knee").id], [0.888, 2.818])
    assert m.body_subtreemass[m.body("torso").id] == pytest.approx(12.744, abs=1e-6)
    assert GO1.body_length_m == pytest.approx(0.3762)


def test_home_pose_stands_at_the_published_height(sim: RobotSim) -> None:
    sim.reset(np.tile(GO1_HOME_Q, 4), 0.29)
    sim.set_targets(np.tile(GO1_HOME_Q, 4))
    sim.step(1000)
    assert sim.torso_upright() > 0.999
    # Unitree's home pose: feet 0.265 m below the hips, paws 2.3 cm, a few mm of servo sag.
    assert 0.26 < sim.torso_position()[2] < 0.29
    assert sim.paw_contacts().all()


def _walker_sim(name: str) -> WalkerSim:
    preset = load_gait_presets("go1")[name]
    return WalkerSim(preset.params, WalkerSimOptions(walker=preset.walker), robot="go1")


def test_the_trot_walks_about_one_metre_per_second() -> None:
    ws = _walker_sim("trot")
    accepted = ws.walker.request(velocity=(10.0, 0.0, 0.0)).velocity_b
    assert accepted[0] == pytest.approx(1.2)  # the preset caps its body path there
    ws.run(2.0)
    start = ws.sim.torso_position()
    for _ in range(round(3.0 / ws.control_dt)):
        ws.tick()
        assert ws.sim.torso_upright() > 0.8
    assert (ws.sim.torso_position() - start)[0] / 3.0 > 0.9


@pytest.mark.parametrize(("preset", "falls"), [("trot_robust", False), ("trot_tuned", True)])
def test_the_robust_trot_walks_a_grippy_floor_with_a_heavier_trunk(
    preset: str, falls: bool
) -> None:
    """Full speed ahead for 20 s on friction 1.2 with the trunk 10 % heavier: the trot searched
    with friction and mass drawn walks it; the trot tuned on the model's friction falls (it fell
    in 29 of benchmarks/robustness.py's 30 draws of 0.6-1.2)."""
    env = gym.make(
        "QuadGait-Speed-v0", robot="go1", preset=preset, action_mode="gait",
        friction_range=(1.2, 1.2), trunk_mass_scale_range=(1.1, 1.1),
    )  # fmt: skip
    env.reset(seed=0)
    zero = np.zeros(env.action_space.shape, dtype=np.float32)
    fell = False
    for _ in range(625):
        _, _, terminated, truncated, info = env.step(zero)
        fell = fell or bool(info["fell"])
        if terminated or truncated:
            break
    env.close()
    assert fell is falls


def test_transition_program_without_a_fall_with_c1_stitches_and_no_slip() -> None:
    """The seed-style stress test on the Go1: a request at every tick for a second, β and
    cycle-time changes, crawl -> trot -> crawl (one seed here; five in the benchmark)."""
    ws = _walker_sim("crawl")
    walker = ws.walker
    t0 = walker.t
    tour, program = walker_program(walker, np.random.default_rng(0), 30.0)
    labels = {e.label for e in program}
    assert {"every tick", "crawl -> trot", "trot -> crawl", "timing"} <= labels
    player = ProgramPlayer(tour + program)
    meter, jumps = FootSlipMeter(), [0.0]
    walker.on_stitch = lambda event: jumps.append(event.velocity_jump)
    while walker.t < t0 + 51.0:
        player(walker)
        ws.tick(meter)
        assert ws.sim.torso_upright() > 0.5, f"fell at {walker.t - t0:.2f} s"
    assert max(jumps) < 1e-9
    assert meter.mean_slip_mm() < 3.0
    assert walker.counters.stitches > 100


@pytest.mark.parametrize("env_id", WALK_IDS)
def test_every_walking_id_passes_the_checker_on_the_go1(env_id: str) -> None:
    env = gym.make(env_id, robot="go1")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped, skip_render_check=True)
    assert [str(w.message) for w in caught] == []
    obs, _ = env.reset(seed=0)
    for _ in range(20):
        obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
        assert np.isfinite(obs).all() and np.isfinite(reward)
        if terminated or truncated:
            break
    env.close()


def test_the_go1_envs_take_the_robot_s_scales() -> None:
    env = gym.make("QuadGait-Track-v0", robot="go1")
    u = env.unwrapped
    assert u.task.ranges.vx_mps == 1.0 and u.task.sigma_lin == GO1.env.track_sigma_mps
    assert u.scales.fall_height_m == GO1.env.fall_height_m
    # A gait action of +1 reaches the Go1's own bounds, not the ERS-210's.
    env = gym.make("QuadGait-Speed-v0", robot="go1", gait_action="absolute")
    env.reset(seed=0)
    env.step(np.ones(env.action_space.shape))
    assert env.unwrapped.walker._base.body_height_m == GO1.gait_bounds["body_height_m"][1]
    # Overrides of the command ranges go over the robot's.
    cfg = EnvConfig(robot="go1", command_ranges={"vy_mps": 0.1})
    assert cfg.command_ranges.vx_mps == 1.0 and cfg.command_ranges.vy_mps == 0.1


def test_motions_and_unknown_robots_raise_naming_what_is_allowed() -> None:
    with pytest.raises(ConfigError, match="robot 'go1' has no keyframe motions"):
        gym.make("QuadGait-Kick-v0", robot="go1")
    with pytest.raises(ConfigError, match="has no keyframe motions"):
        gym.make("QuadGait-Track-v0", robot="go1", recover=True)
    with pytest.raises(ConfigError, match="unknown robot 'a1'; allowed: 'ers210', 'go1'"):
        gym.make("QuadGait-Speed-v0", robot="a1")
    from quadgait_env.envs.runner import MotionSim

    with pytest.raises(ConfigError, match="no keyframe motions for robot 'go1'"):
        MotionSim(robot="go1")


def test_train_and_evaluate_take_the_go1(tmp_path: Path) -> None:
    """A search of the Go1's entry (``--variant go1``) and PPO with ``--robot go1``; the report
    compares them with the Go1's presets and gives speeds in body lengths per second."""
    root = Path(__file__).resolve().parents[1]

    def run(*args: str) -> None:
        proc = subprocess.run(
            [sys.executable, *args], capture_output=True, text=True, timeout=600, cwd=tmp_path
        )
        assert proc.returncode == 0, proc.stderr[-3000:]

    search, ppo = tmp_path / "search", tmp_path / "ppo"
    train = str(root / "scripts" / "train.py")
    run(train, "--method", "random", "--variant", "go1", "--n-trials", "2", "--out", str(search))
    best = json.loads((search / "best_params.json").read_text())
    assert best["robot"] == "go1" and best["study"].endswith("-go1")
    assert best["params"]["body_height_m"] > 0.18  # the Go1's bounds, not the ERS-210's
    run(train, "--method", "ppo", "--robot", "go1", "--total-timesteps", "256", "--out", str(ppo))
    assert json.loads((ppo / "config.json").read_text())["env_kwargs"]["robot"] == "go1"
    report = tmp_path / "report"
    flags = ["--seeds", "1", "--episode-steps", "40", "--no-video", "--out", str(report)]
    run(str(root / "scripts" / "evaluate.py"), "--runs", str(search), str(ppo), *flags)
    data = json.loads((report / "report.json").read_text())
    assert data["robot"] == "go1"
    names = set(data["policies"])
    assert {f"hand-tuned {p}" for p in load_gait_presets("go1")} <= names
    for entry in data["policies"].values():
        m = entry["metrics"]
        speed = m["speed_cm_per_min"]["mean"] / 6000.0
        assert m["body_lengths_per_s"]["mean"] == pytest.approx(speed / GO1.body_length_m)


def test_rolling_paws_keep_turns_within_ten_percent() -> None:
    """The Go1's 2.3 cm ball paws roll with the calf; the walker rolls them in its plan
    (`WalkerConfig.ball_foot_rolling`), and an arc is walked within 10 % of its turning rate
    (15 % over without: benchmarks/walk_figures.py --robot go1)."""
    ws = _walker_sim("crawl")
    assert ws.walker.config.ball_foot_rolling
    accepted = ws.walker.request(velocity=(0.25, 0.0, 0.417)).velocity_b[2]
    ws.run(2.0)
    measured = ws.turn_rate(4.0)
    assert abs(measured - accepted) < 0.1 * accepted

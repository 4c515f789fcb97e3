"""The simulated robot: shared geometry, contract names, servos, standing, walking."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from quadgait_env.constants import JOINT_NAMES, LEGS, NECK_JOINTS
from quadgait_env.envs import _servo_kernel
from quadgait_env.envs.metrics import FootSlipMeter
from quadgait_env.envs.robot import RobotSim, SimOptions
from quadgait_env.envs.runner import WalkerSim, WalkerSimOptions
from quadgait_env.errors import ConfigError
from quadgait_env.gait.kinematics import LegKinematics
from quadgait_env.robots.mjcf import MjcfOptions


@pytest.fixture(scope="module")
def sim() -> RobotSim:
    return RobotSim("ers210")


@pytest.mark.parametrize("robot", ["ers210", "go1"])
def test_mujoco_paws_equal_the_kinematics_fk(robot: str) -> None:
    sim = RobotSim(robot)
    kin = LegKinematics(robot)
    m, d = sim.model, sim.data
    rng = np.random.default_rng(0)
    qadr = [m.jnt_qposadr[m.joint(n).id] for n in JOINT_NAMES]
    worst = 0.0
    for _ in range(200):
        q = rng.uniform(kin.robot.leg_joint_lower, kin.robot.leg_joint_upper)
        mujoco.mj_resetData(m, d)
        d.qpos[qadr] = q
        mujoco.mj_kinematics(m, d)
        # The free joint at its reset pose: trunk upright at its body position.
        paws_b = sim.paw_positions() - sim.torso_position()
        worst = max(worst, float(np.max(np.abs(paws_b - kin.forward(q.reshape(4, 3))))))
    assert worst < 1e-9


def test_contract_names_limits_and_mass(sim: RobotSim) -> None:
    m = sim.model
    assert (
        m.body("torso").jntnum == 1
        and m.jnt_type[m.body("torso").jntadr] == mujoco.mjtJoint.mjJNT_FREE
    )
    for name in (*JOINT_NAMES, *NECK_JOINTS):
        assert m.joint(name).id >= 0 and m.actuator(name).id >= 0
    for leg in LEGS:
        assert m.geom(f"{leg}_paw").size[0] == pytest.approx(0.01396)
        assert m.sensor(f"{leg}_paw_touch").id >= 0
    for name in ("accelerometer", "gyro", "velocimeter"):
        assert m.sensor(name).id >= 0
    np.testing.assert_allclose(m.jnt_range[m.joint("LF_knee").id], np.radians([-27, 147]))
    assert m.body_subtreemass[m.body("torso").id] == pytest.approx(1.618, abs=0.02)


def test_servo_targets_move_no_faster_than_the_servos(sim: RobotSim) -> None:
    sim.reset(np.zeros(12), 0.3)
    sim.set_targets(np.full(12, 1.0))
    sim.step(10)
    moved = sim.servo_targets()
    np.testing.assert_allclose(moved, sim.robot.leg_joint_speed_max * 10 * sim.dt, rtol=1e-9)


def test_standing_holds_still_for_ten_seconds() -> None:
    ws = WalkerSim(options=WalkerSimOptions(settle_s=2.0))
    start = ws.sim.torso_position()
    ws.sim.step(round(10.0 / ws.sim.dt))
    assert np.linalg.norm(ws.sim.torso_position() - start) < 1e-3
    assert ws.sim.paw_contacts().all()
    acc = ws.sim.accelerometer()
    assert acc[2] == pytest.approx(9.81, abs=0.05)


def test_a_short_walk_moves_forward_without_slipping() -> None:
    ws = WalkerSim()
    ws.walker.request(velocity=(0.05, 0.0, 0.0))
    start = ws.sim.torso_position()
    meter = FootSlipMeter()
    for _ in range(round(5.0 / ws.control_dt)):
        ws.tick(meter)
    moved = ws.sim.torso_position() - start
    planned = ws.last.body_pose[0]
    assert moved[0] > 0.6 * planned > 0.1
    assert ws.sim.torso_upright() > 0.95
    assert meter.mean_slip_mm() < 3.0


def test_control_tick_must_be_a_whole_number_of_physics_steps() -> None:
    with pytest.raises(ConfigError, match="whole multiple"):
        WalkerSimOptions(control_dt_s=0.007, sim=SimOptions(mjcf=MjcfOptions(timestep_s=0.002)))


@pytest.mark.parametrize("robot", ["ers210", "go1"])
def test_planned_ticks_step_compiled_as_they_step_one_by_one(robot: str) -> None:
    """`RobotSim.step_each` (one compiled call) against set_targets / step / leg_power per row:
    the same physics and leg powers to the bit, the neck's target kept."""
    assert _servo_kernel.AVAILABLE  # (else every planned tick would quietly run in Python)
    rng = np.random.default_rng(3)
    sims = [RobotSim(robot), RobotSim(robot)]
    stance = np.tile([0.1, 0.2, 0.9], 4)
    for s in sims:
        s.reset(stance, 0.12 if robot == "ers210" else 0.3)
        s.set_targets(stance, np.full(len(s.robot.neck_joints), 0.2))
    compiled, loop = sims
    for k in (1, 5, 9):
        targets = stance + 0.2 * rng.standard_normal((k, 12))
        powers = compiled.step_each(targets, 4)
        expected = []
        for row in targets:
            loop.set_targets(row)
            loop.step(4)
            expected.append(loop.leg_power())
        assert powers == expected
        for name in ("qpos", "qvel", "act", "ctrl", "actuator_force"):
            np.testing.assert_array_equal(getattr(compiled.data, name), getattr(loop.data, name))
    np.testing.assert_array_equal(compiled.servo_targets(), loop.servo_targets())
    assert compiled.step_each(np.zeros((0, 12)), 4) == []


def test_planned_ticks_step_in_python_without_headroom_library_or_with_a_measurement(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A MuJoCo error inside the compiled mj_step would end the process, not raise: without
    headroom in the data's arena `step_each` goes through the mujoco package (which raises)."""

    def fail(*args: object) -> None:
        raise AssertionError("the compiled ticks ran")

    sim = RobotSim("ers210")
    sim.reset(np.tile([0.1, 0.2, 0.9], 4), 0.12)
    monkeypatch.setattr(_servo_kernel, "servo_ticks", fail)
    with pytest.raises(AssertionError, match="compiled ticks ran"):
        sim.step_each(np.zeros((2, 12)), 4)
    cap = sim._arena_cap
    sim._arena_cap = sim.data.maxuse_arena  # (no headroom left)
    assert len(sim.step_each(np.zeros((2, 12)), 4)) == 2
    sim._arena_cap = cap  # and where MuJoCo's library did not load, RobotSim.compiled or not
    measured: list[float] = []  # a measurement after each physics step: stepped in Python too
    assert len(sim.step_each(np.zeros((2, 12)), 4, lambda s: measured.append(s.time))) == 2
    assert len(measured) == 8
    monkeypatch.setattr(_servo_kernel, "AVAILABLE", False)
    assert len(sim.step_each(np.zeros((2, 12)), 4)) == 2

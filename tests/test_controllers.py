"""The controller seam: the three controllers through one protocol, and the action layout."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from quadgait_env.envs.actions import MOTION_REQUESTS, ActionLayout, DecodedAction
from quadgait_env.envs.config import EnvConfig
from quadgait_env.envs.controllers import (
    Controller,
    JointsController,
    MotionController,
    WalkerController,
)
from quadgait_env.envs.robot import RobotSim
from quadgait_env.envs.runner import ControlLoop
from quadgait_env.gait.motion import MotionEngine, MotionState
from quadgait_env.gait.params import GaitParams, to_normalized
from quadgait_env.gait.walker import Walker

PARAMS = GaitParams()
NORM = to_normalized(PARAMS)


def _joints(sim: RobotSim) -> Controller:
    stance = Walker(sim.robot, PARAMS).reset().joint_targets.copy()
    robot = sim.robot
    return JointsController(stance, robot.leg_joint_lower, robot.leg_joint_upper, 1.2)


def _walker(sim: RobotSim) -> Controller:
    return WalkerController(Walker(sim.robot, PARAMS), NORM, gait_entry=True)


def _motion(sim: RobotSim) -> Controller:
    return MotionController(MotionEngine(Walker(sim.robot, PARAMS)), NORM, gait_entry=True)


#: Each controller with the action it takes and the info keys it must report.
CASES: dict[str, tuple[Callable[[RobotSim], Controller], DecodedAction, set[str]]] = {
    "joints": (_joints, DecodedAction(joint_offsets=np.full(12, 0.05)), set()),
    "walker": (
        _walker,
        DecodedAction(gait=PARAMS.replace(beta=0.8), gait_norm=to_normalized(PARAMS)),
        {"stitches", "clamped_ik", "rate_limited", "gait_params", "motion_state"},
    ),
    "motion": (
        _motion,
        DecodedAction(twist_residual=np.array([0.02, 0.0, 0.0]), motion=MotionState.WALK),
        {"stitches", "motion_state", "motion_target", "falls", "fall_detected", "kicks"},
    ),
}


@pytest.mark.parametrize("kind", sorted(CASES))
def test_every_controller_drives_the_robot_through_the_same_protocol(kind: str) -> None:
    make, action, info_keys = CASES[kind]
    sim = RobotSim()
    controller = make(sim)
    loop: ControlLoop[object] = ControlLoop(sim, controller, 0.008, 0.3)
    legs, neck = loop.reset_to_stance(PARAMS, np.zeros(12))
    assert legs.shape == (12,) and (neck is None or neck.shape == (3,))
    # Placed on its stance and settled: the servos hold it there, all paws down.
    np.testing.assert_allclose(sim.servo_targets(), legs, atol=1e-12)
    assert sim.paw_contacts().all()
    command = np.array([0.03, 0.0, 0.0])
    controller.start(command)
    start = sim.torso_position()
    for _ in range(40):  # 40 agent steps of 4 ticks: 1.28 s
        controller.apply(action, command)
        power = loop.run_ticks(4)
        assert np.isfinite(power) and power >= 0.0
    # The controller's targets reached the servos, and the robot is still up.
    assert not np.allclose(sim.servo_targets(), legs)
    assert sim.torso_upright() > 0.9
    values = controller.observation(1.28)
    assert {k: len(values[k]) for k, _ in controller.obs_entries} == dict(controller.obs_entries)
    assert all(np.isfinite(v).all() for v in values.values())
    info = controller.info()
    assert info_keys <= set(info)
    if kind != "joints":
        assert sim.torso_position()[0] - start[0] > 0.01  # it walks the command
    # A second reset goes back to the same stance.
    again, _ = loop.reset_to_stance(PARAMS)
    np.testing.assert_array_equal(again, legs)


@pytest.mark.parametrize("kind", sorted(CASES))
def test_the_loop_writes_planned_ticks_as_it_ticks_one_by_one(kind: str) -> None:
    """`ControlLoop.run_ticks` without ``on_tick`` writes the targets a controller plans ahead
    (`Controller.steady_targets`); with it, it ticks the controller every period: the robot
    ends in the same state to the bit, with the same leg power, and the controller too."""
    make, action, _ = CASES[kind]
    runs = []
    for per_tick in (False, True):
        sim = RobotSim()
        controller = make(sim)
        loop: ControlLoop[object] = ControlLoop(sim, controller, 0.008, 0.3)
        loop.reset_to_stance(PARAMS, np.zeros(12))
        command = np.array([0.04, 0.0, 0.2])
        controller.start(command)
        powers, seen = [], []
        for k in range(60):
            controller.apply(action if k % 7 == 0 else DecodedAction(), command)
            on_tick = seen.append if per_tick else None
            powers.append(loop.run_ticks(1 + k % 5, on_tick=on_tick))
        runs.append((sim.data.qpos.copy(), sim.data.ctrl.copy(), powers, controller.info()))
        if per_tick:
            assert len(seen) == sum(1 + k % 5 for k in range(60))
    (q0, c0, p0, i0), (q1, c1, p1, i1) = runs
    np.testing.assert_array_equal(q0, q1)
    np.testing.assert_array_equal(c0, c1)
    assert p0 == p1
    assert {k: np.asarray(v).tolist() for k, v in i0.items()} == {
        k: np.asarray(v).tolist() for k, v in i1.items()
    }


def test_only_an_open_loop_controller_plans_ticks_ahead() -> None:
    sim = RobotSim()
    assert _motion(sim).steady_targets(0.008, 4).shape == (0, 12)  # (it reads the G-sensor)
    joints = _joints(sim)
    joints.apply(DecodedAction(joint_offsets=np.full(12, 0.05)), np.zeros(3))
    planned = joints.steady_targets(0.008, 3)
    assert planned.shape == (3, 12) and (planned == planned[0]).all()
    walker = _walker(sim)
    walker.start(np.array([0.05, 0.0, 0.0]))
    counts = []
    for _ in range(30):  # (a tick with a lift-off or landing is the controller's own tick)
        counts.append(len(walker.steady_targets(0.008, 4)))
        walker.tick(0.008, sim)
    assert max(counts) == 4 and min(counts) == 0


def test_action_layout_decodes_each_mode() -> None:
    base = GaitParams()
    v = np.array([0.35, 0.25, 2.0])
    full = ActionLayout(EnvConfig(action_mode="full", motion_requests=True), base, v)
    assert full.entries == [("gait", 6), ("command", 3), ("motion", 1)] and full.size == 10
    a = full.check(np.array([0.0] * 6 + [0.5, -1.0, 2.0] + [1.0]))
    d = full.decode(a)
    assert d.gait == base  # a residual of 0 is the preset
    np.testing.assert_allclose(d.twist_residual, [0.175, -0.25, 2.0])  # clipped to [-1, 1]
    assert d.motion is MOTION_REQUESTS[-1] and d.rate == 0.0
    again = full.decode(a)
    assert again.gait is None and again.rate == 0.0  # unchanged gait part: no new parameters
    moved = full.decode(full.check(np.zeros(10)))
    assert moved.rate == pytest.approx(0.25 + 1.0 + 1.0 + 1.0)
    assert moved.motion is MotionState.WALK  # 0 falls in the walk bin
    joints = ActionLayout(EnvConfig(action_mode="joints", joint_offset_rad=0.5), base, v)
    np.testing.assert_allclose(joints.decode(joints.check(np.ones(12))).joint_offsets, 0.5)
    absolute = ActionLayout(EnvConfig(action_mode="gait", gait_action="absolute"), base, v)
    params = absolute.decode(absolute.check(-np.ones(6))).gait
    assert params is not None and params.beta == 0.5 and params.cycle_time_s == 0.3

"""The motion state machine: graph routing, continuity, fall detection, kicks and get-ups."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from quadgait_env.envs.robot import SimOptions
from quadgait_env.envs.runner import MotionSim, WalkerSimOptions
from quadgait_env.errors import ConfigError, QuadGaitError
from quadgait_env.gait.motion import (
    BALL_SPOTS,
    MOTION_GRAPH,
    REQUESTABLE_STATES,
    FallDetector,
    FallSide,
    MotionEngine,
    MotionState,
    default_motions,
    mirror_keyframe,
    shortest_route,
    states_reachable_from,
)
from quadgait_env.gait.walker import Walker
from quadgait_env.robots.mjcf import MjcfOptions

S = MotionState
G = 9.81
UPRIGHT = (0.0, 0.0, G)
DT = 0.008


def test_illegal_direct_transitions_are_routed_through_intermediate_states() -> None:
    assert S.HEAD_KICK_LEFT not in MOTION_GRAPH[S.WALK]
    assert shortest_route(S.WALK, S.HEAD_KICK_LEFT) == (S.STAND, S.HEAD_KICK_LEFT)
    assert shortest_route(S.DIVE_KICK, S.TURN) == (S.STAND, S.TURN)
    assert shortest_route(S.GETUP_LEFT, S.WALK) == (S.STAND, S.WALK)
    assert shortest_route(S.WALK, S.WALK) == ()
    # The engine walks the route: walk -> stand -> head kick, never walk -> kick.
    engine = MotionEngine(Walker())
    engine.request("walk", (0.04, 0.0, 0.0))
    for _ in range(200):
        engine.tick(DT, UPRIGHT)
    assert engine.state is S.WALK
    assert engine.request("head_kick_left") == (S.STAND, S.HEAD_KICK_LEFT)
    for _ in range(1000):
        engine.tick(DT, UPRIGHT)
    visited = [state for _, state in engine.history]
    assert visited[:4] == [S.STAND, S.WALK, S.STAND, S.HEAD_KICK_LEFT]
    for a, b in itertools.pairwise(visited):
        assert b in MOTION_GRAPH[a], f"{a} -> {b} is not an edge"
    assert engine.state is S.STAND and engine.counters.kicks == 1  # a kick is one shot


def test_every_state_has_exits_and_reaches_every_requestable_state() -> None:
    assert set(MOTION_GRAPH) == set(MotionState)
    for state, exits in MOTION_GRAPH.items():
        assert exits, f"{state} has no exit"
        reachable = set(states_reachable_from(state))
        assert set(exits) <= reachable
        assert set(REQUESTABLE_STATES) - {state} <= reachable
        for goal in REQUESTABLE_STATES:
            route = shortest_route(state, goal)
            assert (route[-1] if route else state) is goal


def test_requests_for_states_that_cannot_be_requested_are_rejected() -> None:
    engine = MotionEngine(Walker())
    with pytest.raises(ConfigError, match="cannot be requested; allowed"):
        engine.request("getup_left")
    with pytest.raises(ConfigError, match="unknown motion state 'jump'; allowed"):
        engine.request("jump")
    with pytest.raises(QuadGaitError, match="velocity"):
        engine.request("walk", (0.1, float("nan"), 0.0))
    with pytest.raises(ConfigError, match="cannot be reached"):
        shortest_route(S.STAND, S.FALLEN_LEFT)


def test_joint_targets_are_continuous_across_every_motion_switch() -> None:
    """Kinematic run (no physics) through every requestable switch: no tick moves a target
    further than the servo speed allows, and at a switch the new motion starts where the last
    one left off (the engine's rate limit never has to step in)."""
    walker = Walker()
    engine = MotionEngine(walker)
    speed = np.concatenate([walker.robot.leg_joint_speed_max, walker.robot.neck_speed_max])
    step = speed * DT * (1.0 + 1e-9)
    rng = np.random.default_rng(0)
    sequence = [S.WALK, S.TURN, S.HEAD_KICK_LEFT, S.WALK, S.DIVE_KICK, S.TURN, S.STAND]
    sequence += list(rng.choice(REQUESTABLE_STATES, 12))
    start = engine.reset()
    q = np.concatenate([start.joint_targets, start.neck_targets])
    switches = 0
    for target in sequence:
        engine.request(target, (0.04, 0.01, 0.3))
        for _ in range(400):
            before = len(engine.history), engine.counters.rate_limited
            out = engine.tick(DT, UPRIGHT)
            q_new = np.concatenate([out.joint_targets, out.neck_targets])
            assert np.all(np.abs(q_new - q) <= step)
            if len(engine.history) > before[0]:
                switches += 1
                assert out.counters.rate_limited == before[1], f"jump entering {out.state}"
            q = q_new
    assert switches >= 20


def test_a_motion_that_ends_on_the_stand_pose_goes_on_without_a_stand_blend() -> None:
    """A get-up or kick that ends exactly on the stand pose goes on to the walk requested next
    at the next tick; one whose return the servos could not follow (a pose 0.5 rad off the stand
    pose left in 20 ms; the head kick before the tuned one of 2026-12-22 ended 0.26 rad off)
    blends to the stand pose first, over ``stand_blend_s``."""
    from quadgait_env.gait.motion import Keyframe, KeyframeMotion, MotionConfig

    gentle = KeyframeMotion((Keyframe(0.3), Keyframe(0.1)), max_tilt_deg=75.0)
    stand = MotionEngine(Walker()).stand_pose
    far = Keyframe(0.3, stand[:12] + np.where(np.arange(12) % 3 == 2, -1.0, 1.0) * 0.5)
    abrupt = KeyframeMotion((far, Keyframe(0.02), Keyframe(0.1)), max_tilt_deg=75.0)
    for motion, blend in ((gentle, 0.0), (abrupt, MotionConfig().stand_blend_s)):
        config = MotionConfig(motions={S.HEAD_KICK_LEFT: motion})
        engine = MotionEngine(Walker(), config)
        engine.reset()
        engine.request(S.HEAD_KICK_LEFT)
        engine.tick(DT, UPRIGHT)
        engine.request(S.WALK, (0.04, 0.0, 0.0))
        for _ in range(int(3.0 / DT)):
            engine.tick(DT, UPRIGHT)
        times = {state: t for t, state in engine.history}
        kick = engine.motions[S.HEAD_KICK_LEFT].duration_s
        assert times[S.STAND] == pytest.approx(times[S.HEAD_KICK_LEFT] + kick, abs=DT)
        assert times[S.WALK] - times[S.STAND] == pytest.approx(blend, abs=DT + 1e-9)


@pytest.mark.parametrize(
    ("up", "side"),
    [
        ((-1.0, 0.0, 0.2), FallSide.FRONT),
        ((0.1, 0.0, -1.0), FallSide.BACK),
        ((1.0, 0.0, 0.2), FallSide.BACK),
        ((0.1, -1.0, -0.3), FallSide.LEFT),
        ((0.1, 1.0, -0.3), FallSide.RIGHT),
    ],
)
def test_fall_detection_fires_for_each_side_within_0_15_s(
    up: tuple[float, float, float], side: FallSide
) -> None:
    detector = FallDetector()
    reading = G * np.array(up) / np.linalg.norm(up)
    t = 0.0
    while not detector.update(reading, DT):
        t += DT
        assert t < 0.3
    assert detector.side is side and t <= 0.15
    # Hysteresis: it stays fallen until upright long enough.
    for _ in range(10):
        detector.update(UPRIGHT, DT)
    assert detector.fallen
    for _ in range(60):
        detector.update(UPRIGHT, DT)
    assert not detector.fallen and detector.side is None


def test_fall_detection_ignores_shocks_and_short_tilts() -> None:
    detector = FallDetector()
    rng = np.random.default_rng(1)
    for k in range(2000):
        reading = np.array(UPRIGHT) + rng.normal(0.0, 2.0, 3)
        if k % 250 == 0:
            reading = np.array([3.0 * G, 2.0 * G, -G])  # a hard step / a bump
        if k % 400 < 4:
            reading = G * np.array([0.0, -1.0, 0.1])  # 32 ms on a side reading
        assert not detector.update(reading, DT)
    # A motion's own tilt (a dive kick) raises the threshold while it runs.
    tilted = G * np.array([-math.sin(math.radians(65)), 0.0, math.cos(math.radians(65))])
    for _ in range(50):
        assert not detector.update(tilted, DT, allowed_tilt_deg=80.0)
    with pytest.raises(QuadGaitError, match="accelerometer"):
        detector.update((0.0, float("inf"), 9.8), DT)


def test_mirrored_motions_are_mirror_images() -> None:
    motions = default_motions()
    for left, right in ((S.GETUP_LEFT, S.GETUP_RIGHT), (S.HEAD_KICK_LEFT, S.HEAD_KICK_RIGHT)):
        for a, b in zip(motions[left].keyframes, motions[right].keyframes, strict=True):
            m = mirror_keyframe(a)
            assert m.duration_s == b.duration_s
            if a.legs is not None:
                assert b.legs is not None and m.legs is not None
                np.testing.assert_array_equal(m.legs, b.legs)
                np.testing.assert_array_equal(mirror_keyframe(m).legs, a.legs)
    with pytest.raises(ConfigError, match="no keyframe motions for robot"):
        default_motions("spot")


def test_a_table_becomes_the_engines_motion_with_its_mirror_image() -> None:
    from quadgait_env.gait.motion.library import RETURN_S, motion_of
    from quadgait_env.robots import ers210_motions

    table = ers210_motions.GETUP_LEFT[:2]
    motions = motion_of(S.GETUP_LEFT, table)
    assert set(motions) == {S.GETUP_LEFT, S.GETUP_RIGHT}
    left = motions[S.GETUP_LEFT]
    assert [k.duration_s for k in left.keyframes[:2]] == [row[0] for row in table]
    assert left.keyframes[2].duration_s == RETURN_S and left.keyframes[-1].legs is None
    np.testing.assert_allclose(np.degrees(left.keyframes[0].legs), np.ravel(table[0][1]))
    assert left.max_tilt_deg == default_motions()[S.GETUP_LEFT].max_tilt_deg
    assert set(motion_of(S.DIVE_KICK, ers210_motions.DIVE_KICK)) == {S.DIVE_KICK}
    with pytest.raises(ConfigError, match="not a tabled motion"):
        motion_of(S.WALK, table)


def _ball_sim() -> MotionSim:
    return MotionSim(options=WalkerSimOptions(sim=SimOptions(mjcf=MjcfOptions(ball=True))))


@pytest.mark.parametrize("kick", [S.HEAD_KICK_LEFT, S.DIVE_KICK])
def test_kicks_move_the_ball_and_do_not_trigger_the_fall_detector(kick: MotionState) -> None:
    ms = _ball_sim()
    ms.sim.place_ball(ms.sim.torso_position()[:2] + np.array(BALL_SPOTS[kick]))
    ball0 = ms.sim.ball_position()[:2]
    ms.engine.request(kick)
    ms.run(3.0)
    out = ms.last
    assert out.counters.falls == 0 and out.counters.kicks == 1
    assert out.state is S.STAND and ms.sim.torso_upright() > 0.95
    moved = ms.sim.ball_position()[:2] - ball0
    assert np.hypot(*moved) > 0.3


def test_a_knock_over_is_detected_and_ends_standing() -> None:
    ms = MotionSim()
    ms.engine.request("stand")
    ms.run(0.5)
    ms.push((0.0, 40.0), 0.1)
    detected_at = None
    for k in range(round(6.0 / ms.control_dt)):
        out = ms.tick()
        if detected_at is None and out.counters.falls:
            detected_at = k * ms.control_dt
    out = ms.last
    assert detected_at is not None and detected_at < 0.5
    assert out.counters.falls == 1 and out.counters.recoveries >= 1
    assert out.state is S.STAND and not out.fallen
    assert ms.sim.torso_upright() > 0.95
    states = [state for _, state in ms.engine.history]
    assert any(s.value.startswith("fallen_") for s in states)
    assert any(s.value.startswith("getup_") for s in states)


def test_a_rolling_robot_waits_for_rest_or_the_longest_wait_before_its_get_up() -> None:
    """On its right side (the G-sensor's up along the trunk's +y), the get-up starts
    `fallen_settle_s` after the trunk comes to rest; a robot still rolling (the reading
    turning) waits up to `fallen_wait_max_s` after the fall, 1.5 s by default."""
    lying = (0.0, G, 0.0)

    def getup_time(rolling_s: float) -> float:
        engine = MotionEngine(Walker())
        engine.request("stand")
        for _ in range(20):
            engine.tick(DT, UPRIGHT)
        t = 0.0
        while not engine.state.value.startswith("getup"):
            t += DT
            if t < rolling_s:  # rocking about the trunk's x axis by ±15° at 2 Hz
                a = math.radians(15.0) * math.sin(2.0 * math.pi * 2.0 * t)
                reading = (0.0, G * math.cos(a), G * math.sin(a))
            else:
                reading = lying
            engine.tick(DT, reading)
            assert t < 5.0
        assert engine.state is S.GETUP_RIGHT
        fell = next(when for when, state in engine.history if state is S.FALLEN_RIGHT)
        return engine.history[-1][0] - fell

    config = MotionEngine(Walker()).config
    assert config.fallen_wait_max_s == 1.5
    at_rest = getup_time(0.0)
    assert at_rest < 0.3  # the fall's own detection hold, the filter and the settle
    after_rolling = getup_time(0.8)
    assert 0.8 < after_rolling < 0.8 + 0.3
    still_rolling = getup_time(10.0)
    assert still_rolling == pytest.approx(config.fallen_wait_max_s, abs=2 * DT)

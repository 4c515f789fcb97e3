"""Clock, air path and placement: the seed's mechanisms one by one."""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
import pytest

from quadgait_env.constants import LEGS
from quadgait_env.errors import ConfigError, QuadGaitError
from quadgait_env.gait.air_path import peak_speed_factor, plan_air_path
from quadgait_env.gait.body_path import BodyPath
from quadgait_env.gait.clock import GaitClock, Ramp, SmoothRamp
from quadgait_env.gait.kinematics import LegKinematics
from quadgait_env.gait.params import GAIT_PATTERNS, GaitParams
from quadgait_env.gait.placement import place_foot, spread_factor
from quadgait_env.gait.program import ProgramPlayer, walker_program
from quadgait_env.gait.speed_limit import GaitSpeedLimit
from quadgait_env.gait.sway import support_shift, unit_neutrals
from quadgait_env.gait.walker import Walker
from quadgait_env.gait.walker_types import WalkerConfig
from quadgait_env.robots import ERS210

DT = 0.008


def test_ramp_is_continuous_when_retargeted_midway() -> None:
    ramp = Ramp(1.0)
    ramp.retarget(0.0, 2.0, 1.0)
    assert ramp(0.5) == pytest.approx(1.5)
    before = ramp(0.7)
    ramp.retarget(0.7, 0.0, 0.35)
    assert ramp(0.7) == pytest.approx(before)
    assert ramp(1.05) == 0.0 and ramp(5.0) == 0.0


def test_clock_prediction_matches_integration_under_a_cycle_time_ramp() -> None:
    clock = GaitClock(0.75, 1.2, GAIT_PATTERNS["crawl"])
    clock.advance(0.3)
    clock.set_timing(0.75, 1.5, GAIT_PATTERNS["crawl"], duration_s=0.8, offsets_duration_s=1.0)
    for cycles in (0.1, 0.6, 2.0):
        dt = clock.time_to_cycles(cycles)
        assert clock.cycles_between(clock.t, clock.t + dt) == pytest.approx(cycles, rel=1e-12)


def _run(walker: Walker, seconds: float) -> list:
    return [walker.tick(DT) for _ in range(round(seconds / DT))]


def test_each_leg_is_down_for_beta_of_the_cycle() -> None:
    for beta, pattern in ((0.75, "crawl"), (0.5, "trot"), (0.85, "crawl")):
        walker = Walker(params=GaitParams.for_pattern(pattern, beta=beta, cycle_time_s=1.0))
        walker.request(velocity=(0.02, 0.0, 0.0))
        outs = _run(walker, 2.0)
        outs = _run(walker, 10.0)
        down = np.array([o.down for o in outs]).mean(axis=0)
        np.testing.assert_allclose(down, beta, atol=DT / 1.0 + 1e-9)


def test_crawl_lifts_legs_in_the_seeds_order() -> None:
    walker = Walker()
    walker.request(velocity=(0.03, 0.0, 0.0))
    prev = walker.tick(DT).down
    order = []
    for out in _run(walker, 6.0):
        order += [LEGS[i] for i in np.flatnonzero(prev & ~out.down)]
        prev = out.down
    start = order.index("LF")
    assert order[start : start + 8] == ["LF", "RH", "RF", "LH"] * 2


def test_beta_and_cycle_time_changes_make_no_phase_jump() -> None:
    walker = Walker()
    walker.request(velocity=(0.03, 0.0, 0.0))
    outs = _run(walker, 1.0)
    walker.set_params(walker.params.replace(beta=0.9, cycle_time_s=1.5))
    outs += _run(walker, 1.0)
    walker.set_params(
        walker.params.replace(beta=0.5, cycle_time_s=0.6, phase_offsets=GAIT_PATTERNS["trot"])
    )
    outs += _run(walker, 3.0)
    phases = np.unwrap(2 * np.pi * np.array([o.leg_phase for o in outs]), axis=0) / (2 * np.pi)
    steps = np.diff(phases, axis=0)
    # Never backwards, never more than a tick at the fastest cycle time plus the offsets' ramp
    # (half a cycle over one cycle of the slower gait, 1.5 s): no jump.
    assert steps.max() <= DT / 0.6 + DT * 0.5 / 1.5 + 1e-9
    assert steps.min() >= 0.0


def test_standing_beta_one_never_lifts_a_leg() -> None:
    walker = Walker(params=GaitParams(beta=1.0))
    report = walker.request(velocity=(0.1, 0.0, 0.0))
    assert report.clamped and np.allclose(report.velocity_b, 0.0)
    outs = _run(walker, 3.0)
    assert all(o.down.all() for o in outs)
    assert walker.counters.lift_offs == 0


def test_air_path_endpoints_apex_and_velocities() -> None:
    start, target = np.array([0.1, 0.05, 0.0]), np.array([0.18, 0.07, 0.0])
    path = plan_air_path(start, target, 0.3, 0.02, 0.08, 0.06)
    np.testing.assert_allclose(path(0.0), start, atol=1e-15)
    np.testing.assert_allclose(path(1.0), target, atol=1e-15)
    np.testing.assert_allclose(path(0.5), [0.14, 0.06, 0.02], atol=1e-15)
    # Apex velocity: the average needed over the whole path; (x, y) C¹ across the apex.
    np.testing.assert_allclose(path.first(0.15, 1), (target - start) / 0.3, atol=1e-12)
    np.testing.assert_allclose(path.first(0.15, 1), path.second(0.15, 1), atol=1e-12)
    # (x, y) at rest at both ends (the foot on the ground does not move); z at the constant
    # pickup and set-down velocities.
    np.testing.assert_allclose(path.first(0.0, 1), [0.0, 0.0, 0.08], atol=1e-12)
    np.testing.assert_allclose(path.second(0.3, 1), [0.0, 0.0, -0.06], atol=1e-12)
    zs = [path(u)[2] for u in np.linspace(0, 1, 101)]
    assert max(zs) == pytest.approx(0.02, abs=2e-3) and min(zs) >= -1e-12


@pytest.mark.parametrize("ramp", [0.05, 0.3, 1.0])
@pytest.mark.parametrize("ends", [((0.0, 0.0), (0.0, 0.0)), ((0.02, -0.01), (0.01, 0.03))])
def test_the_held_air_path_is_c1_keeps_the_seed_s_apex_and_z_and_stays_within_its_peak(
    ramp: float, ends: tuple[tuple[float, float], tuple[float, float]]
) -> None:
    start, target = np.array([0.1, 0.05, 0.0]), np.array([0.18, 0.07, 0.004])
    u0, u1 = ends
    seed = plan_air_path(start, target, 0.3, 0.02, 0.08, 0.06, u0, u1)
    held = plan_air_path(start, target, 0.3, 0.02, 0.08, 0.06, u0, u1, ramp=ramp)
    for u, at in ((0.0, start), (0.5, seed(0.5)), (1.0, target)):
        np.testing.assert_allclose(held(u), at, atol=1e-15)
    np.testing.assert_allclose(held(0.0, 1), seed(0.0, 1), atol=1e-12)
    np.testing.assert_allclose(held(1.0, 1), seed(1.0, 1), atol=1e-12)
    # C¹ at every joint of its pieces (the ramps' ends and the apex).
    for a, b in zip(held.pieces[:-1], held.pieces[1:], strict=True):
        assert a.t1 == pytest.approx(b.t0)
        np.testing.assert_allclose(a(a.t1), b(b.t0), atol=1e-15)
        np.testing.assert_allclose(a(a.t1, 1), b(b.t0, 1), atol=1e-12)
    us = np.linspace(0.0, 1.0, 3001)
    # z is the seed's.
    np.testing.assert_allclose([held(u)[2] for u in us], [seed(u)[2] for u in us], atol=1e-15)
    # With the foot at rest at both ends the (x, y) speed peaks at the derived factor of the
    # mean, through the apex; the seed's halves at 4/3.
    if ends[0] == (0.0, 0.0):
        mean = float(np.hypot(*(target - start)[:2])) / 0.3
        speeds = [float(np.hypot(*held(u, 1)[:2])) for u in us]
        assert max(speeds) <= peak_speed_factor(ramp) * mean * (1 + 1e-12)
        assert max(speeds) == pytest.approx(peak_speed_factor(ramp) * mean, rel=1e-6)
        assert float(np.hypot(*held(0.5, 1)[:2])) == pytest.approx(max(speeds))
        seed_peak = max(float(np.hypot(*seed(u, 1)[:2])) for u in us)
        assert seed_peak == pytest.approx(peak_speed_factor() * mean, rel=1e-6)


@pytest.mark.parametrize("ramp", [0.0, 1.5, float("nan")])
def test_a_held_air_path_refuses_a_ramp_out_of_range(ramp: float) -> None:
    with pytest.raises(QuadGaitError, match="ramp must be in"):
        plan_air_path(np.zeros(3), np.ones(3), 0.3, 0.02, 0.08, 0.06, ramp=ramp)


def test_the_gait_speed_limit_follows_the_air_path_s_peak() -> None:
    """Servo-bound (the crawl), the accepted speed grows by the ratio of the relative peaks."""
    params = GaitParams(beta=0.75, air_ramp=0.3)
    seed = Walker(params=params).max_velocity()
    held = Walker(params=params, config=WalkerConfig(air_path="held")).max_velocity()
    ratio = (peak_speed_factor() / 0.25 - 1.0) / (peak_speed_factor(0.3) / 0.25 - 1.0)
    assert held[0] / seed[0] == pytest.approx(ratio, rel=1e-9)
    with pytest.raises(ConfigError, match="air path"):
        WalkerConfig(air_path="fast")


def _rates_at(
    kin: LegKinematics, params: GaitParams, widen: float
) -> npt.NDArray[np.float64] | None:
    """(4, 3, 3) joint rates over the servo limits per m/s of foot velocity along the level x
    axis, y and the vertical, at the neutral stance with its y widened by ``widen`` (None where
    the IK clamps), from the array IK and Jacobian."""
    cp, sp = math.cos(params.body_pitch_rad), math.sin(params.body_pitch_rad)
    lz = ERS210.paw_radius - params.body_height_m
    feet = np.array(
        [[cp * x - sp * lz, y * widen, sp * x + cp * lz] for x, y in params.neutral_b()]
    )
    ik = kin.inverse(feet)
    if ik.clamped.any():
        return None
    # Columns: the level x axis, y and the vertical, in the pitched trunk frame.
    directions = np.array([[cp, 0.0, -sp], [0.0, 1.0, 0.0], [sp, 0.0, cp]])
    out: npt.NDArray[np.float64] = np.linalg.solve(kin.jacobian(ik.q), directions)
    return out / ERS210.servo_speed_max[:12].reshape(4, 3)[:, :, None]


@pytest.mark.parametrize("share", [None, 0.5])
def test_the_compiled_speed_limit_is_its_formula_on_the_array_jacobian(share: float | None) -> None:
    """`GaitSpeedLimit.scale` (its compiled kernels) against the docstring's formula written out
    with `LegKinematics`' array IK and Jacobian: every joint's rate over its servo limit at the
    neutral stance, the air path's peak and the reach; planning within the servos, the lift's
    share of the margin, the rates at the stance widened by the turn's spread and the sway's
    share (the trunk's shift velocity by central differences of `sway.support_shift`)."""
    kin = LegKinematics(ERS210)
    config = WalkerConfig(air_path="held", lift_servo_share=share)
    limit = GaitSpeedLimit(kin, config)
    rng = np.random.default_rng(5)
    checked = 0
    for _ in range(60):
        params = GaitParams(
            beta=float(rng.uniform(0.5, 0.85)),
            cycle_time_s=float(rng.uniform(0.4, 1.5)),
            body_height_m=float(rng.uniform(0.10, 0.13)),
            body_pitch_rad=float(rng.uniform(-0.05, 0.15)),
            spread_m=float(rng.uniform(-0.005, 0.01)),
            sway_m=float(rng.uniform(0.0, 0.012)),
        )
        neutral = params.neutral_b()
        if (
            _rates_at(kin, params, 1.0) is None
            or _rates_at(kin, params, 1 + params.turn_spread) is None
        ):
            continue
        limit.update(params)
        _, lift_peak = limit._lifted(params)
        peak = 1.0 / (1.0 - params.air_ramp / 3.0) / (1.0 - params.beta) - 1.0
        for twist in rng.uniform(-1.0, 1.0, (5, 3)) * [0.2, 0.1, 1.5]:
            vx, vy, w = twist
            spread = spread_factor(params.turn_spread, w, limit.fastest_turn(params))
            rates = _rates_at(kin, params, spread if share is not None else 1.0)
            assert rates is not None
            sway = np.zeros((4, 3))
            if share is not None and params.sway_m > 0.0:
                dirs, h = unit_neutrals(params), 1e-6
                for phase in np.arange(64) / 64:
                    psi = [phase + d - o for o in params.phase_offsets for d in (h, -h)]
                    ahead = support_shift(params.sway_m, params.beta, dirs, psi[0::2])
                    behind = support_shift(params.sway_m, params.beta, dirs, psi[1::2])
                    v = (np.array(ahead) - np.array(behind)) / (2 * h * params.cycle_time_s)
                    sway = np.maximum(sway, np.abs(rates[:, :, :2] @ v))
            expected = 1.0
            for (nx, ny), leg, leg_sway in zip(neutral, rates, sway, strict=True):
                u = np.array([vx - w * ny * spread, vy + w * nx])
                speed = float(np.linalg.norm(u))
                joint = np.abs(leg[:, :2] @ (u / speed))
                left = config.swing_speed_margin - np.abs(leg[:, 2]) * lift_peak - leg_sway
                expected = min(expected, *(left / (joint * speed * peak)))
                stance_s = params.beta * params.cycle_time_s
                expected = min(expected, 2.0 * config.max_reach_m / (speed * stance_s))
            tolerance = 1e-9 if share is None else 1e-6
            assert limit.scale(twist, params) == pytest.approx(max(expected, 0.0), rel=tolerance)
            checked += 1
    assert checked >= 150


def test_placement_puts_the_foot_at_neutral_at_t2() -> None:
    path = BodyPath()
    path.request_velocity(0.0, (0.05, 0.01, 0.3))
    neutral = np.array([0.065, 0.075])
    t1, t2 = 2.3, 2.75
    placement = place_foot(path, t1, t2, neutral)
    x, y, th = path.evaluate(t2)
    c, s = math.cos(th), math.sin(th)
    dx, dy = placement.target_w[0] - x, placement.target_w[1] - y
    np.testing.assert_allclose([c * dx + s * dy, -s * dx + c * dy], neutral, atol=1e-12)
    assert not placement.clamped
    far = place_foot(path, t1, t1 + 5.0, neutral, max_reach_m=0.03)
    assert far.clamped
    assert np.linalg.norm(far.at_touchdown_b - neutral) == pytest.approx(0.03)


def test_spread_grows_with_turning_rate_to_the_seeds_twenty_percent() -> None:
    assert spread_factor(0.2, 0.0, 2.0) == 1.0
    assert spread_factor(0.2, -1.0, 2.0) == pytest.approx(1.1)
    assert spread_factor(0.2, 5.0, 2.0) == pytest.approx(1.2)


def test_walker_feet_pass_neutral_mid_stance_on_a_steady_walk() -> None:
    params = GaitParams()
    walker = Walker(params=params)
    walker.request(velocity=(0.03, 0.0, 0.0))
    outs = _run(walker, 6.0)
    neutral = params.neutral_b()
    errs = []
    mid = 1.0 - params.beta + params.beta * params.neutral_phase
    for o in outs[300:]:
        for i in range(4):
            if o.down[i] and abs(o.leg_phase[i] - mid) < 0.5 * DT / params.cycle_time_s:
                errs.append(np.linalg.norm(o.feet_b[i, :2] + o.trunk_offset_b - neutral[i]))
    assert len(errs) > 10
    # Within the distance of one tick of walking (the pitch is zero here).
    assert max(errs) < 0.03 * DT + 1e-6


def test_the_lift_speed_peak_is_the_air_path_s_largest_vertical_speed() -> None:
    from quadgait_env.gait.speed_limit import _lift_speed_peak

    for air_s, height, lift, down in ((0.16, 0.012, 0.05, 0.07), (0.4, 0.03, 0.4, 0.0)):
        path = plan_air_path(np.zeros(3), np.zeros(3), air_s, height, lift, down)
        sampled = max(abs(path(u, 1)[2]) for u in np.linspace(0.0, 1.0, 20001))
        assert _lift_speed_peak(air_s, height, lift, down) == pytest.approx(sampled, rel=1e-6)


@pytest.mark.parametrize(
    ("pattern", "beta", "cycle_s", "twist"),
    [
        ("crawl", 0.75, 1.2, (10.0, 0.0, 0.0)),
        ("crawl", 0.9, 1.6, (0.0, 0.0, 10.0)),
        ("trot", 0.55, 0.5, (10.0, 0.0, 0.0)),
        ("trot", 0.75, 1.0, (0.0, 10.0, 0.0)),
    ],
)
def test_a_lift_planned_within_the_servos_leaves_the_rate_limit_almost_idle(
    pattern: str, beta: float, cycle_s: float, twist: tuple[float, float, float]
) -> None:
    """At the fastest walk the gait accepts, over a sweep of β and cycle time: the servo-rate
    limit clips a few percent of joint-ticks or more when the lift is the gait's, under 1 %
    when it is planned within half the servos' speed (the step height lowered to fit)."""
    params = GaitParams.for_pattern(pattern, beta=beta, cycle_time_s=cycle_s, sway_m=0.0)
    shares = {}
    for share in (None, 0.5):
        walker = Walker(params=params, config=WalkerConfig(lift_servo_share=share))
        walker.request(velocity=twist)
        _run(walker, 2.0)
        before = walker.counters.rate_limited
        _run(walker, 8.0)
        shares[share] = (walker.counters.rate_limited - before) / (12 * round(8.0 / DT))
    assert shares[None] > 0.02
    assert shares[0.5] < 0.01
    limit = GaitSpeedLimit(LegKinematics(ERS210), WalkerConfig(lift_servo_share=0.5))
    limit.update(params)
    k, used = limit.lift(params)
    assert 0.0 < k < 1.0 and used == pytest.approx(0.5)


def test_planning_within_the_servos_counts_the_sway_and_the_turn_s_wider_stance() -> None:
    """The crawl's 12 mm sway alone asks half the hind elevators' speed (the stance feet seen
    from a swaying trunk): planning within the servos, the sway is scaled to what the lift
    leaves, the turn's rates are those of the widened stance, and the crawl turning at its
    fastest accepted rate keeps every joint within its servo (it clipped 2 % of joint-ticks when
    the limit counted neither)."""
    params = GaitParams()  # the seed's crawl, sway 12 mm
    config = WalkerConfig(lift_servo_share=0.5)
    limit = GaitSpeedLimit(LegKinematics(ERS210), config)
    limit.update(params)
    scaled = limit.within_servos(params)
    assert 0.0 < scaled.sway_m < 0.5 * params.sway_m
    assert scaled.replace(sway_m=params.sway_m) == params
    # Not planning within the servos: the gait as it is.
    plain = GaitSpeedLimit(LegKinematics(ERS210), WalkerConfig())
    plain.update(params)
    assert plain.within_servos(params) is params
    walker = Walker(params=params, config=config)
    assert walker.params.sway_m == scaled.sway_m
    walker.request(velocity=(0.0, 0.0, 2.0))
    _run(walker, 4.0)
    assert 0.05 < walker.last.body_velocity[2] < 0.3
    before = walker.counters.rate_limited
    _run(walker, 8.0)
    assert walker.counters.rate_limited - before == 0


def test_a_late_re_target_within_the_servos_moves_only_as_far_as_they_follow() -> None:
    """Planning within the servos, a swing re-targeted late by a request moves its target only
    as far as half the servos' spare speed covers in the time left
    (`GaitSpeedLimit.retarget_speed`); otherwise to the new target whatever the time left."""
    from quadgait_env.gait.swing import SwingPlanner

    params = GaitParams()
    for share, bounded in ((0.5, True), (None, False)):
        walker = Walker(params=params, config=WalkerConfig(lift_servo_share=share))
        planner: SwingPlanner = walker._swings
        old, new = np.array([0.06, 0.08, 0.0]), np.array([0.06, 0.10, 0.0])
        moved = planner._within_servos(0, walker.params, old, new, 0.016)
        speed = walker._speed_limit.retarget_speed(walker.params, 0, 0.0, 1.0)
        if bounded:
            assert moved[1] - old[1] == pytest.approx(0.016 * speed)
            assert 0.0 < moved[1] - old[1] < 0.005 and moved[0] == old[0]
        else:
            assert speed == math.inf and np.array_equal(moved, new)


def test_lift_servo_share_is_checked() -> None:
    with pytest.raises(ConfigError, match="lift_servo_share"):
        WalkerConfig(lift_servo_share=1.5)


def test_a_smooth_ramp_is_c1_through_retargets_and_never_overshoots_its_target() -> None:
    ramp = SmoothRamp(0.0)
    rng = np.random.default_rng(3)
    t, events = 0.0, []
    for _ in range(12):
        t += float(rng.uniform(0.02, 0.5))
        events.append((t, float(rng.uniform(-1.0, 1.0)), float(rng.uniform(0.2, 0.6))))
    ts = np.arange(0.0, t + 1.0, 1e-4)
    values, rates, k = [], [], 0
    for now in ts:
        while k < len(events) and events[k][0] <= now:
            before = (ramp(now), ramp(now, 1))
            ramp.retarget(now, events[k][1], events[k][2])
            # No step in value or rate at a retarget.
            assert ramp(now) == pytest.approx(before[0], abs=1e-12)
            assert ramp(now, 1) == pytest.approx(before[1], abs=1e-9)
            k += 1
        values.append(ramp(float(now)))
        rates.append(ramp(float(now), 1))
    # Between retargets the rate is the value's derivative.
    np.testing.assert_allclose(np.gradient(values, ts)[1:-1], rates[1:-1], atol=5e-2)
    # Once the last ramp is over: at its target, at rest.
    assert ramp(ts[-1]) == events[-1][1] and ramp(ts[-1], 1) == 0.0
    # Moving toward a near target fast, it lands on it instead of overshooting.
    fast = SmoothRamp(0.0)
    fast.retarget(0.0, 1.0, 0.2)  # peak rate 7.5 / s
    fast.retarget(0.1, 0.6, 1.0)
    path = [fast(u) for u in np.linspace(0.1, 1.2, 500)]
    assert max(path) <= 0.6 + 1e-12 and fast(fast.end_time) == 0.6


def test_the_commanded_trunk_velocity_has_no_step_through_gait_changes() -> None:
    """Over the transition program (β, cycle time, height and sway changes, crawl <-> trot),
    the commanded trunk (the body path shifted by the sway) changes its velocity per tick by
    little more than the body path's own largest change (0.040 m/s with linear ramps)."""
    walker = Walker()
    tour, events = walker_program(walker, np.random.default_rng(0), 40.0)
    player = ProgramPlayer(tour + events)
    trunk, planned = [], []
    while walker.t < 60.0:
        player(walker)
        out = walker.tick(DT)
        x, y, th = out.body_pose.tolist()
        ox, oy = out.trunk_offset_b.tolist()
        trunk.append(
            (x + math.cos(th) * ox - math.sin(th) * oy, y + math.sin(th) * ox + math.cos(th) * oy)
        )
        planned.append(out.body_velocity[:2])
    velocity = np.diff(np.array(trunk), axis=0) / DT
    trunk_step = float(np.max(np.linalg.norm(np.diff(velocity, axis=0), axis=1)))
    path_step = float(np.max(np.linalg.norm(np.diff(np.array(planned), axis=0), axis=1)))
    assert trunk_step < 1.6 * path_step < 0.01


@pytest.mark.parametrize("u", [0.1, 0.3, 0.7])
def test_a_swing_re_planned_mid_air_is_c1_with_the_foot_and_lands_at_rest(u: float) -> None:
    from quadgait_env.gait.swing import replan_air_path

    path = plan_air_path(np.zeros(3), np.array([0.08, 0.01, 0.0]), 0.3, 0.02, 0.08, 0.06)
    target = np.array([0.1, -0.01, 0.003])
    new = replan_air_path(path, u, target, 0.2, 0.06)
    np.testing.assert_allclose(new(0.0), path(u), atol=1e-15)
    np.testing.assert_allclose(new(0.0, 1), path(u, 1), atol=1e-12)
    np.testing.assert_allclose(new(1.0), target, atol=1e-15)
    np.testing.assert_allclose(new(1.0, 1), [0.0, 0.0, -0.06], atol=1e-12)
    assert new.duration_s == 0.2
    for a, b in zip(new.pieces[:-1], new.pieces[1:], strict=True):
        np.testing.assert_allclose(a(a.t1, 1), b(b.t0, 1), atol=1e-12)
    # Before the apex the new path still rises to the step height over the new midpoint; after
    # it, one segment down to the target.
    zs = [new(s)[2] for s in np.linspace(0.0, 1.0, 401)]
    if u < 0.5:
        assert len(new.pieces) == 2 and max(zs) == pytest.approx(0.02 + 0.0015, abs=2e-3)
    else:
        assert len(new.pieces) == 1
    assert min(zs) >= -1e-12 and np.allclose(new.start_w, 0.0)


def test_a_swing_re_planned_at_every_tick_to_the_same_target_keeps_its_path() -> None:
    """Re-planned every 8 ms to the target and landing time it already has, a swing follows its
    lift-off plan (a cubic from the foot's position and velocity to the same apex at the same
    time is the rest of the same cubic; within 16 ms of the apex one cubic to the target takes
    over, 1.9 mm off): the apex's time counts from the lift-off, so it is not pushed half the
    rest ahead at each re-plan, which held the foot near the step height and dropped it in the
    last ticks (44 mm off the plan, set down at 0.81 m/s against the plan's 0.19)."""
    from quadgait_env.gait.swing import replan_air_path

    duration, dt = 0.3, 0.008
    target = np.array([0.08, 0.01, 0.0])
    plan = plan_air_path(np.zeros(3), target, duration, 0.02, 0.08, 0.06)
    path, t0, worst, fastest_down = plan, 0.0, 0.0, 0.0
    for k in range(1, round(duration / dt)):
        t = k * dt
        u = (t - t0) / path.duration_s
        path = replan_air_path(path, u, target, duration - t, 0.06)
        t0 = t
        worst = max(worst, float(np.max(np.abs(path(0.0) - plan(t / duration)))))
        fastest_down = max(fastest_down, -float(path(0.0, 1)[2]))
    assert worst < 2.5e-3
    assert fastest_down < 1.01 * max(-float(plan(u, 1)[2]) for u in np.linspace(0, 1, 301))


def test_re_targeting_moves_the_footholds_toward_the_latest_request() -> None:
    """Requests during swings: with retarget_swing the feet land where the body path as it is
    at touchdown places them (18 mm off on average with the plan of their lift-off)."""
    errors = {}
    for retarget in (False, True):
        walker = Walker(config=WalkerConfig(retarget_swing=retarget))
        rng = np.random.default_rng(5)
        walker.request(velocity=(0.03, 0.0, 0.0))
        _run(walker, 2.0)
        gaps, down = [], walker.last.down.copy()
        for k in range(round(20.0 / DT)):
            if k % 25 == 0:
                walker.request(velocity=(rng.uniform(-0.04, 0.04), 0.0, rng.uniform(-0.3, 0.3)))
            out = walker.tick(DT)
            for i in np.flatnonzero(out.down & ~down):
                ideal = walker.touchdown_target(int(i))
                gaps.append(float(np.hypot(*(out.feet_w[i, :2] - ideal[:2]))))
            down = out.down.copy()
        errors[retarget] = float(np.mean(gaps))
    assert errors[True] < 0.1 * errors[False]


def _touchdown_gaps(walker: Walker, seconds: float) -> tuple[list[float], list[float]]:
    """Horizontal gaps (m) between the commanded foot (forward kinematics of the joint targets)
    and the planned one, at each touchdown tick and at every stance tick."""
    kin = LegKinematics(ERS210)
    down = walker.last.down.copy()
    landing, stance = [], []
    for out in _run(walker, seconds):
        gap = np.hypot(*(kin.forward(out.joint_targets.reshape(4, 3)) - out.feet_b)[:, :2].T)
        stance.extend(gap[out.down].tolist())
        landing.extend(gap[out.down & ~down].tolist())
        down = out.down.copy()
    return landing, stance


def test_a_foot_held_back_by_the_servos_lands_where_they_put_it() -> None:
    """A fast trot planned past its servos (the rate limit holds its swings back): the
    commanded feet land millimetres short of the planned footholds (centimetres at a start) and
    are dragged there along the ground; with ``land_at_servos`` each lands where its commanded
    joints are and stays, so the commanded stance foot is the planned no-slip foot but for the
    stance's own rate-limited ticks (under a millimetre here)."""
    from quadgait_env.presets import load_gait_presets

    preset = load_gait_presets("ers210")["trot_fast"]
    gaps = {}
    for land in (False, True):
        walker = Walker(ERS210, preset.params, preset.walker.updated({"land_at_servos": land}))
        walker.request(velocity=(10.0, 0.0, 0.0))
        _run(walker, 1.0)
        gaps[land] = _touchdown_gaps(walker, 6.0)
    (landing_off, stance_off), (landing_on, stance_on) = gaps[False], gaps[True]
    assert len(landing_on) > 40 and max(landing_off) > 0.003
    assert max(landing_on) < 1e-9
    assert max(stance_on) < 1e-3 < 3e-3 < max(stance_off)


def test_land_at_servos_is_checked() -> None:
    with pytest.raises(ConfigError, match="land_at_servos"):
        WalkerConfig(land_at_servos="yes")  # type: ignore[arg-type]

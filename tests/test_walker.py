"""The Walker facade: invariants under any request at any tick, bad input, clamping."""

from __future__ import annotations

import itertools
import math

import gymnasium as gym
import numpy as np
import pytest

import quadgait_env  # noqa: F401  (registers the ids)
from quadgait_env.errors import ConfigError, QuadGaitError
from quadgait_env.gait.legs import start_phase
from quadgait_env.gait.params import GAIT_PATTERNS, GaitParams
from quadgait_env.gait.walker import StitchEvent, Walker, WalkerConfig
from quadgait_env.robots import get_robot

DT = 0.008


def _feet_world_from_body(out) -> np.ndarray:  # type: ignore[no-untyped-def]
    """Invert the walker's body-frame transform: pitch, height, trunk offset, body pose."""
    cp, sp = math.cos(out.body_pitch), math.sin(out.body_pitch)
    fb = out.feet_b
    lx = cp * fb[:, 0] + sp * fb[:, 2]
    lz = -sp * fb[:, 0] + cp * fb[:, 2]
    lx = lx + out.trunk_offset_b[0]
    ly = fb[:, 1] + out.trunk_offset_b[1]
    x, y, th = out.body_pose
    c, s = math.cos(th), math.sin(th)
    return np.stack([x + c * lx - s * ly, y + s * lx + c * ly, lz + out.body_height], axis=1)


def test_down_feet_stay_fixed_in_the_world_under_random_requests() -> None:
    rng = np.random.default_rng(0)
    walker = Walker()
    planted: dict[int, np.ndarray] = {}
    worst = 0.0
    for k in range(2500):
        if rng.random() < 0.3:
            walker.request(velocity=rng.uniform(-1, 1, 3) * [0.05, 0.03, 0.5])
        if k % 400 == 0:
            walker.set_params(
                walker.params.replace(
                    beta=float(rng.uniform(0.75, 0.9)),
                    body_height_m=float(rng.uniform(0.11, 0.12)),
                    body_pitch_rad=float(rng.uniform(-0.1, 0.1)),
                )
            )
        out = walker.tick(DT)
        world = _feet_world_from_body(out)
        np.testing.assert_allclose(world[:, :2], out.feet_w[:, :2], atol=1e-9)
        for i in range(4):
            if out.down[i]:
                if i not in planted:
                    planted[i] = world[i, :2].copy()
                worst = max(worst, float(np.max(np.abs(world[i, :2] - planted[i]))))
            else:
                planted.pop(i, None)
    assert worst < 1e-9


def test_invariants_under_a_request_at_every_tick() -> None:
    rng = np.random.default_rng(1)
    walker = Walker()
    kin = walker.kinematics
    limit = walker.robot.leg_joint_speed_max * DT * (1 + 1e-12)
    prev = walker.tick(DT).joint_targets
    patterns = list(GAIT_PATTERNS)
    for k in range(3000):
        walker.request(velocity=rng.uniform(-1, 1, 3) * [0.4, 0.3, 3.0])
        if k % 250 == 0:
            walker.set_params(
                GaitParams.for_pattern(
                    patterns[k // 250 % len(patterns)],
                    beta=float(rng.uniform(0.5, 1.0)),
                    cycle_time_s=float(rng.uniform(0.4, 1.5)),
                )
            )
        out = walker.tick(DT)
        q = out.joint_targets
        assert np.isfinite(q).all()
        assert np.all(q >= kin.q_lower.reshape(-1) - 1e-12)
        assert np.all(q <= kin.q_upper.reshape(-1) + 1e-12)
        assert np.all(np.abs(q - prev) <= limit)
        prev = q
    # Every request is stitched, and set_params re-plans toward the last one.
    assert walker.counters.stitches >= 3000


def test_planned_velocity_is_continuous_at_every_stitch() -> None:
    rng = np.random.default_rng(2)
    walker = Walker()
    events: list[StitchEvent] = []
    walker.on_stitch = events.append
    worst = 0.0
    for _ in range(1000):
        before = walker.planned_state(1)
        walker.request(velocity=rng.uniform(-1, 1, 3) * [0.1, 0.05, 1.0])
        worst = max(worst, float(np.max(np.abs(walker.planned_state(1) - before))))
        walker.tick(DT)
    assert worst < 1e-12
    # The walker's own stitch log says the same, once per request.
    assert len(events) == 1000 == walker.counters.stitches
    assert max(e.velocity_jump for e in events) < 1e-12


def test_a_request_faster_than_the_gait_walks_is_clamped_and_reported() -> None:
    walker = Walker()
    cap = walker.max_velocity()
    assert 0.02 < cap[0] < 0.1
    report = walker.request(velocity=(1.0, 0.0, 0.0))
    assert report.clamped and report.velocity_b[0] == pytest.approx(cap[0])
    assert walker.counters.clamped_requests == 1
    # The arc is kept: an arc request is scaled, not bent.
    report = walker.request(velocity=(1.0, 0.0, 2.0))
    assert report.velocity_b[2] / report.velocity_b[0] == pytest.approx(2.0)
    # A faster gait walks the same request faster: set_params re-plans toward it.
    walker.set_params(GaitParams.for_pattern("trot", beta=0.5, cycle_time_s=0.5, sway_m=0.0))
    assert walker.target_twist()[0] > report.velocity_b[0]


@pytest.mark.parametrize("fraction", [1.0, 0.5])
def test_turning_spreads_the_stance_at_the_next_placements(fraction: float) -> None:
    """The seed's spread: 20 % at the fastest turn the gait accepts, in proportion below it."""
    params = GaitParams(turn_spread=0.2)
    walker = Walker(params=params)
    fastest = walker.max_velocity()[2]
    walker.request(velocity=(0.0, 0.0, fraction * (2.0 if fraction == 1.0 else fastest)))
    assert walker.target_twist()[2] == pytest.approx(fraction * fastest)
    factor = 1.0 + 0.2 * fraction
    neutral = params.neutral_b()
    radii: dict[int, list[float]] = {i: [] for i in range(4)}
    for _ in range(round(4 * params.cycle_time_s / DT)):
        walker.tick(DT)
        legs = walker.legs_snapshot()
        for i, path in enumerate(legs.air):
            if path is not None and legs.swing[i] == 0.0:
                # Turning in place: the body stays at the origin, so the target's distance from
                # it is the radius of the spread neutral point.
                radii[i].append(float(np.hypot(*path.target_w[:2])))
    for i in range(4):
        expected = np.hypot(neutral[i, 0], neutral[i, 1] * factor)
        assert radii[i], "every leg steps"
        np.testing.assert_allclose(radii[i][1:], expected, rtol=1e-3)


def test_bad_input_raises_and_leaves_the_walker_unchanged() -> None:
    walker = Walker()
    walker.request(velocity=(0.03, 0.0, 0.0))
    for _ in range(50):
        walker.tick(DT)
    t, stitches, params = walker.t, walker.counters.stitches, walker.params
    target = walker.target_twist()
    for bad in ((np.nan, 0, 0), (0, np.inf, 0), (0.1, 0.0), "fast"):
        with pytest.raises(QuadGaitError):
            walker.request(velocity=bad)  # type: ignore[arg-type]
    with pytest.raises(QuadGaitError, match="exactly one"):
        walker.request()
    with pytest.raises(QuadGaitError, match="duration_s"):
        walker.request(pose=(0.1, 0.0, 0.0))
    with pytest.raises(ConfigError, match="GaitParams"):
        walker.set_params({"beta": 0.8})  # type: ignore[arg-type]
    with pytest.raises(QuadGaitError, match="beta"):
        walker.set_params(walker.params.replace(beta=float("nan")))
    for dt in (0.0, -0.008, float("nan"), float("inf")):
        with pytest.raises(QuadGaitError, match="dt"):
            walker.tick(dt)
    # Values of the wrong kind name the argument (they used to fail deeper inside).
    with pytest.raises(QuadGaitError, match="duration_s must be a finite number"):
        walker.request(pose=(0.1, 0.0, 0.0), duration_s=[1.0, 2.0])  # type: ignore[arg-type]
    with pytest.raises(QuadGaitError, match=r"twist \(vx, vy, omega\) must have 3 entries"):
        walker.gait_speed_scale(0.1)
    for leg in (4, -1, 1.0, True):
        with pytest.raises(QuadGaitError, match="leg index must be 0 to 3"):
            walker.touchdown_target(leg)  # type: ignore[arg-type]
    with pytest.raises(QuadGaitError, match="nu must be 0, 1 or 2"):
        walker.planned_state(np.zeros((3, 1)))  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match="phase_offsets must be one number per leg"):
        walker.params.replace(phase_offsets=0.5)
    assert walker.t == t and walker.counters.stitches == stitches and walker.params == params
    np.testing.assert_array_equal(walker.target_twist(), target)


def test_pose_requests_walk_to_the_pose() -> None:
    walker = Walker()
    report = walker.request(pose=(0.05, 0.02, 0.3), duration_s=4.0)
    for _ in range(round((report.duration_s + 0.5) / DT)):
        out = walker.tick(DT)
    np.testing.assert_allclose(out.body_pose, [0.05, 0.02, 0.3], atol=1e-12)
    np.testing.assert_allclose(out.body_velocity, 0.0, atol=1e-12)


def test_bad_config_raises() -> None:
    with pytest.raises(ConfigError, match="max_reach_m"):
        WalkerConfig(max_reach_m=0.0)
    with pytest.raises(ConfigError, match="servo_speed_scale"):
        Walker(get_robot("ers210").with_servo_speed_scale(0.0))
    with pytest.raises(ConfigError, match="unknown walker setting"):
        WalkerConfig.from_dict({"servo_speed_scale": 1.0})
    with pytest.raises(ConfigError, match="allowed"):
        Walker("aibo-ers7000")


def _seed_walker() -> Walker:
    return Walker(params=GaitParams(), config=WalkerConfig(schedule="seed"))


def test_seed_schedule_stands_on_all_feet_for_a_zero_request() -> None:
    walker = _seed_walker()
    assert walker.params.beta == 1.0 and walker.params.cycle_time_s == 1.5
    walker.request(velocity=(0.0, 0.0, 0.0))
    for _ in range(round(5.0 / DT)):
        out = walker.tick(DT)
    assert walker.counters.lift_offs == 0 and out.down.all()
    # Walking, then stopping again: β goes back to 1 and the legs stop lifting off.
    walker.request(velocity=(0.03, 0.0, 0.0))
    for _ in range(round(3.0 / DT)):
        walker.tick(DT)
    assert walker.params.beta == GaitParams().beta and walker.counters.lift_offs > 0
    walker.request(velocity=(0.0, 0.0, 0.0))
    for _ in range(round(2.0 / DT)):
        walker.tick(DT)
    lifted = walker.counters.lift_offs
    for _ in range(round(3.0 / DT)):
        out = walker.tick(DT)
    assert walker.params.beta == 1.0 and walker.counters.lift_offs == lifted and out.down.all()
    # Nor does the trunk sway when nothing lifts: it stands still over its feet.
    assert walker.params.sway_m == 0.0
    offsets = [walker.tick(DT).trunk_offset_b.copy() for _ in range(round(1.5 / DT))]
    np.testing.assert_allclose(offsets, 0.0, atol=1e-12)


def test_seed_schedule_lengthens_the_cycle_for_slow_requests() -> None:
    fastest = _seed_walker().max_velocity()
    cycles = []
    for fraction in (0.05, 0.3, 0.6, 1.0, 2.0):
        walker = _seed_walker()
        walker.request(velocity=(fraction * fastest[0], 0.0, 0.0))
        cycles.append(walker.params.cycle_time_s)
    assert cycles[0] == pytest.approx(1.5 - 0.3 * 0.05)
    assert cycles == sorted(cycles, reverse=True)  # faster requests, shorter cycles
    assert cycles[3] == pytest.approx(1.2) and cycles[4] == pytest.approx(1.2)
    # A turn counts by its turning rate, as the seed's "curvature".
    turning = _seed_walker()
    turning.request(velocity=(0.0, 0.0, 0.5 * fastest[2]))
    assert turning.params.cycle_time_s == pytest.approx(1.35)
    # The cycle changes by interpolation, as any set_params: no phase jump.
    walker = _seed_walker()
    walker.request(velocity=(fastest[0], 0.0, 0.0))
    assert walker.cycle_time_now() == pytest.approx(1.5)
    for _ in range(round(walker.config.param_transition_s / DT) + 1):
        walker.tick(DT)
    assert walker.cycle_time_now() == pytest.approx(1.2)


def test_seed_schedule_keeps_the_gait_parameters_set_by_set_params() -> None:
    walker = _seed_walker()
    walker.set_params(GaitParams(beta=0.8, step_height_m=0.02))
    assert walker.params.beta == 1.0 and walker.params.step_height_m == 0.02  # standing
    walker.request(velocity=(0.02, 0.0, 0.0))
    assert walker.params.beta == 0.8 and 1.2 < walker.params.cycle_time_s < 1.5
    with pytest.raises(ConfigError, match="walker schedule"):
        WalkerConfig(schedule="sometimes")
    with pytest.raises(ConfigError, match="schedule_cycle_time_s"):
        WalkerConfig(schedule_cycle_time_s=(1.5, 1.2))


@pytest.mark.parametrize(
    ("slow_s", "fast_s", "span_s"), [(2.0, 0.3, 0.1), (1.5, 0.4, 0.0), (2.5, 0.5, 0.2)]
)
@pytest.mark.parametrize("retarget", [False, True])
def test_a_cycle_time_drop_mid_swing_never_skips_a_lift_off(
    slow_s: float, fast_s: float, span_s: float, retarget: bool
) -> None:
    """The cycle time drops while a foot is in the air: that swing is re-timed so that the
    foot lands before its next lift-off (planned once at lift-off, it landed after it and its
    leg stood a whole cycle out)."""
    params = GaitParams.for_pattern("crawl", cycle_time_s=slow_s)
    config = WalkerConfig(param_transition_s=span_s, retarget_swing=retarget)
    for lifted in range(4):
        walker = Walker(params=params, config=config)
        walker.request(velocity=(0.02, 0.0, 0.0))
        for _ in range(round(2.5 / DT)):
            walker.tick(DT)
        while walker.last.down[lifted]:
            walker.tick(DT)
        for _ in range(3):
            walker.tick(DT)
        walker.set_params(params.replace(cycle_time_s=fast_s))
        if retarget:  # the swing in the air is re-planned at once
            assert walker.counters.replanned_swings == 1
        before = walker.last
        for _ in range(round((6 * fast_s + span_s) / DT)):
            out = walker.tick(DT)
            for i in range(4):
                wrapped = out.leg_phase[i] < before.leg_phase[i]
                assert not (wrapped and not before.down[i] and not out.down[i]), (
                    f"leg {i} crossed its lift-off in the air"
                )
                if wrapped:  # a new cycle: the leg lifts off as it starts
                    assert not out.down[i], f"leg {i} skipped a lift-off"
            before = out


@pytest.mark.parametrize("hold", [False, True])
def test_speed_up_after_change_keeps_the_old_gait_s_speed_until_the_change_is_through(
    hold: bool,
) -> None:
    from quadgait_env.presets import load_gait_presets

    presets = load_gait_presets()
    crawl, trot = presets["crawl"].params, presets["trot"].params
    walker = Walker(params=crawl, config=WalkerConfig(speed_up_after_change=hold))
    walker.request(velocity=(1.0, 0.0, 0.0))  # beyond both gaits: each walks its fastest
    for _ in range(250):
        walker.tick(0.008)
    crawl_speed = float(walker.target_twist()[0])
    walker.set_params(trot)
    trot_speed = float(walker.target_twist()[0]) if not hold else None
    changed = walker.t
    # The change lasts a cycle of the slower gait (the pattern) from its start.
    speeds = []
    while walker.t < changed + 1.5:
        walker.tick(0.008)
        speeds.append((walker.t - changed, float(walker.target_twist()[0])))
    final = speeds[-1][1]
    assert final > 1.5 * crawl_speed  # the trot walks faster
    if hold:
        during = [v for dt, v in speeds if dt < 1.2 - 0.008]
        assert max(during) == pytest.approx(crawl_speed, rel=1e-9)
        after = [v for dt, v in speeds if dt >= 1.2 + 0.008]
        assert min(after) == pytest.approx(final, rel=1e-9)
    else:
        assert trot_speed == pytest.approx(final, rel=1e-9)  # at once


def test_speed_up_after_change_is_a_boolean() -> None:
    with pytest.raises(ConfigError, match="speed_up_after_change must be True or False"):
        WalkerConfig(speed_up_after_change="yes")  # type: ignore[arg-type]


def _first_lift_offs(config: WalkerConfig, params: GaitParams, seconds: float) -> list[float]:
    """The time of each leg's first lift-off from a reset, the request full speed ahead."""
    walker = Walker(params=params, config=config)
    walker.request(velocity=(0.35, 0.0, 0.0))  # clamped to the gait's speed
    first = [math.inf] * 4
    for _ in range(round(seconds / DT)):
        out = walker.tick(DT)
        for i in range(4):
            if not out.down[i] and first[i] == math.inf:
                first[i] = out.t
    return first


def test_a_leg_due_in_the_air_at_a_reset_lifts_off_at_the_first_tick() -> None:
    # The seed's crawl starts with LF at phase 0, the start of its swing; the others stand in
    # their stance and lift off when their phase crosses into their next cycle.
    crawl = GaitParams.for_pattern("crawl", beta=0.75, cycle_time_s=1.2)
    lifted = _first_lift_offs(WalkerConfig(), crawl, 1.5)
    assert lifted[0] == pytest.approx(DT)
    # RF, LH, RH start at phases 0.5, 0.25, 0.75: their lift-offs 0.6, 0.9, 0.3 s later.
    np.testing.assert_allclose(lifted[1:], [0.6, 0.9, 0.3], atol=DT + 1e-9)
    before = _first_lift_offs(WalkerConfig(lift_at_reset=False), crawl, 1.5)
    assert before[0] == pytest.approx(1.2, abs=DT + 1e-9)  # a whole cycle late
    assert before[1:] == lifted[1:]
    # A leg past the first half of its air window at the reset waits for its next cycle.
    late = crawl.replace(phase_offsets=(0.85, 0.5, 0.75, 0.25))  # LF at phase 0.15 of 0.25
    assert _first_lift_offs(WalkerConfig(), late, 1.5)[0] == pytest.approx(1.02, abs=DT + 1e-9)
    # A trot's diagonal pair (LF, RH at phase 0) is due together: it waits for its next cycle,
    # the other pair lifting off first, half a cycle in, as without the setting.
    trot = GaitParams.for_pattern("trot", beta=0.5, cycle_time_s=0.4)
    paired = _first_lift_offs(WalkerConfig(), trot, 1.0)
    np.testing.assert_allclose(paired, [0.4, 0.2, 0.2, 0.4], atol=DT + 1e-9)
    assert paired == _first_lift_offs(WalkerConfig(lift_at_reset=False), trot, 1.0)
    # Standing on all feet (β = 1) nothing lifts.
    standing = crawl.replace(beta=1.0)
    assert _first_lift_offs(WalkerConfig(), standing, 0.5) == [math.inf] * 4
    with pytest.raises(ConfigError, match="lift_at_reset must be True or False"):
        WalkerConfig(lift_at_reset=1)  # type: ignore[arg-type]


def test_a_slow_trot_takes_its_first_step_within_first_step_s_of_a_reset() -> None:
    # β 0.6, 1.0 s: the pair due at the reset (LF, RH) waits for its next cycle either way; the
    # other pair used to stand until half a cycle in (0.5 s, as the fast trot above still does:
    # 0.2 s, first_step_s), now the clock starts 0.2 s short of its lift-off.
    trot = GaitParams.for_pattern("trot", beta=0.6, cycle_time_s=1.0)
    assert WalkerConfig().first_step_s == 0.2
    lifted = _first_lift_offs(WalkerConfig(), trot, 2.0)
    np.testing.assert_allclose(lifted, [0.7, 0.2, 0.2, 0.7], atol=DT + 1e-9)
    before = _first_lift_offs(WalkerConfig(first_step_s=10.0), trot, 2.0)
    np.testing.assert_allclose(before, [1.0, 0.5, 0.5, 1.0], atol=DT + 1e-9)
    # No leg stands longer from the reset than half a cycle and first_step_s.
    assert max(lifted) <= 0.5 * trot.cycle_time_s + 0.2 + DT
    walker = Walker(params=trot)
    assert walker.last.leg_phase.tolist() == pytest.approx([0.3, 0.8, 0.8, 0.3])
    assert WalkerConfig.for_robot("go1").first_step_s == 0.25
    # The crawl (one leg due, which lifts at once) and the fast trot start at phase 0.
    crawl = GaitParams.for_pattern("crawl", beta=0.75, cycle_time_s=1.2)
    assert start_phase(crawl.phase_offsets, 0.25, 1.2, 0.25) == 0.0
    assert start_phase(trot.phase_offsets, 0.4, 0.4, 0.25) == 0.0
    assert start_phase(trot.phase_offsets, 0.4, 1.0, 0.25) == pytest.approx(0.25)
    for bad in (0.0, -1.0, 11.0):
        with pytest.raises(ConfigError, match="first_step_s"):
            WalkerConfig(first_step_s=bad)


def test_slow_trots_start_at_full_speed_without_falling() -> None:
    # Before first_step_s a β 0.6 trot of 1.0 s fell in every one of 20 starts at full speed
    # (`benchmarks/trot_starts.py`): its feet dragged behind for half a cycle on all fours.
    for seed in (0, 1):
        env = gym.make(
            "QuadGait-Speed-v0",
            preset="trot",
            gait_overrides={"beta": 0.6, "cycle_time_s": 1.0},
            max_episode_steps=94,
        )
        env.reset(seed=seed)
        done, fell = False, False
        while not done:
            _, _, terminated, truncated, info = env.step(np.zeros(env.action_space.shape))
            fell |= bool(info["fell"])
            done = terminated or truncated
        env.close()
        assert not fell


def test_a_fast_start_keeps_the_stance_feet_nearer_their_usual_reach() -> None:
    # crawl_fast at full speed from a reset. Every foot starts at neutral, so a leg starting its
    # stance walks a whole stance behind it (LH, 0.9 s); with LF's swing missed, LF stood from
    # neutral until its first lift-off a cycle later (1.2 s), farther still.
    crawl_fast = GaitParams.for_pattern("crawl", beta=0.75, cycle_time_s=1.2)

    def farthest_behind(config: WalkerConfig) -> tuple[float, float]:
        """(the first 2 s, the 4 s after): the farthest a stance foot is behind neutral, m."""
        walker = Walker(params=crawl_fast, config=config)
        neutral_x = walker.params.neutral_b()[:, 0]
        walker.request(velocity=(0.35, 0.0, 0.0))
        worst = []
        for _ in range(round(6.0 / DT)):
            out = walker.tick(DT)
            worst.append(float((neutral_x - out.feet_b[:, 0])[out.down].max(initial=0.0)))
        start = round(2.0 / DT)
        return max(worst[:start]), max(worst[start:])

    margin = {"swing_speed_margin": 1.2}
    start, steady = farthest_behind(WalkerConfig(**margin))
    missed, steady_before = farthest_behind(WalkerConfig(**margin, lift_at_reset=False))
    assert steady == steady_before  # the same walk once started
    assert start < 1.9 * steady and missed > 2.4 * steady


def test_a_gait_s_walker_settings_switch_while_walking() -> None:
    """`Walker.set_settings`: a wider swing margin lets the gait walk faster at once (the request
    re-planned, C¹), the held air path shapes the next lift-offs, a reset keeps the settings,
    and a setting that does not belong to a gait raises, named."""
    from quadgait_env.presets import load_gait_presets

    record = load_gait_presets()["record_trot"]
    walker = Walker(params=record.params, config=WalkerConfig(swing_speed_margin=0.8))
    walker.request(velocity=(1.0, 0.0, 0.0))  # beyond the gait: it walks its fastest
    for _ in range(100):
        walker.tick(DT)
    narrow = float(walker.target_twist()[0])
    assert narrow == pytest.approx(float(walker.max_velocity()[0]), rel=1e-9)
    before, stitches = walker.planned_state(1), walker.counters.stitches
    held = walker.config.updated({"swing_speed_margin": 1.185, "air_path": "held"})
    walker.set_settings(held)
    assert walker.config == held
    assert float(np.max(np.abs(walker.planned_state(1) - before))) < 1e-12
    assert walker.counters.stitches == stitches + 1
    wide = float(walker.target_twist()[0])
    assert wide == pytest.approx(float(walker.max_velocity()[0]), rel=1e-9)
    assert wide > 1.3 * narrow
    # Swings in the air keep their profile; those lifting off from now on are the held
    # profile's four pieces (the seed's: two). A swing of this trot lasts 0.15 s.
    pieces: list[set[int]] = [set(), set()]
    for k in range(60):
        walker.tick(DT)
        pieces[k >= 20] |= {len(p.pieces) for p in walker.legs_snapshot().air if p is not None}
    assert pieces == [{2, 4}, {4}]
    walker.reset()
    assert walker.config == held
    walker.set_settings(held)  # the same settings: nothing happens
    assert walker.counters.stitches == 0
    with pytest.raises(ConfigError, match=r"these differ too: \['max_reach_m'\]"):
        walker.set_settings(held.updated({"max_reach_m": 0.05, "air_path": "seed"}))
    assert walker.config == held


def test_slow_down_before_change_holds_a_slower_gait_back_until_the_path_has_slowed() -> None:
    """`WalkerConfig.slow_down_before_change`: a change to a gait that cannot walk the planned
    twist waits (`pending_params`) while the gait in force walks the body path down to the new
    gait's speed, C¹; it is made, with its walker settings, at the first tick the new gait walks
    the planned twist. Without the setting the change is made at once; a change back to the
    gait in force drops the one held back; a walkable change is made at once."""
    from quadgait_env.presets import load_gait_presets

    presets = load_gait_presets()
    record, trot = presets["record_trot"], presets["trot"]
    slow = WalkerConfig(slow_down_before_change=True)
    fast = slow.updated({k: getattr(record.walker, k) for k in ("swing_speed_margin", "air_path")})

    def walking_fast(config: WalkerConfig) -> Walker:
        walker = Walker(params=record.params, config=config)
        walker.request(velocity=(1.0, 0.0, 0.0))  # beyond the record: it walks its fastest
        for _ in range(300):
            walker.tick(DT)
        return walker

    # The trot's fastest straight walk on its own settings.
    trot_max = float(Walker(params=trot.params, config=slow).max_velocity()[0])
    walker = walking_fast(fast)
    record_max = float(walker.planned_velocity()[0])
    assert record_max > 2.0 * trot_max  # (0.25 m/s against about 0.1)
    before = walker.planned_state(1)
    walker.set_params(trot.params, slow)
    assert walker.pending_params == trot.params
    assert walker.params == record.params and walker.config == fast  # the record walks on
    assert float(np.max(np.abs(walker.planned_state(1) - before))) < 1e-12
    assert float(walker.target_twist()[0]) == pytest.approx(trot_max, rel=1e-9)
    walker.set_params(trot.params, slow)  # the same change again: it still waits
    assert walker.pending_params == trot.params
    speeds = [float(walker.planned_velocity()[0])]
    for _ in range(400):
        walker.tick(DT)
        if walker.pending_params is None:
            break
        speeds.append(float(walker.planned_velocity()[0]))
        assert walker.params == record.params
    assert walker.pending_params is None, "the change never came"
    assert walker.params == trot.params and walker.config == slow
    assert float(walker.planned_velocity()[0]) <= trot_max * (1.0 + 1e-9)
    assert speeds[-1] > trot_max  # the tick before, it could not walk the path yet
    assert all(b <= a + 1e-12 for a, b in itertools.pairwise(speeds))
    assert 0.1 < DT * len(speeds) < 2.0

    # Without the setting: the trot at once.
    walker = walking_fast(fast.updated({"slow_down_before_change": False}))
    walker.set_params(trot.params, WalkerConfig())
    assert walker.pending_params is None and walker.params == trot.params

    # Back to the gait in force: the change held back is dropped, the record's speed again.
    walker = walking_fast(fast)
    walker.set_params(trot.params, slow)
    for _ in range(5):
        walker.tick(DT)
    walker.set_params(record.params, fast)
    assert walker.pending_params is None and walker.params == record.params
    assert float(walker.target_twist()[0]) == pytest.approx(record_max, rel=1e-9)
    walker.reset()  # a reset drops a change held back too
    walker.request(velocity=(1.0, 0.0, 0.0))
    for _ in range(300):
        walker.tick(DT)
    walker.set_params(trot.params, slow)
    walker.reset()
    assert walker.pending_params is None and walker.params == record.params

    # A gait that walks the planned twist: at once.
    walker = Walker(params=record.params, config=fast)
    walker.request(velocity=(0.5 * trot_max, 0.0, 0.0))
    for _ in range(300):
        walker.tick(DT)
    walker.set_params(trot.params, slow)
    assert walker.pending_params is None and walker.params == trot.params
    with pytest.raises(ConfigError, match=r"these differ too: \['max_reach_m'\]"):
        walker.set_params(record.params, fast.updated({"max_reach_m": 0.05}))
    assert walker.params == trot.params and walker.config == slow

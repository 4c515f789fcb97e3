"""The compiled steady tick (`gait.steady_tick`, `gait._steady_kernel`) against the walker's
interpreted tick: the same outputs to the last bit, and nothing changed on an event tick."""

from __future__ import annotations

import dataclasses

import gymnasium as gym
import numpy as np
import pytest

import quadgait_env  # noqa: F401  (registers the ids)
from quadgait_env.errors import QuadGaitError
from quadgait_env.gait._kernel import OUT_SIZE
from quadgait_env.gait._steady_kernel import PLAN, PLAN_SIZE, steady_tick
from quadgait_env.gait.body_path import BodyPathLimits, PathOrder
from quadgait_env.gait.params import GAIT_PATTERNS
from quadgait_env.gait.program import ProgramPlayer, walker_program
from quadgait_env.gait.steady_tick import SteadyPlan, interpreted_ticks
from quadgait_env.gait.walker import Walker, WalkerOutput
from quadgait_env.presets import load_gait_presets

DT = 0.008


def _assert_same(a: WalkerOutput, b: WalkerOutput, k: int) -> None:
    for name, x, y in zip(a._fields, a, b, strict=True):
        same = x == y if isinstance(x, float | tuple) else np.array_equal(x, y)
        assert same, f"tick {k}: {name} differs: {x} vs {y}"


CASES = {
    "crawl": ("ers210", "crawl", {}),
    "trot": ("ers210", "trot", {}),
    "record_trot": ("ers210", "record_trot", {}),
    "record_crawl (held air path)": ("ers210", "record_crawl", {}),
    "quintic path, ball feet": (
        "ers210",
        "crawl",
        {"path": BodyPathLimits(order=PathOrder.QUINTIC), "ball_foot_rolling": True},
    ),
    "seed schedule": ("ers210", "crawl_seed", {"schedule": "seed"}),
    "changes interpolated and held back": (
        "ers210",
        "trot",
        {"speed_up_after_change": True, "slow_down_before_change": True},
    ),
    "within the servos": ("ers210", "trot", {"lift_servo_share": 0.5, "land_at_servos": True}),
    "go1 trot": ("go1", "trot", {}),
}


@pytest.mark.parametrize("case", list(CASES))
def test_the_steady_tick_is_the_interpreted_tick_to_the_last_bit(case: str) -> None:
    robot, preset_name, changes = CASES[case]
    preset = load_gait_presets(robot)[preset_name]
    config = dataclasses.replace(preset.walker, **changes)
    fast = Walker(robot, preset.params, config)
    slow = Walker(robot, preset.params, config)
    rng = np.random.default_rng(7)
    # The transition program of the robot's crawl (its gait changes: crawl, trot, β, cycle).
    crawl = Walker(robot, load_gait_presets(robot)["crawl"].params, config)
    tour, program = walker_program(crawl, rng, program_s=15.0, tour_s=10.0)
    players = ProgramPlayer(tour + program), ProgramPlayer(tour + program)
    steady = 0
    patterns = list(GAIT_PATTERNS)
    for k in range(int(25.0 / DT)):
        for walker, player in zip((fast, slow), players, strict=True):
            player(walker)
        if k % 400 == 399:  # a pattern change now and then, both walkers alike
            pattern = GAIT_PATTERNS[patterns[k // 400 % len(patterns)]]
            params = fast.base_params.replace(phase_offsets=pattern)
            fast.set_params(params)
            slow.set_params(params)
        valid = fast._steady.valid
        a = fast.tick(DT)
        with interpreted_ticks():
            b = slow.tick(DT)
        steady += valid and fast._steady.valid
        _assert_same(a, b, k)
    assert fast.counters == slow.counters
    # Most ticks run compiled: a lift-off, landing or request re-packs the plan.
    assert steady > 0.6 * int(25.0 / DT)


def test_a_tick_with_an_event_changes_nothing() -> None:
    walker = Walker()
    walker.request(velocity=(0.05, 0.0, 0.0))
    events = 0
    for _ in range(400):
        plan = walker._steady
        plan.invalidate()
        parts = (walker._sway, walker._height, walker._pitch, walker._path, walker._legs)
        assert plan.pack(walker._clock, *parts, walker._changes)
        legs, clock = walker._legs, walker._clock
        q, step_max, limit, roll = walker._targets.kernel_state(DT)
        # The kernel's in-place arguments, as copies: the walker ticks on untouched below.
        state = [plan.array.copy(), legs.feet_w.copy(), q.copy(), legs.down_before.copy()]
        before = [x.copy() for x in state]
        done, *_ = steady_tick(
            state[0],
            walker.t + DT,
            clock.t,
            clock.phase,
            state[1],
            walker._leg_constants,
            state[2],
            step_max,
            limit,
            np.empty(OUT_SIZE),
            roll,
            state[3],
            legs.down_now.copy(),
        )
        if not done:
            events += 1
            for x, y in zip(before, state, strict=True):
                np.testing.assert_array_equal(x, y)
        walker.tick(DT)
    # The crawl lifts a leg every 0.3 s and lands one as often: events were met.
    assert events >= 10


def test_a_change_held_back_is_left_to_the_interpreted_tick() -> None:
    preset = load_gait_presets()["record_trot"]
    config = dataclasses.replace(preset.walker, slow_down_before_change=True)
    walker = Walker(params=preset.params, config=config)
    walker.request(velocity=(0.3, 0.0, 0.0))
    for _ in range(200):
        walker.tick(DT)
    walker.set_params(load_gait_presets()["crawl"].params)
    assert walker.pending_params is not None
    walker.tick(DT)
    assert not walker._steady.valid
    assert walker._steady.array.shape == (PLAN_SIZE,)


def test_interpreted_ticks_step_the_env_as_the_steady_tick_does() -> None:
    """`interpreted_ticks`: inside it no walker tick runs compiled, the env's observations and
    rewards are the same to the bit, and on leaving it (an error too) the steady tick is back."""
    rng = np.random.default_rng(3)
    actions = [rng.uniform(-1, 1, 6).astype(np.float32) for _ in range(30)]

    def rollout() -> tuple[list[np.ndarray], list[float], bool]:
        env = gym.make("QuadGait-Speed-v0", action_mode="gait")
        steady = env.unwrapped.walker._steady  # type: ignore[attr-defined]
        obs, _ = env.reset(seed=5)
        seen, rewards, packed = [obs], [], False
        for k, a in enumerate(actions):
            obs, reward, *_ = env.step(a if k % 3 else np.zeros(6, np.float32))
            seen.append(obs)
            rewards.append(reward)
            packed = packed or steady.valid
        env.close()
        return seen, rewards, packed

    compiled = rollout()
    with interpreted_ticks():
        interpreted = rollout()
    assert compiled[2] and not interpreted[2]
    for a, b in zip(compiled[0], interpreted[0], strict=True):
        np.testing.assert_array_equal(a, b)
    assert compiled[1] == interpreted[1]
    assert rollout()[2]
    with pytest.raises(ZeroDivisionError), interpreted_ticks():
        1 / 0  # noqa: B018
    assert SteadyPlan.compiled


def test_a_plan_valid_before_interpreted_ticks_is_not_used_after_them() -> None:
    """Ticks interpreted with a plan still valid (`interpreted_ticks` entered between two
    steady ticks) move the walker on: after them the plan is not valid (it is packed afresh),
    and the walker ticks on as one never compiled."""
    fast, slow = Walker(), Walker()
    for walker in (fast, slow):
        walker.request(velocity=(0.05, 0.0, 0.2))
    for k in range(600):
        if k % 50 < 40:
            a = fast.tick(DT)
            with interpreted_ticks():
                b = slow.tick(DT)
        else:
            with interpreted_ticks():
                a, b = fast.tick(DT), slow.tick(DT)
            assert not fast._steady.valid
        _assert_same(a, b, k)


def test_the_plan_holds_each_part_where_its_layout_says() -> None:
    """`SteadyPlan.pack` writes each part of the walker at its `PLAN` field."""
    walker = Walker()
    walker.request(velocity=(0.05, 0.0, 0.3))
    walker.set_params(walker.params.replace(beta=0.8, body_height_m=0.11))
    while walker._legs.all_down():
        walker.tick(DT)
    walker._steady.invalidate()
    parts = (walker._sway, walker._height, walker._pitch, walker._path, walker._legs)
    assert walker._steady.pack(walker._clock, *parts, walker._changes)
    plan = walker._steady.array

    def at(field: str, n: int) -> list[float]:
        return plan[PLAN[field] : PLAN[field] + n].tolist()

    assert at("cycle", 4) == list(walker._clock.cycle_time.state())
    assert at("offsets", 4) == list(walker._clock.offsets[0].state())
    assert at("height", 5) == list(walker._height.state())
    assert at("pitch", 5) == list(walker._pitch.state())
    assert at("sway_settled", 1 + 5 + 5 + 20 + 8) == walker._sway.state()
    assert at("tail", 7) == list(walker._path.tail_state())
    segment = walker._path.segment
    assert segment is not None and at("segment", 3) == [1.0, segment.t0, segment.duration]
    rows, _ = segment.rows(0)
    assert at("segment_rows0", 3 * len(rows)) == [v for row in rows for v in row]
    cycle, lift_t, air = walker._legs.machines()
    i = next(k for k, path in enumerate(air) if path is not None)
    leg = PLAN["legs"] + i * PLAN["leg_stride"]
    route = air[i]
    assert route is not None
    assert plan[leg : leg + 5].tolist() == [
        0.0,
        float(cycle[i]),
        lift_t[i],
        route.duration_s,
        float(len(route.segments)),
    ]
    assert at("swing", 4) == walker._legs.swing_fractions
    assert PLAN["swing"] + 4 == PLAN_SIZE


@pytest.mark.parametrize("case", ["crawl", "record_crawl (held air path)", "seed schedule"])
def test_steady_ticks_run_many_ticks_as_tick_runs_them_one_by_one(case: str) -> None:
    """`Walker.steady_ticks` (the control loop's batch): row by row the targets of ticks
    interpreted one by one, the last output theirs, stopping before each event (the tick then
    `tick`'s); the walker after them ticks on as the other."""
    robot, preset_name, changes = CASES[case]
    preset = load_gait_presets(robot)[preset_name]
    config = dataclasses.replace(preset.walker, **changes)
    fast, slow = Walker(robot, preset.params, config), Walker(robot, preset.params, config)
    crawl = Walker(robot, load_gait_presets(robot)["crawl"].params, config)
    tour, program = walker_program(crawl, np.random.default_rng(3), program_s=8.0, tour_s=6.0)
    players = ProgramPlayer(tour + program), ProgramPlayer(tour + program)
    rng = np.random.default_rng(4)
    batched = stopped = k = 0
    while k < int(14.0 / DT):
        for walker, player in zip((fast, slow), players, strict=True):
            player(walker)  # (both at the same time: events are fed between batches)
        n = int(rng.integers(1, 9))
        targets = fast.steady_ticks(DT, n)
        assert targets.shape[1:] == (12,) and len(targets) <= n
        with interpreted_ticks():
            for row in targets:
                np.testing.assert_array_equal(row, slow.tick(DT).joint_targets)
        if len(targets):
            _assert_same(fast.last, slow.last, k)
            batched += len(targets)
        if len(targets) < n:  # the next tick has an event: the interpreted tick runs it
            stopped += 1
            a = fast.tick(DT)
            with interpreted_ticks():
                _assert_same(a, slow.tick(DT), k)
            assert not fast._steady.valid
        k += len(targets) + (len(targets) < n)
        assert fast.t == slow.t
    assert fast.counters == slow.counters
    assert batched > 0.6 * k and stopped > 20


def test_steady_ticks_refuse_a_bad_tick_or_count() -> None:
    walker = Walker()
    for dt, n in ((0.0, 1), (float("nan"), 1), (DT, 0), (DT, 1.5), (DT, True)):
        with pytest.raises(QuadGaitError, match=r"dt must be|n must be"):
            walker.steady_ticks(dt, n)  # type: ignore[arg-type]
    assert walker.t == 0.0


def test_after_a_batch_stops_before_an_event_the_next_tick_is_interpreted_at_once() -> None:
    """A batch that stops before an event leaves the plan invalid and declines a pack at that
    clock time (the tick's kernel call would only bail again); once the walker has ticked on,
    or anything invalidated the plan, it packs again."""

    def pack(walker: Walker) -> bool:
        parts = (walker._clock, walker._sway, walker._height, walker._pitch, walker._path)
        return walker._steady.pack(*parts, walker._legs, walker._changes)

    walker = Walker()
    walker.request(velocity=(0.05, 0.0, 0.0))
    stops = 0
    for _ in range(300):
        if len(walker.steady_ticks(DT, 8)) < 8:
            stops += 1
            assert not walker._steady.valid and not pack(walker)
            walker.tick(DT)  # (the event tick, interpreted)
            assert pack(walker)
    assert stops > 20
    while len(walker.steady_ticks(DT, 8)) == 8:
        pass
    walker._steady.invalidate()  # (as a request, gait change or reset does)
    assert pack(walker)

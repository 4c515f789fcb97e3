"""The stitched body path: C¹ (C²) at every stitch, whatever the timing."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from quadgait_env.errors import ConfigError, QuadGaitError
from quadgait_env.gait.body_path import BodyPath, BodyPathLimits, PathOrder, arc_state

TICK = 0.008
JUMP_TOL = 1e-9


def _run_program(path: BodyPath, times: list[float], twists: np.ndarray) -> tuple[float, ...]:
    """Stitches ``twists`` at ``times``; returns the largest jumps in value, slope, curvature."""
    worst = [0.0, 0.0, 0.0]
    for t, twist in zip(times, twists, strict=True):
        before = [path.evaluate(t, nu) for nu in range(3)]
        path.request_velocity(t, twist)
        after = [path.evaluate(t, nu) for nu in range(3)]
        for nu in range(3):
            worst[nu] = max(worst[nu], float(np.max(np.abs(after[nu] - before[nu]))))
    return tuple(worst)


def _times(rng: np.random.Generator, n: int) -> list[float]:
    """Random stitch times: a stretch at every tick, mid-segment ones, repeats, segment ends."""
    t, out = 0.0, []
    while len(out) < n:
        kind = rng.integers(4)
        if kind == 0:  # every tick for a stretch
            for _ in range(int(rng.integers(5, 40))):
                t += TICK
                out.append(t)
        elif kind == 1:  # twice at the same time
            out.append(t)
        else:
            t += float(rng.uniform(0.0, 0.5))
            out.append(t)
    return out[:n]


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), order=st.sampled_from(list(PathOrder)))
def test_thousand_random_stitches_are_continuous(seed: int, order: PathOrder) -> None:
    rng = np.random.default_rng(seed)
    path = BodyPath(BodyPathLimits(order=order))
    times = _times(rng, 1000)
    twists = rng.uniform(-1, 1, size=(1000, 3)) * np.array([0.4, 0.3, 2.5])
    jump_p, jump_v, jump_a = _run_program(path, times, twists)
    assert path.stitch_count == 1000
    assert jump_p < JUMP_TOL
    assert jump_v < JUMP_TOL
    if order is PathOrder.QUINTIC:
        assert jump_a < JUMP_TOL


def test_stitch_at_the_very_end_of_a_segment() -> None:
    for order in PathOrder:
        path = BodyPath(BodyPathLimits(order=order))
        report = path.request_velocity(0.0, (0.2, 0.0, 0.5))
        end = report.duration_s
        jumps = _run_program(path, [end, end, end + 1e-12], np.array([[0.0, 0.1, -0.5]] * 3))
        assert max(jumps[:2]) < JUMP_TOL
        if order is PathOrder.QUINTIC:
            assert jumps[2] < JUMP_TOL


def test_cubic_path_is_only_c1_so_the_quintic_is_needed_for_c2() -> None:
    path = BodyPath()
    path.request_velocity(0.0, (0.2, 0.0, 0.0))
    jumps = _run_program(path, [0.05], np.array([[-0.2, 0.0, 0.0]]))
    assert jumps[2] > 0.1


def test_settles_on_the_exact_arc_of_the_request() -> None:
    path = BodyPath()
    twist = np.array([0.1, 0.02, 0.8])
    report = path.request_velocity(0.0, twist)
    t_end = report.duration_s
    start = path.evaluate(t_end)
    for tau in (0.3, 1.0, 5.0):
        np.testing.assert_allclose(
            path.evaluate(t_end + tau), arc_state(start, twist, tau), atol=1e-12
        )
        np.testing.assert_allclose(path.state(t_end + tau).velocity_b, twist, atol=1e-12)


def test_velocity_ramp_has_no_overshoot() -> None:
    path = BodyPath()
    report = path.request_velocity(0.0, (0.3, 0.0, 0.0))
    speeds = [path.evaluate(t, 1)[0] for t in np.linspace(0.0, report.duration_s, 50)]
    assert np.all(np.diff(speeds) >= -1e-12)
    assert max(speeds) <= 0.3 + 1e-12
    # The transition honours the acceleration limit.
    assert report.duration_s == pytest.approx(0.3 / path.limits.max_acceleration[0])


def test_predicts_future_pose() -> None:
    path = BodyPath()
    path.request_velocity(0.0, (0.1, 0.0, 0.0))
    # Linear ramp to 0.1 m/s over T, then constant: x(t) = 0.1 (t - T / 2).
    T = path.segment.duration if path.segment else 0.0
    assert path.evaluate(3.0)[0] == pytest.approx(0.1 * (3.0 - T / 2.0), abs=1e-12)


def test_velocity_clamp_is_reported() -> None:
    path = BodyPath(BodyPathLimits(max_velocity=(0.1, 0.05, 1.0)))
    report = path.request_velocity(0.0, (1.0, -1.0, 0.5))
    assert report.clamped
    # Scaled as a whole (the arc is kept) until every component is within its limit.
    np.testing.assert_allclose(report.velocity_b, [0.05, -0.05, 0.025], atol=1e-15)
    assert path.clamp_count == 1
    report = path.request_velocity(0.1, (0.05, 0.0, 0.0))
    assert not report.clamped and path.clamp_count == 1


def test_pose_request_reaches_the_pose_and_stops() -> None:
    for order in PathOrder:
        path = BodyPath(BodyPathLimits(order=order))
        path.request_velocity(0.0, (0.1, 0.0, 0.3))
        report = path.request_pose(0.4, (0.3, 0.1, 7.0), duration_s=3.0)
        assert not report.clamped
        end = 0.4 + report.duration_s
        pose = path.evaluate(end)
        np.testing.assert_allclose(pose[:2], [0.3, 0.1], atol=1e-12)
        assert math.remainder(pose[2] - 7.0, 2 * math.pi) == pytest.approx(0.0, abs=1e-12)
        np.testing.assert_allclose(path.evaluate(end + 2.0), pose, atol=1e-12)


def test_too_fast_pose_request_is_stretched_and_reported() -> None:
    path = BodyPath(BodyPathLimits(max_velocity=(0.1, 0.1, 1.0)))
    report = path.request_pose(0.0, (1.0, 0.0, 0.0), duration_s=0.5)
    assert report.clamped
    assert report.duration_s == pytest.approx(15.0)
    speeds = [abs(path.evaluate(t, 1)[0]) for t in np.linspace(0, report.duration_s, 101)]
    assert max(speeds) <= 0.1 + 1e-12


def test_bad_requests_raise_and_leave_the_path_unchanged() -> None:
    path = BodyPath()
    path.request_velocity(0.0, (0.1, 0.0, 0.0))
    before = path.evaluate(1.0).copy(), path.stitch_count
    for bad in ((np.nan, 0.0, 0.0), (0.0, np.inf, 0.0), (0.1, 0.0)):
        with pytest.raises(QuadGaitError):
            path.request_velocity(0.5, bad)
    with pytest.raises(QuadGaitError, match="earlier"):
        path.request_velocity(-1.0, (0.0, 0.0, 0.0))
    with pytest.raises(QuadGaitError, match="duration_s"):
        path.request_pose(0.5, (0.0, 0.0, 0.0), duration_s=0.0)
    np.testing.assert_array_equal(path.evaluate(1.0), before[0])
    assert path.stitch_count == before[1]


def test_bad_limits_raise() -> None:
    with pytest.raises(ConfigError, match="max_velocity"):
        BodyPathLimits(max_velocity=(0.1, -0.1, 1.0))
    with pytest.raises(ConfigError, match="allowed"):
        BodyPathLimits(order="septic")  # type: ignore[arg-type]

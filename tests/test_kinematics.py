"""Closed-form leg kinematics: round trips, clamping, Jacobian."""

from __future__ import annotations

import numpy as np
import pytest

from quadgait_env.constants import LEGS
from quadgait_env.errors import QuadGaitError
from quadgait_env.gait.kinematics import LegKinematics

KIN = LegKinematics("ers210")


def _branch_angles(rng: np.random.Generator, n: int) -> np.ndarray:
    """Random joint angles inside the limits on the IK's branch (knee bent past alignment,
    elevator below the leg-plane singularity)."""
    q = np.empty((n, 4, 3))
    q[..., 0] = rng.uniform(np.radians(-100), np.radians(100), size=(n, 4))
    q[..., 1] = rng.uniform(KIN.q_lower[:, 1], np.radians(70), size=(n, 4))
    q[..., 2] = rng.uniform(KIN.knee_branch_lower, np.radians(135), size=(n, 4))
    return q


def test_fk_of_zero_angles_is_the_sum_of_the_link_vectors() -> None:
    r = KIN.robot
    np.testing.assert_allclose(KIN.forward(np.zeros((4, 3))), r.shoulder_b + r.upper_b + r.lower_b)
    # Left-front leg from the spec, in mm.
    np.testing.assert_allclose(KIN.forward(np.zeros((4, 3)))[0] * 1e3, [53.42, 59.70, -130.0])


def test_right_legs_mirror_the_left() -> None:
    rng = np.random.default_rng(0)
    q = _branch_angles(rng, 100)
    q[:, 1] = q[:, 0]
    q[:, 3] = q[:, 2]
    p = KIN.forward(q)
    np.testing.assert_allclose(p[:, 1], p[:, 0] * [1, -1, 1], atol=1e-15)
    np.testing.assert_allclose(p[:, 3], p[:, 2] * [1, -1, 1], atol=1e-15)


def test_spec_sign_conventions() -> None:
    q = np.zeros((4, 3))
    q[:, 0] = 0.3  # rotator: front legs swing forward, hind legs (Ry(+r)) backward
    dx = KIN.forward(q)[:, 0] - KIN.forward(np.zeros((4, 3)))[:, 0]
    assert dx[LEGS.index("LF")] > 0 and dx[LEGS.index("LH")] < 0
    q = np.zeros((4, 3))
    q[:, 1] = 0.3  # elevator positive = leg out on every leg
    dy = KIN.forward(q)[:, 1] - KIN.forward(np.zeros((4, 3)))[:, 1]
    assert np.all(dy * np.sign(KIN.robot.mirror[:, 1]) > 0)


def test_fk_ik_round_trip_on_ten_thousand_targets_per_leg() -> None:
    rng = np.random.default_rng(7)
    q = _branch_angles(rng, 10_000)
    p = KIN.forward(q)
    res = KIN.inverse(p)
    assert not res.clamped.any()
    assert np.max(np.abs(KIN.forward(res.q) - p)) < 1e-9
    assert np.max(np.abs(res.q - q)) < 1e-8


def test_unreachable_targets_are_clamped_flagged_and_finite() -> None:
    rng = np.random.default_rng(3)
    p = rng.normal(scale=0.5, size=(2000, 4, 3))
    p[:10] = 0.0  # some exactly at the origin
    p[10:20] = KIN.robot.shoulder_b  # and exactly at the shoulders
    res = KIN.inverse(p)
    assert np.isfinite(res.q).all()
    assert np.all(res.q >= KIN.q_lower - 1e-12) and np.all(res.q <= KIN.q_upper + 1e-12)
    far = np.linalg.norm(p - KIN.robot.shoulder_b, axis=-1) > KIN.reach_max + 1e-6
    assert res.clamped[far].all()
    # Too far straight below the shoulder: the leg reaches as far as it can, straight down.
    target = KIN.robot.shoulder_b + np.array([0.0, 0.0, -1.0])
    reached = KIN.forward(KIN.inverse(target).q)
    np.testing.assert_allclose(
        np.linalg.norm(reached - KIN.robot.shoulder_b, axis=-1), KIN.reach_max, rtol=1e-9
    )


def test_reachable_flag_agrees_with_round_trip() -> None:
    rng = np.random.default_rng(5)
    p = KIN.forward(_branch_angles(rng, 200))
    assert KIN.reachable(p).all()
    assert not KIN.reachable(p * 3.0).any()


def test_jacobian_matches_finite_differences() -> None:
    rng = np.random.default_rng(11)
    q = _branch_angles(rng, 50)
    J = KIN.jacobian(q)
    h = 1e-6
    for j in range(3):
        dq = np.zeros_like(q)
        dq[..., j] = h
        fd = (KIN.forward(q + dq) - KIN.forward(q - dq)) / (2 * h)
        np.testing.assert_allclose(J[..., j], fd, atol=1e-9)


def test_bad_shapes_and_values_raise() -> None:
    with pytest.raises(QuadGaitError, match=r"\(\.\.\., 4, 3\)"):
        KIN.inverse(np.zeros((3, 3)))
    with pytest.raises(QuadGaitError, match="finite"):
        KIN.forward(np.full((4, 3), np.nan))
    with pytest.raises(QuadGaitError, match="allowed"):
        LegKinematics("ers7000")


def test_compiled_tick_kernel_ik_equals_the_array_ik() -> None:
    from quadgait_env.gait._kernel import OUT, OUT_SIZE, pack_leg_constants, tick_kernel

    rng = np.random.default_rng(9)
    reachable = KIN.forward(_branch_angles(rng, 300))
    wild = rng.normal(scale=0.15, size=(300, 4, 3))
    out, prev = np.empty(OUT_SIZE), np.zeros(12)
    for targets in (reachable, wild):
        res = KIN.inverse(targets)
        for n in range(len(targets)):
            # Identity body pose, no shift, height or pitch: the kernel's feet_b are its input.
            clamped, limited, finite = tick_kernel(
                targets[n], (0.0,) * 6, 0.0, 0.0, 0.0, 0.0, (0.0,) * 4,
                pack_leg_constants(KIN), prev, np.zeros(12), False, out,
            )  # fmt: skip
            assert finite and limited == 0
            np.testing.assert_allclose(
                out[OUT["feet_b"]], targets[n].reshape(-1), rtol=0, atol=1e-15
            )
            np.testing.assert_allclose(
                out[OUT["joint_targets"]], res.q[n].reshape(-1), rtol=0, atol=1e-12
            )
            assert clamped == int(res.clamped[n].sum())


def test_compiled_stance_rates_are_the_inverse_jacobian_or_the_clamped_ik_derivative() -> None:
    from quadgait_env.gait._kernel import pack_leg_constants, stance_rates_kernel

    rng = np.random.default_rng(11)
    consts = pack_leg_constants(KIN)
    directions = np.array([[0.9, 0.0], [0.0, 1.0], [0.2, 0.0]])
    out = np.empty((4, 3, 2))
    reachable = KIN.forward(_branch_angles(rng, 200))
    for targets in reachable:
        res = KIN.inverse(targets)
        if res.clamped.any() or np.linalg.cond(KIN.jacobian(res.q)).max() > 1e6:
            continue
        assert stance_rates_kernel(targets, directions, consts, out) == 0
        expected = np.linalg.solve(KIN.jacobian(res.q), np.broadcast_to(directions, (4, 3, 2)))
        np.testing.assert_allclose(out, expected, rtol=1e-9, atol=1e-9)
    # Out of reach: the derivative of the clamped IK, as central differences of the array IK.
    far = KIN.forward(_branch_angles(rng, 50)) * 1.6
    h = 1e-6
    for targets in far:
        clamped = KIN.inverse(targets).clamped
        assert stance_rates_kernel(targets, directions, consts, out) == int(clamped.sum())
        for j in range(2):
            step = h * directions[:, j]
            fd = (KIN.inverse(targets + step).q - KIN.inverse(targets - step).q) / (2 * h)
            np.testing.assert_allclose(out[clamped, :, j], fd[clamped], rtol=1e-6, atol=1e-6)

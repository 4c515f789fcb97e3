"""Closed-form leg kinematics: round trips, clamping, Jacobian."""

from __future__ import annotations

import numpy as np
import pytest

from quadgait_env.constants import LEGS
from quadgait_env.errors import QuadGaitError
from quadgait_env.gait.kinematics import LegKinematics

KIN = LegKinematics("ers210")
GO1 = LegKinematics("go1")
BOTH = pytest.mark.parametrize("kin", [KIN, GO1], ids=["ers210", "go1"])


def _branch_angles(rng: np.random.Generator, n: int, kin: LegKinematics = KIN) -> np.ndarray:
    """Random joint angles inside the limits on the IK's branch: the knee bent past alignment;
    the AIBO's elevator below the leg-plane singularity; the Go1's foot below its hip offset and
    clear of the abduction's singularity (the foot on the abduction axis)."""
    q = np.empty((n, 4, 3))
    if kin is GO1:
        out = np.empty((0, 4, 3))
        while len(out) < n:
            q = np.empty((4 * n, 4, 3))
            q[..., 0] = rng.uniform(-2.0, 0.6, size=(4 * n, 4))
            q[..., 1] = rng.uniform(-0.8, 0.8, size=(4 * n, 4))
            q[..., 2] = rng.uniform(0.95, 2.75, size=(4 * n, 4))
            r, k = q[..., 0], q[..., 2]
            az = np.sin(r) * 0.213 * np.sin(k) + np.cos(r) * (-0.213 - 0.213 * np.cos(k))
            out = np.concatenate([out, q[np.all(az < -0.05, axis=-1)]])
        return out[:n]
    q[..., 0] = rng.uniform(np.radians(-100), np.radians(100), size=(n, 4))
    q[..., 1] = rng.uniform(KIN.q_lower[:, 1], np.radians(70), size=(n, 4))
    q[..., 2] = rng.uniform(KIN.knee_branch_lower, np.radians(135), size=(n, 4))
    return q


def test_fk_of_zero_angles_is_the_sum_of_the_link_vectors() -> None:
    r = KIN.robot
    np.testing.assert_allclose(KIN.forward(np.zeros((4, 3))), r.shoulder_b + r.upper_b + r.lower_b)
    # Left-front leg from the spec, in mm.
    np.testing.assert_allclose(KIN.forward(np.zeros((4, 3)))[0] * 1e3, [53.42, 59.70, -130.0])


def test_go1_home_pose_puts_each_foot_under_its_hip_offset() -> None:
    from quadgait_env.robots.go1 import GO1_HOME_Q

    p = GO1.forward(np.tile(GO1_HOME_Q, (4, 1)))
    r = GO1.robot
    np.testing.assert_allclose(p[:, :2], (r.shoulder_b + r.hip_offset_b)[:, :2], atol=1e-3)
    # Unitree's home pose (thigh 0.9, calf -1.8): 0.265 m below the hip.
    np.testing.assert_allclose(p[:, 2], -0.2648, atol=1e-4)


@BOTH
def test_right_legs_mirror_the_left(kin: LegKinematics) -> None:
    rng = np.random.default_rng(0)
    q = _branch_angles(rng, 100, kin)
    q[:, 1] = q[:, 0]
    q[:, 3] = q[:, 2]
    p = kin.forward(q)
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


def test_go1_sign_conventions() -> None:
    from quadgait_env.robots.go1 import GO1_HOME_Q

    home = np.tile(GO1_HOME_Q, (4, 1))
    for j, axis, sign in ((0, 0, 1.0), (1, 1, 1.0)):
        q = home.copy()
        q[:, j] += 0.2  # rotator forward on every leg (no fore / aft mirror); elevator out
        d = GO1.forward(q)[:, axis] - GO1.forward(home)[:, axis]
        assert np.all(d * sign * (np.sign(GO1.robot.mirror[:, 1]) if j == 1 else 1.0) > 0)
    q = home.copy()
    q[:, 2] += 0.2  # knee bends: the foot comes up toward the hip
    assert np.all(GO1.forward(q)[:, 2] > GO1.forward(home)[:, 2])


@BOTH
def test_fk_ik_round_trip_on_ten_thousand_targets_per_leg(kin: LegKinematics) -> None:
    rng = np.random.default_rng(7)
    q = _branch_angles(rng, 10_000, kin)
    p = kin.forward(q)
    res = kin.inverse(p)
    assert not res.clamped.any()
    assert np.max(np.abs(kin.forward(res.q) - p)) < 1e-9
    assert np.max(np.abs(res.q - q)) < 1e-8


@BOTH
def test_unreachable_targets_are_clamped_flagged_and_finite(kin: LegKinematics) -> None:
    rng = np.random.default_rng(3)
    scale = 3.0 * float(kin.reach_max.max())
    p = rng.normal(scale=scale, size=(2000, 4, 3))
    p[:10] = 0.0  # some exactly at the origin
    p[10:20] = kin.robot.shoulder_b  # and exactly at the shoulders
    res = kin.inverse(p)
    assert np.isfinite(res.q).all()
    assert np.all(res.q >= kin.q_lower - 1e-12) and np.all(res.q <= kin.q_upper + 1e-12)
    far = np.linalg.norm(p - kin.robot.shoulder_b, axis=-1) > kin.reach_max + 1e-6
    assert res.clamped[far].all()
    # Too far straight below the shoulder: the leg reaches as far as it can.
    target = kin.robot.shoulder_b + np.array([0.0, 0.0, -1.0])
    reached = kin.forward(kin.inverse(target).q)
    np.testing.assert_allclose(
        np.linalg.norm(reached - kin.robot.shoulder_b, axis=-1), kin.reach_max, rtol=1e-9
    )


@BOTH
def test_reachable_flag_agrees_with_round_trip(kin: LegKinematics) -> None:
    rng = np.random.default_rng(5)
    p = kin.forward(_branch_angles(rng, 200, kin))
    assert kin.reachable(p).all()
    s = kin.robot.shoulder_b
    d = (p - s) / np.linalg.norm(p - s, axis=-1, keepdims=True)
    assert not kin.reachable(s + d * 1.5 * kin.reach_max[:, None]).any()


@BOTH
def test_jacobian_matches_finite_differences(kin: LegKinematics) -> None:
    rng = np.random.default_rng(11)
    q = _branch_angles(rng, 50, kin)
    J = kin.jacobian(q)
    h = 1e-6
    for j in range(3):
        dq = np.zeros_like(q)
        dq[..., j] = h
        fd = (kin.forward(q + dq) - kin.forward(q - dq)) / (2 * h)
        np.testing.assert_allclose(J[..., j], fd, atol=1e-9)


def test_bad_shapes_and_values_raise() -> None:
    with pytest.raises(QuadGaitError, match=r"\(\.\.\., 4, 3\)"):
        KIN.inverse(np.zeros((3, 3)))
    with pytest.raises(QuadGaitError, match="finite"):
        KIN.forward(np.full((4, 3), np.nan))
    with pytest.raises(QuadGaitError, match="allowed"):
        LegKinematics("ers7000")


@BOTH
def test_compiled_tick_kernel_ik_equals_the_array_ik(kin: LegKinematics) -> None:
    from quadgait_env.gait._kernel import OUT, OUT_SIZE, pack_leg_constants, tick_kernel

    KIN = kin
    rng = np.random.default_rng(9)
    reachable = KIN.forward(_branch_angles(rng, 300, kin))
    wild = rng.normal(scale=float(KIN.reach_max.max()), size=(300, 4, 3))
    out, prev = np.empty(OUT_SIZE), np.zeros(12)
    for targets in (reachable, wild):
        res = KIN.inverse(targets)
        for n in range(len(targets)):
            # Identity body pose, no shift, height or pitch: the kernel's feet_b are its input.
            clamped, limited, finite = tick_kernel(
                targets[n], (0.0,) * 6, 0.0, 0.0, 0.0, 0.0, (0.0,) * 4,
                pack_leg_constants(KIN), prev, np.zeros(12), False, out,
                0.0, np.ones(4, dtype=bool), np.ones(4, dtype=bool),
            )  # fmt: skip
            assert finite and limited == 0
            np.testing.assert_allclose(
                out[OUT["feet_b"]], targets[n].reshape(-1), rtol=0, atol=1e-15
            )
            np.testing.assert_allclose(
                out[OUT["joint_targets"]], res.q[n].reshape(-1), rtol=0, atol=1e-12
            )
            assert clamped == int(res.clamped[n].sum())


@BOTH
def test_compiled_stance_rates_are_the_inverse_jacobian_or_the_clamped_ik_derivative(
    kin: LegKinematics,
) -> None:
    from quadgait_env.gait._kernel import pack_leg_constants
    from quadgait_env.gait._stance_kernel import stance_rates_kernel

    KIN = kin
    rng = np.random.default_rng(11)
    consts = pack_leg_constants(KIN)
    directions = np.array([[0.9, 0.0], [0.0, 1.0], [0.2, 0.0]])
    out = np.empty((4, 3, 2))
    reachable = KIN.forward(_branch_angles(rng, 200, kin))
    for targets in reachable:
        res = KIN.inverse(targets)
        if res.clamped.any() or np.linalg.cond(KIN.jacobian(res.q)).max() > 1e6:
            continue
        assert stance_rates_kernel(targets, directions, consts, out) == 0
        expected = np.linalg.solve(KIN.jacobian(res.q), np.broadcast_to(directions, (4, 3, 2)))
        np.testing.assert_allclose(out, expected, rtol=1e-9, atol=1e-9)
    # Out of reach: the derivative of the clamped IK, as central differences of the array IK.
    far = KIN.forward(_branch_angles(rng, 50, kin)) * 1.6
    h = 1e-6
    for targets in far:
        clamped = KIN.inverse(targets).clamped
        assert stance_rates_kernel(targets, directions, consts, out) == int(clamped.sum())
        for j in range(2):
            step = h * directions[:, j]
            fd = (KIN.inverse(targets + step).q - KIN.inverse(targets - step).q) / (2 * h)
            np.testing.assert_allclose(out[clamped, :, j], fd[clamped], rtol=1e-6, atol=1e-6)


@BOTH
def test_rolling_kernel_moves_stance_paws_by_the_calf_rotation(kin: LegKinematics) -> None:
    """The paw centre of a ball rolling without slip moves by ``r (φ × z)``: ``φ`` from the
    kernel's calf orientations matches how the calf (paw minus knee) turns between two poses."""
    import copy

    from quadgait_env.gait._kernel import pack_leg_constants, rolling_kernel

    consts = pack_leg_constants(kin)
    half = copy.copy(kin)
    half._L = kin._L * 0.5  # the calf's direction: full minus half-length lower leg

    def calf(q: np.ndarray) -> np.ndarray:
        return 2.0 * (kin.forward(q.reshape(4, 3)) - half.forward(q.reshape(4, 3)))

    rng = np.random.default_rng(3)
    for q in _branch_angles(rng, 20, kin):
        q = q.reshape(-1)
        dq = rng.normal(size=12) * 1e-5
        feet = np.zeros((4, 3))
        down = np.array([True, True, False, True])
        rolling_kernel(q, q + dq, consts, down, down, 0.0, 0.0, 1.0, feet)
        assert np.all(feet[2] == 0.0) and np.all(feet[:, 2] == 0.0)  # only stance legs, level
        phi_y, phi_x = feet[:, 0], -feet[:, 1]
        c0, c1 = calf(q), calf(q + dq)
        predicted = phi_x * c0[:, 1] - phi_y * c0[:, 0]  # z of φ × c
        np.testing.assert_allclose((c1 - c0)[down, 2], predicted[down], rtol=1e-3, atol=1e-9)


@BOTH
def test_the_tick_kernel_rolls_the_stance_paws_from_the_last_targets(kin: LegKinematics) -> None:
    from quadgait_env.gait._kernel import (
        OUT,
        OUT_SIZE,
        pack_leg_constants,
        rolling_kernel,
        tick_kernel,
    )

    consts = pack_leg_constants(kin)
    rng = np.random.default_rng(5)
    q_last = _branch_angles(rng, 1, kin)[0]
    feet = kin.forward(q_last + rng.normal(size=(4, 3)) * 1e-3)
    before, now = np.array([True, True, False, True]), np.array([True, False, False, True])
    prev, out, rolled = q_last.reshape(-1).copy(), np.empty(OUT_SIZE), feet.copy()
    pose = (0.01, -0.02, 0.3, 0.0, 0.0, 0.0)
    args = (pose, 0.0, 0.0, 0.0, 0.0, (0.0,) * 4, consts, prev, np.full(12, 9.0), True, out)
    tick_kernel(rolled, *args, 0.011, before, now)  # type: ignore[arg-type]
    np.testing.assert_array_equal(before, now)  # the flags move on with the rolling
    # The output was filled before the rolling, from the un-rolled feet ...
    np.testing.assert_array_equal(out[OUT["feet_w"]], feet.reshape(-1))
    # ... and the feet roll by the calf's turn from the last targets to this tick's.
    expected = feet.copy()
    rolling_kernel(
        q_last.reshape(-1), out[OUT["joint_targets"]], consts,
        np.array([True, True, False, True]), now, 0.3, 0.0, 0.011, expected,
    )  # fmt: skip
    np.testing.assert_array_equal(rolled, expected)
    assert np.any(rolled[0] != feet[0]) and np.all(rolled[1] == feet[1])
    np.testing.assert_array_equal(prev, out[OUT["joint_targets"]])

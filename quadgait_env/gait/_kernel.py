"""The walker's per-tick numeric kernel, compiled with Numba (once per machine, ``cache=True``).

One call per tick does what would otherwise be some three hundred interpreted float operations:
express the feet in the body frame, solve the closed-form IK of all four legs (the solution and
clamping of `LegKinematics.inverse`, its test oracle), limit each joint target's change to the
servo speed, pack the tick's outputs into one buffer, and roll the stance paws (ball feet).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Final

import numba
import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:
    from quadgait_env.gait.kinematics import LegKinematics

__all__ = ["LC_SIZE", "OUT", "OUT_SIZE", "pack_leg_constants", "tick_kernel"]

# ---------------------------------------------------------------- the buffers, named once
# Output buffer (one per tick, float64): the start of each field. `OUT` gives them as slices.
_Q, _POSE, _VEL, _FEET_B, _SHIFT, _PHASE, _FEET_W = 0, 12, 15, 18, 30, 32, 36
#: Size of the output buffer.
OUT_SIZE = 48
#: The output buffer's fields as slices: joint targets (12,), planned pose (3,), planned
#: odometry-frame velocity (3,), feet in the body frame (4 × 3), trunk offset (2,), leg phases
#: (4,), feet in the odometry frame (4 × 3).
OUT: Final[dict[str, slice]] = {
    "joint_targets": slice(_Q, _Q + 12),
    "body_pose": slice(_POSE, _POSE + 3),
    "body_velocity": slice(_VEL, _VEL + 3),
    "feet_b": slice(_FEET_B, _FEET_B + 12),
    "trunk_offset_b": slice(_SHIFT, _SHIFT + 2),
    "leg_phase": slice(_PHASE, _PHASE + 4),
    "feet_w": slice(_FEET_W, _FEET_W + 12),
}

# Per-leg constants (one row per leg): the start of each group of columns.
_LC_MIRROR = 0  # mirror x, y (2)
_LC_SHOULDER = 2  # shoulder, canonical form (3)
_LC_UPPER = 5  # upper leg (3)
_LC_LOWER = 8  # lower leg (3)
_LC_KC0, _LC_KH, _LC_KALIGN, _LC_COS_MIN, _LC_COS_MAX = 11, 12, 13, 14, 15  # knee equation
_LC_Q_LOWER, _LC_Q_UPPER = 16, 19  # joint limits of the IK branch (3 each)
_LC_ROLL_FIRST, _LC_HIP_Y = 22, 23  # 1 for the roll_pitch_knee chain; its lateral hip offset
#: Columns of the per-leg constants.
LC_SIZE = 24


def pack_leg_constants(kin: LegKinematics) -> npt.NDArray[np.float64]:
    """(4, `LC_SIZE`) the per-leg constants the kernel's IK reads, from `LegKinematics`."""
    out = np.empty((len(kin.mirror), LC_SIZE))
    out[:, _LC_MIRROR : _LC_MIRROR + 2] = kin.mirror[:, :2]
    out[:, _LC_SHOULDER : _LC_SHOULDER + 3] = kin.shoulder_c
    out[:, _LC_UPPER : _LC_UPPER + 3] = kin.upper_c
    out[:, _LC_LOWER : _LC_LOWER + 3] = kin.lower_c
    out[:, _LC_KC0] = kin.knee_c0
    out[:, _LC_KH] = kin.knee_h
    out[:, _LC_KALIGN] = kin.knee_align
    out[:, _LC_COS_MIN] = kin.knee_cos_min
    out[:, _LC_COS_MAX] = kin.knee_cos_max
    out[:, _LC_Q_LOWER : _LC_Q_LOWER + 3] = kin.q_lower
    out[:, _LC_Q_UPPER : _LC_Q_UPPER + 3] = kin.q_upper
    out[:, _LC_ROLL_FIRST] = 1.0 if kin.roll_first else 0.0
    out[:, _LC_HIP_Y] = kin.hip_y
    return out


@numba.njit(cache=True, nogil=True)
def _leg_ik(
    bx: float, by: float, bz: float, k_: npt.NDArray[np.float64]
) -> tuple[float, float, float, bool]:
    """The closed-form IK of one leg (the solution and clamping of `LegKinematics.inverse`, for
    either chain order): (rotator, elevator, knee) for the body-frame paw target, and whether it
    was clamped."""
    mx, my = k_[_LC_MIRROR], k_[_LC_MIRROR + 1]
    sx, sy, sz = k_[_LC_SHOULDER], k_[_LC_SHOULDER + 1], k_[_LC_SHOULDER + 2]
    ux, uy, uz = k_[_LC_UPPER], k_[_LC_UPPER + 1], k_[_LC_UPPER + 2]
    lx_, ly_, lz_ = k_[_LC_LOWER], k_[_LC_LOWER + 1], k_[_LC_LOWER + 2]
    kc0, kh, kal = k_[_LC_KC0], k_[_LC_KH], k_[_LC_KALIGN]
    cmin, cmax = k_[_LC_COS_MIN], k_[_LC_COS_MAX]
    # Knee from the shoulder-to-paw distance, clamped to the branch's reach.
    px, py, pz = bx * mx - sx, by * my - sy, bz - sz
    dist2 = px * px + py * py + pz * pz
    cr = (dist2 * 0.5 - kc0) / kh
    clamped = False
    if cr < cmin:
        cr, clamped = cmin, True
    elif cr > cmax:
        cr, clamped = cmax, True
    k = kal + math.acos(cr)
    ck, sk = math.cos(k), math.sin(k)
    wx = ux + ck * lx_ - sk * lz_
    wy = uy + ly_
    wz = uz + sk * lx_ + ck * lz_
    t = k_[_LC_HIP_Y]
    reach = math.sqrt(wx * wx + wy * wy + wz * wz + t * t + 2.0 * t * wy)
    dist = math.sqrt(dist2)
    if dist < 1e-12:
        px, py, pz = 0.0, 0.0, -reach
    else:
        scale = reach / dist
        px, py, pz = px * scale, py * scale, pz * scale
    if k_[_LC_ROLL_FIRST] > 0.5:
        # Abduction from the leg plane in (y, z) (below the hip offset), then the flexion.
        ay = wy + t
        rho2 = py * py + pz * pz - ay * ay
        if rho2 < 0.0:
            rho2, clamped = 0.0, True
        az = -math.sqrt(rho2)
        e = math.atan2(pz, py) - math.atan2(az, ay)
        e = (e + math.pi) % (2.0 * math.pi) - math.pi
        r = math.atan2(wx * az - wz * px, wx * px + wz * az)
    else:
        # Elevator from the lateral component, then the rotator from the sagittal ones.
        eh = math.sqrt(wz * wz + wy * wy)
        ratio = py / (eh if eh > 1e-12 else 1e-12)
        if ratio > 1.0:
            ratio, clamped = 1.0, True
        elif ratio < -1.0:
            ratio, clamped = -1.0, True
        e = math.atan2(-wz, wy) - math.acos(ratio)
        uzr = math.sin(e) * wy + math.cos(e) * wz
        r = math.atan2(wx * pz - uzr * px, wx * px + uzr * pz)
    lo, hi = k_[_LC_Q_LOWER], k_[_LC_Q_UPPER]
    if r < lo:
        r, clamped = lo, True
    elif r > hi:
        r, clamped = hi, True
    lo, hi = k_[_LC_Q_LOWER + 1], k_[_LC_Q_UPPER + 1]
    if e < lo:
        e, clamped = lo, True
    elif e > hi:
        e, clamped = hi, True
    lo, hi = k_[_LC_Q_LOWER + 2], k_[_LC_Q_UPPER + 2]
    if k < lo:
        k, clamped = lo, True
    elif k > hi:
        k, clamped = hi, True
    return r, e, k, clamped


@numba.njit(cache=True, nogil=True)
def tick_kernel(
    feet_w: npt.NDArray[np.float64],
    pose_velocity: tuple[float, float, float, float, float, float],
    shift_x: float,
    shift_y: float,
    lift: float,
    pitch: float,
    psi: tuple[float, float, float, float],
    consts: npt.NDArray[np.float64],
    prev_q: npt.NDArray[np.float64],
    step_max: npt.NDArray[np.float64],
    limit_rate: bool,
    out: npt.NDArray[np.float64],
    roll_radius: float,
    down_before: npt.NDArray[np.bool_],
    down_now: npt.NDArray[np.bool_],
) -> tuple[int, int, bool]:
    """Fills ``out`` (`OUT_SIZE`, fields `OUT`) and updates ``prev_q`` in place.

    ``consts`` is `pack_leg_constants` of the robot's kinematics; ``step_max`` (12,) the most each
    joint target may change this tick (`RobotDescription.servo_step_max`), applied when
    ``limit_rate`` (which also means that ``prev_q`` holds the last tick's targets).

    With ``roll_radius`` > 0 and ``limit_rate``, the paws down at the last tick
    (``down_before``) and now (``down_now``) then roll by the calf's turn from ``prev_q`` to
    this tick's targets (`rolling_kernel`, on ``feet_w`` after ``out`` is filled: the next tick
    sees it), and ``down_before`` becomes ``down_now``.

    Returns:
        (legs whose IK target was clamped, joints whose change was rate-limited, all finite).
    """
    x, y, th, vx, vy, w = pose_velocity
    c, s = math.cos(th), math.sin(th)
    cp, sp = math.cos(pitch), math.sin(pitch)
    n_clamped = 0
    n_limited = 0
    for i in range(4):
        fx, fy, fz = feet_w[i, 0], feet_w[i, 1], feet_w[i, 2]
        dx, dy = fx - x, fy - y
        lx = c * dx + s * dy - shift_x
        lz = fz + lift
        bx, by, bz = cp * lx - sp * lz, -s * dx + c * dy - shift_y, sp * lx + cp * lz
        out[_FEET_B + 3 * i] = bx
        out[_FEET_B + 1 + 3 * i] = by
        out[_FEET_B + 2 + 3 * i] = bz
        out[_FEET_W + 3 * i] = fx
        out[_FEET_W + 1 + 3 * i] = fy
        out[_FEET_W + 2 + 3 * i] = fz
        k_ = consts[i]
        r, e, k, clamped = _leg_ik(bx, by, bz, k_)
        angles = (r, e, k)
        for j in range(3):
            v = angles[j]
            idx = 3 * i + j
            if limit_rate:
                step = v - prev_q[idx]
                lim = step_max[idx]
                if step > lim:
                    v = prev_q[idx] + lim
                    n_limited += 1
                elif step < -lim:
                    v = prev_q[idx] - lim
                    n_limited += 1
            out[_Q + idx] = v
        n_clamped += clamped
    finite = True
    for idx in range(12):
        if not math.isfinite(out[_Q + idx]):
            finite = False
    if finite and limit_rate and roll_radius > 0.0:
        rolling_kernel(
            prev_q, out[_Q : _Q + 12], consts, down_before, down_now, th, pitch, roll_radius, feet_w
        )
        down_before[:] = down_now
    for idx in range(12):
        prev_q[idx] = out[_Q + idx]
    out[_POSE], out[_POSE + 1], out[_POSE + 2] = x, y, th
    out[_VEL], out[_VEL + 1], out[_VEL + 2] = vx, vy, w
    out[_SHIFT], out[_SHIFT + 1] = shift_x, shift_y
    for i in range(4):
        out[_PHASE + i] = psi[i] - math.floor(psi[i])
    return n_clamped, n_limited, finite


@numba.njit(cache=True, nogil=True)
def _calf_rotation(
    r: float, e: float, k: float, roll_first: bool
) -> tuple[float, float, float, float, float, float, float, float, float]:
    """The calf's orientation in the canonical leg frame, row by row: ``Ry(-r) Rx(e) Ry(-k)``
    (the AIBO's chain) or ``Rx(e) Ry(-r-k)`` (abduction first)."""
    ce, se = math.cos(e), math.sin(e)
    if roll_first:
        ca, sa = math.cos(-(r + k)), math.sin(-(r + k))
        return ca, 0.0, sa, se * sa, ce, -se * ca, -ce * sa, se, ce * ca
    cr, sr = math.cos(-r), math.sin(-r)
    ck, sk = math.cos(-k), math.sin(-k)
    # Ry(-r) Rx(e), then times Ry(-k).
    m00, m01, m02 = cr, sr * se, sr * ce
    m11, m12 = ce, -se
    m20, m21, m22 = -sr, cr * se, cr * ce
    return (
        m00 * ck - m02 * sk,
        m01,
        m00 * sk + m02 * ck,
        -m12 * sk,
        m11,
        m12 * ck,
        m20 * ck - m22 * sk,
        m21,
        m20 * sk + m22 * ck,
    )


@numba.njit(cache=True, nogil=True)
def rolling_kernel(
    q_before: npt.NDArray[np.float64],
    q_after: npt.NDArray[np.float64],
    consts: npt.NDArray[np.float64],
    down_before: npt.NDArray[np.bool_],
    down_now: npt.NDArray[np.bool_],
    yaw: float,
    pitch: float,
    radius: float,
    feet_w: npt.NDArray[np.float64],
) -> None:
    """Moves the paw centre (``feet_w``, odometry frame, in place) of each leg down before and
    now as a ball of ``radius`` rolling without slip would: by ``radius (φ × z)`` for the calf's
    rotation ``φ`` between the joint targets ``q_before`` and ``q_after`` (12,), so that the
    paw's contact point, not its centre, stays where it landed. Rotation vectors mirror as axial
    vectors: ``φ_body = det(D) D φ_canonical``."""
    cp, sp = math.cos(pitch), math.sin(pitch)
    c, s = math.cos(yaw), math.sin(yaw)
    for i in range(4):
        if not (down_before[i] and down_now[i]):
            continue
        k_ = consts[i]
        roll_first = k_[_LC_ROLL_FIRST] > 0.5
        a = _calf_rotation(q_before[3 * i], q_before[3 * i + 1], q_before[3 * i + 2], roll_first)
        b = _calf_rotation(q_after[3 * i], q_after[3 * i + 1], q_after[3 * i + 2], roll_first)
        # dR = b a^T: its small-angle rotation vector from the skew part (d21 - d12, ...) / 2.
        d21 = b[6] * a[3] + b[7] * a[4] + b[8] * a[5]
        d12 = b[3] * a[6] + b[4] * a[7] + b[5] * a[8]
        d02 = b[0] * a[6] + b[1] * a[7] + b[2] * a[8]
        d20 = b[6] * a[0] + b[7] * a[1] + b[8] * a[2]
        d10 = b[3] * a[0] + b[4] * a[1] + b[5] * a[2]
        d01 = b[0] * a[3] + b[1] * a[4] + b[2] * a[5]
        mx, my = k_[_LC_MIRROR], k_[_LC_MIRROR + 1]
        det = mx * my
        px = det * mx * 0.5 * (d21 - d12)
        py = det * my * 0.5 * (d02 - d20)
        pz = det * 0.5 * (d10 - d01)
        # Body (pitched) frame to the level heading frame, then to the odometry frame; only
        # the horizontal components roll the ball.
        lx = cp * px + sp * pz
        wx, wy = c * lx - s * py, s * lx + c * py
        # The centre's velocity is r (ω × z) = (r ω_y, -r ω_x).
        feet_w[i, 0] += radius * wy
        feet_w[i, 1] -= radius * wx

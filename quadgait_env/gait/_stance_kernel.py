"""The gait speed limit's compiled kernels (`gait.speed_limit`): the joint rates per unit paw
velocity at the neutral stance, from the analytic leg Jacobian or the clamped IK's derivative, and
the factor by which a body twist must shrink to keep them within the servos. A gait action may
change the stance and the gait every agent step, so both run at each one.
"""

from __future__ import annotations

import math

import numba
import numpy as np
import numpy.typing as npt

from quadgait_env.gait._kernel import (
    _LC_HIP_Y,
    _LC_LOWER,
    _LC_MIRROR,
    _LC_ROLL_FIRST,
    _LC_UPPER,
    _leg_ik,
)

__all__ = [
    "neutral_rates_kernel",
    "speed_scale_kernel",
    "stance_rates_kernel",
    "sway_load_kernel",
]


@numba.njit(cache=True, nogil=True)
def _leg_jacobian(
    r: float, e: float, k: float, k_: npt.NDArray[np.float64], J: npt.NDArray[np.float64]
) -> None:
    """Fills ``J`` (3, 3) with d paw / d (rotator, elevator, knee) of one leg, body frame (the
    formulas of `LegKinematics.jacobian`, its test oracle, for either chain order)."""
    ux, uy, uz = k_[_LC_UPPER], k_[_LC_UPPER + 1], k_[_LC_UPPER + 2]
    lx_, ly_, lz_ = k_[_LC_LOWER], k_[_LC_LOWER + 1], k_[_LC_LOWER + 2]
    ck, sk = math.cos(k), math.sin(k)
    ce, se = math.cos(e), math.sin(e)
    cr, sr = math.cos(r), math.sin(r)
    wx = ux + ck * lx_ - sk * lz_
    wy = uy + ly_
    wz = uz + sk * lx_ + ck * lz_
    uz_ = se * wy + ce * wz
    duy_e, duz_e = -se * wy - ce * wz, ce * wy - se * wz
    dwx, dwz = -sk * lx_ - ck * lz_, ck * lx_ - sk * lz_
    duy_k, duz_k = -se * dwz, ce * dwz
    mx, my = k_[_LC_MIRROR], k_[_LC_MIRROR + 1]
    if k_[_LC_ROLL_FIRST] > 0.5:
        # D (S + Rx(e) (H + Ry(-r) w(k))).
        az, ay = sr * wx + cr * wz, wy + k_[_LC_HIP_Y]
        drx, drz = -sr * wx - cr * wz, cr * wx - sr * wz
        bx, bz = cr * dwx - sr * dwz, sr * dwx + cr * dwz
        J[0, 0], J[1, 0], J[2, 0] = mx * drx, my * (-se * drz), ce * drz
        J[0, 1], J[1, 1], J[2, 1] = 0.0, my * (-se * ay - ce * az), ce * ay - se * az
        J[0, 2], J[1, 2], J[2, 2] = mx * bx, my * (-se * bz), ce * bz
        return
    J[0, 0], J[1, 0], J[2, 0] = mx * (-sr * wx - cr * uz_), 0.0, cr * wx - sr * uz_
    J[0, 1], J[1, 1], J[2, 1] = mx * (-sr * duz_e), my * duy_e, cr * duz_e
    J[0, 2], J[1, 2], J[2, 2] = mx * (cr * dwx - sr * duz_k), my * duy_k, sr * dwx + cr * duz_k


@numba.njit(cache=True, nogil=True)
def stance_rates_kernel(
    feet_b: npt.NDArray[np.float64],
    directions: npt.NDArray[np.float64],
    consts: npt.NDArray[np.float64],
    out: npt.NDArray[np.float64],
) -> int:
    """Fills ``out`` (4, 3, n) with the joint rates per unit paw velocity along each of the
    body-frame ``directions`` (3, n) at the paw targets ``feet_b`` (4, 3): ``J⁻¹ d`` from the
    analytic Jacobian where the IK reaches the target; where it clamps (the map then projects
    onto the workspace), central differences of the clamped IK. Returns the clamped legs."""
    J = np.empty((3, 3))
    n_clamped = 0
    h = 1e-6
    for i in range(4):
        k_ = consts[i]
        bx, by, bz = feet_b[i, 0], feet_b[i, 1], feet_b[i, 2]
        r, e, k, clamped = _leg_ik(bx, by, bz, k_)
        _leg_jacobian(r, e, k, k_, J)
        det = (
            J[0, 0] * (J[1, 1] * J[2, 2] - J[1, 2] * J[2, 1])
            - J[0, 1] * (J[1, 0] * J[2, 2] - J[1, 2] * J[2, 0])
            + J[0, 2] * (J[1, 0] * J[2, 1] - J[1, 1] * J[2, 0])
        )
        scale = 0.0
        for a in range(3):
            for b in range(3):
                scale = max(scale, abs(J[a, b]))
        singular = abs(det) < 1e-9 * scale * scale * scale
        n_clamped += clamped
        for j in range(directions.shape[1]):
            dx, dy, dz = directions[0, j], directions[1, j], directions[2, j]
            if clamped or singular:
                rp, ep, kp, _ = _leg_ik(bx + h * dx, by + h * dy, bz + h * dz, k_)
                rm, em, km, _ = _leg_ik(bx - h * dx, by - h * dy, bz - h * dz, k_)
                out[i, 0, j] = (rp - rm) / (2.0 * h)
                out[i, 1, j] = (ep - em) / (2.0 * h)
                out[i, 2, j] = (kp - km) / (2.0 * h)
                continue
            # Cramer's rule for J x = d.
            for c in range(3):
                m00, m01, m02 = J[0, 0], J[0, 1], J[0, 2]
                m10, m11, m12 = J[1, 0], J[1, 1], J[1, 2]
                m20, m21, m22 = J[2, 0], J[2, 1], J[2, 2]
                if c == 0:
                    m00, m10, m20 = dx, dy, dz
                elif c == 1:
                    m01, m11, m21 = dx, dy, dz
                else:
                    m02, m12, m22 = dx, dy, dz
                out[i, c, j] = (
                    m00 * (m11 * m22 - m12 * m21)
                    - m01 * (m10 * m22 - m12 * m20)
                    + m02 * (m10 * m21 - m11 * m20)
                ) / det
    return n_clamped


@numba.njit(cache=True, nogil=True)
def neutral_rates_kernel(
    neutral: npt.NDArray[np.float64],
    pitch: float,
    foot_z: float,
    consts: npt.NDArray[np.float64],
    speed_max: npt.NDArray[np.float64],
    out: npt.NDArray[np.float64],
) -> float:
    """Fills ``out`` (4, 3, 3) with `stance_rates_kernel`'s joint rates over the servo limits
    ``speed_max`` (4, 3) at the neutral stance: the feet at ``neutral`` (4, 2) on the ground,
    ``foot_z`` below the trunk, the trunk pitched nose down by ``pitch``; per m/s of foot
    velocity along the trunk-level x and y axes and the vertical. Returns the largest vertical
    rate over the legs and joints."""
    cp, sp = math.cos(pitch), math.sin(pitch)
    feet_b = np.empty((4, 3))
    for i in range(4):
        x, y = neutral[i, 0], neutral[i, 1]
        feet_b[i, 0] = cp * x - sp * foot_z
        feet_b[i, 1] = y
        feet_b[i, 2] = sp * x + cp * foot_z
    # A foot velocity along the level x axis is (cos p, 0, sin p) in the trunk frame, along the
    # vertical (-sin p, 0, cos p).
    directions = np.array([[cp, 0.0, -sp], [0.0, 1.0, 0.0], [sp, 0.0, cp]])
    stance_rates_kernel(feet_b, directions, consts, out)
    load = 0.0
    for i in range(4):
        for j in range(3):
            for d in range(3):
                out[i, j, d] /= speed_max[i, j]
            load = max(load, abs(out[i, j, 2]))
    return load


#: Phases per cycle at which `sway_load_kernel` samples the sway's velocity.
SWAY_SAMPLES = 64


@numba.njit(cache=True, nogil=True)
def sway_load_kernel(
    rates: npt.NDArray[np.float64],
    amplitude: float,
    beta: float,
    cycle_s: float,
    offsets: npt.NDArray[np.float64],
    dirs: npt.NDArray[np.float64],
    out: npt.NDArray[np.float64],
) -> None:
    """Fills ``out`` (4, 3) with each joint's largest rate over its servo limit that the sway
    (`sway.support_shift`) alone asks of a foot fixed in the world (stance) or moving on a world
    path (air): the trunk's shift velocity, seen by every foot the other way, sampled at
    `SWAY_SAMPLES` phases of a cycle. ``rates`` as `speed_scale_kernel`'s; ``offsets`` (4,) the
    legs' phase offsets, ``dirs`` (4, 2) their `sway.unit_neutrals`."""
    for i in range(4):
        for j in range(3):
            out[i, j] = 0.0
    if amplitude == 0.0:
        return
    centre = (1.0 - beta) / 2.0
    two_pi = 2.0 * math.pi
    for n in range(SWAY_SAMPLES):
        phase = n / SWAY_SAMPLES
        # d shift / dt: bump = ((1 + cos a) / 2)², d bump / d phase = -π sin a (1 + cos a).
        vx = vy = 0.0
        for leg in range(4):
            a = two_pi * (phase - offsets[leg] - centre)
            dbump = -math.pi * math.sin(a) * (1.0 + math.cos(a))
            vx -= dbump * dirs[leg, 0]
            vy -= dbump * dirs[leg, 1]
        vx *= amplitude / cycle_s
        vy *= amplitude / cycle_s
        for i in range(4):
            for j in range(3):
                load = abs(rates[i, j, 0] * vx + rates[i, j, 1] * vy)
                if load > out[i, j]:
                    out[i, j] = load


@numba.njit(cache=True, nogil=True)
def speed_scale_kernel(
    rates: npt.NDArray[np.float64],
    legs: tuple[float, ...],
    margin: float,
    lift_peak: float,
    peak: float,
    max_reach: float,
    stance_s: float,
    sway: npt.NDArray[np.float64],
) -> float:
    """The gait speed limit's factor for one twist (`GaitSpeedLimit.scale`, its formulas):
    ``rates`` (4, 3, 3) each leg's joint rates over the servo limits per m/s of foot velocity
    along x, y and z; ``legs`` each leg's stance velocity relative to the body and its speed,
    ``(ux, uy, |u|)`` four times (the caller's ``math.hypot``: the interpreter's rounding, which
    the compiled one does not always match); ``lift_peak`` the vertical foot speed's peak,
    ``peak`` the air path's peak-speed factor over the stance speed; ``sway`` (4, 3) the share
    of each servo the sway takes (`sway_load_kernel`; zeros where it is not counted)."""
    scale = 1.0
    for i in range(4):
        ux, uy, speed = legs[3 * i], legs[3 * i + 1], legs[3 * i + 2]
        if speed < 1e-12:
            continue
        dx, dy = ux / speed, uy / speed
        for j in range(3):
            left = margin - abs(rates[i, j, 2]) * lift_peak - sway[i, j]
            if left <= 0.0:
                return 0.0
            rate = abs(rates[i, j, 0] * dx + rates[i, j, 1] * dy)
            if rate > 1e-9:  # zero only where the neutral point is out of reach
                scale = min(scale, left / (rate * speed * peak))
        scale = min(scale, 2.0 * max_reach / (speed * stance_s))
    return scale

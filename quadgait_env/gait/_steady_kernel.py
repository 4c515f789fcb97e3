"""The steady tick, compiled: a whole walker tick in one call while no leg lifts off or lands.

Most ticks change no leg's state: the clock advances, the feet in the air move along their air
paths, the body path, sway, height and pitch are evaluated, and the feet go through the tick
kernel's IK and servo-rate limit (`_kernel.tick_kernel`). `steady_tick` does all of that from a
flat snapshot of the walker's state (the plan, packed by `gait.steady_tick.SteadyPlan` from the
walker's own objects; its layout is named here once). It stops before changing anything, and
the walker runs its interpreted tick instead, when the tick has an event: a leg due to lift off
(or to count a new cycle on the ground), a foot due to land, or the end of an interpolated gait
change. `steady_ticks` runs such ticks one after another, up to the first with an event. Each
expression is the interpreted one's, in the same order, so the two agree to the last bit
(`tests/test_steady_tick.py` checks it against the walker's own tick).
"""

from __future__ import annotations

import math

import numba
import numpy as np
import numpy.typing as npt

from quadgait_env.gait._kernel import tick_kernel

__all__ = [
    "MAX_AIR_PIECES",
    "MAX_AIR_ROWS",
    "MAX_PATH_ROWS",
    "PLAN",
    "PLAN_SIZE",
    "steady_tick",
    "steady_ticks",
]

#: Most cubic pieces of an air path, coefficient rows of one piece, rows of a body-path segment
#: the plan holds (a walker state beyond them runs the interpreted tick).
MAX_AIR_PIECES, MAX_AIR_ROWS, MAX_PATH_ROWS = 4, 4, 6

# ---------------------------------------------------------------- the plan's layout
# A linear ramp (`clock.Ramp`): start, target, t0, duration. A smooth ramp (`clock.SmoothRamp`):
# start, rate, target, t0, duration. A polynomial segment: its rows, three components each.
_PAW = 0  # the paw radius (the tick kernel's lift is paw radius - height)
_PRIOR, _PRIOR_END = 1, 2  # an interpolated gait change in progress (1 / 0) and its end, s
_CYCLE = 3  # the clock's cycle-time ramp (4)
_OFFSETS = 7  # the clock's phase-offset ramps (4 x 4)
_SWAY_SETTLED = 23  # when the sway's ramps have all arrived, s
_SWAY_AMP, _SWAY_BETA = 24, 29  # the sway's amplitude and beta (smooth, 5 each)
_SWAY_OFFSETS = 34  # the sway's phase offsets (smooth, 4 x 5)
_SWAY_DIRS = 54  # the unit neutral directions (4 x 2)
_HEIGHT, _PITCH = 62, 67  # the trunk height and pitch (smooth, 5 each)
# The body path's transition segment: present (1 / 0), t0, duration, 1 / duration, the rows of
# its value and of its first derivative (counts, then the rows), then the tail's arc: its start
# time, pose (3) and body twist (3).
_SEG, _SEG_T0, _SEG_DUR, _SEG_SCALE1, _SEG_N0, _SEG_N1 = 72, 73, 74, 75, 76, 77
_SEG_ROWS0 = 78
_SEG_ROWS1 = _SEG_ROWS0 + 3 * MAX_PATH_ROWS
_TAIL = _SEG_ROWS1 + 3 * MAX_PATH_ROWS  # t0, pose (3), twist (3)
# Each leg: on the ground (1 / 0), its cycle counter, lift-off time, planned air time, the
# number of air-path pieces, then each piece: t0, duration, row count, rows.
_LEGS = _TAIL + 7
_PIECE = 3 + 3 * MAX_AIR_ROWS
_LEG_STRIDE = 5 + MAX_AIR_PIECES * _PIECE
_SWING = _LEGS + 4 * _LEG_STRIDE  # how far along its air path each foot is (4, written back)
#: Size of the plan.
PLAN_SIZE = _SWING + 4
#: The plan's fields, as the packer writes them: name -> start index.
PLAN: dict[str, int] = {
    "paw_radius": _PAW,
    "prior": _PRIOR,
    "prior_end": _PRIOR_END,
    "cycle": _CYCLE,
    "offsets": _OFFSETS,
    "sway_settled": _SWAY_SETTLED,
    "sway_amplitude": _SWAY_AMP,
    "sway_beta": _SWAY_BETA,
    "sway_offsets": _SWAY_OFFSETS,
    "sway_dirs": _SWAY_DIRS,
    "height": _HEIGHT,
    "pitch": _PITCH,
    "segment": _SEG,
    "segment_rows0": _SEG_ROWS0,
    "segment_rows1": _SEG_ROWS1,
    "tail": _TAIL,
    "legs": _LEGS,
    "leg_stride": _LEG_STRIDE,
    "piece": _PIECE,
    "swing": _SWING,
}


@numba.njit(cache=True, nogil=True)
def _ramp(p: npt.NDArray[np.float64], k: int, t: float) -> float:
    """`clock.Ramp` at ``t``."""
    start, target, t0, d = float(p[k]), float(p[k + 1]), float(p[k + 2]), float(p[k + 3])
    if t >= t0 + d:
        return target
    if t <= t0:
        return start
    return start + (target - start) * (t - t0) / d


@numba.njit(cache=True, nogil=True)
def _smooth(p: npt.NDArray[np.float64], k: int, t: float) -> float:
    """`clock.SmoothRamp` at ``t`` (its value)."""
    start, rate, target = float(p[k]), float(p[k + 1]), float(p[k + 2])
    t0, d = float(p[k + 3]), float(p[k + 4])
    if t >= t0 + d or d <= 0.0:
        return target
    if t <= t0:
        return start
    s = (t - t0) / d
    gap, m0 = target - start, rate * d
    return start + gap * s * s * (3.0 - 2.0 * s) + m0 * s * (1.0 - s) * (1.0 - s)


@numba.njit(cache=True, nogil=True)
def _cycles_between(p: npt.NDArray[np.float64], a: float, b: float) -> float:
    """`GaitClock.cycles_between`."""
    start, target = float(p[_CYCLE]), float(p[_CYCLE + 1])
    t0, d = float(p[_CYCLE + 2]), float(p[_CYCLE + 3])
    end = t0 + d
    cycles = 0.0
    if a < end:
        mid = min(b, end)
        slope = 0.0 if d <= 0.0 else (target - start) / d
        ta, tm = _ramp(p, _CYCLE, a), _ramp(p, _CYCLE, mid)
        cycles += (mid - a) / ta if abs(slope) < 1e-12 else math.log(tm / ta) / slope
        a = mid
    if b > a:
        cycles += (b - a) / target
    return cycles


@numba.njit(cache=True, nogil=True)
def _horner(p: npt.NDArray[np.float64], k: int, n: int, s: float) -> tuple[float, float, float]:
    """`PolySegment.values` of ``n`` rows of three components from ``p[k]``, at ``s``."""
    x, y, z = p[k], p[k + 1], p[k + 2]
    for r in range(1, n):
        j = k + 3 * r
        x, y, z = x * s + p[j], y * s + p[j + 1], z * s + p[j + 2]
    return x, y, z


@numba.njit(cache=True, nogil=True)
def _pose_velocity(
    p: npt.NDArray[np.float64], t: float, in_segment: bool
) -> tuple[float, float, float, float, float, float]:
    """`BodyPath.pose_velocity`: on the transition segment, or (its caller has checked that
    ``t`` is not before it) on the tail's arc."""
    if in_segment:
        s = (t - p[_SEG_T0]) / p[_SEG_DUR]
        x, y, th = _horner(p, _SEG_ROWS0, int(p[_SEG_N0]), s)
        vx, vy, w = _horner(p, _SEG_ROWS1, int(p[_SEG_N1]), s)
        k = p[_SEG_SCALE1]
        return x, y, th, vx * k, vy * k, w * k
    tau = t - p[_TAIL]
    px, py, pth = p[_TAIL + 1], p[_TAIL + 2], p[_TAIL + 3]
    bx, by, bw = p[_TAIL + 4], p[_TAIL + 5], p[_TAIL + 6]
    half = 0.5 * bw * tau
    k = tau * (math.sin(half) / half if abs(half) > 1e-6 else 1.0 - half * half / 6.0)
    c, s_ = math.cos(pth + half), math.sin(pth + half)
    dx, dy = c * bx - s_ * by, s_ * bx + c * by
    th = pth + bw * tau
    c, s_ = math.cos(th), math.sin(th)
    vx, vy = c * bx - s_ * by, s_ * bx + c * by
    return px + k * dx, py + k * dy, th, vx, vy, bw


@numba.njit(cache=True, nogil=True)
def _sway(p: npt.NDArray[np.float64], t: float, phase: float) -> tuple[float, float]:
    """`Sway.__call__` with `sway.support_shift`."""
    settled = t >= p[_SWAY_SETTLED]
    if settled:
        amplitude, beta = p[_SWAY_AMP + 2], p[_SWAY_BETA + 2]
    else:
        amplitude, beta = _smooth(p, _SWAY_AMP, t), _smooth(p, _SWAY_BETA, t)
    if amplitude == 0.0:
        return 0.0, 0.0
    centre = (1.0 - beta) / 2.0
    sx = sy = 0.0
    for i in range(4):
        k = _SWAY_OFFSETS + 5 * i
        offset = p[k + 2] if settled else _smooth(p, k, t)
        bump = 0.5 + 0.5 * math.cos(2.0 * math.pi * (phase - offset - centre))
        bump *= bump
        sx -= bump * p[_SWAY_DIRS + 2 * i]
        sy -= bump * p[_SWAY_DIRS + 2 * i + 1]
    return amplitude * sx, amplitude * sy


@numba.njit(cache=True, nogil=True)
def steady_tick(
    p: npt.NDArray[np.float64],
    t: float,
    clock_t: float,
    phase: float,
    feet_w: npt.NDArray[np.float64],
    consts: npt.NDArray[np.float64],
    prev_q: npt.NDArray[np.float64],
    step_max: npt.NDArray[np.float64],
    limit_rate: bool,
    out: npt.NDArray[np.float64],
    roll_radius: float,
    down_before: npt.NDArray[np.bool_],
    down_now: npt.NDArray[np.bool_],
) -> tuple[bool, float, float, float, int, int, bool]:
    """One walker tick to time ``t`` from the plan ``p``, the clock at ``clock_t`` and ``phase``
    (cycles); the rest as `tick_kernel` takes it (``feet_w`` the legs' feet, updated in place).

    Returns:
        (done, the clock's phase at ``t``, height, pitch, clamped legs, rate-limited joints, all
        finite); ``done`` False: the tick has an event, nothing was changed, and the walker's
        interpreted tick must run it.
    """
    if p[_PRIOR] > 0.5 and t >= p[_PRIOR_END]:
        return False, phase, 0.0, 0.0, 0, 0, True
    seg_t0 = p[_SEG_T0]
    in_segment = p[_SEG] > 0.5 and seg_t0 <= t <= seg_t0 + p[_SEG_DUR]
    if not in_segment and t < p[_TAIL] - 1e-12:  # before the body path's tail: the walker raises
        return False, phase, 0.0, 0.0, 0, 0, True
    phase = phase + _cycles_between(p, clock_t, t)
    psi = (
        phase - _ramp(p, _OFFSETS, t),
        phase - _ramp(p, _OFFSETS + 4, t),
        phase - _ramp(p, _OFFSETS + 8, t),
        phase - _ramp(p, _OFFSETS + 12, t),
    )
    for i in range(4):  # any lift-off, new cycle or landing: the interpreted tick's
        k = _LEGS + i * _LEG_STRIDE
        if p[k] > 0.5:
            if math.floor(psi[i]) > p[k + 1]:
                return False, phase, 0.0, 0.0, 0, 0, True
        elif (t - p[k + 2]) / p[k + 3] >= 1.0:
            return False, phase, 0.0, 0.0, 0, 0, True
    for i in range(4):  # the feet in the air, along their paths (never backward)
        k = _LEGS + i * _LEG_STRIDE
        if p[k] > 0.5:
            continue
        duration = p[k + 3]
        u = max(p[_SWING + i], (t - p[k + 2]) / duration)
        p[_SWING + i] = u
        tau = (0.0 if u < 0.0 else 1.0 if u > 1.0 else u) * duration
        n = int(p[k + 4])
        j = k + 5 + (n - 1) * _PIECE
        for m in range(n - 1):
            piece = k + 5 + m * _PIECE
            if tau <= p[piece] + p[piece + 1]:
                j = piece
                break
        x, y, z = _horner(p, j + 3, int(p[j + 2]), (tau - p[j]) / p[j + 1])
        feet_w[i, 0], feet_w[i, 1], feet_w[i, 2] = x, y, z
    pose_velocity = _pose_velocity(p, t, in_segment)
    shift_x, shift_y = _sway(p, t, phase)
    height, pitch = _smooth(p, _HEIGHT, t), _smooth(p, _PITCH, t)
    clamped, limited, finite = tick_kernel(
        feet_w,
        pose_velocity,
        shift_x,
        shift_y,
        p[_PAW] - height,
        pitch,
        psi,
        consts,
        prev_q,
        step_max,
        limit_rate,
        out,
        roll_radius,
        down_before,
        down_now,
    )
    return True, phase, height, pitch, clamped, limited, finite


@numba.njit(cache=True, nogil=True)
def steady_ticks(
    p: npt.NDArray[np.float64],
    n: int,
    t: float,
    dt: float,
    clock_t: float,
    phase: float,
    feet_w: npt.NDArray[np.float64],
    consts: npt.NDArray[np.float64],
    prev_q: npt.NDArray[np.float64],
    step_max: npt.NDArray[np.float64],
    limit_rate: bool,
    outs: npt.NDArray[np.float64],
    roll_radius: float,
    down_before: npt.NDArray[np.bool_],
    down_now: npt.NDArray[np.bool_],
) -> tuple[int, float, float, float, float, int, int, bool]:
    """Up to ``n`` steady ticks of ``dt`` after the walker's time ``t`` (the clock at
    ``clock_t`` and ``phase``), each as `steady_tick` (tick ``k`` filling ``outs[k]``), stopping
    before the first with an event, or after one whose targets are not all finite; from the
    second on the rate limit holds (the first tick's targets are the last ones).

    Returns:
        (ticks run, the time after them, the clock's phase, the last tick's height and pitch,
        clamped legs and rate-limited joints over all of them, all finite).
    """
    k, clamped, limited = 0, 0, 0
    height = pitch = 0.0
    while k < n:
        t_next = t + dt
        done, next_phase, h, pt, c, m, finite = steady_tick(
            p,
            t_next,
            clock_t,
            phase,
            feet_w,
            consts,
            prev_q,
            step_max,
            limit_rate,
            outs[k],
            roll_radius,
            down_before,
            down_now,
        )
        if not done:
            break
        t = clock_t = t_next
        phase, height, pitch = next_phase, h, pt
        clamped += c
        limited += m
        k += 1
        limit_rate = True
        if not finite:
            return k, t, phase, height, pitch, clamped, limited, False
    return k, t, phase, height, pitch, clamped, limited, True

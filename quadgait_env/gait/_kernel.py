"""The walker's per-tick numeric kernel, compiled with Numba.

One call per tick does what would otherwise be some three hundred interpreted float operations:
express the feet in the body frame, solve the closed-form IK of all four legs (the solution and
clamping of `LegKinematics.inverse`, which is its test oracle), limit each joint target's change
to the servo speed, and pack the tick's outputs into one buffer. Compiled once per machine
(``cache=True``) on the first walker's first tick.
"""

from __future__ import annotations

import math

import numba
import numpy as np
import numpy.typing as npt

__all__ = ["OUT_SIZE", "tick_kernel"]

#: Layout of the output buffer: q 0:12, pose 12:15, velocity 15:18, feet_b 18:30,
#: trunk offset 30:32, leg phase 32:36, feet_w 36:48.
OUT_SIZE = 48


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
) -> tuple[int, int, bool]:
    """Fills ``out`` (`OUT_SIZE`) and updates ``prev_q`` in place.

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
        out[18 + 3 * i] = bx
        out[19 + 3 * i] = by
        out[20 + 3 * i] = bz
        out[36 + 3 * i] = fx
        out[37 + 3 * i] = fy
        out[38 + 3 * i] = fz
        k_ = consts[i]
        mx, my, sx, sy, sz = k_[0], k_[1], k_[2], k_[3], k_[4]
        ux, uy, uz, lx_, ly_, lz_ = k_[5], k_[6], k_[7], k_[8], k_[9], k_[10]
        kc0, kh, kal, cmin, cmax = k_[11], k_[12], k_[13], k_[14], k_[15]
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
        reach = math.sqrt(wx * wx + wy * wy + wz * wz)
        dist = math.sqrt(dist2)
        if dist < 1e-12:
            px, py, pz = 0.0, 0.0, -reach
        else:
            scale = reach / dist
            px, py, pz = px * scale, py * scale, pz * scale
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
        angles = (r, e, k)
        for j in range(3):
            lo, hi = k_[16 + j], k_[19 + j]
            v = angles[j]
            if v < lo:
                v, clamped = lo, True
            elif v > hi:
                v, clamped = hi, True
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
            out[idx] = v
        n_clamped += clamped
    finite = True
    for idx in range(12):
        if not math.isfinite(out[idx]):
            finite = False
        prev_q[idx] = out[idx]
    out[12], out[13], out[14] = x, y, th
    out[15], out[16], out[17] = vx, vy, w
    out[30], out[31] = shift_x, shift_y
    for i in range(4):
        out[32 + i] = psi[i] - math.floor(psi[i])
    return n_clamped, n_limited, finite

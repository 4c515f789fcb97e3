"""Closed-form forward and inverse kinematics of the three-joint legs with offsets.

Every leg is solved in its canonical (left) form (`quadgait_env.robots.description`), for
either chain order:

- ``pitch_roll_knee`` (the AIBO): ``p = D (S + Ry(-r) Rx(e) (U + Ry(-k) L))``;
- ``roll_pitch_knee`` (the Go1): ``p = D (S + Rx(e) (H + Ry(-r) (U + Ry(-k) L)))``, ``H``
  lateral.

In both the knee follows from the shoulder-to-paw distance alone (``|H + Ry w|² = |H|² + |w|² +
2 H_y w_y`` because ``Ry`` keeps y): ``a sin k + b cos k = c``. Then, for the AIBO, the elevator
from the lateral component and the rotator from the sagittal ones; for the Go1, the abduction
from the leg's plane in (y, z) (the paw below the hip offset) and the flexion from the sagittal
components.

The chosen branch bends the knee beyond the straight (aligned) leg, keeps the paw below the
shoulder (AIBO: elevator on the ``atan2(a, b) - acos`` branch; Go1: the leg plane's z below the
hip) and takes the rotator in (-π, π].

An unreachable target is never a NaN: the shoulder-to-paw distance is clamped to the knee's
reachable range along the same direction, the elevator's equation to its solvable range, and the
three angles to the joint limits; the leg is flagged as clamped. All arrays broadcast over any
leading batch shape ``(..., 4, 3)`` in leg order ``LF, RF, LH, RH``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from quadgait_env.constants import N_LEGS
from quadgait_env.errors import QuadGaitError
from quadgait_env.robots import RobotDescription, get_robot

__all__ = ["IKResult", "LegKinematics"]

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]

#: Tolerance (m) below which a solved target counts as reached.
_REACH_TOL = 1e-9


@dataclass(frozen=True)
class IKResult:
    """Joint angles ``q`` (..., 4, 3) rad and the per-leg ``clamped`` flags (..., 4)."""

    q: FloatArray
    clamped: BoolArray


def _check_legs(name: str, x: npt.ArrayLike) -> FloatArray:
    arr = np.asarray(x, dtype=np.float64)
    if arr.ndim < 2 or arr.shape[-2:] != (N_LEGS, 3):
        raise QuadGaitError(
            f"{name} must have shape (..., 4, 3) in leg order LF, RF, LH, RH, got {arr.shape}"
        )
    if not np.isfinite(arr).all():
        raise QuadGaitError(f"{name} must be finite (got NaN or inf)")
    return arr


class LegKinematics:
    """FK, IK and Jacobian of all four legs of one robot.

    Args:
        robot: a `RobotDescription` or the name of a known robot (``"ers210"``).
    """

    def __init__(self, robot: RobotDescription | str = "ers210") -> None:
        self.robot = get_robot(robot) if isinstance(robot, str) else robot
        r = self.robot
        self._S = r.shoulder_c
        self._U = r.upper_c
        self._L = r.lower_c
        self._D = r.mirror
        #: True for the ``roll_pitch_knee`` chain (abduction first).
        self.roll_first = r.topology == "roll_pitch_knee"
        #: (4,) m, the lateral hip offset ``H_y`` of the roll-first chain (0 for the AIBO).
        self.hip_y = r.hip_offset_c[:, 1].copy()
        U, L = self._U, self._L
        # Knee: |U + Ry(-k) L|² = |U|² + |L|² + 2 (a sin k + b cos k + Uy Ly).
        self._ka = U[:, 2] * L[:, 0] - U[:, 0] * L[:, 2]
        self._kb = U[:, 0] * L[:, 0] + U[:, 2] * L[:, 2]
        self._kh = np.hypot(self._ka, self._kb)
        self._k_align = np.arctan2(self._ka, self._kb)
        t = self.hip_y
        self._kc0 = (
            np.sum(U * U, axis=1) + np.sum(L * L, axis=1) + 2.0 * U[:, 1] * L[:, 1]
        ) / 2.0 + (t * t / 2.0 + t * (U[:, 1] + L[:, 1]))
        self.q_lower = np.broadcast_to(r.joint_lower, (N_LEGS, 3)).copy()
        self.q_upper = np.broadcast_to(r.joint_upper, (N_LEGS, 3)).copy()
        #: (4,) rad, the knee range of the chosen branch: from the aligned (straightest) leg.
        self.knee_branch_lower = np.maximum(self._k_align, r.knee_ik_lower)
        self.q_lower[:, 2] = self.knee_branch_lower
        kmax = self.q_upper[:, 2]
        self._cos_min = np.cos(kmax - self._k_align)
        #: (4,) m, shortest and longest shoulder-to-paw distance on the branch.
        self.reach_min = np.sqrt(2.0 * (self._kc0 + self._kh * self._cos_min))
        self.reach_max = np.sqrt(
            2.0 * (self._kc0 + self._kh * np.cos(self.knee_branch_lower - self._k_align))
        )
        self._cos_max = np.cos(self.knee_branch_lower - self._k_align)
        #: The knee equation's terms per leg (the compiled kernel's IK reads them too:
        #: `gait._kernel.pack_leg_constants`).
        self.knee_c0, self.knee_h, self.knee_align = self._kc0, self._kh, self._k_align
        self.knee_cos_min, self.knee_cos_max = self._cos_min, self._cos_max
        #: (4, 3) the canonical-form leg vectors and the mirror diagonal per leg.
        self.shoulder_c, self.upper_c, self.lower_c, self.mirror = self._S, U, L, self._D

    # ------------------------------------------------------------------ forward
    def _lower_rotated(self, k: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        L = self._L
        ck, sk = np.cos(k), np.sin(k)
        wx = self._U[:, 0] + ck * L[:, 0] - sk * L[:, 2]
        wy = self._U[:, 1] + L[:, 1] + 0.0 * k
        wz = self._U[:, 2] + sk * L[:, 0] + ck * L[:, 2]
        return wx, wy, wz

    def forward(self, q: npt.ArrayLike) -> FloatArray:
        """Paw-centre positions in the body frame, (..., 4, 3) m, for joint angles (..., 4, 3)."""
        qa = _check_legs("q", q)
        r, e, k = qa[..., 0], qa[..., 1], qa[..., 2]
        wx, wy, wz = self._lower_rotated(k)
        ce, se = np.cos(e), np.sin(e)
        if self.roll_first:
            cr, sr = np.cos(r), np.sin(r)
            ax, ay, az = cr * wx - sr * wz, wy + self.hip_y, sr * wx + cr * wz
            p = np.stack([ax, ce * ay - se * az, se * ay + ce * az], axis=-1) + self._S
            return np.asarray(p * self._D)
        uy = ce * wy - se * wz
        uz = se * wy + ce * wz
        cr, sr = np.cos(r), np.sin(r)
        vx = cr * wx - sr * uz
        vz = sr * wx + cr * uz
        p = np.stack([vx, uy, vz], axis=-1) + self._S
        return np.asarray(p * self._D)

    def jacobian(self, q: npt.ArrayLike) -> FloatArray:
        """d paw / d q per leg, (..., 4, 3, 3): rows x, y, z; columns rotator, elevator, knee."""
        qa = _check_legs("q", q)
        r, e, k = qa[..., 0], qa[..., 1], qa[..., 2]
        L = self._L
        wx, wy, wz = self._lower_rotated(k)
        ck, sk = np.cos(k), np.sin(k)
        ce, se = np.cos(e), np.sin(e)
        cr, sr = np.cos(r), np.sin(r)
        dwx = -sk * L[:, 0] - ck * L[:, 2]
        dwz = ck * L[:, 0] - sk * L[:, 2]
        if self.roll_first:
            return self._jacobian_roll_first(wx, wy, wz, dwx, dwz, cr, sr, ce, se)
        uz = se * wy + ce * wz
        zero = np.zeros_like(r)
        # d/dr of Ry(-r) u
        d_r = np.stack([-sr * wx - cr * uz, zero, cr * wx - sr * uz], axis=-1)
        # d/de: Ry(-r) dRx(e)/de w
        duy_e = -se * wy - ce * wz
        duz_e = ce * wy - se * wz
        d_e = np.stack([-sr * duz_e, duy_e, cr * duz_e], axis=-1)
        # d/dk: Ry(-r) Rx(e) dw/dk
        duy_k = -se * dwz
        duz_k = ce * dwz
        d_k = np.stack([cr * dwx - sr * duz_k, duy_k, sr * dwx + cr * duz_k], axis=-1)
        J = np.stack([d_r, d_e, d_k], axis=-1)
        return np.asarray(J * self._D[..., :, None])

    def _jacobian_roll_first(
        self,
        wx: FloatArray,
        wy: FloatArray,
        wz: FloatArray,
        dwx: FloatArray,
        dwz: FloatArray,
        cr: FloatArray,
        sr: FloatArray,
        ce: FloatArray,
        se: FloatArray,
    ) -> FloatArray:
        """The Jacobian of ``D (S + Rx(e) (H + Ry(-r) w(k)))``."""
        az = sr * wx + cr * wz
        ay = wy + self.hip_y
        # d/dr: Rx(e) dRy(-r)/dr w, whose y component is 0.
        drx, drz = -sr * wx - cr * wz, cr * wx - sr * wz
        d_r = np.stack([drx, -se * drz, ce * drz], axis=-1)
        # d/de: dRx(e)/de a.
        d_e = np.stack([np.zeros_like(az), -se * ay - ce * az, ce * ay - se * az], axis=-1)
        # d/dk: Rx(e) Ry(-r) dw/dk.
        bx, bz = cr * dwx - sr * dwz, sr * dwx + cr * dwz
        d_k = np.stack([bx, -se * bz, ce * bz], axis=-1)
        J = np.stack([d_r, d_e, d_k], axis=-1)
        return np.asarray(J * self._D[..., :, None])

    # ------------------------------------------------------------------ inverse
    def inverse(self, p: npt.ArrayLike) -> IKResult:
        """Joint angles reaching body-frame paw targets ``p`` (..., 4, 3) m, clamped if needed."""
        pa = _check_legs("p", p)
        v = pa * self._D - self._S
        vx, vy, vz = v[..., 0], v[..., 1], v[..., 2]
        dist2 = vx * vx + vy * vy + vz * vz
        # Knee from the distance alone, clamped to the branch's reachable range.
        cos_rel = (dist2 / 2.0 - self._kc0) / self._kh
        cos_cl = np.clip(cos_rel, self._cos_min, self._cos_max)
        clamped = np.abs(cos_cl - cos_rel) > 0.0
        k = self._k_align + np.arccos(cos_cl)
        wx, wy, wz = self._lower_rotated(k)
        t = self.hip_y
        reach = np.sqrt(wx * wx + wy * wy + wz * wz + t * t + 2.0 * t * wy)
        dist = np.sqrt(dist2)
        # A target at the shoulder itself has no direction: reach straight down.
        degenerate = dist < 1e-12
        scale = np.where(degenerate, 0.0, reach / np.where(degenerate, 1.0, dist))
        vx = np.where(degenerate, 0.0, vx * scale)
        vy = np.where(degenerate, 0.0, vy * scale)
        vz = np.where(degenerate, -reach, vz * scale)
        if self.roll_first:
            return self._inverse_roll_first(vx, vy, vz, wx, wy, wz, k, clamped)
        # Elevator: vy = wy cos e - wz sin e.
        ea, eb = -wz, wy
        eh = np.hypot(ea, eb)
        ratio = vy / np.maximum(eh, 1e-12)
        ratio_cl = np.clip(ratio, -1.0, 1.0)
        clamped |= ratio_cl != ratio
        e = np.arctan2(ea, eb) - np.arccos(ratio_cl)
        # Rotator: (vx, vz) = Ry(-r) (wx, uz).
        uz = np.sin(e) * wy + np.cos(e) * wz
        r = np.arctan2(wx * vz - uz * vx, wx * vx + uz * vz)
        q = np.stack([r, e, k], axis=-1)
        q_cl = np.clip(q, self.q_lower, self.q_upper)
        clamped |= np.any(q_cl != q, axis=-1)
        return IKResult(q_cl, clamped)

    def _inverse_roll_first(
        self,
        vx: FloatArray,
        vy: FloatArray,
        vz: FloatArray,
        wx: FloatArray,
        wy: FloatArray,
        wz: FloatArray,
        k: FloatArray,
        clamped: BoolArray,
    ) -> IKResult:
        """Abduction and flexion of the ``roll_pitch_knee`` chain for the target ``v`` (canonical,
        hip-relative, scaled to the knee's reach)."""
        # The leg plane's lateral coordinate is fixed by the hip offset and the knee: a_y; its
        # z is below the hip: a_z = -sqrt(v_y² + v_z² - a_y²).
        ay = wy + self.hip_y
        rho2 = vy * vy + vz * vz - ay * ay
        clamped = clamped | (rho2 < 0.0)
        az = -np.sqrt(np.maximum(rho2, 0.0))
        e = np.arctan2(vz, vy) - np.arctan2(az, ay)
        e = (e + np.pi) % (2.0 * np.pi) - np.pi
        # Flexion: (v_x, a_z) = Ry(-r) (w_x, w_z).
        r = np.arctan2(wx * az - wz * vx, wx * vx + wz * az)
        q = np.stack([r, e, k], axis=-1)
        q_cl = np.clip(q, self.q_lower, self.q_upper)
        clamped = clamped | np.any(q_cl != q, axis=-1)
        return IKResult(q_cl, clamped)

    def reachable(self, p: npt.ArrayLike) -> BoolArray:
        """(..., 4) True where the IK reaches ``p`` without clamping."""
        res = self.inverse(p)
        err = np.linalg.norm(self.forward(res.q) - np.asarray(p), axis=-1)
        return np.asarray(~res.clamped & (err < 1e3 * _REACH_TOL))

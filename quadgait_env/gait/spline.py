"""Vector-valued Hermite segments: the seed's cubic (§2.1) and a C²-stitching quintic.

A segment lives on ``[t0, t0 + duration]`` and is stored as polynomial coefficients in the
normalised time ``s = (t - t0) / duration``. Slopes given in units per second are scaled by the
duration before they enter the basis (the seed's matrix form assumes unit time), so
``segment(t, nu)`` returns the ``nu``-th derivative with respect to *time*. Outside its interval a
segment extrapolates its polynomial.
"""

from __future__ import annotations

from typing import Final

import numpy as np
import numpy.typing as npt

from quadgait_env.errors import QuadGaitError

__all__ = [
    "HERMITE_CUBIC",
    "HERMITE_QUINTIC",
    "PolySegment",
    "cubic_hermite",
    "quintic_hermite",
]

FloatArray = npt.NDArray[np.float64]

#: The seed's matrix: ``H(s) = [s³ s² s 1] · HERMITE_CUBIC · [p0 p1 δp0 δp1]ᵀ``.
HERMITE_CUBIC: Final = np.array(
    [
        [2.0, -2.0, 1.0, 1.0],
        [-3.0, 3.0, -2.0, -1.0],
        [0.0, 0.0, 1.0, 0.0],
        [1.0, 0.0, 0.0, 0.0],
    ]
)
HERMITE_CUBIC.setflags(write=False)

#: Quintic Hermite: ``H(s) = [s⁵ … 1] · HERMITE_QUINTIC · [p0 p1 δp0 δp1 δ²p0 δ²p1]ᵀ``.
HERMITE_QUINTIC: Final = np.array(
    [
        [-6.0, 6.0, -3.0, -3.0, -0.5, 0.5],
        [15.0, -15.0, 8.0, 7.0, 1.5, -1.0],
        [-10.0, 10.0, -6.0, -4.0, -1.5, 0.5],
        [0.0, 0.0, 0.0, 0.0, 0.5, 0.0],
        [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    ]
)
HERMITE_QUINTIC.setflags(write=False)


def _derivative_coeffs(coeffs: FloatArray) -> FloatArray:
    """Coefficients (highest power first) of the s-derivative of a polynomial."""
    degree = coeffs.shape[0] - 1
    powers = np.arange(degree, 0, -1, dtype=np.float64)[:, None]
    return np.asarray(coeffs[:-1] * powers)


class PolySegment:
    """A vector-valued polynomial of time on ``[t0, t0 + duration]``.

    Args:
        t0: start time, s.
        duration: length of the interval, s (> 0).
        coeffs: ``(degree + 1, dim)`` coefficients in normalised time, highest power first.
    """

    __slots__ = ("_coeffs", "_scale", "duration", "t0")

    def __init__(self, t0: float, duration: float, coeffs: FloatArray) -> None:
        if not np.isfinite(duration) or duration <= 0.0:
            raise QuadGaitError(f"segment duration must be a finite value > 0 s, got {duration!r}")
        if not np.isfinite(t0):
            raise QuadGaitError(f"segment start time must be finite, got {t0!r}")
        c0 = np.array(coeffs, dtype=np.float64)
        if c0.ndim != 2:
            raise QuadGaitError(f"coeffs must have shape (degree + 1, dim), got {c0.shape}")
        if not np.isfinite(c0).all():
            raise QuadGaitError("segment coefficients must be finite (got NaN or inf)")
        c1 = _derivative_coeffs(c0)
        c2 = _derivative_coeffs(c1)
        self.t0 = float(t0)
        self.duration = float(duration)
        self._coeffs = (c0, c1, c2)
        self._scale = (1.0, 1.0 / self.duration, 1.0 / self.duration**2)

    @property
    def t1(self) -> float:
        """End time of the interval, s."""
        return self.t0 + self.duration

    @property
    def dim(self) -> int:
        """Number of components."""
        return int(self._coeffs[0].shape[1])

    def __call__(self, t: float, nu: int = 0) -> FloatArray:
        """Value (``nu=0``), first or second time derivative at time ``t``; shape ``(dim,)``."""
        if nu not in (0, 1, 2):
            raise QuadGaitError(f"derivative order nu must be 0, 1 or 2, got {nu!r}")
        s = (t - self.t0) / self.duration
        coeffs = self._coeffs[nu]
        out: FloatArray = coeffs[0].copy()
        for row in coeffs[1:]:
            out *= s
            out += row
        if nu:
            out *= self._scale[nu]
        return out


def _as_points(*arrays: npt.ArrayLike) -> FloatArray:
    stacked = np.array([np.asarray(a, dtype=np.float64).reshape(-1) for a in arrays])
    if not np.isfinite(stacked).all():
        raise QuadGaitError("Hermite end conditions must be finite (got NaN or inf)")
    return stacked


def cubic_hermite(
    t0: float,
    duration: float,
    p0: npt.ArrayLike,
    p1: npt.ArrayLike,
    v0: npt.ArrayLike,
    v1: npt.ArrayLike,
) -> PolySegment:
    """The seed's cubic Hermite segment from ``(p0, v0)`` at ``t0`` to ``(p1, v1)`` at ``t0 + T``.

    Args:
        t0: start time, s.
        duration: ``T``, s (> 0).
        p0, p1: end values, shape ``(dim,)``.
        v0, v1: end slopes in units per second, shape ``(dim,)``.
    """
    g = _as_points(p0, p1, np.multiply(v0, duration), np.multiply(v1, duration))
    return PolySegment(t0, duration, HERMITE_CUBIC @ g)


def quintic_hermite(
    t0: float,
    duration: float,
    p0: npt.ArrayLike,
    p1: npt.ArrayLike,
    v0: npt.ArrayLike,
    v1: npt.ArrayLike,
    a0: npt.ArrayLike,
    a1: npt.ArrayLike,
) -> PolySegment:
    """Quintic Hermite segment that also matches the second derivative at both ends (C²).

    Args:
        t0: start time, s.
        duration: ``T``, s (> 0).
        p0, p1: end values.
        v0, v1: end slopes per second.
        a0, a1: end second derivatives per second squared.
    """
    T = duration
    g = _as_points(
        p0,
        p1,
        np.multiply(v0, T),
        np.multiply(v1, T),
        np.multiply(a0, T * T),
        np.multiply(a1, T * T),
    )
    return PolySegment(t0, duration, HERMITE_QUINTIC @ g)

"""Vector-valued Hermite segments: the seed's cubic (§2.1) and a C²-stitching quintic.

A segment lives on ``[t0, t0 + duration]`` and is stored as polynomial coefficients in the
normalised time ``s = (t - t0) / duration``. Slopes given in units per second are scaled by the
duration before they enter the basis (the seed's matrix form assumes unit time), so
``segment(t, nu)`` returns the ``nu``-th derivative with respect to *time*. Outside its interval a
segment extrapolates its polynomial.
"""

from __future__ import annotations

import math
from typing import Final

import numpy as np
import numpy.typing as npt

from quadgait_env.errors import QuadGaitError

__all__ = [
    "HERMITE_CUBIC",
    "HERMITE_QUINTIC",
    "PolySegment",
    "cubic_hermite",
    "cubic_hermite_fast",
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


def _derivative_rows(rows: list[list[float]]) -> list[list[float]]:
    """Coefficient rows (highest power first) of the s-derivative of a polynomial."""
    degree = len(rows) - 1
    return [[(degree - i) * v for v in row] for i, row in enumerate(rows[:-1])] or [
        [0.0] * len(rows[0])
    ]


class PolySegment:
    """A vector-valued polynomial of time on ``[t0, t0 + duration]``.

    Coefficients are kept as plain lists: a segment has a handful of components and is evaluated
    every tick, where small NumPy arrays cost more than they save.

    Args:
        t0: start time, s.
        duration: length of the interval, s (> 0).
        coeffs: ``(degree + 1, dim)`` coefficients in normalised time, highest power first.
    """

    __slots__ = ("_rows", "_scale", "duration", "t0")

    def __init__(self, t0: float, duration: float, coeffs: npt.ArrayLike) -> None:
        if not math.isfinite(duration) or duration <= 0.0:
            raise QuadGaitError(f"segment duration must be a finite value > 0 s, got {duration!r}")
        if not math.isfinite(t0):
            raise QuadGaitError(f"segment start time must be finite, got {t0!r}")
        c0 = np.asarray(coeffs, dtype=np.float64)
        if c0.ndim != 2:
            raise QuadGaitError(f"coeffs must have shape (degree + 1, dim), got {c0.shape}")
        if not np.isfinite(c0).all():
            raise QuadGaitError("segment coefficients must be finite (got NaN or inf)")
        self._init(float(t0), float(duration), c0.tolist())

    @classmethod
    def _trusted(cls, t0: float, duration: float, rows: list[list[float]]) -> PolySegment:
        """A segment from coefficient rows already known to be finite (no validation)."""
        seg = cls.__new__(cls)
        seg._init(t0, duration, rows)
        return seg

    def _init(self, t0: float, duration: float, rows: list[list[float]]) -> None:
        self.t0 = t0
        self.duration = duration
        # The value's rows, then the derivatives' on first use (an air path is planned at every
        # lift-off and mostly evaluated for its value).
        self._rows: list[list[list[float]] | None] = [rows, None, None]
        self._scale = (1.0, 1.0 / duration, 1.0 / (duration * duration))

    def _rows_of(self, nu: int) -> list[list[float]]:
        rows = self._rows[nu]
        if rows is None:
            rows = _derivative_rows(self._rows_of(nu - 1))
            self._rows[nu] = rows
        return rows

    def rows(self, nu: int = 0) -> tuple[list[list[float]], float]:
        """The Horner rows (highest power first) of the ``nu``-th derivative in normalised time,
        and the factor that turns it into one in time (``1 / duration ** nu``)."""
        return self._rows_of(nu), self._scale[nu]

    @property
    def t1(self) -> float:
        """End time of the interval, s."""
        return self.t0 + self.duration

    @property
    def dim(self) -> int:
        """Number of components."""
        return len(self._rows_of(0)[0])

    @property
    def coeffs(self) -> FloatArray:
        """``(degree + 1, dim)`` coefficients in normalised time, highest power first."""
        return np.array(self._rows_of(0))

    def __call__(self, t: float, nu: int = 0) -> FloatArray:
        """Value (``nu=0``), first or second time derivative at time ``t``; shape ``(dim,)``."""
        if nu not in (0, 1, 2):
            raise QuadGaitError(f"derivative order nu must be 0, 1 or 2, got {nu!r}")
        return np.array(self.values(t, nu))

    def values(self, t: float, nu: int = 0) -> list[float]:
        """Like calling the segment, as a list of floats: cheaper for a few components."""
        s = (t - self.t0) / self.duration
        rows = self._rows[nu] or self._rows_of(nu)
        if len(rows[0]) == 3:  # the body path's and air paths' (x, y, θ or z): Horner unrolled
            it = iter(rows)
            x, y, z = next(it)
            for a, b, c in it:
                x, y, z = x * s + a, y * s + b, z * s + c
            if nu:
                k = self._scale[nu]
                return [x * k, y * k, z * k]
            return [x, y, z]
        out = rows[0]
        for row in rows[1:]:
            out = [o * s + r for o, r in zip(out, row, strict=True)]
        if nu:
            k = self._scale[nu]
            return [o * k for o in out]
        return list(out)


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


def cubic_hermite_fast(
    t0: float,
    duration: float,
    p0: list[float],
    p1: list[float],
    v0: list[float],
    v1: list[float],
) -> PolySegment:
    """`cubic_hermite` for finite plain-float lists, without NumPy or validation: the seed's
    matrix written out, for segments planned inside the per-tick path (air paths)."""
    T = duration
    rows = [[], [], [], list(p0)]  # type: list[list[float]]
    for a, b, c, d in zip(p0, p1, v0, v1, strict=True):
        dc, dd = c * T, d * T
        rows[0].append(2.0 * a - 2.0 * b + dc + dd)
        rows[1].append(-3.0 * a + 3.0 * b - 2.0 * dc - dd)
        rows[2].append(dc)
    return PolySegment._trusted(t0, T, rows)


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

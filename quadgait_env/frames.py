"""Planar frames, written once: rotations between the world (odometry) frame and a body or
heading frame, and angle wrapping.

The walk engine's per-tick path calls the scalar forms with a precomputed ``(cos θ, sin θ)``
pair (plain floats, no arrays); the array forms serve the envs and tasks. Frame suffixes follow
the house convention: ``_w`` world / odometry frame, ``_b`` body or heading frame.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

__all__ = ["to_body", "to_body_xy", "to_world", "to_world_xy", "wrap_angle"]

FloatArray = npt.NDArray[np.float64]


def wrap_angle(angle: float) -> float:
    """``angle`` wrapped into ``[-π, π)``."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def to_world_xy(x_b: float, y_b: float, c: float, s: float) -> tuple[float, float]:
    """A body-frame planar vector in the world frame of a heading with ``cos = c, sin = s``."""
    return c * x_b - s * y_b, s * x_b + c * y_b


def to_body_xy(x_w: float, y_w: float, c: float, s: float) -> tuple[float, float]:
    """A world-frame planar vector in the body frame of a heading with ``cos = c, sin = s``."""
    return c * x_w + s * y_w, -s * x_w + c * y_w


def to_body(vector_w: npt.ArrayLike, yaw: float) -> FloatArray:
    """A world-frame (x, y[, ω]) vector in the heading frame of ``yaw`` (a third entry, an
    angular rate about z, is the same in both frames); same shape as the input."""
    v = np.asarray(vector_w, dtype=np.float64)
    x, y = to_body_xy(float(v[0]), float(v[1]), math.cos(yaw), math.sin(yaw))
    return np.array([x, y, *v[2:].tolist()])


def to_world(vector_b: npt.ArrayLike, yaw: float) -> FloatArray:
    """The inverse of `to_body`."""
    v = np.asarray(vector_b, dtype=np.float64)
    x, y = to_world_xy(float(v[0]), float(v[1]), math.cos(yaw), math.sin(yaw))
    return np.array([x, y, *v[2:].tolist()])

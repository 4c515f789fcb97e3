"""The trunk's shift toward the support polygon (the crawl's centre-of-mass sway).

Each leg pushes the trunk away from its neutral point with a smooth bump centred on the middle
of its swing, so the centre of mass moves into the triangle of the feet that stay down; for
symmetric gaits (trot) the bumps of the paired legs cancel.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from quadgait_env.gait.params import GaitParams

__all__ = ["support_shift", "unit_neutrals"]

_TWO_PI = 2.0 * math.pi


def unit_neutrals(params: GaitParams) -> list[tuple[float, float]]:
    """The direction (unit (x, y), body frame) of each leg's neutral point."""
    out = []
    for x, y in params.neutral_b().tolist():
        norm = math.hypot(x, y)
        out.append((x / norm, y / norm))
    return out


def support_shift(
    amplitude_m: float,
    beta: float,
    neutral_dirs: Sequence[tuple[float, float]],
    psi: Sequence[float],
) -> tuple[float, float]:
    """Body-frame (x, y) shift of the trunk toward the support polygon, m.

    Args:
        amplitude_m: the sway amplitude (``GaitParams.sway_m``) now.
        beta: the duty factor now; the bumps peak in the middle of each swing.
        neutral_dirs: `unit_neutrals` of the gait.
        psi: (4,) the leg phases, cycles.
    """
    if amplitude_m == 0.0:
        return 0.0, 0.0
    centre = (1.0 - beta) / 2.0
    cos = math.cos
    sx = sy = 0.0
    for (nx, ny), phase in zip(neutral_dirs, psi, strict=True):
        bump = 0.5 + 0.5 * cos(_TWO_PI * (phase - centre))
        bump *= bump
        sx -= bump * nx
        sy -= bump * ny
    return amplitude_m * sx, amplitude_m * sy

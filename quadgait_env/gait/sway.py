"""The trunk's shift toward the support polygon (the crawl's centre-of-mass sway).

Each leg pushes the trunk away from its neutral point with a smooth bump centred on the middle
of its swing, so the centre of mass moves into the triangle of the feet that stay down; for
symmetric gaits (trot) the bumps of the paired legs cancel.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from quadgait_env.gait.clock import SmoothRamp, retarget_phases
from quadgait_env.gait.params import GaitParams

__all__ = ["Sway", "support_shift", "unit_neutrals"]

_TWO_PI = 2.0 * math.pi


def unit_neutrals(params: GaitParams) -> list[tuple[float, float]]:
    """The direction (unit (x, y), body frame) of each leg's neutral point."""
    out = []
    for x, y in params.neutral_rows():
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


class Sway:
    """The trunk's shift of a walker (`support_shift`), its inputs moving C¹ through gait changes.

    Args:
        params: the gait in force.
        t: the time it holds from, s.
    """

    def __init__(self, params: GaitParams, t: float) -> None:
        self._amplitude = SmoothRamp(params.sway_m, t)
        self._beta = SmoothRamp(params.beta, t)
        self._offsets = [SmoothRamp(o, t) for o in params.phase_offsets]
        self._dirs = unit_neutrals(params)
        self._settled_at = t

    def retarget(self, t: float, params: GaitParams, duration_s: float, cycles_s: float) -> None:
        """Toward the gait ``params`` from ``t``: amplitude and β over ``duration_s``, the phase
        offsets (the shorter way round) over ``cycles_s``, as the walker's clock."""
        self._amplitude.retarget(t, params.sway_m, duration_s)
        self._beta.retarget(t, params.beta, duration_s)
        retarget_phases(self._offsets, t, params.phase_offsets, cycles_s)
        self._dirs = unit_neutrals(params)
        ramps = (self._amplitude, self._beta, *self._offsets)
        self._settled_at = max(r.end_time for r in ramps)

    def state(self) -> list[float]:
        """The steady tick's plan of the sway (`_steady_kernel.PLAN`): when its ramps have all
        arrived, its amplitude, β and phase-offset ramps (`SmoothRamp.state`), the unit neutral
        directions."""
        out = [self._settled_at, *self._amplitude.state(), *self._beta.state()]
        for ramp in self._offsets:
            out += ramp.state()
        for x, y in self._dirs:
            out += (x, y)
        return out

    def __call__(self, t: float, phase: float) -> tuple[float, float]:
        """Body-frame (x, y) shift at time ``t`` with the clock at ``phase`` (cycles), m."""
        if t >= self._settled_at:  # the per-tick case: no change under way
            amplitude = self._amplitude.target
            if amplitude == 0.0:
                return 0.0, 0.0
            psi = [phase - ramp.target for ramp in self._offsets]
            return support_shift(amplitude, self._beta.target, self._dirs, psi)
        psi = [phase - ramp(t) for ramp in self._offsets]
        return support_shift(self._amplitude(t), self._beta(t), self._dirs, psi)

"""Measurements on the simulated robot that the walker's guarantees are judged by."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from quadgait_env.constants import N_LEGS
from quadgait_env.envs.robot import RobotSim

__all__ = ["FootSlipMeter"]

FloatArray = npt.NDArray[np.float64]


class FootSlipMeter:
    """Sliding of each stance paw: tangential speed of the paw's contact point, integrated over
    each stance (a contact interval of the paw switch). Call it after every physics step.

    The contact point is the material point at the bottom of the paw ball, so rolling is not
    counted as sliding (`RobotSim.paw_contact_velocities`).

    Args:
        min_stance_s: contact intervals shorter than this (bounces, scuffs) are not stances.
    """

    def __init__(self, min_stance_s: float = 0.05) -> None:
        self.min_stance_s = min_stance_s
        self.reset()

    def reset(self) -> None:
        """Forget all stances."""
        self._slide = np.zeros(N_LEGS)
        self._duration = np.zeros(N_LEGS)
        self._in_contact = np.zeros(N_LEGS, dtype=bool)
        self.stances: list[tuple[int, float, float]] = []

    def __call__(self, sim: RobotSim) -> None:
        contact = sim.paw_contacts()
        if contact.any():
            v = sim.paw_contact_velocities()
            speed = np.hypot(v[:, 0], v[:, 1])
            self._slide += np.where(contact, speed * sim.dt, 0.0)
            self._duration += np.where(contact, sim.dt, 0.0)
        ended = self._in_contact & ~contact
        for i in np.flatnonzero(ended):
            self._close(int(i))
        self._in_contact = contact

    def _close(self, i: int) -> None:
        if self._duration[i] >= self.min_stance_s:
            self.stances.append((i, float(self._duration[i]), float(self._slide[i])))
        self._slide[i] = 0.0
        self._duration[i] = 0.0

    def mean_slip_mm(self) -> float:
        """Average sliding per completed stance, mm (NaN before the first stance ends)."""
        if not self.stances:
            return float("nan")
        return 1e3 * float(np.mean([s for _, _, s in self.stances]))

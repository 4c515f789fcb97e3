"""Per-leg down / air state machines (seed §2).

A leg is DOWN or AIR. DOWN: its foot stays fixed in the odometry frame, so its body-frame
position follows from the body path alone (the no-slip kinematic constraint). AIR: the foot
follows the air path planned at lift-off to its target, on the time planned then; it lands when
that time is up.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np
import numpy.typing as npt

from quadgait_env.constants import N_LEGS
from quadgait_env.gait.air_path import AirPath

__all__ = ["LegState", "Legs", "LegsSnapshot"]

FloatArray = npt.NDArray[np.float64]


class LegState(IntEnum):
    """The state of one leg."""

    DOWN = 0
    AIR = 1


@dataclass(frozen=True)
class LegsSnapshot:
    """A frozen copy of the legs' state."""

    state: tuple[LegState, ...]
    feet_w: FloatArray
    cycle: tuple[int, ...]
    swing: tuple[float, ...]


class Legs:
    """The four legs' state machines and foot positions (odometry frame, m)."""

    def __init__(self) -> None:
        self.reset(np.zeros((N_LEGS, 3)), [0] * N_LEGS)

    def reset(self, feet_w: npt.ArrayLike, cycles: list[int]) -> None:
        """All legs DOWN at ``feet_w`` (4, 3), their cycle counters at ``cycles``."""
        #: (4, 3) foot positions in the odometry frame, m.
        self.feet_w = np.array(feet_w, dtype=np.float64).reshape(N_LEGS, 3)
        self.state = [LegState.DOWN] * N_LEGS
        self.cycle = list(cycles)
        self.air: list[AirPath | None] = [None] * N_LEGS
        self.swing = [0.0] * N_LEGS
        self.lift_t = [0.0] * N_LEGS
        #: True for legs on the ground (a list: read for each leg every tick).
        self.is_down = [True] * N_LEGS
        self.lift_offs = 0
        self.touch_downs = 0

    @property
    def down(self) -> npt.NDArray[np.bool_]:
        """(4,) True for legs on the ground (a copy)."""
        return np.array(self.is_down)

    def lift_off(self, i: int, path: AirPath, t: float) -> None:
        """Leg ``i`` leaves the ground along ``path`` at time ``t``."""
        self.state[i] = LegState.AIR
        self.is_down[i] = False
        self.air[i] = path
        self.swing[i] = 0.0
        self.lift_t[i] = t
        self.lift_offs += 1

    def swing_fraction(self, i: int, t: float) -> float:
        """How far airborne leg ``i`` is along its air path at time ``t`` (>= 1: landed)."""
        path = self.air[i]
        assert path is not None, "swing_fraction() on a leg that is down"
        return (t - self.lift_t[i]) / path.duration_s

    def fly(self, i: int, u: float) -> None:
        """Moves airborne leg ``i`` to swing fraction ``u`` (never backward along its path)."""
        path = self.air[i]
        assert path is not None, "fly() on a leg that is down"
        u = max(self.swing[i], u)
        self.swing[i] = u
        self.feet_w[i] = path.values(u)

    def touch_down(self, i: int) -> None:
        """Leg ``i`` lands at its air target and stays there."""
        path = self.air[i]
        assert path is not None, "touch_down() on a leg that is down"
        self.feet_w[i] = path.target_w
        self.state[i] = LegState.DOWN
        self.is_down[i] = True
        self.air[i] = None
        self.swing[i] = 0.0
        self.touch_downs += 1

    def snapshot(self) -> LegsSnapshot:
        """A frozen copy of the state."""
        return LegsSnapshot(
            tuple(self.state), self.feet_w.copy(), tuple(self.cycle), tuple(self.swing)
        )

"""Per-leg down / air state machines (seed §2): each leg decides its own lift-offs and touch-downs.

A leg is DOWN or AIR. DOWN: its foot stays fixed in the odometry frame, so its body-frame
position follows from the body path alone (the no-slip kinematic constraint); it lifts off when
its phase crosses into a new cycle (if the gait lets feet lift at all). AIR: the foot follows the
air path planned at lift-off to its target, on the time planned then; it lands when that time
is up, so a β or cycle-time change in mid-air never rushes a foot, unless the walker re-plans
the rest of the swing (`replace_swing`: a change that would land it past its next lift-off, or
`WalkerConfig.retarget_swing`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from enum import IntEnum

import numpy as np
import numpy.typing as npt

from quadgait_env.constants import N_LEGS
from quadgait_env.frames import to_world_xy
from quadgait_env.gait.air_path import AirPath

__all__ = [
    "LegState",
    "Legs",
    "LegsSnapshot",
    "PlanSwing",
    "neutral_feet_w",
    "start_cycles",
    "start_phase",
]

FloatArray = npt.NDArray[np.float64]

#: Plans leg ``i``'s air path at lift-off, ``frac`` cycles into its new cycle already.
PlanSwing = Callable[[int, float], AirPath]


def neutral_feet_w(pose: Sequence[float], neutral: Sequence[tuple[float, float]]) -> FloatArray:
    """(4, 3) the feet on the ground (z 0) at the ``neutral`` (x, y) points of the body frame
    (`GaitParams.neutral_rows`), the body at the odometry-frame ``pose`` (x, y, θ)."""
    x, y, th = pose
    c, s = math.cos(th), math.sin(th)
    feet = np.zeros((N_LEGS, 3))
    for i, (nx, ny) in enumerate(neutral):
        dx, dy = to_world_xy(nx, ny, c, s)
        feet[i, :2] = x + dx, y + dy
    return feet


def start_cycles(psi: Sequence[float], air_fraction: float) -> list[int]:
    """Each leg's cycle counter for a start with every foot down at the leg phases ``psi``:
    ``floor(ψ)``, so that a leg lifts off when its phase next crosses into a cycle; one less for
    the leg in the first half of its air window (``air_fraction`` = 1 − β; 0: none) when it is
    the only one, which then lifts off at the first step, three feet staying down, instead of
    standing through its swing and another stance. Legs due in the air together (a trot's
    diagonal pair) wait for their next cycle: lifting two at once from a standing start while
    the trunk speeds up tipped the Go1's trots (6 falls in 30 starts against none)."""
    cycles = [math.floor(v) for v in psi]
    due = _due_in_the_air(psi, air_fraction)
    if len(due) == 1:
        cycles[due[0]] -= 1
    return cycles


def _due_in_the_air(psi: Sequence[float], air_fraction: float) -> list[int]:
    """The legs whose phase ``psi`` lies in the first half of their air window at a start."""
    return [i for i, v in enumerate(psi) if v - math.floor(v) < 0.5 * air_fraction]


def start_phase(
    offsets: Sequence[float], air_fraction: float, cycle_time_s: float, first_step_s: float
) -> float:
    """The clock's phase for a start with every foot down (`start_cycles`) at which the first
    lift-off comes at most ``first_step_s`` after the start: 0 unless the legs due in the air
    (phase in the first half of their air window, ``air_fraction`` = 1 − β) are more than one
    and so wait for their next cycle (a trot's diagonal pair); then the other legs' first
    lift-off, ``1 − ψ`` cycles away, is brought forward to ``first_step_s`` by starting the
    clock that much later in its cycle. A trot of cycle time T otherwise stands on all four
    feet for T/2 and its waiting pair for a whole T while the trunk speeds up: half a second
    and more for a slow trot, its feet dragged behind past their reach (ERS-210 trots of
    0.6-1.3 s fell in 220 of 240 full-speed starts so, `benchmarks/trot_starts.py`)."""
    psi = [-o for o in offsets]  # the leg phases at phase 0
    due = _due_in_the_air(psi, air_fraction)
    if len(due) < 2:
        return 0.0
    first = min((1.0 - (v - math.floor(v)) for i, v in enumerate(psi) if i not in due), default=1.0)
    return max(0.0, first - first_step_s / cycle_time_s)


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
    air: tuple[AirPath | None, ...]


class Legs:
    """The four legs' state machines and foot positions (odometry frame, m)."""

    def __init__(self) -> None:
        self.reset(np.zeros((N_LEGS, 3)), [0] * N_LEGS)

    def reset(self, feet_w: npt.ArrayLike, cycles: list[int]) -> None:
        """All legs DOWN at ``feet_w`` (4, 3), their cycle counters at ``cycles``."""
        #: (4, 3) foot positions in the odometry frame, m (read by the per-tick kernel).
        self.feet_w = np.array(feet_w, dtype=np.float64).reshape(N_LEGS, 3)
        # One flag per leg (a list: read for each leg every tick); AIR is `not down`.
        self._down = [True] * N_LEGS
        #: (4,) the down flags as an array, now (read and written by the tick kernel's ball-foot
        #: rolling, `_kernel.tick_kernel`) ...
        self.down_now = np.ones(N_LEGS, dtype=bool)
        #: ... and at the kernel's last rolling of the stance paws.
        self.down_before = np.ones(N_LEGS, dtype=bool)
        self._cycle = list(cycles)
        self._air: list[AirPath | None] = [None] * N_LEGS
        self._swing = [0.0] * N_LEGS
        self._lift_t = [0.0] * N_LEGS
        self.lift_offs = 0
        self.touch_downs = 0
        #: The legs that touched down at the last `step`.
        self.landed: list[int] = []

    @property
    def down(self) -> npt.NDArray[np.bool_]:
        """(4,) True for legs on the ground (a copy)."""
        return np.array(self._down)

    def all_down(self) -> bool:
        """True when every foot is on the ground."""
        return all(self._down)

    def state(self, i: int) -> LegState:
        """The state of leg ``i``."""
        return LegState.DOWN if self._down[i] else LegState.AIR

    def step(self, t: float, psi: Sequence[float], may_lift: bool, plan: PlanSwing) -> None:
        """Runs each leg's state machine at time ``t``.

        Args:
            t: the time now, s.
            psi: (4,) the unwrapped leg phases now, cycles (`GaitClock.leg_phases`).
            may_lift: False while the gait keeps every foot down (β = 1).
            plan: plans a leg's air path at lift-off.
        """
        down, cycle = self._down, self._cycle
        if self.landed:
            self.landed = []
        for i in range(N_LEGS):
            if down[i]:
                n = math.floor(psi[i])
                if n > cycle[i]:
                    cycle[i] = n
                    if may_lift:
                        self._lift_off(i, plan(i, psi[i] - n), t)
                continue
            path = self._air[i]
            assert path is not None
            u = (t - self._lift_t[i]) / path.duration_s
            if u >= 1.0:
                self._touch_down(i, path)
                # A cycle boundary crossed in the air is not a second lift-off.
                cycle[i] = max(cycle[i], math.floor(psi[i]))
            else:
                # Never backward along the path.
                u = max(self._swing[i], u)
                self._swing[i] = u
                self.feet_w[i] = path.values(u)

    def machines(self) -> tuple[list[int], list[float], list[AirPath | None]]:
        """The state machines as the steady tick's plan holds them: each leg's cycle counter,
        lift-off time and air path (None on the ground); copies."""
        return list(self._cycle), list(self._lift_t), list(self._air)

    @property
    def swing_fractions(self) -> list[float]:
        """How far along its air path each foot is (0 on the ground); a copy."""
        return list(self._swing)

    def advanced(self, swing_fractions: list[float]) -> None:
        """The steady tick moved the feet in the air (``feet_w``, in place) to these fractions
        of their air paths, and no leg lifted off or landed."""
        self._swing[:] = swing_fractions
        if self.landed:
            self.landed = []

    def swing_of(self, i: int, t: float) -> tuple[AirPath, float, int] | None:
        """Leg ``i``'s air path, how far along it the foot is at ``t`` (fraction) and the cycle
        it lifted off in; None for a leg on the ground."""
        path = self._air[i]
        if path is None:
            return None
        u = min(1.0, max(self._swing[i], (t - self._lift_t[i]) / path.duration_s))
        return path, u, self._cycle[i]

    def replace_swing(self, i: int, path: AirPath, t: float) -> None:
        """The rest of leg ``i``'s swing follows ``path`` from ``t`` (its time 0; it starts where
        and as the foot is: `swing.replan_air_path`)."""
        if self._air[i] is None:
            raise ValueError(f"leg {i} is on the ground")
        self._air[i] = path
        self._swing[i] = 0.0
        self._lift_t[i] = t

    def _lift_off(self, i: int, path: AirPath, t: float) -> None:
        self._down[i] = False
        self.down_now[i] = False
        self._air[i] = path
        self._swing[i] = 0.0
        self._lift_t[i] = t
        self.lift_offs += 1

    def _touch_down(self, i: int, path: AirPath) -> None:
        self.feet_w[i] = path.target_w
        self._down[i] = True
        self.down_now[i] = True
        self._air[i] = None
        self._swing[i] = 0.0
        self.touch_downs += 1
        self.landed.append(i)

    def snapshot(self) -> LegsSnapshot:
        """A frozen copy of the state."""
        return LegsSnapshot(
            tuple(self.state(i) for i in range(N_LEGS)),
            self.feet_w.copy(),
            tuple(self._cycle),
            tuple(self._swing),
            tuple(self._air),
        )

"""The walker's steady ticks: the plan the compiled `_steady_kernel.steady_tick` runs from.

A tick without events (no lift-off, new cycle on the ground, landing or end of an interpolated
gait change) needs nothing of the walker's objects but their numbers: the clock's cycle-time and
phase-offset ramps, the sway's, height's and pitch's ramps, the body path's transition segment
and tail, and each foot's air path. `SteadyPlan` packs them into one flat array, once after
anything changed them (the walker invalidates it on every request, gait change, reset and
interpreted tick), and ticks from it until the next event. The walker's objects stay the state:
each steady tick writes back the clock's time and phase and the feet's swing fractions, so an
interpreted tick can follow at any moment.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING, ClassVar

import numpy as np
import numpy.typing as npt

from quadgait_env.constants import N_LEGS
from quadgait_env.errors import QuadGaitError
from quadgait_env.gait._kernel import OUT, OUT_SIZE
from quadgait_env.gait._steady_kernel import (
    MAX_AIR_PIECES,
    MAX_AIR_ROWS,
    MAX_PATH_ROWS,
    PLAN,
    PLAN_SIZE,
    steady_ticks,
)

if TYPE_CHECKING:
    from quadgait_env.gait.air_path import AirPath
    from quadgait_env.gait.body_path import BodyPath
    from quadgait_env.gait.change import GaitChange
    from quadgait_env.gait.clock import GaitClock, SmoothRamp
    from quadgait_env.gait.joint_targets import JointTargets
    from quadgait_env.gait.legs import Legs
    from quadgait_env.gait.spline import PolySegment
    from quadgait_env.gait.sway import Sway
    from quadgait_env.gait.walker_types import WalkerCounters, WalkerOutput

__all__ = ["SteadyPlan", "interpreted_ticks"]

FloatArray = npt.NDArray[np.float64]

_PIECE, _LEGS, _LEG_STRIDE = PLAN["piece"], PLAN["legs"], PLAN["leg_stride"]
_SEG, _SEG_ROWS1, _TAIL = PLAN["segment"], PLAN["segment_rows1"], PLAN["tail"]
_Q = OUT["joint_targets"]
_NO_TARGETS = np.zeros((0, 3 * N_LEGS))  # (no tick ran)


def _rows(out: list[float], rows: list[list[float]]) -> None:
    """Appends ``rows`` (three components each)."""
    for row in rows:
        out += row


@contextlib.contextmanager
def interpreted_ticks() -> Iterator[None]:
    """Every walker tick the interpreted one while inside (no plan packs or counts as valid):
    the baseline the benchmarks time the steady tick against, with the same outputs to the
    bit."""
    before = SteadyPlan.compiled
    SteadyPlan.compiled = False
    try:
        yield
    finally:
        SteadyPlan.compiled = before


class SteadyPlan:
    """The steady tick's plan of one walker (`_steady_kernel.PLAN`), and the tick from it.

    Args:
        paw_radius: the robot's paw radius, m.
        leg_constants: the tick kernel's per-leg constants (`_kernel.pack_leg_constants`).
    """

    #: False: no plan packs, every tick is interpreted (`interpreted_ticks`).
    compiled: ClassVar[bool] = True

    def __init__(self, paw_radius: float, leg_constants: FloatArray) -> None:
        self._paw, self._consts = float(paw_radius), leg_constants
        self._clock: GaitClock | None = None
        self._legs: Legs | None = None
        #: The plan (`PLAN_SIZE`); the kernel advances its swing fractions in place.
        self.array = np.zeros(PLAN_SIZE)
        self._valid = False
        self._event_at = math.nan  # (the clock's time when `ticks` stopped before an event)
        self._swing = slice(PLAN["swing"], PLAN["swing"] + N_LEGS)
        # The air path whose pieces each leg's fields hold (None: none, or not whole).
        self._routes: list[AirPath | None] = [None] * N_LEGS

    @property
    def valid(self) -> bool:
        """True while the plan holds the walker's state (and ticks run compiled)."""
        return self._valid and SteadyPlan.compiled

    def invalidate(self) -> None:
        """The walker's state changed: pack again before the next steady tick."""
        self._valid, self._event_at = False, math.nan

    def pack(
        self,
        clock: GaitClock,
        sway: Sway,
        height: SmoothRamp,
        pitch: SmoothRamp,
        path: BodyPath,
        legs: Legs,
        changes: GaitChange,
    ) -> bool:
        """Packs the walker's parts (the clock and the legs are kept: `ticks` advances them);
        False (the plan stays invalid) while a gait change waits (`GaitChange.pending`, whose
        readiness only the interpreted tick checks), where `ticks` last stopped before an event
        (the clock still at that time), or when a segment has more rows than the plan holds."""
        self._valid = False
        if clock.t == self._event_at or changes.pending is not None or not SteadyPlan.compiled:
            return False
        plan = self.array
        head = [self._paw, 1.0 if changes.prior is not None else 0.0, changes.end]
        head += clock.cycle_time.state()
        for ramp in clock.offsets:
            head += ramp.state()
        head += sway.state()
        head += height.state()
        head += pitch.state()
        plan[:_SEG] = head
        if not self._pack_path(path.segment):
            return False
        plan[_TAIL : _TAIL + 7] = path.tail_state()
        cycle, lift_t, air = legs.machines()
        for i in range(N_LEGS):
            k, route = _LEGS + i * _LEG_STRIDE, air[i]
            if route is None:  # (the kernel reads no air path of a leg on the ground)
                plan[k : k + 5] = (1.0, float(cycle[i]), 0.0, 1.0, 0.0)
                continue
            pieces = route.segments
            if len(pieces) > MAX_AIR_PIECES:
                return False
            plan[k : k + 5] = (0.0, float(cycle[i]), lift_t[i], route.duration_s, len(pieces))
            if self._routes[i] is not route:  # (an air path is frozen: packed once)
                self._routes[i] = None
                for j, seg in enumerate(pieces):
                    rows, _ = seg.rows(0)
                    if len(rows) > MAX_AIR_ROWS or len(rows[0]) != 3:
                        return False
                    piece = [seg.t0, seg.duration, float(len(rows))]
                    _rows(piece, rows)
                    at = k + 5 + j * _PIECE
                    plan[at : at + len(piece)] = piece
                self._routes[i] = route
        plan[self._swing] = legs.swing_fractions
        self._clock, self._legs = clock, legs
        self._valid = True
        return True

    def _pack_path(self, seg: PolySegment | None) -> bool:
        plan = self.array
        if seg is None:
            plan[_SEG] = 0.0
            return True
        rows0, _ = seg.rows(0)
        rows1, scale1 = seg.rows(1)
        if len(rows0) > MAX_PATH_ROWS or len(rows0[0]) != 3:
            return False
        out = [1.0, seg.t0, seg.duration, scale1, float(len(rows0)), float(len(rows1))]
        _rows(out, rows0)
        plan[_SEG : _SEG + len(out)] = out
        out = []
        _rows(out, rows1)
        plan[_SEG_ROWS1 : _SEG_ROWS1 + len(out)] = out
        return True

    def run(
        self,
        parts: tuple[GaitClock, Sway, SmoothRamp, SmoothRamp, BodyPath, Legs],
        changes: GaitChange,
        timing: tuple[float, float, int],
        targets: JointTargets,
        last: WalkerOutput,
        counters: Callable[[], WalkerCounters],
    ) -> tuple[float, WalkerOutput, FloatArray]:
        """`Walker.steady_ticks`: ``parts`` the walker's clock, sway, height, pitch, body path
        and legs (as `pack` takes them), ``timing`` its time, the tick ``dt`` and the most
        ticks ``n`` (both checked), ``last`` its last output; packs the plan unless it is valid,
        then `ticks`. Returns the walker's time and last output after them, and their (k, 12)
        joint targets (k = 0: none ran, the walker as it was)."""
        t, dt, n = timing
        if not (isinstance(dt, (float, int)) and math.isfinite(dt) and dt > 0.0):
            raise QuadGaitError(f"dt must be a finite number of seconds > 0, got {dt!r}")
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
            raise QuadGaitError(f"n must be a whole number of ticks >= 1, got {n!r}")
        follows = self.valid  # (then the last tick was steady too, and nothing changed since)
        if not (follows or self.pack(*parts, changes)):
            return t, last, _NO_TARGETS
        held = last.counters if follows else None
        t_end, out, joint_targets = self.ticks(t, dt, int(n), targets, held, counters)
        return (t, last, joint_targets) if out is None else (t_end, out, joint_targets)

    def ticks(
        self,
        t: float,
        dt: float,
        n: int,
        targets: JointTargets,
        last: WalkerCounters | None,
        counters: Callable[[], WalkerCounters],
    ) -> tuple[float, WalkerOutput | None, FloatArray]:
        """Up to ``n`` of the walker's ticks of ``dt`` after its time ``t`` from the (valid)
        plan, up to the first with an event (the plan is then invalidated and the next `pack`
        declines: that tick is the interpreted one's), the joint targets by ``targets``; the
        clock and the legs advanced. ``last``: the walker's totals at the last tick if it was
        steady too (they still hold unless these ticks clamp or limit), else None;
        ``counters`` reads them.

        Returns:
            (the walker's time after them, the last one's output (None: none ran), the (k, 12)
            joint targets of the k ticks run, in order).
        """
        clock, legs = self._clock, self._legs
        assert self.valid and clock is not None and legs is not None, "pack the plan first"
        q, step_max, limit, roll_radius = targets.kernel_state(dt)
        outs = np.empty((n, OUT_SIZE))
        k, t, phase, height, pitch, clamped, limited, finite = steady_ticks(
            self.array,
            n,
            t,
            dt,
            clock.t,
            clock.phase,
            legs.feet_w,
            self._consts,
            q,
            step_max,
            limit,
            outs,
            roll_radius,
            legs.down_before,
            legs.down_now,
        )
        if k < n and finite:  # (the tick after these has an event: no pack before it)
            self._valid, self._event_at = False, t
        if k == 0:
            return t, None, outs[:0, _Q]
        clock.t, clock.phase = t, phase
        legs.advanced(self.array[self._swing].tolist())
        if last is not None and not clamped and not limited:
            held = last

            def counters() -> WalkerCounters:  # (the totals of the last tick hold)
                return held

        kernel = (clamped, limited, finite)
        out = targets.finish(t, outs[k - 1], kernel, legs, height, pitch, counters)
        return t, out, outs[:k, _Q]

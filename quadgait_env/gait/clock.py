"""Gait timing (seed §2.3): the cycle phase, per-leg phase offsets, and live β and cycle time.

The clock integrates the cycle phase ``Φ`` (in cycles, never wrapped) at the rate
``1 / cycle_time``. β, the cycle time and the phase offsets change by linear interpolation over
time (`Ramp`), so a change never makes the phase jump: the leg phases ``ψ_i = Φ - offset_i`` stay
continuous and the legs' state machines see a smooth clock.

Leg ``i`` is due to lift off when ``ψ_i`` crosses an integer; it is in the air for the first
``1 - β`` of each of its cycles.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

__all__ = ["GaitClock", "Ramp", "phase_step"]


def phase_step(start: float, end: float) -> float:
    """The signed change from phase ``start`` to ``end`` (cycles) the shorter way round the
    cycle, in [-0.5, 0.5)."""
    return (end - start + 0.5) % 1.0 - 0.5


class Ramp:
    """A scalar that moves linearly from its current value to a target over a duration.

    Args:
        value: the initial (and target) value.
        t: the time it holds from.
    """

    __slots__ = ("_duration", "_start", "_t0", "target")

    def __init__(self, value: float, t: float = 0.0) -> None:
        self._start = float(value)
        self.target = float(value)
        self._t0 = float(t)
        self._duration = 0.0

    @property
    def end_time(self) -> float:
        """When the ramp reaches its target, s."""
        return self._t0 + self._duration

    @property
    def slope(self) -> float:
        """Rate of change while ramping, units per second."""
        return 0.0 if self._duration <= 0.0 else (self.target - self._start) / self._duration

    def __call__(self, t: float) -> float:
        """The value at time ``t``."""
        if t >= self._t0 + self._duration:
            return self.target
        if t <= self._t0:
            return self._start
        return self._start + (self.target - self._start) * (t - self._t0) / self._duration

    def retarget(self, t: float, target: float, duration_s: float) -> None:
        """Ramp from the value at ``t`` (so without a jump) to ``target`` over ``duration_s``."""
        self._start = self(t)
        self._t0 = float(t)
        self.target = float(target)
        self._duration = max(0.0, float(duration_s)) if target != self._start else 0.0


class GaitClock:
    """The walk cycle's clock.

    Args:
        beta: duty factor β.
        cycle_time_s: cycle duration.
        phase_offsets: lift-off phase of each leg (LF, RF, LH, RH), cycles.
        t: start time, s.
    """

    def __init__(
        self, beta: float, cycle_time_s: float, phase_offsets: Sequence[float], t: float = 0.0
    ) -> None:
        self.reset(beta, cycle_time_s, phase_offsets, t)

    def reset(
        self, beta: float, cycle_time_s: float, phase_offsets: Sequence[float], t: float = 0.0
    ) -> None:
        """Phase 0 at time ``t`` with the given timing, no ramps."""
        self.t = float(t)
        self.phase = 0.0
        self.beta = Ramp(beta, t)
        self.cycle_time = Ramp(cycle_time_s, t)
        self.offsets = [Ramp(o, t) for o in phase_offsets]

    def set_timing(
        self,
        beta: float,
        cycle_time_s: float,
        phase_offsets: Sequence[float],
        duration_s: float,
        offsets_duration_s: float,
    ) -> None:
        """Interpolate to new timing from now: β and cycle time over ``duration_s``, the phase
        offsets over ``offsets_duration_s``, each offset along the shorter way round the cycle."""
        t = self.t
        self.beta.retarget(t, beta, duration_s)
        self.cycle_time.retarget(t, cycle_time_s, duration_s)
        for ramp, new in zip(self.offsets, phase_offsets, strict=True):
            now = ramp(t)
            ramp.retarget(t, now + phase_step(now, new), offsets_duration_s)

    def advance(self, t: float) -> None:
        """Move the clock to time ``t`` (>= its time), integrating the phase exactly."""
        self.phase += self.cycles_between(self.t, t)
        self.t = t

    def cycles_between(self, a: float, b: float) -> float:
        """Cycles elapsed from time ``a`` to ``b`` under the scheduled cycle-time ramp."""
        ramp = self.cycle_time
        end = ramp.end_time
        cycles = 0.0
        if a < end:
            mid = min(b, end)
            slope = ramp.slope
            Ta, Tm = ramp(a), ramp(mid)
            cycles += (mid - a) / Ta if abs(slope) < 1e-12 else math.log(Tm / Ta) / slope
            a = mid
        if b > a:
            cycles += (b - a) / ramp.target
        return cycles

    def time_to_cycles(self, cycles: float) -> float:
        """Seconds from now until the phase has advanced by ``cycles`` (>= 0), exact under the
        scheduled cycle-time ramp (the predictor used for foot placement)."""
        if cycles <= 0.0:
            return 0.0
        ramp = self.cycle_time
        t = self.t
        slope = ramp.slope
        T_now = ramp(t)
        if t < ramp.end_time and abs(slope) > 1e-12:
            in_ramp = math.log(ramp.target / T_now) / slope
            if cycles <= in_ramp:
                return T_now * math.expm1(slope * cycles) / slope
            return (ramp.end_time - t) + (cycles - in_ramp) * ramp.target
        if t < ramp.end_time:
            in_ramp = (ramp.end_time - t) / T_now
            if cycles <= in_ramp:
                return cycles * T_now
            return (ramp.end_time - t) + (cycles - in_ramp) * ramp.target
        return cycles * ramp.target

    def leg_phases(self) -> list[float]:
        """Unwrapped leg phases ``ψ_i = Φ - offset_i`` now, in cycles, leg order LF, RF, LH, RH."""
        t, phase = self.t, self.phase
        return [phase - ramp(t) for ramp in self.offsets]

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

__all__ = ["GaitClock", "Ramp", "SmoothRamp", "phase_step", "retarget_phases"]


def phase_step(start: float, end: float) -> float:
    """The signed change from phase ``start`` to ``end`` (cycles) the shorter way round the
    cycle, in [-0.5, 0.5)."""
    return (end - start + 0.5) % 1.0 - 0.5


def retarget_phases(
    ramps: Sequence[Ramp | SmoothRamp], t: float, phases: Sequence[float], duration_s: float
) -> None:
    """Each (unwrapped) phase ramp toward its new phase the shorter way round the cycle (one
    already at rest on it stays as it is: the same ramp, without the work at every gait action)."""
    for ramp, new in zip(ramps, phases, strict=True):
        if ramp.target == new and t >= ramp.end_time:
            continue
        now = ramp(t)
        ramp.retarget(t, now + phase_step(now, new), duration_s)


class _Target:
    """A scalar on its way from a start value (at ``_t0``) to ``target`` over ``_duration``."""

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


class Ramp(_Target):
    """A scalar that moves linearly from its current value to a target over a duration.

    Args:
        value: the initial (and target) value.
        t: the time it holds from.
    """

    __slots__ = ()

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

    def state(self) -> tuple[float, float, float, float]:
        """(start, target, start time, duration): the ramp as the steady tick's plan holds it."""
        return self._start, self.target, self._t0, self._duration

    def retarget(self, t: float, target: float, duration_s: float) -> None:
        """Ramp from the value at ``t`` (so without a jump) to ``target`` over ``duration_s``."""
        self._start = self(t)
        self._t0 = float(t)
        self.target = float(target)
        self._duration = max(0.0, float(duration_s)) if target != self._start else 0.0


class SmoothRamp(_Target):
    """A scalar that moves C¹ from its current value and rate to a target over a duration: a
    cubic Hermite from ``(value, rate)`` now to ``(target, 0)``, so a retarget mid-way bends the
    motion without a step in its rate (the trunk's height, pitch and sway: a linear ramp steps
    the commanded trunk velocity where it starts and ends).

    A rate toward the target too fast to stop on it in the duration (``|rate| D > 3 |Δ|``, where
    the cubic would overshoot) shortens the ramp to ``3 |Δ| / |rate|``, which lands on the target
    with its rate still continuous. A zero duration jumps.

    Args:
        value: the initial (and target) value.
        t: the time it holds from.
    """

    __slots__ = ("_rate",)

    def __init__(self, value: float, t: float = 0.0) -> None:
        super().__init__(value, t)
        self._rate = 0.0

    def __call__(self, t: float, nu: int = 0) -> float:
        """The value (``nu=0``) or its rate per second (1) at time ``t``."""
        d = self._duration
        if t >= self._t0 + d or d <= 0.0:
            return self.target if nu == 0 else 0.0
        if t <= self._t0:
            return self._start if nu == 0 else self._rate
        s = (t - self._t0) / d
        gap, m0 = self.target - self._start, self._rate * d
        if nu == 0:
            # (2s³ - 3s² + 1) p0 + (s³ - 2s² + s) m0 + (3s² - 2s³) p1
            return self._start + gap * s * s * (3.0 - 2.0 * s) + m0 * s * (1.0 - s) * (1.0 - s)
        return (6.0 * gap * s * (1.0 - s) + m0 * (1.0 - s) * (1.0 - 3.0 * s)) / d

    def state(self) -> tuple[float, float, float, float, float]:
        """(start, rate, target, start time, duration): the ramp as the steady tick's plan holds
        it."""
        return self._start, self._rate, self.target, self._t0, self._duration

    def retarget(self, t: float, target: float, duration_s: float) -> None:
        """Ramp from the value and rate at ``t`` to ``target`` over ``duration_s``."""
        value, rate = self(t), self(t, 1)
        self._start, self._rate, self._t0 = value, rate, float(t)
        self.target = float(target)
        gap = self.target - value
        duration = max(0.0, float(duration_s))
        if gap * rate > 0.0 and abs(rate) * duration > 3.0 * abs(gap):
            duration = 3.0 * abs(gap) / abs(rate)
        if gap == 0.0 and rate == 0.0:
            duration = 0.0
        self._duration = duration


class GaitClock:
    """The walk cycle's clock.

    Args:
        beta: duty factor β.
        cycle_time_s: cycle duration.
        phase_offsets: lift-off phase of each leg (LF, RF, LH, RH), cycles.
        t: start time, s.
        phase: the cycle phase at ``t``, cycles.
    """

    def __init__(
        self,
        beta: float,
        cycle_time_s: float,
        phase_offsets: Sequence[float],
        t: float = 0.0,
        phase: float = 0.0,
    ) -> None:
        self.reset(beta, cycle_time_s, phase_offsets, t, phase)

    def reset(
        self,
        beta: float,
        cycle_time_s: float,
        phase_offsets: Sequence[float],
        t: float = 0.0,
        phase: float = 0.0,
    ) -> None:
        """Phase ``phase`` at time ``t`` with the given timing, no ramps."""
        self.t = float(t)
        self.phase = float(phase)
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
        retarget_phases(self.offsets, t, phase_offsets, offsets_duration_s)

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

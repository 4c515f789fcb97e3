"""Walk → stand, as the seed stops (§2.3: "β varied from 0.75 ... to 1 (all feet on the ground
while stopped)"): a small sequence with named phases.

1. `StopPhase.SLOWING`: the body path is asked for a zero twist and the crawl's sway ramps out;
   wait until the planned body velocity is (almost) zero.
2. `StopPhase.STEPPING_BACK`: the legs keep stepping, each lift-off placing its foot on its
   neutral point; wait for four touchdowns (every leg once).
3. `StopPhase.FEET_DOWN`: β → 1, so no leg lifts again; wait until every foot is down.

Each waiting phase gives up after ``timeout_cycles`` gait cycles from the start of the stop.
"""

from __future__ import annotations

from enum import StrEnum

from quadgait_env.gait.params import GaitParams
from quadgait_env.gait.walker import Walker

__all__ = ["StopPhase", "StopSequence"]

#: Planned body speeds (m/s, rad/s) below this count as stopped.
_STOPPED = 1e-4


class StopPhase(StrEnum):
    """Where a stop is."""

    SLOWING = "slowing"
    STEPPING_BACK = "stepping_back"
    FEET_DOWN = "feet_down"
    DONE = "done"


class StopSequence:
    """Brings a walking `Walker` to a stand on its neutral stance.

    Args:
        walker: the walker to stop (asked for a zero twist at once).
        params: the gait being walked; the stop keeps it, without sway, until β goes to 1.
        t: the time the stop starts, s.
        timeout_cycles: each phase waits at most this many gait cycles from ``t``.
    """

    def __init__(self, walker: Walker, params: GaitParams, t: float, timeout_cycles: float) -> None:
        self._walker = walker
        self._params = params.replace(sway_m=0.0)
        self._t0 = t
        self._timeout_cycles = timeout_cycles
        self._touchdowns = 0
        self.phase = StopPhase.SLOWING
        walker.request(velocity=(0.0, 0.0, 0.0))
        walker.set_params(self._params)

    def step(self, t: float) -> bool:
        """Advances the stop at time ``t``; True once every foot is down with β = 1."""
        w = self._walker
        timeout = t - self._t0 > self._timeout_cycles * w.cycle_time_now()
        if self.phase is StopPhase.SLOWING:
            if float(abs(w.planned_velocity()).max()) < _STOPPED or timeout:
                self._touchdowns = w.counters.touch_downs
                stepping = w.params.beta < 1.0
                self.phase = StopPhase.STEPPING_BACK if stepping else StopPhase.FEET_DOWN
        elif self.phase is StopPhase.STEPPING_BACK:
            if w.counters.touch_downs - self._touchdowns >= 4 or timeout:
                w.set_params(self._params.replace(beta=1.0))
                self.phase = StopPhase.FEET_DOWN
        elif self.phase is StopPhase.FEET_DOWN and w.all_down():
            self.phase = StopPhase.DONE
        return self.phase is StopPhase.DONE

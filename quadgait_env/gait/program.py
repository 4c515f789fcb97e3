"""Transition programs: timed sequences of walker requests, to exercise and benchmark the engine.

A program is a list of `Event` sorted by time; `ProgramPlayer` feeds them to a walker at the
ticks when they fall due. `random_transition_program` builds the seed-style stress test: velocity
requests at random instants (mid-swing included), a burst of requests at every tick, β and
cycle-time changes, and a crawl → trot → crawl switch.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from quadgait_env.gait.params import GAIT_PATTERNS, GaitParams
from quadgait_env.gait.walker import Walker

__all__ = [
    "Event",
    "EventKind",
    "ProgramPlayer",
    "random_transition_program",
    "scripted_tour",
    "walker_program",
]


class EventKind(StrEnum):
    """What an event asks of the walker."""

    VELOCITY = "velocity"  # request((vx, vy, ω))
    PARAMS = "params"  # set_params(...)


@dataclass(frozen=True)
class Event:
    """One timed request: a body twist, or gait parameters."""

    t: float
    kind: EventKind
    velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    params: GaitParams | None = None
    label: str = ""


#: The trot used by the programs' gait switch (β >= 0.5, the seed's trot), for a crawl of
#: the seed's 1.2 s cycle (the cycle time scales with the crawl's).
PROGRAM_TROT = {"beta": 0.65, "cycle_time_s": 0.5, "sway_m": 0.0}

#: The largest random request of the transition program on the ERS-210, (vx, vy, ω).
ERS210_PROGRAM_TWIST = (0.07, 0.04, 0.6)


def scripted_tour(
    base: GaitParams,
    t0: float = 0.0,
    max_twist: tuple[float, float, float] = ERS210_PROGRAM_TWIST,
) -> list[Event]:
    """Forward, sideways, turn in place, an arc, and a stop: 20 s; the requests scale with
    ``max_twist`` (the robot's `EnvScales.program_twist`)."""
    sx, sy, sw = (m / e for m, e in zip(max_twist, ERS210_PROGRAM_TWIST, strict=True))
    steps = [
        (0.0, (0.06 * sx, 0.0, 0.0), "forward"),
        (5.0, (0.0, 0.03 * sy, 0.0), "sideways"),
        (9.0, (0.0, 0.0, 0.5 * sw), "turn in place"),
        (13.0, (0.05 * sx, 0.0, 0.25 * sw), "arc"),
        (18.0, (0.0, 0.0, 0.0), "stop"),
    ]
    return [Event(t0 + t, EventKind.VELOCITY, v, label=label) for t, v, label in steps]


def random_transition_program(
    rng: np.random.Generator,
    base: GaitParams,
    duration_s: float = 60.0,
    t0: float = 0.0,
    mean_interval_s: float = 0.45,
    tick_s: float = 0.008,
    max_twist: tuple[float, float, float] = ERS210_PROGRAM_TWIST,
) -> list[Event]:
    """At least 100 random transitions over ``duration_s``.

    Velocity requests at exponentially distributed instants (so they fall at any point of a
    swing), one second of requests at every tick, β and cycle-time changes, and a switch from
    the crawl to a trot at a third of the way and back at two thirds. Cycle times scale with
    the crawl's (the seed's 1.2 s: 1.0 to 1.5 s crawling, 0.45 to 0.6 s trotting).

    Args:
        rng: the only source of randomness.
        base: the crawl's parameters.
        duration_s: length of the program.
        t0: its start time.
        mean_interval_s: mean time between random requests.
        tick_s: the control tick, for the every-tick burst.
        max_twist: the largest random request (the robot's `EnvScales.program_twist`).
    """
    twist_max = np.asarray(max_twist, dtype=np.float64)
    time_scale = base.cycle_time_s / 1.2
    events: list[Event] = []
    t = t0
    end = t0 + duration_s
    while True:
        t += float(rng.exponential(mean_interval_s))
        if t >= end:
            break
        roll = rng.random()
        if roll < 0.8:
            twist = rng.uniform(-1.0, 1.0, 3) * twist_max
            if rng.random() < 0.15:  # slow and zero commands
                twist *= rng.choice([0.0, 0.1])
            vx, vy, w = (float(v) for v in twist)
            events.append(Event(t, EventKind.VELOCITY, (vx, vy, w), label="random"))
        else:
            events.append(Event(t, EventKind.PARAMS, label="timing"))
    burst_start = t0 + 0.15 * duration_s
    # The ERS-210's burst (0.05 m/s, ω 0.4 sin) scaled component-wise (exactly 1 there).
    sx, sw = twist_max[0] / ERS210_PROGRAM_TWIST[0], twist_max[2] / ERS210_PROGRAM_TWIST[2]
    twist0 = np.array([0.05 * sx, 0.0, 0.0])
    for k in range(round(1.0 / tick_s)):
        w = 0.4 * sw * np.sin(2 * np.pi * k * tick_s)
        events.append(
            Event(
                burst_start + k * tick_s, EventKind.VELOCITY, (*twist0[:2], w), label="every tick"
            )
        )
    # Timing changes, then the gait switch, resolved in time order against the current gait.
    events.sort(key=lambda e: e.t)
    switch_on, switch_off = t0 + duration_s / 3, t0 + 2 * duration_s / 3
    out: list[Event] = []
    trot = base.replace(
        phase_offsets=GAIT_PATTERNS["trot"],
        **{**PROGRAM_TROT, "cycle_time_s": PROGRAM_TROT["cycle_time_s"] * time_scale},
    )
    pending = [(switch_on, trot, "crawl -> trot"), (switch_off, base, "trot -> crawl")]
    current = base
    for ev in events:
        while pending and pending[0][0] <= ev.t:
            ts, current, label = pending.pop(0)
            out.append(Event(ts, EventKind.PARAMS, params=current, label=label))
        if ev.kind is EventKind.PARAMS:
            trotting = current.pattern == "trot"
            beta_range = (0.6, 0.7) if trotting else (0.75, 0.9)
            low, high = (0.45, 0.6) if trotting else (1.0, 1.5)
            new = current.replace(
                beta=float(rng.uniform(*beta_range)),
                cycle_time_s=float(rng.uniform(low * time_scale, high * time_scale)),
            )
            out.append(Event(ev.t, EventKind.PARAMS, params=new, label=ev.label))
        else:
            out.append(ev)
    for ts, params, label in pending:
        out.append(Event(ts, EventKind.PARAMS, params=params, label=label))
    out.sort(key=lambda e: e.t)
    return out


def walker_program(
    walker: Walker, rng: np.random.Generator, program_s: float, tour_s: float = 20.0
) -> tuple[list[Event], list[Event]]:
    """The scripted tour from now, then ``program_s`` of random transitions after ``tour_s``,
    for ``walker``'s gait and scaled to its robot (`EnvScales.program_twist`): (tour,
    program)."""
    twist = walker.robot.env.program_twist
    t0, base = walker.t, walker.params
    tour = scripted_tour(base, t0, twist)
    program = random_transition_program(rng, base, program_s, t0 + tour_s, max_twist=twist)
    return tour, program


class ProgramPlayer:
    """Feeds a program's events to a walker as they fall due.

    Args:
        events: the program, sorted by time.
    """

    def __init__(self, events: list[Event]) -> None:
        self.events = sorted(events, key=lambda e: e.t)
        self._next = 0
        self.played: list[Event] = []

    @property
    def done(self) -> bool:
        """True once every event has been played."""
        return self._next >= len(self.events)

    def __call__(self, walker: Walker) -> list[Event]:
        """Plays every event due at the walker's current time; returns them."""
        due = []
        while self._next < len(self.events) and self.events[self._next].t <= walker.t + 1e-9:
            ev = self.events[self._next]
            self._next += 1
            if ev.kind is EventKind.VELOCITY:
                walker.request(velocity=ev.velocity)
            elif ev.params is not None:
                walker.set_params(ev.params)
            due.append(ev)
        self.played.extend(due)
        return due

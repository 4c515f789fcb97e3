"""When a swing lands and where it lands from, at lift-off and when it is re-planned mid-air.

At lift-off (seed §2.2) a leg ``frac`` cycles into its cycle lands when its phase reaches
``1 - β`` (β evaluated where it will be then) and passes its neutral point a fraction
``neutral_phase`` into its stance (time ``t2``), where the future body path decides its target
(`placement.place_foot`). `swing_timing` is that schedule, read off the clock as it is now.

A gait change while a foot is in the air moves that schedule. The seed plans the air path once;
the walker keeps it (the foot is never rushed) unless it would land after its own next lift-off,
which would skip a step: then, and at every gait change or request with
`WalkerConfig.retarget_swing`, the rest of the swing is re-planned from where the foot is and
how it moves (`replan_air_path`): to the new landing time, and with ``retarget_swing`` (during
the first ``retarget_until`` of the swing) to a target re-evaluated on the body path as it is
now. Before the apex the new path keeps the two segments through an apex at the same height
over the new midpoint; after it, one Hermite segment from the foot to the target (the seed's
single-spline form). Both start with the foot's velocity: the foot path stays C¹.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from quadgait_env.constants import N_LEGS
from quadgait_env.errors import QuadGaitError
from quadgait_env.gait.air_path import AirPath, plan_air_path
from quadgait_env.gait.body_path import BodyPath
from quadgait_env.gait.clock import GaitClock
from quadgait_env.gait.legs import Legs
from quadgait_env.gait.params import GaitParams
from quadgait_env.gait.placement import Placement, place_between, spread_factor
from quadgait_env.gait.speed_limit import GaitSpeedLimit
from quadgait_env.gait.spline import cubic_hermite_fast
from quadgait_env.gait.walker_types import WalkerConfig

__all__ = ["SwingPlanner", "replan_air_path", "swing_timing"]

#: The shortest rest of a re-planned swing, s (a foot due to land already lands this soon).
MIN_REST_S = 0.016
#: A swing is re-targeted only when its target moves or its landing time changes more than this.
REPLAN_TOLERANCE_M = 2e-4
REPLAN_TOLERANCE_S = 1e-3


def swing_timing(
    clock: GaitClock, t: float, frac: float, neutral_phase: float
) -> tuple[float, float, float]:
    """``(air time left, t1, t2)`` for a leg ``frac`` cycles into its cycle at ``t``: touchdown
    at ``t1`` when its phase reaches ``1 - β`` (β where it will be then), its neutral point at
    ``t2``, ``neutral_phase`` into the stance."""
    dt1 = clock.time_to_cycles(1.0 - clock.beta(t) - frac)
    beta1 = clock.beta(t + dt1)
    dt1 = max(clock.time_to_cycles(1.0 - beta1 - frac), 1e-3)
    dt2 = clock.time_to_cycles(1.0 - beta1 + beta1 * neutral_phase - frac)
    return dt1, t + dt1, t + max(dt2, dt1)


def replan_air_path(
    path: AirPath,
    u: float,
    target_w: npt.ArrayLike,
    rest_s: float,
    touchdown_velocity_mps: float,
) -> AirPath:
    """The rest of ``path`` from its fraction ``u``, to ``target_w`` in ``rest_s`` seconds (its
    time 0 is now), C¹ with the foot's position and velocity there. Its ``start_w`` stays the
    lift-off point (a second re-plan keeps the same apex).

    Before the apex: two segments through an apex at the planned step height over the midpoint
    of the lift-off point and the (new) target, reached halfway in time from the lift-off to
    the (new) landing; after it: one cubic Hermite to the target, setting down at
    ``touchdown_velocity_mps``. Either is the seed's cubic form, whatever profile ``path`` had.
    (The apex's time counts from the lift-off, not from the last re-plan: a swing re-planned at
    every tick would otherwise chase an apex always half its rest ahead, hover near the step
    height and drop in its last few ticks.)
    """
    rest = max(float(rest_s), MIN_REST_S)
    here = path.values(u)
    velocity = path.values(u, 1)
    target: list[float] = np.asarray(target_w, dtype=np.float64).reshape(3).tolist()
    start = path.start_w.tolist()
    elapsed = path.lifted_s + u * path.duration_s
    to_apex = (elapsed + rest) / 2.0 - elapsed
    if to_apex > MIN_REST_S:
        step = float(path.apex_w[2]) - (start[2] + float(path.target_w[2])) / 2.0
        apex = [(a + b) / 2.0 for a, b in zip(start, target, strict=True)]
        apex[2] += step
        whole = 2.0 * (elapsed + to_apex)
        v_apex = [(b - a) / whole for a, b in zip(start, target, strict=True)]
        end_v = [0.0, 0.0, -touchdown_velocity_mps]
        first = cubic_hermite_fast(0.0, to_apex, here, apex, velocity, v_apex)
        second = cubic_hermite_fast(to_apex, rest - to_apex, apex, target, v_apex, end_v)
        ends = np.array(start), np.array(apex), np.array(target)
        return AirPath(first, second, rest, *ends, pieces=(first, second), lifted_s=elapsed)
    only = cubic_hermite_fast(
        0.0, rest, here, target, velocity, [0.0, 0.0, -touchdown_velocity_mps]
    )
    ends = np.array(start), path.apex_w.copy(), np.array(target)
    return AirPath(only, only, rest, *ends, pieces=(only,), lifted_s=elapsed)


class SwingPlanner:
    """A walker's air paths: planned at lift-off (`plan`), re-planned mid-air (`replan`).

    Args:
        path: the walker's body path (the future it places feet on).
        limit: its gait speed limit (the stance, the fastest turn, the lift within the servos).
        config: its settings.
        legs: its legs.
    """

    def __init__(
        self, path: BodyPath, limit: GaitSpeedLimit, config: WalkerConfig, legs: Legs
    ) -> None:
        self._path, self._limit, self._config, self._legs = path, limit, config, legs
        #: Air targets pulled back by the reach limit since the walker's reset.
        self.clamped_placements = 0
        #: Swings re-planned mid-air since the walker's reset.
        self.replanned = 0

    def set_config(self, config: WalkerConfig) -> None:
        """The walker's settings from now (its next plans and re-plans use them)."""
        self._config = config

    def _placement(self, i: int, params: GaitParams, t1: float, t2: float) -> Placement:
        nx, ny = self._limit.neutral[i]
        path = self._path
        at_t2 = path.pose_velocity(t2)
        fastest = self._limit.fastest_turn(params)
        ny *= spread_factor(params.turn_spread, at_t2[5], fastest)
        return place_between(at_t2, path.pose_velocity(t1), nx, ny, self._config.max_reach_m)

    def _target(self, i: int, params: GaitParams, t1: float, t2: float) -> npt.NDArray[np.float64]:
        """The air target of a swing being planned (a clamped one counted)."""
        placement = self._placement(i, params, t1, t2)
        if placement.clamped:
            self.clamped_placements += 1
        return placement.target_w

    def _within_servos(
        self,
        i: int,
        params: GaitParams,
        old: npt.NDArray[np.float64],
        new: npt.NDArray[np.float64],
        rest_s: float,
    ) -> npt.NDArray[np.float64]:
        """A swing re-targeted by a request: its target moved from ``old`` toward ``new`` only as
        far as the servos can follow in the ``rest_s`` left (`GaitSpeedLimit.retarget_speed`;
        all the way unless the walker plans within the servos)."""
        dx, dy = float(new[0] - old[0]), float(new[1] - old[1])
        dist = math.hypot(dx, dy)
        if dist < 1e-12:
            return new
        cap = max(rest_s, MIN_REST_S) * self._limit.retarget_speed(params, i, dx / dist, dy / dist)
        if dist <= cap:
            return new
        out = new.copy()
        out[0], out[1] = old[0] + dx * cap / dist, old[1] + dy * cap / dist
        return out

    def touchdown_target(
        self, clock: GaitClock, params: GaitParams, t: float, i: int
    ) -> npt.NDArray[np.float64]:
        """(3,) where leg ``i``'s foot would be placed touching down at ``t``: the placement of
        the body path as it is then (what a swing re-targeted at its touchdown would aim for)."""
        if isinstance(i, bool) or not isinstance(i, int | np.integer) or not 0 <= i < N_LEGS:
            raise QuadGaitError(f"leg index must be 0 to {N_LEGS - 1} (LF, RF, LH, RH), got {i!r}")
        _, t1, t2 = swing_timing(clock, t, 1.0 - params.beta, params.neutral_phase)
        return self._placement(i, params, t1, t2).target_w

    def plan(self, clock: GaitClock, params: GaitParams, t: float, i: int, frac: float) -> AirPath:
        """Leg ``i``'s air path at lift-off at ``t``, ``frac`` cycles into its cycle already."""
        dt1, t1, t2 = swing_timing(clock, t, frac, params.neutral_phase)
        k, _ = self._limit.lift(params, dt1)
        return plan_air_path(
            self._legs.feet_w[i],
            self._target(i, params, t1, t2),
            dt1,
            k * params.step_height_m,
            k * params.lift_velocity_mps,
            k * params.touchdown_velocity_mps,
            ramp=params.air_ramp if self._config.air_path == "held" else None,
        )

    def replan(
        self,
        clock: GaitClock,
        params: GaitParams,
        t: float,
        retarget: bool,
        request: bool = False,
    ) -> None:
        """After a gait change or a request at ``t``: each swing that would now land after its
        own next lift-off is re-timed to land when its phase reaches ``1 - β``; with
        ``retarget`` every swing in its first ``retarget_until`` is re-timed and re-targeted.
        ``request``: a new request (not a gait change) re-targets; planning within the servos
        its targets then move only as far as the servos follow in the time left (a gait change
        re-targets all the way: capped there too, at the servos' whole spare speed, the crawl
        fell in 24 of 72 episodes of random whole-range gait actions against 2 of 61)."""
        psi = clock.leg_phases()
        for i in range(len(psi)):
            swing = self._legs.swing_of(i, t)
            if swing is None:
                continue
            path, u, cycle = swing
            frac = psi[i] - cycle
            rest = (1.0 - u) * path.duration_s
            aim = retarget and u <= self._config.retarget_until
            late = rest + MIN_REST_S >= clock.time_to_cycles(1.0 - frac)
            if not (aim or late):
                continue
            dt1, t1, t2 = swing_timing(clock, t, frac, params.neutral_phase)
            placement = self._placement(i, params, t1, t2) if aim else None
            target = path.target_w if placement is None else placement.target_w
            if placement is not None and request:
                target = self._within_servos(i, params, path.target_w, target, dt1)
            (ax, ay), (bx, by) = target[:2].tolist(), path.target_w[:2].tolist()
            moved = max(abs(ax - bx), abs(ay - by))
            if not late and moved < REPLAN_TOLERANCE_M and abs(dt1 - rest) < REPLAN_TOLERANCE_S:
                continue  # nothing to correct: a request like the last keeps the swing as it is
            # A clamped target counts once per swing it re-plans, not per request looked at.
            self.clamped_placements += int(placement is not None and placement.clamped)
            k, _ = self._limit.lift(params, dt1)
            new = replan_air_path(path, u, target, dt1, k * params.touchdown_velocity_mps)
            self._legs.replace_swing(i, new, t)
            self.replanned += 1

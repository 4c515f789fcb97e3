"""The motion graph of the seed's motion state system (§2.4): states, edges and routing.

States: stand, walk and turn (the walker), head kicks left / right and the dive kick
(procedural keyframe motions), fallen on each side and the matching get-ups. The action
selection asks for a *target* state; the engine moves toward it only along the graph's edges,
by the shortest route (walk → head kick goes through stand). The one exception is a fall,
detected, never requested: from any state to the fallen state of the side the robot lies on.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping, Sequence
from enum import StrEnum
from typing import Final

from quadgait_env.errors import ConfigError

__all__ = [
    "FALLEN_STATE",
    "GETUP_STATE",
    "GETUP_STATES",
    "KICK_STATES",
    "MOTION_GRAPH",
    "REQUESTABLE_STATES",
    "WALKER_STATES",
    "FallSide",
    "MotionState",
    "as_state",
    "shortest_route",
    "states_reachable_from",
]


class MotionState(StrEnum):
    """The states of the motion graph."""

    STAND = "stand"
    WALK = "walk"
    TURN = "turn"
    HEAD_KICK_LEFT = "head_kick_left"
    HEAD_KICK_RIGHT = "head_kick_right"
    DIVE_KICK = "dive_kick"
    FALLEN_FRONT = "fallen_front"
    FALLEN_BACK = "fallen_back"
    FALLEN_LEFT = "fallen_left"
    FALLEN_RIGHT = "fallen_right"
    GETUP_FRONT = "getup_front"
    GETUP_BACK = "getup_back"
    GETUP_LEFT = "getup_left"
    GETUP_RIGHT = "getup_right"


class FallSide(StrEnum):
    """The side a fallen robot lies on, as the G-sensor tells it."""

    FRONT = "front"  # nose down
    BACK = "back"  # on its back (or sitting up on its tail)
    LEFT = "left"
    RIGHT = "right"


S = MotionState

#: The graph's edges: the states each state may go to next. A fall is the only way into a
#: fallen state (from any state), detected, not requested.
MOTION_GRAPH: Mapping[MotionState, tuple[MotionState, ...]] = {
    S.STAND: (S.WALK, S.TURN, S.HEAD_KICK_LEFT, S.HEAD_KICK_RIGHT, S.DIVE_KICK),
    S.WALK: (S.STAND, S.TURN),
    S.TURN: (S.STAND, S.WALK),
    S.HEAD_KICK_LEFT: (S.STAND,),
    S.HEAD_KICK_RIGHT: (S.STAND,),
    S.DIVE_KICK: (S.STAND,),
    S.FALLEN_FRONT: (S.GETUP_FRONT,),
    S.FALLEN_BACK: (S.GETUP_BACK,),
    S.FALLEN_LEFT: (S.GETUP_LEFT,),
    S.FALLEN_RIGHT: (S.GETUP_RIGHT,),
    S.GETUP_FRONT: (S.STAND,),
    S.GETUP_BACK: (S.STAND,),
    S.GETUP_LEFT: (S.STAND,),
    S.GETUP_RIGHT: (S.STAND,),
}

#: The states an action selection may ask for.
REQUESTABLE_STATES: tuple[MotionState, ...] = (
    S.STAND,
    S.WALK,
    S.TURN,
    S.HEAD_KICK_LEFT,
    S.HEAD_KICK_RIGHT,
    S.DIVE_KICK,
)

#: The fallen state of each side.
FALLEN_STATE: Final[Mapping[FallSide, MotionState]] = {
    FallSide.FRONT: S.FALLEN_FRONT,
    FallSide.BACK: S.FALLEN_BACK,
    FallSide.LEFT: S.FALLEN_LEFT,
    FallSide.RIGHT: S.FALLEN_RIGHT,
}
#: The get-up of each fallen state.
GETUP_STATE: Final[Mapping[MotionState, MotionState]] = {
    S.FALLEN_FRONT: S.GETUP_FRONT,
    S.FALLEN_BACK: S.GETUP_BACK,
    S.FALLEN_LEFT: S.GETUP_LEFT,
    S.FALLEN_RIGHT: S.GETUP_RIGHT,
}
#: The states the walker runs.
WALKER_STATES: Final = (S.WALK, S.TURN)
#: The get-up states.
GETUP_STATES: Final = tuple(GETUP_STATE.values())
#: The kicks (one-shot keyframe motions).
KICK_STATES: Final = (S.HEAD_KICK_LEFT, S.HEAD_KICK_RIGHT, S.DIVE_KICK)


def shortest_route(
    start: MotionState | str,
    goal: MotionState | str,
    graph: Mapping[MotionState, Sequence[MotionState]] = MOTION_GRAPH,
) -> tuple[MotionState, ...]:
    """The states after ``start`` on a shortest path to ``goal`` along the graph's edges.

    Returns ``()`` when ``start`` is ``goal``.

    Raises:
        ConfigError: an unknown state, or ``goal`` not reachable from ``start``.
    """
    a, b = as_state(start), as_state(goal)
    if a == b:
        return ()
    previous = _breadth_first(a, graph)
    if b not in previous:
        raise ConfigError(f"motion state {b.value!r} cannot be reached from {a.value!r}")
    route = [b]
    while previous[route[-1]] != a:
        route.append(previous[route[-1]])
    return tuple(reversed(route))


def states_reachable_from(
    state: MotionState | str,
    graph: Mapping[MotionState, Sequence[MotionState]] = MOTION_GRAPH,
) -> list[MotionState]:
    """Every state reachable from ``state`` along the graph's edges (itself excluded), in
    `MotionState` order."""
    start = as_state(state)
    reachable = set(_breadth_first(start, graph)) - {start}
    return sorted(reachable, key=list(MotionState).index)


def _breadth_first(
    start: MotionState, graph: Mapping[MotionState, Sequence[MotionState]]
) -> dict[MotionState, MotionState]:
    """Each state reachable from ``start`` mapped to its predecessor on a shortest path."""
    previous: dict[MotionState, MotionState] = {}
    queue = deque([start])
    while queue:
        node = queue.popleft()
        for nxt in graph.get(node, ()):
            if nxt not in previous and nxt != start:
                previous[nxt] = node
                queue.append(nxt)
    return previous


def as_state(value: MotionState | str) -> MotionState:
    """``value`` as a `MotionState`; an unknown name raises `ConfigError` listing the states."""
    try:
        return MotionState(value)
    except ValueError:
        raise ConfigError(
            f"unknown motion state {value!r}; allowed: {[s.value for s in MotionState]}"
        ) from None

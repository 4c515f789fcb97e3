"""The ERS-210-like robot's keyframe motions as data: its kicks and get-ups.

Each table is a tuple of ``(duration_s, legs, neck)`` rows: ``legs`` a (4, 3) table in degrees
(LF, RF, LH, RH; rotator, elevator, knee), ``neck`` (tilt, pan, roll) in degrees. The motion
engine (`quadgait_env.gait.motion.library`) plays a table's rows from the pose the robot is in,
then returns to the stand pose and holds it; it makes the right-hand motions by mirroring these
left-hand ones (legs swapped left for right, neck pan and roll negated).

The rows were found by black-box search in MuJoCo (CMA-ES over the keyframes of each motion:
get-ups scored on simulated falls from the state the engine is in when a get-up starts, kicks
on noisy ball placements played through the engine); ``benchmarks/motion_figures.py`` measures
them. ``benchmarks/tune_motions.py`` is that search as the project ships it (the exploratory
scripts behind the first tables were not kept, so its scoring is defined anew there, and it
scores the shipped tables on the same episodes as its candidates).

- Get-up from the left side; from the front; from the back, which rolls the robot onto its left
  side and goes on as the side get-up does (the two searched as one).
- Head kick left: dip down and forward, swing the head sideways through the ball at
  `BALL_SPOTS` toward `KICK_DIRECTIONS_DEG`. Its table is ``tune_motions.py --motion
  head_kick_left`` (150 trials of 16 episodes from the table before, seed 0; 2026-12-22).
- Dive kick: the trunk thrown forward and down onto the front legs (measured: 17° nose down,
  3.6 cm lower), hitting the ball with the head.

Plain tuples keyed by state names: nothing here imports the walk engine.
"""

from __future__ import annotations

from typing import Final

__all__ = [
    "BALL_SPOTS",
    "DIVE_KICK",
    "GETUP_BACK",
    "GETUP_FRONT",
    "GETUP_LEFT",
    "HEAD_KICK_LEFT",
    "KICK_DIRECTIONS_DEG",
    "KeyframeTable",
]

#: One keyframe: duration (s), legs ((4, 3) degrees), neck ((3,) degrees).
KeyframeRow = tuple[float, tuple[tuple[float, float, float], ...], tuple[float, float, float]]
KeyframeTable = tuple[KeyframeRow, ...]

GETUP_LEFT: KeyframeTable = (
    (
        0.252,
        ((58.2, 5.9, 50.4), (11.5, 74.0, 72.1), (70.7, 12.7, 71.3), (-95.1, 72.9, 106.4)),
        (9.6, 0.0, 0.0),
    ),
    (
        0.509,
        ((91.8, -9.7, 135.7), (-97.1, 20.3, 82.7), (63.2, 19.0, 109.8), (56.4, 55.3, 35.8)),
        (42.7, 0.0, 0.0),
    ),
    (
        0.162,
        ((64.6, 15.5, 66.9), (26.1, 64.1, 112.7), (-46.0, 80.1, 73.6), (71.6, 1.3, 60.7)),
        (-0.8, 0.0, 0.0),
    ),
    (
        0.263,
        ((-85.0, 85.0, 127.9), (-55.2, 47.5, 58.5), (-110.4, 40.6, 66.3), (-29.8, 74.4, 89.0)),
        (15.4, 0.0, 0.0),
    ),
)
GETUP_BACK: KeyframeTable = (
    (
        0.200,
        ((-20.3, 70.6, 114.8), (-32.1, 24.1, 135.7), (44.3, 61.5, 46.0), (40.1, -7.1, 49.0)),
        (-20.2, 0.0, 0.0),
    ),
    (
        0.336,
        ((6.2, 20.7, 53.9), (14.1, 45.5, 64.0), (-52.7, 27.5, 118.4), (107.2, 15.1, 89.4)),
        (-69.2, 0.0, 0.0),
    ),
    (
        0.387,
        ((44.5, 14.4, 50.1), (31.7, 43.5, 110.2), (59.9, 36.2, 64.0), (106.2, 17.4, 99.9)),
        (33.6, 0.0, 0.0),
    ),
    (
        0.156,
        ((-91.6, 57.9, 50.1), (21.6, 58.6, 49.9), (50.2, 3.5, 38.8), (52.5, 18.7, 57.8)),
        (23.7, 0.0, 0.0),
    ),
    (
        0.264,
        ((69.0, 20.7, 76.1), (27.7, 35.7, 29.2), (55.4, 18.6, 96.4), (0.7, 16.1, 119.8)),
        (4.0, 0.0, 0.0),
    ),
    (
        0.345,
        ((91.6, -3.8, 133.7), (75.2, 11.6, 75.9), (50.5, 44.3, 137.2), (-51.3, 54.0, 105.2)),
        (35.0, 0.0, 0.0),
    ),
    (
        0.219,
        ((95.0, 29.9, 68.4), (-3.7, 28.3, 54.7), (-56.8, 28.0, 64.7), (50.5, 15.3, 28.5)),
        (-10.8, 0.0, 0.0),
    ),
    (
        0.469,
        ((-59.5, 67.7, 27.9), (-35.1, 81.6, 86.3), (-10.9, 8.4, 128.1), (-65.8, 64.3, 92.3)),
        (18.5, 0.0, 0.0),
    ),
)
GETUP_FRONT: KeyframeTable = (
    (
        0.155,
        ((13.5, 62.9, 112.9), (-14.0, 39.9, 45.1), (-28.2, 1.3, 75.2), (0.2, 35.9, 107.3)),
        (-56.2, 0.0, 0.0),
    ),
    (
        0.177,
        ((110.2, 64.8, 97.0), (26.8, 31.6, 49.2), (18.7, 17.4, 68.5), (-28.9, 0.9, 55.8)),
        (-1.9, 0.0, 0.0),
    ),
    (
        0.249,
        ((71.8, 22.9, 94.2), (64.7, 33.8, 64.9), (-70.2, 56.9, 50.7), (-0.6, 53.1, 100.3)),
        (-76.5, 0.0, 0.0),
    ),
    (
        0.172,
        ((-40.1, 21.4, 119.4), (85.1, 62.8, 106.1), (-4.7, 59.8, 103.9), (-21.8, 23.1, 87.7)),
        (-31.9, 0.0, 0.0),
    ),
)
HEAD_KICK_LEFT: KeyframeTable = (
    (
        0.284,
        ((-56.3, 13.1, 56.1), (15.1, 55.7, 124.5), (-45.5, 37.4, 73.3), (-56.8, 36.4, 100.1)),
        (-21.6, -15.9, -23.3),
    ),
    (
        0.176,
        ((86.7, 33.6, 124.7), (4.5, 43.5, 81.2), (58.2, 39.7, 88.1), (-25.1, 63.5, 123.4)),
        (-34.8, 36.6, -28.2),
    ),
    (
        0.090,
        ((105.7, 35.8, 132.2), (52.2, 41.8, 71.7), (-50.3, 11.6, 49.1), (-25.6, 32.3, 106.6)),
        (-31.0, 28.6, -14.6),
    ),
)
DIVE_KICK: KeyframeTable = (
    (
        0.374,
        ((29.3, 33.3, 69.0), (7.0, 52.2, 75.2), (-49.6, 59.8, 31.8), (18.6, 19.4, 38.8)),
        (-7.4, 6.1, -22.4),
    ),
    (
        0.194,
        ((86.9, 46.0, 95.9), (-40.0, 60.4, 88.5), (-20.0, 1.9, 23.8), (-29.1, 48.1, 40.4)),
        (-74.9, 46.8, 20.2),
    ),
    (
        0.438,
        ((-98.4, 40.1, 41.3), (-43.3, 49.9, 24.0), (86.1, 27.3, 47.3), (109.4, -2.0, 112.0)),
        (3.2, -4.7, -17.4),
    ),
)


#: Where each kick expects the ball: its centre in the trunk's heading frame, relative to the
#: trunk origin of the robot standing, m.
BALL_SPOTS: Final[dict[str, tuple[float, float]]] = {
    "head_kick_left": (0.20, -0.02),
    "head_kick_right": (0.20, 0.02),
    "dive_kick": (0.22, 0.0),
}
#: The direction each kick sends the ball, degrees from the robot's heading (left positive).
KICK_DIRECTIONS_DEG: Final[dict[str, float]] = {
    "head_kick_left": 90.0,
    "head_kick_right": -90.0,
    "dive_kick": 0.0,
}

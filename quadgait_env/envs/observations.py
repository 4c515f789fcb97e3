"""The observation vector and its documented index table.

Entries, in order (sizes in brackets; the walker entries are absent in the ``joints`` mode,
which has a free-running clock instead; task entries depend on the task):

| entry | size | meaning |
|---|---|---|
| ``accelerometer`` | 3 | the G-sensor: specific force, trunk frame, in g (+1 z upright) |
| ``gyro`` | 3 | trunk angular velocity, trunk frame, rad/s (a simulation extra) |
| ``joint_angles`` | 12 | leg joints, leg order LF, RF, LH, RH; rotator, elevator, knee, rad |
| ``paw_contacts`` | 4 | paw switches, 1 on the ground |
| ``leg_phase`` | 8 | walker modes: (sin, cos) of each leg's phase in its cycle |
| ``gait_params`` | k | ``gait``, ``full``: the walker's gait parameters, normalised to [-1, 1] |
| ``planned_velocity`` | 3 | walker modes: the body path's planned (vx, vy, ω), body frame |
| ``clock`` | 2 | ``joints`` mode: (sin, cos) of a free-running clock of the preset's cycle time |
| ``motion_state`` | 14 | with the motion state machine: one-hot of its `MotionState` |
| ``command`` | 3 | Track, Waypoints, Kick: the task's commanded (vx, vy, ω) |
| ``waypoint_b`` | 2 | Waypoints: the next waypoint in the heading frame, m |
| ``ball_b`` | 2 | Kick: the ball in the heading frame, m |
| ``ball_velocity_b`` | 2 | Kick: the ball's velocity in the heading frame, m/s |
| ``goal_b`` | 2 | Kick: the goal direction in the heading frame (unit) |
| ``trunk_velocity`` | 3 | with ``privileged_obs``: measured mean (vx, vy, ω) over the last step |
| ``terrain_heights`` | 8 | with ``terrain_obs``: the ground under each paw, then ahead of each, m |
| ``terrain_scan`` | 8 | with ``terrain_obs``: the ground in a ring around the trunk, m |
| ``terrain_seen`` | 1 | with ``terrain_obs``: largest abs. ``terrain_heights`` since reset, m |

All entries are finite float32 copies, clipped to the bounds of the observation space
(`ENTRY_BOUNDS`, far outside what a walking robot produces). Sensor entries (the first four) get
the configured Gaussian noise.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from quadgait_env.errors import ConfigError, QuadGaitError

__all__ = ["ENTRY_BOUNDS", "ObservationLayout"]

FloatArray = npt.NDArray[np.float64]

#: Entries that are sensor readings and receive observation noise.
SENSOR_ENTRIES = ("accelerometer", "gyro", "joint_angles", "paw_contacts")

#: (low, high) of each entry in the observation space.
ENTRY_BOUNDS: dict[str, tuple[float, float]] = {
    "accelerometer": (-20.0, 20.0),
    "gyro": (-50.0, 50.0),
    "joint_angles": (-np.pi, np.pi),
    "paw_contacts": (0.0, 1.0),
    "leg_phase": (-1.0, 1.0),
    "gait_params": (-1.0, 1.0),
    "planned_velocity": (-5.0, 5.0),
    "clock": (-1.0, 1.0),
    "command": (-5.0, 5.0),
    "waypoint_b": (-50.0, 50.0),
    "motion_state": (0.0, 1.0),
    "ball_b": (-50.0, 50.0),
    "ball_velocity_b": (-20.0, 20.0),
    "goal_b": (-1.0, 1.0),
    "trunk_velocity": (-5.0, 5.0),
    "terrain_heights": (-5.0, 5.0),
    "terrain_scan": (-5.0, 5.0),
    "terrain_seen": (0.0, 5.0),
}


class ObservationLayout:
    """Names, sizes and slices of the observation entries.

    Args:
        entries: ``(name, size)`` in order: what the mode and task provide.
        keep: the names to keep of them (in ``entries``' order; None: all).

    Raises:
        ConfigError: a name in ``keep`` that ``entries`` lacks (the error lists them).
    """

    def __init__(self, entries: list[tuple[str, int]], keep: tuple[str, ...] | None = None) -> None:
        if keep is not None:
            provided = [name for name, _ in entries]
            missing = [name for name in keep if name not in provided]
            if missing:
                raise ConfigError(
                    f"observation entries {missing} are not provided here; allowed: {provided}"
                )
            entries = [(name, size) for name, size in entries if name in keep]
        self.entries = list(entries)
        self.slices: dict[str, slice] = {}
        start = 0
        for name, size in self.entries:
            self.slices[name] = slice(start, start + size)
            start += size
        self.size = start
        self._names = list(self.slices)
        # The kept sensor entries stay first and together: one slice gets the noise.
        sensor = [self.slices[n] for n in SENSOR_ENTRIES if n in self.slices]
        self.sensor_slice = slice(sensor[0].start, sensor[-1].stop) if sensor else slice(0, 0)
        self.low = np.empty(self.size)
        self.high = np.empty(self.size)
        for name, sl in self.slices.items():
            self.low[sl], self.high[sl] = ENTRY_BOUNDS[name]

    def structure(self) -> dict[str, list[int]]:
        """``{entry: [indices]}``, the observation's index table."""
        return {name: list(range(s.start, s.stop)) for name, s in self.slices.items()}

    def assemble(self, values: dict[str, FloatArray]) -> FloatArray:
        """The observation (float64) from each entry's values."""
        out = np.concatenate([values[name] for name in self._names])
        if out.shape != (self.size,):
            sizes = {name: np.shape(values[name]) for name in self._names}
            raise QuadGaitError(f"observation entries of the wrong sizes {sizes}: {self.entries}")
        return out

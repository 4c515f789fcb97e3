"""A log of a walk in simulation: what the walker planned and what the robot did, per tick."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from quadgait_env.envs.runner import WalkerSim
from quadgait_env.frames import to_body
from quadgait_env.gait.walker import WalkerOutput

__all__ = ["Recorder", "WalkLog"]

FloatArray = npt.NDArray[np.float64]


@dataclass
class WalkLog:
    """Per-tick arrays of a walk (``n`` ticks).

    Attributes:
        t: (n,) s.
        planned_pose: (n, 3) body path (x, y, θ), odometry frame.
        planned_velocity_b: (n, 3) planned (vx, vy, ω) in the body frame.
        measured_pose: (n, 3) trunk (x, y, yaw) in the world.
        measured_velocity_b: (n, 3) trunk (vx, vy, ω) in the heading frame.
        contacts: (n, 4) measured paw switches.
        planned_down: (n, 4) the walker's DOWN flags.
        joint_targets: (n, 12) rad.
        upright: (n,) z of the trunk's z axis.
        stitch_t: times of the requests stitched into the body path.
        labels: (t, text) of the program's events.
    """

    t: list[float] = field(default_factory=list)
    planned_pose: list[FloatArray] = field(default_factory=list)
    planned_velocity_b: list[FloatArray] = field(default_factory=list)
    measured_pose: list[FloatArray] = field(default_factory=list)
    measured_velocity_b: list[FloatArray] = field(default_factory=list)
    contacts: list[npt.NDArray[np.bool_]] = field(default_factory=list)
    planned_down: list[npt.NDArray[np.bool_]] = field(default_factory=list)
    joint_targets: list[FloatArray] = field(default_factory=list)
    upright: list[float] = field(default_factory=list)
    stitch_t: list[float] = field(default_factory=list)
    labels: list[tuple[float, str]] = field(default_factory=list)

    def arrays(self) -> dict[str, npt.NDArray[np.generic]]:
        """The log as NumPy arrays, keyed by field name."""
        return {k: np.asarray(v) for k, v in self.__dict__.items() if k != "labels"}


class Recorder:
    """Appends one tick of a `WalkerSim` to a `WalkLog`."""

    def __init__(self) -> None:
        self.log = WalkLog()
        self._stitches = 0

    def __call__(self, ws: WalkerSim, out: WalkerOutput) -> None:
        log, sim = self.log, ws.sim
        log.t.append(out.t)
        log.planned_pose.append(out.body_pose)
        log.planned_velocity_b.append(to_body(out.body_velocity, float(out.body_pose[2])))
        pos = sim.torso_position()
        log.measured_pose.append(np.array([pos[0], pos[1], sim.torso_yaw()]))
        log.measured_velocity_b.append(sim.planar_velocity_b())
        log.contacts.append(sim.paw_contacts())
        log.planned_down.append(out.down)
        log.joint_targets.append(out.joint_targets)
        log.upright.append(sim.torso_upright())
        if out.counters.stitches > self._stitches:
            log.stitch_t.append(out.t - ws.control_dt)  # requested before this tick
            self._stitches = out.counters.stitches

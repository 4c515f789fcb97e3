"""`WalkerSim`: the walk engine driving the simulated robot, one control tick at a time.

Three time bases, each an integer multiple of the one below: the physics step (default 2 ms),
the control tick (8 ms, the AIBO's motion frame) and whatever the caller steps by.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TypeVar

from quadgait_env.envs.robot import RobotSim, SimOptions
from quadgait_env.errors import ConfigError, check_in_range
from quadgait_env.gait.motion import MotionConfig, MotionEngine, MotionOutput
from quadgait_env.gait.params import GaitParams
from quadgait_env.gait.walker import Walker, WalkerConfig, WalkerOutput
from quadgait_env.robots import RobotDescription

__all__ = ["MotionSim", "WalkerSim", "WalkerSimOptions"]

_Out = TypeVar("_Out")


def _run_ticks(
    tick: Callable[[], _Out], ticks: int, on_tick: Callable[[_Out], None] | None
) -> None:
    """Calls ``tick`` ``ticks`` times, handing each output to ``on_tick``."""
    for _ in range(ticks):
        out = tick()
        if on_tick is not None:
            on_tick(out)


@dataclass(frozen=True)
class WalkerSimOptions:
    """Settings of the walker-in-simulation loop.

    Attributes:
        control_dt_s: the control tick (the walker's period), a whole number of physics steps.
        settle_s: seconds of physics after a reset with the stance held, before walking.
        sim: the simulated robot's settings.
        walker: the walk engine's settings.
    """

    control_dt_s: float = 0.008
    settle_s: float = 0.3
    sim: SimOptions = field(default_factory=SimOptions)
    walker: WalkerConfig = field(default_factory=WalkerConfig)

    def __post_init__(self) -> None:
        check_in_range("control_dt_s", self.control_dt_s, 1e-4, 1.0)
        check_in_range("settle_s", self.settle_s, 0.0, 60.0)
        n = self.control_dt_s / self.sim.mjcf.timestep_s
        if abs(n - round(n)) > 1e-9 or round(n) < 1:
            raise ConfigError(
                f"control_dt_s ({self.control_dt_s}) must be a whole multiple of the physics step "
                f"({self.sim.mjcf.timestep_s})"
            )


class WalkerSim:
    """A `Walker` writing servo targets into a `RobotSim`.

    Args:
        params: initial gait parameters.
        options: loop, simulation and walker settings.
        robot: robot name or description.
    """

    def __init__(
        self,
        params: GaitParams | None = None,
        options: WalkerSimOptions | None = None,
        robot: str | RobotDescription = "ers210",
    ) -> None:
        self.options = options or WalkerSimOptions()
        self.walker = Walker(robot, params, self.options.walker)
        self.sim = RobotSim(self.walker.robot, self.options.sim)
        self.n_substeps = round(self.options.control_dt_s / self.sim.dt)
        self.control_dt = self.n_substeps * self.sim.dt
        self.last: WalkerOutput = self.reset()

    def reset(self, params: GaitParams | None = None) -> WalkerOutput:
        """Walker and robot standing on the neutral stance; physics settled for ``settle_s``."""
        out = self.walker.reset(params)
        p = self.walker.params
        self.sim.reset(out.joint_targets, p.body_height_m, out.body_pose, p.body_pitch_rad)
        self.sim.step(round(self.options.settle_s / self.sim.dt))
        self.last = out
        return out

    def tick(self, on_substep: Callable[[RobotSim], None] | None = None) -> WalkerOutput:
        """One control tick: the walker plans, the servos get its targets, physics runs."""
        out = self.walker.tick(self.control_dt)
        self.sim.set_targets(out.joint_targets)
        self.sim.step(self.n_substeps, on_substep)
        self.last = out
        return out

    def run(self, seconds: float, on_tick: Callable[[WalkerOutput], None] | None = None) -> None:
        """Ticks for ``seconds`` of simulated time."""
        _run_ticks(self.tick, round(seconds / self.control_dt), on_tick)


class MotionSim:
    """The motion state machine (`MotionEngine`) driving a `RobotSim`.

    Each control tick the engine reads the simulated G-sensor (its fall detector), moves along
    the motion graph, and writes leg and neck servo targets; then the physics runs.

    Args:
        params: gait parameters of the walk and turn states.
        options: loop, simulation and walker settings.
        motion: the motion engine's settings.
        robot: robot name or description.
    """

    def __init__(
        self,
        params: GaitParams | None = None,
        options: WalkerSimOptions | None = None,
        motion: MotionConfig | None = None,
        robot: str | RobotDescription = "ers210",
    ) -> None:
        self.options = options or WalkerSimOptions()
        walker = Walker(robot, params, self.options.walker)
        self.engine = MotionEngine(walker, motion)
        self.sim = RobotSim(walker.robot, self.options.sim)
        self.n_substeps = round(self.options.control_dt_s / self.sim.dt)
        self.control_dt = self.n_substeps * self.sim.dt
        self.last: MotionOutput = self.reset()

    def reset(self, params: GaitParams | None = None) -> MotionOutput:
        """Standing on the stand pose; physics settled for ``settle_s``."""
        out = self.engine.reset(params)
        p = self.engine.params
        self.sim.reset(out.joint_targets, p.body_height_m, (0.0, 0.0, 0.0), p.body_pitch_rad)
        self.sim.set_targets(out.joint_targets, out.neck_targets)
        self.sim.step(round(self.options.settle_s / self.sim.dt))
        self.last = out
        return out

    def tick(self, on_substep: Callable[[RobotSim], None] | None = None) -> MotionOutput:
        """One control tick: G-sensor in, engine, servo targets out, physics."""
        out = self.engine.tick(self.control_dt, self.sim.accelerometer())
        self.sim.set_targets(out.joint_targets, out.neck_targets)
        self.sim.step(self.n_substeps, on_substep)
        self.last = out
        return out

    def run(self, seconds: float, on_tick: Callable[[MotionOutput], None] | None = None) -> None:
        """Ticks for ``seconds`` of simulated time."""
        _run_ticks(self.tick, round(seconds / self.control_dt), on_tick)

    def push(
        self,
        force_xy: tuple[float, float],
        duration_s: float,
        on_tick: Callable[[MotionOutput], None] | None = None,
    ) -> None:
        """Ticks for ``duration_s`` while a horizontal force (world x, y, N) pushes the trunk."""
        torso = self.sim.model.body("torso").id
        applied = self.sim.data.xfrc_applied
        try:
            for _ in range(max(1, round(duration_s / self.control_dt))):
                applied[torso, :3] = (float(force_xy[0]), float(force_xy[1]), 0.0)
                out = self.tick()
                if on_tick is not None:
                    on_tick(out)
        finally:
            applied[torso, :] = 0.0

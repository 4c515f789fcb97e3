"""The control loop: a controller driving the simulated robot, one control tick at a time.

Three time bases, each an integer multiple of the one below: the physics step (default 2 ms),
the control tick (8 ms, the AIBO's motion frame) and whatever the caller steps by (the env's
agent step). `ControlLoop` is the one place that resets, settles and ticks a robot under a
controller; the env runs it, and so do `WalkerSim` (the walker alone) and `MotionSim` (the
motion state machine), the engine's test benches outside Gymnasium.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Generic, TypeVar

import numpy as np
import numpy.typing as npt

from quadgait_env.envs.actions import DecodedAction
from quadgait_env.envs.controllers import Controller, MotionController, WalkerController
from quadgait_env.envs.robot import RobotSim, SimOptions
from quadgait_env.errors import ConfigError, check_in_range
from quadgait_env.gait.motion import MotionConfig, MotionEngine, MotionOutput
from quadgait_env.gait.params import GaitParams, param_bounds, to_normalized
from quadgait_env.gait.walker import Walker, WalkerConfig, WalkerOutput
from quadgait_env.robots import RobotDescription, get_robot

__all__ = ["ControlLoop", "MotionSim", "WalkerSim", "WalkerSimOptions"]

FloatArray = npt.NDArray[np.float64]
_Out = TypeVar("_Out")


class ControlLoop(Generic[_Out]):
    """A `Controller` writing servo targets into a `RobotSim` every control tick.

    Args:
        sim: the simulated robot.
        controller: the low-level controller.
        control_dt_s: the control tick, a whole number of physics steps.
        settle_s: seconds of physics after a reset with the stance held.
    """

    def __init__(
        self, sim: RobotSim, controller: Controller, control_dt_s: float, settle_s: float
    ) -> None:
        n = control_dt_s / sim.dt
        if abs(n - round(n)) > 1e-9 or round(n) < 1:
            raise ConfigError(
                f"control_dt_s ({control_dt_s}) must be a whole multiple of the physics step "
                f"({sim.dt})"
            )
        self.sim = sim
        self.controller = controller
        self.n_substeps = round(n)
        self.control_dt = self.n_substeps * sim.dt
        self.settle_s = settle_s

    def reset_to_stance(
        self, params: GaitParams, start_offset: FloatArray | None = None
    ) -> tuple[FloatArray, FloatArray | None]:
        """The controller back to its stance; the robot placed on it at rest (legs offset by
        ``start_offset``, clipped to the joint limits), then ``settle_s`` of physics with the
        stance held. Returns the stance's leg and neck targets."""
        legs, neck = self.controller.reset(params)
        start = legs if start_offset is None else legs + start_offset
        robot = self.sim.robot
        start = np.clip(start, robot.leg_joint_lower, robot.leg_joint_upper)
        self.sim.reset(start, params.body_height_m, (0.0, 0.0, 0.0), params.body_pitch_rad)
        self.sim.set_targets(legs, neck)
        self.sim.step(round(self.settle_s / self.sim.dt))
        return legs, neck

    def tick(self, on_substep: Callable[[RobotSim], None] | None = None) -> _Out:
        """One control tick: the controller plans and writes its targets, the physics runs."""
        out: _Out = self.controller.tick(self.control_dt, self.sim)
        self.sim.step(self.n_substeps, on_substep)
        return out

    def run_ticks(
        self,
        ticks: int,
        on_substep: Callable[[RobotSim], None] | None = None,
        on_tick: Callable[[_Out], None] | None = None,
    ) -> float:
        """``ticks`` control ticks; returns the mean leg power over them, W. Without ``on_tick``
        the ticks the controller plans ahead (`Controller.steady_targets`: the walker's steady
        ticks) are written one after another, the same targets at the same ticks."""
        sim, substeps, dt = self.sim, self.n_substeps, self.control_dt
        power, done = 0.0, 0
        while done < ticks:
            if on_tick is None:
                planned = self.controller.steady_targets(dt, ticks - done)
                for p in sim.step_each(planned, substeps, on_substep):
                    power += p
                done += len(planned)
                if done == ticks:
                    break
            out = self.tick(on_substep)
            power += sim.leg_power()
            if on_tick is not None:
                on_tick(out)
            done += 1
        return power / max(ticks, 1)

    def run(self, seconds: float, on_tick: Callable[[_Out], None] | None = None) -> None:
        """Ticks for ``seconds`` of simulated time."""
        self.run_ticks(round(seconds / self.control_dt), on_tick=on_tick)

    def turn_rate(self, seconds: float) -> float:
        """Ticks for ``seconds`` and returns the trunk's measured mean turning rate over them
        (its unwrapped heading, first tick to last), rad/s."""
        yaws = []
        for _ in range(round(seconds / self.control_dt)):
            self.tick()
            yaws.append(self.sim.torso_yaw())
        unwrapped = np.unwrap(yaws)
        return float(unwrapped[-1] - unwrapped[0]) / (seconds - self.control_dt)


@dataclass(frozen=True)
class WalkerSimOptions:
    """Settings of the walker-in-simulation loop.

    Attributes:
        control_dt_s: the control tick (the walker's period), a whole number of physics steps.
        settle_s: seconds of physics after a reset with the stance held, before walking.
        sim: the simulated robot's settings.
        walker: the walk engine's settings (None: the robot's, `WalkerConfig.for_robot`).
    """

    control_dt_s: float = 0.008
    settle_s: float = 0.3
    sim: SimOptions = field(default_factory=SimOptions)
    walker: WalkerConfig | None = None

    def __post_init__(self) -> None:
        check_in_range("control_dt_s", self.control_dt_s, 1e-4, 1.0)
        check_in_range("settle_s", self.settle_s, 0.0, 60.0)
        n = self.control_dt_s / self.sim.mjcf.timestep_s
        if abs(n - round(n)) > 1e-9 or round(n) < 1:
            raise ConfigError(
                f"control_dt_s ({self.control_dt_s}) must be a whole multiple of the physics step "
                f"({self.sim.mjcf.timestep_s})"
            )


def _robot(robot: str | RobotDescription) -> RobotDescription:
    return get_robot(robot) if isinstance(robot, str) else robot


class WalkerSim(ControlLoop[WalkerOutput]):
    """The walker driving a `RobotSim` (a `WalkerController` on the control loop).

    Args:
        params: initial gait parameters.
        options: loop, simulation and walker settings.
        robot: robot name or description (its servo speed scale is the walker's and the
            simulated servos').
    """

    def __init__(
        self,
        params: GaitParams | None = None,
        options: WalkerSimOptions | None = None,
        robot: str | RobotDescription = "ers210",
    ) -> None:
        self.options = o = options or WalkerSimOptions()
        self.walker = Walker(_robot(robot), params, o.walker)
        norm = to_normalized(self.walker.params, bounds=param_bounds(self.walker.robot))
        controller = WalkerController(self.walker, norm, gait_entry=False)
        super().__init__(RobotSim(self.walker.robot, o.sim), controller, o.control_dt_s, o.settle_s)
        self.reset()

    @property
    def last(self) -> WalkerOutput:
        """The walker's output of the last tick (or of the reset)."""
        return self.walker.last

    def reset(self, params: GaitParams | None = None) -> WalkerOutput:
        """Walker and robot standing on the neutral stance; physics settled for ``settle_s``
        (``params`` None: the walker's own, as set, not as a schedule retimed them)."""
        self.reset_to_stance(params or self.walker.base_params)
        return self.walker.last


class MotionSim(ControlLoop[MotionOutput]):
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
        self.options = o = options or WalkerSimOptions()
        walker = Walker(_robot(robot), params, o.walker)
        self.engine = MotionEngine(walker, motion)
        self._controller = _StandingMotion(self.engine)
        super().__init__(
            RobotSim(walker.robot, o.sim), self._controller, o.control_dt_s, o.settle_s
        )
        self.last: MotionOutput = self.reset()

    def reset(self, params: GaitParams | None = None) -> MotionOutput:
        """Standing on the stand pose; physics settled for ``settle_s``."""
        self.reset_to_stance(params or self.engine.params)
        out = self._controller.reset_output
        assert out is not None, "reset_to_stance resets the controller"
        self.last = out
        return self.last

    def tick(self, on_substep: Callable[[RobotSim], None] | None = None) -> MotionOutput:
        """One control tick: G-sensor in, engine, servo targets out, physics."""
        self.last = super().tick(on_substep)
        return self.last

    def push(
        self,
        force: tuple[float, float] | tuple[float, float, float],
        duration_s: float,
        on_tick: Callable[[MotionOutput], None] | None = None,
    ) -> None:
        """Ticks for ``duration_s`` while a force (world x, y[, z], N) pushes the trunk."""
        fz = float(force[2]) if len(force) > 2 else 0.0
        self.sim.push_trunk((float(force[0]), float(force[1]), fz))
        try:
            self.run_ticks(max(1, round(duration_s / self.control_dt)), on_tick=on_tick)
        finally:
            self.sim.push_trunk((0.0, 0.0, 0.0))


class _StandingMotion(MotionController):
    """The motion controller of `MotionSim`: the caller requests states on the engine itself,
    so a reset leaves the engine standing, target stand, and actions are never applied."""

    def __init__(self, engine: MotionEngine) -> None:
        bounds = param_bounds(engine.walker.robot)
        super().__init__(engine, to_normalized(engine.params, bounds=bounds), gait_entry=False)
        #: The engine's output at the last reset (None before the first).
        self.reset_output: MotionOutput | None = None

    def reset(self, params: GaitParams) -> tuple[FloatArray, FloatArray | None]:
        self.reset_output = self.engine.reset(params)
        return self.reset_output.joint_targets.copy(), self.reset_output.neck_targets.copy()

    def apply(self, action: DecodedAction, command: FloatArray) -> None:
        raise ConfigError("MotionSim takes requests on its engine (ms.engine.request), not actions")

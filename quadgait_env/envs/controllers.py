"""The controller seam: what turns a decoded action into servo targets, tick by tick.

One protocol, three controllers:

- `JointsController`: the end-to-end baseline: the action's joint offsets from the neutral
  stance, held for the agent step (no walker).
- `WalkerController`: the seed's walker; the action sets its gait parameters and its body-twist
  requests (stitched into the body path).
- `MotionController`: the motion state machine around the walker (kicks, turn in place, stand,
  fall detection and get-ups); the action may also request a motion state.

The env loop (`quadgait_env.envs.runner.ControlLoop`) only ever calls the protocol: `reset` to
a stance, `start` with the first command, `apply` a decoded action, `tick` each control period,
and reads `observation` and `info`.
"""

from __future__ import annotations

import math
from typing import Any, Protocol

import numpy as np
import numpy.typing as npt

from quadgait_env.constants import N_LEG_JOINTS
from quadgait_env.envs.actions import DecodedAction
from quadgait_env.envs.robot import RobotSim
from quadgait_env.errors import ConfigError
from quadgait_env.gait.motion import MotionEngine, MotionOutput, MotionState
from quadgait_env.gait.params import GaitParams
from quadgait_env.gait.walker import Walker, WalkerConfig, WalkerOutput

__all__ = ["Controller", "JointsController", "MotionController", "WalkerController"]

FloatArray = npt.NDArray[np.float64]
_NO_TARGETS = np.zeros((0, 12))

_MOTION_STATES = list(MotionState)


class Controller(Protocol):
    """What the env loop needs of a low-level controller."""

    #: Names and sizes of the controller's observation entries, in order.
    obs_entries: tuple[tuple[str, int], ...]

    def reset(self, params: GaitParams) -> tuple[FloatArray, FloatArray | None]:
        """Back to the stance of ``params``: returns its (12,) leg targets and (3,) neck targets
        (None: the neck as it is), where the robot is placed and settles."""

    def start(self, command: FloatArray) -> None:
        """The episode's first command, before the first action."""

    def apply(self, action: DecodedAction, command: FloatArray) -> None:
        """Takes a decoded action and the task's command, for the next agent step."""

    def tick(self, dt: float, sim: RobotSim) -> Any:
        """One control period: writes the servo targets into ``sim``; returns its output."""

    def steady_targets(self, dt: float, n: int) -> FloatArray:
        """The (k, 12) leg servo targets of up to ``n`` control periods that need nothing of the
        simulation (a controller that reads it gives none, k = 0), each as `tick` would write
        it, the controller advanced by the k periods: the control loop writes them one period
        after another without a `tick`, where no caller reads each period's output."""

    def observation(self, t: float) -> dict[str, FloatArray]:
        """The controller's observation entries by name (`obs_entries`), episode time ``t``."""

    def info(self) -> dict[str, Any]:
        """The controller's entries of the step's ``info`` (counters, state)."""


class JointsController:
    """Joint targets straight from the action: offsets from the neutral stance, clipped to the
    joint limits (the end-to-end baseline; a free-running clock of the preset's cycle time is
    its only sense of rhythm).

    Args:
        stance: (12,) the neutral stance's leg targets, rad.
        lower, upper: (12,) joint limits, rad.
        cycle_time_s: the clock's period, s.
    """

    obs_entries: tuple[tuple[str, int], ...] = (("clock", 2),)

    def __init__(
        self, stance: FloatArray, lower: FloatArray, upper: FloatArray, cycle_time_s: float
    ) -> None:
        self._stance, self._lower, self._upper = stance.copy(), lower, upper
        self._cycle_time_s = cycle_time_s
        self._targets = stance.copy()

    @property
    def stance(self) -> FloatArray:
        """(12,) the neutral stance the joint offsets are taken from, rad."""
        return self._stance.copy()

    def reset(self, params: GaitParams) -> tuple[FloatArray, FloatArray | None]:
        self._targets = self._stance.copy()
        return self._stance.copy(), None

    def start(self, command: FloatArray) -> None:
        pass

    def apply(self, action: DecodedAction, command: FloatArray) -> None:
        if action.joint_offsets is not None:
            self._targets = np.clip(self._stance + action.joint_offsets, self._lower, self._upper)

    def tick(self, dt: float, sim: RobotSim) -> FloatArray:
        sim.set_targets(self._targets)
        return self._targets

    def steady_targets(self, dt: float, n: int) -> FloatArray:
        return np.broadcast_to(self._targets, (n, len(self._targets)))

    def observation(self, t: float) -> dict[str, FloatArray]:
        angle = 2.0 * np.pi * t / self._cycle_time_s
        return {"clock": np.array([math.sin(angle), math.cos(angle)])}

    def info(self) -> dict[str, Any]:
        return {}


class WalkerController:
    """The seed's walker as the low-level controller.

    A gait action replaces the walker's parameters (interpolated by the walker); the task's
    command, plus the action's residual where it has one, is stitched into the body path
    (re-requested only when it changes, or every step when the action has a residual).

    Args:
        walker: the walk engine.
        gait_norm: the preset's gait parameters, normalised (the ``gait_params`` entry until a
            gait action changes them).
        gait_entry: whether the observation carries ``gait_params``.
    """

    def __init__(self, walker: Walker, gait_norm: FloatArray, gait_entry: bool) -> None:
        self.walker = walker
        self._settings = walker.config  # the env's walker settings, restored at each reset
        self._gait_origin = gait_norm.copy()
        self.gait_norm = gait_norm.copy()
        self._gait_entry = gait_entry
        entries: list[tuple[str, int]] = [("leg_phase", 8)]
        if gait_entry:
            entries.append(("gait_params", len(gait_norm)))
        entries.append(("planned_velocity", 3))
        self.obs_entries = tuple(entries)
        self._requested: FloatArray | None = None

    def stance(self, params: GaitParams) -> FloatArray:
        """(12,) the walker's neutral stance for ``params`` (the walker is reset to it)."""
        return self.walker.reset(params).joint_targets.copy()

    def reset(self, params: GaitParams) -> tuple[FloatArray, FloatArray | None]:
        self.gait_norm = self._gait_origin.copy()
        self._requested = None
        self.walker.set_settings(self._settings)  # (a library gait's may be in force)
        return self.stance(params), None

    def start(self, command: FloatArray) -> None:
        self._request(command)

    def apply(self, action: DecodedAction, command: FloatArray) -> None:
        if action.gait is not None:  # (with a library gait's walker settings, if it has any)
            self._set_params(action.gait, action.walker)
            assert action.gait_norm is not None
            self.gait_norm = action.gait_norm
        if action.twist_residual is not None:
            self._request(command + action.twist_residual, force=True)
        else:
            self._request(command)

    def _set_params(self, params: GaitParams, settings: WalkerConfig | None = None) -> None:
        self.walker.set_params(params, settings)

    def _request(self, twist: FloatArray, force: bool = False) -> None:
        if force or self._requested is None or twist.tolist() != self._requested.tolist():
            self.walker.request(velocity=twist)
            self._requested = np.array(twist, dtype=np.float64)

    def tick(self, dt: float, sim: RobotSim) -> WalkerOutput:
        out = self.walker.tick(dt)
        sim.set_targets(out.joint_targets)
        return out

    def steady_targets(self, dt: float, n: int) -> FloatArray:
        return self.walker.steady_ticks(dt, n)  # (the walker is open loop)

    def observation(self, t: float) -> dict[str, FloatArray]:
        phase = 2.0 * np.pi * self.walker.last.leg_phase
        sin_cos = np.empty(2 * len(phase))  # (sin, cos) of each leg in turn
        np.sin(phase, out=sin_cos[0::2])
        np.cos(phase, out=sin_cos[1::2])
        values = {
            "leg_phase": sin_cos,
            "planned_velocity": self.walker.planned_velocity(),
        }
        if self._gait_entry:
            values["gait_params"] = self.gait_norm
        return values

    def info(self) -> dict[str, Any]:
        info: dict[str, Any] = self.walker.counters._asdict()  # (a new dict)
        info["gait_params"] = self.gait_norm.copy()
        info["motion_state"] = MotionState.WALK.value
        return info


class MotionController(WalkerController):
    """The motion state machine (`MotionEngine`) around the walker.

    Each episode starts standing, with walk requested; a motion-request action entry changes
    the target state, routed along the motion graph. Every tick the engine reads the simulated
    G-sensor (its fall detector).

    Args:
        engine: the motion engine.
        gait_norm, gait_entry: as for `WalkerController`.
    """

    def __init__(self, engine: MotionEngine, gait_norm: FloatArray, gait_entry: bool) -> None:
        super().__init__(engine.walker, gait_norm, gait_entry)
        self.engine = engine
        self.obs_entries = (*self.obs_entries, ("motion_state", len(_MOTION_STATES)))
        self._target = MotionState.WALK

    def stance(self, params: GaitParams) -> FloatArray:
        return self.engine.reset(params).joint_targets.copy()

    def reset(self, params: GaitParams) -> tuple[FloatArray, FloatArray | None]:
        legs, _ = super().reset(params)
        self._target = MotionState.WALK
        self.engine.request(MotionState.WALK, (0.0, 0.0, 0.0))
        return legs, np.asarray(self.engine.stand_pose[N_LEG_JOINTS:])

    def apply(self, action: DecodedAction, command: FloatArray) -> None:
        if action.motion is not None:
            self._target = action.motion
        super().apply(action, command)

    def _set_params(self, params: GaitParams, settings: WalkerConfig | None = None) -> None:
        if settings is not None:  # (a gait library's settings do not go with motion requests)
            raise ConfigError("the motion engine takes no gait library walker settings")
        self.engine.set_params(params)

    def _request(self, twist: FloatArray, force: bool = False) -> None:
        engine = self.engine
        if (
            force
            or self._target is not engine.target
            or self._requested is None
            or twist.tolist() != self._requested.tolist()
        ):
            engine.request(self._target, twist)
            self._requested = np.array(twist, dtype=np.float64)

    def tick(self, dt: float, sim: RobotSim) -> MotionOutput:  # type: ignore[override]
        out = self.engine.tick(dt, sim.accelerometer())
        sim.set_targets(out.joint_targets, out.neck_targets)
        return out

    def steady_targets(self, dt: float, n: int) -> FloatArray:
        return _NO_TARGETS  # (the engine reads the G-sensor every tick)

    def observation(self, t: float) -> dict[str, FloatArray]:
        values = super().observation(t)
        one_hot = np.zeros(len(_MOTION_STATES))
        one_hot[_MOTION_STATES.index(self.engine.state)] = 1.0
        values["motion_state"] = one_hot
        return values

    def info(self) -> dict[str, Any]:
        info = super().info()
        m = self.engine
        counters = m.counters
        info.update(
            motion_state=m.state.value,
            motion_target=m.target.value,
            fall_detected=m.detector.fallen,
            falls=counters.falls,
            recoveries=counters.recoveries,
            kicks=counters.kicks,
        )
        return info

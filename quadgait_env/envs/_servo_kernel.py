"""Planned control ticks, compiled: the servo targets, ``mj_step`` and the leg power of each.

An open-loop controller (the walker) knows the servo targets of its next ticks before any of
them runs (`Controller.steady_targets`). `servo_ticks` runs those ticks in one call: per tick the
targets written, each servo's target velocity set as `RobotSim.step` sets it, ``n`` physics steps
through MuJoCo's own C ``mj_step`` (the library the ``mujoco`` package loaded, called by symbol),
and the leg joints' ``|τ|`` and ``|q̇|`` kept for the leg power, which Python sums with the same
BLAS dot as `RobotSim.leg_power` (``np.vecdot`` of the rows calls ``np.dot``'s; its summation
order is in every reward). Each expression is
the Python loop's, in the same order: the two agree to the last bit.

The C ``mj_step`` is called without the ``mujoco`` package's error handler around it, so a
MuJoCo error inside it (its stack or arena exhausted) would end the process instead of raising:
`RobotSim` runs planned ticks compiled only while the data's peak arena use stays below
`ARENA_HEADROOM` of its size (a few percent in every scene here) and steps through the package
otherwise. Where the library cannot be found or loaded (`AVAILABLE` False) every tick runs
through the package.
"""

from __future__ import annotations

import ctypes.util
import glob
import os
from typing import Any

import mujoco
import numba
import numpy as np
import numpy.typing as npt

__all__ = ["ARENA_HEADROOM", "AVAILABLE", "servo_ticks"]

#: Planned ticks run compiled only while the data's peak arena use is below this share of it.
ARENA_HEADROOM = 0.25

_PATTERNS = ("libmujoco.so*", "libmujoco*.dylib", "mujoco.dll")


def _library() -> str | None:
    """The MuJoCo library the ``mujoco`` package ships (None: not found)."""
    here = os.path.dirname(mujoco.__file__)
    for pattern in _PATTERNS:
        found = sorted(glob.glob(os.path.join(here, pattern)))
        if found:
            return found[0]
    return ctypes.util.find_library("mujoco")


def _load() -> bool:
    path = _library()
    if path is None:
        return False
    try:
        from llvmlite import binding

        binding.load_library_permanently(path)
    except (OSError, RuntimeError):
        return False
    return binding.address_of_symbol("mj_step") is not None  # (what the kernel links to)


#: True when the compiled ticks can call MuJoCo's ``mj_step``.
AVAILABLE = _load()

# mj_step(const mjModel*, mjData*): the pointers passed as integers (the same registers).
_mj_step: Any = numba.types.ExternalFunction(
    "mj_step", numba.types.void(numba.types.intp, numba.types.intp)
)


@numba.njit(cache=True)
def servo_ticks(
    model: int,
    data: int,
    targets: npt.NDArray[np.float64],
    target: npt.NDArray[np.float64],
    act: npt.NDArray[np.float64],
    ctrl: npt.NDArray[np.float64],
    n: int,
    span: float,
    force: npt.NDArray[np.float64],
    velocity: npt.NDArray[np.float64],
    out: npt.NDArray[np.float64],
) -> None:  # pragma: no cover - compiled
    """For each row of ``targets`` (k, 12): the leg targets into ``target`` (its neck entries
    kept), ``ctrl = (target - act) / span``, ``n`` physics steps, then ``|force|`` and
    ``|velocity|`` (the leg joints' views) into ``out[0, j]`` and ``out[1, j]`` (2, k, 12)."""
    legs = targets.shape[1]
    for j in range(targets.shape[0]):
        target[:legs] = targets[j]
        for i in range(ctrl.shape[0]):
            ctrl[i] = (target[i] - act[i]) / span
        for _ in range(n):
            _mj_step(model, data)
        for i in range(legs):
            out[0, j, i] = abs(force[i])
            out[1, j, i] = abs(velocity[i])

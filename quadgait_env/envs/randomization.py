"""Domain randomisation drawn at each reset from the episode's seed, and pushes.

Each episode may draw, from ``EnvConfig``'s ranges (each off by default):

- ``friction_range``: the sliding friction of the paws and the floor (the paws' rubber sets the
  contact, as their geoms have priority);
- ``payload_kg_range``: mass added to the trunk (a load at its centre of mass);
- ``trunk_mass_scale_range``: the trunk's own mass and inertia scaled (a lighter or heavier
  body, e.g. ±10 %), before any payload;
- ``servo_speed_scale_range``: the simulated servos' speed limits as a multiple of the robot's
  (the walker keeps planning with the nominal ones: a robot that is slower or faster than its
  model).

Pushes (``push_interval_s``, ``push_force_n``): a horizontal force of that size, in a random
direction, on the trunk for one agent step, every interval.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from quadgait_env.constants import LEGS
from quadgait_env.envs.robot import RobotSim

__all__ = ["Nominal", "Randomization", "apply_randomization", "draw_randomization"]

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Randomization:
    """What one episode drew (None: that property is not randomised)."""

    friction: float | None = None
    payload_kg: float | None = None
    servo_speed_scale: float | None = None
    trunk_mass_scale: float | None = None


@dataclass(frozen=True)
class Nominal:
    """The model's own values, restored before each draw is applied."""

    friction: FloatArray
    trunk_mass_kg: float
    ctrlrange: FloatArray
    trunk_inertia: FloatArray

    @classmethod
    def of(cls, sim: RobotSim) -> Nominal:
        """The values the model was compiled with."""
        m = sim.model
        return cls(
            m.geom_friction.copy(),
            float(m.body_mass[m.body("torso").id]),
            m.actuator_ctrlrange.copy(),
            m.body_inertia[m.body("torso").id].copy(),
        )


def draw_randomization(
    rng: np.random.Generator,
    friction_range: tuple[float, float] | None,
    payload_kg_range: tuple[float, float] | None,
    servo_speed_scale_range: tuple[float, float] | None,
    trunk_mass_scale_range: tuple[float, float] | None = None,
) -> Randomization:
    """One episode's draw; the generator is used only for the ranges that are set (in this
    order, so that a range added later leaves the earlier draws as they were)."""

    def draw(bounds: tuple[float, float] | None) -> float | None:
        return None if bounds is None else float(rng.uniform(*bounds))

    return Randomization(
        draw(friction_range),
        draw(payload_kg_range),
        draw(servo_speed_scale_range),
        draw(trunk_mass_scale_range),
    )


def apply_randomization(sim: RobotSim, nominal: Nominal, r: Randomization) -> None:
    """Writes the draw into the model (the nominal values where nothing is drawn)."""
    m = sim.model
    m.geom_friction[:] = nominal.friction
    if r.friction is not None:
        for name in (*(f"{leg}_paw" for leg in LEGS), "floor"):
            m.geom_friction[m.geom(name).id, 0] = r.friction
    torso = m.body("torso").id
    scale = r.trunk_mass_scale or 1.0
    m.body_mass[torso] = nominal.trunk_mass_kg * scale + (r.payload_kg or 0.0)
    m.body_inertia[torso] = nominal.trunk_inertia * scale
    m.actuator_ctrlrange[:] = nominal.ctrlrange * (r.servo_speed_scale or 1.0)

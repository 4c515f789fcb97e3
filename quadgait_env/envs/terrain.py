"""Ground other than the flat plane: rough bumps, a slope, steps, drawn from the episode seed.

The floor is a MuJoCo height field (`MjcfOptions.terrain_cells` cells a side over
``±terrain_size_m``) whose heights are rewritten at every reset: the physics reads them at once
(a rendered frame shows the terrain of the model's compile). Around the start (``FLAT_RADIUS_M``)
the ground stays flat at 0, so the robot is placed on it as on the plane, and the terrain
blends in over ``BLEND_M``.

- ``rough``: smooth random bumps (white noise low-pass filtered to a correlation length of
  ``BUMP_M``) scaled to heights from 0 to ``height_m``.
- ``slope``: ground rising along the robot's heading at ``grade`` (rise over run) up to
  ``height_m``... and falling again past the top (a ridge), so that any heading meets it.
- ``steps``: `N_STEPS` stairs of ``height_m`` each and ``step_length_m`` treads, up along x
  (both ways from the start), then a plateau.
"""

from __future__ import annotations

import math
from typing import Final

import mujoco
import numpy as np
import numpy.typing as npt

from quadgait_env.errors import check_choice
from quadgait_env.robots import ERS210, RobotDescription

__all__ = [
    "BLEND_M",
    "BUMP_M",
    "FLAT_RADIUS_M",
    "N_STEPS",
    "TERRAINS",
    "height_map",
    "peak_height",
    "terrain_grid",
    "write_terrain",
]

FloatArray = npt.NDArray[np.float64]

#: The kinds of ground.
TERRAINS: Final = ("flat", "rough", "slope", "steps")
#: The ground is flat this close to the start, m ...
FLAT_RADIUS_M: Final = 0.12
#: ... and reaches the full terrain this much farther out, m.
BLEND_M: Final = 0.08
#: Correlation length of the rough ground's bumps, m.
BUMP_M: Final = 0.05
#: Stairs of the ``steps`` ground, each way.
N_STEPS: Final = 5


def peak_height(kind: str, height_m: float) -> float:
    """The highest point the ground of ``kind`` reaches, m (the height field's elevation)."""
    return N_STEPS * height_m if kind == "steps" else height_m


def terrain_grid(robot: RobotDescription, ers210_cells: int) -> tuple[int, float]:
    """The height field's cells a side and its length scale for ``robot``: lengths (the flat
    start, bumps, treads) scale with the body length over the ERS-210's, and the cell size with
    them over the robot's terrain (`EnvScales.terrain_size_m`); the ERS-210 has
    ``ers210_cells`` over its ±3 m."""
    scale = robot.body_length_m / ERS210.body_length_m
    extent = robot.env.terrain_size_m / ERS210.env.terrain_size_m
    return round(ers210_cells * extent / max(scale, 1.0)), scale


def height_map(
    kind: str,
    rng: np.random.Generator,
    cells: int,
    size_m: float,
    height_m: float,
    grade: float = 0.05,
    step_length_m: float = 0.15,
    length_scale: float = 1.0,
) -> FloatArray:
    """(cells + 1, cells + 1) ground heights, m, rows along y and columns along x from
    ``-size_m`` to ``size_m`` (MuJoCo's height field layout); all randomness from ``rng``.

    ``length_scale`` scales the flat start, the blend, the bumps and the treads with the robot
    (1: the ERS-210's; the robot's body length over the ERS-210's for another robot)."""
    check_choice("terrain", kind, TERRAINS)
    axis = np.linspace(-size_m, size_m, cells + 1)
    x, y = np.meshgrid(axis, axis)  # rows: y, columns: x
    if kind == "flat":
        return np.zeros_like(x)
    if kind == "rough":
        noise = rng.standard_normal(x.shape)
        freq = np.fft.fftfreq(cells + 1, d=2.0 * size_m / cells)
        fx, fy = np.meshgrid(freq, freq)
        kernel = np.exp(-2.0 * (math.pi * BUMP_M * length_scale) ** 2 * (fx**2 + fy**2))
        heights = np.real(np.fft.ifft2(np.fft.fft2(noise) * kernel))
        heights -= heights.min()
        heights *= height_m / max(float(heights.max()), 1e-12)
    elif kind == "slope":
        top = height_m / max(grade, 1e-9)
        r = np.abs(x)
        heights = np.where(r < top, grade * r, np.maximum(0.0, height_m - grade * (r - top)))
    else:
        flat, tread = FLAT_RADIUS_M * length_scale, step_length_m * length_scale
        level = np.floor((np.abs(x) - flat) / tread) + 1.0
        heights = np.clip(level, 0.0, N_STEPS) * height_m
    # Flat at the start, blending into the terrain.
    distance = np.hypot(x, y)
    flat, width = FLAT_RADIUS_M * length_scale, BLEND_M * length_scale
    blend = np.clip((distance - flat) / width, 0.0, 1.0)
    return np.asarray(heights * blend)


def write_terrain(model: mujoco.MjModel, heights: FloatArray) -> None:
    """Writes ``heights`` (m) into the model's height field ``terrain`` (its elevation scale is
    its size's z: heights are stored as fractions of it, clipped to [0, 1])."""
    field = model.hfield("terrain")
    rows, cols = int(field.nrow[0]), int(field.ncol[0])
    top = float(field.size[2])
    start = int(model.hfield_adr[field.id])
    model.hfield_data[start : start + rows * cols] = np.clip(heights / top, 0.0, 1.0).reshape(-1)

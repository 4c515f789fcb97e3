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
from typing import Any, Final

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
    "TERRAIN_CELLS",
    "Ground",
    "ground_height",
    "height_map",
    "peak_height",
    "terrain_grid",
    "terrain_samples",
    "terrain_scan",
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
#: Cells a side of the ERS-210's terrain height field (2.5 cm over ±3 m); other robots keep
#: the cell size relative to their body length.
TERRAIN_CELLS: Final = 240
#: `terrain_samples` looks this many body lengths ahead of each paw.
AHEAD_BODY_LENGTHS: Final = 0.3
#: `terrain_scan`'s points around the trunk, in body lengths (forward, left) in its heading
#: frame: a ring of eight at half a body length.
SCAN_POINTS: Final = tuple(
    (0.5 * dx, 0.5 * dy) for dx in (-1, 0, 1) for dy in (-1, 0, 1) if (dx, dy) != (0, 0)
)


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


def ground_height(heights: FloatArray, size_m: float, xy: FloatArray) -> FloatArray:
    """The ground's height at the world points ``xy`` ((n, 2), m) of the height map ``heights``
    (`height_map`'s layout over ±``size_m``), bilinear between its grid points (MuJoCo collides
    with two triangles a cell: on the rough ground of 2.5 cm cells the two differ by 0.2 mm at
    most); points off the map read its nearest edge."""
    cells = heights.shape[0] - 1
    u = np.clip((np.asarray(xy, dtype=np.float64) + size_m) * (cells / (2.0 * size_m)), 0, cells)
    i = np.minimum(u.astype(np.int64), cells - 1)  # the cell's lower corner (column x, row y)
    f = u - i
    (cx, cy), (fx, fy) = i.T, f.T
    low = heights[cy, cx] * (1.0 - fx) + heights[cy, cx + 1] * fx
    high = heights[cy + 1, cx] * (1.0 - fx) + heights[cy + 1, cx + 1] * fx
    return np.asarray(low * (1.0 - fy) + high * fy)


def terrain_samples(
    heights: FloatArray | None,
    size_m: float,
    paws_xy: FloatArray,
    trunk_xy: FloatArray,
    heading: float,
    body_length_m: float,
) -> FloatArray:
    """(8,) the ground's height under each paw (leg order LF, RF, LH, RH), then
    `AHEAD_BODY_LENGTHS` body lengths ahead of each along the trunk's ``heading``, relative to
    the ground under the trunk, m (the observation entry ``terrain_heights``; zeros on flat
    ground, ``heights`` None)."""
    if heights is None:
        return np.zeros(8)
    ahead = AHEAD_BODY_LENGTHS * body_length_m * np.array([math.cos(heading), math.sin(heading)])
    return _above_trunk(heights, size_m, np.vstack([paws_xy, paws_xy + ahead]), trunk_xy)


def terrain_scan(
    heights: FloatArray | None,
    size_m: float,
    trunk_xy: FloatArray,
    heading: float,
    body_length_m: float,
) -> FloatArray:
    """(8,) the ground's height at `SCAN_POINTS` around the trunk (in its heading frame),
    relative to the ground under the trunk, m (the observation entry ``terrain_scan``: unlike
    `terrain_samples` it does not follow the paws through a stride, so it changes only as the
    trunk moves; zeros on flat ground, ``heights`` None)."""
    if heights is None:
        return np.zeros(len(SCAN_POINTS))
    c, s = math.cos(heading), math.sin(heading)
    local = body_length_m * np.array(SCAN_POINTS)
    return _above_trunk(heights, size_m, trunk_xy + local @ np.array([[c, s], [-s, c]]), trunk_xy)


def _above_trunk(
    heights: FloatArray, size_m: float, points_xy: FloatArray, trunk_xy: FloatArray
) -> FloatArray:
    """The ground's height at ``points_xy`` less its height under ``trunk_xy``, m."""
    z = ground_height(heights, size_m, np.vstack([points_xy, trunk_xy[None, :]]))
    return np.asarray(z[:-1] - z[-1])


class Ground:
    """An env's floor: its kind, its height scale and this episode's height map.

    Args:
        kind: one of `TERRAINS`.
        robot: the robot (the grid and lengths scale with it, `terrain_grid`).
        grade: the slope's rise over run.
        height: the height scale, m (bumps' top, the slope's top, a stair's rise), or a
            (low, high) range to draw it from at each `redraw`.
    """

    def __init__(
        self,
        kind: str,
        robot: RobotDescription,
        grade: float,
        height: float | tuple[float, float],
    ) -> None:
        check_choice("terrain", kind, TERRAINS)
        self.kind, self.grade = kind, grade
        self.cells, self.length_scale = terrain_grid(robot, TERRAIN_CELLS)
        self.size_m, self.body_length_m = robot.env.terrain_size_m, robot.body_length_m
        if isinstance(height, tuple | list):
            self.height_range: tuple[float, float] | None = (float(height[0]), float(height[1]))
            height = height[1]
        else:
            self.height_range = None
        #: This episode's height scale, m (before the first draw: a range's top).
        self.height_m = float(height)
        #: This episode's height map (`height_map`), None on flat ground.
        self.heights: FloatArray | None = None

    def mjcf_fields(self) -> dict[str, Any]:
        """The `MjcfOptions` fields of the height field to compile (none on flat ground; its
        elevation the highest the ground reaches)."""
        return {
            "terrain_cells": 0 if self.kind == "flat" else self.cells,
            "terrain_size_m": self.size_m,
            "terrain_height_m": max(peak_height(self.kind, self.height_m), 1e-4),
        }

    def redraw(self, model: mujoco.MjModel, rng: np.random.Generator) -> None:
        """This episode's ground from ``rng`` (its height scale first, with a range), written
        into ``model``; nothing drawn on flat ground."""
        if self.kind == "flat":
            return
        if self.height_range is not None:
            self.height_m = float(rng.uniform(self.height_range[0], self.height_range[1]))
        self.heights = height_map(
            self.kind, rng, self.cells, self.size_m, self.height_m, self.grade,
            length_scale=self.length_scale,
        )  # fmt: skip
        write_terrain(model, self.heights)

    def samples(self, paws_xy: FloatArray, trunk_xy: FloatArray, heading: float) -> FloatArray:
        """`terrain_samples` of this episode's ground."""
        return terrain_samples(
            self.heights, self.size_m, paws_xy, trunk_xy, heading, self.body_length_m
        )

    def scan(self, trunk_xy: FloatArray, heading: float) -> FloatArray:
        """`terrain_scan` of this episode's ground."""
        return terrain_scan(self.heights, self.size_m, trunk_xy, heading, self.body_length_m)

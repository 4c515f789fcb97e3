"""Headless OpenGL for MuJoCo's renderer, chosen before MuJoCo is first imported.

MuJoCo reads ``MUJOCO_GL`` once, when it is imported. Where the variable is unset and there is no
display, EGL is chosen if its library is installed, else OSMesa; a user's own setting always
wins. Nothing here imports MuJoCo.
"""

from __future__ import annotations

import ctypes.util
import os
import sys

from quadgait_env.errors import QuadGaitError

__all__ = ["check_window_display", "select_gl_backend"]


def select_gl_backend() -> str | None:
    """Sets ``MUJOCO_GL`` for headless rendering if it is unset; returns the backend in force.

    Returns None where a display is available (MuJoCo's default, GLFW, then applies) or where
    MuJoCo was imported already (too late to choose).
    """
    chosen = os.environ.get("MUJOCO_GL")
    if chosen or "mujoco" in sys.modules or os.environ.get("DISPLAY"):
        return chosen or None
    for backend, library in (("egl", "EGL"), ("osmesa", "OSMesa")):
        if ctypes.util.find_library(library):
            os.environ["MUJOCO_GL"] = backend
            return backend
    return None


def check_window_display() -> None:
    """Raises `QuadGaitError` where a window (``render_mode="human"``) cannot open: no display,
    or a headless ``MUJOCO_GL``. GLFW would otherwise abort the whole process."""
    backend = os.environ.get("MUJOCO_GL", "")
    display = os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    if not display:
        raise QuadGaitError(
            'render_mode="human" needs a display (DISPLAY is not set); for frames without '
            'one use render_mode="rgb_array" with MUJOCO_GL=egl (or osmesa)'
        )
    if backend.lower() in ("egl", "osmesa"):
        raise QuadGaitError(
            f'render_mode="human" opens a window, which MUJOCO_GL={backend} cannot; unset '
            'MUJOCO_GL (or set MUJOCO_GL=glfw) for a window, or use render_mode="rgb_array"'
        )

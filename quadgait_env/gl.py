"""Headless OpenGL for MuJoCo's renderer, chosen before MuJoCo is first imported.

MuJoCo reads ``MUJOCO_GL`` once, when it is imported. Where the variable is unset and there is no
display, EGL is chosen if its library is installed, else OSMesa; a user's own setting always
wins. Nothing here imports MuJoCo.
"""

from __future__ import annotations

import ctypes.util
import os
import sys

__all__ = ["select_gl_backend"]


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

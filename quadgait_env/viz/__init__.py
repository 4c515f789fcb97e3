"""Plots and videos of walks (kept out of `gait/` and `envs/`: nothing there draws).

Import the submodules (`plots`, `recording`, `video`) directly: this package imports nothing on
its own, so `video.ensure_gl_backend` can pick the OpenGL backend before MuJoCo is loaded.
"""

from __future__ import annotations

__all__: list[str] = []

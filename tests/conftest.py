"""Test-session set-up: a headless OpenGL backend before any test module imports MuJoCo."""

from __future__ import annotations

from quadgait_env.gl import select_gl_backend

select_gl_backend()

"""One-way layering: the walk engine loads no simulator, RL or deep-learning library."""

from __future__ import annotations

import importlib
import pkgutil
import subprocess
import sys

import quadgait_env

HEAVY = ("mujoco", "gymnasium", "torch", "stable_baselines3", "matplotlib")


def test_gait_imports_no_heavy_library_in_a_fresh_interpreter() -> None:
    code = (
        "import sys, quadgait_env.gait, quadgait_env.robots;"
        f"print(','.join(m for m in {HEAVY!r} if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""


def test_every_name_in_every_all_resolves() -> None:
    modules = [quadgait_env]
    for info in pkgutil.walk_packages(quadgait_env.__path__, prefix="quadgait_env."):
        modules.append(importlib.import_module(info.name))
    for module in modules:
        for name in getattr(module, "__all__", ()):
            assert hasattr(module, name), f"{module.__name__}.__all__ names missing {name!r}"

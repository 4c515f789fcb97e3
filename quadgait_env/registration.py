"""The registered environment ids, and their registration with Gymnasium.

``import quadgait_env`` must register the ids, yet importing the walk engine
(``quadgait_env.gait``) must load no Gymnasium. So the package registers at once when Gymnasium
is already loaded, and otherwise installs a one-shot import hook that registers right after
Gymnasium's first import. Entry points are module paths, so `SubprocVecEnv` workers (which
import the package afresh) find them too.
"""

from __future__ import annotations

import importlib.abc
import importlib.machinery
import sys
from collections.abc import Sequence
from types import ModuleType
from typing import Any, Final

__all__ = ["ENV_IDS", "install_registration", "register_envs"]

_ENTRY_POINT = "quadgait_env.envs.env:QuadGaitEnv"

#: id -> (task, episode length in agent steps of the default 32 ms).
ENV_IDS: Final[dict[str, tuple[str, int]]] = {
    "QuadGait-Speed-v0": ("speed", 625),  # 20 s
    "QuadGait-Track-v0": ("track", 938),  # 30 s
    "QuadGait-Waypoints-v0": ("waypoints", 1250),  # 40 s
    "QuadGait-Kick-v0": ("kick", 625),  # 20 s
    "QuadGait-Rough-v0": ("track", 938),  # 30 s
}
#: Keyword defaults of an id beyond its task.
_ID_KWARGS: Final[dict[str, dict[str, Any]]] = {
    "QuadGait-Kick-v0": {"action_mode": "command"},
    # Track's command program on rough ground, with the robot's properties drawn per episode
    # (paw friction, a load up to a tenth of its mass, servos ±10 %) and a push of half its
    # weight every 4 s: relative to the robot, so that the id serves every robot.
    "QuadGait-Rough-v0": {
        "terrain": "rough",
        # Lists, not tuples: the spec round-trips through JSON unchanged.
        "friction_range": [0.6, 1.2],
        "payload_mass_fraction_range": [0.0, 0.1],
        "servo_speed_scale_range": [0.9, 1.1],
        "push_interval_s": 4.0,
        "push_force_body_weights": 0.5,
    },
}


def register_envs() -> None:
    """Registers every id of `ENV_IDS` with Gymnasium (once)."""
    import gymnasium

    for env_id, (task, steps) in ENV_IDS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(
                id=env_id,
                entry_point=_ENTRY_POINT,
                max_episode_steps=steps,
                kwargs={"task": task, **_ID_KWARGS.get(env_id, {})},
            )


class _RegisterAfterImport(importlib.abc.MetaPathFinder):
    """Finds nothing itself: wraps Gymnasium's loader so that registration follows its import."""

    def find_spec(
        self, fullname: str, path: Sequence[str] | None, target: ModuleType | None = None
    ) -> importlib.machinery.ModuleSpec | None:
        if fullname != "gymnasium":
            return None
        sys.meta_path.remove(self)
        spec = importlib.machinery.PathFinder.find_spec(fullname, path)
        if spec is None or spec.loader is None:
            return spec
        loader = spec.loader
        exec_module = loader.exec_module

        def exec_and_register(module: ModuleType, _exec: Any = exec_module) -> None:
            _exec(module)
            register_envs()

        loader.exec_module = exec_and_register  # type: ignore[method-assign]
        return spec


def install_registration() -> None:
    """Registers now if Gymnasium is loaded, else as soon as it is imported."""
    if "gymnasium" in sys.modules:
        register_envs()
    elif not any(isinstance(f, _RegisterAfterImport) for f in sys.meta_path):
        sys.meta_path.insert(0, _RegisterAfterImport())

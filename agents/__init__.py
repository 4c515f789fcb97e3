"""Agents on the quadgait environments: SB3 models, black-box parameter search, evaluation.

Layering: `agents` imports `quadgait_env.envs`, Stable-Baselines3, torch and Optuna; the scripts
import `agents`.
"""

from __future__ import annotations

from agents.config import (
    METHODS,
    RL_METHODS,
    SEARCH_METHODS,
    RLConfig,
    SearchConfig,
    load_method_config,
)

__all__ = [
    "METHODS",
    "RL_METHODS",
    "SEARCH_METHODS",
    "RLConfig",
    "SearchConfig",
    "load_method_config",
]

"""Training callbacks: reward terms and gait parameters to TensorBoard; atomic checkpoints; a
wall-clock limit."""

from __future__ import annotations

import time
from collections import defaultdict
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

from agents.factory import atomic_save_model

__all__ = ["CheckpointCallback", "InfoLoggerCallback", "WallClockLimit"]


class InfoLoggerCallback(BaseCallback):
    """Logs the mean of every ``reward_<term>`` and of the gait parameters the agent chose
    (normalised, ``gait_params`` in ``info``) over each rollout, and the walker's counters."""

    def __init__(self, gait_fields: tuple[str, ...] = ()) -> None:
        super().__init__()
        self.gait_fields = gait_fields
        self._sums: dict[str, float] = defaultdict(float)
        self._count = 0

    def _on_step(self) -> bool:
        for info in self.locals.get("infos", []):
            self._count += 1
            for key, value in info.items():
                if key.startswith("reward_"):
                    self._sums[f"reward_terms/{key[7:]}"] += float(value)
            params = info.get("gait_params")
            if params is not None:
                for name, value in zip(self.gait_fields, np.asarray(params).tolist(), strict=False):
                    self._sums[f"gait_params/{name}"] += value
            for key in ("clamped_requests", "clamped_ik", "rate_limited"):
                if key in info:
                    self._sums[f"walker/{key}"] = float(info[key])
        return True

    def _on_rollout_end(self) -> None:
        if self._count:
            for key, total in self._sums.items():
                value = total if key.startswith("walker/") else total / self._count
                self.logger.record(key, value)
        self._sums.clear()
        self._count = 0


class CheckpointCallback(BaseCallback):
    """Saves the model and its VecNormalize statistics atomically every ``every`` env steps.

    Args:
        every: environment steps between checkpoints.
        model_path: where the latest checkpoint goes (a rerun with ``--resume`` starts there).
        normalize_path: where the VecNormalize statistics go.
    """

    def __init__(
        self,
        every: int,
        model_path: Path,
        normalize_path: Path,
        on_save: Callable[[int], None] | None = None,
    ) -> None:
        super().__init__()
        self.every = max(1, every)
        self.model_path = model_path
        self.normalize_path = normalize_path
        #: Called with the env steps after each checkpoint (the run's partial result).
        self.on_save = on_save
        self._last = 0

    def _on_step(self) -> bool:
        if self.num_timesteps - self._last >= self.every:
            self._last = self.num_timesteps
            self.save()
        return True

    def save(self) -> None:
        """Writes the checkpoint now."""
        venv: Any = self.model.get_vec_normalize_env()
        atomic_save_model(self.model, self.model_path, venv, self.normalize_path)
        if self.on_save is not None:
            self.on_save(int(self.num_timesteps))


class WallClockLimit(BaseCallback):
    """Stops training once ``seconds`` of wall time have passed in this call (a learner's time
    budget, as the benchmarks give one); `stopped` tells whether it did."""

    def __init__(self, seconds: float) -> None:
        super().__init__()
        self.seconds = seconds
        self.stopped = False
        self._start = 0.0

    def _on_training_start(self) -> None:
        self._start = time.perf_counter()

    def _on_step(self) -> bool:
        if time.perf_counter() - self._start >= self.seconds:
            self.stopped = True
            return False
        return True

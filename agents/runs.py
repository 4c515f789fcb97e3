"""The run directory: one owner for every file a training run writes and an evaluation reads.

    run = RunDir(Path("runs/ppo"))
    run.write_config({...}); run.config(); run.result(); run.model_path ...

| file | what |
|---|---|
| ``config.json`` | the resolved config (method, seed, algorithm or search settings) |
| ``result.json`` | env steps, wall time, learning curve, the artefact's name |
| ``model.zip``, ``checkpoint.zip`` | an RL run's final model and latest checkpoint |
| ``vecnormalize.pkl`` | its VecNormalize statistics |
| ``evaluations.json`` | with ``--eval-freq``: the periodic evaluations on training seeds |
| ``best-<steps>.zip`` / ``.pkl`` | the best of them and its statistics (what an evaluation loads) |
| ``best_params.json`` | a search's best parameter set; ``study.db`` its default storage |
| ``monitor/``, ``tb/`` | SB3 monitor files (the learning curve) and TensorBoard logs |

Every write is atomic (`quadgait_env.io`): a file is complete or absent. A file that exists but
cannot be read (truncated, not JSON, not a mapping) raises `QuadGaitError` naming it.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from quadgait_env.errors import QuadGaitError
from quadgait_env.io import write_json_atomic

__all__ = ["RunDir"]


@dataclass(frozen=True)
class RunDir:
    """The files of one run, under ``path`` (a `Path` or a string)."""

    path: Path

    def __post_init__(self) -> None:
        path: object = self.path
        if isinstance(path, str):  # (a string path from a caller's script)
            object.__setattr__(self, "path", Path(path))
        elif not isinstance(path, Path):
            raise QuadGaitError(f"a run directory is a path or a string, got {path!r}")

    @property
    def config_path(self) -> Path:
        """``config.json``."""
        return self.path / "config.json"

    @property
    def result_path(self) -> Path:
        """``result.json``."""
        return self.path / "result.json"

    @property
    def model_path(self) -> Path:
        """``model.zip``: an RL run's final model."""
        return self.path / "model.zip"

    @property
    def checkpoint_path(self) -> Path:
        """``checkpoint.zip``: an RL run's latest checkpoint (what ``--resume`` loads)."""
        return self.path / "checkpoint.zip"

    @property
    def normalize_path(self) -> Path:
        """``vecnormalize.pkl``: the VecNormalize statistics of the model."""
        return self.path / "vecnormalize.pkl"

    @property
    def evaluations_path(self) -> Path:
        """``evaluations.json``: an RL run's periodic evaluations and the best one's files."""
        return self.path / "evaluations.json"

    @property
    def best_params_path(self) -> Path:
        """``best_params.json``: a search's best parameter set."""
        return self.path / "best_params.json"

    @property
    def study_url(self) -> str:
        """The default Optuna storage of a search: an SQLite file in the run directory."""
        return f"sqlite:///{(self.path / 'study.db').resolve()}"

    @property
    def monitor_dir(self) -> Path:
        """``monitor/``: SB3 monitor files."""
        return self.path / "monitor"

    @property
    def tensorboard_dir(self) -> Path:
        """``tb/``: TensorBoard logs."""
        return self.path / "tb"

    def exists(self) -> bool:
        """True when a run has been started here (its config is written)."""
        return self.config_path.exists()

    def write_config(self, payload: dict[str, Any]) -> None:
        """Writes the resolved config."""
        write_json_atomic(self.config_path, payload, default=str)

    def config(self) -> dict[str, Any]:
        """The resolved config; `QuadGaitError` when this is not a run directory."""
        if not self.config_path.exists():
            raise QuadGaitError(f"{self.path} is not a training run (no config.json)")
        return self._read(self.config_path)

    def write_result(self, payload: dict[str, Any]) -> None:
        """Writes the run's result."""
        write_json_atomic(self.result_path, payload, default=str)

    def result(self) -> dict[str, Any]:
        """The run's result, ``{}`` before the run has one."""
        return self._read(self.result_path) if self.result_path.exists() else {}

    def write_best_params(self, payload: dict[str, Any]) -> None:
        """Writes a search's best parameter set."""
        write_json_atomic(self.best_params_path, payload)

    def best_params(self) -> dict[str, Any]:
        """A search's best parameter set; `QuadGaitError` before its first completed trial."""
        if not self.best_params_path.exists():
            raise QuadGaitError(
                f"{self.path}: the search has no completed trial yet (no best_params.json)"
            )
        return self._read(self.best_params_path)

    def evaluations(self) -> dict[str, Any]:
        """The periodic evaluations of an RL run, ``{}`` when it has none."""
        return self._read(self.evaluations_path) if self.evaluations_path.exists() else {}

    def trained_model(self) -> tuple[Path, Path | None]:
        """The model to evaluate and its VecNormalize statistics (None without): the best of
        the periodic evaluations when the run has them, else ``model.zip``, else the latest
        checkpoint."""
        best = self.evaluations().get("best")
        if best is not None:
            model = self.path / str(best["model"])
            normalize = self.path / str(best["normalize"]) if best.get("normalize") else None
            for path in (model, normalize):
                if path is not None and not path.exists():
                    raise QuadGaitError(
                        f"{self.evaluations_path} names {path.name}, which is missing; "
                        "restore it or remove the run directory"
                    )
            return model, normalize
        normalize = self.normalize_path if self.normalize_path.exists() else None
        for path in (self.model_path, self.checkpoint_path):
            if path.exists():
                return path, normalize
        raise QuadGaitError(f"{self.path}: no model.zip or checkpoint.zip")

    @staticmethod
    def _read(path: Path) -> dict[str, Any]:
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise QuadGaitError(
                f"{path} cannot be read as JSON ({exc}); remove or restore it"
            ) from None
        if not isinstance(data, dict):
            raise QuadGaitError(f"{path} must hold a JSON object, got {type(data).__name__}")
        return data

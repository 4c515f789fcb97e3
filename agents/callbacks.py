"""Training callbacks: reward terms and gait parameters to TensorBoard; atomic checkpoints; a
wall-clock limit; periodic evaluations that keep the best policy."""

from __future__ import annotations

import time
from collections import defaultdict
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
from stable_baselines3.common.callbacks import BaseCallback

from agents.factory import atomic_save_model
from agents.runs import RunDir
from quadgait_env.io import write_json_atomic

__all__ = ["BestPolicySelection", "CheckpointCallback", "InfoLoggerCallback", "WallClockLimit"]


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


class BestPolicySelection(BaseCallback):
    """Evaluates the deterministic policy on fixed training seeds before learning, every
    ``every`` env steps and at the end, and keeps the best (rl-zoo3's ``--eval-freq`` with
    ``best_model.zip``, made reproducible and resumable).

    Each evaluation plays whole episodes of ``env_id`` as `agents.evaluation.run_episode` does
    (the same env, the observation normalised with the training statistics of the moment), one
    per seed, and scores their mean return: an evaluation of the selected model on those seeds
    gives the recorded score again. An improvement writes ``best-<steps>.zip`` and
    ``best-<steps>.pkl`` (the VecNormalize statistics), then ``evaluations.json`` naming them,
    then removes the former best, so that a kill at any moment leaves a complete pair named by
    the file. A resumed run reads the file and goes on from its last evaluation. The episodes'
    steps are counted in `env_steps` (a benchmark charges them to the learner's budget).

    Args:
        run: the run directory.
        env_id: the Gymnasium id.
        env_kwargs: the run's ``gym.make`` keywords (its ``max_episode_steps`` gives way to
            ``max_steps``, as in every evaluation).
        every: env steps between evaluations.
        seeds: one episode per seed.
        max_steps: the episodes' length.
    """

    def __init__(
        self,
        run: RunDir,
        env_id: str,
        env_kwargs: dict[str, Any],
        every: int,
        seeds: Sequence[int],
        max_steps: int,
    ) -> None:
        super().__init__()
        self.run = run
        self.env_id = env_id
        self.env_kwargs = dict(env_kwargs)
        self.every = every
        self.seeds = [int(s) for s in seeds]
        self.max_steps = max_steps
        state = run.evaluations()
        self.records: list[dict[str, Any]] = list(state.get("evaluations", []))
        self.best: dict[str, Any] | None = state.get("best")
        #: Env steps the evaluations played, all runs of the command together.
        self.env_steps = int(state.get("env_steps", 0))

    def _on_training_start(self) -> None:
        if not self.records:
            self.evaluate()

    def _on_step(self) -> bool:
        last = int(self.records[-1]["steps"]) if self.records else 0
        if self.num_timesteps - last >= self.every:
            self.evaluate()
        return True

    def _on_training_end(self) -> None:
        if not self.records or int(self.records[-1]["steps"]) != self.num_timesteps:
            self.evaluate()

    def evaluate(self) -> dict[str, Any]:
        """Evaluates the policy now; records it (and keeps it when best); returns the record."""
        from agents.evaluation import Policy, run_episode

        model, steps = self.model, int(self.num_timesteps)
        venv: Any = model.get_vec_normalize_env()

        def act(obs: npt.NDArray[np.float32]) -> npt.NDArray[np.float32]:
            x = venv.normalize_obs(obs) if venv is not None else obs
            action, _ = model.predict(x, deterministic=True)
            return np.asarray(action, dtype=np.float32)

        policy = Policy("candidate", "rl", self.env_kwargs, act)
        returns, falls, played = [], 0, 0
        for seed in self.seeds:
            metrics, log = run_episode(policy, self.env_id, seed, self.max_steps)
            returns.append(float(metrics["episode_return"]))
            falls += int(metrics["fall_rate"])
            played += len(log.t)
        self.env_steps += played
        score = float(np.mean(returns))
        record = {
            "steps": steps,
            "return_mean": score,
            "returns": returns,
            "falls": falls,
            "env_steps": played,
        }
        self.records.append(record)
        former = self.best
        if former is None or score > float(former["return_mean"]):
            name = f"best-{steps}"
            normalize = f"{name}.pkl" if venv is not None else None
            atomic_save_model(
                model, self.run.path / f"{name}.zip", venv, self.run.path / f"{name}.pkl"
            )
            self.best = {
                "steps": steps,
                "return_mean": score,
                "model": f"{name}.zip",
                "normalize": normalize,
            }
        write_json_atomic(
            self.run.evaluations_path,
            {
                "env_id": self.env_id,
                "seeds": self.seeds,
                "episode_steps": self.max_steps,
                "every": self.every,
                "env_steps": self.env_steps,
                "best": self.best,
                "evaluations": self.records,
            },
        )
        if self.best is not former:
            remove_stale_best(self.run, keep=self.best)
        self.logger.record("eval/return_mean", score)
        return record


def remove_stale_best(run: RunDir, keep: dict[str, Any] | None = None) -> None:
    """Removes the ``best-*`` files of ``run`` that ``keep`` (a best record) does not name."""
    names = {keep.get("model"), keep.get("normalize")} if keep else set()
    for path in [*run.path.glob("best-*.zip"), *run.path.glob("best-*.pkl")]:
        if path.name not in names:
            path.unlink(missing_ok=True)

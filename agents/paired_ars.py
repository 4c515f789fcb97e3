"""ARS whose two perturbations of each direction play the same episode (common random numbers).

sb3-contrib's ARS scores a direction δ by ``r(θ + δ) − r(θ − δ)``, each candidate on the next
episode of its environment. On this walker one episode's return moves by 3–6 % with its seed
(start noise, command program, terrain) and by as much with a perturbation of the gait of a few
thousandths, so with the two candidates on different episodes the difference is mostly the
episodes'. `PairedARS` gives both candidates of a direction the same episode seed, a fresh one
per direction and update (training seeds, `PAIRED_SEED_BASE`), so that the
difference is the perturbation's: the variance reduction of finite differences with common
random numbers, as in PEGASUS-style policy search. Single-process evaluation only (``n_envs``
1, no ``async_eval``), which is how this project runs ARS.
"""

from __future__ import annotations

from typing import Any

from sb3_contrib import ARS
from stable_baselines3.common.vec_env import VecEnvWrapper

from quadgait_env.errors import ConfigError

__all__ = ["EpisodeSeedPlan", "PairedARS"]

#: Seeds of the paired episodes: ``agents.config.TRAINING_SEED_BASE`` + 10 000 000 (a literal:
#: `agents.config` imports this module), apart from the training envs' own seeds and from the
#: evaluation seeds below ``TRAINING_SEED_BASE`` (a test ties it to ``TRAINING_SEED_BASE``).
PAIRED_SEED_BASE = 11_000_000


class EpisodeSeedPlan(VecEnvWrapper):
    """Seeds the next explicit resets from a plan (`plan`): the k-th `reset` after it starts
    the episode of the k-th seed; resets beyond the plan, and the vectorised env's own automatic
    resets at the end of an episode, are left alone."""

    def __init__(self, venv: Any) -> None:
        super().__init__(venv)
        self._plan: list[int] = []

    def plan(self, seeds: list[int]) -> None:
        """The seeds of the next explicit resets, in order."""
        self._plan = [int(s) for s in seeds]

    def reset(self) -> Any:
        if self._plan:
            self.venv.seed(self._plan.pop(0))
        return self.venv.reset()

    def step_wait(self) -> Any:
        return self.venv.step_wait()


class PairedARS(ARS):
    """`sb3_contrib.ARS` with each direction's + and − candidates on one episode seed. Its
    environment must contain an `EpisodeSeedPlan` (`agents.factory.make_vec_env` adds one for
    ``ars``)."""

    def evaluate_candidates(self, candidate_weights: Any, callback: Any, async_eval: Any) -> Any:
        if async_eval is not None or self.env is None or self.env.num_envs != 1:
            raise ConfigError(
                "PairedARS evaluates its candidates in one process on one env (n_envs 1, no "
                "async_eval): both candidates of a direction play the same episode"
            )
        planner: Any = self.env
        while not isinstance(planner, EpisodeSeedPlan):
            if not hasattr(planner, "venv"):
                raise ConfigError("PairedARS needs an EpisodeSeedPlan in its vectorised env")
            planner = planner.venv
        first = PAIRED_SEED_BASE + (self.seed or 0) * 1_000_000 + self._n_updates * self.n_delta
        seeds = [first + i for i in range(self.n_delta)]
        # The candidates are θ + δ_1 .. θ + δ_n, then θ − δ_1 .. θ − δ_n.
        planner.plan(seeds + seeds)
        return super().evaluate_candidates(candidate_weights, callback, async_eval)

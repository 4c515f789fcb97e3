"""SB3 models built from an `RLConfig`, and their atomic saving and loading with VecNormalize."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import gymnasium as gym

from agents.config import TRAINING_SEED_BASE, RLConfig, algorithm_class
from quadgait_env.errors import QuadGaitError
from quadgait_env.io import atomic_path

__all__ = [
    "atomic_save_model",
    "load_model",
    "make_env",
    "make_model",
    "make_vec_env",
    "start_at_origin",
]


def make_env(env_id: str, seed: int, **env_kwargs: Any) -> gym.Env:
    """One monitored environment."""
    from stable_baselines3.common.monitor import Monitor

    import quadgait_env  # noqa: F401  (registers the ids)

    env = Monitor(gym.make(env_id, **env_kwargs), info_keywords=())
    env.reset(seed=seed)
    return env


def make_vec_env(
    config: RLConfig,
    seed: int,
    normalize_path: Path | None = None,
    training: bool = True,
    monitor_dir: Path | None = None,
    append_monitor: bool = False,
    processes: int = 1,
) -> Any:
    """The vectorised (and, per config, normalised) training environments of a run, seeded from
    ``TRAINING_SEED_BASE + seed`` (apart from the evaluation seeds); episode statistics go to
    ``monitor_dir`` (the learning curves; ``append_monitor``: a resumed run adds to them).
    ``processes``: 1 steps the config's ``n_envs`` in this process (`DummyVecEnv`); more split
    them over that many processes, this one included (`agents.vec_env.WorkerVecEnv`: the same
    observations and rewards, faster on several cores)."""
    from stable_baselines3.common.env_util import make_vec_env as sb3_make_vec_env
    from stable_baselines3.common.vec_env import VecNormalize

    import quadgait_env  # noqa: F401
    from agents.vec_env import WorkerVecEnv

    env_id, vec_env_kwargs = config.env_id, None
    vec_env_cls: Any = None  # (SB3 annotates its own two classes only)
    if processes != 1:
        # Worker processes know the ids only once they import the package: name it in the id.
        env_id = env_id if ":" in env_id else f"quadgait_env:{env_id}"
        vec_env_cls = WorkerVecEnv
        vec_env_kwargs = {"n_processes": processes}
    venv = sb3_make_vec_env(
        env_id,
        n_envs=config.n_envs,
        seed=TRAINING_SEED_BASE + seed,
        env_kwargs=config.env_kwargs,
        monitor_dir=str(monitor_dir) if monitor_dir is not None else None,
        monitor_kwargs={"override_existing": not append_monitor},
        vec_env_cls=vec_env_cls,
        vec_env_kwargs=vec_env_kwargs,
    )
    if config.algo == "ars":
        from agents.paired_ars import EpisodeSeedPlan

        venv = EpisodeSeedPlan(venv)  # (PairedARS seeds each direction's two episodes alike)
    if config.normalize:
        if normalize_path is not None and normalize_path.exists():
            try:
                venv = VecNormalize.load(str(normalize_path), venv)
            except Exception as exc:  # a truncated or foreign pickle
                raise QuadGaitError(
                    f"{normalize_path} cannot be loaded ({type(exc).__name__}: {exc}); "
                    "remove the run directory to start over"
                ) from None
            venv.training = training
            venv.norm_reward = training
        else:
            venv = VecNormalize(
                venv, norm_obs=True, norm_reward=True, gamma=config.hyperparams.get("gamma", 0.99)
            )
    return venv


def _policy_kwargs(config: RLConfig) -> dict[str, Any]:
    import torch

    kwargs = dict(config.policy_kwargs)
    if "activation_fn" in kwargs:
        kwargs["activation_fn"] = {
            "tanh": torch.nn.Tanh,
            "relu": torch.nn.ReLU,
            "elu": torch.nn.ELU,
            "leaky_relu": torch.nn.LeakyReLU,
        }[kwargs["activation_fn"]]
    if config.algo != "ppo":
        kwargs.pop("ortho_init", None)
        kwargs.pop("log_std_init", None)
    return kwargs


def _single_thread_torch() -> None:
    """Small MLPs gain nothing from intra-op threads, and two processes on two cores that each
    spin several threads spend half their time in the kernel: one thread per process."""
    import torch

    torch.set_num_threads(1)


def make_model(config: RLConfig, venv: Any, seed: int, tensorboard_log: Path | None) -> Any:
    """A fresh model of the configured algorithm, its training episodes from
    ``TRAINING_SEED_BASE + seed`` (as `make_vec_env` seeds them)."""
    _single_thread_torch()
    model = algorithm_class(config.algo)(
        config.policy,
        venv,
        seed=seed,
        verbose=0,
        device="cpu",
        tensorboard_log=str(tensorboard_log) if tensorboard_log is not None else None,
        policy_kwargs=_policy_kwargs(config),
        **config.hyperparams,
    )
    # SB3 seeds the env with the model's own seed (the first episodes would be seeds 0, 1, ...:
    # the evaluation's); the first reset of training takes the training seeds again.
    venv.seed(TRAINING_SEED_BASE + seed)
    if tensorboard_log is None:
        # SB3's own default logger writes an empty ``SB3-<date>`` folder into the temp
        # directory at every ``learn``; a model without a log folder logs nowhere instead.
        from stable_baselines3.common.logger import Logger

        model.set_logger(Logger(folder=None, output_formats=[]))
    return model


def start_at_origin(model: Any) -> None:
    """Zeroes the layer that outputs the policy's action (its mean, for a stochastic one), so
    that the fresh policy acts 0 whatever it observes: on residual actions the walker it starts
    from, exactly (residual policy learning's start; SB3's own initialisation of that layer
    leaves a fresh PPO acting 0.005 on average and up to 0.02, varying with the observation,
    which re-plans the gait every step). Learning moves the layer from there. PPO's
    ``action_net``, SAC's, TQC's and TD3's ``actor.mu`` (TD3's target actor copied), ARS's
    linear ``action_net``."""
    import torch

    policy = model.policy
    head = policy.action_net if hasattr(policy, "action_net") else policy.actor.mu
    linear = [m for m in head.modules() if isinstance(m, torch.nn.Linear)]
    if not linear:
        raise QuadGaitError(f"{type(policy).__name__} has no linear action layer to start at 0")
    with torch.no_grad():
        linear[-1].weight.zero_()
        if linear[-1].bias is not None:
            linear[-1].bias.zero_()
    if getattr(policy, "actor_target", None) is not None:
        policy.actor_target.load_state_dict(policy.actor.state_dict())


def load_model(algo: str, path: Path, venv: Any = None) -> Any:
    """A saved model of algorithm ``algo`` (attached to ``venv`` if given).

    Raises:
        QuadGaitError: the file is truncated, or holds a model of another algorithm or env.
    """
    _single_thread_torch()
    try:
        return algorithm_class(algo).load(str(path), env=venv, device="cpu")
    except Exception as exc:
        raise QuadGaitError(
            f"{path} cannot be loaded as a {algo} model ({type(exc).__name__}: {exc}); "
            "remove it to start the run over"
        ) from None


def atomic_save_model(
    model: Any, path: Path, venv: Any = None, normalize_path: Path | None = None
) -> None:
    """Saves the model (and the VecNormalize statistics) so that an interrupt never leaves a
    half-written file: each is written under a temporary name and renamed into place."""
    with atomic_path(path) as tmp:
        model.save(str(tmp))
    if normalize_path is not None and venv is not None and hasattr(venv, "obs_rms"):
        with atomic_path(normalize_path) as tmp:
            venv.save(str(tmp))

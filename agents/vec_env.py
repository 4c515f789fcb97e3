"""`WorkerVecEnv`: a multiprocess VecEnv that pays one message per process and step, not one per
environment, and steps a share of the environments in the main process too.

SB3's `SubprocVecEnv` gives every environment its own process and pays one message round trip
per environment and step. On a small machine that round trip is most of the cost: on the 2-core
development VM a worker woken by a pipe steps the env at about half the speed of the same env
in the main process (~0.5 ms of wake-up per message against ~0.6 ms of stepping), and the main
process, idle while the workers step, then needs a core of its own to collect and send; two
workers ran *slower* than one env in-process (0.67–0.84×). Here ``n_processes`` processes step
the ``n_envs`` environments in contiguous shares: the main process steps the first share itself
while the workers step theirs (one message each per step), so ``n_processes`` cores are busy,
not ``n_processes + 1``; and each process polls a moment for its next message before it blocks
(``spin_s``), so that none waits for the scheduler to wake it. Measured on that VM
(`benchmarks/env_throughput.py`): 8 environments over 2 processes step 1.8× as many agent steps
per second as one environment in-process, 2 over 2 about 1.5× (1.15× without the polling).

The semantics are SB3's `SubprocVecEnv`'s: environments reset themselves at the end of an
episode (``terminal_observation`` and ``TimeLimit.truncated`` in the step's info), seeds and
options set with `seed` / `set_options` apply at the next `reset`, and the order of the
environments is ``env_fns``'. For the same seeds it returns the same observations, rewards
(float32, as `DummyVecEnv`'s) and infos as `DummyVecEnv`, so an agent trains the same on either
(tested).
"""

from __future__ import annotations

import itertools
import multiprocessing as mp
import os
import time
from collections.abc import Callable, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import (
    CloudpickleWrapper,
    VecEnv,
    VecEnvIndices,
    VecEnvObs,
    VecEnvStepReturn,
)

from quadgait_env.errors import ConfigError

__all__ = ["WorkerVecEnv"]


def _stack(observations: Sequence[Any], space: gym.Space[Any]) -> VecEnvObs:
    """One batch of per-environment observations (Box, Dict or Tuple spaces)."""
    if isinstance(space, gym.spaces.Dict):
        return {key: np.stack([o[key] for o in observations]) for key in space.spaces}
    if isinstance(space, gym.spaces.Tuple):
        return tuple(np.stack([o[i] for o in observations]) for i in range(len(space.spaces)))
    return np.stack(observations)


def _step(env: gym.Env, action: Any) -> tuple[Any, float, bool, dict[str, Any], dict[str, Any]]:
    """One SB3-style step: (obs, reward, done, info, reset_info), resetting at an episode's end."""
    obs, reward, terminated, truncated, info = env.step(action)
    done = terminated or truncated
    info["TimeLimit.truncated"] = truncated and not terminated
    reset_info: dict[str, Any] = {}
    if done:
        info["terminal_observation"] = obs
        obs, reset_info = env.reset()
    return obs, float(reward), done, info, reset_info


class _Raised:
    """An exception a worker's environment raised, sent back to be raised in the caller."""

    def __init__(self, exc: Exception) -> None:
        self.exc = exc


def _reset(env: gym.Env, seed: int | None, options: dict[str, Any] | None) -> tuple[Any, Any]:
    return env.reset(seed=seed, **({"options": options} if options else {}))


def _local(envs: list[gym.Env], cmd: str, data: Any) -> list[Any]:
    """The answers of ``envs`` (of one process) to an attribute or method command."""
    from stable_baselines3.common.env_util import is_wrapped

    if cmd == "env_method":
        name, args, kwargs, local = data
        return [envs[i].get_wrapper_attr(name)(*args, **kwargs) for i in local]
    if cmd == "get_attr":
        name, local = data
        return [envs[i].get_wrapper_attr(name) for i in local]
    if cmd == "set_attr":
        name, value, local = data
        for i in local:
            setattr(envs[i], name, value)
        return [None] * len(local)
    if cmd == "is_wrapped":
        wrapper, local = data
        return [is_wrapped(envs[i], wrapper) for i in local]
    raise NotImplementedError(f"`{cmd}` is not a command of the worker")


def _answer(envs: list[gym.Env], cmd: str, data: Any) -> list[Any] | _Raised:
    """What one process's ``envs`` answer to ``cmd``, or the exception one of them raised."""
    try:
        if cmd == "step":
            return [_step(env, action) for env, action in zip(envs, data, strict=True)]
        if cmd == "reset":
            return [
                _reset(env, *seed_options) for env, seed_options in zip(envs, data, strict=True)
            ]
        if cmd == "render":
            return [env.render() for env in envs]
        return _local(envs, cmd, data)
    except Exception as exc:
        return _Raised(exc)


def _collect(answers: list[list[Any] | _Raised]) -> list[Any]:
    """The answers of every process in order, or the first exception among them raised."""
    for answer in answers:
        if isinstance(answer, _Raised):
            raise answer.exc
    return [value for answer in answers for value in answer]  # type: ignore[union-attr]


#: How long a process polls for its next message before it blocks, by default, s.
SPIN_S = 0.002


def _wait(remote: Any, spin_s: float) -> None:
    """Polls ``remote`` for up to ``spin_s`` before blocking on it."""
    if spin_s > 0.0 and not remote.poll(0):
        deadline = time.perf_counter() + spin_s
        while not remote.poll(0) and time.perf_counter() < deadline:
            pass


def _worker(remote: Any, parent_remote: Any, env_fns: CloudpickleWrapper, spin_s: float) -> None:
    parent_remote.close()
    envs: list[gym.Env] = [fn() for fn in env_fns.var]
    while True:
        try:
            _wait(remote, spin_s)
            cmd, data = remote.recv()
        except EOFError:
            break
        if cmd == "close":
            for env in envs:
                env.close()
            remote.close()
            break
        # An environment's error (a bad action, get_attr of a name it lacks) goes back to be
        # raised in the caller, which keeps every pipe in step.
        remote.send(_answer(envs, cmd, data))


class WorkerVecEnv(VecEnv):
    """``len(env_fns)`` environments stepped by ``n_processes`` processes, the main one included
    (see the module docstring).

    Args:
        env_fns: one factory per environment (picklable with cloudpickle).
        n_processes: processes that step environments, at most ``len(env_fns)``: the main
            process steps the first share, ``n_processes - 1`` workers the others; the shares
            are contiguous and differ by at most one environment. 1: all in the main process.
        start_method: multiprocessing start method; default ``forkserver`` where available (as
            SB3's), else ``spawn``.
        spin_s: how long a process polls for its next message before it blocks (the main one
            for the workers' answers, a worker for its next command): a process woken by a
            pipe starts late (about 0.2–0.5 ms on the development VM), and a poll that finds
            the message costs nothing when each process has a core. Default `SPIN_S` where the
            machine has at least ``n_processes`` cores, else 0 (block at once, as SB3 does).
    """

    def __init__(
        self,
        env_fns: Sequence[Callable[[], gym.Env]],
        n_processes: int = 2,
        start_method: str | None = None,
        spin_s: float | None = None,
    ) -> None:
        n_envs = len(env_fns)
        if n_envs < 1:
            raise ConfigError("WorkerVecEnv needs at least one environment factory")
        if isinstance(n_processes, bool) or not isinstance(n_processes, int) or n_processes < 1:
            raise ConfigError(f"n_processes must be an integer >= 1, got {n_processes!r}")
        if n_processes > n_envs:
            raise ConfigError(
                f"n_processes ({n_processes}) must not exceed the number of environments ({n_envs})"
            )
        if spin_s is None:
            spin_s = SPIN_S if n_processes <= (os.cpu_count() or 1) else 0.0
        if isinstance(spin_s, bool) or not (isinstance(spin_s, (int, float)) and 0 <= spin_s <= 1):
            raise ConfigError(f"spin_s must be a number of seconds in [0, 1], got {spin_s!r}")
        self.spin_s = float(spin_s)
        if start_method is None:
            available = mp.get_all_start_methods()
            start_method = "forkserver" if "forkserver" in available else "spawn"
        bounds = np.linspace(0, n_envs, n_processes + 1).round().astype(int)
        #: Per process (the main one first), the indices of its environments.
        self.shares: list[range] = [
            range(int(lo), int(hi)) for lo, hi in itertools.pairwise(bounds)
        ]
        #: Per environment: (process, index within its share); process 0 is the main one.
        self._where = [(p, i - share.start) for p, share in enumerate(self.shares) for i in share]
        self.waiting = False
        self.closed = False
        self._actions: Any = None
        ctx = mp.get_context(start_method)
        pipes = [ctx.Pipe() for _ in self.shares[1:]]
        self.remotes = [remote for remote, _ in pipes]
        self.processes = []
        for (remote, work_remote), share in zip(pipes, self.shares[1:], strict=True):
            fns = CloudpickleWrapper([env_fns[i] for i in share])
            process = ctx.Process(  # type: ignore[attr-defined]
                target=_worker, args=(work_remote, remote, fns, self.spin_s), daemon=True
            )
            process.start()
            self.processes.append(process)
            work_remote.close()
        self.local_envs: list[gym.Env] = [env_fns[i]() for i in self.shares[0]]
        space_env = self.local_envs[0]
        super().__init__(n_envs, space_env.observation_space, space_env.action_space)

    # ------------------------------------------------------------------ stepping
    def step_async(self, actions: np.ndarray) -> None:
        for remote, share in zip(self.remotes, self.shares[1:], strict=True):
            remote.send(("step", [actions[i] for i in share]))
        self._actions = actions
        self.waiting = True

    def step_wait(self) -> VecEnvStepReturn:
        answers = [_answer(self.local_envs, "step", self._actions[: len(self.shares[0])])]
        for remote in self.remotes:
            _wait(remote, self.spin_s)
            answers.append(remote.recv())
        self.waiting = False
        results = _collect(answers)
        obs, rewards, dones, infos, self.reset_infos = zip(*results, strict=True)  # type: ignore[assignment]
        return (
            _stack(obs, self.observation_space),
            np.array(rewards, dtype=np.float32),
            np.array(dones, dtype=bool),
            list(infos),
        )

    def reset(self) -> VecEnvObs:
        for remote, share in zip(self.remotes, self.shares[1:], strict=True):
            remote.send(("reset", [(self._seeds[i], self._options[i]) for i in share]))
        local = [(self._seeds[i], self._options[i]) for i in self.shares[0]]
        answers = [_answer(self.local_envs, "reset", local)]
        results = _collect(answers + [remote.recv() for remote in self.remotes])
        obs, self.reset_infos = zip(*results, strict=True)  # type: ignore[assignment]
        self._reset_seeds()
        self._reset_options()
        return _stack(obs, self.observation_space)

    def close(self) -> None:
        if self.closed:
            return
        if self.waiting:
            for remote in self.remotes:
                remote.recv()
        for remote in self.remotes:
            remote.send(("close", None))
        for process in self.processes:
            process.join()
        for remote in self.remotes:
            remote.close()
        for env in self.local_envs:
            env.close()
        self.closed = True

    def get_images(self) -> Sequence[np.ndarray | None]:
        for remote in self.remotes:
            remote.send(("render", None))
        answers = [_answer(self.local_envs, "render", None)]
        return _collect(answers + [remote.recv() for remote in self.remotes])

    # ------------------------------------------------------------ env access
    def _call(
        self, indices: VecEnvIndices, cmd: str, payload: Callable[[list[int]], Any]
    ) -> list[Any]:
        """``cmd`` on the environments ``indices``, their answers in ``indices``' order: the
        workers' asked first (one message each), the main process's answered meanwhile."""
        order = list(self._get_indices(indices))
        groups: dict[int, list[int]] = {}
        for i in order:
            process, within = self._where[i]
            groups.setdefault(process, []).append(within)
        for process, local in groups.items():
            if process > 0:
                self.remotes[process - 1].send((cmd, payload(local)))
        answers: dict[tuple[int, int], Any] = {}
        raised: Exception | None = None
        for process, local in groups.items():
            values: Any
            if process == 0:  # (an exception is raised once every worker has answered)
                values = _answer(self.local_envs, cmd, payload(local))
            else:
                values = self.remotes[process - 1].recv()
            if isinstance(values, _Raised):
                raised = raised or values.exc
                continue
            for j, value in zip(local, values, strict=True):
                answers[(process, j)] = value
        if raised is not None:
            raise raised
        return [answers[self._where[i]] for i in order]

    def has_attr(self, attr_name: str) -> bool:
        try:
            self.get_attr(attr_name)
        except AttributeError:
            return False
        return True

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        return self._call(indices, "get_attr", lambda local: (attr_name, local))

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        self._call(indices, "set_attr", lambda local: (attr_name, value, local))

    def env_method(
        self,
        method_name: str,
        *method_args: Any,
        indices: VecEnvIndices = None,
        **method_kwargs: Any,
    ) -> list[Any]:
        return self._call(
            indices, "env_method", lambda local: (method_name, method_args, method_kwargs, local)
        )

    def env_is_wrapped(
        self, wrapper_class: type[gym.Wrapper], indices: VecEnvIndices = None
    ) -> list[bool]:
        return self._call(indices, "is_wrapped", lambda local: (wrapper_class, local))

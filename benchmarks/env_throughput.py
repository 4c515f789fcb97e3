"""Env overhead: physics steps per second inside the env vs raw mj_step loops (same run).

    python benchmarks/env_throughput.py [--robot ers210 | go1] [--steps 3000] [--repeats 3]
        [--rounds 16] [--round-steps 150]

For each configuration the env is stepped (resets excluded from the timing) and its physics
steps per second (agent steps x ticks x substeps) are compared with

- ``ratio``: a raw ``mj_step`` loop on the same model with constant controls, the robot standing
  as the env leaves it after a reset (the issue's definition);
- ``ratio_vs_replay``: a raw loop replaying the controls the env produced, each episode from the
  state its reset left, so the robot walks as it did in the env (checked: it ends each episode
  where the env's did): the same physics, none of the env's or the walker's Python.

With the gait action held, the env's control loop alone (``loop_only``: the walker's ticks, the
servo targets and the physics, none of ``env.step``'s own work) is measured against the replay
too: the least the env could reach with today's walker. Gymnasium's Ant-v5 (no controller at
all) is measured the same way for reference. The ratio vs replay is measured a second way,
robust to a host whose speed drifts (``interleaved``, `interleaved_ratios`): short rounds, each
a replayed segment, the env over the same segment and the replay again, the median of the
rounds' ratios; in the same rounds a twin env walks the segment with every walker tick
interpreted (`quadgait_env.gait.steady_tick.interpreted_ticks`) and every planned control tick
stepped through the mujoco package (`quadgait_env.envs.robot.interpreted_steps`), the same
outputs to the bit: what the two compiled paths save. And, inside the env's own steps, the
time of the physics (the simulated robot's ``step`` and ``step_each``) apart from the rest (env
and controller), per agent step: the overhead that does not depend on the robot.
"""

from __future__ import annotations

import argparse
import collections
import copy
import dataclasses
import math
import statistics
import time
from pathlib import Path
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np

import quadgait_env  # noqa: F401  (registers the ids)
from quadgait_env.envs.robot import interpreted_steps
from quadgait_env.gait.params import to_normalized
from quadgait_env.gait.steady_tick import interpreted_ticks
from quadgait_env.io import write_json_atomic


def raw_rate(model: Any, data: Any, steps: int) -> float:
    """Physics steps per second of a bare loop from ``data`` with its controls held."""
    data = copy.copy(data)
    start = time.perf_counter()
    mujoco.mj_step(model, data, 1)
    for _ in range(steps - 1):
        mujoco.mj_step(model, data)
    return steps / (time.perf_counter() - start)


@dataclasses.dataclass
class Episode:
    """One episode of an env run as a raw loop replays it: the state its reset left, the
    controls of each control tick, and the joint positions the env's robot ended it with."""

    start: Any
    controls: list[np.ndarray] = dataclasses.field(default_factory=list)
    end_qpos: np.ndarray | None = None


def replay_rate(model: Any, episodes: list[Episode], substeps: int) -> float:
    """Physics steps per second of a bare loop replaying recorded controls: each episode from
    the state its reset left (restoring it is not timed, as the env's resets are not). Raises
    if the replayed robot does not end an episode where the env's did: a replay that walked
    another way would time other physics."""
    elapsed, count = 0.0, 0
    for episode in episodes:
        seconds, data = replay_piece(model, episode.start, episode.controls, substeps)
        elapsed += seconds
        count += len(episode.controls) * substeps
        if not np.array_equal(data.qpos, episode.end_qpos):
            raise RuntimeError("the replay left the env's trajectory; the replay rate is void")
    return count / elapsed


def replay_piece(
    model: Any, state: Any, controls: list[np.ndarray], substeps: int
) -> tuple[float, Any]:
    """A bare loop replaying ``controls`` (one per control tick) from a copy of ``state``: the
    seconds it took (copying the state not timed) and the data it ends with."""
    data = copy.copy(state)
    start = time.perf_counter()
    for ctrl in controls:
        data.ctrl[:] = ctrl
        mujoco.mj_step(model, data, substeps)
    return time.perf_counter() - start, data


def _held_action(env: gym.Env) -> np.ndarray:
    """The action that holds the preset's gait (0 for residual actions)."""
    unwrapped: Any = env.unwrapped
    if getattr(getattr(unwrapped, "config", None), "gait_action", "") == "absolute":
        fields, bounds = unwrapped.config.gait_fields, unwrapped.actions.bounds
        return to_normalized(unwrapped.base_params, fields, bounds).astype(np.float32)
    return np.zeros(env.action_space.shape, dtype=np.float32)


class EnvRun:
    """An env stepped by ``policy`` (``hold`` or ``random``) from ``reset(seed=0)``, the random
    actions from a generator seeded 0, in pieces: every run of one env and policy walks the same
    trajectory (the one `record_controls` records)."""

    def __init__(self, env: gym.Env, policy: str) -> None:
        self.env, self.policy = env, policy
        self._rng = np.random.default_rng(0)
        env.reset(seed=0)
        self._hold = _held_action(env)

    def seconds(self, steps: int) -> float:
        """Seconds inside ``env.step`` over the next ``steps`` agent steps, resets not timed."""
        env, rng, shape = self.env, self._rng, self.env.action_space.shape
        elapsed = 0.0
        for _ in range(steps):
            action = (
                self._hold
                if self.policy == "hold"
                else rng.uniform(-1, 1, shape).astype(np.float32)
            )
            start = time.perf_counter()
            _, _, terminated, truncated, _ = env.step(action)
            elapsed += time.perf_counter() - start
            if terminated or truncated:
                env.reset()
        return elapsed


def env_rate(env: gym.Env, steps: int, policy: str, physics_per_step: int) -> float:
    """Physics steps per second inside ``env.step`` (``physics_per_step`` per agent step) over
    ``steps`` agent steps of ``policy`` (``hold`` or ``random``, `EnvRun`), resets not timed."""
    return steps * physics_per_step / EnvRun(env, policy).seconds(steps)


def loop_rate(env: gym.Env, steps: int, physics_per_step: int, episode_steps: int = 600) -> float:
    """Physics steps per second of the env's control loop alone (`ControlLoop.run_ticks`: the
    controller's ticks, the servo targets, the physics, the power), without ``env.step``'s own
    work, the gait action held as ``env.step`` applied it once after each reset (untimed), a
    reset every ``episode_steps`` agent steps: what the walker and the physics cost together."""
    unwrapped: Any = env.unwrapped
    ticks = unwrapped.config.agent_step_ticks
    elapsed, done = 0.0, 0
    while done < steps:
        env.reset(seed=done)
        env.step(_held_action(env))
        run = min(episode_steps, steps - done)
        start = time.perf_counter()
        for _ in range(run):
            unwrapped.loop.run_ticks(ticks)
        elapsed += time.perf_counter() - start
        done += run
    return done * physics_per_step / elapsed


def step_split(env: gym.Env, steps: int, policy: str) -> tuple[float, float]:
    """(physics, everything else) per agent step, µs, measured inside the same env steps: the
    simulated robot's ``step`` and ``step_each`` (the servos' targets and ``mj_step``; the planned
    ticks' leg powers too) is timed apart from the
    rest of the env and the controller. Resets (and their settling physics) count in neither:
    a gait that falls more often is not charged for its restarts."""
    parts, total = timed_parts(env, steps, policy, (("physics", "sim", ("step", "step_each")),))
    return parts["physics"], total - parts["physics"]


#: The parts of an agent step that `step_profile` times: label, the object (a path of
#: attributes from the unwrapped env) and its methods. Indented labels run inside the one above.
PROFILE_PARTS: tuple[tuple[str, str, tuple[str, ...]], ...] = (
    ("physics (the simulated robot's step, planned ticks)", "sim", ("step", "step_each")),
    ("controller ticks (and its steady batches)", "controller", ("tick", "steady_targets")),
    ("gait change or request (Walker.set_params, .request)", "walker", ("set_params", "request")),
    ("  speed limit (stance rates, factor)", "walker._speed_limit", ("update", "scale")),
    ("  body-path stitch", "walker._path", ("request_velocity",)),
    ("  swing re-plans", "walker._swings", ("replan",)),
    ("  clock, height, pitch and sway ramps", "walker", ("_retime",)),
    ("action check and decode", "actions", ("check", "decode")),
    ("observation", "", ("_observe",)),
)


def step_profile(env: gym.Env, steps: int, policy: str) -> dict[str, float]:
    """µs per agent step spent in each of `PROFILE_PARTS` (and the ``rest`` of ``env.step``),
    inside the same env steps, resets excluded. Each timed call adds the timer's own cost (about
    0.2 µs), so the parts read a little high against `step_split`."""
    out, total = timed_parts(env, steps, policy, PROFILE_PARTS)
    top = sum(v for k, v in out.items() if not k.startswith(" "))
    out["rest of env.step (rewards, metrics, info, the loop)"] = total - top
    return out


def timed_parts(
    env: gym.Env, steps: int, policy: str, parts: tuple[tuple[str, str, tuple[str, ...]], ...]
) -> tuple[dict[str, float], float]:
    """µs per agent step inside each of ``parts`` (label, attribute path from the unwrapped
    env, methods; a part whose object the env lacks is left out) and inside ``env.step`` in all,
    over ``steps`` agent steps; what a reset spends counts in none of them."""
    unwrapped: Any = env.unwrapped
    spent: dict[str, float] = {}
    running: set[str] = set()
    patched: list[tuple[Any, str]] = []
    for label, path, methods in parts:
        owner = unwrapped
        for name in filter(None, path.split(".")):
            owner = getattr(owner, name, None)
        if owner is None:
            continue  # e.g. no walker in the joints mode
        spent[label] = 0.0
        for method in methods:
            inner = getattr(owner, method)

            def timed(*args: Any, _inner: Any = inner, _label: str = label, **kwargs: Any) -> Any:
                if _label in running:  # (a part's method inside another of its own: once)
                    return _inner(*args, **kwargs)
                running.add(_label)
                start = time.perf_counter()
                try:
                    return _inner(*args, **kwargs)
                finally:
                    spent[_label] += time.perf_counter() - start
                    running.discard(_label)

            setattr(owner, method, timed)
            patched.append((owner, method))
    inner_reset = env.reset

    def reset(*args: Any, **kwargs: Any) -> Any:
        before = dict(spent)
        try:
            return inner_reset(*args, **kwargs)
        finally:
            spent.update(before)

    env.reset = reset  # type: ignore[method-assign]
    try:
        total = steps / env_rate(env, steps, policy, 1)  # the time inside env.step only
    finally:
        del env.reset
        for owner, method in patched:
            delattr(owner, method)
    return {label: 1e6 * t / steps for label, t in spent.items()}, 1e6 * total / steps


def record_controls(env: gym.Env, steps: int, policy: str) -> list[Episode]:
    """The episodes of a run of ``steps`` agent steps (`Episode`), each from its reset."""
    unwrapped: Any = env.unwrapped
    episodes: list[Episode] = []
    substeps = unwrapped.loop.n_substeps
    count = 0

    def after_physics_step(sim: Any) -> None:
        # The controls are held over a tick's substeps: keep them once per tick.
        nonlocal count
        if count % substeps == 0:
            episodes[-1].controls.append(sim.data.ctrl.copy())
        count += 1

    def end_episode() -> None:
        if episodes:
            episodes[-1].end_qpos = unwrapped.data.qpos.copy()

    inner_reset = env.reset

    def reset(*args: Any, **kwargs: Any) -> Any:
        nonlocal count
        end_episode()
        try:
            return inner_reset(*args, **kwargs)
        finally:
            episodes.append(Episode(copy.copy(unwrapped.data)))
            count = 0

    env.reset = reset  # type: ignore[method-assign]
    unwrapped.on_substep = after_physics_step
    try:
        env_rate(env, steps, policy, 1)
        end_episode()
    finally:
        unwrapped.on_substep = None
        del env.reset
    return [episode for episode in episodes if episode.controls]


#: One piece of a replayed segment: the state it starts from and its control ticks.
Piece = tuple[Any, list[np.ndarray]]


def replay_segments(
    model: Any, episodes: list[Episode], substeps: int, ticks: int
) -> list[list[Piece]]:
    """The recorded run cut into segments of ``ticks`` control ticks, in order, each as the
    pieces a raw loop replays (a piece ends where its episode does): the states are found by
    replaying the run once (checked, as in `replay_rate`, against where each episode ended)."""
    segments: list[list[Piece]] = [[]]
    count = 0
    for episode in episodes:
        data = copy.copy(episode.start)
        piece: Piece = (copy.copy(data), [])
        for ctrl in episode.controls:
            if count == ticks:
                segments[-1].append(piece)
                segments.append([])
                piece, count = (copy.copy(data), []), 0
            piece[1].append(ctrl)
            data.ctrl[:] = ctrl
            mujoco.mj_step(model, data, substeps)
            count += 1
        segments[-1].append(piece)
        if not np.array_equal(data.qpos, episode.end_qpos):
            raise RuntimeError("the replay left the env's trajectory; the replay rate is void")
    return segments


def _replay_seconds(model: Any, segment: list[Piece], substeps: int) -> float:
    return sum(replay_piece(model, state, controls, substeps)[0] for state, controls in segment)


def interleaved_ratios(
    env: gym.Env, twin: gym.Env | None, policy: str, rounds: int, steps: int
) -> dict[str, Any]:
    """The env's time over a raw loop's on the same physics, from short rounds: in each, the
    replay of a segment of ``steps`` agent steps, the env over that segment, ``twin`` (an env of
    the same config; None: none) over it with every tick interpreted and stepped in Python
    (`interpreted_ticks`, `interpreted_steps`), and the replay again; each ratio is the env's
    seconds over the two replays' mean. A host whose speed drifts over seconds (this one's by up
    to 2x) moves all of a round alike, which the medians of long runs measured apart do not
    see."""
    unwrapped: Any = env.unwrapped
    model, substeps = unwrapped.model, unwrapped.loop.n_substeps
    episodes = record_controls(env, rounds * steps, policy)
    segments = replay_segments(model, episodes, substeps, steps * unwrapped.config.agent_step_ticks)
    run = EnvRun(env, policy)
    slow = EnvRun(twin, policy) if twin is not None else None
    ratios, interpreted = [], []
    for segment in segments[:rounds]:
        replay = _replay_seconds(model, segment, substeps)
        inside = run.seconds(steps)
        if slow is not None:
            with interpreted_ticks(), interpreted_steps():
                interpreted.append(slow.seconds(steps))
        replay = 0.5 * (replay + _replay_seconds(model, segment, substeps))
        ratios.append(inside / replay)
        if slow is not None:
            interpreted[-1] /= replay
    out: dict[str, Any] = {
        "rounds": rounds,
        "agent_steps_per_round": steps,
        "ratio_vs_replay_median": statistics.median(ratios),
        "ratio_vs_replay_range": [min(ratios), max(ratios)],
    }
    if interpreted:
        out["interpreted_ticks_ratio_vs_replay_median"] = statistics.median(interpreted)
        out["interpreted_ticks_ratio_vs_replay_range"] = [min(interpreted), max(interpreted)]
    return out


def _vec_rate(venv: Any, steps: int) -> float:
    venv.reset()
    action = np.zeros((venv.num_envs, *venv.action_space.shape), dtype=np.float32)
    for _ in range(min(50, steps)):
        venv.step(action)
    start = time.perf_counter()
    for _ in range(steps):
        venv.step(action)
    return steps * venv.num_envs / (time.perf_counter() - start)


def _echo(conn: Any) -> None:
    while (message := conn.recv()) is not None:
        conn.send(message)


#: `WorkerVecEnv` set-ups measured: environments over 2 processes (the main one included).
WORKER_ENVS = (2, 4, 8)


def vec_env_scaling(
    steps: int, robot: str = "ers210", repeats: int = 3, worker_envs: tuple[int, ...] = WORKER_ENVS
) -> dict[str, float]:
    """Agent steps per second of one env (DummyVecEnv), of SB3's SubprocVecEnv with two workers
    and of `agents.vec_env.WorkerVecEnv` with ``worker_envs`` (2, 4 and 8) environments over two
    processes (the main one stepping its share), held gait action, in ``repeats`` interleaved
    rounds (medians; a speed-up is the median of each round's, against that round's one env:
    this VM's second core comes and goes with its neighbours' load); and the machine's pipe
    round trip, which a worker pays every step."""
    import multiprocessing

    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    from agents.vec_env import WorkerVecEnv

    env_id, kwargs = "quadgait_env:QuadGait-Speed-v0", {"robot": robot}

    def rate(n_envs: int, cls: Any, **vec_kwargs: Any) -> float:
        venv = make_vec_env(
            env_id, n_envs=n_envs, vec_env_cls=cls, env_kwargs=kwargs, vec_env_kwargs=vec_kwargs
        )
        try:
            return _vec_rate(venv, max(steps // n_envs, 4))
        finally:
            venv.close()

    rounds: dict[str, list[float]] = collections.defaultdict(list)
    for _ in range(repeats):
        one = rate(1, DummyVecEnv)
        rounds["one_env_steps_per_s"].append(one)
        two = rate(2, SubprocVecEnv)
        rounds["subproc_2_steps_per_s"].append(two)
        rounds["speedup"].append(two / one)
        for n_envs in worker_envs:
            r = rate(n_envs, WorkerVecEnv, n_processes=2)
            rounds[f"worker_2_processes_{n_envs}_envs_steps_per_s"].append(r)
            rounds[f"worker_2_processes_{n_envs}_envs_speedup"].append(r / one)
    medians = {key: statistics.median(values) for key, values in rounds.items()}
    parent, child = multiprocessing.Pipe()
    echo = multiprocessing.Process(target=_echo, args=(child,))
    echo.start()
    payload = (np.zeros(60, dtype=np.float32), 0.0, False, {f"k{i}": 0.0 for i in range(30)})
    start = time.perf_counter()
    for _ in range(500):
        parent.send(payload)
        parent.recv()
    round_trip = (time.perf_counter() - start) / 500
    parent.send(None)
    echo.join()
    return {**medians, "rounds": repeats, "pipe_round_trip_us": 1e6 * round_trip}


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--steps", type=int, default=3000, help="agent steps per measurement")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--rounds", type=int, default=16, help="interleaved rounds")
    parser.add_argument("--round-steps", type=int, default=150, help="agent steps per round")
    parser.add_argument("--robot", default="ers210", help="robot name (ers210, go1)")
    parser.add_argument("--out", type=Path, default=None, help="default runs/benchmarks/...")
    parser.add_argument(
        "--smoke", action="store_true", help="seconds: 50 steps, one repeat, 2 WorkerVecEnv envs"
    )
    args = parser.parse_args()
    suffix = "" if args.robot == "ers210" else f"_{args.robot}"
    args.out = args.out or Path(f"runs/benchmarks/env_throughput{suffix}.json")
    if args.smoke:
        args.steps, args.repeats, args.rounds, args.round_steps = 50, 1, 2, 10
    if args.steps < 4 or args.repeats < 1 or args.rounds < 1 or args.round_steps < 1:
        parser.error("--steps must be >= 4, --repeats, --rounds and --round-steps >= 1")
    results: dict[str, Any] = {"robot": args.robot}
    cases = [
        (
            "QuadGait-Speed-v0 gait, held action",
            "QuadGait-Speed-v0",
            {"action_mode": "gait"},
            "hold",
        ),
        (
            "QuadGait-Speed-v0 gait, random actions",
            "QuadGait-Speed-v0",
            {"action_mode": "gait"},
            "random",
        ),
        (
            "QuadGait-Track-v0 command, random actions",
            "QuadGait-Track-v0",
            {"action_mode": "command"},
            "random",
        ),
        (
            "QuadGait-Speed-v0 joints, random actions",
            "QuadGait-Speed-v0",
            {"action_mode": "joints"},
            "random",
        ),
        ("Ant-v5 (reference), random actions", "Ant-v5", {}, "random"),
    ]
    for label, env_id, kwargs, policy in cases:
        if env_id.startswith("QuadGait"):
            kwargs = {**kwargs, "robot": args.robot}
        env = gym.make(env_id, **kwargs)
        unwrapped: Any = env.unwrapped
        ours = env_id.startswith("QuadGait")
        per_step = (
            unwrapped.config.agent_step_ticks * unwrapped.loop.n_substeps
            if ours
            else unwrapped.frame_skip
        )
        model = unwrapped.model
        env.reset(seed=0)
        standing = copy.copy(unwrapped.data)
        episodes = record_controls(env, args.steps, policy) if ours else []
        rows = []
        looped = ours and policy == "hold"
        walks = ours and unwrapped.walker is not None
        for _ in range(args.repeats):
            inside = env_rate(env, args.steps, policy, per_step)
            raw = raw_rate(model, standing, args.steps * per_step // 4)
            replay = replay_rate(model, episodes, unwrapped.loop.n_substeps) if ours else raw
            loop = loop_rate(env, args.steps, per_step) if looped else math.nan
            rows.append((raw, replay, inside, loop))
        raw, replay, inside, loop = (statistics.median(col) for col in zip(*rows, strict=True))
        interleaved: dict[str, Any] = {}
        if ours:
            twin = gym.make(env_id, **kwargs) if walks else None
            interleaved = interleaved_ratios(env, twin, policy, args.rounds, args.round_steps)
            if twin is not None:
                twin.close()
        physics_us, rest_us = step_split(env, args.steps, policy) if ours else (math.nan,) * 2
        profile = step_profile(env, args.steps, policy) if ours else {}
        results[label] = {
            "physics_us_per_step": physics_us,
            "env_and_controller_us_per_step": rest_us,
            "raw_physics_steps_per_s": raw,
            "replay_physics_steps_per_s": replay,
            "env_physics_steps_per_s": inside,
            "ratio": raw / inside,
            "ratio_vs_replay": replay / inside,
            "loop_only_physics_steps_per_s": loop,
            "loop_only_ratio_vs_replay": replay / loop,
            "interleaved": interleaved,
            "profile_us_per_step": profile,
        }
        print(
            f"{label:<44} raw {raw:7.0f}/s  replay {replay:7.0f}/s  env {inside:7.0f}/s  "
            f"ratio {raw / inside:.2f}  vs replay {replay / inside:.2f}  per step: physics "
            f"{physics_us:.0f} us, env and controller {rest_us:.0f} us"
        )
        if interleaved:
            low, high = interleaved["ratio_vs_replay_range"]
            line = (
                f"    interleaved rounds ({args.rounds} x {args.round_steps} steps): vs replay "
                f"{interleaved['ratio_vs_replay_median']:.2f} ({low:.2f}-{high:.2f})"
            )
            if walks:
                ratio = interleaved["interpreted_ticks_ratio_vs_replay_median"]
                line += f"; every tick interpreted {ratio:.2f}"
            print(line)
        if looped:
            print(
                f"    the control loop alone (walker ticks and physics, no env.step): "
                f"{loop:7.0f}/s, vs replay {replay / loop:.2f}"
            )
        for part, us in profile.items():
            print(f"    {part:<54} {us:6.1f} us")
        env.close()
    worker_envs = WORKER_ENVS[:1] if args.smoke else WORKER_ENVS
    results["vec_env"] = vec_env_scaling(args.steps, args.robot, args.repeats, worker_envs)
    v = results["vec_env"]
    print(
        f"SubprocVecEnv x2 {v['subproc_2_steps_per_s']:.0f} agent steps/s vs one env "
        f"{v['one_env_steps_per_s']:.0f}/s: {v['speedup']:.2f}x (pipe round trip "
        f"{v['pipe_round_trip_us']:.0f} us)"
    )
    for n_envs in worker_envs:
        print(
            f"WorkerVecEnv, {n_envs} envs over 2 processes: "
            f"{v[f'worker_2_processes_{n_envs}_envs_steps_per_s']:.0f} agent steps/s, "
            f"{v[f'worker_2_processes_{n_envs}_envs_speedup']:.2f}x one env"
        )
    write_json_atomic(args.out, results)
    print(f"written {args.out}")


if __name__ == "__main__":
    main()

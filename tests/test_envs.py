"""The Gymnasium environments: checkers, invariants, determinism, bad input, rendering, vec envs."""

from __future__ import annotations

import subprocess
import sys
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import quadgait_env
from quadgait_env.envs.env import QuadGaitEnv
from quadgait_env.errors import ConfigError, QuadGaitError

IDS = list(quadgait_env.ENV_IDS)
#: The walking tasks (the kick task runs the motion state machine and has no joints mode).
WALK_IDS = [i for i in IDS if i != "QuadGait-Kick-v0"]
MODES = ["gait", "command", "full", "joints"]
PAIRS = [(i, m) for i in IDS for m in MODES if not (i == "QuadGait-Kick-v0" and m == "joints")]


@pytest.mark.parametrize(("env_id", "mode"), PAIRS)
def test_gymnasium_and_sb3_checkers_pass_without_warnings(env_id: str, mode: str) -> None:
    env = gym.make(env_id, action_mode=mode)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        # The render modes are checked below: "human" needs a display.
        check_env(env.unwrapped, skip_render_check=True)
        sb3_check_env(env.unwrapped, warn=True)
    assert [str(w.message) for w in caught] == []
    env.close()


@pytest.mark.parametrize("env_id", IDS)
def test_hundred_random_episodes_are_finite_and_terms_sum_exactly(env_id: str) -> None:
    env = gym.make(env_id, max_episode_steps=25)
    env.action_space.seed(0)
    for episode in range(100):
        obs, info = env.reset(seed=episode)
        assert np.isfinite(obs).all() and env.observation_space.contains(obs)
        done = False
        while not done:
            obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
            assert np.isfinite(obs).all() and obs.dtype == np.float32
            assert env.observation_space.contains(obs)
            terms = [v for k, v in info.items() if k.startswith("reward_")]
            total = 0.0
            for v in terms:
                total += v
            assert total == reward and len(terms) >= 4
            for key in ("stitches", "clamped_ik", "clamped_requests", "trunk_velocity", "fell"):
                assert key in info
            done = terminated or truncated
    env.close()


def _rollout(env: gym.Env, seed: int, steps: int) -> tuple[list[np.ndarray], list[float]]:
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    observations, rewards = [obs], []
    for _ in range(steps):
        obs, reward, terminated, truncated, _ = env.step(rng.uniform(-1, 1, env.action_space.shape))
        observations.append(obs)
        rewards.append(reward)
        if terminated or truncated:
            break
    return observations, rewards


@pytest.mark.parametrize("env_id", IDS)
def test_same_seed_same_rollout_bit_for_bit(env_id: str) -> None:
    a = _rollout(gym.make(env_id, action_mode="full", obs_noise_std=0.01), 7, 60)
    b = _rollout(gym.make(env_id, action_mode="full", obs_noise_std=0.01), 7, 60)
    assert len(a[0]) == len(b[0])
    for x, y in zip(a[0], b[0], strict=True):
        np.testing.assert_array_equal(x, y)
    assert a[1] == b[1]


def test_reset_is_not_affected_by_earlier_steps() -> None:
    env = gym.make("QuadGait-Track-v0", action_mode="full")
    first, _ = env.reset(seed=3)
    for _ in range(40):
        env.step(env.action_space.sample())
    again, _ = env.reset(seed=3)
    np.testing.assert_array_equal(first, again)
    fresh, _ = gym.make("QuadGait-Track-v0", action_mode="full").reset(seed=3)
    np.testing.assert_array_equal(first, fresh)


#: Observation entries allowed to stay constant over an episode, and why.
DOCUMENTED_CONSTANT = {
    # Speed asks for straight ahead only: no lateral or turning plan in the gait mode.
    ("QuadGait-Speed-v0", "gait"): {"planned_velocity[1]", "planned_velocity[2]"},
    # The pure-pursuit command and so the plan never ask for sideways motion.
    ("QuadGait-Waypoints-v0", "gait"): {"planned_velocity[1]", "command[1]"},
    ("QuadGait-Waypoints-v0", "command"): {"command[1]"},
    ("QuadGait-Waypoints-v0", "joints"): {"command[1]"},
}


@pytest.mark.parametrize("env_id", WALK_IDS)
@pytest.mark.parametrize("mode", ["gait", "command", "joints"])
def test_no_observation_element_is_constant_over_an_episode(env_id: str, mode: str) -> None:
    env = gym.make(env_id, action_mode=mode)
    env.action_space.seed(1)
    observations = [env.reset(seed=1)[0]]
    # Gait actions are offsets from the preset (the default residual mode): jitter around it.
    centre = 0.0
    for _ in range(600):
        obs, _, terminated, truncated, _ = env.step(centre + 0.1 * env.action_space.sample())
        observations.append(obs)
        if terminated or truncated:
            break
    assert len(observations) > 300, "the episode must be long enough to judge"
    stacked = np.array(observations)
    constant = set()
    for name, indices in env.unwrapped.observation_structure.items():
        for j, i in enumerate(indices):
            if np.ptp(stacked[:, i]) == 0.0:
                constant.add(f"{name}[{j}]")
    assert constant <= DOCUMENTED_CONSTANT.get((env_id, mode), set())


def test_observation_entries_keep_those_entries_of_the_full_observation() -> None:
    kwargs = {"action_mode": "gait", "obs_noise_std": 0.01}
    full = gym.make("QuadGait-Track-v0", **kwargs)
    kept = gym.make(
        "QuadGait-Track-v0", observation_entries=["command", "gyro", "gait_params"], **kwargs
    )
    # The table's order, whatever the order asked; the sensor entry still gets its noise.
    assert list(kept.unwrapped.observation_structure) == ["gyro", "gait_params", "command"]
    a, _ = full.reset(seed=3)
    b, _ = kept.reset(seed=3)
    for _ in range(5):
        action = np.full(full.action_space.shape, 0.1, dtype=np.float32)
        a, *_ = full.step(action)
        b, *_ = kept.step(action)
    fs, ks = full.unwrapped.observation_structure, kept.unwrapped.observation_structure
    for name in ("gait_params", "command"):
        np.testing.assert_array_equal(b[ks[name]], a[fs[name]])
    assert b.shape == (3 + 6 + 3,) and kept.observation_space.shape == b.shape
    assert not np.array_equal(b[ks["gyro"]], a[fs["gyro"]])  # the noise draws differ in size
    check_env(kept.unwrapped, skip_render_check=True)


@pytest.mark.parametrize(
    ("entries", "message"),
    [
        (["command"], r"observation entries \['command'\] are not provided here; allowed:"),
        (["gyro", "wings"], "unknown observation entry 'wings'"),
        ([], "must be distinct entry names"),
        (["gyro", "gyro"], "must be distinct entry names"),
        ("gyro", "must be distinct entry names"),
        (3, "must be distinct entry names"),
    ],
)
def test_bad_observation_entries_name_what_is_allowed(entries: object, message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        gym.make("QuadGait-Speed-v0", observation_entries=entries)


def test_observations_do_not_share_memory() -> None:
    env = gym.make("QuadGait-Speed-v0")
    a, _ = env.reset(seed=0)
    b, *_ = env.step(env.action_space.sample())
    assert not np.shares_memory(a, b)


@pytest.mark.parametrize("bad", [[np.nan] * 6, [np.inf] * 6, [0.0] * 5, [[0.0] * 6], "fast"])
def test_bad_actions_raise_a_clear_error(bad: object) -> None:
    env = gym.make("QuadGait-Speed-v0")
    env.reset(seed=0)
    with pytest.raises(QuadGaitError, match="action"):
        env.unwrapped.step(bad)


def test_out_of_range_actions_are_clipped() -> None:
    results = []
    for scale in (1.0, 7.5):
        env = gym.make("QuadGait-Track-v0", action_mode="full")
        env.reset(seed=2)
        action = scale * np.array([1, -1, 1, -1, 1, -1, 1, 0.5, -1], dtype=np.float64)
        results.append(env.unwrapped.step(np.clip(action, -scale, scale))[0])
    np.testing.assert_array_equal(results[0], results[1])


def test_a_checked_action_is_the_callers_copy_and_a_held_one_costs_no_rate() -> None:
    """`ActionLayout.check` never hands back the caller's array (the layout keeps the last
    action); the same entries again decode as held (rate 0), whatever their dtype."""
    env = gym.make("QuadGait-Track-v0", action_mode="full")
    env.reset(seed=2)
    layout = env.unwrapped.actions
    action = np.full(layout.size, 0.25)
    checked = layout.check(action)
    assert checked is not action
    checked[0] = 0.5
    assert action[0] == 0.25
    first = layout.decode(layout.check(action))
    assert first.gait is not None and first.rate == 0.0  # (the first action has no rate)
    again = layout.decode(layout.check(action.astype(np.float32)))
    assert again.gait is None and again.rate == 0.0
    moved = action.copy()
    moved[0] = -0.25
    assert layout.decode(layout.check(moved)).rate == pytest.approx(0.25)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"speed": 3}, r"unknown keyword argument\(s\) \['speed'\]; allowed:"),
        ({"action_mode": "torque"}, "unknown action_mode 'torque'; allowed: 'gait', 'command'"),
        ({"agent_step_ticks": 0}, r"agent_step_ticks must be in \[1, 1000\]"),
        ({"agent_step_ticks": 2.5}, "whole number"),
        ({"physics_dt_s": 0.003}, "whole multiple"),
        ({"reward_weights": {"speedy": 1.0}}, r"unknown reward term\(s\) \['speedy'\]"),
        ({"command_ranges": {"vz_mps": 1.0}}, "unknown command_ranges key"),
        ({"obs_noise_std": -1.0}, "obs_noise_std"),
        ({"gait_fields": ("beta", "wings")}, "unknown gait field 'wings'"),
        ({"preset": "gallop"}, "unknown preset 'gallop'"),
        ({"robot": "ers7"}, "unknown robot 'ers7'"),
        ({"render_mode": "ascii"}, "unknown render_mode 'ascii'"),
        # The wrong kind of value names the field too (it used to fail inside a comparison).
        ({"settle_s": [0.1, 0.2]}, r"settle_s must be a number in \[0.0, 10.0\], got \[0.1"),
        ({"servo_speed_scale": True}, "servo_speed_scale must be a number"),
        ({"gait_fields": 3}, "gait_fields must be a non-empty list of gait parameter names"),
        ({"reward_weights": {"energy": [1.0]}}, r"reward_weights\['energy'\] must be a number"),
        ({"command_ranges": {"hold_s": 2.0}}, r"command_ranges.hold_s must be two numbers"),
        ({"walker_overrides": {"schedule_cycle_time_s": 1.3}}, "must be two numbers"),
        ({"walker_overrides": {"path": "fast"}}, "path must be a mapping of body path limits"),
    ],
)
def test_bad_keyword_arguments_raise_naming_them(kwargs: dict, message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        gym.make("QuadGait-Speed-v0", **kwargs)


def test_agent_step_length_sets_render_fps_and_episode_time() -> None:
    env = gym.make("QuadGait-Speed-v0", agent_step_ticks=25)
    assert env.unwrapped.metadata["render_fps"] == pytest.approx(1 / 0.2)
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.zeros(6))
    assert info["t"] == pytest.approx(0.2)
    assert gym.make("QuadGait-Speed-v0").unwrapped.metadata["render_fps"] == pytest.approx(31.25)


def test_gait_actions_reach_the_walker_and_joint_actions_bypass_it() -> None:
    env = gym.make("QuadGait-Speed-v0", action_mode="gait", gait_action="absolute")
    env.reset(seed=0)
    env.step(np.ones(6))
    walker = env.unwrapped.walker
    assert walker.params.beta == 1.0 and walker.params.step_height_m == 0.06
    # Residual gait actions (the default): 0 is the preset, the sum is clipped to the bounds.
    env = gym.make("QuadGait-Speed-v0", action_mode="gait")
    env.reset(seed=0)
    env.step(np.zeros(6))
    assert env.unwrapped.walker.params == env.unwrapped.base_params
    env.step(np.full(6, -1.0))
    assert env.unwrapped.walker.params.beta == 0.5
    joints = gym.make("QuadGait-Speed-v0", action_mode="joints")
    joints.reset(seed=0)
    assert joints.unwrapped.walker is None
    joints.step(np.full(12, 0.2))
    assert not np.allclose(joints.unwrapped.sim.servo_targets(), joints.unwrapped.controller.stance)


def test_the_tuned_crawl_walks_forward_in_the_speed_task() -> None:
    env = gym.make("QuadGait-Speed-v0")
    env.reset(seed=0)
    neutral = np.zeros(6)  # the preset itself: action 0 is the middle of each bound, so hold it
    base = env.unwrapped.base_params
    from quadgait_env.gait.params import TUNABLE_FIELDS

    hold = np.zeros(len(TUNABLE_FIELDS))  # residual gait actions: 0 holds the preset
    assert base == env.unwrapped.base_params
    total_forward = 0.0
    for _ in range(150):
        _, _, terminated, _, info = env.step(hold)
        total_forward += info["reward_forward"]
        assert not terminated
    assert neutral.shape == hold.shape
    assert env.unwrapped.sim.torso_position()[0] > 0.1
    assert total_forward > 0.0


@pytest.mark.parametrize("env_id", IDS)
def test_action_rate_term_is_the_squared_change_of_the_action(env_id: str) -> None:
    env = gym.make(env_id, reward_weights={"action_rate": 2.0})
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    last = None
    for _ in range(4):
        action = rng.uniform(-1.5, 1.5, env.action_space.shape)  # clipped to [-1, 1]
        _, _, _, _, info = env.step(action)
        clipped = np.clip(action, -1.0, 1.0)
        change = 0.0 if last is None else float(np.sum((clipped - last) ** 2))
        assert info["reward_action_rate"] == pytest.approx(-2.0 * change, rel=1e-12)
        last = clipped
    env.reset(seed=1)
    _, _, _, _, info = env.step(np.zeros(env.action_space.shape))
    assert info["reward_action_rate"] == 0.0  # a new episode starts without a change
    plain = gym.make(env_id)
    plain.reset(seed=0)
    for _ in range(2):
        _, _, _, _, info = plain.step(plain.action_space.sample())
        assert info["reward_action_rate"] == 0.0  # weight 0 by default: the tasks are unchanged
    env.close()
    plain.close()


def test_rgb_array_rendering_headless() -> None:
    env = gym.make("QuadGait-Speed-v0", render_mode="rgb_array", width=96, height=64)
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (64, 96, 3) and frame.dtype == np.uint8
    assert frame.std() > 5.0
    env.close()


def test_subproc_vec_env_with_two_workers() -> None:
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import SubprocVecEnv

    # "module:id" makes each worker import the package, which registers the ids there too.
    vec = make_vec_env(
        "quadgait_env:QuadGait-Track-v0", n_envs=2, seed=0, vec_env_cls=SubprocVecEnv
    )
    obs = vec.reset()
    assert obs.shape == (2, vec.observation_space.shape[0])
    for _ in range(20):
        obs, rewards, _, infos = vec.step(np.array([vec.action_space.sample() for _ in range(2)]))
        assert np.isfinite(obs).all() and rewards.shape == (2,)
        assert all("reward_track_lin" in info for info in infos)
    vec.close()


def _make_speed() -> gym.Env:
    return gym.make("QuadGait-Speed-v0")


def test_subproc_vec_env_from_gym_make_factories() -> None:
    from stable_baselines3.common.vec_env import SubprocVecEnv

    vec = SubprocVecEnv([_make_speed, _make_speed])
    vec.seed(0)
    vec.reset()
    for _ in range(10):
        obs, rewards, _, _ = vec.step(np.zeros((2, 6), dtype=np.float32))
    assert np.isfinite(obs).all() and rewards.shape == (2,)
    vec.close()


@pytest.mark.parametrize("order", ["quadgait_env, gymnasium", "gymnasium, quadgait_env"])
def test_import_registers_the_ids_in_either_order(order: str) -> None:
    ids = "sorted(k for k in gymnasium.registry if 'QuadGait' in k)"
    code = f"import {order}; import gymnasium; print({ids})"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == str(sorted(quadgait_env.ENV_IDS))


def test_direct_construction_matches_make() -> None:
    env = QuadGaitEnv("track", action_mode="command")
    assert env.action_space.shape == (3,)
    assert (
        gym.make("QuadGait-Track-v0", action_mode="command").observation_space
        == env.observation_space
    )


def test_motion_request_channel_routes_kicks_and_reports_the_state() -> None:
    env = gym.make("QuadGait-Speed-v0", action_mode="command", motion_requests=True)
    assert env.action_space.shape == (4,)
    assert len(env.unwrapped.observation_structure["motion_state"]) == 14
    env.reset(seed=0)
    walk = np.zeros(4, np.float32)  # 0 is the walk bin
    for _ in range(40):
        _, _, terminated, _, info = env.step(walk)
    assert info["motion_state"] == "walk" and not terminated
    kick = np.array([0, 0, 0, -1.0], np.float32)  # -1: head kick left
    seen = []
    for _ in range(250):
        _, _, terminated, _, info = env.step(kick)
        seen.append(info["motion_state"])
        assert not terminated
    assert "stand" in seen and "head_kick_left" in seen
    assert seen.index("stand") < seen.index("head_kick_left")  # routed through stand
    assert info["kicks"] >= 1 and info["falls"] == 0


@pytest.mark.parametrize("seed", [5, 7])
def test_head_kicks_in_a_row_are_not_read_as_falls(seed: int) -> None:
    """The head kick's own lean is within what the detector allows it: kicks requested again
    and again from a walk end standing, none detected as a fall (with the former 60° one of
    these seeds' three kicks was)."""
    env = gym.make("QuadGait-Speed-v0", action_mode="command", motion_requests=True)
    env.reset(seed=seed)
    for _ in range(40):
        env.step(np.zeros(4, np.float32))
    kick = np.array([0, 0, 0, -1.0], np.float32)  # head kick left
    for _ in range(200):
        _, _, terminated, _, info = env.step(kick)
        assert not terminated
    assert info["kicks"] >= 3 and info["falls"] == 0


def test_recover_keeps_the_episode_running_through_a_fall() -> None:
    env = gym.make("QuadGait-Speed-v0", recover=True, max_episode_steps=400)
    env.reset(seed=0)
    u = env.unwrapped
    torso = u.sim.model.body("torso").id
    falls_charged, terminated, truncated, info = 0, False, False, {}
    for k in range(400):
        u.sim.data.xfrc_applied[torso, :3] = (0.0, 40.0, 0.0) if 20 <= k < 23 else 0.0
        _, _, terminated, truncated, info = env.step(np.zeros(env.action_space.shape))
        falls_charged += int(info["fell"])
        assert not terminated
        if truncated:
            break
    assert truncated and info["falls"] == 1 and info["recoveries"] >= 1
    assert falls_charged == 1  # the fall term is charged once
    assert info["motion_state"] == "walk" and u.sim.torso_upright() > 0.9


def test_kick_task_scores_a_dive_kick_requested_through_the_channel() -> None:
    env = gym.make("QuadGait-Kick-v0")
    obs, info = env.reset(seed=3)
    u = env.unwrapped
    task = u.task
    # The ball at the dive kick's spot, the goal straight ahead.
    yaw = u.sim.torso_yaw()
    heading = np.array([np.cos(yaw), np.sin(yaw)])
    ball = u.sim.torso_position()[:2] + 0.22 * heading
    u.sim.place_ball(ball)
    task.ball0, task.goal = ball.copy(), heading
    action = np.zeros(4, np.float32)
    action[3] = -0.2  # the dive kick's bin
    kicked = False
    for _ in range(150):
        obs, _, terminated, _, info = env.step(action)
        kicked |= info["motion_state"] == "dive_kick"
        if terminated:
            break
    assert kicked and terminated and info["reward_goal"] > 0
    assert info["ball_moved_m"] >= 0.3 and info["ball_angle_deg"] <= 30.0
    ball_b = obs[u.observation_structure["ball_b"]]
    assert np.hypot(*ball_b) > 0.3


def test_motion_keywords_are_validated() -> None:
    with pytest.raises(ConfigError, match="motion state machine"):
        gym.make("QuadGait-Speed-v0", action_mode="joints", recover=True)
    with pytest.raises(ConfigError, match="recover must be True or False"):
        gym.make("QuadGait-Speed-v0", recover="yes")


@pytest.mark.parametrize(("preset", "fraction"), [("crawl", 1.0), ("trot", 0.5)])
def test_a_cycle_decision_lasts_one_gait_cycle(preset: str, fraction: float) -> None:
    env = gym.make("QuadGait-Speed-v0", decision="cycle", preset=preset, max_episode_steps=20)
    u = env.unwrapped
    env.reset(seed=0)
    cycle = u.walker.cycle_time_now()
    t0 = u.sim.time
    _, reward, terminated, _, info = env.step(np.zeros(6, dtype=np.float32))
    # One cycle of the gait in force (half for the trot, whose legs move in pairs), in ticks.
    expected = round(fraction * cycle / 0.008) * 0.008
    assert not terminated
    assert u.sim.time - t0 == pytest.approx(expected, abs=1e-9)
    assert info["t"] == pytest.approx(expected, abs=1e-9)
    assert sum(v for k, v in info.items() if k.startswith("reward_")) == pytest.approx(reward)


def test_a_cycle_decision_sums_the_rewards_of_its_sub_steps() -> None:
    # The trot's half cycle (0.2 s) is five sub-steps of five ticks: the same physics, the same
    # requests and the same rewards as five fixed steps of five ticks.
    kwargs = {"preset": "trot", "agent_step_ticks": 5}
    cycle = gym.make("QuadGait-Track-v0", decision="cycle", **kwargs)
    fixed = gym.make("QuadGait-Track-v0", **kwargs)
    cycle.reset(seed=3)
    fixed.reset(seed=3)
    action = np.zeros(6, dtype=np.float32)  # the preset's gait: its cycle stays 0.4 s
    for _ in range(3):
        _, reward, *_, info = cycle.step(action)
        total = sum(float(fixed.step(action)[1]) for _ in range(5))
        assert reward == pytest.approx(total, rel=1e-9, abs=1e-12)
    assert info["t"] == pytest.approx(0.6)
    np.testing.assert_allclose(cycle.unwrapped.sim.data.qpos, fixed.unwrapped.sim.data.qpos)


def test_check_env_passes_for_cycle_decisions() -> None:
    from gymnasium.utils.env_checker import check_env as gym_check
    from stable_baselines3.common.env_checker import check_env as sb3_check

    env = gym.make("QuadGait-Track-v0", decision="cycle", max_episode_steps=5)
    gym_check(env.unwrapped, skip_render_check=True)
    sb3_check(gym.make("QuadGait-Track-v0", decision="cycle", max_episode_steps=5))
    with pytest.raises(ConfigError, match="decision"):
        gym.make("QuadGait-Speed-v0", decision="sometimes")


#: Values of the wrong kind or out of every range, for any setting.
_WRONG = ("x", float("nan"), -1.5, 1e9, [], [1, 2, 3, 4, 5], {"a": 1}, None, True, (0.5, 0.1))


def test_any_wrong_setting_is_a_config_error_or_accepted_never_a_crash() -> None:
    """Every `EnvConfig` field, walker setting and command range given each of `_WRONG`: the
    config is built or a `QuadGaitError` names what was wrong; nothing fails deeper inside."""
    import dataclasses

    from quadgait_env.envs.commands import CommandRanges
    from quadgait_env.envs.config import EnvConfig
    from quadgait_env.gait.walker_types import WalkerConfig

    makers = [
        *(
            (f"EnvConfig.{f.name}", lambda v, n=f.name: EnvConfig(**{n: v}))
            for f in dataclasses.fields(EnvConfig)
        ),
        *(
            (f"walker {f.name}", lambda v, n=f.name: WalkerConfig().updated({n: v}))
            for f in dataclasses.fields(WalkerConfig)
        ),
        *(
            (f"command_ranges.{f.name}", lambda v, n=f.name: CommandRanges.from_value({n: v}))
            for f in dataclasses.fields(CommandRanges)
        ),
    ]
    crashed = []
    for name, make in makers:
        for value in _WRONG:
            try:
                make(value)
            except QuadGaitError:
                pass
            except Exception as exc:
                crashed.append(f"{name}={value!r}: {type(exc).__name__}: {exc}")
    assert not crashed, "\n".join(crashed)

"""What makes the best gait depend on the situation: Track's windowed tracking and energy,
its fast commands, and the gait pattern as an action."""

from __future__ import annotations

import math
import pickle

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.envs.registration import EnvSpec
from gymnasium.utils.env_checker import check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import quadgait_env  # noqa: F401  (registers the ids)
from quadgait_env.envs.actions import blend_pattern, pattern_position
from quadgait_env.envs.config import TRACK_COMMAND_KINDS
from quadgait_env.envs.tasks.track import Command
from quadgait_env.errors import ConfigError, QuadGaitError
from quadgait_env.gait.params import GAIT_PATTERNS, GaitParams, param_bounds, to_normalized
from quadgait_env.gait.walker import Walker
from quadgait_env.presets import load_gait_presets


def _held(env: gym.Env, twist: tuple[float, float, float]) -> None:
    env.unwrapped.task.program = [Command(0.0, twist, "held")]
    env.unwrapped.task._starts = [0.0]


def test_the_window_error_is_the_mean_twist_error_over_the_window() -> None:
    env = gym.make("QuadGait-Track-v0")
    env.reset(seed=0)
    _held(env, (0.03, 0.0, 0.1))
    task = env.unwrapped.task
    steps, errors = [], []
    action = np.zeros(env.action_space.shape)
    for _ in range(120):
        _, _, _, _, info = env.step(action)
        steps.append(info["trunk_velocity"] - np.array([0.03, 0.0, 0.1]))
        errors.append(info["window_error"])
    n = round(env.unwrapped.walker.cycle_time_now() / env.unwrapped.config.agent_dt_s)
    np.testing.assert_allclose(errors[-1], np.mean(steps[-n:], axis=0), atol=1e-12)
    expected = math.exp(-((math.hypot(*errors[-1][:2]) / task.sigma_lin) ** 2))
    assert info["reward_track_lin_window"] == pytest.approx(expected)
    # The crawl's sway is in each step's velocity but averages out over the window.
    assert np.std(np.array(steps)[-n:, 1]) > 3.0 * abs(errors[-1][1])
    # A reset empties the window.
    env.reset(seed=1)
    assert env.unwrapped.task.window_error() == (0.0, 0.0, 0.0)


def test_track_draws_fast_commands_that_only_the_trot_walks() -> None:
    env = gym.make("QuadGait-Track-v0")
    env.reset(seed=0)
    ranges = env.unwrapped.config.command_ranges
    fast = [c for c in env.unwrapped.task.program if c.kind == "fast"]
    assert len(fast) > 20
    speeds = np.array([c.twist[0] for c in fast])
    assert np.all(speeds >= 0.6 * ranges.fast_mps - 1e-12) and np.all(speeds <= ranges.fast_mps)
    assert speeds.max() > 1.5 * ranges.vx_mps  # beyond the straight commands, to the trot's limit


def test_command_kinds_restrict_a_program_to_one_band() -> None:
    env = gym.make("QuadGait-Track-v0")
    env.reset(seed=3)
    default = env.unwrapped.task.program
    assert {c.kind for c in default[:7]} == set(TRACK_COMMAND_KINDS)  # every kind in a block
    only = gym.make("QuadGait-Track-v0", command_ranges={"kinds": ["slow", "zero"]})
    only.reset(seed=3)
    program = only.unwrapped.task.program
    assert {c.kind for c in program} == {"slow", "zero"} and len(program) > 100
    ranges = only.unwrapped.config.command_ranges
    assert ranges.kinds == ("slow", "zero")
    for c in program:
        assert c.twist[2] == 0.0 and math.hypot(*c.twist[:2]) <= ranges.slow_mps + 1e-12
    # The order given does not matter, and the setting survives the spec's JSON round trip.
    swapped = gym.make("QuadGait-Track-v0", command_ranges={"kinds": ["zero", "slow"]})
    swapped.reset(seed=3)
    assert swapped.unwrapped.task.program == program
    again = gym.make(EnvSpec.from_json(only.spec.to_json()))
    again.reset(seed=3)
    assert again.unwrapped.task.program == program


def test_a_held_twist_makes_a_program_of_one_command() -> None:
    env = gym.make("QuadGait-Track-v0", command_ranges={"held_twist": [0.03, 0.0, 0.2]})
    _, info = env.reset(seed=0)
    assert env.unwrapped.task.program == [Command(0.0, (0.03, 0.0, 0.2), "held")]
    for _ in range(5):
        _, _, _, _, info = env.step(np.zeros(env.action_space.shape, dtype=np.float32))
    np.testing.assert_array_equal(info["command"], [0.03, 0.0, 0.2])
    assert info["command_kind"] == "held"
    for bad, message in (
        ([0.03, 0.0], "held_twist must be .vx, vy, omega. or None"),
        ([0.03, 0.0, float("nan")], "held_twist omega"),
        ("fast", "held_twist must be"),
    ):
        with pytest.raises(QuadGaitError, match=message):
            gym.make("QuadGait-Track-v0", command_ranges={"held_twist": bad})


@pytest.mark.parametrize(
    ("kinds", "message"),
    [
        (["walk"], "unknown command_ranges.kinds entry 'walk'; allowed: 'straight'"),
        ([], "must be a non-empty list of command kinds"),
        ("fast", "must be a non-empty list of command kinds"),
        (["fast", "fast"], "lists a kind twice"),
    ],
)
def test_bad_command_kinds_are_refused(kinds: object, message: str) -> None:
    with pytest.raises(ConfigError, match=message.replace("(", r"\(")):
        gym.make("QuadGait-Track-v0", command_ranges={"kinds": kinds})


def test_energy_now_weighs_against_tracking() -> None:
    env = gym.make("QuadGait-Track-v0")
    weights = env.unwrapped.task.weights
    assert weights["energy"] == 0.1 and weights["track_lin"] == 0.0
    # Overrides still reach every term, the per-step ones included.
    env = gym.make("QuadGait-Track-v0", reward_weights={"track_lin": 1.0, "energy": 0.0})
    assert env.unwrapped.task.weights["track_lin"] == 1.0


def test_blend_pattern_spans_crawl_to_trot_and_inverts() -> None:
    assert blend_pattern(-1.0) == GAIT_PATTERNS["crawl"]
    np.testing.assert_allclose(blend_pattern(1.0), GAIT_PATTERNS["trot"], atol=1e-15)
    middle = blend_pattern(0.0)
    np.testing.assert_allclose(middle, (0.0, 0.5, 0.625, 0.125))
    for y in np.linspace(-1.0, 1.0, 9):
        assert pattern_position(blend_pattern(float(y))) == pytest.approx(y, abs=1e-12)
    assert pattern_position(GAIT_PATTERNS["pace"]) is None


def test_the_pattern_action_moves_the_walker_between_crawl_and_trot() -> None:
    env = gym.make("QuadGait-Track-v0", preset="crawl", pattern_action=True)
    k = len(env.unwrapped.config.gait_fields)
    assert env.action_space.shape == (k + 1,)
    obs, _ = env.reset(seed=0)
    layout = env.unwrapped.observation_structure
    assert len(layout["gait_params"]) == k + 1
    assert obs[layout["gait_params"][-1]] == pytest.approx(-1.0)  # the crawl preset
    action = np.zeros(k + 1)
    action[k] = 1.0  # a residual of +1 spans the line: from the crawl (-1) to the trot (+1)
    for _ in range(80):
        obs, _, terminated, _, info = env.step(action)
        assert not terminated
    walker = env.unwrapped.walker
    np.testing.assert_allclose(walker.params.phase_offsets, GAIT_PATTERNS["trot"], atol=1e-12)
    assert info["gait_params"][-1] == pytest.approx(1.0)
    # The legs now move in diagonal pairs: LF with RH, RF with LH.
    phase = walker.last.leg_phase
    assert abs(phase[0] - phase[3]) < 1e-9 and abs(phase[1] - phase[2]) < 1e-9


def test_the_pattern_action_passes_the_checkers() -> None:
    env = gym.make("QuadGait-Rough-v0", preset="trot", pattern_action=True)
    check_env(env.unwrapped, skip_render_check=True)
    sb3_check_env(gym.make("QuadGait-Track-v0", pattern_action=True, action_mode="full"))


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"pattern_action": "yes"}, "pattern_action must be True or False"),
        ({"pattern_action": True, "action_mode": "command"}, "needs a gait action"),
        ({"pattern_action": True, "action_mode": "joints"}, "needs a gait action"),
    ],
)
def test_bad_pattern_settings_name_the_field(kwargs: dict, message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        gym.make("QuadGait-Track-v0", **kwargs)


def test_a_preset_off_the_crawl_trot_line_is_refused_for_the_pattern_action() -> None:
    from quadgait_env.envs.actions import ActionLayout
    from quadgait_env.envs.config import EnvConfig
    from quadgait_env.gait.params import GaitParams

    config = EnvConfig(task="track", pattern_action=True)
    with pytest.raises(ConfigError, match="blends the crawl and the trot"):
        ActionLayout(config, GaitParams.for_pattern("pace"), np.ones(3))


def test_a_gait_library_action_chooses_whole_gaits_by_bin() -> None:
    slow = {"pattern": "crawl", "beta": 0.8, "cycle_time_s": 1.4}
    env = gym.make("QuadGait-Track-v0", preset="crawl", gait_library=[slow, "trot", "crawl_fast"])
    assert env.action_space.shape == (1,)
    env.reset(seed=0)
    u = env.unwrapped
    presets = load_gait_presets("ers210")
    # The middle bin holds 0: a fresh policy acting 0 walks the library's middle gait.
    for action, gait in (
        (-0.9, u.base_params.replace(beta=0.8, cycle_time_s=1.4)),
        (0.0, presets["trot"].params),
        (0.34, presets["crawl_fast"].params),
    ):
        _, _, terminated, _, info = env.step(np.array([action]))
        assert not terminated and u.walker.params == gait
        np.testing.assert_allclose(
            info["gait_params"],
            to_normalized(gait, u.config.gait_fields, param_bounds("ers210")),
        )
    # Within a bin the walker keeps its gait: no change is re-requested.
    changes: list[GaitParams] = []
    set_params = u.walker.set_params
    u.walker.set_params = lambda params, *a, **kw: (
        changes.append(params),
        set_params(params, *a, **kw),
    )
    for action in (0.9, 0.5, 1.0, -0.2):
        env.step(np.array([action]))
    assert changes == [presets["trot"].params]
    check_env(
        gym.make("QuadGait-Rough-v0", gait_library=["crawl", "trot"]).unwrapped,
        skip_render_check=True,
    )
    # The spec round-trips through JSON with its library.
    again = gym.make(EnvSpec.from_json(env.spec.to_json()))
    assert again.unwrapped.actions.library == u.actions.library


def test_a_library_gait_brings_its_walker_settings_and_a_reset_restores_the_env_s() -> None:
    record = load_gait_presets("ers210")["record_trot"]
    settings = {"air_path": "held", "swing_speed_margin": 1.185}
    fast = {**record.params.to_dict(), "walker": settings}
    env = gym.make("QuadGait-Track-v0", preset="trot", gait_library=["trot", fast])
    u = env.unwrapped
    own = u.walker.config
    assert own.air_path == "seed" and own.swing_speed_margin == 1.0
    env.reset(seed=0)
    for action, config in ((0.5, own.updated(settings)), (-0.5, own), (0.9, own.updated(settings))):
        for _ in range(5):
            _, _, terminated, _, _ = env.step(np.array([action]))
            assert not terminated
        assert u.walker.config == config
        assert u.walker.params == (
            record.params if action > 0 else load_gait_presets()["trot"].params
        )
    env.reset(seed=1)
    assert u.walker.config == own
    # The library's settings survive the spec's JSON and a pickle.
    again = gym.make(EnvSpec.from_json(env.spec.to_json())).unwrapped
    assert again.actions.library_settings == u.actions.library_settings
    assert pickle.loads(pickle.dumps(u)).actions.library_settings == u.actions.library_settings
    # Without a walker entry the walker keeps the env's settings whichever gait is chosen.
    plain = gym.make("QuadGait-Track-v0", preset="trot", gait_library=["trot", "record_trot"])
    assert plain.unwrapped.actions.library_settings == ()


@pytest.mark.parametrize("decision", ["fixed", "cycle"])
def test_a_library_switch_to_a_slower_gait_waits_for_the_trunk_with_slow_down_before_change(
    decision: str,
) -> None:
    """The widened Track's command switch (`benchmarks/track_library.py`: the record on its own
    walker for fast commands, the trot otherwise) chooses the trot while the trunk still walks
    a fast command; with `slow_down_before_change` the record walks the trunk down to the trot's
    speed first, and the trot takes over, with the env's walker settings, once it walks it
    (with ``decision="cycle"`` too: a cycle's later sub-steps do not bring the settings
    early)."""
    record = load_gait_presets("ers210")["record_trot"]
    fast = {**record.params.to_dict(), "walker": {"air_path": "held", "swing_speed_margin": 1.185}}
    env = gym.make(
        "QuadGait-Track-v0",
        preset="trot",
        gait_library=[fast, "trot"],
        command_ranges={"fast_mps": 0.25},
        observation_entries=["command"],
        walker_overrides={"slow_down_before_change": True},
        decision=decision,
    )
    u = env.unwrapped
    own, trot = u.walker.config, load_gait_presets()["trot"].params
    fast_settings = own.updated(fast["walker"])
    trot_max = float(Walker(params=trot, config=own).max_velocity()[0])
    vx = u.observation_structure["command"][0]
    obs, _ = env.reset(seed=100)
    held, done = 0, False
    while not done:
        action = np.array([-0.5 if obs[vx] > 0.15 else 0.5], np.float32)
        obs, _, terminated, truncated, info = env.step(action)
        assert not info["fell"], f"fell at {info['t']:.2f} s"
        if u.walker.pending_params is not None:  # the trot asked for, the record in force
            held += 1
            assert u.walker.pending_params == trot and u.walker.params == record.params
            assert u.walker.config == fast_settings
            assert float(u.walker.planned_velocity()[0]) > trot_max
        elif u.walker.params == trot:
            assert u.walker.config == own
            assert float(u.walker.planned_velocity()[0]) <= trot_max * (1.0 + 1e-9)
        done = terminated or truncated
    assert held >= 2, "no switch was held back"


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"gait_library": "trot"}, "gait_library must be a list of gaits"),
        ({"gait_library": ["trot"]}, "at least two gaits"),
        ({"gait_library": ["trot", "gallop"]}, "gait_library\\[1\\]: no preset 'gallop'"),
        ({"gait_library": ["trot", {"beta": 0.2}]}, "gait_library\\[1\\]: beta must be in"),
        ({"gait_library": ["trot", {"stride": 1}]}, "gait_library\\[1\\]: unknown gait"),
        ({"gait_library": ["trot", 3]}, "gait_library\\[1\\] must be a preset name"),
        ({"gait_library": ["trot", "crawl"], "pattern_action": True}, "exclude each other"),
        ({"gait_library": ["trot", "crawl"], "action_mode": "command"}, "needs a gait action"),
        (
            {"gait_library": ["trot", {"walker": {"max_reach_m": 0.05}}]},
            r"gait_library\[1\]: walker settings \['max_reach_m'\] cannot change with the gait; "
            r"allowed: \['swing_speed_margin', 'air_path', 'retarget_swing', 'retarget_until'\]",
        ),
        (
            {"gait_library": ["trot", {"walker": {"air_path": "spline"}}]},
            r"gait_library\[1\]: unknown air path 'spline'",
        ),
        ({"gait_library": ["trot", {"walker": "held"}]}, "walker must be a mapping"),
        (
            {"gait_library": ["trot", {"walker": {"air_path": "held"}}], "recover": True},
            "walker settings need the walker controller",
        ),
    ],
)
def test_bad_gait_libraries_name_what_is_wrong(kwargs: dict, message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        gym.make("QuadGait-Track-v0", **kwargs)


def test_gait_overrides_set_the_origin_of_residual_gait_actions() -> None:
    overrides = {"beta": 0.65, "cycle_time_s": 0.8, "step_height_m": 0.004}
    env = gym.make("QuadGait-Rough-v0", preset="crawl", gait_overrides=overrides)
    env.reset(seed=0)
    u = env.unwrapped
    assert (u.base_params.beta, u.base_params.cycle_time_s) == (0.65, 0.8)
    env.step(np.zeros(env.action_space.shape))
    assert u.walker.params == u.base_params
    # The ground stays the preset's: a third of the crawl's step height, not of the override.
    assert u.ground.height_m == pytest.approx(GaitParams().step_height_m / 3.0)
    # The spec round-trips through JSON with them.
    again = gym.make(env.spec)
    assert again.unwrapped.base_params == u.base_params


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        ({"gait": 1.0}, "unknown gait_overrides field 'gait'"),
        ({"beta": math.nan}, "gait_overrides\\['beta'\\]"),
        ({"beta": 0.2}, "beta must be in \\[0.5, 1.0\\]"),
    ],
)
def test_bad_gait_overrides_name_the_field(overrides: dict, message: str) -> None:
    with pytest.raises(QuadGaitError, match=message):
        gym.make("QuadGait-Track-v0", gait_overrides=overrides)


def test_walker_overrides_change_the_preset_s_walker_settings() -> None:
    overrides = {
        "air_path": "held",
        "swing_speed_margin": 0.9,
        "path": {"max_velocity": [0.2, 0.1, 1.0]},
    }
    env = gym.make("QuadGait-Speed-v0", preset="trot", walker_overrides=overrides)
    env.reset(seed=0)
    config = env.unwrapped.walker.config
    assert (config.air_path, config.swing_speed_margin) == ("held", 0.9)
    assert config.path.max_velocity == (0.2, 0.1, 1.0)
    # The rest of the path limits stay the preset's.
    preset = load_gait_presets("ers210")["trot"].walker
    assert config.path.max_acceleration == preset.path.max_acceleration
    env.step(np.zeros(env.action_space.shape))


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        ({"airpath": "held"}, "unknown walker_overrides field\\(s\\) \\['airpath'\\]"),
        ({"air_path": "fast"}, "air path"),
        ({"swing_speed_margin": -1.0}, "swing_speed_margin"),
    ],
)
def test_bad_walker_overrides_name_the_field(overrides: dict, message: str) -> None:
    with pytest.raises(QuadGaitError, match=message):
        gym.make("QuadGait-Speed-v0", walker_overrides=overrides)

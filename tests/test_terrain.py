"""Terrain and domain randomisation: drawn from the episode seed, reproducible, in range."""

from __future__ import annotations

import gymnasium as gym
import mujoco
import numpy as np
import pytest

from quadgait_env.envs.terrain import FLAT_RADIUS_M, SCAN_POINTS, ground_height, height_map
from quadgait_env.errors import ConfigError


def _heights(env: gym.Env) -> np.ndarray:
    return np.array(env.unwrapped.model.hfield_data, copy=True)


@pytest.mark.parametrize("kind", ["rough", "slope", "steps"])
def test_the_ground_is_drawn_from_the_seed_and_flat_at_the_start(kind: str) -> None:
    env = gym.make("QuadGait-Track-v0", terrain=kind, terrain_height_m=0.01)
    env.reset(seed=1)
    first = _heights(env)
    env.reset(seed=2)
    second = _heights(env)
    env.reset(seed=1)
    np.testing.assert_array_equal(_heights(env), first)  # the same seed, the same ground
    if kind == "rough":
        assert not np.array_equal(first, second)
    u = env.unwrapped
    size = float(u.model.hfield_size[0][0])
    heights = height_map(kind, np.random.default_rng(0), 240, size, 0.01)
    axis = np.linspace(-size, size, 241)
    x, y = np.meshgrid(axis, axis)
    assert np.all(heights[np.hypot(x, y) < FLAT_RADIUS_M] == 0.0)
    assert 0.009 < heights.max() <= (0.05 + 1e-12 if kind == "steps" else 0.01 + 1e-12)
    # The robot walks on it: its paws touch above the plane once it leaves the start.
    rng = np.random.default_rng(0)
    for _ in range(400):
        env.step(rng.uniform(-0.2, 0.2, env.action_space.shape).astype(np.float32))
    assert np.isfinite(u.sim.torso_position()).all()


def test_randomised_properties_lie_in_their_ranges_and_differ_between_seeds() -> None:
    env = gym.make("QuadGait-Rough-v0")
    u = env.unwrapped
    torso = u.model.body("torso").id
    nominal_mass = float(u.model.body_mass[torso])
    nominal_range = u.model.actuator_ctrlrange.copy()
    draws = []
    for seed in range(6):
        env.reset(seed=seed)
        r = u.randomization
        assert 0.6 <= r.friction <= 1.2 and 0.0 <= r.payload_kg <= 0.16
        assert 0.9 <= r.servo_speed_scale <= 1.1
        assert u.model.geom_friction[u.model.geom("LF_paw").id, 0] == r.friction
        assert u.model.body_mass[torso] == pytest.approx(nominal_mass + r.payload_kg)
        np.testing.assert_allclose(u.model.actuator_ctrlrange, nominal_range * r.servo_speed_scale)
        draws.append(r)
    assert len({d.friction for d in draws}) == 6 and len({d.payload_kg for d in draws}) == 6
    env.reset(seed=3)
    assert u.randomization == draws[3]
    # Off by default: the model keeps its own values.
    plain = gym.make("QuadGait-Track-v0")
    plain.reset(seed=0)
    assert plain.unwrapped.randomization.friction is None


def test_the_trunk_mass_scale_scales_the_trunk_s_mass_and_inertia_under_the_payload() -> None:
    env = gym.make(
        "QuadGait-Speed-v0", trunk_mass_scale_range=(0.9, 1.1), payload_kg_range=(0.05, 0.05)
    )
    u = env.unwrapped
    torso = u.model.body("torso").id
    mass, inertia = float(u.model.body_mass[torso]), u.model.body_inertia[torso].copy()
    scales = []
    for seed in range(5):
        env.reset(seed=seed)
        k = u.randomization.trunk_mass_scale
        assert 0.9 <= k <= 1.1
        assert u.model.body_mass[torso] == pytest.approx(mass * k + 0.05)
        np.testing.assert_allclose(u.model.body_inertia[torso], inertia * k)
        scales.append(k)
    assert len(set(scales)) == 5
    # A range added after the others leaves their draws as they were.
    before = gym.make("QuadGait-Speed-v0", payload_kg_range=(0.0, 0.2))
    after = gym.make(
        "QuadGait-Speed-v0", payload_kg_range=(0.0, 0.2), trunk_mass_scale_range=(0.9, 1.1)
    )
    before.reset(seed=4)
    after.reset(seed=4)
    assert before.unwrapped.randomization.payload_kg == after.unwrapped.randomization.payload_kg


def test_pushes_move_the_trunk_and_are_reproducible() -> None:
    def run(**kwargs: float) -> np.ndarray:
        env = gym.make("QuadGait-Speed-v0", **kwargs)
        env.reset(seed=0)
        for _ in range(40):
            env.step(np.zeros(6, dtype=np.float32))
        return env.unwrapped.sim.torso_position()

    pushed = run(push_interval_s=0.2, push_force_n=15.0)
    np.testing.assert_array_equal(run(push_interval_s=0.2, push_force_n=15.0), pushed)
    assert np.linalg.norm(pushed[:2] - run()[:2]) > 0.005


@pytest.mark.parametrize("robot", ["ers210", "go1"])
def test_the_rough_id_loads_and_pushes_each_robot_in_its_own_scale(robot: str) -> None:
    from quadgait_env.robots import get_robot

    mass = get_robot(robot).total_mass
    env = gym.make("QuadGait-Rough-v0", robot=robot)
    config = env.unwrapped.config
    assert config.payload_range_kg == pytest.approx((0.0, 0.1 * mass))
    assert config.push_newtons == pytest.approx(0.5 * mass * 9.81)
    payloads = []
    for seed in range(4):
        env.reset(seed=seed)
        payloads.append(env.unwrapped.randomization.payload_kg)
    assert all(0.0 <= p <= 0.1 * mass for p in payloads) and max(payloads) > 0.02 * mass
    # The absolute forms still work and win where the relative ones are not given.
    plain = gym.make("QuadGait-Track-v0", robot=robot, payload_kg_range=(0.1, 0.2))
    assert plain.unwrapped.config.payload_range_kg == (0.1, 0.2)


def test_check_env_passes_for_the_rough_task() -> None:
    from gymnasium.utils.env_checker import check_env as gym_check
    from stable_baselines3.common.env_checker import check_env as sb3_check

    gym_check(gym.make("QuadGait-Rough-v0").unwrapped, skip_render_check=True)
    sb3_check(gym.make("QuadGait-Rough-v0"))


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"friction_range": (1.2, 0.6)}, "friction_range must have low <= high"),
        ({"friction_range": (-0.1, 0.6)}, "friction_range low"),
        ({"payload_kg_range": (0.0, 0.1, 0.2)}, "payload_kg_range must be"),
        ({"servo_speed_scale_range": (0.0, 1.0)}, "servo_speed_scale_range low"),
        ({"terrain": "lava"}, "unknown terrain 'lava'"),
        ({"terrain_height_m": 0.2}, "terrain_height_m"),
        ({"push_force_n": -1.0}, "push_force_n"),
        ({"payload_mass_fraction_range": (0.0, 1.5)}, "payload_mass_fraction_range high"),
        (
            {"payload_kg_range": (0.0, 0.1), "payload_mass_fraction_range": (0.0, 0.1)},
            "payload_kg_range .absolute. or payload_mass_fraction_range .relative",
        ),
        ({"push_force_n": 5.0, "push_force_body_weights": 0.5}, "not both"),
        ({"trunk_mass_scale_range": (0.2, 1.0)}, "trunk_mass_scale_range low"),
        ({"trunk_mass_scale_range": (1.1, 0.9)}, "trunk_mass_scale_range must have low <= high"),
        ({"terrain_height_range": (0.0, 0.01)}, "terrain_height_range needs a terrain other"),
        (
            {"terrain": "rough", "terrain_height_m": 0.01, "terrain_height_range": (0.0, 0.01)},
            "and no terrain_height_m",
        ),
        ({"terrain": "rough", "terrain_height_range": (0.02, 0.01)}, "low <= high"),
        ({"terrain": "rough", "terrain_height_range": (0.0, 0.5)}, "terrain_height_range high"),
        ({"terrain_obs": "yes"}, "terrain_obs must be True or False"),
    ],
)
def test_bad_ranges_name_the_field(kwargs: dict, message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        gym.make("QuadGait-Track-v0", **kwargs)


def test_a_zero_terrain_height_is_flat_ground() -> None:
    env = gym.make("QuadGait-Track-v0", terrain="rough", terrain_height_m=0.0)
    env.reset(seed=0)
    assert env.unwrapped.ground.height_m == 0.0 and np.all(_heights(env) == 0.0)


def test_a_drawn_terrain_height_is_a_context_of_the_episode() -> None:
    env = gym.make("QuadGait-Track-v0", terrain="rough", terrain_height_range=(0.0, 0.012))
    u = env.unwrapped
    assert float(u.model.hfield_size[0][2]) == pytest.approx(0.012)  # compiled for the top
    tops = []
    for seed in range(8):
        env.reset(seed=seed)
        tops.append(u.ground.height_m)
        drawn = float(u.model.hfield_data.max()) * 0.012
        assert 0.0 <= u.ground.height_m <= 0.012 and drawn == pytest.approx(u.ground.height_m)
    assert len(set(tops)) == 8 and min(tops) < 0.004 and max(tops) > 0.008
    env.reset(seed=5)
    assert u.ground.height_m == tops[5]


def test_terrain_heights_read_the_ground_under_and_ahead_of_the_paws() -> None:
    flat = gym.make("QuadGait-Track-v0", terrain_obs=True)
    obs, _ = flat.reset(seed=0)
    index = flat.unwrapped.observation_structure["terrain_heights"]
    scan_index = flat.unwrapped.observation_structure["terrain_scan"]
    assert len(index) == 8 and np.all(obs[index] == 0.0) and np.all(obs[scan_index] == 0.0)
    assert "terrain_heights" not in gym.make("QuadGait-Track-v0").unwrapped.observation_structure
    env = gym.make("QuadGait-Rough-v0", terrain_obs=True, terrain_height_m=0.012)
    u = env.unwrapped
    obs, _ = env.reset(seed=4)
    rng = np.random.default_rng(0)
    seen, memory = [], []
    memory_index = u.observation_structure["terrain_seen"]
    assert obs[memory_index] == pytest.approx(np.max(np.abs(obs[index])), abs=1e-7)
    for _ in range(300):  # off the flat start, onto the bumps
        obs, *_ = env.step(rng.uniform(-0.1, 0.1, env.action_space.shape).astype(np.float32))
        seen.append(obs[index])
        memory.append(obs[memory_index][0])
    # terrain_seen: the largest |sample| so far, so it never falls and ends at the largest one.
    assert np.all(np.diff(memory) >= 0.0) and memory[-1] > 0.003
    assert memory[-1] == pytest.approx(np.max(np.abs(seen)), abs=1e-7)
    sim = u.sim
    paws, trunk = sim.paw_positions()[:, :2], sim.torso_position()[:2]
    size = u.ground.size_m
    expected = ground_height(u.ground.heights, size, paws) - ground_height(
        u.ground.heights, size, trunk[None, :]
    )
    np.testing.assert_allclose(obs[index][:4], expected, atol=1e-6)  # float32
    # The scan: half a body length around the trunk in its heading frame (forward, left).
    scan = u.observation_structure["terrain_scan"]
    yaw, half = sim.torso_yaw(), 0.5 * sim.robot.body_length_m
    ahead = trunk + half * np.array([np.cos(yaw), np.sin(yaw)])
    left = trunk + half * np.array([-np.sin(yaw), np.cos(yaw)])
    z0 = ground_height(u.ground.heights, size, trunk[None, :])[0]
    got = dict(zip(SCAN_POINTS, obs[scan], strict=True))
    assert got[(0.5, 0.0)] == pytest.approx(
        ground_height(u.ground.heights, size, ahead[None, :])[0] - z0, abs=1e-6
    )
    assert got[(0.0, 0.5)] == pytest.approx(
        ground_height(u.ground.heights, size, left[None, :])[0] - z0, abs=1e-6
    )
    assert env.observation_space.contains(obs)
    assert np.ptp(np.array(seen)) > 0.003  # the bumps show
    # The interpolated map is the ground MuJoCo collides with: a ray dropped at random points
    # meets it within a fraction of a millimetre (MuJoCo triangulates each cell).
    floor = u.model.geom("floor").id
    points = rng.uniform(-0.5, 0.5, (40, 2))
    z = ground_height(u.ground.heights, size, points)
    geomid = np.zeros(1, dtype=np.int32)
    for (x, y), want in zip(points, z, strict=True):
        hit = mujoco.mj_ray(
            u.model, u.data, np.array([x, y, 1.0]), np.array([0.0, 0.0, -1.0]), None, 1, -1, geomid
        )
        if geomid[0] == floor:
            assert 1.0 - hit == pytest.approx(want, abs=5e-4)
    first, _ = env.reset(seed=4)  # a reset forgets the ground of the episode before
    assert first[memory_index][0] == pytest.approx(np.max(np.abs(first[index])), abs=1e-7)
    assert first[memory_index][0] < memory[-1]

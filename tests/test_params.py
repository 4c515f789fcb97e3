"""GaitParams: bounds, the normalised mapping, clear errors."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from quadgait_env.constants import leg_index
from quadgait_env.errors import ConfigError, QuadGaitError
from quadgait_env.gait.params import (
    GAIT_PATTERNS,
    PARAM_BOUNDS,
    TUNABLE_FIELDS,
    GaitParams,
    check_params,
    from_normalized,
    param_bounds,
    to_normalized,
)
from quadgait_env.robots import ROBOTS

ALL_FIELDS = tuple(PARAM_BOUNDS)


def test_defaults_are_inside_their_bounds() -> None:
    p = GaitParams()
    assert np.all(np.abs(to_normalized(p, ALL_FIELDS)) <= 1.0)


def test_normalised_round_trip() -> None:
    rng = np.random.default_rng(0)
    for _ in range(200):
        a = rng.uniform(-1, 1, size=len(ALL_FIELDS))
        p = from_normalized(a, fields=ALL_FIELDS)
        np.testing.assert_allclose(to_normalized(p, ALL_FIELDS), a, rtol=0, atol=1e-12)
        back = from_normalized(to_normalized(p, ALL_FIELDS), p, ALL_FIELDS)
        for name in ALL_FIELDS:
            assert getattr(back, name) == pytest.approx(getattr(p, name), rel=1e-14, abs=1e-16)


def test_plus_minus_one_hit_the_bounds_exactly() -> None:
    low = from_normalized(-np.ones(len(ALL_FIELDS)), fields=ALL_FIELDS)
    high = from_normalized(np.ones(len(ALL_FIELDS)), fields=ALL_FIELDS)
    for name, (lo, hi) in PARAM_BOUNDS.items():
        assert getattr(low, name) == lo
        assert getattr(high, name) == hi


def test_out_of_range_actions_are_clipped() -> None:
    p = from_normalized(np.full(len(TUNABLE_FIELDS), 5.0))
    assert p.beta == PARAM_BOUNDS["beta"][1]


def test_unlisted_fields_keep_the_base() -> None:
    base = GaitParams(step_height_m=0.03)
    p = from_normalized([1.0], base, fields=("beta",))
    assert p.beta == 1.0 and p.step_height_m == 0.03


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("beta", 0.3, r"beta must be in \[0.5, 1.0\], got 0.3"),
        ("beta", 1.2, "beta"),
        # A GaitParams is checked against the hull of every robot's bounds (the Go1's 0.2 s).
        ("cycle_time_s", 0.0, r"cycle_time_s must be in \[0.2, 2.5\] s, got 0.0"),
        ("cycle_time_s", -1.0, "cycle_time_s"),
        ("step_height_m", float("nan"), "step_height_m must be finite"),
        ("body_height_m", float("inf"), "body_height_m must be finite"),
        ("beta", "fast", "beta must be a number"),
        ("phase_offsets", (0.0, 0.5), "one entry per leg"),
        ("phase_offsets", (0.0, 0.5, 1.0, 0.2), r"\[0, 1\)"),
    ],
)
def test_bad_values_raise_with_field_value_and_range(
    field: str, value: object, message: str
) -> None:
    with pytest.raises(QuadGaitError, match=message):
        GaitParams(**{field: value})


def test_from_dict_is_strict_and_knows_patterns() -> None:
    p = GaitParams.from_dict({"pattern": "trot", "beta": "0.5", "cycle_time_s": 0.67})
    assert p.phase_offsets == GAIT_PATTERNS["trot"] and p.beta == 0.5 and p.pattern == "trot"
    with pytest.raises(ConfigError, match="unknown gait parameter"):
        GaitParams.from_dict({"betta": 0.7})
    with pytest.raises(ConfigError, match="allowed: 'crawl'"):
        GaitParams.from_dict({"pattern": "gallop"})
    assert GaitParams.from_dict(GaitParams().to_dict()) == GaitParams()


def test_bad_normalised_vectors_raise() -> None:
    with pytest.raises(QuadGaitError, match="shape"):
        from_normalized(np.zeros(3))
    with pytest.raises(QuadGaitError, match="finite"):
        from_normalized(np.full(len(TUNABLE_FIELDS), np.nan))
    with pytest.raises(ConfigError, match="tunable parameter"):
        to_normalized(GaitParams(), ("wings",))


def test_frozen_and_replace_validates() -> None:
    p = GaitParams()
    with pytest.raises(dataclasses.FrozenInstanceError):
        p.beta = 0.9  # type: ignore[misc]
    with pytest.raises(ConfigError, match="beta"):
        p.replace(beta=0.1)


def test_the_validation_fast_paths_keep_the_checks() -> None:
    # Floats within their limits take one test each; everything else the full checks.
    p = GaitParams(beta=1, phase_offsets=[0, 0.5, 0.5, 0])  # type: ignore[arg-type]
    assert type(p.beta) is float and p.beta == 1.0
    assert p.phase_offsets == (0.0, 0.5, 0.5, 0.0)
    assert all(type(o) is float for o in p.phase_offsets)
    with pytest.raises(ConfigError, match="beta must be a number"):
        GaitParams(beta=True)
    with pytest.raises(QuadGaitError, match="phase_offsets must be finite"):
        GaitParams(phase_offsets=(0.0, 0.5, float("nan"), 0.0))
    q = p.replace(beta=0.8, sway_m=0)
    assert q == dataclasses.replace(p, beta=0.8, sway_m=0.0) and type(q.sway_m) is float
    with pytest.raises(ConfigError, match=r"unknown gait parameter\(s\) \['betta'\]"):
        p.replace(betta=0.8)
    with pytest.raises(ConfigError, match="tunable parameter"):
        from_normalized([0.0], fields=("wings",))


def test_neutral_points_mirror_and_spread() -> None:
    p = GaitParams(spread_m=0.01)
    n = p.neutral_b()
    assert n.tolist() == [list(row) for row in p.neutral_rows()]
    assert n[leg_index("LF"), 1] == pytest.approx(p.neutral_front_y_m + 0.01)
    assert n[leg_index("RH"), 1] == pytest.approx(-(p.neutral_hind_y_m + 0.01))


def test_unknown_leg_name() -> None:
    with pytest.raises(ConfigError, match="unknown leg 'XX'; allowed: 'LF', 'RF', 'LH', 'RH'"):
        leg_index("XX")


@pytest.mark.parametrize("robot", sorted(ROBOTS))
def test_every_robot_bounds_every_scalar_field_and_its_defaults_lie_inside(robot: str) -> None:
    bounds = param_bounds(robot)
    assert set(bounds) == set(PARAM_BOUNDS)
    assert all(lo < hi for lo, hi in bounds.values())
    p = GaitParams.for_robot(robot)
    check_params(p, ROBOTS[robot])
    assert np.all(np.abs(to_normalized(p, ALL_FIELDS, bounds)) <= 1.0)
    # ±1 spans the robot's own bounds.
    high = from_normalized(np.ones(len(ALL_FIELDS)), p, ALL_FIELDS, bounds)
    assert all(getattr(high, n) == hi for n, (_, hi) in bounds.items())


def test_a_robot_refuses_parameters_outside_its_bounds_naming_itself() -> None:
    from quadgait_env.gait.walker import Walker

    go1 = GaitParams.for_robot("go1")
    with pytest.raises(ConfigError, match=r"body_height_m must be in \[0.07, 0.14\] m on robot"):
        Walker("ers210", go1)
    walker = Walker("go1")
    assert walker.params == go1
    with pytest.raises(ConfigError, match="on robot 'go1'"):
        walker.set_params(GaitParams())  # the ERS-210's 11.5 cm body height
    with pytest.raises(ConfigError, match="unknown robot 'aibo'; allowed: 'ers210', 'go1'"):
        GaitParams.for_robot("aibo")

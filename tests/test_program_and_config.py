"""Transition programs, the hand-tuned presets and the strict config loader."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from quadgait_env.errors import ConfigError
from quadgait_env.gait.params import GaitParams
from quadgait_env.gait.program import EventKind, ProgramPlayer, random_transition_program
from quadgait_env.gait.walker import Walker, WalkerConfig
from quadgait_env.presets import load_gait_presets


def test_random_program_has_what_the_stress_test_needs() -> None:
    program = random_transition_program(np.random.default_rng(3), GaitParams(), 60.0, t0=20.0)
    assert len(program) >= 100
    assert all(20.0 <= e.t <= 80.0 for e in program)
    assert [e.t for e in program] == sorted(e.t for e in program)
    burst = [e for e in program if e.label == "every tick"]
    assert len(burst) == 125 and np.allclose(np.diff([e.t for e in burst]), 0.008)
    switches = [e.label for e in program if "->" in e.label]
    assert switches == ["crawl -> trot", "trot -> crawl"]
    assert any(e.kind is EventKind.PARAMS and e.label == "timing" for e in program)
    # Deterministic in its generator.
    again = random_transition_program(np.random.default_rng(3), GaitParams(), 60.0, t0=20.0)
    assert [(e.t, e.velocity) for e in again] == [(e.t, e.velocity) for e in program]


def test_player_plays_each_event_once_when_due() -> None:
    program = random_transition_program(np.random.default_rng(4), GaitParams(), 10.0)
    walker = Walker()
    player = ProgramPlayer(program)
    while walker.t < 10.5:
        for ev in player(walker):
            assert ev.t <= walker.t + 1e-9 and ev.t > walker.t - 0.008 - 1e-9
        walker.tick(0.008)
    assert player.done and len(player.played) == len(program)


def test_presets_load_and_are_distinct() -> None:
    presets = load_gait_presets()
    assert {"crawl", "crawl_fast", "trot", "trot_fast"} <= set(presets)
    assert presets["crawl"].params.pattern == "crawl" and presets["crawl"].params.beta == 0.75
    assert presets["trot"].params.pattern == "trot"
    assert (
        presets["crawl_fast"].walker.swing_speed_margin > presets["crawl"].walker.swing_speed_margin
    )


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("crawl: {params: {betta: 0.7}}", "unknown gait parameter"),
        ("crawl: {param: {beta: 0.7}}", "unknown key"),
        ("crawl: {walker: {speed: 2}}", "unknown walker setting"),
        ("crawl: {params: {beta: 0.2}}", r"beta must be in \[0.5, 1.0\]"),
        ("crawl: {walker: {swing_speed_margin: fast}}", "swing_speed_margin must be a number"),
        ("[1, 2]", "must map preset names"),
        ("crawl: [", "not valid YAML"),
    ],
)
def test_bad_preset_files_raise_clear_errors(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "gaits.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=message):
        load_gait_presets(path=path)


def test_numbers_written_as_strings_are_coerced(tmp_path: Path) -> None:
    path = tmp_path / "gaits.yaml"
    path.write_text(
        "a: {params: {step_height_m: 1e-2},"
        " walker: {max_reach_m: '6.5e-2', path: {max_velocity: [0.1, 0.1, 1.0]}}}"
    )
    preset = load_gait_presets(path=path)["a"]
    assert preset.params.step_height_m == 0.01
    assert preset.walker.max_reach_m == 0.065
    assert preset.walker.path.max_velocity == (0.1, 0.1, 1.0)
    assert isinstance(preset.walker, WalkerConfig)


def test_missing_file() -> None:
    with pytest.raises(ConfigError, match="not found"):
        load_gait_presets(path="/nonexistent/gaits.yaml")


@pytest.mark.parametrize(
    ("preset", "floor_cm_per_min"), [("record_trot", 1746), ("record_crawl", 600)]
)
def test_record_presets_walk_20_s_at_full_speed_without_falling_along_their_plan(
    preset: str, floor_cm_per_min: float
) -> None:
    from quadgait_env.envs.runner import WalkerSim, WalkerSimOptions

    record = load_gait_presets()[preset]
    if preset == "record_crawl":  # one foot at a time in the air
        assert record.params.pattern == "crawl" and record.params.beta >= 0.75
    ws = WalkerSim(record.params, WalkerSimOptions(walker=record.walker))
    report = ws.walker.request(velocity=(10.0, 0.0, 0.0))  # clamped to the gait's fastest walk
    ws.run(2.0)
    start, upright = ws.sim.torso_position(), 1.0
    for _ in range(round(20.0 / ws.control_dt)):
        ws.tick()
        upright = min(upright, ws.sim.torso_upright())
    speed = 6000.0 * float((ws.sim.torso_position() - start)[0]) / 20.0
    planned = 6000.0 * float(report.velocity_b[0])
    assert upright > 0.5
    # Measured 2134 / 729 cm/min against 2100 / 756 planned: the walker's gait, not a hop or a
    # slide past its plan (the trot plans the body path's limit, 0.35 m/s, and walks 1.6 %
    # beyond it: about 0.5 mm a stance, its measured slip; the crawl that hopped walked 3.4 times).
    assert floor_cm_per_min < speed <= 1.02 * planned

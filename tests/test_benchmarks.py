"""Every benchmark's figure command runs (``--smoke``: seconds, tiny budgets), so none rots."""

from __future__ import annotations

import copy
import importlib
import json
import math
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import numpy.typing as npt
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
BENCHMARKS = sorted(p.name for p in (ROOT / "benchmarks").glob("*.py"))

#: What each benchmark's result file must hold.
KEYS = {
    "env_throughput.py": {"QuadGait-Speed-v0 gait, held action", "vec_env"},
    "learning_efficiency.py": {"targets_cm_per_min", "gait", "joints", "search"},
    "motion_figures.py": {"knock_overs", "kicks", "kicks_from_walk", "false_falls"},
    "walk_figures.py": {"straight", "program", "turning", "spread", "tick_cost"},
    "seed_schedule.py": {"crawl", "crawl_seed"},
    "premise.py": {"bands", "distinct_best_gaits", "reversals", "tuned", "tuned_reversals"},
    "tune_program_preset.py": {"wide", "narrow", "finalists", "best"},
    "robot_costs.py": {"walker_tick", "env_overhead"},
    "contextual_gait.py": {"task", "budget", "methods", "preset_ranking", "paired"},
    "tune_motions.py": {"shipped_score", "best_score", "best_table", "curve"},
    "servo_figures.py": {"robot", "presets"},
    "adversarial.py": {"minutes", "bang_bang_share", "walker_overrides", "presets"},
    "robustness.py": {"robot", "seeds", "friction_range", "trunk_mass_scale_range", "presets"},
    "gait_switch.py": {"seeds", "episode_steps", "programs", "contexts"},
    "terrain_context.py": {
        "top_m",
        "seeds",
        "gaits",
        "policies",
        "learned_switch",
        "ppo_library",
        "ars_library",
        "full_budget_trials",
    },
    "trot_starts.py": {"robot", "seeds", "friction_range", "cases"},
    "track_oracle.py": {"fixed_params", "kinds", "oracle"},
    "track_library.py": {"gaits", "switch_points", "methods", "fixed_full_budget"},
    "gait_drift.py": {"library", "speed_mps", "cases"},
    "switch_tracking.py": {"library", "seeds", "policies"},
}

#: Benchmarks run once more on the second robot.
ROBOT_RUNS = [
    "walk_figures.py",
    "env_throughput.py",
    "premise.py",
    "learning_efficiency.py",
    "servo_figures.py",
    "robustness.py",
    "trot_starts.py",
]


def test_every_benchmark_is_covered() -> None:
    assert set(BENCHMARKS) == set(KEYS)


#: Benchmarks with ``--processes``: their smoke run is `test_a_benchmark_in_two_processes_...`'s
#: (once with one process, once with two).
IN_PROCESSES = ["premise.py", "robustness.py"]


@pytest.mark.parametrize("name", [name for name in BENCHMARKS if name not in IN_PROCESSES])
def test_benchmark_smoke_run_writes_its_results(name: str, tmp_path: Path) -> None:
    out = tmp_path / "result.json"
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    command = [sys.executable, str(ROOT / "benchmarks" / name), "--smoke", "--out", str(out)]
    done = subprocess.run(command, capture_output=True, text=True, env=env, cwd=tmp_path)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-3000:]
    assert KEYS[name] <= set(json.loads(out.read_text()))


@pytest.mark.parametrize("name", ROBOT_RUNS)
def test_benchmark_smoke_run_on_the_go1(name: str, tmp_path: Path) -> None:
    out = tmp_path / "result.json"
    command = [sys.executable, str(ROOT / "benchmarks" / name), "--smoke", "--robot", "go1"]
    done = subprocess.run([*command, "--out", str(out)], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-3000:]
    result = json.loads(out.read_text())
    assert KEYS[name] <= set(result) and result["robot"] == "go1"


def test_a_motion_search_result_is_scored_held_out(tmp_path: Path) -> None:
    script = str(ROOT / "benchmarks" / "tune_motions.py")
    found, held = tmp_path / "found.json", tmp_path / "held.json"
    base = [sys.executable, script, "--motion", "dive_kick"]
    for extra in (["--smoke", "--out", str(found)], ["--evaluate", str(found), "--episodes", "1"]):
        command = [*base, *extra] if extra[0] == "--smoke" else [*base, *extra, "--out", str(held)]
        done = subprocess.run(command, capture_output=True, text=True, cwd=tmp_path)
        assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-3000:]
    result = json.loads(held.read_text())
    assert set(result) >= {"shipped", "tuned"} and result["episodes"] == 1
    # The search's trial 0 is the shipped table, so its best scores at least the shipped one.
    search = json.loads(found.read_text())
    assert search["best_score"] >= search["shipped_score"]


def _benchmark(name: str) -> Any:
    """The module of ``benchmarks/<name>.py``, imported from its folder."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    try:
        return importlib.import_module(name)
    finally:
        sys.path.remove(str(ROOT / "benchmarks"))


def test_the_step_profile_times_the_walker_s_parts_inside_env_steps() -> None:
    """`env_throughput.step_profile`: a random gait action spends time in each re-planning part,
    the parts inside the gait change add up to less than it, the held action re-plans nothing,
    and the timers are gone afterwards."""
    import gymnasium as gym

    env_throughput = _benchmark("env_throughput")
    env = gym.make("QuadGait-Speed-v0", action_mode="gait")
    walker = env.unwrapped.walker  # type: ignore[attr-defined]
    change = "gait change or request (Walker.set_params, .request)"
    random = env_throughput.step_profile(env, 40, "random")
    inner = [v for k, v in random.items() if k.startswith("  ")]
    assert len(inner) == 4 and all(v > 0.0 for v in inner)
    assert random[change] > sum(inner)
    assert random["physics (the simulated robot's step, planned ticks)"] > 0.0
    held = env_throughput.step_profile(env, 40, "hold")
    assert held["  swing re-plans"] == 0.0 and held["  body-path stitch"] == 0.0
    assert not {"set_params", "request", "tick"} & set(vars(walker))
    sim = vars(env.unwrapped.sim)  # type: ignore[attr-defined]
    assert "step" not in sim and "step_each" not in sim and "reset" not in vars(env)
    env.close()


def test_a_part_s_methods_called_inside_each_other_are_timed_once() -> None:
    """`env_throughput.timed_parts`: stepped in Python, `RobotSim.step_each` runs `step` for each
    tick; the physics part times the outer call only: about what `step` alone times (counted
    twice it would be twice that)."""
    import gymnasium as gym

    from quadgait_env.envs.robot import interpreted_steps

    env_throughput = _benchmark("env_throughput")
    env = gym.make("QuadGait-Speed-v0", action_mode="gait")
    with interpreted_steps():
        both, _ = env_throughput.timed_parts(
            env, 60, "hold", (("physics", "sim", ("step", "step_each")),)
        )
        inner, _ = env_throughput.timed_parts(env, 60, "hold", (("physics", "sim", ("step",)),))
    assert 0.8 * inner["physics"] < both["physics"] < 1.5 * inner["physics"]
    env.close()


def test_the_replay_walks_each_episode_as_the_env_did() -> None:
    """`env_throughput.record_controls` and `replay_rate`: one episode per reset, each replayed
    from the state its reset left to where the env's robot ended it (a replay run on through a
    reset falls over and times other physics); a replay that leaves the trajectory raises."""
    import gymnasium as gym

    env_throughput = _benchmark("env_throughput")
    env = gym.make("QuadGait-Speed-v0", action_mode="gait", max_episode_steps=15)
    episodes = env_throughput.record_controls(env, 40, "hold")
    ticks = env.unwrapped.config.agent_step_ticks  # type: ignore[attr-defined]
    assert len(episodes) >= 2 and sum(len(e.controls) for e in episodes) == 40 * ticks
    model = env.unwrapped.model  # type: ignore[attr-defined]
    substeps = env.unwrapped.loop.n_substeps  # type: ignore[attr-defined]
    assert env_throughput.replay_rate(model, episodes, substeps) > 0.0
    episodes[1].controls[3] = episodes[1].controls[3] + 0.5
    with pytest.raises(RuntimeError, match="left the env's trajectory"):
        env_throughput.replay_rate(model, episodes, substeps)
    assert "reset" not in vars(env) and env.unwrapped.on_substep is None  # type: ignore[attr-defined]
    env.close()


def test_the_interleaved_rounds_replay_the_run_segment_by_segment() -> None:
    """`env_throughput.replay_segments`: the recorded run cut into equal segments (pieces that
    end with their episodes, each from the state the replay reached there), and
    `interleaved_ratios`' rounds, one per segment, each ratio within its range."""
    import gymnasium as gym

    env_throughput = _benchmark("env_throughput")
    env = gym.make("QuadGait-Speed-v0", action_mode="gait", max_episode_steps=15)
    unwrapped: Any = env.unwrapped
    ticks, substeps = unwrapped.config.agent_step_ticks, unwrapped.loop.n_substeps
    episodes = env_throughput.record_controls(env, 40, "hold")
    segments = env_throughput.replay_segments(unwrapped.model, episodes, substeps, 8 * ticks)
    assert len(segments) == 5
    assert all(sum(len(c) for _, c in segment) == 8 * ticks for segment in segments)
    assert len(segments[1]) == 2  # an episode of 15 steps ends inside steps 8-16
    # Each piece starts where the replay stood: the last piece of a segment replayed from its
    # state lands on the next segment's first state.
    state, controls = segments[0][-1]
    data = copy.copy(state)
    for ctrl in controls:
        data.ctrl[:] = ctrl
        mujoco.mj_step(unwrapped.model, data, substeps)
    np.testing.assert_array_equal(data.qpos, segments[1][0][0].qpos)
    twin = gym.make("QuadGait-Speed-v0", action_mode="gait", max_episode_steps=15)
    out = env_throughput.interleaved_ratios(env, twin, "hold", 3, 8)
    for key in ("ratio_vs_replay", "interpreted_ticks_ratio_vs_replay"):
        low, high = out[f"{key}_range"]
        assert 0.0 < low <= out[f"{key}_median"] <= high
    env.close()
    twin.close()


def test_the_learned_switch_scores_each_threshold_on_the_logged_episodes() -> None:
    """`terrain_context.switched_return`: the flat gait's rewards until its highest terrain
    sample reaches the threshold, the bumpy gait's from that step; never reached, the flat
    episode as it went (a fall included)."""
    terrain_context = _benchmark("terrain_context")
    flat = ([1.0, 1.0, 1.0, 1.0, 1.0], [0.0, 0.002, 0.002, 0.006, 0.006])
    bumpy = [0.5, 0.5, 0.5, 0.5, 0.5]
    assert terrain_context.switched_return(flat, bumpy, 0.001) == pytest.approx(1.0 + 4 * 0.5)
    assert terrain_context.switched_return(flat, bumpy, 0.005) == pytest.approx(3.0 + 2 * 0.5)
    assert terrain_context.switched_return(flat, bumpy, 0.0) == pytest.approx(2.5)
    assert terrain_context.switched_return(flat, bumpy, math.inf) == pytest.approx(5.0)
    fell = ([1.0, 1.0], [0.0, 0.0])  # the flat gait fell after two steps on flat ground
    assert terrain_context.switched_return(fell, bumpy, 0.004) == pytest.approx(2.0)
    # The switch it deploys latches on the first sample at the threshold.
    flat_a, bumpy_a = np.ones(2, np.float32), -np.ones(2, np.float32)
    act = terrain_context.switch_act(flat_a, bumpy_a, [0, 1], 0.004)
    assert np.array_equal(act(np.array([0.003, -0.001], np.float32)), flat_a)
    assert np.array_equal(act(np.array([0.0, -0.004], np.float32)), bumpy_a)
    assert np.array_equal(act(np.zeros(2, np.float32)), bumpy_a)


def test_switch_points_read_where_a_policy_of_the_ground_memory_changes_gait() -> None:
    """`terrain_context.switch_points`: the gait at no bump seen, then each change of bin as
    ``terrain_seen`` grows (what ARS's linear policy learned, as thresholds in metres)."""
    from agents.evaluation import Policy

    terrain_context = _benchmark("terrain_context")

    def linear(obs: np.ndarray) -> np.ndarray:  # bins of 3: -1/3 at 2 mm, +1/3 at 8 mm
        return np.array([-1.0 / 3.0 + (obs[0] - 0.002) / 0.009], dtype=np.float32)

    points = terrain_context.switch_points(Policy("linear", "ars", {}, linear), ("a", "b", "c"))
    assert [p["gait"] for p in points] == ["a", "b", "c"]
    assert [p["terrain_seen_m"] for p in points] == pytest.approx([0.0, 0.002, 0.008], abs=6e-5)
    held = Policy("held", "ars", {}, lambda obs: np.zeros(1, np.float32))
    assert terrain_context.switch_points(held, ("a", "b")) == [{"terrain_seen_m": 0.0, "gait": "b"}]


def test_the_learned_switch_refuses_training_seeds_among_the_held_out_ones(tmp_path: Path) -> None:
    script = str(ROOT / "benchmarks" / "terrain_context.py")
    command = [sys.executable, script, "--smoke", "--select-seed-base", "101", "--out", "x.json"]
    done = subprocess.run(command, capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 2 and "apart from the held-out ones" in done.stderr
    assert not (tmp_path / "x.json").exists()


def test_the_adversary_can_change_or_hold_the_gait(monkeypatch: pytest.MonkeyPatch) -> None:
    """`adversarial.py --gait-scale`: the gait part of each action is drawn within ± the scale,
    at every step, or once per episode with ``hold_gait``; ``--gait`` holds a given one and
    refuses an unknown field or a residual outside [-1, 1]."""
    import numpy as np

    adversarial = _benchmark("adversarial")
    draws: list[np.ndarray] = []
    real = adversarial._draw

    def spy(rng, size, scale):  # type: ignore[no-untyped-def]
        out = real(rng, size, scale)
        if size == 6:
            assert scale == 0.3 and np.all(np.abs(out) <= 0.3)
            draws.append(out)
        return out

    monkeypatch.setattr(adversarial, "_draw", spy)
    changed = adversarial.adversarial("crawl", 2.0 / 60.0, gait_scale=0.3)
    # One at the reset and one per 32 ms step of the 2 s: 63 steps.
    assert changed["episodes"] == 1 and len(draws) == 1 + 63
    draws.clear()
    held = adversarial.adversarial("crawl", 2.0 / 60.0, gait_scale=0.3, hold_gait=True)
    assert held["episodes"] == 1 and len(draws) == 1
    draws.clear()
    given = adversarial.adversarial("crawl", 1.0 / 60.0, gait={"step_height_m": 0.5})
    assert given["episodes"] == 1 and not draws  # the given gait, never drawn
    with pytest.raises(ValueError, match=r"allowed: .*'step_height_m'"):
        adversarial.adversarial("crawl", 1.0 / 60.0, gait={"step_height": 1.0})
    with pytest.raises(ValueError, match=r"each in \[-1, 1\]"):
        adversarial.adversarial("crawl", 1.0 / 60.0, gait={"beta": 2.0})


def test_a_hard_shove_throws_the_robot_for_seconds_which_bounds_any_get_up() -> None:
    """`motion_figures`' bound: the same shove played on a robot left lying (no get-up) is
    still airborne seconds after the detection, on a floor with no other contact; a standard
    push is down at once. The draw replays identically, so the bound is of the same falls."""
    figures = _benchmark("motion_figures")
    from quadgait_env.envs.runner import MotionSim

    ms, held = MotionSim(), MotionSim(motion=figures.HOLD_FALLEN)
    hard = figures.knock_over(ms, np.random.default_rng(3), push="hard", held=held)
    assert hard["airborne_until_s"] > 1.0 and hard["lies_on"].startswith("getup_")
    standard = figures.knock_over(ms, np.random.default_rng(3), push="standard", held=held)
    assert standard["airborne_until_s"] < 0.5
    again = figures.knock_over(ms, np.random.default_rng(3), push="hard", held=held)
    assert again == hard


def test_robustness_walks_a_search_runs_best_gait_on_its_preset_and_walker(
    tmp_path: Path,
) -> None:
    """``robustness.py --runs``: a search's best gait is its searched fields over its preset and
    its searched walker settings over its walker overrides; the run's own draws give way."""
    robustness = _benchmark("robustness")
    from agents import search
    from agents.config import SearchConfig

    config = SearchConfig(
        "random", "QuadGait-Speed-v0", n_trials=2, episodes=1, episode_steps=5, preset="trot",
        fields=("beta", "cycle_time_s"), walker_fields=("swing_speed_margin",),
        env_kwargs={"walker_overrides": {"air_path": "held"}, "friction_range": [0.3, 0.4]},
    )  # fmt: skip
    search.run_search(config, tmp_path)
    (tmp_path / "config.json").write_text(json.dumps(config.to_dict()))
    best = json.loads((tmp_path / "best_params.json").read_text())
    preset, kwargs = robustness.run_gait(tmp_path)
    assert preset == "trot" and "friction_range" not in kwargs
    assert kwargs["gait_overrides"] == {f: best["params"][f] for f in ("beta", "cycle_time_s")}
    margin = best["walker"]["swing_speed_margin"]
    assert kwargs["walker_overrides"] == {"air_path": "held", "swing_speed_margin": margin}
    walked = robustness.episode(preset, "ers210", 200, 3, kwargs)
    assert not walked["fell"] and math.isfinite(walked["speed_cm_per_min"])


@pytest.mark.parametrize("name", IN_PROCESSES)
def test_a_benchmark_in_two_processes_writes_the_same_file(name: str, tmp_path: Path) -> None:
    """``--processes 2``: the premise's evaluations (presets and tuned gaits in every band) and
    each tuned search's trial episodes, or the robustness episodes, play in two workers, and the
    file is the same to the last bit as from one process."""
    script = str(ROOT / "benchmarks" / name)
    results = {}
    for processes in ("1", "2"):
        out = tmp_path / f"p{processes}" / "result.json"
        command = [sys.executable, script, "--smoke", "--processes", processes, "--out", str(out)]
        done = subprocess.run(command, capture_output=True, text=True, cwd=tmp_path)
        assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-3000:]
        results[processes] = json.loads(out.read_text())
    assert KEYS[name] <= set(results["1"])
    assert results["1"] == results["2"]
    filled = results["1"]["tuned"] if name == "premise.py" else results["1"]["presets"]
    assert len(filled) >= 2
    done = subprocess.run(
        [sys.executable, script, "--smoke", "--processes", "0"], capture_output=True, text=True
    )
    assert done.returncode == 2 and "--processes" in done.stderr and ">= 1" in done.stderr


def test_the_track_oracle_refuses_bad_command_ranges_and_presets(tmp_path: Path) -> None:
    """``--command-ranges`` is checked as `CommandRanges` checks it, and ``--fast-preset``
    against the presets, before any search."""
    script = str(ROOT / "benchmarks" / "track_oracle.py")
    cases = (
        (["--command-ranges", '{"fast_mps": -1}'], "fast_mps"),
        (["--command-ranges", '{"kinds": ["fast"]}'], "kinds"),
        (["--fast-preset", "galop"], "galop"),
    )
    for extra, named in cases:
        command = [sys.executable, script, "--smoke", *extra]
        done = subprocess.run(command, capture_output=True, text=True, cwd=tmp_path)
        assert done.returncode == 2, done.stderr[-2000:]
        assert extra[0] in done.stderr and named in done.stderr
    assert not (tmp_path / "runs").exists()


def test_the_track_oracle_plays_another_fixed_run_against_its_own(tmp_path: Path) -> None:
    """``--also-run``: a run of the same preset and fields is played on the whole program
    against the fixed gait; the fixed run itself scores the same to the last bit."""
    script = str(ROOT / "benchmarks" / "track_oracle.py")
    out = tmp_path / "oracle.json"
    base = [sys.executable, script, "--smoke", "--processes", "1", "--out", str(out)]
    fixed = tmp_path / "oracle_runs" / "fixed"
    for extra in ([], ["--also-run", str(fixed), "--fast-preset", "record_trot"]):
        done = subprocess.run([*base, *extra], capture_output=True, text=True, cwd=tmp_path)
        assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-3000:]
    result = json.loads(out.read_text())
    also = result["also"][str(fixed)]
    assert also["gain"]["values"] == [0.0, 0.0] and also["other"] == also["fixed"]
    library = result["library_oracle"]
    assert library["fast_preset"] == "record_trot" and library["falls"] == [0, 0]
    assert all(math.isfinite(v) for v in library["gain"]["values"])


def test_the_track_library_refuses_bad_arguments_before_any_search(tmp_path: Path) -> None:
    """Command ranges whose fast commands a forward straight one could ask, or bad training
    seeds or budgets, are refused by name before anything runs."""
    script = str(ROOT / "benchmarks" / "track_library.py")
    cases = (
        (["--command-ranges", '{"fast_mps": 0.05}'], "vx_mps"),
        (["--command-ranges", '{"fast_mps": -1}'], "fast_mps"),
        (["--train-seeds", "1", "1"], "--train-seeds"),
        (["--budget", "10"], "--budget"),
        (["--eval-episodes", "0"], "--eval-episodes must be >= 1"),
        (["--eval-episodes", "30", "--budget", "2000"], "room for two evaluations: >= 2400"),
        (["--specialist-steps", "5"], "go with --specialist-preset"),
        (["--specialist-trials", "5"], "go with --specialist-preset"),
        (["--specialist-preset", "record_trot", "--specialist-trials", "-2"], ">= 0, got -2"),
        (["--specialist-preset", "gallop"], "'gallop': no such preset"),
        (["--specialist-preset", "crawl"], "give its search's env steps with --specialist-steps"),
        (["--specialist-preset", "record_trot", "--specialist-steps", "-1"], ">= 0, got -1"),
        (
            ["--specialist-preset", "record_trot", "--specialist-run", "x"],
            "--specialist-run and --specialist-preset exclude each other",
        ),
        (["--observe", "joint_angles"], "--observe"),
    )
    for extra, named in cases:
        command = [sys.executable, script, "--smoke", *extra]
        done = subprocess.run(command, capture_output=True, text=True, cwd=tmp_path)
        assert done.returncode == 2, done.stderr[-2000:]
        assert named in done.stderr
    assert not (tmp_path / "runs").exists()


def test_the_track_library_s_preset_specialist_walks_on_its_own_walker_settings(
    tmp_path: Path,
) -> None:
    """``--specialist-preset``: the preset's gait with its walker's gait settings as the library
    entry, the velocity switch with the planned twist observed, every fixed gait given what a
    learner cost in all, and ``--slow-down-before-change`` in the learners' env."""
    from quadgait_env.gait import GAIT_SETTINGS
    from quadgait_env.presets import load_gait_presets

    out = tmp_path / "track_library.json"
    script = str(ROOT / "benchmarks" / "track_library.py")
    command = [
        sys.executable, script, "--smoke", "--specialist-preset", "record_trot",
        "--specialist-trials", "2", "--observe", "command", "planned_velocity",
        "--slow-down-before-change", "--out", str(out),
    ]  # fmt: skip
    done = subprocess.run(command, capture_output=True, text=True, cwd=tmp_path, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    result = json.loads(out.read_text())
    record = load_gait_presets("ers210")["record_trot"]
    specialist = result["gaits"]["specialist"]
    assert specialist["walker"] == {key: getattr(record.walker, key) for key in GAIT_SETTINGS}
    # Tuned on the fast commands over the record's gait: its other parameters stay the record's.
    assert specialist["neutral_phase"] == record.params.neutral_phase
    assert result["specialist_run"].endswith("fast")
    methods = result["methods"]
    assert {"velocity_switch", "specialist_full", "fixed_full"} <= set(methods)
    fixed, cost = methods["fixed"]["env_steps"], result["learner_cost"]
    assert cost == fixed + methods["specialist"]["env_steps"] + result["learner_budget"]
    assert methods["fixed_full"]["env_steps"] == methods["specialist_full"]["env_steps"] == cost
    for figures in methods.values():
        assert {"paired_vs_fixed", "paired_vs_fixed_full", "paired_vs_specialist_full"} <= set(
            figures
        )
    assert result["observe"] == ["command", "planned_velocity"]
    assert result["slow_down_before_change"] is True
    learner = out.parent / "track_library_runs" / "ars_library_seed0.ars.yml"
    (entry,) = yaml.safe_load(learner.read_text()).values()
    assert entry["env_kwargs"]["walker_overrides"] == {"slow_down_before_change": True}


def test_track_library_switch_points_read_the_forward_command_of_a_switch() -> None:
    """`track_library.switch_points`: the gait at the fastest backward command, then each
    change of bin (specialist below 0, fixed gait above) along forward commands."""
    from agents.evaluation import Policy

    track_library = _benchmark("track_library")

    def linear(obs: np.ndarray) -> np.ndarray:  # the specialist's bin from 0.08 m/s forward
        return np.array([(0.08 - obs[0]) * 10.0], dtype=np.float32)

    points = track_library.switch_points(Policy("linear", "ars", {}, linear), 0.25)
    assert points == [
        {"vx_mps": -0.25, "gait": "fixed"},
        {"vx_mps": pytest.approx(0.081, abs=1.5e-3), "gait": "specialist"},
    ]

    # With the planned twist observed too, both read the probed command (a steady walk).
    def on_both(obs: np.ndarray) -> np.ndarray:  # the specialist's bin where their mean > 0.06
        return np.array([(0.06 - 0.5 * (obs[0] + obs[3])) * 10.0], dtype=np.float32)

    structure = {"planned_velocity": [0, 1, 2], "command": [3, 4, 5]}
    points = track_library.switch_points(Policy("linear", "ars", {}, on_both), 0.25, structure)
    assert points == [
        {"vx_mps": -0.25, "gait": "fixed"},
        {"vx_mps": pytest.approx(0.061, abs=1.5e-3), "gait": "specialist"},
    ]


def test_on_a_widened_track_the_fast_commands_are_those_above_vx_mps() -> None:
    """`track_library`'s ``command_switch`` is the oracle of the command's kind: with fast
    commands above the straight ones, the observed command's vx exceeds ``vx_mps`` exactly
    while the command in force is a fast one."""
    import gymnasium as gym

    import quadgait_env  # noqa: F401

    env = gym.make(
        "QuadGait-Track-v0", max_episode_steps=300, action_mode="gait", preset="trot",
        command_ranges={"fast_mps": 0.25}, observation_entries=["command"],
    )  # fmt: skip
    kinds, seen = [], set()
    for seed in (3, 4):
        obs, info = env.reset(seed=seed)
        done = False
        while not done:
            fast = info["command_kind"] == "fast"
            assert fast == (float(obs[0]) > 0.05), (info["command_kind"], obs)
            seen.add(info["command_kind"])
            held = np.zeros(env.action_space.shape, np.float32)  # the trot's own gait
            obs, _, terminated, truncated, info = env.step(held)
            done = terminated or truncated
            kinds.append(fast)
    env.close()
    assert any(kinds) and not all(kinds) and len(seen) >= 4


def test_an_evaluation_in_forked_workers_gives_the_figures_of_one_process() -> None:
    """`contextual_gait.evaluate` with processes > 1: the same figures, episode for episode, as
    in one process, for a policy whose ``act`` is a closure (it is not pickled)."""
    from agents.evaluation import Policy

    contextual_gait = _benchmark("contextual_gait")
    kwargs = {"action_mode": "gait", "preset": "trot", "gait_fields": ["beta"]}
    weights = np.random.default_rng(0).normal(0.0, 1.0, 64)

    def act(obs: npt.NDArray[np.float32]) -> npt.NDArray[np.float32]:
        return np.tanh(np.array([weights[: len(obs)] @ obs]), dtype=np.float32)

    policy = Policy("closure", "scripted", kwargs, act)
    one = contextual_gait.evaluate(policy, "QuadGait-Track-v0", [3, 4, 5], 30)
    forked = contextual_gait.evaluate(policy, "QuadGait-Track-v0", [3, 4, 5], 30, processes=2)
    assert forked == one
    assert len(set(one["returns"])) == 3
